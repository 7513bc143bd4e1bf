//! The NL interface: typed and spoken commands, editing a command, and naming the object meant
//! when the command's was not in the scene.

use super::{App, Update};
use crate::core::action::{Effect, ListenUpdate, TranscriptAnswer};
use crate::core::messages::{RequestId, ReshapeRequest, Transcript};
use crate::core::state::SpeechState;
use crate::logs::session::{CommandInput, Event, NameCorrection};
use crate::strings;

impl App {
    pub(super) fn submit(&mut self, command: String) -> Update {
        let command = command.trim().to_string();
        if command.is_empty() {
            self.state.say(strings::STATUS_EMPTY_COMMAND);
            return Update::default();
        }
        let Some(id) = self.start_request(command.clone()) else { return Update::default() };
        let spoken = self.spoken.take().is_some_and(|spoken| spoken == command);
        let update = Update::effect(Some(self.reshape_request(id, command.clone(), None)));
        if spoken {
            // Already logged as an audio command and its transcript.
            update
        } else {
            update.logged(Event::Command { input: CommandInput::Typed { text: command } })
        }
    }

    fn reshape_request(&self, id: RequestId, command: String, target: Option<usize>) -> Effect {
        Effect::Reshape(ReshapeRequest {
            id,
            original: self.state.history.current().trajectory.clone(),
            original_speed: self.state.history.current().speed.clone(),
            command,
            target,
        })
    }

    pub(super) fn heard(&mut self, transcript: Transcript) -> Update {
        let log = vec![
            Event::Command { input: CommandInput::Audio { file: transcript.source.clone() } },
            Event::Transcript {
                heard: transcript.heard.clone(),
                corrected: transcript.text.clone(),
                corrections: transcript
                    .corrections
                    .iter()
                    .map(|correction| NameCorrection {
                        heard: correction.heard.clone(),
                        corrected: correction.corrected.clone(),
                    })
                    .collect(),
            },
        ];
        if transcript.needs_confirmation {
            self.state.say(format!("{} \"{}\"?", strings::SPEECH_ASK, transcript.text));
            self.state.speech = SpeechState::Asking(transcript);
            return Update { log, ..Update::default() };
        }
        self.spoken = Some(transcript.text.trim().to_string());
        let command_line = Some(transcript.text.clone());
        self.state.speech = SpeechState::Heard(transcript);
        Update { log, command_line, ..Update::default() }
    }

    /// The operator's answer to "did you say …?"; nothing happens unless a transcript is asked
    /// about. Only a confirmed transcript is reshaped as it is.
    pub(super) fn answer_transcript(&mut self, answer: TranscriptAnswer) -> Update {
        let SpeechState::Asking(transcript) = &self.state.speech else { return Update::default() };
        let transcript = transcript.clone();
        match answer {
            TranscriptAnswer::Confirm => {
                self.spoken = Some(transcript.text.trim().to_string());
                let text = transcript.text.clone();
                self.state.speech = SpeechState::Heard(transcript);
                self.submit(text)
            }
            TranscriptAnswer::Edit => {
                self.spoken = Some(transcript.text.trim().to_string());
                let command_line = Some(transcript.text.clone());
                self.state.speech = SpeechState::Heard(transcript);
                self.state.say(strings::STATUS_EDIT);
                Update { command_line, ..Update::default() }
            }
            TranscriptAnswer::Repeat => {
                self.state.speech = SpeechState::Listening;
                Update::effect(Some(Effect::StartListening))
            }
            TranscriptAnswer::Discard => {
                self.state.speech = SpeechState::Idle;
                Update::default()
            }
        }
    }

    pub(super) fn speech_failed(&mut self, reason: String) -> Update {
        self.state.speech = SpeechState::Failed(reason);
        Update::default()
    }

    /// Hands-free listening moved on; ignored unless the console is listening.
    pub(super) fn listening(&mut self, update: ListenUpdate) -> Update {
        if !matches!(self.state.speech, SpeechState::Listening | SpeechState::HandsFree { .. }) {
            return Update::default();
        }
        self.state.speech = match update.state {
            speech::endpoint::ListenState::Waiting => {
                SpeechState::HandsFree { speaking: false, level_dbfs: update.level_dbfs }
            }
            speech::endpoint::ListenState::Speaking => {
                SpeechState::HandsFree { speaking: true, level_dbfs: update.level_dbfs }
            }
            speech::endpoint::ListenState::Ended => SpeechState::Transcribing,
        };
        Update::default()
    }

    pub(super) fn talk(&mut self) -> Option<Effect> {
        match self.state.speech {
            SpeechState::Listening | SpeechState::HandsFree { .. } => {
                self.state.speech = SpeechState::Transcribing;
                Some(Effect::StopListening)
            }
            SpeechState::Transcribing => {
                self.state.say(strings::STATUS_STILL_TRANSCRIBING);
                None
            }
            _ => {
                self.state.speech = SpeechState::Listening;
                Some(Effect::StartListening)
            }
        }
    }

    pub(super) fn edit_command(&mut self) -> Update {
        if self.state.study.interface != crate::logs::session::Interface::Nl {
            return Update::default();
        }
        let iteration = self.iteration();
        match self.take_pending() {
            Some(command) => {
                self.state.say(strings::STATUS_EDIT);
                Update { command_line: Some(command), ..Update::default() }.logged(Event::Reject { iteration })
            }
            None => Update::default(),
        }
    }

    /// The operator's answer to "no such object": the same command again, about scene object
    /// `index`, as part of the same iteration.
    pub(super) fn pick_target(&mut self, index: usize) -> Update {
        let asks = self.state.pending().is_some_and(|proposal| proposal.unknown_target.is_some());
        let Some(object) = self.state.scene.objects.get(index).map(|object| object.label.clone()) else {
            return Update::default();
        };
        if !asks {
            return Update::default();
        }
        let Some(command) = self.take_pending() else { return Update::default() };
        let iteration = self.iteration();
        let id = self.await_answer(command.clone());
        self.state.say(format!("{} '{object}'", strings::STATUS_TARGET_PICKED));
        Update::effect(Some(self.reshape_request(id, command, Some(index))))
            .logged(Event::TargetPicked { iteration, object })
    }
}
