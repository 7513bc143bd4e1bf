//! The terminal's event loop: terminal events and queued actions in, through the screen to the
//! app, effects out to the services, a redraw after each batch.

use std::io;
use std::time::{Duration, Instant};

use crossterm::event::Event;
use futures::{Stream, StreamExt};
use ratatui::Terminal;
use ratatui::backend::Backend;

use super::screen::Screen;
use crate::core::action::Action;
use crate::core::boundary::Services;
use crate::core::driver::{LoopError, apply, drain};
use crate::core::queue::ActionQueue;
use crate::logs::LogSink;

/// How often the clock ticks (the study timer shows seconds).
pub const TICK: Duration = Duration::from_secs(1);

fn draw<B: Backend>(terminal: &mut Terminal<B>, screen: &Screen) -> Result<(), LoopError> {
    terminal.draw(|frame| screen.draw(frame)).map(drop).map_err(|error| LoopError::Draw(error.to_string()))
}

/// Runs the console until the operator quits or the input ends.
///
/// `events` is the terminal's event stream (crossterm's `EventStream` in the binary, a scripted
/// stream in tests). The terminal is redrawn after each event, batch of actions and clock tick.
pub async fn run<B, E>(
    terminal: &mut Terminal<B>,
    screen: &mut Screen,
    mut events: E,
    queue: &mut ActionQueue,
    services: &mut Services,
    log: &mut dyn LogSink,
) -> Result<(), LoopError>
where
    B: Backend,
    E: Stream<Item = io::Result<Event>> + Unpin,
{
    let mut ticks = tokio::time::interval(TICK);
    ticks.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let sender = queue.sender();
    draw(terminal, screen)?;
    while !screen.should_quit() {
        tokio::select! {
            event = events.next() => match event {
                Some(Ok(Event::Key(key))) => {
                    if let Some(action) = screen.handle_key(key) {
                        sender.send(action);
                    }
                }
                Some(Ok(Event::Mouse(mouse))) => {
                    if let Some(action) = screen.handle_mouse(mouse) {
                        sender.send(action);
                    }
                }
                Some(Ok(Event::Resize(..))) => {}
                Some(Ok(_)) => continue,
                Some(Err(error)) => return Err(LoopError::Input(error)),
                None => break,
            },
            Some(action) = queue.next() => {
                apply(screen, action, services, &sender, log)?;
            }
            _ = ticks.tick() => {
                sender.send(Action::Tick(Instant::now()));
            }
        }
        drain(screen, queue, services, log)?;
        draw(terminal, screen)?;
    }
    Ok(())
}
