//! The error every part of the ROS 2 side reports: the link, the shared plumbing in `ros` and
//! the simulated Panda.

use std::time::Duration;

/// Why the link could not do what was asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinkError {
    /// The DDS participant or an endpoint could not be created.
    #[error("DDS set-up failed: {0}")]
    Dds(String),
    /// A configured ROS 2 name is malformed.
    #[error("invalid ROS 2 name '{name}': {reason}")]
    InvalidName {
        /// The name.
        name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// Nobody serves the action (the controller or SimPanda is not running).
    #[error(
        "no action server for '{action}' answered within {:.1} s on ROS domain {domain}; is the controller (or `sayshape sim-panda`) running?",
        waited.as_secs_f64()
    )]
    NoActionServer {
        /// The action's full name.
        action: String,
        /// How long the link waited.
        waited: Duration,
        /// The DDS domain.
        domain: u16,
    },
    /// During execution neither feedback nor joint states arrived for too long.
    #[error(
        "lost contact with the robot: no feedback or joint state for {:.2} s during execution",
        silent_for.as_secs_f64()
    )]
    ConnectionLost {
        /// How long it was silent.
        silent_for: Duration,
    },
    /// The server stayed alive but sent no result long after the planned end.
    #[error("no result {:.1} s after the trajectory's planned end", waited.as_secs_f64())]
    ResultTimeout {
        /// Time waited past the planned end.
        waited: Duration,
    },
    /// A trajectory is already executing on this link.
    #[error("another trajectory is still executing")]
    Busy,
    /// The trajectory has no points.
    #[error("the trajectory has no points")]
    EmptyTrajectory,
    /// An action call failed in ros2-client.
    #[error("action call failed: {0}")]
    Action(String),
    /// No joint state arrived in time.
    #[error("no joint state on '{topic}' within {:.1} s", waited.as_secs_f64())]
    NoJointState {
        /// The topic listened to.
        topic: String,
        /// How long the link waited.
        waited: Duration,
    },
    /// The link's background thread has ended.
    #[error("the ROS 2 link has shut down")]
    LinkClosed,
}
