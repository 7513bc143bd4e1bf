//! The terminal: raw mode and the alternate screen while the console runs, restored when it ends,
//! on error, and on panic.

use std::io::{self, IsTerminal};

use ratatui::DefaultTerminal;

/// The console's terminal. Dropping it restores the terminal.
pub struct Tui {
    terminal: DefaultTerminal,
    mouse: bool,
}

fn release_mouse() {
    let _ = crossterm::execute!(io::stdout(), crossterm::event::DisableMouseCapture);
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
    /// Enters raw mode and the alternate screen (and captures the mouse when `mouse` is set, for
    /// drawing), and installs a panic hook that restores all of it before the panic message is
    /// printed.
    pub fn enter(mouse: bool) -> Result<Tui, TuiError> {
        ensure_terminal()?;
        let terminal = match ratatui::try_init() {
            Ok(terminal) => terminal,
            Err(error) => {
                ratatui::restore();
                return Err(TuiError::Setup(error));
            }
        };
        if mouse {
            let restore_terminal = std::panic::take_hook();
            std::panic::set_hook(Box::new(move |info| {
                release_mouse();
                restore_terminal(info);
            }));
            if let Err(error) = crossterm::execute!(io::stdout(), crossterm::event::EnableMouseCapture) {
                ratatui::restore();
                return Err(TuiError::Setup(error));
            }
        }
        Ok(Tui { terminal, mouse })
    }

    /// The terminal to draw on.
    pub fn terminal(&mut self) -> &mut DefaultTerminal {
        &mut self.terminal
    }
}

impl Drop for Tui {
    fn drop(&mut self) {
        if self.mouse {
            release_mouse();
        }
        ratatui::restore();
    }
}
