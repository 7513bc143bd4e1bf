//! The help screen: every key of the key table and what it does, the keys that work in the
//! console's current state first. `?` (or F1) opens it; any key closes it.

use std::sync::Arc;

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph};

use crate::strings;
use crate::tui::key_file::context_name;
use crate::tui::keys::{KeyConfig, KeyContext};

/// The contexts the help screen lists after the current ones, in this order.
const ALL_CONTEXTS: [KeyContext; 9] = [
    KeyContext::Main,
    KeyContext::Coordinator,
    KeyContext::Nl,
    KeyContext::Prog,
    KeyContext::Draw,
    KeyContext::Guide,
    KeyContext::Confirm,
    KeyContext::Questionnaire,
    KeyContext::Anywhere,
];

/// The help screen.
#[derive(Debug)]
pub struct HelpScreen {
    keys: Arc<KeyConfig>,
}

impl HelpScreen {
    /// A help screen of `keys`.
    pub fn new(keys: Arc<KeyConfig>) -> HelpScreen {
        HelpScreen { keys }
    }

    /// The lines: a heading and the keys of the contexts in force (`now`, with the global keys),
    /// then a heading and the keys of each other context.
    fn lines(&self, now: &[KeyContext]) -> Vec<Line<'static>> {
        let bold = Style::new().add_modifier(Modifier::BOLD);
        let row = |(command, keys): (crate::tui::keys::KeyCommand, String)| {
            Line::from(vec![Span::styled(format!("{keys:>16} "), bold), Span::raw(command.description())])
        };
        let mut lines = vec![Line::styled(format!("{} ({})", strings::HELP_NOW, strings::HELP_CLOSE), bold)];
        lines.extend(self.keys.help(now).into_iter().map(row));
        for context in ALL_CONTEXTS.into_iter().filter(|context| !now.contains(context)) {
            let in_context: Vec<_> = self
                .keys
                .help(&[context])
                .into_iter()
                .filter(|(command, _)| self.in_context(*command, context))
                .collect();
            if !in_context.is_empty() {
                lines.push(Line::styled(context_name(context).to_owned(), bold));
                lines.extend(in_context.into_iter().map(row));
            }
        }
        lines
    }

    /// Whether `command` is bound in `context` itself (not only everywhere).
    fn in_context(&self, command: crate::tui::keys::KeyCommand, context: KeyContext) -> bool {
        self.keys.entries().iter().any(|entry| entry.command == command && entry.context == context)
    }

    /// Draws the help over `area`, in two columns when it is wide enough.
    pub fn draw(&self, frame: &mut Frame, area: Rect, now: &[KeyContext]) {
        let lines = self.lines(now);
        let block = Block::bordered().title(format!(" {} ", strings::HELP_TITLE));
        frame.render_widget(Clear, area);
        let inner = block.inner(area);
        frame.render_widget(block, area);
        let rows = usize::from(inner.height.max(1));
        let columns = lines.len().div_ceil(rows).max(1);
        let width = inner.width / u16::try_from(columns).unwrap_or(1).max(1);
        for (column, chunk) in lines.chunks(rows).enumerate() {
            let x = inner.x + width * u16::try_from(column).unwrap_or(0);
            let cell = Rect { x, width: width.min(inner.right().saturating_sub(x)), ..inner };
            frame.render_widget(Paragraph::new(chunk.to_vec()), cell);
        }
    }
}
