//! Heights and speeds in the dataset: every scene gets object heights and an original height
//! and speed profile, and height and speed commands are labelled by [`crate::motion`]'s edit.
//!
//! The profiles of a planar scene are drawn from their own random stream, so adding them left
//! every planar sample's path, objects and sentence exactly as before. Heights are stored in
//! model units above the table (metres over [`METRES_PER_MODEL_UNIT`]), speeds as factors of
//! the robot's default speed (1.0). Height and speed samples exist only in the metric frame,
//! where a model unit is the same length on every table, as the edit's centimetres need.

use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::generate::Sample;
use super::geometry::{Bounds, PlanarObject, PlanarScene, min_dense_clearance_to};
use super::language::{CommandClass, Intensity, Phrase, Phrasing};
use super::motion_phrasing::motion_phrase;
use super::split::Split;
use crate::frame::{METRES_PER_MODEL_UNIT, Point2};
use crate::motion::{MOTION_SPACING_M, edit_height, edit_speed, motion_effect, subdivide};
use crate::scene::{Axis, Object, Route, Scene, Table, View};
use crate::trajectory::Trajectory;

/// The table's height band (m) in generated scenes: the scene format's default.
const BAND_M: [f64; 2] = [0.05, 0.6];
/// Object heights (m) drawn: a phone lying flat to a tall bottle.
const OBJECT_HEIGHT_M: [f64; 2] = [0.01, 0.35];
/// Cruise heights (m) of the original path.
const CRUISE_M: [f64; 2] = [0.10, 0.35];
/// A height or speed command acts near an object the path passes within this (m) of.
const NEAR_TARGET_M: f64 = 0.15;
/// Share of scenes whose original already has a speed profile (an earlier command's).
const PROFILED_SHARE: f64 = 0.3;
/// Salt of the profile stream, so that drawing profiles leaves the scene's own draws alone.
const PROFILE_STREAM_SALT: u64 = 0x6865_6967_6874_7321;

/// A scene's heights and its original's height and speed profile.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct MotionProfile {
    /// Each object's height above the table, model units.
    pub(super) object_heights: Vec<f64>,
    /// The original's height at each stored waypoint, model units.
    pub(super) heights: Vec<f64>,
    /// The original's speed factor at each stored waypoint.
    pub(super) speeds: Vec<f64>,
}

impl MotionProfile {
    /// The original's height and speed factor per stored waypoint.
    pub(super) fn original_motion(&self) -> Vec<[f64; 2]> {
        pairs(&self.heights, &self.speeds)
    }
}

/// Heights and speeds side by side, one pair per waypoint.
fn pairs(heights: &[f64], speeds: &[f64]) -> Vec<[f64; 2]> {
    heights.iter().zip(speeds).map(|(z, s)| [*z, *s]).collect()
}

/// A height or speed command labelled in a scene.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct MotionLabel {
    /// Higher, lower, slower or faster.
    pub(super) class: CommandClass,
    /// The object it acts near (`None`: the whole path).
    pub(super) target: Option<usize>,
    /// Its sentence.
    pub(super) phrase: Phrase,
    /// The edited heights at each stored waypoint, model units.
    pub(super) heights: Vec<f64>,
    /// The edited speed factors at each stored waypoint.
    pub(super) speeds: Vec<f64>,
}

/// The profile of scene `index` of a dataset seeded `seed`, for `original` (stored waypoints,
/// model frame) through `scene`: drawn from its own stream, the same for every sample of it.
pub(super) fn draw_profile(seed: u64, index: usize, scene: &PlanarScene, original: &[Point2]) -> MotionProfile {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ PROFILE_STREAM_SALT);
    rng.set_stream(index as u64);
    let to_model = |metres: f64| metres / METRES_PER_MODEL_UNIT;
    let object_heights =
        scene.objects.iter().map(|_| to_model(rng.random_range(OBJECT_HEIGHT_M[0]..OBJECT_HEIGHT_M[1]))).collect();
    let cruise = rng.random_range(CRUISE_M[0]..CRUISE_M[1]);
    let (rise, tilt) = (rng.random_range(-0.03..0.06), rng.random_range(-0.04..0.04));
    let profiled = rng.random_bool(PROFILED_SHARE);
    let (centre, width, factor) = (rng.random_range(0.2..0.8), rng.random_range(0.1..0.3), rng.random_range(0.5..1.5));
    let last = original.len().saturating_sub(1).max(1) as f64;
    let fractions: Vec<f64> = (0..original.len()).map(|i| i as f64 / last).collect();
    let heights = fractions
        .iter()
        .map(|t| to_model((cruise + rise * (std::f64::consts::PI * t).sin() + tilt * (t - 0.5)).max(BAND_M[0])))
        .collect();
    let speeds = fractions
        .iter()
        .map(|t| if profiled { 1.0 + (factor - 1.0) * (-((t - centre) / width).powi(2)).exp() } else { 1.0 })
        .collect();
    MotionProfile { object_heights, heights, speeds }
}

/// A scene in metres from its model-frame parts (one model unit [`METRES_PER_MODEL_UNIT`],
/// model axes as world axes, the table centred on the origin): the objects with their heights,
/// the table and the path (x, y, height), as the height and speed edits take it.
pub fn world_scene(objects: &[PlanarObject], object_heights: &[f64], bounds: Bounds, path: &[[f64; 3]]) -> Scene {
    let m = METRES_PER_MODEL_UNIT;
    let metres = |p: &Point2| [p[0] * m, p[1] * m];
    Scene {
        name: "generated".into(),
        description: String::new(),
        table: Table {
            min: metres(&bounds.min),
            max: metres(&bounds.max),
            min_height: BAND_M[0],
            max_height: BAND_M[1],
        },
        objects: objects
            .iter()
            .zip(object_heights)
            .map(|(o, h)| Object {
                label: o.label.clone(),
                position: metres(&o.centre),
                radius: o.radius * m,
                height: h * m,
            })
            .collect(),
        route: Route::Waypoints(Trajectory::new(path.iter().map(|p| p.map(|v| v * m)).collect())),
        view: View { front: Axis::PlusY, left: Axis::MinusX },
    }
}

/// The values of a dense edit at the stored waypoints (the edit's subdivision keeps them exactly
/// and `at` gives each dense point's fractional waypoint index).
fn at_waypoints(dense: &[f64], at: &[f64], count: usize) -> Vec<f64> {
    (0..count).map(|i| at.iter().position(|&a| (a - i as f64).abs() < 1e-9).map_or(f64::NAN, |j| dense[j])).collect()
}

/// One height or speed sample in `scene` (its original `original`, model frame, with `profile`),
/// labelled by the edit; `None` when no command of the drawn class has an effect that counts.
pub(super) fn motion_sample(
    rng: &mut ChaCha8Rng,
    scene: &PlanarScene,
    original: &[Point2],
    profile: &MotionProfile,
    intensity: Intensity,
    split: Split,
) -> Option<Sample> {
    let label = motion_label(rng, scene, original, profile, intensity, split)?;
    Some(Sample {
        scene: 0,
        original: original.to_vec(),
        reshaped: original.to_vec(),
        original_motion: profile.original_motion(),
        reshaped_motion: pairs(&label.heights, &label.speeds),
        object_heights: profile.object_heights.clone(),
        objects: scene.objects.clone(),
        bounds: scene.bounds,
        class: label.class,
        intensity,
        target: label.target,
        phrase: label.phrase,
    })
}

/// A height or speed command at `intensity` in the scene, labelled by the edit, or `None` when
/// its effect would be too small to tell (the band or an object's top holds it back).
fn motion_label(
    rng: &mut ChaCha8Rng,
    scene: &PlanarScene,
    original: &[Point2],
    profile: &MotionProfile,
    intensity: Intensity,
    split: Split,
) -> Option<MotionLabel> {
    let class = *CommandClass::MOTION.choose(rng).expect("motion classes exist");
    let near = NEAR_TARGET_M / METRES_PER_MODEL_UNIT;
    let candidates: Vec<usize> =
        (0..scene.objects.len()).filter(|&i| min_dense_clearance_to(original, &scene.objects[i]) < near).collect();
    let candidate = *candidates.choose(rng)?;
    let phrasing = if split == Split::Phrasing { Phrasing::HeldOut } else { Phrasing::Training };
    let (phrase, names_object) = motion_phrase(rng, phrasing, class, intensity, &scene.objects[candidate].label);
    let target = names_object.then_some(candidate);
    let path: Vec<[f64; 3]> = original.iter().zip(&profile.heights).map(|(p, z)| [p[0], p[1], *z]).collect();
    let world = world_scene(&scene.objects, &profile.object_heights, scene.bounds, &path);
    let path = world.trajectory().expect("a generated scene has waypoints").clone();
    let count = original.len();
    let (heights, speeds) = if matches!(class, CommandClass::Higher | CommandClass::Lower) {
        let (edited, at, _) = edit_height(&world, &path, class, intensity, target);
        let dense: Vec<f64> = edited.waypoints().iter().map(|p| p[2] / METRES_PER_MODEL_UNIT).collect();
        (at_waypoints(&dense, &at, count), profile.speeds.clone())
    } else {
        let (dense_path, at) = subdivide(&path, MOTION_SPACING_M);
        let dense_speeds = crate::motion::values_at(&profile.speeds, &at);
        let (edited, _) = edit_speed(&world, &dense_path, &dense_speeds, class, intensity, target);
        (profile.heights.clone(), at_waypoints(&edited, &at, count))
    };
    let metres = |values: &[f64]| values.iter().map(|v| v * METRES_PER_MODEL_UNIT).collect::<Vec<_>>();
    let effect = motion_effect(class, (&metres(&profile.heights), &profile.speeds), (&metres(&heights), &speeds));
    let done = effect.is_some_and(|change| change >= 1.0);
    let finite = heights.iter().chain(&speeds).all(|v| v.is_finite());
    (done && finite).then_some(MotionLabel { class, target, phrase, heights, speeds })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::resample_polyline;

    fn scene() -> (PlanarScene, Vec<Point2>) {
        let scene = PlanarScene {
            objects: vec![PlanarObject { label: "kettle".into(), centre: [0.0, 0.08], radius: 0.05 }],
            bounds: Bounds::centred(0.5, 0.5),
            start: [-0.4, 0.0],
            goal: [0.4, 0.0],
        };
        let original = resample_polyline(&[[-0.4, 0.0], [0.4, 0.0]], 20);
        (scene, original)
    }

    #[test]
    fn profiles_repeat_by_seed_and_scene_and_stay_in_the_band() {
        let (scene, original) = scene();
        let profile = draw_profile(5, 3, &scene, &original);
        assert_eq!(profile, draw_profile(5, 3, &scene, &original));
        assert_ne!(profile, draw_profile(5, 4, &scene, &original));
        let band = BAND_M.map(|m| m / METRES_PER_MODEL_UNIT);
        assert!(profile.heights.iter().all(|z| (band[0]..band[1]).contains(z)), "{:?}", profile.heights);
        assert!(profile.speeds.iter().all(|s| (0.5..=1.5).contains(s)));
        assert_eq!(profile.object_heights.len(), 1);
    }

    #[test]
    fn a_label_changes_only_its_channel_in_the_sense_it_says() {
        let (scene, original) = scene();
        let profile = draw_profile(1, 0, &scene, &original);
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut seen = std::collections::BTreeSet::new();
        for _ in 0..200 {
            let Some(label) = motion_label(&mut rng, &scene, &original, &profile, Intensity::Much, Split::Train) else {
                continue;
            };
            seen.insert(label.class.name());
            let (height_change, speed_change): (f64, f64) = (
                label.heights.iter().zip(&profile.heights).map(|(a, b)| a - b).sum(),
                label.speeds.iter().zip(&profile.speeds).map(|(a, b)| a - b).sum(),
            );
            match label.class {
                CommandClass::Higher => assert!(height_change > 0.0 && speed_change == 0.0),
                CommandClass::Lower => assert!(height_change < 0.0 && speed_change == 0.0),
                CommandClass::Slower => assert!(speed_change < 0.0 && height_change == 0.0),
                _ => assert!(speed_change > 0.0 && height_change == 0.0),
            }
            assert_eq!(label.heights[0], profile.heights[0]);
            assert_eq!(label.heights[19], profile.heights[19]);
        }
        assert_eq!(seen.len(), 4, "{seen:?}");
    }
}
