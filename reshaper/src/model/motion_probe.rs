//! The motion probe: does a command ask for a height or speed change (higher, lower, slower,
//! faster) rather than a planar one, and how strongly. It has the intent probe's network (one
//! hidden ReLU layer and two softmax heads over the sentence embedding) with five classes —
//! "planar" and the four height and speed classes — so the planar intent probe stays as it was
//! fitted, and reads only the commands this probe leaves to it.
//!
//! It is fitted on the train split's distinct commands and the probe grammar's (all planar) and
//! the height and speed training grammar's sentences, and measured on the validation split
//! (commands it must leave to the planar probe) and the held-out height and speed grammar.

use std::path::Path;

use super::ModelError;
use super::direction_words::direction_class_from_words;
use super::distance_words::read_distance_words;
use super::intent::{
    CommandIntent, EmbeddedCommand, IntentCalibration, IntentProbe, check_widths, distinct_commands, fit_network,
    intensity_slot, most_probable, with_intensity_words,
};
use super::lexicon::lexicon_class;
use super::motion_words::motion_class_from_words;
use super::samples::ModelSamples;
use crate::data::{CommandClass, Intensity};
use crate::follow::MIN_CLASS_PROBABILITY;

/// The probe's weights in a checkpoint directory (f16 safetensors).
pub const MOTION_PROBE_FILE: &str = "motion_probe.safetensors";
/// How well the probe read its calibration commands, beside its weights (JSON).
pub const MOTION_CALIBRATION_FILE: &str = "motion_probe.json";

/// The class slot of planar commands; slots 1.. are [`CommandClass::MOTION`] in order.
const PLANAR_SLOT: usize = 0;
/// Class slots: planar and the four height and speed classes.
const SLOTS: usize = 1 + CommandClass::MOTION.len();

/// The fitted motion probe, stored beside a checkpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionProbe {
    network: IntentProbe,
}

fn slot(class: CommandClass) -> usize {
    CommandClass::MOTION.iter().position(|&c| c == class).map_or(PLANAR_SLOT, |i| i + 1)
}

impl MotionProbe {
    /// The probe stored in checkpoint `dir`, if one was fitted.
    pub fn load(dir: &Path) -> Result<Option<MotionProbe>, ModelError> {
        let network = IntentProbe::load_files(dir, [MOTION_PROBE_FILE, MOTION_CALIBRATION_FILE], SLOTS)?;
        Ok(network.map(|network| MotionProbe { network }))
    }

    /// Writes the probe into checkpoint `dir`: weights in f16, calibration beside them.
    pub fn save(&self, dir: &Path) -> Result<(), ModelError> {
        self.network.save_files(dir, [MOTION_PROBE_FILE, MOTION_CALIBRATION_FILE])
    }

    /// The input width the probe expects (the sentence embedding's).
    pub fn input_dim(&self) -> usize {
        self.network.input_dim()
    }

    /// How well it read its calibration commands.
    pub fn calibration(&self) -> &IntentCalibration {
        &self.network.calibration
    }

    /// The height or speed intent of a command, when the probe reads one with a probability of
    /// at least [`MIN_CLASS_PROBABILITY`]; `None` leaves the command to the planar probe.
    pub fn read(&self, embedding: &[f32]) -> Option<CommandIntent> {
        let (classes, intensities) = self.network.probabilities(embedding);
        let (best, class_probability) = most_probable(&classes);
        if best == PLANAR_SLOT || class_probability < MIN_CLASS_PROBABILITY {
            return None;
        }
        Some(intent_at(classes, &intensities, best))
    }

    /// The height or speed intent of `command` in a scene with objects `labels`: what its words ask for
    /// ([`motion_class_from_words`]) when they ask for one, with the probe's own probability for
    /// that class and its intensity reading, else [`Self::read`] (or nothing where its words say
    /// a direction, or closer or further in more than a place word). The words win where the probe
    /// reads another class, or none: the probe was fitted on two grammars' sentences, the words
    /// cover an operator's everyday ones and negations ("don't rush"). An intensity the words say
    /// is theirs.
    pub fn read_command(&self, embedding: &[f32], command: &str, labels: &[&str]) -> Option<CommandIntent> {
        let distance = read_distance_words(command);
        // "easy round the gin, give it some room": further in more than a place word outweighs a
        // speed.
        let further = distance.is_some_and(|words| words.beyond_place_words && words.class == CommandClass::Further);
        let speed = |class: &CommandClass| matches!(class, CommandClass::Slower | CommandClass::Faster);
        let class = match motion_class_from_words(command, labels).filter(|class| !(further && speed(class))) {
            Some(class) => class,
            None => {
                // Closer or further said in more than a place word ("shave past the can", not
                // "near the cup"), or a direction, is a planar command, not a height or speed
                // change.
                let distance = distance.is_some_and(|words| words.beyond_place_words);
                if distance || direction_class_from_words(command).is_some() {
                    return None;
                }
                // A word of moving slowly or fast, up or down that only the lexicon knows ("mosey
                // past the jar"): the embedding does not say it, so the probe cannot read it.
                let Some(class) = lexicon_class(command, labels) else {
                    return self.read(embedding).map(|intent| with_intensity_words(intent, command));
                };
                class
            }
        };
        let (classes, intensities) = self.network.probabilities(embedding);
        Some(with_intensity_words(intent_at(classes, &intensities, slot(class)), command))
    }

    /// Fits the probe on `train` (each distinct command once, with its class: planar, or height
    /// and speed in a dataset that has them) and `extra` (text alone: planar and height and
    /// speed sentences), and measures it on `calibration` (the validation split, each command
    /// against its class) and `held_out` (height and speed sentences never fitted on).
    pub fn fit(
        train: &ModelSamples,
        extra: &[EmbeddedCommand],
        calibration: &ModelSamples,
        held_out: &[EmbeddedCommand],
    ) -> Result<(MotionProbe, IntentCalibration), ModelError> {
        let dim = train.text_dim - train.max_objects;
        let mut rows: Vec<(&[f32], usize, usize)> = distinct_commands(train, dim)
            .into_iter()
            .map(|(embedding, class, intensity)| (embedding, slot(class), intensity_slot(intensity)))
            .collect();
        rows.extend(extra.iter().map(|c| (c.embedding.as_slice(), slot(c.class), intensity_slot(c.intensity))));
        check_widths(rows.iter().map(|row| row.0), dim)?;
        let (hidden, classes, intensities) =
            fit_network(&rows, dim, SLOTS).map_err(ModelError::tensor("fitting the motion probe"))?;
        let mut network = IntentProbe { hidden, classes, intensities, calibration: IntentCalibration::default() };
        network.calibration = network.measure_slots((0..calibration.len()).map(|i| {
            let start = i * calibration.text_dim;
            (
                &calibration.text[start..start + dim],
                slot(calibration.class[i]),
                intensity_slot(calibration.intensity[i]),
            )
        }));
        let held_out_reading = network.measure_slots(
            held_out.iter().map(|c| (c.embedding.as_slice(), slot(c.class), intensity_slot(c.intensity))),
        );
        Ok((MotionProbe { network }, held_out_reading))
    }
}

/// The intent of the height or speed class in probe slot `slot` (of `classes`, the probe's class
/// probabilities): its probability, the most probable other height or speed class and the most
/// probable of `intensities`.
fn intent_at(mut classes: Vec<f32>, intensities: &[f32], slot: usize) -> CommandIntent {
    let class_probability = classes[slot];
    classes[slot] = f32::MIN;
    classes[PLANAR_SLOT] = f32::MIN;
    let (runner_up, runner_up_probability) = most_probable(&classes);
    let (intensity, intensity_probability) = most_probable(intensities);
    CommandIntent {
        class: CommandClass::MOTION[slot - 1],
        class_probability,
        intensity: Intensity::ALL[intensity],
        intensity_probability,
        runner_up: CommandClass::MOTION[runner_up - 1],
        runner_up_probability,
    }
}
