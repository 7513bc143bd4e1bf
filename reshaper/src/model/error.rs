//! Errors of the reshaping model, its training and its inference.

use std::path::PathBuf;

use crate::text::TextError;

/// What went wrong building, training, loading or running a reshaping model.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// A configuration value that cannot build a model.
    #[error("model config field `{field}` is {value}; it must be {rule}")]
    BadConfig {
        /// The field.
        field: &'static str,
        /// Its value.
        value: usize,
        /// What it must be.
        rule: &'static str,
    },
    /// A configuration size beyond what any model needs (and beyond which sizes overflow).
    #[error("model config field `{field}` is {value}; the largest accepted is {max}")]
    ConfigTooLarge {
        /// The field.
        field: &'static str,
        /// Its value.
        value: usize,
        /// The limit.
        max: usize,
    },
    /// A tensor computation failed (shapes, dtypes, missing weights).
    #[error("{context}: {source}")]
    Tensor {
        /// What was being done.
        context: String,
        /// The candle error.
        source: candle_core::Error,
    },
    /// A checkpoint file could not be read or written.
    #[error("checkpoint file {path}: {reason}")]
    Checkpoint {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// Inputs whose shapes disagree with the model's configuration.
    #[error("{what} has {got} {unit}; the model expects {expected}")]
    Shape {
        /// The input.
        what: &'static str,
        /// Its size.
        got: usize,
        /// The expected size.
        expected: usize,
        /// The unit of the sizes.
        unit: &'static str,
    },
    /// A training set with no samples.
    #[error("the {split} split has no samples")]
    EmptySplit {
        /// The split's name.
        split: String,
    },
    /// A training setting that cannot be used.
    #[error("training setting `{field}` is {value}; it must be {rule}")]
    BadTrainSetting {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: String,
        /// What it must be.
        rule: &'static str,
    },
    /// The text encoder failed.
    #[error(transparent)]
    Text(#[from] TextError),
    /// Writing the loss-curve plot failed.
    #[error("drawing {path}: {reason}")]
    Plot {
        /// The PNG file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

impl ModelError {
    /// Wraps a candle error with what was being done (for `map_err`).
    pub(crate) fn tensor(context: impl Into<String>) -> impl FnOnce(candle_core::Error) -> ModelError {
        let context = context.into();
        move |source| ModelError::Tensor { context, source }
    }

    /// A checkpoint I/O error (for `map_err`).
    pub(crate) fn checkpoint<E: std::fmt::Display>(path: &std::path::Path) -> impl FnOnce(E) -> ModelError + '_ {
        move |error| ModelError::Checkpoint { path: path.to_path_buf(), reason: error.to_string() }
    }
}
