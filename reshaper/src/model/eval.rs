//! Evaluation: the paper's table (naive / FCN / transformer MSE, teacher forced and generated,
//! in the centred model frame) plus what the paper lacked, per command class: semantic success,
//! start and goal error, collisions, smoothness and deviation.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::intent::IntentProbe;
use super::motion_probe::MotionProbe;
use super::samples::ModelSamples;
use super::target_gate::TargetGate;
use super::train::{generate_all, mean_squared, teacher_forced_losses};
use super::{ModelError, ReshapeModel};
use crate::data::world_scene;
use crate::data::{
    Bounds, Channel, CommandClass, PlanarObject, PlanarScene, centroid, min_clearance_to, resample_polyline,
};
use crate::follow::FollowScene;
use crate::follow::motion::{ModelChannels, MotionCommand, follow_motion, planar_fractions};
use crate::frame::{FrameScale, METRES_PER_MODEL_UNIT, Point2, speed_to_channel};
use crate::motion::motion_effect;
use crate::motion::values_at_lengths;
#[cfg(doc)]
use crate::motion::{HEIGHT_EFFECT_M, SPEED_EFFECT};

/// Default semantic margin, model units (5 mm on a 1 m table). The generator guarantees 0.01
/// at its 20 waypoints; at the model's 10 waypoints the reference paths themselves reach 0.01
/// only about 94% of the time, so half of it is the stated margin (0.01 is reported as well).
pub const DEFAULT_MARGIN: f64 = 0.005;

/// Path measures averaged over a set of samples.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PathMetrics {
    /// Samples measured.
    pub samples: usize,
    /// MSE to the reference (CHOMP) path, model units².
    pub mse: f64,
    /// Fraction whose change obeys the command by the margin: the clearance to the target
    /// falls (closer) or rises (further) by at least the margin, or the centroid moves at least
    /// the margin along the direction.
    pub semantic_success: f64,
    /// Mean distance of the first waypoint from the original start.
    pub start_error: f64,
    /// Mean distance of the last waypoint from the original goal.
    pub goal_error: f64,
    /// Largest distance of the last waypoint from the original goal.
    pub goal_error_max: f64,
    /// Fraction of paths with a point (waypoints and 4 points per segment) inside an object.
    pub collision_rate: f64,
    /// Mean squared second difference of the waypoints (lower is smoother).
    pub roughness: f64,
    /// Mean over paths of the largest waypoint displacement from the original.
    pub max_deviation: f64,
}

/// One row of the table: a model (or the naive copy, or the reference) on one split.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelRow {
    /// "naive", "fcn", "transformer" or "reference (CHOMP)".
    pub name: String,
    /// Trainable parameters (none for naive and reference).
    pub parameters: Option<usize>,
    /// MSE with the true previous waypoints fed in (equal to generation for non-autoregressive
    /// models), model units².
    pub teacher_forced_mse: f64,
    /// MSE of free-running generation, model units².
    pub generation_mse: f64,
    /// `generation_mse` over the naive copy's.
    pub ratio_to_naive: f64,
    /// Generation MSE of each channel (a planar model's rows have only the plane's).
    pub channels: ChannelMse,
    /// Measures over all samples of the split.
    pub overall: PathMetrics,
    /// Measures per command class.
    pub per_class: BTreeMap<String, PathMetrics>,
}

/// Generation MSE per channel, model units² (the speed channel is
/// [`speed_to_channel`](crate::frame::speed_to_channel)'s).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ChannelMse {
    /// x and y.
    pub plane: f64,
    /// The height (motion models only).
    pub height: Option<f64>,
    /// The speed channel (motion models only).
    pub speed: Option<f64>,
}

impl ChannelMse {
    /// The MSE of each channel of `paths` against `reference` (both flat, `channels` values per
    /// waypoint).
    fn of(paths: &[f32], reference: &[f32], channels: usize) -> ChannelMse {
        let channel = |range: std::ops::Range<usize>| {
            let pick = |data: &[f32]| -> Vec<f32> {
                data.chunks_exact(channels).flat_map(|p| p[range.clone()].to_vec()).collect()
            };
            mean_squared(&pick(paths), &pick(reference))
        };
        let motion = channels == 4;
        ChannelMse { plane: channel(0..2), height: motion.then(|| channel(2..3)), speed: motion.then(|| channel(3..4)) }
    }
}

/// The table of one split.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SplitReport {
    /// The split's name.
    pub split: String,
    /// Samples evaluated.
    pub samples: usize,
    /// The semantic margin used, model units.
    pub margin: f64,
    /// Rows: reference, naive, then each model.
    pub rows: Vec<ModelRow>,
}

/// A model to put in the table.
pub struct EvalModel<'a> {
    /// Its row name.
    pub name: &'a str,
    /// The network.
    pub model: &'a ReshapeModel,
    /// Its parameter count.
    pub parameters: usize,
    /// Its intent probe, for checkpoints in the metric frame that have one: the table then
    /// also has a row "<name> + follow" for its paths after [`crate::follow`], as the
    /// `Reshaper` gives them.
    pub intent: Option<&'a IntentProbe>,
    /// Its motion probe: a command it reads as a height or speed one keeps the plane in the
    /// "+ follow" row and has its heights or speeds from [`crate::follow::motion`], as the
    /// `Reshaper`'s height and speed branch gives them.
    pub motion: Option<&'a MotionProbe>,
    /// Its target gate: whether a height or speed command is about an object (the `Reshaper`
    /// also reads the words, which the samples here do not keep).
    pub gate: Option<&'a TargetGate>,
}

/// Evaluates `models` on `samples` (one split) next to the naive copy and the reference paths.
pub fn evaluate_split(
    split: &str,
    samples: &ModelSamples,
    models: &[EvalModel<'_>],
    margin: f64,
) -> Result<SplitReport, ModelError> {
    if samples.is_empty() {
        return Err(ModelError::EmptySplit { split: split.into() });
    }
    let naive_mse = mean_squared(&samples.original, &samples.reshaped);
    let mut rows = vec![
        row("reference (CHOMP)", None, 0.0, &samples.reshaped, samples, naive_mse, margin),
        row("naive", None, naive_mse, &samples.original, samples, naive_mse, margin),
    ];
    for entry in models {
        let (_, teacher_forced_mse) = teacher_forced_losses(entry.model, samples, 1.0)?;
        let generated = generate_all(entry.model, samples)?;
        rows.push(row(entry.name, Some(entry.parameters), teacher_forced_mse, &generated, samples, naive_mse, margin));
        if let Some(probe) = entry.intent {
            let followed = followed_paths(&generated, samples, probe, (entry.motion, entry.gate));
            let name = format!("{} + follow", entry.name);
            rows.push(row(&name, Some(entry.parameters), teacher_forced_mse, &followed, samples, naive_mse, margin));
        }
    }
    Ok(SplitReport { split: split.into(), samples: samples.len(), margin, rows })
}

/// `generated` (every sample's model path) after the follow step, as the `Reshaper` applies it
/// in the metric frame: the probe reads each command, the target is the most similar label, and
/// the completed path is resampled to the model's waypoints.
fn followed_paths(
    generated: &[f32],
    samples: &ModelSamples,
    probe: &IntentProbe,
    (motion_probe, gate): (Option<&MotionProbe>, Option<&TargetGate>),
) -> Vec<f32> {
    let embedding_dim = samples.text_dim - samples.max_objects;
    let mut paths = Vec::with_capacity(generated.len());
    for i in 0..samples.len() {
        let text = &samples.text[i * samples.text_dim..(i + 1) * samples.text_dim];
        let objects = sample_planar_objects(samples, i);
        let similarities = &text[embedding_dim..embedding_dim + objects.len()];
        let target = (0..objects.len()).max_by(|&a, &b| similarities[a].total_cmp(&similarities[b]));
        let original = samples.path(&samples.original, i);
        let model = samples.path(generated, i);
        let b = &samples.bounds[4 * i..4 * i + 4];
        let planar = PlanarScene {
            objects,
            bounds: Bounds { min: [b[0] as f64, b[1] as f64], max: [b[2] as f64, b[3] as f64] },
            start: original[0],
            goal: original[original.len() - 1],
        };
        let follow = FollowScene::in_model_frame(planar, FrameScale::Metric, METRES_PER_MODEL_UNIT);
        let embedding = &text[..embedding_dim];
        let labels: Vec<&str> = samples.labels[i].iter().map(String::as_str).collect();
        let motion_intent = motion_probe.and_then(|p| p.read_command(embedding, &samples.commands[i], &labels));
        if let Some(intent) = motion_intent.filter(|_| samples.channels == 4) {
            let names_object = gate.is_none_or(|g| g.names_object(embedding) >= 0.5);
            let command = MotionCommand {
                class: intent.class,
                intensity: intent.intensity,
                target: target.filter(|_| names_object),
            };
            paths.extend(followed_motion(samples, generated, i, command));
            continue;
        }
        let path = if motion_intent.is_some() {
            model
        } else {
            follow
                .follow(&original, &model, probe.read_command(embedding, &samples.commands[i]), target)
                .and_then(|(_, replacement)| replacement)
                .map_or(model, |path| resample_polyline(&path, samples.waypoints))
        };
        let motion = samples.motion(generated, i).unwrap_or_default();
        let (motion, shown) = if motion.is_empty() { (vec![[0.0; 2]; path.len()], 2) } else { (motion, 4) };
        paths.extend(path.iter().zip(&motion).flat_map(|(p, [z, speed])| {
            [p[0] as f32, p[1] as f32, *z as f32, speed_to_channel(*speed) as f32].into_iter().take(shown)
        }));
    }
    paths
}

/// Sample `index` of a motion model's `samples` after [`follow_motion`] of `command`, the model
/// having written `generated`: its plane kept, its heights and speeds at the model's waypoints,
/// flat.
fn followed_motion(samples: &ModelSamples, generated: &[f32], index: usize, command: MotionCommand) -> Vec<f32> {
    let m = METRES_PER_MODEL_UNIT;
    let row = samples.channels * samples.waypoints;
    let original = samples.path(&samples.original, index);
    let motion = samples.motion(&samples.original, index).unwrap_or_default();
    let path: Vec<[f64; 3]> = original.iter().zip(&motion).map(|(p, [z, _])| [p[0], p[1], *z]).collect();
    let b = &samples.bounds[4 * index..4 * index + 4];
    let bounds = Bounds { min: [b[0] as f64, b[1] as f64], max: [b[2] as f64, b[3] as f64] };
    let scene =
        world_scene(&sample_planar_objects(samples, index), &samples.sample_object_heights(index), bounds, &path);
    let trajectory = scene.trajectory().expect("a sample's scene has its path").clone();
    let speeds: Vec<f64> = motion.iter().map(|[_, s]| *s).collect();
    let model = ModelChannels {
        input: samples.original[index * row..(index + 1) * row].to_vec(),
        output: generated[index * row..(index + 1) * row].to_vec(),
        model_per_metre: 1.0 / m,
    };
    let (dense, dense_speeds, _) = follow_motion(&scene, &trajectory, &speeds, command, Some(&model));
    let along = planar_fractions(&dense);
    let heights: Vec<f64> = dense.waypoints().iter().map(|p| p[2] / m).collect();
    let last = (samples.waypoints.max(2) - 1) as f64;
    let at: Vec<f64> = (0..samples.waypoints).map(|k| k as f64 / last).collect();
    let (heights, speeds) = (values_at_lengths(&along, &heights, &at), values_at_lengths(&along, &dense_speeds, &at));
    original
        .iter()
        .zip(heights.iter().zip(&speeds))
        .flat_map(|(p, (z, s))| [p[0] as f32, p[1] as f32, *z as f32, speed_to_channel(*s) as f32])
        .collect()
}

/// Sample `index`'s real objects as planar discs.
fn sample_planar_objects(samples: &ModelSamples, index: usize) -> Vec<PlanarObject> {
    samples
        .sample_objects(index)
        .iter()
        .map(|o| PlanarObject { label: String::new(), centre: [o[0], o[1]], radius: o[2] })
        .collect()
}

fn row(
    name: &str,
    parameters: Option<usize>,
    teacher_forced_mse: f64,
    paths: &[f32],
    samples: &ModelSamples,
    naive_mse: f64,
    margin: f64,
) -> ModelRow {
    let generation_mse = mean_squared(paths, &samples.reshaped);
    let all: Vec<usize> = (0..samples.len()).collect();
    let mut per_class = BTreeMap::new();
    for class in CommandClass::ALL {
        let indices: Vec<usize> = all.iter().copied().filter(|&i| samples.class[i] == class).collect();
        if !indices.is_empty() {
            per_class.insert(class.name().to_string(), metrics(paths, samples, &indices, margin));
        }
    }
    ModelRow {
        name: name.into(),
        parameters,
        teacher_forced_mse: if name == "naive" {
            naive_mse
        } else if parameters.is_some() {
            teacher_forced_mse
        } else {
            generation_mse
        },
        generation_mse,
        ratio_to_naive: generation_mse / naive_mse.max(f64::MIN_POSITIVE),
        channels: ChannelMse::of(paths, &samples.reshaped, samples.channels),
        overall: metrics(paths, samples, &all, margin),
        per_class,
    }
}

/// Whether the change from `original` to `path` obeys a command of `class` by `margin`.
pub fn obeys(
    class: CommandClass,
    target: Option<&PlanarObject>,
    original: &[Point2],
    path: &[Point2],
    margin: f64,
) -> bool {
    match (class.direction(), target) {
        (Some(direction), _) => {
            let (before, after) = (centroid(original), centroid(path));
            (after[0] - before[0]) * direction[0] + (after[1] - before[1]) * direction[1] >= margin
        }
        (None, Some(target)) => {
            let change = min_clearance_to(path, target) - min_clearance_to(original, target);
            if class == CommandClass::Closer { change <= -margin } else { change >= margin }
        }
        (None, None) => false,
    }
}

/// Whether the heights and speeds of `path` (per waypoint) do a height or speed command of
/// `class` against the original's by [`HEIGHT_EFFECT_M`] or [`SPEED_EFFECT`] at some waypoint;
/// never for a planar model's paths, which have none.
fn obeys_motion(class: CommandClass, original: Option<Vec<[f64; 2]>>, path: Option<Vec<[f64; 2]>>) -> bool {
    let (Some(original), Some(path)) = (original, path) else { return false };
    // Heights in metres, speeds as factors.
    let scale = [METRES_PER_MODEL_UNIT, 1.0];
    let column = |values: &[[f64; 2]], k: usize| values.iter().map(|v| v[k] * scale[k]).collect::<Vec<_>>();
    let effect =
        motion_effect(class, (&column(&original, 0), &column(&original, 1)), (&column(&path, 0), &column(&path, 1)));
    effect.is_some_and(|e| e >= 1.0)
}

/// Whether a point of `path` (its waypoints and 4 points along each segment) is inside an object.
pub fn collides(path: &[Point2], objects: &[PlanarObject]) -> bool {
    path.windows(2).any(|w| {
        (0..5).any(|k| {
            let t = k as f64 / 5.0;
            let p = [w[0][0] + t * (w[1][0] - w[0][0]), w[0][1] + t * (w[1][1] - w[0][1])];
            objects.iter().any(|o| o.signed_distance(&p) < 0.0)
        })
    }) || path.last().is_some_and(|p| objects.iter().any(|o| o.signed_distance(p) < 0.0))
}

fn metrics(paths: &[f32], samples: &ModelSamples, indices: &[usize], margin: f64) -> PathMetrics {
    let mut m = PathMetrics { samples: indices.len(), ..PathMetrics::default() };
    let row = samples.channels * samples.waypoints;
    for &i in indices {
        let path = samples.path(paths, i);
        let original = samples.path(&samples.original, i);
        let objects = sample_planar_objects(samples, i);
        m.mse += mean_squared(&paths[i * row..(i + 1) * row], &samples.reshaped[i * row..(i + 1) * row]);
        let target = samples.target[i].and_then(|t| objects.get(t));
        let obeyed = match samples.class[i].channel() {
            Channel::Plane => obeys(samples.class[i], target, &original, &path, margin),
            _ => obeys_motion(samples.class[i], samples.motion(&samples.original, i), samples.motion(paths, i)),
        };
        if obeyed {
            m.semantic_success += 1.0;
        }
        let distance = |a: &Point2, b: &Point2| (a[0] - b[0]).hypot(a[1] - b[1]);
        let (first, last) = (path.len() - 1, original.len() - 1);
        m.start_error += distance(&path[0], &original[0]);
        let goal = distance(&path[first], &original[last]);
        m.goal_error += goal;
        m.goal_error_max = m.goal_error_max.max(goal);
        if collides(&path, &objects) {
            m.collision_rate += 1.0;
        }
        m.roughness += path
            .windows(3)
            .map(|w| (w[2][0] - 2.0 * w[1][0] + w[0][0]).powi(2) + (w[2][1] - 2.0 * w[1][1] + w[0][1]).powi(2))
            .sum::<f64>()
            / (path.len().saturating_sub(2)).max(1) as f64;
        m.max_deviation += path.iter().zip(&original).map(|(p, o)| distance(p, o)).fold(0.0, f64::max);
    }
    let n = indices.len().max(1) as f64;
    for value in [
        &mut m.mse,
        &mut m.semantic_success,
        &mut m.start_error,
        &mut m.goal_error,
        &mut m.collision_rate,
        &mut m.roughness,
        &mut m.max_deviation,
    ] {
        *value /= n;
    }
    m
}
