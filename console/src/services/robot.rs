//! The robot behind the link (SimPanda in this process, or a real controller over ROS 2): every
//! confirmed path is checked once more right before it is sent, and the link's phase reaches the
//! app as [`LinkState`]: Connecting while it looks for the controller, Connected while it follows
//! one (Idle or executing), Lost with the cause when the controller is gone or was never found,
//! Connected again once one is back.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Instant;

use reshaper::{Scene, Trajectory};
use robot_link::{
    Canceller, Execution, ExecutionEvent, HandGuide, LinkError, LinkPhase, LinkTimeouts, NetworkScope, NotReady,
    PandaKinematics, Preview, RobotLink, RosLink, SimPanda, SimPandaConfig, Violation,
};

use super::JointStates;
use super::cell::{CellArgs, CellError};
use crate::core::action::Action;
use crate::core::boundary::RobotService;
use crate::core::messages::{ExecuteRequest, ExecutionId, LinkState, Outcome, RobotFeedback};
use crate::core::queue::ActionSender;
use crate::pipeline::{SafetyChecker, SafetyReport, SafetyViolation};

/// Which robot the console drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum RobotChoice {
    /// The simulated Panda, in this process, over DDS restricted to this machine, in a namespace
    /// of this session's own (`/sayshape_<pid>`), so that sessions on one machine never share one.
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
    /// The cell: profile, middleware, cell file (SimPanda serves the same).
    #[command(flatten)]
    pub cell: CellArgs,
}

/// Why the robot link could not start.
#[derive(Debug, thiserror::Error)]
pub enum RobotStartError {
    /// The ROS 2 environment, the cell file or a cell flag asks for something unsupported (the
    /// error names the variable, file or flag).
    #[error(transparent)]
    Cell(#[from] CellError),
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

/// The robot behind the link: the safety check runs once more right before every send, and the
/// link's phase reaches the app as [`LinkState`].
pub struct LinkRobot {
    link: Arc<RosLink>,
    /// SimPanda, when the robot is simulated (kept alive with the link).
    sim: Option<SimPanda>,
    checker: SafetyChecker,
    scene_path: Trajectory,
    runtime: tokio::runtime::Handle,
    running: Arc<Mutex<HashMap<ExecutionId, Canceller>>>,
    reporter: Arc<LinkReporter>,
    /// The last proposal shown to the cell's viewers.
    shown: Preview,
}

/// Tells the app the link's state, once per change, from whichever task sees it first; the lock
/// keeps the order of what it sends.
struct LinkReporter {
    link: Arc<RosLink>,
    peer: String,
    last: Mutex<Option<LinkState>>,
    reply: ActionSender,
}

impl LinkReporter {
    /// Sends the link's state now, if the app does not have it yet.
    fn report(&self) {
        let state = match self.link.phase() {
            LinkPhase::Connecting => LinkState::Connecting,
            LinkPhase::Lost { cause } => LinkState::Lost { reason: cause.to_string() },
            _ => LinkState::Connected { peer: self.peer.clone() },
        };
        let mut last = self.last.lock().unwrap_or_else(PoisonError::into_inner);
        if last.as_ref() != Some(&state) {
            self.reply.send(Action::LinkChanged(state.clone()));
            *last = Some(state);
        }
    }
}

/// The namespace of this session's SimPanda.
fn session_namespace() -> String {
    format!("/sayshape_{}", std::process::id())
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
        let mut config = args.cell.ros_config(|name| std::env::var(name).ok())?;
        let (sim, peer) = match args.robot {
            RobotChoice::Sim => {
                if args.ros_network {
                    return Err(RobotStartError::NetworkForSim);
                }
                if !(args.sim_time_scale.is_finite() && args.sim_time_scale > 0.0) {
                    return Err(RobotStartError::TimeScale(args.sim_time_scale));
                }
                config.network = NetworkScope::Localhost;
                config.namespace = session_namespace();
                let sim = SimPanda::spawn(SimPandaConfig {
                    ros: config.clone(),
                    time_scale: args.sim_time_scale,
                    ..SimPandaConfig::default()
                })?;
                (Some(sim), format!("SimPanda (this machine, {}, {})", config.namespace, config.rmw))
            }
            RobotChoice::Ros => {
                if args.ros_network {
                    config.network = NetworkScope::Network;
                }
                let scope = match config.network {
                    NetworkScope::Localhost => "this machine",
                    NetworkScope::Network => "cell network",
                };
                (None, format!("{} @ domain {} ({scope}, {})", config.controller, config.domain_id, config.rmw))
            }
        };
        let link = Arc::new(RosLink::start(config, LinkTimeouts::default())?);
        let runtime = tokio::runtime::Handle::current();
        let reporter = Arc::new(LinkReporter { link: link.clone(), peer, last: Mutex::new(None), reply });
        reporter.report();
        let watching = reporter.clone();
        let mut phases = link.phase_updates();
        runtime.spawn(async move {
            loop {
                watching.report();
                if phases.changed().await.is_err() {
                    break;
                }
            }
        });
        Ok(LinkRobot {
            link,
            sim,
            checker: SafetyChecker::for_scene(scene),
            scene_path: scene_path.clone(),
            runtime,
            running: Arc::new(Mutex::new(HashMap::new())),
            reporter,
            shown: Preview::default(),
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

/// The outcome of a send the link refused: nothing moved.
fn refused(refusal: NotReady) -> Outcome {
    Outcome::Refused { violations: vec![SafetyViolation { what: Violation::LinkNotReady(refusal), place: None }] }
}

/// Passes one execution's feedback to the app, then its outcome, after the link's state (so the
/// app never sees an outcome while the link it would send to is already lost).
async fn follow(mut execution: Execution, id: ExecutionId, reply: ActionSender, reporter: Arc<LinkReporter>) {
    let kinematics = PandaKinematics::default();
    let started = Instant::now();
    let mut outcome = Outcome::Failed { reason: "the robot link closed during the execution".to_string() };
    while let Some(event) = execution.next_event().await {
        match event {
            ExecutionEvent::Progress(progress) => {
                let fraction = if progress.duration > 0.0 { progress.time_from_start / progress.duration } else { 0.0 };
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
                    Err(LinkError::NotReady(refusal)) => refused(refusal),
                    Err(error) => Outcome::Failed { reason: error.to_string() },
                };
                break;
            }
            ExecutionEvent::Accepted | ExecutionEvent::CancelRequested => {}
        }
    }
    reporter.report();
    reply.send(Action::Outcome(id, outcome));
}

impl RobotService for LinkRobot {
    fn execute(&mut self, request: ExecuteRequest, reply: ActionSender) {
        if let Err(refusal) = self.link.phase().ready() {
            reply.send(Action::Outcome(request.id, refused(refusal)));
            return;
        }
        let report = self.last_check(&request);
        let plan = match (report.is_ok(), report.plan) {
            (true, Some(plan)) => plan,
            _ => {
                reply.send(Action::Outcome(request.id, Outcome::Refused { violations: report.violations }));
                return;
            }
        };
        if request.plan.as_ref() != Some(&plan) {
            // Planned again from the live joints: the viewers see the plan that is sent, and the
            // link publishes it before it sends the goal.
            let reshaped = request.trajectory.waypoints().to_vec();
            self.preview(Preview { reshaped, plan: Some(plan.clone()), ..self.shown.clone() });
        }
        let execution = self.link.execute(plan);
        let id = request.id;
        self.running.lock().unwrap_or_else(PoisonError::into_inner).insert(id, execution.canceller());
        let (running, reporter) = (self.running.clone(), self.reporter.clone());
        self.runtime.spawn(async move {
            follow(execution, id, reply, reporter).await;
            running.lock().unwrap_or_else(PoisonError::into_inner).remove(&id);
        });
    }

    fn cancel(&mut self, id: ExecutionId, _reply: ActionSender) {
        if let Some(canceller) = self.running.lock().unwrap_or_else(PoisonError::into_inner).get(&id) {
            canceller.cancel();
        }
    }

    fn preview(&mut self, preview: Preview) {
        self.shown = preview.clone();
        // Only a link whose thread has ended refuses, and then every execution reports that.
        let _ = self.link.publish_preview(preview);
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
                matches!(action, Action::LinkChanged(LinkState::Connected { .. } | LinkState::Lost { .. }))
            })
            .await;
            assert!(
                matches!(link.last(), Some(Action::LinkChanged(LinkState::Connected { peer })) if peer.contains("/sayshape_")),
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

    /// Waits for the link to be lost; the reason and how long it took from `since`.
    async fn lost_after(queue: &mut ActionQueue, since: Instant) -> (String, std::time::Duration) {
        let answers =
            answers_until(queue, |action| matches!(action, Action::LinkChanged(LinkState::Lost { .. }))).await;
        let Some(Action::LinkChanged(LinkState::Lost { reason })) = answers.last() else { panic!("{answers:?}") };
        (reason.clone(), since.elapsed())
    }

    #[test]
    fn a_dead_simulated_robot_is_reported_lost_with_the_cause_and_nothing_more_is_sent() {
        let Some(_network) = isolation::private_network() else { return };
        let SimRig { runtime, path, mut queue, mut robot } = sim_rig();
        runtime.block_on(async {
            answers_until(&mut queue, |action| matches!(action, Action::LinkChanged(LinkState::Connected { .. })))
                .await;
            let sim = robot.sim.take().expect("a simulated robot");
            let killed = Instant::now();
            tokio::task::spawn_blocking(move || sim.kill()).await.unwrap();
            let (reason, after) = lost_after(&mut queue, killed).await;
            eprintln!("measured: the console saw the dead SimPanda after {:.3} s", after.as_secs_f64());
            assert!(reason.starts_with("lost contact with the controller"), "{reason}");
            assert!(after < std::time::Duration::from_secs(2), "reported after {after:?}");
            robot.execute(ExecuteRequest { id: ExecutionId(1), trajectory: path.clone(), plan: None }, queue.sender());
            let answers = answers_until(&mut queue, |action| matches!(action, Action::Outcome(..))).await;
            let Some(Action::Outcome(ExecutionId(1), Outcome::Refused { violations })) = answers.last() else {
                panic!("{answers:?}")
            };
            assert!(matches!(
                violations[..],
                [SafetyViolation { what: Violation::LinkNotReady(NotReady::Lost(_)), .. }]
            ));
        });
    }

    #[test]
    fn no_controller_is_reported_lost_with_its_cause_within_five_seconds() {
        let Some(_network) = isolation::private_network() else { return };
        let scene = Scene::demo();
        let path = scene.trajectory().unwrap().clone();
        let mut queue = ActionQueue::new();
        let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().unwrap();
        let started = Instant::now();
        let _robot = {
            let _entered = runtime.enter();
            let args = RobotArgs { robot: RobotChoice::Ros, ..sim_args() };
            LinkRobot::start(&args, &scene, &path, queue.sender()).unwrap()
        };
        assert!(matches!(queue.try_next(), Some(Action::LinkChanged(LinkState::Connecting))), "connecting at once");
        let (reason, after) = runtime.block_on(lost_after(&mut queue, started));
        eprintln!("measured: no controller reported after {:.3} s", after.as_secs_f64());
        assert!(reason.starts_with("nothing answered on domain") && reason.contains("within 4.5 s"), "{reason}");
        assert!(after < std::time::Duration::from_secs(8), "reported after {after:?}");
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
