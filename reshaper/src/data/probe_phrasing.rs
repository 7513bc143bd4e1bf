//! The probe grammar: more ways operators say the same six commands, used only to fit the intent
//! probe and the target gate's "names an object" probe (text alone, no paths), beyond the
//! dataset's training grammar.
//!
//! The transformer is trained on the dataset's grammar (`language.rs`), but the probes decide
//! what a proposal must do, so they should read as much of an operator's language as possible.
//! These frames add verbs and idioms ("home in on", "narrow the gap to", "mind the", "don't clip
//! the"), negations that flip the sense ("no need to avoid" is closer, "don't pass so close to"
//! is further), commands that use a distance word for a direction ("closer to the left side of
//! the table", "further to the right"), "right" as an intensifier ("pass right by"), the
//! operator's own side ("to my left"), wishes and questions ("I'd like the path nearer the",
//! "how about going"), and their own intensity words and politeness forms. None of the held-out
//! grammar's words occurs here (a test checks it), so the held-out phrasing split stays held out.

use rand::SeedableRng;
use rand::seq::IndexedRandom;
use rand_chacha::ChaCha8Rng;

use super::language::{Classes, CommandClass, Frame, Grammar, GrammarSpec, Intensity, Politeness, SlotWords, frame};
use super::vocabulary::Vocabulary;

use Classes::{Closer as C, Directions as D, Further as F, LeftRight as LR, Only};
use Politeness::{Full, Light, SuffixOnly};

/// Before a comparative: "{a touch} closer", "{a great deal} further".
const PCMP: SlotWords = &[
    (Intensity::ABit, "a touch"),
    (Intensity::ABit, "just a touch"),
    (Intensity::ABit, "a wee bit"),
    (Intensity::ABit, "a tiny bit"),
    (Intensity::ABit, "a fraction"),
    (Intensity::ABit, "ever so slightly"),
    (Intensity::ABit, "fractionally"),
    (Intensity::Normal, ""),
    (Intensity::Much, "a great deal"),
    (Intensity::Much, "a whole lot"),
    (Intensity::Much, "significantly"),
    (Intensity::Much, "substantially"),
    (Intensity::Much, "quite a bit"),
    (Intensity::Much, "a ton"),
    (Intensity::Much, "dramatically"),
];

/// A quantity of "more": "{a touch more} margin".
const PMORE: SlotWords = &[
    (Intensity::ABit, "a touch more"),
    (Intensity::ABit, "a wee bit more"),
    (Intensity::ABit, "a tiny bit more"),
    (Intensity::ABit, "a fraction more"),
    (Intensity::ABit, "marginally more"),
    (Intensity::Normal, "more"),
    (Intensity::Normal, "some more"),
    (Intensity::Much, "a great deal more"),
    (Intensity::Much, "a whole lot more"),
    (Intensity::Much, "significantly more"),
    (Intensity::Much, "substantially more"),
    (Intensity::Much, "tons more"),
];

/// A quantity of something: "give the cup {plenty of} space".
const PSOME: SlotWords = &[
    (Intensity::ABit, "a little"),
    (Intensity::ABit, "a bit of"),
    (Intensity::ABit, "a touch more"),
    (Intensity::ABit, "a tiny bit more"),
    (Intensity::Normal, "some"),
    (Intensity::Normal, "some more"),
    (Intensity::Normal, "enough"),
    (Intensity::Much, "plenty of"),
    (Intensity::Much, "lots of"),
    (Intensity::Much, "a great deal of"),
    (Intensity::Much, "tons of"),
    (Intensity::Much, "ample"),
];

/// After the phrase: "home in on the cup {a touch}".
const PTRAIL: SlotWords = &[
    (Intensity::ABit, "a touch"),
    (Intensity::ABit, "just a touch"),
    (Intensity::ABit, "a wee bit"),
    (Intensity::ABit, "a tiny bit"),
    (Intensity::ABit, "ever so slightly"),
    (Intensity::Normal, ""),
    (Intensity::Much, "a great deal"),
    (Intensity::Much, "a whole lot"),
    (Intensity::Much, "big time"),
    (Intensity::Much, "by a big margin"),
    (Intensity::Much, "substantially"),
];

/// Before a direction: "steer {a touch} to the left".
const PADV: SlotWords = &[
    (Intensity::ABit, "a touch"),
    (Intensity::ABit, "just a touch"),
    (Intensity::ABit, "a wee bit"),
    (Intensity::ABit, "a tiny bit"),
    (Intensity::ABit, "a fraction"),
    (Intensity::ABit, "ever so slightly"),
    (Intensity::Normal, ""),
    (Intensity::Much, "a great deal"),
    (Intensity::Much, "a whole lot"),
    (Intensity::Much, "significantly"),
    (Intensity::Much, "substantially"),
    (Intensity::Much, "well over"),
    (Intensity::Much, "much farther"),
];

const PROBE_FRAMES: &[Frame] = &[
    // Closer.
    frame(
        "probe/closer/stick",
        C,
        "(stick|cling|keep|stay|hold) {pcmp} (close to|closer to|near to|nearer to|tight to|next to) the {obj}",
        Full,
    ),
    frame(
        "probe/closer/bring",
        C,
        "(bring|draw|pull|take) the (path|route|line|arm|trajectory) {pcmp} (closer to|nearer to|nearer|in towards) the {obj}",
        Full,
    ),
    frame(
        "probe/closer/home-in",
        C,
        "(home in on|gravitate towards|lean in towards|move in on|zero in on|get near|go near|draw near to) the {obj} {ptrail}",
        Full,
    ),
    frame(
        "probe/closer/narrow-gap",
        C,
        "(narrow|shrink|reduce|close|tighten|cut down) the (gap|distance|space|clearance|margin) (to|around|from) the {obj} {ptrail}",
        Full,
    ),
    frame(
        "probe/closer/right-by",
        C,
        "(pass|go|run|come|swing) right (by|past|next to|up to|alongside|beside) the {obj}",
        Full,
    ),
    frame(
        "probe/closer/graze",
        C,
        "(graze|kiss|brush against|scrape past|squeeze past|squeeze by|wrap tightly around|trace close around) the {obj}",
        Full,
    ),
    frame(
        "probe/closer/steer-towards",
        C,
        "(steer|angle|bend|bias|tilt) (the path|the route|it|) {pmore} (towards|toward|in towards) the {obj}",
        Full,
    ),
    frame(
        "probe/closer/no-need-to-avoid",
        C,
        "(don't|do not|no need to|you don't need to|there's no need to) (avoid|shy away from|keep away from|stay away from|steer clear of|keep so far from|give so much room to) the {obj}",
        Light,
    ),
    frame(
        "probe/closer/too-much-room",
        C,
        "(you're|you are|the path is|it's) (giving|leaving) the {obj} too much (room|space|clearance|margin)",
        SuffixOnly,
    ),
    frame(
        "probe/closer/too-wide",
        C,
        "(that's|this is|you're going|the path goes) too (wide|far out) (around|of|from) the {obj}",
        SuffixOnly,
    ),
    frame(
        "probe/closer/less-room",
        C,
        "(less|not as much|not so much) (room|space|distance|clearance|gap) (around|from|to) the {obj}",
        SuffixOnly,
    ),
    frame(
        "probe/closer/wish",
        C,
        "(i'd like|i want|i would like) the (path|route|arm) {pcmp} (closer to|nearer to|nearer) the {obj}",
        SuffixOnly,
    ),
    frame(
        "probe/closer/how-about",
        C,
        "(how about|what about|try) (getting|going|passing|coming) {pcmp} closer to the {obj}",
        SuffixOnly,
    ),
    frame(
        "probe/closer/allowed",
        C,
        "(it's fine|it's ok|it's okay|it is safe|you're allowed) to (get|go|pass|come) {pcmp} closer to the {obj}",
        SuffixOnly,
    ),
    frame("probe/closer/terse", C, "(closer|nearer|tighter|in closer) (to|by|around) the {obj} {ptrail}", SuffixOnly),
    frame(
        "probe/closer/object-first",
        C,
        "the {obj}, (stick|draw|cling|home in) {pcmp} (closer|nearer) to it",
        SuffixOnly,
    ),
    // Further.
    frame("probe/further/distance", F, "(keep|maintain|hold) your distance from the {obj} {ptrail}", Full),
    frame(
        "probe/further/widen-gap",
        F,
        "(widen|grow|increase|enlarge|open up) the (gap|distance|space|clearance|margin) (to|around|from) the {obj} {ptrail}",
        Full,
    ),
    frame(
        "probe/further/mind",
        F,
        "(mind|watch out for|watch|be careful around|be careful of|beware of|look out for) the {obj}",
        Light,
    ),
    frame(
        "probe/further/dont-touch",
        F,
        "(don't|do not|never|try not to) (touch|bump|hit|clip|knock|brush|brush against|scrape|graze|crash into|run into|bang into) the {obj}",
        Light,
    ),
    frame(
        "probe/further/retreat",
        F,
        "(back away|retreat|withdraw|move off|shy away|turn away|stay back|keep back) from the {obj} {ptrail}",
        Full,
    ),
    frame(
        "probe/further/dont-pass-close",
        F,
        "(don't|do not|never|try not to) (pass|run|cut|swing|go|come|get|move|drive) (so close to|too close to|that close to|this close to|so near|too near|this near|close to|right next to|right by) the {obj}",
        Light,
    ),
    frame(
        "probe/further/too-near",
        F,
        "(you're|you are|the path is|it's|that's|we're) (too near|too close to|uncomfortably close to|dangerously close to|rather close to|pretty close to) the {obj}",
        SuffixOnly,
    ),
    frame(
        "probe/further/not-as-close",
        F,
        "(not as|less|not quite as|not so very) (close to|near|near to|tight to|tight around) the {obj}",
        SuffixOnly,
    ),
    frame(
        "probe/further/stay-out",
        F,
        "(stay out of|keep out of|get out of) the {obj}'s (space|area|zone|reach)",
        Full,
    ),
    frame(
        "probe/further/margin",
        F,
        "(leave|allow|keep|add) {pmore} (margin|buffer|cushion|breathing room|safety distance) (around|from|for) the {obj}",
        Full,
    ),
    frame(
        "probe/further/wide",
        F,
        "(pass|go|swing|loop|circle|get) (wide of|wide around|well wide of|out wide around|round wide of) the {obj}",
        Full,
    ),
    frame("probe/further/give-space", F, "give the {obj} {psome} (space|room|clearance|margin|distance)", Full),
    frame(
        "probe/further/dont-want",
        F,
        "(i don't want|i do not want) (you|the path|the arm|the robot) (near|close to|anywhere near|so close to|that close to) the {obj}",
        SuffixOnly,
    ),
    frame(
        "probe/further/terse",
        F,
        "(away from|clear of|well clear of|farther off from) the {obj} {ptrail}",
        SuffixOnly,
    ),
    frame(
        "probe/further/stop",
        F,
        "(stop|no more) (touching|grazing|scraping past|squeezing past|clipping|bumping into|getting so close to|going so near) the {obj}",
        Light,
    ),
    frame(
        "probe/further/around",
        F,
        "(evade|bypass|circumvent|go around|work around|route around|steer around|stay off|keep well away from|stay well away from) the {obj} {ptrail}",
        Full,
    ),
    frame(
        "probe/further/object-first",
        F,
        "the {obj}, (keep|stay|move|get) {pcmp} (clear of|farther from|further from) it",
        SuffixOnly,
    ),
    // Directions ({dir} is left, right, front or back).
    frame(
        "probe/direction/stick",
        D,
        "(stick|hold|keep|cling|stay) {padv} (to the|towards the|over to the|on the) {dir} (side|half|end|)",
        Full,
    ),
    frame(
        "probe/direction/verbs",
        D,
        "(steer|slant|angle|lean|bend|tilt|bias|offset|bump|slip|sway|stray|wander|budge|move over|pull over|work over|come over|get over|go over) {padv} (to the|towards the|toward the|over to the|in the direction of the) {dir}",
        Full,
    ),
    frame("probe/direction/further-to", D, "(more|further|farther) (to the|towards the) {dir} (side|)", SuffixOnly),
    frame("probe/direction/more-dir", D, "{pmore} (to the|towards the|on the) {dir}", SuffixOnly),
    frame(
        "probe/direction/closer-to-side",
        D,
        "(get|go|move|stay|keep) {pcmp} (closer to|nearer to|nearer|near) the {dir} (side|end|half|part) of the table",
        Full,
    ),
    frame(
        "probe/direction/table-side",
        D,
        "(use|take|favour|follow|run along|go along|travel along|pass along) the {dir} (side|half|part|end) of the (table|bench|workspace|surface|counter)",
        Full,
    ),
    frame(
        "probe/direction/my-side",
        LR,
        "(go|move|shift|steer|bear|drift|head|stay) {padv} (to my|towards my|over to my|on my) {dir}",
        Full,
    ),
    frame("probe/direction/hand-side", LR, "(keep|stay|go|move) (on|to|over to) the {dir}-hand side", Full),
    frame("probe/direction/push-it", LR, "(nudge|push|shift|move|bump|steer|bend|angle) it {padv} {dir}", Full),
    frame(
        "probe/direction/wish",
        D,
        "(i'd like|i want|i would like) (the path|the route|it|the arm) {pmore} (to the|towards the|on the) {dir}",
        SuffixOnly,
    ),
    frame(
        "probe/direction/how-about",
        D,
        "(how about|what about|try) (going|moving|shifting|staying|keeping) {padv} (to the|towards the) {dir}",
        SuffixOnly,
    ),
    frame("probe/direction/terse", D, "(towards the|toward the|over to the|to the|on the) {dir} {ptrail}", SuffixOnly),
    frame(
        "probe/direction/forward",
        Only(CommandClass::Front),
        "(bring|take|push|pull|shift|steer|angle) the (path|route|line|trajectory) {padv} (forward|forwards|frontwards|toward the front|to the front)",
        Full,
    ),
    frame(
        "probe/direction/backward",
        Only(CommandClass::Back),
        "(bring|take|pull|draw|shift|steer|angle) the (path|route|line|trajectory) {padv} (back|backward|backwards|toward the back|to the back)",
        Full,
    ),
    frame("probe/direction/drop-back", Only(CommandClass::Back), "(drop|fall|hang|sit|step) back {ptrail}", Full),
];

static PROBE_SPEC: GrammarSpec = GrammarSpec {
    frames: PROBE_FRAMES,
    slots: &[("pcmp", PCMP), ("pmore", PMORE), ("psome", PSOME), ("ptrail", PTRAIL), ("padv", PADV)],
    verb_prefixes: &[
        ("would you", false),
        ("would you please", false),
        ("can we", false),
        ("could we", false),
        ("let's", false),
        ("i'd like you to", false),
        ("try to", false),
        ("do you mind", true),
    ],
    light_prefixes: &["ok", "okay", "alright", "now", "so", "hey"],
    suffixes: &[
        " for me",
        ", for me",
        " if possible",
        ", if you can",
        ", ok",
        " now",
        ", okay?",
        " please?",
        ", alright",
    ],
    held_out: false,
};

/// The probe grammar, expanded once.
pub(super) fn probe_grammar() -> &'static Grammar {
    static GRAMMAR: std::sync::OnceLock<Grammar> = std::sync::OnceLock::new();
    GRAMMAR.get_or_init(|| Grammar::build(&PROBE_SPEC))
}

/// The probe grammar's size: frames and distinct surface patterns (without politeness forms).
pub fn probe_grammar_size() -> (usize, usize) {
    let grammar = probe_grammar();
    (grammar.spec.frames.len(), grammar.pattern_count())
}

/// A command sentence with the class and intensity it says.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LabelledCommand {
    /// The sentence.
    pub text: String,
    /// What it asks for.
    pub class: CommandClass,
    /// How strongly.
    pub intensity: Intensity,
    /// Whether the sentence names an object (its pattern has the object slot).
    pub names_object: bool,
}

/// `count` sentences of the probe grammar: classes and intensities drawn uniformly, objects
/// from the training object names (never the novel ones). The same seed gives the same list.
pub fn probe_commands(seed: u64, count: usize) -> Vec<LabelledCommand> {
    labelled_commands(probe_grammar(), &CommandClass::PLANAR, seed, count)
}

/// `count` sentences of `grammar` for `classes` and every intensity, drawn uniformly, about
/// training object names, labelled with what they say. The same seed gives the same list.
pub(super) fn labelled_commands(
    grammar: &Grammar,
    classes: &[CommandClass],
    seed: u64,
    count: usize,
) -> Vec<LabelledCommand> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let vocabulary = Vocabulary::imagenet();
    (0..count)
        .map(|_| {
            let class = *classes.choose(&mut rng).expect("classes exist");
            let intensity = *Intensity::ALL.choose(&mut rng).expect("intensities exist");
            let object = vocabulary.draw_labels(&mut rng, 1, false).pop().unwrap_or_else(|| "cup".to_string());
            let phrase = grammar.phrase(&mut rng, class, intensity, &object);
            let names_object = grammar.names_object(&phrase.template);
            LabelledCommand { text: phrase.text, class, intensity, names_object }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::heldout_phrasing::{HELD_OUT_INTENSITY_WORDS, HELD_OUT_OTHER_WORDS, HELD_OUT_VERBS};
    use rand::Rng;

    /// Every word the probe grammar says that the held-out grammar reserves.
    fn held_out_words_used() -> Vec<&'static str> {
        let texts = probe_grammar().word_sequences();
        HELD_OUT_VERBS
            .iter()
            .chain(HELD_OUT_INTENSITY_WORDS)
            .chain(HELD_OUT_OTHER_WORDS)
            .copied()
            .filter(|word| texts.iter().any(|t| t.contains(&format!(" {word} "))))
            .collect()
    }

    fn probe_phrase(rng: &mut impl Rng, class: CommandClass, intensity: Intensity, object: &str) -> String {
        probe_grammar().phrase(rng, class, intensity, object).text
    }

    #[test]
    fn no_held_out_word_occurs_in_the_probe_grammar() {
        assert_eq!(held_out_words_used(), Vec::<&str>::new());
    }

    #[test]
    fn probe_commands_are_reproducible_and_say_what_they_are_labelled() {
        let commands = probe_commands(3, 3000);
        assert_eq!(commands, probe_commands(3, 3000));
        assert_ne!(commands, probe_commands(4, 3000));
        let direction_words = |class: CommandClass| match class {
            CommandClass::Left => vec!["left"],
            CommandClass::Right => vec!["right"],
            CommandClass::Front => vec!["front", "forward", "forwards", "frontwards"],
            CommandClass::Back => vec!["back", "backward", "backwards"],
            _ => vec![],
        };
        for command in &commands {
            let text = &command.text;
            assert!(!text.contains(['{', '}', '(', ')', '|']) && !text.contains("  "), "{text}");
            let words: Vec<&str> = text.split(|c: char| !c.is_alphanumeric() && c != '-').collect();
            if !command.class.has_target() {
                let says = |w: &str| words.iter().any(|x| *x == w || x.starts_with(&format!("{w}-")));
                assert!(direction_words(command.class).into_iter().any(says), "{command:?}");
            }
        }
        for class in CommandClass::PLANAR {
            assert!(commands.iter().filter(|c| c.class == class).count() > 350, "{class}");
        }
    }

    #[test]
    fn intensity_words_match_the_intensity() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let soft = ["touch", "wee", "tiny", "fraction", "slightly", "marginally", "a little", "a bit of"];
        let strong =
            ["great deal", "whole lot", "significantly", "substantially", "quite a bit", "ton", "dramatically"];
        let strong_too = ["big time", "big margin", "well over", "much farther", "plenty", "lots of", "ample"];
        for _ in 0..2000 {
            let class = *CommandClass::PLANAR.choose(&mut rng).unwrap();
            let a_bit = probe_phrase(&mut rng, class, Intensity::ABit, "cup");
            assert!(soft.iter().any(|w| a_bit.contains(w)), "{a_bit}");
            let much = probe_phrase(&mut rng, class, Intensity::Much, "cup");
            assert!(strong.iter().chain(&strong_too).any(|w| much.contains(w)), "{much}");
        }
    }
}
