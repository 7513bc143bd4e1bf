//! The confirmation popup: send, reject, or edit the command. It is open while a proposal waits
//! for the operator; it asks the question that proposal raises and turns the operator's key into
//! the answer; the app decides what the answer does.

use std::sync::Arc;

use crossterm::event::KeyEvent;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};

use crate::core::action::Action;
use crate::core::state::{ConsoleState, ReshapeState};
use crate::logs::session::Interface;
use crate::pipeline::Target;
use crate::strings;
use crate::tui::keys::{KeyCommand, KeyConfig};

/// What the popup asks about.
#[derive(Debug, Clone, PartialEq)]
pub struct Question {
    /// The command (or, for the other interfaces, what the operator did).
    pub command: String,
    /// The scene object the proposal is about, if it is about one.
    pub target: Option<Target>,
    /// The proposal's safety violations, one sentence each; empty when it may be sent.
    pub violations: Vec<String>,
    /// Set when the command names an object the scene does not have: the sentence saying so.
    pub unknown_target: Option<String>,
    /// The scene objects the operator can pick (numbered from 1) when the object is unknown.
    pub choices: Vec<String>,
    /// Further notes on the proposal (the refinement, the margin's limit on the effect).
    pub notes: Vec<String>,
    /// Whether the command can be edited (NL); the other interfaces offer send and reject only.
    pub editable: bool,
}

impl Question {
    /// The question the pending proposal of `state` raises; `None` when nothing is pending.
    pub fn about(state: &ConsoleState) -> Option<Question> {
        let ReshapeState::Proposed { command, proposal } = &state.reshape else { return None };
        let choices = match proposal.unknown_target {
            Some(_) => state.scene.objects.iter().map(|object| object.label.clone()).collect(),
            None => Vec::new(),
        };
        Some(Question {
            command: command.clone(),
            target: proposal.target.clone(),
            violations: proposal.safety.messages(),
            unknown_target: proposal.unknown_target.clone(),
            choices,
            notes: proposal.notes.clone(),
            editable: state.study.interface == Interface::Nl,
        })
    }

    /// Whether the send key is offered: safe, and about an object the scene has.
    fn sendable(&self) -> bool {
        self.violations.is_empty() && self.unknown_target.is_none()
    }
}

/// Most objects the popup numbers for picking (keys 1 to 9).
const MAX_CHOICES: usize = 9;

/// The confirmation popup.
#[derive(Debug)]
pub struct ConfirmPopup {
    keys: Arc<KeyConfig>,
}

impl ConfirmPopup {
    /// The popup, using the key table's send, reject and edit keys.
    pub fn new(keys: Arc<KeyConfig>) -> ConfirmPopup {
        ConfirmPopup { keys }
    }

    fn lines(&self, question: &Question) -> Vec<Line<'static>> {
        let key = |command| Span::styled(self.keys.keys_of(command), Style::new().fg(Color::Black).bg(Color::Gray));
        let mut answers = Vec::new();
        if let Some(unknown) = &question.unknown_target {
            return self.pick_lines(question, unknown, key(KeyCommand::Reject));
        }
        if question.sendable() {
            answers.extend([key(KeyCommand::Send), Span::raw(format!(" {}  ", strings::KEY_SEND))]);
        }
        answers.extend([key(KeyCommand::Reject), Span::raw(format!(" {}  ", strings::KEY_REJECT))]);
        if question.editable {
            answers.extend([key(KeyCommand::Edit), Span::raw(format!(" {}", strings::KEY_EDIT))]);
        }
        let verdict = if question.violations.is_empty() {
            let mut spans = Vec::new();
            if let Some(target) = &question.target {
                spans.push(Span::raw(format!("{} ", strings::PROPOSAL_TARGET)));
                spans.push(Span::styled(target.label.clone(), Style::new().fg(Color::Yellow)));
                if let Some(similarity) = target.similarity {
                    spans.push(Span::raw(format!(" ({similarity:.2})")));
                }
                spans.push(Span::raw(" · "));
            }
            spans.push(Span::raw(format!("{} ", strings::PROPOSAL_SAFETY)));
            spans.push(Span::styled(strings::SAFETY_OK, Style::new().fg(Color::Green)));
            Line::from(spans)
        } else {
            let count = question.violations.len();
            Line::styled(format!("{count} {}", strings::CONFIRM_BLOCKED), Style::new().fg(Color::Red))
        };
        let mut lines =
            vec![Line::styled(format!("\"{}\"", question.command), Style::new().add_modifier(Modifier::BOLD)), verdict];
        lines.extend(
            question
                .violations
                .iter()
                .map(|violation| Line::styled(format!("✗ {violation}"), Style::new().fg(Color::Red))),
        );
        lines.extend(question.notes.iter().map(|note| Line::styled(format!("· {note}"), Style::new().fg(Color::Cyan))));
        lines.push(Line::from(answers));
        lines
    }

    /// The lines asking which object the command meant: the reason, one numbered key per object.
    fn pick_lines(&self, question: &Question, unknown: &str, reject_key: Span<'static>) -> Vec<Line<'static>> {
        let mut choices = vec![Span::raw(format!("{} ", strings::CONFIRM_PICK))];
        for (index, label) in question.choices.iter().take(MAX_CHOICES).enumerate() {
            choices.push(Span::styled(format!("{}", index + 1), Style::new().fg(Color::Black).bg(Color::Gray)));
            choices.push(Span::raw(format!(" {label}  ")));
        }
        vec![
            Line::styled(format!("\"{}\"", question.command), Style::new().add_modifier(Modifier::BOLD)),
            Line::styled(format!("? {unknown}"), Style::new().fg(Color::Yellow)),
            Line::from(choices),
            Line::from(vec![reject_key, Span::raw(format!(" {}", strings::KEY_REJECT))]),
        ]
    }

    /// Where the popup goes: centred at the bottom of `over`, as tall as its wrapped text.
    fn area(lines: &[Line], over: Rect) -> Rect {
        // Docked over the narrow side column, it takes the column's whole width.
        let width = if over.width < 60 { over.width } else { over.width.saturating_sub(4).min(72) };
        let inner_width = usize::from(width.saturating_sub(2).max(1));
        let rows: usize = lines.iter().map(|line| line.width().div_ceil(inner_width).max(1)).sum();
        let height = u16::try_from(rows + 2).unwrap_or(u16::MAX).min(over.height);
        Rect {
            x: over.x + (over.width - width) / 2,
            y: over.y + over.height.saturating_sub(height + 1).min(over.height - height),
            width,
            height,
        }
    }

    /// Draws the popup over the bottom of `over` while a proposal of `state` is pending.
    pub fn draw(&self, frame: &mut Frame, over: Rect, state: &ConsoleState) {
        let Some(question) = Question::about(state) else { return };
        let lines = self.lines(&question);
        let area = Self::area(&lines, over);
        let border = match (question.unknown_target.is_some(), question.violations.is_empty()) {
            (true, _) => Color::Yellow,
            (false, true) => Color::Magenta,
            (false, false) => Color::Red,
        };
        let block =
            Block::bordered().title(format!(" {} ", strings::CONFIRM_TITLE)).border_style(Style::new().fg(border));
        frame.render_widget(Clear, area);
        frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: true }).block(block), area);
    }

    /// The operator's answer to a key; every key is taken while the popup is open.
    pub fn handle_key(&mut self, key: &KeyEvent, state: &ConsoleState) -> Option<Action> {
        let question = Question::about(state)?;
        if question.unknown_target.is_some() {
            if let crossterm::event::KeyCode::Char(digit @ '1'..='9') = key.code {
                let index = usize::from(digit as u8 - b'1');
                return (index < question.choices.len().min(MAX_CHOICES)).then_some(Action::PickTarget(index));
            }
            return self.keys.matches(KeyCommand::Reject, key).then_some(Action::Reject);
        }
        if self.keys.matches(KeyCommand::Send, key) {
            Some(Action::Confirm)
        } else if self.keys.matches(KeyCommand::Reject, key) {
            Some(Action::Reject)
        } else if question.editable && self.keys.matches(KeyCommand::Edit, key) {
            Some(Action::EditCommand)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn question(violations: &[&str]) -> Question {
        Question {
            command: "closer to the glasses".into(),
            target: None,
            violations: violations.iter().map(ToString::to_string).collect(),
            unknown_target: None,
            choices: Vec::new(),
            notes: Vec::new(),
            editable: true,
        }
    }

    fn text(question: &Question) -> Vec<String> {
        ConfirmPopup::new(Arc::new(KeyConfig::default())).lines(question).iter().map(ToString::to_string).collect()
    }

    #[test]
    fn a_blocked_question_lists_each_violation_and_offers_no_send_key() {
        let violations = ["path passes 0.004 m from 'glasses' at waypoint 5 of 9", "the path leaves the table area"];
        let lines = text(&question(&violations));
        for violation in violations {
            assert!(lines.contains(&format!("✗ {violation}")), "{violation}: {lines:?}");
        }
        assert!(lines.iter().all(|line| !line.contains(strings::KEY_SEND)), "{lines:?}");
    }

    #[test]
    fn a_safe_question_lists_no_violation_and_offers_the_send_key() {
        let lines = text(&question(&[]));
        assert!(lines.iter().all(|line| !line.starts_with('✗')), "{lines:?}");
        assert!(lines.iter().any(|line| line.contains(strings::KEY_SEND)), "{lines:?}");
    }
}
