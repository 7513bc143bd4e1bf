//! The terminal: raw mode and the alternate screen while the console runs, restored when it ends,
//! on error, and on panic.

use std::io::{self, IsTerminal};

use ratatui::DefaultTerminal;

/// The console's terminal. Dropping it restores the terminal.
pub struct Tui {
    terminal: DefaultTerminal,
}

/// Why the terminal could not be taken over.
#[derive(Debug, thiserror::Error)]
pub enum TuiError {
    /// Standard output is a pipe or a file.
    #[error("the console needs an interactive terminal, but standard output is not one")]
    NotATerminal,
    /// Raw mode or the alternate screen could not be entered.
    #[error("cannot set up the terminal: {0}")]
    Setup(#[from] io::Error),
}

/// Fails with [`TuiError::NotATerminal`] when standard output is not an interactive terminal.
pub fn ensure_terminal() -> Result<(), TuiError> {
    if io::stdout().is_terminal() { Ok(()) } else { Err(TuiError::NotATerminal) }
}

impl Tui {
    /// Enters raw mode and the alternate screen, and installs a panic hook that restores both
    /// before the panic message is printed.
    pub fn enter() -> Result<Tui, TuiError> {
        ensure_terminal()?;
        match ratatui::try_init() {
            Ok(terminal) => Ok(Tui { terminal }),
            Err(error) => {
                ratatui::restore();
                Err(TuiError::Setup(error))
            }
        }
    }

    /// The terminal to draw on.
    pub fn terminal(&mut self) -> &mut DefaultTerminal {
        &mut self.terminal
    }
}

impl Drop for Tui {
    fn drop(&mut self) {
        ratatui::restore();
    }
}
