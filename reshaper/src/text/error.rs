//! The one error type of the text module.

use std::path::PathBuf;

/// Everything that can go wrong while loading a text encoder or building text features.
#[derive(Debug, thiserror::Error)]
pub enum TextError {
    /// A file the model directory must contain is absent.
    #[error("model directory {dir} has no {file}")]
    MissingFile {
        /// The model directory that was searched.
        dir: PathBuf,
        /// The file name that was expected in it.
        file: String,
    },
    /// The model store could not provide the model files.
    #[error("model store: {0}")]
    Store(#[from] model_store::StoreError),
    /// A model file exists but could not be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file that failed to read.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A JSON configuration file is malformed or lacks a required field.
    #[error("invalid model configuration {path}: {source}")]
    Config {
        /// The configuration file.
        path: PathBuf,
        /// The parse error.
        source: serde_json::Error,
    },
    /// The configuration names a model family this module cannot run.
    #[error("unsupported model type {model_type:?} in {path} (supported: bert, distilbert, clip_text_model, clip)")]
    UnsupportedModel {
        /// The configuration file.
        path: PathBuf,
        /// The `model_type` (or architecture) found there.
        model_type: String,
    },
    /// `1_Pooling/config.json` enables no pooling mode or several (concatenated poolings are
    /// not supported).
    #[error("{path} enables {modes} pooling modes; exactly one is supported")]
    UnsupportedPooling {
        /// The pooling configuration file.
        path: PathBuf,
        /// How many modes it enables.
        modes: usize,
    },
    /// `tokenizer.json` could not be loaded or configured.
    #[error("invalid tokenizer {path}: {message}")]
    Tokenizer {
        /// The tokenizer file.
        path: PathBuf,
        /// What the tokenizers crate reported.
        message: String,
    },
    /// Tokenizing a text failed.
    #[error("cannot tokenize {text:?}: {message}")]
    Tokenize {
        /// The text (the first of the batch when a whole batch failed).
        text: String,
        /// What the tokenizers crate reported.
        message: String,
    },
    /// The weights do not match the configuration, or a tensor operation failed.
    #[error("{context}: {source}")]
    Model {
        /// What was being done (loading which file, running which model).
        context: String,
        /// The candle error.
        source: candle_core::Error,
    },
    /// The encoder's worker threads could not be started.
    #[error("cannot start the text encoder's {threads} worker thread(s): {message}")]
    ThreadPool {
        /// How many threads were asked for.
        threads: usize,
        /// What rayon reported.
        message: String,
    },
    /// Input bytes are not valid UTF-8.
    #[error("text is not valid UTF-8: byte {byte:#04x} at offset {offset} (valid up to there)")]
    NotUtf8 {
        /// Offset of the first invalid byte.
        offset: usize,
        /// The first invalid byte.
        byte: u8,
    },
    /// A command that is empty or only whitespace cannot pick a target object.
    #[error("the command is empty")]
    EmptyCommand,
    /// An object label is empty or only whitespace.
    #[error("object label {index} is empty")]
    EmptyLabel {
        /// Position of the label in the scene order.
        index: usize,
    },
    /// The scene has no objects, so there is nothing to compare the command with.
    #[error("the scene has no objects to compare the command with")]
    NoObjects,
    /// The scene has more objects than the feature vector has room for.
    #[error("the scene has {count} objects but text features hold at most {max}")]
    TooManyObjects {
        /// Number of labels given.
        count: usize,
        /// The configured maximum.
        max: usize,
    },
    /// Embedding values or per-row reports do not match the batch's shape.
    #[error("{what}: {expected} expected, {found} found")]
    LengthMismatch {
        /// Which list has the wrong length.
        what: &'static str,
        /// The length the shape requires.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// An evaluation case names a target index outside its label list.
    #[error("case {case}: target index {target} is out of range for {labels} labels")]
    TargetOutOfRange {
        /// Index of the case.
        case: usize,
        /// The target index given.
        target: usize,
        /// Number of labels in the case.
        labels: usize,
    },
}

impl TextError {
    /// Wraps a candle error with what was being done.
    pub(crate) fn model(context: impl Into<String>) -> impl FnOnce(candle_core::Error) -> Self {
        let context = context.into();
        move |source| Self::Model { context, source }
    }
}
