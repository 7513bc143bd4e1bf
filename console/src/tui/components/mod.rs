//! The panels of the main screen. Each draws itself from the console's state and handles its own
//! keys; none calls another.

pub mod command_line;
pub mod drawing;
pub mod guide;
pub mod help_bar;
pub mod history;
pub mod plot;
pub mod profile;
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

use super::keys::{KeyCommand, KeyConfig};
use crate::core::action::Action;
use crate::core::state::{ConsoleState, Status};
use crate::strings;

/// A part of the screen.
pub trait Component {
    /// Draws the component into `area` from the console's state.
    fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState);

    /// Turns a key into an action when the key is one of this component's; `None` lets others try.
    fn handle_key(&mut self, _key: &KeyEvent) -> Option<Action> {
        None
    }
}

/// `block` with the status message along its bottom edge, when there is one (the input panel of
/// every interface shows it).
pub fn with_status<'a>(block: Block<'a>, state: &ConsoleState, keys: &KeyConfig) -> Block<'a> {
    match status_text(state, keys) {
        Some(status) => block.title_bottom(Line::styled(format!(" {status} "), Style::new().fg(Color::Yellow))),
        None => block,
    }
}

/// The status line's text for `state`, naming keys from `keys`.
pub fn status_text(state: &ConsoleState, keys: &KeyConfig) -> Option<String> {
    Some(match state.status.as_ref()? {
        Status::Said(text) => text.clone(),
        Status::Executed => format!(
            "{} {} {} / {} {}",
            strings::STATUS_EXECUTED,
            keys.keys_of(KeyCommand::MarkSuccess),
            strings::KEY_MARK_SUCCESS,
            keys.keys_of(KeyCommand::MarkFailure),
            strings::KEY_MARK_FAILURE
        ),
        Status::Recording => format!("{} {}", strings::STATUS_RECORDING, keys.keys_of(KeyCommand::ToggleRecording)),
    })
}
