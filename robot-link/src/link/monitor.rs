//! Inside the link's thread: what was heard from whom, and the supervisor that binds the
//! controller, watches its liveness and feeds the state machine.
//!
//! Every message the link receives (joint states, goal status, feedback) is booked against its
//! writer's participant. Only the bound controller's messages count for liveness, so a second
//! controller started after a kill cannot keep a dead one alive.

use std::cell::RefCell;
use std::collections::HashMap;
use std::time::{Duration, Instant};

use ros2_client::action::{GoalId, GoalStatusEnum};
use ros2_client::action_msgs::GoalStatus;
use tokio::sync::{mpsc, watch};

use super::discovery::Discovery;
use super::phase::{ControllerId, LinkPhase, Machine, NotReady, check_robot};
use super::{ExecutionEvent, JointStateSample, LinkTimeouts, Progress};
use crate::error::LinkError;
use crate::kinematics::JointVector;
use crate::messages::FollowJointTrajectoryFeedbackPrefix;
use crate::ros;

/// Where the feedback of the goal in flight goes.
struct FeedbackSink {
    goal: GoalId,
    events: mpsc::UnboundedSender<ExecutionEvent>,
    duration: f64,
}

/// The link thread's shared state (one thread, so `RefCell`s; no borrow is held across an
/// await).
pub(super) struct Monitor {
    machine: RefCell<Machine>,
    phase: watch::Sender<LinkPhase>,
    joint_state: watch::Sender<Option<JointStateSample>>,
    heard: RefCell<HashMap<ControllerId, Instant>>,
    joints: RefCell<HashMap<ControllerId, JointStateSample>>,
    statuses: RefCell<HashMap<ControllerId, Vec<GoalStatus>>>,
    /// Bumped by every goal status message, for waits on a goal's end.
    status_seen: watch::Sender<u64>,
    feedback: RefCell<Option<FeedbackSink>>,
    /// Since when a second live server of the action has been seen while Idle.
    rivals_since: RefCell<Option<Instant>>,
    discovery: Discovery,
    timeouts: LinkTimeouts,
    names: Vec<String>,
}

impl Monitor {
    pub(super) fn new(
        discovery: Discovery,
        timeouts: LinkTimeouts,
        names: Vec<String>,
        phase: watch::Sender<LinkPhase>,
        joint_state: watch::Sender<Option<JointStateSample>>,
    ) -> Self {
        Self {
            machine: RefCell::new(Machine::new()),
            phase,
            joint_state,
            heard: RefCell::default(),
            joints: RefCell::default(),
            statuses: RefCell::default(),
            status_seen: watch::channel(0).0,
            feedback: RefCell::default(),
            rivals_since: RefCell::default(),
            discovery,
            timeouts,
            names,
        }
    }

    pub(super) fn timeouts(&self) -> &LinkTimeouts {
        &self.timeouts
    }

    /// The phase now, and a receiver of its changes.
    pub(super) fn phase(&self) -> (LinkPhase, watch::Receiver<LinkPhase>) {
        (self.phase.borrow().clone(), self.phase.subscribe())
    }

    /// Applies one transition and publishes the phase when it changed.
    pub(super) fn transition<R>(&self, apply: impl FnOnce(&mut Machine) -> R) -> R {
        let mut machine = self.machine.borrow_mut();
        let result = apply(&mut machine);
        let phase = machine.phase().clone();
        self.phase.send_if_modified(|published| {
            let changed = *published != phase;
            *published = phase;
            changed
        });
        result
    }

    /// The full check before a send, then Idle → Executing: the phase, rival controllers,
    /// another client's goal on the controller, the robot at rest where `start` is.
    pub(super) fn start(&self, goal: GoalId, start: &JointVector) -> Result<ControllerId, NotReady> {
        let controller = self.machine.borrow().phase().ready()?;
        let rivals = self.live_servers();
        if rivals > 1 {
            return Err(NotReady::SeveralControllers(rivals));
        }
        if let Some(busy) = self.active_goal(controller) {
            return Err(NotReady::ControllerBusy { goal: format!("{busy:?}") });
        }
        check_robot(self.joint_state.borrow().as_ref(), start)?;
        self.transition(|machine| machine.start(goal))
    }

    /// What DDS discovery knows about the domain.
    pub(super) fn discovery(&self) -> &Discovery {
        &self.discovery
    }

    /// A joint state from `writer`'s participant.
    pub(super) fn heard_joint_state(&self, writer: ControllerId, sample: JointStateSample) {
        self.heard.borrow_mut().insert(writer, sample.received);
        if self.machine.borrow().phase().controller() == Some(writer) {
            self.joint_state.send_replace(Some(sample.clone()));
        }
        self.joints.borrow_mut().insert(writer, sample);
    }

    /// A goal status array from `writer`'s participant: ended goals resolve what the link left
    /// unresolved.
    pub(super) fn heard_status(&self, writer: ControllerId, statuses: Vec<GoalStatus>) {
        self.heard.borrow_mut().insert(writer, Instant::now());
        for status in statuses.iter().filter(|status| ended(status.status)) {
            self.transition(|machine| machine.resolve(writer, status.goal_info.goal_id));
        }
        self.statuses.borrow_mut().insert(writer, statuses);
        self.status_seen.send_modify(|seen| *seen += 1);
    }

    /// Feedback from `writer`'s participant, passed on when it is about the goal in flight.
    pub(super) fn heard_feedback(
        &self,
        writer: ControllerId,
        goal: GoalId,
        feedback: FollowJointTrajectoryFeedbackPrefix,
    ) {
        self.heard.borrow_mut().insert(writer, Instant::now());
        let sink = self.feedback.borrow();
        let Some(sink) = sink.as_ref().filter(|sink| sink.goal == goal) else { return };
        if let Some(actual) = ros::reorder(&self.names, &feedback.joint_names, &feedback.actual.positions) {
            let time_from_start = feedback.desired.time_from_start.as_secs_f64();
            let progress = Progress { time_from_start, duration: sink.duration, actual };
            let _ = sink.events.send(ExecutionEvent::Progress(progress));
        }
    }

    /// Passes the feedback of `goal` to `events` (`None` stops passing it).
    pub(super) fn follow_feedback(&self, sink: Option<(GoalId, mpsc::UnboundedSender<ExecutionEvent>, f64)>) {
        *self.feedback.borrow_mut() = sink.map(|(goal, events, duration)| FeedbackSink { goal, events, duration });
    }

    /// What `controller` last said about `goal`.
    pub(super) fn goal_status(&self, controller: ControllerId, goal: GoalId) -> Option<GoalStatusEnum> {
        let statuses = self.statuses.borrow();
        let status = statuses.get(&controller)?.iter().find(|status| status.goal_info.goal_id == goal)?;
        Some(status.status)
    }

    /// A receiver that changes with every goal status message.
    pub(super) fn status_updates(&self) -> watch::Receiver<u64> {
        self.status_seen.subscribe()
    }

    /// A receiver of the bound controller's joint states.
    pub(super) fn joint_states(&self) -> watch::Receiver<Option<JointStateSample>> {
        self.joint_state.subscribe()
    }

    /// A goal `controller` executes that the link did not send.
    fn active_goal(&self, controller: ControllerId) -> Option<GoalId> {
        let statuses = self.statuses.borrow();
        let active = |status: &&GoalStatus| !ended(status.status) && status.status != GoalStatusEnum::Unknown;
        statuses.get(&controller)?.iter().find(active).map(|status| status.goal_info.goal_id)
    }

    /// How long `controller` has been silent (forever when never heard).
    fn silence(&self, controller: ControllerId) -> Duration {
        self.heard.borrow().get(&controller).map_or(Duration::MAX, Instant::elapsed)
    }

    /// The servers of the action heard from within the liveness timeout, with joint states.
    fn live_candidates(&self) -> Vec<ControllerId> {
        let joints = self.joints.borrow();
        let fresh = |id: &ControllerId| joints.get(id).is_some_and(|s| s.received.elapsed() <= self.timeouts.liveness);
        self.discovery.servers().into_iter().filter(fresh).collect()
    }

    fn live_servers(&self) -> usize {
        self.discovery.servers().into_iter().filter(|id| self.silence(*id) <= self.timeouts.liveness).count()
    }

    /// One look at the world: bind a controller, declare it lost (silent, or no longer the only
    /// one), or give up connecting.
    pub(super) fn supervise(&self, since: Instant) {
        let phase = self.machine.borrow().phase().clone();
        match phase.controller() {
            Some(controller) => {
                let silent_for = self.silence(controller);
                if silent_for > self.timeouts.liveness {
                    self.transition(|machine| machine.lose(LinkError::ControllerSilent { silent_for }));
                } else if matches!(phase, LinkPhase::Idle { .. }) {
                    self.watch_rivals();
                }
            }
            None => self.try_bind(matches!(phase, LinkPhase::Connecting) && since.elapsed() > self.timeouts.connect),
        }
    }

    /// A second live server of the action would get the next goal too: once both have been
    /// heard for longer than the liveness timeout (a controller restarted after a kill overlaps
    /// the dead one only that long), the link is Lost naming them.
    fn watch_rivals(&self) {
        let servers = self.live_servers();
        let mut rivals_since = self.rivals_since.borrow_mut();
        if servers <= 1 {
            *rivals_since = None;
            return;
        }
        let since = *rivals_since.get_or_insert_with(Instant::now);
        drop(rivals_since);
        if since.elapsed() > self.timeouts.liveness {
            let cause = self.discovery.diagnose(self.timeouts.connect, servers);
            self.transition(|machine| machine.lose(cause));
        }
    }

    /// Binds the one live candidate; after the connect timeout, says why there is none.
    fn try_bind(&self, timed_out: bool) {
        let candidates = self.live_candidates();
        let bindable = match candidates[..] {
            [controller] => self.machine.borrow().may_bind(controller).then_some(controller),
            _ => None,
        };
        if let Some(controller) = bindable {
            // Its joint state first: whoever sees the phase Idle finds the robot's state there.
            let sample = self.joints.borrow().get(&controller).cloned();
            self.joint_state.send_replace(sample);
            self.transition(|machine| machine.bind(controller));
        } else if timed_out {
            let cause = self.discovery.diagnose(self.timeouts.connect, candidates.len());
            self.transition(|machine| machine.lose(cause));
        }
    }
}

/// Whether a goal status is final.
pub(super) fn ended(status: GoalStatusEnum) -> bool {
    matches!(status, GoalStatusEnum::Succeeded | GoalStatusEnum::Canceled | GoalStatusEnum::Aborted)
}
