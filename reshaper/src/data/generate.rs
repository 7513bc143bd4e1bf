//! The seeded generator: random scenes, A* originals, CHOMP reshapes, command sentences.
//!
//! Scene `i` draws everything from ChaCha8 seeded with the dataset seed on stream `i`, so the
//! dataset does not depend on the number of threads. A scene is redrawn until its A* path passes
//! within `near_distance` of an object; a command is redrawn until its reshaped path satisfies it
//! by `effect_margin` (see [`GeneratorConfig::effect_margin`]) and keeps every waypoint outside
//! every object and inside the map.

use std::time::{Duration, Instant};

use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::DataError;
use super::astar::GridPlanner;
use super::chomp::{Chomp, ChompParams, SemanticGoal};
use super::geometry::{
    Bounds, PlanarObject, PlanarScene, centroid, distance2, mean_displacement, min_dense_clearance_to,
    resample_polyline,
};
use super::language::{CommandClass, Intensity, LabelGenerator, Phrase, Phrasing};
use super::motion_samples::{MotionProfile, draw_profile, motion_sample};
use super::split::{Split, SplitFractions};
use super::vocabulary::Vocabulary;
use crate::frame::{FrameScale, METRES_PER_MODEL_UNIT, Point2};
use crate::scene::CLEARANCE_MARGIN_M;

/// Attempts at drawing an acceptable scene before giving up.
const SCENE_ATTEMPTS: usize = 500;
/// Attempts at drawing a satisfiable command in an accepted scene before redrawing the scene.
const COMMAND_ATTEMPTS: usize = 30;
/// Attempts at placing one object before the scene is redrawn.
const PLACEMENT_ATTEMPTS: usize = 100;
/// Direction commands nearly along the start-to-goal line (|cos| above this) are not drawn.
const MAX_DIRECTION_ALIGNMENT: f64 = 0.8;

/// Model units per metre in the metric frame.
const MODEL_PER_METRE: f64 = 1.0 / METRES_PER_MODEL_UNIT;

/// How random scenes are drawn (model units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SceneParams {
    /// Fewest objects per scene.
    pub min_objects: usize,
    /// Most objects per scene (also the padded size of the dataset's object arrays).
    pub max_objects: usize,
    /// Smallest object radius.
    pub min_radius: f64,
    /// Largest object radius.
    pub max_radius: f64,
    /// Smallest gap between two objects' edges.
    pub min_gap: f64,
    /// Smallest gap between an object's edge and the start or goal.
    pub endpoint_clearance: f64,
    /// Start and goal lie on opposite sides of the table, this far inside its edges.
    #[serde(default = "default_endpoint_inset")]
    pub endpoint_inset: f64,
    /// The A* path must pass this close to at least one object's edge.
    pub near_distance: f64,
    /// The table's side is drawn uniformly from this range, independently along x and y (equal
    /// ends: every table is that size; the table frame's tables are all 1 × 1).
    #[serde(default = "default_table_side")]
    pub table_side: [f64; 2],
}

fn default_endpoint_inset() -> f64 {
    0.08
}

fn default_table_side() -> [f64; 2] {
    [1.0, 1.0]
}

impl Default for SceneParams {
    /// The metric frame's scenes.
    fn default() -> Self {
        SceneParams::metric()
    }
}

impl SceneParams {
    /// The table frame's scenes (generator 1): the table fills the unit square, radii 0.05–0.1.
    pub fn table() -> SceneParams {
        SceneParams {
            min_objects: 2,
            max_objects: 6,
            min_radius: 0.05,
            max_radius: 0.10,
            min_gap: 0.02,
            endpoint_clearance: 0.08,
            endpoint_inset: 0.08,
            near_distance: 0.08,
            table_side: [1.0, 1.0],
        }
    }

    /// The metric frame's scenes (one model unit is 0.6 m): tables 0.4–1.2 m a side, radii
    /// 2–8 cm, gaps of 2 cm, start and goal 4 cm inside the edge and 6 cm clear of every object,
    /// the A* path within 5 cm of an object.
    pub fn metric() -> SceneParams {
        SceneParams {
            min_objects: 2,
            max_objects: 6,
            min_radius: 0.02 * MODEL_PER_METRE,
            max_radius: 0.08 * MODEL_PER_METRE,
            min_gap: 0.02 * MODEL_PER_METRE,
            endpoint_clearance: 0.06 * MODEL_PER_METRE,
            endpoint_inset: 0.04 * MODEL_PER_METRE,
            near_distance: 0.05 * MODEL_PER_METRE,
            table_side: [0.4 * MODEL_PER_METRE, 1.2 * MODEL_PER_METRE],
        }
    }
}

/// Every parameter of a dataset; stored in its manifest.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GeneratorConfig {
    /// Planar samples (closer, further, directions) in all splits together.
    pub samples: usize,
    /// Height and speed samples in all splits together, on scenes of their own after the planar
    /// ones (0 in datasets made before them; metric frame only).
    #[serde(default)]
    pub motion_samples: usize,
    /// The seed everything is drawn from.
    pub seed: u64,
    /// How scene lengths became model units (manifests written before the metric frame are
    /// table-frame ones).
    #[serde(default)]
    pub frame: FrameScale,
    /// Waypoints per stored path.
    pub waypoints: usize,
    /// Commands drawn per scene (all of one scene land in one split).
    pub samples_per_scene: usize,
    /// Fraction of direction commands; the rest split evenly into closer and further.
    pub direction_share: f64,
    /// A further (closer) sample raises (lowers) the smallest clearance of the path (along its
    /// segments) to its target by at least this; a direction sample moves the waypoints'
    /// centroid at least this far along its direction.
    pub effect_margin: f64,
    /// Every kept reshape (the CHOMP path and the stored waypoints, along their segments) stays
    /// at least this far from every object's edge (model units; 0 only asks it to stay outside).
    #[serde(default)]
    pub safety_clearance: f64,
    /// Random scenes.
    pub scene: SceneParams,
    /// The A* planner.
    pub planner: GridPlanner,
    /// CHOMP.
    pub chomp: ChompParams,
    /// Map-level split fractions.
    pub splits: SplitFractions,
}

impl Default for GeneratorConfig {
    /// The metric frame's generator.
    fn default() -> Self {
        GeneratorConfig::metric()
    }
}

impl GeneratorConfig {
    /// The metric frame (one model unit is [`METRES_PER_MODEL_UNIT`] on every table): every
    /// table its own size, CHOMP's ε = 4 cm, the effect margin 1.5 cm, every kept reshape
    /// [`CLEARANCE_MARGIN_M`] + 3 mm clear of every object.
    pub fn metric() -> GeneratorConfig {
        GeneratorConfig {
            samples: 10_000,
            motion_samples: 0,
            seed: 0,
            frame: FrameScale::Metric,
            waypoints: 20,
            samples_per_scene: 5,
            direction_share: 0.5,
            effect_margin: 0.015 * MODEL_PER_METRE,
            safety_clearance: (CLEARANCE_MARGIN_M + 0.003) * MODEL_PER_METRE,
            scene: SceneParams::metric(),
            planner: GridPlanner {
                resolution: 0.012 * MODEL_PER_METRE,
                margin: 0.045 * MODEL_PER_METRE,
                smoothing_points: 96,
            },
            chomp: ChompParams::metric(),
            splits: SplitFractions::default(),
        }
    }

    /// The table frame of generator 1 (the table fills the unit square).
    pub fn table() -> GeneratorConfig {
        GeneratorConfig {
            frame: FrameScale::Table,
            effect_margin: 0.01,
            safety_clearance: 0.0,
            scene: SceneParams::table(),
            planner: GridPlanner::default(),
            chomp: ChompParams::default(),
            ..GeneratorConfig::metric()
        }
    }

    /// Checks every parameter, naming the first bad one.
    pub fn validate(&self) -> Result<(), DataError> {
        let bad = |name: &'static str, value: f64, expected: &'static str| {
            Err(DataError::BadParameter { name, value, expected })
        };
        let s = &self.scene;
        if self.samples == 0 {
            return bad("samples", 0.0, "at least 1");
        }
        if !(2..=1000).contains(&self.waypoints) {
            return bad("waypoints", self.waypoints as f64, "2 to 1000");
        }
        if self.samples_per_scene == 0 {
            return bad("samples_per_scene", 0.0, "at least 1");
        }
        if !(0.0..=1.0).contains(&self.direction_share) {
            return bad("direction_share", self.direction_share, "0 to 1");
        }
        if !(self.effect_margin >= 0.0 && self.effect_margin < 0.2) {
            return bad("effect_margin", self.effect_margin, "0 <= margin < 0.2");
        }
        if s.min_objects == 0 || s.min_objects > s.max_objects {
            return bad("scene.min_objects", s.min_objects as f64, "1 <= min_objects <= max_objects");
        }
        if s.max_objects > 16 {
            return bad("scene.max_objects", s.max_objects as f64, "at most 16");
        }
        if !(s.min_radius > 0.0 && s.min_radius <= s.max_radius && s.max_radius <= 0.2) {
            return bad("scene.min_radius", s.min_radius, "0 < min_radius <= max_radius <= 0.2");
        }
        for (name, value) in [
            ("scene.min_gap", s.min_gap),
            ("scene.endpoint_clearance", s.endpoint_clearance),
            ("scene.near_distance", s.near_distance),
        ] {
            if !(0.0..0.5).contains(&value) {
                return bad(name, value, "0 <= value < 0.5");
            }
        }
        if !(s.endpoint_inset > 0.0 && s.endpoint_inset < 0.25) {
            return bad("scene.endpoint_inset", s.endpoint_inset, "0 < inset < 0.25");
        }
        if !(s.table_side[0] >= 0.5 && s.table_side[0] <= s.table_side[1] && s.table_side[1] <= 4.0) {
            return bad("scene.table_side", s.table_side[0], "0.5 <= smallest side <= largest side <= 4");
        }
        if self.motion_samples > 0 && self.frame != FrameScale::Metric {
            return bad("motion_samples", self.motion_samples as f64, "0 outside the metric frame");
        }
        if !(0.0..0.5).contains(&self.safety_clearance) {
            return bad("safety_clearance", self.safety_clearance, "0 <= clearance < 0.5");
        }
        self.splits.validate()?;
        self.planner.validate()?;
        Chomp::new(self.chomp)?;
        Ok(())
    }

    /// How many scenes the samples need: the planar ones, then the height and speed ones.
    pub fn scene_count(&self) -> usize {
        self.planar_scene_count() + self.motion_samples.div_ceil(self.samples_per_scene)
    }

    /// How many scenes the planar samples need (scenes `0..` this).
    pub fn planar_scene_count(&self) -> usize {
        self.samples.div_ceil(self.samples_per_scene)
    }

    /// The samples scene `index` holds (the last planar and the last height and speed scene hold
    /// the remainders) and whether they are height and speed samples.
    fn scene_samples(&self, index: usize) -> (usize, bool) {
        let planar = self.planar_scene_count();
        let (index, total, motion) =
            if index < planar { (index, self.samples, false) } else { (index - planar, self.motion_samples, true) };
        (self.samples_per_scene.min(total - index * self.samples_per_scene), motion)
    }
}

/// One labelled sample, in the model frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// The global index of its scene.
    pub scene: usize,
    /// The A* path, `waypoints` points.
    pub original: Vec<Point2>,
    /// The CHOMP reshape of it, `waypoints` points, same ends (the original for a height or
    /// speed command).
    pub reshaped: Vec<Point2>,
    /// The original's height (model units above the table) and speed factor per waypoint.
    pub original_motion: Vec<[f64; 2]>,
    /// The reshaped path's height and speed factor per waypoint (the original's for a planar
    /// command).
    pub reshaped_motion: Vec<[f64; 2]>,
    /// Each object's height above the table, model units.
    pub object_heights: Vec<f64>,
    /// The scene's objects.
    pub objects: Vec<PlanarObject>,
    /// The scene's table (where paths may go).
    pub bounds: Bounds,
    /// What the command asks for.
    pub class: CommandClass,
    /// How strongly.
    pub intensity: Intensity,
    /// The target object's index (closer / further).
    pub target: Option<usize>,
    /// The command sentence.
    pub phrase: Phrase,
}

/// The samples of one scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSamples {
    /// The scene's global index.
    pub scene: usize,
    /// Its split.
    pub split: Split,
    /// Its samples.
    pub samples: Vec<Sample>,
    /// Scenes drawn and rejected before this one was accepted.
    pub rejected_scenes: usize,
    /// Commands drawn and rejected in the accepted scene.
    pub rejected_commands: usize,
    /// Why the accepted scene's commands were rejected.
    pub rejections: Rejections,
}

/// Why commands were rejected.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rejections {
    /// No object was a usable target (closer / further) or every direction ran along the path.
    pub no_target: usize,
    /// CHOMP did not converge.
    pub not_converged: usize,
    /// The neighbouring intensities did not give strictly increasing displacement.
    pub not_ordered: usize,
    /// The effect fell short of the effect margin.
    pub too_small: usize,
    /// The reshape came nearer an object than the safety clearance or left the table.
    pub unsafe_path: usize,
}

impl Rejections {
    fn count(&mut self, reason: Rejection) {
        match reason {
            Rejection::NoTarget => self.no_target += 1,
            Rejection::NotConverged => self.not_converged += 1,
            Rejection::NotOrdered => self.not_ordered += 1,
            Rejection::TooSmall => self.too_small += 1,
            Rejection::Unsafe => self.unsafe_path += 1,
        }
    }
}

impl std::ops::AddAssign for Rejections {
    fn add_assign(&mut self, o: Rejections) {
        self.no_target += o.no_target;
        self.not_converged += o.not_converged;
        self.not_ordered += o.not_ordered;
        self.too_small += o.too_small;
        self.unsafe_path += o.unsafe_path;
    }
}

/// Why one command was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rejection {
    NoTarget,
    NotConverged,
    NotOrdered,
    TooSmall,
    Unsafe,
}

/// Time spent per stage, summed over threads.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    /// Drawing scenes and planning A* paths.
    pub astar: Duration,
    /// CHOMP optimisations and the checks of their result.
    pub chomp: Duration,
    /// Object names and command sentences.
    pub labels: Duration,
}

impl std::ops::AddAssign for StageTimes {
    fn add_assign(&mut self, other: StageTimes) {
        self.astar += other.astar;
        self.chomp += other.chomp;
        self.labels += other.labels;
    }
}

/// The generator for one configuration.
#[derive(Debug, Clone)]
pub struct Generator {
    config: GeneratorConfig,
    chomp: Chomp,
    vocabulary: Vocabulary,
    labels: LabelGenerator,
}

impl Generator {
    /// Validates `config` and prepares CHOMP's metric and the vocabulary.
    pub fn new(config: GeneratorConfig) -> Result<Generator, DataError> {
        config.validate()?;
        Ok(Generator {
            config,
            chomp: Chomp::new(config.chomp)?,
            vocabulary: Vocabulary::imagenet(),
            labels: LabelGenerator,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &GeneratorConfig {
        &self.config
    }

    /// The vocabulary.
    pub fn vocabulary(&self) -> &Vocabulary {
        &self.vocabulary
    }

    /// Every scene's samples, in scene order, on rayon's pool; `progress` gets the sample count of
    /// each finished scene.
    pub fn generate_all(
        &self,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<(Vec<SceneSamples>, StageTimes), DataError> {
        let results: Vec<(SceneSamples, StageTimes)> = (0..self.config.scene_count())
            .into_par_iter()
            .map(|scene| {
                let result = self.scene(scene);
                if let Ok((samples, _)) = &result {
                    progress(samples.samples.len());
                }
                result
            })
            .collect::<Result<_, _>>()?;
        let mut times = StageTimes::default();
        let scenes = results
            .into_iter()
            .map(|(scene, t)| {
                times += t;
                scene
            })
            .collect();
        Ok((scenes, times))
    }

    /// The samples of scene `index` (the last scene holds the remainder).
    pub fn scene(&self, index: usize) -> Result<(SceneSamples, StageTimes), DataError> {
        let config = &self.config;
        let (wanted, motion) = config.scene_samples(index);
        let split = config.splits.split_of(index);
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        rng.set_stream(index as u64);
        let mut times = StageTimes::default();
        let mut rejected_scenes = 0;
        for _ in 0..SCENE_ATTEMPTS {
            let clock = Instant::now();
            let drawn = self.draw_planned_scene(&mut rng);
            times.astar += clock.elapsed();
            let Some((mut scene, dense)) = drawn else {
                rejected_scenes += 1;
                continue;
            };
            let clock = Instant::now();
            let labels = self.vocabulary.draw_labels(&mut rng, scene.objects.len(), split == Split::Novel);
            for (object, label) in scene.objects.iter_mut().zip(labels) {
                object.label = label;
            }
            times.labels += clock.elapsed();
            let original = resample_polyline(&dense, config.waypoints);
            let profile = draw_profile(config.seed, index, &scene, &original);
            let drawn_scene =
                DrawnScene { scene: &scene, dense: &dense, original: &original, split, profile: &profile };
            let mut samples = Vec::with_capacity(wanted);
            let mut rejected_commands = 0;
            let mut rejections = Rejections::default();
            // Each sample's intensity is drawn once and kept while its class is redrawn, so the
            // intensities stay balanced whichever of them are harder to satisfy.
            let mut intensity = *Intensity::ALL.choose(&mut rng).expect("intensities exist");
            while samples.len() < wanted && rejected_commands < COMMAND_ATTEMPTS * wanted {
                let drawn = if motion {
                    motion_sample(&mut rng, &scene, &original, &profile, intensity, split).ok_or(Rejection::TooSmall)
                } else {
                    self.command(&mut rng, &drawn_scene, intensity, &mut times)
                };
                if drawn.is_ok() {
                    intensity = *Intensity::ALL.choose(&mut rng).expect("intensities exist");
                }
                match drawn {
                    Ok(sample) => samples.push(Sample { scene: index, ..sample }),
                    Err(reason) => {
                        rejected_commands += 1;
                        rejections.count(reason);
                    }
                }
            }
            if samples.len() == wanted {
                let scene =
                    SceneSamples { scene: index, split, samples, rejected_scenes, rejected_commands, rejections };
                return Ok((scene, times));
            }
            rejected_scenes += 1;
        }
        Err(DataError::Exhausted { scene: index, attempts: SCENE_ATTEMPTS })
    }

    /// A random scene and its dense A* path, or `None` when it is unusable.
    fn draw_planned_scene(&self, rng: &mut ChaCha8Rng) -> Option<(PlanarScene, Vec<Point2>)> {
        let scene = draw_scene(rng, &self.config.scene)?;
        let dense = self.config.planner.plan(&scene, self.config.chomp.points).ok()?;
        (scene.path_clearance(&dense) <= self.config.scene.near_distance).then_some((scene, dense))
    }

    /// One command at `intensity` in the drawn scene (class and target drawn here), or why the
    /// drawn command cannot be satisfied.
    fn command(
        &self,
        rng: &mut ChaCha8Rng,
        drawn: &DrawnScene<'_>,
        intensity: Intensity,
        times: &mut StageTimes,
    ) -> Result<Sample, Rejection> {
        let DrawnScene { scene, dense, original, split, profile } = *drawn;
        let config = &self.config;
        let clock = Instant::now();
        let class = if rng.random_bool(config.direction_share) {
            // Directions nearly along the start-to-goal line only slide waypoints along the path.
            let (s, g) = (scene.start, scene.goal);
            let length = distance2(&s, &g).max(1e-12);
            let across: Vec<CommandClass> = CommandClass::PLANAR[2..]
                .iter()
                .copied()
                .filter(|c| {
                    let u = c.direction().unwrap_or([0.0, 0.0]);
                    (((g[0] - s[0]) * u[0] + (g[1] - s[1]) * u[1]) / length).abs() <= MAX_DIRECTION_ALIGNMENT
                })
                .collect();
            *across.choose(rng).ok_or(Rejection::NoTarget)?
        } else if rng.random_bool(0.5) {
            CommandClass::Closer
        } else {
            CommandClass::Further
        };
        let target = if class.has_target() {
            let reach = config.chomp.distance_radius * 0.8;
            let floor = if config.safety_clearance > 0.0 {
                config.chomp.closer_stop.max(config.safety_clearance) * 1.5
            } else {
                config.chomp.clearance
            } + config.effect_margin;
            let candidates: Vec<usize> = (0..scene.objects.len())
                .filter(|&i| {
                    let clearance = min_dense_clearance_to(dense, &scene.objects[i]);
                    clearance < reach && (class == CommandClass::Further || clearance > floor)
                })
                .collect();
            Some(*candidates.choose(rng).ok_or(Rejection::NoTarget)?)
        } else {
            None
        };
        let object_name = target.map_or("", |i| scene.objects[i].label.as_str());
        let phrase = match split {
            Split::Phrasing => self.labels.phrase_in(rng, Phrasing::HeldOut, class, intensity, object_name),
            Split::Novel => self.labels.phrase(rng, class, intensity, object_name, true),
            Split::Train | Split::Validation | Split::Test => {
                self.labels.phrase_in(rng, Phrasing::Training, class, intensity, object_name)
            }
        };
        times.labels += clock.elapsed();

        let clock = Instant::now();
        let mut displacements = Vec::with_capacity(3);
        let mut chosen = None;
        for &level in neighbours(intensity) {
            let goal = SemanticGoal { class, target, intensity: level.weight() };
            let outcome = self.chomp.optimise(scene, dense, &goal).map_err(|_| Rejection::NotConverged)?;
            if !outcome.converged {
                times.chomp += clock.elapsed();
                return Err(Rejection::NotConverged);
            }
            displacements.push(mean_displacement(&outcome.path, &outcome.original));
            if level == intensity {
                chosen = Some(outcome);
            }
        }
        let outcome = chosen.ok_or(Rejection::NotConverged)?;
        let reshaped = resample_polyline(&outcome.path, config.waypoints);
        let verdict = if !displacements.windows(2).all(|w| w[0] < w[1]) {
            Err(Rejection::NotOrdered)
        } else if !satisfies(scene, original, &reshaped, class, target, config.effect_margin) {
            Err(Rejection::TooSmall)
        } else if !(safe(scene, &outcome.path, config.safety_clearance)
            && safe(scene, &reshaped, config.safety_clearance))
        {
            Err(Rejection::Unsafe)
        } else {
            Ok(())
        };
        times.chomp += clock.elapsed();
        verdict?;
        let original_motion = profile.original_motion();
        Ok(Sample {
            scene: 0,
            original: original.to_vec(),
            reshaped,
            reshaped_motion: original_motion.clone(),
            original_motion,
            object_heights: profile.object_heights.clone(),
            objects: scene.objects.clone(),
            bounds: scene.bounds,
            class,
            intensity,
            target,
            phrase,
        })
    }
}

/// A scene being filled with commands: what every command drawn in it shares.
#[derive(Clone, Copy)]
struct DrawnScene<'a> {
    /// The scene, objects labelled.
    scene: &'a PlanarScene,
    /// Its dense A* path.
    dense: &'a [Point2],
    /// The dense path resampled to the waypoints of a sample.
    original: &'a [Point2],
    /// The split the scene is in.
    split: Split,
    /// Its heights and the original's height and speed profile.
    profile: &'a MotionProfile,
}

/// The intensities whose reshapes must bracket `intensity`'s: itself and its neighbours.
fn neighbours(intensity: Intensity) -> &'static [Intensity] {
    match intensity {
        Intensity::ABit => &[Intensity::ABit, Intensity::Normal],
        Intensity::Normal => &Intensity::ALL,
        Intensity::Much => &[Intensity::Normal, Intensity::Much],
    }
}

/// Whether the polyline `path` stays inside the scene's bounds and, along its segments, more than
/// `clearance` from every object's edge (outside every object when `clearance` is 0).
pub fn safe(scene: &PlanarScene, path: &[Point2], clearance: f64) -> bool {
    let clear = scene.dense_path_clearance(path);
    (if clearance > 0.0 { clear >= clearance } else { clear > 0.0 }) && path.iter().all(|p| scene.bounds.contains(p))
}

/// How far `reshaped` does what `class` asks of `original` (model units): how much the smallest
/// clearance to the target, along the segments, rises (further) or falls (closer), or how far
/// the waypoints' centroid moves along the direction. `None` for a distance class without a
/// valid target.
pub fn effect(
    objects: &[PlanarObject],
    original: &[Point2],
    reshaped: &[Point2],
    class: CommandClass,
    target: Option<usize>,
) -> Option<f64> {
    match (class, target.and_then(|i| objects.get(i))) {
        (CommandClass::Further, Some(object)) => {
            Some(min_dense_clearance_to(reshaped, object) - min_dense_clearance_to(original, object))
        }
        (CommandClass::Closer, Some(object)) => {
            Some(min_dense_clearance_to(original, object) - min_dense_clearance_to(reshaped, object))
        }
        (CommandClass::Closer | CommandClass::Further, None) => None,
        (direction, _) => {
            let u = direction.direction().unwrap_or([0.0, 0.0]);
            let (before, after) = (centroid(original), centroid(reshaped));
            Some((after[0] - before[0]) * u[0] + (after[1] - before[1]) * u[1])
        }
    }
}

/// Whether `reshaped` does what `class` asks of `original` by at least `margin` ([`effect`]).
pub fn satisfies(
    scene: &PlanarScene,
    original: &[Point2],
    reshaped: &[Point2],
    class: CommandClass,
    target: Option<usize>,
    margin: f64,
) -> bool {
    effect(&scene.objects, original, reshaped, class, target).is_some_and(|e| e >= margin)
}

/// A random scene: a table of its own size (sides drawn from `table_side`, centred), start and
/// goal on opposite sides `endpoint_inset` inside its edges, non-overlapping discs between them;
/// `None` when the discs could not be placed. Labels are left empty.
pub fn draw_scene(rng: &mut impl Rng, params: &SceneParams) -> Option<PlanarScene> {
    let [low, high] = params.table_side;
    let mut side = || {
        if high > low { rng.random_range(low..=high) } else { low }
    };
    let half = [side() / 2.0, side() / 2.0];
    let bounds = Bounds::centred(half[0], half[1]);
    let inset = params.endpoint_inset;
    let along = |rng: &mut dyn rand::RngCore, h: f64| {
        let reach = h - inset - 0.02;
        rng.random_range(-reach..=reach)
    };
    let (u, v) = (along(rng, half[1]), along(rng, half[1]));
    let (a, b) = (along(rng, half[0]), along(rng, half[0]));
    let (ox, oy) = (half[0] - inset, half[1] - inset);
    let (start, goal) = match rng.random_range(0..4) {
        0 => ([-ox, u], [ox, v]),
        1 => ([ox, u], [-ox, v]),
        2 => ([a, -oy], [b, oy]),
        _ => ([a, oy], [b, -oy]),
    };
    let count = rng.random_range(params.min_objects..=params.max_objects);
    let mut objects: Vec<PlanarObject> = Vec::with_capacity(count);
    let limit = [half[0] - params.max_radius - 0.02, half[1] - params.max_radius - 0.02];
    for _ in 0..count {
        let placed = (0..PLACEMENT_ATTEMPTS).find_map(|_| {
            let radius = rng.random_range(params.min_radius..=params.max_radius);
            let centre = [rng.random_range(-limit[0]..=limit[0]), rng.random_range(-limit[1]..=limit[1])];
            let apart = objects.iter().all(|o| distance2(&o.centre, &centre) >= o.radius + radius + params.min_gap);
            let clear_of_ends =
                [start, goal].iter().all(|end| distance2(end, &centre) >= radius + params.endpoint_clearance);
            (apart && clear_of_ends).then(|| PlanarObject { label: String::new(), centre, radius })
        });
        objects.push(placed?);
    }
    Some(PlanarScene { objects, bounds, start, goal })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drawn_scenes_have_apart_objects_and_ends_on_opposite_sides() {
        let params = SceneParams::default();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..200 {
            let Some(scene) = draw_scene(&mut rng, &params) else {
                continue;
            };
            assert!((params.min_objects..=params.max_objects).contains(&scene.objects.len()));
            for (i, a) in scene.objects.iter().enumerate() {
                assert!((params.min_radius..=params.max_radius).contains(&a.radius));
                for b in &scene.objects[i + 1..] {
                    assert!(distance2(&a.centre, &b.centre) >= a.radius + b.radius + params.min_gap);
                }
            }
            let across = (scene.start[0] * scene.goal[0]).min(scene.start[1] * scene.goal[1]);
            assert!(across < -0.05, "{:?} -> {:?}", scene.start, scene.goal);
            let [hx, hy] = scene.bounds.half_extents();
            let sides = params.table_side.map(|s| s / 2.0);
            assert!((sides[0]..=sides[1]).contains(&hx) && (sides[0]..=sides[1]).contains(&hy));
            for end in [scene.start, scene.goal] {
                assert!(scene.bounds.signed_distance(&end) >= params.endpoint_inset - 1e-12);
                assert!(
                    (end[0].abs() - (hx - params.endpoint_inset)).abs() < 1e-12
                        || (end[1].abs() - (hy - params.endpoint_inset)).abs() < 1e-12
                );
            }
            for object in &scene.objects {
                assert!(scene.bounds.signed_distance(&object.centre) > object.radius);
            }
        }
    }

    #[test]
    fn the_metric_defaults_keep_the_safety_margin_and_draw_tables_of_every_size() {
        let config = GeneratorConfig::default();
        assert_eq!(config.frame, FrameScale::Metric);
        let per_metre = 1.0 / METRES_PER_MODEL_UNIT;
        assert!(config.chomp.clearance >= (CLEARANCE_MARGIN_M + 0.01) * per_metre - 1e-12);
        assert!(config.safety_clearance >= (CLEARANCE_MARGIN_M + 0.003) * per_metre - 1e-12);
        assert!(config.effect_margin >= 0.015 * per_metre - 1e-12);
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let sides: Vec<f64> = std::iter::from_fn(|| draw_scene(&mut rng, &config.scene))
            .take(300)
            .flat_map(|s| s.bounds.half_extents())
            .map(|h| 2.0 * h * METRES_PER_MODEL_UNIT)
            .collect();
        let (low, high) = sides.iter().fold((f64::MAX, f64::MIN), |(a, b), &s| (a.min(s), b.max(s)));
        assert!((0.4 - 1e-9..0.45).contains(&low) && high <= 1.2 + 1e-9 && high > 1.15, "{low} {high}");
        let table = GeneratorConfig::table();
        assert_eq!(table.frame, FrameScale::Table);
        let scene = draw_scene(&mut rng, &table.scene).unwrap();
        assert_eq!(scene.bounds, Bounds::MAP);
    }

    #[test]
    fn a_metric_scene_plans_keeps_the_clearance_and_uses_its_own_table() {
        let generator = Generator::new(GeneratorConfig { samples: 25, seed: 3, ..GeneratorConfig::default() }).unwrap();
        let config = generator.config();
        let mut tables = Vec::new();
        for index in 0..config.scene_count() {
            let (scene, _) = generator.scene(index).unwrap();
            for sample in &scene.samples {
                let planar = PlanarScene {
                    objects: sample.objects.clone(),
                    bounds: sample.bounds,
                    start: sample.original[0],
                    goal: sample.original[config.waypoints - 1],
                };
                assert!(safe(&planar, &sample.reshaped, config.safety_clearance));
                assert!(planar.dense_path_clearance(&sample.reshaped) >= config.safety_clearance);
                assert!(
                    effect(&sample.objects, &sample.original, &sample.reshaped, sample.class, sample.target).unwrap()
                        >= config.effect_margin
                );
            }
            tables.push(scene.samples[0].bounds);
        }
        assert!(tables.windows(2).any(|w| w[0] != w[1]), "every scene drew the same table");
    }

    #[test]
    fn a_zero_sample_config_is_rejected_by_name() {
        let error = GeneratorConfig { samples: 0, ..GeneratorConfig::default() }.validate().unwrap_err();
        assert!(error.to_string().contains("samples"), "{error}");
    }

    #[test]
    fn a_scene_is_the_same_however_often_it_is_generated() {
        let generator =
            Generator::new(GeneratorConfig { samples: 20, seed: 11, ..GeneratorConfig::default() }).unwrap();
        let (first, _) = generator.scene(2).unwrap();
        let (second, _) = generator.scene(2).unwrap();
        assert_eq!(first, second);
        assert_eq!(first.samples.len(), 5);
    }
}
