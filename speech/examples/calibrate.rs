//! Calibrates the confirmation threshold on the tuning set and shows each clip's confidence:
//! `cargo run -p speech --example calibrate -- MODEL.ggml [RECORDINGS_DIR]`.
//!
//! Run it on `recordings/` (the tuning set) only: [`speech::CONFIDENCE_THRESHOLD`] is the value it
//! prints there. On `recordings/heldout/` it shows how the pinned threshold does.

use std::path::PathBuf;

use speech::evaluation::{RecordingSet, calibrate_threshold, evaluate};
use speech::{Transcriber, TranscriberOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let model = PathBuf::from(arguments.first().ok_or("usage: calibrate MODEL.ggml [RECORDINGS_DIR]")?);
    let recordings = arguments
        .get(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../recordings"));
    let set = RecordingSet::load(&recordings)?;
    let mut transcriber = Transcriber::load(&model, TranscriberOptions::default())?;
    let evaluation = evaluate(&mut transcriber, &set, TranscriberOptions::default())?;
    for clip in &evaluation.clips {
        println!(
            "{:<24} {:.3} {} {} {:?} -> {:?} ({:?})",
            clip.file.display(),
            clip.confidence,
            if clip.wrong_command { "WRONG" } else { "ok   " },
            if clip.needs_confirmation { "ask" } else { "   " },
            clip.reference,
            clip.text,
            clip.found_target,
        );
    }
    println!(
        "WER {:.1} %, targets {}/{}, untargeted given a target {}, wrong {}, confident wrong {}, asked {}",
        100.0 * evaluation.word_error_rate,
        evaluation.targets_recovered,
        evaluation.targets_named,
        evaluation.untargeted_given_a_target,
        evaluation.wrong_commands,
        evaluation.confident_wrong_commands,
        evaluation.confirmations_asked,
    );
    println!("threshold this set calls for: {:.3}", calibrate_threshold(&evaluation.clips));
    let whisper_only = TranscriberOptions { read_as_command: false, ..TranscriberOptions::default() };
    let without = evaluate(&mut transcriber, &set, whisper_only)?;
    println!(
        "without the command reading (whisper's probabilities and corrections only): wrong {}, confident wrong {}, \
         asked {}, threshold {:.3}",
        without.wrong_commands,
        without.confident_wrong_commands,
        without.confirmations_asked,
        calibrate_threshold(&without.clips),
    );
    Ok(())
}
