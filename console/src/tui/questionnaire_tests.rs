//! The questionnaire: asked when the plan's block is done (or after each trial), answered with
//! digits and Enter, logged as one `ratings` event.

use std::sync::Arc;
use std::time::Instant;

use crossterm::event::{KeyCode, KeyEvent, KeyModifiers};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use reshaper::Scene;

use super::keys::KeyConfig;
use super::screen::Screen;
use super::tests::{demo_path, labels};
use crate::core::action::{Action, TrialResult};
use crate::core::app::App;
use crate::core::driver::Reducer;
use crate::logs::session::{Event, Interface, RatingScope};
use crate::study::plan::PlannedBlock;
use crate::study::questionnaire::Questionnaire;

/// The demo console on block 2 of 4 (two trials, Draw next), with every event it logged.
struct Rated {
    screen: Screen,
    log: Vec<Event>,
}

impl Rated {
    fn new(questionnaire: Questionnaire) -> Rated {
        let mut app = App::new(Arc::new(Scene::demo()), demo_path(), labels(), Instant::now());
        let block = PlannedBlock { number: 2, of: 4, trials: 2, next: Some(Interface::Draw) };
        app.set_study(questionnaire, Some(block));
        Rated { screen: Screen::new(app, KeyConfig::default()), log: Vec::new() }
    }

    fn apply(&mut self, action: Action) {
        self.log.extend(self.screen.update(action).log);
    }

    fn press(&mut self, code: KeyCode) {
        if let Some(action) = self.screen.handle_key(KeyEvent::new(code, KeyModifiers::NONE)) {
            self.apply(action);
        }
    }

    fn ratings(&self) -> Vec<&Event> {
        self.log.iter().filter(|event| matches!(event, Event::Ratings { .. })).collect()
    }

    fn screen_text(&self, width: u16, height: u16) -> String {
        let Ok(mut terminal) = Terminal::new(TestBackend::new(width, height));
        terminal.draw(|frame| self.screen.draw(frame)).unwrap();
        terminal.backend().to_string()
    }
}

#[test]
fn the_questionnaire_opens_when_the_planned_block_is_done_and_logs_the_answers() {
    let mut console = Rated::new(Questionnaire::default());
    console.apply(Action::MarkTrial(TrialResult::Success));
    assert!(!console.screen.state().study.rating_due, "one of two trials marked");
    console.apply(Action::Rate(vec![3; 5]));
    assert!(!console.screen.should_quit(), "rating before the block's end does not end it");
    console.apply(Action::MarkTrial(TrialResult::Failure));
    assert!(console.screen.state().study.rating_due);
    for digit in ['4', '5', '3', '4', '2'] {
        console.press(KeyCode::Char(digit));
    }
    console.press(KeyCode::Enter);
    assert!(!console.screen.state().study.rating_due);
    let study = &console.screen.state().study;
    assert!(study.block_finished && console.screen.should_quit(), "the console ends the block's session");
    let Event::Ratings { scope, scale_min, scale_max, answers } = *console.ratings().last().unwrap() else {
        unreachable!()
    };
    assert_eq!((*scope, *scale_min, *scale_max), (RatingScope::Block, 1, 5));
    let given: Vec<(&str, u8)> = answers.iter().map(|answer| (answer.item.as_str(), answer.value)).collect();
    assert_eq!(given, [("satisfied", 4), ("easy", 5), ("safe", 3), ("natural", 4), ("predictable", 2)]);
}

#[test]
fn enter_before_every_item_is_answered_logs_nothing_and_digits_off_the_scale_are_ignored() {
    let mut console = Rated::new(Questionnaire { after: RatingScope::Trial, ..Questionnaire::default() });
    console.apply(Action::MarkTrial(TrialResult::Success));
    assert!(console.screen.state().study.rating_due, "asked after each trial");
    console.press(KeyCode::Char('9'));
    console.press(KeyCode::Char('3'));
    console.press(KeyCode::Enter);
    assert!(console.ratings().is_empty() && console.screen.state().study.rating_due);
    let screen = console.screen_text(80, 24);
    assert!(screen.contains("[3]") && screen.contains("unanswered"), "{screen}");
}

#[test]
fn snapshot_questionnaire_80x24() {
    let mut console = Rated::new(Questionnaire::default());
    console.apply(Action::MarkTrial(TrialResult::Success));
    console.apply(Action::MarkTrial(TrialResult::Success));
    console.press(KeyCode::Char('4'));
    console.press(KeyCode::Char('5'));
    insta::assert_snapshot!("questionnaire_80x24", console.screen_text(80, 24));
}

#[test]
fn the_study_panel_says_which_block_this_is_and_what_comes_next() {
    let console = Rated::new(Questionnaire::default());
    let screen = console.screen_text(160, 48);
    assert!(screen.contains("P07 · NL · trial 1 · block 2/4"), "{screen}");
    assert!(screen.contains("0/2 done · next Draw · iterations 0 · 0:00"), "{screen}");
    let small = console.screen_text(80, 24);
    assert!(small.contains("block 2/4") && small.contains("next Draw"), "seen at 80x24 too:\n{small}");
}
