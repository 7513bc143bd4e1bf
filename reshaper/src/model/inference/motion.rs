//! The height and speed branch of [`Reshaper`]: a command the intent probe reads as higher,
//! lower, slower or faster keeps the planar path and changes the heights or the speed profile.
//! A motion checkpoint's transformer proposes the change and [`crate::follow::motion`] keeps it
//! or replaces it by the optimiser's edit; a planar checkpoint's transformer does not run.

use std::time::Instant;

use super::{ARTICLES, ReshapeError, ReshapeOutput, Reshaper, StageTimings};
use crate::follow::motion::{ModelChannels, MotionCommand, follow_motion};
use crate::frame::PlanarFrame;
use crate::model::CommandIntent;
use crate::motion::resample_profile;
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
    "bench",
    "benchtop",
    "counter",
    "countertop",
    "worktop",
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
        let motion = MotionCommand { class: command.intent.class, intensity: command.intent.intensity, target };
        let modelled = self.model_motion(scene, trajectory, &original_speed, features.model_input())?;
        let decoded = Instant::now();
        let (path, speeds, edit) = follow_motion(scene, trajectory, &original_speed, motion, modelled.as_ref());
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

impl Reshaper {
    /// A motion checkpoint's channels for `trajectory` (with `speeds`): what it read and what it
    /// wrote, at its waypoints. `None` for a planar checkpoint.
    fn model_motion(
        &self,
        scene: &Scene,
        trajectory: &Trajectory,
        speeds: &[f64],
        text: Vec<f32>,
    ) -> Result<Option<ModelChannels>, ReshapeError> {
        if !self.checkpoint.info.model.motion() {
            return Ok(None);
        }
        let frame = PlanarFrame::for_scene_scaled(scene, self.checkpoint.info.frame);
        let input = self.model_path(&frame, trajectory, speeds);
        let output = self.run_on_scene(scene, &frame, input.clone(), text)?;
        Ok(Some(ModelChannels { input, output, model_per_metre: frame.scale() }))
    }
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
