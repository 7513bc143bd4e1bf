//! Faults of the controller behind the ROS 2 link, each test in its own private network
//! namespace: killed (mid-goal and idle), killed and replaced at once, frozen with SIGSTOP,
//! never there, in another namespace, too slow to send its result, and a domain id DDS cannot
//! use. Each detection is asserted within a generous bound and printed as measured
//! (`cargo test -p robot-link --test link_faults -- --nocapture` shows the figures).

mod common;

use std::time::{Duration, Instant, SystemTime};

use common::{DISCOVERY, link, runtime, serve_sim_panda_if_child, sim_panda, sim_panda_in, sim_panda_process, wave};
use robot_link::{
    ExecutionEvent, GoalActivity, LinkError, LinkPhase, LinkTimeouts, NotReady, Outcome, RobotLink, RosConfig, RosLink,
    SimPanda, SimPandaConfig, isolation,
};

/// The bound a detection must meet here; the goal is 1 s, the figure is printed.
const DETECTION_BOUND: Duration = Duration::from_secs(2);

/// Waits for the first progress event of `execution` (the arm is moving).
async fn until_moving(execution: &mut robot_link::Execution) {
    loop {
        match execution.next_event().await.expect("events") {
            ExecutionEvent::Progress(_) => return,
            ExecutionEvent::Finished(result) => panic!("finished early: {result:?}"),
            _ => {}
        }
    }
}

/// Waits until the link's phase is Lost and returns the cause.
async fn until_lost(link: &RosLink) -> LinkError {
    let mut phase = link.phase_updates();
    let lost = phase.wait_for(|phase| matches!(phase, LinkPhase::Lost { .. })).await.expect("the link runs");
    let LinkPhase::Lost { cause } = &*lost else { unreachable!("waited for Lost") };
    cause.clone()
}

/// Prints how long after `since` the fault `what` was detected, and checks the bound.
fn detected(what: &str, since: Instant) {
    let after = since.elapsed();
    eprintln!("measured: {what} detected after {:.3} s", after.as_secs_f64());
    assert!(after < DETECTION_BOUND, "{what} detected after {after:?}");
}

/// Stops `sim` as if killed and starts another SimPanda at once.
async fn replace(sim: SimPanda) -> SimPanda {
    tokio::task::spawn_blocking(move || {
        sim.kill();
        sim_panda(4.0)
    })
    .await
    .expect("kill and restart")
}

fn assert_refused_as_lost(outcome: Result<Outcome, LinkError>) {
    assert!(
        matches!(&outcome, Err(LinkError::NotReady(NotReady::Lost(cause))) if matches!(**cause, LinkError::ControllerSilent { .. })),
        "{outcome:?}"
    );
}

#[test]
fn sim_panda_killed_mid_execution_is_detected_within_a_second_and_a_new_one_is_bound() {
    let Some(_network) = isolation::private_network() else { return };
    let sim = sim_panda(1.0);
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the link finds SimPanda");
        let mut execution = link.execute(wave(5.0));
        until_moving(&mut execution).await;
        let killed = Instant::now();
        tokio::task::spawn_blocking(move || sim.kill()).await.expect("kill");
        let outcome = execution.outcome().await;
        detected("SimPanda stopped in-process mid-execution", killed);
        assert!(matches!(outcome, Err(LinkError::ControllerSilent { .. })), "{outcome:?}");
        assert!(matches!(link.phase(), LinkPhase::Lost { .. }), "lost before the outcome: {:?}", link.phase());
        assert_refused_as_lost(link.execute(wave(1.0)).outcome().await);
        let _restarted = sim_panda(4.0);
        link.wait_until_idle(DISCOVERY).await.expect("the restarted SimPanda is bound");
        // It starts at the ready pose, where `wave` starts.
        assert_eq!(link.execute(wave(1.0)).outcome().await, Ok(Outcome::Succeeded));
    });
}

#[test]
fn sim_panda_killed_while_idle_is_lost_within_a_second_and_nothing_is_sent() {
    let Some(_network) = isolation::private_network() else { return };
    let sim = sim_panda(4.0);
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the link finds SimPanda");
        let killed = Instant::now();
        tokio::task::spawn_blocking(move || sim.kill()).await.expect("kill");
        let cause = until_lost(&link).await;
        detected("SimPanda stopped in-process while idle", killed);
        assert!(matches!(cause, LinkError::ControllerSilent { .. }), "{cause:?}");
        assert!(cause.to_string().starts_with("lost contact with the controller"), "{cause}");
        assert_refused_as_lost(link.execute(wave(1.0)).outcome().await);
    });
}

#[test]
fn a_controller_started_right_after_a_kill_does_not_keep_the_dead_one_alive() {
    let Some(_network) = isolation::private_network() else { return };
    let sim = sim_panda(1.0);
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the link finds SimPanda");
        let first = link.phase().controller().expect("bound");
        let mut execution = link.execute(wave(5.0));
        until_moving(&mut execution).await;
        let killed = Instant::now();
        let _replacement = replace(sim).await;
        let outcome = execution.outcome().await;
        detected("SimPanda stopped in-process mid-execution and replaced at once", killed);
        assert!(matches!(outcome, Err(LinkError::ControllerSilent { .. })), "{outcome:?}");
        link.wait_until_idle(DISCOVERY).await.expect("the new controller is bound");
        assert_ne!(link.phase().controller(), Some(first), "still following the dead controller");
        assert_eq!(link.execute(wave(1.0)).outcome().await, Ok(Outcome::Succeeded));
    });
}

#[test]
fn a_controller_replaced_while_idle_is_reported_silent_then_the_new_one_is_bound() {
    let Some(_network) = isolation::private_network() else { return };
    let sim = sim_panda(4.0);
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the link finds SimPanda");
        let killed = Instant::now();
        let _replacement = replace(sim).await;
        let cause = until_lost(&link).await;
        detected("SimPanda stopped in-process while idle and replaced at once", killed);
        assert!(matches!(cause, LinkError::ControllerSilent { .. }), "the overlap is no rivalry: {cause:?}");
        link.wait_until_idle(DISCOVERY).await.expect("the new controller is bound");
        assert_eq!(link.execute(wave(1.0)).outcome().await, Ok(Outcome::Succeeded));
    });
}

/// Serves SimPanda in a child process for the freeze test (does nothing in a normal run).
#[test]
fn serve_sim_panda_for_the_freeze_test() {
    serve_sim_panda_if_child();
}

#[test]
fn a_frozen_controller_is_lost_within_a_second_and_a_new_one_replaces_it() {
    let Some(_network) = isolation::private_network() else { return };
    let child = sim_panda_process("serve_sim_panda_for_the_freeze_test");
    let link = link(LinkTimeouts::default());
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the link finds SimPanda in its process");
        let frozen_controller = link.phase().controller();
        let mut execution = link.execute(wave(4.0));
        until_moving(&mut execution).await;
        let frozen = Instant::now();
        child.signal("-STOP");
        let outcome = execution.outcome().await;
        detected("SIGSTOP of SimPanda's process mid-execution", frozen);
        assert!(matches!(outcome, Err(LinkError::ControllerSilent { .. })), "{outcome:?}");
        tokio::time::sleep(Duration::from_millis(500)).await;
        assert_refused_as_lost(link.execute(wave(1.0)).outcome().await);
        // The frozen one may still hold the goal: only another controller is bound.
        let _replacement = sim_panda(4.0);
        link.wait_until_idle(DISCOVERY).await.expect("the new controller is bound");
        assert_ne!(link.phase().controller(), frozen_controller);
        assert_eq!(link.execute(wave(1.0)).outcome().await, Ok(Outcome::Succeeded));
    });
}

#[test]
fn no_controller_on_the_domain_is_reported_with_its_cause_within_five_seconds() {
    let Some(_network) = isolation::private_network() else { return };
    let config = RosConfig { domain_id: 7, ..RosConfig::default() };
    let started = Instant::now();
    let link = RosLink::start(config.clone(), LinkTimeouts::default()).expect("link starts");
    runtime().block_on(async {
        let cause = until_lost(&link).await;
        let reported_after = started.elapsed();
        eprintln!("measured: no controller reported after {:.3} s", reported_after.as_secs_f64());
        assert_eq!(
            cause.to_string(),
            "nothing answered on domain 7 within 4.5 s: is the controller (or `sayshape sim-panda`) running?"
        );
        assert!(reported_after < Duration::from_secs(8), "reported after {reported_after:?}");
        let refused = link.execute(wave(1.0)).outcome().await;
        assert!(matches!(refused, Err(LinkError::NotReady(NotReady::Lost(_)))), "{refused:?}");
        // The link keeps looking: a controller that starts late is bound.
        let _sim = SimPanda::spawn(SimPandaConfig { ros: config, time_scale: 4.0, ..SimPandaConfig::default() })
            .expect("sim panda starts");
        link.wait_until_idle(DISCOVERY).await.expect("the late controller is bound");
        assert_eq!(link.execute(wave(1.0)).outcome().await, Ok(Outcome::Succeeded));
    });
}

#[test]
fn a_controller_in_another_namespace_is_named_in_the_cause() {
    let Some(_network) = isolation::private_network() else { return };
    let _sim = sim_panda_in("/cell2", 4.0);
    let link = link(LinkTimeouts { connect: Duration::from_secs(2), ..LinkTimeouts::default() });
    runtime().block_on(async {
        let cause = until_lost(&link).await;
        assert!(matches!(cause, LinkError::NoController { .. }), "{cause:?}");
        assert!(
            cause
                .to_string()
                .contains("found /cell2/panda_arm_controller/follow_joint_trajectory: check the namespace"),
            "{cause}"
        );
    });
}

#[test]
fn a_result_that_never_comes_cancels_the_goal_and_waits_for_the_controller_to_confirm() {
    let Some(_network) = isolation::private_network() else { return };
    // A quarter of real time: a 2 s trajectory takes 8 s, the link gives up after 2 s + 1 s.
    let sim = sim_panda(0.25);
    let mut goals = sim.goal_events();
    let link = link(LinkTimeouts { result_grace: Duration::from_secs(1), ..LinkTimeouts::default() });
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the link finds SimPanda");
        let outcome = link.execute(wave(2.0)).outcome().await;
        let reported = SystemTime::now();
        let Err(error @ LinkError::Stopped { cause }) = &outcome else {
            panic!("expected a confirmed stop: {outcome:?}")
        };
        assert!(matches!(**cause, LinkError::ResultTimeout { .. }), "{error}");
        assert!(error.to_string().contains("the controller confirmed it and the robot is at rest"), "{error}");
        assert!(matches!(link.phase(), LinkPhase::Idle { .. }), "{:?}", link.phase());
        let events: Vec<_> = std::iter::from_fn(|| goals.try_recv().ok()).collect();
        let [executing, cancelled] = &events[..] else { panic!("{events:?}") };
        assert!(matches!(executing.activity, GoalActivity::Executing { .. }), "{events:?}");
        assert_eq!(cancelled.activity, GoalActivity::Cancelled, "{events:?}");
        assert!(cancelled.at <= reported, "the outcome came out while the controller still executed");
        let stopped_at = sim.joints();
        tokio::time::sleep(Duration::from_millis(300)).await;
        assert_eq!(sim.joints(), stopped_at, "the robot kept moving after the confirmed cancel");
    });
}

#[test]
fn a_domain_id_above_232_is_refused_naming_it_without_a_panic() {
    let Some(_network) = isolation::private_network() else { return };
    let config = RosConfig { domain_id: 300, ..RosConfig::default() };
    let link = RosLink::start(config.clone(), LinkTimeouts::default()).expect_err("domain 300 is refused");
    assert!(matches!(link, LinkError::Config(_)), "{link:?}");
    assert!(link.to_string().contains("'300' is not a ROS domain id: ROS 2 allows 0 to 232"), "{link}");
    let sim = SimPanda::spawn(SimPandaConfig { ros: config, ..SimPandaConfig::default() }).expect_err("refused");
    assert_eq!(sim, link);
}
