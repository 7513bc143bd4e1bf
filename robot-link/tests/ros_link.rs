//! The ROS 2 link against SimPanda over loopback DDS, each test in its own private network
//! namespace: the happy path, the operator's cancel, and what the link refuses to send. The
//! faults (a dead, frozen, restarted or missing controller, a result that never comes) are in
//! `link_faults.rs`.

mod common;

use std::time::{Duration, Instant};

use common::{DISCOVERY, home_from, line_across_table, link, runtime, sim_panda, sim_panda_in, wave};
use robot_link::kinematics::READY_POSE;
use robot_link::{
    ExecutionEvent, GoalActivity, HandPush, LinkError, LinkPhase, LinkTimeouts, NotReady, Outcome, PandaKinematics,
    RobotLink, RosConfig, RosLink, SimPanda, SimPandaConfig, TimeParameterisation, TrajectoryErrorCode, isolation,
};

async fn assert_link_still_works(link: &RosLink) {
    link.wait_until_idle(DISCOVERY).await.expect("the link is idle again");
    let outcome = link.execute(wave(1.0)).outcome().await;
    assert_eq!(outcome, Ok(Outcome::Succeeded), "link no longer usable");
}

#[test]
fn straight_line_through_ik_and_timing_reaches_the_goal_on_sim_panda() {
    let Some(_network) = isolation::private_network() else { return };
    let sim = sim_panda(4.0);
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the link finds SimPanda");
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
        assert!(matches!(link.phase(), LinkPhase::Idle { .. }), "idle once the outcome is out: {:?}", link.phase());
        // The arm, as reported on /joint_states, ends at the goal, at rest.
        let reported = link.joint_state().expect("state");
        assert!(reported.velocities.iter().all(|v| v.abs() <= robot_link::REST_VELOCITY), "{reported:?}");
        let flange = PandaKinematics::default().forward(&reported.positions).translation.vector;
        let goal = path[49];
        let miss = ((flange.x - goal[0]).powi(2) + (flange.y - goal[1]).powi(2) + (flange.z - goal[2]).powi(2)).sqrt();
        assert!(miss < 1e-3, "flange ends {miss} m from the goal");
        assert_eq!(sim.joints(), reported.positions);
    });
}

#[test]
fn a_trajectory_that_starts_away_from_the_robot_is_not_sent_naming_the_joint() {
    let Some(_network) = isolation::private_network() else { return };
    let sim = sim_panda(4.0);
    let mut goals = sim.goal_events();
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the link finds SimPanda");
        let mut elsewhere = READY_POSE;
        elsewhere[3] = -1.0;
        let far = TimeParameterisation::default().parameterise(&elsewhere, &[READY_POSE]).expect("timed");
        let outcome = link.execute(far).outcome().await;
        let Err(LinkError::NotReady(refusal @ NotReady::NotAtStart { joint: 4, .. })) = &outcome else {
            panic!("expected a refusal naming joint 4, got {outcome:?}")
        };
        assert!(refusal.to_string().contains("joint 4 is at -2.356 rad"), "{refusal}");
        assert!(goals.try_recv().is_err(), "the controller got a goal");
        assert_link_still_works(&link).await;
    });
}

#[test]
fn goal_beyond_a_joint_limit_is_refused_by_the_controller_with_invalid_goal_and_its_meaning() {
    let Some(_network) = isolation::private_network() else { return };
    let _sim = sim_panda(4.0);
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the link finds SimPanda");
        let mut beyond = READY_POSE;
        beyond[3] = -0.01;
        let over = TimeParameterisation::default().parameterise(&READY_POSE, &[beyond]).expect("timed");
        let outcome = link.execute(over).outcome().await.expect("an answer");
        let Outcome::Aborted { code, detail } = &outcome else { panic!("expected a refusal, got {outcome:?}") };
        assert_eq!(*code, TrajectoryErrorCode::InvalidGoal);
        assert!(outcome.to_string().contains("-1 (INVALID_GOAL"), "{outcome}");
        assert!(detail.contains("panda_joint4"), "{detail}");
        assert_link_still_works(&link).await;
    });
}

#[test]
fn a_robot_still_moving_after_the_settle_time_is_not_sent_to_naming_the_joint() {
    let Some(_network) = isolation::private_network() else { return };
    // A hand pushing the arm slowly across the table keeps it moving for seconds.
    let sim = SimPanda::spawn(SimPandaConfig { hand_speed: 0.05, ..SimPandaConfig::default() }).expect("sim");
    let mut goals = sim.goal_events();
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the link finds SimPanda");
        sim.hand().push(HandPush::To([0.42, -0.42, 0.20])).expect("the hand pushes");
        tokio::time::sleep(Duration::from_millis(300)).await;
        let here = link.joint_state().expect("joint state").positions;
        let asked = Instant::now();
        let outcome = link.execute(home_from(&here)).outcome().await;
        assert!(matches!(outcome, Err(LinkError::NotReady(NotReady::Moving { .. }))), "{outcome:?}");
        assert!(asked.elapsed() >= LinkTimeouts::default().settle, "refused before the settle time");
        assert!(outcome.unwrap_err().to_string().contains("the robot is still moving: joint"));
        assert!(goals.try_recv().is_err(), "the controller got a goal");
    });
}

#[test]
fn a_second_trajectory_while_one_executes_is_refused_and_the_first_goes_on() {
    let Some(_network) = isolation::private_network() else { return };
    let _sim = sim_panda(2.0);
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the link finds SimPanda");
        let first = link.execute(wave(2.0));
        let second = link.execute(wave(2.0)).outcome().await;
        assert_eq!(second, Err(LinkError::NotReady(NotReady::Busy("executing a trajectory"))));
        assert_eq!(first.outcome().await, Ok(Outcome::Succeeded));
    });
}

#[test]
fn operator_cancel_stops_the_robot_and_reports_cancelled() {
    let Some(_network) = isolation::private_network() else { return };
    let sim = sim_panda(1.0);
    let mut goals = sim.goal_events();
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the link finds SimPanda");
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
        // The controller had stopped before the outcome came out.
        let activity: Vec<GoalActivity> = std::iter::from_fn(|| goals.try_recv().ok()).map(|e| e.activity).collect();
        assert!(matches!(activity[..], [GoalActivity::Executing { .. }, GoalActivity::Cancelled]), "{activity:?}");
        let stopped_at = sim.joints();
        tokio::time::sleep(Duration::from_millis(300)).await;
        assert_eq!(sim.joints(), stopped_at, "the robot kept moving after the cancel");
        assert!((stopped_at[0] - READY_POSE[0]).abs() > 0.01, "the robot never moved");
        // Back to where `wave` starts, then a full run.
        assert_eq!(link.execute(home_from(&stopped_at)).outcome().await, Ok(Outcome::Succeeded));
        assert_link_still_works(&link).await;
    });
}

#[test]
fn two_links_in_their_own_namespaces_each_drive_their_own_sim_panda() {
    let Some(_network) = isolation::private_network() else { return };
    let (sim_a, sim_b) = (sim_panda_in("/session_a", 4.0), sim_panda_in("/session_b", 4.0));
    let start = |namespace: &str| {
        let config = RosConfig { namespace: namespace.into(), ..RosConfig::default() };
        RosLink::start(config, LinkTimeouts::default()).expect("link starts")
    };
    let (link_a, link_b) = (start("/session_a"), start("/session_b"));
    runtime().block_on(async {
        link_a.wait_until_idle(DISCOVERY).await.expect("link a finds its SimPanda");
        link_b.wait_until_idle(DISCOVERY).await.expect("link b finds its SimPanda");
        let (a, b) = tokio::join!(link_a.execute(wave(1.0)).outcome(), link_b.execute(wave(1.0)).outcome());
        assert_eq!((a, b), (Ok(Outcome::Succeeded), Ok(Outcome::Succeeded)));
    });
    assert_eq!((sim_a.joints(), sim_b.joints()), (READY_POSE, READY_POSE));
}

#[test]
fn two_controllers_serving_one_action_are_named_as_the_cause_and_nothing_is_sent() {
    let Some(_network) = isolation::private_network() else { return };
    let (_sim_a, _sim_b) = (sim_panda(4.0), sim_panda(4.0));
    let link = link(LinkTimeouts { connect: Duration::from_secs(2), ..LinkTimeouts::default() });
    runtime().block_on(async {
        // Whichever it saw first, the link ends Lost: it cannot tell them apart.
        let mut phase = link.phase_updates();
        let lost = tokio::time::timeout(DISCOVERY, phase.wait_for(|p| matches!(p, LinkPhase::Lost { .. }))).await;
        let LinkPhase::Lost { cause } = lost.expect("lost in time").expect("the link runs").clone() else {
            unreachable!("waited for Lost")
        };
        assert!(matches!(cause, LinkError::SeveralControllers { count: 2, .. }), "{cause:?}");
        assert!(cause.to_string().contains("give each its own namespace or domain"), "{cause}");
        let refused = link.execute(wave(1.0)).outcome().await;
        assert!(matches!(refused, Err(LinkError::NotReady(NotReady::Lost(_)))), "{refused:?}");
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
    runtime().block_on(assert_link_still_works(&link));
}
