//! The one place a console session is put together: the scene and its original path, the app,
//! the services behind its boundary, and the journal (session log and Rerun recording).
//! `sayshape console`, `sayshape run` and `sayshape bench console` all start here.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use anyhow::Context;
use reshaper::{Scene, Trajectory};

use crate::core::app::App;
use crate::core::boundary::{ReshapeService, Services, SpeechService};
use crate::core::queue::ActionQueue;
use crate::core::state::StudyLabels;
use crate::logs::Journal;
use crate::logs::rerun::LiveViewer;
use crate::logs::session::{Interface, SessionInfo};
use crate::pipeline::{ModelChoice, load_scene, original_trajectory};
use crate::services::{
    HandRecorder, LinkRobot, ManualPaths, MicrophoneSpeech, ModelReshaper, RobotArgs, WavQueue, WavSpeech,
};

/// The largest first trial number a session may start from (trial numbers count up from it).
pub const MAX_TRIAL: u32 = 1_000_000;

/// Where push-to-talk audio comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AudioInput {
    /// The default microphone (the interactive console), push-to-talk.
    Microphone,
    /// The default microphone, hands-free: capture starts on speech and ends after a pause.
    HandsFreeMicrophone,
    /// WAV files queued by a script.
    WavFiles,
}

/// The services a session runs with.
#[derive(Debug, Clone)]
pub struct ServiceOptions {
    /// The reshaping model (loaded only for the NL interface).
    pub models: ModelChoice,
    /// The robot.
    pub robot: RobotArgs,
    /// The whisper model (the store's tiny.en by default).
    pub whisper_model: speech::WhisperModel,
    /// Where push-to-talk audio comes from.
    pub audio: AudioInput,
}

/// Where a session's logs go.
#[derive(Debug, Clone)]
pub struct LogOptions {
    /// The directory of the session log and the recording.
    pub dir: PathBuf,
    /// Whether to stream the recording live.
    pub live: LiveViewer,
}

/// A console session, wired: everything `console` and `run` drive.
pub struct Console {
    /// The async runtime the robot link and the recorder run on.
    pub runtime: tokio::runtime::Runtime,
    /// The app.
    pub app: App,
    /// The queue the services answer on.
    pub queue: ActionQueue,
    /// The services.
    pub services: Services,
    /// The session log and recording.
    pub journal: Journal,
    /// The WAV files the next push-to-talk hears, when audio comes from files.
    pub wavs: Option<WavQueue>,
}

/// The scene, its original path and the study labels a session is about.
pub struct ConsoleBuilder {
    scene: Arc<Scene>,
    original: Trajectory,
    labels: StudyLabels,
}

impl ConsoleBuilder {
    /// A session on the scene file `scene` (the built-in demo when `None`) for `labels`; the
    /// first trial's number must be between 1 and [`MAX_TRIAL`].
    pub fn load(scene: Option<&Path>, labels: StudyLabels) -> anyhow::Result<ConsoleBuilder> {
        anyhow::ensure!(
            (1..=MAX_TRIAL).contains(&labels.first_trial),
            "the first trial's number must be between 1 and {MAX_TRIAL}, not {}",
            labels.first_trial
        );
        let scene = load_scene(scene)?;
        let original = original_trajectory(&scene)?;
        Ok(ConsoleBuilder { scene: Arc::new(scene), original, labels })
    }

    /// The app alone, without services or logs (benchmarks).
    pub fn app(&self) -> App {
        App::new(self.scene.clone(), self.original.clone(), self.labels.clone(), Instant::now())
    }

    /// Fetches what the services will need before a terminal UI takes the screen (the text
    /// encoder, for the NL interface).
    pub fn prepare(&self, services: &ServiceOptions) -> anyhow::Result<()> {
        if self.labels.interface == Interface::Nl {
            services.models.prepare()?;
        }
        Ok(())
    }

    /// Creates the logs, starts the services and the app.
    pub fn build(self, services: ServiceOptions, logs: &LogOptions) -> anyhow::Result<Console> {
        self.prepare(&services)?;
        let journal = Journal::create(&logs.dir, self.session_info(), &self.scene, &self.original, &logs.live)?;
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .enable_all()
            .build()
            .context("cannot start the async runtime")?;
        let queue = ActionQueue::new();
        let (services, wavs) = {
            let _entered = runtime.enter();
            self.start_services(services, &queue)?
        };
        Ok(Console { runtime, app: self.app(), queue, services, journal, wavs })
    }

    fn session_info(&self) -> SessionInfo {
        SessionInfo {
            participant: self.labels.participant.clone(),
            interface: self.labels.interface,
            first_trial: self.labels.first_trial,
            scene: self.scene.name.clone(),
        }
    }

    /// Starts every service; must run inside the tokio runtime (the robot link's tasks).
    fn start_services(
        &self,
        options: ServiceOptions,
        queue: &ActionQueue,
    ) -> anyhow::Result<(Services, Option<WavQueue>)> {
        let robot = LinkRobot::start(&options.robot, &self.scene, &self.original, queue.sender())?;
        let joints = robot.joint_states();
        let guide = HandRecorder::new(robot.hand(), joints.clone());
        let (speech, wavs): (Box<dyn SpeechService>, _) = match options.audio {
            AudioInput::Microphone | AudioInput::HandsFreeMicrophone => {
                let hands_free = options.audio == AudioInput::HandsFreeMicrophone;
                (Box::new(MicrophoneSpeech::start(options.whisper_model, &self.scene, hands_free)), None)
            }
            AudioInput::WavFiles => {
                let (speech, wavs) = WavSpeech::start(options.whisper_model, &self.scene);
                (Box::new(speech), Some(wavs))
            }
        };
        // The model loads only for the interface that uses it.
        let reshaper = (self.labels.interface == Interface::Nl).then(|| {
            Box::new(ModelReshaper::start(options.models, Some(joints.clone()), self.scene.clone()))
                as Box<dyn ReshapeService>
        });
        let services = Services {
            reshaper,
            paths: Some(Box::new(ManualPaths::start(Some(joints), self.scene.clone()))),
            guide: Some(Box::new(guide)),
            speech: Some(speech),
            robot: Some(Box::new(robot)),
        };
        Ok((services, wavs))
    }
}
