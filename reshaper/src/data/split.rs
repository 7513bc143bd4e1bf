//! Map-level splits: which split a scene belongs to, and the shares of the held-out ones.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::DataError;

/// A map-level split.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    /// Training.
    Train,
    /// Validation (training vocabulary, unseen scenes).
    Validation,
    /// Test (training vocabulary, unseen scenes).
    Test,
    /// Test with unseen scenes, object names and some phrasings.
    Novel,
    /// Test with unseen scenes and training object names, every command phrased by the held-out
    /// grammar.
    Phrasing,
}

impl Split {
    /// Every split, in file order.
    pub const ALL: [Split; 5] = [Split::Train, Split::Validation, Split::Test, Split::Novel, Split::Phrasing];

    /// The lower-case name, also the file stem ("validation").
    pub fn name(self) -> &'static str {
        match self {
            Split::Train => "train",
            Split::Validation => "validation",
            Split::Test => "test",
            Split::Novel => "novel",
            Split::Phrasing => "phrasing",
        }
    }
}

impl fmt::Display for Split {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl std::str::FromStr for Split {
    type Err = DataError;

    fn from_str(text: &str) -> Result<Split, DataError> {
        Split::ALL.into_iter().find(|s| s.name() == text).ok_or_else(|| DataError::UnknownSplit(text.to_string()))
    }
}

/// The fractions of scenes in the held-out splits; the rest is training.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SplitFractions {
    /// Validation share.
    pub validation: f64,
    /// Test share.
    pub test: f64,
    /// Novel share.
    pub novel: f64,
    /// Phrasing share (absent in manifests written before the split existed).
    #[serde(default)]
    pub phrasing: f64,
}

impl Default for SplitFractions {
    fn default() -> Self {
        SplitFractions { validation: 0.1, test: 0.1, novel: 0.1, phrasing: 0.1 }
    }
}

impl SplitFractions {
    /// Checks that each share is in [0, 1) and that training keeps a share.
    pub fn validate(&self) -> Result<(), DataError> {
        for (name, value) in [
            ("splits.validation", self.validation),
            ("splits.test", self.test),
            ("splits.novel", self.novel),
            ("splits.phrasing", self.phrasing),
        ] {
            if !(0.0..1.0).contains(&value) {
                return Err(DataError::BadParameter { name, value, expected: "0 <= share < 1" });
            }
        }
        let held_out = self.validation + self.test + self.novel + self.phrasing;
        if held_out >= 1.0 {
            return Err(DataError::BadParameter {
                name: "splits (validation + test + novel + phrasing)",
                value: held_out,
                expected: "below 1",
            });
        }
        Ok(())
    }

    /// The split of scene `index`: the golden-ratio sequence `frac((index + 1) φ⁻¹)` falls into
    /// [train | validation | test | novel | phrasing] intervals, so every prefix of scenes is
    /// split close to the fractions.
    pub fn split_of(&self, index: usize) -> Split {
        let position = ((index as f64 + 1.0) * 0.618_033_988_749_894_9).fract();
        let train = 1.0 - self.validation - self.test - self.novel - self.phrasing;
        if position < train {
            Split::Train
        } else if position < train + self.validation {
            Split::Validation
        } else if position < train + self.validation + self.test {
            Split::Test
        } else if position < train + self.validation + self.test + self.novel {
            Split::Novel
        } else {
            Split::Phrasing
        }
    }
}
