//! The robot: confirming a proposal (the only way a path is sent), cancelling, the link's state,
//! feedback and outcomes.

use super::{App, Update};
use crate::core::action::Effect;
use crate::core::messages::{ExecuteRequest, ExecutionId, LinkState, Outcome, RobotFeedback};
use crate::core::state::{RunningExecution, Status};
use crate::logs::session::{Event, ExecutionResult};
use crate::strings;

impl App {
    /// Sends the pending proposal when it may be sent: about an object the scene has, safe, the
    /// robot idle and its link connected. Its kept plan travels with it for the robot link's last
    /// check.
    pub(super) fn confirm(&mut self) -> Update {
        let Some(proposal) = self.state.pending() else { return Update::default() };
        if proposal.unknown_target.is_some() {
            self.state.say(strings::STATUS_PICK_TARGET);
            return Update::default();
        }
        if !proposal.safety.is_ok() {
            let count = proposal.safety.violations.len();
            self.state.say(format!("{count} {}", strings::STATUS_BLOCKED));
            return Update::default();
        }
        let (trajectory, plan) = (proposal.reshaped.clone(), proposal.safety.plan.clone());
        let speed = proposal.reshaped_speed.clone();
        if self.robot_busy() {
            return Update::default();
        }
        if !self.state.robot.link.is_connected() {
            self.state.say(strings::STATUS_NOT_CONNECTED);
            return Update::default();
        }
        let iteration = self.iteration();
        let Some(command) = self.take_pending() else { return Update::default() };
        self.state.history.accept(command, trajectory.clone(), speed);
        self.next_execution += 1;
        let id = ExecutionId(self.next_execution);
        let robot = &mut self.state.robot;
        robot.running = Some(RunningExecution { id, progress: 0.0 });
        robot.executed.clear();
        robot.last_outcome = None;
        self.state.say(strings::STATUS_SENT);
        let waypoints = trajectory.len();
        Update::effect(Some(Effect::Execute(ExecuteRequest { id, trajectory, plan })))
            .logged(Event::Confirm { iteration })
            .logged(Event::Send { iteration, waypoints })
    }

    pub(super) fn cancel_execution(&mut self) -> Update {
        match &self.state.robot.running {
            Some(running) => {
                let id = running.id;
                self.state.say(strings::STATUS_CANCELLING);
                Update::effect(Some(Effect::CancelExecution(id)))
            }
            None => {
                self.state.say(strings::STATUS_NOTHING_RUNNING);
                Update::default()
            }
        }
    }

    pub(super) fn link_changed(&mut self, link: LinkState) -> Update {
        self.state.robot.link = link;
        Update::default()
    }

    pub(super) fn feedback(&mut self, feedback: RobotFeedback) -> Update {
        let robot = &mut self.state.robot;
        if let Some(running) = robot.running.as_mut().filter(|running| running.id == feedback.execution) {
            running.progress = feedback.progress.clamp(0.0, 1.0);
            robot.executed.extend(feedback.tool_position);
        }
        Update::default()
    }

    pub(super) fn outcome(&mut self, id: ExecutionId, outcome: Outcome) -> Update {
        let robot = &mut self.state.robot;
        if robot.running.as_ref().is_none_or(|running| running.id != id) {
            return Update::default();
        }
        robot.running = None;
        let event = Event::Outcome { result: execution_result(&outcome), executed: robot.executed.clone() };
        let succeeded = matches!(outcome, Outcome::Succeeded { .. });
        robot.last_outcome = Some(outcome);
        if succeeded {
            self.state.status = Some(Status::Executed);
        }
        Update::default().logged(event)
    }
}

/// The session log's form of an outcome.
fn execution_result(outcome: &Outcome) -> ExecutionResult {
    match outcome {
        Outcome::Succeeded { duration } => {
            ExecutionResult::Succeeded { duration_ms: u64::try_from(duration.as_millis()).unwrap_or(u64::MAX) }
        }
        Outcome::Cancelled => ExecutionResult::Cancelled,
        Outcome::Failed { reason } => ExecutionResult::Failed { reason: reason.clone() },
        Outcome::Refused { violations } => {
            ExecutionResult::Refused { violations: violations.iter().map(|violation| violation.message()).collect() }
        }
    }
}
