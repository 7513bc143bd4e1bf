//! ROS 2 message types as serde structs, fields in IDL order (CDR encodes them positionally).
//!
//! ros2-client generates no message types, and RustDDS does not check type names, so every
//! field here mirrors the jazzy `.msg`/`.action` definition exactly.

use serde::{Deserialize, Serialize};

/// `builtin_interfaces/msg/Time`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Time {
    /// Seconds since the epoch.
    pub sec: i32,
    /// Nanoseconds within the second.
    pub nanosec: u32,
}

impl Time {
    /// Wall-clock time now.
    pub fn now() -> Self {
        let since_epoch = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
        Self { sec: i32::try_from(since_epoch.as_secs()).unwrap_or(i32::MAX), nanosec: since_epoch.subsec_nanos() }
    }
}

/// `builtin_interfaces/msg/Duration`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Duration {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds within the second.
    pub nanosec: u32,
}

impl Duration {
    /// From seconds (non-negative; negative values become zero).
    pub fn from_secs_f64(seconds: f64) -> Self {
        let seconds = seconds.max(0.0);
        let whole = seconds.floor();
        let mut nanosec = ((seconds - whole) * 1e9).round() as u32;
        let mut sec = whole as i32;
        if nanosec >= 1_000_000_000 {
            sec += 1;
            nanosec -= 1_000_000_000;
        }
        Self { sec, nanosec }
    }

    /// In seconds.
    pub fn as_secs_f64(&self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }
}

/// `std_msgs/msg/Header`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Header {
    /// Time stamp.
    pub stamp: Time,
    /// Coordinate frame.
    pub frame_id: String,
}

/// `sensor_msgs/msg/JointState`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct JointState {
    /// Stamp and frame.
    pub header: Header,
    /// Joint names.
    pub name: Vec<String>,
    /// Positions (rad).
    pub position: Vec<f64>,
    /// Velocities (rad/s).
    pub velocity: Vec<f64>,
    /// Efforts (Nm).
    pub effort: Vec<f64>,
}

/// `geometry_msgs/msg/Point`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Point {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// z (m).
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// `geometry_msgs/msg/Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position (m).
    pub position: Point,
    /// Orientation.
    pub orientation: Quaternion,
}

/// `geometry_msgs/msg/PoseStamped`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Stamp and frame.
    pub header: Header,
    /// The pose.
    pub pose: Pose,
}

/// `nav_msgs/msg/Path`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Path {
    /// Stamp and frame.
    pub header: Header,
    /// Poses along the path.
    pub poses: Vec<PoseStamped>,
}

/// `geometry_msgs/msg/Vector3`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// `geometry_msgs/msg/Transform`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// Translation (m).
    pub translation: Vector3,
    /// Rotation.
    pub rotation: Quaternion,
}

/// `geometry_msgs/msg/Twist`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Twist {
    /// Linear part.
    pub linear: Vector3,
    /// Angular part.
    pub angular: Vector3,
}

/// `trajectory_msgs/msg/JointTrajectoryPoint`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct JointTrajectoryPoint {
    /// Positions (rad).
    pub positions: Vec<f64>,
    /// Velocities (rad/s).
    pub velocities: Vec<f64>,
    /// Accelerations (rad/s²).
    pub accelerations: Vec<f64>,
    /// Efforts.
    pub effort: Vec<f64>,
    /// Time since the trajectory's start.
    pub time_from_start: Duration,
}

/// `trajectory_msgs/msg/JointTrajectory`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct JointTrajectory {
    /// Stamp (zero: start now) and frame.
    pub header: Header,
    /// Joint names, in the order of every point's vectors.
    pub joint_names: Vec<String>,
    /// The points.
    pub points: Vec<JointTrajectoryPoint>,
}

/// `trajectory_msgs/msg/MultiDOFJointTrajectoryPoint`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MultiDofJointTrajectoryPoint {
    /// Transforms.
    pub transforms: Vec<Transform>,
    /// Velocities.
    pub velocities: Vec<Twist>,
    /// Accelerations.
    pub accelerations: Vec<Twist>,
    /// Time since the trajectory's start.
    pub time_from_start: Duration,
}

/// `trajectory_msgs/msg/MultiDOFJointTrajectory`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MultiDofJointTrajectory {
    /// Stamp and frame.
    pub header: Header,
    /// Joint names.
    pub joint_names: Vec<String>,
    /// The points.
    pub points: Vec<MultiDofJointTrajectoryPoint>,
}

/// `control_msgs/msg/JointTolerance`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct JointTolerance {
    /// Joint name.
    pub name: String,
    /// Position tolerance.
    pub position: f64,
    /// Velocity tolerance.
    pub velocity: f64,
    /// Acceleration tolerance.
    pub acceleration: f64,
}

/// `control_msgs/msg/JointComponentTolerance`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct JointComponentTolerance {
    /// Joint name.
    pub joint_name: String,
    /// Which component (X_AXIS = 1 … TRANSLATION = 4, ROTATION = 5).
    pub component: u16,
    /// Position tolerance.
    pub position: f64,
    /// Velocity tolerance.
    pub velocity: f64,
    /// Acceleration tolerance.
    pub acceleration: f64,
}

/// `control_msgs/action/FollowJointTrajectory` goal.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FollowJointTrajectoryGoal {
    /// The joint trajectory to follow.
    pub trajectory: JointTrajectory,
    /// Unused multi-DOF part.
    pub multi_dof_trajectory: MultiDofJointTrajectory,
    /// Tolerances during motion (empty: the controller's defaults).
    pub path_tolerance: Vec<JointTolerance>,
    /// Per-component tolerances during motion.
    pub component_path_tolerance: Vec<JointComponentTolerance>,
    /// Tolerances at the goal.
    pub goal_tolerance: Vec<JointTolerance>,
    /// Per-component tolerances at the goal.
    pub component_goal_tolerance: Vec<JointComponentTolerance>,
    /// Extra time allowed to reach the goal.
    pub goal_time_tolerance: Duration,
}

/// `control_msgs/action/FollowJointTrajectory` result.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FollowJointTrajectoryResult {
    /// 0 on success, one of the negative codes of [`TrajectoryErrorCode`] otherwise.
    pub error_code: i32,
    /// Human-readable detail.
    pub error_string: String,
}

/// `control_msgs/action/FollowJointTrajectory` feedback.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FollowJointTrajectoryFeedback {
    /// Stamp and frame.
    pub header: Header,
    /// Joint names of the three points.
    pub joint_names: Vec<String>,
    /// Commanded state.
    pub desired: JointTrajectoryPoint,
    /// Measured state.
    pub actual: JointTrajectoryPoint,
    /// desired − actual.
    pub error: JointTrajectoryPoint,
    /// Unused multi-DOF part.
    pub multi_dof_joint_names: Vec<String>,
    /// Unused multi-DOF part.
    pub multi_dof_desired: MultiDofJointTrajectoryPoint,
    /// Unused multi-DOF part.
    pub multi_dof_actual: MultiDofJointTrajectoryPoint,
    /// Unused multi-DOF part.
    pub multi_dof_error: MultiDofJointTrajectoryPoint,
}

/// `geometry_msgs/msg/Wrench`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Wrench {
    /// Force (N).
    pub force: Vector3,
    /// Torque (Nm).
    pub torque: Vector3,
}

/// `sensor_msgs/msg/MultiDOFJointState`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MultiDofJointState {
    /// Stamp and frame.
    pub header: Header,
    /// Joint names.
    pub joint_names: Vec<String>,
    /// Poses.
    pub transforms: Vec<Transform>,
    /// Velocities.
    pub twist: Vec<Twist>,
    /// Efforts.
    pub wrench: Vec<Wrench>,
}

/// An element of `moveit_msgs/RobotState.attached_collision_objects`. sayshape attaches no
/// objects to the arm, so the type has no values: the sequence is always empty and encodes as
/// its length alone, which is all a reader of any MoveIt version decodes then.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum NoAttachedObject {}

/// `moveit_msgs/msg/RobotState`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RobotState {
    /// The arm's joints.
    pub joint_state: JointState,
    /// Unused multi-DOF joints.
    pub multi_dof_joint_state: MultiDofJointState,
    /// Objects attached to the arm (none).
    pub attached_collision_objects: Vec<NoAttachedObject>,
    /// Whether this state is a difference to the current one.
    pub is_diff: bool,
}

/// `moveit_msgs/msg/RobotTrajectory`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RobotTrajectory {
    /// The joint trajectory.
    pub joint_trajectory: JointTrajectory,
    /// Unused multi-DOF part.
    pub multi_dof_joint_trajectory: MultiDofJointTrajectory,
}

/// `moveit_msgs/msg/DisplayTrajectory`, what RViz's trajectory display shows.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DisplayTrajectory {
    /// The robot model's name (`panda`, `fr3`).
    pub model_id: String,
    /// The trajectories, played one after the other.
    pub trajectory: Vec<RobotTrajectory>,
    /// The state the first trajectory starts from.
    pub trajectory_start: RobotState,
}

/// What the link reads of a `FollowJointTrajectory` feedback: the fields up to `error`, which
/// every control_msgs version lays out alike. control_msgs 6.3 and later append `int32 index`
/// after `error` and `int32 multi_dof_index` at the end; CDR is positional and trailing bytes
/// are left unread, so decoding only this part reads the feedback of 4.x, 5.x and 6.3+ alike.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct FollowJointTrajectoryFeedbackPrefix {
    /// Stamp and frame.
    pub header: Header,
    /// Joint names of the three points.
    pub joint_names: Vec<String>,
    /// Commanded state.
    pub desired: JointTrajectoryPoint,
    /// Measured state.
    pub actual: JointTrajectoryPoint,
    /// desired − actual.
    pub error: JointTrajectoryPoint,
}

impl ros2_client::Message for FollowJointTrajectoryFeedbackPrefix {}
impl ros2_client::Message for JointState {}
impl ros2_client::Message for Path {}
impl ros2_client::Message for DisplayTrajectory {}
impl ros2_client::Message for FollowJointTrajectoryGoal {}
impl ros2_client::Message for FollowJointTrajectoryResult {}
impl ros2_client::Message for FollowJointTrajectoryFeedback {}

/// The standard `FollowJointTrajectory` result codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrajectoryErrorCode {
    /// 0: the trajectory was executed.
    Successful,
    /// -1: the goal is malformed or violates limits.
    InvalidGoal,
    /// -2: the joint names do not match the controller's joints.
    InvalidJoints,
    /// -3: the header stamp lies in the past.
    OldHeaderTimestamp,
    /// -4: the robot left the path tolerance during motion.
    PathToleranceViolated,
    /// -5: the robot did not reach the goal within tolerance.
    GoalToleranceViolated,
    /// Any other code a controller may send.
    Other(i32),
}

impl TrajectoryErrorCode {
    /// The code on the wire.
    pub fn code(self) -> i32 {
        match self {
            Self::Successful => 0,
            Self::InvalidGoal => -1,
            Self::InvalidJoints => -2,
            Self::OldHeaderTimestamp => -3,
            Self::PathToleranceViolated => -4,
            Self::GoalToleranceViolated => -5,
            Self::Other(code) => code,
        }
    }

    /// What the code means, for the operator.
    pub fn meaning(self) -> &'static str {
        match self {
            Self::Successful => "SUCCESSFUL: the trajectory was executed",
            Self::InvalidGoal => "INVALID_GOAL: the trajectory is malformed or violates the robot's limits",
            Self::InvalidJoints => "INVALID_JOINTS: the joint names do not match the controller's joints",
            Self::OldHeaderTimestamp => "OLD_HEADER_TIMESTAMP: the trajectory's start time lies in the past",
            Self::PathToleranceViolated => "PATH_TOLERANCE_VIOLATED: the robot left the path tolerance",
            Self::GoalToleranceViolated => "GOAL_TOLERANCE_VIOLATED: the robot did not reach the goal",
            Self::Other(_) => "unknown error code",
        }
    }
}

impl From<i32> for TrajectoryErrorCode {
    fn from(code: i32) -> Self {
        match code {
            0 => Self::Successful,
            -1 => Self::InvalidGoal,
            -2 => Self::InvalidJoints,
            -3 => Self::OldHeaderTimestamp,
            -4 => Self::PathToleranceViolated,
            -5 => Self::GoalToleranceViolated,
            other => Self::Other(other),
        }
    }
}

impl std::fmt::Display for TrajectoryErrorCode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({})", self.code(), self.meaning())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duration_round_trips_through_seconds() {
        let duration = Duration::from_secs_f64(2.75);
        assert_eq!(duration, Duration { sec: 2, nanosec: 750_000_000 });
        assert!((duration.as_secs_f64() - 2.75).abs() < 1e-12);
    }

    #[test]
    fn error_codes_map_both_ways() {
        for code in [0, -1, -2, -3, -4, -5, -17] {
            assert_eq!(TrajectoryErrorCode::from(code).code(), code);
        }
        assert!(TrajectoryErrorCode::from(-2).to_string().contains("INVALID_JOINTS"));
    }
}
