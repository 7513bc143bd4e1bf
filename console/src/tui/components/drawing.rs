//! The Draw interface's panel: what to do with the mouse, and the stroke drawn so far.

use std::sync::Arc;

use crossterm::event::KeyEvent;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::text::Line;
use ratatui::widgets::{Block, Paragraph};

use super::{Component, with_status};
use crate::core::action::Action;
use crate::core::state::ConsoleState;
use crate::strings;
use crate::tui::keys::{KeyCommand, KeyConfig};

/// The Draw panel.
#[derive(Debug)]
pub struct DrawPanel {
    keys: Arc<KeyConfig>,
}

impl DrawPanel {
    /// A Draw panel using the key table's clear key.
    pub fn new(keys: Arc<KeyConfig>) -> DrawPanel {
        DrawPanel { keys }
    }
}

impl Component for DrawPanel {
    fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState) {
        let draw = &state.draw;
        let line = if draw.drawing {
            Line::styled(
                format!("{} {} points", strings::DRAW_DRAWING, draw.stroke.len()),
                Style::new().fg(Color::LightBlue),
            )
        } else if draw.stroke.is_empty() {
            Line::styled(strings::DRAW_HINT, Style::new().fg(Color::DarkGray))
        } else {
            Line::from(format!("{}: {} points · {}", strings::DRAW_STROKE, draw.stroke.len(), strings::DRAW_HINT))
        };
        let block = with_status(Block::bordered().title(format!(" {} ", strings::DRAW_TITLE)), state, &self.keys);
        frame.render_widget(Paragraph::new(line).block(block), area);
    }

    fn handle_key(&mut self, key: &KeyEvent) -> Option<Action> {
        self.keys.matches(KeyCommand::DrawClear, key).then_some(Action::DrawClear)
    }
}
