//! `sayshape eval [--json]`: the paper's table and the per-class measures on the test, novel and
//! phrasing splits (and, with `--splits fresh`, on the phrasing split re-worded by a grammar no
//! word reader has seen); with `--scenes DIR --commands FILE`, the scene-level evaluation instead
//! ([`super::scene_eval`]).

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use reshaper::FrameScale;
use reshaper::data::{Dataset, SplitSource};
use reshaper::model::{
    Architecture, Checkpoint, DEFAULT_MARGIN, EvalModel, IntentProbe, MotionProbe, SplitReport, TargetGate,
    evaluate_split, load_split,
};

use super::train::text_encoder;
use crate::pipeline::ModelChoice;

/// Arguments of `sayshape eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// The dataset directory.
    #[arg(long, required_unless_present = "scenes", conflicts_with = "scenes")]
    pub data: Option<PathBuf>,
    /// Evaluate end to end on the scene files in this directory instead of a dataset (needs
    /// --commands).
    #[arg(long, value_name = "DIR", requires = "commands")]
    pub scenes: Option<PathBuf>,
    /// The evaluation commands for --scenes (TOML, one [[command]] per command; see
    /// scenes/eval/commands.toml).
    #[arg(long, value_name = "FILE", requires = "scenes")]
    pub commands: Option<PathBuf>,
    /// The model checkpoint directory (the transformer, usually) [default: the committed release
    /// checkpoint, or $SAYSHAPE_CHECKPOINT].
    #[arg(long)]
    pub checkpoint: Option<PathBuf>,
    /// The FCN baseline checkpoint directory, if any.
    #[arg(long)]
    pub fcn: Option<PathBuf>,
    /// Splits to evaluate, comma separated: train, validation, test, novel, phrasing, or fresh (the
    /// phrasing split's samples with every command re-drawn from the fresh held-out grammar, whose
    /// words no grammar the models are fitted on and no word reader has).
    #[arg(long, value_delimiter = ',', default_value = "test,novel,phrasing,fresh")]
    pub splits: Vec<String>,
    /// Semantic success margin, model units (0.01 = 1 cm on a 1 m table).
    #[arg(long, default_value_t = DEFAULT_MARGIN)]
    pub margin: f64,
    /// Print JSON instead of tables.
    #[arg(long)]
    pub json: bool,
    /// A BERT-family sentence encoder directory instead of all-MiniLM-L6-v2 from the store.
    #[arg(long)]
    pub text_model: Option<PathBuf>,
}

/// Runs `sayshape eval`.
pub fn run(args: EvalArgs) -> anyhow::Result<()> {
    let models = ModelChoice { checkpoint: args.checkpoint.clone(), bert_dir: args.text_model.clone() };
    if let (Some(scenes), Some(commands)) = (&args.scenes, &args.commands) {
        return super::scene_eval::run(scenes, commands, &models, args.json);
    }
    let data = args.data.as_ref().context("give --data DIR, or --scenes DIR with --commands FILE")?;
    let dataset = Dataset::load(data).with_context(|| format!("reading the dataset in {}", data.display()))?;
    let checkpoint_dir = models.checkpoint_dir();
    let transformer =
        Checkpoint::load(&checkpoint_dir).with_context(|| format!("loading {}", checkpoint_dir.display()))?;
    let fcn = args
        .fcn
        .as_ref()
        .map(|dir| Checkpoint::load(dir).with_context(|| format!("loading {}", dir.display())))
        .transpose()?;
    let encoder = text_encoder(args.text_model.as_deref())?;
    let mut reports = Vec::new();
    for name in &args.splits {
        let split: SplitSource =
            name.parse().context("eval takes train, validation, test, novel, phrasing or fresh")?;
        let mut models: Vec<&Checkpoint> = fcn.iter().collect();
        models.push(&transformer);
        let mut report: Option<SplitReport> = None;
        for checkpoint in models {
            let row_name = match checkpoint.info.model.architecture {
                Architecture::Transformer(_) => "transformer",
                Architecture::Fcn(_) => "fcn",
            };
            let samples = load_split(&dataset, data, split, encoder.clone(), &checkpoint.info.model)
                .with_context(|| format!("preparing the {split} split"))?;
            let gate = TargetGate::load(&checkpoint.dir)
                .with_context(|| format!("loading the target gate of {}", checkpoint.dir.display()))?;
            let (intent, motion) = match checkpoint.info.frame {
                FrameScale::Metric => (
                    IntentProbe::load(&checkpoint.dir)
                        .with_context(|| format!("loading the intent probe of {}", checkpoint.dir.display()))?,
                    MotionProbe::load(&checkpoint.dir)
                        .with_context(|| format!("loading the motion probe of {}", checkpoint.dir.display()))?,
                ),
                FrameScale::Table => (None, None),
            };
            let entry = EvalModel {
                name: row_name,
                model: &checkpoint.model,
                parameters: checkpoint.info.parameters,
                intent: intent.as_ref(),
                motion: motion.as_ref(),
                gate: gate.as_ref(),
            };
            let single = evaluate_split(split.label(), &samples, &[entry], args.margin)?;
            report = Some(match report {
                None => single,
                Some(mut merged) => {
                    merged.rows.extend(single.rows.into_iter().skip(2));
                    merged
                }
            });
        }
        reports.extend(report);
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&reports)?);
    } else {
        print_effect_sizes(&dataset.manifest.effects);
        for report in &reports {
            print_report(report);
        }
    }
    Ok(())
}

/// What each intensity means in centimetres on this dataset (its manifest's measured effects).
fn print_effect_sizes(effects: &[reshaper::data::EffectSize]) {
    if effects.is_empty() {
        return;
    }
    println!("\n## What the intensities mean on this dataset: mean / median effect, cm\n");
    println!("| class | intensity | samples | mean | median |");
    println!("|---|---|---|---|---|");
    for effect in effects {
        println!(
            "| {} | {} | {} | {:.1} | {:.1} |",
            effect.class,
            effect.intensity.name(),
            effect.samples,
            effect.mean_m * 100.0,
            effect.median_m * 100.0
        );
    }
}

fn print_report(report: &SplitReport) {
    println!(
        "\n## {} split: {} samples, MSE in the centred model frame, semantic margin {} model units\n",
        report.split, report.samples, report.margin
    );
    println!(
        "| model | params | teacher-forced MSE | generation MSE | × naive | semantic success | start err | goal err | collisions | roughness | max deviation |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for row in &report.rows {
        let m = &row.overall;
        println!(
            "| {} | {} | {:.2e} | {:.2e} | {:.3} | {:.1}% | {:.4} | {:.4} | {:.1}% | {:.2e} | {:.4} |",
            row.name,
            row.parameters.map_or("–".to_string(), |p| format!("{:.2}M", p as f64 / 1e6)),
            row.teacher_forced_mse,
            row.generation_mse,
            row.ratio_to_naive,
            100.0 * m.semantic_success,
            m.start_error,
            m.goal_error,
            100.0 * m.collision_rate,
            m.roughness,
            m.max_deviation,
        );
    }
    print_channels(report);
    for row in report.rows.iter().filter(|r| r.parameters.is_some()) {
        println!("\n{} on {}, per command class:\n", row.name, report.split);
        println!("| class | samples | MSE | semantic success | goal err | collisions | max deviation |");
        println!("|---|---|---|---|---|---|---|");
        for (class, m) in &row.per_class {
            println!(
                "| {class} | {} | {:.2e} | {:.1}% | {:.4} | {:.1}% | {:.4} |",
                m.samples,
                m.mse,
                100.0 * m.semantic_success,
                m.goal_error,
                100.0 * m.collision_rate,
                m.max_deviation
            );
        }
    }
}

/// Generation MSE per channel against the naive copy's, for a motion model's report.
fn print_channels(report: &SplitReport) {
    let Some(naive) = report.rows.iter().find(|r| r.name == "naive") else { return };
    let (Some(naive_height), Some(naive_speed)) = (naive.channels.height, naive.channels.speed) else { return };
    println!("\nper channel, generation MSE (× naive):\n");
    println!("| model | plane | height | speed |");
    println!("|---|---|---|---|");
    let ratio = |mse: f64, naive: f64| mse / naive.max(f64::MIN_POSITIVE);
    for row in &report.rows {
        let c = &row.channels;
        let (height, speed) = (c.height.unwrap_or(f64::NAN), c.speed.unwrap_or(f64::NAN));
        println!(
            "| {} | {:.2e} ({:.3}) | {:.2e} ({:.3}) | {:.2e} ({:.3}) |",
            row.name,
            c.plane,
            ratio(c.plane, naive.channels.plane),
            height,
            ratio(height, naive_height),
            speed,
            ratio(speed, naive_speed)
        );
    }
}
