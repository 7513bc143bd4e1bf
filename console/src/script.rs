//! Headless scripts: a TOML file of operator steps, replayed through the console's own app state
//! machine (the same [`Action`]s the keys produce) with the real services, the session log and
//! the Rerun recording.
//!
//! ```toml
//! participant = "P01"        # written to the session log
//! interface = "nl"           # nl, prog, draw or kinesthetic; the steps must suit it
//! scene = "../../scenes/bartender.toml"   # optional, relative to the script; the demo scene if omitted
//! first_trial = 1            # optional
//!
//! [[step]]
//! do = "type"                # type a command and press Enter; waits for the proposal
//! text = "stay further away from the crystal glasses"
//!
//! [[step]]
//! do = "speak"               # push-to-talk with a recorded WAV (relative to the script); the
//! file = "../cmd03.wav"      # transcript goes into the command line and is submitted
//!
//! [[step]]
//! do = "set_weights"         # prog: set the CHOMP cost weights and optimise (like Enter);
//! target = "crystal glasses" # waits for the proposal. `target` (a scene label, default the
//! distance = 1.5             # first object) is what `distance` is about: positive further,
//! back = 0.5                 # negative closer; `left`, `right`, `front`, `back` pull the path
//!                            # towards the operator's side; every weight defaults to 0
//!
//! [[step]]
//! do = "draw"                # draw: press the mouse at the first point, drag through the
//! points = [[0.42, -0.42], [0.33, 0.0], [0.55, 0.42]]   # others, release; table [x, y] in
//!                            # metres (world frame); waits for the proposal
//!
//! [[step]]
//! do = "guide"               # kinesthetic: the simulated hand takes the arm to the first
//! points = [[0.42, -0.42, 0.20], [0.33, 0.0, 0.25], [0.55, 0.42, 0.20]]   # point; then the
//!                            # console records /joint_states while the hand pushes the arm
//!                            # through the others ([x, y, z], metres), stops recording and
//!                            # waits for the proposal of the recorded path
//!
//! [[step]]
//! do = "expect_target"       # the pending proposal is about this scene object
//! object = "crystal glasses"
//!
//! [[step]]
//! do = "pick_target"         # the pending proposal named an object the scene does not have:
//! object = "wine bottle"     # say which scene object was meant; waits for the new proposal
//!
//! [[step]]
//! do = "expect_safety"       # the pending proposal's safety check: "ok" or "violation"
//! result = "ok"
//!
//! [[step]]
//! do = "confirm"             # also "reject", "undo", "redo"
//!
//! [[step]]
//! do = "wait_outcome"        # waits for the execution to end; expect: succeeded (default),
//! expect = "succeeded"       # cancelled, failed or refused
//!
//! [[step]]
//! do = "mark"                # the coordinator's mark: "success" or "failure"; the next trial starts
//! result = "success"
//! ```
//!
//! `type` and `speak` need the nl interface, `set_weights` prog, `draw` draw and `guide`
//! kinesthetic; a script that mixes them is refused when it is read. A step whose expectation is
//! not met stops the script with a [`StepFailed`] naming the step number (from 1), what was
//! expected and what was seen.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::Context;
use serde::Deserialize;

use crate::journal::Journal;
use crate::pipeline::{ModelChoice, load_scene, original_trajectory};
use crate::recording::LiveViewer;
use crate::services::{HandRecorder, LinkRobot, ManualPaths, ModelReshaper, RobotArgs, WavQueue, WavSpeech};
use crate::session::{Interface, SessionInfo};
use crate::tui::action::{Action, ActionQueue, TrialResult};
use crate::tui::app::App;
use crate::tui::boundary::{CostWeights, HandMove, LinkState, Outcome, ReshapeService, Services};
use crate::tui::keys::KeyConfig;
use crate::tui::runtime;
use crate::tui::session::{ReshapeState, SpeechState, StudyLabels};

/// How long a reshape may take (the first one loads the model).
const RESHAPE_TIMEOUT: Duration = Duration::from_secs(300);
/// How long a transcription may take (the first one loads the whisper model).
const SPEECH_TIMEOUT: Duration = Duration::from_secs(300);
/// How long the robot link may take to connect.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(60);
/// How long an execution may take.
const EXECUTION_TIMEOUT: Duration = Duration::from_secs(600);
/// How long the guiding hand may take for one push, and the recorder to hand its path back.
const HAND_TIMEOUT: Duration = Duration::from_secs(120);
/// How close the guiding hand must bring the flange to a point (m).
const HAND_TOLERANCE_M: f64 = 0.005;

/// A headless script, as read from its TOML file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Script {
    /// The participant's id.
    pub participant: String,
    /// The interface under test.
    pub interface: Interface,
    /// The scene file, relative to the script; the demo scene when omitted.
    pub scene: Option<PathBuf>,
    /// The first trial's number.
    #[serde(default = "first_trial")]
    pub first_trial: u32,
    /// The operator's steps, in order.
    #[serde(rename = "step", default)]
    pub steps: Vec<Step>,
}

fn first_trial() -> u32 {
    1
}

/// The safety result a step expects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SafetyExpectation {
    /// No violation.
    Ok,
    /// At least one violation.
    Violation,
}

/// The execution outcome a step expects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutcomeExpectation {
    /// The robot reached the goal.
    #[default]
    Succeeded,
    /// The execution was cancelled.
    Cancelled,
    /// The robot or the link failed.
    Failed,
    /// The last safety check refused the path.
    Refused,
}

/// The coordinator's mark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MarkExpectation {
    /// The trial succeeded.
    Success,
    /// The trial failed.
    Failure,
}

/// One operator step.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "do", rename_all = "snake_case", deny_unknown_fields)]
pub enum Step {
    /// Type a command and submit it; waits for the proposal.
    Type {
        /// The command.
        text: String,
    },
    /// Push-to-talk with a WAV file; the transcript is submitted; waits for the proposal.
    Speak {
        /// The WAV file, relative to the script.
        file: PathBuf,
    },
    /// Prog: set the cost weights and optimise; waits for the proposal.
    SetWeights {
        /// The scene object the distance weight is about; the scene's first object if omitted.
        #[serde(default)]
        target: Option<String>,
        /// Positive: further from the target; negative: closer.
        #[serde(default)]
        distance: f64,
        /// Pull towards the operator's left.
        #[serde(default)]
        left: f64,
        /// Pull towards the operator's right.
        #[serde(default)]
        right: f64,
        /// Pull towards the operator's front.
        #[serde(default)]
        front: f64,
        /// Pull towards the operator's back.
        #[serde(default)]
        back: f64,
    },
    /// Draw: a stroke through table points `[x, y]` (m), released at the last; waits for the
    /// proposal.
    Draw {
        /// The stroke's points, in drawing order.
        points: Vec<[f64; 2]>,
    },
    /// Kinesthetic: the simulated hand takes the arm to the first point, then pushes it through
    /// the others (`[x, y, z]`, m) while `/joint_states` is recorded; waits for the proposal.
    Guide {
        /// The hand's points, in order.
        points: Vec<[f64; 3]>,
    },
    /// The pending proposal is about `object`.
    ExpectTarget {
        /// The scene object's label.
        object: String,
    },
    /// The pending proposal named an object the scene does not have: it is about `object`
    /// instead; waits for the new proposal.
    PickTarget {
        /// The scene object's label.
        object: String,
    },
    /// The pending proposal's safety check gives `result`.
    ExpectSafety {
        /// `ok` or `violation`.
        result: SafetyExpectation,
    },
    /// Confirm the pending proposal (it is sent to the robot).
    Confirm,
    /// Reject the pending proposal.
    Reject,
    /// Go back to the previous accepted path.
    Undo,
    /// Go forward to the path that was undone.
    Redo,
    /// Wait for the running execution to end with `expect`.
    WaitOutcome {
        /// The outcome expected.
        #[serde(default)]
        expect: OutcomeExpectation,
    },
    /// Mark the trial.
    Mark {
        /// `success` or `failure`.
        result: MarkExpectation,
    },
}

impl Step {
    /// The step's name as written in the script.
    pub fn name(&self) -> &'static str {
        match self {
            Step::Type { .. } => "type",
            Step::Speak { .. } => "speak",
            Step::SetWeights { .. } => "set_weights",
            Step::Draw { .. } => "draw",
            Step::Guide { .. } => "guide",
            Step::ExpectTarget { .. } => "expect_target",
            Step::PickTarget { .. } => "pick_target",
            Step::ExpectSafety { .. } => "expect_safety",
            Step::Confirm => "confirm",
            Step::Reject => "reject",
            Step::Undo => "undo",
            Step::Redo => "redo",
            Step::WaitOutcome { .. } => "wait_outcome",
            Step::Mark { .. } => "mark",
        }
    }
}

impl Step {
    /// The interface the step belongs to; `None` for the steps every interface has.
    pub fn interface(&self) -> Option<Interface> {
        match self {
            Step::Type { .. } | Step::Speak { .. } => Some(Interface::Nl),
            Step::SetWeights { .. } => Some(Interface::Prog),
            Step::Draw { .. } => Some(Interface::Draw),
            Step::Guide { .. } => Some(Interface::Kinesthetic),
            _ => None,
        }
    }
}

/// Why a script could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ScriptError {
    /// The file could not be read.
    #[error("cannot read the script {path}: {reason}")]
    Read {
        /// The script file.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The file is not a valid script.
    #[error("{path} is not a valid script: {reason}")]
    Parse {
        /// The script file.
        path: String,
        /// What the TOML parser said.
        reason: String,
    },
    /// A step of another interface than the script's.
    #[error("{path}: step {step} ({name}) belongs to the {needs} interface, but the script tests {interface}")]
    WrongInterface {
        /// The script file.
        path: String,
        /// The step's number, from 1.
        step: usize,
        /// The step's name.
        name: &'static str,
        /// The interface the step needs.
        needs: Interface,
        /// The script's interface.
        interface: Interface,
    },
}

/// A step whose expectation was not met.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("step {step} ({name}): expected {expected}, but {seen}")]
pub struct StepFailed {
    /// The step's number, from 1.
    pub step: usize,
    /// The step's name (`expect_target`, …).
    pub name: &'static str,
    /// What the step expected.
    pub expected: String,
    /// What happened instead.
    pub seen: String,
}

impl Script {
    /// Reads the script at `path`.
    pub fn load(path: &Path) -> Result<Script, ScriptError> {
        let text = std::fs::read_to_string(path)
            .map_err(|error| ScriptError::Read { path: path.display().to_string(), reason: error.to_string() })?;
        let script: Script = toml::from_str(&text)
            .map_err(|error| ScriptError::Parse { path: path.display().to_string(), reason: error.to_string() })?;
        for (index, step) in script.steps.iter().enumerate() {
            if let Some(needs) = step.interface().filter(|needs| *needs != script.interface) {
                return Err(ScriptError::WrongInterface {
                    path: path.display().to_string(),
                    step: index + 1,
                    name: step.name(),
                    needs,
                    interface: script.interface,
                });
            }
        }
        Ok(script)
    }
}

/// What a finished script produced.
#[derive(Debug, Clone)]
pub struct ScriptReport {
    /// The session log.
    pub log: PathBuf,
    /// The Rerun recording.
    pub recording: PathBuf,
}

/// The services and options a script runs with.
pub struct ScriptSetup<'a> {
    /// The reshaping model.
    pub models: ModelChoice,
    /// The robot.
    pub robot: &'a RobotArgs,
    /// A GGML whisper model instead of the store's tiny.en.
    pub whisper_model: Option<PathBuf>,
    /// Where the session log and recording go.
    pub out: &'a Path,
    /// Whether to stream the recording live.
    pub live: LiveViewer,
}

/// Runs the script at `path` to its end. The session log and the recording are closed even when
/// a step fails; the error then names the step.
pub fn run(path: &Path, setup: ScriptSetup<'_>) -> anyhow::Result<ScriptReport> {
    let script = Script::load(path)?;
    let interface = script.interface;
    let base = path.parent().unwrap_or(Path::new("."));
    let scene_path = script.scene.as_ref().map(|scene| base.join(scene));
    let scene = load_scene(scene_path.as_deref())?;
    let original = original_trajectory(&scene)?;
    let nl = interface == Interface::Nl;
    if nl {
        setup.models.prepare()?;
    }
    let mut journal = Journal::create(
        setup.out,
        SessionInfo {
            participant: script.participant.clone(),
            interface,
            first_trial: script.first_trial,
            scene: scene.name.clone(),
        },
        &scene,
        &original,
        &setup.live,
    )?;
    let report = ScriptReport { log: journal.log_path(), recording: journal.recording_path() };
    let runtime =
        tokio::runtime::Builder::new_multi_thread().enable_all().build().context("cannot start the async runtime")?;
    let queue = ActionQueue::new();
    let robot = {
        let _entered = runtime.enter();
        LinkRobot::start(setup.robot, &scene, &original, queue.sender())?
    };
    let (speech, wavs) = WavSpeech::start(setup.whisper_model.clone(), &scene);
    let guide = {
        let _entered = runtime.enter();
        HandRecorder::new(robot.hand(), robot.joint_states())
    };
    // The model and whisper load only for the interface that uses them.
    let services = Services {
        reshaper: nl.then(|| {
            Box::new(ModelReshaper::start(setup.models.clone(), Some(robot.joint_states()), Arc::new(scene.clone()))) as Box<dyn ReshapeService>
        }),
        paths: Some(Box::new(ManualPaths::start(Some(robot.joint_states())))),
        guide: Some(Box::new(guide)),
        speech: Some(Box::new(speech)),
        robot: Some(Box::new(robot)),
    };
    let labels = StudyLabels { participant: script.participant.clone(), interface, first_trial: script.first_trial };
    let app = App::new(Arc::new(scene), original, labels, KeyConfig::default(), Instant::now());
    let mut player = Player { app, queue, services, journal: &mut journal, wavs, base: base.to_owned() };
    let played = runtime.block_on(async {
        for (index, step) in script.steps.iter().enumerate() {
            player.play(index + 1, step).await?;
        }
        anyhow::Ok(())
    });
    drop(player);
    let finished = journal.finish();
    played?;
    finished?;
    Ok(report)
}

/// Plays steps into the app.
struct Player<'a> {
    app: App,
    queue: ActionQueue,
    services: Services,
    journal: &'a mut Journal,
    wavs: WavQueue,
    base: PathBuf,
}

impl Player<'_> {
    fn apply(&mut self, action: Action) -> anyhow::Result<()> {
        let reply = self.queue.sender();
        runtime::apply(&mut self.app, action, &mut self.services, &reply, &mut *self.journal)?;
        Ok(())
    }

    /// Applies the services' answers until `done` holds, or fails after `limit`.
    async fn wait(
        &mut self,
        failed: impl Fn(String) -> StepFailed,
        limit: Duration,
        done: impl Fn(&App) -> bool,
    ) -> anyhow::Result<()> {
        let deadline = tokio::time::Instant::now() + limit;
        while !done(&self.app) {
            match tokio::time::timeout_at(deadline, self.queue.next()).await {
                Ok(Some(action)) => self.apply(action)?,
                Ok(None) => return Err(failed("the console's queue closed".to_string()).into()),
                Err(_) => return Err(failed(format!("nothing happened for {} s", limit.as_secs())).into()),
            }
        }
        self.apply(Action::Tick(Instant::now()))
    }

    /// Applies the services' answers until one satisfies `wanted`, and returns it (applied).
    async fn wait_for_action(
        &mut self,
        failed: impl Fn(String) -> StepFailed,
        limit: Duration,
        wanted: impl Fn(&Action) -> bool,
    ) -> anyhow::Result<Action> {
        let deadline = tokio::time::Instant::now() + limit;
        loop {
            match tokio::time::timeout_at(deadline, self.queue.next()).await {
                Ok(Some(action)) => {
                    let found = wanted(&action).then(|| action.clone());
                    self.apply(action)?;
                    if let Some(found) = found {
                        return Ok(found);
                    }
                }
                Ok(None) => return Err(failed("the console's queue closed".to_string()).into()),
                Err(_) => return Err(failed(format!("nothing happened for {} s", limit.as_secs())).into()),
            }
        }
    }

    /// Pushes the hand to `point` and waits until it holds the flange there.
    async fn push_hand(&mut self, step: usize, name: &'static str, point: [f64; 3]) -> anyhow::Result<()> {
        let expected = format!("the hand at ({:.3}, {:.3}, {:.3})", point[0], point[1], point[2]);
        let failed = |seen| StepFailed { step, name, expected: expected.clone(), seen };
        self.apply(Action::PushHand(HandMove::To(point)))?;
        let answer = self
            .wait_for_action(failed, HAND_TIMEOUT, |action| {
                matches!(action, Action::HandSettled(_) | Action::GuideFailed(_))
            })
            .await?;
        match answer {
            Action::HandSettled(report) => match report.blocked {
                Some(reason) => Err(failed(format!("the arm stopped at {:.3?}: {reason}", report.position)).into()),
                None if reshaper::trajectory::distance(&report.position, &point) > HAND_TOLERANCE_M => {
                    Err(failed(format!("the hand holds the flange at {:.3?}", report.position)).into())
                }
                None => Ok(()),
            },
            Action::GuideFailed(reason) => Err(failed(reason).into()),
            _ => Err(failed(self.status()).into()),
        }
    }

    fn status(&self) -> String {
        match &self.app.session().status {
            Some(status) => format!("the console said '{status}'"),
            None => "the console said nothing".to_string(),
        }
    }

    async fn wait_for_proposal(&mut self, step: usize, name: &'static str) -> anyhow::Result<()> {
        let failed = |seen| StepFailed { step, name, expected: "a proposal".to_string(), seen };
        self.wait(failed, RESHAPE_TIMEOUT, |app| !matches!(app.session().reshape, ReshapeState::Running { .. }))
            .await?;
        match &self.app.session().reshape {
            ReshapeState::Proposed { .. } => Ok(()),
            ReshapeState::Failed { reason, .. } => Err(failed(format!("the reshaper failed: {reason}")).into()),
            _ => Err(failed(self.status()).into()),
        }
    }

    async fn play(&mut self, step: usize, todo: &Step) -> anyhow::Result<()> {
        let name = todo.name();
        let failed = |expected: &str, seen: String| StepFailed { step, name, expected: expected.to_string(), seen };
        self.apply(Action::Tick(Instant::now()))?;
        match todo {
            Step::Type { text } => {
                self.apply(Action::Submit(text.clone()))?;
                self.wait_for_proposal(step, name).await
            }
            Step::Speak { file } => {
                let file = self.base.join(file);
                self.journal.set_audio_source(&file.display().to_string());
                self.wavs.queue(file.clone());
                self.apply(Action::Talk)?;
                self.apply(Action::Talk)?;
                let transcript = |seen| StepFailed { step, name, expected: "a transcript".to_string(), seen };
                self.wait(transcript, SPEECH_TIMEOUT, |app| app.session().speech != SpeechState::Transcribing).await?;
                if let SpeechState::Failed(reason) = &self.app.session().speech {
                    return Err(failed("a transcript", format!("speech failed: {reason}")).into());
                }
                let command = self.app.command_text();
                self.apply(Action::Submit(command))?;
                self.wait_for_proposal(step, name).await
            }
            Step::SetWeights { target, distance, left, right, front, back } => {
                let objects = &self.app.session().scene.objects;
                let index = match target {
                    None => 0,
                    Some(label) => match objects.iter().position(|object| object.label == *label) {
                        Some(index) => index,
                        None => {
                            let known: Vec<&str> = objects.iter().map(|object| object.label.as_str()).collect();
                            let seen = format!("the scene has {}", known.join(", "));
                            return Err(failed(&format!("a scene object named '{label}'"), seen).into());
                        }
                    },
                };
                let weights = CostWeights {
                    target: index,
                    distance: *distance,
                    left: *left,
                    right: *right,
                    front: *front,
                    back: *back,
                };
                self.apply(Action::SetWeights(weights))?;
                self.apply(Action::ProgOptimise)?;
                self.wait_for_proposal(step, name).await
            }
            Step::Draw { points } => {
                let Some((first, rest)) = points.split_first() else {
                    return Err(failed("a stroke", "the step has no points".to_string()).into());
                };
                self.apply(Action::DrawStart(*first))?;
                for point in rest {
                    self.apply(Action::DrawTo(*point))?;
                }
                self.apply(Action::DrawEnd)?;
                self.wait_for_proposal(step, name).await
            }
            Step::Guide { points } => {
                let Some((first, rest)) = points.split_first() else {
                    return Err(failed("a guided path", "the step has no points".to_string()).into());
                };
                self.push_hand(step, name, *first).await?;
                self.apply(Action::ToggleRecording)?;
                if !self.app.session().guide.recording {
                    return Err(failed("the recording started", self.status()).into());
                }
                for point in rest {
                    self.push_hand(step, name, *point).await?;
                }
                self.apply(Action::ToggleRecording)?;
                let recording = |seen| StepFailed { step, name, expected: "the recorded path".to_string(), seen };
                let answer = self
                    .wait_for_action(recording, HAND_TIMEOUT, |action| {
                        matches!(action, Action::Recorded(_) | Action::GuideFailed(_))
                    })
                    .await?;
                if let Action::GuideFailed(reason) = answer {
                    return Err(failed("the recorded path", reason).into());
                }
                self.wait_for_proposal(step, name).await
            }
            Step::ExpectTarget { object } => match self.app.session().pending() {
                Some(proposal) if proposal.target.as_ref().is_some_and(|target| target.label == *object) => Ok(()),
                Some(proposal) => Err(failed(
                    &format!("target '{object}'"),
                    match &proposal.target {
                        Some(target) => match target.similarity {
                            Some(similarity) => {
                                format!("the proposal is about '{}' (similarity {similarity:.2})", target.label)
                            }
                            None => format!("the proposal is about '{}'", target.label),
                        },
                        None => "the proposal is about no object".to_string(),
                    },
                )
                .into()),
                None => Err(failed(&format!("target '{object}'"), "no proposal is pending".to_string()).into()),
            },
            Step::PickTarget { object } => {
                let expected = format!("a proposal asking which object is meant, answered with '{object}'");
                let Some(index) = self.app.session().scene.objects.iter().position(|o| o.label == *object) else {
                    return Err(failed(&expected, format!("the scene has no object '{object}'")).into());
                };
                match self.app.session().pending() {
                    Some(proposal) if proposal.unknown_target.is_some() => {}
                    Some(_) => return Err(failed(&expected, "the proposal's object is in the scene".to_string()).into()),
                    None => return Err(failed(&expected, "no proposal is pending".to_string()).into()),
                }
                self.apply(Action::PickTarget(index))?;
                self.wait_for_proposal(step, name).await
            }
            Step::ExpectSafety { result } => {
                let expected = match result {
                    SafetyExpectation::Ok => "safety ok",
                    SafetyExpectation::Violation => "a safety violation",
                };
                match self.app.session().pending() {
                    Some(proposal) if proposal.safety.is_ok() == (*result == SafetyExpectation::Ok) => Ok(()),
                    Some(proposal) if proposal.safety.is_ok() => {
                        Err(failed(expected, "the safety check passed".to_string()).into())
                    }
                    Some(proposal) => Err(failed(
                        expected,
                        format!("the safety check found: {}", proposal.safety.violations.join("; ")),
                    )
                    .into()),
                    None => Err(failed(expected, "no proposal is pending".to_string()).into()),
                }
            }
            Step::Confirm => {
                let connect = |seen| StepFailed { step, name, expected: "a connected robot".to_string(), seen };
                self.wait(connect, CONNECT_TIMEOUT, |app| app.session().robot.link != LinkState::Connecting).await?;
                if self.app.session().robot.link == LinkState::Disconnected {
                    return Err(failed("a connected robot", "the robot link is disconnected".to_string()).into());
                }
                self.apply(Action::Confirm)?;
                let robot = &self.app.session().robot;
                if robot.running.is_some() || robot.last_outcome.is_some() {
                    Ok(())
                } else {
                    Err(failed("the proposal sent to the robot", self.status()).into())
                }
            }
            Step::Reject => {
                if self.app.session().pending().is_none() {
                    return Err(failed("a proposal to reject", "no proposal is pending".to_string()).into());
                }
                self.apply(Action::Reject)
            }
            Step::Undo | Step::Redo => {
                let before = self.app.session().history.current_index();
                self.apply(if *todo == Step::Undo { Action::Undo } else { Action::Redo })?;
                if self.app.session().history.current_index() == before {
                    return Err(failed(&format!("an accepted path to {name}"), self.status()).into());
                }
                Ok(())
            }
            Step::WaitOutcome { expect } => {
                let waiting = |seen| StepFailed { step, name, expected: "the execution's end".to_string(), seen };
                self.wait(waiting, EXECUTION_TIMEOUT, |app| app.session().robot.running.is_none()).await?;
                let outcome = self.app.session().robot.last_outcome.clone();
                let matches = matches!(
                    (&outcome, expect),
                    (Some(Outcome::Succeeded { .. }), OutcomeExpectation::Succeeded)
                        | (Some(Outcome::Cancelled), OutcomeExpectation::Cancelled)
                        | (Some(Outcome::Failed { .. }), OutcomeExpectation::Failed)
                        | (Some(Outcome::Refused { .. }), OutcomeExpectation::Refused)
                );
                if matches {
                    Ok(())
                } else {
                    let seen = match outcome {
                        Some(outcome) => format!("the execution ended {outcome:?}"),
                        None => "no execution ran".to_string(),
                    };
                    Err(failed(&format!("the outcome {expect:?}").to_lowercase(), seen).into())
                }
            }
            Step::Mark { result } => {
                let before = self.app.session().study.finished.len();
                self.apply(Action::MarkTrial(match result {
                    MarkExpectation::Success => TrialResult::Success,
                    MarkExpectation::Failure => TrialResult::Failure,
                }))?;
                if self.app.session().study.finished.len() == before {
                    return Err(failed("the trial marked", self.status()).into());
                }
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BARTENDER_NL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../recordings/scripts/bartender_nl.toml");

    #[test]
    fn the_committed_bartender_script_parses_and_names_files_that_exist() {
        let script = Script::load(Path::new(BARTENDER_NL)).unwrap();
        assert_eq!((script.participant.as_str(), script.interface), ("P01", Interface::Nl));
        let marks = script.steps.iter().filter(|step| matches!(step, Step::Mark { .. })).count();
        assert_eq!(marks, 3);
        let base = Path::new(BARTENDER_NL).parent().unwrap();
        assert!(base.join(script.scene.as_ref().unwrap()).is_file());
        for step in &script.steps {
            if let Step::Speak { file } = step {
                assert!(base.join(file).is_file(), "{} is missing", file.display());
            }
        }
    }

    #[test]
    fn every_step_kind_parses_from_its_documented_form() {
        let text = r#"
            participant = "P09"
            interface = "nl"
            [[step]]
            do = "type"
            text = "closer to the bottle"
            [[step]]
            do = "speak"
            file = "a.wav"
            [[step]]
            do = "expect_target"
            object = "wine bottle"
            [[step]]
            do = "expect_safety"
            result = "violation"
            [[step]]
            do = "confirm"
            [[step]]
            do = "reject"
            [[step]]
            do = "undo"
            [[step]]
            do = "redo"
            [[step]]
            do = "wait_outcome"
            [[step]]
            do = "mark"
            result = "failure"
        "#;
        let script: Script = toml::from_str(text).unwrap();
        let names: Vec<&str> = script.steps.iter().map(Step::name).collect();
        assert_eq!(
            names,
            [
                "type",
                "speak",
                "expect_target",
                "expect_safety",
                "confirm",
                "reject",
                "undo",
                "redo",
                "wait_outcome",
                "mark"
            ]
        );
        assert_eq!(script.steps[8], Step::WaitOutcome { expect: OutcomeExpectation::Succeeded });
        assert_eq!(script.first_trial, 1);
    }

    #[test]
    fn the_other_interfaces_steps_parse_from_their_documented_form() {
        let text = r#"
            participant = "P09"
            interface = "prog"
            [[step]]
            do = "set_weights"
            target = "crystal glasses"
            distance = 1.5
            back = 0.5
            [[step]]
            do = "draw"
            points = [[0.42, -0.42], [0.33, 0.0], [0.55, 0.42]]
            [[step]]
            do = "guide"
            points = [[0.42, -0.42, 0.20], [0.55, 0.42, 0.20]]
        "#;
        let script: Script = toml::from_str(text).unwrap();
        assert_eq!(
            script.steps[0],
            Step::SetWeights {
                target: Some("crystal glasses".into()),
                distance: 1.5,
                left: 0.0,
                right: 0.0,
                front: 0.0,
                back: 0.5
            }
        );
        assert_eq!(script.steps[1], Step::Draw { points: vec![[0.42, -0.42], [0.33, 0.0], [0.55, 0.42]] });
        assert_eq!(script.steps[2].interface(), Some(Interface::Kinesthetic));
    }

    #[test]
    fn a_step_of_another_interface_is_refused_naming_both() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("mixed.toml");
        let text = "participant = \"P1\"\ninterface = \"draw\"\n[[step]]\ndo = \"type\"\ntext = \"closer\"\n";
        std::fs::write(&path, text).unwrap();
        let error = Script::load(&path).unwrap_err().to_string();
        assert!(error.ends_with("step 1 (type) belongs to the nl interface, but the script tests draw"), "{error}");
    }

    #[test]
    fn the_committed_scripts_of_the_other_interfaces_parse_with_three_trials_each() {
        for (file, interface) in [
            ("bartender_prog.toml", Interface::Prog),
            ("bartender_draw.toml", Interface::Draw),
            ("bartender_kinesthetic.toml", Interface::Kinesthetic),
        ] {
            let path = Path::new(BARTENDER_NL).with_file_name(file);
            let script = Script::load(&path).unwrap();
            assert_eq!(script.interface, interface, "{file}");
            let marks = script.steps.iter().filter(|step| matches!(step, Step::Mark { .. })).count();
            assert_eq!(marks, 3, "{file}");
        }
    }

    #[test]
    fn a_misspelt_step_is_refused_with_the_file_name() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("typo.toml");
        std::fs::write(&path, "participant = \"P1\"\ninterface = \"nl\"\n[[step]]\ndo = \"confrim\"\n").unwrap();
        let error = Script::load(&path).unwrap_err().to_string();
        assert!(error.contains("typo.toml is not a valid script") && error.contains("confrim"), "{error}");
    }

    #[test]
    fn a_failed_step_names_its_number_the_expectation_and_what_was_seen() {
        let failed = StepFailed {
            step: 4,
            name: "expect_target",
            expected: "target 'cellphone'".into(),
            seen: "the proposal is about 'wine bottle' (similarity 0.81)".into(),
        };
        assert_eq!(
            failed.to_string(),
            "step 4 (expect_target): expected target 'cellphone', but the proposal is about 'wine bottle' (similarity 0.81)"
        );
    }
}
