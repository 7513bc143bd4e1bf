//! The height and speed branch of [`Reshaper`]: a command the intent probe reads as higher,
//! lower, slower or faster keeps the planar path and changes the heights or the speed profile.
//! A motion checkpoint's transformer proposes the change; it is kept, within the edit's bounds,
//! when it does what the command asks by at least the least effect that counts and half of what
//! the optimiser's edit ([`crate::motion`]) makes, and the optimiser's edit replaces it
//! otherwise. A planar checkpoint's transformer does not run: the optimiser's edit is the
//! proposal.

use std::time::Instant;

use super::{ARTICLES, ReshapeError, ReshapeOutput, Reshaper, StageTimings};
use crate::data::{Channel, CommandClass};
use crate::frame::{PlanarFrame, channel_to_speed};
use crate::model::CommandIntent;
use crate::motion::{
    MOTION_SPACING_M, ModelMotion, MotionEdit, bounded_heights, bounded_speeds, edit_height, edit_speed, motion_effect,
    resample_profile, subdivide, values_at, values_at_lengths,
};
use crate::refine::refine;
use crate::scene::Scene;
use crate::text::TextFeatures;
use crate::trajectory::Trajectory;

/// A command as the encoder and the intent probe read it, with the object the operator chose.
pub(super) struct EncodedCommand<'a> {
    /// The command's words.
    pub(super) text: &'a str,
    /// Its text features.
    pub(super) features: &'a TextFeatures,
    /// Its intent (a height or speed class).
    pub(super) intent: CommandIntent,
    /// The object the operator picked, when the named one was not in the scene.
    pub(super) chosen_target: Option<usize>,
}

/// Words after an article that are not scene objects: intensities ("a bit"), the robot's own
/// motion ("the arm", "the whole path") and the table and the path's parts ("the surface", "the
/// rest of the way").
const NOT_OBJECTS: &[&str] = &[
    "bit",
    "little",
    "lot",
    "touch",
    "tad",
    "smidge",
    "hair",
    "notch",
    "fraction",
    "good",
    "few",
    "tiny",
    "slight",
    "path",
    "arm",
    "tool",
    "gripper",
    "robot",
    "speed",
    "pace",
    "route",
    "motion",
    "movement",
    "trajectory",
    "whole",
    "height",
    "way",
    "time",
    "moment",
    "move",
    "table",
    "tabletop",
    "surface",
    "ground",
    "floor",
    "workspace",
    "start",
    "end",
    "goal",
    "beginning",
    "rest",
    "middle",
    "inch",
    "centimetre",
    "centimetres",
    "centimeter",
    "centimeters",
    "cm",
    "couple",
    "wee",
    "smidgen",
    "level",
    "step",
    "entire",
    "full",
    "second",
    "last",
    "first",
    "next",
    "same",
    "pass",
    "trip",
    "run",
    "journey",
    "lift",
    "bunch",
    "margin",
    "clearance",
];

/// Whether `command` has an article followed by a word that can name a scene object.
fn mentions_an_object(command: &str) -> bool {
    let words: Vec<String> = command
        .split(|c: char| !c.is_alphanumeric() && c != '\'')
        .filter(|w| !w.is_empty())
        .map(str::to_lowercase)
        .collect();
    words.windows(2).any(|pair| ARTICLES.contains(&pair[0].as_str()) && !NOT_OBJECTS.contains(&pair[1].as_str()))
}

impl Reshaper {
    /// Whether a height or speed command is about an object rather than the whole path: the
    /// gate's probe says it names one, and a label matches or its words have a noun phrase that
    /// is not an intensity or the robot's own motion ("a bit", "the whole path").
    fn motion_names_object(&self, command: &EncodedCommand<'_>) -> bool {
        let features = command.features;
        match &self.gate {
            Some(gate) => {
                gate.names_object(&features.command_embedding) >= 0.5
                    && (!gate.no_label_matches(features.target_similarity) || mentions_an_object(command.text))
            }
            None => mentions_an_object(command.text),
        }
    }

    /// Reshapes `trajectory` (with `original_speed`, one factor per waypoint) by a height or
    /// speed command: about the named object when it names one, else along the whole path.
    /// `started` and `encoded` are when the reshape began and when its text was encoded.
    pub(super) fn reshape_motion(
        &self,
        scene: &Scene,
        trajectory: &Trajectory,
        original_speed: Vec<f64>,
        command: &EncodedCommand<'_>,
        [started, encoded]: [Instant; 2],
    ) -> Result<ReshapeOutput, ReshapeError> {
        let features = command.features;
        let names_object = command.chosen_target.is_some() || self.motion_names_object(command);
        let object_missing = self.object_missing(names_object, command.chosen_target, features.target_similarity);
        let target = names_object.then_some(features.target_index);
        let (class, intensity) = (command.intent.class, command.intent.intensity);
        let (dense, at) = subdivide(trajectory, MOTION_SPACING_M);
        let carried = values_at(&original_speed, &at);
        let optimised = if class.channel() == Channel::Height {
            let (path, _, edit) = edit_height(scene, trajectory, class, intensity, target);
            (path, carried.clone(), edit)
        } else {
            let (profile, edit) = edit_speed(scene, &dense, &carried, class, intensity, target);
            (dense.clone(), profile, edit)
        };
        let modelled =
            self.model_motion(scene, trajectory, &original_speed, features.model_input(), (&dense, &carried))?;
        let decoded = Instant::now();
        let (path, speeds, edit) = match modelled {
            Some(model) => prefer_model(class, (&dense, &carried), model, optimised),
            None => optimised,
        };
        let edited = Instant::now();
        let (reshaped, refinement) = refine(scene, &path, &self.refine);
        let reshaped_speed =
            if reshaped.len() == speeds.len() { speeds } else { resample_profile(&speeds, reshaped.len()) };
        let refined = Instant::now();
        let labels: Vec<&str> = scene.objects.iter().map(|o| o.label.as_str()).collect();
        let (target, unknown_target, similarities) = self.reading(command.text, features, &labels, object_missing);
        let ms = |from: Instant, to: Instant| to.duration_since(from).as_secs_f64() * 1e3;
        Ok(ReshapeOutput {
            original: trajectory.clone(),
            reshaped,
            target,
            names_object,
            unknown_target,
            following: None,
            refinement,
            effect_limited: None,
            similarities,
            timing_ms: StageTimings {
                encode: ms(started, encoded),
                decode: ms(encoded, decoded),
                refine: ms(decoded, refined),
                follow: ms(decoded, edited),
                resample: 0.0,
                total: ms(started, Instant::now()),
            },
            goal_correction_m: 0.0,
            command_truncated: features.command_truncated,
            original_speed,
            reshaped_speed,
            motion: Some(edit),
        })
    }
}

/// A motion model's heights (m) and speed factors along the subdivided original.
type ModelledMotion = (Vec<f64>, Vec<f64>);

impl Reshaper {
    /// A motion checkpoint's heights (m) and speed factors on `dense` (the subdivided original,
    /// with `dense_speeds`): the model's change at its waypoints carried onto `dense` by planar
    /// arc-length fraction, then held inside the edit's bounds. `None` for a planar checkpoint.
    fn model_motion(
        &self,
        scene: &Scene,
        trajectory: &Trajectory,
        speeds: &[f64],
        text: Vec<f32>,
        (dense, dense_speeds): (&Trajectory, &[f64]),
    ) -> Result<Option<ModelledMotion>, ReshapeError> {
        if !self.checkpoint.info.model.motion() {
            return Ok(None);
        }
        let frame = PlanarFrame::for_scene_scaled(scene, self.checkpoint.info.frame);
        let input = self.model_path(&frame, trajectory, speeds);
        let generated = self.run_on_scene(scene, &frame, input.clone(), text)?;
        let rows = input.chunks_exact(4).zip(generated.chunks_exact(4));
        let (height_changes, speed_ratios): (Vec<f64>, Vec<f64>) = rows
            .map(|(was, now)| {
                let height = f64::from(now[2] - was[2]) / frame.scale();
                (height, channel_to_speed(f64::from(now[3])) / channel_to_speed(f64::from(was[3])))
            })
            .unzip();
        let count = height_changes.len();
        let fractions: Vec<f64> = (0..count).map(|i| i as f64 / (count.max(2) - 1) as f64).collect();
        let along = planar_fractions(dense);
        let heights_changed = values_at_lengths(&fractions, &height_changes, &along);
        let ratios = values_at_lengths(&fractions, &speed_ratios, &along);
        let points = dense.waypoints();
        let heights: Vec<f64> = points.iter().zip(&heights_changed).map(|(p, dz)| p[2] + dz).collect();
        let speeds: Vec<f64> = dense_speeds.iter().zip(&ratios).map(|(s, r)| s * r).collect();
        Ok(Some((bounded_heights(scene, points, &heights), bounded_speeds(&speeds))))
    }
}

/// The planar arc-length fraction (0 at the start, 1 at the goal) of each waypoint of `path`.
fn planar_fractions(path: &Trajectory) -> Vec<f64> {
    let points = path.waypoints();
    let mut lengths = Vec::with_capacity(points.len());
    let mut total = 0.0;
    for (i, point) in points.iter().enumerate() {
        if i > 0 {
            total += (point[0] - points[i - 1][0]).hypot(point[1] - points[i - 1][1]);
        }
        lengths.push(total);
    }
    lengths.iter().map(|l| if total > 0.0 { l / total } else { 0.0 }).collect()
}

/// The model's edit of the command's channel (`heights` or `speeds` on the subdivided original
/// `dense` with `dense_speeds`) when it does what `class` asks by the least effect and half of
/// the optimiser's, else the `optimised` edit; the edit says which was kept.
fn prefer_model(
    class: CommandClass,
    (dense, dense_speeds): (&Trajectory, &[f64]),
    (heights, speeds): ModelledMotion,
    optimised: (Trajectory, Vec<f64>, MotionEdit),
) -> (Trajectory, Vec<f64>, MotionEdit) {
    let points = dense.waypoints();
    let original_heights: Vec<f64> = points.iter().map(|p| p[2]).collect();
    let (model_heights, model_speeds) = match class.channel() {
        Channel::Height => (heights, dense_speeds.to_vec()),
        _ => (original_heights.clone(), speeds),
    };
    let effect = |h: &[f64], s: &[f64]| motion_effect(class, &original_heights, dense_speeds, h, s).unwrap_or(0.0);
    let (path, optimised_speeds, edit) = optimised;
    let optimised_heights: Vec<f64> = path.waypoints().iter().map(|p| p[2]).collect();
    let model_effect = effect(&model_heights, &model_speeds);
    let kept = model_effect >= 1.0 && model_effect >= 0.5 * effect(&optimised_heights, &optimised_speeds);
    if !kept {
        let model = Some(ModelMotion { effect: model_effect, replaced: true });
        return (path, optimised_speeds, MotionEdit { model, ..edit });
    }
    let amount = match class {
        CommandClass::Higher | CommandClass::Lower => model_effect * crate::motion::HEIGHT_EFFECT_M,
        _ => 1.0 + (model_effect * crate::motion::SPEED_EFFECT).copysign(edit.asked - 1.0),
    };
    let model = Some(ModelMotion { effect: model_effect, replaced: false });
    let path = Trajectory::new(points.iter().zip(&model_heights).map(|(p, z)| [p[0], p[1], *z]).collect());
    (path, model_speeds, MotionEdit { amount, limited: None, model, ..edit })
}

#[cfg(test)]
mod tests {
    use super::mentions_an_object;

    #[test]
    fn intensities_and_the_robot_s_own_motion_are_not_objects() {
        for whole_path in ["slow down a bit", "lift the arm a little", "raise the whole path", "speed up, thanks"] {
            assert!(!mentions_an_object(whole_path), "{whole_path}");
        }
        for naming in ["slow down near the cup a bit", "go higher over my kettle", "give the vase more headroom"] {
            assert!(mentions_an_object(naming), "{naming}");
        }
    }
}
