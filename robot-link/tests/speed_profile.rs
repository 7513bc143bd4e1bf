//! A speed-profiled trajectory (0.6 within 10 cm of a glass, 1.0 elsewhere) executed over ROS 2
//! on SimPanda and on the independent controller (`tests/peers/fjt_controller.py`, Cyclone
//! DDS), in real time: the speed profile measured from `/joint_states` (header stamps and
//! positions) matches the planned one within 10 % at every waypoint away from the start and end
//! ramps. Each test runs in a private network namespace; the controller needs `python3` with
//! `cyclonedds`.

mod common;

use std::time::Duration;

use common::{
    DISCOVERY, IndependentController, JointStateRecorder, cyclone_link, link, runtime, sim_panda, table_line,
};
use robot_link::timing::{SPEED_WINDOW_HALF_WIDTH, flange_speeds_at_waypoints, speed_profile_at_waypoints};
use robot_link::{
    JointSamples, JointTrajectory, JointVector, LinkTimeouts, Outcome, PandaKinematics, RobotLink, RobotProfile,
    RosLink, TimeParameterisation, isolation, kinematics::READY_POSE, plan_cartesian_path,
    plan_cartesian_path_with_speeds,
};

/// Where the glass stands on the line (base frame, m), and how near it the arm slows down.
const GLASS: [f64; 2] = [0.45, 0.0];
const NEAR_GLASS: f64 = 0.10;
const SLOW_NEAR_GLASS: f64 = 0.6;
/// Largest relative difference allowed between executed and planned speed at a waypoint.
const TOLERANCE: f64 = 0.10;

/// The line across the table, its default timing (the reference) and its speed-profiled timing,
/// from the joints at the line's start.
struct SpeedPlan {
    path: Vec<[f64; 3]>,
    start: JointVector,
    default: JointTrajectory,
    profiled: JointTrajectory,
}

impl SpeedPlan {
    fn new() -> Self {
        let (kinematics, timing, down) =
            (PandaKinematics::default(), TimeParameterisation::default(), PandaKinematics::gripper_down());
        let path = table_line();
        let start = kinematics.inverse_path(&path[..1], &down, &READY_POSE).expect("the line's start")[0];
        let speeds: Vec<f64> = path
            .iter()
            .map(|p| if (p[0] - GLASS[0]).hypot(p[1] - GLASS[1]) < NEAR_GLASS { SLOW_NEAR_GLASS } else { 1.0 })
            .collect();
        let default = plan_cartesian_path(&kinematics, &timing, &path, &down, &start).expect("reachable");
        let profiled = plan_cartesian_path_with_speeds(&kinematics, &timing, &path, &speeds, &down, &start)
            .expect("reachable")
            .trajectory;
        Self { path, start, default, profiled }
    }

    /// Moves the arm from the ready pose to the line's start, records `/joint_states` while the
    /// profiled line executes, and returns the recording.
    fn execute(&self, link: &RosLink) -> JointSamples {
        let to_start = TimeParameterisation::default().parameterise(&READY_POSE, &[self.start]).expect("timed");
        let recorder = JointStateRecorder::start();
        recorder.wait_for_first(DISCOVERY);
        runtime().block_on(async {
            link.wait_until_idle(DISCOVERY).await.expect("the link finds the controller");
            assert_eq!(link.execute(to_start).outcome().await, Ok(Outcome::Succeeded), "to the line's start");
            link.wait_until_idle(DISCOVERY).await.expect("idle at the line's start");
            assert_eq!(link.execute(self.profiled.clone()).outcome().await, Ok(Outcome::Succeeded), "the line");
            // The last messages, at rest at the goal.
            tokio::time::sleep(Duration::from_millis(300)).await;
        });
        recorder.finish()
    }

    /// Asserts that the executed profile matches the planned one within [`TOLERANCE`] at every
    /// waypoint where the default timing moves at least half its top speed (off the ramps), and
    /// prints the worst and median differences.
    fn assert_executed_as_planned(&self, controller: &str, executed: &JointSamples) {
        let measure = |samples: &JointSamples| {
            speed_profile_at_waypoints(samples, &self.path, &self.default, SPEED_WINDOW_HALF_WIDTH)
        };
        let planned = measure(&JointSamples::of_trajectory(&self.profiled, 0.001));
        let measured = measure(executed);
        let reference = flange_speeds_at_waypoints(
            &JointSamples::of_trajectory(&self.default, 0.001),
            &self.path,
            SPEED_WINDOW_HALF_WIDTH,
        );
        let top = reference.iter().flatten().copied().fold(0.0, f64::max);
        let mut errors: Vec<(usize, f64)> = (0..self.path.len())
            .filter(|&k| reference[k].is_some_and(|speed| speed >= 0.5 * top))
            .map(|k| {
                let (plan, got) = (planned[k].expect("planned"), measured[k].unwrap_or(f64::NAN));
                (k, (got / plan - 1.0).abs())
            })
            .collect();
        assert!(errors.len() >= 25, "{} waypoints off the ramps of {}", errors.len(), self.path.len());
        errors.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (worst, median) = (errors[errors.len() - 1], errors[errors.len() / 2].1);
        let slowest = planned.iter().flatten().copied().fold(f64::INFINITY, f64::min);
        eprintln!(
            "{controller}: {} samples; executed vs planned speed profile at {} waypoints: worst {:.2} % (waypoint {}), median {:.2} %; planned profile down to {slowest:.3}",
            executed.times.len(),
            errors.len(),
            100.0 * worst.1,
            worst.0,
            100.0 * median
        );
        assert!(
            worst.1 <= TOLERANCE,
            "{controller}: waypoint {} off by {:.1} % ({errors:?})",
            worst.0,
            100.0 * worst.1
        );
    }
}

#[test]
fn sim_panda_executes_the_planned_speed_profile_within_ten_percent() {
    let Some(_network) = isolation::private_network() else { return };
    let plan = SpeedPlan::new();
    let _sim = sim_panda(1.0);
    let link = link(LinkTimeouts::default());
    let executed = plan.execute(&link);
    plan.assert_executed_as_planned("SimPanda", &executed);
}

#[test]
fn the_independent_controller_executes_the_planned_speed_profile_within_ten_percent() {
    let Some(_network) = isolation::private_network() else { return };
    let plan = SpeedPlan::new();
    let _controller = IndependentController::start(&[]);
    let link = cyclone_link(RobotProfile::Panda);
    let executed = plan.execute(&link);
    plan.assert_executed_as_planned("independent controller", &executed);
}
