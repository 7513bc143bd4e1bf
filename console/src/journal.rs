//! The journal: watches the app's actions and writes each step of the operator loop to the
//! session log and the Rerun recording, for interactive sessions and headless scripts alike.
//!
//! What is logged comes from what the app did, not from what was asked: a confirm that the app
//! refused (violations, a busy robot) writes nothing, a confirm that sent the path writes
//! `confirm` and `send`.

use std::path::{Path, PathBuf};

use anyhow::Context;
use reshaper::{Scene, Trajectory};

use crate::recording::{LiveViewer, Recorder};
use crate::session::{
    CommandInput, Event, ExecutionResult, NameCorrection, Record, SessionInfo, SessionLog, TimingMs, TrialMark,
};
use crate::tui::action::{Action, Effect, TrialResult};
use crate::tui::app::App;
use crate::tui::boundary::{ExecutionId, Outcome};
use crate::tui::runtime::Observer;

/// Where push-to-talk audio comes from in an interactive session.
pub const MICROPHONE_SOURCE: &str = "microphone";

/// What the app looked like just before an action, as far as the log needs it.
#[derive(Debug, Clone, Copy, Default)]
struct Before {
    pending: bool,
    history_index: usize,
    running: Option<ExecutionId>,
    finished_trials: usize,
}

/// The session log and the Rerun recording of one session, fed by the app's actions.
pub struct Journal {
    log: SessionLog,
    recorder: Recorder,
    audio_source: String,
    spoken: Option<String>,
    proposal_iteration: u32,
    next_trial: Option<u32>,
    before: Before,
}

impl Journal {
    /// Creates the session log in `dir` and the `.rrd` next to it (streamed live as `live` asks).
    pub fn create(
        dir: &Path,
        info: SessionInfo,
        scene: &Scene,
        scene_path: &Trajectory,
        live: &LiveViewer,
    ) -> anyhow::Result<Journal> {
        let log = SessionLog::create(dir, info).context("creating the session log")?;
        let recorder =
            Recorder::create(&log.recording_path(), scene, scene_path, live).context("creating the Rerun recording")?;
        Ok(Journal {
            log,
            recorder,
            audio_source: MICROPHONE_SOURCE.to_string(),
            spoken: None,
            proposal_iteration: 0,
            next_trial: None,
            before: Before::default(),
        })
    }

    /// The session log file.
    pub fn log_path(&self) -> PathBuf {
        self.log.path().to_owned()
    }

    /// The Rerun recording file.
    pub fn recording_path(&self) -> PathBuf {
        self.log.recording_path()
    }

    /// Names the audio the next transcript comes from (a WAV file in scripts).
    pub fn set_audio_source(&mut self, source: &str) {
        self.audio_source = source.to_string();
    }

    /// Writes `session_end` and closes both files.
    pub fn finish(self) -> anyhow::Result<()> {
        let Journal { log, mut recorder, .. } = self;
        let record = log.finish().context("closing the session log")?;
        recorder.record(&record).context("recording the session end")?;
        recorder.finish().context("closing the Rerun recording")?;
        Ok(())
    }

    /// Writes `event`, opening the trial after a mark first (so a session that ends right after
    /// its last mark has no empty trial).
    fn write(&mut self, event: Event) -> anyhow::Result<()> {
        if let Some(trial) = self.next_trial.take() {
            let record = self.log.start_trial(trial).context("writing the session log")?;
            self.record(&record)?;
        }
        let record = self.log.append(event).context("writing the session log")?;
        self.record(&record)
    }

    fn record(&mut self, record: &Record) -> anyhow::Result<()> {
        self.recorder.record(record).context("writing the Rerun recording")
    }

    fn submitted(&mut self, command: &str) -> anyhow::Result<()> {
        let command = command.trim();
        if self.spoken.take().as_deref() == Some(command) {
            // Already logged as an audio command and its transcript.
            return Ok(());
        }
        self.write(Event::Command { input: CommandInput::Typed { text: command.to_string() } })
    }

    fn proposed(&mut self, app: &App) -> anyhow::Result<()> {
        let session = app.session();
        let crate::tui::session::ReshapeState::Proposed { command, proposal } = &session.reshape else {
            return Ok(());
        };
        self.proposal_iteration = session.study.iterations;
        let millis = |duration: std::time::Duration| duration.as_secs_f64() * 1000.0;
        self.write(Event::Proposal {
            iteration: self.proposal_iteration,
            command: command.clone(),
            original: proposal.original.waypoints().to_vec(),
            reshaped: proposal.reshaped.waypoints().to_vec(),
            target: proposal.target.as_ref().map(|target| target.label.clone()),
            similarity: proposal.target.as_ref().and_then(|target| target.similarity),
            timing: TimingMs {
                encode_ms: millis(proposal.timing.encode),
                decode_ms: millis(proposal.timing.decode),
                total_ms: millis(proposal.timing.total),
            },
            unknown_target: proposal.unknown_target.clone(),
            notes: proposal.notes.clone(),
        })?;
        self.write(Event::Safety { ok: proposal.safety.is_ok(), violations: proposal.safety.violations.clone() })
    }

    fn marked(&mut self, app: &App, result: TrialResult) -> anyhow::Result<()> {
        let result = match result {
            TrialResult::Success => TrialMark::Success,
            TrialResult::Failure => TrialMark::Failure,
        };
        self.write(Event::TrialMarked { result })?;
        self.next_trial = Some(app.session().study.trial);
        Ok(())
    }
}

/// The session log's form of an outcome.
fn execution_result(outcome: &Outcome) -> ExecutionResult {
    match outcome {
        Outcome::Succeeded { duration } => {
            ExecutionResult::Succeeded { duration_ms: u64::try_from(duration.as_millis()).unwrap_or(u64::MAX) }
        }
        Outcome::Cancelled => ExecutionResult::Cancelled,
        Outcome::Failed { reason } => ExecutionResult::Failed { reason: reason.clone() },
        Outcome::Refused { violations } => ExecutionResult::Refused { violations: violations.clone() },
    }
}

impl Observer for Journal {
    fn before(&mut self, app: &App, _action: &Action) {
        let session = app.session();
        self.before = Before {
            pending: session.pending().is_some(),
            history_index: session.history.current_index(),
            running: session.robot.running.as_ref().map(|running| running.id),
            finished_trials: session.study.finished.len(),
        };
    }

    fn after(&mut self, app: &App, action: &Action, effect: Option<&Effect>) -> anyhow::Result<()> {
        let session = app.session();
        let before = self.before;
        match (action, effect) {
            (Action::Submit(command), Some(Effect::Reshape(_))) => self.submitted(command),
            (Action::ProposalReady(..), _) if !before.pending && session.pending().is_some() => self.proposed(app),
            (Action::TranscriptReady(transcript), _) => {
                self.write(Event::Command { input: CommandInput::Audio { file: self.audio_source.clone() } })?;
                self.write(Event::Transcript {
                    heard: transcript.heard.clone(),
                    corrected: transcript.text.clone(),
                    corrections: transcript
                        .corrections
                        .iter()
                        .map(|correction| NameCorrection {
                            heard: correction.heard.clone(),
                            corrected: correction.corrected.clone(),
                        })
                        .collect(),
                })?;
                self.spoken = Some(transcript.text.trim().to_string());
                Ok(())
            }
            (Action::Confirm, Some(Effect::Execute(request))) => {
                self.write(Event::Confirm { iteration: self.proposal_iteration })?;
                self.write(Event::Send { iteration: self.proposal_iteration, waypoints: request.trajectory.len() })
            }
            (Action::PickTarget(index), Some(Effect::Reshape(_))) => self.write(Event::TargetPicked {
                iteration: self.proposal_iteration,
                object: session.scene.objects.get(*index).map(|object| object.label.clone()).unwrap_or_default(),
            }),
            (Action::Reject | Action::EditCommand, _) if before.pending && session.pending().is_none() => {
                self.write(Event::Reject { iteration: self.proposal_iteration })
            }
            (Action::Undo, _) if session.history.current_index() < before.history_index => self.write(Event::Undo),
            (Action::Redo, _) if session.history.current_index() > before.history_index => self.write(Event::Redo),
            (Action::Outcome(id, outcome), _) if before.running == Some(*id) => self
                .write(Event::Outcome { result: execution_result(outcome), executed: session.robot.executed.clone() }),
            (Action::MarkTrial(result), _) if session.study.finished.len() > before.finished_trials => {
                self.marked(app, *result)
            }
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;
    use std::time::{Duration, Instant};

    use reshaper::Scene;

    use super::*;
    use crate::session::{Interface, read_session};
    use crate::tui::action::{ActionQueue, ActionSender};
    use crate::tui::boundary::{
        ExecuteRequest, Proposal, ReshapeRequest, ReshapeService, ReshapeTiming, RobotService, SafetyResult, Services,
        Similarity, Target, Transcript,
    };
    use crate::tui::keys::KeyConfig;
    use crate::tui::runtime;
    use crate::tui::session::StudyLabels;

    /// Bends the path's middle 5 cm and reports `violations`.
    struct BendingReshaper {
        violations: Vec<String>,
    }

    impl ReshapeService for BendingReshaper {
        fn reshape(&mut self, request: ReshapeRequest, reply: ActionSender) {
            let last = request.original.len() - 1;
            let reshaped = request
                .original
                .waypoints()
                .iter()
                .enumerate()
                .map(|(index, p)| if index == 0 || index == last { *p } else { [p[0] - 0.05, p[1], p[2]] })
                .collect();
            let similarity = Similarity { label: "crystal glasses".into(), score: 0.9 };
            reply.send(Action::ProposalReady(
                request.id,
                Proposal {
                    original: request.original,
                    reshaped: Trajectory::new(reshaped),
                    target: Some(Target { label: similarity.label.clone(), similarity: Some(similarity.score) }),
                    similarities: vec![similarity],
                    safety: SafetyResult { violations: self.violations.clone() },
                    timing: ReshapeTiming { total: Duration::from_millis(20), ..ReshapeTiming::default() },
                    unknown_target: None,
                    notes: Vec::new(),
                },
            ));
        }
    }

    /// Reports one tool position and success.
    struct InstantRobot;

    impl RobotService for InstantRobot {
        fn execute(&mut self, request: ExecuteRequest, reply: ActionSender) {
            reply.send(Action::RobotFeedback(crate::tui::boundary::RobotFeedback {
                execution: request.id,
                progress: 1.0,
                tool_position: request.trajectory.goal(),
            }));
            reply.send(Action::Outcome(request.id, Outcome::Succeeded { duration: Duration::from_millis(30) }));
        }

        fn cancel(&mut self, _id: ExecutionId, _reply: ActionSender) {}
    }

    fn info() -> SessionInfo {
        SessionInfo { participant: "P05".into(), interface: Interface::Nl, first_trial: 1, scene: "bartender".into() }
    }

    fn app(scene: &Scene) -> App {
        let labels = StudyLabels { participant: "P05".into(), interface: Interface::Nl, first_trial: 1 };
        let path = scene.trajectory().unwrap().clone();
        App::new(Arc::new(scene.clone()), path, labels, KeyConfig::default(), Instant::now())
    }

    /// The demo scene and a journal of a session on it in `dir`, without a live viewer.
    fn demo_journal(dir: &Path) -> (Scene, Journal) {
        let scene = Scene::demo();
        let path = scene.trajectory().unwrap().clone();
        let journal = Journal::create(dir, info(), &scene, &path, &LiveViewer::Off).unwrap();
        (scene, journal)
    }

    /// Applies `actions` one by one, each followed by the services' answers.
    fn play(app: &mut App, services: &mut Services, journal: &mut Journal, actions: Vec<Action>) {
        let mut queue = ActionQueue::new();
        let reply = queue.sender();
        for action in actions {
            runtime::apply(app, action, services, &reply, journal).unwrap();
            runtime::drain(app, &mut queue, services, journal).unwrap();
        }
    }

    fn tags(path: &Path) -> Vec<(u32, &'static str)> {
        read_session(path).unwrap().records.iter().map(|record| (record.trial, record.event.tag())).collect()
    }

    #[test]
    fn the_operator_loop_is_logged_step_by_step_and_the_next_trial_opens_with_its_first_event() {
        let dir = tempfile::tempdir().unwrap();
        let (scene, mut journal) = demo_journal(dir.path());
        let mut services = Services {
            reshaper: Some(Box::new(BendingReshaper { violations: Vec::new() })),
            robot: Some(Box::new(InstantRobot)),
            ..Services::default()
        };
        let mut app = app(&scene);
        play(
            &mut app,
            &mut services,
            &mut journal,
            vec![
                Action::Submit("stay away from the glasses".into()),
                Action::Reject,
                Action::TranscriptReady(Transcript {
                    text: "avoid the crystal glasses".into(),
                    heard: "avoid the crystal classes".into(),
                    corrections: Vec::new(),
                }),
                Action::Submit("avoid the crystal glasses".into()),
                Action::Confirm,
                Action::Undo,
                Action::Redo,
                Action::MarkTrial(TrialResult::Success),
                Action::Submit("a bit to the left".into()),
            ],
        );
        let log = journal.log_path();
        journal.finish().unwrap();
        assert_eq!(
            tags(&log),
            [
                (1, "session_start"),
                (1, "trial_start"),
                (1, "command"),
                (1, "proposal"),
                (1, "safety"),
                (1, "reject"),
                (1, "command"),
                (1, "transcript"),
                (1, "proposal"),
                (1, "safety"),
                (1, "confirm"),
                (1, "send"),
                (1, "outcome"),
                (1, "undo"),
                (1, "redo"),
                (1, "trial_marked"),
                (2, "trial_start"),
                (2, "command"),
                (2, "proposal"),
                (2, "safety"),
                (2, "session_end"),
            ]
        );
        let records = read_session(&log).unwrap().records;
        assert!(
            matches!(&records[6].event, Event::Command { input: CommandInput::Audio { file } } if file == MICROPHONE_SOURCE)
        );
        assert!(matches!(&records[10].event, Event::Confirm { iteration: 2 }));
        assert!(matches!(&records[12].event, Event::Outcome { executed, .. } if executed.len() == 1));
    }

    #[test]
    fn a_session_ending_right_after_a_mark_has_no_empty_trial() {
        let dir = tempfile::tempdir().unwrap();
        let (scene, mut journal) = demo_journal(dir.path());
        let mut app = app(&scene);
        play(&mut app, &mut Services::default(), &mut journal, vec![Action::MarkTrial(TrialResult::Failure)]);
        let log = journal.log_path();
        journal.finish().unwrap();
        assert_eq!(tags(&log), [(1, "session_start"), (1, "trial_start"), (1, "trial_marked"), (1, "session_end")]);
    }

    #[test]
    fn a_confirm_the_app_refuses_writes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let (scene, mut journal) = demo_journal(dir.path());
        let mut services = Services {
            reshaper: Some(Box::new(BendingReshaper {
                violations: vec!["waypoint 3 is inside 'crystal glasses'".into()],
            })),
            robot: Some(Box::new(InstantRobot)),
            ..Services::default()
        };
        let mut app = app(&scene);
        play(
            &mut app,
            &mut services,
            &mut journal,
            vec![Action::Submit("closer to the glasses".into()), Action::Confirm],
        );
        let log = journal.log_path();
        journal.finish().unwrap();
        let logged = tags(&log);
        assert_eq!(logged.iter().filter(|(_, tag)| *tag == "confirm" || *tag == "send").count(), 0, "{logged:?}");
        let records = read_session(&log).unwrap().records;
        assert!(
            records.iter().any(
                |record| matches!(&record.event, Event::Safety { ok: false, violations } if violations.len() == 1)
            )
        );
    }
}
