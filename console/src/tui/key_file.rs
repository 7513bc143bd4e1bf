//! The key table as a file, so keys can be remapped: `$XDG_CONFIG_HOME/sayshape/keys.toml`
//! (else `~/.config/sayshape/keys.toml`), or the file `sayshape console --keys FILE` names.
//! `sayshape keys --write-defaults FILE` writes every command with its default keys:
//!
//! ```toml
//! undo = ["Ctrl-Z"]          # go back to the previous accepted path (main screen)
//! send = ["Enter", "y"]      # send to robot (confirmation popup)
//! ```
//!
//! A command left out keeps its default keys. Keys are written `a`, `?`, `Ctrl-Z`, `Alt-X`,
//! `Enter`, `Esc`, `Tab`, `Shift-Tab`, `Backspace`, `Space`, `Up`, `Down`, `Left`, `Right`,
//! `PgUp`, `PgDn`, `Home`, `End`, `Delete`, `F1`…`F12`. Unknown commands or keys, and a key given
//! to two commands that apply at the same time, are errors naming them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crossterm::event::{KeyCode, KeyModifiers};

use super::keys::{KeyBinding, KeyCommand, KeyConfig, KeyContext};

/// A key file that cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum KeyFileError {
    /// The file could not be read.
    #[error("{path}: {reason}")]
    Read {
        /// The file.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The file is not a table of key lists.
    #[error("{path}: {reason}")]
    Parse {
        /// The file.
        path: String,
        /// The parser's reason.
        reason: String,
    },
    /// A command name the console does not have.
    #[error("{path}: unknown command '{name}' (`sayshape keys --write-defaults FILE` lists them)")]
    UnknownCommand {
        /// The file.
        path: String,
        /// The name given.
        name: String,
    },
    /// A key that cannot be read.
    #[error("{path}: '{command}': unknown key '{key}' (write it like Ctrl-Z, Enter, F1 or a)")]
    UnknownKey {
        /// The file.
        path: String,
        /// The command it was given to.
        command: String,
        /// The key as written.
        key: String,
    },
    /// One key for two commands that apply at the same time.
    #[error("{path}: '{key}' is given to both '{first}' and '{second}', which apply at the same time")]
    Clash {
        /// The file.
        path: String,
        /// The key.
        key: String,
        /// One command.
        first: String,
        /// The other.
        second: String,
    },
}

/// The name of `command` in the key file: its name in snake case (`mark_success`).
pub fn command_name(command: KeyCommand) -> String {
    let mut name = String::new();
    for (index, letter) in format!("{command:?}").chars().enumerate() {
        if letter.is_ascii_uppercase() && index > 0 {
            name.push('_');
        }
        name.push(letter.to_ascii_lowercase());
    }
    name
}

const NAMED_KEYS: [(&str, KeyCode); 15] = [
    ("Enter", KeyCode::Enter),
    ("Esc", KeyCode::Esc),
    ("Tab", KeyCode::Tab),
    ("Shift-Tab", KeyCode::BackTab),
    ("Backspace", KeyCode::Backspace),
    ("Space", KeyCode::Char(' ')),
    ("Up", KeyCode::Up),
    ("Down", KeyCode::Down),
    ("Left", KeyCode::Left),
    ("Right", KeyCode::Right),
    ("PgUp", KeyCode::PageUp),
    ("PgDn", KeyCode::PageDown),
    ("Home", KeyCode::Home),
    ("End", KeyCode::End),
    ("Delete", KeyCode::Delete),
];

/// A key as the file writes it (`Ctrl-Z`, `Up`, `F1`, `a`).
pub fn binding_name(binding: &KeyBinding) -> String {
    let mut name = String::new();
    if binding.modifiers.contains(KeyModifiers::CONTROL) {
        name.push_str("Ctrl-");
    }
    if binding.modifiers.contains(KeyModifiers::ALT) {
        name.push_str("Alt-");
    }
    match (NAMED_KEYS.iter().find(|(_, code)| *code == binding.code), binding.code) {
        (Some((written, _)), _) => name.push_str(written),
        (None, KeyCode::F(number)) => name.push_str(&format!("F{number}")),
        (None, KeyCode::Char(letter)) if binding.modifiers.contains(KeyModifiers::CONTROL) => {
            name.push(letter.to_ascii_uppercase());
        }
        (None, KeyCode::Char(letter)) => name.push(letter),
        (None, other) => name.push_str(&format!("{other:?}")),
    }
    name
}

/// Reads a key as the file writes it; `None` when it is not one.
pub fn parse_binding(text: &str) -> Option<KeyBinding> {
    let mut modifiers = KeyModifiers::NONE;
    let mut rest = text;
    loop {
        if let Some(after) = rest.strip_prefix("Ctrl-").filter(|after| !after.is_empty()) {
            (modifiers, rest) = (modifiers | KeyModifiers::CONTROL, after);
        } else if let Some(after) = rest.strip_prefix("Alt-").filter(|after| !after.is_empty()) {
            (modifiers, rest) = (modifiers | KeyModifiers::ALT, after);
        } else {
            break;
        }
    }
    let mut letters = rest.chars();
    let code = match (letters.next(), letters.next()) {
        (Some(letter), None) if modifiers.contains(KeyModifiers::CONTROL) => KeyCode::Char(letter.to_ascii_lowercase()),
        (Some(letter), None) => KeyCode::Char(letter),
        _ => match NAMED_KEYS.iter().find(|(written, _)| written.eq_ignore_ascii_case(rest)) {
            Some((_, code)) => *code,
            None => KeyCode::F(rest.strip_prefix('F')?.parse().ok().filter(|number| (1..=12).contains(number))?),
        },
    };
    Some(KeyBinding { code, modifiers })
}

/// What a context is called in the key file's comments and on the help screen.
pub fn context_name(context: KeyContext) -> &'static str {
    match context {
        KeyContext::Main => "main screen",
        KeyContext::Nl => "NL main screen",
        KeyContext::Prog => "Prog main screen",
        KeyContext::Draw => "Draw main screen",
        KeyContext::Guide => "Kinesthetic main screen",
        KeyContext::Confirm => "confirmation popup",
        KeyContext::Questionnaire => "questionnaire",
        KeyContext::Coordinator => "main screen, coordinator",
        KeyContext::Global | KeyContext::Anywhere => "everywhere",
    }
}

/// Whether keys of `a` and `b` can be pressed at the same moment (so one key cannot serve both).
fn overlap(a: KeyContext, b: KeyContext) -> bool {
    use KeyContext::{Anywhere, Coordinator, Draw, Global, Guide, Main, Nl, Prog};
    let main_screen = |context| matches!(context, Main | Coordinator | Nl | Prog | Draw | Guide);
    let interface = |context| matches!(context, Nl | Prog | Draw | Guide);
    a == b
        || matches!(a, Global | Anywhere)
        || matches!(b, Global | Anywhere)
        || (main_screen(a) && main_screen(b) && !(interface(a) && interface(b)))
}

impl KeyConfig {
    /// Every command with its keys, as a key file with a comment on each line.
    pub fn to_file(&self) -> String {
        let mut text = String::from(
            "# sayshape key bindings: command = [keys]. A command left out keeps its default.\n\
             # Keys: a, ?, Ctrl-Z, Alt-X, Enter, Esc, Tab, Shift-Tab, Backspace, Space, Up, Down, Left, Right,\n\
             # PgUp, PgDn, Home, End, Delete, F1..F12.\n",
        );
        for entry in self.entries() {
            let keys: Vec<String> = entry.keys.iter().map(|key| format!("\"{}\"", binding_name(key))).collect();
            let line = format!("{} = [{}]", command_name(entry.command), keys.join(", "));
            let about = format!("{} ({})", entry.command.description(), context_name(entry.context));
            text.push_str(&format!("{line:<40} # {about}\n"));
        }
        text
    }

    /// This table with the bindings of the key file `text` (named `path` in errors) applied.
    pub fn with_file(self, text: &str, path: &Path) -> Result<KeyConfig, KeyFileError> {
        let name = path.display().to_string();
        let table: BTreeMap<String, Vec<String>> = toml::from_str(text)
            .map_err(|error| KeyFileError::Parse { path: name.clone(), reason: error.to_string() })?;
        let mut keys = self;
        for (command_text, written) in table {
            let Some(command) =
                keys.entries().iter().map(|entry| entry.command).find(|c| command_name(*c) == command_text)
            else {
                return Err(KeyFileError::UnknownCommand { path: name, name: command_text });
            };
            let bindings = written
                .iter()
                .map(|key| {
                    parse_binding(key).ok_or_else(|| KeyFileError::UnknownKey {
                        path: name.clone(),
                        command: command_text.clone(),
                        key: key.clone(),
                    })
                })
                .collect::<Result<Vec<_>, _>>()?;
            keys = keys.with_keys(command, bindings);
        }
        keys.check_clashes(&name)?;
        Ok(keys)
    }

    fn check_clashes(&self, path: &str) -> Result<(), KeyFileError> {
        let entries = self.entries();
        for (index, first) in entries.iter().enumerate() {
            for second in entries[index + 1..].iter().filter(|second| overlap(first.context, second.context)) {
                if let Some(key) = first.keys.iter().find(|key| second.keys.contains(key)) {
                    return Err(KeyFileError::Clash {
                        path: path.to_owned(),
                        key: binding_name(key),
                        first: command_name(first.command),
                        second: command_name(second.command),
                    });
                }
            }
        }
        Ok(())
    }

    /// The default table with the key file at `path` applied, or else the user's key file when
    /// it exists (see the module docs); the defaults when there is none.
    pub fn load(path: Option<&Path>) -> Result<KeyConfig, KeyFileError> {
        let Some(path) = path.map(Path::to_path_buf).or_else(user_key_file).filter(|p| path.is_some() || p.exists())
        else {
            return Ok(KeyConfig::default());
        };
        let text = std::fs::read_to_string(&path)
            .map_err(|error| KeyFileError::Read { path: path.display().to_string(), reason: error.to_string() })?;
        KeyConfig::default().with_file(&text, &path)
    }
}

/// `$XDG_CONFIG_HOME/sayshape/keys.toml`, else `~/.config/sayshape/keys.toml`.
pub fn user_key_file() -> Option<PathBuf> {
    let config = std::env::var_os("XDG_CONFIG_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|home| PathBuf::from(home).join(".config")))?;
    Some(config.join("sayshape").join("keys.toml"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_written_out_read_back_as_the_defaults() {
        let defaults = KeyConfig::default();
        let text = defaults.to_file();
        assert!(text.contains("undo = [\"Ctrl-Z\"]"), "{text}");
        assert!(text.contains("prog_next_field = [\"Tab\", \"Down\"]"), "{text}");
        assert_eq!(KeyConfig::default().with_file(&text, Path::new("keys.toml")).unwrap(), defaults);
    }

    #[test]
    fn every_default_key_reads_back_from_its_name() {
        for entry in KeyConfig::default().entries() {
            for key in &entry.keys {
                assert_eq!(parse_binding(&binding_name(key)).as_ref(), Some(key), "{}", binding_name(key));
            }
        }
    }

    #[test]
    fn a_remapped_key_replaces_the_default_and_the_rest_stay() {
        let keys = KeyConfig::default().with_file("undo = [\"Ctrl-U\", \"F5\"]\n", Path::new("k.toml")).unwrap();
        assert_eq!(keys.keys_of(KeyCommand::Undo), "Ctrl-U/F5");
        assert_eq!(keys.keys_of(KeyCommand::Redo), "Ctrl-Y");
    }

    #[test]
    fn bad_key_files_are_refused_naming_the_problem() {
        let error = |text: &str| KeyConfig::default().with_file(text, Path::new("k.toml")).unwrap_err().to_string();
        assert!(error("undoo = [\"Ctrl-U\"]").contains("unknown command 'undoo'"));
        assert!(error("undo = [\"Hyper-U\"]").contains("'undo': unknown key 'Hyper-U'"));
        assert!(error("undo = \"Ctrl-U\"").starts_with("k.toml: "));
        let clash = error("undo = [\"Ctrl-S\"]");
        assert!(clash.contains("'Ctrl-S' is given to both 'undo' and 'mark_success'"), "{clash}");
    }
}
