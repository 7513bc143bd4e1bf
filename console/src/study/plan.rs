//! The study plan: which interfaces each participant uses, in a counterbalanced order, how many
//! trials per interface, and the questionnaire. `sayshape study plan` writes it; the console
//! (`--plan plan.toml --participant P03`) runs it; the export reports what it misses.
//!
//! ```toml
//! trials = 3                                   # marked trials per interface block
//! interfaces = ["nl", "prog", "draw", "kinesthetic"]
//! [questionnaire]                              # optional: see study::questionnaire
//! [[participant]]
//! id = "P01"
//! order = ["nl", "prog", "kinesthetic", "draw"]
//! ```
//!
//! The order is a balanced Latin square (Williams design): every interface comes once in each
//! position and follows every other interface equally often; with an odd number of interfaces
//! the square is followed by its mirror image, so balance needs twice as many participants.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::questionnaire::{Questionnaire, QuestionnaireError};
use crate::logs::session::Interface;

/// The most participants a plan may have.
pub const MAX_PARTICIPANTS: usize = 1_000;
/// The most trials per block.
pub const MAX_TRIALS: u32 = 100;

/// One participant's part of the plan.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannedParticipant {
    /// The participant's id.
    pub id: String,
    /// The interfaces, in the order the participant uses them.
    pub order: Vec<Interface>,
}

/// A study plan, as read from or written to its TOML file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyPlan {
    /// Marked trials per interface block.
    pub trials: u32,
    /// The interfaces under test.
    pub interfaces: Vec<Interface>,
    /// What is asked after each block or trial.
    #[serde(default)]
    pub questionnaire: Questionnaire,
    /// The participants, each with their order.
    #[serde(rename = "participant")]
    pub participants: Vec<PlannedParticipant>,
}

/// Where one session stands in the plan: its participant's block on one interface.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlannedBlock {
    /// The block's place in the participant's order, from 1.
    pub number: usize,
    /// How many blocks the participant has.
    pub of: usize,
    /// Marked trials planned for the block.
    pub trials: u32,
    /// The interface of the next block, if there is one.
    pub next: Option<Interface>,
}

/// A plan that cannot be made, read or followed.
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// The file could not be read or written.
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The file is not a plan.
    #[error("{path} is not a study plan: {reason}")]
    Parse {
        /// The file.
        path: String,
        /// The parser's reason.
        reason: String,
    },
    /// Something in the plan is out of bounds or inconsistent.
    #[error("study plan: {0}")]
    Invalid(String),
    /// The questionnaire cannot be asked.
    #[error("study plan: {0}")]
    Questionnaire(#[from] QuestionnaireError),
    /// The participant asked for is not in the plan.
    #[error("participant '{participant}' is not in the plan (it has {known})")]
    UnknownParticipant {
        /// The id given.
        participant: String,
        /// The plan's ids, first and last.
        known: String,
    },
}

/// The rows of a balanced Latin square over `n` items: `n` rows for even `n`, `2n` (the square
/// and its mirror image) for odd `n`.
pub fn balanced_latin_square(n: usize) -> Vec<Vec<usize>> {
    let first: Vec<usize> =
        (0..n).map(|position| if position % 2 == 1 { position.div_ceil(2) } else { (n - position / 2) % n }).collect();
    let square: Vec<Vec<usize>> = (0..n).map(|row| first.iter().map(|item| (item + row) % n).collect()).collect();
    if n.is_multiple_of(2) {
        return square;
    }
    let mirrored = square.iter().map(|row| row.iter().rev().copied().collect());
    square.clone().into_iter().chain(mirrored).collect()
}

impl StudyPlan {
    /// A counterbalanced plan: participants `P01`, `P02`, … take the rows of a balanced Latin
    /// square over `interfaces` in turn.
    pub fn counterbalanced(participants: usize, interfaces: &[Interface], trials: u32) -> Result<StudyPlan, PlanError> {
        let rows = balanced_latin_square(interfaces.len());
        let width = participants.to_string().len().max(2);
        let plan = StudyPlan {
            trials,
            interfaces: interfaces.to_vec(),
            questionnaire: Questionnaire::default(),
            participants: (0..participants)
                .map(|index| PlannedParticipant {
                    id: format!("P{:0width$}", index + 1),
                    order: rows
                        .get(index % rows.len().max(1))
                        .map_or_else(Vec::new, |row| row.iter().map(|position| interfaces[*position]).collect()),
                })
                .collect(),
        };
        plan.validate()?;
        Ok(plan)
    }

    /// Reads and checks a plan file.
    pub fn load(path: &Path) -> Result<StudyPlan, PlanError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|error| PlanError::Io { path: name.clone(), reason: error.to_string() })?;
        let plan: StudyPlan =
            toml::from_str(&text).map_err(|error| PlanError::Parse { path: name, reason: error.to_string() })?;
        plan.validate()?;
        Ok(plan)
    }

    /// The plan as TOML, with a header saying what wrote it.
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).expect("a study plan is plain data and always serialises");
        format!("# A counterbalanced study plan (balanced Latin square), written by `sayshape study plan`.\n{body}")
    }

    /// Checks the bounds and that every participant uses each interface once.
    pub fn validate(&self) -> Result<(), PlanError> {
        let invalid = |reason: String| Err(PlanError::Invalid(reason));
        if !(1..=MAX_TRIALS).contains(&self.trials) {
            return invalid(format!("trials must be 1 to {MAX_TRIALS}, not {}", self.trials));
        }
        if self.interfaces.is_empty() {
            return invalid("name at least one interface".into());
        }
        if let Some(twice) = self.interfaces.iter().enumerate().find(|(at, i)| self.interfaces[..*at].contains(i)) {
            return invalid(format!("interface '{}' is named twice", twice.1));
        }
        if !(1..=MAX_PARTICIPANTS).contains(&self.participants.len()) {
            return invalid(format!("1 to {MAX_PARTICIPANTS} participants, not {}", self.participants.len()));
        }
        for (index, participant) in self.participants.iter().enumerate() {
            if participant.id.trim().is_empty() || self.participants[..index].iter().any(|p| p.id == participant.id) {
                return invalid(format!("participant {} has an empty or repeated id '{}'", index + 1, participant.id));
            }
            let mut order = participant.order.clone();
            order.sort();
            let mut expected = self.interfaces.clone();
            expected.sort();
            if order != expected {
                return invalid(format!(
                    "participant '{}' must use each planned interface exactly once",
                    participant.id
                ));
            }
        }
        Ok(self.questionnaire.validate()?)
    }

    /// The block `participant` runs next: the first interface in their order whose block
    /// `completed` does not hold, with that interface; `None` when every block is done.
    pub fn next_block(
        &self,
        participant: &str,
        completed: impl Fn(Interface) -> bool,
    ) -> Result<Option<(Interface, PlannedBlock)>, PlanError> {
        let order = &self.participant(participant)?.order;
        let Some(at) = order.iter().position(|interface| !completed(*interface)) else { return Ok(None) };
        let block =
            PlannedBlock { number: at + 1, of: order.len(), trials: self.trials, next: order.get(at + 1).copied() };
        Ok(Some((order[at], block)))
    }

    /// The participant `id`'s part of the plan.
    pub fn participant(&self, id: &str) -> Result<&PlannedParticipant, PlanError> {
        self.participants.iter().find(|participant| participant.id == id).ok_or_else(|| {
            let first = self.participants.first().map_or("", |participant| participant.id.as_str());
            let last = self.participants.last().map_or("", |participant| participant.id.as_str());
            PlanError::UnknownParticipant { participant: id.to_owned(), known: format!("{first} … {last}") }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// How often `a` comes right before `b` over the rows.
    fn follows(rows: &[Vec<usize>], a: usize, b: usize) -> usize {
        rows.iter().map(|row| row.windows(2).filter(|pair| pair[0] == a && pair[1] == b).count()).sum()
    }

    #[test]
    fn the_square_puts_each_interface_once_in_each_position_and_balances_successors() {
        for n in 2..=6 {
            let rows = balanced_latin_square(n);
            assert_eq!(rows.len(), if n % 2 == 0 { n } else { 2 * n });
            for position in 0..n {
                for item in 0..n {
                    let count = rows.iter().filter(|row| row[position] == item).count();
                    assert_eq!(count, rows.len() / n, "n={n} item {item} at {position}");
                }
            }
            for a in 0..n {
                for b in (0..n).filter(|b| *b != a) {
                    assert_eq!(follows(&rows, a, b), rows.len() / n, "n={n}: {a} before {b}");
                }
            }
        }
    }

    #[test]
    fn a_plan_round_trips_through_its_file_and_names_each_participant() {
        let plan = StudyPlan::counterbalanced(10, &Interface::ALL, 3).unwrap();
        assert_eq!(plan.participants[9].id, "P10");
        assert_eq!(plan.participants[0].order, plan.participants[4].order);
        assert_ne!(plan.participants[0].order, plan.participants[1].order);
        let parsed: StudyPlan = toml::from_str(&plan.to_toml()).unwrap();
        assert_eq!(parsed, plan);
        assert_eq!(plan.participant("P03").unwrap().id, "P03");
        assert!(
            plan.participant("P11").unwrap_err().to_string().contains("'P11' is not in the plan (it has P01 … P10)")
        );
    }

    #[test]
    fn the_next_block_is_the_first_in_order_not_done() {
        let plan = StudyPlan::counterbalanced(4, &Interface::ALL, 3).unwrap();
        let order = plan.participant("P02").unwrap().order.clone();
        let (interface, block) = plan.next_block("P02", |i| i == order[0]).unwrap().unwrap();
        assert_eq!((interface, block.number, block.of, block.next), (order[1], 2, 4, Some(order[2])));
        assert_eq!(plan.next_block("P02", |_| true).unwrap(), None, "every block done");
    }

    #[test]
    fn a_plan_that_skips_or_repeats_an_interface_is_refused_naming_the_participant() {
        let mut plan = StudyPlan::counterbalanced(2, &Interface::ALL, 3).unwrap();
        plan.participants[1].order[0] = plan.participants[1].order[1];
        let error = plan.validate().unwrap_err().to_string();
        assert!(error.contains("'P02' must use each planned interface exactly once"), "{error}");
        let zero = StudyPlan::counterbalanced(2, &Interface::ALL, 0).unwrap_err().to_string();
        assert!(zero.contains("trials must be 1 to 100, not 0"), "{zero}");
    }
}
