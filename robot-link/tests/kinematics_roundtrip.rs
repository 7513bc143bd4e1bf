//! FK(IK(pose)) over the table workspace, as a property test.
//!
//! Workspace: flange positions x 0.30–0.65 m, y −0.30–0.30 m, z 0.10–0.45 m in `panda_link0`,
//! gripper pointing down with the tool yawed up to ±45° about the vertical. The farthest corner
//! (0.65, ±0.30, 0.10) is about 0.75 m from the shoulder for the wrist centre, inside the
//! 0.855 m reach with margin.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use robot_link::{PandaKinematics, kinematics::READY_POSE};

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn forward_of_inverse_returns_the_pose_within_a_tenth_of_a_millimetre_and_degree(
        x in 0.30..0.65f64,
        y in -0.30..0.30f64,
        z in 0.10..0.45f64,
        yaw in -0.785..0.785f64,
    ) {
        let kinematics = PandaKinematics::default();
        let orientation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw) * PandaKinematics::gripper_down();
        let target = Isometry3::from_parts(Translation3::new(x, y, z), orientation);
        let joints = kinematics.inverse(&target, &READY_POSE, 0).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let reached = kinematics.forward(&joints);
        let position_error = (reached.translation.vector - target.translation.vector).norm();
        let angle_error = reached.rotation.angle_to(&target.rotation);
        prop_assert!(position_error < 1e-4, "position error {} m", position_error);
        prop_assert!(angle_error.to_degrees() < 0.1, "orientation error {}°", angle_error.to_degrees());
    }
}
