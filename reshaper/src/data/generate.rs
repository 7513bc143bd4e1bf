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
use super::dataset::{Split, SplitFractions};
use super::geometry::{
    Bounds, PlanarObject, PlanarScene, centroid, distance2, mean_displacement, min_clearance_to,
    resample_polyline,
};
use super::language::{CommandClass, Intensity, LabelGenerator, Phrase, Vocabulary};
use crate::frame::Point2;

/// Attempts at drawing an acceptable scene before giving up.
const SCENE_ATTEMPTS: usize = 500;
/// Attempts at drawing a satisfiable command in an accepted scene before redrawing the scene.
const COMMAND_ATTEMPTS: usize = 30;
/// Attempts at placing one object before the scene is redrawn.
const PLACEMENT_ATTEMPTS: usize = 100;
/// Direction commands nearly along the start-to-goal line (|cos| above this) are not drawn.
const MAX_DIRECTION_ALIGNMENT: f64 = 0.8;

/// How random scenes are drawn (model units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SceneParams {
    /// Fewest objects per scene.
    pub min_objects: usize,
    /// Most objects per scene (also the padded size of the dataset's object arrays).
    pub max_objects: usize,
    /// Smallest object radius (the paper's 5 units of 100).
    pub min_radius: f64,
    /// Largest object radius (the paper's 10 units of 100).
    pub max_radius: f64,
    /// Smallest gap between two objects' edges.
    pub min_gap: f64,
    /// Smallest gap between an object's edge and the start or goal.
    pub endpoint_clearance: f64,
    /// Start and goal lie on opposite sides, this far from the centre.
    pub endpoint_offset: f64,
    /// The A* path must pass this close to at least one object's edge.
    pub near_distance: f64,
}

impl Default for SceneParams {
    fn default() -> Self {
        SceneParams {
            min_objects: 2,
            max_objects: 6,
            min_radius: 0.05,
            max_radius: 0.10,
            min_gap: 0.02,
            endpoint_clearance: 0.08,
            endpoint_offset: 0.42,
            near_distance: 0.08,
        }
    }
}

/// Every parameter of a dataset; stored in its manifest.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GeneratorConfig {
    /// Samples in all splits together.
    pub samples: usize,
    /// The seed everything is drawn from.
    pub seed: u64,
    /// Waypoints per stored path.
    pub waypoints: usize,
    /// Commands drawn per scene (all of one scene land in one split).
    pub samples_per_scene: usize,
    /// Fraction of direction commands; the rest split evenly into closer and further.
    pub direction_share: f64,
    /// A further (closer) sample raises (lowers) the smallest waypoint clearance to its target by
    /// at least this; a direction sample moves the waypoints' centroid at least this far along its
    /// direction.
    pub effect_margin: f64,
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
    fn default() -> Self {
        GeneratorConfig {
            samples: 10_000,
            seed: 0,
            waypoints: 20,
            samples_per_scene: 5,
            direction_share: 0.4,
            effect_margin: 0.01,
            scene: SceneParams::default(),
            planner: GridPlanner::default(),
            chomp: ChompParams::default(),
            splits: SplitFractions::default(),
        }
    }
}

impl GeneratorConfig {
    /// Checks every parameter, naming the first bad one.
    pub fn validate(&self) -> Result<(), DataError> {
        let bad = |name: &'static str, value: f64, expected: &'static str| {
            Err(DataError::BadParameter {
                name,
                value,
                expected,
            })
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
            return bad(
                "scene.min_objects",
                s.min_objects as f64,
                "1 <= min_objects <= max_objects",
            );
        }
        if s.max_objects > 16 {
            return bad("scene.max_objects", s.max_objects as f64, "at most 16");
        }
        if !(s.min_radius > 0.0 && s.min_radius <= s.max_radius && s.max_radius <= 0.2) {
            return bad(
                "scene.min_radius",
                s.min_radius,
                "0 < min_radius <= max_radius <= 0.2",
            );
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
        if !(s.endpoint_offset > 0.0 && s.endpoint_offset < 0.5) {
            return bad(
                "scene.endpoint_offset",
                s.endpoint_offset,
                "0 < offset < 0.5",
            );
        }
        self.splits.validate()?;
        self.planner.validate()?;
        Chomp::new(self.chomp)?;
        Ok(())
    }

    /// How many scenes the samples need.
    pub fn scene_count(&self) -> usize {
        self.samples.div_ceil(self.samples_per_scene)
    }
}

/// One labelled sample, in the model frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// The global index of its scene.
    pub scene: usize,
    /// The A* path, `waypoints` points.
    pub original: Vec<Point2>,
    /// The CHOMP reshape of it, `waypoints` points, same ends.
    pub reshaped: Vec<Point2>,
    /// The scene's objects.
    pub objects: Vec<PlanarObject>,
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
        let wanted = config
            .samples_per_scene
            .min(config.samples - index * config.samples_per_scene);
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
            let labels =
                self.vocabulary
                    .draw_labels(&mut rng, scene.objects.len(), split == Split::Novel);
            for (object, label) in scene.objects.iter_mut().zip(labels) {
                object.label = label;
            }
            times.labels += clock.elapsed();
            let original = resample_polyline(&dense, config.waypoints);
            let mut samples = Vec::with_capacity(wanted);
            let mut rejected_commands = 0;
            while samples.len() < wanted && rejected_commands < COMMAND_ATTEMPTS * wanted {
                match self.command(&mut rng, &scene, &dense, &original, split, &mut times) {
                    Some(sample) => samples.push(Sample {
                        scene: index,
                        ..sample
                    }),
                    None => rejected_commands += 1,
                }
            }
            if samples.len() == wanted {
                let scene = SceneSamples {
                    scene: index,
                    split,
                    samples,
                    rejected_scenes,
                    rejected_commands,
                };
                return Ok((scene, times));
            }
            rejected_scenes += 1;
        }
        Err(DataError::Exhausted {
            scene: index,
            attempts: SCENE_ATTEMPTS,
        })
    }

    /// A random scene and its dense A* path, or `None` when it is unusable.
    fn draw_planned_scene(&self, rng: &mut ChaCha8Rng) -> Option<(PlanarScene, Vec<Point2>)> {
        let scene = draw_scene(rng, &self.config.scene)?;
        let dense = self
            .config
            .planner
            .plan(&scene, self.config.chomp.points)
            .ok()?;
        (scene.path_clearance(&dense) <= self.config.scene.near_distance).then_some((scene, dense))
    }

    /// One command in `scene`, or `None` when the drawn command cannot be satisfied.
    fn command(
        &self,
        rng: &mut ChaCha8Rng,
        scene: &PlanarScene,
        dense: &[Point2],
        original: &[Point2],
        split: Split,
        times: &mut StageTimes,
    ) -> Option<Sample> {
        let config = &self.config;
        let clock = Instant::now();
        let class = if rng.random_bool(config.direction_share) {
            // Directions nearly along the start-to-goal line only slide waypoints along the path.
            let (s, g) = (scene.start, scene.goal);
            let length = distance2(&s, &g).max(1e-12);
            let across: Vec<CommandClass> = CommandClass::ALL[2..]
                .iter()
                .copied()
                .filter(|c| {
                    let u = c.direction().unwrap_or([0.0, 0.0]);
                    (((g[0] - s[0]) * u[0] + (g[1] - s[1]) * u[1]) / length).abs()
                        <= MAX_DIRECTION_ALIGNMENT
                })
                .collect();
            *across.choose(rng)?
        } else if rng.random_bool(0.5) {
            CommandClass::Closer
        } else {
            CommandClass::Further
        };
        let intensity = *Intensity::ALL.choose(rng)?;
        let target = if class.has_target() {
            let reach = config.chomp.distance_radius * 0.8;
            let floor = config.chomp.clearance + config.effect_margin;
            let candidates: Vec<usize> = (0..scene.objects.len())
                .filter(|&i| {
                    let clearance = min_clearance_to(dense, &scene.objects[i]);
                    clearance < reach && (class == CommandClass::Further || clearance > floor)
                })
                .collect();
            Some(*candidates.choose(rng)?)
        } else {
            None
        };
        let object_name = target.map_or("", |i| scene.objects[i].label.as_str());
        let phrase = self
            .labels
            .phrase(rng, class, intensity, object_name, split == Split::Novel);
        times.labels += clock.elapsed();

        let clock = Instant::now();
        let mut displacements = Vec::with_capacity(3);
        let mut chosen = None;
        for &level in neighbours(intensity) {
            let goal = SemanticGoal {
                class,
                target,
                intensity: level.weight(),
            };
            let outcome = self.chomp.optimise(scene, dense, &goal).ok()?;
            if !outcome.converged {
                times.chomp += clock.elapsed();
                return None;
            }
            displacements.push(mean_displacement(&outcome.path, &outcome.original));
            if level == intensity {
                chosen = Some(outcome);
            }
        }
        let outcome = chosen?;
        let reshaped = resample_polyline(&outcome.path, config.waypoints);
        let accepted = displacements.windows(2).all(|w| w[0] < w[1])
            && satisfies(
                scene,
                original,
                &reshaped,
                class,
                target,
                config.effect_margin,
            )
            && scene.path_clearance(&outcome.path) > 0.0
            && scene.path_clearance(&reshaped) > 0.0
            && reshaped.iter().all(|p| scene.bounds.contains(p));
        times.chomp += clock.elapsed();
        accepted.then(|| Sample {
            scene: 0,
            original: original.to_vec(),
            reshaped,
            objects: scene.objects.clone(),
            class,
            intensity,
            target,
            phrase,
        })
    }
}

/// The intensities whose reshapes must bracket `intensity`'s: itself and its neighbours.
fn neighbours(intensity: Intensity) -> &'static [Intensity] {
    match intensity {
        Intensity::ABit => &[Intensity::ABit, Intensity::Normal],
        Intensity::Normal => &Intensity::ALL,
        Intensity::Much => &[Intensity::Normal, Intensity::Much],
    }
}

/// Whether `reshaped` does what `class` asks of `original` by at least `margin`: the smallest
/// waypoint clearance to the target rises (further) or falls (closer), or the centroid moves
/// along the direction.
pub fn satisfies(
    scene: &PlanarScene,
    original: &[Point2],
    reshaped: &[Point2],
    class: CommandClass,
    target: Option<usize>,
    margin: f64,
) -> bool {
    match (class, target.and_then(|i| scene.objects.get(i))) {
        (CommandClass::Further, Some(object)) => {
            min_clearance_to(reshaped, object) >= min_clearance_to(original, object) + margin
        }
        (CommandClass::Closer, Some(object)) => {
            min_clearance_to(reshaped, object) <= min_clearance_to(original, object) - margin
        }
        (CommandClass::Closer | CommandClass::Further, None) => false,
        (direction, _) => {
            let u = direction.direction().unwrap_or([0.0, 0.0]);
            let (before, after) = (centroid(original), centroid(reshaped));
            (after[0] - before[0]) * u[0] + (after[1] - before[1]) * u[1] >= margin
        }
    }
}

/// A random scene: start and goal on opposite sides of the map, non-overlapping discs between
/// them; `None` when the discs could not be placed. Labels are left empty.
pub fn draw_scene(rng: &mut impl Rng, params: &SceneParams) -> Option<PlanarScene> {
    let offset = params.endpoint_offset;
    let along = |rng: &mut dyn rand::RngCore| rng.random_range(-0.4..=0.4);
    let (u, v) = (along(rng), along(rng));
    let (start, goal) = match rng.random_range(0..4) {
        0 => ([-offset, u], [offset, v]),
        1 => ([offset, u], [-offset, v]),
        2 => ([u, -offset], [v, offset]),
        _ => ([u, offset], [v, -offset]),
    };
    let count = rng.random_range(params.min_objects..=params.max_objects);
    let mut objects: Vec<PlanarObject> = Vec::with_capacity(count);
    let limit = 0.5 - params.max_radius - 0.02;
    for _ in 0..count {
        let placed = (0..PLACEMENT_ATTEMPTS).find_map(|_| {
            let radius = rng.random_range(params.min_radius..=params.max_radius);
            let centre = [
                rng.random_range(-limit..=limit),
                rng.random_range(-limit..=limit),
            ];
            let apart = objects
                .iter()
                .all(|o| distance2(&o.centre, &centre) >= o.radius + radius + params.min_gap);
            let clear_of_ends = [start, goal]
                .iter()
                .all(|end| distance2(end, &centre) >= radius + params.endpoint_clearance);
            (apart && clear_of_ends).then(|| PlanarObject {
                label: String::new(),
                centre,
                radius,
            })
        });
        objects.push(placed?);
    }
    Some(PlanarScene {
        objects,
        bounds: Bounds::MAP,
        start,
        goal,
    })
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
                    assert!(
                        distance2(&a.centre, &b.centre) >= a.radius + b.radius + params.min_gap
                    );
                }
            }
            let across = (scene.start[0] * scene.goal[0]).min(scene.start[1] * scene.goal[1]);
            assert!(across < -0.1, "{:?} -> {:?}", scene.start, scene.goal);
        }
    }

    #[test]
    fn a_zero_sample_config_is_rejected_by_name() {
        let error = GeneratorConfig {
            samples: 0,
            ..GeneratorConfig::default()
        }
        .validate()
        .unwrap_err();
        assert!(error.to_string().contains("samples"), "{error}");
    }

    #[test]
    fn a_scene_is_the_same_however_often_it_is_generated() {
        let generator = Generator::new(GeneratorConfig {
            samples: 20,
            seed: 11,
            ..GeneratorConfig::default()
        })
        .unwrap();
        let (first, _) = generator.scene(2).unwrap();
        let (second, _) = generator.scene(2).unwrap();
        assert_eq!(first, second);
        assert_eq!(first.samples.len(), 5);
    }
}
