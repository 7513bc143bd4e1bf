//! Robot link: Franka Panda kinematics, time parameterisation, the safety envelope, the ROS 2
//! link (`FollowJointTrajectory`, `/joint_states`, path previews) and a simulated Panda serving
//! the same interfaces. Nothing here knows about language.

pub mod config;
mod error;
#[cfg(feature = "test-support")]
pub mod isolation;
pub mod kinematics;
mod link;
pub mod messages;
mod profile;
pub mod reach;
mod ros;
pub mod safety;
mod sim_panda;
pub mod timing;

pub use config::{ConfigError, MAX_DOMAIN_ID, NetworkScope, Rmw, RosConfig, parse_domain_id};
pub use error::LinkError;
pub use kinematics::{IkError, IkSettings, JointVector, PandaKinematics};
pub use link::{
    Canceller, ControllerId, Execution, ExecutionEvent, JointStateSample, LinkPhase, LinkTimeouts, NotReady, Outcome,
    Preview, Progress, REST_VELOCITY, RobotLink, RosLink, START_TOLERANCE,
};
pub use messages::TrajectoryErrorCode;
pub use profile::{RobotProfile, Tolerances, UnknownProfile};
pub use reach::{PlanarReach, panda_reach};
pub use safety::{
    Obstacle, PlanError, ProposalToCheck, SafetyEnvelope, Violation, Workspace, plan_cartesian_path,
    plan_cartesian_path_with_speeds,
};
pub use sim_panda::{GoalActivity, GoalEvent, HandGuide, HandPush, HandState, SimPanda, SimPandaConfig};
pub use timing::{
    JointSamples, JointTrajectory, MAX_SPEED_FACTOR, Shortfall, SpeedProfiledTrajectory, TimeParameterisation,
    TimingError, TrajectoryPoint,
};
