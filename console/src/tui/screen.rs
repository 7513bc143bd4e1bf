//! The screen: the app's state drawn as panels, and keys and the mouse turned into actions. It
//! owns the components and the terminal-only state (the command line's text, where the plot was
//! drawn); everything else is the app's.

use std::cell::Cell;
use std::sync::Arc;

use crossterm::event::{KeyEvent, KeyEventKind, MouseButton, MouseEvent, MouseEventKind};
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};

use super::components::Component;
use super::components::command_line::CommandLine;
use super::components::drawing::DrawPanel;
use super::components::guide::GuidePanel;
use super::components::help_bar::HelpBar;
use super::components::history::HistoryPanel;
use super::components::plot;
use super::components::plot::ScenePlot;
use super::components::profile::ProfilePlot;
use super::components::prog::ProgPanel;
use super::components::proposal::ProposalPanel;
use super::components::robot::RobotPanel;
use super::components::study::StudyPanel;
use super::keys::{KeyCommand, KeyConfig};
use super::popups::confirm::ConfirmPopup;
use super::popups::help::HelpScreen;
use super::popups::questionnaire::QuestionnairePopup;
use crate::core::action::Action;
use crate::core::app::{App, Update};
use crate::core::driver::Reducer;
use crate::core::state::SpeechState;
use crate::logs::session::Interface;
use crate::strings;

/// The operator console on a terminal: the app and the panels that show it.
pub struct Screen {
    app: App,
    keys: Arc<KeyConfig>,
    plot: ScenePlot,
    profile: ProfilePlot,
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
    questionnaire: QuestionnairePopup,
    help_screen: HelpScreen,
    /// Whether the help screen is open.
    help_open: bool,
    /// Where the plot was last drawn, for mapping the mouse onto the table.
    plot_area: Cell<Rect>,
}

/// Where each part of the screen goes.
struct Areas {
    main: Rect,
    plot: Rect,
    /// The side view under the plot (no rows when it is not shown).
    profile: Rect,
    proposal: Rect,
    robot: Rect,
    study: Rect,
    history: Rect,
    command: Rect,
    help: Rect,
    /// Where the confirmation popup goes: over the bottom of the top-down plot on a wide terminal,
    /// docked over the side panels on a narrow one (under 120 columns), so the side view (and on a
    /// narrow terminal the plot) stays in view.
    popup: Rect,
}

impl Screen {
    /// The screen of `app`, with the key bindings of `keys`.
    pub fn new(app: App, keys: KeyConfig) -> Screen {
        let keys = Arc::new(keys);
        let state = app.state();
        let start = state.scene_path.start().unwrap_or_default();
        Screen {
            guide: GuidePanel::new(keys.clone(), state.scene.view, start),
            plot: ScenePlot,
            profile: ProfilePlot,
            command_line: CommandLine::new(keys.clone()),
            prog: ProgPanel::new(keys.clone()),
            drawing: DrawPanel::new(keys.clone()),
            proposal: ProposalPanel,
            history: HistoryPanel::new(keys.clone()),
            robot: RobotPanel::new(keys.clone()),
            study: StudyPanel::new(keys.clone()),
            help: HelpBar::new(keys.clone()),
            confirm: ConfirmPopup::new(keys.clone()),
            questionnaire: QuestionnairePopup::new(keys.clone()),
            help_screen: HelpScreen::new(keys.clone()),
            help_open: false,
            plot_area: Cell::new(Rect::default()),
            keys,
            app,
        }
    }

    /// What the console shows.
    #[cfg(test)]
    pub fn state(&self) -> &crate::core::state::ConsoleState {
        self.app.state()
    }

    /// The text in the command line.
    #[cfg(test)]
    pub fn command_text(&self) -> String {
        self.command_line.text()
    }

    /// Whether the confirmation popup is open (a proposal waits for the operator).
    #[cfg(test)]
    pub fn is_confirming(&self) -> bool {
        self.state().pending().is_some()
    }

    /// Whether the session ended because the plan's block is finished.
    pub fn block_finished(&self) -> bool {
        self.app.state().study.block_finished
    }

    /// Whether the operator asked to leave.
    pub fn should_quit(&self) -> bool {
        self.app.should_quit()
    }

    /// The status line's text, with the keys it mentions named from the key table.
    #[cfg(test)]
    pub fn status_text(&self) -> Option<String> {
        super::components::status_text(self.state(), &self.keys)
    }

    /// The action a key press stands for, if any. The popup takes every key while it is open.
    pub fn handle_key(&mut self, key: KeyEvent) -> Option<Action> {
        if key.kind == KeyEventKind::Release {
            return None;
        }
        if self.keys.matches(KeyCommand::Quit, &key) {
            return Some(Action::Quit);
        }
        if self.help_open {
            self.help_open = false;
            return None;
        }
        let state = self.app.state();
        let typing = state.study.interface == Interface::Nl && !self.command_line.text().is_empty();
        if self.keys.matches(KeyCommand::Help, &key) && !(typing && state.pending().is_none()) {
            self.help_open = true;
            return None;
        }
        if state.pending().is_some() {
            return self.confirm.handle_key(&key, state);
        }
        if matches!(state.speech, SpeechState::Asking(_))
            && let Some(answer) = self.command_line.answer_key(&key)
        {
            return Some(answer);
        }
        if state.study.rating_due {
            return self.questionnaire.handle_key(&key, state);
        }
        let input: &mut dyn Component = match state.study.interface {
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
        let state = self.app.state();
        if state.study.interface != Interface::Draw || state.pending().is_some() {
            return None;
        }
        let point = plot::cell_to_table(&state.scene, self.plot_area.get(), mouse.column, mouse.row);
        match mouse.kind {
            MouseEventKind::Down(MouseButton::Left) => Some(point.map_or(Action::DrawMissed, Action::DrawStart)),
            MouseEventKind::Drag(MouseButton::Left) if state.draw.drawing => point.map(Action::DrawTo),
            MouseEventKind::Up(MouseButton::Left) if state.draw.drawing => Some(Action::DrawEnd),
            _ => None,
        }
    }

    /// Draws the whole screen.
    pub fn draw(&self, frame: &mut Frame) {
        let areas = self.layout(frame.area());
        let state = self.app.state();
        self.plot.draw(frame, areas.plot, state);
        if areas.profile.height > 0 {
            self.profile.draw(frame, areas.profile, state);
        }
        self.proposal.draw(frame, areas.proposal, state);
        self.robot.draw(frame, areas.robot, state);
        self.study.draw(frame, areas.study, state);
        self.history.draw(frame, areas.history, state);
        self.plot_area.set(areas.plot);
        let input: &dyn Component = match state.study.interface {
            Interface::Nl => &self.command_line,
            Interface::Prog => &self.prog,
            Interface::Draw => &self.drawing,
            Interface::Kinesthetic => &self.guide,
        };
        input.draw(frame, areas.command, state);
        self.help.draw(frame, areas.help, state);
        self.confirm.draw(frame, areas.popup, state);
        self.questionnaire.draw(frame, areas.main, state);
        if self.help_open {
            self.help_screen.draw(frame, frame.area(), &HelpBar::contexts(state));
        } else {
            self.draw_help_hint(frame, areas.plot);
        }
    }

    /// Names the help key on the plot's top border, right-aligned.
    fn draw_help_hint(&self, frame: &mut Frame, plot: Rect) {
        let hint = format!(" {} {} ", self.keys.keys_of(KeyCommand::Help), strings::KEY_HELP);
        let width = u16::try_from(hint.chars().count()).unwrap_or(u16::MAX);
        if plot.width > width + 24 && plot.height > 0 {
            let area = Rect { x: plot.right() - width - 1, y: plot.y, width, height: 1 };
            frame.render_widget(ratatui::widgets::Paragraph::new(hint), area);
        }
    }

    fn layout(&self, area: Rect) -> Areas {
        let state = self.app.state();
        let help_rows = self.help.rows_needed(state, area.width).min(3);
        let input_rows = if state.study.interface == Interface::Prog { 4 } else { 3 };
        let [main, command, help] =
            Layout::vertical([Constraint::Fill(1), Constraint::Length(input_rows), Constraint::Length(help_rows)])
                .areas(area);
        let plot_share = if area.width >= 120 { 60 } else { 50 };
        let [plot_column, side] =
            Layout::horizontal([Constraint::Percentage(plot_share), Constraint::Fill(1)]).areas(main);
        let profile_rows = self.profile.rows_needed(state, plot_column.height);
        let [plot, profile] =
            Layout::vertical([Constraint::Fill(1), Constraint::Length(profile_rows)]).areas(plot_column);
        let (panel, history) = if main.height >= 30 { (5, 8) } else { (4, 4) };
        let [proposal, robot, study, history] = Layout::vertical([
            Constraint::Fill(1),
            Constraint::Length(panel),
            Constraint::Length(panel),
            Constraint::Length(history),
        ])
        .areas(side);
        let popup = if area.width >= 120 { plot } else { side };
        Areas { main, plot, profile, proposal, robot, study, history, command, help, popup }
    }
}

impl Reducer for Screen {
    /// Applies `action` to the app, and puts the text it gives back into the command line.
    fn update(&mut self, action: Action) -> Update {
        let mut update = self.app.update(action);
        if let Some(text) = update.command_line.take() {
            self.command_line.set_text(&text);
        }
        update
    }
}
