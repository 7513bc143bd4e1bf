//! `sayshape console`: the operator console in the terminal.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use anyhow::Context;
use reshaper::Scene;

use crate::tui::action::ActionQueue;
use crate::tui::app::App;
use crate::tui::boundary::Services;
use crate::tui::keys::KeyConfig;
use crate::tui::runtime;
use crate::tui::session::StudyLabels;
use crate::tui::tui::Tui;

/// The participant recorded when none is given.
const DEFAULT_PARTICIPANT: &str = "-";
/// The interface recorded when none is given.
const DEFAULT_INTERFACE: &str = "language";

/// Options of `sayshape console`.
#[derive(Debug, Clone, PartialEq, clap::Args)]
pub struct ConsoleArgs {
    /// Scene file (TOML); the built-in bartender demo when omitted.
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// Participant id shown in the study panel.
    #[arg(long, value_name = "P", default_value = DEFAULT_PARTICIPANT)]
    pub participant: String,
    /// Interface under test, shown in the study panel.
    #[arg(long, value_name = "I", default_value = DEFAULT_INTERFACE)]
    pub interface: String,
    /// Number of the first trial.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub trial: u32,
}

impl Default for ConsoleArgs {
    /// The demo scene, no participant, the language interface, trial 1.
    fn default() -> Self {
        ConsoleArgs {
            scene: None,
            participant: DEFAULT_PARTICIPANT.to_string(),
            interface: DEFAULT_INTERFACE.to_string(),
            trial: 1,
        }
    }
}

/// Runs the console until the operator quits.
pub fn run(args: ConsoleArgs) -> anyhow::Result<()> {
    let scene = match &args.scene {
        Some(path) => Scene::load(path).with_context(|| format!("cannot open the scene {}", path.display()))?,
        None => Scene::demo(),
    };
    let original = scene.trajectory().cloned().with_context(|| {
        format!("scene '{}' gives only a start and a goal; the console needs its original path's waypoints", scene.name)
    })?;
    let labels = StudyLabels { participant: args.participant, interface: args.interface, first_trial: args.trial };
    let mut app = App::new(Arc::new(scene), original, labels, KeyConfig::default(), Instant::now());
    let mut services = Services::default();
    let mut queue = ActionQueue::new();
    let mut tui = Tui::enter()?;
    let runtime =
        tokio::runtime::Builder::new_multi_thread().enable_all().build().context("cannot start the async runtime")?;
    runtime.block_on(async {
        let events = crossterm::event::EventStream::new();
        runtime::run(tui.terminal(), &mut app, events, &mut queue, &mut services).await
    })?;
    Ok(())
}
