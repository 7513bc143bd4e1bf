//! The Kinesthetic interface's panel: the guiding hand's keys and the recording of `/joint_states`.

use std::sync::Arc;

use crossterm::event::KeyEvent;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph};
use reshaper::{Point3, View};

use super::{Component, with_status};
use crate::core::action::Action;
use crate::core::messages::HandMove;
use crate::core::state::ConsoleState;
use crate::strings;
use crate::tui::keys::{KeyCommand, KeyConfig};

/// How far one key press pushes the hand (m).
pub const HAND_STEP_M: f64 = 0.02;

/// The guide panel.
#[derive(Debug)]
pub struct GuidePanel {
    keys: Arc<KeyConfig>,
    view: View,
    start: Point3,
}

impl GuidePanel {
    /// A guide panel for a scene seen from `view` (the arrows push the way they point on the
    /// plot) whose path starts at `start`.
    pub fn new(keys: Arc<KeyConfig>, view: View, start: Point3) -> GuidePanel {
        GuidePanel { keys, view, start }
    }

    /// The push of a hand key, as a world offset.
    fn push(&self, command: KeyCommand) -> Option<HandMove> {
        let planar = |direction: [f64; 2], sign: f64| {
            HandMove::By([sign * HAND_STEP_M * direction[0], sign * HAND_STEP_M * direction[1], 0.0])
        };
        match command {
            KeyCommand::HandLeft => Some(planar(self.view.right(), -1.0)),
            KeyCommand::HandRight => Some(planar(self.view.right(), 1.0)),
            KeyCommand::HandFront => Some(planar(self.view.front(), 1.0)),
            KeyCommand::HandBack => Some(planar(self.view.front(), -1.0)),
            KeyCommand::HandUp => Some(HandMove::By([0.0, 0.0, HAND_STEP_M])),
            KeyCommand::HandDown => Some(HandMove::By([0.0, 0.0, -HAND_STEP_M])),
            KeyCommand::HandToStart => Some(HandMove::To(self.start)),
            _ => None,
        }
    }
}

impl Component for GuidePanel {
    fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState) {
        let guide = &state.guide;
        let mut spans = Vec::new();
        if guide.recording {
            spans.push(Span::styled(
                format!("{} · {} points  ", strings::GUIDE_RECORDING, guide.live.len()),
                Style::new().fg(Color::Red),
            ));
        }
        if let Some(hand) = guide.hand {
            let position = format!("({:.2}, {:.2}, {:.2}) m  ", hand[0], hand[1], hand[2]);
            spans.push(Span::raw(format!("{} {position}", strings::GUIDE_HAND)));
        }
        if !guide.recording {
            spans.push(Span::styled(strings::GUIDE_HINT, Style::new().fg(Color::DarkGray)));
        }
        let block = with_status(Block::bordered().title(format!(" {} ", strings::GUIDE_TITLE)), state, &self.keys);
        frame.render_widget(Paragraph::new(Line::from(spans)).block(block), area);
    }

    fn handle_key(&mut self, key: &KeyEvent) -> Option<Action> {
        if self.keys.matches(KeyCommand::ToggleRecording, key) {
            return Some(Action::ToggleRecording);
        }
        [
            KeyCommand::HandLeft,
            KeyCommand::HandRight,
            KeyCommand::HandFront,
            KeyCommand::HandBack,
            KeyCommand::HandUp,
            KeyCommand::HandDown,
            KeyCommand::HandToStart,
        ]
        .into_iter()
        .find(|command| self.keys.matches(*command, key))
        .and_then(|command| self.push(command))
        .map(Action::PushHand)
    }
}
