//! The study: the coordinator's trial marks, the questionnaire, the plan's block.

use super::{App, Update};
use crate::core::action::TrialResult;
use crate::core::state::{DrawState, GuideState, PathHistory, ProgState, ReshapeState, TrialRecord};
use crate::logs::session::{Event, RatingScope, TrialMark};
use crate::strings;
use crate::study::plan::PlannedBlock;
use crate::study::questionnaire::Questionnaire;

impl App {
    /// Sets what the participant is asked and where the session stands in the study plan.
    pub fn set_study(&mut self, questionnaire: Questionnaire, block: Option<PlannedBlock>) {
        self.state.study.questionnaire = questionnaire;
        self.state.study.block = block;
    }

    /// Opens the questionnaire; refused while a proposal waits or the robot moves.
    pub(super) fn ask_ratings(&mut self) -> Update {
        if !self.robot_busy() && !self.proposal_waiting() {
            self.state.study.rating_due = true;
        }
        Update::default()
    }

    /// Logs the participant's answers (about the trial just marked when the questionnaire comes
    /// after each trial, else about the block) and closes the questionnaire; answers that do not
    /// fit it are refused with the reason on the status line.
    pub(super) fn rate(&mut self, values: &[u8]) -> Update {
        let questionnaire = &self.state.study.questionnaire;
        let (scope, [scale_min, scale_max]) = (questionnaire.after, questionnaire.scale);
        match questionnaire.answers(values) {
            Ok(answers) => {
                let study = &mut self.state.study;
                study.rating_due = false;
                let trials = study.finished.len() as u64;
                study.block_finished = study.block.as_ref().is_some_and(|block| trials >= u64::from(block.trials));
                self.should_quit |= study.block_finished;
                self.state.say(strings::STATUS_RATED);
                Update::default().logged(Event::Ratings { scope, scale_min, scale_max, answers })
            }
            Err(error) => {
                self.state.say(error.to_string());
                Update::default()
            }
        }
    }

    /// Records the current trial with `result` and starts the next one from the scene's path;
    /// refused while the robot moves or a recording runs.
    pub(super) fn mark_trial(&mut self, result: TrialResult) -> Update {
        if self.robot_busy() {
            return Update::default();
        }
        if self.state.guide.recording {
            self.state.say(strings::STATUS_STOP_RECORDING_FIRST);
            return Update::default();
        }
        let Some(next_trial) = self.state.study.trial.checked_add(1) else {
            self.state.say(strings::STATUS_NO_NEXT_TRIAL);
            return Update::default();
        };
        self.take_pending();
        let state = &mut self.state;
        let study = &mut state.study;
        study.finished.push(TrialRecord {
            trial: study.trial,
            result,
            iterations: study.iterations,
            elapsed: study.elapsed(),
        });
        let marked = study.trial;
        study.trial = next_trial;
        study.iterations = 0;
        study.trial_started = study.now;
        state.history = PathHistory::new(state.scene_path.clone());
        state.reshape = ReshapeState::Idle;
        state.robot.executed.clear();
        state.prog = ProgState::default();
        state.draw = DrawState::default();
        state.guide = GuideState { hand: state.guide.hand, ..GuideState::default() };
        let (words, mark) = match result {
            TrialResult::Success => (strings::TRIAL_SUCCESS, TrialMark::Success),
            TrialResult::Failure => (strings::TRIAL_FAILURE, TrialMark::Failure),
        };
        self.state.say(format!("{} {marked}: {words}", strings::STATUS_TRIAL_MARKED));
        let study = &mut self.state.study;
        let block_done =
            study.block.as_ref().is_some_and(|block| study.finished.len() as u64 >= u64::from(block.trials));
        study.rating_due = match study.questionnaire.after {
            RatingScope::Trial => true,
            RatingScope::Block => block_done,
        };
        Update { next_trial: Some(next_trial), ..Update::default() }.logged(Event::TrialMarked { result: mark })
    }
}
