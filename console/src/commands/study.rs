//! `sayshape study`: `plan` writes a counterbalanced study plan; `export --sessions DIR --format
//! csv|json|md [--per-trial] [--plan FILE] [--out FILE] [--skip-invalid]` gives the paper's
//! user-study table with its spread; `plot --sessions DIR --out DIR` draws its figures.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::{Args, Subcommand, ValueEnum};

use crate::logs::session::Interface;
use crate::study::plan::StudyPlan;
use crate::study::{InvalidLogs, StudyTable, load_sessions, plot};

/// Arguments of `sayshape study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// What to do with the study's session logs.
    #[command(subcommand)]
    pub command: StudyCommand,
}

/// The subcommands of `sayshape study`.
#[derive(Debug, Subcommand)]
pub enum StudyCommand {
    /// Per interface: trials, average iterations, success rate %, average time with their spread
    /// across participants, the ratings; plus per participant (or one row per trial).
    Export(ExportArgs),
    /// Bar charts with 95 % confidence intervals per interface (iterations, time, success, each
    /// rating) and the time per trial per participant, as PNG and SVG.
    Plot(PlotArgs),
    /// Writes a counterbalanced plan (balanced Latin square) with the default questionnaire.
    Plan(PlanArgs),
}

/// Which session logs to read, shared by `export` and `plot`.
#[derive(Debug, Args)]
pub struct SessionsArgs {
    /// Directory holding the session logs (`*.jsonl`, not searched recursively).
    #[arg(long, value_name = "DIR")]
    pub sessions: PathBuf,
    /// Leave out lines that are not valid records, and logs that cannot be read at all (each is
    /// named on standard error, with how many lines were left out), instead of failing.
    #[arg(long)]
    pub skip_invalid: bool,
    /// The study plan: the export lists the planned blocks without all their marked trials.
    #[arg(long, value_name = "FILE")]
    pub plan: Option<PathBuf>,
}

/// Arguments of `sayshape study plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// The session logs.
    #[command(flatten)]
    pub sessions: SessionsArgs,
    /// Directory the figures are written to (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Arguments of `sayshape study plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Number of participants (P01, P02, …).
    #[arg(long, value_name = "N")]
    pub participants: usize,
    /// The interfaces, comma-separated.
    #[arg(long, value_name = "LIST", value_delimiter = ',', default_value = "nl,prog,draw,kinesthetic")]
    pub interfaces: Vec<Interface>,
    /// Marked trials per interface block.
    #[arg(long, value_name = "K", default_value_t = 3)]
    pub trials: u32,
    /// The plan file to write.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

/// Arguments of `sayshape study export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The session logs.
    #[command(flatten)]
    pub sessions: SessionsArgs,
    /// Output format: `csv` (for pandas or R), `json`, or `md` (a Markdown report with definitions).
    #[arg(long, value_enum)]
    pub format: ExportFormat,
    /// Write to this file instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// With `--format csv`: one row per trial (participant, interface, trial, iterations, time,
    /// success, ratings) instead of the tables.
    #[arg(long)]
    pub per_trial: bool,
}

/// The formats of `sayshape study export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExportFormat {
    /// Comma-separated values, one row per interface then per participant and interface.
    Csv,
    /// JSON with `interfaces` and `participants` arrays.
    Json,
    /// A Markdown report.
    Md,
}

/// Runs `sayshape study`.
pub fn run(args: StudyArgs) -> anyhow::Result<()> {
    match args.command {
        StudyCommand::Export(args) => export(args),
        StudyCommand::Plot(args) => {
            let table = read_table(&args.sessions)?;
            for path in plot::write_figures(&table, &args.out)? {
                println!("{}", path.display());
            }
            Ok(())
        }
        StudyCommand::Plan(args) => {
            let plan = StudyPlan::counterbalanced(args.participants, &args.interfaces, args.trials)?;
            std::fs::write(&args.out, plan.to_toml()).with_context(|| format!("writing {}", args.out.display()))?;
            eprintln!(
                "{}: {} participants, {} interfaces, {} trials each, the paper's questionnaire after each block",
                args.out.display(),
                plan.participants.len(),
                plan.interfaces.len(),
                plan.trials
            );
            Ok(())
        }
    }
}

fn export(args: ExportArgs) -> anyhow::Result<()> {
    if args.per_trial && args.format != ExportFormat::Csv {
        bail!("--per-trial writes CSV rows: use it with --format csv");
    }
    let table = read_table(&args.sessions)?;
    let text = match args.format {
        ExportFormat::Csv if args.per_trial => table.to_trials_csv(),
        ExportFormat::Csv => table.to_csv(),
        ExportFormat::Json => table.to_json(),
        ExportFormat::Md => table.to_markdown(),
    };
    match &args.out {
        Some(path) => std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?,
        None => print!("{text}"),
    }
    Ok(())
}

/// Reads the logs (warning about what was left out) into the study table, with the plan's
/// missing blocks when a plan is given; an error when no trial was marked.
fn read_table(args: &SessionsArgs) -> anyhow::Result<StudyTable> {
    let invalid = if args.skip_invalid { InvalidLogs::Skip } else { InvalidLogs::Fail };
    let loaded = load_sessions(&args.sessions, invalid).context("reading the session logs")?;
    for error in &loaded.skipped {
        eprintln!("warning: skipped: {error}");
    }
    for (duplicate, kept) in &loaded.duplicates {
        eprintln!(
            "warning: {} is a copy of {} (the same session id): the session is counted once",
            duplicate.display(),
            kept.display()
        );
    }
    for session in &loaded.sessions {
        if let Some(first) = session.skipped_lines.first() {
            eprintln!(
                "warning: {}: skipped {} invalid line(s), the first line {}: {}",
                session.path.display(),
                session.skipped_lines.len(),
                first.line,
                first.reason
            );
        }
        if let Some(tail) = session.truncated_tail {
            eprintln!(
                "warning: {}: line {} is cut off ({} bytes, a crash while writing?) and was ignored",
                session.path.display(),
                tail.line,
                tail.bytes
            );
        }
    }
    let mut table = StudyTable::from_sessions(&loaded.sessions);
    if let Some(path) = &args.plan {
        table = table.with_plan(&StudyPlan::load(path)?);
        warn_missing(&table, path);
    }
    if table.is_empty() {
        bail!(
            "no marked trial in the {} session log(s) read from {} ({} unmarked): mark each trial a success or failure",
            loaded.sessions.len(),
            args.sessions.display(),
            table.unmarked_trials
        );
    }
    Ok(table)
}

fn warn_missing(table: &StudyTable, plan: &Path) {
    for block in &table.missing {
        eprintln!(
            "warning: {}: {} block {} ({}) has {} of {} marked trials",
            plan.display(),
            block.participant,
            block.block,
            block.interface,
            block.marked,
            block.planned
        );
    }
}
