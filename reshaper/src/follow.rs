//! Makes a proposal do what the command asks: the intent probe reads the command's class and
//! intensity, the model's edit is measured in that sense, and an edit that goes the wrong way or
//! moves the path less than half of what the intensity means is replaced by CHOMP's with the
//! generator's own cost for that command (the path the model was trained to imitate), its
//! semantic weight doubled while a scene's objects or edges hold the path back. The safety
//! refinement runs after this, as for every path.
//!
//! The generator's CHOMP moves paths by about 3 / 5 / 7 cm for "a bit" / plain / "much"
//! distance commands and 2.7 / 4.7 / 9.7 cm for directions (the dataset manifest's `effects`);
//! an edit is kept as the model made it when it reaches half of that.

pub mod motion;

use serde::{Deserialize, Serialize};

use crate::data::{
    Chomp, ChompParams, CommandClass, Intensity, PlanarObject, PlanarScene, SemanticGoal, effect,
    min_dense_clearance_to, planar_scene_scaled, resample_polyline,
};
use crate::frame::{FrameScale, Point2};
use crate::model::CommandIntent;
use crate::refine::RefineParams;
use crate::scene::Scene;
use crate::trajectory::Trajectory;

/// Points both paths are resampled to before their effect is compared.
const MEASURE_POINTS: usize = 40;

/// The smallest effect (m) the generator keeps a sample for: CHOMP's weight doubles while its
/// path moves less than this (or than the required effect, when that is smaller).
const LEAST_EFFECT_M: f64 = 0.015;

/// How often the semantic weight may double when CHOMP at the intensity's own weight moves the
/// path less than [`LEAST_EFFECT_M`] (a scene's objects and table edges can hold a path back).
const WEIGHT_DOUBLINGS: u32 = 4;

/// How far (m) beyond the path's clearance to the target the closer / further term reaches.
const REACH_BEYOND_M: f64 = 0.15;

/// How far (m) a closer command's pull towards its target reaches along the path either side of
/// the closest point (the width of its bell).
const APPROACH_WIDTH_M: f64 = 0.06;

/// What a closer command's pull leaves (m) beyond the keep-out distance, for rounding.
const APPROACH_SPARE_M: f64 = 0.0002;

/// Below this probability of its class the probe does not overrule a model edit that does what
/// its second reading asks.
const TRUST_THE_MODEL_BELOW: f32 = 0.8;

/// Least probability of the probe's class for the step to act on it.
pub const MIN_CLASS_PROBABILITY: f32 = 0.5;

/// The typical effect (m) of a command of `class` at `intensity` in the generator's data.
fn typical_effect_m(class: CommandClass, intensity: Intensity) -> f64 {
    let distance = class.has_target();
    match intensity {
        Intensity::ABit if distance => 0.03,
        Intensity::Normal if distance => 0.05,
        Intensity::Much if distance => 0.07,
        Intensity::ABit => 0.027,
        Intensity::Normal => 0.047,
        Intensity::Much => 0.097,
    }
}

/// The effect (m) an edit must have to be kept as the model made it: half of the typical one.
fn required_effect_m(class: CommandClass, intensity: Intensity) -> f64 {
    0.5 * typical_effect_m(class, intensity)
}

/// What the step did with one proposal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Following {
    /// The command's intent as the probes read it.
    pub intent: CommandIntent,
    /// The model's effect in the intent's sense (m, positive is the asked way).
    pub model_effect_m: f64,
    /// The effect the step requires (m): half of the intensity's typical effect.
    pub required_m: f64,
    /// Whether CHOMP's path replaced the model's.
    pub replaced: bool,
    /// The effect after the step (m), before the safety refinement.
    pub effect_m: f64,
    /// Why no path between the start and the goal can have the effect asked for, when none can.
    pub impossible: Option<String>,
}

impl Following {
    /// One line for the operator, when the step changed the model's path or no path can do
    /// what the command asks.
    pub fn note(&self) -> Option<String> {
        if let Some(reason) = &self.impossible {
            return Some(reason.clone());
        }
        self.replaced.then(|| {
            let how = if self.model_effect_m < 0.0 { "went the other way" } else { "was too small" };
            format!(
                "the model's edit {how} ({:+.1} cm); CHOMP's path, which the model imitates, goes {} ({:+.1} cm)",
                self.model_effect_m * 100.0,
                describe(self.intent.class, self.intent.intensity),
                self.effect_m * 100.0
            )
        })
    }
}

/// "a bit further", "much more to the left".
fn describe(class: CommandClass, intensity: Intensity) -> String {
    let amount = match intensity {
        Intensity::ABit => "a bit ",
        Intensity::Normal => "",
        Intensity::Much => "much ",
    };
    match class {
        CommandClass::Closer => format!("{amount}closer"),
        CommandClass::Further => format!("{amount}further"),
        direction => format!("{amount}more to the {}", direction.name()),
    }
}

/// The model-frame planning problem the step works in, built once per reshape.
pub struct FollowScene {
    planar: PlanarScene,
    params: ChompParams,
    metres_per_unit: f64,
    /// How near (m) the safety refinement lets a path come to an object's edge.
    keep_out_m: f64,
}

impl FollowScene {
    /// `scene` in the model frame at `scale`, with the generator's CHOMP for that frame.
    pub fn new(scene: &Scene, scale: FrameScale) -> FollowScene {
        let (planar, frame) = planar_scene_scaled(scene, scale);
        FollowScene::in_model_frame(planar, scale, 1.0 / frame.scale())
    }

    /// A problem already in the model frame at `scale` (a dataset sample), `metres_per_unit`
    /// metres to one model unit.
    pub fn in_model_frame(planar: PlanarScene, scale: FrameScale, metres_per_unit: f64) -> FollowScene {
        let params = match scale {
            FrameScale::Metric => ChompParams::metric(),
            FrameScale::Table => ChompParams::default(),
        };
        FollowScene { planar, params, metres_per_unit, keep_out_m: RefineParams::default().keep_out_m() }
    }

    /// The same problem for a refinement that keeps `refine`'s clearance and slack from objects.
    pub fn keeping(self, refine: &RefineParams) -> FollowScene {
        FollowScene { keep_out_m: refine.keep_out_m(), ..self }
    }

    /// The generator's CHOMP, its closer / further term reaching at least `reach` (model units)
    /// past the target's edge: an object farther from the path than the generator's reach still
    /// pulls or pushes it.
    fn chomp_reaching(&self, reach: f64) -> Option<Chomp> {
        let params = ChompParams { distance_radius: self.params.distance_radius.max(reach), ..self.params };
        Chomp::new(params).ok()
    }

    /// Checks `model` (model frame, start and goal pinned) against `intent` about the `named`
    /// object; returns what was done and CHOMP's path when it replaces the model's. `None` when
    /// the probe is unsure or a distance intent has no target.
    pub fn follow(
        &self,
        original: &[Point2],
        model: &[Point2],
        intent: CommandIntent,
        named: Option<usize>,
    ) -> Option<(Following, Option<Vec<Point2>>)> {
        let class = intent.class;
        let target = if class.has_target() { Some(named?) } else { None };
        if intent.class_probability < MIN_CLASS_PROBABILITY {
            return None;
        }
        let original = resample_polyline(original, MEASURE_POINTS);
        let model_effect_m = self.effect_m(&original, model, class, target)?;
        let required_m = required_effect_m(class, intent.intensity);
        let impossible = target.and_then(|t| self.further_than_the_ends_allow(class, t, &original, required_m));
        let mut following =
            Following { intent, model_effect_m, required_m, replaced: false, effect_m: model_effect_m, impossible };
        if model_effect_m >= required_m || self.model_does_the_runner_up(&original, model, intent, named) {
            return Some((following, None));
        }
        let clearance = target.map_or(0.0, |t| min_dense_clearance_to(&original, &self.planar.objects[t]));
        let chomp = self.chomp_reaching(clearance + REACH_BEYOND_M / self.metres_per_unit)?;
        let mut best: Option<(Vec<Point2>, f64)> = None;
        for attempt in 0..WEIGHT_DOUBLINGS {
            let weight = intent.intensity.weight() * f64::from(1u32 << attempt);
            let goal = SemanticGoal { class, target, intensity: weight };
            let Ok(outcome) = chomp.optimise(&self.planar, &original, &goal) else { break };
            let Some(effect_m) = self.effect_m(&original, &outcome.path, class, target) else { break };
            if best.as_ref().is_none_or(|(_, e)| effect_m > *e) {
                best = Some((outcome.path, effect_m));
            }
            if effect_m >= LEAST_EFFECT_M.min(required_m) {
                break;
            }
        }
        let short = best.as_ref().is_none_or(|(_, effect_m)| *effect_m < required_m);
        if let (CommandClass::Closer, Some(target), true) = (class, target, short) {
            let approach = self.approach(&original, target, typical_effect_m(class, intent.intensity));
            if let Some(approach) = approach.filter(|(_, e)| best.as_ref().is_none_or(|(_, b)| e > b)) {
                best = Some(approach);
            }
        }
        match best {
            Some((path, effect_m)) if effect_m > model_effect_m => {
                following.replaced = true;
                following.effect_m = effect_m;
                Some((following, Some(path)))
            }
            _ => Some((following, None)),
        }
    }

    /// A closer command's path where CHOMP's stays short of the required effect (its own
    /// obstacle cost keeps it further out than the safety margin): `original` pulled towards
    /// `target` in a bell around its closest point, by `typical_m` or as far as the keep-out
    /// distance allows, start and goal fixed, halved while it would come nearer another object
    /// than the keep-out distance and the original; with its effect (m). `None` without room.
    fn approach(&self, original: &[Point2], target: usize, typical_m: f64) -> Option<(Vec<Point2>, f64)> {
        let object = &self.planar.objects[target];
        let clearance = |p: &Point2| object.signed_distance(p);
        let closest =
            (0..original.len()).min_by(|&a, &b| clearance(&original[a]).total_cmp(&clearance(&original[b])))?;
        let keep_out = (self.keep_out_m + APPROACH_SPARE_M) / self.metres_per_unit;
        let room = clearance(&original[closest]) - keep_out;
        let mut depth = room.min(typical_m / self.metres_per_unit);
        let others: Vec<(&PlanarObject, f64)> = (self.planar.objects.iter().enumerate())
            .filter(|(index, _)| *index != target)
            .map(|(_, other)| (other, min_dense_clearance_to(original, other).min(keep_out)))
            .collect();
        let along = Trajectory::new(original.iter().map(|p| [p[0], p[1], 0.0]).collect()).cumulative_lengths();
        for _ in 0..WEIGHT_DOUBLINGS {
            if depth <= 0.0 {
                return None;
            }
            let path = self.pulled(original, &along, object, closest, depth);
            if others.iter().all(|(other, kept)| min_dense_clearance_to(&path, other) >= *kept) {
                let effect_m = self.effect_m(original, &path, CommandClass::Closer, Some(target))?;
                return Some((path, effect_m));
            }
            depth *= 0.5;
        }
        None
    }

    /// `original` (its arc length `along` at each point) pulled `depth` towards `object` at its
    /// waypoint `closest`, in a bell of [`APPROACH_WIDTH_M`] that is flat at the start and goal.
    fn pulled(
        &self,
        original: &[Point2],
        along: &[f64],
        object: &PlanarObject,
        closest: usize,
        depth: f64,
    ) -> Vec<Point2> {
        let (at, length, width) = (along[closest], along[along.len() - 1], APPROACH_WIDTH_M / self.metres_per_unit);
        original
            .iter()
            .zip(along)
            .map(|(p, &s)| {
                let to_ends = (s.min(length - s) / width).clamp(0.0, 1.0);
                let weight = (-((s - at) / width).powi(2)).exp() * to_ends * to_ends * (3.0 - 2.0 * to_ends);
                let towards = [object.centre[0] - p[0], object.centre[1] - p[1]];
                let norm = towards[0].hypot(towards[1]).max(f64::EPSILON);
                [p[0] + towards[0] / norm * depth * weight, p[1] + towards[1] / norm * depth * weight]
            })
            .collect()
    }

    /// How far (m) `path` does what `class` asks of `original` (already resampled to
    /// [`MEASURE_POINTS`]), about `target`.
    fn effect_m(
        &self,
        original: &[Point2],
        path: &[Point2],
        class: CommandClass,
        target: Option<usize>,
    ) -> Option<f64> {
        let path = resample_polyline(path, MEASURE_POINTS);
        effect(&self.planar.objects, original, &path, class, target).map(|e| e * self.metres_per_unit)
    }
}

impl FollowScene {
    /// Whether the probe was unsure ([`TRUST_THE_MODEL_BELOW`]) and the model's edit does what
    /// the probe's second reading asks, by half of its typical effect: then the model's reading
    /// is kept rather than overruled.
    fn model_does_the_runner_up(
        &self,
        original: &[Point2],
        model: &[Point2],
        intent: CommandIntent,
        target: Option<usize>,
    ) -> bool {
        let class = intent.runner_up;
        let target = if class.has_target() { target } else { None };
        if intent.class_probability >= TRUST_THE_MODEL_BELOW || (class.has_target() && target.is_none()) {
            return false;
        }
        self.effect_m(original, model, class, target).is_some_and(|e| e >= required_effect_m(class, intent.intensity))
    }

    /// For a further command: the sentence saying that the original is already closest to the
    /// target at its start or goal, so no path between them can gain `required_m` from it.
    fn further_than_the_ends_allow(
        &self,
        class: CommandClass,
        target: usize,
        original: &[Point2],
        required_m: f64,
    ) -> Option<String> {
        let object = &self.planar.objects[target];
        let (start, goal) = (original.first()?, original.last()?);
        let ends = object.signed_distance(start).min(object.signed_distance(goal));
        let room_m = (ends - min_dense_clearance_to(original, object)) * self.metres_per_unit;
        (class == CommandClass::Further && room_m < required_m).then(|| {
            let end = if object.signed_distance(start) <= object.signed_distance(goal) { "start" } else { "goal" };
            format!(
                "the path's {end} is {:.1} cm from the edge of '{}', and the path passes at most {:.1} cm closer: \
                 no path from this start to this goal can keep much further from it",
                ends * self.metres_per_unit * 100.0,
                object.label,
                room_m * 100.0
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    fn intent(class: CommandClass, intensity: Intensity) -> CommandIntent {
        CommandIntent {
            class,
            class_probability: 0.9,
            intensity,
            intensity_probability: 0.9,
            runner_up: CommandClass::Closer,
            runner_up_probability: 0.05,
        }
    }

    fn demo() -> (FollowScene, Vec<Point2>) {
        let scene = Scene::demo();
        let follow = FollowScene::new(&scene, FrameScale::Metric);
        let original = crate::frame::PlanarFrame::for_scene_scaled(&scene, FrameScale::Metric)
            .trajectory_to_model(scene.trajectory().expect("the demo gives its waypoints"));
        (follow, original)
    }

    #[test]
    fn an_edit_the_wrong_way_is_replaced_by_one_the_asked_way() {
        let (follow, original) = demo();
        let last = original.len() - 1;
        let wrong: Vec<Point2> = original
            .iter()
            .enumerate()
            .map(|(i, p)| if i == 0 || i == last { *p } else { [p[0] + 0.05, p[1]] })
            .collect();
        let (following, path) =
            follow.follow(&original, &wrong, intent(CommandClass::Left, Intensity::Normal), None).expect("acts");
        let path = path.expect("CHOMP's path replaces the model's");
        assert!(following.model_effect_m < 0.0, "{following:?}");
        assert!(following.replaced && following.effect_m >= following.required_m, "{following:?}");
        assert_eq!(path.first(), original.first());
        assert_eq!(path.last(), original.last());
        assert!(following.note().is_some_and(|n| n.contains("went the other way")), "{following:?}");
    }

    #[test]
    fn a_closer_command_near_the_margin_is_pulled_to_the_keep_out_distance() {
        // A straight path 3.5 cm from a 3 cm cup's edge, in metres (one model unit a metre):
        // the generator's CHOMP keeps further out than the 2.4 cm the refinement allows.
        let cup = PlanarObject { label: "cup".to_string(), centre: [0.25, 0.065], radius: 0.03 };
        let planar = PlanarScene {
            objects: vec![cup.clone()],
            bounds: crate::data::Bounds { min: [-0.1, -0.3], max: [0.6, 0.3] },
            start: [0.0, 0.0],
            goal: [0.5, 0.0],
        };
        let follow = FollowScene::in_model_frame(planar, FrameScale::Metric, 1.0);
        let original: Vec<Point2> = (0..=20).map(|i| [0.025 * i as f64, 0.0]).collect();
        let (following, path) =
            follow.follow(&original, &original, intent(CommandClass::Closer, Intensity::ABit), Some(0)).expect("acts");
        let path = path.expect("the pulled path replaces the model's");
        let kept = min_dense_clearance_to(&path, &cup);
        assert!((kept - 0.0242).abs() < 1e-3, "{kept}");
        assert!(following.effect_m > 0.01, "{following:?}");
        assert_eq!((path.first(), path.last()), (original.first(), original.last()));
    }

    #[test]
    fn an_edit_large_enough_is_kept_as_the_model_made_it() {
        let (follow, original) = demo();
        let (following, path) =
            follow.follow(&original, &original, intent(CommandClass::Left, Intensity::ABit), None).expect("acts");
        assert!(following.replaced, "{following:?}");
        let path = path.expect("CHOMP's path replaces the model's");
        let (again, kept) =
            follow.follow(&original, &path, intent(CommandClass::Left, Intensity::ABit), None).expect("acts");
        assert!(!again.replaced && again.note().is_none(), "{again:?}");
        assert!(kept.is_none(), "the model's path is kept as it is");
    }

    #[test]
    fn an_unsure_probe_keeps_a_model_edit_that_does_its_second_reading() {
        let (follow, original) = demo();
        let last = original.len() - 1;
        // Model-frame +y is the operator's front: the model moved the path 3 cm to the front.
        let front: Vec<Point2> = original
            .iter()
            .enumerate()
            .map(|(i, p)| if i == 0 || i == last { *p } else { [p[0], p[1] + 0.05] })
            .collect();
        let mut unsure = intent(CommandClass::Back, Intensity::ABit);
        unsure.runner_up = CommandClass::Front;
        unsure.class_probability = 0.55;
        let (following, path) = follow.follow(&original, &front, unsure, None).expect("acts");
        assert!(!following.replaced && path.is_none(), "{following:?}");
        unsure.class_probability = 0.95;
        let (sure, _) = follow.follow(&original, &front, unsure, None).expect("acts");
        assert!(sure.replaced, "{sure:?}");
    }

    #[test]
    fn an_unsure_probe_or_a_missing_target_leaves_the_path_alone() {
        let (follow, original) = demo();
        let mut unsure = intent(CommandClass::Further, Intensity::Much);
        assert!(follow.follow(&original, &original, unsure, None).is_none());
        unsure.class_probability = 0.3;
        assert!(follow.follow(&original, &original, unsure, Some(0)).is_none());
    }
}
