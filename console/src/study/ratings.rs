//! The questionnaire's answers in the study table, and the planned blocks a study still misses.

use std::collections::BTreeMap;

use serde::Serialize;

use super::plan::StudyPlan;
use super::questionnaire::to_percent;
use super::spread::Spread;
use super::{SessionTrials, StudyTable};
use crate::logs::session::{Interface, RatingAnswer};

/// One questionnaire's answers, with the scale they were given on.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct RatingSet {
    /// The lowest and highest answer of the scale.
    pub scale: [u8; 2],
    /// One answer per item.
    pub answers: Vec<RatingAnswer>,
}

impl RatingSet {
    /// The answer to `item`, if it was asked.
    pub fn value(&self, item: &str) -> Option<u8> {
        self.answers.iter().find(|answer| answer.item == item).map(|answer| answer.value)
    }
}

/// One item's answers on one interface, spread across participants (each participant's mean).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RatingRow {
    /// The interface.
    pub interface: Interface,
    /// The item's id.
    pub item: String,
    /// On the questionnaire's scale.
    pub score: Spread,
    /// In the paper's 0–100 form (the scale's lowest answer 0, its highest 100).
    pub score_100: Spread,
}

/// A planned block (one participant on one interface) with fewer marked trials than planned.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct MissingBlock {
    /// The participant.
    pub participant: String,
    /// The interface.
    pub interface: Interface,
    /// Where the block comes in the participant's order, from 1.
    pub block: usize,
    /// Marked trials found.
    pub marked: usize,
    /// Marked trials planned.
    pub planned: u32,
}

impl SessionTrials {
    /// Every questionnaire answered in the session: after each trial and after the block.
    pub fn rating_sets(&self) -> Vec<RatingSet> {
        self.marked.iter().filter_map(|trial| trial.ratings.clone()).chain(self.block_ratings.clone()).collect()
    }

    /// Gives each marked trial without answers of its own the block's (for the per-trial rows).
    pub fn attach_block_ratings(&mut self) {
        for trial in self.marked.iter_mut().filter(|trial| trial.ratings.is_none()) {
            trial.ratings.clone_from(&self.block_ratings);
        }
    }
}

/// The ids of every item answered, in the order first seen.
pub(super) fn item_ids(sessions: &[(String, Interface, Vec<RatingSet>)]) -> Vec<String> {
    let mut ids: Vec<String> = Vec::new();
    for answer in sessions.iter().flat_map(|(_, _, sets)| sets).flat_map(|set| &set.answers) {
        if !ids.contains(&answer.item) {
            ids.push(answer.item.clone());
        }
    }
    ids
}

/// Each participant's answers to one item on one interface: on the scale and in 0–100 form.
type ParticipantAnswers<'a> = BTreeMap<&'a str, Vec<(f64, f64)>>;

/// Per interface (in table order) and item: the participants' mean answers, spread across them.
pub(super) fn rating_rows(sessions: &[(String, Interface, Vec<RatingSet>)]) -> Vec<RatingRow> {
    let mut answers: BTreeMap<(Interface, &str), ParticipantAnswers> = BTreeMap::new();
    for (participant, interface, sets) in sessions {
        for set in sets {
            for answer in &set.answers {
                let value = f64::from(answer.value);
                let percent = to_percent(value, set.scale[0], set.scale[1]);
                let by_participant = answers.entry((*interface, answer.item.as_str())).or_default();
                by_participant.entry(participant.as_str()).or_default().push((value, percent));
            }
        }
    }
    let items = item_ids(sessions);
    let mut rows: Vec<RatingRow> = answers
        .into_iter()
        .filter_map(|((interface, item), by_participant)| {
            let means: Vec<(f64, f64)> = by_participant
                .values()
                .map(|values| {
                    let count = values.len() as f64;
                    (values.iter().map(|v| v.0).sum::<f64>() / count, values.iter().map(|v| v.1).sum::<f64>() / count)
                })
                .collect();
            let score = Spread::of(&means.iter().map(|mean| mean.0).collect::<Vec<_>>())?;
            let score_100 = Spread::of(&means.iter().map(|mean| mean.1).collect::<Vec<_>>())?;
            Some(RatingRow { interface, item: item.to_owned(), score, score_100 })
        })
        .collect();
    rows.sort_by_key(|row| (row.interface, items.iter().position(|id| *id == row.item)));
    rows
}

impl StudyTable {
    /// The table with the plan's blocks that lack marked trials listed in `missing` (a block with
    /// no session log at all counts 0 marked).
    pub fn with_plan(mut self, plan: &StudyPlan) -> StudyTable {
        let planned = usize::try_from(plan.trials).unwrap_or(usize::MAX);
        self.missing = plan
            .participants
            .iter()
            .flat_map(|participant| participant.order.iter().enumerate().map(move |(at, i)| (participant, at, *i)))
            .filter_map(|(participant, at, interface)| {
                let marked = self
                    .participants
                    .iter()
                    .find(|row| row.participant == participant.id && row.interface == interface)
                    .map_or(0, |row| row.stats.trials);
                (marked < planned).then(|| MissingBlock {
                    participant: participant.id.clone(),
                    interface,
                    block: at + 1,
                    marked,
                    planned: plan.trials,
                })
            })
            .collect();
        self
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{rated_sessions, three_sessions};
    use super::*;

    #[test]
    fn ratings_are_spread_across_participants_and_given_in_the_papers_form() {
        let table = StudyTable::from_sessions(&rated_sessions());
        let easy = table.ratings.iter().find(|row| row.interface == Interface::Nl && row.item == "easy").unwrap();
        // P01 rated easy 4 after the block, P02 rated 2 and 4 after its two trials (mean 3).
        assert_eq!((easy.score.n, easy.score.mean, easy.score.median), (2, 3.5, 3.5));
        assert!((easy.score.sd - 0.5f64.sqrt()).abs() < 1e-12);
        assert_eq!(easy.score_100.mean, 62.5);
        assert_eq!(table.rating_items, ["satisfied", "easy"]);
    }

    #[test]
    fn block_ratings_join_every_trial_of_the_block_and_trial_ratings_their_own() {
        let table = StudyTable::from_sessions(&rated_sessions());
        let easy: Vec<Option<u8>> =
            table.trials.iter().map(|trial| trial.ratings.as_ref().and_then(|set| set.value("easy"))).collect();
        assert_eq!(easy, [Some(4), Some(4), Some(2), Some(4)]);
    }

    #[test]
    fn the_plan_names_the_blocks_without_all_their_marked_trials() {
        let mut plan = StudyPlan::counterbalanced(3, &[Interface::Nl, Interface::Draw], 2).unwrap();
        for (participant, order) in plan.participants.iter_mut().zip([[0, 1], [1, 0], [0, 1]]) {
            participant.order = order.iter().map(|at| [Interface::Nl, Interface::Draw][*at]).collect();
        }
        let table = StudyTable::from_sessions(&three_sessions()).with_plan(&plan);
        let missing: Vec<(&str, Interface, usize, usize)> =
            table.missing.iter().map(|m| (m.participant.as_str(), m.interface, m.block, m.marked)).collect();
        assert_eq!(
            missing,
            [
                ("P01", Interface::Draw, 2, 1),
                ("P02", Interface::Draw, 1, 0),
                ("P02", Interface::Nl, 2, 1),
                ("P03", Interface::Nl, 1, 0),
                ("P03", Interface::Draw, 2, 0),
            ]
        );
    }
}
