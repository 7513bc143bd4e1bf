//! The study panel: participant, interface, trial, iterations and elapsed time; marks trials.

use std::sync::Arc;

use crossterm::event::KeyEvent;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph};

use super::Component;
use crate::core::action::{Action, TrialResult};
use crate::core::state::ConsoleState;
use crate::strings;
use crate::tui::keys::{KeyCommand, KeyConfig};

/// The study panel.
#[derive(Debug)]
pub struct StudyPanel {
    keys: Arc<KeyConfig>,
}

impl StudyPanel {
    /// A study panel using the key table's marking keys.
    pub fn new(keys: Arc<KeyConfig>) -> StudyPanel {
        StudyPanel { keys }
    }
}

/// `m:ss` for a duration.
pub fn minutes_seconds(duration: std::time::Duration) -> String {
    let seconds = duration.as_secs();
    format!("{}:{:02}", seconds / 60, seconds % 60)
}

fn result_span(result: TrialResult) -> Span<'static> {
    match result {
        TrialResult::Success => Span::styled(strings::TRIAL_SUCCESS, Style::new().fg(Color::Green)),
        TrialResult::Failure => Span::styled(strings::TRIAL_FAILURE, Style::new().fg(Color::Red)),
    }
}

impl Component for StudyPanel {
    fn draw(&self, frame: &mut Frame, area: Rect, state: &ConsoleState) {
        let study = &state.study;
        let mut first = format!(
            "{} · {} · {} {}",
            study.participant,
            study.interface.display_name(),
            strings::STUDY_TRIAL,
            study.trial
        );
        let mut second =
            format!("{} {} · {}", strings::STUDY_ITERATIONS, study.iterations, minutes_seconds(study.elapsed()));
        if let Some(block) = &study.block {
            first.push_str(&format!(" · {} {}/{}", strings::STUDY_BLOCK, block.number, block.of));
            let next = match block.next {
                Some(next) => format!("{} {}", strings::STUDY_NEXT, next.display_name()),
                None => strings::STUDY_LAST_BLOCK.to_owned(),
            };
            let done = study.finished.len();
            // What the block needs comes first: the line is cut at the panel's edge.
            second = format!("{done}/{} {} · {next} · {second}", block.trials, strings::STUDY_TRIALS_MARKED);
        }
        let mut lines = vec![Line::from(first), Line::from(second)];
        if let Some(last) = study.finished.last() {
            lines.push(Line::from(vec![
                Span::raw(format!("{} ({} {}): ", strings::STUDY_LAST_TRIAL, strings::STUDY_TRIAL, last.trial)),
                result_span(last.result),
                Span::raw(format!(", {} · {}", last.iterations, minutes_seconds(last.elapsed))),
            ]));
        }
        let block = Block::bordered().title(format!(" {} ", strings::STUDY_TITLE));
        frame.render_widget(Paragraph::new(lines).block(block), area);
    }

    fn handle_key(&mut self, key: &KeyEvent) -> Option<Action> {
        if self.keys.matches(KeyCommand::MarkSuccess, key) {
            Some(Action::MarkTrial(TrialResult::Success))
        } else if self.keys.matches(KeyCommand::MarkFailure, key) {
            Some(Action::MarkTrial(TrialResult::Failure))
        } else if self.keys.matches(KeyCommand::AskRatings, key) {
            Some(Action::AskRatings)
        } else {
            None
        }
    }
}
