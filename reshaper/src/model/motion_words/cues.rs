//! The word lists [`super::motion_class_from_words`] reads commands with.

use crate::data::CommandClass;

/// Words asking for a higher path.
pub(super) const HIGHER: &[&str] = &[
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
    "towering",
    "tower",
    "float",
    "floating",
    "aloft",
];

/// Words asking for a lower path.
pub(super) const LOWER: &[&str] = &[
    "lower",
    "low",
    "drop",
    "descend",
    "sink",
    "dip",
    "duck",
    "down",
    "downward",
    "downwards",
    "beneath",
    "lowered",
    "descending",
    "dropping",
];

/// Words asking for a slower motion.
pub(super) const SLOWER: &[&str] = &[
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
    "relaxed",
    "gentler",
    "gentlest",
    "slacken",
    "sedate",
    "calmer",
    "unrushed",
    "brakes",
];

/// Words asking for a faster motion.
pub(super) const FASTER: &[&str] = &[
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
    "hustle",
    "hustling",
    "speedier",
    "brisker",
    "pacier",
    "rushed",
];

/// Pairs that say one class together, whatever their words say alone.
pub(super) const PAIRS: &[(&str, &str, CommandClass)] = &[
    ("slow", "down", CommandClass::Slower),
    ("slow", "it", CommandClass::Slower),
    ("pick", "up", CommandClass::Faster),
    ("step", "on", CommandClass::Faster),
    ("step", "it", CommandClass::Faster),
    ("hurry", "up", CommandClass::Faster),
    ("calm", "down", CommandClass::Slower),
    ("calm", "it", CommandClass::Slower),
    ("throttle", "back", CommandClass::Slower),
    ("throttle", "down", CommandClass::Slower),
    ("throttle", "up", CommandClass::Faster),
    ("throttle", "it", CommandClass::Slower),
];

/// Words that turn the next cue of their clause around.
pub(super) const NEGATIONS: &[&str] = &[
    "not",
    "no",
    "never",
    "don't",
    "dont",
    "stop",
    "without",
    "too",
    "less",
    "painfully",
    "ridiculously",
    "annoyingly",
    "absurdly",
    "awfully",
];

/// Words of a planar direction or distance command.
pub(super) const PLANAR: &[&str] = &[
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
pub(super) const TOWARD_AN_OBJECT: &[&str] =
    &["to", "close", "closer", "next", "against", "beside", "alongside", "near", "by", "with", "nearer"];

/// Particles that complete a pair ("slow it down").
pub(super) const PARTICLES: &[&str] = &["up", "down", "off", "back"];

/// Tables that are not among the table surfaces naming knows (which are not objects there):
/// desks are objects in ImageNet's scenes; distance to them is height where the scene has none.
pub(super) const DESKS: &[&str] = &["desk", "desktop", "workbench"];

/// Parts of the table that make a distance planar again ("further from the table's edge").
pub(super) const TABLE_PARTS: &[&str] =
    &["edge", "edges", "side", "sides", "corner", "corners", "end", "centre", "center", "middle"];

/// Distance words, read as height near the table: towards it (lower) and from it (higher).
pub(super) const TOWARD_THE_TABLE: &[&str] =
    &["closer", "nearer", "close", "hug", "hugging", "skim", "skimming", "graze", "grazing", "scrape", "scraping"];
pub(super) const FROM_THE_TABLE: &[&str] = &["further", "farther", "away", "off"];

/// Phrases that say one class whole, matched word for word ("take your time", "get a move on");
/// a negation before one turns it around ("don't take your time"). Not "ease off" or "ease
/// up", which also move away from or up to an object.
pub(super) const IDIOMS: &[(&[&str], CommandClass)] = &[
    (&["take", "your", "time"], CommandClass::Slower),
    (&["take", "our", "time"], CommandClass::Slower),
    (&["take", "it", "easy"], CommandClass::Slower),
    (&["hold", "your", "horses"], CommandClass::Slower),
    (&["easy", "does", "it"], CommandClass::Slower),
    (&["steady", "on"], CommandClass::Slower),
    (&["slow", "motion"], CommandClass::Slower),
    (&["snail's", "pace"], CommandClass::Slower),
    (&["off", "the", "gas"], CommandClass::Slower),
    (&["get", "a", "move", "on"], CommandClass::Faster),
    (&["chop", "chop"], CommandClass::Faster),
    (&["haven't", "got", "all", "day"], CommandClass::Faster),
    (&["not", "got", "all", "day"], CommandClass::Faster),
    (&["don't", "have", "all", "day"], CommandClass::Faster),
    (&["put", "your", "foot", "down"], CommandClass::Faster),
    (&["get", "cracking"], CommandClass::Faster),
    (&["shake", "a", "leg"], CommandClass::Faster),
    (&["make", "it", "snappy"], CommandClass::Faster),
    (&["pedal", "to", "the", "metal"], CommandClass::Faster),
];

/// Words that say how the robot moves now, so that the request is the other way ("it's
/// frantic" asks for slower, "this is sluggish" for faster): what each describes.
pub(super) const COMPLAINTS: &[(&str, CommandClass)] = &[
    ("frantic", CommandClass::Faster),
    ("hectic", CommandClass::Faster),
    ("manic", CommandClass::Faster),
    ("jerky", CommandClass::Faster),
    ("zippy", CommandClass::Faster),
    ("breakneck", CommandClass::Faster),
    ("sluggish", CommandClass::Slower),
    ("glacial", CommandClass::Slower),
    ("lethargic", CommandClass::Slower),
];

/// Words that end a negation's reach ("don't rush and go higher").
pub(super) const CONJUNCTIONS: &[&str] = &["and", "but", "or", "then", "yet", "plus"];

/// Words that make what follows (within [`STATE_REACH`] words) a description of how the robot
/// moves now rather than a request ("you're rushing", "this is painfully slow", "the path's
/// sitting high"): a plain cue there asks for the other way.
pub(super) const STATE: &[&str] = &[
    "you're", "youre", "it's", "that's", "we're", "path's", "arm's", "tool's", "robot's", "is", "are", "was", "looks",
    "seems", "feels", "sitting",
];

/// How many words after a [`STATE`] word a cue still describes the present motion.
pub(super) const STATE_REACH: usize = 3;

/// Nouns of a height ("reduce the height", "less altitude", "the height down").
pub(super) const HEIGHT_NOUNS: &[&str] = &["height", "altitude", "elevation", "headroom"];

/// Nouns of going higher or faster, which a word before them grows or shrinks ("cut the lift",
/// "reduce the haste") but a particle after them does not ("lift off" is not lower).
pub(super) const RISE_NOUNS: &[&str] = &["lift", "rise", "climb", "loft"];
pub(super) const RUSH_NOUNS: &[&str] = &["haste", "rush", "hurry"];

/// Nouns of a gap that are a height when "above" or "over" follows ("trim the gap above the jar").
pub(super) const GAP_NOUNS: &[&str] = &["clearance", "gap", "space", "margin"];

/// Nouns of the room kept around an object: a cue word in their phrase describes the room ("a
/// careful margin", "a gentle berth"), not the motion.
pub(super) const GAPS: &[&str] =
    &["clearance", "gap", "space", "margin", "room", "berth", "distance", "buffer", "cushion", "leeway"];

/// Words of manner that describe the noun after them ("a careful route") rather than the speed,
/// unless that noun is a speed ("a gentler pace").
pub(super) const MANNER: &[&str] = &[
    "careful", "cautious", "gentle", "gentler", "gentlest", "steady", "easy", "calm", "calmer", "relaxed", "delicate",
    "soft",
];

/// Nouns of a speed ("cut the speed", "the pace down").
pub(super) const SPEED_NOUNS: &[&str] = &["speed", "pace", "tempo", "velocity"];

/// Words that make a height or speed noun smaller ("reduce", "less", "shave … off", "the speed down").
pub(super) const LESS: &[&str] = &[
    "reduce", "reduced", "decrease", "cut", "lower", "lowered", "less", "lessen", "trim", "shave", "shrink",
    "minimise", "minimize", "slacken", "ease", "drop", "half", "smaller", "shorten", "tone", "down", "back", "off",
];

/// Words that make a height or speed noun larger ("increase", "more", "up the speed").
pub(super) const MORE: &[&str] = &[
    "increase", "more", "raise", "boost", "bump", "add", "extra", "full", "greater", "bigger", "up", "crank", "much",
    "top",
];

/// Words allowed between a [`LESS`] or [`MORE`] word and its noun ("shave a few centimetres off
/// the height", "ease up on the pace").
pub(super) const BETWEEN: &[&str] = &[
    "the",
    "a",
    "an",
    "your",
    "my",
    "its",
    "our",
    "this",
    "that",
    "it",
    "up",
    "on",
    "of",
    "off",
    "down",
    "bit",
    "little",
    "few",
    "lot",
    "touch",
    "tad",
    "notch",
    "couple",
    "some",
    "centimetres",
    "centimetre",
    "centimeters",
    "centimeter",
    "cm",
    "inch",
    "inches",
    "mm",
    "overall",
    "arm's",
    "path's",
    "tool's",
    "robot's",
];
