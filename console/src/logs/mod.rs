//! The session's logs: the JSONL session log ([`session`]) that study exports read, and the Rerun
//! recording ([`rerun`]) that shows it. The [`Journal`] writes the events the app reports to
//! both, for interactive sessions and headless scripts alike.
//!
//! What is logged is what the app did, not what was asked: a confirm that the app refused
//! (violations, a busy robot) writes nothing, a confirm that sent the path writes `confirm` and
//! `send`.

pub mod repair;
pub mod rerun;
pub mod session;

use std::path::{Path, PathBuf};

use anyhow::Context;
use reshaper::{Scene, Trajectory};

use self::rerun::{LiveViewer, Recorder};
use self::session::{Event, Record, SessionInfo, SessionLog};

/// Where the log events of each update go: the session log and the Rerun recording.
pub trait LogSink {
    /// Records `update`'s events, in order; `next_trial` (after a mark) opens the next trial.
    fn record(&mut self, log: Vec<Event>, next_trial: Option<u32>) -> anyhow::Result<()>;
}

/// Recording nothing: the loop without a session log (benchmarks and tests).
impl LogSink for () {
    fn record(&mut self, _log: Vec<Event>, _next_trial: Option<u32>) -> anyhow::Result<()> {
        Ok(())
    }
}

/// The session log and the Rerun recording of one session, fed by the app's updates.
pub struct Journal {
    log: SessionLog,
    recorder: Recorder,
    next_trial: Option<u32>,
}

impl Journal {
    /// Creates the session log in `dir` and the `.rrd` next to it (streamed live as `live` asks),
    /// after mending the recordings of sessions a crash cut short in `dir` (see [`repair`]).
    pub fn create(
        dir: &Path,
        info: SessionInfo,
        scene: &Scene,
        scene_path: &Trajectory,
        live: &LiveViewer,
    ) -> anyhow::Result<Journal> {
        for mended in repair::repair_crashed_sessions(dir).context("mending the recordings of crashed sessions")? {
            eprintln!(
                "note: {} was left without its end by a crash; mended ({} messages kept)",
                mended.recording.display(),
                mended.messages
            );
        }
        let log = SessionLog::create(dir, info).context("creating the session log")?;
        let recorder =
            Recorder::create(&log.recording_path(), scene, scene_path, live).context("creating the Rerun recording")?;
        Ok(Journal { log, recorder, next_trial: None })
    }

    /// The session log file.
    pub fn log_path(&self) -> PathBuf {
        self.log.path().to_owned()
    }

    /// The Rerun recording file.
    pub fn recording_path(&self) -> PathBuf {
        self.log.recording_path()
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
    /// its last mark has no empty trial); ratings belong to the trial just marked and open none.
    fn write(&mut self, event: Event) -> anyhow::Result<()> {
        let opens_trial = !matches!(event, Event::Ratings { .. });
        if let Some(trial) = self.next_trial.take_if(|_| opens_trial) {
            let record = self.log.start_trial(trial).context("writing the session log")?;
            self.record_in_rerun(&record)?;
        }
        let record = self.log.append(event).context("writing the session log")?;
        self.record_in_rerun(&record)
    }

    fn record_in_rerun(&mut self, record: &Record) -> anyhow::Result<()> {
        self.recorder.record(record).context("writing the Rerun recording")
    }
}

impl LogSink for Journal {
    fn record(&mut self, log: Vec<Event>, next_trial: Option<u32>) -> anyhow::Result<()> {
        for event in log {
            self.write(event)?;
        }
        if next_trial.is_some() {
            self.next_trial = next_trial;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;
    use std::time::{Duration, Instant};

    use reshaper::Scene;

    use reshaper::model::ObjectSimilarity;

    use super::session::{CommandInput, Interface, read_session};
    use super::*;
    use crate::core::action::{Action, TrialResult};
    use crate::core::app::App;
    use crate::core::boundary::{ReshapeService, RobotService, Services};
    use crate::core::driver;
    use crate::core::messages::{
        ExecuteRequest, ExecutionId, LinkState, Outcome, ReshapeRequest, RobotFeedback, Transcript,
    };
    use crate::core::queue::{ActionQueue, ActionSender};
    use crate::core::state::StudyLabels;
    use crate::pipeline::proposal::total_only;
    use crate::pipeline::safety::too_close_to_the_glasses;
    use crate::pipeline::{Proposal, SafetyReport, SafetyViolation, Target};
    use crate::services::speech::MICROPHONE_SOURCE;

    /// Bends the path's middle 5 cm and reports `violations`.
    struct BendingReshaper {
        violations: Vec<SafetyViolation>,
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
            let similarity = ObjectSimilarity { label: "crystal glasses".into(), similarity: 0.9 };
            reply.send(Action::ProposalReady(
                request.id,
                Box::new(Proposal {
                    original_speed: request.original_speed.clone(),
                    reshaped_speed: request.original_speed,
                    original: request.original,
                    reshaped: Trajectory::new(reshaped),
                    target: Some(Target {
                        label: similarity.label.clone(),
                        similarity: Some(f64::from(similarity.similarity)),
                    }),
                    similarities: vec![similarity],
                    safety: SafetyReport { violations: self.violations.clone(), ..SafetyReport::default() },
                    timing: total_only(20.0),
                    unknown_target: None,
                    notes: Vec::new(),
                    model: None,
                }),
            ));
        }
    }

    /// Reports one tool position and success.
    struct InstantRobot;

    impl RobotService for InstantRobot {
        fn execute(&mut self, request: ExecuteRequest, reply: ActionSender) {
            reply.send(Action::RobotFeedback(RobotFeedback {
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
        App::new(Arc::new(scene.clone()), path, labels, Instant::now())
    }

    /// The demo scene and a journal of a session on it in `dir`, without a live viewer.
    fn demo_journal(dir: &Path) -> (Scene, Journal) {
        let scene = Scene::demo();
        let path = scene.trajectory().unwrap().clone();
        let journal = Journal::create(dir, info(), &scene, &path, &LiveViewer::Off).unwrap();
        (scene, journal)
    }

    /// The bending reshaper (its proposals reporting `violations`) and the instant robot.
    fn bending_and_instant(violations: Vec<SafetyViolation>) -> Services {
        Services {
            reshaper: Some(Box::new(BendingReshaper { violations })),
            robot: Some(Box::new(InstantRobot)),
            ..Services::default()
        }
    }

    /// Applies `actions` one by one, each followed by the services' answers.
    fn play(app: &mut App, services: &mut Services, journal: &mut Journal, actions: Vec<Action>) {
        let mut queue = ActionQueue::new();
        let reply = queue.sender();
        for action in actions {
            driver::apply(app, action, services, &reply, journal).unwrap();
            driver::drain(app, &mut queue, services, journal).unwrap();
        }
    }

    fn tags(path: &Path) -> Vec<(u32, &'static str)> {
        read_session(path).unwrap().records.iter().map(|record| (record.trial, record.event.tag())).collect()
    }

    #[test]
    fn the_operator_loop_is_logged_step_by_step_and_the_next_trial_opens_with_its_first_event() {
        let dir = tempfile::tempdir().unwrap();
        let (scene, mut journal) = demo_journal(dir.path());
        let mut services = bending_and_instant(Vec::new());
        let mut app = app(&scene);
        play(
            &mut app,
            &mut services,
            &mut journal,
            vec![
                Action::LinkChanged(LinkState::Connected { peer: "SimPanda".into() }),
                Action::Submit("stay away from the glasses".into()),
                Action::Reject,
                Action::TranscriptReady(Transcript {
                    text: "avoid the crystal glasses".into(),
                    heard: "avoid the crystal classes".into(),
                    corrections: Vec::new(),
                    source: MICROPHONE_SOURCE.into(),
                    confidence: 0.9,
                    needs_confirmation: false,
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
        let mut services = bending_and_instant(vec![too_close_to_the_glasses()]);
        let mut app = app(&scene);
        play(
            &mut app,
            &mut services,
            &mut journal,
            vec![
                Action::LinkChanged(LinkState::Connected { peer: "SimPanda".into() }),
                Action::Submit("closer to the glasses".into()),
                Action::Confirm,
            ],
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
