//! Everything that can happen in the console ([`Action`]) and everything the console asks of the
//! outside world ([`Effect`]).

use std::time::Instant;

use reshaper::Point3;

use super::messages::{
    ExecuteRequest, ExecutionId, HandMove, HandReport, LinkState, Outcome, PlanRequest, RequestId, ReshapeRequest,
    RobotFeedback, Transcript,
};
use crate::pipeline::Proposal;
use crate::pipeline::interface_paths::CostWeights;

/// How a study trial ended, as marked by the coordinator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrialResult {
    /// The participant reached the task's goal.
    Success,
    /// The participant gave up or the trial was stopped.
    Failure,
}

/// One thing that happened: a key the operator pressed, or an answer from the work behind the UI.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// The operator submitted a command.
    Submit(String),
    /// Prog: select the next weight.
    ProgNextField,
    /// Prog: select the previous weight.
    ProgPreviousField,
    /// Prog: raise the selected weight (or take the next target object).
    ProgIncrease,
    /// Prog: lower the selected weight (or take the previous target object).
    ProgDecrease,
    /// Prog: set every weight at once (headless scripts).
    SetWeights(CostWeights),
    /// Prog: optimise the original under the weights; the result is a proposal.
    ProgOptimise,
    /// Draw: the mouse went down on the table at `[x, y]` (metres): a new stroke starts.
    DrawStart([f64; 2]),
    /// Draw: the mouse went down outside the table.
    DrawMissed,
    /// Draw: the mouse was dragged to `[x, y]`.
    DrawTo([f64; 2]),
    /// Draw: the mouse was released; the stroke becomes a proposal.
    DrawEnd,
    /// Draw: throw the stroke away.
    DrawClear,
    /// Kinesthetic: push the arm with the guiding hand.
    PushHand(HandMove),
    /// Kinesthetic: start recording the joint states, or stop and propose the recorded path.
    ToggleRecording,
    /// Kinesthetic: a push ended.
    HandSettled(HandReport),
    /// Kinesthetic: the recorder saw the flange here (a thinned live view).
    GuideSample(Point3),
    /// Kinesthetic: recording stopped; the flange path it recorded.
    Recorded(Vec<Point3>),
    /// Kinesthetic: the hand or the recorder failed; the reason is for the operator.
    GuideFailed(String),
    /// The operator confirmed the pending proposal: send it to the robot.
    Confirm,
    /// The operator rejected the pending proposal.
    Reject,
    /// The pending proposal named an object the scene does not have: the operator says which
    /// scene object (index) the command is about, and it is reshaped again about that one.
    PickTarget(usize),
    /// The operator wants to edit the pending proposal's command and submit it again.
    EditCommand,
    /// Go back to the previous accepted path.
    Undo,
    /// Go forward again to the path that was undone.
    Redo,
    /// The push-to-talk key: start listening, or stop and transcribe.
    Talk,
    /// Stop the running execution.
    CancelExecution,
    /// The coordinator marked the current trial.
    MarkTrial(TrialResult),
    /// The coordinator opens the questionnaire (a block's end without a plan).
    AskRatings,
    /// The participant answered the questionnaire: one answer per item, in its order.
    Rate(Vec<u8>),
    /// Leave the console.
    Quit,
    /// The clock moved on (drives the study timer).
    Tick(Instant),
    /// The reshaper answered request `RequestId`.
    ProposalReady(RequestId, Box<Proposal>),
    /// The reshaper could not answer request `RequestId`; the reason is for the operator.
    ReshapeFailed(RequestId, String),
    /// Speech recognition produced a command.
    TranscriptReady(Transcript),
    /// Listening or transcribing failed; the reason is for the operator.
    SpeechFailed(String),
    /// The operator's answer to "did you say …?" about a low-confidence transcript.
    AnswerTranscript(TranscriptAnswer),
    /// Hands-free listening: whether speech has started or ended, and the input level.
    Listening(ListenUpdate),
    /// The robot link changed state.
    LinkChanged(LinkState),
    /// A running execution made progress.
    RobotFeedback(RobotFeedback),
    /// An execution ended.
    Outcome(ExecutionId, Outcome),
}

/// A request from the app to the services; the event loop hands it to the matching service.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Reshape the current original with a command.
    Reshape(ReshapeRequest),
    /// Make and check the path of a manual input (weights, drawing, guiding).
    Plan(PlanRequest),
    /// Push the arm with the guiding hand.
    PushHand(HandMove),
    /// Start recording the joint states.
    StartRecording,
    /// Stop recording and hand back the recorded path.
    StopRecording,
    /// Execute a confirmed path. The app emits this only after an explicit confirmation.
    Execute(ExecuteRequest),
    /// Publish a new proposal's paths and plan for RViz-style viewers (nothing moves).
    Preview(Box<robot_link::Preview>),
    /// Stop an execution.
    CancelExecution(ExecutionId),
    /// Start push-to-talk capture.
    StartListening,
    /// Stop capture and transcribe.
    StopListening,
}

/// An answer to "did you say …?".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TranscriptAnswer {
    /// Yes: reshape with the transcript as it is.
    Confirm,
    /// Put the transcript into the command line to correct it; Enter submits it.
    Edit,
    /// Listen again.
    Repeat,
    /// Neither: drop the transcript.
    Discard,
}

/// Where hands-free listening is, for the level meter and the speech state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ListenUpdate {
    /// Waiting for speech, capturing it, or the utterance ended (transcribing follows).
    pub state: speech::endpoint::ListenState,
    /// The input level in dBFS.
    pub level_dbfs: f32,
}
