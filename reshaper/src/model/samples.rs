//! Model-ready samples: a dataset split resampled to the model's waypoint count, with the
//! precomputed text feature of every sample, as flat f32 arrays that batches are cut from.

use std::collections::BTreeSet;
use std::path::Path;
use std::sync::Arc;

use candle_core::{Device, Tensor};

use super::intent::EmbeddedCommand;
use super::{ModelConfig, ModelError, ModelInput};
use crate::data::{CommandClass, Dataset, Intensity, LabelledCommand, SplitData, SplitSource};
use crate::frame::{Point2, channel_to_speed, speed_to_channel};
use crate::motion::values_at_lengths;
use crate::text::{EmbeddingCache, TextEncoder, TextFeatureConfig, TextFeaturizer};
use crate::trajectory::Trajectory;

/// Texts embedded per encoder call when precomputing features.
const EMBED_CHUNK: usize = 64;

/// One split in the model's layout (row-major, f32, model frame).
#[derive(Debug, Clone)]
pub struct ModelSamples {
    /// Waypoints per path.
    pub waypoints: usize,
    /// Object slots per sample.
    pub max_objects: usize,
    /// Width of each text feature.
    pub text_dim: usize,
    /// Values per waypoint ([`ModelConfig::channels`]).
    pub channels: usize,
    /// Values per object slot ([`ModelConfig::object_features`]).
    pub object_features: usize,
    /// Original paths, (n, waypoints, channels).
    pub original: Vec<f32>,
    /// Reshaped paths, (n, waypoints, channels).
    pub reshaped: Vec<f32>,
    /// Objects (x, y, radius[, height]), (n, max_objects, object_features).
    pub objects: Vec<f32>,
    /// 1 for a real object, (n, max_objects).
    pub object_mask: Vec<f32>,
    /// Sentence embedding ⊕ similarity, (n, text_dim).
    pub text: Vec<f32>,
    /// Each sample's command, as its words.
    pub commands: Vec<String>,
    /// Each sample's scene object labels.
    pub labels: Vec<Vec<String>>,
    /// The command class of each sample.
    pub class: Vec<CommandClass>,
    /// The target object of each distance command.
    pub target: Vec<Option<usize>>,
    /// The intensity each command asks with.
    pub intensity: Vec<Intensity>,
    /// The table per sample, (n, 4) = min x, min y, max x, max y.
    pub bounds: Vec<f32>,
}

/// The sentence embeddings of `commands` (text alone, such as the probe grammar's), embedded
/// in the same chunks as a split's texts, as fitting rows for the probes.
pub fn embed_labelled_commands(
    encoder: &dyn TextEncoder,
    commands: &[LabelledCommand],
) -> Result<Vec<EmbeddedCommand>, ModelError> {
    let mut embedded = Vec::with_capacity(commands.len());
    for chunk in commands.chunks(EMBED_CHUNK) {
        let texts: Vec<&str> = chunk.iter().map(|c| c.text.as_str()).collect();
        let embeddings = encoder.embed(&texts)?;
        for (row, command) in chunk.iter().enumerate() {
            let embedding = embeddings.row(row).to_vec();
            embedded.push(EmbeddedCommand {
                embedding,
                class: command.class,
                intensity: command.intensity,
                names_object: command.names_object,
            });
        }
    }
    Ok(embedded)
}

/// The text features of every sample of a split, computed once with a cached encoder.
///
/// Commands and labels are embedded in batches (each distinct text once); the features are then
/// built by [`TextFeaturizer`] exactly as inference builds them. Returns (n, text_dim) row-major.
pub fn precompute_text_features(
    encoder: Arc<dyn TextEncoder>,
    split: &SplitData,
    max_objects: usize,
) -> Result<Vec<f32>, ModelError> {
    let distinct: BTreeSet<&str> = split
        .records
        .iter()
        .flat_map(|r| std::iter::once(r.text.as_str()).chain(r.labels.iter().map(String::as_str)))
        .collect();
    let cache = EmbeddingCache::new(distinct.len() + 1);
    let distinct: Vec<&str> = distinct.into_iter().collect();
    for chunk in distinct.chunks(EMBED_CHUNK) {
        cache.embed(encoder.as_ref(), chunk)?;
    }
    let config = TextFeatureConfig { max_objects, ..TextFeatureConfig::default() };
    let featurizer = TextFeaturizer::new(encoder, config).with_cache(cache);
    let mut features = Vec::with_capacity(split.len() * featurizer.input_dim());
    for record in &split.records {
        let labels: Vec<&str> = record.labels.iter().map(String::as_str).collect();
        features.extend(featurizer.features(&record.text, &labels)?.model_input());
    }
    Ok(features)
}

/// Loads the text features of a split from `path` if it was written for the same encoder and
/// split size, otherwise computes them and writes them there.
pub fn cached_text_features(
    path: &Path,
    encoder: Arc<dyn TextEncoder>,
    split: &SplitData,
    max_objects: usize,
) -> Result<Vec<f32>, ModelError> {
    let text_dim = encoder.dim() + max_objects;
    let key_path = path.with_extension("json");
    let key = serde_json::json!({
        "encoder": encoder.identity(),
        "samples": split.len(),
        "text_dim": text_dim,
        "first_text": split.records.first().map(|r| r.text.clone()),
        "last_text": split.records.last().map(|r| r.text.clone()),
    });
    let stored_key =
        std::fs::read_to_string(&key_path).ok().and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
    if stored_key.as_ref() == Some(&key)
        && let Ok(tensors) = candle_core::safetensors::load(path, &Device::Cpu)
        && let Some(features) = tensors.get("text")
        && let Ok(values) = features.flatten_all().and_then(|t| t.to_vec1::<f32>())
        && values.len() == split.len() * text_dim
    {
        return Ok(values);
    }
    let features = precompute_text_features(encoder, split, max_objects)?;
    let tensor = Tensor::from_slice(&features, (split.len(), text_dim), &Device::Cpu)
        .map_err(ModelError::tensor("building the text feature tensor"))?;
    candle_core::safetensors::save(&std::collections::HashMap::from([("text".to_string(), tensor)]), path)
        .map_err(ModelError::checkpoint(path))?;
    std::fs::write(&key_path, key.to_string()).map_err(ModelError::checkpoint(&key_path))?;
    Ok(features)
}

/// A path as the model's flat channels at `n` points evenly spaced along its planar arc length:
/// x, y and, with `motion` (the height and speed factor of each of `points`), the height and
/// the speed channel there.
pub(crate) fn model_channels(points: &[Point2], motion: Option<&[[f64; 2]]>, n: usize) -> Vec<f32> {
    let resampled = resample_points(points, n);
    let Some(motion) = motion else {
        return resampled.iter().flat_map(|p| [p[0] as f32, p[1] as f32]).collect();
    };
    let lengths = Trajectory::new(points.iter().map(|p| [p[0], p[1], 0.0]).collect()).cumulative_lengths();
    let total = lengths.last().copied().unwrap_or(0.0);
    let at: Vec<f64> = (0..n).map(|i| total * i as f64 / (n.max(2) - 1) as f64).collect();
    let channel = |k: usize| values_at_lengths(&lengths, &motion.iter().map(|m| m[k]).collect::<Vec<_>>(), &at);
    let (heights, speeds) = (channel(0), channel(1));
    (0..n)
        .flat_map(|i| {
            let [x, y] = resampled[i];
            [x as f32, y as f32, heights[i] as f32, speed_to_channel(speeds[i]) as f32]
        })
        .collect()
}

/// Resamples a planar path to `n` points by arc length (ends kept exactly).
pub(crate) fn resample_points(points: &[Point2], n: usize) -> Vec<Point2> {
    if points.len() == n {
        return points.to_vec();
    }
    let trajectory = Trajectory::new(points.iter().map(|p| [p[0], p[1], 0.0]).collect());
    trajectory.resample(n).waypoints().iter().map(|p| [p[0], p[1]]).collect()
}

impl ModelSamples {
    /// A dataset split with its text features (from [`precompute_text_features`]), paths
    /// resampled to `config.waypoints`.
    pub fn from_split(split: &SplitData, text: Vec<f32>, config: &ModelConfig) -> Result<ModelSamples, ModelError> {
        let n = split.len();
        if split.max_objects != config.max_objects {
            return Err(ModelError::Shape {
                what: "dataset object slots",
                got: split.max_objects,
                expected: config.max_objects,
                unit: "slots",
            });
        }
        if text.len() != n * config.text_dim() {
            return Err(ModelError::Shape {
                what: "text features",
                got: text.len() / n.max(1),
                expected: config.text_dim(),
                unit: "columns",
            });
        }
        let motion = config.motion();
        let paths = |path: &dyn Fn(usize) -> Vec<Point2>, channels: &dyn Fn(usize) -> Vec<[f64; 2]>| -> Vec<f32> {
            (0..n)
                .flat_map(|i| model_channels(&path(i), motion.then(|| channels(i)).as_deref(), config.waypoints))
                .collect()
        };
        let objects = if motion {
            let heights = split.object_heights.chunks_exact(config.max_objects);
            let discs = split.objects.chunks_exact(3 * config.max_objects);
            discs
                .zip(heights)
                .flat_map(|(discs, heights)| {
                    discs.chunks_exact(3).zip(heights).flat_map(|(d, h)| [d[0], d[1], d[2], *h]).collect::<Vec<_>>()
                })
                .collect()
        } else {
            split.objects.clone()
        };
        Ok(ModelSamples {
            waypoints: config.waypoints,
            max_objects: config.max_objects,
            text_dim: config.text_dim(),
            channels: config.channels(),
            object_features: config.object_features(),
            original: paths(&|i| split.original_path(i), &|i| split.original_motion(i)),
            reshaped: paths(&|i| split.reshaped_path(i), &|i| split.reshaped_motion(i)),
            objects,
            object_mask: split.object_mask(),
            text,
            commands: split.records.iter().map(|r| r.text.clone()).collect(),
            labels: split.records.iter().map(|r| r.labels.clone()).collect(),
            class: split.records.iter().map(|r| r.class).collect(),
            target: split.records.iter().map(|r| r.target).collect(),
            intensity: split.records.iter().map(|r| r.intensity).collect(),
            bounds: split.bounds.clone(),
        })
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.class.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.class.is_empty()
    }

    /// The first `n` samples (all when fewer).
    pub fn head(&self, n: usize) -> ModelSamples {
        self.select(&(0..n.min(self.len())).collect::<Vec<_>>())
    }

    /// The samples at `indices`, in that order.
    pub fn select(&self, indices: &[usize]) -> ModelSamples {
        let rows = |data: &[f32], width: usize| -> Vec<f32> {
            indices.iter().flat_map(|&i| data[i * width..(i + 1) * width].iter().copied()).collect()
        };
        let path = self.channels * self.waypoints;
        ModelSamples {
            waypoints: self.waypoints,
            max_objects: self.max_objects,
            text_dim: self.text_dim,
            channels: self.channels,
            object_features: self.object_features,
            original: rows(&self.original, path),
            reshaped: rows(&self.reshaped, path),
            objects: rows(&self.objects, self.object_features * self.max_objects),
            object_mask: rows(&self.object_mask, self.max_objects),
            text: rows(&self.text, self.text_dim),
            commands: indices.iter().map(|&i| self.commands[i].clone()).collect(),
            labels: indices.iter().map(|&i| self.labels[i].clone()).collect(),
            class: indices.iter().map(|&i| self.class[i]).collect(),
            target: indices.iter().map(|&i| self.target[i]).collect(),
            intensity: indices.iter().map(|&i| self.intensity[i]).collect(),
            bounds: rows(&self.bounds, 4),
        }
    }

    /// Sample `index`'s path in `data` (original or reshaped) as planar points.
    pub fn path(&self, data: &[f32], index: usize) -> Vec<Point2> {
        self.waypoint_values(data, index).map(|p| [p[0] as f64, p[1] as f64]).collect()
    }

    /// Sample `index`'s heights and speed factors in `data` (original or reshaped) per waypoint;
    /// `None` for planar samples.
    pub fn motion(&self, data: &[f32], index: usize) -> Option<Vec<[f64; 2]>> {
        (self.channels == 4)
            .then(|| self.waypoint_values(data, index).map(|p| [p[2] as f64, channel_to_speed(p[3] as f64)]).collect())
    }

    /// Sample `index`'s waypoints in `data`, each its channels.
    fn waypoint_values<'a>(&self, data: &'a [f32], index: usize) -> std::slice::ChunksExact<'a, f32> {
        let row = self.channels * self.waypoints;
        data[index * row..(index + 1) * row].chunks_exact(self.channels)
    }

    /// Sample `index`'s real objects' heights (zeros for a planar model's samples, which have none).
    pub fn sample_object_heights(&self, index: usize) -> Vec<f64> {
        let width = self.object_features * self.max_objects;
        self.objects[index * width..(index + 1) * width]
            .chunks_exact(self.object_features)
            .zip(&self.object_mask[index * self.max_objects..(index + 1) * self.max_objects])
            .filter(|(_, keep)| **keep > 0.5)
            .map(|(o, _)| o.get(3).map_or(0.0, |&h| h as f64))
            .collect()
    }

    /// Sample `index`'s real objects as (x, y, radius).
    pub fn sample_objects(&self, index: usize) -> Vec<[f64; 3]> {
        let width = self.object_features * self.max_objects;
        self.objects[index * width..(index + 1) * width]
            .chunks_exact(self.object_features)
            .zip(&self.object_mask[index * self.max_objects..(index + 1) * self.max_objects])
            .filter(|(_, keep)| **keep > 0.5)
            .map(|(o, _)| [o[0] as f64, o[1] as f64, o[2] as f64])
            .collect()
    }

    /// All samples as one model input and the target paths.
    pub fn to_tensors(&self, device: &Device) -> Result<(ModelInput, Tensor), ModelError> {
        let n = self.len();
        let build = || -> candle_core::Result<(ModelInput, Tensor)> {
            Ok((
                ModelInput {
                    original: Tensor::from_slice(&self.original, (n, self.waypoints, self.channels), device)?,
                    objects: Tensor::from_slice(&self.objects, (n, self.max_objects, self.object_features), device)?,
                    object_mask: Tensor::from_slice(&self.object_mask, (n, self.max_objects), device)?,
                    text: Tensor::from_slice(&self.text, (n, self.text_dim), device)?,
                },
                Tensor::from_slice(&self.reshaped, (n, self.waypoints, self.channels), device)?,
            ))
        };
        build().map_err(ModelError::tensor("building a batch"))
    }
}

/// Split `split` of the dataset in `dataset_dir` (a stored split, or the fresh-phrasing split
/// derived from one: [`SplitSource`]) in the model's layout, its text features read from (or
/// computed once into) `dataset_dir/text-features/<stem>.safetensors` ([`SplitSource::cache_stem`]).
pub fn load_split(
    dataset: &Dataset,
    dataset_dir: &Path,
    split: impl Into<SplitSource>,
    encoder: Arc<dyn TextEncoder>,
    config: &ModelConfig,
) -> Result<ModelSamples, ModelError> {
    let split = split.into();
    let data = split.data(dataset);
    let dir = dataset_dir.join("text-features");
    std::fs::create_dir_all(&dir).map_err(ModelError::checkpoint(&dir))?;
    let path = dir.join(format!("{}.safetensors", split.cache_stem(&data)));
    let text = cached_text_features(&path, encoder, &data, config.max_objects)?;
    ModelSamples::from_split(&data, text, config)
}
