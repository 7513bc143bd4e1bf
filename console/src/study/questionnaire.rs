//! The questionnaire a participant answers after each block (or trial): its items, their wording
//! and the answer scale. The paper's five items on 1–5 are the default; a study file's
//! `[questionnaire]` table replaces them.
//!
//! ```toml
//! [questionnaire]
//! after = "block"            # or "trial": ask after every marked trial
//! scale = [1, 5]             # lowest and highest answer (0..=10 at most)
//! [[questionnaire.item]]
//! id = "satisfied"           # the column name in the export: letters, digits, _ and -
//! wording = "I am satisfied with the robot's paths."
//! ```

use serde::{Deserialize, Serialize};

use crate::logs::session::{RatingAnswer, RatingScope};

/// The most items a questionnaire may have.
pub const MAX_ITEMS: usize = 20;
/// The highest answer a scale may have.
pub const MAX_SCALE: u8 = 10;
/// The longest item wording, characters.
pub const MAX_WORDING_CHARS: usize = 200;

/// One question.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Item {
    /// A short id, used in logs and as the export's column name.
    pub id: String,
    /// The statement the participant rates.
    pub wording: String,
}

/// The questionnaire of a study.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Questionnaire {
    /// When it is asked.
    #[serde(default = "block")]
    pub after: RatingScope,
    /// The lowest and highest answer.
    #[serde(default = "paper_scale")]
    pub scale: [u8; 2],
    /// The items, in the order they are asked.
    #[serde(rename = "item", default = "paper_items")]
    pub items: Vec<Item>,
}

fn block() -> RatingScope {
    RatingScope::Block
}

fn paper_scale() -> [u8; 2] {
    [1, 5]
}

fn paper_items() -> Vec<Item> {
    [
        ("satisfied", "I am satisfied with how the robot's path turned out."),
        ("easy", "This interface was easy to use."),
        ("safe", "I felt safe while the robot moved."),
        ("natural", "Giving corrections this way felt natural."),
        ("predictable", "The robot did what I expected it to do."),
    ]
    .into_iter()
    .map(|(id, wording)| Item { id: id.into(), wording: wording.into() })
    .collect()
}

impl Default for Questionnaire {
    /// The paper's five items (satisfied, easy, safe, natural, predictable) on 1–5, after each block.
    fn default() -> Self {
        Questionnaire { after: block(), scale: paper_scale(), items: paper_items() }
    }
}

/// A questionnaire that cannot be asked, or answers that do not fit it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum QuestionnaireError {
    /// The scale is empty, reversed or too long.
    #[error("questionnaire scale [{min}, {max}]: the lowest answer must be below the highest, at most {MAX_SCALE}")]
    BadScale {
        /// The lowest answer given.
        min: u8,
        /// The highest answer given.
        max: u8,
    },
    /// No items, or too many.
    #[error("a questionnaire needs 1 to {MAX_ITEMS} items, this one has {count}")]
    ItemCount {
        /// How many were given.
        count: usize,
    },
    /// An id that cannot be a column name, or a wording that is empty or too long.
    #[error("questionnaire item '{id}': {problem}")]
    BadItem {
        /// The item's id.
        id: String,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// The answers name other items than the questionnaire's, or another count.
    #[error("the answers must rate exactly the items {expected:?}, in any order; got {given:?}")]
    WrongItems {
        /// The questionnaire's item ids.
        expected: Vec<String>,
        /// The items answered.
        given: Vec<String>,
    },
    /// An answer off the scale.
    #[error("'{item}' is rated {value}, off the scale {min}..={max}")]
    OffScale {
        /// The item.
        item: String,
        /// The answer.
        value: u8,
        /// The lowest answer.
        min: u8,
        /// The highest answer.
        max: u8,
    },
}

impl Questionnaire {
    /// Checks the scale and the items (ids unique, usable as column names; wordings non-empty).
    pub fn validate(&self) -> Result<(), QuestionnaireError> {
        let [min, max] = self.scale;
        if min >= max || max > MAX_SCALE {
            return Err(QuestionnaireError::BadScale { min, max });
        }
        if self.items.is_empty() || self.items.len() > MAX_ITEMS {
            return Err(QuestionnaireError::ItemCount { count: self.items.len() });
        }
        for (index, item) in self.items.iter().enumerate() {
            let bad = |problem| Err(QuestionnaireError::BadItem { id: item.id.clone(), problem });
            if item.id.is_empty() || !item.id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                return bad("the id must be letters, digits, '_' or '-'");
            }
            if self.items[..index].iter().any(|other| other.id == item.id) {
                return bad("the id is used twice");
            }
            if item.wording.trim().is_empty() || item.wording.chars().count() > MAX_WORDING_CHARS {
                return bad("the wording must be 1 to 200 characters");
            }
        }
        Ok(())
    }

    /// The answers `values` (one per item, in order) as logged.
    pub fn answers(&self, values: &[u8]) -> Result<Vec<RatingAnswer>, QuestionnaireError> {
        let answers: Vec<RatingAnswer> = self
            .items
            .iter()
            .zip(values)
            .map(|(item, value)| RatingAnswer { item: item.id.clone(), value: *value })
            .collect();
        if values.len() != self.items.len() {
            return Err(self.wrong_items(answers.iter().map(|answer| answer.item.clone()).collect()));
        }
        let [min, max] = self.scale;
        match answers.iter().find(|answer| !(min..=max).contains(&answer.value)) {
            Some(answer) => {
                Err(QuestionnaireError::OffScale { item: answer.item.clone(), value: answer.value, min, max })
            }
            None => Ok(answers),
        }
    }

    /// The answers given by item id (a script's `rate` step), in the questionnaire's order.
    pub fn values_by_id(&self, given: &[(String, u8)]) -> Result<Vec<u8>, QuestionnaireError> {
        let names = || given.iter().map(|(item, _)| item.clone()).collect();
        if given.len() != self.items.len() {
            return Err(self.wrong_items(names()));
        }
        self.items
            .iter()
            .map(|item| given.iter().find(|(id, _)| *id == item.id).map(|(_, value)| *value))
            .collect::<Option<Vec<u8>>>()
            .ok_or_else(|| self.wrong_items(names()))
    }

    fn wrong_items(&self, given: Vec<String>) -> QuestionnaireError {
        QuestionnaireError::WrongItems { expected: self.items.iter().map(|item| item.id.clone()).collect(), given }
    }
}

/// An answer on `[min, max]` in the paper's 0–100 form.
pub fn to_percent(value: f64, min: u8, max: u8) -> f64 {
    100.0 * (value - f64::from(min)) / f64::from(max.saturating_sub(min).max(1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_the_papers_five_items_on_one_to_five_after_each_block() {
        let questionnaire = Questionnaire::default();
        let ids: Vec<&str> = questionnaire.items.iter().map(|item| item.id.as_str()).collect();
        assert_eq!(ids, ["satisfied", "easy", "safe", "natural", "predictable"]);
        assert_eq!((questionnaire.scale, questionnaire.after), ([1, 5], RatingScope::Block));
        assert_eq!(questionnaire.validate(), Ok(()));
    }

    #[test]
    fn a_study_file_replaces_the_items_and_bad_ones_are_named() {
        let text = "after = \"trial\"\nscale = [0, 7]\n[[item]]\nid = \"calm\"\nwording = \"I felt calm.\"\n";
        let questionnaire: Questionnaire = toml::from_str(text).unwrap();
        assert_eq!((questionnaire.after, questionnaire.items.len()), (RatingScope::Trial, 1));
        let twice = Questionnaire { items: vec![questionnaire.items[0].clone(); 2], ..questionnaire.clone() };
        assert!(twice.validate().unwrap_err().to_string().contains("'calm': the id is used twice"));
        let reversed = Questionnaire { scale: [5, 1], ..questionnaire };
        assert_eq!(reversed.validate(), Err(QuestionnaireError::BadScale { min: 5, max: 1 }));
    }

    #[test]
    fn answers_off_the_scale_or_for_other_items_are_refused() {
        let questionnaire = Questionnaire::default();
        assert_eq!(questionnaire.answers(&[4, 5, 3, 4, 2]).unwrap()[4].item, "predictable");
        let off = questionnaire.answers(&[4, 5, 6, 4, 2]).unwrap_err();
        assert!(off.to_string().contains("'safe' is rated 6, off the scale 1..=5"), "{off}");
        assert!(matches!(questionnaire.answers(&[4]), Err(QuestionnaireError::WrongItems { .. })));
        let named: Vec<(String, u8)> =
            ["predictable", "easy", "safe", "natural", "satisfied"].iter().map(|id| (id.to_string(), 3)).collect();
        assert_eq!(questionnaire.values_by_id(&named), Ok(vec![3; 5]));
        let wrong = [("calm".to_string(), 3)];
        assert!(questionnaire.values_by_id(&wrong).unwrap_err().to_string().contains("calm"));
    }

    #[test]
    fn the_papers_zero_to_hundred_form_maps_the_scale_ends() {
        assert_eq!((to_percent(1.0, 1, 5), to_percent(3.0, 1, 5), to_percent(5.0, 1, 5)), (0.0, 50.0, 100.0));
    }
}
