//! Speech: push-to-talk on the microphone, or WAV files for headless scripts, transcribed with
//! the scene's labels.

use std::path::PathBuf;
use std::sync::mpsc;
use std::sync::{Arc, Mutex};

use reshaper::Scene;

use crate::core::action::Action;
use crate::core::boundary::SpeechService;
use crate::core::messages::{Correction, Transcript};
use crate::core::queue::ActionSender;

/// Where push-to-talk audio comes from in an interactive session.
pub const MICROPHONE_SOURCE: &str = "microphone";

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
                            answer(&reply, samples.and_then(|samples| model.transcribe(&samples, MICROPHONE_SOURCE)));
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
                let source = file.display().to_string();
                answer(&reply, samples.and_then(|samples| model.transcribe(&samples, &source)));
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
    use super::*;
    use crate::core::queue::ActionQueue;

    #[test]
    fn a_wav_push_to_talk_without_a_queued_file_says_so() {
        let (mut speech, _queue) = WavSpeech::start(None, &Scene::demo());
        let mut actions = ActionQueue::new();
        speech.start_listening(actions.sender());
        speech.stop_listening(actions.sender());
        assert!(matches!(actions.try_next(), Some(Action::SpeechFailed(reason)) if reason.contains("no WAV file")),);
    }
}
