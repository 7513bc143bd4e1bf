//! The height or speed change a command's words ask for, read from an operator's everyday
//! vocabulary rather than the training grammars: cue words per class ("hoist", "dip",
//! "dawdle", "hurry"), cue pairs ("slow down", "speed up", "cut the speed"), and a negation or
//! "too" before a cue in its clause turning it around ("don't rush" → slower, "way too low" →
//! higher).
//!
//! It only ever adds a reading the motion probe missed: a command whose words also say a planar
//! direction or distance ("left", "closer", "away from") is left to the probes, and so is one
//! whose cues disagree.

use super::naming::{clauses, object_phrases};
use crate::data::CommandClass;

/// Words asking for a higher path.
const HIGHER: &[&str] = &[
    "higher",
    "high",
    "raise",
    "raised",
    "lift",
    "lifted",
    "elevate",
    "elevated",
    "elevation",
    "climb",
    "rise",
    "ascend",
    "heighten",
    "taller",
    "altitude",
    "headroom",
    "hover",
    "upward",
    "upwards",
    "loft",
    "soar",
    "hoist",
    "up",
];

/// Words asking for a lower path.
const LOWER: &[&str] =
    &["lower", "low", "drop", "descend", "sink", "dip", "duck", "down", "downward", "downwards", "beneath"];

/// Words asking for a slower motion.
const SLOWER: &[&str] = &[
    "slow",
    "slower",
    "slowly",
    "crawl",
    "creep",
    "decelerate",
    "leisurely",
    "unhurried",
    "gently",
    "gentle",
    "carefully",
    "careful",
    "cautious",
    "cautiously",
    "calmly",
    "dawdle",
    "sluggish",
    "brake",
    "easy",
    "softly",
    "delicately",
    "steady",
    "steadily",
    "dawdling",
    "crawling",
    "creeping",
    "slowing",
    "gingerly",
];

/// Words asking for a faster motion.
const FASTER: &[&str] = &[
    "fast",
    "faster",
    "quick",
    "quicker",
    "quickly",
    "quicken",
    "hurry",
    "rush",
    "accelerate",
    "rapid",
    "rapidly",
    "swift",
    "swiftly",
    "brisk",
    "briskly",
    "zip",
    "zoom",
    "race",
    "hasten",
    "haste",
    "speedy",
    "snappy",
    "snappier",
    "nippy",
    "pronto",
    "whip",
    "rushing",
    "hurrying",
    "racing",
    "zipping",
    "zooming",
    "speeding",
];

/// Pairs that say one class together, whatever their words say alone.
const PAIRS: &[(&str, &str, CommandClass)] = &[
    ("slow", "down", CommandClass::Slower),
    ("slow", "it", CommandClass::Slower),
    ("speed", "up", CommandClass::Faster),
    ("speed", "it", CommandClass::Faster),
    ("pick", "up", CommandClass::Faster),
    ("step", "on", CommandClass::Faster),
    ("hurry", "up", CommandClass::Faster),
    ("calm", "down", CommandClass::Slower),
    ("cut", "speed", CommandClass::Slower),
    ("reduce", "speed", CommandClass::Slower),
    ("decrease", "speed", CommandClass::Slower),
    ("lower", "speed", CommandClass::Slower),
    ("increase", "speed", CommandClass::Faster),
    ("raise", "speed", CommandClass::Faster),
    ("less", "speed", CommandClass::Slower),
    ("more", "speed", CommandClass::Faster),
    ("full", "speed", CommandClass::Faster),
    ("half", "speed", CommandClass::Slower),
    ("throttle", "back", CommandClass::Slower),
    ("throttle", "down", CommandClass::Slower),
    ("throttle", "up", CommandClass::Faster),
    ("dial", "speed", CommandClass::Slower),
];

/// Words that turn the next cue of their clause around.
const NEGATIONS: &[&str] = &["not", "no", "never", "don't", "dont", "stop", "without", "too", "less"];

/// Words of a planar direction or distance command.
const PLANAR: &[&str] = &[
    "leftward",
    "leftwards",
    "rightward",
    "rightwards",
    "forward",
    "forwards",
    "backward",
    "backwards",
    "rearward",
    "rearwards",
    "rear",
    "ahead",
    "onward",
    "onwards",
    "left",
    "right",
    "front",
    "back",
    "closer",
    "nearer",
    "further",
    "farther",
    "away",
    "toward",
    "towards",
    "distance",
    "clear",
    "avoid",
    "berth",
    "wider",
    "tighter",
    "approach",
    "aside",
];

/// Words after "up" or "down" that make it a move towards an object ("snuggle up to", "pull up
/// next to").
const TOWARD_AN_OBJECT: &[&str] =
    &["to", "close", "closer", "next", "against", "beside", "alongside", "near", "by", "with", "nearer"];

/// Particles that complete a pair ("slow it down").
const PARTICLES: &[&str] = &["up", "down", "off", "back"];

/// The table and its like: distance to them is height ("closer to the table" is lower).
const TABLE: &[&str] =
    &["table", "tabletop", "bench", "benchtop", "counter", "countertop", "worktop", "surface", "floor", "ground"];

/// Parts of the table that make a distance planar again ("further from the table's edge").
const TABLE_PARTS: &[&str] =
    &["edge", "edges", "side", "sides", "corner", "corners", "end", "centre", "center", "middle"];

/// Distance words, read as height near the table.
const TOWARD_THE_TABLE: &[&str] = &["closer", "nearer", "hug", "hugging"];
const FROM_THE_TABLE: &[&str] = &["further", "farther", "away", "off"];

/// Whether the table is what the words before `rest` are about: the first of `rest` that is
/// not an article, a preposition or a particle is a [`TABLE`] word ending its noun phrase
/// ("closer to the table", "further up off the counter"; not "closer to the cup on the table"
/// or "hug the ground beetle").
fn table_follows(rest: &[&str]) -> bool {
    const SKIPPED: &[&str] = &["to", "from", "the", "a", "up", "down", "off", "of", "my", "your", "so", "much"];
    const AFTER_A_NOUN: &[&str] = &[
        "so",
        "much",
        "please",
        "thanks",
        "and",
        "or",
        "but",
        "when",
        "while",
        "as",
        "at",
        "in",
        "on",
        "by",
        "all",
        "everywhere",
        "more",
        "less",
        "than",
        "for",
        "with",
        "now",
        "then",
        "a",
        "the",
        "top",
        "surface",
        "there",
    ];
    let Some(at) = rest.iter().position(|w| !SKIPPED.contains(w)) else { return false };
    TABLE.contains(&rest[at]) && rest.get(at + 1).is_none_or(|next| AFTER_A_NOUN.contains(next))
}

/// Distance words that say no planar direction of their own when a height cue shares their
/// clause ("get down closer to the cup").
const DISTANCE: &[&str] = &["closer", "nearer"];

/// Articles and fillers skipped between the words of a pair ("cut the speed", "pick up the pace").
const FILLERS: &[&str] = &["the", "a", "your", "my", "its", "our", "this", "that", "pace"];

/// The class `word` asks for alone.
fn cue(word: &str) -> Option<CommandClass> {
    [(HIGHER, CommandClass::Higher), (LOWER, CommandClass::Lower), (SLOWER, CommandClass::Slower)]
        .into_iter()
        .chain([(FASTER, CommandClass::Faster)])
        .find(|(words, _)| words.contains(&word))
        .map(|(_, class)| class)
}

/// The class that undoes `class`.
fn opposite(class: CommandClass) -> CommandClass {
    match class {
        CommandClass::Higher => CommandClass::Lower,
        CommandClass::Lower => CommandClass::Higher,
        CommandClass::Slower => CommandClass::Faster,
        CommandClass::Faster => CommandClass::Slower,
        planar => planar,
    }
}

/// The height or speed class `command`'s words ask for; `None` when they ask for none, for
/// more than one, or also say a planar direction or distance (outside a pair: "throttle back").
pub fn motion_class_from_words(command: &str) -> Option<CommandClass> {
    let mut found: Option<CommandClass> = None;
    // Words of an object phrase name the object ("the race car", "the disc brake", "the
    // drop"), except an adverb after the name ("past the iron quickly").
    let phrases = object_phrases(command);
    let phrase_words: Vec<&str> =
        phrases.iter().flatten().map(String::as_str).filter(|word| !word.ends_with("ly")).collect();
    for clause in clauses(command) {
        let words: Vec<&str> = clause.iter().map(String::as_str).collect();
        let table_parts = words.iter().any(|w| TABLE_PARTS.contains(w));
        let has_height_cue = words
            .iter()
            .any(|w| !PARTICLES.contains(w) && matches!(cue(w), Some(CommandClass::Higher | CommandClass::Lower)));
        let mut negated = false;
        let mut index = 0;
        while index < words.len() {
            let word = words[index];
            if NEGATIONS.contains(&word) || word.ends_with("n't") {
                negated = true;
                index += 1;
                continue;
            }
            let table_cue = if table_parts || !table_follows(&words[index + 1..]) {
                None
            } else if TOWARD_THE_TABLE.contains(&word) {
                Some(CommandClass::Lower)
            } else if FROM_THE_TABLE.contains(&word) {
                Some(CommandClass::Higher)
            } else {
                None
            };
            let ignored = table_cue.is_some() || (has_height_cue && DISTANCE.contains(&word));
            if PLANAR.contains(&word) && !ignored {
                return None;
            }
            let next = words[index + 1..].iter().position(|w| !FILLERS.contains(w)).map(|at| index + 1 + at);
            let pair =
                next.and_then(|at| PAIRS.iter().find(|(first, second, _)| *first == word && *second == words[at]));
            let class = match (pair, next) {
                (Some(&(_, _, class)), Some(at)) => {
                    // "speed it up", "dial the speed back": the particle belongs to the pair.
                    index = if words.get(at + 1).is_some_and(|w| PARTICLES.contains(w)) { at + 1 } else { at };
                    Some(class)
                }
                _ if phrase_words.contains(&word) => None,
                _ if PARTICLES.contains(&word)
                    && words.get(index + 1).is_some_and(|w| TOWARD_AN_OBJECT.contains(w)) =>
                {
                    None
                }
                _ => table_cue.or_else(|| cue(word)),
            };
            if let Some(class) = class {
                let class = if negated { opposite(class) } else { class };
                negated = false;
                if found.is_some_and(|seen| seen != class) {
                    return None;
                }
                found = Some(class);
            }
            index += 1;
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn everyday_words_say_their_height_or_speed() {
        for (command, class) in [
            ("hoist it a bit over the kettle", CommandClass::Higher),
            ("way too low, please", CommandClass::Higher),
            ("don't go so low over the bowl", CommandClass::Higher),
            ("dip a little near the cup", CommandClass::Lower),
            ("take it down a notch", CommandClass::Lower),
            ("slow down near the glasses", CommandClass::Slower),
            ("no need to hurry", CommandClass::Slower),
            ("don't rush past the vase", CommandClass::Slower),
            ("cut the speed a bit", CommandClass::Slower),
            ("speed it up", CommandClass::Faster),
            ("pick up the pace", CommandClass::Faster),
            ("hurry up a little", CommandClass::Faster),
            ("not so slowly, thanks", CommandClass::Faster),
            ("throttle back around the drill", CommandClass::Slower),
            ("dial the speed back a touch", CommandClass::Slower),
            ("don't rush", CommandClass::Slower),
            ("careful and slow around the scope please", CommandClass::Slower),
            ("don't hug the table so much", CommandClass::Higher),
            ("bring the arm closer to the table", CommandClass::Lower),
            ("dip closer to the multimeter please", CommandClass::Lower),
            ("get past the soldering iron quickly please", CommandClass::Faster),
        ] {
            assert_eq!(motion_class_from_words(command), Some(class), "{command}");
        }
    }

    #[test]
    fn planar_words_mixed_cues_and_plain_commands_say_nothing() {
        for command in [
            "gently move to the left",
            "stay further away from the kettle",
            "go higher and slower",
            "move closer to the lamp",
            "keep the path where it is",
            "stay further from the edge of the table",
            "move closer to the cup on the table",
            "snuggle up to the stove",
            "creep leftward a little",
            "stop avoiding the race car",
            "go near the fly swatter",
            "hug the ground beetle please",
            "not that close to the disc brake, please",
            "keep slightly nearer to the drop",
        ] {
            assert_eq!(motion_class_from_words(command), None, "{command}");
        }
    }
}
