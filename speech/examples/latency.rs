//! Latency of the transcriber against bare whisper-rs (full 30 s window) on the recordings set,
//! same clips in the same run, as JSON on standard output:
//! `cargo run -p speech --release --example latency -- MODEL.ggml [REPEATS] [PADDING]`.
//!
//! `PADDING` overrides the encoder-window padding of the default options (positions, 50 per
//! second), to price a wider window.

use std::path::PathBuf;

use speech::benchmark::compare_with_bare_whisper;
use speech::evaluation::RecordingSet;
use speech::{EncoderWindow, Transcriber, TranscriberOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: latency MODEL.ggml [REPEATS] [PADDING]";
    let model = PathBuf::from(arguments.first().ok_or(usage)?);
    let repeats: usize = arguments.get(1).map(|text| text.parse()).transpose()?.unwrap_or(3);
    let mut options = TranscriberOptions::default();
    if let Some(padding) = arguments.get(2) {
        options.window = EncoderWindow::FitToClip { padding: padding.parse()? };
    }
    let set = RecordingSet::load(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../recordings"))?;
    let mut transcriber = Transcriber::load(&model, options)?;
    let report = compare_with_bare_whisper(&mut transcriber, &set, repeats)?;
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}
