//! Key bindings as data: one table maps keys to commands, and the help bar is drawn from it.

use std::fmt;

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use super::strings;

/// Something the operator can do with a key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyCommand {
    /// Submit the typed command.
    Submit,
    /// Recall an older command.
    HistoryOlder,
    /// Recall a newer command.
    HistoryNewer,
    /// Push-to-talk: start or stop listening.
    Talk,
    /// Go back to the previous accepted path.
    Undo,
    /// Redo the undone path.
    Redo,
    /// Stop the running execution.
    CancelExecution,
    /// Mark the trial a success.
    MarkSuccess,
    /// Mark the trial a failure.
    MarkFailure,
    /// Leave the console.
    Quit,
    /// In the confirmation popup: send the proposal to the robot.
    Send,
    /// In the confirmation popup: reject the proposal.
    Reject,
    /// In the confirmation popup: edit the command.
    Edit,
}

impl KeyCommand {
    /// What the command does, as the help bar says it.
    pub fn description(self) -> &'static str {
        match self {
            KeyCommand::Submit => strings::KEY_SUBMIT,
            KeyCommand::HistoryOlder => strings::KEY_HISTORY_OLDER,
            KeyCommand::HistoryNewer => strings::KEY_HISTORY_NEWER,
            KeyCommand::Talk => strings::KEY_TALK,
            KeyCommand::Undo => strings::KEY_UNDO,
            KeyCommand::Redo => strings::KEY_REDO,
            KeyCommand::CancelExecution => strings::KEY_CANCEL_EXECUTION,
            KeyCommand::MarkSuccess => strings::KEY_MARK_SUCCESS,
            KeyCommand::MarkFailure => strings::KEY_MARK_FAILURE,
            KeyCommand::Quit => strings::KEY_QUIT,
            KeyCommand::Send => strings::KEY_SEND,
            KeyCommand::Reject => strings::KEY_REJECT,
            KeyCommand::Edit => strings::KEY_EDIT,
        }
    }
}

/// Where a binding applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyContext {
    /// The main screen (the command line has the focus).
    Main,
    /// The confirmation popup is open.
    Confirm,
    /// Everywhere.
    Global,
}

/// One key with its modifiers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KeyBinding {
    /// The key.
    pub code: KeyCode,
    /// Modifiers that must be held (exactly these).
    pub modifiers: KeyModifiers,
}

impl KeyBinding {
    /// A key without modifiers.
    pub const fn plain(code: KeyCode) -> KeyBinding {
        KeyBinding { code, modifiers: KeyModifiers::NONE }
    }

    /// A letter with Ctrl held.
    pub const fn ctrl(letter: char) -> KeyBinding {
        KeyBinding { code: KeyCode::Char(letter), modifiers: KeyModifiers::CONTROL }
    }

    /// Whether a key event is this binding (Shift is ignored for characters, which carry it).
    pub fn matches(&self, event: &KeyEvent) -> bool {
        let modifiers = match event.code {
            KeyCode::Char(_) => event.modifiers.difference(KeyModifiers::SHIFT),
            _ => event.modifiers,
        };
        event.code == self.code && modifiers == self.modifiers
    }
}

impl fmt::Display for KeyBinding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.modifiers.contains(KeyModifiers::CONTROL) {
            f.write_str("Ctrl-")?;
        }
        if self.modifiers.contains(KeyModifiers::ALT) {
            f.write_str("Alt-")?;
        }
        match self.code {
            KeyCode::Char(' ') => f.write_str("Space"),
            KeyCode::Char(c) if self.modifiers.contains(KeyModifiers::CONTROL) => {
                write!(f, "{}", c.to_ascii_uppercase())
            }
            KeyCode::Char(c) => write!(f, "{c}"),
            KeyCode::Enter => f.write_str("Enter"),
            KeyCode::Esc => f.write_str("Esc"),
            KeyCode::Up => f.write_str("↑"),
            KeyCode::Down => f.write_str("↓"),
            KeyCode::Left => f.write_str("←"),
            KeyCode::Right => f.write_str("→"),
            KeyCode::Tab => f.write_str("Tab"),
            KeyCode::F(n) => write!(f, "F{n}"),
            other => write!(f, "{other:?}"),
        }
    }
}

/// One row of the key table.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyEntry {
    /// What the keys do.
    pub command: KeyCommand,
    /// The keys, the first one shown first.
    pub keys: Vec<KeyBinding>,
    /// Where they apply.
    pub context: KeyContext,
}

/// The key table: every binding of the console, in help-bar order.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyConfig {
    entries: Vec<KeyEntry>,
}

impl Default for KeyConfig {
    fn default() -> Self {
        use KeyCommand as C;
        use KeyContext::{Confirm, Global, Main};
        let entry = |command, keys: &[KeyBinding], context| KeyEntry { command, keys: keys.to_vec(), context };
        KeyConfig {
            entries: vec![
                entry(C::Submit, &[KeyBinding::plain(KeyCode::Enter)], Main),
                entry(C::Talk, &[KeyBinding::ctrl('t')], Main),
                entry(C::Undo, &[KeyBinding::ctrl('z')], Main),
                entry(C::Redo, &[KeyBinding::ctrl('y')], Main),
                entry(C::CancelExecution, &[KeyBinding::plain(KeyCode::Esc)], Main),
                entry(C::MarkSuccess, &[KeyBinding::ctrl('s')], Main),
                entry(C::MarkFailure, &[KeyBinding::ctrl('f')], Main),
                entry(C::HistoryOlder, &[KeyBinding::plain(KeyCode::Up)], Main),
                entry(C::HistoryNewer, &[KeyBinding::plain(KeyCode::Down)], Main),
                entry(C::Send, &[KeyBinding::plain(KeyCode::Enter), KeyBinding::plain(KeyCode::Char('y'))], Confirm),
                entry(C::Reject, &[KeyBinding::plain(KeyCode::Esc), KeyBinding::plain(KeyCode::Char('n'))], Confirm),
                entry(C::Edit, &[KeyBinding::plain(KeyCode::Char('e'))], Confirm),
                entry(C::Quit, &[KeyBinding::ctrl('q'), KeyBinding::ctrl('c')], Global),
            ],
        }
    }
}

impl KeyConfig {
    /// A table with `command`'s keys replaced by `keys`.
    #[cfg(test)]
    pub fn with_keys(mut self, command: KeyCommand, keys: Vec<KeyBinding>) -> KeyConfig {
        for entry in self.entries.iter_mut().filter(|entry| entry.command == command) {
            entry.keys = keys.clone();
        }
        self
    }

    /// Whether `event` is one of `command`'s keys.
    pub fn matches(&self, command: KeyCommand, event: &KeyEvent) -> bool {
        self.entries
            .iter()
            .filter(|entry| entry.command == command)
            .any(|entry| entry.keys.iter().any(|key| key.matches(event)))
    }

    /// The keys of `command`, written as the help bar writes them ("Enter/y").
    pub fn keys_of(&self, command: KeyCommand) -> String {
        self.entries
            .iter()
            .filter(|entry| entry.command == command)
            .flat_map(|entry| entry.keys.iter().map(ToString::to_string))
            .collect::<Vec<_>>()
            .join("/")
    }

    /// The commands that apply in `context` with their keys, global ones last.
    pub fn help(&self, context: KeyContext) -> Vec<(KeyCommand, String)> {
        let in_context = self.entries.iter().filter(|entry| entry.context == context);
        let global = self.entries.iter().filter(|entry| entry.context == KeyContext::Global);
        in_context
            .chain(global)
            .map(|entry| {
                let keys = entry.keys.iter().map(ToString::to_string).collect::<Vec<_>>().join("/");
                (entry.command, keys)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(code: KeyCode, modifiers: KeyModifiers) -> KeyEvent {
        KeyEvent::new(code, modifiers)
    }

    #[test]
    fn ctrl_bindings_match_only_with_ctrl_held() {
        let keys = KeyConfig::default();
        assert!(keys.matches(KeyCommand::Undo, &key(KeyCode::Char('z'), KeyModifiers::CONTROL)));
        assert!(!keys.matches(KeyCommand::Undo, &key(KeyCode::Char('z'), KeyModifiers::NONE)));
        assert!(!keys.matches(KeyCommand::Undo, &key(KeyCode::Char('z'), KeyModifiers::CONTROL | KeyModifiers::ALT)));
    }

    #[test]
    fn shifted_letters_match_their_binding() {
        let keys = KeyConfig::default();
        assert!(keys.matches(KeyCommand::Send, &key(KeyCode::Char('y'), KeyModifiers::SHIFT)));
    }

    #[test]
    fn help_lists_the_context_keys_then_the_global_ones() {
        let help = KeyConfig::default().help(KeyContext::Confirm);
        let shown: Vec<String> =
            help.iter().map(|(command, keys)| format!("{keys} {}", command.description())).collect();
        assert_eq!(
            shown,
            vec![
                format!("Enter/y {}", strings::KEY_SEND),
                format!("Esc/n {}", strings::KEY_REJECT),
                format!("e {}", strings::KEY_EDIT),
                format!("Ctrl-Q/Ctrl-C {}", strings::KEY_QUIT),
            ]
        );
    }

    #[test]
    fn rebinding_a_command_changes_what_matches_and_what_help_shows() {
        let keys = KeyConfig::default().with_keys(KeyCommand::Undo, vec![KeyBinding::ctrl('u')]);
        assert!(keys.matches(KeyCommand::Undo, &key(KeyCode::Char('u'), KeyModifiers::CONTROL)));
        assert!(!keys.matches(KeyCommand::Undo, &key(KeyCode::Char('z'), KeyModifiers::CONTROL)));
        assert_eq!(keys.keys_of(KeyCommand::Undo), "Ctrl-U");
        assert!(keys.help(KeyContext::Main).contains(&(KeyCommand::Undo, "Ctrl-U".to_string())));
    }
}
