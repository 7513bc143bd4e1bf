//! The questionnaire popup: open while the app says the questionnaire is due; it owns only the
//! answers typed so far and the highlighted item, and hands them to the app when all are given.

use std::sync::Arc;

use crossterm::event::{KeyCode, KeyEvent};
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};

use crate::core::action::Action;
use crate::core::state::ConsoleState;
use crate::strings;
use crate::tui::keys::{KeyCommand, KeyConfig};

/// The questionnaire popup.
#[derive(Debug)]
pub struct QuestionnairePopup {
    keys: Arc<KeyConfig>,
    answers: Vec<Option<u8>>,
    current: usize,
}

impl QuestionnairePopup {
    /// A popup using the key table's questionnaire keys.
    pub fn new(keys: Arc<KeyConfig>) -> QuestionnairePopup {
        QuestionnairePopup { keys, answers: Vec::new(), current: 0 }
    }

    /// The answer to a key: a digit on the scale answers the highlighted item and moves on; the
    /// submit key hands every answer to the app once all are given.
    pub fn handle_key(&mut self, key: &KeyEvent, state: &ConsoleState) -> Option<Action> {
        let questionnaire = &state.study.questionnaire;
        let count = questionnaire.items.len();
        self.answers.resize(count, None);
        let [min, max] = questionnaire.scale;
        if let KeyCode::Char(digit) = key.code
            && let Some(value) = digit.to_digit(10).and_then(|value| u8::try_from(value).ok())
            && (min..=max).contains(&value)
            && key.modifiers.is_empty()
        {
            self.answers[self.current] = Some(value);
            self.current = (self.current + 1).min(count.saturating_sub(1));
        } else if self.keys.matches(KeyCommand::RateNext, key) {
            self.current = (self.current + 1).min(count.saturating_sub(1));
        } else if self.keys.matches(KeyCommand::RatePrevious, key) {
            self.current = self.current.saturating_sub(1);
        } else if self.keys.matches(KeyCommand::RateSubmit, key) {
            let values: Option<Vec<u8>> = self.answers.iter().copied().collect();
            match values {
                Some(values) => {
                    (self.answers, self.current) = (Vec::new(), 0);
                    return Some(Action::Rate(values));
                }
                None => self.current = self.answers.iter().position(Option::is_none).unwrap_or(0),
            }
        }
        None
    }

    /// Draws the popup over `area` when the questionnaire is due.
    pub fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState) {
        if !state.study.rating_due {
            return;
        }
        let questionnaire = &state.study.questionnaire;
        let [min, max] = questionnaire.scale;
        let mut lines = vec![
            Line::from(format!("{} {min}–{max}", strings::QUESTIONNAIRE_HOW)),
            Line::from(strings::QUESTIONNAIRE_SCALE_ENDS),
        ];
        for (index, item) in questionnaire.items.iter().enumerate() {
            let answer = self.answers.get(index).copied().flatten();
            let answer = answer.map_or_else(|| strings::QUESTIONNAIRE_UNANSWERED.to_owned(), |value| value.to_string());
            let style = if index == self.current {
                Style::new().fg(Color::Black).bg(Color::Yellow).add_modifier(Modifier::BOLD)
            } else {
                Style::new()
            };
            lines.push(Line::from(vec![Span::styled(format!("{}. {} [{answer}]", index + 1, item.wording), style)]));
        }
        let width = area.width.saturating_sub(4).min(72);
        let inner = usize::from(width.saturating_sub(2)).max(1);
        let rows: usize = lines.iter().map(|line| line.width().div_ceil(inner).max(1)).sum();
        let height = u16::try_from(rows + 2).unwrap_or(u16::MAX).min(area.height);
        let popup =
            Rect { x: area.x + (area.width - width) / 2, y: area.y + (area.height - height) / 2, width, height };
        let block = Block::bordered().title(format!(" {} ", strings::QUESTIONNAIRE_TITLE));
        frame.render_widget(Clear, popup);
        frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: true }).block(block), popup);
    }
}
