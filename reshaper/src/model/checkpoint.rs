//! Checkpoints: a directory with `config.json` ([`CheckpointInfo`]) and `model.safetensors`
//! (the weights, f32 while training, f16 for a release).

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use candle_core::{DType, Device, Tensor};
use candle_nn::{VarBuilder, VarMap};
use serde::{Deserialize, Serialize};

use super::train_config::TrainConfig;
use super::{ModelConfig, ModelError, ReshapeModel};

/// The weights file of a checkpoint directory.
pub const WEIGHTS_FILE: &str = "model.safetensors";
/// The configuration file of a checkpoint directory.
pub const CONFIG_FILE: &str = "config.json";
/// The largest configuration file read (bytes): 256 KiB, two hundred times the release's.
pub const MAX_CONFIG_BYTES: u64 = 256 << 10;

/// Everything stored next to the weights.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckpointInfo {
    /// The network's configuration.
    pub model: ModelConfig,
    /// The identity of the text encoder whose features the model was trained on.
    pub text_encoder: String,
    /// How it was trained.
    pub train: TrainConfig,
    /// The dataset directory it was trained on.
    pub dataset: String,
    /// The seed and generator version of that dataset.
    pub dataset_seed: u64,
    /// The generator version of that dataset.
    pub generator_version: String,
    /// The frame the dataset's geometry was in (checkpoints from before the metric frame were
    /// trained in the table frame).
    #[serde(default)]
    pub frame: crate::frame::FrameScale,
    /// The optimizer step these weights are from.
    pub step: usize,
    /// Validation generation MSE of these weights (model frame).
    pub validation_generation_mse: f64,
    /// Parameters.
    pub parameters: usize,
}

/// The configuration of the checkpoint in `dir` (a regular file of at most [`MAX_CONFIG_BYTES`]).
pub fn read_info(dir: &Path) -> Result<CheckpointInfo, ModelError> {
    let path = dir.join(CONFIG_FILE);
    let text = crate::limits::read_text(&path, MAX_CONFIG_BYTES).map_err(ModelError::checkpoint(&path))?;
    serde_json::from_str(&text).map_err(ModelError::checkpoint(&path))
}

/// Writes `info` as the configuration of the checkpoint in `dir`.
pub fn write_info(dir: &Path, info: &CheckpointInfo) -> Result<(), ModelError> {
    let path = dir.join(CONFIG_FILE);
    let text = serde_json::to_string_pretty(info).map_err(ModelError::checkpoint(&path))?;
    std::fs::write(&path, text + "\n").map_err(ModelError::checkpoint(&path))
}

/// Writes every variable of `varmap` to `path` as `dtype`.
pub fn save_weights(varmap: &VarMap, path: &Path, dtype: DType) -> Result<(), ModelError> {
    let tensors = {
        let data = varmap.data().lock().map_err(|_| ModelError::Checkpoint {
            path: path.to_path_buf(),
            reason: "the variable map lock is poisoned".into(),
        })?;
        data.iter()
            .map(|(name, var)| Ok((name.clone(), var.as_tensor().to_dtype(dtype)?)))
            .collect::<candle_core::Result<HashMap<String, Tensor>>>()
            .map_err(ModelError::checkpoint(path))?
    };
    candle_core::safetensors::save(&tensors, path).map_err(ModelError::checkpoint(path))
}

/// A loaded checkpoint: the network as plain tensors (no autograd) and its configuration.
#[derive(Debug, Clone)]
pub struct Checkpoint {
    /// The network.
    pub model: ReshapeModel,
    /// Its configuration.
    pub info: CheckpointInfo,
    /// Where it was loaded from.
    pub dir: PathBuf,
}

impl Checkpoint {
    /// Loads the checkpoint in `dir` (weights converted to f32).
    pub fn load(dir: &Path) -> Result<Checkpoint, ModelError> {
        let info = read_info(dir)?;
        let path = dir.join(WEIGHTS_FILE);
        let tensors = candle_core::safetensors::load(&path, &Device::Cpu).map_err(ModelError::checkpoint(&path))?;
        let tensors = tensors
            .into_iter()
            .map(|(name, t)| Ok((name, t.to_dtype(DType::F32)?)))
            .collect::<candle_core::Result<HashMap<_, _>>>()
            .map_err(ModelError::checkpoint(&path))?;
        let vb = VarBuilder::from_tensors(tensors, DType::F32, &Device::Cpu);
        let model = ReshapeModel::new(&info.model, vb)
            .map_err(|e| ModelError::Checkpoint { path: path.clone(), reason: e.to_string() })?;
        Ok(Checkpoint { model, info, dir: dir.to_path_buf() })
    }

    /// Copies the checkpoint in `from` to `to` with f16 weights (a release checkpoint).
    pub fn export_f16(from: &Path, to: &Path) -> Result<(), ModelError> {
        std::fs::create_dir_all(to).map_err(ModelError::checkpoint(to))?;
        let source = from.join(WEIGHTS_FILE);
        let tensors = candle_core::safetensors::load(&source, &Device::Cpu).map_err(ModelError::checkpoint(&source))?;
        let halves = tensors
            .into_iter()
            .map(|(name, t)| Ok((name, t.to_dtype(DType::F16)?)))
            .collect::<candle_core::Result<HashMap<_, _>>>()
            .map_err(ModelError::checkpoint(&source))?;
        let target = to.join(WEIGHTS_FILE);
        candle_core::safetensors::save(&halves, &target).map_err(ModelError::checkpoint(&target))?;
        write_info(to, &read_info(from)?)
    }
}
