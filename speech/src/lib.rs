//! Speech input for sayshape: WAV files and push-to-talk microphone audio become command text
//! through an offline whisper model (tiny.en by default), biased towards the command vocabulary
//! and the scene's objects.
//!
//! - [`load_wav`], [`trim_silence`], [`Microphone`]: audio in, as 16 kHz mono f32.
//! - [`WhisperModel`], [`ensure_tiny_en_ggml`], [`ensure_base_ggml`], [`convert_ct2_to_ggml`],
//!   [`inspect_ggml`]: the model file whisper.cpp needs (the store's tiny.en by default, its
//!   optional multilingual base, or any GGML file).
//! - [`Transcriber`]: English transcription (greedy by default) returning a [`Transcript`] with
//!   the scene object it refers to and the corrections made (misheard object names snapped to the
//!   scene's labels, a misheard first verb snapped to the command verbs).
//!   Each transcript has a confidence (whisper's token probabilities, lowered by corrections);
//!   below [`CONFIDENCE_THRESHOLD`] the console asks "did you say …?".
//! - [`endpoint`] and [`Listener`]: hands-free capture, from the start of speech to a short pause.
//! - [`evaluation`] and [`benchmark`]: accuracy, latency and endpointing on a recordings set (the
//!   tuning set `recordings/` or the held-out `recordings/heldout/`).

mod audio;
pub mod benchmark;
mod confidence;
mod ct2;
pub mod endpoint;
mod error;
pub mod evaluation;
pub mod frontend;
mod ggml;
mod listener;
mod mel;
mod microphone;
pub mod scene;
mod store;
mod transcriber;

pub use audio::{
    MAX_WAV_BYTES, MAX_WAV_SECONDS, WAV_SAMPLE_RATES, WHISPER_SAMPLE_RATE, load_wav, speech_bounds, to_whisper_format,
    trim_silence,
};
pub use confidence::{CONFIDENCE_THRESHOLD, COURTESY_WORDS, UNKNOWN_WORD_FACTOR, WordConfidence};
pub use ct2::Ct2Files;
pub use error::SpeechError;
pub use ggml::{GGML_MAGIC, GgmlHeader, MatrixFormat, convert_ct2_files_to_ggml, convert_ct2_to_ggml, inspect_ggml};
pub use listener::Listener;
pub use mel::slaney_mel_filters;
pub use microphone::{Microphone, Recording, input_device_names};
pub use store::{BASE_GGML, TINY_EN_GGML, WhisperModel, ensure_base_ggml, ensure_tiny_en_ggml};
pub use transcriber::{
    COMMAND_VERB_LABEL, Correction, Decoding, EncoderWindow, MAX_SPEECH_SECONDS, Transcriber, TranscriberOptions,
    Transcript,
};
