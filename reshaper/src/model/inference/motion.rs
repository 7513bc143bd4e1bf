//! The height and speed branch of [`Reshaper`]: a command the intent probe reads as higher,
//! lower, slower or faster keeps the planar path and changes the heights or the speed profile
//! ([`crate::motion`]); the reshaping transformer, which is planar, does not run.

use std::time::Instant;

use super::{ReshapeError, ReshapeOutput, Reshaper, StageTimings};
use crate::data::Channel;
use crate::model::CommandIntent;
use crate::motion::{MOTION_SPACING_M, edit_height, edit_speed, resample_profile, subdivide, values_at};
use crate::refine::{Refinement, refine};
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

impl Reshaper {
    /// Reshapes `trajectory` (with `original_speed`, one factor per waypoint) by a height or
    /// speed command: about the named object when it names one, else along the whole path.
    pub(super) fn reshape_motion(
        &self,
        scene: &Scene,
        trajectory: &Trajectory,
        original_speed: Vec<f64>,
        command: &EncodedCommand<'_>,
        started: Instant,
    ) -> Result<ReshapeOutput, ReshapeError> {
        let encoded = Instant::now();
        let features = command.features;
        let names_object =
            command.chosen_target.is_some() || self.names_object(Some(command.intent), &features.command_embedding);
        let object_missing = self.object_missing(names_object, command.chosen_target, features.target_similarity);
        let target = names_object.then_some(features.target_index);
        let (class, intensity) = (command.intent.class, command.intent.intensity);
        let (path, speeds, edit) = if class.channel() == Channel::Height {
            let (path, at, edit) = edit_height(scene, trajectory, class, intensity, target);
            (path, values_at(&original_speed, &at), edit)
        } else {
            let (dense, at) = subdivide(trajectory, MOTION_SPACING_M);
            let carried = values_at(&original_speed, &at);
            let (profile, edit) = edit_speed(scene, &dense, &carried, class, intensity, target);
            (dense, profile, edit)
        };
        let edited = Instant::now();
        let (reshaped, refinement): (Trajectory, Refinement) = refine(scene, &path, &self.refine);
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
                decode: 0.0,
                refine: ms(encoded, refined),
                follow: ms(encoded, edited),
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
