//! The one error type of the crate.

use std::path::PathBuf;

/// Everything that can go wrong between a sound and its transcript.
#[derive(Debug, thiserror::Error)]
pub enum SpeechError {
    /// The audio file does not exist.
    #[error("audio file {path} not found")]
    AudioNotFound { path: PathBuf },
    /// The audio file exists but has no bytes at all.
    #[error("audio file {path} is empty (0 bytes)")]
    EmptyFile { path: PathBuf },
    /// The file is not a RIFF/WAVE file.
    #[error("{path} is not a WAV file: {reason}")]
    NotWav { path: PathBuf, reason: String },
    /// The WAV header promises more data than the file holds.
    #[error("{path} is a truncated WAV file: {reason}")]
    TruncatedWav { path: PathBuf, reason: String },
    /// A WAV encoding this crate does not decode.
    #[error("{path} uses an unsupported WAV encoding: {detail}")]
    UnsupportedWav { path: PathBuf, detail: String },
    /// A WAV file larger than [`MAX_WAV_BYTES`](crate::MAX_WAV_BYTES).
    #[error("{path} is {bytes} bytes long; WAV files over {max} bytes are refused")]
    WavTooLarge { path: PathBuf, bytes: u64, max: u64 },
    /// A WAV file whose header announces more than [`MAX_WAV_SECONDS`](crate::MAX_WAV_SECONDS).
    #[error(
        "{path} lasts {seconds:.1} s; WAV files over {max_seconds} s are refused (a spoken command \
         lasts a few seconds)"
    )]
    WavTooLong { path: PathBuf, seconds: f64, max_seconds: u32 },
    /// A float WAV file with a NaN or infinite sample.
    #[error("{path} holds a sample that is not a finite number (sample {index})")]
    NonFiniteSample { path: PathBuf, index: usize },
    /// A well-formed WAV file with no samples in it.
    #[error("{path} holds no audio samples")]
    NoSamples { path: PathBuf },
    /// Only silence remained after trimming, or whisper heard no words.
    #[error("no speech heard")]
    NoSpeech,
    /// The speech is longer than one whisper window; commands are short, so it is refused.
    #[error(
        "the speech lasts {seconds:.1} s; spoken commands longer than {max_seconds} s are refused, \
         split the recording into separate commands"
    )]
    TooLong { seconds: f32, max_seconds: u32 },
    /// An audio file or stream with a sample rate or channel count that makes no sense.
    #[error("cannot convert audio with {sample_rate} Hz and {channels} channels: {detail}")]
    BadAudioFormat { sample_rate: u32, channels: u16, detail: String },
    /// Reading or writing a file failed.
    #[error("cannot access {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    /// The whisper model file does not exist.
    #[error("whisper model {path} not found")]
    ModelNotFound { path: PathBuf },
    /// The model file does not start with the GGML magic number.
    #[error(
        "{path} is not a GGML whisper model: it starts with {found:02x?}, a GGML file starts with \
         the magic 0x67676d6c"
    )]
    NotGgml { path: PathBuf, found: Vec<u8> },
    /// The model file is GGML but its header or layout is wrong.
    #[error("GGML whisper model {path} is invalid: {detail}")]
    InvalidGgml { path: PathBuf, detail: String },
    /// The CTranslate2 model directory cannot be converted.
    #[error("CTranslate2 whisper model in {path} cannot be converted: {detail}")]
    InvalidCt2 { path: PathBuf, detail: String },
    /// whisper.cpp refused a model file that passed the header checks.
    #[error("whisper could not load the model {path}")]
    WhisperLoad { path: PathBuf },
    /// whisper.cpp failed while transcribing.
    #[error("whisper failed to transcribe: {detail}")]
    Whisper { detail: String },
    /// The machine has no audio input device.
    #[error("no audio input device found (no microphone connected, or no audio system running)")]
    NoInputDevice,
    /// The named input device does not exist.
    #[error("audio input device {name:?} not found; available input devices: {available:?}")]
    UnknownInputDevice { name: String, available: Vec<String> },
    /// The microphone could not be opened or failed while recording.
    #[error("microphone {device:?}: {detail}")]
    Microphone { device: String, detail: String },
    /// The recordings manifest cannot be read.
    #[error("recordings manifest {path}: {detail}")]
    Manifest { path: PathBuf, detail: String },
    /// The model store could not provide the model.
    #[error(transparent)]
    Store(#[from] model_store::StoreError),
}

impl SpeechError {
    /// An [`SpeechError::Io`] for `path`.
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        SpeechError::Io { path: path.into(), source }
    }
}
