//! `sayshape gate`: fits a checkpoint's target gate (does the command name an object, and is
//! that object in the scene) and its intent probes (the command's class and intensity) on a
//! dataset's train and validation splits, and writes them beside the checkpoint. `sayshape train
//! --release` does the same for the checkpoint it releases.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use reshaper::data::{
    CommandClass, Dataset, Intensity, LabelledCommand, Phrasing, Split, Vocabulary, motion_commands,
    motion_grammar_size, probe_commands, probe_grammar_size,
};
use reshaper::model::{
    Checkpoint, EmbeddedCommand, GATE_FILE, INTENT_FILE, IntentProbe, MOTION_PROBE_FILE, ModelSamples, MotionProbe,
    TargetGate, embed_labelled_commands, intensity_from_words, load_split, names_label,
};
use reshaper::text::{TextEncoder, TextFeatureConfig, TextFeaturizer};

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
    /// Scene-level command files (as `eval --commands` reads, each beside its scenes) whose
    /// commands join the probes' fitting: class and object from the file, intensity from their
    /// words. Comma separated or repeated.
    #[arg(long, value_delimiter = ',')]
    pub commands: Vec<PathBuf>,
}

/// Runs `sayshape gate`.
pub fn run(args: GateArgs) -> anyhow::Result<()> {
    let dataset =
        Dataset::load(&args.data).with_context(|| format!("reading the dataset in {}", args.data.display()))?;
    let checkpoint =
        Checkpoint::load(&args.checkpoint).with_context(|| format!("loading {}", args.checkpoint.display()))?;
    let encoder = text_encoder(args.text_model.as_deref())?;
    let config = &checkpoint.info.model;
    let train =
        load_split(&dataset, &args.data, Split::Train, encoder.clone(), config).context("preparing the train split")?;
    let validation = load_split(&dataset, &args.data, Split::Validation, encoder.clone(), config)
        .context("preparing the validation split")?;
    let present = present_target_similarities(&dataset, encoder.clone(), config.max_objects)?;
    let mut extra = probe_grammar_commands(encoder.as_ref())?;
    extra.extend(scene_commands(&args.commands, encoder.as_ref())?);
    let held_out = held_out_motion_commands(encoder.as_ref())?;
    let intent = fit_and_save(&train, &extra, &validation, &present, &held_out, &[&args.checkpoint])?;
    for split in [Split::Novel, Split::Phrasing] {
        if dataset.split(split).is_empty() {
            continue;
        }
        let samples = load_split(&dataset, &args.data, split, encoder.clone(), config)
            .with_context(|| format!("preparing the {split} split"))?;
        let c = intent.measure(&samples);
        println!(
            "intent probe on the {split} split ({} commands, not used for fitting): class {:.1} % right, intensity \
             {:.1} % right",
            c.commands,
            c.class_accuracy * 100.0,
            c.intensity_accuracy * 100.0
        );
        let names: Vec<&str> = CommandClass::PLANAR.iter().map(|c| c.name()).collect();
        print_confusion(&names, &c.class_confusion);
    }
    Ok(())
}

/// Prints a class confusion table (rows: the command's class, columns: the class read), each
/// class called by its name in `names`.
fn print_confusion(names: &[&str], confusion: &[Vec<usize>]) {
    println!("  {:>8} | read as: {}", "class", names.join(" "));
    for (name, row) in names.iter().zip(confusion).filter(|(_, row)| row.iter().any(|&n| n > 0)) {
        let cells: Vec<String> = row.iter().zip(names).map(|(n, w)| format!("{n:>w$}", w = w.len())).collect();
        println!("  {name:>8} |          {}", cells.join(" "));
    }
}

/// Most validation commands rewritten to a short form of their target's label.
const SHORT_FORM_SAMPLES: usize = 800;
/// Most validation commands whose target is labelled by another of its class's names.
const OTHER_NAME_SAMPLES: usize = 800;

/// Target similarities of validation distance commands that name a present object another way
/// than the dataset's label: the threshold's present side.
pub struct PresentTargets {
    /// Commands whose multi-word target label is named by its last word only ("cocktail
    /// shaker" → "shaker"), the way operators shorten names.
    pub short_forms: Vec<f32>,
    /// Commands scored against a scene that labels their target by another ImageNet name of its
    /// class ("cellphone" for "mobile phone") that none of their words names
    /// (`reshaper::model::names_label`): present, but only the similarity can tell.
    pub other_names: Vec<f32>,
}

/// The short forms and other names of the validation split's present targets.
pub fn present_target_similarities(
    dataset: &Dataset,
    encoder: std::sync::Arc<dyn TextEncoder>,
    max_objects: usize,
) -> anyhow::Result<PresentTargets> {
    let featurizer = TextFeaturizer::new(encoder, TextFeatureConfig { max_objects, ..TextFeatureConfig::default() });
    let vocabulary = Vocabulary::imagenet();
    let classes: Vec<&Vec<String>> = vocabulary.train_classes.iter().chain(&vocabulary.novel_classes).collect();
    let mut present = PresentTargets { short_forms: Vec::new(), other_names: Vec::new() };
    for record in dataset.split(Split::Validation).records.iter() {
        let (Some(target), Some(label)) = (record.target, record.target_label.as_deref()) else { continue };
        if !record.text.contains(label) {
            continue;
        }
        let mut labels: Vec<&str> = record.labels.iter().map(String::as_str).collect();
        if let Some((_, head)) = label.rsplit_once(' ')
            && present.short_forms.len() < SHORT_FORM_SAMPLES
        {
            let features = featurizer.features(&record.text.replace(label, head), &labels)?;
            present.short_forms.push(features.similarity[target]);
        }
        let class = classes.iter().find(|names| names.iter().any(|name| name == label));
        let other = class.and_then(|names| names.iter().find(|name| !names_label(&record.text, name)));
        if let Some(other) = other.filter(|_| present.other_names.len() < OTHER_NAME_SAMPLES) {
            labels[target] = other;
            present.other_names.push(featurizer.features(&record.text, &labels)?.similarity[target]);
        }
    }
    Ok(present)
}

/// Sentences of the probe grammar the probes are fitted on beside the train split.
const PROBE_GRAMMAR_COMMANDS: usize = 12_000;
/// Their seed.
const PROBE_GRAMMAR_SEED: u64 = 2026;
/// Height and speed sentences of the training motion grammar the probes are fitted on.
const MOTION_COMMANDS: usize = 12_000;
/// Their seed.
const MOTION_SEED: u64 = 2027;
/// Held-out height and speed sentences the probes are measured on (never fitted on).
const HELD_OUT_MOTION_COMMANDS: usize = 2_000;
/// Their seed.
const HELD_OUT_MOTION_SEED: u64 = 2028;

/// The probe grammar's sentences (`reshaper::data::probe_commands`) and the height and speed
/// training grammar's (`reshaper::data::motion_commands`) with their sentence embeddings, for
/// fitting the probes on more of an operator's language than the dataset's.
pub fn probe_grammar_commands(encoder: &dyn TextEncoder) -> anyhow::Result<Vec<EmbeddedCommand>> {
    let started = std::time::Instant::now();
    let mut commands = probe_commands(PROBE_GRAMMAR_SEED, PROBE_GRAMMAR_COMMANDS);
    commands.extend(motion_commands(MOTION_SEED, MOTION_COMMANDS, Phrasing::Training));
    let embedded = embed_labelled_commands(encoder, &commands).context("embedding the probe grammar's sentences")?;
    let (frames, patterns) = probe_grammar_size();
    let (motion_patterns, _) = motion_grammar_size();
    println!(
        "probe grammar ({frames} frames, {patterns} patterns) and height and speed grammar ({motion_patterns} \
         patterns): {} sentences embedded in {:.0} s",
        embedded.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(embedded)
}

/// How many times each scene-level command joins the fitting: a few hundred operators'
/// sentences beside tens of thousands of grammar ones.
const SCENE_COMMAND_REPEATS: usize = 4;

/// The commands of scene-level command `files` with their embeddings, each
/// [`SCENE_COMMAND_REPEATS`] times: what an operator wrote, for the probes to fit beside the
/// grammars' sentences.
fn scene_commands(files: &[PathBuf], encoder: &dyn TextEncoder) -> anyhow::Result<Vec<EmbeddedCommand>> {
    let mut commands = Vec::new();
    for file in files {
        let scenes = file.parent().unwrap_or(Path::new("."));
        let (_, entries) = super::scene_eval::prepare(scenes, file)?;
        commands.extend(entries.into_iter().map(|entry| LabelledCommand {
            intensity: intensity_from_words(&entry.text).unwrap_or(Intensity::Normal),
            names_object: entry.class.has_target() || entry.target.is_some() || entry.absent,
            class: entry.class,
            text: entry.text,
        }));
    }
    if commands.is_empty() {
        return Ok(Vec::new());
    }
    let embedded = embed_labelled_commands(encoder, &commands).context("embedding the scene-level commands")?;
    println!(
        "scene-level commands: {} from {} files, each fitted {SCENE_COMMAND_REPEATS} times",
        embedded.len(),
        files.len()
    );
    Ok(embedded.iter().flat_map(|command| std::iter::repeat_n(command.clone(), SCENE_COMMAND_REPEATS)).collect())
}

/// The held-out height and speed grammar's sentences with their embeddings: what the motion
/// probe and the gate's names-an-object probe are measured on, never fitted on.
pub fn held_out_motion_commands(encoder: &dyn TextEncoder) -> anyhow::Result<Vec<EmbeddedCommand>> {
    let commands = motion_commands(HELD_OUT_MOTION_SEED, HELD_OUT_MOTION_COMMANDS, Phrasing::HeldOut);
    embed_labelled_commands(encoder, &commands).context("embedding the held-out height and speed sentences")
}

/// Fits the motion probe on `train` and `extra`, prints how it reads `validation` (all planar)
/// and `held_out`, and how the gate tells whether the held-out sentences name an object.
fn fit_motion_probe(
    train: &ModelSamples,
    extra: &[EmbeddedCommand],
    validation: &ModelSamples,
    held_out: &[EmbeddedCommand],
    gate: &TargetGate,
) -> anyhow::Result<MotionProbe> {
    let (probe, reading) = MotionProbe::fit(train, extra, validation, held_out)?;
    let c = probe.calibration();
    println!(
        "motion probe: validation ({} commands) read as their class (planar, or height and speed) {:.1} %; \
         held-out height and speed phrasings ({} commands, not used for fitting): class {:.1} % right, intensity \
         {:.1} % right",
        c.commands,
        c.class_accuracy * 100.0,
        reading.commands,
        reading.class_accuracy * 100.0,
        reading.intensity_accuracy * 100.0
    );
    let names: Vec<&str> = std::iter::once("planar").chain(CommandClass::MOTION.iter().map(|c| c.name())).collect();
    print_confusion(&names, &reading.class_confusion);
    let count = |naming: bool, read: bool| {
        held_out.iter().filter(|e| e.names_object == naming && (gate.names_object(&e.embedding) >= 0.5) == read).count()
    };
    println!(
        "target gate on those: names-an-object read right for {} of {} naming and {} of {} whole-path commands",
        count(true, true),
        count(true, true) + count(true, false),
        count(false, false),
        count(false, false) + count(false, true)
    );
    Ok(probe)
}

/// Fits the gate on `train` and `extra` (probe), `validation` and the `present` targets'
/// similarities (threshold), the intent probes and the motion probe on `train` and `extra`,
/// prints how well they read the validation split (and the motion probe `held_out`), writes
/// them into every directory of `dirs` and returns the intent probes.
pub fn fit_and_save(
    train: &ModelSamples,
    extra: &[EmbeddedCommand],
    validation: &ModelSamples,
    present: &PresentTargets,
    held_out: &[EmbeddedCommand],
    dirs: &[&Path],
) -> anyhow::Result<IntentProbe> {
    let gate = TargetGate::fit(train, extra, validation, &present.short_forms, &present.other_names);
    let c = &gate.calibration;
    println!(
        "target gate: threshold {:.3}; on validation: names-an-object {:.1} % right, present targets flagged {:.1} % \
         ({}), by the threshold alone: short names {:.1} % ({}), other names {:.1} % ({}); absent targets flagged \
         {:.1} % ({})",
        gate.similarity_threshold,
        c.probe_accuracy * 100.0,
        c.present_flagged * 100.0,
        c.present,
        c.short_forms_flagged * 100.0,
        c.short_forms,
        c.other_names_flagged * 100.0,
        c.other_names,
        c.absent_flagged * 100.0,
        c.absent
    );
    let intent = IntentProbe::fit(train, extra, validation)?;
    let c = &intent.calibration;
    println!(
        "intent probes: on validation ({} commands): class {:.1} % right, intensity {:.1} % right",
        c.commands,
        c.class_accuracy * 100.0,
        c.intensity_accuracy * 100.0
    );
    let motion = fit_motion_probe(train, extra, validation, held_out, &gate)?;
    for dir in dirs {
        gate.save(dir).with_context(|| format!("writing {} in {}", GATE_FILE, dir.display()))?;
        intent.save(dir).with_context(|| format!("writing {} in {}", INTENT_FILE, dir.display()))?;
        motion.save(dir).with_context(|| format!("writing {} in {}", MOTION_PROBE_FILE, dir.display()))?;
    }
    Ok(intent)
}
