//! The command line: typed commands with a history (↑/↓), and the push-to-talk status.

use std::sync::Arc;

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Frame;
use ratatui::layout::{Position, Rect};
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph};

use super::{Component, with_status};
use crate::core::action::{Action, TranscriptAnswer};
use crate::core::state::{ConsoleState, SpeechState};
use crate::strings;
use crate::tui::keys::{KeyCommand, KeyConfig};

/// The command line.
#[derive(Debug)]
pub struct CommandLine {
    keys: Arc<KeyConfig>,
    input: Vec<char>,
    cursor: usize,
    submitted: Vec<String>,
    /// While recalling: the index into `submitted`, and the text that was being typed.
    recalling: Option<(usize, Vec<char>)>,
}

impl CommandLine {
    /// An empty command line with no history.
    pub fn new(keys: Arc<KeyConfig>) -> CommandLine {
        CommandLine { keys, input: Vec::new(), cursor: 0, submitted: Vec::new(), recalling: None }
    }

    /// The text being typed.
    pub fn text(&self) -> String {
        self.input.iter().collect()
    }

    /// Replaces the text (a transcript, or a command to edit), with the cursor at its end.
    pub fn set_text(&mut self, text: &str) {
        self.input = text.chars().collect();
        self.cursor = self.input.len();
        self.recalling = None;
    }

    fn submit(&mut self) -> Option<Action> {
        let text = self.text();
        if text.trim().is_empty() {
            return None;
        }
        if self.submitted.last() != Some(&text) {
            self.submitted.push(text.clone());
        }
        self.set_text("");
        Some(Action::Submit(text))
    }

    fn recall_older(&mut self) {
        let index = match &self.recalling {
            Some((0, _)) => return,
            Some((index, _)) => index - 1,
            None if self.submitted.is_empty() => return,
            None => {
                self.recalling = Some((self.submitted.len(), self.input.clone()));
                self.submitted.len() - 1
            }
        };
        self.show_recalled(index);
    }

    fn recall_newer(&mut self) {
        let Some((index, draft)) = &self.recalling else { return };
        if index + 1 >= self.submitted.len() {
            let draft = draft.clone();
            self.set_text(&draft.iter().collect::<String>());
        } else {
            self.show_recalled(index + 1);
        }
    }

    fn show_recalled(&mut self, index: usize) {
        let draft = self.recalling.take().map(|(_, draft)| draft).unwrap_or_default();
        self.input = self.submitted[index].chars().collect();
        self.cursor = self.input.len();
        self.recalling = Some((index, draft));
    }

    fn edit(&mut self, key: &KeyEvent) -> bool {
        if key.modifiers.intersects(KeyModifiers::CONTROL | KeyModifiers::ALT) {
            return false;
        }
        match key.code {
            KeyCode::Char(c) => {
                self.input.insert(self.cursor, c);
                self.cursor += 1;
            }
            KeyCode::Backspace if self.cursor > 0 => {
                self.cursor -= 1;
                self.input.remove(self.cursor);
            }
            KeyCode::Delete if self.cursor < self.input.len() => {
                self.input.remove(self.cursor);
            }
            KeyCode::Left => self.cursor = self.cursor.saturating_sub(1),
            KeyCode::Right => self.cursor = (self.cursor + 1).min(self.input.len()),
            KeyCode::Home => self.cursor = 0,
            KeyCode::End => self.cursor = self.input.len(),
            KeyCode::Backspace | KeyCode::Delete => {}
            _ => return false,
        }
        true
    }

    /// The keys that answer "did you say …?" and their answers.
    const ANSWER_KEYS: [(KeyCommand, TranscriptAnswer); 4] = [
        (KeyCommand::Send, TranscriptAnswer::Confirm),
        (KeyCommand::Edit, TranscriptAnswer::Edit),
        (KeyCommand::Talk, TranscriptAnswer::Repeat),
        (KeyCommand::Reject, TranscriptAnswer::Discard),
    ];

    /// The answer `key` gives to "did you say …?" while a transcript is asked about.
    pub fn answer_key(&self, key: &KeyEvent) -> Option<Action> {
        Self::ANSWER_KEYS
            .iter()
            .find(|(command, _)| self.keys.matches(*command, key))
            .map(|(_, answer)| Action::AnswerTranscript(*answer))
    }

    fn speech_line(&self, speech: &SpeechState) -> Option<Line<'static>> {
        let (text, colour) = match speech {
            SpeechState::Idle => return None,
            SpeechState::Listening => (strings::SPEECH_LISTENING.to_string(), Color::Red),
            SpeechState::Transcribing => (strings::SPEECH_TRANSCRIBING.to_string(), Color::Yellow),
            SpeechState::HandsFree { speaking, level_dbfs } => {
                let (what, colour) = if *speaking {
                    (strings::SPEECH_HANDS_FREE_SPEAKING, Color::Red)
                } else {
                    (strings::SPEECH_HANDS_FREE_WAITING, Color::Green)
                };
                (format!("{what} {} {level_dbfs:.0} dB", level_meter(*level_dbfs)), colour)
            }
            SpeechState::Heard(transcript) => {
                let corrections: Vec<String> =
                    transcript.corrections.iter().map(|c| format!("\"{}\" → \"{}\"", c.heard, c.corrected)).collect();
                let mut text = format!("{}: \"{}\"", strings::SPEECH_HEARD, transcript.heard);
                if !corrections.is_empty() {
                    text = format!("{text} ({})", corrections.join(", "));
                }
                (text, Color::Gray)
            }
            SpeechState::Failed(reason) => (format!("{}: {reason}", strings::SPEECH_FAILED), Color::Red),
            SpeechState::Asking(transcript) => {
                let answers: Vec<String> = Self::ANSWER_KEYS
                    .iter()
                    .zip(strings::SPEECH_ASK_ANSWERS)
                    .map(|((command, _), answer)| format!("{}: {answer}", self.keys.keys_of(*command)))
                    .collect();
                let question = format!("{} \"{}\"? {}", strings::SPEECH_ASK, transcript.text, answers.join(" · "));
                (question, Color::Yellow)
            }
        };
        Some(Line::styled(format!(" {text} "), Style::new().fg(colour)).right_aligned())
    }
}

/// Cells of the level meter; each stands for 6 dB, from -60 dBFS up.
const METER_CELLS: usize = 10;

/// A bar of [`METER_CELLS`] cells, as many full as the level reaches above -60 dBFS.
fn level_meter(level_dbfs: f32) -> String {
    let full = ((level_dbfs + 60.0) / 6.0).clamp(0.0, METER_CELLS as f32) as usize;
    format!("{}{}", "█".repeat(full), "░".repeat(METER_CELLS - full))
}

impl Component for CommandLine {
    fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState) {
        let mut block = Block::bordered().title(format!(" {} ", strings::COMMAND_TITLE));
        if let Some(speech) = self.speech_line(&state.speech) {
            block = block.title(speech);
        }
        block = with_status(block, state, &self.keys);
        let inner = block.inner(area);
        let prompt_width = strings::COMMAND_PROMPT.chars().count();
        let room = usize::from(inner.width).saturating_sub(prompt_width + 1);
        let first_shown = self.cursor.saturating_sub(room);
        let shown: String = self.input[first_shown..].iter().take(room + 1).collect();
        let line = if self.input.is_empty() {
            Line::from(vec![
                Span::raw(strings::COMMAND_PROMPT),
                Span::styled(strings::COMMAND_HINT, Style::new().fg(Color::DarkGray)),
            ])
        } else {
            Line::from(vec![Span::raw(strings::COMMAND_PROMPT), Span::raw(shown)])
        };
        frame.render_widget(Paragraph::new(line).block(block), area);
        if inner.width > 0 && inner.height > 0 {
            let column = prompt_width + self.cursor - first_shown;
            let x = inner.x.saturating_add(u16::try_from(column).unwrap_or(u16::MAX)).min(inner.right() - 1);
            frame.set_cursor_position(Position::new(x, inner.y));
        }
    }

    fn handle_key(&mut self, key: &KeyEvent) -> Option<Action> {
        if self.keys.matches(KeyCommand::Submit, key) {
            return self.submit();
        }
        if self.keys.matches(KeyCommand::Talk, key) {
            return Some(Action::Talk);
        }
        if self.keys.matches(KeyCommand::HistoryOlder, key) {
            self.recall_older();
        } else if self.keys.matches(KeyCommand::HistoryNewer, key) {
            self.recall_newer();
        } else if self.edit(key) {
            self.recalling = None;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line() -> CommandLine {
        CommandLine::new(Arc::new(KeyConfig::default()))
    }

    fn press(line: &mut CommandLine, code: KeyCode) -> Option<Action> {
        line.handle_key(&KeyEvent::new(code, KeyModifiers::NONE))
    }

    fn type_text(line: &mut CommandLine, text: &str) {
        for c in text.chars() {
            press(line, KeyCode::Char(c));
        }
    }

    #[test]
    fn enter_submits_the_typed_text_and_clears_the_line() {
        let mut command = line();
        type_text(&mut command, "closer to the bottle");
        assert_eq!(press(&mut command, KeyCode::Enter), Some(Action::Submit("closer to the bottle".into())));
        assert_eq!(command.text(), "");
    }

    #[test]
    fn enter_on_blank_text_submits_nothing() {
        let mut command = line();
        type_text(&mut command, "   ");
        assert_eq!(press(&mut command, KeyCode::Enter), None);
    }

    #[test]
    fn up_recalls_older_commands_and_down_returns_to_the_draft() {
        let mut command = line();
        for text in ["first", "second"] {
            type_text(&mut command, text);
            press(&mut command, KeyCode::Enter);
        }
        type_text(&mut command, "dra");
        press(&mut command, KeyCode::Up);
        assert_eq!(command.text(), "second");
        press(&mut command, KeyCode::Up);
        assert_eq!(command.text(), "first");
        press(&mut command, KeyCode::Up);
        assert_eq!(command.text(), "first", "the oldest command stays");
        press(&mut command, KeyCode::Down);
        assert_eq!(command.text(), "second");
        press(&mut command, KeyCode::Down);
        assert_eq!(command.text(), "dra");
    }

    #[test]
    fn editing_keys_move_the_cursor_and_delete_around_it() {
        let mut command = line();
        type_text(&mut command, "abd");
        press(&mut command, KeyCode::Left);
        type_text(&mut command, "c");
        assert_eq!(command.text(), "abcd");
        press(&mut command, KeyCode::Home);
        press(&mut command, KeyCode::Delete);
        press(&mut command, KeyCode::End);
        press(&mut command, KeyCode::Backspace);
        assert_eq!(command.text(), "bc");
    }

    #[test]
    fn the_talk_key_asks_for_speech() {
        let mut command = line();
        let talk = KeyEvent::new(KeyCode::Char('t'), KeyModifiers::CONTROL);
        assert_eq!(command.handle_key(&talk), Some(Action::Talk));
        assert_eq!(command.text(), "", "Ctrl-T is not typed");
    }
}
