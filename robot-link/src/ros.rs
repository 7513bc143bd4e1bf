//! ROS 2 plumbing shared by [`crate::RosLink`] and [`crate::SimPanda`]: participants, QoS,
//! names, the background thread each runs on, and message conversions.

use std::future::Future;
use std::time::Duration;

use ros2_client::{
    ActionTypeName, Context, MessageTypeName, Name, Node, NodeName, NodeOptions, QosProfile,
    action::{ActionClientQosPolicies, ActionServerQosPolicies},
    qos::{Durability, History},
};
use rustdds::DomainParticipant;

use crate::config::{BASE_FRAME, RosConfig};
use crate::error::LinkError;
use crate::kinematics::{JOINT_COUNT, JointVector};
use crate::messages;
use crate::timing::{JointTrajectory, TrajectoryPoint};

/// `control_msgs/action/FollowJointTrajectory`.
pub(crate) fn follow_joint_trajectory_type() -> ActionTypeName {
    ActionTypeName::new("control_msgs", "FollowJointTrajectory")
}

pub(crate) fn joint_state_type() -> MessageTypeName {
    MessageTypeName::new("sensor_msgs", "JointState")
}

pub(crate) fn path_type() -> MessageTypeName {
    MessageTypeName::new("nav_msgs", "Path")
}

/// The absolute ROS 2 name of `relative` in `namespace`, checked. (ros2-client would turn a
/// relative name in namespace `/` into `rt//name`, which no other ROS 2 peer matches.)
pub(crate) fn name(namespace: &str, relative: &str) -> Result<Name, LinkError> {
    let full = format!("{}/{relative}", namespace.trim_end_matches('/'));
    let full = if full.starts_with('/') { full } else { format!("/{full}") };
    Name::parse(&full).map_err(|error| LinkError::InvalidName { name: full.clone(), reason: format!("{error:?}") })
}

/// A node on its own DDS participant (also returned, for what discovery knows), restricted to
/// the configured network scope. The configuration is checked first: DDS panics on a domain id
/// above 232.
pub(crate) fn create_node(config: &RosConfig, node_name: &str) -> Result<(Node, DomainParticipant), LinkError> {
    config.validate()?;
    let mut builder = rustdds::DomainParticipantBuilder::new(config.domain_id);
    if let Some(networks) = config.network.only_networks() {
        builder = builder.with_only_networks(networks);
    }
    let participant = builder.build().map_err(|error| LinkError::Dds(format!("{error:?}")))?;
    let context =
        Context::from_domain_participant(participant.clone()).map_err(|error| LinkError::Dds(format!("{error:?}")))?;
    let node_name = NodeName::new(&config.namespace, node_name).map_err(|error| LinkError::InvalidName {
        name: format!("{}/{node_name}", config.namespace),
        reason: format!("{error:?}"),
    })?;
    let node = context
        .new_node(node_name, NodeOptions::new().enable_rosout(false))
        .map_err(|error| LinkError::Dds(format!("{error:?}")))?;
    Ok((node, participant))
}

/// ROS 2's default topic QoS: reliable, volatile, keep last 10.
pub(crate) fn topic_qos() -> QosProfile {
    QosProfile::publisher_default().history(History::KeepLast { depth: 10 })
}

/// Latched preview QoS: reliable, transient local, keep last 1 (late RViz users see the path).
pub(crate) fn preview_qos() -> QosProfile {
    QosProfile::publisher_default().durability(Durability::TransientLocal).history(History::KeepLast { depth: 1 })
}

fn service_qos() -> QosProfile {
    QosProfile::publisher_default().durability(Durability::Volatile).history(History::KeepLast { depth: 10 })
}

fn status_qos() -> QosProfile {
    QosProfile::publisher_default().durability(Durability::TransientLocal).history(History::KeepLast { depth: 1 })
}

pub(crate) fn action_client_qos() -> ActionClientQosPolicies {
    ActionClientQosPolicies {
        goal_service: service_qos(),
        result_service: service_qos(),
        cancel_service: service_qos(),
        feedback_subscription: service_qos(),
        status_subscription: status_qos(),
    }
}

pub(crate) fn action_server_qos() -> ActionServerQosPolicies {
    ActionServerQosPolicies {
        goal_service: service_qos(),
        result_service: service_qos(),
        cancel_service: service_qos(),
        feedback_publisher: service_qos(),
        status_publisher: status_qos(),
    }
}

/// Runs `body` on a new thread with a single-threaded tokio runtime, so that ros2-client's
/// non-`Send` handles never cross threads. `body` reports its set-up result through the sender
/// it gets; this function returns once that report arrives.
pub(crate) fn spawn_ros_thread<B, F>(thread_name: &str, body: B) -> Result<std::thread::JoinHandle<()>, LinkError>
where
    B: FnOnce(std::sync::mpsc::SyncSender<Result<(), LinkError>>) -> F + Send + 'static,
    F: Future<Output = ()> + 'static,
{
    let (ready_sender, ready) = std::sync::mpsc::sync_channel(1);
    let setup_sender = ready_sender.clone();
    let thread = std::thread::Builder::new()
        .name(thread_name.to_owned())
        .spawn(move || {
            let runtime = match tokio::runtime::Builder::new_current_thread().enable_all().build() {
                Ok(runtime) => runtime,
                Err(error) => {
                    let _ = setup_sender.send(Err(LinkError::Dds(format!("no runtime: {error}"))));
                    return;
                }
            };
            let local = tokio::task::LocalSet::new();
            local.block_on(&runtime, body(setup_sender));
        })
        .map_err(|error| LinkError::Dds(format!("cannot start the ROS 2 thread: {error}")))?;
    drop(ready_sender);
    match ready.recv() {
        Ok(Ok(())) => Ok(thread),
        Ok(Err(error)) => {
            let _ = thread.join();
            Err(error)
        }
        Err(_) => {
            let _ = thread.join();
            Err(LinkError::LinkClosed)
        }
    }
}

/// The trajectory as a `trajectory_msgs/JointTrajectory` (stamp zero: start on receipt).
pub(crate) fn trajectory_message(trajectory: &JointTrajectory, joint_names: &[String]) -> messages::JointTrajectory {
    messages::JointTrajectory {
        header: messages::Header { stamp: messages::Time::default(), frame_id: String::new() },
        joint_names: joint_names.to_vec(),
        points: trajectory
            .points
            .iter()
            .map(|p| messages::JointTrajectoryPoint {
                positions: p.positions.to_vec(),
                velocities: p.velocities.to_vec(),
                accelerations: p.accelerations.to_vec(),
                effort: Vec::new(),
                time_from_start: messages::Duration::from_secs_f64(p.time_from_start),
            })
            .collect(),
    }
}

/// The goal for `trajectory`: its joint trajectory with `config`'s joint names, and the
/// profile's path and goal tolerances for every joint.
pub(crate) fn goal_message(trajectory: &JointTrajectory, config: &RosConfig) -> messages::FollowJointTrajectoryGoal {
    let names = config.joint_names();
    let tolerance = |position: f64| -> Vec<messages::JointTolerance> {
        names
            .iter()
            .map(|name| messages::JointTolerance { name: name.clone(), position, ..Default::default() })
            .collect()
    };
    messages::FollowJointTrajectoryGoal {
        trajectory: trajectory_message(trajectory, &names),
        path_tolerance: tolerance(config.tolerances.path_position),
        goal_tolerance: tolerance(config.tolerances.goal_position),
        goal_time_tolerance: messages::Duration::from_secs_f64(config.tolerances.goal_time),
        ..messages::FollowJointTrajectoryGoal::default()
    }
}

/// A trajectory point message holding only positions (for feedback).
pub(crate) fn point_message(
    positions: &JointVector,
    velocities: &JointVector,
    time: f64,
) -> messages::JointTrajectoryPoint {
    messages::JointTrajectoryPoint {
        positions: positions.to_vec(),
        velocities: velocities.to_vec(),
        accelerations: Vec::new(),
        effort: Vec::new(),
        time_from_start: messages::Duration::from_secs_f64(time),
    }
}

/// Positions of `names` picked out of a message's `(names, values)`, in `names` order.
pub(crate) fn reorder(names: &[String], message_names: &[String], values: &[f64]) -> Option<JointVector> {
    let mut out = [0.0; JOINT_COUNT];
    for (slot, name) in out.iter_mut().zip(names.iter()) {
        let index = message_names.iter().position(|n| n == name)?;
        *slot = *values.get(index)?;
    }
    Some(out)
}

pub(crate) fn display_trajectory_type() -> MessageTypeName {
    MessageTypeName::new("moveit_msgs", "DisplayTrajectory")
}

/// A `moveit_msgs/DisplayTrajectory` of `plan` for the robot model `model_id`, starting where the
/// plan starts (its first point); `None` for a plan without points.
pub(crate) fn display_trajectory_message(
    plan: &JointTrajectory,
    joint_names: &[String],
    model_id: &str,
) -> Option<messages::DisplayTrajectory> {
    let start = plan.points.first()?;
    let joint_state = messages::JointState {
        header: messages::Header { stamp: messages::Time::now(), frame_id: BASE_FRAME.into() },
        name: joint_names.to_vec(),
        position: start.positions.to_vec(),
        velocity: start.velocities.to_vec(),
        effort: Vec::new(),
    };
    Some(messages::DisplayTrajectory {
        model_id: model_id.to_owned(),
        trajectory: vec![messages::RobotTrajectory {
            joint_trajectory: trajectory_message(plan, joint_names),
            ..messages::RobotTrajectory::default()
        }],
        trajectory_start: messages::RobotState { joint_state, ..messages::RobotState::default() },
    })
}

/// A `nav_msgs/Path` in the base frame, each pose held at `orientation`.
pub(crate) fn path_message(points: &[[f64; 3]], orientation: &nalgebra::UnitQuaternion<f64>) -> messages::Path {
    let header = messages::Header { stamp: messages::Time::now(), frame_id: BASE_FRAME.into() };
    let q = orientation.as_ref();
    messages::Path {
        header: header.clone(),
        poses: points
            .iter()
            .map(|p| messages::PoseStamped {
                header: header.clone(),
                pose: messages::Pose {
                    position: messages::Point { x: p[0], y: p[1], z: p[2] },
                    orientation: messages::Quaternion { x: q.i, y: q.j, z: q.k, w: q.w },
                },
            })
            .collect(),
    }
}

/// Converts a received goal trajectory into the internal form, joints in `names` order.
pub(crate) fn trajectory_from_message(
    message: &messages::JointTrajectory,
    names: &[String],
) -> Option<JointTrajectory> {
    let points = message
        .points
        .iter()
        .map(|p| {
            let zeros = vec![0.0; message.joint_names.len()];
            let velocities = if p.velocities.is_empty() { &zeros } else { &p.velocities };
            let accelerations = if p.accelerations.is_empty() { &zeros } else { &p.accelerations };
            Some(TrajectoryPoint {
                time_from_start: p.time_from_start.as_secs_f64(),
                positions: reorder(names, &message.joint_names, &p.positions)?,
                velocities: reorder(names, &message.joint_names, velocities)?,
                accelerations: reorder(names, &message.joint_names, accelerations)?,
            })
        })
        .collect::<Option<Vec<_>>>()?;
    Some(JointTrajectory { points })
}

/// How often background loops look at the clock.
pub(crate) const WATCH_PERIOD: Duration = Duration::from_millis(20);
