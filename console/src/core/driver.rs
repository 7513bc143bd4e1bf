//! Carrying out what the app decided: each [`Update`]'s log events go to the [`LogSink`] (the
//! journal), its effect to the matching service. The terminal's event loop and the headless
//! script player both drive the app through here. Nothing here waits on work: services answer
//! through the queue.

use super::action::{Action, Effect};
use super::app::{App, Update};
use super::boundary::{GuideService, Services};
use super::messages::Outcome;
use super::queue::{ActionQueue, ActionSender};
use crate::logs::LogSink;
use crate::strings;

/// Why the event loop stopped early.
#[derive(Debug, thiserror::Error)]
pub enum LoopError {
    /// Reading terminal events failed.
    #[error("cannot read terminal input: {0}")]
    Input(std::io::Error),
    /// Drawing failed.
    #[error("cannot draw on the terminal: {0}")]
    Draw(String),
    /// The session log or the recording failed to record an event.
    #[error("cannot record the session: {0:#}")]
    Log(anyhow::Error),
}

/// Something that applies actions: the app itself, or the terminal screen around it.
pub trait Reducer {
    /// Applies `action` and says what it asks of the world.
    fn update(&mut self, action: Action) -> Update;
}

impl Reducer for App {
    fn update(&mut self, action: Action) -> Update {
        App::update(self, action)
    }
}

/// Applies one action, records its log events and dispatches its effect.
pub fn apply(
    reducer: &mut dyn Reducer,
    action: Action,
    services: &mut Services,
    reply: &ActionSender,
    log: &mut dyn LogSink,
) -> Result<(), LoopError> {
    let update = reducer.update(action);
    let recorded = log.record(update.log, update.next_trial);
    if let Some(effect) = update.effect {
        dispatch(effect, services, reply);
    }
    recorded.map_err(LoopError::Log)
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
        Effect::Preview(preview) => {
            if let Some(robot) = services.robot.as_mut() {
                robot.preview(*preview);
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
    reducer: &mut dyn Reducer,
    queue: &mut ActionQueue,
    services: &mut Services,
    log: &mut dyn LogSink,
) -> Result<(), LoopError> {
    let reply = queue.sender();
    while let Some(action) = queue.try_next() {
        apply(reducer, action, services, &reply, log)?;
    }
    Ok(())
}
