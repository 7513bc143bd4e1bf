//! The robot panel: link state, execution progress and the last outcome; handles cancel.

use std::sync::Arc;

use crossterm::event::KeyEvent;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Gauge, Paragraph, Wrap};

use super::Component;
use crate::core::action::Action;
use crate::core::messages::{LinkState, Outcome};
use crate::core::state::ConsoleState;
use crate::strings;
use crate::tui::keys::{KeyCommand, KeyConfig};

/// The robot panel.
#[derive(Debug)]
pub struct RobotPanel {
    keys: Arc<KeyConfig>,
}

impl RobotPanel {
    /// A robot panel using the key table's cancel key.
    pub fn new(keys: Arc<KeyConfig>) -> RobotPanel {
        RobotPanel { keys }
    }
}

fn link_span(link: &LinkState) -> Span<'static> {
    match link {
        LinkState::Disconnected => Span::styled(strings::LINK_DISCONNECTED, Style::new().fg(Color::Red)),
        LinkState::Connecting => Span::styled(strings::LINK_CONNECTING, Style::new().fg(Color::Yellow)),
        LinkState::Connected { peer } => Span::styled(peer.clone(), Style::new().fg(Color::Green)),
        LinkState::Lost { reason } => {
            Span::styled(format!("{}: {reason}", strings::LINK_LOST), Style::new().fg(Color::Red))
        }
    }
}

fn outcome_span(outcome: &Outcome) -> Span<'static> {
    match outcome {
        Outcome::Succeeded { duration } => Span::styled(
            format!("{} in {:.1} s", strings::OUTCOME_SUCCEEDED, duration.as_secs_f64()),
            Style::new().fg(Color::Green),
        ),
        Outcome::Cancelled => Span::styled(strings::OUTCOME_CANCELLED, Style::new().fg(Color::Yellow)),
        Outcome::Failed { reason } => {
            Span::styled(format!("{}: {reason}", strings::OUTCOME_FAILED), Style::new().fg(Color::Red))
        }
        Outcome::Refused { violations } => Span::styled(
            format!(
                "{}: {}",
                strings::OUTCOME_REFUSED,
                violations.iter().map(|violation| violation.message()).collect::<Vec<_>>().join("; ")
            ),
            Style::new().fg(Color::Red),
        ),
    }
}

fn label(text: &'static str) -> Span<'static> {
    Span::styled(format!("{text:<5} "), Style::new().fg(Color::DarkGray))
}

impl Component for RobotPanel {
    fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState) {
        let robot = &state.robot;
        let block = Block::bordered().title(format!(" {} ", strings::ROBOT_TITLE));
        let inner = block.inner(area);
        frame.render_widget(block, area);
        let [link_row, state_row] = Layout::vertical([Constraint::Length(1), Constraint::Fill(1)]).areas(inner);
        frame.render_widget(Line::from(vec![label(strings::ROBOT_LINK), link_span(&robot.link)]), link_row);
        match (&robot.running, &robot.last_outcome) {
            (Some(running), _) => {
                let gauge = Gauge::default()
                    .gauge_style(Style::new().fg(Color::Green))
                    .ratio(running.progress.clamp(0.0, 1.0))
                    .use_unicode(true);
                frame.render_widget(gauge, state_row.intersection(Rect { height: 1, ..state_row }));
            }
            (None, Some(outcome)) => {
                let line = Line::from(vec![label(strings::ROBOT_LAST), outcome_span(outcome)]);
                frame.render_widget(Paragraph::new(line).wrap(Wrap { trim: true }), state_row);
            }
            (None, None) => {
                frame.render_widget(Line::styled(strings::ROBOT_IDLE, Style::new().fg(Color::DarkGray)), state_row);
            }
        }
    }

    fn handle_key(&mut self, key: &KeyEvent) -> Option<Action> {
        self.keys.matches(KeyCommand::CancelExecution, key).then_some(Action::CancelExecution)
    }
}
