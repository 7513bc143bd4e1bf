//! `sayshape console`: the operator console in the terminal, with the reshaping model, the robot
//! link and push-to-talk speech plugged in, every step written to the session log and the Rerun
//! recording.

use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::core::state::StudyLabels;
use crate::logs::rerun::LiveViewer;
use crate::logs::session::Interface;
use crate::pipeline::ModelChoice;
use crate::services::RobotArgs;
use crate::study::plan::{PlannedBlock, StudyPlan};
use crate::study::questionnaire::Questionnaire;
use crate::study::{InvalidLogs, StudyTable, load_sessions};
use crate::tui::event_loop;
use crate::tui::keys::KeyConfig;
use crate::tui::screen::Screen;
use crate::tui::terminal::Tui;
use crate::wiring::{AudioInput, Console, ConsoleBuilder, LogOptions, ServiceOptions};

/// The participant recorded when none is given.
pub const DEFAULT_PARTICIPANT: &str = "operator";
/// Where session logs and recordings go when `--sessions` is not given.
pub const DEFAULT_SESSIONS: &str = "sessions";

/// The study and recording options shared by `sayshape console` and `sayshape run`.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct RecordingArgs {
    /// Stream the recording live: `--rerun spawn` starts a viewer, `--rerun connect HOST:PORT`
    /// streams to a running one. The `.rrd` file is written either way.
    #[arg(long, num_args = 1..=2, value_names = ["MODE", "ADDR"])]
    pub rerun: Vec<String>,
    /// Directory of the session logs (`.jsonl`) and recordings (`.rrd`).
    #[arg(long, value_name = "DIR", default_value = DEFAULT_SESSIONS)]
    pub sessions: PathBuf,
}

impl RecordingArgs {
    /// The live viewer the options ask for.
    pub fn live_viewer(&self) -> anyhow::Result<LiveViewer> {
        match self.rerun.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
            [] => Ok(LiveViewer::Off),
            ["spawn"] => Ok(LiveViewer::Spawn),
            ["connect", address] => Ok(LiveViewer::Connect((*address).to_string())),
            ["connect"] => anyhow::bail!("--rerun connect needs the viewer's address: --rerun connect HOST:PORT"),
            ["spawn", extra] => anyhow::bail!("--rerun spawn takes no address, but '{extra}' was given"),
            [mode, ..] => anyhow::bail!("unknown --rerun mode '{mode}'; expected spawn or connect HOST:PORT"),
        }
    }
}

/// Options of `sayshape console`.
#[derive(Debug, Clone, clap::Args)]
pub struct ConsoleArgs {
    /// Scene file (TOML); the built-in bartender demo when omitted.
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// Participant id shown in the study panel and written to the session log.
    #[arg(long, value_name = "P", default_value = DEFAULT_PARTICIPANT)]
    pub participant: String,
    /// Interface under test: nl (typed or spoken commands), prog (CHOMP weights with the keyboard),
    /// draw (a path drawn with the mouse) or kinesthetic (the arm guided by hand, recorded).
    #[arg(long, value_name = "I", default_value = "nl")]
    pub interface: Interface,
    /// Number of the first trial.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub trial: u32,
    /// A study plan (`sayshape study plan`): the participant's next block not yet done in the
    /// sessions directory picks the interface, and its questionnaire is asked.
    #[arg(long, value_name = "FILE")]
    pub plan: Option<PathBuf>,
    /// A key file remapping keys (default: `~/.config/sayshape/keys.toml` when it exists).
    #[arg(long, value_name = "FILE")]
    pub keys: Option<PathBuf>,
    /// Write every key binding (the defaults, or `--keys`' remapping) to FILE and exit: a key
    /// file to edit.
    #[arg(long, value_name = "FILE")]
    pub write_keys: Option<PathBuf>,
    /// The robot.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// Session log and Rerun recording.
    #[command(flatten)]
    pub recording: RecordingArgs,
    /// The reshaping model.
    #[command(flatten)]
    pub models: ModelChoice,
    /// The whisper model for speech: `tiny.en` (the store's, the default), `base` (the store's
    /// optional multilingual base: `sayshape models fetch --whisper base`) or a GGML file's path.
    #[arg(long, value_name = "tiny.en|base|PATH", default_value = "tiny.en")]
    pub whisper_model: speech::WhisperModel,
    /// Hands-free speech: the talk key starts listening, the capture starts when speech starts
    /// and ends after a short pause (a level meter shows the input); without it the talk key
    /// starts and stops the capture.
    #[arg(long)]
    pub hands_free: bool,
}

impl Default for ConsoleArgs {
    /// The demo scene with SimPanda, the nl interface, trial 1, sessions in `./sessions/`.
    fn default() -> Self {
        ConsoleArgs {
            scene: None,
            participant: DEFAULT_PARTICIPANT.to_string(),
            interface: Interface::Nl,
            trial: 1,
            plan: None,
            keys: None,
            write_keys: None,
            robot: RobotArgs { sim_time_scale: 1.0, ..RobotArgs::default() },
            recording: RecordingArgs { rerun: Vec::new(), sessions: PathBuf::from(DEFAULT_SESSIONS) },
            models: ModelChoice::default(),
            whisper_model: speech::WhisperModel::TinyEn,
            hands_free: false,
        }
    }
}

/// Runs the console until the operator quits; with a plan, the participant's blocks one after
/// the other, each in its own session, until every block is done or the operator quits.
pub fn run(args: ConsoleArgs) -> anyhow::Result<()> {
    let keys = KeyConfig::load(args.keys.as_deref())?;
    if let Some(path) = &args.write_keys {
        std::fs::write(path, keys.to_file()).with_context(|| format!("writing {}", path.display()))?;
        eprintln!(
            "{}: every key binding; pass it with --keys or copy it to ~/.config/sayshape/keys.toml",
            path.display()
        );
        return Ok(());
    }
    let Some(plan) = &args.plan else {
        run_session(&args, keys, args.interface, Questionnaire::default(), None)?;
        return Ok(());
    };
    let Some(mut next) = planned_block(plan, &args.participant, &args.recording.sessions)? else {
        anyhow::bail!("participant '{}' has done every block of {}", args.participant, plan.display());
    };
    loop {
        let (interface, questionnaire, block) = next;
        eprintln!("{}: block {} of {}, {}", args.participant, block.number, block.of, interface.display_name());
        if !run_session(&args, keys.clone(), interface, questionnaire, Some(block))? {
            return Ok(());
        }
        match planned_block(plan, &args.participant, &args.recording.sessions)? {
            Some(following) => next = following,
            None => {
                eprintln!("{} has done every planned block", args.participant);
                return Ok(());
            }
        }
    }
}

/// Runs one session of the console on `interface` until the operator quits or the plan's
/// `block` is finished (its trials marked and the questionnaire answered); returns whether it was.
fn run_session(
    args: &ConsoleArgs,
    keys: KeyConfig,
    interface: Interface,
    questionnaire: Questionnaire,
    block: Option<PlannedBlock>,
) -> anyhow::Result<bool> {
    let live = args.recording.live_viewer()?;
    let labels = StudyLabels { participant: args.participant.clone(), interface, first_trial: args.trial };
    let builder = ConsoleBuilder::load(args.scene.as_deref(), labels)?;
    crate::tui::terminal::ensure_terminal()?;
    let services = ServiceOptions {
        models: args.models.clone(),
        robot: args.robot.clone(),
        whisper_model: args.whisper_model.clone(),
        audio: if args.hands_free { AudioInput::HandsFreeMicrophone } else { AudioInput::Microphone },
    };
    let Console { runtime, mut app, mut queue, mut services, mut journal, .. } =
        builder.build(services, &LogOptions { dir: args.recording.sessions.clone(), live })?;
    app.set_study(questionnaire, block);
    let mut screen = Screen::new(app, keys);
    let result = {
        let mut tui = Tui::enter(interface == Interface::Draw)?;
        runtime.block_on(async {
            let events = crossterm::event::EventStream::new();
            event_loop::run(tui.terminal(), &mut screen, events, &mut queue, &mut services, &mut journal).await
        })
    };
    let log = journal.log_path();
    let recording = journal.recording_path();
    journal.finish()?;
    result?;
    eprintln!("session log: {}\nrecording:   {}", log.display(), recording.display());
    Ok(screen.block_finished())
}

/// The interface, questionnaire and block of `participant`'s next block in the plan at `path`:
/// the first in their order without the planned number of marked trials in `sessions`; `None`
/// when every block has them.
fn planned_block(
    path: &Path,
    participant: &str,
    sessions: &Path,
) -> anyhow::Result<Option<(Interface, Questionnaire, PlannedBlock)>> {
    let plan = StudyPlan::load(path)?;
    let table = match load_sessions(sessions, InvalidLogs::Skip) {
        Ok(loaded) => StudyTable::from_sessions(&loaded.sessions),
        Err(_) => StudyTable::from_sessions(&[]),
    };
    let done = |interface| {
        table.participants.iter().any(|row| {
            row.participant == participant
                && row.interface == interface
                && row.stats.trials as u64 >= u64::from(plan.trials)
        })
    };
    let next = plan.next_block(participant, done)?;
    Ok(next.map(|(interface, block)| (interface, plan.questionnaire.clone(), block)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recording(rerun: &[&str]) -> RecordingArgs {
        RecordingArgs { rerun: rerun.iter().map(|word| word.to_string()).collect(), sessions: PathBuf::from("s") }
    }

    #[test]
    fn rerun_options_give_the_live_viewer_or_name_the_mistake() {
        assert_eq!(recording(&[]).live_viewer().unwrap(), LiveViewer::Off);
        assert_eq!(recording(&["spawn"]).live_viewer().unwrap(), LiveViewer::Spawn);
        assert_eq!(
            recording(&["connect", "127.0.0.1:9876"]).live_viewer().unwrap(),
            LiveViewer::Connect("127.0.0.1:9876".into())
        );
        assert!(recording(&["connect"]).live_viewer().unwrap_err().to_string().contains("HOST:PORT"));
        assert!(recording(&["stream"]).live_viewer().unwrap_err().to_string().contains("'stream'"));
    }
}
