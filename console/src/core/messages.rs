//! What travels between the console's app and the services behind its boundary: requests, the
//! robot's state and feedback, transcripts. The proposal itself is the pipeline's
//! ([`Proposal`](crate::pipeline::Proposal)).

use std::time::Duration;

use reshaper::{Point3, Trajectory};
use robot_link::JointTrajectory;

use crate::pipeline::SafetyViolation;
use crate::pipeline::interface_paths::ManualInput;

/// Identifies one reshape request, so that a late answer to a superseded command is dropped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct RequestId(pub u64);

/// Identifies one execution on the robot, so that feedback from an earlier one is ignored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ExecutionId(pub u64);

/// What the path service is asked to make for one manual input.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanRequest {
    /// Echoed back in [`Action::ProposalReady`](super::action::Action::ProposalReady).
    pub id: RequestId,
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

/// What the reshaper is asked to do for one command.
#[derive(Debug, Clone, PartialEq)]
pub struct ReshapeRequest {
    /// Echoed back in [`Action::ProposalReady`](super::action::Action::ProposalReady).
    pub id: RequestId,
    /// The current original path (the last accepted proposal, or the scene's path).
    pub original: Trajectory,
    /// Its speed factor at each waypoint (1.0 = the robot's default speed).
    pub original_speed: Vec<f64>,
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
    /// The joint trajectory the safety check planned at proposal time; it is sent once the robot
    /// link has re-checked it against the live joints.
    pub plan: Option<JointTrajectory>,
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
    /// Where the audio came from: `microphone`, or the WAV file a script played.
    pub source: String,
    /// How sure the recogniser is, in [0, 1].
    pub confidence: f32,
    /// Below the confidence threshold: the operator is asked "did you say …?" before anything is
    /// reshaped.
    pub needs_confirmation: bool,
}

/// The state of the connection to the robot.
#[derive(Debug, Clone, PartialEq)]
pub enum LinkState {
    /// No robot link is plugged in.
    Disconnected,
    /// The link is looking for the robot's controller.
    Connecting,
    /// The controller is reachable.
    Connected {
        /// What the console is talking to ("SimPanda", "panda @ domain 0").
        peer: String,
    },
    /// The controller was never found or was lost; nothing can be sent until it is back.
    Lost {
        /// Why, for the operator ("nothing answered on domain 7 within 4.5 s").
        reason: String,
    },
}

impl LinkState {
    /// Whether a confirmed path may be handed to the link.
    pub fn is_connected(&self) -> bool {
        matches!(self, LinkState::Connected { .. })
    }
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
        violations: Vec<SafetyViolation>,
    },
}
