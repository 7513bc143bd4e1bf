//! `sayshape eval [--json]`: the paper's table and the per-class measures on the test and
//! novel splits.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use reshaper::data::{Dataset, Split};
use reshaper::model::{Architecture, Checkpoint, DEFAULT_MARGIN, EvalModel, SplitReport, evaluate_split, load_split};

use super::train::text_encoder;

/// Arguments of `sayshape eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// The dataset directory.
    #[arg(long)]
    pub data: PathBuf,
    /// The model checkpoint directory (the transformer, usually).
    #[arg(long, default_value = "models/reshaper")]
    pub checkpoint: PathBuf,
    /// The FCN baseline checkpoint directory, if any.
    #[arg(long)]
    pub fcn: Option<PathBuf>,
    /// Splits to evaluate, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "test,novel")]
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
    let dataset = Dataset::load(&args.data).with_context(|| format!("reading the dataset in {}", args.data.display()))?;
    let transformer = Checkpoint::load(&args.checkpoint).with_context(|| format!("loading {}", args.checkpoint.display()))?;
    let fcn = args
        .fcn
        .as_ref()
        .map(|dir| Checkpoint::load(dir).with_context(|| format!("loading {}", dir.display())))
        .transpose()?;
    let encoder = text_encoder(args.text_model.as_deref())?;
    let mut reports = Vec::new();
    for name in &args.splits {
        let split: Split = name.parse()?;
        let mut models: Vec<&Checkpoint> = fcn.iter().collect();
        models.push(&transformer);
        let mut report: Option<SplitReport> = None;
        for checkpoint in models {
            let row_name = match checkpoint.info.model.architecture {
                Architecture::Transformer(_) => "transformer",
                Architecture::Fcn(_) => "fcn",
            };
            let samples = load_split(&dataset, &args.data, split, encoder.clone(), &checkpoint.info.model)
                .with_context(|| format!("preparing the {split} split"))?;
            let entry = EvalModel { name: row_name, model: &checkpoint.model, parameters: checkpoint.info.parameters };
            let single = evaluate_split(split.name(), &samples, &[entry], args.margin)?;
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
        for report in &reports {
            print_report(report);
        }
    }
    Ok(())
}

fn print_report(report: &SplitReport) {
    println!(
        "\n## {} split: {} samples, MSE in the centred model frame, semantic margin {} model units\n",
        report.split, report.samples, report.margin
    );
    println!("| model | params | teacher-forced MSE | generation MSE | × naive | semantic success | start err | goal err | collisions | roughness | max deviation |");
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
