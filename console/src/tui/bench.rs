//! Frame-render benchmark: how long the console takes to draw one frame, headless.

use std::time::{Duration, Instant};

use ratatui::Terminal;
use ratatui::backend::TestBackend;

use super::screen::Screen;

/// Why the benchmark could not run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// The requested terminal has no cells.
    #[error("cannot render on a {width}×{height} terminal: both sides must be at least 1")]
    EmptyTerminal {
        /// The width asked for.
        width: u16,
        /// The height asked for.
        height: u16,
    },
}

/// Draws `screen` `frames` times on an in-memory `width` × `height` terminal and returns each
/// frame's time (layout, widgets and the diff against the previous frame).
///
/// Every frame is drawn in full: the buffers are cleared first, as after a resize.
pub fn frame_times(screen: &Screen, width: u16, height: u16, frames: usize) -> Result<Vec<Duration>, BenchError> {
    if width == 0 || height == 0 {
        return Err(BenchError::EmptyTerminal { width, height });
    }
    let Ok(mut terminal) = Terminal::new(TestBackend::new(width, height));
    let mut times = Vec::with_capacity(frames);
    for _ in 0..frames {
        let Ok(()) = terminal.clear();
        let start = Instant::now();
        let Ok(_) = terminal.draw(|frame| screen.draw(frame));
        times.push(start.elapsed());
    }
    Ok(times)
}
