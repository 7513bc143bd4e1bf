//! `sayshape gate`: fits a checkpoint's target gate (does the command name an object, and is
//! that object in the scene) on a dataset's train and validation splits, and writes it beside
//! the checkpoint. `sayshape train --release` does the same for the checkpoint it releases.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use reshaper::data::{Dataset, Split};
use reshaper::model::{Checkpoint, GATE_FILE, ModelSamples, TargetGate, load_split};

use super::train::text_encoder;

/// Arguments of `sayshape gate`.
#[derive(Debug, Args)]
pub struct GateArgs {
    /// The dataset directory (its train split fits the probe, its validation split the threshold).
    #[arg(long)]
    pub data: PathBuf,
    /// The checkpoint directory the gate is written into.
    #[arg(long, default_value = "models/reshaper")]
    pub checkpoint: PathBuf,
    /// A BERT-family sentence encoder directory instead of all-MiniLM-L6-v2 from the store.
    #[arg(long)]
    pub text_model: Option<PathBuf>,
}

/// Runs `sayshape gate`.
pub fn run(args: GateArgs) -> anyhow::Result<()> {
    let dataset = Dataset::load(&args.data).with_context(|| format!("reading the dataset in {}", args.data.display()))?;
    let checkpoint =
        Checkpoint::load(&args.checkpoint).with_context(|| format!("loading {}", args.checkpoint.display()))?;
    let encoder = text_encoder(args.text_model.as_deref())?;
    let config = &checkpoint.info.model;
    let train = load_split(&dataset, &args.data, Split::Train, encoder.clone(), config).context("preparing the train split")?;
    let validation =
        load_split(&dataset, &args.data, Split::Validation, encoder, config).context("preparing the validation split")?;
    fit_and_save(&train, &validation, &[&args.checkpoint])
}

/// Fits the gate on `train` (probe) and `validation` (threshold), prints how well it separates
/// the validation split, and writes it into every directory of `dirs`.
pub fn fit_and_save(train: &ModelSamples, validation: &ModelSamples, dirs: &[&Path]) -> anyhow::Result<()> {
    let gate = TargetGate::fit(train, validation);
    let c = &gate.calibration;
    println!(
        "target gate: threshold {:.3}; on validation: names-an-object {:.1} % right, present targets flagged {:.1} % \
         ({}), absent targets flagged {:.1} % ({})",
        gate.similarity_threshold,
        c.probe_accuracy * 100.0,
        c.present_flagged * 100.0,
        c.present,
        c.absent_flagged * 100.0,
        c.absent
    );
    for dir in dirs {
        gate.save(dir).with_context(|| format!("writing {} in {}", GATE_FILE, dir.display()))?;
    }
    Ok(())
}
