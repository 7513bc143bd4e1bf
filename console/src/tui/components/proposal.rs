//! The proposal panel: the command, its target object and similarity, what the proposal changes
//! (its notes: the motion, the refinement, the limits met), the safety result with each violation
//! named, and the latency.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph, Wrap};

use super::Component;
use crate::core::state::{ConsoleState, ReshapeState};
use crate::logs::session::Interface;
use crate::pipeline::Proposal;
use crate::strings;

/// The proposal panel.
#[derive(Debug, Default)]
pub struct ProposalPanel;

fn milliseconds(ms: f64) -> String {
    format!("{ms:.0}")
}

fn label(text: &'static str) -> Span<'static> {
    Span::styled(format!("{text:<8} "), Style::new().fg(Color::DarkGray))
}

fn proposal_lines(command: &str, proposal: &Proposal) -> Vec<Line<'static>> {
    let timing = &proposal.timing;
    let mut lines = vec![Line::styled(format!("\"{command}\""), Style::new().add_modifier(Modifier::BOLD))];
    if let Some(target) = &proposal.target {
        let mut spans =
            vec![label(strings::PROPOSAL_TARGET), Span::styled(target.label.clone(), Style::new().fg(Color::Yellow))];
        spans.extend(target.similarity.map(|similarity| Span::raw(format!("  {similarity:.2}"))));
        lines.push(Line::from(spans));
    }
    lines.extend(proposal.notes.iter().enumerate().map(|(index, note)| {
        let name = if index == 0 { strings::PROPOSAL_NOTES } else { "" };
        Line::from(vec![label(name), Span::styled(note.clone(), Style::new().fg(Color::Cyan))])
    }));
    let violations = &proposal.safety.violations;
    let verdict = if violations.is_empty() {
        Span::styled(strings::SAFETY_OK, Style::new().fg(Color::Green))
    } else {
        Span::styled(format!("{} {}", violations.len(), strings::SAFETY_VIOLATIONS), Style::new().fg(Color::Red))
    };
    lines.push(Line::from(vec![label(strings::PROPOSAL_SAFETY), verdict]));
    lines.extend(
        violations
            .iter()
            .map(|violation| Line::styled(format!("  ✗ {}", violation.message()), Style::new().fg(Color::Red))),
    );
    lines.push(Line::from(vec![
        label(strings::PROPOSAL_LATENCY),
        Span::raw(if timing.total < 1.0 {
            strings::LATENCY_UNDER_1_MS.to_string()
        } else if timing.encode == 0.0 && timing.decode == 0.0 {
            format!("{} ms", milliseconds(timing.total))
        } else {
            format!(
                "{} ms (encode {}, decode {})",
                milliseconds(timing.total),
                milliseconds(timing.encode),
                milliseconds(timing.decode)
            )
        }),
    ]));
    let others: Vec<String> = proposal
        .similarities
        .iter()
        // No-break spaces inside an entry, so a narrow panel wraps between objects, not inside one.
        .map(|similarity| format!("{}\u{a0}{:.2}", similarity.label.replace(' ', "\u{a0}"), similarity.similarity))
        .collect();
    if !others.is_empty() {
        lines.push(Line::from(vec![label(strings::PROPOSAL_SIMILARITIES), Span::raw(others.join(" · "))]));
    }
    lines
}

impl Component for ProposalPanel {
    fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState) {
        let lines = match &state.reshape {
            ReshapeState::Idle => {
                let idle = match state.study.interface {
                    Interface::Nl => strings::PROPOSAL_IDLE,
                    Interface::Prog => strings::PROPOSAL_IDLE_PROG,
                    Interface::Draw => strings::PROPOSAL_IDLE_DRAW,
                    Interface::Kinesthetic => strings::PROPOSAL_IDLE_GUIDE,
                };
                vec![Line::styled(idle, Style::new().fg(Color::DarkGray))]
            }
            ReshapeState::Running { command, .. } => {
                vec![Line::styled(
                    format!("{} \"{command}\"…", strings::PROPOSAL_RUNNING),
                    Style::new().fg(Color::Yellow),
                )]
            }
            ReshapeState::Failed { command, reason } => vec![
                Line::styled(format!("\"{command}\""), Style::new().add_modifier(Modifier::BOLD)),
                Line::styled(format!("{}: {reason}", strings::PROPOSAL_FAILED), Style::new().fg(Color::Red)),
            ],
            ReshapeState::Proposed { command, proposal } => proposal_lines(command, proposal),
        };
        let block = Block::bordered().title(format!(" {} ", strings::PROPOSAL_TITLE));
        frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }).block(block), area);
    }
}
