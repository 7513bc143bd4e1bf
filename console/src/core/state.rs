//! The console's state: the scene, the accepted paths, the pending proposal, the robot and the
//! study. The app's reducers change it in response to actions; the screen only reads it to draw.

use std::sync::Arc;
use std::time::{Duration, Instant};

use reshaper::{Point3, Scene, Trajectory};

use super::action::TrialResult;
use super::messages::{ExecutionId, LinkState, Outcome, RequestId, Transcript};
use crate::logs::session::Interface;
use crate::pipeline::Proposal;
use crate::pipeline::interface_paths::CostWeights;
use crate::study::plan::PlannedBlock;
use crate::study::questionnaire::Questionnaire;

/// How much one key press changes a Prog weight.
pub const WEIGHT_STEP: f64 = 0.25;
/// The largest Prog weight, either sign.
pub const WEIGHT_LIMIT: f64 = 3.0;

/// The Prog weight the arrow keys change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProgField {
    /// The target object of the distance weight.
    #[default]
    Target,
    /// The signed distance weight (further positive, closer negative).
    Distance,
    /// The left pull.
    Left,
    /// The right pull.
    Right,
    /// The front pull.
    Front,
    /// The back pull.
    Back,
}

impl ProgField {
    /// Every field, in screen order.
    pub const ALL: [ProgField; 6] =
        [ProgField::Target, ProgField::Distance, ProgField::Left, ProgField::Right, ProgField::Front, ProgField::Back];

    /// The field `steps` places further on, wrapping around.
    pub fn step(self, steps: isize) -> ProgField {
        let count = ProgField::ALL.len() as isize;
        let index = ProgField::ALL.iter().position(|field| *field == self).unwrap_or(0) as isize;
        ProgField::ALL[(index + steps).rem_euclid(count) as usize]
    }
}

/// The Prog interface: the weights being edited and the selected one.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ProgState {
    /// The weights.
    pub weights: CostWeights,
    /// The weight the arrow keys change.
    pub field: ProgField,
}

impl ProgState {
    /// Changes the selected weight by `steps` key presses in a scene of `objects` objects: the
    /// target cycles through the objects, the weights move by [`WEIGHT_STEP`] within
    /// ±[`WEIGHT_LIMIT`].
    pub fn adjust(&mut self, steps: i32, objects: usize) {
        let weights = &mut self.weights;
        let value = match self.field {
            ProgField::Target => {
                if objects > 0 {
                    let next = (weights.target as i64 + i64::from(steps)).rem_euclid(objects as i64);
                    weights.target = next as usize;
                }
                return;
            }
            ProgField::Distance => &mut weights.distance,
            ProgField::Left => &mut weights.left,
            ProgField::Right => &mut weights.right,
            ProgField::Front => &mut weights.front,
            ProgField::Back => &mut weights.back,
        };
        *value = (*value + f64::from(steps) * WEIGHT_STEP).clamp(-WEIGHT_LIMIT, WEIGHT_LIMIT);
    }
}

/// The Draw interface: the stroke on the plot.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DrawState {
    /// The stroke's points, table coordinates `[x, y]` (m), in drawing order.
    pub stroke: Vec<[f64; 2]>,
    /// Whether the mouse button is down.
    pub drawing: bool,
}

/// The Kinesthetic interface: the guiding hand and the recording.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GuideState {
    /// Whether `/joint_states` is being recorded.
    pub recording: bool,
    /// The flange positions seen while recording (thinned), for the plot.
    pub live: Vec<Point3>,
    /// Where the hand last left the flange, once known.
    pub hand: Option<Point3>,
}

/// One accepted path: the scene's original, or a confirmed proposal.
#[derive(Debug, Clone, PartialEq)]
pub struct AcceptedPath {
    /// The command that produced it; `None` for the scene's own path.
    pub command: Option<String>,
    /// The path.
    pub trajectory: Trajectory,
    /// Its speed factor at each waypoint (1.0 = the robot's default speed).
    pub speed: Vec<f64>,
}

/// Accepted paths with undo and redo. The current entry is the original the next command reshapes.
#[derive(Debug, Clone, PartialEq)]
pub struct PathHistory {
    entries: Vec<AcceptedPath>,
    current: usize,
}

impl PathHistory {
    /// A history that holds only the scene's path.
    pub fn new(original: Trajectory) -> PathHistory {
        let speed = vec![1.0; original.len()];
        PathHistory { entries: vec![AcceptedPath { command: None, trajectory: original, speed }], current: 0 }
    }

    /// The current original.
    pub fn current(&self) -> &AcceptedPath {
        &self.entries[self.current]
    }

    /// The index of the current entry (0 is the scene's path).
    pub fn current_index(&self) -> usize {
        self.current
    }

    /// All entries, oldest first, including those that can be redone.
    pub fn entries(&self) -> &[AcceptedPath] {
        &self.entries
    }

    /// Makes `trajectory` (with its speed factors) the new original; entries that could have
    /// been redone are dropped.
    pub fn accept(&mut self, command: String, trajectory: Trajectory, speed: Vec<f64>) {
        self.entries.truncate(self.current + 1);
        self.entries.push(AcceptedPath { command: Some(command), trajectory, speed });
        self.current += 1;
    }

    /// Steps back to the previous original; false when already at the scene's path.
    pub fn undo(&mut self) -> bool {
        if self.current == 0 {
            return false;
        }
        self.current -= 1;
        true
    }

    /// Steps forward to the entry that was undone; false when there is none.
    pub fn redo(&mut self) -> bool {
        if self.current + 1 >= self.entries.len() {
            return false;
        }
        self.current += 1;
        true
    }
}

/// Where the current command is in the reshape step.
#[derive(Debug, Clone, PartialEq)]
pub enum ReshapeState {
    /// Nothing asked yet, or the last proposal was answered.
    Idle,
    /// The reshaper is working on `command`.
    Running {
        /// The request the answer must carry.
        id: RequestId,
        /// The command being reshaped.
        command: String,
    },
    /// The reshaper answered; the operator must confirm, reject or edit.
    Proposed {
        /// The command the proposal answers.
        command: String,
        /// The proposal.
        proposal: Box<Proposal>,
    },
    /// The reshaper could not answer.
    Failed {
        /// The command that failed.
        command: String,
        /// Why, for the operator.
        reason: String,
    },
}

/// Where push-to-talk is.
#[derive(Debug, Clone, PartialEq)]
pub enum SpeechState {
    /// Not in use.
    Idle,
    /// Capturing audio until the talk key is pressed again.
    Listening,
    /// Turning the capture into text.
    Transcribing,
    /// The last transcript (its text went into the command line).
    Heard(Transcript),
    /// Hands-free listening: capture starts on speech and ends after a short pause.
    HandsFree {
        /// Speech has started and is being captured.
        speaking: bool,
        /// The input level in dBFS, for the level meter.
        level_dbfs: f32,
    },
    /// A transcript not confident enough to use as it is: "did you say …?" waits for the operator
    /// to confirm, edit or repeat it.
    Asking(Transcript),
    /// Listening or transcribing failed.
    Failed(String),
}

/// A running execution.
#[derive(Debug, Clone, PartialEq)]
pub struct RunningExecution {
    /// Its id.
    pub id: ExecutionId,
    /// Fraction done, 0 to 1.
    pub progress: f64,
}

/// The robot as the console knows it.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotState {
    /// The link.
    pub link: LinkState,
    /// The execution in progress, if any.
    pub running: Option<RunningExecution>,
    /// The tool positions reported during the last execution.
    pub executed: Vec<Point3>,
    /// How the last execution ended.
    pub last_outcome: Option<Outcome>,
}

/// A finished study trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialRecord {
    /// The trial number.
    pub trial: u32,
    /// Success or failure.
    pub result: TrialResult,
    /// Commands submitted during the trial.
    pub iterations: u32,
    /// Time from the trial's start to the mark.
    pub elapsed: Duration,
}

/// The study the session belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// The participant's id.
    pub participant: String,
    /// The interface under test.
    pub interface: Interface,
    /// The current trial number.
    pub trial: u32,
    /// Commands submitted in the current trial.
    pub iterations: u32,
    /// When the current trial started.
    pub trial_started: Instant,
    /// The latest clock reading the app has seen.
    pub now: Instant,
    /// The finished trials, oldest first.
    pub finished: Vec<TrialRecord>,
    /// What the participant is asked after each block or trial.
    pub questionnaire: Questionnaire,
    /// Where this session is in the study plan, when it follows one.
    pub block: Option<PlannedBlock>,
    /// Whether the questionnaire waits for the participant's answers.
    pub rating_due: bool,
    /// Whether the plan's block is done (every trial marked, the questionnaire answered): the
    /// console then ends the session and starts the next block.
    pub block_finished: bool,
}

impl Study {
    /// Time since the current trial started.
    pub fn elapsed(&self) -> Duration {
        self.now.saturating_duration_since(self.trial_started)
    }
}

/// Who and what a session is for, as given on the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyLabels {
    /// The participant's id.
    pub participant: String,
    /// The interface under test.
    pub interface: Interface,
    /// The first trial's number.
    pub first_trial: u32,
}

/// The one-line message about the last thing that happened.
#[derive(Debug, Clone, PartialEq)]
pub enum Status {
    /// A message, as it is shown.
    Said(String),
    /// The execution succeeded and the trial can be marked (the screen names the marking keys).
    Executed,
    /// Joint states are being recorded (the screen names the key that stops it).
    Recording,
}

/// Everything the console shows.
#[derive(Debug, Clone, PartialEq)]
pub struct ConsoleState {
    /// The scene.
    pub scene: Arc<Scene>,
    /// The scene's own path, where every trial starts.
    pub scene_path: Trajectory,
    /// The accepted paths.
    pub history: PathHistory,
    /// The reshape step.
    pub reshape: ReshapeState,
    /// Push-to-talk.
    pub speech: SpeechState,
    /// The robot.
    pub robot: RobotState,
    /// The study.
    pub study: Study,
    /// The Prog interface's weights.
    pub prog: ProgState,
    /// The Draw interface's stroke.
    pub draw: DrawState,
    /// The Kinesthetic interface's hand and recording.
    pub guide: GuideState,
    /// A one-line message about the last thing that happened.
    pub status: Option<Status>,
}

impl ConsoleState {
    /// A session at the start of its first trial.
    pub fn new(scene: Arc<Scene>, scene_path: Trajectory, labels: StudyLabels, now: Instant) -> ConsoleState {
        ConsoleState {
            history: PathHistory::new(scene_path.clone()),
            scene,
            scene_path,
            reshape: ReshapeState::Idle,
            speech: SpeechState::Idle,
            robot: RobotState {
                link: LinkState::Disconnected,
                running: None,
                executed: Vec::new(),
                last_outcome: None,
            },
            study: Study {
                participant: labels.participant,
                interface: labels.interface,
                trial: labels.first_trial,
                iterations: 0,
                trial_started: now,
                now,
                finished: Vec::new(),
                questionnaire: Questionnaire::default(),
                block: None,
                rating_due: false,
                block_finished: false,
            },
            prog: ProgState::default(),
            draw: DrawState::default(),
            guide: GuideState::default(),
            status: None,
        }
    }

    /// Shows `text` on the status line.
    pub fn say(&mut self, text: impl Into<String>) {
        self.status = Some(Status::Said(text.into()));
    }

    /// The pending proposal, when one waits for the operator.
    pub fn pending(&self) -> Option<&Proposal> {
        match &self.reshape {
            ReshapeState::Proposed { proposal, .. } => Some(proposal),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(x: f64) -> Trajectory {
        Trajectory::new(vec![[x, 0.0, 0.2], [x, 0.1, 0.2]])
    }

    #[test]
    fn prog_fields_wrap_and_weights_stay_within_their_limit() {
        assert_eq!(ProgField::Target.step(-1), ProgField::Back);
        assert_eq!(ProgField::Back.step(1), ProgField::Target);
        let mut prog = ProgState::default();
        prog.adjust(-1, 3);
        assert_eq!(prog.weights.target, 2, "the target cycles backwards through the objects");
        prog.field = ProgField::Distance;
        prog.adjust(-3, 3);
        assert_eq!(prog.weights.distance, -0.75);
        prog.adjust(100, 3);
        assert_eq!(prog.weights.distance, WEIGHT_LIMIT);
    }

    #[test]
    fn undo_at_the_scene_path_does_nothing() {
        let mut history = PathHistory::new(path(0.0));
        assert!(!history.undo());
        assert_eq!(history.current().trajectory, path(0.0));
    }

    #[test]
    fn undo_and_redo_walk_the_accepted_paths() {
        let mut history = PathHistory::new(path(0.0));
        history.accept("a".into(), path(1.0), Vec::new());
        history.accept("b".into(), path(2.0), Vec::new());
        assert!(history.undo());
        assert_eq!(history.current().trajectory, path(1.0));
        assert!(history.undo());
        assert_eq!(history.current().trajectory, path(0.0));
        assert!(history.redo());
        assert!(history.redo());
        assert_eq!(history.current().trajectory, path(2.0));
        assert!(!history.redo());
    }

    #[test]
    fn accepting_after_undo_drops_the_redo_entries() {
        let mut history = PathHistory::new(path(0.0));
        history.accept("a".into(), path(1.0), Vec::new());
        history.undo();
        history.accept("c".into(), path(3.0), Vec::new());
        assert_eq!(history.entries().len(), 2);
        assert_eq!(history.current().command.as_deref(), Some("c"));
        assert!(!history.redo());
    }
}
