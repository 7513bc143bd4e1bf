//! `sayshape run SCRIPT [--out DIR]`: replays a headless script (see [`crate::script`]) through
//! the console's app with the real services, then prints where the log and recording went and the
//! session's study table.

use std::path::PathBuf;

use anyhow::Context;

use crate::commands::console::DEFAULT_SESSIONS;
use crate::logs::rerun::LiveViewer;
use crate::logs::session::read_session;
use crate::pipeline::ModelChoice;
use crate::script;
use crate::services::RobotArgs;
use crate::study::StudyTable;
use crate::wiring::{AudioInput, LogOptions, ServiceOptions};

/// Arguments of `sayshape run`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// The script (TOML; the format is documented in the README and `recordings/scripts/`).
    pub script: PathBuf,
    /// Directory of the session log (`.jsonl`) and recording (`.rrd`).
    #[arg(long, value_name = "DIR", default_value = DEFAULT_SESSIONS)]
    pub out: PathBuf,
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The reshaping model.
    #[command(flatten)]
    pub models: ModelChoice,
    /// The whisper model for `speak` steps: `tiny.en` (the store's, the default), `base` (the
    /// store's optional multilingual base) or a GGML file's path.
    #[arg(long, value_name = "tiny.en|base|PATH", default_value = "tiny.en")]
    pub whisper_model: speech::WhisperModel,
}

/// Runs `sayshape run`.
pub fn run(args: RunArgs) -> anyhow::Result<()> {
    let services = ServiceOptions {
        models: args.models,
        robot: args.robot,
        whisper_model: args.whisper_model,
        audio: AudioInput::WavFiles,
    };
    let logs = LogOptions { dir: args.out, live: LiveViewer::Off };
    let report =
        script::run(&args.script, services, &logs).with_context(|| format!("script {}", args.script.display()))?;
    let session = read_session(&report.log).context("reading the session log back")?;
    let table = StudyTable::from_sessions(std::slice::from_ref(&session));
    println!("session log: {}", report.log.display());
    println!("recording:   {}", report.recording.display());
    print!("{}", table.to_markdown());
    Ok(())
}
