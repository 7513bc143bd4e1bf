//! Franka Panda forward and inverse kinematics.
//!
//! Forward kinematics follows Franka's modified (Craig) Denavit–Hartenberg table; inverse
//! kinematics is damped least squares on the geometric Jacobian, clamped to the joint limits and
//! seeded by the previous waypoint so that a Cartesian path maps to a continuous joint path.

use nalgebra::{Isometry3, Matrix6, Matrix6x1, SMatrix, Translation3, UnitQuaternion, Vector3};

/// Number of arm joints of the Panda.
pub const JOINT_COUNT: usize = 7;

/// One value per arm joint, joint 1 first (radians, rad/s or rad/s² depending on context).
pub type JointVector = [f64; JOINT_COUNT];

/// Lower joint position limits (rad), from Franka's documentation.
pub const JOINT_POSITION_MIN: JointVector = [-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973];
/// Upper joint position limits (rad), from Franka's documentation.
pub const JOINT_POSITION_MAX: JointVector = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973];
/// Joint velocity limits (rad/s).
pub const JOINT_VELOCITY_MAX: JointVector = [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61];
/// MoveIt's conservative joint acceleration limits (rad/s²).
pub const JOINT_ACCELERATION_MAX: JointVector = [3.75, 1.875, 2.5, 3.125, 3.75, 5.0, 5.0];
/// Cartesian translation speed limit of the flange (m/s).
pub const CARTESIAN_SPEED_MAX: f64 = 1.7;

/// The Panda's ready pose: elbow up, flange pointing straight down.
pub const READY_POSE: JointVector = [
    0.0,
    -std::f64::consts::FRAC_PI_4,
    0.0,
    -3.0 * std::f64::consts::FRAC_PI_4,
    0.0,
    std::f64::consts::FRAC_PI_2,
    std::f64::consts::FRAC_PI_4,
];

/// Modified DH rows (a_{i-1}, d_i, alpha_{i-1}) for joints 1..7.
const DH: [(f64, f64, f64); JOINT_COUNT] = [
    (0.0, 0.333, 0.0),
    (0.0, 0.0, -std::f64::consts::FRAC_PI_2),
    (0.0, 0.316, std::f64::consts::FRAC_PI_2),
    (0.0825, 0.0, std::f64::consts::FRAC_PI_2),
    (-0.0825, 0.384, -std::f64::consts::FRAC_PI_2),
    (0.0, 0.0, std::f64::consts::FRAC_PI_2),
    (0.088, 0.0, std::f64::consts::FRAC_PI_2),
];
/// Distance from the joint-7 frame to the flange along its z axis (m).
const FLANGE_OFFSET: f64 = 0.107;

/// Why inverse kinematics failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// The solver did not reach the pose within tolerance (unreachable or at a joint limit).
    #[error(
        "waypoint {index} at ({x:.3}, {y:.3}, {z:.3}) m is not reachable: residual {position_error_mm:.2} mm, {orientation_error_deg:.2}°",
        x = target[0], y = target[1], z = target[2]
    )]
    Unreachable {
        /// Index of the waypoint in the path.
        index: usize,
        /// The requested flange position (m).
        target: [f64; 3],
        /// Remaining position error (mm).
        position_error_mm: f64,
        /// Remaining orientation error (degrees).
        orientation_error_deg: f64,
    },
    /// Two consecutive waypoints need a joint to move further than the jump threshold.
    #[error(
        "joint {joint} jumps {jump:.3} rad between waypoints {} and {index} (threshold {threshold:.3} rad)",
        index - 1
    )]
    JointJump {
        /// Index of the waypoint reached by the jump.
        index: usize,
        /// Joint number, 1-based.
        joint: usize,
        /// Size of the jump (rad).
        jump: f64,
        /// Largest allowed jump (rad).
        threshold: f64,
    },
    /// A coordinate of the input is NaN or infinite.
    #[error("waypoint {index} has a non-finite coordinate: {point:?}")]
    NonFinite {
        /// Index of the waypoint in the path.
        index: usize,
        /// The offending point.
        point: [f64; 3],
    },
}

/// Settings of the damped-least-squares solver.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSettings {
    /// Position tolerance for convergence (m).
    pub position_tolerance: f64,
    /// Orientation tolerance for convergence (rad).
    pub orientation_tolerance: f64,
    /// Damping factor λ of the least-squares step.
    pub damping: f64,
    /// Iteration budget per pose.
    pub max_iterations: usize,
    /// Largest joint change allowed between consecutive path waypoints (rad).
    pub joint_jump_threshold: f64,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self {
            position_tolerance: 1e-6,
            orientation_tolerance: 1e-6,
            damping: 0.02,
            max_iterations: 200,
            joint_jump_threshold: 0.5,
        }
    }
}

/// Panda kinematics: forward kinematics, Jacobian and inverse kinematics of the flange.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PandaKinematics {
    /// Solver settings used by [`PandaKinematics::inverse`] and [`PandaKinematics::inverse_path`].
    pub settings: IkSettings,
}

impl PandaKinematics {
    /// Kinematics with the given solver settings.
    pub fn new(settings: IkSettings) -> Self {
        Self { settings }
    }

    /// The tool orientation "gripper pointing down" (the flange orientation of [`READY_POSE`]).
    pub fn gripper_down() -> UnitQuaternion<f64> {
        Self::frames(&READY_POSE).flange.rotation
    }

    /// Flange pose in the base frame (`panda_link0`) for the given joint positions.
    pub fn forward(&self, joints: &JointVector) -> Isometry3<f64> {
        Self::frames(joints).flange
    }

    /// Geometric Jacobian of the flange (rows: linear x, y, z, then angular x, y, z).
    pub fn jacobian(&self, joints: &JointVector) -> SMatrix<f64, 6, JOINT_COUNT> {
        let frames = Self::frames(joints);
        let tip = frames.flange.translation.vector;
        let mut jacobian = SMatrix::<f64, 6, JOINT_COUNT>::zeros();
        for (column, frame) in frames.joints.iter().enumerate() {
            let axis = frame.rotation * Vector3::z();
            let linear = axis.cross(&(tip - frame.translation.vector));
            jacobian.fixed_view_mut::<3, 1>(0, column).copy_from(&linear);
            jacobian.fixed_view_mut::<3, 1>(3, column).copy_from(&axis);
        }
        jacobian
    }

    /// Translation speed of the flange (m/s) at `joints` moving at `joint_velocities` (rad/s).
    pub fn flange_speed(&self, joints: &JointVector, joint_velocities: &JointVector) -> f64 {
        let rate = nalgebra::SVector::<f64, JOINT_COUNT>::from(*joint_velocities);
        (self.jacobian(joints).fixed_rows::<3>(0) * rate).norm()
    }

    /// Joint positions that put the flange at `target`, starting the search at `seed`.
    ///
    /// `index` only labels the error.
    pub fn inverse(&self, target: &Isometry3<f64>, seed: &JointVector, index: usize) -> Result<JointVector, IkError> {
        let settings = &self.settings;
        let mut joints = clamp_to_limits(seed);
        let mut best = (f64::INFINITY, joints, 0.0, 0.0);
        for _ in 0..settings.max_iterations {
            let current = self.forward(&joints);
            let position_error = target.translation.vector - current.translation.vector;
            let orientation_error = (target.rotation * current.rotation.inverse()).scaled_axis();
            let (position_norm, orientation_norm) = (position_error.norm(), orientation_error.norm());
            let score = position_norm + 0.1 * orientation_norm;
            if score < best.0 {
                best = (score, joints, position_norm, orientation_norm);
            }
            if position_norm < settings.position_tolerance && orientation_norm < settings.orientation_tolerance {
                return Ok(joints);
            }
            let mut error = Matrix6x1::<f64>::zeros();
            error.fixed_view_mut::<3, 1>(0, 0).copy_from(&position_error);
            error.fixed_view_mut::<3, 1>(3, 0).copy_from(&orientation_error);
            let jacobian = self.jacobian(&joints);
            // Damping fades out near the solution so that convergence ends quadratically.
            let damping = settings.damping * (score / 0.01).min(1.0);
            let system: Matrix6<f64> = jacobian * jacobian.transpose() + Matrix6::identity() * damping * damping;
            let Some(solved) = system.cholesky().map(|c| c.solve(&error)) else {
                break;
            };
            let mut step = jacobian.transpose() * solved;
            let largest = step.amax();
            if largest > 0.2 {
                step *= 0.2 / largest;
            }
            for (joint, delta) in joints.iter_mut().zip(step.iter()) {
                *joint += delta;
            }
            joints = clamp_to_limits(&joints);
        }
        let (_, _, position_norm, orientation_norm) = best;
        Err(IkError::Unreachable {
            index,
            target: target.translation.vector.into(),
            position_error_mm: position_norm * 1e3,
            orientation_error_deg: orientation_norm.to_degrees(),
        })
    }

    /// Joint positions for every waypoint of a Cartesian flange path held at `orientation`.
    ///
    /// Each waypoint is seeded by the previous solution (the first by `start`), and a joint that
    /// moves more than the jump threshold between waypoints is an error.
    pub fn inverse_path(
        &self,
        path: &[[f64; 3]],
        orientation: &UnitQuaternion<f64>,
        start: &JointVector,
    ) -> Result<Vec<JointVector>, IkError> {
        let mut solutions: Vec<JointVector> = Vec::with_capacity(path.len());
        for (index, point) in path.iter().enumerate() {
            if point.iter().any(|c| !c.is_finite()) {
                return Err(IkError::NonFinite { index, point: *point });
            }
            let target = Isometry3::from_parts(Translation3::new(point[0], point[1], point[2]), *orientation);
            let solution = match solutions.last() {
                Some(previous) => self.inverse(&target, previous, index)?,
                None => self.first_solution(&target, start)?,
            };
            if let Some(previous) = solutions.last() {
                let (joint, jump) = largest_difference(previous, &solution);
                if jump > self.settings.joint_jump_threshold {
                    return Err(IkError::JointJump {
                        index,
                        joint: joint + 1,
                        jump,
                        threshold: self.settings.joint_jump_threshold,
                    });
                }
            }
            solutions.push(solution);
        }
        Ok(solutions)
    }

    /// The joints for a path's first pose: the solution seeded from [`READY_POSE`], else the
    /// one seeded from the robot's joints. Seeding from the robot alone lets the arm's
    /// redundancy drift from one execution to the next (joint 1 turning further each time, joint
    /// 3 making up for it) until a joint limit is reached; from the ready posture a path starts
    /// in the same posture every time.
    fn first_solution(&self, target: &Isometry3<f64>, start: &JointVector) -> Result<JointVector, IkError> {
        self.inverse(target, &READY_POSE, 0).or_else(|_| self.inverse(target, start, 0))
    }

    fn frames(joints: &JointVector) -> Frames {
        let mut pose = Isometry3::identity();
        let mut frames = [Isometry3::identity(); JOINT_COUNT];
        for (index, ((a, d, alpha), theta)) in DH.iter().zip(joints.iter()).enumerate() {
            pose *= dh_transform(*a, *d, *alpha, *theta);
            frames[index] = pose;
        }
        let flange = pose * Translation3::new(0.0, 0.0, FLANGE_OFFSET);
        Frames { joints: frames, flange }
    }
}

struct Frames {
    joints: [Isometry3<f64>; JOINT_COUNT],
    flange: Isometry3<f64>,
}

/// Modified DH: RotX(alpha) · TransX(a) · RotZ(theta) · TransZ(d).
fn dh_transform(a: f64, d: f64, alpha: f64, theta: f64) -> Isometry3<f64> {
    let rot_x = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha);
    let rot_z = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta);
    Isometry3::from_parts(Translation3::identity(), rot_x)
        * Translation3::new(a, 0.0, 0.0)
        // RotZ(theta) · TransZ(d) equals TransZ(d) · RotZ(theta): both act along the same axis.
        * Isometry3::from_parts(Translation3::new(0.0, 0.0, d), rot_z)
}

/// The joint vector moved inside the position limits.
pub fn clamp_to_limits(joints: &JointVector) -> JointVector {
    std::array::from_fn(|i| joints[i].clamp(JOINT_POSITION_MIN[i], JOINT_POSITION_MAX[i]))
}

/// The joint (0-based) with the largest absolute difference, and that difference.
pub fn largest_difference(a: &JointVector, b: &JointVector) -> (usize, f64) {
    a.iter()
        .zip(b.iter())
        .map(|(x, y)| (x - y).abs())
        .enumerate()
        .fold((0, 0.0), |best, (i, d)| if d > best.1 { (i, d) } else { best })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ready_pose_puts_flange_in_front_of_base_pointing_down() {
        let pose = PandaKinematics::default().forward(&READY_POSE);
        let p = pose.translation.vector;
        // Known value for the Panda ready pose (flange, no hand): about (0.307, 0, 0.590) m.
        assert!((p.x - 0.3069).abs() < 1e-3, "x = {}", p.x);
        assert!(p.y.abs() < 1e-9, "y = {}", p.y);
        assert!((p.z - 0.5903).abs() < 1e-3, "z = {}", p.z);
        let tool_z = pose.rotation * Vector3::z();
        assert!((tool_z - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-9, "tool z = {tool_z:?}");
    }

    #[test]
    fn zero_pose_stacks_links_vertically() {
        let p = PandaKinematics::default().forward(&[0.0; 7]).translation.vector;
        // Joint 4 and 5 offsets cancel in x; joint 7 adds 0.088 m forward; the flange is 0.107 m
        // below joint 7 because joint 6/7 alpha flips the axis.
        assert!((p.x - 0.088).abs() < 1e-9, "x = {}", p.x);
        assert!((p.z - (0.333 + 0.316 + 0.384 - 0.107)).abs() < 1e-9, "z = {}", p.z);
    }

    #[test]
    fn jacobian_matches_finite_differences_of_forward_kinematics() {
        let kinematics = PandaKinematics::default();
        let joints = [0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.6];
        let jacobian = kinematics.jacobian(&joints);
        let h = 1e-7;
        for column in 0..JOINT_COUNT {
            let mut moved = joints;
            moved[column] += h;
            let delta =
                (kinematics.forward(&moved).translation.vector - kinematics.forward(&joints).translation.vector) / h;
            let analytic = jacobian.fixed_view::<3, 1>(0, column);
            assert!((delta - analytic).norm() < 1e-5, "column {column}: {delta:?} vs {analytic:?}");
        }
    }

    #[test]
    fn unreachable_target_reports_position_residual() {
        let kinematics = PandaKinematics::default();
        let target = Isometry3::from_parts(Translation3::new(1.5, 0.0, 0.3), PandaKinematics::gripper_down());
        match kinematics.inverse(&target, &READY_POSE, 4) {
            Err(IkError::Unreachable { index: 4, position_error_mm, .. }) => {
                assert!(position_error_mm > 100.0, "residual {position_error_mm} mm")
            }
            other => panic!("expected Unreachable, got {other:?}"),
        }
    }

    #[test]
    fn non_finite_waypoint_is_an_error() {
        let kinematics = PandaKinematics::default();
        let error = kinematics
            .inverse_path(&[[0.4, 0.0, 0.3], [f64::NAN, 0.0, 0.3]], &PandaKinematics::gripper_down(), &READY_POSE)
            .unwrap_err();
        assert!(matches!(error, IkError::NonFinite { index: 1, .. }), "{error}");
    }

    #[test]
    fn distant_waypoints_trip_the_joint_jump_threshold() {
        let kinematics = PandaKinematics::new(IkSettings { joint_jump_threshold: 0.2, ..IkSettings::default() });
        let error = kinematics
            .inverse_path(&[[0.4, -0.3, 0.3], [0.4, 0.3, 0.3]], &PandaKinematics::gripper_down(), &READY_POSE)
            .unwrap_err();
        assert!(matches!(error, IkError::JointJump { index: 1, .. }), "{error}");
    }
}
