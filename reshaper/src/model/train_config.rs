//! The settings of a training run ([`TrainConfig`], stored in every checkpoint) and its two
//! stages.

use serde::{Deserialize, Serialize};

use super::ModelError;
use super::augment::Augmentation;
use crate::data::{Channel, CommandClass};

/// The training schedule and its settings; stored in every checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainConfig {
    /// Seed of the initialisation, the batches and the augmentation.
    pub seed: u64,
    /// Samples per step.
    pub batch_size: usize,
    /// Peak learning rate of the augmented stage.
    pub learning_rate: f64,
    /// Steps of linear warm-up from 0 to `learning_rate`.
    pub warmup_steps: usize,
    /// Steps of the augmented stage (cosine decay to a tenth after the warm-up).
    pub steps: usize,
    /// Steps of the fine-tune stage (no augmentation).
    pub finetune_steps: usize,
    /// Starting learning rate of the fine-tune stage (cosine decay to a tenth).
    pub finetune_learning_rate: f64,
    /// Decoupled weight decay.
    pub weight_decay: f64,
    /// Huber loss threshold, model units.
    pub huber_delta: f64,
    /// Loss weight of closer / further samples relative to direction samples (a distance
    /// command's reshape moves the path far less than a direction command's, so unweighted
    /// its signal drowns); weights are normalised to mean 1 per batch.
    pub distance_weight: f64,
    /// Loss weight of height and speed samples relative to direction samples (their edits are a
    /// few centimetres or tens of percent, small beside a planar reshape); 1 in runs made
    /// before it.
    #[serde(default = "unit_weight")]
    pub motion_weight: f64,
    /// Standard deviation (model units) of Gaussian noise added to the previous waypoints the
    /// decoder reads under teacher forcing (not to the targets), so that it learns to recover
    /// from its own errors when generating.
    #[serde(default)]
    pub decoder_input_noise: f64,
    /// Fraction of each batch whose decoder reads the model's own free-running decoding
    /// (computed without gradient) instead of the target's waypoints (scheduled sampling), so
    /// that generation is trained on the errors it makes itself.
    #[serde(default)]
    pub self_feed: f64,
    /// Global gradient-norm clip (0: none).
    pub gradient_clip: f64,
    /// Steps between validations (and resumable snapshots).
    pub eval_every: usize,
    /// Validations without improvement that end a stage early.
    pub patience: usize,
    /// Validation samples decoded free-running at each validation (model selection metric).
    pub validation_generation_samples: usize,
    /// The augmented stage's transforms.
    pub augmentation: Augmentation,
    /// A checkpoint directory (same model configuration) whose weights the run starts from
    /// instead of the seeded initialisation: a fine-tune.
    #[serde(default)]
    pub init_from: Option<String>,
}

impl TrainConfig {
    /// The loss weight of a sample of `class`: the distance weight for closer and further, the
    /// motion weight for height and speed, 1 for directions.
    pub fn loss_weight(&self, class: CommandClass) -> f64 {
        match class.channel() {
            Channel::Height | Channel::Speed => self.motion_weight,
            Channel::Plane if class.has_target() => self.distance_weight,
            Channel::Plane => 1.0,
        }
    }

    /// Checks the settings, naming the first bad one.
    pub fn validate(&self) -> Result<(), ModelError> {
        let bad = |field: &'static str, value: String, rule: &'static str| {
            Err(ModelError::BadTrainSetting { field, value, rule })
        };
        if self.batch_size == 0 {
            return bad("batch_size", "0".into(), "at least 1");
        }
        if !(self.learning_rate > 0.0 && self.learning_rate.is_finite()) {
            return bad("learning_rate", self.learning_rate.to_string(), "positive");
        }
        if !(self.finetune_learning_rate > 0.0 && self.finetune_learning_rate.is_finite()) {
            return bad("finetune_learning_rate", self.finetune_learning_rate.to_string(), "positive");
        }
        if self.steps + self.finetune_steps == 0 {
            return bad("steps", "0".into(), "at least 1 step in total");
        }
        if self.eval_every == 0 {
            return bad("eval_every", "0".into(), "at least 1");
        }
        if !(self.distance_weight > 0.0 && self.distance_weight.is_finite()) {
            return bad("distance_weight", self.distance_weight.to_string(), "positive");
        }
        if !(self.motion_weight > 0.0 && self.motion_weight.is_finite()) {
            return bad("motion_weight", self.motion_weight.to_string(), "positive");
        }
        if !(0.0..=1.0).contains(&self.self_feed) {
            return bad("self_feed", self.self_feed.to_string(), "between 0 and 1");
        }
        if !self.huber_delta.is_finite() || self.huber_delta <= 0.0 {
            return bad("huber_delta", self.huber_delta.to_string(), "positive");
        }
        let a = &self.augmentation;
        if !(a.min_scale > 0.0 && a.min_scale <= a.max_scale) {
            return bad("augmentation.min_scale", a.min_scale.to_string(), "positive and at most max_scale");
        }
        Ok(())
    }

    /// The learning rate at `step` of `stage`, which began at `stage_start`.
    pub(super) fn learning_rate_at(&self, stage: Stage, step: usize, stage_start: usize) -> f64 {
        let (peak, warmup, length) = match stage {
            Stage::Augmented => (self.learning_rate, self.warmup_steps, self.steps),
            Stage::FineTune => (self.finetune_learning_rate, 0, self.finetune_steps),
        };
        let local = step - stage_start;
        if local < warmup {
            return peak * (local + 1) as f64 / warmup as f64;
        }
        let progress = (local - warmup) as f64 / (length.saturating_sub(warmup)).max(1) as f64;
        let cosine = 0.5 * (1.0 + (std::f64::consts::PI * progress.min(1.0)).cos());
        peak * (0.1 + 0.9 * cosine)
    }
}

/// The two stages of training.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// Rotation, mirroring and scaling augmentation.
    Augmented,
    /// No augmentation, lower learning rate.
    FineTune,
}

/// The loss weight of runs made before a weight existed.
fn unit_weight() -> f64 {
    1.0
}

#[cfg(test)]
mod tests {
    use super::TrainConfig;
    use crate::data::CommandClass;

    /// A run's settings as a checkpoint made before the motion weight recorded them.
    const BEFORE_MOTION_WEIGHT: &str = r#"{"seed": 0, "batch_size": 64, "learning_rate": 0.0002,
        "warmup_steps": 50, "steps": 1000, "finetune_steps": 400, "finetune_learning_rate": 0.0001,
        "weight_decay": 0.01, "huber_delta": 0.08, "distance_weight": 5.0, "gradient_clip": 1.0,
        "eval_every": 250, "patience": 0, "validation_generation_samples": 256,
        "augmentation": {"rotate": true, "mirror": true, "min_scale": 1.0, "max_scale": 1.0}}"#;

    #[test]
    fn runs_made_before_the_motion_weight_weigh_height_and_speed_samples_as_directions() {
        let config: TrainConfig = serde_json::from_str(BEFORE_MOTION_WEIGHT).unwrap();
        assert_eq!(config.motion_weight, 1.0);
        assert_eq!(config.loss_weight(CommandClass::Higher), config.loss_weight(CommandClass::Left));
        let weighted = TrainConfig { motion_weight: 3.0, ..config.clone() };
        weighted.validate().unwrap();
        for class in CommandClass::MOTION {
            assert_eq!(weighted.loss_weight(class), 3.0, "{class}");
        }
        assert_eq!(weighted.loss_weight(CommandClass::Closer), 5.0);
        assert_eq!(weighted.loss_weight(CommandClass::Back), 1.0);
        assert!(TrainConfig { motion_weight: 0.0, ..config }.validate().is_err());
    }
}
