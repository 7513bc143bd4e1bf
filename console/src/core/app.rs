//! The app: owns the console's state and applies actions to it. Each action goes to the reducer of
//! the part of the console it is about (the interfaces' inputs, the proposal, the robot, the
//! study); the answer is an [`Update`]: the effect the services must carry out and the events
//! the session log records, so what happened is decided here once.
//!
//! The rule the console exists for lives in [`robot`]: a path reaches the robot only as the
//! [`Effect::Execute`] of an explicit [`Action::Confirm`] of a proposal whose safety check passed.

mod draw;
mod kinesthetic;
mod nl;
mod prog;
mod proposal;
mod robot;
mod study;

use std::sync::Arc;
use std::time::Instant;

use reshaper::{Scene, Trajectory};

use super::action::{Action, Effect};
use super::messages::RequestId;
use super::state::{ConsoleState, ReshapeState, StudyLabels};
use crate::logs::session::Event;
use crate::strings;

/// What applying one action asks of the world beyond the state it changed.
#[derive(Debug, Default, PartialEq)]
pub struct Update {
    /// The work the services must start, if any.
    pub effect: Option<Effect>,
    /// What the session log records, in order.
    pub log: Vec<Event>,
    /// Set when a trial was marked: the number of the trial that starts now.
    pub next_trial: Option<u32>,
    /// Text for the command line: a transcript, or a command given back to edit.
    pub command_line: Option<String>,
}

impl Update {
    fn effect(effect: Option<Effect>) -> Update {
        Update { effect, ..Update::default() }
    }

    fn logged(mut self, event: Event) -> Update {
        self.log.push(event);
        self
    }
}

/// The operator console's state and behaviour, independent of any terminal.
pub struct App {
    state: ConsoleState,
    next_request: u64,
    next_execution: u64,
    /// The latest transcript's text until it is submitted (then logged as spoken, not typed).
    spoken: Option<String>,
    should_quit: bool,
}

impl App {
    /// A console on `scene`, starting from `original`, at the start of the first trial (`now`).
    pub fn new(scene: Arc<Scene>, original: Trajectory, labels: StudyLabels, now: Instant) -> App {
        App {
            state: ConsoleState::new(scene, original, labels, now),
            next_request: 0,
            next_execution: 0,
            spoken: None,
            should_quit: false,
        }
    }

    /// What the console shows.
    pub fn state(&self) -> &ConsoleState {
        &self.state
    }

    /// Whether the operator asked to leave.
    pub fn should_quit(&self) -> bool {
        self.should_quit
    }

    /// Applies an action; returns the work the services must start and what the log records.
    pub fn update(&mut self, action: Action) -> Update {
        match action {
            Action::Submit(command) => self.submit(command),
            Action::TranscriptReady(transcript) => self.heard(transcript),
            Action::SpeechFailed(reason) => self.speech_failed(reason),
            Action::AnswerTranscript(answer) => self.answer_transcript(answer),
            Action::Listening(update) => self.listening(update),
            Action::Talk => Update::effect(self.talk()),
            Action::EditCommand => self.edit_command(),
            Action::PickTarget(index) => self.pick_target(index),
            Action::ProgNextField => self.step_field(1),
            Action::ProgPreviousField => self.step_field(-1),
            Action::ProgIncrease => self.adjust_weight(1),
            Action::ProgDecrease => self.adjust_weight(-1),
            Action::SetWeights(weights) => self.set_weights(weights),
            Action::ProgOptimise => self.optimise(),
            Action::DrawStart(point) => self.draw_start(point),
            Action::DrawMissed => self.draw_missed(),
            Action::DrawTo(point) => self.draw_to(point),
            Action::DrawEnd => self.draw_end(),
            Action::DrawClear => self.draw_clear(),
            Action::PushHand(push) => self.push_hand(push),
            Action::ToggleRecording => self.toggle_recording(),
            Action::HandSettled(report) => self.hand_settled(report),
            Action::GuideSample(point) => self.guide_sample(point),
            Action::Recorded(points) => self.recorded(points),
            Action::GuideFailed(reason) => self.guide_failed(reason),
            Action::ProposalReady(id, proposal) => self.proposal_ready(id, *proposal),
            Action::ReshapeFailed(id, reason) => self.reshape_failed(id, reason),
            Action::Confirm => self.confirm(),
            Action::Reject => self.reject(),
            Action::Undo => self.undo(),
            Action::Redo => self.redo(),
            Action::CancelExecution => self.cancel_execution(),
            Action::LinkChanged(link) => self.link_changed(link),
            Action::RobotFeedback(feedback) => self.feedback(feedback),
            Action::Outcome(id, outcome) => self.outcome(id, outcome),
            Action::MarkTrial(result) => self.mark_trial(result),
            Action::AskRatings => self.ask_ratings(),
            Action::Rate(values) => self.rate(&values),
            Action::Tick(now) => self.tick(now),
            Action::Quit => self.quit(),
        }
    }

    /// Starts the request of one iteration about `command` (a command, or what the operator did
    /// in another interface); `None`, with the reason on the status line, while a proposal waits
    /// for an answer.
    fn start_request(&mut self, command: String) -> Option<RequestId> {
        if self.state.pending().is_some() {
            self.state.say(strings::STATUS_ANSWER_FIRST);
            return None;
        }
        self.state.status = None;
        self.state.study.iterations += 1;
        Some(self.await_answer(command))
    }

    /// A new request id, with the state waiting for its answer about `command`.
    fn await_answer(&mut self, command: String) -> RequestId {
        self.next_request += 1;
        let id = RequestId(self.next_request);
        self.state.reshape = ReshapeState::Running { id, command };
        id
    }

    /// The iteration the pending proposal (or the latest request) belongs to.
    fn iteration(&self) -> u32 {
        self.state.study.iterations
    }

    /// Whether the robot is executing; says so on the status line when it is.
    fn robot_busy(&mut self) -> bool {
        let busy = self.state.robot.running.is_some();
        if busy {
            self.state.say(strings::STATUS_ROBOT_BUSY);
        }
        busy
    }

    /// Whether a proposal waits for the operator; says so on the status line when one does.
    fn proposal_waiting(&mut self) -> bool {
        let waiting = self.state.pending().is_some();
        if waiting {
            self.state.say(strings::STATUS_ANSWER_FIRST);
        }
        waiting
    }

    fn tick(&mut self, now: Instant) -> Update {
        self.state.study.now = now;
        Update::default()
    }

    fn quit(&mut self) -> Update {
        self.should_quit = true;
        Update::effect(self.state.robot.running.as_ref().map(|running| Effect::CancelExecution(running.id)))
    }
}
