//! The dataset: splits of padded arrays plus per-sample text and metadata, on disk and back.

use std::collections::BTreeMap;
use std::path::Path;

use candle_core::{DType, Device, Tensor};
use serde::{Deserialize, Serialize};

use super::DataError;
use super::generate::{Generator, GeneratorConfig, Rejections, Sample, SceneSamples, StageTimes, effect};
use super::geometry::{Bounds, PlanarObject};
use super::language::{CommandClass, Intensity, LabelGenerator, TemplateCounts, template_counts};
use super::split::Split;
use crate::frame::{FrameScale, METRES_PER_MODEL_UNIT};

/// The format name written to and checked in every manifest.
pub const FORMAT: &str = "sayshape-synthetic/1";

/// The generator's version: the crate version and the generator algorithm's revision.
pub const GENERATOR_VERSION: &str = concat!("reshaper ", env!("CARGO_PKG_VERSION"), ", data generator 3");

/// The height (m) of the path and of every object in a dataset made before heights were drawn.
const UNDRAWN_HEIGHT_M: f64 = 0.15;

/// One sample's text and metadata: a line of `<split>.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleRecord {
    /// The global scene index (shared by the samples of one scene).
    pub scene: usize,
    /// The command sentence.
    pub text: String,
    /// The command class.
    pub class: CommandClass,
    /// The intensity.
    pub intensity: Intensity,
    /// The intensity's cost weight.
    pub intensity_weight: f64,
    /// The target object's index, for closer / further.
    pub target: Option<usize>,
    /// The target object's label.
    pub target_label: Option<String>,
    /// Every object's label, in object order.
    pub labels: Vec<String>,
    /// The template id.
    pub template: String,
    /// Whether the phrasing is reserved for the novel split.
    pub novel_phrasing: bool,
}

/// One split's samples as flat, row-major arrays (f32, model frame) plus records.
#[derive(Debug, Clone, PartialEq)]
pub struct SplitData {
    /// Waypoints per path, `N`.
    pub waypoints: usize,
    /// Padded object slots per sample.
    pub max_objects: usize,
    /// Original paths, (n, N, 2).
    pub original: Vec<f32>,
    /// Reshaped paths, (n, N, 2).
    pub reshaped: Vec<f32>,
    /// Objects (x, y, radius), (n, max_objects, 3); padding slots are zero.
    pub objects: Vec<f32>,
    /// Objects per sample, (n).
    pub object_count: Vec<u32>,
    /// The original's height (model units above the table) and speed factor, (n, N, 2).
    pub original_motion: Vec<f32>,
    /// The reshaped path's height and speed factor, (n, N, 2).
    pub reshaped_motion: Vec<f32>,
    /// Each object's height above the table (model units), (n, max_objects); padding is zero.
    pub object_heights: Vec<f32>,
    /// The table (where paths may go) per sample, (n, 4) = min x, min y, max x, max y.
    pub bounds: Vec<f32>,
    /// Target object index, -1 for direction commands, (n).
    pub target: Vec<i64>,
    /// Command class index ([`CommandClass::index`]), (n).
    pub class: Vec<u32>,
    /// Intensity weight, (n).
    pub intensity: Vec<f32>,
    /// Texts and metadata, one per sample.
    pub records: Vec<SampleRecord>,
}

/// The arrays of one split as candle tensors on a device.
#[derive(Debug, Clone)]
pub struct SplitTensors {
    /// (n, N, 2) f32.
    pub original: Tensor,
    /// (n, N, 2) f32.
    pub reshaped: Tensor,
    /// (n, max_objects, 3) f32.
    pub objects: Tensor,
    /// (n, max_objects) f32: 1 for a real object, 0 for padding.
    pub object_mask: Tensor,
    /// (n) u32.
    pub object_count: Tensor,
    /// (n, N, 2) f32: height and speed factor.
    pub original_motion: Tensor,
    /// (n, N, 2) f32: height and speed factor.
    pub reshaped_motion: Tensor,
    /// (n, max_objects) f32.
    pub object_heights: Tensor,
    /// (n, 4) f32: min x, min y, max x, max y of the table.
    pub bounds: Tensor,
    /// (n) i64.
    pub target: Tensor,
    /// (n) u32.
    pub class: Tensor,
    /// (n) f32.
    pub intensity: Tensor,
}

impl SplitData {
    fn empty(waypoints: usize, max_objects: usize) -> SplitData {
        SplitData {
            waypoints,
            max_objects,
            original: Vec::new(),
            reshaped: Vec::new(),
            objects: Vec::new(),
            object_count: Vec::new(),
            original_motion: Vec::new(),
            reshaped_motion: Vec::new(),
            object_heights: Vec::new(),
            bounds: Vec::new(),
            target: Vec::new(),
            class: Vec::new(),
            intensity: Vec::new(),
            records: Vec::new(),
        }
    }

    fn push(&mut self, sample: &Sample) {
        let flat = |path: &[[f64; 2]]| path.iter().flat_map(|p| [p[0] as f32, p[1] as f32]).collect::<Vec<_>>();
        self.original.extend(flat(&sample.original));
        self.reshaped.extend(flat(&sample.reshaped));
        for slot in 0..self.max_objects {
            match sample.objects.get(slot) {
                Some(o) => self.objects.extend([o.centre[0] as f32, o.centre[1] as f32, o.radius as f32]),
                None => self.objects.extend([0.0; 3]),
            }
        }
        self.object_count.push(sample.objects.len() as u32);
        self.original_motion.extend(flat(&sample.original_motion));
        self.reshaped_motion.extend(flat(&sample.reshaped_motion));
        self.object_heights
            .extend((0..self.max_objects).map(|slot| sample.object_heights.get(slot).map_or(0.0, |&h| h as f32)));
        let b = &sample.bounds;
        self.bounds.extend([b.min[0], b.min[1], b.max[0], b.max[1]].map(|v| v as f32));
        self.target.push(sample.target.map_or(-1, |t| t as i64));
        self.class.push(sample.class.index());
        self.intensity.push(sample.intensity.weight() as f32);
        self.records.push(SampleRecord {
            scene: sample.scene,
            text: sample.phrase.text.clone(),
            class: sample.class,
            intensity: sample.intensity,
            intensity_weight: sample.intensity.weight(),
            target: sample.target,
            target_label: sample.target.map(|t| sample.objects[t].label.clone()),
            labels: sample.objects.iter().map(|o| o.label.clone()).collect(),
            template: sample.phrase.template.clone(),
            novel_phrasing: sample.phrase.novel_phrasing,
        });
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// Whether the split has no samples.
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// Sample `index`'s original path as `[x, y]` points.
    pub fn original_path(&self, index: usize) -> Vec<[f64; 2]> {
        self.path(&self.original, index)
    }

    /// Sample `index`'s reshaped path as `[x, y]` points.
    pub fn reshaped_path(&self, index: usize) -> Vec<[f64; 2]> {
        self.path(&self.reshaped, index)
    }

    /// Sample `index`'s original `[height, speed factor]` per waypoint.
    pub fn original_motion(&self, index: usize) -> Vec<[f64; 2]> {
        self.path(&self.original_motion, index)
    }

    /// Sample `index`'s reshaped `[height, speed factor]` per waypoint.
    pub fn reshaped_motion(&self, index: usize) -> Vec<[f64; 2]> {
        self.path(&self.reshaped_motion, index)
    }

    /// Sample `index`'s real objects' heights.
    pub fn sample_object_heights(&self, index: usize) -> Vec<f64> {
        let row = &self.object_heights[index * self.max_objects..(index + 1) * self.max_objects];
        row.iter().take(self.object_count[index] as usize).map(|&h| h as f64).collect()
    }

    fn path(&self, data: &[f32], index: usize) -> Vec<[f64; 2]> {
        let row = 2 * self.waypoints;
        data[index * row..(index + 1) * row].chunks_exact(2).map(|p| [p[0] as f64, p[1] as f64]).collect()
    }

    /// Sample `index`'s real objects as `(x, y, radius)`.
    pub fn sample_objects(&self, index: usize) -> Vec<[f64; 3]> {
        let row = 3 * self.max_objects;
        self.objects[index * row..(index + 1) * row]
            .chunks_exact(3)
            .take(self.object_count[index] as usize)
            .map(|o| [o[0] as f64, o[1] as f64, o[2] as f64])
            .collect()
    }

    /// Sample `index`'s table bounds.
    pub fn sample_bounds(&self, index: usize) -> Bounds {
        let b = &self.bounds[4 * index..4 * index + 4];
        Bounds { min: [b[0] as f64, b[1] as f64], max: [b[2] as f64, b[3] as f64] }
    }

    /// Sample `index`'s objects as planar discs with their labels.
    pub fn sample_planar_objects(&self, index: usize) -> Vec<PlanarObject> {
        self.sample_objects(index)
            .into_iter()
            .enumerate()
            .map(|(slot, [x, y, radius])| PlanarObject {
                label: self.records[index].labels.get(slot).cloned().unwrap_or_default(),
                centre: [x, y],
                radius,
            })
            .collect()
    }

    /// The (n, max_objects) mask: 1 for a real object, 0 for padding.
    pub fn object_mask(&self) -> Vec<f32> {
        self.object_count
            .iter()
            .flat_map(|&count| (0..self.max_objects).map(move |slot| if slot < count as usize { 1.0 } else { 0.0 }))
            .collect()
    }

    /// The arrays as tensors on `device`.
    pub fn tensors(&self, device: &Device) -> candle_core::Result<SplitTensors> {
        let n = self.len();
        Ok(SplitTensors {
            original: Tensor::from_slice(&self.original, (n, self.waypoints, 2), device)?,
            reshaped: Tensor::from_slice(&self.reshaped, (n, self.waypoints, 2), device)?,
            objects: Tensor::from_slice(&self.objects, (n, self.max_objects, 3), device)?,
            object_mask: Tensor::from_vec(self.object_mask(), (n, self.max_objects), device)?,
            object_count: Tensor::from_slice(&self.object_count, n, device)?,
            original_motion: Tensor::from_slice(&self.original_motion, (n, self.waypoints, 2), device)?,
            reshaped_motion: Tensor::from_slice(&self.reshaped_motion, (n, self.waypoints, 2), device)?,
            object_heights: Tensor::from_slice(&self.object_heights, (n, self.max_objects), device)?,
            bounds: Tensor::from_slice(&self.bounds, (n, 4), device)?,
            target: Tensor::from_slice(&self.target, n, device)?,
            class: Tensor::from_slice(&self.class, n, device)?,
            intensity: Tensor::from_slice(&self.intensity, n, device)?,
        })
    }

    /// Samples per command class name.
    pub fn class_counts(&self) -> BTreeMap<String, usize> {
        let mut counts: BTreeMap<String, usize> =
            CommandClass::PLANAR.iter().map(|c| (c.name().to_string(), 0)).collect();
        for record in &self.records {
            *counts.entry(record.class.name().to_string()).or_default() += 1;
        }
        counts
    }
}

/// Counts of one split, in the manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SplitSummary {
    /// Samples.
    pub samples: usize,
    /// Distinct scenes.
    pub scenes: usize,
    /// Samples per command class.
    pub per_class: BTreeMap<String, usize>,
    /// Samples per intensity.
    pub per_intensity: BTreeMap<String, usize>,
    /// Samples whose phrasing is reserved for the novel split.
    pub novel_phrasing: usize,
}

/// `manifest.json`: how the dataset was made and what it holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`FORMAT`].
    pub format: String,
    /// [`GENERATOR_VERSION`] of the generator that wrote it.
    pub generator_version: String,
    /// Every generator parameter, the seed included.
    pub config: GeneratorConfig,
    /// Per split counts.
    pub splits: BTreeMap<Split, SplitSummary>,
    /// Samples per command class over all splits.
    pub per_class: BTreeMap<String, usize>,
    /// Scenes drawn and rejected (the A* path passed near no object, or no command could be
    /// satisfied).
    pub rejected_scenes: usize,
    /// Commands drawn and rejected (not converged, not satisfied by the margin, or unsafe).
    pub rejected_commands: usize,
    /// Why commands were rejected (absent in older manifests).
    #[serde(default)]
    pub rejections: Rejections,
    /// Training object classes.
    pub train_classes: usize,
    /// Novel object classes.
    pub novel_classes: usize,
    /// Every template id and whether it is held out (novel and phrasing splits only).
    pub templates: BTreeMap<String, bool>,
    /// Template counts of the training and held-out grammars (absent in older manifests).
    #[serde(default)]
    pub template_counts: Option<TemplateCounts>,
    /// Mean and median effect (metres) per class and intensity over every split (absent in
    /// older manifests; [`effect_sizes`] computes it for any samples).
    #[serde(default)]
    pub effects: Vec<EffectSize>,
}

/// How far the reshapes of one class at one intensity do what they say, in metres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EffectSize {
    /// The command class.
    pub class: CommandClass,
    /// The intensity.
    pub intensity: Intensity,
    /// Samples measured.
    pub samples: usize,
    /// Mean effect, metres.
    pub mean_m: f64,
    /// Median effect, metres.
    pub median_m: f64,
}

/// Per class × intensity (in [`CommandClass::PLANAR`] × [`Intensity::ALL`] order, empty cells
/// left out), the mean and median effect of the samples of `splits` in metres: how much the
/// smallest clearance to the target (along the path's segments) rises for further or falls for
/// closer, or how far the waypoints' centroid moves along the direction. Model units become
/// metres by [`METRES_PER_MODEL_UNIT`]: exact for the metric frame; for the table frame it is
/// the size on a 0.6 m table.
pub fn effect_sizes<'a>(splits: impl IntoIterator<Item = &'a SplitData>, frame: FrameScale) -> Vec<EffectSize> {
    let metres = match frame {
        FrameScale::Metric | FrameScale::Table => METRES_PER_MODEL_UNIT,
    };
    let mut cells: BTreeMap<(CommandClass, Intensity), Vec<f64>> = BTreeMap::new();
    for data in splits {
        for (i, record) in data.records.iter().enumerate() {
            let objects = data.sample_planar_objects(i);
            let change = effect(&objects, &data.original_path(i), &data.reshaped_path(i), record.class, record.target);
            if let Some(change) = change {
                cells.entry((record.class, record.intensity)).or_default().push(change * metres);
            }
        }
    }
    let mut sizes = Vec::new();
    for class in CommandClass::PLANAR {
        for intensity in Intensity::ALL {
            let Some(values) = cells.get_mut(&(class, intensity)) else {
                continue;
            };
            values.sort_by(f64::total_cmp);
            let n = values.len();
            let median = if n % 2 == 1 { values[n / 2] } else { (values[n / 2 - 1] + values[n / 2]) / 2.0 };
            sizes.push(EffectSize {
                class,
                intensity,
                samples: n,
                mean_m: values.iter().sum::<f64>() / n as f64,
                median_m: median,
            });
        }
    }
    sizes
}

/// A whole dataset in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// How it was made.
    pub manifest: Manifest,
    /// The splits, all four always present (possibly empty).
    pub splits: BTreeMap<Split, SplitData>,
}

impl Dataset {
    /// Generates a dataset; `progress` gets the sample count of every finished scene. Also returns
    /// the time spent per stage.
    pub fn generate(
        config: GeneratorConfig,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<(Dataset, StageTimes), DataError> {
        let generator = Generator::new(config)?;
        let (scenes, times) = generator.generate_all(progress)?;
        Ok((Dataset::assemble(&generator, &scenes), times))
    }

    fn assemble(generator: &Generator, scenes: &[SceneSamples]) -> Dataset {
        let config = *generator.config();
        let mut splits: BTreeMap<Split, SplitData> =
            Split::ALL.iter().map(|&s| (s, SplitData::empty(config.waypoints, config.scene.max_objects))).collect();
        let mut scene_counts: BTreeMap<Split, usize> = BTreeMap::new();
        for scene in scenes {
            *scene_counts.entry(scene.split).or_default() += 1;
            let data = splits.get_mut(&scene.split).expect("every split exists");
            scene.samples.iter().for_each(|sample| data.push(sample));
        }
        let mut per_class: BTreeMap<String, usize> = BTreeMap::new();
        let summaries = splits
            .iter()
            .map(|(&split, data)| {
                let class_counts = data.class_counts();
                for (class, count) in &class_counts {
                    *per_class.entry(class.clone()).or_default() += count;
                }
                let mut per_intensity: BTreeMap<String, usize> =
                    Intensity::ALL.iter().map(|i| (i.name().to_string(), 0)).collect();
                for record in &data.records {
                    *per_intensity.entry(record.intensity.name().to_string()).or_default() += 1;
                }
                let summary = SplitSummary {
                    samples: data.len(),
                    scenes: scene_counts.get(&split).copied().unwrap_or(0),
                    per_class: class_counts,
                    per_intensity,
                    novel_phrasing: data.records.iter().filter(|r| r.novel_phrasing).count(),
                };
                (split, summary)
            })
            .collect();
        let vocabulary = generator.vocabulary();
        let manifest = Manifest {
            format: FORMAT.to_string(),
            generator_version: GENERATOR_VERSION.to_string(),
            config,
            splits: summaries,
            per_class,
            rejected_scenes: scenes.iter().map(|s| s.rejected_scenes).sum(),
            rejected_commands: scenes.iter().map(|s| s.rejected_commands).sum(),
            rejections: scenes.iter().fold(Rejections::default(), |mut total, s| {
                total += s.rejections;
                total
            }),
            train_classes: vocabulary.train_classes.len(),
            novel_classes: vocabulary.novel_classes.len(),
            templates: LabelGenerator.templates().into_iter().map(|(id, novel)| (id.to_string(), novel)).collect(),
            template_counts: Some(template_counts()),
            effects: effect_sizes(splits.values(), config.frame),
        };
        Dataset { manifest, splits }
    }

    /// The split's data.
    pub fn split(&self, split: Split) -> &SplitData {
        &self.splits[&split]
    }

    /// Writes `manifest.json`, `<split>.safetensors` and `<split>.jsonl` into `dir` (created if
    /// needed). The same dataset always gives the same bytes.
    pub fn write(&self, dir: impl AsRef<Path>) -> Result<(), DataError> {
        let dir = dir.as_ref();
        std::fs::create_dir_all(dir).map_err(|e| DataError::io(dir, e))?;
        let manifest = serde_json::to_string_pretty(&self.manifest).expect("a manifest always serialises");
        let path = dir.join("manifest.json");
        std::fs::write(&path, manifest + "\n").map_err(|e| DataError::io(&path, e))?;
        for (split, data) in &self.splits {
            let path = dir.join(format!("{split}.safetensors"));
            let tensors = data.tensors(&Device::Cpu).map_err(|e| DataError::format(&path, e))?;
            let named: std::collections::HashMap<&str, Tensor> = [
                ("original", tensors.original),
                ("reshaped", tensors.reshaped),
                ("objects", tensors.objects),
                ("object_count", tensors.object_count),
                ("original_motion", tensors.original_motion),
                ("reshaped_motion", tensors.reshaped_motion),
                ("object_heights", tensors.object_heights),
                ("bounds", tensors.bounds),
                ("target", tensors.target),
                ("class", tensors.class),
                ("intensity", tensors.intensity),
            ]
            .into_iter()
            .collect();
            candle_core::safetensors::save(&named, &path).map_err(|e| DataError::format(&path, e))?;
            let mut lines = String::new();
            for record in &data.records {
                lines.push_str(&serde_json::to_string(record).expect("a record always serialises"));
                lines.push('\n');
            }
            let path = dir.join(format!("{split}.jsonl"));
            std::fs::write(&path, lines).map_err(|e| DataError::io(&path, e))?;
        }
        Ok(())
    }

    /// Reads a dataset written by [`Dataset::write`], checking the format and every shape.
    pub fn load(dir: impl AsRef<Path>) -> Result<Dataset, DataError> {
        let dir = dir.as_ref();
        let path = dir.join("manifest.json");
        let text = std::fs::read_to_string(&path).map_err(|e| DataError::io(&path, e))?;
        let manifest: Manifest = serde_json::from_str(&text).map_err(|e| DataError::format(&path, e))?;
        if manifest.format != FORMAT {
            return Err(DataError::format(&path, format!("format is {:?}, expected {FORMAT:?}", manifest.format)));
        }
        let (waypoints, max_objects) = (manifest.config.waypoints, manifest.config.scene.max_objects);
        let mut splits = BTreeMap::new();
        for split in Split::ALL {
            if !manifest.splits.contains_key(&split) {
                // A split newer than the dataset (phrasing in a generator-1 dataset): empty.
                splits.insert(split, SplitData::empty(waypoints, max_objects));
                continue;
            }
            let path = dir.join(format!("{split}.jsonl"));
            let text = std::fs::read_to_string(&path).map_err(|e| DataError::io(&path, e))?;
            let records = text
                .lines()
                .enumerate()
                .map(|(line, text)| {
                    serde_json::from_str::<SampleRecord>(text)
                        .map_err(|e| DataError::format(&path, format!("line {}: {e}", line + 1)))
                })
                .collect::<Result<Vec<_>, _>>()?;
            let n = records.len();
            let path = dir.join(format!("{split}.safetensors"));
            let tensors =
                candle_core::safetensors::load(&path, &Device::Cpu).map_err(|e| DataError::format(&path, e))?;
            let array = |name: &str, dtype: DType, shape: &[usize]| -> Result<Tensor, DataError> {
                let tensor = tensors.get(name).ok_or_else(|| DataError::format(&path, format!("no array {name:?}")))?;
                if tensor.dtype() != dtype || tensor.dims() != shape {
                    return Err(DataError::format(
                        &path,
                        format!(
                            "array {name:?} is {:?} {:?}, expected {dtype:?} {shape:?}",
                            tensor.dtype(),
                            tensor.dims()
                        ),
                    ));
                }
                tensor.flatten_all().map_err(|e| DataError::format(&path, e))
            };
            let f32s = |t: Tensor| t.to_vec1::<f32>().map_err(|e| DataError::format(&path, e));
            let u32s = |t: Tensor| t.to_vec1::<u32>().map_err(|e| DataError::format(&path, e));
            let object_count = u32s(array("object_count", DType::U32, &[n])?)?;
            // Generator 2 and before: the path and every object 15 cm high, the default speed.
            let undrawn = (UNDRAWN_HEIGHT_M / METRES_PER_MODEL_UNIT) as f32;
            let motion = |name: &str| match tensors.contains_key(name) {
                true => f32s(array(name, DType::F32, &[n, waypoints, 2])?),
                false => Ok([undrawn, 1.0].repeat(n * waypoints)),
            };
            let object_heights = match tensors.contains_key("object_heights") {
                true => f32s(array("object_heights", DType::F32, &[n, max_objects])?)?,
                false => object_count
                    .iter()
                    .flat_map(|&c| (0..max_objects).map(move |slot| if slot < c as usize { undrawn } else { 0.0 }))
                    .collect(),
            };
            let data = SplitData {
                waypoints,
                max_objects,
                original: f32s(array("original", DType::F32, &[n, waypoints, 2])?)?,
                reshaped: f32s(array("reshaped", DType::F32, &[n, waypoints, 2])?)?,
                objects: f32s(array("objects", DType::F32, &[n, max_objects, 3])?)?,
                object_count,
                original_motion: motion("original_motion")?,
                reshaped_motion: motion("reshaped_motion")?,
                object_heights,
                bounds: if tensors.contains_key("bounds") {
                    f32s(array("bounds", DType::F32, &[n, 4])?)?
                } else {
                    // Generator 1: every table filled the model's unit square.
                    let b = Bounds::MAP;
                    [b.min[0], b.min[1], b.max[0], b.max[1]].map(|v| v as f32).repeat(n)
                },
                target: array("target", DType::I64, &[n])?.to_vec1::<i64>().map_err(|e| DataError::format(&path, e))?,
                class: u32s(array("class", DType::U32, &[n])?)?,
                intensity: f32s(array("intensity", DType::F32, &[n])?)?,
                records,
            };
            if let Some(bad) = data.object_count.iter().position(|&c| c as usize > max_objects) {
                return Err(DataError::format(&path, format!("sample {bad} has more than {max_objects} objects")));
            }
            splits.insert(split, data);
        }
        Ok(Dataset { manifest, splits })
    }
}
