//! Screen snapshots and key-driven tests of the operator loop, on an in-memory terminal.

use std::sync::Arc;
use std::time::{Duration, Instant};

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::style::Color;
use reshaper::model::ObjectSimilarity;
use reshaper::{Scene, Trajectory};
use robot_link::Violation;

use super::components::plot::{EXECUTED_COLOUR, ORIGINAL_COLOUR, PROPOSAL_COLOUR};
use super::keys::KeyConfig;
use super::screen::Screen;
use crate::core::action::{Action, Effect, TrialResult};
use crate::core::app::App;
use crate::core::driver::Reducer;
use crate::core::messages::{
    Correction, ExecuteRequest, ExecutionId, HandMove, HandReport, LinkState, Outcome, PlanRequest, ReshapeRequest,
    RobotFeedback, Transcript,
};
use crate::core::state::{ReshapeState, SpeechState, StudyLabels};
use crate::logs::session::Interface;
use crate::pipeline::interface_paths::{CostWeights, ManualInput};
use crate::pipeline::proposal::total_only;
use crate::pipeline::safety::PathPlace;
use crate::pipeline::{Proposal, SafetyReport, SafetyViolation, Target};
use crate::strings;

/// Two violations, as the safety check reports them (their sentences are on the snapshots).
fn violations() -> Vec<SafetyViolation> {
    vec![
        SafetyViolation {
            what: Violation::TooCloseToObject {
                object: "crystal glasses".into(),
                distance: 0.004,
                required: 0.07,
                closest_index: 17,
            },
            place: Some(PathPlace { waypoint: 4, at_waypoint: false, waypoints: 9, position: [0.39, -0.05, 0.25] }),
        },
        SafetyViolation {
            what: Violation::OutsideHeightBand { count: 1, first_index: 30, z: 0.64, min: 0.05, max: 0.6 },
            place: Some(PathPlace { waypoint: 6, at_waypoint: true, waypoints: 9, position: [0.4, 0.1, 0.64] }),
        },
    ]
}

pub(super) fn demo_path() -> Trajectory {
    Scene::demo().trajectory().expect("the demo gives waypoints").clone()
}

/// A hand-made proposal: the demo path with its middle bent 7 cm towards the robot.
pub(super) fn proposal_from(original: &Trajectory, violations: &[SafetyViolation]) -> Proposal {
    let last = original.len() - 1;
    let reshaped = original
        .waypoints()
        .iter()
        .enumerate()
        .map(|(index, p)| if index == 0 || index == last { *p } else { [p[0] - 0.07, p[1], p[2]] })
        .collect();
    let similarity = |label: &str, similarity| ObjectSimilarity { label: label.to_string(), similarity };
    Proposal {
        original: original.clone(),
        original_speed: vec![1.0; original.len()],
        reshaped_speed: vec![1.0; original.len()],
        reshaped: Trajectory::new(reshaped),
        target: Some(Target { label: "crystal glasses".into(), similarity: Some(0.93) }),
        similarities: vec![
            similarity("wine bottle", 0.41),
            similarity("crystal glasses", 0.93),
            similarity("cellphone", 0.12),
        ],
        safety: SafetyReport { violations: violations.to_vec(), ..SafetyReport::default() },
        timing: reshaper::model::StageTimings {
            encode: 4.0,
            decode: 19.0,
            refine: 0.0,
            follow: 0.0,
            resample: 0.0,
            total: 24.0,
        },
        unknown_target: None,
        notes: Vec::new(),
        model: None,
    }
}

pub(super) fn labels() -> StudyLabels {
    StudyLabels { participant: "P07".into(), interface: Interface::Nl, first_trial: 1 }
}

fn app_for(interface: Interface, keys: KeyConfig) -> Screen {
    let scene = Scene::demo();
    let original = demo_path();
    Screen::new(App::new(Arc::new(scene), original, StudyLabels { interface, ..labels() }, Instant::now()), keys)
}

pub(super) fn demo_app(keys: KeyConfig) -> Screen {
    app_for(Interface::Nl, keys)
}

/// Drives an app with keys and actions, keeping every effect it asked for.
pub(super) struct Harness {
    app: Screen,
    effects: Vec<Effect>,
}

impl Harness {
    /// A connected console on the NL interface.
    pub(super) fn new() -> Harness {
        Harness::for_interface(Interface::Nl)
    }

    /// A console on `interface` whose robot link is connected (to "SimPanda").
    fn for_interface(interface: Interface) -> Harness {
        let mut harness = Harness::unplugged(interface);
        harness.apply(Action::LinkChanged(LinkState::Connected { peer: "SimPanda".into() }));
        harness
    }

    /// A console on `interface` without a robot link.
    fn unplugged(interface: Interface) -> Harness {
        Harness { app: app_for(interface, KeyConfig::default()), effects: Vec::new() }
    }

    fn mouse(&mut self, kind: MouseEventKind, column: u16, row: u16) {
        let event = MouseEvent { kind, column, row, modifiers: KeyModifiers::NONE };
        if let Some(action) = self.app.handle_mouse(event) {
            self.apply(action);
        }
    }

    /// The last effect, which must be a plan request.
    fn last_plan(&self) -> PlanRequest {
        match self.effects.last() {
            Some(Effect::Plan(request)) => request.clone(),
            other => panic!("expected a plan request, got {other:?}"),
        }
    }

    fn key(&mut self, code: KeyCode, modifiers: KeyModifiers) {
        if let Some(action) = self.app.handle_key(KeyEvent::new(code, modifiers)) {
            self.apply(action);
        }
    }

    /// Presses `code` without modifiers.
    pub(super) fn press(&mut self, code: KeyCode) {
        self.key(code, KeyModifiers::NONE);
    }

    fn ctrl(&mut self, letter: char) {
        self.key(KeyCode::Char(letter), KeyModifiers::CONTROL);
    }

    fn type_text(&mut self, text: &str) {
        for c in text.chars() {
            self.press(KeyCode::Char(c));
        }
    }

    /// Applies `action`, keeping the effect it asks for.
    pub(super) fn apply(&mut self, action: Action) {
        if let Some(effect) = self.app.update(action).effect {
            self.effects.push(effect);
        }
    }

    /// Types `command`, presses Enter, and returns the reshape request it produced.
    pub(super) fn submit(&mut self, command: &str) -> ReshapeRequest {
        self.type_text(command);
        self.press(KeyCode::Enter);
        match self.effects.last() {
            Some(Effect::Reshape(request)) => request.clone(),
            other => panic!("Enter should ask for a reshape, got {other:?}"),
        }
    }

    /// Submits `command` and answers it with a proposal made from the request's original.
    fn propose(&mut self, command: &str, violations: &[SafetyViolation]) -> Proposal {
        let request = self.submit(command);
        let proposal = proposal_from(&request.original, violations);
        self.apply(Action::ProposalReady(request.id, Box::new(proposal.clone())));
        proposal
    }

    fn executions(&self) -> Vec<&ExecuteRequest> {
        self.effects
            .iter()
            .filter_map(|effect| match effect {
                Effect::Execute(request) => Some(request),
                _ => None,
            })
            .collect()
    }

    fn last_execution(&self) -> ExecuteRequest {
        (*self.executions().last().expect("something was sent")).clone()
    }

    fn original(&self) -> Trajectory {
        self.app.state().history.current().trajectory.clone()
    }

    /// The screen drawn on an in-memory terminal of `width` × `height` cells.
    pub(super) fn terminal(&self, width: u16, height: u16) -> Terminal<TestBackend> {
        let Ok(mut terminal) = Terminal::new(TestBackend::new(width, height));
        let Ok(_) = terminal.draw(|frame| self.app.draw(frame));
        terminal
    }

    /// The screen's text at `width` × `height`.
    pub(super) fn screen(&self, width: u16, height: u16) -> String {
        self.terminal(width, height).backend().to_string()
    }
}

/// How many braille cells (the plot's drawing, not its legend) have `colour`.
pub(super) fn count_plot_cells(terminal: &Terminal<TestBackend>, colour: Color) -> usize {
    let is_braille = |symbol: &str| symbol.chars().next().is_some_and(|c| ('\u{2801}'..='\u{28FF}').contains(&c));
    terminal.backend().buffer().content().iter().filter(|cell| cell.fg == colour && is_braille(cell.symbol())).count()
}

// --- snapshots of the main screens ----------------------------------------------------------

#[test]
fn snapshot_demo_scene_without_a_proposal() {
    let harness = Harness::new();
    insta::assert_snapshot!("idle_80x24", harness.screen(80, 24));
    insta::assert_snapshot!("idle_160x48", harness.screen(160, 48));
}

#[test]
fn snapshot_proposal_with_the_confirm_popup() {
    let mut harness = Harness::new();
    harness.propose("stay further away from the glasses", &[]);
    insta::assert_snapshot!("proposal_80x24", harness.screen(80, 24));
    insta::assert_snapshot!("proposal_160x48", harness.screen(160, 48));
}

#[test]
fn snapshot_proposal_with_safety_violations() {
    let mut harness = Harness::new();
    harness.propose("get much closer to the glasses", &violations());
    insta::assert_snapshot!("violations_80x24", harness.screen(80, 24));
    insta::assert_snapshot!("violations_160x48", harness.screen(160, 48));
}

#[test]
fn snapshot_execution_in_progress() {
    let mut harness = Harness::new();
    harness.apply(Action::LinkChanged(LinkState::Connected { peer: "SimPanda".into() }));
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Enter);
    let sent = harness.last_execution();
    for (index, point) in sent.trajectory.waypoints().iter().take(5).enumerate() {
        let progress = index as f64 / (sent.trajectory.len() - 1) as f64;
        harness.apply(Action::RobotFeedback(RobotFeedback {
            execution: sent.id,
            progress,
            tool_position: Some(*point),
        }));
    }
    insta::assert_snapshot!("executing_80x24", harness.screen(80, 24));
    insta::assert_snapshot!("executing_160x48", harness.screen(160, 48));
}

#[test]
fn snapshot_after_a_failed_reshape_and_a_finished_trial() {
    let mut harness = Harness::new();
    harness.ctrl('s');
    let request = harness.submit("avoid the cellphone");
    harness.apply(Action::ReshapeFailed(request.id, strings::NO_RESHAPER.into()));
    insta::assert_snapshot!("failed_80x24", harness.screen(80, 24));
}

// --- the other interfaces: Prog, Draw, Kinesthetic --------------------------------------------

#[test]
fn snapshot_prog_weights_with_the_distance_selected() {
    let mut harness = Harness::for_interface(Interface::Prog);
    harness.press(KeyCode::Right);
    harness.press(KeyCode::Tab);
    for _ in 0..6 {
        harness.press(KeyCode::Right);
    }
    insta::assert_snapshot!("prog_80x24", harness.screen(80, 24));
    insta::assert_snapshot!("prog_160x48", harness.screen(160, 48));
}

#[test]
fn snapshot_prog_proposal_with_its_sub_millisecond_latency() {
    let mut harness = Harness::for_interface(Interface::Prog);
    harness.press(KeyCode::Tab);
    harness.press(KeyCode::Right);
    harness.press(KeyCode::Enter);
    let request = harness.last_plan();
    let proposal = Proposal {
        target: Some(Target { label: "wine bottle".into(), similarity: None }),
        similarities: Vec::new(),
        timing: total_only(0.3),
        ..proposal_from(&request.original, &[])
    };
    harness.apply(Action::ProposalReady(request.id, Box::new(proposal)));
    let screen = harness.screen(160, 48);
    assert!(screen.contains(&format!("latency  {}", strings::LATENCY_UNDER_1_MS)), "{screen}");
    insta::assert_snapshot!("prog_proposal_160x48", screen);
}

#[test]
fn prog_keys_set_the_weights_and_enter_asks_for_the_optimised_path() {
    let mut harness = Harness::for_interface(Interface::Prog);
    harness.press(KeyCode::Right);
    harness.press(KeyCode::Down);
    harness.press(KeyCode::Char('+'));
    harness.press(KeyCode::Char('+'));
    harness.press(KeyCode::Left);
    for _ in 0..4 {
        harness.press(KeyCode::Tab);
    }
    harness.press(KeyCode::Right);
    harness.press(KeyCode::Enter);
    let request = harness.last_plan();
    let expected = CostWeights { target: 1, distance: 0.25, back: 0.25, ..CostWeights::default() };
    assert_eq!(request.input, ManualInput::Weights(expected));
    assert_eq!(request.original, demo_path());
    assert_eq!(harness.app.state().study.iterations, 1);
    let proposal = proposal_from(&request.original, &[]);
    harness.apply(Action::ProposalReady(request.id, Box::new(proposal.clone())));
    assert!(harness.app.is_confirming());
    harness.press(KeyCode::Char('e'));
    assert!(harness.app.is_confirming(), "a Prog proposal has no command to edit");
    harness.press(KeyCode::Enter);
    assert_eq!(harness.last_execution().trajectory, proposal.reshaped);
    assert_eq!(harness.original(), proposal.reshaped, "the optimised path is the new original");
}

/// Draws a stroke across the plot of an 80×24 screen from the start's side to the goal's.
fn draw_stroke(harness: &mut Harness) -> usize {
    harness.screen(80, 24);
    let cells: Vec<(u16, u16)> = (0..12).map(|step| (31 - 2 * step, 12 - (step % 3))).collect();
    harness.mouse(MouseEventKind::Down(MouseButton::Left), cells[0].0, cells[0].1);
    for &(column, row) in &cells[1..] {
        harness.mouse(MouseEventKind::Drag(MouseButton::Left), column, row);
    }
    cells.len()
}

#[test]
fn snapshot_draw_while_a_stroke_is_drawn() {
    let mut harness = Harness::for_interface(Interface::Draw);
    draw_stroke(&mut harness);
    insta::assert_snapshot!("draw_80x24", harness.screen(80, 24));
    insta::assert_snapshot!("draw_160x48", harness.screen(160, 48));
}

#[test]
fn a_mouse_stroke_on_the_plot_becomes_a_drawn_proposal_on_release() {
    let mut harness = Harness::for_interface(Interface::Draw);
    harness.screen(80, 24);
    harness.mouse(MouseEventKind::Down(MouseButton::Left), 0, 0);
    assert_eq!(harness.app.status_text().as_deref(), Some(strings::STATUS_DRAW_OFF_TABLE));
    let drawn = draw_stroke(&mut harness);
    assert!(harness.effects.is_empty(), "nothing is asked before the release");
    harness.mouse(MouseEventKind::Up(MouseButton::Left), 9, 10);
    let request = harness.last_plan();
    let ManualInput::Drawn(stroke) = &request.input else { panic!("{:?}", request.input) };
    assert_eq!(stroke.len(), drawn);
    let table = harness.app.state().scene.table;
    assert!(
        stroke
            .iter()
            .all(|p| p[0] >= table.min[0] && p[0] <= table.max[0] && p[1] >= table.min[1] && p[1] <= table.max[1])
    );
    assert!(stroke[drawn - 1][1] > stroke[0][1] + 0.3, "dragging left on the plot goes to the operator's left (+y)");
    harness.apply(Action::ProposalReady(request.id, Box::new(proposal_from(&request.original, &violations()))));
    harness.press(KeyCode::Enter);
    assert!(harness.executions().is_empty(), "an unsafe drawing is never sent");
    harness.press(KeyCode::Esc);
    assert!(!harness.app.is_confirming());
}

#[test]
fn snapshot_kinesthetic_while_recording() {
    let mut harness = Harness::for_interface(Interface::Kinesthetic);
    harness.press(KeyCode::Char(' '));
    for point in demo_path().waypoints().iter().take(5) {
        harness.apply(Action::GuideSample(*point));
    }
    insta::assert_snapshot!("kinesthetic_80x24", harness.screen(80, 24));
    insta::assert_snapshot!("kinesthetic_160x48", harness.screen(160, 48));
}

#[test]
fn the_recording_status_names_the_key_that_stops_it() {
    let mut harness = Harness::for_interface(Interface::Kinesthetic);
    harness.press(KeyCode::Char(' '));
    let status = harness.app.status_text().unwrap_or_default();
    assert_eq!(status, format!("{} Space", strings::STATUS_RECORDING));
    assert!(harness.screen(80, 24).contains(&status), "the status fits an 80-column screen");
}

#[test]
fn hand_keys_push_the_arm_and_the_recording_becomes_a_guided_proposal() {
    let mut harness = Harness::for_interface(Interface::Kinesthetic);
    harness.press(KeyCode::Home);
    let start = demo_path().start().unwrap();
    assert_eq!(harness.effects.last(), Some(&Effect::PushHand(HandMove::To(start))));
    harness.press(KeyCode::Left);
    assert_eq!(
        harness.effects.last(),
        Some(&Effect::PushHand(HandMove::By([0.0, 0.02, 0.0]))),
        "left is +y in the demo"
    );
    harness.press(KeyCode::PageUp);
    assert_eq!(harness.effects.last(), Some(&Effect::PushHand(HandMove::By([0.0, 0.0, 0.02]))));
    harness.apply(Action::HandSettled(HandReport { position: start, blocked: None }));
    assert_eq!(harness.app.state().guide.hand, Some(start));

    harness.press(KeyCode::Char(' '));
    assert_eq!(harness.effects.last(), Some(&Effect::StartRecording));
    harness.ctrl('s');
    assert_eq!(harness.app.status_text().as_deref(), Some(strings::STATUS_STOP_RECORDING_FIRST));
    harness.press(KeyCode::Char(' '));
    assert_eq!(harness.effects.last(), Some(&Effect::StopRecording));
    let recorded = demo_path().waypoints().to_vec();
    harness.apply(Action::Recorded(recorded.clone()));
    let request = harness.last_plan();
    assert_eq!(request.input, ManualInput::Guided(recorded));
    harness.apply(Action::ProposalReady(request.id, Box::new(proposal_from(&request.original, &[]))));
    assert!(harness.screen(80, 24).contains("guided path (9 samples)"));
    harness.press(KeyCode::Char('n'));
    assert!(harness.executions().is_empty());
    assert_eq!(harness.original(), demo_path());
}

#[test]
fn every_interface_names_its_keys_on_the_help_bar() {
    for (interface, needed) in [
        (Interface::Prog, vec![strings::KEY_PROG_NEXT, strings::KEY_PROG_OPTIMISE, strings::KEY_UNDO]),
        (Interface::Draw, vec![strings::KEY_DRAW_CLEAR, strings::KEY_MARK_SUCCESS]),
        (
            Interface::Kinesthetic,
            vec![strings::KEY_HAND_PUSH, strings::KEY_RECORD, strings::KEY_HAND_TO_START, strings::KEY_QUIT],
        ),
    ] {
        let screen = Harness::for_interface(interface).screen(80, 24).replace('\u{a0}', " ");
        for text in needed {
            assert!(screen.contains(text), "{interface}: '{text}' missing\n{screen}");
        }
        assert!(!screen.contains(strings::KEY_TALK), "{interface} shows no talk key");
    }
}

// --- the confirm / reject / undo loop ---------------------------------------------------------

#[test]
fn a_proposal_reaches_the_robot_only_after_an_explicit_confirm() {
    let mut harness = Harness::new();
    let proposal = harness.propose("stay further away from the glasses", &[]);
    assert!(harness.app.is_confirming());
    for (code, modifiers) in [
        (KeyCode::Char('x'), KeyModifiers::NONE),
        (KeyCode::Up, KeyModifiers::NONE),
        (KeyCode::Char('z'), KeyModifiers::CONTROL),
        (KeyCode::Char('s'), KeyModifiers::CONTROL),
        (KeyCode::Tab, KeyModifiers::NONE),
    ] {
        harness.key(code, modifiers);
    }
    assert!(harness.executions().is_empty(), "no key but send may send: {:?}", harness.effects);
    assert!(harness.app.is_confirming(), "the popup waits for an answer");
    harness.press(KeyCode::Enter);
    let executions = harness.executions();
    assert_eq!(executions.len(), 1);
    assert_eq!(executions[0].trajectory, proposal.reshaped);
    assert!(!harness.app.is_confirming());
}

#[test]
fn y_also_confirms_and_sends_exactly_once() {
    let mut harness = Harness::new();
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Char('y'));
    harness.press(KeyCode::Char('y'));
    assert_eq!(harness.executions().len(), 1);
    assert_eq!(harness.app.command_text(), "y", "after the popup closes, keys type again");
}

#[test]
fn rejecting_leaves_the_original_unchanged() {
    let mut harness = Harness::new();
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Char('n'));
    assert!(harness.executions().is_empty());
    assert_eq!(harness.original(), demo_path());
    assert_eq!(harness.app.state().reshape, ReshapeState::Idle);
    assert_eq!(harness.app.status_text().as_deref(), Some(strings::STATUS_REJECTED));
    let next = harness.submit("go closer to the bottle");
    assert_eq!(next.original, demo_path(), "the next command reshapes the same original");
}

#[test]
fn esc_in_the_popup_rejects_rather_than_cancels() {
    let mut harness = Harness::new();
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Esc);
    assert!(!harness.app.is_confirming());
    let nothing_sent = |effect: &Effect| matches!(effect, Effect::Reshape(_) | Effect::Preview(_));
    assert!(harness.effects.iter().all(nothing_sent), "{:?}", harness.effects);
}

#[test]
fn edit_puts_the_command_back_in_the_command_line() {
    let mut harness = Harness::new();
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Char('e'));
    assert!(!harness.app.is_confirming());
    assert!(harness.executions().is_empty());
    assert_eq!(harness.app.command_text(), "stay further away from the glasses");
    harness.type_text(" please");
    let request = harness.submit("");
    assert_eq!(request.command, "stay further away from the glasses please");
}

#[test]
fn a_proposal_with_safety_violations_cannot_be_sent() {
    let mut harness = Harness::new();
    harness.propose("get much closer to the glasses", &violations());
    harness.press(KeyCode::Enter);
    harness.apply(Action::Confirm);
    assert!(harness.executions().is_empty());
    assert!(harness.app.is_confirming(), "the operator must still reject or edit");
    assert_eq!(harness.original(), demo_path());
    let status = harness.app.status_text().unwrap_or_default();
    assert!(status.starts_with("2 "), "the status counts the violations: {status}");
}

#[test]
fn the_accepted_proposal_is_the_original_of_the_next_command() {
    let mut harness = Harness::new();
    let first = harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Enter);
    assert_eq!(harness.original(), first.reshaped);
    let sent = harness.last_execution();
    harness.apply(Action::Outcome(sent.id, Outcome::Succeeded { duration: Duration::from_secs(3) }));
    let next = harness.submit("a bit more");
    assert_eq!(next.original, first.reshaped);
}

#[test]
fn undo_and_redo_restore_the_original_the_next_command_reshapes() {
    let mut harness = Harness::new();
    let first = harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Enter);
    let sent = harness.last_execution();
    harness.apply(Action::Outcome(sent.id, Outcome::Succeeded { duration: Duration::from_secs(3) }));

    harness.ctrl('z');
    assert_eq!(harness.original(), demo_path());
    harness.ctrl('z');
    assert_eq!(harness.app.status_text().as_deref(), Some(strings::STATUS_NOTHING_TO_UNDO));
    assert_eq!(harness.submit("closer to the bottle").original, demo_path());
    harness.press(KeyCode::Char('n'));

    harness.ctrl('y');
    assert_eq!(harness.original(), first.reshaped);
    assert_eq!(harness.submit("closer to the bottle").original, first.reshaped);
    assert_eq!(harness.executions().len(), 1, "undo and redo never send anything");
}

#[test]
fn undo_is_refused_while_the_robot_moves() {
    let mut harness = Harness::new();
    let first = harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Enter);
    harness.ctrl('z');
    assert_eq!(harness.original(), first.reshaped);
    assert_eq!(harness.app.status_text().as_deref(), Some(strings::STATUS_ROBOT_BUSY));
}

#[test]
fn a_new_proposal_is_previewed_for_the_cells_viewers_and_a_superseded_one_is_not() {
    let mut harness = Harness::new();
    let old = harness.submit("closer to the bottle");
    let new = harness.submit("away from the phone");
    harness.apply(Action::ProposalReady(old.id, Box::new(proposal_from(&old.original, &[]))));
    assert!(!harness.effects.iter().any(|effect| matches!(effect, Effect::Preview(_))), "{:?}", harness.effects);
    let proposal = proposal_from(&new.original, &[]);
    harness.apply(Action::ProposalReady(new.id, Box::new(proposal.clone())));
    let Some(Effect::Preview(preview)) = harness.effects.last() else { panic!("{:?}", harness.effects.last()) };
    assert_eq!(preview.original, proposal.original.waypoints());
    assert_eq!(preview.reshaped, proposal.reshaped.waypoints());
    assert_eq!(preview.plan, proposal.safety.plan, "the plan shown is the plan a confirm sends");
    assert!(harness.executions().is_empty(), "a preview sends nothing");
}

#[test]
fn an_answer_to_a_superseded_command_is_dropped() {
    let mut harness = Harness::new();
    let old = harness.submit("closer to the bottle");
    let new = harness.submit("away from the phone");
    harness.apply(Action::ProposalReady(old.id, Box::new(proposal_from(&old.original, &[]))));
    assert!(!harness.app.is_confirming(), "the late answer is not offered");
    harness.apply(Action::ProposalReady(new.id, Box::new(proposal_from(&new.original, &[]))));
    assert!(harness.app.is_confirming());
}

#[test]
fn undo_drops_an_answer_computed_for_the_old_original() {
    let mut harness = Harness::new();
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Enter);
    let sent = harness.last_execution();
    harness.apply(Action::Outcome(sent.id, Outcome::Succeeded { duration: Duration::from_secs(3) }));
    let in_flight = harness.submit("a bit more");
    harness.ctrl('z');
    harness.apply(Action::ProposalReady(in_flight.id, Box::new(proposal_from(&in_flight.original, &[]))));
    assert!(!harness.app.is_confirming());
}

#[test]
fn after_a_successful_execution_the_status_names_the_trial_keys() {
    let mut harness = Harness::new();
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Enter);
    let sent = harness.last_execution();
    harness.apply(Action::Outcome(sent.id, Outcome::Succeeded { duration: Duration::from_secs(3) }));
    let expected = format!(
        "{} Ctrl-S {} / Ctrl-F {}",
        strings::STATUS_EXECUTED,
        strings::KEY_MARK_SUCCESS,
        strings::KEY_MARK_FAILURE
    );
    assert_eq!(harness.app.status_text().as_deref(), Some(expected.as_str()));
    assert!(harness.screen(80, 24).contains(&expected), "the status fits an 80-column screen");
}

#[test]
fn a_long_accepted_command_ends_in_an_ellipsis_in_the_history() {
    let mut harness = Harness::new();
    let command = "stay much further away from the crystal glasses on the left";
    harness.propose(command, &[]);
    harness.press(KeyCode::Enter);
    let screen = harness.screen(80, 24);
    assert!(screen.contains(&format!("▶ 1 \"stay much further away from the {}", strings::ELLIPSIS)), "{screen}");
    assert!(!screen.contains(command));
}

#[test]
fn esc_cancels_the_running_execution_and_the_outcome_is_shown() {
    let mut harness = Harness::new();
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Enter);
    let sent = harness.last_execution();
    harness.press(KeyCode::Esc);
    assert_eq!(harness.effects.last(), Some(&Effect::CancelExecution(sent.id)));
    harness.apply(Action::Outcome(ExecutionId(sent.id.0 + 7), Outcome::Succeeded { duration: Duration::ZERO }));
    assert!(harness.app.state().robot.running.is_some(), "another execution's outcome is ignored");
    harness.apply(Action::Outcome(sent.id, Outcome::Cancelled));
    assert_eq!(harness.app.state().robot.running, None);
    assert_eq!(harness.app.state().robot.last_outcome, Some(Outcome::Cancelled));
    harness.press(KeyCode::Esc);
    assert_eq!(harness.effects.iter().filter(|e| matches!(e, Effect::CancelExecution(_))).count(), 1);
}

#[test]
fn feedback_builds_the_executed_path_and_progress() {
    let mut harness = Harness::new();
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Enter);
    let sent = harness.last_execution();
    let start = sent.trajectory.waypoints()[0];
    harness.apply(Action::RobotFeedback(RobotFeedback {
        execution: sent.id,
        progress: 0.5,
        tool_position: Some(start),
    }));
    harness.apply(Action::RobotFeedback(RobotFeedback {
        execution: ExecutionId(99),
        progress: 0.9,
        tool_position: Some([0.0; 3]),
    }));
    let robot = &harness.app.state().robot;
    assert_eq!(robot.executed, vec![start]);
    assert_eq!(robot.running.as_ref().map(|r| r.progress), Some(0.5));
}

#[test]
fn the_robot_panel_shows_the_link_state_and_names_a_refusal() {
    let mut harness = Harness::unplugged(Interface::Nl);
    assert!(harness.screen(80, 24).contains(strings::LINK_DISCONNECTED));
    harness.apply(Action::LinkChanged(LinkState::Connecting));
    assert!(harness.screen(80, 24).contains(strings::LINK_CONNECTING));
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Enter);
    assert!(harness.executions().is_empty(), "nothing is sent while the link connects");
    assert_eq!(harness.app.status_text().as_deref(), Some(strings::STATUS_NOT_CONNECTED));
    harness.apply(Action::LinkChanged(LinkState::Connected { peer: "SimPanda".into() }));
    harness.press(KeyCode::Enter);
    let sent = harness.last_execution();
    let refusal = SafetyViolation { what: Violation::RobotStateUnknown, place: None };
    harness.apply(Action::Outcome(sent.id, Outcome::Refused { violations: vec![refusal] }));
    let screen = harness.screen(160, 48);
    assert!(screen.contains(&format!("{}: the robot's joint state", strings::OUTCOME_REFUSED)), "{screen}");
    let reason = "nothing answered on domain 7 within 4.5 s";
    harness.apply(Action::LinkChanged(LinkState::Lost { reason: reason.into() }));
    let screen = harness.screen(160, 48);
    assert!(screen.contains(&format!("{}: {reason}", strings::LINK_LOST)), "{screen}");
}

#[test]
fn confirming_while_the_robot_moves_is_refused() {
    let mut harness = Harness::new();
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Enter);
    harness.propose("a bit more", &[]);
    harness.press(KeyCode::Enter);
    assert_eq!(harness.executions().len(), 1);
    assert!(harness.app.is_confirming());
    assert_eq!(harness.app.status_text().as_deref(), Some(strings::STATUS_ROBOT_BUSY));
}

#[test]
fn quitting_during_an_execution_cancels_it() {
    let mut harness = Harness::new();
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Enter);
    let sent = harness.last_execution();
    harness.ctrl('q');
    assert!(harness.app.should_quit());
    assert_eq!(harness.effects.last(), Some(&Effect::CancelExecution(sent.id)));
}

#[test]
fn marking_a_trial_records_it_and_starts_the_next_from_the_scene_path() {
    let mut harness = Harness::new();
    harness.propose("stay further away from the glasses", &[]);
    harness.press(KeyCode::Enter);
    let sent = harness.last_execution();
    harness.apply(Action::Outcome(sent.id, Outcome::Succeeded { duration: Duration::from_secs(3) }));
    harness.submit("a bit more");
    let started = harness.app.state().study.trial_started;
    harness.apply(Action::Tick(started + Duration::from_secs(65)));
    assert!(harness.screen(160, 48).contains("iterations 2 · 1:05"));
    harness.ctrl('f');
    let study = &harness.app.state().study;
    assert_eq!(study.finished.len(), 1);
    assert_eq!(study.finished[0].result, TrialResult::Failure);
    assert_eq!(study.finished[0].iterations, 2);
    assert_eq!(study.finished[0].elapsed, Duration::from_secs(65));
    assert_eq!((study.trial, study.iterations, study.elapsed()), (2, 0, Duration::ZERO));
    assert_eq!(harness.original(), demo_path());
    assert_eq!(harness.app.state().reshape, ReshapeState::Idle, "the old trial's command is dropped");
}

#[test]
fn push_to_talk_listens_then_transcribes_into_the_command_line() {
    let mut harness = Harness::new();
    harness.ctrl('t');
    assert_eq!(harness.effects.last(), Some(&Effect::StartListening));
    assert_eq!(harness.app.state().speech, SpeechState::Listening);
    harness.ctrl('t');
    assert_eq!(harness.effects.last(), Some(&Effect::StopListening));
    harness.ctrl('t');
    assert_eq!(harness.effects.len(), 2, "a third press while transcribing does nothing");
    harness.apply(Action::TranscriptReady(Transcript {
        text: "stay away from the wine bottle".into(),
        heard: "stay away from the wind model".into(),
        corrections: vec![Correction { heard: "wind model".into(), corrected: "wine bottle".into() }],
        source: "microphone".into(),
        confidence: 0.9,
        needs_confirmation: false,
    }));
    assert_eq!(harness.app.command_text(), "stay away from the wine bottle");
    let screen = harness.screen(160, 48);
    assert!(screen.contains("\"wind model\" → \"wine bottle\""), "{screen}");
    assert!(harness.effects.iter().all(|e| !matches!(e, Effect::Reshape(_))), "a transcript is not submitted unseen");
}

// --- drawing ------------------------------------------------------------------------------------

#[test]
fn each_path_is_drawn_in_its_own_colour() {
    let mut harness = Harness::new();
    let idle = harness.terminal(80, 24);
    assert!(count_plot_cells(&idle, ORIGINAL_COLOUR) > 0);
    assert_eq!(count_plot_cells(&idle, PROPOSAL_COLOUR), 0);
    assert_eq!(count_plot_cells(&idle, EXECUTED_COLOUR), 0);
    harness.propose("stay further away from the glasses", &[]);
    let proposed = harness.terminal(80, 24);
    assert!(count_plot_cells(&proposed, PROPOSAL_COLOUR) > 0);
    harness.press(KeyCode::Enter);
    let sent = harness.last_execution();
    for point in sent.trajectory.waypoints().iter().take(4) {
        harness.apply(Action::RobotFeedback(RobotFeedback {
            execution: sent.id,
            progress: 0.3,
            tool_position: Some(*point),
        }));
    }
    let executing = harness.terminal(80, 24);
    assert!(count_plot_cells(&executing, EXECUTED_COLOUR) > 0);
}

#[test]
fn the_console_redraws_at_the_new_size_after_a_resize() {
    let harness = Harness::new();
    let mut terminal = harness.terminal(80, 24);
    terminal.backend_mut().resize(160, 48);
    let Ok(frame) = terminal.draw(|frame| harness.app.draw(frame));
    assert_eq!((frame.area.width, frame.area.height), (160, 48));
    assert_eq!(terminal.backend().to_string(), harness.screen(160, 48));
}

#[test]
fn tiny_terminals_render_without_panicking() {
    let mut harness = Harness::new();
    harness.propose("get much closer to the glasses", &violations());
    for (width, height) in [(1, 1), (2, 3), (10, 4), (20, 8), (39, 12), (80, 5)] {
        harness.screen(width, height);
    }
}

#[test]
fn the_help_bar_follows_the_key_table() {
    use super::keys::{KeyBinding, KeyCommand};
    let keys = KeyConfig::default().with_keys(KeyCommand::Undo, vec![KeyBinding::plain(KeyCode::F(9))]);
    let mut harness = Harness { app: demo_app(keys), effects: Vec::new() };
    let screen = harness.screen(160, 48);
    assert!(screen.contains(&format!("F9\u{a0}{}", strings::KEY_UNDO)), "{screen}");
    harness.propose("stay further away from the glasses", &[]);
    let confirming = harness.screen(160, 48);
    let send = format!("Enter/y\u{a0}{}", strings::KEY_SEND.replace(' ', "\u{a0}"));
    assert!(confirming.contains(&send), "{confirming}");
    assert!(
        !confirming.contains(&format!("F9\u{a0}{}", strings::KEY_UNDO)),
        "main-screen keys are hidden in the popup"
    );
    harness.press(KeyCode::Char('n'));
    harness.propose("get much closer to the glasses", &violations());
    assert!(!harness.screen(160, 48).contains(&send), "a blocked proposal offers no send key");
}

// --- a command about an object the scene does not have -------------------------------------

#[test]
fn a_proposal_about_a_missing_object_cannot_be_sent_until_the_operator_picks_one() {
    let mut harness = Harness::new();
    let request = harness.submit("keep away from the kettle");
    let unknown = "no 'kettle' in this scene; closest: wine bottle (0.19, needs 0.35); pick the object to mean";
    let proposal =
        Proposal { target: None, unknown_target: Some(unknown.to_string()), ..proposal_from(&request.original, &[]) };
    harness.apply(Action::ProposalReady(request.id, Box::new(proposal)));
    let screen = harness.screen(160, 48);
    assert!(screen.contains("no 'kettle' in this scene"), "{screen}");
    assert!(screen.contains(strings::CONFIRM_PICK) && screen.contains("2 crystal glasses"), "{screen}");
    harness.press(KeyCode::Enter);
    assert!(harness.executions().is_empty(), "nothing is sent before the object is picked");
    let effects = harness.effects.len();
    harness.press(KeyCode::Char('9'));
    assert_eq!(harness.effects.len(), effects, "9 is no object here: {:?}", harness.effects.last());
    harness.press(KeyCode::Char('2'));
    let again = match harness.effects.last() {
        Some(Effect::Reshape(again)) => again.clone(),
        other => panic!("picking an object reshapes again, got {other:?}"),
    };
    assert_eq!((again.command.as_str(), again.target), ("keep away from the kettle", Some(1)));
    assert_ne!(again.id, request.id);
    harness.apply(Action::ProposalReady(again.id, Box::new(proposal_from(&again.original, &[]))));
    harness.press(KeyCode::Enter);
    assert_eq!(harness.executions().len(), 1, "the picked proposal can be sent");
}
