//! The link with the Cyclone service mapping (`Rmw::CycloneDds`) against the independent
//! controller `tests/peers/fjt_controller.py` (Eclipse Cyclone DDS's Python binding, laid out as
//! `rmw_cyclonedds_cpp`): control_msgs 6.3 feedback is read as progress, the operator's cancel is
//! confirmed by the controller, the fr3 profile drives an FR3-named controller; and SimPanda
//! serves the Cyclone mapping too. Each test runs in a private network namespace; the
//! controller needs `python3` with `cyclonedds` (cargo xtask test installs it).

mod common;

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

use common::{DISCOVERY, runtime, wave};
use robot_link::{
    ExecutionEvent, LinkTimeouts, Outcome, Rmw, RobotLink, RobotProfile, RosConfig, RosLink, SimPanda, SimPandaConfig,
    isolation,
};

/// The independent controller with `args`, started and ready (it printed its first line).
struct Controller(Child);

impl Controller {
    fn start(args: &[&str]) -> Controller {
        let script = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/peers/fjt_controller.py");
        let mut child = Command::new("python3")
            .arg(script)
            .args(args)
            .stdout(Stdio::piped())
            .spawn()
            .expect("python3 runs (cargo xtask test installs cyclonedds)");
        let mut first = String::new();
        let stdout = child.stdout.take().expect("piped stdout");
        let mut lines = BufReader::new(stdout);
        lines.read_line(&mut first).expect("the controller prints");
        assert!(first.contains("\"ready\""), "{first}");
        // Keep reading so the controller never blocks on a full pipe.
        std::thread::spawn(move || lines.lines().map_while(Result::ok).for_each(drop));
        Controller(child)
    }
}

impl Drop for Controller {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn cyclone_link(profile: RobotProfile) -> RosLink {
    let config = profile.apply(RosConfig { rmw: Rmw::CycloneDds, ..RosConfig::default() });
    RosLink::start(config, LinkTimeouts::default()).expect("link starts")
}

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
