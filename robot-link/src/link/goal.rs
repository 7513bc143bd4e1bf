//! One goal's life on the controller: the check and send, the wait for the result, and the end.
//!
//! Whatever happens, the phase has moved on before the outcome is returned: Idle once the
//! controller confirmed the end and the robot is at rest, Lost when it fell silent or never
//! confirmed a cancel. A goal the link gives up on (no answer, no result in time, the operator's
//! cancel not confirmed) is cancelled, and the link waits for the controller to say it ended.

use std::future::Future;
use std::pin::Pin;
use std::time::{Duration, Instant};

use ros2_client::action::{GoalId, GoalStatusEnum, SendGoalRequest};
use ros2_client::action_msgs::{CancelGoalResponse, CancelGoalResponseEnum};
use ros2_client::builtin_interfaces::Time;
use ros2_client::service::CallServiceError;
use tokio::sync::{mpsc, watch};

use super::monitor::ended;
use super::phase::{ControllerId, Ending, LinkPhase, at_rest};
use super::{Endpoints, ExecutionEvent, JointStateSample, Outcome};
use crate::error::LinkError;
use crate::messages::{FollowJointTrajectoryResult, TrajectoryErrorCode};
use crate::ros;
use crate::timing::JointTrajectory;

/// What the result request answers.
type ResultAnswer = Result<(GoalStatusEnum, FollowJointTrajectoryResult), CallServiceError<()>>;
/// The pending result request of an accepted goal.
type ResultFuture<'a> = Pin<&'a mut dyn Future<Output = ResultAnswer>>;

/// Why a goal was not sent and answered.
enum Unsent {
    /// The controller fell silent.
    Lost(LinkError),
    /// The link gives up on the goal for this cause.
    GaveUp(LinkError),
}

/// How the wait for the result ended.
enum Waited {
    /// The controller sent the result.
    Result(GoalStatusEnum, FollowJointTrajectoryResult),
    /// The controller fell silent.
    Lost(LinkError),
    /// The operator asked for a stop.
    Cancelled,
    /// The link gives up on the goal for this cause.
    GaveUp(LinkError),
}

/// How a stop (cancel and wait) ended.
enum Stopped {
    /// The controller confirmed the goal ended, with its result when that came.
    Confirmed(Option<ResultAnswer>),
    /// It did not within the cancel timeout.
    Unconfirmed,
    /// It fell silent meanwhile (the phase is Lost with that cause).
    Lost,
}

/// Runs `trajectory` as one goal; `events` gets acceptance, progress and cancel requests.
pub(super) async fn execute(
    link: &Endpoints,
    trajectory: JointTrajectory,
    events: &mpsc::UnboundedSender<ExecutionEvent>,
    cancel: watch::Receiver<bool>,
) -> Result<Outcome, LinkError> {
    let start = trajectory.points.first().ok_or(LinkError::EmptyTrajectory)?.positions;
    link.monitor.phase().0.ready().map_err(LinkError::NotReady)?;
    // A robot still coming to rest (a hand just let go) gets the settle time to get there.
    wait_for_joint_state(link, |sample| sample.as_ref().is_none_or(at_rest)).await;
    let id = GoalId::new_random();
    let controller = link.monitor.start(id, &start).map_err(LinkError::NotReady)?;
    link.monitor.follow_feedback(Some((id, events.clone(), trajectory.duration())));
    // Viewers get the previews before the controller gets the goal.
    link.previews.delivered(link.monitor.discovery()).await;
    let goal = Goal { link, id, controller, events };
    let result = goal.run(&trajectory, cancel).await;
    link.monitor.follow_feedback(None);
    result
}

/// The goal in flight.
struct Goal<'a> {
    link: &'a Endpoints,
    id: GoalId,
    controller: ControllerId,
    events: &'a mpsc::UnboundedSender<ExecutionEvent>,
}

impl Goal<'_> {
    async fn run(&self, trajectory: &JointTrajectory, cancel: watch::Receiver<bool>) -> Result<Outcome, LinkError> {
        let (_, mut phase) = self.link.monitor.phase();
        match self.send(trajectory, &mut phase).await {
            Ok(true) => {}
            Ok(false) => return self.finish(Outcome::Rejected { joints: self.link.config.joint_names() }).await,
            Err(Unsent::Lost(cause)) => return Err(self.abandon(cause)),
            Err(Unsent::GaveUp(cause)) => return self.give_up(cause, None).await,
        }
        let _ = self.events.send(ExecutionEvent::Accepted);
        let mut result = std::pin::pin!(self.link.action.async_request_result(self.id));
        match self.wait(result.as_mut(), trajectory.duration(), cancel, &mut phase).await {
            Waited::Result(status, result) => self.finish(outcome_of(status, result)).await,
            Waited::Lost(cause) => Err(self.abandon(cause)),
            Waited::GaveUp(cause) => self.give_up(cause, Some(result.as_mut())).await,
            Waited::Cancelled => {
                let started = Instant::now();
                match self.stop(Some(result.as_mut())).await {
                    Stopped::Confirmed(Some(Ok((status, result)))) => self.finish(outcome_of(status, result)).await,
                    Stopped::Confirmed(_) => self.finish(Outcome::Cancelled).await,
                    unconfirmed => Err(self.unconfirmed(LinkError::OperatorCancel, started, unconfirmed)),
                }
            }
        }
    }

    /// Sends the goal; whether the controller accepted it.
    async fn send(&self, trajectory: &JointTrajectory, phase: &mut watch::Receiver<LinkPhase>) -> Result<bool, Unsent> {
        let config = &self.link.config;
        let goal = ros::goal_message(trajectory, config);
        let client = self.link.action.goal_client();
        let request = client
            .async_send_request(SendGoalRequest { goal_id: self.id, goal })
            .await
            .map_err(|error| Unsent::GaveUp(LinkError::Action(format!("sending the goal: {error:?}"))))?;
        let server = self.link.monitor.timeouts().server;
        tokio::select! {
            answer = tokio::time::timeout(server, client.async_receive_response(request)) => match answer {
                Ok(Ok(response)) => Ok(response.accepted),
                Ok(Err(error)) => Err(Unsent::GaveUp(LinkError::Action(format!("the goal's answer: {error:?}")))),
                Err(_) => Err(Unsent::GaveUp(LinkError::NoActionServer {
                    action: config.absolute_action_name(),
                    waited: server,
                    domain: config.domain_id,
                    rmw: config.rmw,
                })),
            },
            cause = lost(phase) => Err(Unsent::Lost(cause)),
        }
    }

    /// Waits for the result until the planned end plus the grace, or the operator's cancel.
    async fn wait(
        &self,
        mut result: ResultFuture<'_>,
        duration: f64,
        mut cancel: watch::Receiver<bool>,
        phase: &mut watch::Receiver<LinkPhase>,
    ) -> Waited {
        let grace = self.link.monitor.timeouts().result_grace;
        let deadline = tokio::time::sleep(Duration::from_secs_f64(duration) + grace);
        tokio::pin!(deadline);
        tokio::select! {
            answer = &mut result => match answer {
                Ok((status, result)) => Waited::Result(status, result),
                Err(error) => Waited::GaveUp(LinkError::Action(format!("reading the result: {error:?}"))),
            },
            cause = lost(phase) => Waited::Lost(cause),
            Ok(_) = cancel.wait_for(|requested| *requested) => Waited::Cancelled,
            () = &mut deadline => Waited::GaveUp(LinkError::ResultTimeout { waited: grace }),
        }
    }

    /// The controller ended the goal: the phase shows how, then Idle once the robot rests.
    async fn finish(&self, outcome: Outcome) -> Result<Outcome, LinkError> {
        let ending = match &outcome {
            Outcome::Succeeded => Ending::Succeeded,
            Outcome::Cancelled => Ending::Cancelled,
            other => Ending::Failed(other.to_string()),
        };
        self.link.monitor.transition(|machine| machine.end(ending));
        self.settle().await;
        Ok(outcome)
    }

    /// Gives up on the goal for `cause`: cancels it and waits for the controller to confirm
    /// (a goal never accepted, `result` is `None`, is only confirmed by its status).
    async fn give_up(&self, cause: LinkError, result: Option<ResultFuture<'_>>) -> Result<Outcome, LinkError> {
        self.link.monitor.transition(|machine| machine.end(Ending::Failed(cause.to_string())));
        let started = Instant::now();
        match self.stop(result).await {
            Stopped::Confirmed(_) => {
                self.settle().await;
                Err(LinkError::Stopped { cause: Box::new(cause) })
            }
            unconfirmed => Err(self.unconfirmed(cause, started, unconfirmed)),
        }
    }

    /// The error for a stop the controller did not confirm; unless the controller is already
    /// lost (its cause stays), the phase becomes Lost with it and the goal unresolved.
    fn unconfirmed(&self, cause: LinkError, started: Instant, stopped: Stopped) -> LinkError {
        let error = LinkError::CancelUnconfirmed { cause: Box::new(cause), waited: started.elapsed() };
        if !matches!(stopped, Stopped::Lost) {
            self.link.monitor.transition(|machine| machine.lose(error.clone()));
        }
        error
    }

    /// Sends a cancel and waits, up to the cancel timeout, until the controller confirms the goal
    /// ended: its result, an ended status, or a cancel answer saying it no longer runs while its
    /// status does not show it active either.
    async fn stop(&self, mut result: Option<ResultFuture<'_>>) -> Stopped {
        let accepted = result.is_some();
        let _ = self.events.send(ExecutionEvent::CancelRequested);
        let mut answer = std::pin::pin!(self.link.action.async_cancel_goal(self.id, Time::ZERO));
        let (mut replied, mut answered) = (false, false);
        let (_, mut phase) = self.link.monitor.phase();
        let mut statuses = self.link.monitor.status_updates();
        let deadline = tokio::time::sleep(self.link.monitor.timeouts().cancel);
        tokio::pin!(deadline);
        loop {
            if self.status().is_some_and(ended) || (answered && !self.active()) {
                return Stopped::Confirmed(None);
            }
            tokio::select! {
                Some(answer) = maybe(result.as_mut().map(Pin::as_mut)) => return Stopped::Confirmed(Some(answer)),
                reply = &mut answer, if !replied => {
                    replied = true;
                    answered = confirms(&reply, accepted);
                }
                _ = statuses.changed() => {}
                _ = lost(&mut phase) => return Stopped::Lost,
                () = &mut deadline => return Stopped::Unconfirmed,
            }
        }
    }

    /// The controller fell silent: a cancel goes out for when it comes back, and the phase
    /// (already Lost) keeps the goal unresolved.
    fn abandon(&self, cause: LinkError) -> LinkError {
        let _ = self.events.send(ExecutionEvent::CancelRequested);
        if let Err(error) = self.link.action.cancel_goal(self.id) {
            tracing::warn!("cancel request for goal {:?} not sent: {error:?}", self.id);
        }
        cause
    }

    /// Waits, up to the settle timeout, for a joint state sent after the goal's end that shows
    /// the robot at rest; then the phase is Idle.
    async fn settle(&self) {
        let ended = Instant::now();
        wait_for_joint_state(self.link, |sample| sample.as_ref().is_some_and(|s| s.received > ended && at_rest(s)))
            .await;
        self.link.monitor.transition(|machine| machine.rest());
    }

    fn status(&self) -> Option<GoalStatusEnum> {
        self.link.monitor.goal_status(self.controller, self.id)
    }

    fn active(&self) -> bool {
        self.status().is_some_and(|status| !ended(status))
    }
}

/// Waits, up to the settle timeout, until the controller's joint state satisfies `done`.
async fn wait_for_joint_state(link: &Endpoints, done: impl FnMut(&Option<JointStateSample>) -> bool) {
    let mut joints = link.monitor.joint_states();
    let _ = tokio::time::timeout(link.monitor.timeouts().settle, joints.wait_for(done)).await;
}

/// Whether a cancel answer says the goal no longer runs: it had already ended, or (for a goal
/// the controller accepted, so it knew it) it has nothing of that id to cancel. A goal it starts
/// cancelling still runs until its end is reported.
fn confirms(reply: &Result<CancelGoalResponse, CallServiceError<()>>, accepted: bool) -> bool {
    match reply.as_ref().map(|response| response.return_code) {
        Ok(CancelGoalResponseEnum::GoalTerminated) => true,
        Ok(CancelGoalResponseEnum::Rejected | CancelGoalResponseEnum::UnknownGoal) => accepted,
        Ok(CancelGoalResponseEnum::None) | Err(_) => false,
    }
}

/// Resolves with the cause once the phase is Lost (never, when the phase stays bound).
async fn lost(phase: &mut watch::Receiver<LinkPhase>) -> LinkError {
    match phase.wait_for(|phase| matches!(phase, LinkPhase::Lost { .. })).await {
        Ok(phase) => match &*phase {
            LinkPhase::Lost { cause } => cause.clone(),
            _ => LinkError::LinkClosed,
        },
        Err(_) => LinkError::LinkClosed,
    }
}

/// The result, or never when there is no result request.
async fn maybe(future: Option<Pin<&mut (dyn Future<Output = ResultAnswer> + '_)>>) -> Option<ResultAnswer> {
    match future {
        Some(future) => Some(future.await),
        None => std::future::pending().await,
    }
}

fn outcome_of(status: GoalStatusEnum, result: FollowJointTrajectoryResult) -> Outcome {
    let code = TrajectoryErrorCode::from(result.error_code);
    match status {
        GoalStatusEnum::Succeeded if code == TrajectoryErrorCode::Successful => Outcome::Succeeded,
        GoalStatusEnum::Canceled => Outcome::Cancelled,
        _ => Outcome::Aborted { code, detail: result.error_string },
    }
}
