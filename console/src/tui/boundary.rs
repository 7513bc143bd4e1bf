//! The console's boundary with the work it does not do itself.
//!
//! Reshaping (the `reshaper` crate), speech (`speech`) and the robot (`robot-link`) sit behind three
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
    /// Text encoding (sentence embedding and label similarities).
    pub encode: Duration,
    /// Model decoding of the new waypoints.
    pub decode: Duration,
    /// The whole reshape, mapping in and out included.
    pub total: Duration,
}

/// A reshaped path offered to the operator, with everything needed to judge it.
#[derive(Debug, Clone, PartialEq)]
pub struct Proposal {
    /// The path the command was applied to.
    pub original: Trajectory,
    /// The path the reshaper proposes.
    pub reshaped: Trajectory,
    /// The scene object the command is about, with its similarity.
    pub target: Similarity,
    /// The similarity of every scene object, in scene order.
    pub similarities: Vec<Similarity>,
    /// The safety envelope's verdict on `reshaped`.
    pub safety: SafetyResult,
    /// Reshape latency, per stage.
    pub timing: ReshapeTiming,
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
    /// Speech recognition.
    pub speech: Option<Box<dyn SpeechService>>,
    /// The robot link.
    pub robot: Option<Box<dyn RobotService>>,
}
