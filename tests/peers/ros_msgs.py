"""ROS 2 message types on the Eclipse Cyclone DDS Python binding, laid out on the wire as ROS 2
does it (type `<pkg>::msg::dds_::<Type>_`, fields in IDL order, XCDR1), written from the upstream
.msg/.srv/.action files (control_msgs 4.x/5.x and 6.3+, action_msgs, moveit_msgs, nav_msgs),
independently of ros2-client.

A service request or reply as rmw_cyclonedds_cpp writes it starts with the header
`{ uint64 client_id; int64 sequence_number }` (rmw_cyclonedds_cpp's `cdds_request_header_t`:
the client's request-writer instance handle and its request counter); the service copies it into
its reply. The `*_Request_`/`*_Response_` structs here carry it as their first two fields.
"""

from dataclasses import dataclass, field

from cyclonedds.core import Policy, Qos
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import array, float64, int8, int32, int64, sequence, uint8, uint16, uint32, uint64
from cyclonedds.util import duration


def qos(latched=False, depth=10):
    """Reliable, XCDR1; transient local keep-last-1 when latched (status, previews)."""
    return Qos(
        Policy.Reliability.Reliable(duration(seconds=1)),
        Policy.Durability.TransientLocal if latched else Policy.Durability.Volatile,
        Policy.History.KeepLast(1 if latched else depth),
        Policy.DataRepresentation(use_cdrv0_representation=True),
    )


@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32 = 0
    nanosec: uint32 = 0


@dataclass
class Duration(IdlStruct, typename="builtin_interfaces::msg::dds_::Duration_"):
    sec: int32 = 0
    nanosec: uint32 = 0


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time = field(default_factory=Time)
    frame_id: str = ""


@dataclass
class JointState(IdlStruct, typename="sensor_msgs::msg::dds_::JointState_"):
    header: Header
    name: sequence[str]
    position: sequence[float64]
    velocity: sequence[float64]
    effort: sequence[float64]


@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: float64
    y: float64
    z: float64


@dataclass
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: float64
    y: float64
    z: float64


@dataclass
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: float64
    y: float64
    z: float64
    w: float64


@dataclass
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point
    orientation: Quaternion


@dataclass
class PoseStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PoseStamped_"):
    header: Header
    pose: Pose


@dataclass
class Path(IdlStruct, typename="nav_msgs::msg::dds_::Path_"):
    header: Header
    poses: sequence[PoseStamped]


@dataclass
class Transform(IdlStruct, typename="geometry_msgs::msg::dds_::Transform_"):
    translation: Vector3
    rotation: Quaternion


@dataclass
class Twist(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3
    angular: Vector3


@dataclass
class Wrench(IdlStruct, typename="geometry_msgs::msg::dds_::Wrench_"):
    force: Vector3
    torque: Vector3


@dataclass
class JointTrajectoryPoint(IdlStruct, typename="trajectory_msgs::msg::dds_::JointTrajectoryPoint_"):
    positions: sequence[float64] = field(default_factory=list)
    velocities: sequence[float64] = field(default_factory=list)
    accelerations: sequence[float64] = field(default_factory=list)
    effort: sequence[float64] = field(default_factory=list)
    time_from_start: Duration = field(default_factory=Duration)


@dataclass
class JointTrajectory(IdlStruct, typename="trajectory_msgs::msg::dds_::JointTrajectory_"):
    header: Header
    joint_names: sequence[str]
    points: sequence[JointTrajectoryPoint]


@dataclass
class MultiDOFJointTrajectoryPoint(IdlStruct, typename="trajectory_msgs::msg::dds_::MultiDOFJointTrajectoryPoint_"):
    transforms: sequence[Transform] = field(default_factory=list)
    velocities: sequence[Twist] = field(default_factory=list)
    accelerations: sequence[Twist] = field(default_factory=list)
    time_from_start: Duration = field(default_factory=Duration)


@dataclass
class MultiDOFJointTrajectory(IdlStruct, typename="trajectory_msgs::msg::dds_::MultiDOFJointTrajectory_"):
    header: Header
    joint_names: sequence[str]
    points: sequence[MultiDOFJointTrajectoryPoint]


@dataclass
class JointTolerance(IdlStruct, typename="control_msgs::msg::dds_::JointTolerance_"):
    name: str
    position: float64
    velocity: float64
    acceleration: float64


@dataclass
class JointComponentTolerance(IdlStruct, typename="control_msgs::msg::dds_::JointComponentTolerance_"):
    joint_name: str
    component: uint16
    position: float64
    velocity: float64
    acceleration: float64


@dataclass
class FollowJointTrajectoryGoal(IdlStruct, typename="control_msgs::action::dds_::FollowJointTrajectory_Goal_"):
    trajectory: JointTrajectory
    multi_dof_trajectory: MultiDOFJointTrajectory
    path_tolerance: sequence[JointTolerance]
    component_path_tolerance: sequence[JointComponentTolerance]
    goal_tolerance: sequence[JointTolerance]
    component_goal_tolerance: sequence[JointComponentTolerance]
    goal_time_tolerance: Duration


@dataclass
class FollowJointTrajectoryResult(IdlStruct, typename="control_msgs::action::dds_::FollowJointTrajectory_Result_"):
    error_code: int32 = 0
    error_string: str = ""


@dataclass
class FollowJointTrajectoryFeedback(
    IdlStruct, typename="control_msgs::action::dds_::FollowJointTrajectory_Feedback_"
):
    """control_msgs 4.x/5.x."""

    header: Header
    joint_names: sequence[str]
    desired: JointTrajectoryPoint
    actual: JointTrajectoryPoint
    error: JointTrajectoryPoint
    multi_dof_joint_names: sequence[str] = field(default_factory=list)
    multi_dof_desired: MultiDOFJointTrajectoryPoint = field(default_factory=MultiDOFJointTrajectoryPoint)
    multi_dof_actual: MultiDOFJointTrajectoryPoint = field(default_factory=MultiDOFJointTrajectoryPoint)
    multi_dof_error: MultiDOFJointTrajectoryPoint = field(default_factory=MultiDOFJointTrajectoryPoint)


@dataclass
class FollowJointTrajectoryFeedback63(
    IdlStruct, typename="control_msgs::action::dds_::FollowJointTrajectory_Feedback_"
):
    """control_msgs 6.3 and later: `index` after `error`, `multi_dof_index` at the end."""

    header: Header
    joint_names: sequence[str]
    desired: JointTrajectoryPoint
    actual: JointTrajectoryPoint
    error: JointTrajectoryPoint
    index: int32 = 0
    multi_dof_joint_names: sequence[str] = field(default_factory=list)
    multi_dof_desired: MultiDOFJointTrajectoryPoint = field(default_factory=MultiDOFJointTrajectoryPoint)
    multi_dof_actual: MultiDOFJointTrajectoryPoint = field(default_factory=MultiDOFJointTrajectoryPoint)
    multi_dof_error: MultiDOFJointTrajectoryPoint = field(default_factory=MultiDOFJointTrajectoryPoint)
    multi_dof_index: int32 = 0


@dataclass
class UUID(IdlStruct, typename="unique_identifier_msgs::msg::dds_::UUID_"):
    uuid: array[uint8, 16]


@dataclass
class GoalInfo(IdlStruct, typename="action_msgs::msg::dds_::GoalInfo_"):
    goal_id: UUID
    stamp: Time


@dataclass
class GoalStatus(IdlStruct, typename="action_msgs::msg::dds_::GoalStatus_"):
    goal_info: GoalInfo
    status: int8


@dataclass
class GoalStatusArray(IdlStruct, typename="action_msgs::msg::dds_::GoalStatusArray_"):
    status_list: sequence[GoalStatus]


@dataclass
class SendGoalRequest(IdlStruct, typename="control_msgs::action::dds_::FollowJointTrajectory_SendGoal_Request_"):
    client_id: uint64
    sequence_number: int64
    goal_id: UUID
    goal: FollowJointTrajectoryGoal


@dataclass
class SendGoalResponse(IdlStruct, typename="control_msgs::action::dds_::FollowJointTrajectory_SendGoal_Response_"):
    client_id: uint64
    sequence_number: int64
    accepted: bool
    stamp: Time


@dataclass
class GetResultRequest(IdlStruct, typename="control_msgs::action::dds_::FollowJointTrajectory_GetResult_Request_"):
    client_id: uint64
    sequence_number: int64
    goal_id: UUID


@dataclass
class GetResultResponse(
    IdlStruct, typename="control_msgs::action::dds_::FollowJointTrajectory_GetResult_Response_"
):
    client_id: uint64
    sequence_number: int64
    status: int8
    result: FollowJointTrajectoryResult


@dataclass
class CancelGoalRequest(IdlStruct, typename="action_msgs::srv::dds_::CancelGoal_Request_"):
    client_id: uint64
    sequence_number: int64
    goal_info: GoalInfo


@dataclass
class CancelGoalResponse(IdlStruct, typename="action_msgs::srv::dds_::CancelGoal_Response_"):
    client_id: uint64
    sequence_number: int64
    return_code: int8
    goals_canceling: sequence[GoalInfo]


@dataclass
class FeedbackMessage(IdlStruct, typename="control_msgs::action::dds_::FollowJointTrajectory_FeedbackMessage_"):
    goal_id: UUID
    feedback: FollowJointTrajectoryFeedback


@dataclass
class FeedbackMessage63(IdlStruct, typename="control_msgs::action::dds_::FollowJointTrajectory_FeedbackMessage_"):
    goal_id: UUID
    feedback: FollowJointTrajectoryFeedback63


@dataclass
class MultiDOFJointState(IdlStruct, typename="sensor_msgs::msg::dds_::MultiDOFJointState_"):
    header: Header
    joint_names: sequence[str]
    transforms: sequence[Transform]
    twist: sequence[Twist]
    wrench: sequence[Wrench]


@dataclass
class ObjectType(IdlStruct, typename="object_recognition_msgs::msg::dds_::ObjectType_"):
    key: str
    db: str


@dataclass
class SolidPrimitive(IdlStruct, typename="shape_msgs::msg::dds_::SolidPrimitive_"):
    type: uint8
    dimensions: sequence[float64, 3]


@dataclass
class MeshTriangle(IdlStruct, typename="shape_msgs::msg::dds_::MeshTriangle_"):
    vertex_indices: array[uint32, 3]


@dataclass
class Mesh(IdlStruct, typename="shape_msgs::msg::dds_::Mesh_"):
    triangles: sequence[MeshTriangle]
    vertices: sequence[Point]


@dataclass
class Plane(IdlStruct, typename="shape_msgs::msg::dds_::Plane_"):
    coef: array[float64, 4]


@dataclass
class CollisionObject(IdlStruct, typename="moveit_msgs::msg::dds_::CollisionObject_"):
    header: Header
    pose: Pose
    id: str
    type: ObjectType
    primitives: sequence[SolidPrimitive]
    primitive_poses: sequence[Pose]
    meshes: sequence[Mesh]
    mesh_poses: sequence[Pose]
    planes: sequence[Plane]
    plane_poses: sequence[Pose]
    subframe_names: sequence[str]
    subframe_poses: sequence[Pose]
    operation: uint8


@dataclass
class AttachedCollisionObject(IdlStruct, typename="moveit_msgs::msg::dds_::AttachedCollisionObject_"):
    link_name: str
    object: CollisionObject
    touch_links: sequence[str]
    detach_posture: JointTrajectory
    weight: float64


@dataclass
class RobotState(IdlStruct, typename="moveit_msgs::msg::dds_::RobotState_"):
    joint_state: JointState
    multi_dof_joint_state: MultiDOFJointState
    attached_collision_objects: sequence[AttachedCollisionObject]
    is_diff: bool


@dataclass
class RobotTrajectory(IdlStruct, typename="moveit_msgs::msg::dds_::RobotTrajectory_"):
    joint_trajectory: JointTrajectory
    multi_dof_joint_trajectory: MultiDOFJointTrajectory


@dataclass
class DisplayTrajectory(IdlStruct, typename="moveit_msgs::msg::dds_::DisplayTrajectory_"):
    model_id: str
    trajectory: sequence[RobotTrajectory]
    trajectory_start: RobotState
