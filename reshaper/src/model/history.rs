//! What a training run records at each validation (`history.json`, the loss curve).

use serde::{Deserialize, Serialize};

use super::train_config::Stage;

/// One validation, also a row of `history.json`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HistoryPoint {
    /// Steps done.
    pub step: usize,
    /// The stage.
    pub stage: Stage,
    /// Mean training Huber loss since the last validation.
    pub train_loss: f64,
    /// Mean training MSE since the last validation.
    pub train_mse: f64,
    /// Validation Huber loss, teacher forced.
    pub validation_loss: f64,
    /// Validation MSE, teacher forced.
    pub validation_mse: f64,
    /// Validation MSE of free-running generation (on the first samples).
    pub validation_generation_mse: f64,
    /// Seconds of training so far (over all resumed runs).
    pub elapsed_s: f64,
}
