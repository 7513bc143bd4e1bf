//! A property test of the console's state machine: random sessions of key presses, script-like
//! actions, proposals (safe, unsafe, about unknown objects, late), robot feedback, outcomes and
//! link faults, driven through the screen and the app exactly as the event loop does.
//!
//! The invariant the console exists for: every send is the answer to a confirmation of exactly
//! the pending proposal, which passed its safety check and names an object the scene has, while
//! the link was connected and no other execution ran. `SAYSHAPE_FUZZ_CASES` sets the number of
//! sessions (default [`DEFAULT_CASES`]; `cargo xtask fuzz` runs more).

use std::sync::{Arc, OnceLock};
use std::time::{Duration, Instant};

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use reshaper::Scene;
use robot_link::JointTrajectory;

use super::keys::KeyConfig;
use super::screen::Screen;
use super::tests::{demo_path, proposal_from};
use crate::core::action::{Action, Effect, TrialResult};
use crate::core::app::App;
use crate::core::driver::Reducer;
use crate::core::messages::{ExecutionId, LinkState, Outcome, RequestId, RobotFeedback, Transcript};
use crate::core::state::{ReshapeState, StudyLabels};
use crate::logs::session::Interface;
use crate::pipeline::safety::too_close_to_the_glasses;
use crate::pipeline::{Proposal, SafetyChecker};

/// Sessions generated when `SAYSHAPE_FUZZ_CASES` is not set.
const DEFAULT_CASES: u32 = 2_000;
/// The longest generated session, in steps.
const MAX_STEPS: usize = 60;

/// One thing that happens in a generated session.
#[derive(Debug, Clone)]
enum Step {
    /// A key the operator presses.
    Key(KeyCode, bool),
    /// An action a script step or a panel would queue.
    Act(ScriptAct),
    /// The reshaper answers: the current request, or one superseded.
    Answer { current: bool, safe: bool, unknown: bool, planned: bool },
    /// The reshaper fails.
    ReshapeFails { current: bool },
    /// The link changes state.
    Link(u8),
    /// The robot reports progress on the running execution or on another one.
    Feedback { current: bool, progress: f64 },
    /// An execution ends.
    Ends { current: bool, kind: u8 },
}

/// Script-like actions.
#[derive(Debug, Clone)]
enum ScriptAct {
    Submit(&'static str),
    Confirm,
    Reject,
    Undo,
    Redo,
    Pick(usize),
    Mark(bool),
    Cancel,
    Heard(&'static str),
}

fn keys() -> impl Strategy<Value = Step> {
    let code = prop_oneof![
        Just(KeyCode::Enter),
        Just(KeyCode::Esc),
        Just(KeyCode::Char('y')),
        Just(KeyCode::Char('n')),
        Just(KeyCode::Char('e')),
        Just(KeyCode::Char('1')),
        Just(KeyCode::Char('2')),
        Just(KeyCode::Char('9')),
        Just(KeyCode::Char('z')),
        Just(KeyCode::Char('s')),
        Just(KeyCode::Char('f')),
        Just(KeyCode::Char('a')),
        Just(KeyCode::Up),
        Just(KeyCode::Backspace),
    ];
    (code, any::<bool>()).prop_map(|(code, ctrl)| Step::Key(code, ctrl))
}

fn script_acts() -> impl Strategy<Value = Step> {
    prop_oneof![
        3 => prop::sample::select(vec!["closer to the bottle", "", "keep away from the kettle"]).prop_map(ScriptAct::Submit),
        3 => Just(ScriptAct::Confirm),
        1 => Just(ScriptAct::Reject),
        1 => Just(ScriptAct::Undo),
        1 => Just(ScriptAct::Redo),
        1 => (0usize..5).prop_map(ScriptAct::Pick),
        1 => any::<bool>().prop_map(ScriptAct::Mark),
        1 => Just(ScriptAct::Cancel),
        1 => prop::sample::select(vec!["stay away from the glasses", "a bit to the left"]).prop_map(ScriptAct::Heard),
    ]
    .prop_map(Step::Act)
}

fn steps() -> impl Strategy<Value = Step> {
    prop_oneof![
        3 => keys(),
        3 => script_acts(),
        3 => (prop::bool::weighted(0.8), prop::bool::weighted(0.7), prop::bool::weighted(0.2), any::<bool>())
            .prop_map(|(current, safe, unknown, planned)| Step::Answer { current, safe, unknown, planned }),
        1 => any::<bool>().prop_map(|current| Step::ReshapeFails { current }),
        2 => prop_oneof![1 => 0u8..3, 2 => Just(3u8)].prop_map(Step::Link),
        1 => (any::<bool>(), 0.0..1.0f64).prop_map(|(current, progress)| Step::Feedback { current, progress }),
        2 => (any::<bool>(), 0u8..4).prop_map(|(current, kind)| Step::Ends { current, kind }),
    ]
}

/// The plan the demo path's safety check makes, shared by the generated proposals.
fn demo_plan() -> Option<JointTrajectory> {
    static PLAN: OnceLock<Option<JointTrajectory>> = OnceLock::new();
    PLAN.get_or_init(|| SafetyChecker::for_scene(&Scene::demo()).check(&demo_path(), &demo_path(), None).plan).clone()
}

/// A session being played, with what it sent.
struct Session {
    screen: Screen,
    sends: usize,
}

impl Session {
    fn new() -> Session {
        let labels = StudyLabels { participant: "P1".into(), interface: Interface::Nl, first_trial: 1 };
        let app = App::new(Arc::new(Scene::demo()), demo_path(), labels, Instant::now());
        Session { screen: Screen::new(app, KeyConfig::default()), sends: 0 }
    }

    /// The action `step` stands for in the current state, if any.
    fn action(&mut self, step: &Step) -> Option<Action> {
        let state = self.screen.state();
        let awaited = match &state.reshape {
            ReshapeState::Running { id, .. } => *id,
            _ => RequestId(u64::MAX),
        };
        let running = state.robot.running.as_ref().map_or(ExecutionId(u64::MAX), |running| running.id);
        fn pick<T>(current: bool, id: T, other: T) -> T {
            if current { id } else { other }
        }
        Some(match step {
            Step::Key(code, ctrl) => {
                let modifiers = if *ctrl { KeyModifiers::CONTROL } else { KeyModifiers::NONE };
                return self.screen.handle_key(KeyEvent::new(*code, modifiers));
            }
            Step::Act(act) => script_action(act),
            Step::Answer { current, safe, unknown, planned } => {
                let mut proposal = proposal_from(&state.history.current().trajectory, &[]);
                if !safe {
                    proposal.safety.violations.push(too_close_to_the_glasses());
                }
                proposal.unknown_target = unknown.then(|| "no 'kettle' in this scene".to_string());
                proposal.safety.plan = if *planned { demo_plan() } else { None };
                Action::ProposalReady(pick(*current, awaited, RequestId(awaited.0.wrapping_sub(1))), Box::new(proposal))
            }
            Step::ReshapeFails { current } => {
                Action::ReshapeFailed(pick(*current, awaited, RequestId(0)), "the model failed".into())
            }
            Step::Link(kind) => Action::LinkChanged(match kind {
                0 => LinkState::Connecting,
                1 => LinkState::Lost { reason: "the controller stopped answering".into() },
                2 => LinkState::Disconnected,
                _ => LinkState::Connected { peer: "SimPanda".into() },
            }),
            Step::Feedback { current, progress } => Action::RobotFeedback(RobotFeedback {
                execution: pick(*current, running, ExecutionId(0)),
                progress: *progress,
                tool_position: Some([0.4, 0.0, 0.2]),
            }),
            Step::Ends { current, kind } => Action::Outcome(
                pick(*current, running, ExecutionId(0)),
                match kind {
                    0 => Outcome::Succeeded { duration: Duration::from_secs(2) },
                    1 => Outcome::Cancelled,
                    2 => Outcome::Failed { reason: "the controller aborted the goal".into() },
                    _ => Outcome::Refused { violations: vec![too_close_to_the_glasses()] },
                },
            ),
        })
    }

    /// Applies `step` and checks every send it caused against the state just before it.
    fn play(&mut self, step: &Step) -> Result<(), TestCaseError> {
        let Some(action) = self.action(step) else { return Ok(()) };
        let before = self.screen.state().clone();
        let confirm = action == Action::Confirm;
        let update = self.screen.update(action);
        let Some(Effect::Execute(request)) = update.effect else { return Ok(()) };
        self.sends += 1;
        prop_assert!(confirm, "a send without a confirmation: {step:?}");
        let pending: Option<&Proposal> = before.pending();
        let Some(pending) = pending else { return Err(TestCaseError::fail("a send with no proposal pending")) };
        prop_assert!(pending.safety.is_ok(), "an unsafe proposal was sent");
        prop_assert!(pending.unknown_target.is_none(), "a proposal about an unknown object was sent");
        prop_assert_eq!(&request.trajectory, &pending.reshaped, "the send is not the confirmed proposal");
        prop_assert_eq!(&request.plan, &pending.safety.plan, "the send is not the confirmed plan");
        prop_assert!(before.robot.link.is_connected(), "a send while the link was {:?}", before.robot.link);
        prop_assert!(before.robot.running.is_none(), "a send while another execution ran");
        let running = self.screen.state().robot.running.as_ref().map(|running| running.id);
        prop_assert_eq!(running, Some(request.id), "the console does not track the execution it sent");
        Ok(())
    }
}

fn script_action(act: &ScriptAct) -> Action {
    match act {
        ScriptAct::Submit(text) => Action::Submit((*text).to_string()),
        ScriptAct::Confirm => Action::Confirm,
        ScriptAct::Reject => Action::Reject,
        ScriptAct::Undo => Action::Undo,
        ScriptAct::Redo => Action::Redo,
        ScriptAct::Pick(index) => Action::PickTarget(*index),
        ScriptAct::Mark(success) => {
            Action::MarkTrial(if *success { TrialResult::Success } else { TrialResult::Failure })
        }
        ScriptAct::Cancel => Action::CancelExecution,
        ScriptAct::Heard(text) => Action::TranscriptReady(Transcript {
            text: (*text).to_string(),
            heard: (*text).to_string(),
            corrections: Vec::new(),
            source: "microphone".into(),
            confidence: 0.9,
            needs_confirmation: false,
        }),
    }
}

/// Sessions to generate: `SAYSHAPE_FUZZ_CASES`, or [`DEFAULT_CASES`].
fn cases() -> u32 {
    std::env::var("SAYSHAPE_FUZZ_CASES").ok().and_then(|cases| cases.parse().ok()).unwrap_or(DEFAULT_CASES)
}

#[test]
fn every_send_answers_a_confirmation_of_the_safe_pending_proposal_on_an_idle_connected_link() {
    let mut runner = TestRunner::new(Config { cases: cases(), failure_persistence: None, ..Config::default() });
    let sessions = prop::collection::vec(steps(), 1..MAX_STEPS);
    let sends = std::sync::atomic::AtomicUsize::new(0);
    runner
        .run(&sessions, |steps| {
            let mut session = Session::new();
            for step in &steps {
                session.play(step)?;
            }
            sends.fetch_add(session.sends, std::sync::atomic::Ordering::Relaxed);
            Ok(())
        })
        .unwrap();
    let sends = sends.into_inner();
    eprintln!("{} generated sessions sent {sends} times, each checked", cases());
    assert!(sends > 0, "the generated sessions never sent anything: the property was not exercised");
}
