//! Calibrates the confirmation threshold on the tuning set and shows each clip's confidence:
//! `cargo run -p speech --example calibrate -- MODEL.ggml [RECORDINGS_DIR]`.
//!
//! The options are the console's: the defaults with the reshaper's command words
//! (`reshaper::model::command_vocabulary`). Run it on `recordings/` (the tuning set) only:
//! [`speech::CONFIDENCE_THRESHOLD`] is the value it prints there. On `recordings/heldout/` it shows
//! how the pinned threshold does. It also prints the set without the reshaper's words and without
//! the command reading, for comparison.

use std::path::PathBuf;

use speech::evaluation::{Evaluation, RecordingSet, calibrate_threshold, evaluate};
use speech::{Transcriber, TranscriberOptions};

fn summary(evaluation: &Evaluation) -> String {
    format!(
        "WER {:.1} %, targets {}/{}, untargeted given a target {}, wrong {}, confident wrong {}, asked {}, \
         threshold this set calls for {:.3}",
        100.0 * evaluation.word_error_rate,
        evaluation.targets_recovered,
        evaluation.targets_named,
        evaluation.untargeted_given_a_target,
        evaluation.wrong_commands,
        evaluation.confident_wrong_commands,
        evaluation.confirmations_asked,
        calibrate_threshold(&evaluation.clips),
    )
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let model = PathBuf::from(arguments.first().ok_or("usage: calibrate MODEL.ggml [RECORDINGS_DIR]")?);
    let recordings = arguments
        .get(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../recordings"));
    let set = RecordingSet::load(&recordings)?;
    let console =
        TranscriberOptions { command_words: reshaper::model::command_vocabulary(), ..TranscriberOptions::default() };
    let mut transcriber = Transcriber::load(&model, console.clone())?;
    let evaluation = evaluate(&mut transcriber, &set, console.clone())?;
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
    println!("console options: {}", summary(&evaluation));
    let without_grammar = TranscriberOptions { command_words: Vec::new(), ..console.clone() };
    println!("without the reshaper's command words: {}", summary(&evaluate(&mut transcriber, &set, without_grammar)?));
    let whisper_only = TranscriberOptions { read_as_command: false, ..console };
    println!(
        "without the command reading (whisper's probabilities and corrections only): {}",
        summary(&evaluate(&mut transcriber, &set, whisper_only)?)
    );
    Ok(())
}
