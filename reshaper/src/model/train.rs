//! Training: AdamW with linear warm-up then cosine decay, Huber loss (MSE reported too), an
//! augmented stage followed by a fine-tune stage, validation-based early stopping,
//! checkpoints, resumption and a loss-curve plot.
//!
//! The fine-tune stage trains on un-augmented samples in the table frame, the frame inference
//! uses. (The paper fine-tuned in a frame with start and goal fixed to two corners; that frame
//! rotates the operator's left/right/front/back away from the model axes, so direction
//! commands would lose their meaning.)

use std::path::{Path, PathBuf};
use std::time::Instant;

use candle_core::{DType, Device, Tensor};
use candle_nn::VarMap;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::checkpoint::{CONFIG_FILE, CheckpointInfo, WEIGHTS_FILE, save_weights, write_info};
use super::history::HistoryPoint;
use super::init::standard_normal;
use super::optim::AdamW;
use super::plot::draw_loss_curve;
use super::samples::ModelSamples;
use super::train_config::{Stage, TrainConfig};
use super::{ModelConfig, ModelError, ReshapeModel, seeded_var_builder};

/// Samples per batch when only evaluating.
pub(crate) const EVAL_BATCH: usize = 256;

/// One optimizer step, as reported to the observer.
#[derive(Debug, Clone, Copy)]
pub struct StepReport {
    /// Steps done (1-based).
    pub step: usize,
    /// Steps planned in both stages.
    pub total_steps: usize,
    /// The stage.
    pub stage: Stage,
    /// Huber loss of the batch.
    pub loss: f64,
    /// MSE of the batch (teacher forced).
    pub mse: f64,
    /// The learning rate used.
    pub learning_rate: f64,
}

/// Receives progress while training runs (the console draws a progress bar from it).
pub trait TrainObserver {
    /// After every optimizer step.
    fn on_step(&mut self, report: &StepReport);
    /// After every validation; `improved` when it became the best checkpoint.
    fn on_validation(&mut self, point: &HistoryPoint, improved: bool);
}

/// The resumable part of a run, `state.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct RunState {
    step: usize,
    stage: Stage,
    stage_start: usize,
    best_generation_mse: f64,
    best_step: usize,
    validations_since_best: usize,
    finished: bool,
    history: Vec<HistoryPoint>,
}

/// What a finished run produced.
#[derive(Debug, Clone)]
pub struct TrainSummary {
    /// Steps done.
    pub steps: usize,
    /// The step of the best checkpoint.
    pub best_step: usize,
    /// Its validation generation MSE.
    pub best_generation_mse: f64,
    /// Every validation.
    pub history: Vec<HistoryPoint>,
    /// Parameters of the model.
    pub parameters: usize,
    /// The run directory (best checkpoint, snapshot, history, loss curve).
    pub dir: PathBuf,
}

/// Where the training data comes from, recorded in the checkpoint.
#[derive(Debug, Clone)]
pub struct DataSource {
    /// The dataset directory.
    pub path: String,
    /// Its seed.
    pub seed: u64,
    /// Its generator version.
    pub generator_version: String,
    /// The text encoder identity of the features.
    pub text_encoder: String,
    /// The frame the dataset's geometry is in; inference must map scenes the same way.
    pub frame: crate::frame::FrameScale,
}

/// A training run writing into one directory.
pub struct Trainer {
    model_config: ModelConfig,
    config: TrainConfig,
    source: DataSource,
    dir: PathBuf,
}

const STATE_FILE: &str = "state.json";
const SNAPSHOT_FILE: &str = "last.safetensors";
const OPTIMIZER_FILE: &str = "optimizer.safetensors";
const HISTORY_FILE: &str = "history.json";
/// The loss-curve plot a run writes.
pub const LOSS_PLOT_FILE: &str = "loss.png";

/// Mean Huber loss and MSE of `model` on `samples`, teacher forced, in batches.
pub(crate) fn teacher_forced_losses(
    model: &ReshapeModel,
    samples: &ModelSamples,
    huber_delta: f64,
) -> Result<(f64, f64), ModelError> {
    let mut huber = 0.0;
    let mut mse = 0.0;
    for start in (0..samples.len()).step_by(EVAL_BATCH) {
        let batch = samples.select(&(start..(start + EVAL_BATCH).min(samples.len())).collect::<Vec<_>>());
        let (input, target) = batch.to_tensors(&Device::Cpu)?;
        let predicted = model.teacher_forced(&input, &target).map_err(ModelError::tensor("validation forward"))?;
        let scalar = |t: candle_core::Result<Tensor>| -> Result<f64, ModelError> {
            t.and_then(|t| t.to_scalar::<f32>()).map(f64::from).map_err(ModelError::tensor("validation loss"))
        };
        let weight = batch.len() as f64;
        huber += weight * scalar(candle_nn::loss::huber(&predicted, &target, huber_delta))?;
        mse += weight * scalar(candle_nn::loss::mse(&predicted, &target))?;
    }
    let n = samples.len().max(1) as f64;
    Ok((huber / n, mse / n))
}

/// Huber loss with a weight per sample, normalised by the mean weight.
/// (batch, waypoints, 2) ×2, weights (batch, 1, 1) -> scalar
fn weighted_huber(predicted: &Tensor, target: &Tensor, weights: &Tensor, delta: f64) -> candle_core::Result<Tensor> {
    let diff = (predicted - target)?;
    let abs = diff.abs()?;
    let quadratic = (diff.sqr()? * 0.5)?;
    let linear = ((&abs * delta)? - 0.5 * delta * delta)?;
    let elementwise = abs.le(delta)?.where_cond(&quadratic, &linear)?;
    let weighted = elementwise.broadcast_mul(weights)?.mean_all()?;
    weighted / weights.mean_all()?.to_scalar::<f32>()? as f64
}

/// Free-running predictions of `model` for every sample, (n, waypoints, 2) row-major.
pub fn generate_all(model: &ReshapeModel, samples: &ModelSamples) -> Result<Vec<f32>, ModelError> {
    let mut out = Vec::with_capacity(samples.original.len());
    for start in (0..samples.len()).step_by(EVAL_BATCH) {
        let batch = samples.select(&(start..(start + EVAL_BATCH).min(samples.len())).collect::<Vec<_>>());
        let (input, _) = batch.to_tensors(&Device::Cpu)?;
        let generated = model
            .generate(&input)
            .and_then(|t| t.detach().flatten_all()?.to_vec1::<f32>())
            .map_err(ModelError::tensor("generating paths"))?;
        out.extend(generated);
    }
    Ok(out)
}

/// Mean squared difference of two equally long arrays.
pub(crate) fn mean_squared(a: &[f32], b: &[f32]) -> f64 {
    let n = a.len().max(1) as f64;
    a.iter().zip(b).map(|(x, y)| ((x - y) as f64).powi(2)).sum::<f64>() / n
}

/// Number of scalar parameters in `varmap`.
pub fn parameter_count(varmap: &VarMap) -> usize {
    varmap.all_vars().iter().map(|v| v.elem_count()).sum()
}

impl Trainer {
    /// A run of `config` for a `model_config` network into `dir` (created if needed).
    pub fn new(
        model_config: ModelConfig,
        config: TrainConfig,
        source: DataSource,
        dir: impl Into<PathBuf>,
    ) -> Result<Trainer, ModelError> {
        model_config.validate()?;
        config.validate()?;
        Ok(Trainer { model_config, config, source, dir: dir.into() })
    }

    /// Whether `dir` holds an unfinished or finished run that [`Trainer::run`] would resume.
    pub fn has_snapshot(dir: &Path) -> bool {
        dir.join(STATE_FILE).exists() && dir.join(SNAPSHOT_FILE).exists()
    }

    /// Trains on `train`, validating on `validation`; resumes from the run directory's snapshot
    /// when `resume` is set and one exists (its configuration must match).
    pub fn run(
        &self,
        train: &ModelSamples,
        validation: &ModelSamples,
        resume: bool,
        observer: &mut dyn TrainObserver,
    ) -> Result<TrainSummary, ModelError> {
        if train.is_empty() {
            return Err(ModelError::EmptySplit { split: "train".into() });
        }
        if validation.is_empty() {
            return Err(ModelError::EmptySplit { split: "validation".into() });
        }
        std::fs::create_dir_all(&self.dir).map_err(ModelError::checkpoint(&self.dir))?;
        let device = Device::Cpu;
        let varmap = VarMap::new();
        let vb = seeded_var_builder(&varmap, self.config.seed, &device);
        let model = ReshapeModel::new(&self.model_config, vb)?;
        if let Some(dir) = &self.config.init_from {
            load_initial_weights(&varmap, Path::new(dir))?;
        }
        let parameters = parameter_count(&varmap);
        let mut optimizer = AdamW::new(&varmap, self.config.weight_decay)?;
        let total_steps = self.config.steps + self.config.finetune_steps;
        let mut state = RunState {
            step: 0,
            stage: if self.config.steps > 0 { Stage::Augmented } else { Stage::FineTune },
            stage_start: 0,
            best_generation_mse: f64::INFINITY,
            best_step: 0,
            validations_since_best: 0,
            finished: false,
            history: Vec::new(),
        };
        if resume && Trainer::has_snapshot(&self.dir) {
            state = self.restore(&varmap, &mut optimizer)?;
        }
        let validation_generation = validation.head(self.config.validation_generation_samples.max(1));
        let started = Instant::now();
        let elapsed_before = state.history.last().map_or(0.0, |p| p.elapsed_s);
        let (mut loss_sum, mut mse_sum, mut since_validation) = (0.0, 0.0, 0usize);
        while !state.finished && state.step < total_steps {
            if state.stage == Stage::Augmented && state.step >= self.config.steps {
                state.stage = Stage::FineTune;
                state.stage_start = state.step;
                state.validations_since_best = 0;
            }
            let learning_rate = self.config.learning_rate_at(state.stage, state.step, state.stage_start);
            let (loss, mse) = self.train_step(&model, &mut optimizer, train, &state, learning_rate)?;
            state.step += 1;
            loss_sum += loss;
            mse_sum += mse;
            since_validation += 1;
            observer.on_step(&StepReport {
                step: state.step,
                total_steps,
                stage: state.stage,
                loss,
                mse,
                learning_rate,
            });
            if state.step.is_multiple_of(self.config.eval_every) || state.step == total_steps {
                let (validation_loss, validation_mse) =
                    teacher_forced_losses(&model, validation, self.config.huber_delta)?;
                let generated = generate_all(&model, &validation_generation)?;
                let generation_mse = mean_squared(&generated, &validation_generation.reshaped);
                let point = HistoryPoint {
                    step: state.step,
                    stage: state.stage,
                    train_loss: loss_sum / since_validation as f64,
                    train_mse: mse_sum / since_validation as f64,
                    validation_loss,
                    validation_mse,
                    validation_generation_mse: generation_mse,
                    elapsed_s: elapsed_before + started.elapsed().as_secs_f64(),
                };
                (loss_sum, mse_sum, since_validation) = (0.0, 0.0, 0);
                state.history.push(point);
                let improved = generation_mse < state.best_generation_mse;
                if improved {
                    state.best_generation_mse = generation_mse;
                    state.best_step = state.step;
                    state.validations_since_best = 0;
                    self.save_best(&varmap, &state, parameters)?;
                } else {
                    state.validations_since_best += 1;
                }
                if self.config.patience > 0 && state.validations_since_best >= self.config.patience {
                    match state.stage {
                        Stage::Augmented if self.config.finetune_steps > 0 => {
                            state.stage = Stage::FineTune;
                            state.stage_start = state.step;
                            state.validations_since_best = 0;
                        }
                        _ => state.finished = true,
                    }
                }
                if state.step == total_steps {
                    state.finished = true;
                }
                self.snapshot(&varmap, &optimizer, &state)?;
                observer.on_validation(&point, improved);
            }
        }
        draw_loss_curve(&state.history, &self.dir.join(LOSS_PLOT_FILE))?;
        Ok(TrainSummary {
            steps: state.step,
            best_step: state.best_step,
            best_generation_mse: state.best_generation_mse,
            history: state.history,
            parameters,
            dir: self.dir.clone(),
        })
    }

    /// One optimizer step on a batch drawn from the step number (so a resumed run draws the
    /// same batches). Returns the batch's Huber loss and MSE.
    fn train_step(
        &self,
        model: &ReshapeModel,
        optimizer: &mut AdamW,
        train: &ModelSamples,
        state: &RunState,
        learning_rate: f64,
    ) -> Result<(f64, f64), ModelError> {
        let mut rng =
            ChaCha8Rng::seed_from_u64(self.config.seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ state.step as u64);
        let indices: Vec<usize> = (0..self.config.batch_size).map(|_| rng.random_range(0..train.len())).collect();
        let mut batch = train.select(&indices);
        if state.stage == Stage::Augmented {
            self.config.augmentation.apply(&mut batch, &mut rng);
        }
        let (input, target) = batch.to_tensors(&Device::Cpu)?;
        let weights: Vec<f32> = batch.class.iter().map(|&class| self.config.loss_weight(class) as f32).collect();
        let noise: Vec<f32> = (0..batch.reshaped.len())
            .map(|_| (self.config.decoder_input_noise * standard_normal(&mut rng)) as f32)
            .collect();
        let self_fed: Vec<f32> =
            (0..batch.len()).map(|_| if rng.random_bool(self.config.self_feed) { 1.0 } else { 0.0 }).collect();
        let mut step = || -> candle_core::Result<(f64, f64)> {
            let mut decoder_input = target.clone();
            if self_fed.iter().any(|&fed| fed > 0.0) {
                let generated = model.generate(&input)?.detach();
                let mask = Tensor::from_vec(self_fed.clone(), (batch.len(), 1, 1), &Device::Cpu)?;
                decoder_input = (decoder_input.broadcast_mul(&(1.0 - &mask)?)? + generated.broadcast_mul(&mask)?)?;
            }
            if self.config.decoder_input_noise > 0.0 {
                decoder_input = (decoder_input + Tensor::from_vec(noise.clone(), target.shape(), &Device::Cpu)?)?;
            }
            let predicted = model.teacher_forced(&input, &decoder_input)?;
            let weights = Tensor::from_vec(weights.clone(), (batch.len(), 1, 1), &Device::Cpu)?;
            let loss = weighted_huber(&predicted, &target, &weights, self.config.huber_delta)?;
            let mse = candle_nn::loss::mse(&predicted.detach(), &target)?.to_scalar::<f32>()? as f64;
            let grads = loss.backward()?;
            optimizer.step(&grads, learning_rate, self.config.gradient_clip)?;
            Ok((loss.to_scalar::<f32>()? as f64, mse))
        };
        step().map_err(ModelError::tensor(format!("training step {}", state.step + 1)))
    }

    fn info(&self, step: usize, generation_mse: f64, parameters: usize) -> CheckpointInfo {
        CheckpointInfo {
            model: self.model_config.clone(),
            text_encoder: self.source.text_encoder.clone(),
            train: self.config.clone(),
            dataset: self.source.path.clone(),
            dataset_seed: self.source.seed,
            generator_version: self.source.generator_version.clone(),
            frame: self.source.frame,
            step,
            validation_generation_mse: generation_mse,
            parameters,
        }
    }

    fn save_best(&self, varmap: &VarMap, state: &RunState, parameters: usize) -> Result<(), ModelError> {
        save_weights(varmap, &self.dir.join(WEIGHTS_FILE), DType::F32)?;
        write_info(&self.dir, &self.info(state.step, state.best_generation_mse, parameters))
    }

    fn snapshot(&self, varmap: &VarMap, optimizer: &AdamW, state: &RunState) -> Result<(), ModelError> {
        save_weights(varmap, &self.dir.join(SNAPSHOT_FILE), DType::F32)?;
        optimizer.save(&self.dir.join(OPTIMIZER_FILE))?;
        write_pretty_json(&self.dir.join(HISTORY_FILE), &state.history)?;
        write_pretty_json(&self.dir.join(STATE_FILE), state)
    }

    fn restore(&self, varmap: &VarMap, optimizer: &mut AdamW) -> Result<RunState, ModelError> {
        let config_path = self.dir.join(CONFIG_FILE);
        let stored = super::checkpoint::read_info(&self.dir)?;
        if stored.model != self.model_config || stored.train != self.config {
            return Err(ModelError::Checkpoint {
                path: config_path,
                reason: "the run was started with a different model or training configuration; use a new directory"
                    .into(),
            });
        }
        let snapshot = self.dir.join(SNAPSHOT_FILE);
        let mut varmap = varmap.clone();
        varmap.load(&snapshot).map_err(ModelError::checkpoint(&snapshot))?;
        optimizer.load(&self.dir.join(OPTIMIZER_FILE))?;
        let path = self.dir.join(STATE_FILE);
        let text = std::fs::read_to_string(&path).map_err(ModelError::checkpoint(&path))?;
        serde_json::from_str(&text).map_err(ModelError::checkpoint(&path))
    }
}

/// Writes `value` to `path` as pretty JSON.
fn write_pretty_json<T: Serialize>(path: &Path, value: &T) -> Result<(), ModelError> {
    let text = serde_json::to_string_pretty(value).map_err(ModelError::checkpoint(path))?;
    std::fs::write(path, text + "\n").map_err(ModelError::checkpoint(path))
}

/// Sets every variable of `varmap` to the weights of the checkpoint in `dir` (any float dtype),
/// refusing a checkpoint whose model configuration or variables differ. A planar checkpoint
/// starts a motion model: its height and speed maps (`motion.*`, which a planar checkpoint does
/// not have) keep their zero initialisation.
fn load_initial_weights(varmap: &VarMap, dir: &Path) -> Result<(), ModelError> {
    let path = dir.join(WEIGHTS_FILE);
    let tensors = candle_core::safetensors::load(&path, &Device::Cpu).map_err(ModelError::checkpoint(&path))?;
    let data = varmap.data().lock().map_err(|_| ModelError::Checkpoint {
        path: path.clone(),
        reason: "the variable map lock is poisoned".into(),
    })?;
    for (name, var) in data.iter() {
        let mismatch = |reason: String| ModelError::Checkpoint { path: path.clone(), reason };
        let Some(tensor) = tensors.get(name) else {
            if name.starts_with("motion.") {
                continue;
            }
            return Err(mismatch(format!("it has no variable '{name}'")));
        };
        let converted = tensor.to_dtype(DType::F32).map_err(ModelError::checkpoint(&path))?;
        var.set(&converted).map_err(|e| mismatch(format!("variable '{name}': {e}")))?;
    }
    Ok(())
}
