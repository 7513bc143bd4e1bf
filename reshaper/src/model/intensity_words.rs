//! How much, read from a command's words: "a bit", "slightly", "a touch", "gently" ask for a
//! little; "much", "a lot", "loads", "way more", "by a wide margin", "hard" for much. The
//! intensity probe reads these from the sentence embedding and misses often on words it was not
//! fitted on ("a bit more than last time" read as much moved a path 17 cm and out of the robot's
//! reach); where the words say an intensity they decide it.
//!
//! "Far" and "way" count only before a comparative or a direction ("far more", "way higher", "far
//! to the left"), not in a degree of what is wrong ("too far right", "way too low").

use super::naming::{agreed, clauses, inside_a_name, naming_words};
use super::numbers::{SETTING_WORDS, continues_a_number, percent_at};
use crate::data::Intensity;

/// Phrases of a little, matched word for word.
const A_LITTLE: &[&[&str]] = &[
    &["a", "bit"],
    &["a", "little"],
    &["slightly"],
    &["a", "tad"],
    &["a", "touch"],
    &["a", "smidge"],
    &["a", "smidgen"],
    &["a", "hair"],
    &["marginally"],
    &["fractionally"],
    &["mildly"],
    &["a", "wee"],
    &["gently"],
    &["somewhat"],
    &["a", "notch"],
];

/// Phrases of much, matched word for word.
const MUCH: &[&[&str]] = &[
    &["much"],
    &["a", "lot"],
    &["lots"],
    &["loads"],
    &["a", "good", "deal"],
    &["a", "great", "deal"],
    &["plenty"],
    &["massively"],
    &["considerably"],
    &["significantly"],
    &["substantially"],
    &["heaps"],
    &["tons"],
    &["by", "a", "wide", "margin"],
    &["by", "miles"],
    &["by", "a", "mile"],
    &["hard"],
    &["sharply"],
];

/// Words of much only before a comparative or a direction ("far more", "way higher", "well to the
/// left").
const MUCH_BEFORE: &[&str] = &["far", "way", "well"];

/// Words that keep "far", "way" or "much" a degree of what is wrong ("too far right", "so much
/// distance").
const DEGREES: &[&str] = &["too", "so", "as", "how", "that"];

/// Words after [`MUCH_BEFORE`] that make it an intensity (not "way out on the left", which says
/// where the path is).
const MEASURED: &[&str] = &["more", "less", "to", "over", "clear", "away", "past", "left", "right"];

/// Percentage points of change under which a percentage is a little ("20 percent quicker", "at
/// 70 percent"), and from which it is much ("60 percent slower", "to 30 percent", "at 200
/// percent"); the intensities' speed factors are 0.75, 0.55 and 0.35 slower, 1.25, 1.5 and 2
/// faster.
const PERCENT_A_LITTLE_BELOW: f64 = 35.0;
const PERCENT_MUCH_FROM: f64 = 55.0;

/// The intensity of a percentage at `index`: a change by it ("20 percent quicker") or, after
/// "to" or "at", a setting of the speed ("drop to 30 percent" is a change by 70).
fn percent_intensity(words: &[&str], index: usize, previous: Option<&str>) -> Option<Intensity> {
    if continues_a_number(words, index) {
        return None;
    }
    let (percent, _) = percent_at(words, index)?;
    let change = if previous.is_some_and(|w| SETTING_WORDS.contains(&w)) { (percent - 100.0).abs() } else { percent };
    Some(if change < PERCENT_A_LITTLE_BELOW {
        Intensity::ABit
    } else if change < PERCENT_MUCH_FROM {
        Intensity::Normal
    } else {
        Intensity::Much
    })
}

/// Whether `word` is a comparative ("closer", "higher"; not "never" or "over").
fn comparative(word: &str) -> bool {
    word.len() > 4 && word.ends_with("er") && !["never", "over", "under", "rather", "whether", "either"].contains(&word)
}

/// The words this reader knows.
pub(super) fn vocabulary() -> impl Iterator<Item = &'static str> {
    A_LITTLE.iter().chain(MUCH).flat_map(|phrase| phrase.iter().copied()).chain(MUCH_BEFORE.iter().copied())
}

/// The intensity `command`'s words ask for; `None` when they say none, or both.
pub fn intensity_from_words(command: &str) -> Option<Intensity> {
    let naming = naming_words(command);
    let mut found = Vec::new();
    for clause in clauses(command) {
        let words: Vec<&str> = clause.iter().map(String::as_str).collect();
        found.extend((0..words.len()).filter_map(|index| intensity_at(&words, index, &naming)));
    }
    agreed(found)
}

/// The intensity the words of a clause say from `index`, if they say one there.
fn intensity_at(words: &[&str], index: usize, naming: &[String]) -> Option<Intensity> {
    let rest = &words[index..];
    let previous = index.checked_sub(1).map(|at| words[at]);
    // A degree ("so much distance", "too far right") or a word of an object's name ("the hard
    // disc") is no intensity.
    if previous.is_some_and(|w| DEGREES.contains(&w)) || inside_a_name(naming, previous, words[index]) {
        return None;
    }
    let much_before =
        MUCH_BEFORE.contains(&words[index]) && rest.get(1).is_some_and(|w| MEASURED.contains(w) || comparative(w));
    // "a little more", "a bit less": the amount is the little.
    if let Some(intensity) = percent_intensity(words, index, previous) {
        Some(intensity)
    } else if A_LITTLE.iter().any(|phrase| rest.starts_with(phrase)) {
        Some(Intensity::ABit)
    } else if much_before || MUCH.iter().any(|phrase| rest.starts_with(phrase)) {
        Some(Intensity::Much)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_of_a_little_and_of_much_say_their_intensity() {
        for (command, intensity) in [
            ("veer left a bit more than last time", Intensity::ABit),
            ("get just a touch closer to the cup", Intensity::ABit),
            ("bear gently left", Intensity::ABit),
            ("stay a lot further from the vase", Intensity::Much),
            ("way higher over the bottle", Intensity::Much),
            ("far more to the left", Intensity::Much),
            ("give the vase room by a wide margin", Intensity::Much),
            ("veer hard right", Intensity::Much),
            ("20 percent quicker past the cup", Intensity::ABit),
            ("take it at 70 percent", Intensity::ABit),
            ("40 percent slower near the vase", Intensity::Normal),
            ("drop to sixty percent", Intensity::Normal),
            ("cut to twenty five percent near the syrup", Intensity::Much),
            ("run at 200%", Intensity::Much),
        ] {
            assert_eq!(intensity_from_words(command), Some(intensity), "{command}");
        }
    }

    #[test]
    fn degrees_of_what_is_wrong_and_plain_commands_say_none() {
        for command in
            ["it's too far over to the right", "way too low", "don't drift so far right", "don't keep so much room"]
        {
            assert_eq!(intensity_from_words(command), None, "{command}");
        }
        assert_eq!(intensity_from_words("pass wider around the hard disc"), None);
        assert_eq!(intensity_from_words("move closer to the cup"), None);
    }
}
