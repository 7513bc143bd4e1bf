//! The robot link: execute a joint trajectory with progress and cancel, read the joint state,
//! publish path previews. [`RosLink`] does it over ROS 2; it runs on its own thread and talks to
//! the caller through channels, so a tokio UI never blocks on DDS.
//!
//! One state machine ([`LinkPhase`]) says what the link may do: it follows one controller (the
//! DDS participant that serves the action and publishes `/joint_states`), sends only while Idle
//! with the robot at rest where the trajectory starts, cancels what it gives up on and waits for
//! the controller to confirm, and is Lost (with the cause) as soon as that controller falls
//! silent.

mod discovery;
mod goal;
mod monitor;
mod phase;
mod preview;

use std::rc::Rc;
use std::sync::Arc;
use std::time::{Duration, Instant};

use futures::StreamExt;
use ros2_client::{Node, Subscription, action::ActionClient};
use rustdds::GUID;
use tokio::sync::{mpsc, watch};

pub use phase::{ControllerId, LinkPhase, NotReady, REST_VELOCITY, START_TOLERANCE};

use crate::config::{JOINT_STATES_TOPIC, RosConfig};
use crate::error::LinkError;
use crate::kinematics::JointVector;
use crate::messages::{
    self, FollowJointTrajectoryFeedbackPrefix, FollowJointTrajectoryGoal, FollowJointTrajectoryResult,
    TrajectoryErrorCode,
};
use crate::ros;
use crate::timing::JointTrajectory;
use discovery::Discovery;
use monitor::Monitor;
use preview::PreviewWriters;

/// How an accepted or refused trajectory ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The robot executed the whole trajectory.
    Succeeded,
    /// The operator cancelled; the robot stopped.
    Cancelled,
    /// The action server refused the goal at send_goal (ROS 2 gives no reason on the wire).
    Rejected {
        /// The joint names the goal carried.
        joints: Vec<String>,
    },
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
            Self::Rejected { joints } => write!(
                f,
                "the controller refused the goal: joint_trajectory_controller refuses a joint set other than its own \
                 (this side sent {}; check --robot-profile) or a malformed trajectory; its log says which",
                joints.join(", ")
            ),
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
    /// A cancel request was sent (the operator's, or the link's after giving up).
    CancelRequested,
    /// The execution is over; the last event. It comes after the link's phase has moved on
    /// (Idle, or Lost), so nothing can be sent while the controller may still execute the goal.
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

/// The robot's joint state as last received from the controller the link follows.
#[derive(Debug, Clone, PartialEq)]
pub struct JointStateSample {
    /// Positions of joints 1..7 (rad).
    pub positions: JointVector,
    /// Velocities of joints 1..7 (rad/s); zero when the message has none.
    pub velocities: JointVector,
    /// When it arrived.
    pub received: Instant,
}

/// What the operator is shown for one proposal, published for RViz-style viewers before anything
/// is sent: the original and the reshaped path (`nav_msgs/Path`, transient local) and the
/// planned joint trajectory (`moveit_msgs/DisplayTrajectory` on `display_planned_path`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Preview {
    /// The original tool path (m, base frame).
    pub original: Vec<[f64; 3]>,
    /// The reshaped tool path (m, base frame).
    pub reshaped: Vec<[f64; 3]>,
    /// The joint trajectory planned for the reshaped path, when planning succeeded.
    pub plan: Option<JointTrajectory>,
}

/// A robot that executes joint trajectories.
pub trait RobotLink: Send + Sync {
    /// Starts executing `trajectory`; progress and the outcome arrive on the returned handle.
    /// Refused ([`LinkError::NotReady`]) unless the link is Idle and the robot at rest there.
    fn execute(&self, trajectory: JointTrajectory) -> Execution;
    /// The latest joint state of the controller the link follows, if any arrived.
    fn joint_state(&self) -> Option<JointStateSample>;
    /// A receiver that changes with every joint state of that controller.
    fn joint_state_updates(&self) -> watch::Receiver<Option<JointStateSample>>;
    /// A receiver of the link's phase.
    fn phase_updates(&self) -> watch::Receiver<LinkPhase>;
    /// Publishes `preview` for RViz-style viewers, ahead of any execution asked for later.
    fn publish_preview(&self, preview: Preview) -> Result<(), LinkError>;
}

/// Timeouts of the ROS 2 link.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkTimeouts {
    /// How long to look for the controller before the link is Lost with the cause (it keeps
    /// looking, and becomes Idle when one appears).
    pub connect: Duration,
    /// How long to wait for the controller to answer a goal.
    pub server: Duration,
    /// Silence of the controller (no joint state, feedback or status from its participant)
    /// that counts as a lost controller.
    pub liveness: Duration,
    /// How long past the planned end to wait for the result before giving up (and cancelling).
    pub result_grace: Duration,
    /// How long the controller has to confirm a cancel.
    pub cancel: Duration,
    /// How long the robot has to come to rest after a goal's end, or before a send (a robot
    /// still moving after it is refused).
    pub settle: Duration,
}

impl Default for LinkTimeouts {
    fn default() -> Self {
        Self {
            connect: Duration::from_millis(4500),
            server: Duration::from_secs(2),
            liveness: Duration::from_millis(500),
            result_grace: Duration::from_secs(5),
            cancel: Duration::from_secs(2),
            settle: Duration::from_secs(1),
        }
    }
}

enum Request {
    Execute {
        trajectory: JointTrajectory,
        events: mpsc::UnboundedSender<ExecutionEvent>,
        cancel: watch::Receiver<bool>,
    },
    Preview(Preview),
}

impl std::fmt::Debug for Request {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Execute { trajectory, .. } => write!(f, "Execute({} points)", trajectory.points.len()),
            Self::Preview(preview) => {
                write!(
                    f,
                    "Preview({}, {}, plan: {})",
                    preview.original.len(),
                    preview.reshaped.len(),
                    preview.plan.is_some()
                )
            }
        }
    }
}

/// The ROS 2 implementation of [`RobotLink`].
#[derive(Debug)]
pub struct RosLink {
    requests: mpsc::UnboundedSender<Request>,
    joint_state: watch::Receiver<Option<JointStateSample>>,
    phase: watch::Receiver<LinkPhase>,
    config: RosConfig,
    thread: Option<std::thread::JoinHandle<()>>,
}

type FollowJointTrajectoryClient =
    ActionClient<FollowJointTrajectoryGoal, FollowJointTrajectoryResult, FollowJointTrajectoryFeedbackPrefix>;

/// What the link's thread owns.
struct Endpoints {
    node: Node,
    action: FollowJointTrajectoryClient,
    previews: PreviewWriters,
    config: RosConfig,
    monitor: Monitor,
}

impl RosLink {
    /// Starts the link: a DDS participant, the action client, the joint-state subscriber and the
    /// preview publishers, on a background thread. It is Connecting until it finds the controller.
    pub fn start(config: RosConfig, timeouts: LinkTimeouts) -> Result<Self, LinkError> {
        config.validate()?;
        let (requests, receiver) = mpsc::unbounded_channel();
        let (state_sender, joint_state) = watch::channel(None);
        let (phase_sender, phase) = watch::channel(LinkPhase::Connecting);
        let thread_config = config.clone();
        let thread = ros::spawn_ros_thread("sayshape-ros-link", move |ready| async move {
            match set_up(thread_config, timeouts, phase_sender, state_sender) {
                Ok((endpoints, subscription, spinner)) => {
                    let _ = ready.send(Ok(()));
                    run(endpoints, subscription, spinner, receiver).await;
                }
                Err(error) => {
                    let _ = ready.send(Err(error));
                }
            }
        })?;
        Ok(Self { requests, joint_state, phase, config, thread: Some(thread) })
    }

    /// The configuration the link was started with.
    pub fn config(&self) -> &RosConfig {
        &self.config
    }

    /// The link's phase now.
    pub fn phase(&self) -> LinkPhase {
        self.phase.borrow().clone()
    }

    /// Waits until the link is Idle; after `timeout`, the reason it is not (the cause when Lost).
    pub async fn wait_until_idle(&self, timeout: Duration) -> Result<(), LinkError> {
        let mut phase = self.phase.clone();
        let idle = tokio::time::timeout(timeout, phase.wait_for(|phase| matches!(phase, LinkPhase::Idle { .. })));
        match idle.await {
            Ok(Ok(_)) => Ok(()),
            Ok(Err(_)) => Err(LinkError::LinkClosed),
            Err(_) => match self.phase() {
                LinkPhase::Lost { cause } => Err(cause),
                other => Err(LinkError::NotReady(other.ready().err().unwrap_or(NotReady::Connecting))),
            },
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

    fn phase_updates(&self) -> watch::Receiver<LinkPhase> {
        self.phase.clone()
    }

    fn publish_preview(&self, preview: Preview) -> Result<(), LinkError> {
        self.requests.send(Request::Preview(preview)).map_err(|_| LinkError::LinkClosed)
    }
}

type SetUp = (Rc<Endpoints>, Subscription<messages::JointState>, ros2_client::Spinner);

fn set_up(
    config: RosConfig,
    timeouts: LinkTimeouts,
    phase: watch::Sender<LinkPhase>,
    joint_state: watch::Sender<Option<JointStateSample>>,
) -> Result<SetUp, LinkError> {
    let (mut node, participant) = ros::create_node(&config, "sayshape_link")?;
    let dds = |error: ros2_client::CreateError| LinkError::Dds(format!("{error:?}"));
    let action = node
        .create_action_client(
            config.rmw.service_mapping(),
            &ros::name(&config.namespace, &config.action_name())?,
            &ros::follow_joint_trajectory_type(),
            ros::action_client_qos(),
        )
        .map_err(dds)?;
    let joint_topic = node
        .create_topic(&ros::name(&config.namespace, JOINT_STATES_TOPIC)?, ros::joint_state_type(), &ros::topic_qos())
        .map_err(dds)?;
    let subscription = node.create_subscription(&joint_topic, None).map_err(dds)?;
    let previews = PreviewWriters::create(&node, &participant, &config)?;
    let spinner = node.spinner().map_err(dds)?;
    let monitor =
        Monitor::new(Discovery::new(participant, &config), timeouts, config.joint_names(), phase, joint_state);
    let endpoints = Endpoints { node, action, previews, config, monitor };
    Ok((Rc::new(endpoints), subscription, spinner))
}

/// The link thread: listeners for every message, the supervisor, and the requests.
async fn run(
    endpoints: Rc<Endpoints>,
    subscription: Subscription<messages::JointState>,
    spinner: ros2_client::Spinner,
    mut requests: mpsc::UnboundedReceiver<Request>,
) {
    tokio::task::spawn_local(spinner.spin());
    spawn_listeners(&endpoints, subscription);
    let supervised = Rc::clone(&endpoints);
    tokio::task::spawn_local(async move {
        let since = Instant::now();
        let mut tick = tokio::time::interval(ros::WATCH_PERIOD);
        loop {
            tick.tick().await;
            supervised.monitor.supervise(since);
        }
    });
    while let Some(request) = requests.recv().await {
        match request {
            Request::Execute { trajectory, events, cancel } => {
                let endpoints = Rc::clone(&endpoints);
                tokio::task::spawn_local(async move {
                    let result = goal::execute(&endpoints, trajectory, &events, cancel).await;
                    let _ = events.send(ExecutionEvent::Finished(result));
                });
            }
            Request::Preview(preview) => endpoints.previews.publish(preview),
        }
    }
    endpoints.node.stop_spinner();
}

/// Books every joint state, goal status and feedback message against its writer's participant.
fn spawn_listeners(endpoints: &Rc<Endpoints>, joint_states: Subscription<messages::JointState>) {
    let writer = |info: &ros2_client::MessageInfo| ControllerId::of(GUID::from(info.publisher_gid()));
    let link = Rc::clone(endpoints);
    tokio::task::spawn_local(async move {
        let names = link.config.joint_names();
        let mut stream = std::pin::pin!(joint_states.async_stream());
        while let Some(message) = stream.next().await {
            let Ok((state, info)) = message else { continue };
            let Some(positions) = ros::reorder(&names, &state.name, &state.position) else { continue };
            let velocities = ros::reorder(&names, &state.name, &state.velocity).unwrap_or_default();
            let sample = JointStateSample { positions, velocities, received: Instant::now() };
            link.monitor.heard_joint_state(writer(&info), sample);
        }
    });
    let link = Rc::clone(endpoints);
    tokio::task::spawn_local(async move {
        let mut stream = std::pin::pin!(link.action.status_subscription().async_stream());
        while let Some(message) = stream.next().await {
            let Ok((statuses, info)) = message else { continue };
            link.monitor.heard_status(writer(&info), statuses.status_list);
        }
    });
    let link = Rc::clone(endpoints);
    tokio::task::spawn_local(async move {
        let mut stream = std::pin::pin!(link.action.feedback_subscription().async_stream());
        while let Some(message) = stream.next().await {
            let Ok((feedback, info)) = message else { continue };
            link.monitor.heard_feedback(writer(&info), feedback.goal_id, feedback.feedback);
        }
    });
}
