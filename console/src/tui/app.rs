//! The app: owns the session and the components, turns keys into actions, applies actions to the
//! session, and says which effects the services must carry out.
//!
//! The rule the console exists for lives here: a path reaches the robot only as the
//! [`Effect::Execute`] of an explicit [`Action::Confirm`] of a proposal whose safety check passed.

use std::cell::Cell;
use std::sync::Arc;
use std::time::Instant;

use crossterm::event::{KeyEvent, KeyEventKind, MouseButton, MouseEvent, MouseEventKind};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use reshaper::{Scene, Trajectory};

use super::action::{Action, Effect, TrialResult};
use super::boundary::{ExecuteRequest, ExecutionId, ManualInput, Outcome, PlanRequest, RequestId, ReshapeRequest};
use super::components::Component;
use super::components::command_line::CommandLine;
use super::components::drawing::DrawPanel;
use super::components::guide::GuidePanel;
use super::components::help_bar::HelpBar;
use super::components::history::HistoryPanel;
use super::components::plot;
use super::components::plot::ScenePlot;
use super::components::prog::ProgPanel;
use super::components::proposal::ProposalPanel;
use super::components::robot::RobotPanel;
use super::components::study::StudyPanel;
use super::keys::{KeyCommand, KeyConfig};
use super::popups::confirm::{ConfirmPopup, Question};
use super::session::{
    DrawState, GuideState, PathHistory, ProgState, ReshapeState, RunningExecution, Session, SpeechState, StudyLabels,
    TrialRecord,
};
use super::strings;
use crate::session::Interface;

/// The fewest points a drawn stroke needs to become a path.
const MIN_STROKE_POINTS: usize = 2;

/// The operator console's state and behaviour, independent of any terminal.
pub struct App {
    session: Session,
    keys: Arc<KeyConfig>,
    plot: ScenePlot,
    command_line: CommandLine,
    prog: ProgPanel,
    drawing: DrawPanel,
    guide: GuidePanel,
    proposal: ProposalPanel,
    history: HistoryPanel,
    robot: RobotPanel,
    study: StudyPanel,
    help: HelpBar,
    confirm: ConfirmPopup,
    /// Where the plot was last drawn, for mapping the mouse onto the table.
    plot_area: Cell<Rect>,
    next_request: u64,
    next_execution: u64,
    should_quit: bool,
}

/// Where each part of the screen goes.
struct Areas {
    main: Rect,
    plot: Rect,
    proposal: Rect,
    robot: Rect,
    study: Rect,
    history: Rect,
    command: Rect,
    help: Rect,
}

impl App {
    /// A console on `scene`, starting from `original`, at the start of the first trial (`now`).
    pub fn new(scene: Arc<Scene>, original: Trajectory, labels: StudyLabels, keys: KeyConfig, now: Instant) -> App {
        let keys = Arc::new(keys);
        let start = original.start().unwrap_or_default();
        App {
            guide: GuidePanel::new(keys.clone(), scene.view, start),
            session: Session::new(scene, original, labels, now),
            plot: ScenePlot,
            command_line: CommandLine::new(keys.clone()),
            prog: ProgPanel::new(keys.clone()),
            drawing: DrawPanel::new(keys.clone()),
            proposal: ProposalPanel,
            history: HistoryPanel::new(keys.clone()),
            robot: RobotPanel::new(keys.clone()),
            study: StudyPanel::new(keys.clone()),
            help: HelpBar::new(keys.clone()),
            confirm: ConfirmPopup::new(keys.clone()),
            plot_area: Cell::new(Rect::default()),
            keys,
            next_request: 0,
            next_execution: 0,
            should_quit: false,
        }
    }

    /// What the console shows.
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// The text in the command line.
    pub fn command_text(&self) -> String {
        self.command_line.text()
    }

    /// Whether the confirmation popup is open.
    #[cfg(test)]
    pub fn is_confirming(&self) -> bool {
        self.confirm.is_open()
    }

    /// Whether the operator asked to leave.
    pub fn should_quit(&self) -> bool {
        self.should_quit
    }

    /// The action a key press stands for, if any. The popup takes every key while it is open.
    pub fn handle_key(&mut self, key: KeyEvent) -> Option<Action> {
        if key.kind == KeyEventKind::Release {
            return None;
        }
        if self.keys.matches(KeyCommand::Quit, &key) {
            return Some(Action::Quit);
        }
        if self.confirm.is_open() {
            return self.confirm.handle_key(&key);
        }
        let input: &mut dyn Component = match self.session.study.interface {
            Interface::Nl => &mut self.command_line,
            Interface::Prog => &mut self.prog,
            Interface::Draw => &mut self.drawing,
            Interface::Kinesthetic => &mut self.guide,
        };
        self.robot
            .handle_key(&key)
            .or_else(|| self.history.handle_key(&key))
            .or_else(|| self.study.handle_key(&key))
            .or_else(|| input.handle_key(&key))
    }

    /// The action a mouse event stands for: in the Draw interface, pressing, dragging and
    /// releasing the left button on the plot draw a stroke on the table.
    pub fn handle_mouse(&mut self, mouse: MouseEvent) -> Option<Action> {
        if self.session.study.interface != Interface::Draw || self.confirm.is_open() {
            return None;
        }
        let point = plot::cell_to_table(&self.session.scene, self.plot_area.get(), mouse.column, mouse.row);
        match mouse.kind {
            MouseEventKind::Down(MouseButton::Left) => match point {
                Some(point) => Some(Action::DrawStart(point)),
                None => {
                    self.set_status(strings::STATUS_DRAW_OFF_TABLE);
                    None
                }
            },
            MouseEventKind::Drag(MouseButton::Left) if self.session.draw.drawing => point.map(Action::DrawTo),
            MouseEventKind::Up(MouseButton::Left) if self.session.draw.drawing => Some(Action::DrawEnd),
            _ => None,
        }
    }

    /// Applies an action; returns the work the services must start, if any.
    pub fn update(&mut self, action: Action) -> Option<Effect> {
        match action {
            Action::Submit(command) => self.submit(command),
            Action::Confirm => self.confirm_pending(),
            Action::Reject => {
                if self.take_pending().is_some() {
                    self.set_status(strings::STATUS_REJECTED);
                }
                None
            }
            Action::PickTarget(index) => self.pick_target(index),
            Action::ProgNextField | Action::ProgPreviousField => {
                let steps = if action == Action::ProgNextField { 1 } else { -1 };
                self.session.prog.field = self.session.prog.field.step(steps);
                None
            }
            Action::ProgIncrease | Action::ProgDecrease => {
                let steps = if action == Action::ProgIncrease { 1 } else { -1 };
                let objects = self.session.scene.objects.len();
                self.session.prog.adjust(steps, objects);
                None
            }
            Action::SetWeights(weights) => {
                self.session.prog.weights = weights;
                None
            }
            Action::ProgOptimise => {
                let weights = self.session.prog.weights;
                let description = weights.describe(&self.session.scene);
                self.propose_manual(ManualInput::Weights(weights), description)
            }
            Action::DrawStart(point) => {
                if self.session.pending().is_some() {
                    self.set_status(strings::STATUS_ANSWER_FIRST);
                } else {
                    self.session.draw = DrawState { stroke: vec![point], drawing: true };
                    self.session.status = None;
                }
                None
            }
            Action::DrawTo(point) => {
                let draw = &mut self.session.draw;
                if draw.drawing && draw.stroke.last() != Some(&point) {
                    draw.stroke.push(point);
                }
                None
            }
            Action::DrawEnd => {
                let draw = &mut self.session.draw;
                if !draw.drawing {
                    return None;
                }
                draw.drawing = false;
                if draw.stroke.len() < MIN_STROKE_POINTS {
                    self.set_status(strings::STATUS_DRAW_TOO_SHORT);
                    return None;
                }
                let stroke = draw.stroke.clone();
                let description = format!("{} ({} points)", strings::DRAWN_PATH, stroke.len());
                self.propose_manual(ManualInput::Drawn(stroke), description)
            }
            Action::DrawClear => {
                self.session.draw = DrawState::default();
                None
            }
            Action::PushHand(push) => {
                if self.session.robot.running.is_some() {
                    self.set_status(strings::STATUS_ROBOT_BUSY);
                    return None;
                }
                Some(Effect::PushHand(push))
            }
            Action::ToggleRecording => self.toggle_recording(),
            Action::HandSettled(report) => {
                self.session.guide.hand = Some(report.position);
                if let Some(reason) = report.blocked {
                    self.set_status(&format!("{}: {reason}", strings::STATUS_HAND_BLOCKED));
                }
                None
            }
            Action::GuideSample(point) => {
                let guide = &mut self.session.guide;
                guide.hand = Some(point);
                if guide.recording {
                    guide.live.push(point);
                }
                None
            }
            Action::Recorded(points) => {
                let description = format!("{} ({} samples)", strings::GUIDED_PATH, points.len());
                self.propose_manual(ManualInput::Guided(points), description)
            }
            Action::GuideFailed(reason) => {
                self.session.guide.recording = false;
                self.set_status(&reason);
                None
            }
            Action::EditCommand => {
                if self.session.study.interface != Interface::Nl {
                    return None;
                }
                if let Some(command) = self.take_pending() {
                    self.command_line.set_text(&command);
                    self.set_status(strings::STATUS_EDIT);
                }
                None
            }
            Action::Undo => {
                self.step_history(PathHistory::undo, strings::STATUS_UNDONE, strings::STATUS_NOTHING_TO_UNDO)
            }
            Action::Redo => {
                self.step_history(PathHistory::redo, strings::STATUS_REDONE, strings::STATUS_NOTHING_TO_REDO)
            }
            Action::Talk => self.talk(),
            Action::CancelExecution => match &self.session.robot.running {
                Some(running) => {
                    let id = running.id;
                    self.set_status(strings::STATUS_CANCELLING);
                    Some(Effect::CancelExecution(id))
                }
                None => {
                    self.set_status(strings::STATUS_NOTHING_RUNNING);
                    None
                }
            },
            Action::MarkTrial(result) => {
                self.mark_trial(result);
                None
            }
            Action::Quit => {
                self.should_quit = true;
                self.session.robot.running.as_ref().map(|running| Effect::CancelExecution(running.id))
            }
            Action::Tick(now) => {
                self.session.study.now = now;
                None
            }
            Action::ProposalReady(id, proposal) => {
                if let ReshapeState::Running { id: awaited, command } = &self.session.reshape
                    && *awaited == id
                {
                    let command = command.clone();
                    let choices = match proposal.unknown_target {
                        Some(_) => self.session.scene.objects.iter().map(|object| object.label.clone()).collect(),
                        None => Vec::new(),
                    };
                    self.confirm.ask(Question {
                        command: command.clone(),
                        target: proposal.target.clone(),
                        violations: proposal.safety.violations.clone(),
                        unknown_target: proposal.unknown_target.clone(),
                        choices,
                        notes: proposal.notes.clone(),
                        editable: self.session.study.interface == Interface::Nl,
                    });
                    self.session.reshape = ReshapeState::Proposed { command, proposal: Box::new(proposal) };
                }
                None
            }
            Action::ReshapeFailed(id, reason) => {
                if let ReshapeState::Running { id: awaited, command } = &self.session.reshape
                    && *awaited == id
                {
                    self.session.reshape = ReshapeState::Failed { command: command.clone(), reason };
                }
                None
            }
            Action::TranscriptReady(transcript) => {
                self.command_line.set_text(&transcript.text);
                self.session.speech = SpeechState::Heard(transcript);
                None
            }
            Action::SpeechFailed(reason) => {
                self.session.speech = SpeechState::Failed(reason);
                None
            }
            Action::LinkChanged(link) => {
                self.session.robot.link = link;
                None
            }
            Action::RobotFeedback(feedback) => {
                let robot = &mut self.session.robot;
                if let Some(running) = robot.running.as_mut().filter(|running| running.id == feedback.execution) {
                    running.progress = feedback.progress.clamp(0.0, 1.0);
                    robot.executed.extend(feedback.tool_position);
                }
                None
            }
            Action::Outcome(id, outcome) => {
                let robot = &mut self.session.robot;
                if robot.running.as_ref().is_some_and(|running| running.id == id) {
                    robot.running = None;
                    let succeeded = matches!(outcome, Outcome::Succeeded { .. });
                    robot.last_outcome = Some(outcome);
                    if succeeded {
                        let success = self.keys.keys_of(KeyCommand::MarkSuccess);
                        let failure = self.keys.keys_of(KeyCommand::MarkFailure);
                        self.set_status(&format!(
                            "{} {success} {} / {failure} {}",
                            strings::STATUS_EXECUTED,
                            strings::KEY_MARK_SUCCESS,
                            strings::KEY_MARK_FAILURE
                        ));
                    }
                }
                None
            }
        }
    }

    /// Draws the whole screen.
    pub fn draw(&self, frame: &mut Frame) {
        let areas = self.layout(frame.area());
        let session = &self.session;
        self.plot.draw(frame, areas.plot, session);
        self.proposal.draw(frame, areas.proposal, session);
        self.robot.draw(frame, areas.robot, session);
        self.study.draw(frame, areas.study, session);
        self.history.draw(frame, areas.history, session);
        self.plot_area.set(areas.plot);
        let input: &dyn Component = match session.study.interface {
            Interface::Nl => &self.command_line,
            Interface::Prog => &self.prog,
            Interface::Draw => &self.drawing,
            Interface::Kinesthetic => &self.guide,
        };
        input.draw(frame, areas.command, session);
        self.help.draw(frame, areas.help, session);
        if self.confirm.is_open() {
            self.confirm.draw(frame, areas.main);
        }
    }

    fn layout(&self, area: Rect) -> Areas {
        let help_rows = self.help.rows_needed(&self.session, area.width).min(3);
        let input_rows = if self.session.study.interface == Interface::Prog { 4 } else { 3 };
        let [main, command, help] =
            Layout::vertical([Constraint::Fill(1), Constraint::Length(input_rows), Constraint::Length(help_rows)])
                .areas(area);
        let plot_share = if area.width >= 120 { 60 } else { 50 };
        let [plot, side] = Layout::horizontal([Constraint::Percentage(plot_share), Constraint::Fill(1)]).areas(main);
        let (panel, history) = if main.height >= 30 { (5, 8) } else { (4, 4) };
        let [proposal, robot, study, history] = Layout::vertical([
            Constraint::Fill(1),
            Constraint::Length(panel),
            Constraint::Length(panel),
            Constraint::Length(history),
        ])
        .areas(side);
        Areas { main, plot, proposal, robot, study, history, command, help }
    }

    fn set_status(&mut self, status: &str) {
        self.session.status = Some(status.to_string());
    }

    fn submit(&mut self, command: String) -> Option<Effect> {
        let command = command.trim().to_string();
        if command.is_empty() {
            self.set_status(strings::STATUS_EMPTY_COMMAND);
            return None;
        }
        let id = self.start_request(command.clone())?;
        Some(self.reshape_request(id, command, None))
    }

    fn reshape_request(&self, id: RequestId, command: String, target: Option<usize>) -> Effect {
        Effect::Reshape(ReshapeRequest {
            id,
            scene: self.session.scene.clone(),
            original: self.session.history.current().trajectory.clone(),
            command,
            target,
        })
    }

    /// The operator's answer to "no such object": the same command again, about scene object
    /// `index`, as part of the same iteration.
    fn pick_target(&mut self, index: usize) -> Option<Effect> {
        let asks = self.session.pending().is_some_and(|proposal| proposal.unknown_target.is_some());
        if !asks || index >= self.session.scene.objects.len() {
            return None;
        }
        let command = self.take_pending()?;
        let id = self.await_answer(command.clone());
        self.set_status(&format!("{} '{}'", strings::STATUS_TARGET_PICKED, self.session.scene.objects[index].label));
        Some(self.reshape_request(id, command, Some(index)))
    }

    /// Starts the request of one iteration about `command` (a command, or what the operator did
    /// in another interface); `None`, with the reason on the status line, while a proposal waits
    /// for an answer.
    fn start_request(&mut self, command: String) -> Option<RequestId> {
        if self.session.pending().is_some() {
            self.set_status(strings::STATUS_ANSWER_FIRST);
            return None;
        }
        self.session.status = None;
        self.session.study.iterations += 1;
        Some(self.await_answer(command))
    }

    /// A new request id, with the session waiting for its answer about `command`.
    fn await_answer(&mut self, command: String) -> RequestId {
        self.next_request += 1;
        let id = RequestId(self.next_request);
        self.session.reshape = ReshapeState::Running { id, command };
        id
    }

    /// Asks the path service for the proposal of a manual input, like a submitted command.
    fn propose_manual(&mut self, input: ManualInput, description: String) -> Option<Effect> {
        let id = self.start_request(description)?;
        Some(Effect::Plan(PlanRequest {
            id,
            scene: self.session.scene.clone(),
            original: self.session.history.current().trajectory.clone(),
            input,
        }))
    }

    fn toggle_recording(&mut self) -> Option<Effect> {
        if self.session.guide.recording {
            self.session.guide.recording = false;
            self.set_status(strings::STATUS_RECORDED);
            return Some(Effect::StopRecording);
        }
        if self.session.robot.running.is_some() {
            self.set_status(strings::STATUS_ROBOT_BUSY);
            return None;
        }
        if self.session.pending().is_some() {
            self.set_status(strings::STATUS_ANSWER_FIRST);
            return None;
        }
        let guide = &mut self.session.guide;
        guide.recording = true;
        guide.live.clear();
        let stop = self.keys.keys_of(KeyCommand::ToggleRecording);
        self.set_status(&format!("{} {stop}", strings::STATUS_RECORDING));
        Some(Effect::StartRecording)
    }

    /// Closes the popup and returns the pending proposal's command, if one was pending.
    fn take_pending(&mut self) -> Option<String> {
        let ReshapeState::Proposed { command, .. } = std::mem::replace(&mut self.session.reshape, ReshapeState::Idle)
        else {
            return None;
        };
        self.confirm.close();
        Some(command)
    }

    fn confirm_pending(&mut self) -> Option<Effect> {
        let proposal = self.session.pending()?;
        if proposal.unknown_target.is_some() {
            self.set_status(strings::STATUS_PICK_TARGET);
            return None;
        }
        if !proposal.safety.is_ok() {
            let count = proposal.safety.violations.len();
            self.set_status(&format!("{count} {}", strings::STATUS_BLOCKED));
            return None;
        }
        if self.session.robot.running.is_some() {
            self.set_status(strings::STATUS_ROBOT_BUSY);
            return None;
        }
        let trajectory = proposal.reshaped.clone();
        let command = self.take_pending()?;
        self.session.history.accept(command, trajectory.clone());
        self.next_execution += 1;
        let id = ExecutionId(self.next_execution);
        let robot = &mut self.session.robot;
        robot.running = Some(RunningExecution { id, progress: 0.0 });
        robot.executed.clear();
        robot.last_outcome = None;
        self.set_status(strings::STATUS_SENT);
        Some(Effect::Execute(ExecuteRequest { id, trajectory }))
    }

    fn step_history(&mut self, step: fn(&mut PathHistory) -> bool, done: &str, nothing: &str) -> Option<Effect> {
        if self.session.robot.running.is_some() {
            self.set_status(strings::STATUS_ROBOT_BUSY);
        } else if step(&mut self.session.history) {
            // An answer in flight was computed for the old original: drop it.
            self.session.reshape = ReshapeState::Idle;
            self.set_status(done);
        } else {
            self.set_status(nothing);
        }
        None
    }

    fn talk(&mut self) -> Option<Effect> {
        match self.session.speech {
            SpeechState::Listening => {
                self.session.speech = SpeechState::Transcribing;
                Some(Effect::StopListening)
            }
            SpeechState::Transcribing => {
                self.set_status(strings::STATUS_STILL_TRANSCRIBING);
                None
            }
            _ => {
                self.session.speech = SpeechState::Listening;
                Some(Effect::StartListening)
            }
        }
    }

    fn mark_trial(&mut self, result: TrialResult) {
        if self.session.robot.running.is_some() {
            self.set_status(strings::STATUS_ROBOT_BUSY);
            return;
        }
        if self.session.guide.recording {
            self.set_status(strings::STATUS_STOP_RECORDING_FIRST);
            return;
        }
        self.take_pending();
        let session = &mut self.session;
        let study = &mut session.study;
        study.finished.push(TrialRecord {
            trial: study.trial,
            result,
            iterations: study.iterations,
            elapsed: study.elapsed(),
        });
        let marked = study.trial;
        study.trial += 1;
        study.iterations = 0;
        study.trial_started = study.now;
        session.history = PathHistory::new(session.scene_path.clone());
        session.reshape = ReshapeState::Idle;
        session.robot.executed.clear();
        session.prog = ProgState::default();
        session.draw = DrawState::default();
        session.guide = GuideState { hand: session.guide.hand, ..GuideState::default() };
        let result = match result {
            TrialResult::Success => strings::TRIAL_SUCCESS,
            TrialResult::Failure => strings::TRIAL_FAILURE,
        };
        self.set_status(&format!("{} {marked}: {result}", strings::STATUS_TRIAL_MARKED));
    }
}
