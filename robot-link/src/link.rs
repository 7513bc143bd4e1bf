//! The robot link: execute a joint trajectory with progress and cancel, read the joint state,
//! publish path previews. [`RosLink`] does it over ROS 2; it runs on its own thread and talks to
//! the caller through channels, so a tokio UI never blocks on DDS.

use std::rc::Rc;
use std::sync::Arc;
use std::time::{Duration, Instant};

use futures::StreamExt;
use ros2_client::action_msgs::GoalStatusEnum;
use ros2_client::{Node, Publisher, ServiceMapping, Subscription, action::ActionClient};
use tokio::sync::{mpsc, watch};

use crate::config::{JOINT_STATES_TOPIC, ORIGINAL_PATH_TOPIC, RESHAPED_PATH_TOPIC, RosConfig};
use crate::error::LinkError;
use crate::kinematics::{JointVector, PandaKinematics};
use crate::messages::{
    self, FollowJointTrajectoryFeedback, FollowJointTrajectoryGoal, FollowJointTrajectoryResult, TrajectoryErrorCode,
};
use crate::ros;
use crate::timing::JointTrajectory;

/// How an accepted or refused trajectory ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The robot executed the whole trajectory.
    Succeeded,
    /// The operator cancelled; the robot stopped.
    Cancelled,
    /// The action server refused the goal without a reason (ROS 2 rejection).
    Rejected,
    /// The controller aborted the goal or refused it with a result code.
    Aborted {
        /// The standard code (see [`TrajectoryErrorCode::meaning`]).
        code: TrajectoryErrorCode,
        /// The controller's detail text.
        detail: String,
    },
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Succeeded => write!(f, "succeeded"),
            Self::Cancelled => write!(f, "cancelled by the operator; the robot stopped"),
            Self::Rejected => write!(f, "rejected by the action server"),
            Self::Aborted { code, detail } => write!(f, "aborted with {code}: {detail}"),
        }
    }
}

/// Execution progress from the controller's feedback.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    /// Trajectory time the controller is at (s).
    pub time_from_start: f64,
    /// Planned duration (s).
    pub duration: f64,
    /// Measured joint positions (rad).
    pub actual: JointVector,
}

/// Something that happened during one execution.
#[derive(Debug, Clone, PartialEq)]
pub enum ExecutionEvent {
    /// The action server accepted the goal.
    Accepted,
    /// Feedback arrived.
    Progress(Progress),
    /// A cancel request was sent.
    CancelRequested,
    /// The execution is over; the last event.
    Finished(Result<Outcome, LinkError>),
}

/// Asks a running execution to stop; cheap to clone and send to a UI task.
#[derive(Debug, Clone)]
pub struct Canceller {
    requested: Arc<watch::Sender<bool>>,
}

impl Canceller {
    /// Requests cancellation (idempotent).
    pub fn cancel(&self) {
        self.requested.send_replace(true);
    }
}

/// One trajectory in flight: its events and a way to cancel it.
#[derive(Debug)]
pub struct Execution {
    events: mpsc::UnboundedReceiver<ExecutionEvent>,
    canceller: Canceller,
}

impl Execution {
    /// A handle that cancels this execution.
    pub fn canceller(&self) -> Canceller {
        self.canceller.clone()
    }

    /// The next event; `None` after [`ExecutionEvent::Finished`] has been returned.
    pub async fn next_event(&mut self) -> Option<ExecutionEvent> {
        self.events.recv().await
    }

    /// Waits for the end, skipping progress events.
    pub async fn outcome(mut self) -> Result<Outcome, LinkError> {
        while let Some(event) = self.events.recv().await {
            if let ExecutionEvent::Finished(result) = event {
                return result;
            }
        }
        Err(LinkError::LinkClosed)
    }

    fn finished_with(error: LinkError) -> Self {
        let (sender, events) = mpsc::unbounded_channel();
        let _ = sender.send(ExecutionEvent::Finished(Err(error)));
        let (requested, _) = watch::channel(false);
        Self { events, canceller: Canceller { requested: Arc::new(requested) } }
    }
}

/// The robot's joint state as last received.
#[derive(Debug, Clone, PartialEq)]
pub struct JointStateSample {
    /// Positions of joints 1..7 (rad).
    pub positions: JointVector,
    /// Velocities of joints 1..7 (rad/s); zero when the message has none.
    pub velocities: JointVector,
    /// When it arrived.
    pub received: Instant,
}

/// A robot that executes joint trajectories.
pub trait RobotLink: Send + Sync {
    /// Starts executing `trajectory`; progress and the outcome arrive on the returned handle.
    fn execute(&self, trajectory: JointTrajectory) -> Execution;
    /// The latest joint state, if any arrived.
    fn joint_state(&self) -> Option<JointStateSample>;
    /// A receiver that changes with every joint state.
    fn joint_state_updates(&self) -> watch::Receiver<Option<JointStateSample>>;
    /// Publishes the original and the reshaped path for RViz-style viewers.
    fn publish_preview(&self, original: &[[f64; 3]], reshaped: &[[f64; 3]]) -> Result<(), LinkError>;
}

/// Timeouts of the ROS 2 link.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkTimeouts {
    /// How long to wait for the action server to appear and to answer a goal.
    pub server: Duration,
    /// Silence (no feedback and no joint state) during execution that counts as a lost robot.
    pub liveness: Duration,
    /// How long past the planned end to wait for the result.
    pub result_grace: Duration,
}

impl Default for LinkTimeouts {
    fn default() -> Self {
        Self {
            server: Duration::from_secs(2),
            liveness: Duration::from_millis(500),
            result_grace: Duration::from_secs(5),
        }
    }
}

enum Request {
    Execute {
        trajectory: JointTrajectory,
        events: mpsc::UnboundedSender<ExecutionEvent>,
        cancel: watch::Receiver<bool>,
    },
    Preview {
        original: Vec<[f64; 3]>,
        reshaped: Vec<[f64; 3]>,
    },
}

/// The ROS 2 implementation of [`RobotLink`].
#[derive(Debug)]
pub struct RosLink {
    requests: mpsc::UnboundedSender<Request>,
    joint_state: watch::Receiver<Option<JointStateSample>>,
    config: RosConfig,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl std::fmt::Debug for Request {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Execute { trajectory, .. } => write!(f, "Execute({} points)", trajectory.points.len()),
            Self::Preview { original, reshaped } => write!(f, "Preview({}, {})", original.len(), reshaped.len()),
        }
    }
}

type FollowJointTrajectoryClient =
    ActionClient<FollowJointTrajectoryGoal, FollowJointTrajectoryResult, FollowJointTrajectoryFeedback>;

struct Endpoints {
    node: Node,
    action: FollowJointTrajectoryClient,
    original_path: Publisher<messages::Path>,
    reshaped_path: Publisher<messages::Path>,
    config: RosConfig,
    timeouts: LinkTimeouts,
    joint_state: watch::Receiver<Option<JointStateSample>>,
    busy: std::cell::Cell<bool>,
}

impl RosLink {
    /// Starts the link: a DDS participant, the action client, the joint-state subscriber and the
    /// preview publishers, on a background thread.
    pub fn start(config: RosConfig, timeouts: LinkTimeouts) -> Result<Self, LinkError> {
        let (requests, receiver) = mpsc::unbounded_channel();
        let (state_sender, joint_state) = watch::channel(None);
        let thread_config = config.clone();
        let thread_state = joint_state.clone();
        let thread = ros::spawn_ros_thread("sayshape-ros-link", move |ready| async move {
            match LinkThread::set_up(thread_config, timeouts, thread_state) {
                Ok((endpoints, subscription, spinner)) => {
                    let _ = ready.send(Ok(()));
                    LinkThread::run(endpoints, subscription, spinner, state_sender, receiver).await;
                }
                Err(error) => {
                    let _ = ready.send(Err(error));
                }
            }
        })?;
        Ok(Self { requests, joint_state, config, thread: Some(thread) })
    }

    /// The configuration the link was started with.
    pub fn config(&self) -> &RosConfig {
        &self.config
    }

    /// Waits until a joint state arrives (or returns the one already here).
    pub async fn wait_for_joint_state(&self, timeout: Duration) -> Result<JointStateSample, LinkError> {
        let mut updates = self.joint_state.clone();
        let waited = tokio::time::timeout(timeout, updates.wait_for(Option::is_some)).await;
        match waited {
            Ok(Ok(sample)) => sample.clone().ok_or(LinkError::LinkClosed),
            Ok(Err(_)) => Err(LinkError::LinkClosed),
            Err(_) => Err(LinkError::NoJointState { topic: JOINT_STATES_TOPIC.into(), waited: timeout }),
        }
    }
}

impl Drop for RosLink {
    fn drop(&mut self) {
        // Closing the request channel ends the thread's loop.
        let (closed, _) = mpsc::unbounded_channel();
        drop(std::mem::replace(&mut self.requests, closed));
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

impl RobotLink for RosLink {
    fn execute(&self, trajectory: JointTrajectory) -> Execution {
        if trajectory.points.is_empty() {
            return Execution::finished_with(LinkError::EmptyTrajectory);
        }
        let (events_sender, events) = mpsc::unbounded_channel();
        let (requested, cancel) = watch::channel(false);
        let request = Request::Execute { trajectory, events: events_sender, cancel };
        if self.requests.send(request).is_err() {
            return Execution::finished_with(LinkError::LinkClosed);
        }
        Execution { events, canceller: Canceller { requested: Arc::new(requested) } }
    }

    fn joint_state(&self) -> Option<JointStateSample> {
        self.joint_state.borrow().clone()
    }

    fn joint_state_updates(&self) -> watch::Receiver<Option<JointStateSample>> {
        self.joint_state.clone()
    }

    fn publish_preview(&self, original: &[[f64; 3]], reshaped: &[[f64; 3]]) -> Result<(), LinkError> {
        self.requests
            .send(Request::Preview { original: original.to_vec(), reshaped: reshaped.to_vec() })
            .map_err(|_| LinkError::LinkClosed)
    }
}

struct LinkThread;

impl LinkThread {
    #[allow(clippy::type_complexity)]
    fn set_up(
        config: RosConfig,
        timeouts: LinkTimeouts,
        joint_state: watch::Receiver<Option<JointStateSample>>,
    ) -> Result<(Rc<Endpoints>, Subscription<messages::JointState>, ros2_client::Spinner), LinkError> {
        let mut node = ros::create_node(&config, "sayshape_link")?;
        let dds = |error: ros2_client::CreateError| LinkError::Dds(format!("{error:?}"));
        let action = node
            .create_action_client(
                ServiceMapping::Enhanced,
                &ros::name(&config.namespace, &config.action_name())?,
                &ros::follow_joint_trajectory_type(),
                ros::action_client_qos(),
            )
            .map_err(dds)?;
        let joint_topic = node
            .create_topic(
                &ros::name(&config.namespace, JOINT_STATES_TOPIC)?,
                ros::joint_state_type(),
                &ros::topic_qos(),
            )
            .map_err(dds)?;
        let subscription = node.create_subscription(&joint_topic, None).map_err(dds)?;
        let mut preview = |topic: &str| -> Result<Publisher<messages::Path>, LinkError> {
            let topic = node
                .create_topic(&ros::name(&config.namespace, topic)?, ros::path_type(), &ros::preview_qos())
                .map_err(dds)?;
            node.create_publisher(&topic, None).map_err(dds)
        };
        let original_path = preview(ORIGINAL_PATH_TOPIC)?;
        let reshaped_path = preview(RESHAPED_PATH_TOPIC)?;
        let spinner = node.spinner().map_err(dds)?;
        let endpoints = Endpoints {
            node,
            action,
            original_path,
            reshaped_path,
            config,
            timeouts,
            joint_state,
            busy: std::cell::Cell::new(false),
        };
        Ok((Rc::new(endpoints), subscription, spinner))
    }

    async fn run(
        endpoints: Rc<Endpoints>,
        subscription: Subscription<messages::JointState>,
        spinner: ros2_client::Spinner,
        state_sender: watch::Sender<Option<JointStateSample>>,
        mut requests: mpsc::UnboundedReceiver<Request>,
    ) {
        tokio::task::spawn_local(spinner.spin());
        let names = endpoints.config.joint_names();
        tokio::task::spawn_local(async move {
            let mut stream = std::pin::pin!(subscription.async_stream());
            while let Some(message) = stream.next().await {
                let Ok((state, _)) = message else { continue };
                let Some(positions) = ros::reorder(&names, &state.name, &state.position) else { continue };
                let velocities = ros::reorder(&names, &state.name, &state.velocity).unwrap_or_default();
                state_sender.send_replace(Some(JointStateSample { positions, velocities, received: Instant::now() }));
            }
        });
        while let Some(request) = requests.recv().await {
            match request {
                Request::Execute { trajectory, events, cancel } => {
                    if endpoints.busy.replace(true) {
                        let _ = events.send(ExecutionEvent::Finished(Err(LinkError::Busy)));
                        continue;
                    }
                    let endpoints = Rc::clone(&endpoints);
                    tokio::task::spawn_local(async move {
                        let result = execute(&endpoints, trajectory, &events, cancel).await;
                        endpoints.busy.set(false);
                        let _ = events.send(ExecutionEvent::Finished(result));
                    });
                }
                Request::Preview { original, reshaped } => {
                    let orientation = PandaKinematics::gripper_down();
                    for (publisher, path) in
                        [(&endpoints.original_path, original), (&endpoints.reshaped_path, reshaped)]
                    {
                        if let Err(error) = publisher.publish(ros::path_message(&path, &orientation)) {
                            tracing::warn!("path preview not published: {error:?}");
                        }
                    }
                }
            }
        }
        endpoints.node.stop_spinner();
    }
}

async fn execute(
    endpoints: &Endpoints,
    trajectory: JointTrajectory,
    events: &mpsc::UnboundedSender<ExecutionEvent>,
    mut cancel: watch::Receiver<bool>,
) -> Result<Outcome, LinkError> {
    let config = &endpoints.config;
    let timeouts = &endpoints.timeouts;
    let no_server = || LinkError::NoActionServer {
        action: format!("{}{}", namespace_prefix(&config.namespace), config.action_name()),
        waited: timeouts.server,
        domain: config.domain_id,
    };
    let action = &endpoints.action;
    tokio::time::timeout(timeouts.server, action.goal_client().wait_for_service(&endpoints.node))
        .await
        .map_err(|_| no_server())?;
    let duration = trajectory.duration();
    let goal = FollowJointTrajectoryGoal {
        trajectory: ros::trajectory_message(&trajectory, &config.joint_names()),
        ..FollowJointTrajectoryGoal::default()
    };
    let (goal_id, response) = tokio::time::timeout(timeouts.server, action.async_send_goal(goal))
        .await
        .map_err(|_| no_server())?
        .map_err(|error| LinkError::Action(format!("sending the goal: {error:?}")))?;
    if !response.accepted {
        return Ok(Outcome::Rejected);
    }
    let _ = events.send(ExecutionEvent::Accepted);

    let mut result = std::pin::pin!(action.async_request_result(goal_id));
    let mut feedback = std::pin::pin!(action.feedback_stream(goal_id));
    let mut joint_state = endpoints.joint_state.clone();
    joint_state.mark_unchanged();
    let started = Instant::now();
    let deadline = started + Duration::from_secs_f64(duration) + timeouts.result_grace;
    let mut last_heard = started;
    let mut cancel_sent = false;
    let mut watch_tick = tokio::time::interval(ros::WATCH_PERIOD);
    loop {
        tokio::select! {
            finished = &mut result => {
                let (status, result) = finished.map_err(|error| LinkError::Action(format!("reading the result: {error:?}")))?;
                return Ok(outcome_of(status, result));
            }
            Some(message) = feedback.next() => {
                last_heard = Instant::now();
                if let Ok(message) = message
                    && let Some(actual) = ros::reorder(&config.joint_names(), &message.joint_names, &message.actual.positions)
                {
                    let time_from_start = message.desired.time_from_start.as_secs_f64();
                    let _ = events.send(ExecutionEvent::Progress(Progress { time_from_start, duration, actual }));
                }
            }
            Ok(()) = joint_state.changed() => {
                last_heard = Instant::now();
            }
            Ok(_) = cancel.wait_for(|requested| *requested), if !cancel_sent => {
                cancel_sent = true;
                let _ = events.send(ExecutionEvent::CancelRequested);
                action.cancel_goal(goal_id).map_err(|error| LinkError::Action(format!("sending the cancel request: {error:?}")))?;
            }
            _ = watch_tick.tick() => {
                let silent_for = last_heard.elapsed();
                if silent_for > timeouts.liveness {
                    return Err(LinkError::ConnectionLost { silent_for });
                }
                if Instant::now() > deadline {
                    return Err(LinkError::ResultTimeout { waited: timeouts.result_grace });
                }
            }
        }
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

fn namespace_prefix(namespace: &str) -> String {
    if namespace.ends_with('/') { namespace.to_owned() } else { format!("{namespace}/") }
}
