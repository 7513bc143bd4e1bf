//! The fresh phrasing grammar: a second held-out grammar, written after the first one's words had
//! found their way into the hand-written word readers, so that it measures how commands nobody
//! tuned for are read. None of its reserved words ([`FRESH_VERBS`], [`FRESH_INTENSITY_WORDS`],
//! [`FRESH_OTHER_WORDS`], [`FRESH_MOTION_WORDS`]) occurs in a grammar the models are fitted on,
//! in [`crate::model::command_vocabulary`] or in a string literal of the word readers' code
//! (`model/`, `follow`); tests check all three, and every pattern says one of them.
//!
//! It says no dataset's commands: `sayshape eval --splits fresh` measures the phrasing split's
//! samples with every command re-drawn from it ([`rephrase`]), so the scenes, paths and labels
//! are the phrasing split's own and only the words change.

use std::borrow::Cow;
use std::fmt;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::DataError;
use super::dataset::{Dataset, SplitData};
use super::language::{
    Channel, Classes, CommandClass, Frame, Grammar, GrammarSpec, Intensity, Phrase, Politeness, SlotWords, frame,
};
use super::split::Split;

use Classes::{Closer as C, Directions as D, Further as F, Only};
use Politeness::{Full, Light, SuffixOnly};

/// The seed every rephrased command is drawn from (with the sample's index as the stream).
pub const FRESH_SEED: u64 = 0x6672_6573_685f_3031;

/// The fresh grammar's own planar verbs and verb phrases.
pub const FRESH_VERBS: &[&str] = &[
    "scooch",
    "shimmy",
    "jog",
    "hoick",
    "huddle",
    "tailgate",
    "pinch",
    "whittle",
    "pare",
    "ditch",
    "flare out",
    "bulge out",
    "peel",
    "break away",
    "sheer",
    "jostle",
    "smother",
    "tweak",
    "skew",
    "slew",
    "jiggle",
    "hitch",
    "sashay",
    "tack",
    "jink",
    "lurk",
    "camp out",
];

/// The fresh grammar's intensity words: the a-bit ones, then the much ones (each slot word
/// contains one).
pub const FRESH_INTENSITY_WORDS: &[&str] = &[
    "skosh",
    "titch",
    "teensy",
    "jot",
    "sliver",
    "smidgeon",
    "chunk",
    "heck",
    "shedload",
    "tremendously",
    "boatload",
    "big style",
    "chalk",
    "oodles",
    "stacks",
];

/// The fresh grammar's other words: nouns, adjectives, complaints and politeness forms.
pub const FRESH_OTHER_WORDS: &[&str] = &[
    "whopping",
    "enormous",
    "yawning",
    "acres",
    "overdoing",
    "timid",
    "squeamish",
    "jumpy",
    "skittish",
    "wimpy",
    "overcautious",
    "overlong",
    "elbow",
    "headspace",
    "latitude",
    "manoeuvring",
    "respectful",
    "healthy",
    "decent",
    "sensible",
    "virtually",
    "spitting",
    "cramped",
    "dicey",
    "sketchy",
    "iffy",
    "claustrophobic",
    "lopsided",
    "skewed",
    "crammed",
    "squashed",
    "chance",
    "solid",
    "gem",
    "sorry",
    "listen",
    "smashing",
    "splendid",
    "legend",
    "ace",
];

/// The fresh height and speed grammar's own verbs, nouns and idioms.
pub const FRESH_MOTION_WORDS: &[&str] = &[
    "hike",
    "winch",
    "ratchet",
    "hop",
    "lob",
    "leapfrog",
    "clamber",
    "play",
    "buzzing",
    "barely",
    "grovelling",
    "limbo",
    "ding",
    "scuff",
    "bonk",
    "clunk",
    "low-slung",
    "squat",
    "hunched",
    "lop",
    "snip",
    "hunker",
    "settle",
    "slouch",
    "looming",
    "overshooting",
    "overcooking",
    "stratosphere",
    "rafters",
    "gods",
    "nosebleed",
    "nurse",
    "coax",
    "meander",
    "toddle",
    "simmer",
    "chill",
    "daintily",
    "tenderly",
    "scorching",
    "blitzing",
    "barnstorming",
    "headlong",
    "slapdash",
    "helter-skelter",
    "whoa",
    "scamper",
    "scuttle",
    "bustle",
    "hotfoot",
    "pep",
    "perk",
    "rev",
    "peppier",
    "perkier",
    "giddy",
    "chivvy",
    "wriggle",
    "stink",
    "poky",
    "pokey",
    "leaden",
    "dozy",
    "stodgy",
    "lackadaisical",
    "forever",
    "ages",
    "geological",
    "yawn",
];

/// Before a comparative or a direction: "{a jot} closer", "{a good chunk} to the left".
const FCMP: SlotWords = &[
    (Intensity::ABit, "a skosh"),
    (Intensity::ABit, "a titch"),
    (Intensity::ABit, "a teensy bit"),
    (Intensity::ABit, "a jot"),
    (Intensity::ABit, "a sliver"),
    (Intensity::Normal, ""),
    (Intensity::Much, "a good chunk"),
    (Intensity::Much, "a heck of a lot"),
    (Intensity::Much, "a shedload"),
    (Intensity::Much, "tremendously"),
    (Intensity::Much, "a boatload"),
];

/// After the phrase: "peel away from the cup {a titch}".
const FTRAIL: SlotWords = &[
    (Intensity::ABit, "a skosh"),
    (Intensity::ABit, "a titch"),
    (Intensity::ABit, "a jot"),
    (Intensity::ABit, "a smidgeon"),
    (Intensity::ABit, "by a sliver"),
    (Intensity::Normal, ""),
    (Intensity::Much, "a good chunk"),
    (Intensity::Much, "big style"),
    (Intensity::Much, "by a long chalk"),
    (Intensity::Much, "a heck of a lot"),
    (Intensity::Much, "tremendously"),
];

/// A quantity of "more": "give the cup {a jot more} latitude".
const FMORE: SlotWords = &[
    (Intensity::ABit, "a skosh more"),
    (Intensity::ABit, "a titch more"),
    (Intensity::ABit, "a jot more"),
    (Intensity::ABit, "a smidgeon more"),
    (Intensity::Normal, "more"),
    (Intensity::Much, "a good chunk more"),
    (Intensity::Much, "a shedload more"),
    (Intensity::Much, "oodles more"),
    (Intensity::Much, "stacks more"),
    (Intensity::Much, "a boatload more"),
];

const FRESH_PLANAR_FRAMES: &[Frame] = &[
    // Closer.
    frame("fresh/closer/scooch", C, "(scooch|shimmy|jog) {fcmp} (closer to|nearer to|nearer) the {obj}", Full),
    frame("fresh/closer/hoick", C, "hoick (it|the path) {fcmp} (closer to|nearer) the {obj}", Full),
    frame("fresh/closer/huddle", C, "(huddle up to|huddle in by|tailgate|pinch in towards) the {obj} {ftrail}", Full),
    frame(
        "fresh/closer/whittle-gap",
        C,
        "(whittle down|pare down|pinch) the (gap|distance|margin) (to|around) the {obj} {ftrail}",
        Full,
    ),
    frame("fresh/closer/scooch-in", C, "(scooch|jog|shimmy) in towards the {obj} {ftrail}", Full),
    frame("fresh/closer/object-first", C, "the {obj}, (scooch|shimmy|huddle) {fcmp} closer to it", SuffixOnly),
    frame(
        "fresh/closer/whopping",
        C,
        "(you're|the path's) (giving|leaving) the {obj} (a whopping|an enormous|a yawning) (gap|berth)",
        SuffixOnly,
    ),
    frame("fresh/closer/acres", C, "(you're|the path's) leaving acres of (room|space) around the {obj}", SuffixOnly),
    frame("fresh/closer/overdoing", C, "(you're|it's) overdoing the (gap|clearance) (around|by) the {obj}", SuffixOnly),
    frame(
        "fresh/closer/timid",
        C,
        "(no need to be so|don't be so|stop being so) (timid|squeamish|jumpy|skittish|wimpy) (around|near) the {obj}",
        Light,
    ),
    frame(
        "fresh/closer/ditch",
        C,
        "(ditch|skip) the (overcautious|overlong) (route|loop) (around|round) the {obj}",
        Full,
    ),
    frame(
        "fresh/closer/chance",
        C,
        "any chance (we|you) could (scooch|shimmy|jog) {fcmp} closer to the {obj}",
        SuffixOnly,
    ),
    // Further.
    frame(
        "fresh/further/scooch",
        F,
        "(scooch|shimmy|jog) {fcmp} (further away from|farther away from|further from) the {obj}",
        Full,
    ),
    frame("fresh/further/flare", F, "(flare out|bulge out) (around|round) the {obj} {ftrail}", Full),
    frame(
        "fresh/further/elbow-room",
        F,
        "(give|leave|allow) the {obj} {fmore} (elbow room|headspace|latitude|manoeuvring room)",
        Full,
    ),
    frame("fresh/further/respectful", F, "keep a (respectful|healthy|decent|sensible) distance from the {obj}", Full),
    frame("fresh/further/virtually", F, "(you're|the path's) virtually (touching|on top of) the {obj}", SuffixOnly),
    frame("fresh/further/spitting", F, "(you're|the path's) within spitting distance of the {obj}", SuffixOnly),
    frame(
        "fresh/further/cramped",
        F,
        "(that's|it's) (cramped|dicey|sketchy|iffy|claustrophobic) (around|next to) the {obj}",
        SuffixOnly,
    ),
    frame("fresh/further/dont-jostle", F, "(don't|do not) (jostle|smother|tailgate|huddle up to) the {obj}", Light),
    frame(
        "fresh/further/peel",
        F,
        "(peel away|peel off|break away|sheer off|sheer away) from the {obj} {ftrail}",
        Full,
    ),
    frame("fresh/further/object-first", F, "the {obj}, (peel away|sheer off) from it {ftrail}", SuffixOnly),
    frame("fresh/further/object-first-room", F, "the {obj}, give it {fmore} (elbow room|headspace)", SuffixOnly),
    frame(
        "fresh/further/chance",
        F,
        "any chance (we|you) could (give|leave) the {obj} {fmore} (elbow room|headspace|latitude)",
        SuffixOnly,
    ),
    // Directions ({dir} is left, right, front or back).
    frame("fresh/direction/scooch", D, "(jog|scooch|shimmy|hitch|sashay) {fcmp} (to the|over to the) {dir}", Full),
    frame(
        "fresh/direction/tweak",
        D,
        "(tweak|jog|skew|slew|hoick|jiggle) (it|the path) {fcmp} (to the|toward the) {dir}",
        Full,
    ),
    frame("fresh/direction/trailing", D, "(scooch|jog|shimmy) (it|the path) over to the {dir} {ftrail}", Full),
    frame("fresh/direction/tack", Classes::LeftRight, "(tack|jink) {fcmp} (to the|) {dir}", Full),
    frame("fresh/direction/chance", D, "any chance (we|you) could (jog|scooch|shimmy) {fcmp} to the {dir}", SuffixOnly),
    // A complaint or a negation about where the path is asks for the other side.
    frame(
        "fresh/direction/lopsided-left",
        Only(CommandClass::Right),
        "(it's|the path's) (lopsided|skewed|crammed|squashed) (on the|towards the) left",
        SuffixOnly,
    ),
    frame(
        "fresh/direction/lopsided-right",
        Only(CommandClass::Left),
        "(it's|the path's) (lopsided|skewed|crammed|squashed) (on the|towards the) right",
        SuffixOnly,
    ),
    frame(
        "fresh/direction/lopsided-front",
        Only(CommandClass::Back),
        "(it's|the path's) (lopsided|skewed|crammed|squashed) (at the|towards the) front",
        SuffixOnly,
    ),
    frame(
        "fresh/direction/lopsided-back",
        Only(CommandClass::Front),
        "(it's|the path's) (lopsided|skewed|crammed|squashed) (at the|towards the) back",
        SuffixOnly,
    ),
    frame(
        "fresh/direction/lurk-left",
        Only(CommandClass::Right),
        "(don't|do not) (lurk|camp out) on the left (side|)",
        Light,
    ),
    frame(
        "fresh/direction/lurk-right",
        Only(CommandClass::Left),
        "(don't|do not) (lurk|camp out) on the right (side|)",
        Light,
    ),
    frame(
        "fresh/direction/lurk-front",
        Only(CommandClass::Back),
        "(don't|do not) (lurk|camp out) at the front (end|)",
        Light,
    ),
    frame(
        "fresh/direction/lurk-back",
        Only(CommandClass::Front),
        "(don't|do not) (lurk|camp out) at the back (end|)",
        Light,
    ),
];

const UP: Classes = Only(CommandClass::Higher);
const DOWN: Classes = Only(CommandClass::Lower);
const SLOW: Classes = Only(CommandClass::Slower);
const FAST: Classes = Only(CommandClass::Faster);

/// A frame that says only `intensity` (its words fix it).
const fn fixed(frame: Frame, intensity: Intensity) -> Frame {
    Frame { fixed: Some(intensity), ..frame }
}

/// Height and speed commands about a named object.
const FRESH_MOTION_OBJECT_FRAMES: &[Frame] = &[
    frame(
        "fresh/higher/hike-over",
        UP,
        "(hike|winch|ratchet|hoick) the (height|arm) up {ftrail} (over|above) the {obj}",
        Full,
    ),
    frame("fresh/higher/hop-over", UP, "(hop|lob it|clamber) {fcmp} higher over the {obj}", Full),
    frame("fresh/higher/leapfrog", UP, "leapfrog the {obj} {ftrail}", Full),
    frame("fresh/higher/play-with", UP, "(leave|give) {fmore} (room|height) to play with (over|above) the {obj}", Full),
    frame(
        "fresh/higher/buzzing",
        UP,
        "(you're|the arm's) (buzzing|barely clearing|grovelling over) the {obj}",
        SuffixOnly,
    ),
    frame("fresh/higher/ding", UP, "(you're going to|you'll) (ding|scuff|bonk|clunk) the top of the {obj}", SuffixOnly),
    frame("fresh/lower/ratchet-over", DOWN, "(ratchet|winch) the height down {ftrail} (over|above) the {obj}", Full),
    frame("fresh/lower/lop-over", DOWN, "(lop|snip|whittle) some height off (over|above) the {obj}", Full),
    frame("fresh/lower/hunker-over", DOWN, "(hunker|settle|slouch) {fcmp} lower over the {obj}", Full),
    frame("fresh/lower/looming", DOWN, "(you're|the arm's|it's) looming over the {obj}", SuffixOnly),
    frame(
        "fresh/lower/overshooting-over",
        DOWN,
        "(you're|it's) (overshooting|overcooking) the height (over|above) the {obj}",
        SuffixOnly,
    ),
    frame("fresh/slower/nurse", SLOW, "(nurse|coax) it (past|by|around) the {obj}", Full),
    frame("fresh/slower/meander", SLOW, "(meander|toddle) (past|by|around) the {obj}", Full),
    frame("fresh/slower/simmer-near", SLOW, "(simmer down|chill out) {ftrail} (near|around|past) the {obj}", Full),
    frame("fresh/slower/daintily", SLOW, "(go|pass) {fcmp} more (daintily|tenderly) (near|past) the {obj}", Full),
    frame("fresh/slower/scorching", SLOW, "(you're|it's) (scorching|blitzing|barnstorming) past the {obj}", SuffixOnly),
    frame(
        "fresh/slower/headlong",
        SLOW,
        "(that's|it's) (too headlong|helter-skelter|too slapdash) past the {obj}",
        SuffixOnly,
    ),
    frame("fresh/faster/scamper", FAST, "(scamper|scuttle|bustle|hotfoot it) past the {obj} {ftrail}", Full),
    frame("fresh/faster/pep-near", FAST, "(pep|perk|rev) it up {ftrail} (near|around|past) the {obj}", Full),
    frame("fresh/faster/peppier-near", FAST, "(go|pass) {fcmp} (peppier|perkier) (near|past) the {obj}", Full),
    frame(
        "fresh/faster/poky",
        FAST,
        "(you're|it's) (poky|leaden|dozy|lackadaisical) (past|near) the {obj}",
        SuffixOnly,
    ),
    frame("fresh/faster/forever", FAST, "(you're|it's) taking (forever|ages) (past|near) the {obj}", SuffixOnly),
];

/// Height and speed commands about the whole path.
const FRESH_MOTION_PATH_FRAMES: &[Frame] = &[
    frame("fresh/higher/hike", UP, "(hike|winch|ratchet|hoick) (it|the height|everything) up {ftrail}", Full),
    frame("fresh/higher/hop", UP, "(hop|lob it) {fcmp} higher overall", Full),
    frame(
        "fresh/higher/grovelling",
        UP,
        "(you're|it's) (grovelling along|doing the limbo along) the table",
        SuffixOnly,
    ),
    frame("fresh/higher/low-slung", UP, "(it's|that's) too (low-slung|squat|hunched)", SuffixOnly),
    frame("fresh/lower/ratchet", DOWN, "(ratchet|winch) (it|the height|everything) down {ftrail}", Full),
    frame("fresh/lower/hunker", DOWN, "(hunker|settle|slouch) {fcmp} lower overall", Full),
    frame("fresh/lower/lop", DOWN, "(lop|snip|whittle) some height off", Full),
    frame("fresh/lower/gods", DOWN, "(you're|it's) up in the (stratosphere|rafters|gods)", SuffixOnly),
    frame("fresh/lower/nosebleed", DOWN, "(that's|it's) nosebleed (height|territory)", SuffixOnly),
    frame("fresh/lower/overshooting", DOWN, "(you're|it's) (overshooting|overcooking) the height", SuffixOnly),
    frame("fresh/slower/simmer", SLOW, "(simmer down|chill out) {ftrail}", Full),
    frame("fresh/slower/whoa", SLOW, "(whoa|whoa there)", Light),
    frame("fresh/slower/nurse", SLOW, "(nurse|coax) it along", Full),
    frame("fresh/slower/meander", SLOW, "(meander|toddle) along", Full),
    frame("fresh/slower/headlong", SLOW, "(that's|it's) (helter-skelter|too headlong|too slapdash)", SuffixOnly),
    frame("fresh/slower/scorching", SLOW, "(you're|stop) (scorching|blitzing|barnstorming) along", SuffixOnly),
    frame("fresh/faster/pep", FAST, "(pep|perk|rev) it up {ftrail}", Full),
    frame("fresh/faster/giddy-up", FAST, "(giddy up|chivvy it along|get a wriggle on)", Light),
    fixed(frame("fresh/faster/like-stink", FAST, "(go like stink|hotfoot it)", Light), Intensity::Much),
    frame("fresh/faster/peppier", FAST, "(go|move) {fcmp} (peppier|perkier)", Full),
    frame("fresh/faster/poky", FAST, "(that's|it's) (poky|pokey|leaden|dozy|stodgy|lackadaisical)", SuffixOnly),
    frame("fresh/faster/forever", FAST, "(this is|it's) taking (forever|ages)", SuffixOnly),
    frame("fresh/faster/geological", FAST, "(that's|it's) (geological|a yawn)", SuffixOnly),
];

const FRESH_SLOTS: &[(&str, SlotWords)] = &[("fcmp", FCMP), ("ftrail", FTRAIL), ("fmore", FMORE)];
const FRESH_VERB_PREFIXES: &[(&str, bool)] =
    &[("any chance you could", false), ("do me a solid and", false), ("would you be a gem and", false)];
const FRESH_LIGHT_PREFIXES: &[&str] = &["sorry,", "listen,"];
const FRESH_SUFFIXES: &[&str] = &[", smashing", ", splendid", ", legend", ", ace", " ace"];

/// A fresh grammar's spec over `frames`, with the shared slots and politeness forms.
const fn spec(frames: &'static [Frame]) -> GrammarSpec {
    GrammarSpec {
        frames,
        slots: FRESH_SLOTS,
        verb_prefixes: FRESH_VERB_PREFIXES,
        light_prefixes: FRESH_LIGHT_PREFIXES,
        suffixes: FRESH_SUFFIXES,
        held_out: true,
    }
}

static FRESH_PLANAR_SPEC: GrammarSpec = spec(FRESH_PLANAR_FRAMES);
static FRESH_MOTION_OBJECT_SPEC: GrammarSpec = spec(FRESH_MOTION_OBJECT_FRAMES);
static FRESH_MOTION_PATH_SPEC: GrammarSpec = spec(FRESH_MOTION_PATH_FRAMES);

/// The fresh planar grammar, expanded once.
fn planar_grammar() -> &'static Grammar {
    static GRAMMAR: std::sync::OnceLock<Grammar> = std::sync::OnceLock::new();
    GRAMMAR.get_or_init(|| Grammar::build(&FRESH_PLANAR_SPEC))
}

/// The fresh height and speed grammar about a named object (`true`) or the whole path, expanded
/// once.
fn motion_grammar(names_object: bool) -> &'static Grammar {
    static OBJECT: std::sync::OnceLock<Grammar> = std::sync::OnceLock::new();
    static PATH: std::sync::OnceLock<Grammar> = std::sync::OnceLock::new();
    match names_object {
        true => OBJECT.get_or_init(|| Grammar::build(&FRESH_MOTION_OBJECT_SPEC)),
        false => PATH.get_or_init(|| Grammar::build(&FRESH_MOTION_PATH_SPEC)),
    }
}

/// A fresh sentence for `class` at `intensity`: about `object` where it has one (planar
/// directions ignore it; a height or speed command names it exactly when it is given).
fn fresh_phrase(rng: &mut ChaCha8Rng, class: CommandClass, intensity: Intensity, object: Option<&str>) -> Phrase {
    let grammar = match class.channel() {
        Channel::Plane => planar_grammar(),
        Channel::Height | Channel::Speed => motion_grammar(object.is_some()),
    };
    grammar.phrase(rng, class, intensity, object.unwrap_or(""))
}

/// `data` (the phrasing split) with every command re-drawn from the fresh grammar: the same
/// class, intensity and target, the target's label as the object, and, for a height or speed
/// sample, an object named exactly when the original names one (it has a target). Sample `i`
/// draws from [`FRESH_SEED`] on stream `i`, so the split is the same on every run; everything
/// but the text, template and phrasing flag is the original's.
pub fn rephrase(data: &SplitData) -> SplitData {
    let mut fresh = data.clone();
    for (index, record) in fresh.records.iter_mut().enumerate() {
        let mut rng = ChaCha8Rng::seed_from_u64(FRESH_SEED);
        rng.set_stream(index as u64);
        let object = record.target.and_then(|t| record.labels.get(t)).or(record.target_label.as_ref());
        let phrase = fresh_phrase(&mut rng, record.class, record.intensity, object.map(String::as_str));
        record.text = phrase.text;
        record.template = phrase.template;
        record.novel_phrasing = phrase.novel_phrasing;
    }
    fresh
}

/// Where a split's samples come from: a split stored in the dataset, or the fresh-phrasing split
/// derived from the stored phrasing split ([`rephrase`]; `sayshape eval --splits fresh`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SplitSource {
    /// A stored split, as generated.
    Stored(Split),
    /// The phrasing split's samples with every command re-drawn from the fresh grammar.
    Fresh,
}

impl SplitSource {
    /// The name: the stored split's, or "fresh".
    pub fn name(self) -> &'static str {
        match self {
            SplitSource::Stored(split) => split.name(),
            SplitSource::Fresh => "fresh",
        }
    }

    /// The name in evaluation tables ("fresh phrasing" for the derived split).
    pub fn label(self) -> &'static str {
        match self {
            SplitSource::Stored(split) => split.name(),
            SplitSource::Fresh => "fresh phrasing",
        }
    }

    /// The stem of the text-feature cache of `data` (this split's samples): the name, and for the
    /// derived split also a digest of every text, since rewording the fresh grammar changes texts
    /// the cache's key (the first and the last) does not see.
    pub fn cache_stem(self, data: &SplitData) -> String {
        match self {
            SplitSource::Stored(split) => split.name().to_string(),
            SplitSource::Fresh => {
                // FNV-1a over the texts, each ended by a newline.
                let digest = data
                    .records
                    .iter()
                    .flat_map(|r| r.text.bytes().chain([b'\n']))
                    .fold(0xcbf2_9ce4_8422_2325_u64, |hash, byte| {
                        (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3)
                    });
                format!("fresh-{digest:016x}")
            }
        }
    }

    /// The split's samples in `dataset`: borrowed for a stored split, made for a derived one.
    pub fn data(self, dataset: &Dataset) -> Cow<'_, SplitData> {
        match self {
            SplitSource::Stored(split) => Cow::Borrowed(dataset.split(split)),
            SplitSource::Fresh => Cow::Owned(rephrase(dataset.split(Split::Phrasing))),
        }
    }
}

impl From<Split> for SplitSource {
    fn from(split: Split) -> SplitSource {
        SplitSource::Stored(split)
    }
}

impl fmt::Display for SplitSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

impl std::str::FromStr for SplitSource {
    type Err = DataError;

    /// A stored split's name, or "fresh".
    fn from_str(text: &str) -> Result<SplitSource, DataError> {
        match text {
            "fresh" => Ok(SplitSource::Fresh),
            _ => text.parse().map(SplitSource::Stored),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use super::*;
    use crate::data::SampleRecord;
    use crate::data::language::{LabelGenerator, Phrasing};
    use crate::data::motion_phrasing::motion_phrase;

    /// The reserved words against the fitted grammars, the command vocabulary and the word
    /// readers' code.
    mod collisions;

    fn grammars() -> [&'static Grammar; 3] {
        [planar_grammar(), motion_grammar(true), motion_grammar(false)]
    }

    /// Every reserved word and phrase.
    fn reserved() -> impl Iterator<Item = &'static str> {
        FRESH_VERBS.iter().chain(FRESH_INTENSITY_WORDS).chain(FRESH_OTHER_WORDS).chain(FRESH_MOTION_WORDS).copied()
    }

    /// Lower-case words: letters, digits and apostrophes.
    fn words(text: &str) -> Vec<String> {
        text.to_lowercase()
            .split(|c: char| !c.is_alphanumeric() && c != '\'')
            .map(|w| w.trim_matches('\'').to_string())
            .filter(|w| !w.is_empty())
            .collect()
    }

    #[test]
    fn split_sources_parse_and_name_themselves() {
        assert_eq!("fresh".parse::<SplitSource>().unwrap(), SplitSource::Fresh);
        assert_eq!("phrasing".parse::<SplitSource>().unwrap(), SplitSource::Stored(Split::Phrasing));
        assert!("freshest".parse::<SplitSource>().is_err());
        assert_eq!((SplitSource::Fresh.name(), SplitSource::Fresh.label()), ("fresh", "fresh phrasing"));
        assert_eq!(SplitSource::from(Split::Test).to_string(), "test");
        let (data, mut reworded) = (phrasing_split(), phrasing_split());
        reworded.records[3].text.push('!');
        let stem = SplitSource::Fresh.cache_stem(&data);
        assert!(stem.starts_with("fresh-") && stem != SplitSource::Fresh.cache_stem(&reworded), "{stem}");
        assert_eq!(SplitSource::Stored(Split::Test).cache_stem(&data), "test");
    }

    #[test]
    fn every_pattern_says_a_fresh_word_and_every_slot_word_an_intensity_word() {
        for grammar in grammars() {
            for pattern in &grammar.patterns {
                let text = format!(" {} ", pattern.text.replace(',', " "));
                let says = |w: &&str| text.contains(&format!(" {w} "));
                assert!(
                    reserved().filter(|w| !FRESH_INTENSITY_WORDS.contains(w)).any(|w| says(&w)),
                    "{}",
                    pattern.text
                );
                assert!(pattern.id.starts_with("fresh/"), "{}", pattern.id);
            }
        }
        let says = |text: &str, w: &str| format!(" {text} ").contains(&format!(" {w} "));
        for (_, slot_words) in FRESH_SLOTS {
            for (intensity, text) in slot_words.iter().filter(|(i, _)| *i != Intensity::Normal) {
                let own: Vec<&&str> = FRESH_INTENSITY_WORDS.iter().filter(|w| says(text, w)).collect();
                assert!(!own.is_empty(), "{text:?} says no fresh intensity word");
                // An intensity word says one intensity only.
                for (other, other_text) in FRESH_SLOTS.iter().flat_map(|(_, w)| w.iter()) {
                    if other != intensity && *other != Intensity::Normal {
                        assert!(own.iter().all(|w| !says(other_text, w)), "{text:?} / {other_text:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_fresh_grammar_covers_every_class_and_intensity_with_enough_patterns() {
        let planar = planar_grammar().pattern_count();
        let motion = motion_grammar(true).pattern_count() + motion_grammar(false).pattern_count();
        assert!(planar >= 120 && motion >= 50, "{planar} planar, {motion} height and speed patterns");
        for grammar in grammars() {
            assert_eq!(grammar.pattern_count(), grammar.patterns.len(), "a duplicate pattern");
        }
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for class in CommandClass::ALL {
            for intensity in Intensity::ALL {
                let objects: &[Option<&str>] =
                    if class.channel() == Channel::Plane { &[Some("kettle")] } else { &[Some("kettle"), None] };
                for &object in objects {
                    for _ in 0..20 {
                        let phrase = fresh_phrase(&mut rng, class, intensity, object);
                        let text = &phrase.text;
                        assert!(!text.contains(['{', '}', '(', ')', '|']) && !text.contains("  "), "{text}");
                        let names = text.contains("kettle");
                        assert_eq!(names, class.has_target() || (class.direction().is_none() && object.is_some()));
                        assert!(phrase.novel_phrasing, "{phrase:?}");
                    }
                }
            }
        }
    }

    /// One record per class, intensity and (for height and speed) object or not, said by the
    /// phrasing split's grammars.
    fn phrasing_split() -> SplitData {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let mut records = Vec::new();
        for class in CommandClass::ALL {
            for intensity in Intensity::ALL {
                for names in [true, false] {
                    let (phrase, target) = match class.channel() {
                        Channel::Plane if !names => continue,
                        Channel::Plane => {
                            let phrase = LabelGenerator.phrase_in(&mut rng, Phrasing::HeldOut, class, intensity, "mug");
                            (phrase, class.has_target().then_some(1))
                        }
                        _ => loop {
                            let (phrase, says) = motion_phrase(&mut rng, Phrasing::HeldOut, class, intensity, "mug");
                            if says == names {
                                break (phrase, names.then_some(1));
                            }
                        },
                    };
                    records.push(SampleRecord {
                        scene: records.len(),
                        text: phrase.text,
                        class,
                        intensity,
                        intensity_weight: intensity.weight(),
                        target,
                        target_label: target.map(|_| "mug".to_string()),
                        labels: vec!["kettle".into(), "mug".into()],
                        template: phrase.template,
                        novel_phrasing: true,
                    });
                }
            }
        }
        let n = records.len();
        SplitData {
            waypoints: 1,
            max_objects: 2,
            original: vec![0.5; n * 2],
            reshaped: vec![0.25; n * 2],
            objects: vec![0.1; n * 6],
            object_count: vec![2; n],
            original_motion: vec![0.3; n * 2],
            reshaped_motion: vec![0.4; n * 2],
            object_heights: vec![0.2; n * 2],
            bounds: vec![1.0; n * 4],
            target: records.iter().map(|r| r.target.map_or(-1, |t| t as i64)).collect(),
            class: records.iter().map(|r| r.class.index()).collect(),
            intensity: records.iter().map(|r| r.intensity.weight() as f32).collect(),
            records,
        }
    }

    #[test]
    fn fresh_split_keeps_every_label_and_changes_every_text_the_same_way_each_time() {
        let original = phrasing_split();
        let fresh = rephrase(&original);
        assert_eq!(fresh, rephrase(&original));
        let arrays = |d: &SplitData| {
            (d.original.clone(), d.reshaped.clone(), d.objects.clone(), d.target.clone(), d.class.clone())
        };
        assert_eq!(arrays(&fresh), arrays(&original));
        assert_eq!((&fresh.intensity, &fresh.reshaped_motion), (&original.intensity, &original.reshaped_motion));
        for (new, old) in fresh.records.iter().zip(&original.records) {
            assert_eq!((new.scene, new.class, new.intensity), (old.scene, old.class, old.intensity));
            assert_eq!((&new.target, &new.target_label, &new.labels), (&old.target, &old.target_label, &old.labels));
            assert_ne!(new.text, old.text);
            assert!(new.template.starts_with("fresh/") && new.novel_phrasing, "{new:?}");
            let says = |w: &str| words(&new.text).iter().any(|x| x == w);
            assert_eq!(says("mug"), old.target.is_some(), "{new:?}");
            assert!(!says("kettle"), "{new:?}");
        }
        let texts: BTreeSet<&str> = fresh.records.iter().map(|r| r.text.as_str()).collect();
        assert!(texts.len() > fresh.records.len() * 9 / 10, "{texts:?}");
    }
}
