//! The safety envelope: one check that names every reason not to send a proposal.
//!
//! The console converts its scene into the plain geometry here ([`Workspace`], [`Obstacle`]),
//! plans with [`plan_cartesian_path`] (or [`plan_cartesian_path_with_speeds`]), and calls
//! [`SafetyEnvelope::check`] before asking the operator for confirmation and again right before
//! sending, with the robot's latest joint state.

use nalgebra::UnitQuaternion;

use crate::kinematics::{
    CARTESIAN_SPEED_MAX, IkError, JOINT_ACCELERATION_MAX, JOINT_COUNT, JOINT_POSITION_MAX, JOINT_POSITION_MIN,
    JOINT_VELOCITY_MAX, JointVector, PandaKinematics,
};
use crate::link::NotReady;
use crate::timing::{JointTrajectory, SpeedProfiledTrajectory, TimeParameterisation, TimingError, check_speed_profile};

/// The allowed region for the flange: a table rectangle in the base frame plus a height band.
#[derive(Debug, Clone, PartialEq)]
pub struct Workspace {
    /// Table extent along x (m), `[min, max]`.
    pub x: [f64; 2],
    /// Table extent along y (m), `[min, max]`.
    pub y: [f64; 2],
    /// Allowed flange height (m), `[min, max]`.
    pub z: [f64; 2],
}

/// An object to keep clear of: a vertical cylinder standing on the table, with a name.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Name shown in violations (e.g. the scene label).
    pub name: String,
    /// Centre of the cylinder's axis in the base frame's x-y plane (m).
    pub centre: [f64; 2],
    /// Radius (m).
    pub radius: f64,
    /// Height of the cylinder's top above the base frame (m): a tool above the top plus the
    /// clearance margin passes over it.
    pub top: f64,
}

/// Limits and tolerances of the envelope.
#[derive(Debug, Clone, PartialEq)]
pub struct SafetyEnvelope {
    /// Where the flange may go.
    pub workspace: Workspace,
    /// Extra distance to keep beyond each obstacle's radius (m).
    pub clearance_margin: f64,
    /// How far the path's start and goal may lie from the expected ones (m).
    pub endpoint_tolerance: f64,
    /// How far (rad, any joint) the robot may be from the trajectory's first point.
    pub stale_tolerance: f64,
}

impl SafetyEnvelope {
    /// An envelope keeping `clearance_margin` metres beyond every obstacle's radius, with 5 mm
    /// endpoint tolerance and 0.01 rad staleness. The margin comes from the caller (the console
    /// passes the scene's `reshaper::scene::CLEARANCE_MARGIN_M`, which the reshaper's refinement
    /// also keeps), so the envelope and the proposals agree on one number.
    pub fn new(workspace: Workspace, clearance_margin: f64) -> Self {
        Self { workspace, clearance_margin, endpoint_tolerance: 0.005, stale_tolerance: 0.01 }
    }
}

/// Why a Cartesian path could not be turned into a joint trajectory.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// Inverse kinematics failed.
    #[error(transparent)]
    Ik(#[from] IkError),
    /// Time parameterisation failed.
    #[error(transparent)]
    Timing(#[from] TimingError),
}

/// IK for every waypoint (tool held at `orientation`), then time parameterisation from `start`.
pub fn plan_cartesian_path(
    kinematics: &PandaKinematics,
    timing: &TimeParameterisation,
    path: &[[f64; 3]],
    orientation: &UnitQuaternion<f64>,
    start: &JointVector,
) -> Result<JointTrajectory, PlanError> {
    let joints = kinematics.inverse_path(path, orientation, start)?;
    Ok(timing.parameterise(start, &joints)?)
}

/// [`plan_cartesian_path`] with a speed profile: one factor per waypoint of `path`, timed by
/// [`TimeParameterisation::parameterise_with_speeds`]. The factors are checked before IK runs.
pub fn plan_cartesian_path_with_speeds(
    kinematics: &PandaKinematics,
    timing: &TimeParameterisation,
    path: &[[f64; 3]],
    speeds: &[f64],
    orientation: &UnitQuaternion<f64>,
    start: &JointVector,
) -> Result<SpeedProfiledTrajectory, PlanError> {
    check_speed_profile(speeds, path.len())?;
    let joints = kinematics.inverse_path(path, orientation, start)?;
    Ok(timing.parameterise_with_speeds(start, &joints, speeds)?)
}

/// Everything the envelope judges about one proposal.
#[derive(Debug, Clone)]
pub struct ProposalToCheck<'a> {
    /// The proposed Cartesian flange path (m).
    pub path: &'a [[f64; 3]],
    /// Where the path must start (the original path's start).
    pub expected_start: [f64; 3],
    /// Where the path must end (the original path's goal).
    pub expected_goal: [f64; 3],
    /// Objects to keep clear of.
    pub obstacles: &'a [Obstacle],
    /// The planned trajectory, or why planning failed.
    pub plan: &'a Result<JointTrajectory, PlanError>,
    /// The robot's latest joint positions, if known.
    pub robot_joints: Option<&'a JointVector>,
}

/// One reason the proposal must not be sent.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Violation {
    /// The path has no waypoints.
    #[error("the path has no waypoints")]
    EmptyPath,
    /// Waypoints leave the table rectangle.
    #[error(
        "{count} waypoint(s) leave the table area, first #{first_index} at ({:.3}, {:.3}) m; table x {:.2}..{:.2}, y {:.2}..{:.2} m",
        point[0], point[1], area.x[0], area.x[1], area.y[0], area.y[1]
    )]
    OutsideTableArea {
        /// How many waypoints are outside.
        count: usize,
        /// Index of the first one.
        first_index: usize,
        /// The first one (m).
        point: [f64; 3],
        /// The allowed area.
        area: Workspace,
    },
    /// Waypoints leave the height band.
    #[error(
        "{count} waypoint(s) leave the height band, first #{first_index} at z = {z:.3} m; allowed {min:.3}..{max:.3} m"
    )]
    OutsideHeightBand {
        /// How many waypoints are outside.
        count: usize,
        /// Index of the first one.
        first_index: usize,
        /// Its height (m).
        z: f64,
        /// Lowest allowed height (m).
        min: f64,
        /// Highest allowed height (m).
        max: f64,
    },
    /// The path comes closer to an object than its radius plus the margin.
    #[error(
        "path passes {distance:.3} m from the centre of '{object}' near waypoint #{closest_index}; needs at least {required:.3} m"
    )]
    TooCloseToObject {
        /// The object's name.
        object: String,
        /// Smallest distance from the path to the object's centre (m).
        distance: f64,
        /// Radius plus margin (m).
        required: f64,
        /// The waypoint nearest to the closest approach.
        closest_index: usize,
    },
    /// The path no longer starts where the original started.
    #[error("start moved by {distance:.3} m (tolerance {tolerance:.3} m)")]
    StartMoved {
        /// Distance between expected and actual start (m).
        distance: f64,
        /// Allowed distance (m).
        tolerance: f64,
    },
    /// The path no longer ends where the original ended.
    #[error("goal moved by {distance:.3} m (tolerance {tolerance:.3} m)")]
    GoalMoved {
        /// Distance between expected and actual goal (m).
        distance: f64,
        /// Allowed distance (m).
        tolerance: f64,
    },
    /// Inverse kinematics or timing failed (the path leaves the reachable set).
    #[error("no joint trajectory: {0}")]
    PlanningFailed(PlanError),
    /// A trajectory point is outside a joint's position limits.
    #[error("joint {joint} reaches {value:.3} rad at t = {time:.2} s, limits {min:.3}..{max:.3} rad")]
    JointLimit {
        /// Joint number, 1-based.
        joint: usize,
        /// The position (rad).
        value: f64,
        /// Lower limit (rad).
        min: f64,
        /// Upper limit (rad).
        max: f64,
        /// When (s).
        time: f64,
    },
    /// A joint moves faster than its limit.
    #[error("joint {joint} moves at {velocity:.3} rad/s at t = {time:.2} s, limit {limit:.3} rad/s")]
    VelocityLimit {
        /// Joint number, 1-based.
        joint: usize,
        /// Velocity (rad/s).
        velocity: f64,
        /// Limit (rad/s).
        limit: f64,
        /// When (s).
        time: f64,
    },
    /// A joint accelerates harder than its limit.
    #[error("joint {joint} accelerates at {acceleration:.3} rad/s² at t = {time:.2} s, limit {limit:.3} rad/s²")]
    AccelerationLimit {
        /// Joint number, 1-based.
        joint: usize,
        /// Acceleration (rad/s²).
        acceleration: f64,
        /// Limit (rad/s²).
        limit: f64,
        /// When (s).
        time: f64,
    },
    /// The flange moves faster than the Cartesian limit.
    #[error("flange moves at {speed:.3} m/s at t = {time:.2} s, limit {limit:.3} m/s")]
    CartesianSpeedLimit {
        /// Speed (m/s).
        speed: f64,
        /// Limit (m/s).
        limit: f64,
        /// When (s).
        time: f64,
    },
    /// The trajectory does not start at rest.
    #[error("trajectory does not start at rest: joint {joint} velocity {velocity:.3} rad/s")]
    StartNotAtRest {
        /// Joint number, 1-based.
        joint: usize,
        /// Velocity (rad/s).
        velocity: f64,
    },
    /// The robot is not where the trajectory starts: the preview is stale, re-plan.
    #[error(
        "robot moved since planning: joint {joint} is at {actual:.3} rad, the trajectory starts at {planned:.3} rad (tolerance {tolerance:.3} rad); re-plan"
    )]
    RobotMoved {
        /// Joint number, 1-based.
        joint: usize,
        /// Where the trajectory starts (rad).
        planned: f64,
        /// Where the robot is (rad).
        actual: f64,
        /// Allowed difference (rad).
        tolerance: f64,
    },
    /// No joint state has been received, so staleness cannot be judged.
    #[error("the robot's joint state is unknown; cannot confirm the trajectory starts where the robot is")]
    RobotStateUnknown,
    /// The robot link refused to send: not Idle, or the robot not at rest where the plan starts.
    #[error("not sent: {0}")]
    LinkNotReady(NotReady),
}

impl SafetyEnvelope {
    /// Every violation of the proposal, empty when it may be sent.
    pub fn check(&self, proposal: &ProposalToCheck<'_>) -> Vec<Violation> {
        let mut violations = Vec::new();
        let path = proposal.path;
        let (Some(first), Some(last)) = (path.first(), path.last()) else {
            violations.push(Violation::EmptyPath);
            return violations;
        };
        self.check_workspace(path, &mut violations);
        self.check_obstacles(path, proposal.obstacles, &mut violations);
        let start_offset = distance3(first, &proposal.expected_start);
        if start_offset > self.endpoint_tolerance {
            violations.push(Violation::StartMoved { distance: start_offset, tolerance: self.endpoint_tolerance });
        }
        let goal_offset = distance3(last, &proposal.expected_goal);
        if goal_offset > self.endpoint_tolerance {
            violations.push(Violation::GoalMoved { distance: goal_offset, tolerance: self.endpoint_tolerance });
        }
        match proposal.plan {
            Err(error) => violations.push(Violation::PlanningFailed(error.clone())),
            Ok(trajectory) => {
                check_trajectory_limits(trajectory, &mut violations);
                self.check_staleness(trajectory, proposal.robot_joints, &mut violations);
            }
        }
        violations
    }

    fn check_workspace(&self, path: &[[f64; 3]], violations: &mut Vec<Violation>) {
        let area = &self.workspace;
        let inside = |value: f64, range: [f64; 2]| value >= range[0] && value <= range[1];
        let off_table: Vec<usize> =
            (0..path.len()).filter(|&i| !(inside(path[i][0], area.x) && inside(path[i][1], area.y))).collect();
        if let Some(&first_index) = off_table.first() {
            violations.push(Violation::OutsideTableArea {
                count: off_table.len(),
                first_index,
                point: path[first_index],
                area: area.clone(),
            });
        }
        let off_band: Vec<usize> = (0..path.len()).filter(|&i| !inside(path[i][2], area.z)).collect();
        if let Some(&first_index) = off_band.first() {
            violations.push(Violation::OutsideHeightBand {
                count: off_band.len(),
                first_index,
                z: path[first_index][2],
                min: area.z[0],
                max: area.z[1],
            });
        }
    }

    fn check_obstacles(&self, path: &[[f64; 3]], obstacles: &[Obstacle], violations: &mut Vec<Violation>) {
        for obstacle in obstacles {
            let required = obstacle.radius + self.clearance_margin;
            let (distance, closest_index) =
                closest_approach(path, &obstacle.centre, obstacle.top + self.clearance_margin);
            if distance < required {
                violations.push(Violation::TooCloseToObject {
                    object: obstacle.name.clone(),
                    distance,
                    required,
                    closest_index,
                });
            }
        }
    }

    fn check_staleness(
        &self,
        trajectory: &JointTrajectory,
        robot_joints: Option<&JointVector>,
        violations: &mut Vec<Violation>,
    ) {
        let Some(first) = trajectory.points.first() else { return };
        let Some(robot) = robot_joints else {
            violations.push(Violation::RobotStateUnknown);
            return;
        };
        if let Some(joint) = (0..JOINT_COUNT)
            .max_by(|&a, &b| (first.positions[a] - robot[a]).abs().total_cmp(&(first.positions[b] - robot[b]).abs()))
            .filter(|&j| (first.positions[j] - robot[j]).abs() > self.stale_tolerance)
        {
            violations.push(Violation::RobotMoved {
                joint: joint + 1,
                planned: first.positions[joint],
                actual: robot[joint],
                tolerance: self.stale_tolerance,
            });
        }
    }
}

/// Joint, velocity, acceleration and Cartesian limits, reported once per joint and kind at the
/// worst point.
fn check_trajectory_limits(trajectory: &JointTrajectory, violations: &mut Vec<Violation>) {
    let kinematics = PandaKinematics::default();
    if let Some(first) = trajectory.points.first()
        && let Some(joint) = (0..JOINT_COUNT).find(|&j| first.velocities[j].abs() > 1e-9)
    {
        violations.push(Violation::StartNotAtRest { joint: joint + 1, velocity: first.velocities[joint] });
    }
    // Small tolerance so rounding at a limit used to 100 % does not count as a breach.
    let slack = 1.0 + 1e-9;
    for j in 0..JOINT_COUNT {
        let worst = |value: &dyn Fn(&crate::timing::TrajectoryPoint) -> f64| {
            trajectory
                .points
                .iter()
                .map(|p| (value(p), p.time_from_start))
                .max_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
        };
        if let Some(point) = trajectory
            .points
            .iter()
            .find(|p| p.positions[j] < JOINT_POSITION_MIN[j] || p.positions[j] > JOINT_POSITION_MAX[j])
        {
            violations.push(Violation::JointLimit {
                joint: j + 1,
                value: point.positions[j],
                min: JOINT_POSITION_MIN[j],
                max: JOINT_POSITION_MAX[j],
                time: point.time_from_start,
            });
        }
        if let Some((velocity, time)) = worst(&|p| p.velocities[j])
            && velocity.abs() > JOINT_VELOCITY_MAX[j] * slack
        {
            violations.push(Violation::VelocityLimit { joint: j + 1, velocity, limit: JOINT_VELOCITY_MAX[j], time });
        }
        if let Some((acceleration, time)) = worst(&|p| p.accelerations[j])
            && acceleration.abs() > JOINT_ACCELERATION_MAX[j] * slack
        {
            violations.push(Violation::AccelerationLimit {
                joint: j + 1,
                acceleration,
                limit: JOINT_ACCELERATION_MAX[j],
                time,
            });
        }
    }
    let fastest = trajectory
        .points
        .iter()
        .map(|p| (kinematics.flange_speed(&p.positions, &p.velocities), p.time_from_start))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((speed, time)) = fastest
        && speed > CARTESIAN_SPEED_MAX * slack
    {
        violations.push(Violation::CartesianSpeedLimit { speed, limit: CARTESIAN_SPEED_MAX, time });
    }
}

fn distance3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Smallest distance from the polyline to `centre`, and the waypoint nearest that approach.
/// The smallest planar distance from the path to the axis at `centre`, counting only the parts
/// of the path below `ceiling`, and the waypoint nearest to it.
fn closest_approach(path: &[[f64; 3]], centre: &[f64; 2], ceiling: f64) -> (f64, usize) {
    let planar = |p: &[f64; 3]| (p[0] - centre[0]).hypot(p[1] - centre[1]);
    let below = |p: &[f64; 3]| p[2] <= ceiling;
    let mut best = (if below(&path[0]) { planar(&path[0]) } else { f64::INFINITY }, 0);
    for (i, pair) in path.windows(2).enumerate() {
        let (a, b) = (pair[0], pair[1]);
        let ab = [b[0] - a[0], b[1] - a[1]];
        let ac = [centre[0] - a[0], centre[1] - a[1]];
        let length_sq = ab[0] * ab[0] + ab[1] * ab[1];
        let t = if length_sq > 0.0 { ((ab[0] * ac[0] + ab[1] * ac[1]) / length_sq).clamp(0.0, 1.0) } else { 0.0 };
        let closest = [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * (b[2] - a[2])];
        let distance = planar(&closest);
        if below(&closest) && distance < best.0 {
            best = (distance, if t < 0.5 { i } else { i + 1 });
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::READY_POSE;
    use crate::timing::TrajectoryPoint;

    fn envelope() -> SafetyEnvelope {
        SafetyEnvelope::new(Workspace { x: [0.25, 0.7], y: [-0.4, 0.4], z: [0.05, 0.5] }, 0.02)
    }

    fn line(from: [f64; 3], to: [f64; 3], count: usize) -> Vec<[f64; 3]> {
        (0..count)
            .map(|i| {
                let f = i as f64 / (count - 1) as f64;
                std::array::from_fn(|k| from[k] + f * (to[k] - from[k]))
            })
            .collect()
    }

    /// The joints with the flange at the path's first waypoint, gripper down.
    fn start_of(path: &[[f64; 3]]) -> JointVector {
        let first = nalgebra::Translation3::new(path[0][0], path[0][1], path[0][2]);
        let pose = nalgebra::Isometry3::from_parts(first, PandaKinematics::gripper_down());
        PandaKinematics::default().inverse(&pose, &READY_POSE, 0).unwrap()
    }

    fn plan(path: &[[f64; 3]]) -> Result<JointTrajectory, PlanError> {
        let (kinematics, timing, down) =
            (PandaKinematics::default(), TimeParameterisation::default(), PandaKinematics::gripper_down());
        plan_cartesian_path(&kinematics, &timing, path, &down, &start_of(path))
    }

    fn plan_with_speeds(path: &[[f64; 3]], speeds: &[f64]) -> Result<JointTrajectory, PlanError> {
        let (kinematics, timing, down) =
            (PandaKinematics::default(), TimeParameterisation::default(), PandaKinematics::gripper_down());
        plan_cartesian_path_with_speeds(&kinematics, &timing, path, speeds, &down, &start_of(path))
            .map(|profiled| profiled.trajectory)
    }

    /// Only the trajectory's violations of `envelope()`, with the robot where it starts.
    fn check_plan(path: &[[f64; 3]], plan: &Result<JointTrajectory, PlanError>) -> Vec<Violation> {
        let robot = plan.as_ref().map_or(READY_POSE, |trajectory| trajectory.points[0].positions);
        envelope().check(&ProposalToCheck {
            path,
            expected_start: path[0],
            expected_goal: path[path.len() - 1],
            obstacles: &[],
            plan,
            robot_joints: Some(&robot),
        })
    }

    #[test]
    fn straight_line_across_the_table_has_no_violation() {
        let path = line([0.45, -0.25, 0.25], [0.45, 0.25, 0.25], 50);
        let plan = plan(&path);
        let robot = plan.as_ref().unwrap().points[0].positions;
        let violations = envelope().check(&ProposalToCheck {
            path: &path,
            expected_start: path[0],
            expected_goal: path[49],
            obstacles: &[Obstacle { name: "cup".into(), centre: [0.6, 0.0], radius: 0.05, top: 0.1 }],
            plan: &plan,
            robot_joints: Some(&robot),
        });
        assert_eq!(violations, vec![]);
    }

    #[test]
    fn a_path_above_a_low_object_passes_over_it_but_not_beside_a_tall_one() {
        let path = line([0.45, -0.25, 0.25], [0.45, 0.25, 0.25], 50);
        let plan = plan(&path);
        let robot = plan.as_ref().unwrap().points[0].positions;
        let check = |top: f64| {
            envelope().check(&ProposalToCheck {
                path: &path,
                expected_start: path[0],
                expected_goal: path[49],
                obstacles: &[Obstacle { name: "phone".into(), centre: [0.46, 0.0], radius: 0.05, top }],
                plan: &plan,
                robot_joints: Some(&robot),
            })
        };
        assert_eq!(check(0.01), vec![]);
        assert!(matches!(check(0.3).as_slice(), [Violation::TooCloseToObject { closest_index: 24 | 25, .. }]));
    }

    #[test]
    fn every_violation_is_reported_at_once() {
        let path = line([0.45, -0.25, 0.25], [0.8, 0.5, 0.6], 20);
        let plan = plan(&path);
        let mut robot = READY_POSE;
        robot[0] += 1.0;
        let violations = envelope().check(&ProposalToCheck {
            path: &path,
            expected_start: [0.45, -0.30, 0.25],
            expected_goal: [0.45, 0.25, 0.25],
            obstacles: &[Obstacle { name: "bottle".into(), centre: [0.6, 0.1], radius: 0.05, top: 0.4 }],
            plan: &plan,
            robot_joints: Some(&robot),
        });
        let kinds: Vec<&str> = violations
            .iter()
            .map(|v| match v {
                Violation::OutsideTableArea { .. } => "table",
                Violation::OutsideHeightBand { .. } => "height",
                Violation::TooCloseToObject { .. } => "object",
                Violation::StartMoved { .. } => "start",
                Violation::GoalMoved { .. } => "goal",
                Violation::RobotMoved { .. } | Violation::PlanningFailed(_) => "robot-or-plan",
                _ => "other",
            })
            .collect();
        for kind in ["table", "height", "object", "start", "goal", "robot-or-plan"] {
            assert!(kinds.contains(&kind), "missing {kind} in {violations:#?}");
        }
    }

    #[test]
    fn trajectory_over_limits_names_joint_and_numbers() {
        let point = |t: f64, v: f64| TrajectoryPoint {
            time_from_start: t,
            positions: READY_POSE,
            velocities: [v, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            accelerations: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 9.0],
        };
        let plan = Ok(JointTrajectory { points: vec![point(0.0, 0.0), point(0.1, 3.0)] });
        let path = [[0.3, 0.0, 0.3]];
        let violations = envelope().check(&ProposalToCheck {
            path: &path,
            expected_start: path[0],
            expected_goal: path[0],
            obstacles: &[],
            plan: &plan,
            robot_joints: None,
        });
        assert!(violations.contains(&Violation::VelocityLimit { joint: 1, velocity: 3.0, limit: 2.175, time: 0.1 }));
        assert!(violations.iter().any(|v| matches!(
            v,
            Violation::AccelerationLimit { joint: 7, acceleration, limit, .. } if *acceleration == 9.0 && *limit == 5.0
        )));
        assert!(violations.contains(&Violation::RobotStateUnknown));
    }

    #[test]
    fn a_speed_profiled_plan_passes_and_the_same_plan_run_twice_as_fast_is_refused() {
        let path = line([0.45, -0.25, 0.25], [0.45, 0.25, 0.25], 50);
        // Slower within 10 cm of a glass at y = 0, faster elsewhere.
        let speeds: Vec<f64> = path.iter().map(|p| if p[1].abs() < 0.1 { 0.6 } else { 1.3 }).collect();
        let planned = plan_with_speeds(&path, &speeds);
        assert_eq!(check_plan(&path, &planned), vec![]);
        let mut hurried = planned.clone().unwrap();
        for point in &mut hurried.points {
            point.time_from_start /= 2.0;
            point.velocities = point.velocities.map(|v| 2.0 * v);
            point.accelerations = point.accelerations.map(|a| 4.0 * a);
        }
        let violations = check_plan(&path, &Ok(hurried));
        assert!(
            violations
                .iter()
                .any(|v| matches!(v, Violation::VelocityLimit { .. } | Violation::AccelerationLimit { .. })),
            "{violations:#?}"
        );
        let miscounted = plan_with_speeds(&path, &speeds[1..]);
        assert!(matches!(
            check_plan(&path, &miscounted).as_slice(),
            [Violation::PlanningFailed(PlanError::Timing(TimingError::SpeedCountMismatch {
                factors: 49,
                waypoints: 50
            }))]
        ));
    }

    #[test]
    fn unreachable_path_is_a_planning_violation() {
        let path = line([0.45, 0.0, 0.25], [1.2, 0.0, 0.25], 10);
        let plan = plan(&path);
        assert!(matches!(plan, Err(PlanError::Ik(_))), "{plan:?}");
        let violations = envelope().check(&ProposalToCheck {
            path: &path,
            expected_start: path[0],
            expected_goal: path[9],
            obstacles: &[],
            plan: &plan,
            robot_joints: Some(&READY_POSE),
        });
        assert!(violations.iter().any(|v| matches!(v, Violation::PlanningFailed(PlanError::Ik(_)))));
    }
}
