//! The height and speed branch of [`Reshaper`]: a command the intent probe reads as higher,
//! lower, slower or faster keeps the planar path and changes the heights or the speed profile.
//! A motion checkpoint's transformer proposes the change and [`crate::follow::motion`] keeps it
//! or replaces it by the optimiser's edit; a planar checkpoint's transformer does not run.

use std::time::Instant;

use super::{ReshapeError, ReshapeOutput, Reshaper, StageTimings};
use crate::follow::motion::{ModelChannels, MotionCommand, follow_motion};
use crate::frame::PlanarFrame;
use crate::model::CommandIntent;
use crate::model::naming::mentions_a_passed_object;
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
    /// Whether its words or a name of its kind name one of the scene's labels
    /// (`names_a_label`, `nouns::label_of_kind`).
    pub(super) names_a_label: bool,
}

impl Reshaper {
    /// Whether a height or speed command is about an object rather than the whole path: its
    /// words or a name of its kind name one of the scene's labels (`names_a_label`: "by the
    /// gnome" for "garden gnome"), or the gate's probe says it names one, and a label matches or its words place an
    /// object the path passes (`passes_an_object`, from [`mentions_a_passed_object`]).
    fn motion_names_object(&self, command: &EncodedCommand<'_>, passes_an_object: bool) -> bool {
        let features = command.features;
        if command.names_a_label {
            return true;
        }
        match &self.gate {
            Some(gate) => {
                gate.names_object(&features.command_embedding) >= 0.5
                    && (!gate.no_label_matches(features.target_similarity) || passes_an_object)
            }
            None => passes_an_object,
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
        let labels: Vec<&str> = scene.objects.iter().map(|object| object.label.as_str()).collect();
        let (named, passes) = (command.names_a_label, mentions_a_passed_object(command.text));
        let names_object = command.chosen_target.is_some() || self.motion_names_object(command, passes);
        let object_missing =
            self.object_missing(passes, named, names_object, command.chosen_target, features.target_similarity);
        let target = names_object.then_some(features.target_index);
        let motion = MotionCommand { class: command.intent.class, intensity: command.intent.intensity, target };
        let modelled = self.model_motion(scene, trajectory, &original_speed, features.model_input())?;
        let decoded = Instant::now();
        let (path, speeds, edit) = follow_motion(scene, trajectory, &original_speed, motion, modelled.as_ref());
        let edited = Instant::now();
        let (reshaped, refinement) = refine(scene, &path, &self.refine, self.reach.as_ref());
        let reshaped_speed =
            if reshaped.len() == speeds.len() { speeds } else { resample_profile(&speeds, reshaped.len()) };
        let refined = Instant::now();
        let (target, unknown_target, similarities) =
            self.reading(command.text, features, &labels, object_missing.then_some(None));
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
