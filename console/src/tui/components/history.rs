//! The accepted paths, newest last, with the current original marked; handles undo and redo.

use std::sync::Arc;

use crossterm::event::KeyEvent;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::{Block, Paragraph};

use super::Component;
use crate::core::action::Action;
use crate::core::state::ConsoleState;
use crate::strings;
use crate::tui::keys::{KeyCommand, KeyConfig};

/// The history panel.
#[derive(Debug)]
pub struct HistoryPanel {
    keys: Arc<KeyConfig>,
}

impl HistoryPanel {
    /// A history panel using the key table's undo and redo keys.
    pub fn new(keys: Arc<KeyConfig>) -> HistoryPanel {
        HistoryPanel { keys }
    }
}

/// `text` cut to `width` characters, its end replaced by an ellipsis when it was cut.
fn fit(text: String, width: usize) -> String {
    if text.chars().count() <= width {
        return text;
    }
    let kept: String = text.chars().take(width.saturating_sub(1)).collect();
    format!("{kept}{}", strings::ELLIPSIS)
}

impl Component for HistoryPanel {
    fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState) {
        let history = &state.history;
        let current = history.current_index();
        let block = Block::bordered().title(format!(" {} ", strings::HISTORY_TITLE));
        let width = usize::from(block.inner(area).width);
        let lines: Vec<Line> = history
            .entries()
            .iter()
            .enumerate()
            .map(|(index, entry)| {
                let name =
                    entry.command.as_deref().map_or(strings::HISTORY_SCENE_PATH.to_string(), |c| format!("\"{c}\""));
                let marker = if index == current { "▶" } else { " " };
                let style = match index.cmp(&current) {
                    std::cmp::Ordering::Equal => Style::new().add_modifier(Modifier::BOLD),
                    std::cmp::Ordering::Less => Style::new(),
                    std::cmp::Ordering::Greater => Style::new().fg(Color::DarkGray),
                };
                Line::styled(fit(format!("{marker} {index} {name}"), width), style)
            })
            .collect();
        let rows = usize::from(block.inner(area).height);
        let first_shown = (current + 1).saturating_sub(rows).min(lines.len().saturating_sub(rows));
        let shown: Vec<Line> = lines.into_iter().skip(first_shown).collect();
        frame.render_widget(Paragraph::new(shown).block(block), area);
    }

    fn handle_key(&mut self, key: &KeyEvent) -> Option<Action> {
        if self.keys.matches(KeyCommand::Undo, key) {
            Some(Action::Undo)
        } else if self.keys.matches(KeyCommand::Redo, key) {
            Some(Action::Redo)
        } else {
            None
        }
    }
}
