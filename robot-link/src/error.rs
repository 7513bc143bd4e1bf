//! The error every part of the ROS 2 side reports: the link, the shared plumbing in `ros` and
//! the simulated Panda. Each one names its cause with the values that made it.

use std::time::Duration;

use crate::config::{ConfigError, Rmw};
use crate::link::NotReady;

/// Why the link could not do what was asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinkError {
    /// The ROS 2 configuration cannot be used (a domain id DDS would panic on).
    #[error(transparent)]
    Config(#[from] ConfigError),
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
    /// No other DDS participant was discovered on the domain.
    #[error(
        "nothing answered on domain {domain} within {:.1} s: is the controller (or `sayshape sim-panda`) running?",
        waited.as_secs_f64()
    )]
    NothingOnDomain {
        /// The DDS domain.
        domain: u16,
        /// How long the link looked.
        waited: Duration,
    },
    /// Other participants answered, but none serves the action.
    #[error(
        "no controller serves '{action}' on domain {domain} (looked for {:.1} s); {}",
        waited.as_secs_f64(),
        if found.is_empty() { "no other action is served there".to_owned() } else { format!("found {}: check the namespace and controller name", found.join(", ")) }
    )]
    NoController {
        /// The action's full name.
        action: String,
        /// The DDS domain.
        domain: u16,
        /// How long the link looked.
        waited: Duration,
        /// The actions that are served on the domain.
        found: Vec<String>,
    },
    /// More than one live participant serves the action: a goal would reach all of them.
    #[error(
        "{count} controllers serve '{action}' on domain {domain}: a goal would reach every one; give each its own namespace or domain"
    )]
    SeveralControllers {
        /// The action's full name.
        action: String,
        /// The DDS domain.
        domain: u16,
        /// How many serve it.
        count: usize,
    },
    /// The controller serves the action but publishes no joint states itself.
    #[error(
        "the controller serving '{action}' published no joint state on '{topic}' within {:.1} s (joint states from other participants do not count)",
        waited.as_secs_f64()
    )]
    NoJointState {
        /// The action's full name.
        action: String,
        /// The joint-state topic.
        topic: String,
        /// How long the link waited.
        waited: Duration,
    },
    /// The controller the link follows fell silent (killed, frozen, unplugged).
    #[error(
        "lost contact with the controller: nothing from it (joint states, feedback, goal status) for {:.2} s",
        silent_for.as_secs_f64()
    )]
    ControllerSilent {
        /// How long it was silent.
        silent_for: Duration,
    },
    /// The controller was discovered but did not answer a goal request.
    #[error(
        "the controller serving '{action}' on ROS domain {domain} was discovered but did not answer the goal within {:.1} s; this side maps services as {rmw} (RMW_IMPLEMENTATION={rmw}), and a controller on another middleware never answers: set RMW_IMPLEMENTATION or --rmw to the one the cell runs ({})",
        waited.as_secs_f64(),
        Rmw::SUPPORTED.map(Rmw::name).join(" or ")
    )]
    NoActionServer {
        /// The action's full name.
        action: String,
        /// How long the link waited.
        waited: Duration,
        /// The DDS domain.
        domain: u16,
        /// The middleware whose service mapping this side used.
        rmw: Rmw,
    },
    /// The controller stayed alive but sent no result long after the planned end.
    #[error("no result {:.1} s after the trajectory's planned end", waited.as_secs_f64())]
    ResultTimeout {
        /// Time waited past the planned end.
        waited: Duration,
    },
    /// The operator asked the robot to stop.
    #[error("the operator cancelled")]
    OperatorCancel,
    /// The link gave up on a goal for `cause`, cancelled it, and the controller confirmed.
    #[error("{cause}; the link cancelled the goal, the controller confirmed it and the robot is at rest")]
    Stopped {
        /// Why the link gave up.
        cause: Box<LinkError>,
    },
    /// The link gave up on a goal for `cause` and sent a cancel that was never confirmed.
    #[error(
        "{cause}; the link sent a cancel but the controller did not confirm it within {:.1} s: the robot may still be moving",
        waited.as_secs_f64()
    )]
    CancelUnconfirmed {
        /// Why the link gave up (or the operator's cancel).
        cause: Box<LinkError>,
        /// How long the link waited for the confirmation.
        waited: Duration,
    },
    /// Nothing was sent: the link or the robot was not ready.
    #[error("not sent: {0}")]
    NotReady(NotReady),
    /// The trajectory has no points.
    #[error("the trajectory has no points")]
    EmptyTrajectory,
    /// An action call failed in ros2-client.
    #[error("action call failed: {0}")]
    Action(String),
    /// The link's background thread has ended.
    #[error("the ROS 2 link has shut down")]
    LinkClosed,
}
