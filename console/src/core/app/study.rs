//! The study: the coordinator's trial marks.

use super::{App, Update};
use crate::core::action::TrialResult;
use crate::core::state::{DrawState, GuideState, PathHistory, ProgState, ReshapeState, TrialRecord};
use crate::logs::session::{Event, TrialMark};
use crate::strings;

impl App {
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
        Update { next_trial: Some(next_trial), ..Update::default() }.logged(Event::TrialMarked { result: mark })
    }
}
