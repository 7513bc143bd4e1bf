//! The event loop: terminal events and queued actions in, effects out to the services, a redraw
//! after each batch. Nothing here waits on work: services answer through the queue.

use std::io;
use std::time::{Duration, Instant};

use crossterm::event::Event;
use futures::{Stream, StreamExt};
use ratatui::Terminal;
use ratatui::backend::Backend;

use super::action::{Action, ActionQueue, ActionSender, Effect};
use super::app::App;
use super::boundary::{GuideService, Outcome, Services};
use super::strings;

/// How often the clock ticks (the study timer shows seconds).
pub const TICK: Duration = Duration::from_secs(1);

/// Why the event loop stopped early.
#[derive(Debug, thiserror::Error)]
pub enum LoopError {
    /// Reading terminal events failed.
    #[error("cannot read terminal input: {0}")]
    Input(io::Error),
    /// Drawing failed.
    #[error("cannot draw on the terminal: {0}")]
    Draw(String),
    /// The observer (the session log and recording) failed to record an action.
    #[error("cannot record the session: {0:#}")]
    Observer(anyhow::Error),
}

/// Watches every action the app applies: the session log and the Rerun recording hang here.
pub trait Observer {
    /// Called just before `app` applies `action`.
    fn before(&mut self, app: &App, action: &Action);
    /// Called after `app` applied `action`, with the effect it asked for.
    fn after(&mut self, app: &App, action: &Action, effect: Option<&Effect>) -> anyhow::Result<()>;
}

/// Watching nothing: the loop without a session log (benchmarks and tests).
impl Observer for () {
    fn before(&mut self, _app: &App, _action: &Action) {}
    fn after(&mut self, _app: &App, _action: &Action, _effect: Option<&Effect>) -> anyhow::Result<()> {
        Ok(())
    }
}

/// Applies one action to the app, shows it to the observer and dispatches its effect.
pub fn apply(
    app: &mut App,
    action: Action,
    services: &mut Services,
    reply: &ActionSender,
    observer: &mut dyn Observer,
) -> Result<(), LoopError> {
    observer.before(app, &action);
    let effect = app.update(action.clone());
    let observed = observer.after(app, &action, effect.as_ref());
    if let Some(effect) = effect {
        dispatch(effect, services, reply);
    }
    observed.map_err(LoopError::Observer)
}

/// Hands an effect to its service, or answers at once that the service is not plugged in.
pub fn dispatch(effect: Effect, services: &mut Services, reply: &ActionSender) {
    match effect {
        Effect::Reshape(request) => match services.reshaper.as_mut() {
            Some(reshaper) => reshaper.reshape(request, reply.clone()),
            None => {
                reply.send(Action::ReshapeFailed(request.id, strings::NO_RESHAPER.to_string()));
            }
        },
        Effect::Plan(request) => match services.paths.as_mut() {
            Some(paths) => paths.plan(request, reply.clone()),
            None => {
                reply.send(Action::ReshapeFailed(request.id, strings::NO_PATHS.to_string()));
            }
        },
        Effect::PushHand(push) => with_guide(services, reply, |guide, reply| guide.push(push, reply)),
        Effect::StartRecording => with_guide(services, reply, |guide, reply| guide.start_recording(reply)),
        Effect::StopRecording => with_guide(services, reply, |guide, reply| guide.stop_recording(reply)),
        Effect::Execute(request) => match services.robot.as_mut() {
            Some(robot) => robot.execute(request, reply.clone()),
            None => {
                reply.send(Action::Outcome(request.id, Outcome::Failed { reason: strings::NO_ROBOT.to_string() }));
            }
        },
        Effect::CancelExecution(id) => {
            if let Some(robot) = services.robot.as_mut() {
                robot.cancel(id, reply.clone());
            }
        }
        Effect::StartListening => match services.speech.as_mut() {
            Some(speech) => speech.start_listening(reply.clone()),
            None => {
                reply.send(Action::SpeechFailed(strings::NO_SPEECH.to_string()));
            }
        },
        Effect::StopListening => match services.speech.as_mut() {
            Some(speech) => speech.stop_listening(reply.clone()),
            None => {
                reply.send(Action::SpeechFailed(strings::NO_SPEECH.to_string()));
            }
        },
    }
}

/// Hands a kinesthetic effect to the guide service, or answers at once that none is plugged in.
fn with_guide(services: &mut Services, reply: &ActionSender, ask: impl FnOnce(&mut dyn GuideService, ActionSender)) {
    match services.guide.as_mut() {
        Some(guide) => ask(guide.as_mut(), reply.clone()),
        None => {
            reply.send(Action::GuideFailed(strings::NO_GUIDE.to_string()));
        }
    }
}

/// Applies every queued action, dispatching their effects (which may queue more answers).
pub fn drain(
    app: &mut App,
    queue: &mut ActionQueue,
    services: &mut Services,
    observer: &mut dyn Observer,
) -> Result<(), LoopError> {
    let reply = queue.sender();
    while let Some(action) = queue.try_next() {
        apply(app, action, services, &reply, observer)?;
    }
    Ok(())
}

fn draw<B: Backend>(terminal: &mut Terminal<B>, app: &App) -> Result<(), LoopError> {
    terminal.draw(|frame| app.draw(frame)).map(drop).map_err(|error| LoopError::Draw(error.to_string()))
}

/// Runs the console until the operator quits or the input ends.
///
/// `events` is the terminal's event stream (crossterm's `EventStream` in the binary, a scripted
/// stream in tests). The terminal is redrawn after each event, batch of actions and clock tick.
pub async fn run<B, E>(
    terminal: &mut Terminal<B>,
    app: &mut App,
    mut events: E,
    queue: &mut ActionQueue,
    services: &mut Services,
    observer: &mut dyn Observer,
) -> Result<(), LoopError>
where
    B: Backend,
    E: Stream<Item = io::Result<Event>> + Unpin,
{
    let mut ticks = tokio::time::interval(TICK);
    ticks.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let sender = queue.sender();
    draw(terminal, app)?;
    while !app.should_quit() {
        tokio::select! {
            event = events.next() => match event {
                Some(Ok(Event::Key(key))) => {
                    if let Some(action) = app.handle_key(key) {
                        sender.send(action);
                    }
                }
                Some(Ok(Event::Mouse(mouse))) => {
                    if let Some(action) = app.handle_mouse(mouse) {
                        sender.send(action);
                    }
                }
                Some(Ok(Event::Resize(..))) => {}
                Some(Ok(_)) => continue,
                Some(Err(error)) => return Err(LoopError::Input(error)),
                None => break,
            },
            Some(action) = queue.next() => {
                apply(app, action, services, &sender, observer)?;
            }
            _ = ticks.tick() => {
                sender.send(Action::Tick(Instant::now()));
            }
        }
        drain(app, queue, services, observer)?;
        draw(terminal, app)?;
    }
    Ok(())
}
