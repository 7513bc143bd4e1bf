//! Speech on the screen: a low-confidence transcript is never reshaped until the operator
//! confirms, edits or repeats it ("did you say …?", with the keys of the key table), and
//! hands-free listening shows its state and level meter.

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use speech::endpoint::ListenState;

use super::keys::KeyConfig;
use super::screen::Screen;
use super::tests::demo_app;
use crate::core::action::{Action, Effect, ListenUpdate};
use crate::core::driver::Reducer;
use crate::core::messages::{LinkState, Transcript};
use crate::core::state::SpeechState;

/// The demo console, connected, with every effect it asked for.
struct Console {
    screen: Screen,
    effects: Vec<Effect>,
}

impl Console {
    fn new() -> Console {
        let mut console = Console { screen: demo_app(KeyConfig::default()), effects: Vec::new() };
        console.apply(Action::LinkChanged(LinkState::Connected { peer: "SimPanda".into() }));
        console
    }

    fn apply(&mut self, action: Action) {
        if let Some(effect) = self.screen.update(action).effect {
            self.effects.push(effect);
        }
    }

    fn key(&mut self, code: KeyCode, modifiers: KeyModifiers) {
        if let Some(action) = self.screen.handle_key(KeyEvent::new(code, modifiers)) {
            self.apply(action);
        }
    }

    /// The command texts sent to the reshaper so far.
    fn reshaped(&self) -> Vec<String> {
        let requests = self.effects.iter().filter_map(|effect| match effect {
            Effect::Reshape(request) => Some(request.command.clone()),
            _ => None,
        });
        requests.collect()
    }

    fn text_on_screen(&self) -> String {
        let Ok(mut terminal) = Terminal::new(TestBackend::new(200, 48));
        terminal.draw(|frame| self.screen.draw(frame)).unwrap();
        let buffer = terminal.backend().buffer();
        buffer.content().iter().map(|cell| cell.symbol()).collect()
    }
}

fn heard(text: &str, confidence: f32) -> Action {
    Action::TranscriptReady(Transcript {
        text: text.into(),
        heard: text.into(),
        corrections: Vec::new(),
        source: "microphone".into(),
        confidence,
        needs_confirmation: confidence < speech::CONFIDENCE_THRESHOLD,
    })
}

#[test]
fn a_low_confidence_transcript_asks_and_is_reshaped_only_once_confirmed() {
    let mut console = Console::new();
    console.apply(heard("Board a little towards the mug.", 0.12));
    assert!(matches!(console.screen.state().speech, SpeechState::Asking(_)));
    assert_eq!(console.screen.command_text(), "", "the transcript is not put up to submit");
    assert!(console.text_on_screen().contains("did you say \"Board a little towards the mug.\"?"));
    // Typing keys other than the answers does nothing to it; Enter confirms.
    console.key(KeyCode::Enter, KeyModifiers::NONE);
    assert_eq!(console.reshaped(), vec!["Board a little towards the mug.".to_string()]);
    assert!(matches!(console.screen.state().speech, SpeechState::Heard(_)));
}

#[test]
fn edit_puts_the_transcript_in_the_command_line_and_repeat_listens_again() {
    let mut console = Console::new();
    console.apply(heard("Move closer to the model.", 0.2));
    console.key(KeyCode::Char('e'), KeyModifiers::NONE);
    assert_eq!(console.screen.command_text(), "Move closer to the model.");
    assert!(console.reshaped().is_empty(), "editing submits nothing");

    console.apply(heard("Go higher, mid.", 0.3));
    console.key(KeyCode::Char('t'), KeyModifiers::CONTROL);
    assert_eq!(console.effects.last(), Some(&Effect::StartListening));
    assert_eq!(console.screen.state().speech, SpeechState::Listening);

    console.apply(heard("Go higher, mid.", 0.3));
    console.key(KeyCode::Esc, KeyModifiers::NONE);
    assert_eq!(console.screen.state().speech, SpeechState::Idle);
    assert!(console.reshaped().is_empty(), "nothing asked about was reshaped");
}

#[test]
fn a_confident_transcript_goes_into_the_command_line_without_asking() {
    let mut console = Console::new();
    console.apply(heard("Stay away from the kettle.", 0.95));
    assert!(matches!(console.screen.state().speech, SpeechState::Heard(_)));
    assert_eq!(console.screen.command_text(), "Stay away from the kettle.");
}

#[test]
fn hands_free_listening_shows_its_state_and_level_until_the_pause_ends_it() {
    let mut console = Console::new();
    console.key(KeyCode::Char('t'), KeyModifiers::CONTROL);
    let listening = |state, level_dbfs| Action::Listening(ListenUpdate { state, level_dbfs });
    console.apply(listening(ListenState::Waiting, -57.0));
    assert!(console.text_on_screen().contains("hands-free: waiting for speech ░░░░░░░░░░ -57 dB"));
    console.apply(listening(ListenState::Speaking, -21.0));
    assert_eq!(console.screen.state().speech, SpeechState::HandsFree { speaking: true, level_dbfs: -21.0 });
    assert!(console.text_on_screen().contains("hearing speech, pause to end ██████░░░░ -21 dB"));
    console.apply(listening(ListenState::Ended, -60.0));
    assert_eq!(console.screen.state().speech, SpeechState::Transcribing);
    // A late level update after the transcript changes nothing.
    console.apply(heard("Stay away from the kettle.", 0.95));
    console.apply(listening(ListenState::Waiting, -50.0));
    assert!(matches!(console.screen.state().speech, SpeechState::Heard(_)));
}
