//! A simulated Panda serving the same ROS 2 interfaces as the real controller: the
//! `FollowJointTrajectory` action and `/joint_states`. It tracks commanded trajectories perfectly,
//! in real time or scaled time.

use std::cell::RefCell;
use std::rc::Rc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use ros2_client::action::{AsyncActionServer, ExecutingGoalHandle, GoalEndStatus};
use ros2_client::{Publisher, ServiceMapping};
use tokio::sync::oneshot;

use crate::config::{JOINT_STATES_TOPIC, RosConfig};
use crate::kinematics::{
    JOINT_COUNT, JOINT_POSITION_MAX, JOINT_POSITION_MIN, JOINT_VELOCITY_MAX, JointVector, READY_POSE,
};
use crate::link::LinkError;
use crate::messages::{
    self, FollowJointTrajectoryFeedback, FollowJointTrajectoryGoal, FollowJointTrajectoryResult,
    TrajectoryErrorCode,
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
        }
    }
}

/// A running simulated Panda. Dropping it (or [`SimPanda::kill`]) stops it at once, like a killed
/// process: a goal in flight gets no result and `/joint_states` falls silent.
#[derive(Debug)]
pub struct SimPanda {
    joints: Arc<Mutex<JointVector>>,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl SimPanda {
    /// Starts the node on a background thread.
    pub fn spawn(config: SimPandaConfig) -> Result<Self, LinkError> {
        if !(config.time_scale > 0.0 && config.time_scale.is_finite()) {
            return Err(LinkError::Dds(format!("time scale {} must be positive", config.time_scale)));
        }
        let joints = Arc::new(Mutex::new(config.initial_joints));
        let (stop, stopped) = oneshot::channel();
        let shared = Arc::clone(&joints);
        let thread = ros::spawn_ros_thread("sayshape-sim-panda", move |ready| async move {
            match Simulation::set_up(config, shared) {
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
        Ok(Self { joints, stop: Some(stop), thread: Some(thread) })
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

type Server = AsyncActionServer<FollowJointTrajectoryGoal, FollowJointTrajectoryResult, FollowJointTrajectoryFeedback>;

struct Simulation {
    config: SimPandaConfig,
    names: Vec<String>,
    server: Server,
    joint_states: Publisher<messages::JointState>,
    state: RefCell<(JointVector, JointVector)>,
    shared: Arc<Mutex<JointVector>>,
    _node: ros2_client::Node,
    spinner: RefCell<Option<ros2_client::Spinner>>,
}

/// A goal the simulation refuses, with the standard code.
struct Refusal {
    code: TrajectoryErrorCode,
    detail: String,
}

impl Simulation {
    fn set_up(config: SimPandaConfig, shared: Arc<Mutex<JointVector>>) -> Result<Rc<Self>, LinkError> {
        let dds = |error: ros2_client::CreateError| LinkError::Dds(format!("{error:?}"));
        let mut node = ros::create_node(&config.ros, "sim_panda")?;
        let server = node
            .create_action_server(
                ServiceMapping::Enhanced,
                &ros::name(&config.ros.namespace, &config.ros.action_name())?,
                &ros::follow_joint_trajectory_type(),
                ros::action_server_qos(),
            )
            .map_err(dds)?;
        let topic = node
            .create_topic(&ros::name(&config.ros.namespace, JOINT_STATES_TOPIC)?, ros::joint_state_type(), &ros::topic_qos())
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
            let mut tick = tokio::time::interval(Duration::from_secs_f64(1.0 / publisher.config.joint_state_rate.max(1.0)));
            loop {
                tick.tick().await;
                publisher.publish_joint_state();
            }
        });
        loop {
            tokio::select! {
                new_goal = self.server.receive_new_goal() => {
                    let Ok(handle) = new_goal else { continue };
                    let Some(goal) = self.server.get_new_goal(handle.clone()) else { continue };
                    let Ok(accepted) = self.server.accept_goal(handle).await else { continue };
                    let Ok(executing) = self.server.start_executing_goal(accepted).await else { continue };
                    let (status, result) = match self.validate(&goal) {
                        Err(refusal) => (GoalEndStatus::Aborted, result(refusal.code, refusal.detail)),
                        Ok(trajectory) => self.follow(&trajectory, executing.clone()).await,
                    };
                    let goal_id = executing.goal_id();
                    let sent = tokio::time::timeout(Duration::from_secs(2), self.server.send_result_response(executing, status, result)).await;
                    if !matches!(sent, Ok(Ok(()))) {
                        tracing::warn!("sim panda: result for goal {goal_id:?} not delivered");
                    }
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
            return Err(refuse(TrajectoryErrorCode::InvalidGoal, format!("point {index} has the wrong number of values")));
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
