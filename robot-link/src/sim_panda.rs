//! A simulated Panda serving the same ROS 2 interfaces as the real controller: the
//! `FollowJointTrajectory` action and `/joint_states`. It tracks commanded trajectories perfectly,
//! in real time or scaled time.
//!
//! Hand-guiding mode stands in for a person guiding the real arm by hand (kinesthetic teaching):
//! a [`HandGuide`] pushes the flange, the simulation moves it there at a hand's pace with the
//! gripper held down, solving IK as it goes, and publishes `/joint_states` as the joints move.
//! A trajectory goal takes the arm out of the hand.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant, SystemTime};

use std::sync::atomic::{AtomicU64, Ordering};

use nalgebra::{Isometry3, Translation3};
use ros2_client::Publisher;
use ros2_client::action::{AsyncActionServer, ExecutingGoalHandle, GoalEndStatus, NewGoalHandle};
use tokio::sync::{broadcast, mpsc, oneshot, watch};

use crate::config::{JOINT_STATES_TOPIC, RosConfig};
use crate::error::LinkError;
use crate::kinematics::{
    JOINT_COUNT, JOINT_POSITION_MAX, JOINT_POSITION_MIN, JOINT_VELOCITY_MAX, JointVector, PandaKinematics, READY_POSE,
};
use crate::messages::{
    self, FollowJointTrajectoryFeedback, FollowJointTrajectoryGoal, FollowJointTrajectoryResult, TrajectoryErrorCode,
};
use crate::ros;
use crate::timing::JointTrajectory;

/// Settings of the simulated Panda.
#[derive(Debug, Clone, PartialEq)]
pub struct SimPandaConfig {
    /// Names, domain and network scope (shared with the link).
    pub ros: RosConfig,
    /// Joint positions at start-up.
    pub initial_joints: JointVector,
    /// Simulated seconds per wall second (1 = real time, 4 = four times faster).
    pub time_scale: f64,
    /// `/joint_states` publication rate (Hz).
    pub joint_state_rate: f64,
    /// Feedback rate during execution (Hz).
    pub feedback_rate: f64,
    /// Largest distance (rad, any joint) between the robot and a trajectory's first point.
    pub start_tolerance: f64,
    /// How fast a guiding hand moves the flange (m per simulated second).
    pub hand_speed: f64,
}

impl Default for SimPandaConfig {
    fn default() -> Self {
        Self {
            ros: RosConfig::default(),
            initial_joints: READY_POSE,
            time_scale: 1.0,
            joint_state_rate: 50.0,
            feedback_rate: 20.0,
            start_tolerance: 0.05,
            hand_speed: 0.25,
        }
    }
}

/// What the simulated arm did with one goal.
#[derive(Debug, Clone, PartialEq)]
pub enum GoalActivity {
    /// The goal was accepted and the arm started following it.
    Executing {
        /// Its planned duration (simulated s).
        planned: f64,
    },
    /// The arm reached the goal's end.
    Succeeded,
    /// A cancel request stopped the arm; it holds position.
    Cancelled,
    /// The goal was refused (aborted at once, the arm never moved).
    Refused {
        /// The controller's detail text.
        detail: String,
    },
}

/// One moment of SimPanda's goal activity, for a log of what the arm was doing when.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalEvent {
    /// The goal's id (32 hex digits).
    pub goal: String,
    /// What happened.
    pub activity: GoalActivity,
    /// When (wall clock).
    pub at: SystemTime,
}

/// How many goal events a slow reader of [`SimPanda::goal_events`] may fall behind.
const GOAL_EVENT_BACKLOG: usize = 64;

/// A running simulated Panda. Dropping it (or [`SimPanda::kill`]) stops it at once, like a killed
/// process: a goal in flight gets no result and `/joint_states` falls silent.
#[derive(Debug)]
pub struct SimPanda {
    joints: Arc<Mutex<JointVector>>,
    hand: HandGuide,
    goal_events: broadcast::Sender<GoalEvent>,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl SimPanda {
    /// Starts the node on a background thread.
    pub fn spawn(config: SimPandaConfig) -> Result<Self, LinkError> {
        if !(config.time_scale > 0.0 && config.time_scale.is_finite()) {
            return Err(LinkError::Dds(format!("time scale {} must be positive", config.time_scale)));
        }
        if !(config.hand_speed > 0.0 && config.hand_speed.is_finite()) {
            return Err(LinkError::Dds(format!("hand speed {} must be positive", config.hand_speed)));
        }
        let joints = Arc::new(Mutex::new(config.initial_joints));
        let (stop, stopped) = oneshot::channel();
        let shared = Arc::clone(&joints);
        let (orders, hand_orders) = mpsc::unbounded_channel();
        let (hand_state, hand_states) = watch::channel((0, HandState::Released));
        let hand = HandGuide { orders, state: hand_states, sent: Arc::new(AtomicU64::new(0)) };
        let goal_events = broadcast::channel(GOAL_EVENT_BACKLOG).0;
        let events = goal_events.clone();
        let thread = ros::spawn_ros_thread("sayshape-sim-panda", move |ready| async move {
            match Simulation::set_up(config, shared, hand_orders, hand_state, events) {
                Ok(simulation) => {
                    let _ = ready.send(Ok(()));
                    tokio::select! {
                        () = simulation.run() => {}
                        _ = stopped => {}
                    }
                }
                Err(error) => {
                    let _ = ready.send(Err(error));
                }
            }
        })?;
        Ok(Self { joints, hand, goal_events, stop: Some(stop), thread: Some(thread) })
    }

    /// What the arm does with each goal from now on (accepted, ended and how), as it happens.
    pub fn goal_events(&self) -> broadcast::Receiver<GoalEvent> {
        self.goal_events.subscribe()
    }

    /// A hand on the arm: hand-guiding mode (see the module docs).
    pub fn hand(&self) -> HandGuide {
        self.hand.clone()
    }

    /// The simulated joint positions now.
    pub fn joints(&self) -> JointVector {
        *self.joints.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// Stops the node immediately, as if its process were killed.
    pub fn kill(mut self) {
        self.shut_down();
    }

    fn shut_down(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

impl Drop for SimPanda {
    fn drop(&mut self) {
        self.shut_down();
    }
}

/// Where a guiding hand pushes the flange (base frame `panda_link0`, metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HandPush {
    /// To this point.
    To([f64; 3]),
    /// By this offset from where the hand is heading (or from the flange, when it is not
    /// pushing).
    By([f64; 3]),
}

/// What the guiding hand is doing.
#[derive(Debug, Clone, PartialEq)]
pub enum HandState {
    /// No hand on the arm (at start, and once a trajectory goal arrives).
    Released,
    /// Moving the flange towards `target`.
    Pushing {
        /// Where the flange is being pushed (m).
        target: [f64; 3],
    },
    /// The flange reached the push's target and is held there.
    Holding {
        /// The flange position (m).
        position: [f64; 3],
    },
    /// The arm cannot follow the push any further; the flange stays where it got to.
    Blocked {
        /// The flange position (m).
        position: [f64; 3],
        /// Why (unreachable pose, a joint jump), for the operator.
        reason: String,
    },
}

/// A person's hand on the simulated arm; cheap to clone, usable from any thread.
#[derive(Debug, Clone)]
pub struct HandGuide {
    orders: mpsc::UnboundedSender<(u64, HandPush)>,
    /// The number of the last push the simulation handled, and the hand's state after it.
    state: watch::Receiver<(u64, HandState)>,
    sent: Arc<AtomicU64>,
}

impl HandGuide {
    /// Starts a push and returns at once; [`HandGuide::settled`] waits for its end.
    pub fn push(&self, push: HandPush) -> Result<(), LinkError> {
        let number = self.sent.fetch_add(1, Ordering::SeqCst) + 1;
        self.orders.send((number, push)).map_err(|_| LinkError::LinkClosed)
    }

    /// What the hand is doing now.
    pub fn state(&self) -> HandState {
        self.state.borrow().1.clone()
    }

    /// Waits until every push sent so far has ended: the hand holds the flange at the last
    /// target, is blocked, or was released by a trajectory goal.
    pub async fn settled(&self) -> Result<HandState, LinkError> {
        let sent = self.sent.load(Ordering::SeqCst);
        let mut state = self.state.clone();
        let settled = state
            .wait_for(|(handled, hand)| *handled >= sent && !matches!(hand, HandState::Pushing { .. }))
            .await
            .map_err(|_| LinkError::LinkClosed)?;
        Ok(settled.1.clone())
    }
}

type Server = AsyncActionServer<FollowJointTrajectoryGoal, FollowJointTrajectoryResult, FollowJointTrajectoryFeedback>;

struct Simulation {
    config: SimPandaConfig,
    names: Vec<String>,
    server: Server,
    joint_states: Publisher<messages::JointState>,
    state: RefCell<(JointVector, JointVector)>,
    shared: Arc<Mutex<JointVector>>,
    hand_orders: RefCell<Option<mpsc::UnboundedReceiver<(u64, HandPush)>>>,
    hand_state: watch::Sender<(u64, HandState)>,
    goal_events: broadcast::Sender<GoalEvent>,
    kinematics: PandaKinematics,
    _node: ros2_client::Node,
    spinner: RefCell<Option<ros2_client::Spinner>>,
}

/// The hand's push in progress, inside the simulation.
struct Push {
    number: u64,
    target: [f64; 3],
}

/// A goal the simulation refuses, with the standard code.
struct Refusal {
    code: TrajectoryErrorCode,
    detail: String,
}

impl Simulation {
    fn set_up(
        config: SimPandaConfig,
        shared: Arc<Mutex<JointVector>>,
        hand_orders: mpsc::UnboundedReceiver<(u64, HandPush)>,
        hand_state: watch::Sender<(u64, HandState)>,
        goal_events: broadcast::Sender<GoalEvent>,
    ) -> Result<Rc<Self>, LinkError> {
        let dds = |error: ros2_client::CreateError| LinkError::Dds(format!("{error:?}"));
        let (mut node, _) = ros::create_node(&config.ros, "sim_panda")?;
        let server = node
            .create_action_server(
                config.ros.rmw.service_mapping(),
                &ros::name(&config.ros.namespace, &config.ros.action_name())?,
                &ros::follow_joint_trajectory_type(),
                ros::action_server_qos(),
            )
            .map_err(dds)?;
        let topic = node
            .create_topic(
                &ros::name(&config.ros.namespace, JOINT_STATES_TOPIC)?,
                ros::joint_state_type(),
                &ros::topic_qos(),
            )
            .map_err(dds)?;
        let joint_states = node.create_publisher(&topic, None).map_err(dds)?;
        let spinner = node.spinner().map_err(dds)?;
        let initial = config.initial_joints;
        Ok(Rc::new(Self {
            names: config.ros.joint_names(),
            config,
            server: AsyncActionServer::new(server),
            joint_states,
            state: RefCell::new((initial, [0.0; JOINT_COUNT])),
            shared,
            hand_orders: RefCell::new(Some(hand_orders)),
            hand_state,
            goal_events,
            kinematics: PandaKinematics::default(),
            _node: node,
            spinner: RefCell::new(Some(spinner)),
        }))
    }

    async fn run(self: Rc<Self>) {
        if let Some(spinner) = self.spinner.borrow_mut().take() {
            tokio::task::spawn_local(spinner.spin());
        }
        let publisher = Rc::clone(&self);
        tokio::task::spawn_local(async move {
            let mut tick =
                tokio::time::interval(Duration::from_secs_f64(1.0 / publisher.config.joint_state_rate.max(1.0)));
            loop {
                tick.tick().await;
                publisher.publish_joint_state();
            }
        });
        let Some(mut hand_orders) = self.hand_orders.borrow_mut().take() else { return };
        let mut push: Option<Push> = None;
        let mut hand_step = tokio::time::interval(ros::WATCH_PERIOD / 2);
        hand_step.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
        loop {
            tokio::select! {
                Some((number, order)) = hand_orders.recv() => {
                    let from = match (&push, order) {
                        (Some(current), HandPush::By(_)) => current.target,
                        _ => self.flange(),
                    };
                    let target = match order {
                        HandPush::To(point) => point,
                        HandPush::By(offset) => std::array::from_fn(|i| from[i] + offset[i]),
                    };
                    push = Some(Push { number, target });
                    self.hand_state.send_replace((number, HandState::Pushing { target }));
                }
                _ = hand_step.tick(), if push.is_some() => {
                    if let Some(current) = push.take() {
                        push = self.step_hand(current);
                    }
                }
                new_goal = self.server.receive_new_goal() => {
                    let Ok(handle) = new_goal else { continue };
                    if let Some(released) = push.take() {
                        self.hand_state.send_replace((released.number, HandState::Released));
                    } else {
                        self.hand_state.send_modify(|(_, hand)| *hand = HandState::Released);
                    }
                    self.serve(handle).await;
                }
                cancel = self.server.receive_cancel_request() => {
                    // Nothing is executing: refuse the request.
                    if let Ok(cancel) = cancel {
                        let _ = self.server.respond_to_cancel_requests(&cancel, std::iter::empty()).await;
                    }
                }
            }
        }
    }

    /// Accepts a new goal, follows it (or refuses it) and sends its result.
    async fn serve(&self, handle: NewGoalHandle<FollowJointTrajectoryGoal>) {
        let Some(goal) = self.server.get_new_goal(handle.clone()) else { return };
        let Ok(accepted) = self.server.accept_goal(handle).await else { return };
        let Ok(executing) = self.server.start_executing_goal(accepted).await else { return };
        let goal_id = executing.goal_id();
        let (status, result) = match self.validate(&goal) {
            Err(refusal) => {
                self.tell(goal_id, GoalActivity::Refused { detail: refusal.detail.clone() });
                (GoalEndStatus::Aborted, result(refusal.code, refusal.detail))
            }
            Ok(trajectory) => {
                self.tell(goal_id, GoalActivity::Executing { planned: trajectory.duration() });
                let ended = self.follow(&trajectory, executing.clone()).await;
                let cancelled = ended.0 == GoalEndStatus::Canceled;
                self.tell(goal_id, if cancelled { GoalActivity::Cancelled } else { GoalActivity::Succeeded });
                ended
            }
        };
        let sent =
            tokio::time::timeout(Duration::from_secs(2), self.server.send_result_response(executing, status, result))
                .await;
        if !matches!(sent, Ok(Ok(()))) {
            tracing::warn!("sim panda: result for goal {goal_id:?} not delivered");
        }
    }

    /// Tells the readers of [`SimPanda::goal_events`] what the arm does with `goal` now.
    fn tell(&self, goal: ros2_client::action::GoalId, activity: GoalActivity) {
        let event = GoalEvent { goal: format!("{goal:?}"), activity, at: SystemTime::now() };
        // Nobody listening is fine.
        let _ = self.goal_events.send(event);
    }

    /// The flange position now.
    fn flange(&self) -> [f64; 3] {
        let (positions, _) = *self.state.borrow();
        self.kinematics.forward(&positions).translation.vector.into()
    }

    /// Moves the flange one hand step towards the push's target; the push while it goes on.
    fn step_hand(&self, push: Push) -> Option<Push> {
        let dt = (ros::WATCH_PERIOD / 2).as_secs_f64() * self.config.time_scale;
        let reach = self.config.hand_speed * dt;
        let (current, _) = *self.state.borrow();
        let here = self.flange();
        let remaining: [f64; 3] = std::array::from_fn(|i| push.target[i] - here[i]);
        let distance = remaining.iter().map(|d| d * d).sum::<f64>().sqrt();
        let next: [f64; 3] = if distance <= reach {
            push.target
        } else {
            std::array::from_fn(|i| here[i] + remaining[i] * reach / distance)
        };
        let pose = Isometry3::from_parts(Translation3::new(next[0], next[1], next[2]), PandaKinematics::gripper_down());
        let solved =
            self.kinematics.inverse(&pose, &current, 0).map_err(|error| error.to_string()).and_then(|joints| {
                let (joint, jump) = crate::kinematics::largest_difference(&current, &joints);
                let threshold = self.kinematics.settings.joint_jump_threshold;
                if jump > threshold {
                    Err(format!("{} would jump {jump:.2} rad (more than {threshold:.2} rad)", self.names[joint]))
                } else {
                    Ok(joints)
                }
            });
        match solved {
            Err(reason) => {
                self.set_state(current, [0.0; JOINT_COUNT]);
                self.hand_state.send_replace((push.number, HandState::Blocked { position: here, reason }));
                None
            }
            Ok(joints) if next == push.target => {
                self.set_state(joints, [0.0; JOINT_COUNT]);
                self.hand_state.send_replace((push.number, HandState::Holding { position: self.flange() }));
                None
            }
            Ok(joints) => {
                self.set_state(joints, std::array::from_fn(|i| (joints[i] - current[i]) / dt));
                Some(push)
            }
        }
    }

    fn publish_joint_state(&self) {
        let (positions, velocities) = *self.state.borrow();
        let message = messages::JointState {
            header: messages::Header { stamp: messages::Time::now(), frame_id: String::new() },
            name: self.names.clone(),
            position: positions.to_vec(),
            velocity: velocities.to_vec(),
            effort: vec![0.0; JOINT_COUNT],
        };
        if let Err(error) = self.joint_states.publish(message) {
            tracing::warn!("sim panda: joint state not published: {error:?}");
        }
    }

    fn set_state(&self, positions: JointVector, velocities: JointVector) {
        *self.state.borrow_mut() = (positions, velocities);
        *self.shared.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = positions;
    }

    /// The goal's trajectory in joint order, or why it is refused.
    fn validate(&self, goal: &FollowJointTrajectoryGoal) -> Result<JointTrajectory, Refusal> {
        let message = &goal.trajectory;
        let refuse = |code, detail: String| Refusal { code, detail };
        let mut names = message.joint_names.clone();
        names.sort();
        let mut expected = self.names.clone();
        expected.sort();
        if names != expected {
            return Err(refuse(
                TrajectoryErrorCode::InvalidJoints,
                format!("got joints {:?}, this robot has {:?}", message.joint_names, self.names),
            ));
        }
        if message.points.is_empty() {
            return Err(refuse(TrajectoryErrorCode::InvalidGoal, "the trajectory has no points".into()));
        }
        if let Some(index) = message.points.iter().position(|p| {
            p.positions.len() != JOINT_COUNT
                || !(p.velocities.is_empty() || p.velocities.len() == JOINT_COUNT)
                || !(p.accelerations.is_empty() || p.accelerations.len() == JOINT_COUNT)
        }) {
            return Err(refuse(
                TrajectoryErrorCode::InvalidGoal,
                format!("point {index} has the wrong number of values"),
            ));
        }
        let stamp = &message.header.stamp;
        let duration = message.points.last().map_or(0.0, |p| p.time_from_start.as_secs_f64());
        if stamp.sec != 0 || stamp.nanosec != 0 {
            let now = messages::Time::now();
            let age = f64::from(now.sec - stamp.sec) + (f64::from(now.nanosec) - f64::from(stamp.nanosec)) * 1e-9;
            if age > duration {
                return Err(refuse(
                    TrajectoryErrorCode::OldHeaderTimestamp,
                    format!("the trajectory started {age:.2} s ago and would already be over"),
                ));
            }
        }
        let Some(mut trajectory) = ros::trajectory_from_message(message, &self.names) else {
            return Err(refuse(TrajectoryErrorCode::InvalidJoints, "joint names do not resolve".into()));
        };
        for (index, pair) in trajectory.points.windows(2).enumerate() {
            if pair[1].time_from_start <= pair[0].time_from_start {
                return Err(refuse(
                    TrajectoryErrorCode::InvalidGoal,
                    format!("time_from_start does not increase at point {}", index + 1),
                ));
            }
        }
        for (index, point) in trajectory.points.iter().enumerate() {
            for j in 0..JOINT_COUNT {
                let position = point.positions[j];
                if !(JOINT_POSITION_MIN[j]..=JOINT_POSITION_MAX[j]).contains(&position) {
                    return Err(refuse(
                        TrajectoryErrorCode::InvalidGoal,
                        format!(
                            "point {index}: {} at {position:.3} rad is outside {:.3}..{:.3} rad",
                            self.names[j], JOINT_POSITION_MIN[j], JOINT_POSITION_MAX[j]
                        ),
                    ));
                }
                let velocity = point.velocities[j];
                if velocity.abs() > JOINT_VELOCITY_MAX[j] * 1.01 {
                    return Err(refuse(
                        TrajectoryErrorCode::InvalidGoal,
                        format!(
                            "point {index}: {} at {velocity:.3} rad/s exceeds {:.3} rad/s",
                            self.names[j], JOINT_VELOCITY_MAX[j]
                        ),
                    ));
                }
            }
        }
        let (current, _) = *self.state.borrow();
        let first = &trajectory.points[0];
        if first.time_from_start == 0.0 {
            let (joint, gap) = crate::kinematics::largest_difference(&current, &first.positions);
            if gap > self.config.start_tolerance {
                return Err(refuse(
                    TrajectoryErrorCode::InvalidGoal,
                    format!(
                        "the trajectory starts {gap:.3} rad away from the robot at {} (tolerance {:.3} rad)",
                        self.names[joint], self.config.start_tolerance
                    ),
                ));
            }
        } else {
            trajectory.points.insert(
                0,
                crate::timing::TrajectoryPoint {
                    time_from_start: 0.0,
                    positions: current,
                    velocities: [0.0; JOINT_COUNT],
                    accelerations: [0.0; JOINT_COUNT],
                },
            );
        }
        Ok(trajectory)
    }

    /// Moves along the trajectory until its end or a cancel request.
    async fn follow(
        &self,
        trajectory: &JointTrajectory,
        goal: ExecutingGoalHandle<FollowJointTrajectoryGoal>,
    ) -> (GoalEndStatus, FollowJointTrajectoryResult) {
        let started = Instant::now();
        let duration = trajectory.duration();
        let mut step = tokio::time::interval(ros::WATCH_PERIOD / 2);
        let mut feedback = tokio::time::interval(Duration::from_secs_f64(1.0 / self.config.feedback_rate.max(1.0)));
        loop {
            tokio::select! {
                _ = step.tick() => {
                    let t = started.elapsed().as_secs_f64() * self.config.time_scale;
                    if let Some(point) = trajectory.sample(t) {
                        self.set_state(point.positions, point.velocities);
                    }
                    if t >= duration {
                        return (GoalEndStatus::Succeeded, result(TrajectoryErrorCode::Successful, String::new()));
                    }
                }
                _ = feedback.tick() => {
                    let t = (started.elapsed().as_secs_f64() * self.config.time_scale).min(duration);
                    let (positions, velocities) = *self.state.borrow();
                    let actual = ros::point_message(&positions, &velocities, t);
                    let message = FollowJointTrajectoryFeedback {
                        header: messages::Header { stamp: messages::Time::now(), frame_id: String::new() },
                        joint_names: self.names.clone(),
                        desired: actual.clone(),
                        actual,
                        error: ros::point_message(&[0.0; JOINT_COUNT], &[0.0; JOINT_COUNT], t),
                        ..FollowJointTrajectoryFeedback::default()
                    };
                    if self.server.publish_feedback(goal.clone(), message).await.is_err() {
                        tracing::warn!("sim panda: feedback not published");
                    }
                }
                cancel = self.server.receive_cancel_request() => {
                    let Ok(cancel) = cancel else { continue };
                    if cancel.contains_goal(&goal.goal_id()) {
                        let _ = self.server.respond_to_cancel_requests(&cancel, std::iter::once(goal.goal_id())).await;
                        let (positions, _) = *self.state.borrow();
                        self.set_state(positions, [0.0; JOINT_COUNT]);
                        return (GoalEndStatus::Canceled, result(TrajectoryErrorCode::Successful, "cancelled; holding position".into()));
                    }
                    let _ = self.server.respond_to_cancel_requests(&cancel, std::iter::empty()).await;
                }
            }
        }
    }
}

fn result(code: TrajectoryErrorCode, detail: String) -> FollowJointTrajectoryResult {
    FollowJointTrajectoryResult { error_code: code.code(), error_string: detail }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;
    use crate::isolation;
    use crate::link::{LinkTimeouts, RobotLink, RosLink};

    fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
    }

    #[test]
    fn a_pushed_hand_moves_the_flange_and_joint_states_follow_over_ros() {
        let Some(_network) = isolation::private_network() else { return };
        let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().unwrap();
        let sim = SimPanda::spawn(SimPandaConfig { time_scale: 4.0, ..SimPandaConfig::default() }).unwrap();
        let link = RosLink::start(RosConfig::default(), LinkTimeouts::default()).unwrap();
        let hand = sim.hand();
        assert_eq!(hand.state(), HandState::Released);
        let kinematics = PandaKinematics::default();
        runtime.block_on(async {
            link.wait_until_idle(Duration::from_secs(10)).await.unwrap();
            let target = [0.42, -0.42, 0.20];
            hand.push(HandPush::To(target)).unwrap();
            let settled = tokio::time::timeout(Duration::from_secs(30), hand.settled()).await.unwrap().unwrap();
            let HandState::Holding { position } = settled else {
                panic!("the hand should hold the flange: {settled:?}")
            };
            assert!(distance(&position, &target) < 1e-4, "{position:?}");
            hand.push(HandPush::By([0.0, 0.05, 0.0])).unwrap();
            hand.push(HandPush::By([0.0, 0.05, 0.0])).unwrap();
            let settled = tokio::time::timeout(Duration::from_secs(30), hand.settled()).await.unwrap().unwrap();
            let expected = [0.42, -0.32, 0.20];
            assert!(
                matches!(settled, HandState::Holding { position } if distance(&position, &expected) < 1e-4),
                "{settled:?}"
            );
            // The joint states on the topic show the arm where the hand left it.
            tokio::time::sleep(Duration::from_millis(200)).await;
            let sample = link.joint_state().unwrap();
            let flange: [f64; 3] = kinematics.forward(&sample.positions).translation.vector.into();
            assert!(distance(&flange, &expected) < 1e-3, "{flange:?}");
        });
    }

    #[test]
    fn a_push_out_of_reach_leaves_the_hand_blocked_with_the_reason() {
        let Some(_network) = isolation::private_network() else { return };
        let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().unwrap();
        let sim =
            SimPanda::spawn(SimPandaConfig { time_scale: 8.0, hand_speed: 0.5, ..SimPandaConfig::default() }).unwrap();
        let hand = sim.hand();
        runtime.block_on(async {
            hand.push(HandPush::To([1.6, 0.0, 0.3])).unwrap();
            let settled = tokio::time::timeout(Duration::from_secs(60), hand.settled()).await.unwrap().unwrap();
            let HandState::Blocked { position, reason } = settled else { panic!("{settled:?}") };
            assert!(position[0] > 0.5 && position[0] < 1.2, "the hand got part of the way: {position:?}");
            assert!(!reason.is_empty());
        });
    }

    #[test]
    fn a_non_positive_hand_speed_is_refused_naming_it() {
        let error = SimPanda::spawn(SimPandaConfig { hand_speed: 0.0, ..SimPandaConfig::default() }).unwrap_err();
        assert!(error.to_string().contains("hand speed 0"), "{error}");
    }
}
