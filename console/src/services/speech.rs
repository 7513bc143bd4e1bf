//! Speech: push-to-talk or hands-free listening on the microphone, or WAV files for headless
//! scripts (pushed to talk, or streamed through the same hands-free listener), transcribed with
//! the scene's labels.

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use reshaper::Scene;
use speech::endpoint::{EndpointSettings, FRAME_SAMPLES, ListenState};

use crate::core::action::{Action, ListenUpdate};
use crate::core::boundary::SpeechService;
use crate::core::messages::{Correction, Transcript};
use crate::core::queue::ActionSender;

/// Where push-to-talk audio comes from in an interactive session.
pub const MICROPHONE_SOURCE: &str = "microphone";

/// The console's transcriber options: the defaults, with every word of the reshaper's command
/// grammars and word readers in the command vocabulary (`reshaper::model::command_vocabulary`),
/// so that a command the reshaper understands reads as one.
pub fn transcriber_options() -> speech::TranscriberOptions {
    speech::TranscriberOptions { command_words: reshaper::model::command_vocabulary(), ..Default::default() }
}

/// The whisper model and the scene's labels, loaded once on first use.
struct SpeechModel {
    model: speech::WhisperModel,
    labels: Vec<String>,
    transcriber: Option<speech::Transcriber>,
}

impl SpeechModel {
    fn new(model: speech::WhisperModel, scene: &Scene) -> SpeechModel {
        SpeechModel { model, labels: scene.labels().into_iter().map(str::to_owned).collect(), transcriber: None }
    }

    fn transcriber(&mut self) -> Result<&mut speech::Transcriber, String> {
        if self.transcriber.is_none() {
            let path = self
                .model
                .ggml_path()
                .map_err(|error| format!("preparing the whisper model {}: {error}", self.model))?;
            let loaded = speech::Transcriber::load(&path, transcriber_options())
                .map_err(|error| format!("loading the whisper model {}: {error}", path.display()))?;
            self.transcriber = Some(loaded);
        }
        self.transcriber.as_mut().ok_or_else(|| "the whisper model is not loaded".to_string())
    }

    /// The transcript of `samples`, heard from `source`.
    fn transcribe(&mut self, samples: &[f32], source: &str) -> Result<Transcript, String> {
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
            source: source.to_string(),
            confidence: transcript.confidence,
            needs_confirmation: transcript.needs_confirmation,
        })
    }
}

/// How often hands-free listening reads the microphone.
const MICROPHONE_POLL: Duration = Duration::from_millis(30);
/// How often the level meter is updated at most.
const LEVEL_UPDATE: Duration = Duration::from_millis(100);

/// Hands-free listening on one stream: `next` gives the stream's next interleaved samples (`None`
/// at its end), `stopped` says whether the operator ended listening; the level and state go to
/// `reply` as they change. Returns the first utterance, or what was said before the stream ended
/// or listening stopped (`None` if nobody spoke).
fn listen_hands_free(
    listener: &mut speech::Listener,
    reply: &ActionSender,
    mut next: impl FnMut() -> Result<Option<Vec<f32>>, String>,
    mut stopped: impl FnMut() -> bool,
) -> Result<Option<Vec<f32>>, String> {
    let mut last_state = None;
    let mut last_update = Instant::now() - LEVEL_UPDATE;
    loop {
        if stopped() {
            return listener.finish().map_err(|error| error.to_string());
        }
        let Some(samples) = next()? else {
            return listener.finish().map_err(|error| error.to_string());
        };
        let mut utterances = listener.push(&samples).map_err(|error| error.to_string())?;
        let state = if utterances.is_empty() { listener.state() } else { ListenState::Ended };
        if last_state != Some(state) || last_update.elapsed() >= LEVEL_UPDATE {
            reply.send(Action::Listening(ListenUpdate { state, level_dbfs: listener.level_dbfs() }));
            (last_state, last_update) = (Some(state), Instant::now());
        }
        if !utterances.is_empty() {
            return Ok(Some(utterances.swap_remove(0)));
        }
    }
}

/// The transcript of a hands-free utterance, or why there is none.
fn heard_hands_free(
    model: &mut SpeechModel,
    utterance: Result<Option<Vec<f32>>, String>,
    source: &str,
) -> Result<Transcript, String> {
    match utterance? {
        Some(samples) => model.transcribe(&samples, source),
        None => Err(speech::SpeechError::NoSpeech.to_string()),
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

/// Push-to-talk or hands-free listening on the default input device, transcribed with the
/// scene's labels.
pub struct MicrophoneSpeech {
    orders: mpsc::Sender<MicrophoneOrder>,
}

/// Hands-free listening on the microphone until an utterance ends or a stop order comes.
fn hands_free_on_microphone(
    inbox: &mpsc::Receiver<MicrophoneOrder>,
    reply: &ActionSender,
) -> Result<Option<Vec<f32>>, String> {
    let recording = speech::Microphone::open(None).and_then(|microphone| microphone.start());
    let recording = recording.map_err(|error| error.to_string())?;
    let mut listener =
        speech::Listener::new(EndpointSettings::default(), recording.sample_rate(), recording.channels())
            .map_err(|error| error.to_string())?;
    let next = || {
        std::thread::sleep(MICROPHONE_POLL);
        recording.take_new().map(Some).map_err(|error| error.to_string())
    };
    let stopped = || matches!(inbox.try_recv(), Ok(MicrophoneOrder::Stop(_)) | Err(mpsc::TryRecvError::Disconnected));
    listen_hands_free(&mut listener, reply, next, stopped)
}

impl MicrophoneSpeech {
    /// Starts the microphone thread (the device is opened on the first talk key). With
    /// `hands_free`, the talk key starts listening and the capture starts on speech and ends after
    /// a short pause (the talk key again ends it at once); else the talk key starts and stops it.
    pub fn start(model: speech::WhisperModel, scene: &Scene, hands_free: bool) -> MicrophoneSpeech {
        let (orders, inbox) = mpsc::channel();
        let mut model = SpeechModel::new(model, scene);
        std::thread::spawn(move || {
            let mut recording: Option<speech::Recording> = None;
            while let Ok(order) = inbox.recv() {
                match order {
                    MicrophoneOrder::Start(reply) if hands_free => {
                        let utterance = hands_free_on_microphone(&inbox, &reply);
                        answer(&reply, heard_hands_free(&mut model, utterance, MICROPHONE_SOURCE));
                    }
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
                            answer(&reply, samples.and_then(|samples| model.transcribe(&samples, MICROPHONE_SOURCE)));
                        }
                        // A hands-free utterance that ended by itself before the stop came.
                        None if hands_free => {}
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

/// A WAV file queued for the next listening, and how it is heard.
#[derive(Debug, Clone)]
struct QueuedWav {
    file: PathBuf,
    /// Streamed through the hands-free listener when listening starts, instead of heard whole
    /// when push-to-talk stops.
    hands_free: bool,
}

/// Speech from WAV files, for headless scripts: the file queued with [`WavQueue::queue`] is
/// "heard" when listening stops; one queued with [`WavQueue::stream`] is streamed through the
/// hands-free listener when listening starts.
pub struct WavSpeech {
    next: Arc<Mutex<Option<QueuedWav>>>,
    files: mpsc::Sender<(QueuedWav, ActionSender)>,
}

/// Queues the WAV file the next listening hears; cheap to clone.
#[derive(Clone)]
pub struct WavQueue(Arc<Mutex<Option<QueuedWav>>>);

impl WavQueue {
    /// The next push-to-talk hears `file`.
    pub fn queue(&self, file: PathBuf) {
        self.put(QueuedWav { file, hands_free: false });
    }

    /// The next listening streams `file` through the hands-free listener, as a microphone would
    /// deliver it: the capture starts on its speech and ends after its pause.
    pub fn stream(&self, file: PathBuf) {
        self.put(QueuedWav { file, hands_free: true });
    }

    fn put(&self, queued: QueuedWav) {
        *self.0.lock().unwrap_or_else(|poisoned| poisoned.into_inner()) = Some(queued);
    }
}

/// `file` streamed in 20 ms pieces through a hands-free listener.
fn hands_free_on_file(file: &Path, reply: &ActionSender) -> Result<Option<Vec<f32>>, String> {
    let samples = speech::load_wav(file).map_err(|error| format!("{}: {error}", file.display()))?;
    let mut listener = speech::Listener::new(EndpointSettings::default(), speech::WHISPER_SAMPLE_RATE, 1)
        .map_err(|error| error.to_string())?;
    let mut pieces = samples.chunks(FRAME_SAMPLES).map(<[f32]>::to_vec);
    listen_hands_free(&mut listener, reply, || Ok(pieces.next()), || false)
}

impl WavSpeech {
    /// Starts the transcription thread; the whisper model is loaded on first use.
    pub fn start(model: speech::WhisperModel, scene: &Scene) -> (WavSpeech, WavQueue) {
        let (files, inbox) = mpsc::channel::<(QueuedWav, ActionSender)>();
        let mut model = SpeechModel::new(model, scene);
        std::thread::spawn(move || {
            for (queued, reply) in inbox {
                let source = queued.file.display().to_string();
                let transcript = if queued.hands_free {
                    heard_hands_free(&mut model, hands_free_on_file(&queued.file, &reply), &source)
                } else {
                    let samples =
                        speech::load_wav(&queued.file).map_err(|error| format!("{}: {error}", queued.file.display()));
                    samples.and_then(|samples| model.transcribe(&samples, &source))
                };
                answer(&reply, transcript);
            }
        });
        let next = Arc::new(Mutex::new(None));
        (WavSpeech { next: next.clone(), files }, WavQueue(next))
    }

    /// Hands the queued file (if `hands_free` matches how it was queued) to the thread.
    fn hear_queued(&mut self, reply: ActionSender, hands_free: bool) -> bool {
        let mut next = self.next.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        if next.as_ref().is_none_or(|queued| queued.hands_free != hands_free) {
            return false;
        }
        let Some(queued) = next.take() else { return false };
        if self.files.send((queued, reply.clone())).is_err() {
            reply.send(Action::SpeechFailed("the transcription thread has stopped".to_string()));
        }
        true
    }
}

impl SpeechService for WavSpeech {
    fn start_listening(&mut self, reply: ActionSender) {
        self.hear_queued(reply, true);
    }

    fn stop_listening(&mut self, reply: ActionSender) {
        if !self.hear_queued(reply.clone(), false) {
            reply.send(Action::SpeechFailed("no WAV file was queued for this push-to-talk".to_string()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::queue::ActionQueue;

    #[test]
    fn a_wav_push_to_talk_without_a_queued_file_says_so() {
        let (mut speech, _queue) = WavSpeech::start(speech::WhisperModel::TinyEn, &Scene::demo());
        let mut actions = ActionQueue::new();
        speech.start_listening(actions.sender());
        speech.stop_listening(actions.sender());
        assert!(matches!(actions.try_next(), Some(Action::SpeechFailed(reason)) if reason.contains("no WAV file")),);
    }

    /// The actions the service sends until the transcript or a failure, waiting up to a minute.
    fn until_transcript(actions: &mut ActionQueue) -> Vec<Action> {
        let deadline = Instant::now() + Duration::from_secs(60);
        let mut seen = Vec::new();
        while Instant::now() < deadline {
            match actions.try_next() {
                Some(action) => {
                    let done = matches!(action, Action::TranscriptReady(_) | Action::SpeechFailed(_));
                    seen.push(action);
                    if done {
                        break;
                    }
                }
                None => std::thread::sleep(Duration::from_millis(20)),
            }
        }
        seen
    }

    #[test]
    fn a_streamed_wav_is_heard_hands_free_from_speech_start_to_its_pause() {
        let (mut speech, queue) = WavSpeech::start(speech::WhisperModel::TinyEn, &Scene::demo());
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../recordings/cmd03.wav");
        queue.stream(file);
        let mut actions = ActionQueue::new();
        speech.start_listening(actions.sender());
        let seen = until_transcript(&mut actions);
        let states: Vec<ListenState> = seen
            .iter()
            .filter_map(|action| match action {
                Action::Listening(update) => Some(update.state),
                _ => None,
            })
            .collect();
        assert_eq!(states.first(), Some(&ListenState::Waiting), "{seen:?}");
        assert!(states.contains(&ListenState::Speaking), "{seen:?}");
        assert_eq!(states.last(), Some(&ListenState::Ended), "{seen:?}");
        match seen.last() {
            Some(Action::TranscriptReady(transcript)) => assert_eq!(transcript.text, "Go to the left."),
            other => panic!("no transcript: {other:?}"),
        }
    }
}
