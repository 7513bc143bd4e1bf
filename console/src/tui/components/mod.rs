//! The panels of the main screen. Each draws itself from the session and handles its own keys;
//! none calls another.

pub mod command_line;
pub mod drawing;
pub mod guide;
pub mod help_bar;
pub mod history;
pub mod plot;
pub mod prog;
pub mod proposal;
pub mod robot;
pub mod study;

use crossterm::event::KeyEvent;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::text::Line;
use ratatui::widgets::Block;

use super::action::Action;
use super::session::Session;

/// A part of the screen.
pub trait Component {
    /// Draws the component into `area` from the session's state.
    fn draw(&self, frame: &mut Frame, area: Rect, session: &Session);

    /// Turns a key into an action when the key is one of this component's; `None` lets others try.
    fn handle_key(&mut self, _key: &KeyEvent) -> Option<Action> {
        None
    }
}

/// `block` with the session's status message along its bottom edge, when there is one (the
/// input panel of every interface shows it).
pub fn with_status<'a>(block: Block<'a>, session: &Session) -> Block<'a> {
    match &session.status {
        Some(status) => block.title_bottom(Line::styled(format!(" {status} "), Style::new().fg(Color::Yellow))),
        None => block,
    }
}
