//! The link with the Cyclone service mapping (`Rmw::CycloneDds`) against the independent
//! controller `tests/peers/fjt_controller.py` (Eclipse Cyclone DDS's Python binding, laid out as
//! `rmw_cyclonedds_cpp`): control_msgs 6.3 feedback is read as progress, the operator's cancel is
//! confirmed by the controller, the fr3 profile drives an FR3-named controller; and SimPanda
//! serves the Cyclone mapping too. Each test runs in a private network namespace; the
//! controller needs `python3` with `cyclonedds` (cargo xtask test installs it).

mod common;

use common::{DISCOVERY, IndependentController as Controller, cyclone_link, runtime, wave};
use robot_link::{
    ExecutionEvent, Outcome, Rmw, RobotLink, RobotProfile, RosConfig, SimPanda, SimPandaConfig, isolation,
};

#[test]
fn control_msgs_6_3_feedback_is_progress_and_a_cancel_is_confirmed_by_the_cyclone_controller() {
    let Some(_network) = isolation::private_network() else { return };
    let _controller = Controller::start(&["--feedback", "6.3"]);
    let link = cyclone_link(RobotProfile::Panda);
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the Cyclone controller is bound");
        let mut execution = link.execute(wave(4.0));
        let canceller = execution.canceller();
        let mut progress = 0;
        while let Some(event) = execution.next_event().await {
            match event {
                ExecutionEvent::Progress(step) => {
                    assert!(step.time_from_start >= 0.0 && step.duration > 3.9, "{step:?}");
                    progress += 1;
                    if progress == 5 {
                        canceller.cancel();
                    }
                }
                ExecutionEvent::Finished(result) => {
                    assert_eq!(result, Ok(Outcome::Cancelled), "after {progress} feedback messages");
                    break;
                }
                ExecutionEvent::Accepted | ExecutionEvent::CancelRequested => {}
            }
        }
        assert!(progress >= 5, "6.3 feedback read as progress: {progress}");
        link.wait_until_idle(DISCOVERY).await.expect("idle again after the cancel");
    });
}

#[test]
fn the_fr3_profile_drives_an_fr3_controller() {
    let Some(_network) = isolation::private_network() else { return };
    let _controller =
        Controller::start(&["--controller", "fr3_arm_controller", "--joint-prefix", "fr3_", "--speed", "4"]);
    let link = cyclone_link(RobotProfile::Fr3);
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("the FR3 controller is bound");
        assert_eq!(link.execute(wave(2.0)).outcome().await, Ok(Outcome::Succeeded));
    });
}

#[test]
fn sim_panda_serves_the_cyclone_mapping_too() {
    let Some(_network) = isolation::private_network() else { return };
    let ros = RosConfig { rmw: Rmw::CycloneDds, ..RosConfig::default() };
    let _sim = SimPanda::spawn(SimPandaConfig { ros, time_scale: 4.0, ..SimPandaConfig::default() }).expect("sim");
    let link = cyclone_link(RobotProfile::Panda);
    runtime().block_on(async {
        link.wait_until_idle(DISCOVERY).await.expect("SimPanda is bound");
        assert_eq!(link.execute(wave(2.0)).outcome().await, Ok(Outcome::Succeeded));
    });
}
