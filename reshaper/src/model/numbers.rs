//! Numbers and percentages in a command's words ("30", "sixty", "twenty five", "a hundred and
//! fifty", "30 percent", "70 per cent"; [`super::naming::clauses`] makes "30%" "30 percent").

/// Number words below twenty, by value.
const UNITS: &[&str] = &[
    "zero",
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "eleven",
    "twelve",
    "thirteen",
    "fourteen",
    "fifteen",
    "sixteen",
    "seventeen",
    "eighteen",
    "nineteen",
];

/// Number words of the tens from twenty, by value.
const TENS: &[&str] = &["twenty", "thirty", "forty", "fifty", "sixty", "seventy", "eighty", "ninety"];

/// Words before a percentage that make it a setting of the speed ("drop to 30 percent", "run at
/// 200 percent") rather than a change by it ("20 percent quicker").
pub(crate) const SETTING_WORDS: &[&str] = &["to", "at"];

/// Words of amounts: units and percentages ("6 cm", "30 percent").
const AMOUNT_WORDS: &[&str] = &[
    "percent",
    "per",
    "cent",
    "cm",
    "mm",
    "centimetres",
    "centimeters",
    "millimetres",
    "millimeters",
    "metres",
    "meters",
    "inch",
    "inches",
    "hundred",
    "times",
];

/// The number words and the words of amounts, for the command vocabulary.
pub(super) fn vocabulary() -> impl Iterator<Item = &'static str> {
    [UNITS, TENS, AMOUNT_WORDS].into_iter().flatten().copied()
}

/// A number under a hundred at `index` in words ("seven", "sixty", "twenty five"), with the index
/// after it.
fn below_a_hundred(words: &[&str], index: usize) -> Option<(f64, usize)> {
    let word = *words.get(index)?;
    if let Some(unit) = UNITS.iter().position(|w| *w == word) {
        return Some((unit as f64, index + 1));
    }
    let tens = TENS.iter().position(|w| *w == word)?;
    let value = 20.0 + 10.0 * tens as f64;
    match words.get(index + 1).and_then(|next| UNITS[1..10].iter().position(|w| w == next)) {
        Some(unit) => Some((value + 1.0 + unit as f64, index + 2)),
        None => Some((value, index + 1)),
    }
}

/// The number at `index` of `words`, in digits ("30") or words ("sixty", "twenty five", "a
/// hundred and fifty", "two hundred"), with the index of the word after it.
pub(crate) fn number_at(words: &[&str], index: usize) -> Option<(f64, usize)> {
    let word = *words.get(index)?;
    if !word.is_empty() && word.chars().all(|c| c.is_ascii_digit()) {
        return Some((word.parse().ok()?, index + 1));
    }
    let (hundreds, after) = match (word, words.get(index + 1)) {
        ("a", Some(&"hundred")) => (1.0, index + 2),
        _ => match below_a_hundred(words, index) {
            Some((value, next)) if words.get(next) == Some(&"hundred") => (value, next + 1),
            other => return other,
        },
    };
    let rest = if words.get(after) == Some(&"and") { after + 1 } else { after };
    match below_a_hundred(words, rest) {
        Some((value, next)) => Some((100.0 * hundreds + value, next)),
        None => Some((100.0 * hundreds, after)),
    }
}

/// Whether the number at `index` of `words` continues one before it ("five" in "twenty five",
/// "fifty" in "a hundred and fifty").
pub(crate) fn continues_a_number(words: &[&str], index: usize) -> bool {
    let is_number = |word: &str| {
        word.chars().all(|c| c.is_ascii_digit()) || UNITS.contains(&word) || TENS.contains(&word) || word == "hundred"
    };
    match index.checked_sub(1).map(|at| words[at]) {
        Some("and") => index >= 2 && words[index - 2] == "hundred",
        Some(previous) => is_number(previous),
        None => false,
    }
}

/// The percentage at `index` of `words` ("30 percent", "seventy per cent"), with the index of
/// the word after it.
pub(crate) fn percent_at(words: &[&str], index: usize) -> Option<(f64, usize)> {
    let (value, next) = number_at(words, index)?;
    match (words.get(next), words.get(next + 1)) {
        (Some(&("percent" | "pc")), _) => Some((value, next + 1)),
        (Some(&"per"), Some(&"cent")) => Some((value, next + 2)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn percent(text: &str) -> Option<f64> {
        let words: Vec<&str> = text.split(' ').collect();
        percent_at(&words, 0).map(|(value, next)| {
            assert_eq!(next, words.len(), "{text}");
            value
        })
    }

    #[test]
    fn percentages_read_in_digits_and_in_words() {
        for (text, value) in [
            ("30 percent", 30.0),
            ("sixty percent", 60.0),
            ("twenty five percent", 25.0),
            ("seventy per cent", 70.0),
            ("a hundred and fifty percent", 150.0),
            ("two hundred percent", 200.0),
            ("one hundred twenty percent", 120.0),
            ("nine pc", 9.0),
        ] {
            assert_eq!(percent(text), Some(value), "{text}");
        }
        for text in ["thirty", "percent", "a percent", "hundreds percent"] {
            assert_eq!(percent(text), None, "{text}");
        }
        let words = ["to", "a", "hundred", "and", "fifty", "percent"];
        assert!(continues_a_number(&words, 4) && continues_a_number(&words, 3) && !continues_a_number(&words, 1));
    }
}
