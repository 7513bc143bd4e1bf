//! Key bindings as data: one table maps keys to commands, and the help bar is drawn from it.

use std::fmt;

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use crate::strings;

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
    /// Prog: select the next weight.
    ProgNextField,
    /// Prog: select the previous weight.
    ProgPreviousField,
    /// Prog: raise the selected weight.
    ProgIncrease,
    /// Prog: lower the selected weight.
    ProgDecrease,
    /// Prog: optimise the path under the weights.
    ProgOptimise,
    /// Draw: throw the stroke away.
    DrawClear,
    /// Kinesthetic: push the hand towards the operator's left.
    HandLeft,
    /// Kinesthetic: push the hand towards the operator's right.
    HandRight,
    /// Kinesthetic: push the hand towards the operator's front.
    HandFront,
    /// Kinesthetic: push the hand towards the operator's back.
    HandBack,
    /// Kinesthetic: raise the hand.
    HandUp,
    /// Kinesthetic: lower the hand.
    HandDown,
    /// Kinesthetic: push the hand to the path's start.
    HandToStart,
    /// Kinesthetic: start or stop recording.
    ToggleRecording,
    /// Open or close the help screen.
    Help,
    /// Open the questionnaire (a block's end without a plan).
    AskRatings,
    /// In the questionnaire: the next item.
    RateNext,
    /// In the questionnaire: the previous item.
    RatePrevious,
    /// In the questionnaire: record the answers once every item has one.
    RateSubmit,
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
            KeyCommand::ProgNextField => strings::KEY_PROG_NEXT,
            KeyCommand::ProgPreviousField => strings::KEY_PROG_PREVIOUS,
            KeyCommand::ProgIncrease => strings::KEY_PROG_INCREASE,
            KeyCommand::ProgDecrease => strings::KEY_PROG_DECREASE,
            KeyCommand::ProgOptimise => strings::KEY_PROG_OPTIMISE,
            KeyCommand::DrawClear => strings::KEY_DRAW_CLEAR,
            KeyCommand::HandLeft | KeyCommand::HandRight | KeyCommand::HandFront | KeyCommand::HandBack => {
                strings::KEY_HAND_PUSH
            }
            KeyCommand::HandUp | KeyCommand::HandDown => strings::KEY_HAND_LIFT,
            KeyCommand::HandToStart => strings::KEY_HAND_TO_START,
            KeyCommand::ToggleRecording => strings::KEY_RECORD,
            KeyCommand::Help => strings::KEY_HELP,
            KeyCommand::AskRatings => strings::KEY_ASK_RATINGS,
            KeyCommand::RateNext => strings::KEY_RATE_NEXT,
            KeyCommand::RatePrevious => strings::KEY_RATE_PREVIOUS,
            KeyCommand::RateSubmit => strings::KEY_RATE_SUBMIT,
        }
    }
}

/// Where a binding applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyContext {
    /// The main screen of every interface.
    Main,
    /// The main screen of the NL interface (the command line has the focus).
    Nl,
    /// The main screen of the Prog interface (the weights have the focus).
    Prog,
    /// The main screen of the Draw interface.
    Draw,
    /// The main screen of the Kinesthetic interface (the guiding hand has the focus).
    Guide,
    /// The confirmation popup is open.
    Confirm,
    /// The questionnaire is open (digits answer the highlighted item).
    Questionnaire,
    /// The coordinator's rarer keys on the main screen, left out of the help bar to keep it on
    /// one line at 80 columns (the README lists them).
    Coordinator,
    /// Everywhere.
    Global,
    /// Everywhere, but left out of the help bar: the help key, named on the plot's top border.
    Anywhere,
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
            KeyCode::BackTab => f.write_str("Shift-Tab"),
            KeyCode::PageUp => f.write_str("PgUp"),
            KeyCode::PageDown => f.write_str("PgDn"),
            KeyCode::Home => f.write_str("Home"),
            KeyCode::Backspace => f.write_str("Backspace"),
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
        use KeyContext::{Anywhere, Confirm, Coordinator, Draw, Global, Guide, Main, Nl, Prog, Questionnaire};
        let entry = |command, keys: &[KeyBinding], context| KeyEntry { command, keys: keys.to_vec(), context };
        let plain = KeyBinding::plain;
        KeyConfig {
            entries: vec![
                entry(C::ProgNextField, &[plain(KeyCode::Tab), plain(KeyCode::Down)], Prog),
                entry(C::ProgPreviousField, &[plain(KeyCode::BackTab), plain(KeyCode::Up)], Prog),
                entry(C::ProgIncrease, &[plain(KeyCode::Right), plain(KeyCode::Char('+'))], Prog),
                entry(C::ProgDecrease, &[plain(KeyCode::Left), plain(KeyCode::Char('-'))], Prog),
                entry(C::ProgOptimise, &[plain(KeyCode::Enter)], Prog),
                entry(C::DrawClear, &[plain(KeyCode::Backspace)], Draw),
                entry(C::HandLeft, &[plain(KeyCode::Left)], Guide),
                entry(C::HandRight, &[plain(KeyCode::Right)], Guide),
                entry(C::HandFront, &[plain(KeyCode::Up)], Guide),
                entry(C::HandBack, &[plain(KeyCode::Down)], Guide),
                entry(C::HandUp, &[plain(KeyCode::PageUp)], Guide),
                entry(C::HandDown, &[plain(KeyCode::PageDown)], Guide),
                entry(C::HandToStart, &[plain(KeyCode::Home)], Guide),
                entry(C::ToggleRecording, &[plain(KeyCode::Char(' '))], Guide),
                entry(C::Submit, &[KeyBinding::plain(KeyCode::Enter)], Nl),
                entry(C::Talk, &[KeyBinding::ctrl('t')], Nl),
                entry(C::Undo, &[KeyBinding::ctrl('z')], Main),
                entry(C::Redo, &[KeyBinding::ctrl('y')], Main),
                entry(C::CancelExecution, &[KeyBinding::plain(KeyCode::Esc)], Main),
                entry(C::MarkSuccess, &[KeyBinding::ctrl('s')], Main),
                entry(C::MarkFailure, &[KeyBinding::ctrl('f')], Main),
                entry(C::AskRatings, &[KeyBinding::ctrl('r')], Coordinator),
                entry(C::RateNext, &[plain(KeyCode::Down), plain(KeyCode::Tab)], Questionnaire),
                entry(C::RatePrevious, &[plain(KeyCode::Up), plain(KeyCode::BackTab)], Questionnaire),
                entry(C::RateSubmit, &[plain(KeyCode::Enter)], Questionnaire),
                entry(C::HistoryOlder, &[KeyBinding::plain(KeyCode::Up)], Nl),
                entry(C::HistoryNewer, &[KeyBinding::plain(KeyCode::Down)], Nl),
                entry(C::Send, &[KeyBinding::plain(KeyCode::Enter), KeyBinding::plain(KeyCode::Char('y'))], Confirm),
                entry(C::Reject, &[KeyBinding::plain(KeyCode::Esc), KeyBinding::plain(KeyCode::Char('n'))], Confirm),
                entry(C::Edit, &[KeyBinding::plain(KeyCode::Char('e'))], Confirm),
                entry(C::Help, &[plain(KeyCode::Char('?')), plain(KeyCode::F(1))], Anywhere),
                entry(C::Quit, &[KeyBinding::ctrl('q'), KeyBinding::ctrl('c')], Global),
            ],
        }
    }
}

impl KeyConfig {
    /// Every binding, in help-bar order.
    pub fn entries(&self) -> &[KeyEntry] {
        &self.entries
    }

    /// A table with `command`'s keys replaced by `keys`.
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

    /// The commands that apply in any of `contexts` with their keys, in table order, global ones
    /// last. Neighbouring commands with the same description are shown once with all their keys
    /// ("←/→/↑/↓ push hand").
    pub fn help(&self, contexts: &[KeyContext]) -> Vec<(KeyCommand, String)> {
        let in_context = self.entries.iter().filter(|entry| contexts.contains(&entry.context));
        let global = self.entries.iter().filter(|entry| entry.context == KeyContext::Global);
        let mut shown: Vec<(KeyCommand, String)> = Vec::new();
        for entry in in_context.chain(global) {
            let keys = entry.keys.iter().map(ToString::to_string).collect::<Vec<_>>().join("/");
            match shown.last_mut() {
                Some((previous, previous_keys)) if previous.description() == entry.command.description() => {
                    previous_keys.push('/');
                    previous_keys.push_str(&keys);
                }
                _ => shown.push((entry.command, keys)),
            }
        }
        shown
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
        let help = KeyConfig::default().help(&[KeyContext::Confirm]);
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
        assert!(keys.help(&[KeyContext::Main]).contains(&(KeyCommand::Undo, "Ctrl-U".to_string())));
    }

    #[test]
    fn neighbouring_commands_with_one_description_share_a_help_entry() {
        let help = KeyConfig::default().help(&[KeyContext::Guide]);
        assert_eq!(help[0], (KeyCommand::HandLeft, "←/→/↑/↓".to_string()));
        assert_eq!(help[1], (KeyCommand::HandUp, "PgUp/PgDn".to_string()));
        assert!(help.iter().all(|(command, _)| *command != KeyCommand::Submit), "NL keys are not shown");
    }
}
