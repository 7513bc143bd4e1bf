//! Closeness said the other way round: "not so close to the flask", "don't get too near the
//! lamp", "too close to the cup" ask for further; "not so far from the bowl", "too far from the
//! vase" ask for closer. The sentence embedding barely separates these from the plain forms, so
//! the intent probe often reads the plain class; the words correct it.
//!
//! Only a closeness word right after "so", "too", "that" or "as" counts, with a negation before
//! it in its clause or "too" itself: a politeness form such as "if you don't mind" says nothing.

use super::naming::clauses;
use crate::data::CommandClass;

/// Words of being near, and of being far.
const NEAR: &[&str] = &["close", "closer", "near", "nearer", "tight"];
const FAR: &[&str] = &["far", "farther", "further", "distant"];

/// Words that make the closeness word a degree ("so close", "too near").
const DEGREES: &[&str] = &["so", "too", "that", "as"];

/// Words that negate a closeness in their clause.
const NEGATIONS: &[&str] = &["not", "no", "never", "don't", "dont", "stop"];

/// The distance class `command`'s words ask for when they say a closeness the other way round
/// ("not so close" → further); `None` when they do not.
pub fn distance_class_from_words(command: &str) -> Option<CommandClass> {
    for clause in clauses(command) {
        let words: Vec<&str> = clause.iter().map(String::as_str).collect();
        for (index, pair) in words.windows(2).enumerate() {
            let (degree, closeness) = (pair[0], pair[1]);
            if !DEGREES.contains(&degree) {
                continue;
            }
            let negated = words[..index].iter().any(|w| NEGATIONS.contains(w) || w.ends_with("n't"));
            if !(negated || degree == "too") {
                continue;
            }
            if NEAR.contains(&closeness) {
                return Some(CommandClass::Further);
            }
            if FAR.contains(&closeness) {
                return Some(CommandClass::Closer);
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closeness_the_other_way_round_reads_the_other_class() {
        for (command, class) in [
            ("don't pass so close to the flask", CommandClass::Further),
            ("don't get so close to the multimeter", CommandClass::Further),
            ("not that close to the disc brake, please", CommandClass::Further),
            ("you're too near the lamp", CommandClass::Further),
            ("do not stay so far from the bowl", CommandClass::Closer),
            ("too far from the vase, come back", CommandClass::Closer),
        ] {
            assert_eq!(distance_class_from_words(command), Some(class), "{command}");
        }
    }

    #[test]
    fn plain_and_polite_forms_say_nothing() {
        for command in [
            "get a bit closer to the kettle",
            "stay so close to the cup, if you don't mind",
            "if you don't mind, move closer to the cup",
            "keep as far as you can from the vase",
            "move further away from the glass",
        ] {
            assert_eq!(distance_class_from_words(command), None, "{command}");
        }
    }
}
