//! The Prog interface's panel: the optimiser's cost weights, edited with the keyboard.

use std::sync::Arc;

use crossterm::event::KeyEvent;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph};

use super::{Component, with_status};
use crate::core::action::Action;
use crate::core::state::{ConsoleState, ProgField};
use crate::strings;
use crate::tui::keys::{KeyCommand, KeyConfig};

/// The weights panel.
#[derive(Debug)]
pub struct ProgPanel {
    keys: Arc<KeyConfig>,
}

impl ProgPanel {
    /// A weights panel using the key table's Prog keys.
    pub fn new(keys: Arc<KeyConfig>) -> ProgPanel {
        ProgPanel { keys }
    }
}

/// A label and its value, the value highlighted when its field is selected.
fn field(label: &str, value: String, selected: bool) -> [Span<'static>; 3] {
    let style = if selected {
        Style::new().fg(Color::Black).bg(Color::Yellow).add_modifier(Modifier::BOLD)
    } else {
        Style::new().fg(Color::Yellow)
    };
    [Span::styled(format!("{label} "), Style::new().fg(Color::DarkGray)), Span::styled(value, style), Span::raw("  ")]
}

impl Component for ProgPanel {
    fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState) {
        let prog = &state.prog;
        let weights = &prog.weights;
        let target = state.scene.objects.get(weights.target).map_or("-", |object| object.label.as_str());
        let sense = if weights.distance > 0.0 {
            strings::PROG_FURTHER
        } else if weights.distance < 0.0 {
            strings::PROG_CLOSER
        } else {
            ""
        };
        let mut first: Vec<Span> = field(strings::PROG_TARGET, format!("‹{target}›"), prog.field == ProgField::Target)
            .into_iter()
            .chain(field(
                strings::PROG_DISTANCE,
                format!("{:+.2}", weights.distance),
                prog.field == ProgField::Distance,
            ))
            .collect();
        first.push(Span::styled(sense, Style::new().fg(Color::DarkGray)));
        let directions = [ProgField::Left, ProgField::Right, ProgField::Front, ProgField::Back];
        let second: Vec<Span> = strings::PROG_DIRECTIONS
            .iter()
            .zip(directions)
            .zip(weights.directions())
            .flat_map(|((label, which), value)| field(label, format!("{value:+.2}"), prog.field == which))
            .collect();
        let block = with_status(Block::bordered().title(format!(" {} ", strings::PROG_TITLE)), state, &self.keys);
        frame.render_widget(Paragraph::new(vec![Line::from(first), Line::from(second)]).block(block), area);
    }

    fn handle_key(&mut self, key: &KeyEvent) -> Option<Action> {
        let actions = [
            (KeyCommand::ProgNextField, Action::ProgNextField),
            (KeyCommand::ProgPreviousField, Action::ProgPreviousField),
            (KeyCommand::ProgIncrease, Action::ProgIncrease),
            (KeyCommand::ProgDecrease, Action::ProgDecrease),
            (KeyCommand::ProgOptimise, Action::ProgOptimise),
        ];
        actions.into_iter().find(|(command, _)| self.keys.matches(*command, key)).map(|(_, action)| action)
    }
}
