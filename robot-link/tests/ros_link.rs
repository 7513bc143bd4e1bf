//! The ROS 2 link against SimPanda over loopback DDS, each test in its own private network
//! namespace: the happy path and the faults (no server, refused goal, killed server, cancel),
//! each followed by a successful execution to show the link is still usable.

use std::time::{Duration, Instant};

use robot_link::kinematics::READY_POSE;
use robot_link::{
    ExecutionEvent, JointTrajectory, JointVector, LinkError, LinkTimeouts, Outcome, PandaKinematics, RobotLink,
    RosConfig, RosLink, SimPanda, SimPandaConfig, TimeParameterisation, TrajectoryErrorCode, isolation,
    plan_cartesian_path,
};

/// Time for the two participants to discover each other and the first joint state to arrive.
const DISCOVERY: Duration = Duration::from_secs(10);

fn sim_panda(time_scale: f64) -> SimPanda {
    SimPanda::spawn(SimPandaConfig { time_scale, ..SimPandaConfig::default() }).expect("sim panda starts")
}

fn link(timeouts: LinkTimeouts) -> RosLink {
    RosLink::start(RosConfig::default(), timeouts).expect("link starts")
}

fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().expect("runtime")
}

/// A straight line across the table at constant height, 50 waypoints, planned from `start`.
fn line_across_table(start: &JointVector) -> (Vec<[f64; 3]>, JointTrajectory) {
    let path: Vec<[f64; 3]> = (0..50).map(|i| [0.45, -0.25 + 0.5 * i as f64 / 49.0, 0.25]).collect();
    let trajectory = plan_cartesian_path(
        &PandaKinematics::default(),
        &TimeParameterisation::default(),
        &path,
        &PandaKinematics::gripper_down(),
        start,
    )
    .expect("the line is reachable");
    (path, trajectory)
}

/// A short joint move from the ready pose and back, `seconds` long.
fn wave(seconds: f64) -> JointTrajectory {
    let mut out = READY_POSE;
    out[0] += 0.3;
    let timing = TimeParameterisation { speed_scale: 0.1, ..TimeParameterisation::default() };
    let trajectory = timing.parameterise(&READY_POSE, &[out, READY_POSE]).expect("wave");
    let stretch = seconds / trajectory.duration();
    JointTrajectory {
        points: trajectory
            .points
            .iter()
            .map(|p| robot_link::TrajectoryPoint {
                time_from_start: p.time_from_start * stretch,
                positions: p.positions,
                velocities: p.velocities.map(|v| v / stretch),
                accelerations: p.accelerations.map(|a| a / stretch / stretch),
            })
            .collect(),
    }
}

async fn wait_until_connected(link: &RosLink) {
    link.wait_for_joint_state(DISCOVERY).await.expect("joint states arrive from SimPanda");
}

async fn assert_link_still_works(link: &RosLink) {
    let outcome = link.execute(wave(1.0)).outcome().await;
    assert_eq!(outcome, Ok(Outcome::Succeeded), "link no longer usable");
}

#[test]
fn straight_line_through_ik_and_timing_reaches_the_goal_on_sim_panda() {
    let Some(_network) = isolation::private_network() else { return };
    let sim = sim_panda(4.0);
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        wait_until_connected(&link).await;
        let start = link.joint_state().expect("state").positions;
        let (path, trajectory) = line_across_table(&start);
        let mut execution = link.execute(trajectory);
        let mut progress_events = 0;
        let outcome = loop {
            match execution.next_event().await.expect("events until finished") {
                ExecutionEvent::Progress(_) => progress_events += 1,
                ExecutionEvent::Finished(result) => break result,
                ExecutionEvent::Accepted | ExecutionEvent::CancelRequested => {}
            }
        };
        assert_eq!(outcome, Ok(Outcome::Succeeded));
        assert!(progress_events > 0, "no feedback during execution");
        // The arm, as reported on /joint_states, ends at the goal.
        tokio::time::sleep(Duration::from_millis(200)).await;
        let reported = link.joint_state().expect("state").positions;
        let flange = PandaKinematics::default().forward(&reported).translation.vector;
        let goal = path[49];
        let miss = ((flange.x - goal[0]).powi(2) + (flange.y - goal[1]).powi(2) + (flange.z - goal[2]).powi(2)).sqrt();
        assert!(miss < 1e-3, "flange ends {miss} m from the goal");
        assert_eq!(sim.joints(), reported);
    });
}

#[test]
fn missing_action_server_is_reported_within_the_server_timeout() {
    let Some(_network) = isolation::private_network() else { return };
    let timeouts = LinkTimeouts { server: Duration::from_secs(1), ..LinkTimeouts::default() };
    let link = link(timeouts);
    runtime().block_on(async {
        let asked = Instant::now();
        let outcome = link.execute(wave(1.0)).outcome().await;
        let waited = asked.elapsed();
        match outcome {
            Err(error @ LinkError::NoActionServer { .. }) => {
                assert!(error.to_string().contains("panda_arm_controller/follow_joint_trajectory"), "{error}");
            }
            other => panic!("expected NoActionServer, got {other:?}"),
        }
        assert!(waited < Duration::from_millis(1500), "took {waited:?}");
        let _sim = sim_panda(4.0);
        wait_until_connected(&link).await;
        assert_link_still_works(&link).await;
    });
}

#[test]
fn goal_far_from_the_robot_is_refused_with_invalid_goal_and_its_meaning() {
    let Some(_network) = isolation::private_network() else { return };
    let _sim = sim_panda(4.0);
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        wait_until_connected(&link).await;
        let mut elsewhere = READY_POSE;
        elsewhere[3] = -1.0;
        let far = TimeParameterisation::default().parameterise(&elsewhere, &[READY_POSE]).expect("timed");
        let outcome = link.execute(far).outcome().await.expect("an answer");
        let Outcome::Aborted { code, detail } = &outcome else { panic!("expected a refusal, got {outcome:?}") };
        assert_eq!(*code, TrajectoryErrorCode::InvalidGoal);
        assert!(outcome.to_string().contains("-1 (INVALID_GOAL"), "{outcome}");
        assert!(detail.contains("panda_joint4"), "{detail}");
        assert_link_still_works(&link).await;
    });
}

#[test]
fn sim_panda_killed_mid_execution_is_detected_within_one_second() {
    let Some(_network) = isolation::private_network() else { return };
    let sim = sim_panda(1.0);
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        wait_until_connected(&link).await;
        let mut execution = link.execute(wave(5.0));
        loop {
            match execution.next_event().await.expect("events") {
                ExecutionEvent::Progress(_) => break,
                ExecutionEvent::Finished(result) => panic!("finished early: {result:?}"),
                _ => {}
            }
        }
        let killed = Instant::now();
        tokio::task::spawn_blocking(move || sim.kill()).await.expect("kill");
        let outcome = execution.outcome().await;
        let detected_after = killed.elapsed();
        assert!(matches!(outcome, Err(LinkError::ConnectionLost { .. })), "{outcome:?}");
        assert!(detected_after < Duration::from_secs(1), "detected after {detected_after:?}");
        let _restarted = sim_panda(4.0);
        wait_until_connected(&link).await;
        // The restarted SimPanda starts at the ready pose, where `wave` starts.
        assert_link_still_works(&link).await;
    });
}

#[test]
fn operator_cancel_stops_the_robot_and_reports_cancelled() {
    let Some(_network) = isolation::private_network() else { return };
    let sim = sim_panda(1.0);
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        wait_until_connected(&link).await;
        let mut execution = link.execute(wave(4.0));
        loop {
            match execution.next_event().await.expect("events") {
                ExecutionEvent::Progress(progress) if progress.time_from_start > 1.2 => break,
                ExecutionEvent::Finished(result) => panic!("finished early: {result:?}"),
                _ => {}
            }
        }
        execution.canceller().cancel();
        assert_eq!(execution.outcome().await, Ok(Outcome::Cancelled));
        let stopped_at = sim.joints();
        tokio::time::sleep(Duration::from_millis(300)).await;
        assert_eq!(sim.joints(), stopped_at, "the robot kept moving after the cancel");
        assert!((stopped_at[0] - READY_POSE[0]).abs() > 0.01, "the robot never moved");
        // Back to where `wave` starts, then a full run.
        let home = TimeParameterisation::default().parameterise(&stopped_at, &[READY_POSE]).expect("home");
        assert_eq!(link.execute(home).outcome().await, Ok(Outcome::Succeeded));
        assert_link_still_works(&link).await;
    });
}

#[test]
fn localhost_scope_finds_sim_panda_without_loopback_multicast() {
    let Some(_network) = isolation::private_network() else { return };
    // Like this machine's host namespace: loopback without multicast.
    let status = std::process::Command::new("ip").args(["link", "set", "lo", "multicast", "off"]).status();
    assert!(status.is_ok_and(|s| s.success()), "cannot switch loopback multicast off");
    let _sim = sim_panda(4.0);
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        wait_until_connected(&link).await;
        assert_link_still_works(&link).await;
    });
}
