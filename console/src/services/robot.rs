//! The robot behind the link (SimPanda in this process, or a real controller over ROS 2): every
//! confirmed path is checked once more right before it is sent.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use reshaper::{Scene, Trajectory};
use robot_link::{
    Canceller, ExecutionEvent, HandGuide, LinkTimeouts, NetworkScope, PandaKinematics, RobotLink, RosConfig, RosLink,
    SimPanda, SimPandaConfig, Violation,
};

use super::JointStates;
use crate::core::action::Action;
use crate::core::boundary::RobotService;
use crate::core::messages::{ExecuteRequest, ExecutionId, LinkState, Outcome, RobotFeedback};
use crate::core::queue::ActionSender;
use crate::pipeline::{SafetyChecker, SafetyReport, SafetyViolation};

/// How long the console waits for the first joint state before it calls the robot unreachable.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(20);

/// Which robot the console drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum RobotChoice {
    /// The simulated Panda, in this process, over DDS restricted to this machine.
    #[default]
    Sim,
    /// A real controller over ROS 2 (`FollowJointTrajectory` + `/joint_states`).
    Ros,
}

/// The robot link options of `sayshape console` and `sayshape run`.
#[derive(Debug, Clone, Default, PartialEq, clap::Args)]
pub struct RobotArgs {
    /// The robot: `sim` (SimPanda in this process) or `ros` (a real controller).
    #[arg(long, value_enum, default_value_t = RobotChoice::Sim)]
    pub robot: RobotChoice,
    /// Let DDS use every network interface (a real cell's LAN); without it, or
    /// ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET, DDS stays on this machine. Only with `--robot ros`.
    #[arg(long)]
    pub ros_network: bool,
    /// SimPanda's simulated seconds per wall second.
    #[arg(long, value_name = "SCALE", default_value_t = 1.0)]
    pub sim_time_scale: f64,
}

/// Why the robot link could not start.
#[derive(Debug, thiserror::Error)]
pub enum RobotStartError {
    /// The ROS 2 environment variables ask for something unsupported.
    #[error("reading the ROS 2 environment: {0}")]
    Environment(#[from] robot_link::ConfigError),
    /// `--ros-network` was given for the simulated robot.
    #[error("--ros-network is only for --robot ros; SimPanda always stays on this machine")]
    NetworkForSim,
    /// SimPanda's time scale is not a positive number.
    #[error("--sim-time-scale must be a positive number, not {0}")]
    TimeScale(f64),
    /// SimPanda or the link failed to start.
    #[error("starting the robot link: {0}")]
    Link(#[from] robot_link::LinkError),
}

/// The robot behind the link: the safety check runs once more right before every send.
pub struct LinkRobot {
    link: Arc<RosLink>,
    /// SimPanda, when the robot is simulated (kept alive with the link).
    sim: Option<SimPanda>,
    checker: SafetyChecker,
    scene_path: Trajectory,
    runtime: tokio::runtime::Handle,
    running: Arc<Mutex<HashMap<ExecutionId, Canceller>>>,
}

impl LinkRobot {
    /// Starts the robot `args` chooses and reports the link's state on `reply`. Must be called
    /// inside a tokio runtime (executions run as its tasks).
    pub fn start(
        args: &RobotArgs,
        scene: &Scene,
        scene_path: &Trajectory,
        reply: ActionSender,
    ) -> Result<LinkRobot, RobotStartError> {
        let mut config = RosConfig::from_environment(|name| std::env::var(name).ok())?;
        let (sim, peer) = match args.robot {
            RobotChoice::Sim => {
                if args.ros_network {
                    return Err(RobotStartError::NetworkForSim);
                }
                if !(args.sim_time_scale.is_finite() && args.sim_time_scale > 0.0) {
                    return Err(RobotStartError::TimeScale(args.sim_time_scale));
                }
                config.network = NetworkScope::Localhost;
                let sim = SimPanda::spawn(SimPandaConfig {
                    ros: config.clone(),
                    time_scale: args.sim_time_scale,
                    ..SimPandaConfig::default()
                })?;
                (Some(sim), "SimPanda (this machine)".to_string())
            }
            RobotChoice::Ros => {
                if args.ros_network {
                    config.network = NetworkScope::Network;
                }
                let scope = match config.network {
                    NetworkScope::Localhost => "this machine",
                    NetworkScope::Network => "cell network",
                };
                (None, format!("{} @ domain {} ({scope})", config.controller, config.domain_id))
            }
        };
        let link = Arc::new(RosLink::start(config, LinkTimeouts::default())?);
        let runtime = tokio::runtime::Handle::current();
        reply.send(Action::LinkChanged(LinkState::Connecting));
        let waiting = link.clone();
        runtime.spawn(async move {
            let state = match waiting.wait_for_joint_state(CONNECT_TIMEOUT).await {
                Ok(_) => LinkState::Connected { peer },
                Err(_) => LinkState::Disconnected,
            };
            reply.send(Action::LinkChanged(state));
        });
        Ok(LinkRobot {
            link,
            sim,
            checker: SafetyChecker::for_scene(scene),
            scene_path: scene_path.clone(),
            runtime,
            running: Arc::new(Mutex::new(HashMap::new())),
        })
    }

    /// The robot's joint states, for the reshaper's safety check and the recorder.
    pub fn joint_states(&self) -> JointStates {
        self.link.joint_state_updates()
    }

    /// SimPanda's guiding hand; `None` for a real robot.
    pub fn hand(&self) -> Option<HandGuide> {
        self.sim.as_ref().map(SimPanda::hand)
    }
}

impl LinkRobot {
    /// The last check before sending: the plan made at proposal time, re-checked against the
    /// live joints; planned again from them when the robot is no longer where that plan starts.
    /// Every accepted path keeps the scene path's start and goal, so it is the reference here.
    fn last_check(&self, request: &ExecuteRequest) -> SafetyReport {
        let Some(joints) = self.link.joint_state().map(|sample| sample.positions) else {
            let mut report = self.checker.check(&self.scene_path, &request.trajectory, None);
            report.violations.push(SafetyViolation { what: Violation::RobotStateUnknown, place: None });
            return report;
        };
        if let Some(plan) = &request.plan {
            let kept = self.checker.recheck(&self.scene_path, &request.trajectory, plan, &joints);
            if kept.is_ok() {
                return kept;
            }
        }
        self.checker.check(&self.scene_path, &request.trajectory, Some(&joints))
    }
}

impl RobotService for LinkRobot {
    fn execute(&mut self, request: ExecuteRequest, reply: ActionSender) {
        let report = self.last_check(&request);
        let plan = match (report.is_ok(), report.plan) {
            (true, Some(plan)) => plan,
            _ => {
                reply.send(Action::Outcome(request.id, Outcome::Refused { violations: report.violations }));
                return;
            }
        };
        let mut execution = self.link.execute(plan);
        self.running.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).insert(request.id, execution.canceller());
        let running = self.running.clone();
        let id = request.id;
        self.runtime.spawn(async move {
            let kinematics = PandaKinematics::default();
            let started = Instant::now();
            let mut outcome = Outcome::Failed { reason: "the robot link closed during the execution".to_string() };
            while let Some(event) = execution.next_event().await {
                match event {
                    ExecutionEvent::Progress(progress) => {
                        let fraction =
                            if progress.duration > 0.0 { progress.time_from_start / progress.duration } else { 0.0 };
                        let tool = kinematics.forward(&progress.actual).translation.vector;
                        reply.send(Action::RobotFeedback(RobotFeedback {
                            execution: id,
                            progress: fraction,
                            tool_position: Some([tool.x, tool.y, tool.z]),
                        }));
                    }
                    ExecutionEvent::Finished(result) => {
                        outcome = match result {
                            Ok(robot_link::Outcome::Succeeded) => Outcome::Succeeded { duration: started.elapsed() },
                            Ok(robot_link::Outcome::Cancelled) => Outcome::Cancelled,
                            Ok(other) => Outcome::Failed { reason: other.to_string() },
                            Err(error) => Outcome::Failed { reason: error.to_string() },
                        };
                        break;
                    }
                    ExecutionEvent::Accepted | ExecutionEvent::CancelRequested => {}
                }
            }
            running.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).remove(&id);
            reply.send(Action::Outcome(id, outcome));
        });
    }

    fn cancel(&mut self, id: ExecutionId, _reply: ActionSender) {
        if let Some(canceller) = self.running.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).get(&id) {
            canceller.cancel();
        }
    }
}

#[cfg(test)]
mod tests {
    use robot_link::isolation;

    use super::*;
    use crate::core::queue::ActionQueue;
    use crate::services::test_support::{SimRig, answers_until, sim_args, sim_rig};

    #[test]
    fn the_robot_refuses_a_path_that_fails_the_last_safety_check_and_executes_a_safe_one() {
        let Some(_network) = isolation::private_network() else { return };
        let SimRig { runtime, path, mut queue, mut robot } = sim_rig();
        runtime.block_on(async {
            let link = answers_until(&mut queue, |action| {
                matches!(action, Action::LinkChanged(LinkState::Connected { .. } | LinkState::Disconnected))
            })
            .await;
            assert!(
                matches!(link.last(), Some(Action::LinkChanged(LinkState::Connected { .. }))),
                "{link:?}"
            );

            // The same path with its start moved 20 cm: the envelope must refuse it.
            let mut moved = path.waypoints().to_vec();
            moved[0][1] += 0.2;
            robot.execute(
                ExecuteRequest { id: ExecutionId(1), trajectory: Trajectory::new(moved), plan: None },
                queue.sender(),
            );
            let refused = answers_until(&mut queue, |action| matches!(action, Action::Outcome(..))).await;
            assert!(
                matches!(refused.last(), Some(Action::Outcome(ExecutionId(1), Outcome::Refused { violations })) if !violations.is_empty()),
                "{refused:?}"
            );

            // The demo path itself keeps its clearances: it is executed.
            robot.execute(ExecuteRequest { id: ExecutionId(2), trajectory: path.clone(), plan: None }, queue.sender());
            let executed = answers_until(&mut queue, |action| matches!(action, Action::Outcome(..))).await;
            assert!(
                matches!(executed.last(), Some(Action::Outcome(ExecutionId(2), Outcome::Succeeded { .. }))),
                "{executed:?}"
            );
            assert!(
                executed.iter().any(|action| matches!(action, Action::RobotFeedback(feedback) if feedback.tool_position.is_some())),
                "no feedback with a tool position: {executed:?}"
            );

            // A plan made at proposal time from the live joints is the plan the last check keeps.
            let joints = robot.link.joint_state().map(|sample| sample.positions);
            let proposed = robot.checker.check(&path, &path, joints.as_ref());
            let request = ExecuteRequest { id: ExecutionId(3), trajectory: path.clone(), plan: proposed.plan.clone() };
            let kept = robot.last_check(&request);
            assert!(kept.is_ok(), "{:?}", kept.messages());
            assert_eq!(kept.plan, proposed.plan, "the confirmed plan is sent, not a new one");
        });
    }

    #[test]
    fn the_network_flag_is_refused_for_the_simulated_robot() {
        let scene = Scene::demo();
        let path = scene.trajectory().unwrap().clone();
        let queue = ActionQueue::new();
        let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
        let _entered = runtime.enter();
        let args = RobotArgs { ros_network: true, ..sim_args() };
        let error = LinkRobot::start(&args, &scene, &path, queue.sender()).err().unwrap();
        assert!(matches!(error, RobotStartError::NetworkForSim), "{error}");
    }
}
