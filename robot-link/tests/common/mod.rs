//! What the ROS 2 link tests share: SimPanda and the link on loopback DDS, trajectories that
//! start where SimPanda starts, and a SimPanda in a process of its own (to freeze or kill).

#![allow(dead_code)] // each test file uses its own part

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use robot_link::kinematics::READY_POSE;
use robot_link::{
    JointSamples, JointTrajectory, JointVector, LinkTimeouts, PandaKinematics, Rmw, RobotProfile, RosConfig, RosLink,
    SimPanda, SimPandaConfig, TimeParameterisation, TrajectoryPoint, messages, plan_cartesian_path,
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

/// A straight line across the table at constant height, 50 waypoints.
pub fn table_line() -> Vec<[f64; 3]> {
    (0..50).map(|i| [0.45, -0.25 + 0.5 * i as f64 / 49.0, 0.25]).collect()
}

/// [`table_line`], planned from `start`.
pub fn line_across_table(start: &JointVector) -> (Vec<[f64; 3]>, JointTrajectory) {
    let path = table_line();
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

/// A link with the Cyclone service mapping and `profile`'s names.
pub fn cyclone_link(profile: RobotProfile) -> RosLink {
    let config = profile.apply(RosConfig { rmw: Rmw::CycloneDds, ..RosConfig::default() });
    RosLink::start(config, LinkTimeouts::default()).expect("link starts")
}

/// The independent controller `tests/peers/fjt_controller.py` (Eclipse Cyclone DDS's Python
/// binding, laid out as `rmw_cyclonedds_cpp`), killed when dropped.
pub struct IndependentController(Child);

impl IndependentController {
    /// The controller with `args`, started and ready (it printed its first line).
    pub fn start(args: &[&str]) -> IndependentController {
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
        IndependentController(child)
    }
}

impl Drop for IndependentController {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Every `/joint_states` message in the root namespace (Panda joint names), recorded with its
/// header stamp on a DDS participant of its own, as a ROS 2 tool would see it.
pub struct JointStateRecorder {
    samples: Arc<Mutex<JointSamples>>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl JointStateRecorder {
    /// Starts recording.
    pub fn start() -> Self {
        let samples = Arc::new(Mutex::new(JointSamples::default()));
        let stop = Arc::new(AtomicBool::new(false));
        let (recorded, stopped) = (Arc::clone(&samples), Arc::clone(&stop));
        let thread = std::thread::spawn(move || {
            use ros2_client::{Context, MessageTypeName, Name, NodeName, NodeOptions, QosProfile, qos::History};
            let context = Context::new().expect("a DDS participant");
            let name = NodeName::new("/", "joint_state_recorder").expect("node name");
            let mut node = context.new_node(name, NodeOptions::new().enable_rosout(false)).expect("node");
            let qos = QosProfile::publisher_default().history(History::KeepLast { depth: 1000 });
            let topic = Name::new("/", "joint_states").expect("topic name");
            let topic =
                node.create_topic(&topic, MessageTypeName::new("sensor_msgs", "JointState"), &qos).expect("topic");
            let subscription = node.create_subscription::<messages::JointState>(&topic, None).expect("subscription");
            let names = RosConfig::default().joint_names();
            while !stopped.load(Ordering::Relaxed) {
                while let Ok(Some((state, _))) = subscription.take() {
                    let stamp = f64::from(state.header.stamp.sec) + f64::from(state.header.stamp.nanosec) * 1e-9;
                    let position = |name: &String| state.name.iter().position(|n| n == name).map(|i| state.position[i]);
                    let positions: Option<Vec<f64>> = names.iter().map(position).collect();
                    if let Some(Ok(joints)) = positions.map(JointVector::try_from) {
                        recorded.lock().expect("samples").push(stamp, joints);
                    }
                }
                std::thread::sleep(Duration::from_millis(2));
            }
        });
        Self { samples, stop, thread: Some(thread) }
    }

    /// Waits until a first message arrived.
    pub fn wait_for_first(&self, timeout: Duration) {
        let since = Instant::now();
        while self.samples.lock().expect("samples").times.is_empty() {
            assert!(since.elapsed() < timeout, "no /joint_states within {timeout:?}");
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Stops recording and returns what was recorded.
    pub fn finish(mut self) -> JointSamples {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            thread.join().expect("the recorder thread");
        }
        std::mem::take(&mut *self.samples.lock().expect("samples"))
    }
}
