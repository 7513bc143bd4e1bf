//! `sayshape transcribe FILE.wav [--scene FILE] [--json] [--whisper-model tiny.en|base|PATH]`:
//! one spoken command to text, with the scene's object names corrected.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use speech::{Transcriber, WhisperModel};

/// Arguments of `sayshape transcribe`.
#[derive(Debug, Args)]
pub struct TranscribeArgs {
    /// WAV file holding one spoken command (any sample rate, bit depth and channel count).
    pub file: PathBuf,
    /// Scene TOML whose object labels bias recognition and correct misheard object names.
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// Print the result as JSON: text, heard, corrections (with their similarity), target,
    /// confidence, words (each with its confidence), unknown_words (outside the command
    /// vocabulary and the scene's labels), needs_confirmation, speech_seconds, timing_ms.
    #[arg(long)]
    pub json: bool,
    /// The whisper model: `tiny.en` (the store's, the default), `base` (the store's optional
    /// multilingual base: `sayshape models fetch --whisper base`) or a GGML file's path.
    #[arg(long, value_name = "tiny.en|base|PATH", default_value = "tiny.en")]
    pub whisper_model: WhisperModel,
}

/// The transcriber with the console's options on `whisper_model` (a store model is converted on
/// first use).
pub(crate) fn load_transcriber(whisper_model: &WhisperModel) -> anyhow::Result<Transcriber> {
    let model = whisper_model.ggml_path().with_context(|| format!("preparing the whisper model {whisper_model}"))?;
    Transcriber::load(&model, crate::services::speech::transcriber_options())
        .with_context(|| format!("loading the whisper model {}", model.display()))
}

/// Runs `sayshape transcribe`.
pub fn run(args: TranscribeArgs) -> anyhow::Result<()> {
    let labels: Vec<String> = match &args.scene {
        Some(path) => reshaper::Scene::load(path)
            .with_context(|| format!("loading the scene {}", path.display()))?
            .objects
            .into_iter()
            .map(|object| object.label)
            .collect(),
        None => Vec::new(),
    };
    let mut transcriber = load_transcriber(&args.whisper_model)?;
    let transcript = transcriber
        .transcribe_file(&args.file, &labels)
        .with_context(|| format!("transcribing {}", args.file.display()))?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&transcript)?);
    } else {
        println!("{}", transcript.text);
        for correction in &transcript.corrections {
            println!("  heard {:?}, corrected to {:?} ({})", correction.heard, correction.corrected, correction.label);
        }
        if !transcript.unknown_words.is_empty() {
            println!("  not in the command vocabulary: {}", transcript.unknown_words.join(", "));
        }
        let asks = if transcript.needs_confirmation { ": the console asks \"did you say …?\"" } else { "" };
        println!("  confidence {:.2}{asks}", transcript.confidence);
    }
    Ok(())
}
