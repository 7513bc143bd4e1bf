//! The reshaping model (after Bucker et al. 2022): a transformer that maps an original planar
//! path, the scene's objects and a command's text features to the reshaped path; its fully
//! connected baseline; training, evaluation and the inference call the console uses.

mod augment;
mod checkpoint;
mod config;
mod direction_words;
mod distance_words;
mod error;
mod eval;
mod history;
mod inference;
mod init;
mod intensity_words;
mod intent;
mod layers;
mod lexicon;
mod motion_probe;
mod motion_words;
mod naming;
mod network;
mod nouns;
mod numbers;
mod optim;
mod plot;
mod samples;
mod target_gate;
mod train;
mod train_config;

pub use augment::Augmentation;
pub use checkpoint::{
    CONFIG_FILE, Checkpoint, CheckpointInfo, MAX_CONFIG_BYTES, WEIGHTS_FILE, read_info, save_weights, write_info,
};
pub use config::{
    Architecture, FcnConfig, MAX_CONFIG_COUNT, MAX_CONFIG_LAYERS, MAX_CONFIG_WIDTH, ModelConfig, TransformerConfig,
};
pub use direction_words::direction_class_from_words;
pub use distance_words::distance_class_from_words;
pub use error::ModelError;
pub use eval::{DEFAULT_MARGIN, EvalModel, ModelRow, PathMetrics, SplitReport, collides, evaluate_split, obeys};
pub use history::HistoryPoint;
pub use inference::{
    ObjectSimilarity, ReshapeError, ReshapeOutput, Reshaper, StageTimings, TargetObject, UnknownTarget,
};
pub use init::seeded_var_builder;
pub use intensity_words::intensity_from_words;
pub use intent::{
    CommandIntent, DenseLayer, EmbeddedCommand, INTENT_CALIBRATION_FILE, INTENT_FILE, IntentCalibration, IntentProbe,
};
pub use lexicon::lexicon_class;
pub use motion_probe::{MOTION_CALIBRATION_FILE, MOTION_PROBE_FILE, MotionProbe};
pub use motion_words::motion_class_from_words;
pub use naming::names_label;
pub use network::{FcnBaseline, ModelInput, ReshapeModel, ReshapeTransformer};
pub use plot::draw_loss_curve;
pub use samples::{ModelSamples, cached_text_features, embed_labelled_commands, load_split, precompute_text_features};
pub use target_gate::{GATE_FILE, GateCalibration, TargetGate};
pub use train::{
    DataSource, LOSS_PLOT_FILE, StepReport, TrainObserver, TrainSummary, Trainer, generate_all, parameter_count,
};
pub use train_config::{Stage, TrainConfig};

/// Every word a command can be made of that the reshaper understands: the training and probe
/// grammars' words ([`crate::data::command_words`]), the word readers' cues, idioms and nouns
/// (height and speed, direction, distance, intensity) and the words of numbers and amounts, lower
/// case, sorted, each once. The speech
/// transcriber takes them as its command vocabulary.
pub fn command_vocabulary() -> Vec<String> {
    let readers = motion_words::vocabulary()
        .chain(direction_words::vocabulary())
        .chain(distance_words::vocabulary())
        .chain(intensity_words::vocabulary())
        .chain(numbers::vocabulary())
        .map(str::to_string);
    let words: std::collections::BTreeSet<String> = crate::data::command_words().into_iter().chain(readers).collect();
    words.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_command_vocabulary_holds_the_grammars_and_the_readers_words() {
        let vocabulary = command_vocabulary();
        for word in ["further", "avoid", "higher", "rushed", "standoff", "sedately", "towards", "slightly", "crank"] {
            assert!(vocabulary.iter().any(|w| w == word), "{word}");
        }
        assert!(vocabulary.windows(2).all(|pair| pair[0] < pair[1]), "sorted, each once");
        assert!(crate::data::command_words().iter().all(|word| vocabulary.contains(word)));
    }
}
