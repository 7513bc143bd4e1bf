//! The proposal step: answers from the reshaper and the path service, the operator's reject, and
//! undo and redo of accepted paths.

use super::{App, Update};
use crate::core::action::Effect;
use crate::core::messages::{PlanRequest, RequestId};
use crate::core::state::{PathHistory, ReshapeState};
use crate::logs::session::Event;
use crate::pipeline::Proposal;
use crate::pipeline::interface_paths::ManualInput;
use crate::strings;

impl App {
    pub(super) fn proposal_ready(&mut self, id: RequestId, proposal: Proposal) -> Update {
        let ReshapeState::Running { id: awaited, command } = &self.state.reshape else { return Update::default() };
        if *awaited != id {
            return Update::default();
        }
        let command = command.clone();
        let preview = robot_link::Preview {
            original: proposal.original.waypoints().to_vec(),
            reshaped: proposal.reshaped.waypoints().to_vec(),
            plan: proposal.safety.plan.clone(),
        };
        let log = vec![
            Event::Proposal {
                iteration: self.iteration(),
                command: command.clone(),
                original: proposal.original.waypoints().to_vec(),
                reshaped: proposal.reshaped.waypoints().to_vec(),
                speed: logged_speed(&proposal.reshaped_speed),
                original_speed: logged_speed(&proposal.original_speed),
                target: proposal.target.as_ref().map(|target| target.label.clone()),
                similarity: proposal.target.as_ref().and_then(|target| target.similarity),
                timing: proposal.timing,
                unknown_target: proposal.unknown_target.clone(),
                notes: proposal.notes.clone(),
            },
            Event::Safety { ok: proposal.safety.is_ok(), violations: proposal.safety.messages() },
        ];
        self.state.reshape = ReshapeState::Proposed { command, proposal: Box::new(proposal) };
        Update { log, effect: Some(Effect::Preview(Box::new(preview))), ..Update::default() }
    }

    pub(super) fn reshape_failed(&mut self, id: RequestId, reason: String) -> Update {
        if let ReshapeState::Running { id: awaited, command } = &self.state.reshape
            && *awaited == id
        {
            self.state.reshape = ReshapeState::Failed { command: command.clone(), reason };
        }
        Update::default()
    }

    pub(super) fn reject(&mut self) -> Update {
        let iteration = self.iteration();
        match self.take_pending() {
            Some(_) => {
                self.state.say(strings::STATUS_REJECTED);
                Update::default().logged(Event::Reject { iteration })
            }
            None => Update::default(),
        }
    }

    /// Leaves the reshape step idle (an answer in flight is dropped) and returns the pending
    /// proposal's command, if one was pending.
    pub(super) fn take_pending(&mut self) -> Option<String> {
        match std::mem::replace(&mut self.state.reshape, ReshapeState::Idle) {
            ReshapeState::Proposed { command, .. } => Some(command),
            _ => None,
        }
    }

    pub(super) fn undo(&mut self) -> Update {
        self.step_history(PathHistory::undo, strings::STATUS_UNDONE, strings::STATUS_NOTHING_TO_UNDO, Event::Undo)
    }

    pub(super) fn redo(&mut self) -> Update {
        self.step_history(PathHistory::redo, strings::STATUS_REDONE, strings::STATUS_NOTHING_TO_REDO, Event::Redo)
    }

    fn step_history(&mut self, step: fn(&mut PathHistory) -> bool, done: &str, nothing: &str, event: Event) -> Update {
        if self.robot_busy() {
            return Update::default();
        }
        if !step(&mut self.state.history) {
            self.state.say(nothing);
            return Update::default();
        }
        // An answer in flight was computed for the old original: drop it.
        self.state.reshape = ReshapeState::Idle;
        self.state.say(done);
        Update::default().logged(event)
    }
}

impl App {
    /// Asks the path service for the proposal of a manual input, like a submitted command.
    pub(super) fn request_plan(&mut self, input: ManualInput, description: String) -> Update {
        let Some(id) = self.start_request(description) else { return Update::default() };
        let original = self.state.history.current().trajectory.clone();
        Update::effect(Some(Effect::Plan(PlanRequest { id, original, input })))
    }
}

/// A speed profile as the session log keeps it: empty when every factor is the default.
fn logged_speed(speeds: &[f64]) -> Vec<f64> {
    if speeds.iter().all(|&s| s == 1.0) { Vec::new() } else { speeds.to_vec() }
}
