//! The console's boundary with the work it does not do itself.
//!
//! Reshaping (the `reshaper` crate), the paths of the other interfaces (optimised weights, drawn and
//! hand-guided paths), speech (`speech`), the robot (`robot-link`) and its guiding hand sit behind
//! small traits. Each call starts the work and returns at once; the answer comes back later as an
//! [`Action`](super::action::Action) through the [`ActionSender`] it was given, so the UI never
//! waits. A service that is not plugged in is `None` in [`Services`], and the console says so on
//! screen instead of pretending.

use super::messages::{ExecuteRequest, ExecutionId, HandMove, PlanRequest, ReshapeRequest};
use super::queue::ActionSender;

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
    /// Shows a new proposal to the cell's viewers before anything is sent; returns at once. A
    /// robot without viewers (the default) has nobody to show it to.
    fn preview(&mut self, _preview: robot_link::Preview) {}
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
