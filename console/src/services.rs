//! The real services behind the console's boundary: the reshaping model, the manual interfaces'
//! paths, the robot link, its guiding hand and joint-state recorder, and speech. Each call returns
//! at once; the work runs on a worker thread or a tokio task and answers through the
//! [`ActionSender`] it was given.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use reshaper::Point3;
use reshaper::{Scene, Trajectory};
use robot_link::{
    Canceller, ExecutionEvent, HandGuide, HandPush, HandState, JointStateSample, JointVector, LinkTimeouts,
    NetworkScope, PandaKinematics, RobotLink, RosConfig, RosLink, SimPanda, SimPandaConfig,
};
use tokio::sync::{oneshot, watch};

use crate::manual::{drawn_path, guided_path, weighted_path};
use crate::pipeline::{ModelChoice, SafetyChecker, propose};
use crate::tui::action::{Action, ActionSender};
use crate::tui::boundary::{
    Correction, ExecuteRequest, ExecutionId, GuideService, HandMove, HandReport, LinkState, ManualInput, Outcome,
    PathService, PlanRequest, Proposal, ReshapeRequest, ReshapeService, ReshapeTiming, RobotFeedback, RobotService,
    SafetyResult, Similarity, SpeechService, Target, Transcript,
};

/// How long the console waits for the first joint state before it calls the robot unreachable.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(20);

/// The robot's latest joint state, shared by the robot link with the reshaper's safety check.
pub type JointStates = watch::Receiver<Option<JointStateSample>>;

fn latest_joints(joints: Option<&JointStates>) -> Option<JointVector> {
    joints.and_then(|joints| joints.borrow().as_ref().map(|sample| sample.positions))
}

// --- reshaping ------------------------------------------------------------------------------------

/// The reshaping model on its own worker thread: loaded once, then one request after the other.
pub struct ModelReshaper {
    requests: mpsc::Sender<(ReshapeRequest, ActionSender)>,
}

impl ModelReshaper {
    /// Starts loading `models` on a worker thread (call [`ModelChoice::prepare`] first); requests
    /// wait for the load. When loading fails, every request is answered with the reason.
    pub fn start(models: ModelChoice, joints: Option<JointStates>, scene: Arc<Scene>) -> ModelReshaper {
        let (requests, inbox) = mpsc::channel::<(ReshapeRequest, ActionSender)>();
        std::thread::spawn(move || {
            let loaded = models.load_prepared().map_err(|error| format!("{error:#}"));
            // The scene's labels are embedded before the first command, not during it; a scene
            // the model cannot take is reported by the first request, so the result is dropped.
            if let Ok(reshaper) = &loaded {
                let _ = reshaper.warm_up(&scene);
            }
            for (request, reply) in inbox {
                let answer = match &loaded {
                    Ok(reshaper) => reshape(reshaper, &request, latest_joints(joints.as_ref())),
                    Err(reason) => Err(reason.clone()),
                };
                reply.send(match answer {
                    Ok(proposal) => Action::ProposalReady(request.id, proposal),
                    Err(reason) => Action::ReshapeFailed(request.id, reason),
                });
            }
        });
        ModelReshaper { requests }
    }
}

fn reshape(
    reshaper: &reshaper::model::Reshaper,
    request: &ReshapeRequest,
    joints: Option<JointVector>,
) -> Result<Proposal, String> {
    let checker = SafetyChecker::for_scene(&request.scene);
    let checked = propose(
        reshaper,
        &checker,
        &request.scene,
        &request.original,
        &request.command,
        request.target,
        joints.as_ref(),
    )
    .map_err(|error| format!("{error:#}"))?;
    let notes = checked.notes();
    let output = checked.reshape;
    let millis = |ms: f64| Duration::from_secs_f64(ms.max(0.0) / 1000.0);
    Ok(Proposal {
        original: output.original,
        reshaped: output.reshaped,
        target: (output.names_object && output.unknown_target.is_none())
            .then(|| Target { label: output.target.label, similarity: Some(f64::from(output.target.similarity)) }),
        unknown_target: output.unknown_target.as_ref().map(reshaper::model::UnknownTarget::message),
        notes,
        similarities: output
            .similarities
            .into_iter()
            .map(|similarity| Similarity { label: similarity.label, score: f64::from(similarity.similarity) })
            .collect(),
        safety: SafetyResult { violations: checked.safety.messages() },
        timing: ReshapeTiming {
            encode: millis(output.timing_ms.encode),
            decode: millis(output.timing_ms.decode),
            total: millis(output.timing_ms.total),
        },
    })
}

impl ReshapeService for ModelReshaper {
    fn reshape(&mut self, request: ReshapeRequest, reply: ActionSender) {
        let id = request.id;
        if self.requests.send((request, reply.clone())).is_err() {
            reply.send(Action::ReshapeFailed(id, "the reshaper's worker thread has stopped".to_string()));
        }
    }
}

// --- manual paths ---------------------------------------------------------------------------------

/// The Prog, Draw and Kinesthetic paths on their own worker thread, each checked for safety with
/// the robot's latest joints.
pub struct ManualPaths {
    requests: mpsc::Sender<(PlanRequest, ActionSender)>,
}

impl ManualPaths {
    /// Starts the worker thread.
    pub fn start(joints: Option<JointStates>) -> ManualPaths {
        let (requests, inbox) = mpsc::channel::<(PlanRequest, ActionSender)>();
        std::thread::spawn(move || {
            for (request, reply) in inbox {
                reply.send(match manual_proposal(&request, latest_joints(joints.as_ref())) {
                    Ok(proposal) => Action::ProposalReady(request.id, proposal),
                    Err(reason) => Action::ReshapeFailed(request.id, reason),
                });
            }
        });
        ManualPaths { requests }
    }
}

/// The path of a manual input and its safety verdict.
fn manual_proposal(request: &PlanRequest, joints: Option<JointVector>) -> Result<Proposal, String> {
    let started = Instant::now();
    let (scene, original) = (&request.scene, &request.original);
    let (reshaped, target) = match &request.input {
        ManualInput::Weights(weights) => {
            let target = (weights.distance != 0.0)
                .then(|| scene.objects.get(weights.target))
                .flatten()
                .map(|object| Target { label: object.label.clone(), similarity: None });
            (weighted_path(scene, original, weights), target)
        }
        ManualInput::Drawn(stroke) => (drawn_path(scene, original, stroke), None),
        ManualInput::Guided(recorded) => (guided_path(original, recorded), None),
    };
    let reshaped = reshaped.map_err(|error| error.to_string())?;
    let total = started.elapsed();
    let safety = SafetyChecker::for_scene(scene).check(original, &reshaped, joints.as_ref());
    Ok(Proposal {
        original: original.clone(),
        reshaped,
        target,
        similarities: Vec::new(),
        safety: SafetyResult { violations: safety.messages() },
        timing: ReshapeTiming { total, ..ReshapeTiming::default() },
        unknown_target: None,
        notes: Vec::new(),
    })
}

impl PathService for ManualPaths {
    fn plan(&mut self, request: PlanRequest, reply: ActionSender) {
        let id = request.id;
        if self.requests.send((request, reply.clone())).is_err() {
            reply.send(Action::ReshapeFailed(id, "the path worker thread has stopped".to_string()));
        }
    }
}

// --- kinesthetic teaching -------------------------------------------------------------------------

/// How far the flange moves before the recorder shows it again on the plot (m).
const LIVE_SPACING_M: f64 = 0.005;
/// How close the joint states must show the flange to where the hand left it (m).
const ARRIVED_M: f64 = 0.001;
/// How long to wait for the joint states to show it there.
const ARRIVAL_TIMEOUT: Duration = Duration::from_secs(2);
/// What the hand keys answer on a real robot.
const NO_SIMULATED_HAND: &str =
    "the hand keys push the simulated Panda only; guide the real arm by hand while recording";

/// The guiding hand (SimPanda's, when the robot is simulated) and a recorder of the robot's
/// `/joint_states`, which records a real arm just the same.
pub struct HandRecorder {
    hand: Option<HandGuide>,
    joints: JointStates,
    runtime: tokio::runtime::Handle,
    stop: Option<oneshot::Sender<()>>,
}

impl HandRecorder {
    /// A recorder of `joints`, with SimPanda's `hand` when there is one. Must be called inside a
    /// tokio runtime (the recording runs as its task).
    pub fn new(hand: Option<HandGuide>, joints: JointStates) -> HandRecorder {
        HandRecorder { hand, joints, runtime: tokio::runtime::Handle::current(), stop: None }
    }
}

/// The flange position of a joint state.
fn flange(kinematics: &PandaKinematics, sample: &JointStateSample) -> Point3 {
    kinematics.forward(&sample.positions).translation.vector.into()
}

impl GuideService for HandRecorder {
    fn push(&mut self, push: HandMove, reply: ActionSender) {
        let Some(hand) = self.hand.clone() else {
            reply.send(Action::GuideFailed(NO_SIMULATED_HAND.to_string()));
            return;
        };
        let order = match push {
            HandMove::By(offset) => HandPush::By(offset),
            HandMove::To(point) => HandPush::To(point),
        };
        if let Err(error) = hand.push(order) {
            reply.send(Action::GuideFailed(error.to_string()));
            return;
        }
        let mut joints = self.joints.clone();
        self.runtime.spawn(async move {
            let settled = hand.settled().await;
            if let Ok(HandState::Holding { position } | HandState::Blocked { position, .. }) = &settled {
                // Answer once /joint_states shows the arm there, so the recording and the next
                // safety check see where the hand left it.
                let kinematics = PandaKinematics::default();
                let arrived = joints.wait_for(|sample| {
                    sample.as_ref().is_some_and(|sample| {
                        reshaper::trajectory::distance(&flange(&kinematics, sample), position) < ARRIVED_M
                    })
                });
                let _ = tokio::time::timeout(ARRIVAL_TIMEOUT, arrived).await;
            }
            reply.send(match settled {
                Ok(HandState::Holding { position }) => Action::HandSettled(HandReport { position, blocked: None }),
                Ok(HandState::Blocked { position, reason }) => {
                    Action::HandSettled(HandReport { position, blocked: Some(reason) })
                }
                Ok(state) => Action::GuideFailed(format!("the hand let go of the arm ({state:?})")),
                Err(error) => Action::GuideFailed(error.to_string()),
            });
        });
    }

    fn start_recording(&mut self, reply: ActionSender) {
        if self.stop.as_ref().is_some_and(|running| !running.is_closed()) {
            return;
        }
        let (stop, mut stopped) = oneshot::channel();
        self.stop = Some(stop);
        let mut updates = self.joints.clone();
        self.runtime.spawn(async move {
            let kinematics = PandaKinematics::default();
            let mut recorded: Vec<Point3> = Vec::new();
            let mut shown: Option<Point3> = None;
            let mut record = |sample: Option<JointStateSample>, recorded: &mut Vec<Point3>| {
                let Some(sample) = sample else { return };
                let point = flange(&kinematics, &sample);
                recorded.push(point);
                if shown.is_none_or(|last| reshaper::trajectory::distance(&last, &point) >= LIVE_SPACING_M) {
                    shown = Some(point);
                    reply.send(Action::GuideSample(point));
                }
            };
            record(updates.borrow_and_update().clone(), &mut recorded);
            loop {
                tokio::select! {
                    changed = updates.changed() => {
                        if changed.is_err() {
                            reply.send(Action::GuideFailed("the robot's joint states stopped".to_string()));
                            return;
                        }
                        record(updates.borrow_and_update().clone(), &mut recorded);
                    }
                    _ = &mut stopped => break,
                }
            }
            record(updates.borrow().clone(), &mut recorded);
            reply.send(Action::Recorded(recorded));
        });
    }

    fn stop_recording(&mut self, reply: ActionSender) {
        match self.stop.take() {
            Some(stop) => {
                if stop.send(()).is_err() {
                    reply.send(Action::GuideFailed("the recording had already ended".to_string()));
                }
            }
            None => {
                reply.send(Action::GuideFailed("nothing was being recorded".to_string()));
            }
        }
    }
}

// --- robot ----------------------------------------------------------------------------------------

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

impl RobotService for LinkRobot {
    fn execute(&mut self, request: ExecuteRequest, reply: ActionSender) {
        let joints = self.link.joint_state().map(|sample| sample.positions);
        // Every accepted path keeps the scene path's start and goal, so it is the reference here.
        let report = self.checker.check(&self.scene_path, &request.trajectory, joints.as_ref());
        let mut violations = report.messages();
        if joints.is_none() {
            violations.push("the robot's joint state is unknown (is the robot connected?)".to_string());
        }
        let plan = match (violations.is_empty(), report.plan) {
            (true, Some(plan)) => plan,
            (_, plan) => {
                if plan.is_none() && violations.is_empty() {
                    violations.push("the path could not be planned for the robot".to_string());
                }
                reply.send(Action::Outcome(request.id, Outcome::Refused { violations }));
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

// --- speech ---------------------------------------------------------------------------------------

/// The whisper model and the scene's labels, loaded once on first use.
struct SpeechModel {
    model: Option<PathBuf>,
    labels: Vec<String>,
    transcriber: Option<speech::Transcriber>,
}

impl SpeechModel {
    fn new(model: Option<PathBuf>, scene: &Scene) -> SpeechModel {
        SpeechModel { model, labels: scene.labels().into_iter().map(str::to_owned).collect(), transcriber: None }
    }

    fn transcriber(&mut self) -> Result<&mut speech::Transcriber, String> {
        if self.transcriber.is_none() {
            let path = match &self.model {
                Some(path) => path.clone(),
                None => {
                    let store = model_store::ModelStore::open_default().map_err(|error| error.to_string())?;
                    speech::ensure_tiny_en_ggml(&store).map_err(|error| error.to_string())?
                }
            };
            let loaded = speech::Transcriber::load(&path, speech::TranscriberOptions::default())
                .map_err(|error| format!("loading the whisper model {}: {error}", path.display()))?;
            self.transcriber = Some(loaded);
        }
        self.transcriber.as_mut().ok_or_else(|| "the whisper model is not loaded".to_string())
    }

    fn transcribe(&mut self, samples: &[f32]) -> Result<Transcript, String> {
        let labels = self.labels.clone();
        let transcript = self.transcriber()?.transcribe(samples, &labels).map_err(|error| error.to_string())?;
        Ok(Transcript {
            text: transcript.text,
            heard: transcript.heard,
            corrections: transcript
                .corrections
                .into_iter()
                .map(|correction| Correction { heard: correction.heard, corrected: correction.corrected })
                .collect(),
        })
    }
}

fn answer(reply: &ActionSender, transcript: Result<Transcript, String>) {
    reply.send(match transcript {
        Ok(transcript) => Action::TranscriptReady(transcript),
        Err(reason) => Action::SpeechFailed(reason),
    });
}

/// What the microphone thread is told.
enum MicrophoneOrder {
    Start(ActionSender),
    Stop(ActionSender),
}

/// Push-to-talk on the default input device, transcribed with the scene's labels.
pub struct MicrophoneSpeech {
    orders: mpsc::Sender<MicrophoneOrder>,
}

impl MicrophoneSpeech {
    /// Starts the microphone thread (the device is opened on the first talk key).
    pub fn start(model: Option<PathBuf>, scene: &Scene) -> MicrophoneSpeech {
        let (orders, inbox) = mpsc::channel();
        let mut model = SpeechModel::new(model, scene);
        std::thread::spawn(move || {
            let mut recording: Option<speech::Recording> = None;
            for order in inbox {
                match order {
                    MicrophoneOrder::Start(reply) => {
                        let started = speech::Microphone::open(None).and_then(|microphone| microphone.start());
                        match started {
                            Ok(started) => recording = Some(started),
                            Err(error) => {
                                reply.send(Action::SpeechFailed(error.to_string()));
                            }
                        }
                    }
                    MicrophoneOrder::Stop(reply) => match recording.take() {
                        Some(started) => {
                            let samples = started.stop().map_err(|error| error.to_string());
                            answer(&reply, samples.and_then(|samples| model.transcribe(&samples)));
                        }
                        None => {
                            reply.send(Action::SpeechFailed("the microphone was not recording".to_string()));
                        }
                    },
                }
            }
        });
        MicrophoneSpeech { orders }
    }
}

impl SpeechService for MicrophoneSpeech {
    fn start_listening(&mut self, reply: ActionSender) {
        if self.orders.send(MicrophoneOrder::Start(reply.clone())).is_err() {
            reply.send(Action::SpeechFailed("the microphone thread has stopped".to_string()));
        }
    }

    fn stop_listening(&mut self, reply: ActionSender) {
        if self.orders.send(MicrophoneOrder::Stop(reply.clone())).is_err() {
            reply.send(Action::SpeechFailed("the microphone thread has stopped".to_string()));
        }
    }
}

/// Speech from WAV files, for headless scripts: the file queued with [`WavSpeech::queue`] is
/// "heard" when listening stops.
pub struct WavSpeech {
    next: Arc<Mutex<Option<PathBuf>>>,
    files: mpsc::Sender<(PathBuf, ActionSender)>,
}

/// Queues the WAV file the next push-to-talk hears; cheap to clone.
#[derive(Clone)]
pub struct WavQueue(Arc<Mutex<Option<PathBuf>>>);

impl WavQueue {
    /// The next push-to-talk hears `file`.
    pub fn queue(&self, file: PathBuf) {
        *self.0.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(file);
    }
}

impl WavSpeech {
    /// Starts the transcription thread; the whisper model is loaded on first use.
    pub fn start(model: Option<PathBuf>, scene: &Scene) -> (WavSpeech, WavQueue) {
        let (files, inbox) = mpsc::channel::<(PathBuf, ActionSender)>();
        let mut model = SpeechModel::new(model, scene);
        std::thread::spawn(move || {
            for (file, reply) in inbox {
                let samples = speech::load_wav(&file).map_err(|error| format!("{}: {error}", file.display()));
                answer(&reply, samples.and_then(|samples| model.transcribe(&samples)));
            }
        });
        let next = Arc::new(Mutex::new(None));
        (WavSpeech { next: next.clone(), files }, WavQueue(next))
    }
}

impl SpeechService for WavSpeech {
    fn start_listening(&mut self, _reply: ActionSender) {}

    fn stop_listening(&mut self, reply: ActionSender) {
        let file = self.next.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).take();
        match file {
            Some(file) => {
                if self.files.send((file, reply.clone())).is_err() {
                    reply.send(Action::SpeechFailed("the transcription thread has stopped".to_string()));
                }
            }
            None => {
                reply.send(Action::SpeechFailed("no WAV file was queued for this push-to-talk".to_string()));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use robot_link::isolation;

    use super::*;
    use crate::tui::action::ActionQueue;

    fn sim_args() -> RobotArgs {
        RobotArgs { robot: RobotChoice::Sim, ros_network: false, sim_time_scale: 4.0 }
    }

    /// Applies nothing: collects the robot's answers until `done` says stop (or 60 s pass).
    async fn answers_until(queue: &mut ActionQueue, done: impl Fn(&Action) -> bool) -> Vec<Action> {
        let mut seen = Vec::new();
        let deadline = tokio::time::Instant::now() + Duration::from_secs(60);
        while let Ok(Some(action)) = tokio::time::timeout_at(deadline, queue.next()).await {
            let stop = done(&action);
            seen.push(action);
            if stop {
                break;
            }
        }
        seen
    }

    #[test]
    fn the_robot_refuses_a_path_that_fails_the_last_safety_check_and_executes_a_safe_one() {
        let Some(_network) = isolation::private_network() else { return };
        let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().unwrap();
        let scene = Scene::demo();
        let path = scene.trajectory().unwrap().clone();
        let mut queue = ActionQueue::new();
        let mut robot = {
            let _entered = runtime.enter();
            LinkRobot::start(&sim_args(), &scene, &path, queue.sender()).unwrap()
        };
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
                ExecuteRequest { id: ExecutionId(1), trajectory: Trajectory::new(moved) },
                queue.sender(),
            );
            let refused = answers_until(&mut queue, |action| matches!(action, Action::Outcome(..))).await;
            assert!(
                matches!(refused.last(), Some(Action::Outcome(ExecutionId(1), Outcome::Refused { violations })) if !violations.is_empty()),
                "{refused:?}"
            );

            // The demo path itself keeps its clearances: it is executed.
            robot.execute(ExecuteRequest { id: ExecutionId(2), trajectory: path.clone() }, queue.sender());
            let executed = answers_until(&mut queue, |action| matches!(action, Action::Outcome(..))).await;
            assert!(
                matches!(executed.last(), Some(Action::Outcome(ExecutionId(2), Outcome::Succeeded { .. }))),
                "{executed:?}"
            );
            assert!(
                executed.iter().any(|action| matches!(action, Action::RobotFeedback(feedback) if feedback.tool_position.is_some())),
                "no feedback with a tool position: {executed:?}"
            );
        });
    }

    #[test]
    fn the_recorder_records_over_ros_the_path_the_simulated_hand_pushes_the_arm_along() {
        let Some(_network) = isolation::private_network() else { return };
        let runtime = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().unwrap();
        let scene = Scene::demo();
        let path = scene.trajectory().unwrap().clone();
        let mut queue = ActionQueue::new();
        let (robot, mut guide) = {
            let _entered = runtime.enter();
            let robot = LinkRobot::start(&sim_args(), &scene, &path, queue.sender()).unwrap();
            let guide = HandRecorder::new(robot.hand(), robot.joint_states());
            (robot, guide)
        };
        let (start, end) = ([0.42, -0.42, 0.20], [0.42, -0.22, 0.20]);
        runtime.block_on(async {
            answers_until(&mut queue, |action| matches!(action, Action::LinkChanged(LinkState::Connected { .. })))
                .await;
            guide.push(HandMove::To(start), queue.sender());
            let settled = answers_until(&mut queue, |action| matches!(action, Action::HandSettled(_))).await;
            assert!(
                matches!(settled.last(), Some(Action::HandSettled(HandReport { blocked: None, .. }))),
                "{settled:?}"
            );
            guide.start_recording(queue.sender());
            guide.push(HandMove::To(end), queue.sender());
            let pushed = answers_until(&mut queue, |action| matches!(action, Action::HandSettled(_))).await;
            guide.stop_recording(queue.sender());
            let answers = answers_until(&mut queue, |action| matches!(action, Action::Recorded(_))).await;
            let Some(Action::Recorded(recorded)) = answers.last() else { panic!("{answers:?}") };
            assert!(recorded.len() > 10, "{} samples", recorded.len());
            let near = |a: &Point3, b: &Point3| reshaper::trajectory::distance(a, b) < 0.002;
            assert!(near(&recorded[0], &start) && near(recorded.last().unwrap(), &end), "{recorded:?}");
            assert!(
                recorded.iter().all(|p| (p[0] - 0.42).abs() < 0.002 && (p[2] - 0.20).abs() < 0.002),
                "{recorded:?}"
            );
            assert!(
                pushed.iter().filter(|action| matches!(action, Action::GuideSample(_))).count() > 5,
                "the plot sees the path live while the hand pushes: {pushed:?}"
            );
        });
        drop(robot);
    }

    #[test]
    fn the_hand_keys_name_the_real_robot_case() {
        let (_, joints) = watch::channel(None);
        let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
        let _entered = runtime.enter();
        let mut guide = HandRecorder::new(None, joints);
        let mut queue = ActionQueue::new();
        guide.push(HandMove::By([0.02, 0.0, 0.0]), queue.sender());
        assert!(
            matches!(queue.try_next(), Some(Action::GuideFailed(reason)) if reason.contains("guide the real arm by hand"))
        );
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

    #[test]
    fn a_wav_push_to_talk_without_a_queued_file_says_so() {
        let (mut speech, _queue) = WavSpeech::start(None, &Scene::demo());
        let mut actions = ActionQueue::new();
        speech.start_listening(actions.sender());
        speech.stop_listening(actions.sender());
        assert!(matches!(actions.try_next(), Some(Action::SpeechFailed(reason)) if reason.contains("no WAV file")),);
    }
}
