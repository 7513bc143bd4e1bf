//! The held-out phrasing grammar: its own frames, verbs, intensity words and politeness forms,
//! none of which occurs in the training grammar (`language.rs`; a test checks it). The
//! `phrasing` split says every command with it (over training object names); the `novel` split
//! says about half of its commands with it (over novel object names).

use super::language::CommandClass;
use super::language::{Classes, Frame, Grammar, GrammarSpec, Intensity, Politeness, SlotWords, frame};

use Classes::{Closer as C, Directions as D, Further as F, Only};
use Politeness::{Full, Light, SuffixOnly};

/// Held-out verbs and verb phrases: none occurs in the training grammar.
pub const HELD_OUT_VERBS: &[&str] = &[
    "sidle",
    "edge",
    "inch",
    "creep",
    "scoot",
    "slide",
    "swerve",
    "cosy up to",
    "snuggle up to",
    "close in on",
    "crowd",
    "shadow",
    "shun",
    "dodge",
    "sidestep",
    "skirt around",
    "quit",
    "crowding",
    "shadowing",
    "shunning",
    "dodging",
    "sidestepping",
];

/// Held-out intensity words (a bit and much): none occurs in the training grammar.
pub const HELD_OUT_INTENSITY_WORDS: &[&str] = &[
    "somewhat",
    "a smidge",
    "a hair",
    "mildly",
    "way",
    "loads",
    "heaps",
    "considerably",
    "by a mile",
    "massively",
    "miles",
    "by miles",
];

/// Held-out direction words and politeness forms: none occurs in the training grammar.
pub const HELD_OUT_OTHER_WORDS: &[&str] = &[
    "leftward",
    "leftwards",
    "rightward",
    "rightwards",
    "ahead",
    "onward",
    "rearward",
    "rearwards",
    "rear",
    "kindly",
    "if you could",
    "cheers",
    "if you don't mind",
];

pub(super) const HCMP: SlotWords = &[
    (Intensity::ABit, "somewhat"),
    (Intensity::ABit, "a smidge"),
    (Intensity::ABit, "a hair"),
    (Intensity::Normal, ""),
    (Intensity::Much, "way"),
    (Intensity::Much, "loads"),
    (Intensity::Much, "heaps"),
    (Intensity::Much, "considerably"),
];

pub(super) const HTRAIL: SlotWords = &[
    (Intensity::ABit, "a smidge"),
    (Intensity::ABit, "mildly"),
    (Intensity::ABit, "somewhat"),
    (Intensity::Normal, ""),
    (Intensity::Much, "by a mile"),
    (Intensity::Much, "massively"),
    (Intensity::Much, "by miles"),
    (Intensity::Much, "loads"),
];

const HADV: SlotWords = &[
    (Intensity::ABit, "somewhat"),
    (Intensity::ABit, "a smidge"),
    (Intensity::ABit, "a hair"),
    (Intensity::Normal, ""),
    (Intensity::Much, "way"),
    (Intensity::Much, "miles"),
    (Intensity::Much, "loads"),
    (Intensity::Much, "heaps"),
];

const HELD_OUT_FRAMES: &[Frame] = &[
    frame(
        "heldout/closer/sidle",
        C,
        "(sidle|edge|inch|creep|scoot|slide) {hcmp} (closer to|nearer to|nearer) the {obj}",
        Full,
    ),
    frame("heldout/closer/cosy", C, "(cosy up to|snuggle up to|close in on|crowd|shadow) the {obj} {htrail}", Full),
    frame("heldout/closer/quit", C, "quit (shunning|dodging|sidestepping) the {obj}", Light),
    frame("heldout/closer/object-first", C, "the {obj}, (sidle|inch|creep) {hcmp} closer to it", SuffixOnly),
    frame(
        "heldout/further/sidle",
        F,
        "(sidle|edge|inch|creep|scoot|slide) {hcmp} (further|farther) away from the {obj}",
        Full,
    ),
    frame("heldout/further/shun", F, "(shun|dodge|sidestep|skirt around|swerve around) the {obj} {htrail}", Full),
    frame("heldout/further/quit", F, "quit (crowding|shadowing) the {obj}", Light),
    frame("heldout/further/dont-crowd", F, "(don't|do not) (crowd|shadow) the {obj}", Light),
    frame("heldout/further/object-first", F, "the {obj}, (shun|dodge|sidestep) it {htrail}", SuffixOnly),
    frame(
        "heldout/direction/scoot",
        D,
        "(scoot|slide|edge|inch|creep|swerve|sidle) {hadv} (to the|on over to the) {dir}",
        Full,
    ),
    frame(
        "heldout/direction/leftward",
        Only(CommandClass::Left),
        "(scoot|slide|edge|inch|creep|swerve) {hadv} (leftward|leftwards)",
        Full,
    ),
    frame(
        "heldout/direction/rightward",
        Only(CommandClass::Right),
        "(scoot|slide|edge|inch|creep|swerve) {hadv} (rightward|rightwards)",
        Full,
    ),
    frame(
        "heldout/direction/ahead",
        Only(CommandClass::Front),
        "(scoot|slide|edge|inch|creep) {hadv} (ahead|onward)",
        Full,
    ),
    frame(
        "heldout/direction/rearward",
        Only(CommandClass::Back),
        "(scoot|slide|edge|inch|creep) {hadv} (rearward|rearwards|to the rear|towards the rear)",
        Full,
    ),
];

static HELD_OUT_SPEC: GrammarSpec = GrammarSpec {
    frames: HELD_OUT_FRAMES,
    slots: &[("hcmp", HCMP), ("htrail", HTRAIL), ("hadv", HADV)],
    verb_prefixes: &[("if you could", false)],
    light_prefixes: &["kindly"],
    suffixes: &[", cheers", " cheers", ", if you don't mind"],
    held_out: true,
};

/// The held-out grammar, expanded once.
pub(super) fn held_out_grammar() -> &'static Grammar {
    static GRAMMAR: std::sync::OnceLock<Grammar> = std::sync::OnceLock::new();
    GRAMMAR.get_or_init(|| Grammar::build(&HELD_OUT_SPEC))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::language::training_grammar;

    #[test]
    fn no_held_out_verb_word_or_pattern_occurs_in_the_training_grammar() {
        let texts = training_grammar().word_sequences();
        for word in HELD_OUT_VERBS.iter().chain(HELD_OUT_INTENSITY_WORDS).chain(HELD_OUT_OTHER_WORDS) {
            let needle = format!(" {word} ");
            assert!(texts.iter().all(|t| !t.contains(&needle)), "{word:?} occurs in the training grammar");
        }
        let training: std::collections::HashSet<&str> =
            training_grammar().patterns.iter().map(|p| p.text.as_str()).collect();
        let held_out = held_out_grammar();
        for pattern in &held_out.patterns {
            assert!(!training.contains(pattern.text.as_str()), "{}", pattern.text);
            // Every held-out pattern says at least one held-out verb or word.
            let text = format!(" {} ", pattern.text.replace(',', ""));
            assert!(
                HELD_OUT_VERBS.iter().chain(HELD_OUT_OTHER_WORDS).any(|w| text.contains(&format!(" {w} "))),
                "{} says no held-out word",
                pattern.text
            );
        }
        for (_, words) in held_out.spec.slots {
            for (intensity, word) in words.iter() {
                assert!(
                    *intensity == Intensity::Normal || HELD_OUT_INTENSITY_WORDS.contains(word),
                    "{word:?} is not a listed held-out intensity word"
                );
            }
        }
    }
}
