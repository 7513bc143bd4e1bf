//! What the ROS 2 link tests share: SimPanda and the link on loopback DDS, trajectories that
//! start where SimPanda starts, and a SimPanda in a process of its own (to freeze or kill).

#![allow(dead_code)] // each test file uses its own part

use std::process::{Child, Command, Stdio};
use std::time::Duration;

use robot_link::kinematics::READY_POSE;
use robot_link::{
    JointTrajectory, JointVector, LinkTimeouts, PandaKinematics, RosConfig, RosLink, SimPanda, SimPandaConfig,
    TimeParameterisation, TrajectoryPoint, plan_cartesian_path,
};

/// Time for the two participants to discover each other and the link to bind the controller.
pub const DISCOVERY: Duration = Duration::from_secs(10);

/// Set in a child process that serves SimPanda for [`sim_panda_process`].
pub const SIM_PANDA_CHILD: &str = "SAYSHAPE_SIM_PANDA_CHILD";

/// SimPanda in this process, at `time_scale`, in `namespace`.
pub fn sim_panda_in(namespace: &str, time_scale: f64) -> SimPanda {
    let ros = RosConfig { namespace: namespace.into(), ..RosConfig::default() };
    SimPanda::spawn(SimPandaConfig { ros, time_scale, ..SimPandaConfig::default() }).expect("sim panda starts")
}

/// SimPanda in this process, at `time_scale`, in the root namespace.
pub fn sim_panda(time_scale: f64) -> SimPanda {
    sim_panda_in("/", time_scale)
}

/// A link in the root namespace.
pub fn link(timeouts: LinkTimeouts) -> RosLink {
    RosLink::start(RosConfig::default(), timeouts).expect("link starts")
}

/// A multi-threaded runtime for the test's async part.
pub fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().expect("runtime")
}

/// A straight line across the table at constant height, 50 waypoints, planned from `start`.
pub fn line_across_table(start: &JointVector) -> (Vec<[f64; 3]>, JointTrajectory) {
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
pub fn wave(seconds: f64) -> JointTrajectory {
    let mut out = READY_POSE;
    out[0] += 0.3;
    let timing = TimeParameterisation { speed_scale: 0.1, ..TimeParameterisation::default() };
    let trajectory = timing.parameterise(&READY_POSE, &[out, READY_POSE]).expect("wave");
    let stretch = seconds / trajectory.duration();
    JointTrajectory {
        points: trajectory
            .points
            .iter()
            .map(|p| TrajectoryPoint {
                time_from_start: p.time_from_start * stretch,
                positions: p.positions,
                velocities: p.velocities.map(|v| v / stretch),
                accelerations: p.accelerations.map(|a| a / stretch / stretch),
            })
            .collect(),
    }
}

/// A joint move from wherever the robot is back to the ready pose.
pub fn home_from(joints: &JointVector) -> JointTrajectory {
    TimeParameterisation::default().parameterise(joints, &[READY_POSE]).expect("home")
}

/// SimPanda (real time) in a child process, killed when dropped.
pub struct SimPandaProcess(Child);

impl SimPandaProcess {
    /// Sends `signal` (`-STOP`, `-CONT`) to the process.
    pub fn signal(&self, signal: &str) {
        let sent = Command::new("kill").args([signal, &self.0.id().to_string()]).status().expect("kill runs");
        assert!(sent.success(), "kill {signal} failed");
    }
}

impl Drop for SimPandaProcess {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// SimPanda in a child process: this test binary run again for `serve_test`, a test that calls
/// [`serve_sim_panda_if_child`]. It shares the caller's network namespace; stop or kill it as a
/// real controller process would be.
pub fn sim_panda_process(serve_test: &str) -> SimPandaProcess {
    let child = Command::new(std::env::current_exe().expect("the test binary"))
        .args([serve_test, "--exact", "--nocapture", "--test-threads=1"])
        .env(SIM_PANDA_CHILD, "1")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the test binary runs again");
    SimPandaProcess(child)
}

/// Serves SimPanda until killed, when this process is [`sim_panda_process`]'s child.
pub fn serve_sim_panda_if_child() {
    if std::env::var_os(SIM_PANDA_CHILD).is_none() {
        return;
    }
    let _sim = sim_panda(1.0);
    loop {
        std::thread::sleep(Duration::from_secs(1));
    }
}
