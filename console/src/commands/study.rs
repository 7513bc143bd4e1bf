//! `sayshape study export --sessions DIR --format csv|json|md [--out FILE] [--skip-invalid]`: the
//! paper's user-study table from a directory of session logs.

use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::{Args, Subcommand, ValueEnum};

use crate::study::{InvalidLogs, StudyTable, load_sessions};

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
    /// Per interface: trials, average iterations, success rate %, average time; plus per participant.
    Export(ExportArgs),
}

/// Arguments of `sayshape study export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// Directory holding the session logs (`*.jsonl`, not searched recursively).
    #[arg(long, value_name = "DIR")]
    pub sessions: PathBuf,
    /// Output format: `csv` (for pandas or R), `json`, or `md` (a Markdown report with definitions).
    #[arg(long, value_enum)]
    pub format: ExportFormat,
    /// Write to this file instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Leave out lines that are not valid records, and logs that cannot be read at all (each is
    /// named on standard error, with how many lines were left out), instead of failing.
    #[arg(long)]
    pub skip_invalid: bool,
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
    }
}

fn export(args: ExportArgs) -> anyhow::Result<()> {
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
    let table = StudyTable::from_sessions(&loaded.sessions);
    if table.is_empty() {
        bail!(
            "no marked trial in the {} session log(s) read from {} ({} unmarked): mark each trial a success or failure",
            loaded.sessions.len(),
            args.sessions.display(),
            table.unmarked_trials
        );
    }
    let text = match args.format {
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
