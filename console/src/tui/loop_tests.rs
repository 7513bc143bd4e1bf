//! The event loop and the services behind it, driven headless with hand-made services; and the
//! frame benchmark.

use std::sync::{Arc, Mutex};
use std::time::Duration;

use crossterm::event::{Event, KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use ratatui::backend::TestBackend;

use super::bench;
use super::event_loop;
use super::keys::KeyConfig;
use super::tests::{demo_app, demo_path, proposal_from};
use crate::core::action::{Action, Effect};
use crate::core::boundary::{ReshapeService, RobotService, Services};
use crate::core::driver::{self, Reducer};
use crate::core::messages::{ExecuteRequest, ExecutionId, LinkState, Outcome, ReshapeRequest};
use crate::core::queue::{ActionQueue, ActionSender};
use crate::core::state::{ReshapeState, SpeechState};
use crate::strings;

/// Answers every reshape at once with a hand-made proposal, keeping what it was asked.
struct InstantReshaper(Arc<Mutex<Vec<ReshapeRequest>>>);

impl ReshapeService for InstantReshaper {
    fn reshape(&mut self, request: ReshapeRequest, reply: ActionSender) {
        let proposal = proposal_from(&request.original, &[]);
        reply.send(Action::ProposalReady(request.id, Box::new(proposal)));
        self.0.lock().unwrap().push(request);
    }
}

/// Keeps what it is asked to execute and reports success.
struct RecordingRobot(Arc<Mutex<Vec<ExecuteRequest>>>);

impl RobotService for RecordingRobot {
    fn execute(&mut self, request: ExecuteRequest, reply: ActionSender) {
        reply.send(Action::Outcome(request.id, Outcome::Succeeded { duration: Duration::from_millis(10) }));
        self.0.lock().unwrap().push(request);
    }

    fn cancel(&mut self, _id: ExecutionId, _reply: ActionSender) {}
}

fn key_events(keys: &[(KeyCode, KeyModifiers)]) -> Vec<std::io::Result<Event>> {
    keys.iter().map(|&(code, modifiers)| Ok(Event::Key(KeyEvent::new(code, modifiers)))).collect()
}

#[tokio::test]
async fn the_event_loop_carries_a_confirmed_command_to_the_robot() {
    let reshapes = Arc::new(Mutex::new(Vec::new()));
    let executions = Arc::new(Mutex::new(Vec::new()));
    let mut services = Services {
        reshaper: Some(Box::new(InstantReshaper(reshapes.clone()))),
        robot: Some(Box::new(RecordingRobot(executions.clone()))),
        ..Services::default()
    };
    let mut keys: Vec<(KeyCode, KeyModifiers)> =
        "closer".chars().map(|c| (KeyCode::Char(c), KeyModifiers::NONE)).collect();
    keys.extend([(KeyCode::Enter, KeyModifiers::NONE), (KeyCode::Enter, KeyModifiers::NONE)]);
    let events = futures::stream::iter(key_events(&keys));
    let mut app = demo_app(KeyConfig::default());
    let mut queue = ActionQueue::new();
    queue.sender().send(Action::LinkChanged(LinkState::Connected { peer: "SimPanda".into() }));
    let Ok(mut terminal) = Terminal::new(TestBackend::new(80, 24));
    event_loop::run(&mut terminal, &mut app, events, &mut queue, &mut services, &mut ()).await.unwrap();

    let reshapes = reshapes.lock().unwrap();
    assert_eq!(reshapes.len(), 1);
    assert_eq!(reshapes[0].command, "closer");
    let executions = executions.lock().unwrap();
    assert_eq!(executions.len(), 1, "the second Enter confirmed the proposal");
    assert_eq!(executions[0].trajectory, proposal_from(&demo_path(), &[]).reshaped);
    assert!(matches!(app.state().robot.last_outcome, Some(Outcome::Succeeded { .. })));
    assert!(terminal.backend().to_string().contains(strings::OUTCOME_SUCCEEDED));
}

#[tokio::test]
async fn the_event_loop_stops_on_the_quit_key() {
    use futures::StreamExt;
    let events = futures::stream::iter(key_events(&[(KeyCode::Char('q'), KeyModifiers::CONTROL)]))
        .chain(futures::stream::pending());
    let mut app = demo_app(KeyConfig::default());
    let mut queue = ActionQueue::new();
    let Ok(mut terminal) = Terminal::new(TestBackend::new(80, 24));
    let mut services = Services::default();
    let mut observer = ();
    let run = event_loop::run(&mut terminal, &mut app, Box::pin(events), &mut queue, &mut services, &mut observer);
    tokio::time::timeout(Duration::from_secs(10), run).await.expect("the loop ends").unwrap();
    assert!(app.should_quit());
}

#[test]
fn without_services_the_console_says_what_is_missing() {
    let mut app = demo_app(KeyConfig::default());
    let mut queue = ActionQueue::new();
    let mut services = Services::default();
    let sender = queue.sender();
    sender.send(Action::Submit("closer to the bottle".into()));
    sender.send(Action::Talk);
    driver::drain(&mut app, &mut queue, &mut services, &mut ()).unwrap();
    let session = app.state();
    assert!(matches!(&session.reshape, ReshapeState::Failed { reason, .. } if reason == strings::NO_RESHAPER));
    assert_eq!(session.speech, SpeechState::Failed(strings::NO_SPEECH.into()));
}

#[test]
fn without_a_robot_a_confirmed_path_fails_with_the_reason() {
    let mut app = demo_app(KeyConfig::default());
    let mut queue = ActionQueue::new();
    let mut reshaper_requests = Vec::new();
    let sender = queue.sender();
    // The link says connected, but no robot service answers behind it.
    app.update(Action::LinkChanged(LinkState::Connected { peer: "SimPanda".into() }));
    if let Some(Effect::Reshape(request)) = app.update(Action::Submit("closer to the bottle".into())).effect {
        reshaper_requests.push(request);
    }
    let request = reshaper_requests.pop().expect("the submit asked for a reshape");
    sender.send(Action::ProposalReady(request.id, Box::new(proposal_from(&request.original, &[]))));
    sender.send(Action::Confirm);
    driver::drain(&mut app, &mut queue, &mut Services::default(), &mut ()).unwrap();
    let robot = &app.state().robot;
    assert_eq!(robot.running, None);
    assert_eq!(robot.last_outcome, Some(Outcome::Failed { reason: strings::NO_ROBOT.into() }));
}

// --- benchmark ------------------------------------------------------------------------------------

#[test]
fn the_frame_benchmark_returns_one_time_per_frame() {
    let screen = demo_app(KeyConfig::default());
    let times = bench::frame_times(&screen, 160, 48, 5).unwrap();
    assert_eq!(times.len(), 5);
    assert!(times.iter().all(|time| *time > Duration::ZERO));
}

#[test]
fn the_frame_benchmark_refuses_an_empty_terminal() {
    let screen = demo_app(KeyConfig::default());
    let error = bench::frame_times(&screen, 0, 48, 5).unwrap_err();
    assert_eq!(error.to_string(), "cannot render on a 0×48 terminal: both sides must be at least 1");
}
