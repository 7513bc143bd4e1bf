//! `sayshape transcribe FILE.wav [--scene FILE] [--json] [--whisper-model PATH]`: one spoken
//! command to text, with the scene's object names corrected.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use model_store::ModelStore;
use speech::{Transcriber, TranscriberOptions};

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
    /// A GGML whisper model to use instead of the store's tiny.en.
    #[arg(long, value_name = "PATH")]
    pub whisper_model: Option<PathBuf>,
}

/// The transcriber with default options on `whisper_model`, or on the store's tiny.en (built on
/// first use) when none is given.
pub(crate) fn load_transcriber(whisper_model: Option<&Path>) -> anyhow::Result<Transcriber> {
    let model = match whisper_model {
        Some(path) => path.to_path_buf(),
        None => {
            let store = ModelStore::open_default().context("opening the model store")?;
            speech::ensure_tiny_en_ggml(&store).context("preparing the whisper tiny.en model")?
        }
    };
    Transcriber::load(&model, TranscriberOptions::default())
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
    let mut transcriber = load_transcriber(args.whisper_model.as_deref())?;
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
