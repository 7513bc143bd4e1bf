//! The help bar, generated from the key table for the current context.

use std::sync::Arc;

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use super::Component;
use crate::core::state::ConsoleState;
use crate::logs::session::Interface;
use crate::tui::keys::{KeyCommand, KeyConfig, KeyContext};

/// Keeps a key and its description together when the help bar wraps.
const NBSP: &str = "\u{a0}";

/// The help bar.
#[derive(Debug)]
pub struct HelpBar {
    keys: Arc<KeyConfig>,
}

impl HelpBar {
    /// A help bar showing `keys`.
    pub fn new(keys: Arc<KeyConfig>) -> HelpBar {
        HelpBar { keys }
    }

    /// The key contexts that apply now: the popup's, or the interface's and the shared ones.
    pub fn contexts(state: &ConsoleState) -> [KeyContext; 2] {
        if state.pending().is_some() {
            return [KeyContext::Confirm, KeyContext::Confirm];
        }
        if state.study.rating_due {
            return [KeyContext::Questionnaire, KeyContext::Questionnaire];
        }
        let interface = match state.study.interface {
            Interface::Nl => KeyContext::Nl,
            Interface::Prog => KeyContext::Prog,
            Interface::Draw => KeyContext::Draw,
            Interface::Kinesthetic => KeyContext::Guide,
        };
        [interface, KeyContext::Main]
    }

    /// Key and description of each command that can be used now, each kept on one line by
    /// non-breaking spaces.
    fn spans(&self, state: &ConsoleState) -> Vec<Span<'static>> {
        let key_style = Style::new().fg(Color::Black).bg(Color::Gray).add_modifier(Modifier::BOLD);
        let sending_blocked = state.pending().is_some_and(|proposal| !proposal.safety.is_ok());
        let editable = state.study.interface == Interface::Nl;
        self.keys
            .help(&Self::contexts(state))
            .into_iter()
            .filter(|(command, _)| !(sending_blocked && *command == KeyCommand::Send))
            .filter(|(command, _)| editable || *command != KeyCommand::Edit)
            .enumerate()
            .flat_map(|(index, (command, keys))| {
                let gap = if index == 0 { "" } else { "  " };
                let description = command.description().replace(' ', NBSP);
                [Span::raw(gap), Span::styled(keys, key_style), Span::raw(format!("{NBSP}{description}"))]
            })
            .collect()
    }

    /// How many rows the help needs at `width` columns (at least one).
    pub fn rows_needed(&self, state: &ConsoleState, width: u16) -> u16 {
        let total: usize = self.spans(state).iter().map(Span::width).sum();
        let width = usize::from(width.max(1));
        u16::try_from(total.div_ceil(width).max(1)).unwrap_or(u16::MAX)
    }
}

impl Component for HelpBar {
    fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState) {
        let paragraph = Paragraph::new(Line::from(self.spans(state))).wrap(Wrap { trim: true });
        frame.render_widget(paragraph, area);
    }
}
