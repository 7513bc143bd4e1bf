//! The height and speed grammars: commands that change how high or how fast the robot moves
//! ("go a bit higher over the bottle", "slow down near the glasses", "speed up"), each with or
//! without an object.
//!
//! They fit the intent probe's height and speed classes and the target gate's names-an-object
//! probe beside the probe grammar (text only), and say the commands of the dataset's height and
//! speed samples (training grammar in the training splits, held-out in the phrasing split). The training grammar's words come from the planar training
//! grammar's slots and politeness forms; the held-out one has its own verbs and nouns
//! ([`HELD_OUT_MOTION_WORDS`]) with the planar held-out grammar's intensity words and politeness
//! forms, and none of its verbs occurs in any grammar the probes are fitted on (a test checks it).

use super::heldout_phrasing::{HCMP, HTRAIL};
use super::language::{
    CMP, Classes, CommandClass, Frame, Grammar, GrammarSpec, Intensity, LESS, MORE, Phrase, Phrasing, Politeness,
    TRAIL, frame,
};
use super::probe_phrasing::{LabelledCommand, labelled_commands};

use Politeness::{Full, Light, SuffixOnly};

const UP: Classes = Classes::Only(CommandClass::Higher);
const DOWN: Classes = Classes::Only(CommandClass::Lower);
const SLOW: Classes = Classes::Only(CommandClass::Slower);
const FAST: Classes = Classes::Only(CommandClass::Faster);

const MOTION_TRAINING_FRAMES: &[Frame] = &[
    // Higher.
    frame("higher/over", UP, "(go|move|pass|stay|travel) {cmp} higher (over|above) the {obj}", Full),
    frame("higher/plain", UP, "(go|move|stay|travel) {cmp} higher", Full),
    frame("higher/keep-over", UP, "keep the (path|arm|tool) {cmp} higher (over|above) the {obj}", Full),
    frame("higher/lift-over", UP, "(lift|raise) the (path|arm|tool) {trail} (over|above) the {obj}", Full),
    frame("higher/lift", UP, "(lift|raise) the (path|arm|tool|whole path) {trail}", Full),
    frame("higher/headroom", UP, "(leave|give) {more} (headroom|height|space) (above|over) the {obj}", Full),
    frame("higher/not-low-over", UP, "(don't|do not) (go|fly|pass) so low (over|above) the {obj}", Light),
    frame("higher/not-low", UP, "(don't|do not) (go|stay) so low", Light),
    frame("higher/bare", UP, "not so low (over|above) the {obj}", SuffixOnly),
    // Lower.
    frame("lower/over", DOWN, "(go|move|pass|stay|travel) {cmp} lower (over|above) the {obj}", Full),
    frame("lower/plain", DOWN, "(go|move|stay|travel) {cmp} lower", Full),
    frame("lower/keep-over", DOWN, "keep the (path|arm|tool) {cmp} lower (over|above) the {obj}", Full),
    frame("lower/drop-over", DOWN, "(lower|drop) the (path|arm|tool) {trail} (over|above) the {obj}", Full),
    frame("lower/drop", DOWN, "(lower|drop) the (path|arm|tool|whole path) {trail}", Full),
    frame("lower/headroom", DOWN, "(leave|give) {less} (headroom|height|space) (above|over) the {obj}", Full),
    frame("lower/not-high-over", DOWN, "(don't|do not) (go|fly|pass) so high (over|above) the {obj}", Light),
    frame("lower/not-high", DOWN, "(don't|do not) (go|stay) so high", Light),
    frame("lower/bare", DOWN, "not so high (over|above) the {obj}", SuffixOnly),
    // Slower.
    frame("slower/near", SLOW, "(go|move|pass|travel) {cmp} slower (near|around|past|by) the {obj}", Full),
    frame("slower/plain", SLOW, "(go|move|travel) {cmp} slower", Full),
    frame("slower/slow-down-near", SLOW, "slow down {trail} (near|around|past) the {obj}", Full),
    frame("slower/slow-down", SLOW, "slow (down|it down) {trail}", Full),
    frame("slower/speed-near", SLOW, "(reduce|lower|cut) the speed {trail} (near|around|past) the {obj}", Full),
    frame("slower/speed", SLOW, "(reduce|lower|cut) the speed {trail}", Full),
    frame("slower/slowly-near", SLOW, "(go|move) {cmp} more (slowly|carefully) (near|around|past) the {obj}", Full),
    frame("slower/slowly", SLOW, "(go|move) {cmp} more slowly", Full),
    frame("slower/not-fast-near", SLOW, "(don't|do not) (go|move) so fast (near|around|past) the {obj}", Light),
    frame("slower/not-fast", SLOW, "(don't|do not) (go|move) so fast", Light),
    frame("slower/bare", SLOW, "not so fast (near|around) the {obj}", SuffixOnly),
    // Faster.
    frame("faster/near", FAST, "(go|move|pass|travel) {cmp} faster (near|around|past|by) the {obj}", Full),
    frame("faster/plain", FAST, "(go|move|travel) {cmp} faster", Full),
    frame("faster/speed-up-near", FAST, "speed up {trail} (near|around|past) the {obj}", Full),
    frame("faster/speed-up", FAST, "speed (up|it up) {trail}", Full),
    frame("faster/speed-near", FAST, "(increase|raise) the speed {trail} (near|around|past) the {obj}", Full),
    frame("faster/speed", FAST, "(increase|raise) the speed {trail}", Full),
    frame("faster/quickly-near", FAST, "(go|move) {cmp} more quickly (near|around|past) the {obj}", Full),
    frame("faster/quickly", FAST, "(go|move) {cmp} more quickly", Full),
    frame("faster/not-slow-near", FAST, "(don't|do not) (go|move) so slowly (near|around|past) the {obj}", Light),
    frame("faster/not-slow", FAST, "(don't|do not) (go|move) so slowly", Light),
    frame("faster/bare", FAST, "not so slow (near|around) the {obj}", SuffixOnly),
];

static MOTION_TRAINING_SPEC: GrammarSpec = GrammarSpec {
    frames: MOTION_TRAINING_FRAMES,
    slots: &[("cmp", CMP), ("more", MORE), ("less", LESS), ("trail", TRAIL)],
    verb_prefixes: &[("could you", false), ("can you", false), ("could you please", false), ("would you mind", true)],
    light_prefixes: &["please"],
    suffixes: &[", please", " please", ", thanks", " thanks", ", thank you"],
    held_out: false,
};

/// The held-out height and speed grammar's own verbs and nouns: none occurs in the training
/// grammars or the probe grammar.
pub const HELD_OUT_MOTION_WORDS: &[&str] = &[
    "climb",
    "soar",
    "hover",
    "elevate",
    "hoist",
    "altitude",
    "descend",
    "dip",
    "sink",
    "decelerate",
    "ease off",
    "proceed",
    "cruise",
    "leisurely",
    "accelerate",
    "hurry",
    "hasten",
    "pace",
    "briskly",
    "gripper",
];

const MOTION_HELD_OUT_FRAMES: &[Frame] = &[
    frame("heldout/higher/climb-over", UP, "(climb|soar|hover) {hcmp} higher (over|above) the {obj}", Full),
    frame("heldout/higher/elevate", UP, "(elevate|hoist) the (gripper|whole arm) {htrail}", Full),
    frame(
        "heldout/higher/elevate-over",
        UP,
        "(elevate|hoist) the (gripper|whole arm) {htrail} (over|above) the {obj}",
        Full,
    ),
    frame("heldout/higher/altitude", UP, "(gain|add) altitude {htrail} (over|above) the {obj}", Full),
    frame("heldout/lower/descend", DOWN, "(descend|dip|sink) {htrail}", Full),
    frame("heldout/lower/descend-over", DOWN, "(descend|dip|sink) {htrail} (over|above) the {obj}", Full),
    frame("heldout/lower/hover-over", DOWN, "(hover|cruise) {hcmp} lower (over|above) the {obj}", Full),
    frame("heldout/lower/altitude", DOWN, "(shed|lose) altitude {htrail} (over|above) the {obj}", Full),
    frame("heldout/slower/decelerate", SLOW, "(decelerate|ease off) {htrail}", Full),
    frame("heldout/slower/decelerate-near", SLOW, "(decelerate|ease off) {htrail} (near|around|past) the {obj}", Full),
    frame("heldout/slower/cruise", SLOW, "(cruise|proceed) {hcmp} slower", Full),
    frame(
        "heldout/slower/leisurely-near",
        SLOW,
        "(proceed|cruise) {hcmp} more leisurely (near|around) the {obj}",
        Full,
    ),
    frame("heldout/faster/accelerate", FAST, "(accelerate|hurry|hasten) {htrail}", Full),
    frame(
        "heldout/faster/accelerate-near",
        FAST,
        "(accelerate|hurry|hasten) {htrail} (near|around|past) the {obj}",
        Full,
    ),
    frame("heldout/faster/pace", FAST, "(pick up|up) the pace {htrail}", Full),
    frame("heldout/faster/briskly-near", FAST, "(proceed|cruise) {hcmp} more briskly (near|past) the {obj}", Full),
];

static MOTION_HELD_OUT_SPEC: GrammarSpec = GrammarSpec {
    frames: MOTION_HELD_OUT_FRAMES,
    slots: &[("hcmp", HCMP), ("htrail", HTRAIL)],
    verb_prefixes: &[("if you could", false)],
    light_prefixes: &["kindly"],
    suffixes: &[", cheers", " cheers", ", if you don't mind"],
    held_out: true,
};

/// The height and speed training grammar, expanded once.
pub(super) fn motion_training_grammar() -> &'static Grammar {
    static GRAMMAR: std::sync::OnceLock<Grammar> = std::sync::OnceLock::new();
    GRAMMAR.get_or_init(|| Grammar::build(&MOTION_TRAINING_SPEC))
}

/// The held-out height and speed grammar, expanded once.
fn motion_held_out_grammar() -> &'static Grammar {
    static GRAMMAR: std::sync::OnceLock<Grammar> = std::sync::OnceLock::new();
    GRAMMAR.get_or_init(|| Grammar::build(&MOTION_HELD_OUT_SPEC))
}

/// `count` height and speed commands from the training or the held-out grammar: classes and
/// intensities drawn uniformly, objects from the training object names. The same seed gives the
/// same list.
pub fn motion_commands(seed: u64, count: usize, phrasing: Phrasing) -> Vec<LabelledCommand> {
    let grammar = match phrasing {
        Phrasing::Training => motion_training_grammar(),
        Phrasing::HeldOut => motion_held_out_grammar(),
    };
    labelled_commands(grammar, &CommandClass::MOTION, seed, count)
}

/// A height or speed sentence from the training or the held-out grammar about `object`, with
/// whether its pattern names the object (otherwise it is about the whole path).
pub(super) fn motion_phrase(
    rng: &mut impl rand::Rng,
    phrasing: Phrasing,
    class: CommandClass,
    intensity: Intensity,
    object: &str,
) -> (Phrase, bool) {
    let grammar = match phrasing {
        Phrasing::Training => motion_training_grammar(),
        Phrasing::HeldOut => motion_held_out_grammar(),
    };
    let phrase = grammar.phrase(rng, class, intensity, object);
    let names_object = grammar.names_object(&phrase.template);
    (phrase, names_object)
}

/// Distinct surface patterns of the height and speed grammars (training, held out), without
/// politeness forms.
pub fn motion_grammar_size() -> (usize, usize) {
    (motion_training_grammar().pattern_count(), motion_held_out_grammar().pattern_count())
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::data::Intensity;
    use crate::data::heldout_phrasing::{HELD_OUT_INTENSITY_WORDS, HELD_OUT_OTHER_WORDS, HELD_OUT_VERBS};
    use crate::data::language::training_grammar;
    use crate::data::probe_phrasing::probe_grammar;

    #[test]
    fn no_held_out_word_occurs_in_a_grammar_the_probes_are_fitted_on() {
        let fitted: Vec<String> = [training_grammar(), probe_grammar(), motion_training_grammar()]
            .iter()
            .flat_map(|g| g.word_sequences())
            .collect();
        let reserved = HELD_OUT_MOTION_WORDS.iter().chain(HELD_OUT_VERBS).chain(HELD_OUT_INTENSITY_WORDS);
        for word in reserved.chain(HELD_OUT_OTHER_WORDS) {
            let needle = format!(" {word} ");
            assert!(fitted.iter().all(|t| !t.contains(&needle)), "{word:?} occurs in a fitted grammar");
        }
        for pattern in &motion_held_out_grammar().patterns {
            let text = format!(" {} ", pattern.text);
            assert!(HELD_OUT_MOTION_WORDS.iter().any(|w| text.contains(&format!(" {w} "))), "{}", pattern.text);
        }
    }

    #[test]
    fn commands_say_their_class_name_the_object_when_they_say_so_and_repeat_by_seed() {
        for phrasing in [Phrasing::Training, Phrasing::HeldOut] {
            let commands = motion_commands(3, 600, phrasing);
            assert_eq!(commands, motion_commands(3, 600, phrasing));
            for class in CommandClass::MOTION {
                let of_class: Vec<_> = commands.iter().filter(|c| c.class == class).collect();
                assert!(of_class.iter().any(|c| c.names_object) && of_class.iter().any(|c| !c.names_object));
            }
            for command in &commands {
                let text = &command.text;
                assert!(!text.contains(['{', '}', '(', '|']) && !text.contains("  "), "{text}");
                let planar = ["closer", "further", "left", "right", "front", "back"];
                assert!(!planar.iter().any(|w| text.split(' ').any(|t| t == *w)), "{text}");
            }
        }
    }

    #[test]
    fn every_class_and_intensity_has_a_frame_in_both_grammars() {
        for grammar in [motion_training_grammar(), motion_held_out_grammar()] {
            for class in CommandClass::MOTION {
                for intensity in Intensity::ALL {
                    let mut rng = ChaCha8Rng::seed_from_u64(1);
                    let phrase = grammar.phrase(&mut rng, class, intensity, "cup");
                    assert!(!phrase.text.is_empty());
                }
            }
        }
        let (training, held_out) = motion_grammar_size();
        assert!(training >= 150 && held_out >= 40, "{training} / {held_out}");
    }
}
