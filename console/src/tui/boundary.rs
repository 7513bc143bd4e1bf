//! The console's boundary with the work it does not do itself.
//!
//! Reshaping (the `reshaper` crate), the paths of the other interfaces (optimised weights, drawn and
//! hand-guided paths), speech (`speech`), the robot (`robot-link`) and its guiding hand sit behind
//! small traits. Each call starts the work and returns at once; the answer comes back later as an
//! [`Action`](super::action::Action) through the [`ActionSender`] it was given, so the UI never
//! waits. A service that is not plugged in is `None` in [`Services`], and the console says so on
//! screen instead of pretending.

use std::sync::Arc;
use std::time::Duration;

use reshaper::{Point3, Scene, Trajectory};

use super::action::ActionSender;

/// Identifies one reshape request, so that a late answer to a superseded command is dropped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RequestId(pub u64);

/// Identifies one execution on the robot, so that feedback from an earlier one is ignored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ExecutionId(pub u64);

/// How closely the command's object phrase matches one scene object's label.
#[derive(Debug, Clone, PartialEq)]
pub struct Similarity {
    /// The scene object's label.
    pub label: String,
    /// The similarity score (cosine similarity of text features, 1 = identical).
    pub score: f64,
}

/// The safety envelope's verdict on a path: every violation, named for the operator.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SafetyResult {
    /// One sentence per violation ("waypoint 4 is 0.01 m from 'crystal glasses'"); empty when safe.
    pub violations: Vec<String>,
}

impl SafetyResult {
    /// Whether the path may be sent: no violation was found.
    pub fn is_ok(&self) -> bool {
        self.violations.is_empty()
    }
}

/// How long the reshaper took, per stage.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReshapeTiming {
    /// Text encoding (sentence embedding and label similarities); zero without a command.
    pub encode: Duration,
    /// Model decoding of the new waypoints; zero without the model.
    pub decode: Duration,
    /// The whole reshape (or optimisation, or smoothing), mapping in and out included.
    pub total: Duration,
}

/// The Prog interface's hand-set cost weights for the optimiser (CHOMP).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CostWeights {
    /// The scene object the distance weight is about (index in scene order).
    pub target: usize,
    /// Positive keeps the path further from the target, negative brings it closer.
    pub distance: f64,
    /// Pull towards the operator's left.
    pub left: f64,
    /// Pull towards the operator's right.
    pub right: f64,
    /// Pull towards the operator's front (away from them).
    pub front: f64,
    /// Pull towards the operator's back.
    pub back: f64,
}

impl CostWeights {
    /// The direction weights in the optimiser's order: left, right, front, back.
    pub fn directions(&self) -> [f64; 4] {
        [self.left, self.right, self.front, self.back]
    }

    /// What the weights ask for, in words, with the target named from `scene`
    /// ("weights: further 1.00 from crystal glasses, left 0.50").
    pub fn describe(&self, scene: &Scene) -> String {
        let mut parts = Vec::new();
        let target = scene.objects.get(self.target).map_or("?", |object| object.label.as_str());
        if self.distance > 0.0 {
            parts.push(format!("further {:.2} from {target}", self.distance));
        } else if self.distance < 0.0 {
            parts.push(format!("closer {:.2} to {target}", -self.distance));
        }
        for (name, value) in ["left", "right", "front", "back"].iter().zip(self.directions()) {
            if value != 0.0 {
                parts.push(format!("{name} {value:.2}"));
            }
        }
        if parts.is_empty() { "weights: none".to_string() } else { format!("weights: {}", parts.join(", ")) }
    }
}

/// What the operator gave instead of a command, for the interfaces other than NL.
#[derive(Debug, Clone, PartialEq)]
pub enum ManualInput {
    /// Prog: optimise the original under these weights.
    Weights(CostWeights),
    /// Draw: a path drawn on the plot, table coordinates `[x, y]` in metres, in drawing order.
    Drawn(Vec<[f64; 2]>),
    /// Kinesthetic: flange positions recorded from `/joint_states` while the arm was guided.
    Guided(Vec<Point3>),
}

/// What the path service is asked to make for one manual input.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanRequest {
    /// Echoed back in [`Action::ProposalReady`](super::action::Action::ProposalReady).
    pub id: RequestId,
    /// The scene the path lives in.
    pub scene: Arc<Scene>,
    /// The current original path.
    pub original: Trajectory,
    /// The operator's input.
    pub input: ManualInput,
}

/// Where the guiding hand pushes the arm's flange (world frame, metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HandMove {
    /// By this offset.
    By(Point3),
    /// To this point.
    To(Point3),
}

/// Where the guiding hand left the flange after a push.
#[derive(Debug, Clone, PartialEq)]
pub struct HandReport {
    /// The flange position (m).
    pub position: Point3,
    /// Why the arm could not follow the push all the way, if it could not.
    pub blocked: Option<String>,
}

/// The scene object a proposal is about.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// The object's label.
    pub label: String,
    /// How closely the command named it (NL only; Prog's target is chosen, not matched).
    pub similarity: Option<f64>,
}

/// A reshaped path offered to the operator, with everything needed to judge it.
#[derive(Debug, Clone, PartialEq)]
pub struct Proposal {
    /// The path the command was applied to.
    pub original: Trajectory,
    /// The path the reshaper (or the operator's weights, drawing or guiding) proposes.
    pub reshaped: Trajectory,
    /// The scene object the proposal is about; `None` for drawn and guided paths.
    pub target: Option<Target>,
    /// The similarity of every scene object to the command, in scene order (NL only).
    pub similarities: Vec<Similarity>,
    /// The safety envelope's verdict on `reshaped`.
    pub safety: SafetyResult,
    /// Reshape latency, per stage.
    pub timing: ReshapeTiming,
    /// Set when the command names an object the scene does not have (the sentence saying so):
    /// the proposal cannot be sent until the operator picks the object meant.
    pub unknown_target: Option<String>,
    /// What else the operator should know: how the refinement kept the safety clearance, where
    /// the margin limited the effect.
    pub notes: Vec<String>,
}


/// What the reshaper is asked to do for one command.
#[derive(Debug, Clone, PartialEq)]
pub struct ReshapeRequest {
    /// Echoed back in [`Action::ProposalReady`](super::action::Action::ProposalReady).
    pub id: RequestId,
    /// The scene the path lives in.
    pub scene: Arc<Scene>,
    /// The current original path (the last accepted proposal, or the scene's path).
    pub original: Trajectory,
    /// The operator's command, as typed or transcribed.
    pub command: String,
    /// The scene object (index) the operator said the command is about, when the command's own
    /// object was not in the scene.
    pub target: Option<usize>,
}

/// What the robot is asked to execute: a confirmed path.
#[derive(Debug, Clone, PartialEq)]
pub struct ExecuteRequest {
    /// Echoed back in feedback and the outcome.
    pub id: ExecutionId,
    /// The confirmed Cartesian path, metres, world frame.
    pub trajectory: Trajectory,
}

/// An object name the speech recogniser mapped onto a scene label.
#[derive(Debug, Clone, PartialEq)]
pub struct Correction {
    /// What the recogniser heard ("wind glass").
    pub heard: String,
    /// The scene label it was mapped to ("wine glass").
    pub corrected: String,
}

/// The text of one spoken command.
#[derive(Debug, Clone, PartialEq)]
pub struct Transcript {
    /// The command after corrections; it goes into the command line.
    pub text: String,
    /// The recogniser's raw text.
    pub heard: String,
    /// Object names that were corrected.
    pub corrections: Vec<Correction>,
}

/// The state of the connection to the robot.
#[derive(Debug, Clone, PartialEq)]
pub enum LinkState {
    /// No robot link is plugged in, or it was lost.
    Disconnected,
    /// The link is looking for the robot's action server.
    Connecting,
    /// The robot is reachable.
    Connected {
        /// What the console is talking to ("SimPanda", "panda @ domain 0").
        peer: String,
    },
}

/// Progress of a running execution.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotFeedback {
    /// The execution this is about.
    pub execution: ExecutionId,
    /// Fraction done, 0 to 1.
    pub progress: f64,
    /// Where the tool is now (world frame), when the link knows it.
    pub tool_position: Option<Point3>,
}

/// How an execution ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The robot reached the goal.
    Succeeded {
        /// How long the execution took.
        duration: Duration,
    },
    /// The operator cancelled and the robot stopped.
    Cancelled,
    /// The robot or the link failed ("goal rejected: INVALID_JOINTS (-2)").
    Failed {
        /// What went wrong, for the operator.
        reason: String,
    },
    /// The last safety check before sending refused the path.
    Refused {
        /// Every violation found.
        violations: Vec<String>,
    },
}

/// Reshapes a path from a command; the answer is `ProposalReady` or `ReshapeFailed`.
pub trait ReshapeService: Send {
    /// Starts reshaping `request` and returns at once.
    fn reshape(&mut self, request: ReshapeRequest, reply: ActionSender);
}

/// The paths of the manual interfaces (weights, drawing, guiding), each checked for safety; the
/// answer is `ProposalReady` or `ReshapeFailed`.
pub trait PathService: Send {
    /// Starts making and checking the path of `request` and returns at once.
    fn plan(&mut self, request: PlanRequest, reply: ActionSender);
}

/// Kinesthetic teaching: a hand guiding the arm and a recorder of `/joint_states`. Pushes answer
/// `HandSettled` (or `GuideFailed`); while recording `GuideSample`s arrive, and stopping answers
/// `Recorded` (or `GuideFailed`).
pub trait GuideService: Send {
    /// Pushes the arm's flange; returns at once.
    fn push(&mut self, push: HandMove, reply: ActionSender);
    /// Starts recording the joint states; returns at once.
    fn start_recording(&mut self, reply: ActionSender);
    /// Stops recording and answers with the recorded flange path; returns at once.
    fn stop_recording(&mut self, reply: ActionSender);
}

/// Push-to-talk speech; the answer is `TranscriptReady` or `SpeechFailed`.
pub trait SpeechService: Send {
    /// Starts capturing audio and returns at once.
    fn start_listening(&mut self, reply: ActionSender);
    /// Stops capturing and starts transcribing what was heard; returns at once.
    fn stop_listening(&mut self, reply: ActionSender);
}

/// The robot; answers with `LinkChanged`, `RobotFeedback` and finally `Outcome`.
pub trait RobotService: Send {
    /// Checks `request` once more and starts executing it; returns at once.
    fn execute(&mut self, request: ExecuteRequest, reply: ActionSender);
    /// Asks the robot to stop the execution `id`; returns at once.
    fn cancel(&mut self, id: ExecutionId, reply: ActionSender);
}

/// The services the console drives; a `None` is a service that is not plugged in.
#[derive(Default)]
pub struct Services {
    /// The reshaping model.
    pub reshaper: Option<Box<dyn ReshapeService>>,
    /// The manual interfaces' paths.
    pub paths: Option<Box<dyn PathService>>,
    /// The guiding hand and the joint-state recorder.
    pub guide: Option<Box<dyn GuideService>>,
    /// Speech recognition.
    pub speech: Option<Box<dyn SpeechService>>,
    /// The robot link.
    pub robot: Option<Box<dyn RobotService>>,
}
