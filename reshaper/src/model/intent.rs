//! What a command asks for, read from its sentence embedding: the command class (closer,
//! further or a direction) and its intensity ("a bit", plain, "much"), by a small network (one
//! hidden ReLU layer shared by a softmax head for each).
//!
//! It is fitted after training on the train split's commands (each distinct command once, with
//! a little Gaussian noise on the embedding so that nearby phrasings read alike) and measured on
//! the validation split. [`Reshaper`](super::Reshaper) uses the intent to check the model's
//! edit: an edit that goes the wrong way, or moves the path less than the intensity asks, is
//! completed by the optimiser (see [`crate::follow`]).

use std::collections::{HashMap, HashSet};
use std::path::Path;

use candle_core::{DType, Device, Module, Tensor};
use candle_nn::{Linear, Optimizer, VarMap};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::ModelError;
use super::direction_words::direction_class_from_words;
use super::distance_words::distance_class_from_words;
use super::init::{seeded_var_builder, standard_normal};
use super::intensity_words::intensity_from_words;
use super::layers::{lecun, linear};
use super::samples::ModelSamples;
use crate::data::{Channel, CommandClass, Intensity};

/// The probe's weights in a checkpoint directory (f16 safetensors).
pub const INTENT_FILE: &str = "intent_probe.safetensors";
/// How well the probe read the calibration split, beside its weights (JSON).
pub const INTENT_CALIBRATION_FILE: &str = "intent_probe.json";
/// The probe's layers, by tensor name prefix.
const LAYER_NAMES: [&str; 3] = ["hidden", "classes", "intensities"];

/// Width of the hidden layer.
const HIDDEN: usize = 256;
/// Mini-batch steps of the fit.
const FIT_STEPS: usize = 3_000;
/// Commands per mini-batch.
const BATCH: usize = 256;
/// AdamW learning rate.
const LEARNING_RATE: f64 = 1e-3;
/// AdamW weight decay.
const WEIGHT_DECAY: f64 = 1e-3;
/// Standard deviation of the noise added to each (unit-length) embedding while fitting.
const EMBEDDING_NOISE: f32 = 0.02;
/// Seed of the initialisation and of the batches.
const FIT_SEED: u64 = 7;

/// `intent` with the intensity `command`'s words say ([`intensity_from_words`]: "a bit",
/// "much", "by a wide margin"), at [`WORDS_CLASS_PROBABILITY`], where they say one.
pub(super) fn with_intensity_words(intent: CommandIntent, command: &str) -> CommandIntent {
    match intensity_from_words(command) {
        Some(intensity) => CommandIntent { intensity, intensity_probability: WORDS_CLASS_PROBABILITY, ..intent },
        None => intent,
    }
}

/// The class probability of a direction the command's words decide: above the follow step's
/// "trust the model below" (0.8), so the step acts on it.
const WORDS_CLASS_PROBABILITY: f32 = 0.9;

/// A dense layer: one weight row per output.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseLayer {
    /// (outputs, inputs), row-major by output.
    pub weights: Vec<Vec<f32>>,
    /// One bias per output.
    pub bias: Vec<f32>,
}

impl DenseLayer {
    /// `weights · input + bias`.
    pub fn apply(&self, input: &[f32]) -> Vec<f32> {
        self.weights.iter().zip(&self.bias).map(|(w, b)| dot(w, input) + b).collect()
    }

    fn from_linear(layer: &Linear) -> candle_core::Result<DenseLayer> {
        let bias = layer.bias().map_or(Ok(Vec::new()), |b| b.to_vec1::<f32>())?;
        Ok(DenseLayer { weights: layer.weight().to_vec2::<f32>()?, bias })
    }

    /// The layer's weight and bias tensors in f16, named `<name>.weight` and `<name>.bias`.
    fn tensors(&self, name: &str) -> candle_core::Result<Vec<(String, Tensor)>> {
        let device = Device::Cpu;
        let weight = Tensor::new(self.weights.clone(), &device)?.to_dtype(DType::F16)?;
        let bias = Tensor::new(self.bias.as_slice(), &device)?.to_dtype(DType::F16)?;
        Ok(vec![(format!("{name}.weight"), weight), (format!("{name}.bias"), bias)])
    }

    /// The layer `name` from `tensors` (as [`tensors`](Self::tensors) wrote it).
    fn from_tensors(tensors: &HashMap<String, Tensor>, name: &str) -> candle_core::Result<DenseLayer> {
        let get = |part: &str| {
            tensors
                .get(&format!("{name}.{part}"))
                .ok_or_else(|| candle_core::Error::Msg(format!("no tensor {name}.{part}")))?
                .to_dtype(DType::F32)
        };
        Ok(DenseLayer { weights: get("weight")?.to_vec2::<f32>()?, bias: get("bias")?.to_vec1::<f32>()? })
    }

    fn inputs(&self) -> usize {
        self.weights.first().map_or(0, Vec::len)
    }
}

/// How well the probes read the calibration split.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct IntentCalibration {
    /// Commands measured.
    pub commands: usize,
    /// Share whose class was read right.
    pub class_accuracy: f64,
    /// Share whose intensity was read right.
    pub intensity_accuracy: f64,
    /// Commands of each class (rows, [`CommandClass::ALL`] order) read as each class (columns).
    #[serde(default)]
    pub class_confusion: Vec<Vec<usize>>,
}

/// A command's sentence embedding with the class and intensity it says: a fitting row that
/// comes from text alone, not from a dataset split.
#[derive(Debug, Clone, PartialEq)]
pub struct EmbeddedCommand {
    /// The sentence embedding (unit length).
    pub embedding: Vec<f32>,
    /// What the command asks for.
    pub class: CommandClass,
    /// How strongly.
    pub intensity: Intensity,
    /// Whether it names an object.
    pub names_object: bool,
}

/// The fitted probe, stored beside a checkpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct IntentProbe {
    /// The shared hidden layer over the sentence embedding (ReLU after it).
    pub hidden: DenseLayer,
    /// Logits over [`CommandClass::ALL`] (or, fitted before the height and speed classes, over
    /// [`CommandClass::PLANAR`]), in that order.
    pub classes: DenseLayer,
    /// Logits over [`Intensity::ALL`], in that order.
    pub intensities: DenseLayer,
    /// Measured on the calibration split.
    pub calibration: IntentCalibration,
}

/// What one command asks for, as the probes read it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CommandIntent {
    /// The most probable class.
    pub class: CommandClass,
    /// Its probability.
    pub class_probability: f32,
    /// The most probable intensity.
    pub intensity: Intensity,
    /// Its probability.
    pub intensity_probability: f32,
    /// The second most probable class.
    pub runner_up: CommandClass,
    /// Its probability.
    pub runner_up_probability: f32,
}

impl IntentProbe {
    /// The probe stored in checkpoint `dir`, if one was fitted.
    pub fn load(dir: &Path) -> Result<Option<IntentProbe>, ModelError> {
        IntentProbe::load_files(dir, [INTENT_FILE, INTENT_CALIBRATION_FILE], CommandClass::PLANAR.len())
    }

    /// The probe in `files` (weights, calibration) of `dir` with `class_count` classes, if there.
    pub(super) fn load_files(
        dir: &Path,
        files: [&str; 2],
        class_count: usize,
    ) -> Result<Option<IntentProbe>, ModelError> {
        let path = dir.join(files[0]);
        if !path.exists() {
            return Ok(None);
        }
        let tensors = candle_core::safetensors::load(&path, &Device::Cpu).map_err(ModelError::checkpoint(&path))?;
        let layer = |name: &str| DenseLayer::from_tensors(&tensors, name).map_err(ModelError::checkpoint(&path));
        let (hidden, classes, intensities) = (layer(LAYER_NAMES[0])?, layer(LAYER_NAMES[1])?, layer(LAYER_NAMES[2])?);
        let shapes_fit = classes.weights.len() == class_count
            && intensities.weights.len() == Intensity::ALL.len()
            && classes.inputs() == hidden.weights.len()
            && intensities.inputs() == hidden.weights.len()
            && hidden.bias.len() == hidden.weights.len();
        if !shapes_fit {
            return Err(ModelError::Shape {
                what: "intent probe outputs",
                got: classes.weights.len(),
                expected: class_count,
                unit: "classes",
            });
        }
        let calibration_path = dir.join(files[1]);
        let text = std::fs::read_to_string(&calibration_path).map_err(ModelError::checkpoint(&calibration_path))?;
        let calibration = serde_json::from_str(&text).map_err(ModelError::checkpoint(&calibration_path))?;
        Ok(Some(IntentProbe { hidden, classes, intensities, calibration }))
    }

    /// Writes the probe into checkpoint `dir`: weights in f16, calibration beside them.
    pub fn save(&self, dir: &Path) -> Result<(), ModelError> {
        self.save_files(dir, [INTENT_FILE, INTENT_CALIBRATION_FILE])
    }

    /// Writes the probe into `files` (weights, calibration) of `dir`.
    pub(super) fn save_files(&self, dir: &Path, files: [&str; 2]) -> Result<(), ModelError> {
        let path = dir.join(files[0]);
        let layers = [&self.hidden, &self.classes, &self.intensities];
        let mut tensors = HashMap::new();
        for (layer, name) in layers.iter().zip(LAYER_NAMES) {
            tensors.extend(layer.tensors(name).map_err(ModelError::checkpoint(&path))?);
        }
        candle_core::safetensors::save(&tensors, &path).map_err(ModelError::checkpoint(&path))?;
        let calibration_path = dir.join(files[1]);
        let text =
            serde_json::to_string_pretty(&self.calibration).map_err(ModelError::checkpoint(&calibration_path))?;
        std::fs::write(&calibration_path, text + "\n").map_err(ModelError::checkpoint(&calibration_path))
    }

    /// The input width the probe expects (the sentence embedding's).
    pub fn input_dim(&self) -> usize {
        self.hidden.inputs()
    }

    /// The probabilities of each class slot and of each intensity (in [`Intensity::ALL`] order).
    pub(super) fn probabilities(&self, embedding: &[f32]) -> (Vec<f32>, Vec<f32>) {
        let hidden: Vec<f32> = self.hidden.apply(embedding).into_iter().map(|x| x.max(0.0)).collect();
        (softmax(&self.classes.apply(&hidden)), softmax(&self.intensities.apply(&hidden)))
    }

    /// Reads the intent of a command from its sentence embedding.
    pub fn read(&self, embedding: &[f32]) -> CommandIntent {
        let (mut classes, intensities) = self.probabilities(embedding);
        let (class, class_probability) = most_probable(&classes);
        classes[class] = f32::MIN;
        let (runner_up, runner_up_probability) = most_probable(&classes);
        let (intensity, intensity_probability) = most_probable(&intensities);
        CommandIntent {
            class: CommandClass::ALL[class],
            class_probability,
            intensity: Intensity::ALL[intensity],
            intensity_probability,
            runner_up: CommandClass::ALL[runner_up],
            runner_up_probability,
        }
    }

    /// [`Self::read`], decided by `command`'s words where they say a direction
    /// ([`direction_class_from_words`]), or where the probe read a distance class and the words
    /// say closer or further ([`distance_class_from_words`]: "not so close" is further, "you're
    /// miles from the cup" closer): the class becomes the words', with the probe's probability
    /// of the two distance classes together (its reading of a distance command, the way the
    /// words say) and a runner-up of another kind. An intensity the words say is theirs
    /// ([`with_intensity_words`]).
    pub fn read_command(&self, embedding: &[f32], command: &str) -> CommandIntent {
        with_intensity_words(self.read_class(embedding, command), command)
    }

    /// [`Self::read_command`] before the intensity words.
    fn read_class(&self, embedding: &[f32], command: &str) -> CommandIntent {
        let intent = self.read(embedding);
        if let Some(class) = direction_class_from_words(command) {
            return self.decided_by_words(embedding, intent, class, &[class], |_| WORDS_CLASS_PROBABILITY);
        }
        let Some(class) = distance_class_from_words(command) else { return intent };
        if !intent.class.has_target() {
            return intent;
        }
        let distance = [CommandClass::Closer, CommandClass::Further];
        self.decided_by_words(embedding, intent, class, &distance, |classes| {
            distance.iter().map(|&c| classes[class_slot(c)]).sum()
        })
    }

    /// `intent` with the `class` its command's words say, among the classes of `kind` (the two
    /// distance classes, or the direction itself), at `class_probability` of the probe's class
    /// probabilities; the runner-up is the probe's most probable class outside `kind`. A
    /// direction is said in words no training grammar has ("towards me", "don't drift so far
    /// right"), so it takes [`WORDS_CLASS_PROBABILITY`]; closer or further the probe's
    /// probability of the two together (its reading of a distance command, the way the words say).
    fn decided_by_words(
        &self,
        embedding: &[f32],
        intent: CommandIntent,
        class: CommandClass,
        kind: &[CommandClass],
        class_probability: impl FnOnce(&[f32]) -> f32,
    ) -> CommandIntent {
        let (mut classes, _) = self.probabilities(embedding);
        let class_probability = class_probability(&classes);
        for &other in kind {
            classes[class_slot(other)] = f32::MIN;
        }
        let (runner_up, runner_up_probability) = most_probable(&classes);
        CommandIntent {
            class,
            class_probability,
            runner_up: CommandClass::ALL[runner_up],
            runner_up_probability,
            ..intent
        }
    }

    /// Fits the probe on `train` (each distinct command once) and the `extra` commands (text
    /// alone, such as the probe grammar's), and measures it on `calibration`.
    pub fn fit(
        train: &ModelSamples,
        extra: &[EmbeddedCommand],
        calibration: &ModelSamples,
    ) -> Result<IntentProbe, ModelError> {
        let dim = train.text_dim - train.max_objects;
        // Height and speed commands are the motion probe's (`super::motion_probe`).
        let mut rows: Vec<_> =
            distinct_commands(train, dim).into_iter().filter(|row| row.1.channel() == Channel::Plane).collect();
        let planar = extra.iter().filter(|c| c.class.channel() == Channel::Plane);
        rows.extend(planar.map(|c| (c.embedding.as_slice(), c.class, c.intensity)));
        check_widths(rows.iter().map(|row| row.0), dim)?;
        let slots: Vec<(&[f32], usize, usize)> =
            rows.iter().map(|&(e, class, intensity)| (e, class_slot(class), intensity_slot(intensity))).collect();
        let (hidden, classes, intensities) = fit_network(&slots, dim, CommandClass::PLANAR.len())
            .map_err(ModelError::tensor("fitting the intent probe"))?;
        let mut probe = IntentProbe { hidden, classes, intensities, calibration: IntentCalibration::default() };
        probe.calibration = probe.measure(calibration);
        Ok(probe)
    }

    /// How well the probes read the planar commands of `samples`.
    pub fn measure(&self, samples: &ModelSamples) -> IntentCalibration {
        let dim = samples.text_dim - samples.max_objects;
        let planar = (0..samples.len()).filter(|&i| samples.class[i].channel() == Channel::Plane);
        self.measure_slots(planar.map(|i| {
            let embedding = &samples.text[i * samples.text_dim..i * samples.text_dim + dim];
            (embedding, class_slot(samples.class[i]), intensity_slot(samples.intensity[i]))
        }))
    }

    /// How well the probes read rows of (embedding, class slot, intensity slot).
    pub(super) fn measure_slots<'a>(&self, rows: impl Iterator<Item = (&'a [f32], usize, usize)>) -> IntentCalibration {
        let (mut commands, mut classes, mut intensities) = (0usize, 0usize, 0usize);
        let count = self.classes.weights.len();
        let mut class_confusion = vec![vec![0usize; count]; count];
        for (embedding, class, intensity) in rows {
            let (class_p, intensity_p) = self.probabilities(embedding);
            let (read, read_intensity) = (most_probable(&class_p).0, most_probable(&intensity_p).0);
            if let Some(row) = class_confusion.get_mut(class) {
                row[read] += 1;
            }
            classes += usize::from(read == class);
            intensities += usize::from(read_intensity == intensity);
            commands += 1;
        }
        let share = |hits: usize| if commands == 0 { 0.0 } else { hits as f64 / commands as f64 };
        IntentCalibration {
            commands,
            class_accuracy: share(classes),
            intensity_accuracy: share(intensities),
            class_confusion,
        }
    }
}

/// Each distinct command of `samples` once: its embedding, class and intensity.
pub(super) fn distinct_commands(samples: &ModelSamples, dim: usize) -> Vec<(&[f32], CommandClass, Intensity)> {
    let mut seen: HashSet<Vec<u32>> = HashSet::new();
    let mut rows = Vec::new();
    for i in 0..samples.len() {
        let embedding = &samples.text[i * samples.text_dim..i * samples.text_dim + dim];
        if seen.insert(embedding.iter().map(|x| x.to_bits()).collect()) {
            rows.push((embedding, samples.class[i], samples.intensity[i]));
        }
    }
    rows
}

/// Refuses the first embedding whose width is not `dim`.
pub(super) fn check_widths<'a>(mut embeddings: impl Iterator<Item = &'a [f32]>, dim: usize) -> Result<(), ModelError> {
    match embeddings.find(|e| e.len() != dim) {
        Some(embedding) => Err(ModelError::Shape {
            what: "extra command embedding",
            got: embedding.len(),
            expected: dim,
            unit: "values",
        }),
        None => Ok(()),
    }
}

/// Fits the hidden layer and both heads (`class_count` classes) by AdamW on the summed
/// cross-entropies, over mini-batches of `rows` (embedding, class slot, intensity slot) with
/// noise on the embeddings.
pub(super) fn fit_network(
    rows: &[(&[f32], usize, usize)],
    dim: usize,
    class_count: usize,
) -> candle_core::Result<(DenseLayer, DenseLayer, DenseLayer)> {
    let device = Device::Cpu;
    let varmap = VarMap::new();
    let vb = seeded_var_builder(&varmap, FIT_SEED, &device);
    let hidden = linear(dim, HIDDEN, (2.0f64).sqrt() * lecun(dim), vb.pp("hidden"))?;
    let classes = linear(HIDDEN, class_count, lecun(HIDDEN), vb.pp("classes"))?;
    let intensities = linear(HIDDEN, Intensity::ALL.len(), lecun(HIDDEN), vb.pp("intensities"))?;
    let params = candle_nn::ParamsAdamW { lr: LEARNING_RATE, weight_decay: WEIGHT_DECAY, ..Default::default() };
    let mut optimizer = candle_nn::AdamW::new(varmap.all_vars(), params)?;
    let mut rng = ChaCha8Rng::seed_from_u64(FIT_SEED);
    let batch = BATCH.min(rows.len().max(1));
    for _ in 0..FIT_STEPS {
        let mut inputs = Vec::with_capacity(batch * dim);
        let (mut class_ids, mut intensity_ids) = (Vec::with_capacity(batch), Vec::with_capacity(batch));
        for _ in 0..batch {
            let (embedding, class, intensity) = rows[rng.random_range(0..rows.len())];
            inputs.extend(embedding.iter().map(|x| x + EMBEDDING_NOISE * standard_normal(&mut rng) as f32));
            class_ids.push(class as u32);
            intensity_ids.push(intensity as u32);
        }
        let x = Tensor::from_vec(inputs, (batch, dim), &device)?;
        let h = hidden.forward(&x)?.relu()?;
        let class_loss =
            candle_nn::loss::cross_entropy(&classes.forward(&h)?, &Tensor::from_vec(class_ids, batch, &device)?)?;
        let intensity_loss = candle_nn::loss::cross_entropy(
            &intensities.forward(&h)?,
            &Tensor::from_vec(intensity_ids, batch, &device)?,
        )?;
        optimizer.backward_step(&(class_loss + intensity_loss)?)?;
    }
    Ok((DenseLayer::from_linear(&hidden)?, DenseLayer::from_linear(&classes)?, DenseLayer::from_linear(&intensities)?))
}

fn class_slot(class: CommandClass) -> usize {
    class.index() as usize
}

pub(super) fn intensity_slot(intensity: Intensity) -> usize {
    Intensity::ALL.iter().position(|&i| i == intensity).unwrap_or(0)
}

pub(super) fn most_probable(probabilities: &[f32]) -> (usize, f32) {
    probabilities.iter().copied().enumerate().fold((0, f32::MIN), |best, (i, p)| if p > best.1 { (i, p) } else { best })
}

fn softmax(logits: &[f32]) -> Vec<f32> {
    let top = logits.iter().copied().fold(f32::MIN, f32::max);
    let exps: Vec<f32> = logits.iter().map(|l| (l - top).exp()).collect();
    let total: f32 = exps.iter().sum();
    exps.iter().map(|e| e / total).collect()
}

fn dot(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn softmax_sums_to_one_and_keeps_the_order() {
        let p = softmax(&[2.0, -1.0, 0.5]);
        assert!((p.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        assert_eq!(most_probable(&p).0, 0);
    }

    #[test]
    fn a_fitted_network_reads_separable_commands() {
        let basis = |i: usize| -> Vec<f32> { (0..8).map(|j| if j == i { 1.0 } else { 0.0 }).collect() };
        let embeddings: Vec<Vec<f32>> = (0..6).map(basis).collect();
        let rows: Vec<(&[f32], CommandClass, Intensity)> = embeddings
            .iter()
            .zip(CommandClass::PLANAR)
            .enumerate()
            .map(|(i, (e, class))| (e.as_slice(), class, Intensity::ALL[i % 3]))
            .collect();
        let slots: Vec<(&[f32], usize, usize)> =
            rows.iter().map(|&(e, c, i)| (e, class_slot(c), intensity_slot(i))).collect();
        let (hidden, classes, intensities) = fit_network(&slots, 8, 6).expect("fits");
        let fitted = IntentProbe {
            hidden,
            classes,
            intensities,
            calibration: IntentCalibration {
                commands: 6,
                class_accuracy: 1.0,
                intensity_accuracy: 1.0,
                class_confusion: Vec::new(),
            },
        };
        let dir = tempfile::tempdir().expect("a temporary directory");
        fitted.save(dir.path()).expect("saves");
        let probe = IntentProbe::load(dir.path()).expect("loads").expect("is there");
        assert_eq!((probe.input_dim(), probe.calibration.commands), (8, 6));
        for (embedding, class, intensity) in rows {
            let intent = probe.read(embedding);
            assert_eq!((intent.class, intent.intensity), (class, intensity), "{intent:?}");
            assert!(intent.class_probability > 0.5, "{intent:?}");
        }
    }
}
