//! Measures each speech trick on the recordings set and prints one line per configuration:
//! `cargo run -p speech --example measure -- MODEL.ggml [RECORDINGS_DIR] [--clips]`.
//!
//! These are the numbers the transcriber's defaults were chosen by.

use std::path::PathBuf;

use speech::evaluation::{RecordingSet, evaluate};
use speech::{Decoding, EncoderWindow, Transcriber, TranscriberOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut arguments: Vec<String> = std::env::args().skip(1).collect();
    let show_clips = arguments.iter().any(|argument| argument == "--clips");
    arguments.retain(|argument| argument != "--clips");
    let model = PathBuf::from(arguments.first().ok_or("usage: measure MODEL.ggml [RECORDINGS_DIR] [--clips]")?);
    let recordings = arguments
        .get(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../recordings"));
    let set = RecordingSet::load(&recordings)?;
    let mut transcriber = Transcriber::load(&model, TranscriberOptions::plain())?;

    let plain = TranscriberOptions::plain();
    let mut configurations = vec![("plain whisper, full window".to_string(), plain.clone())];
    for padding in [128, 256, 384, 512] {
        configurations.push((
            format!("fit window +{padding}"),
            TranscriberOptions { window: EncoderWindow::FitToClip { padding }, ..plain.clone() },
        ));
    }
    let defaults = TranscriberOptions::default();
    let windowed = TranscriberOptions { window: defaults.window, ..plain.clone() };
    configurations.push((
        "default window + command prompt".into(),
        TranscriberOptions { command_prompt: true, ..windowed.clone() },
    ));
    configurations
        .push(("default window + scene prompt".into(), TranscriberOptions { scene_prompt: true, ..windowed.clone() }));
    configurations
        .push(("default window + snapping".into(), TranscriberOptions { snap_to_scene: true, ..windowed.clone() }));
    configurations.push((
        "default window + verb correction".into(),
        TranscriberOptions { correct_verbs: true, ..windowed.clone() },
    ));
    configurations.push((
        "defaults, no temperature fallback".into(),
        TranscriberOptions { temperature_fallback: false, ..defaults.clone() },
    ));
    for beam_size in [2, 3, 5] {
        configurations.push((
            format!("defaults, beam search {beam_size}"),
            TranscriberOptions { decoding: Decoding::BeamSearch { beam_size }, ..defaults.clone() },
        ));
    }
    configurations.push(("defaults".into(), defaults));

    println!("{:<36} {:>7} {:>8} {:>9}", "configuration", "WER %", "target %", "mean ms");
    for (name, options) in configurations {
        let evaluation = evaluate(&mut transcriber, &set, options)?;
        println!(
            "{name:<36} {:>7.1} {:>8.1} {:>9.0}",
            evaluation.word_error_rate * 100.0,
            evaluation.target_accuracy * 100.0,
            evaluation.mean_timing_ms
        );
        if show_clips {
            for clip in
                evaluation.clips.iter().filter(|clip| clip.word_errors > 0 || clip.found_target != clip.expected_target)
            {
                println!(
                    "    {}: {:?} heard {:?} → {:?} ({:?})",
                    clip.file.display(),
                    clip.reference,
                    clip.heard,
                    clip.text,
                    clip.found_target
                );
            }
        }
    }
    Ok(())
}
