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
    "raising",
    "lifting",
    "climbing",
    "rising",
    "hovering",
    "soaring",
    "hoisting",
    "ascending",
    "ascent",
    "overhead",
    "skyward",
    "skywards",
    "lofty",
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
    "lowering",
    "sinking",
    "dipping",
    "ducking",
    "descent",
    "stoop",
    "crouch",
    "below",
    "underneath",
    "shallower",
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
    "slowest",
    "slowish",
    "unhurriedly",
    "lazily",
    "lazy",
    "patiently",
    "warily",
    "gradually",
    "amble",
    "ambling",
    "stroll",
    "strolling",
    "mosey",
    "tiptoe",
    "tiptoeing",
    "plod",
    "trundle",
    "decelerating",
    "linger",
    "lingering",
    "dwell",
    "loiter",
    "moderately",
    "deliberate",
    "deliberately",
    "measured",
    "easier",
    "slowed",
    "slowdown",
    "caution",
    "relax",
    "dither",
    "dithering",
    "faff",
    "faffing",
    "lollygag",
    "lollygagging",
    "dawdles",
    "dawdled",
    "crawls",
    "crawled",
    "plods",
    "plodding",
    "plodded",
    "moseying",
    "moseys",
    "hesitate",
    "hesitating",
    "idling",
    "treacle",
    "molasses",
    "tortoise",
    "sedately",
    "languid",
    "languidly",
    "languorous",
    "languorously",
    "ponderous",
    "ponderously",
    "stately",
    "dignified",
    "subdued",
    "genteel",
    "solemn",
    "solemnly",
    "solemnity",
    "funereal",
    "lazier",
    "loaf",
    "potter",
    "pottering",
    "dally",
    "dallying",
    "saunter",
    "sauntering",
    "shuffle",
    "trickle",
    "glacier",
    "snail",
    "sleepy",
    "downshift",
    "throttled",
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
    "fastest",
    "quickest",
    "hurried",
    "hurriedly",
    "speedily",
    "promptly",
    "sprint",
    "sprinting",
    "dash",
    "dashing",
    "scoot",
    "scurry",
    "hastily",
    "hasty",
    "zippier",
    "urgently",
    "asap",
    "accelerating",
    "quickening",
    "whizz",
    "whiz",
    "whizzing",
    "whizzes",
    "expedite",
    "hastened",
    "quickened",
    "accelerated",
    "sped",
    "speedup",
    "lively",
    "livelier",
    "energetically",
    "vigorously",
    "whoosh",
    "whooshed",
    "whooshing",
    "barrel",
    "barrelled",
    "barreled",
    "barrelling",
    "barreling",
    "hurtle",
    "hurtled",
    "hurtling",
    "careering",
    "careening",
    "flinging",
    "sharpish",
    "smartish",
    "liven",
    "sprinter",
    "sprinter's",
    "gallop",
    "galloping",
    "gallops",
    "frisky",
    "vroom",
    "rocket",
    "hustled",
    "hastiness",
];

/// Verbs of going fast only before a preposition of passing ("rip past the drill", "breeze by
/// the vase", "tearing along"; not "don't rip the bag").
pub(super) const FAST_BEFORE_A_PASS: &[&str] = &[
    "rip", "ripping", "rips", "tear", "tearing", "tears", "tore", "charge", "charging", "charges", "charged", "breeze",
    "breezing", "breezes", "breezed", "nip", "nipping", "nipped", "bomb", "bombing", "pelt", "pelting", "belt",
    "belting", "storm", "storming", "hare", "haring", "blast", "blasts", "blasting", "blasted", "whisk", "whisked",
    "whisking",
];

/// Verbs that turn a motion up or down like a dial ("crank it up", "dial it back", "tone that
/// down"): with a pronoun and a particle after them, a speed.
pub(super) const DIALS: &[&str] = &["crank", "turn", "dial", "ramp", "kick", "wind", "tone", "notch", "bump", "liven"];

/// Pronouns between a [`DIALS`] verb and its particle.
pub(super) const DIALED: &[&str] = &["it", "that", "this", "things", "everything"];

/// Words after "ease off" or "ease up" that make it slower ("ease up near the syrup", "ease off
/// past the sink"); before an object it moves away ("ease off the kettle").
pub(super) const AFTER_EASING: &[&str] =
    &["past", "through", "along", "across", "by", "near", "beside", "next", "alongside", "when", "while", "as"];

/// Pairs that say one class together, whatever their words say alone.
pub(super) const PAIRS: &[(&str, &str, CommandClass)] = &[
    ("slow", "down", CommandClass::Slower),
    ("slowing", "down", CommandClass::Slower),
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

/// Words of degree that turn the cues after them in their clause around, however many there
/// are ("not too slow" is faster).
pub(in crate::model) const NEGATING_DEGREES: &[&str] =
    &["too", "less", "painfully", "ridiculously", "annoyingly", "absurdly", "awfully"];

/// Words that make their whole clause a negation, wherever they stand ("hovering that high is
/// pointless").
pub(in crate::model) const POINTLESS: &[&str] = &[
    "pointless",
    "unnecessary",
    "needless",
    "overkill",
    "excessive",
    "useless",
    "killing",
    "waste",
    "wastes",
    "wasted",
    "wasteful",
];

/// Words after "why" that make a question a complaint ("why so low?").
pub(super) const COMPLAINING_WHY: &[&str] = &["so", "that", "such", "all"];

/// Words before a complaint word that make it a request ("make the arm more sluggish", "turn
/// sluggish near the lamp").
pub(super) const ASKING_FOR: &[&str] = &["more", "turn", "become", "get", "go", "be"];

/// Verbs of going or staying after which "above" asks for height ("stay above them").
pub(super) const ABOVE_VERBS: &[&str] =
    &["stay", "keep", "go", "pass", "travel", "remain", "move", "fly", "sail", "ride", "glide", "cruise"];

/// Prepositions after a gap noun ([`GAP_NOUNS`]) that make the gap a height ("more air under the
/// gripper", "less clearance above the jar").
pub(super) const GAP_PREPOSITIONS: &[&str] = &["above", "over", "under", "beneath", "below", "underneath"];

/// Words that turn the next cue of their clause around.
pub(in crate::model) const NEGATIONS: &[&str] =
    &["not", "no", "never", "don't", "dont", "stop", "without", "quit", "refrain", "cease", "fail"];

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

/// Verbs whose "up" completes them rather than asking for height ("tighten up around the cup",
/// "cosy up to the lamp").
pub(super) const UP_VERBS: &[&str] = &[
    "tighten", "cosy", "cozy", "snuggle", "sidle", "cuddle", "close", "line", "open", "free", "clean", "tidy", "wrap",
    "finish", "match", "liven", "buck", "sum", "shape", "catch", "heat", "warm", "bump",
];

/// Verbs whose "down" fastens rather than asks for height ("the trophy is bolted down").
pub(super) const DOWN_VERBS: &[&str] = &[
    "bolted", "bolt", "screwed", "screw", "nailed", "nail", "tied", "tie", "strapped", "strap", "pinned", "pin",
    "taped", "tape", "glued", "glue", "clamped", "clamp", "fastened", "fasten", "weighed", "weighted",
];

/// Words that open a question complaining about the motion when "have to" or "need to"
/// follows ("does it have to hover so high?").
pub(super) const COMPLAINING_QUESTIONS: &[&str] = &["does", "do", "did", "must"];

/// Phrases whose negation does not negate the request after them ("it wouldn't hurt to go
/// slower", "I don't mind if you speed up").
pub(in crate::model) const NOT_NEGATING: &[&[&str]] = &[
    &["wouldn't", "hurt"],
    &["won't", "hurt"],
    &["doesn't", "hurt"],
    &["can't", "hurt"],
    &["don't", "mind"],
    &["wouldn't", "mind"],
    &["don't", "forget"],
    &["no", "harm"],
    &["why", "don't"],
    &["why", "not"],
    &["is", "not", "on"],
    &["isn't", "on"],
    &["isn't", "wanted"],
    &["not", "wanted"],
];

/// Phrases after a cue that say it is not wanted, so negate their clause ("hurtling by the jar is
/// not on", "hastiness with the seedling isn't wanted", "careering past it will end badly").
pub(super) const UNWANTED: &[&[&str]] =
    &[&["is", "not", "on"], &["isn't", "on"], &["isn't", "wanted"], &["not", "wanted"], &["end", "badly"]];

/// Words before "near" or "close" that make them a distance ("too near the cup", "so close to
/// the lamp") rather than where a height or speed applies ("slow down near the cup").
pub(super) const DISTANCE_DEGREES: &[&str] = &["too", "so", "that", "as", "very"];

/// Prepositions after "speed" that make it a verb of going faster ("speed past the cup"), and
/// after "ease" or "inch" one of going slower ("ease past the cup").
pub(super) const SPEED_VERB_PREPOSITIONS: &[&str] = &["past", "through", "along", "across", "by", "over", "around"];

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
    (&["take", "its", "time"], CommandClass::Slower),
    (&["take", "care"], CommandClass::Slower),
    (&["with", "care"], CommandClass::Slower),
    (&["tread", "lightly"], CommandClass::Slower),
    (&["take", "their", "time"], CommandClass::Slower),
    (&["drag", "your", "feet"], CommandClass::Slower),
    (&["dragging", "your", "feet"], CommandClass::Slower),
    (&["drag", "its", "feet"], CommandClass::Slower),
    (&["take", "it", "easy"], CommandClass::Slower),
    (&["hold", "your", "horses"], CommandClass::Slower),
    (&["easy", "does", "it"], CommandClass::Slower),
    (&["steady", "on"], CommandClass::Slower),
    (&["slow", "motion"], CommandClass::Slower),
    (&["snail's", "pace"], CommandClass::Slower),
    (&["off", "the", "gas"], CommandClass::Slower),
    (&["get", "a", "move", "on"], CommandClass::Faster),
    (&["double", "time"], CommandClass::Faster),
    (&["chop", "chop"], CommandClass::Faster),
    (&["haven't", "got", "all", "day"], CommandClass::Faster),
    (&["not", "got", "all", "day"], CommandClass::Faster),
    (&["don't", "have", "all", "day"], CommandClass::Faster),
    (&["put", "your", "foot", "down"], CommandClass::Faster),
    (&["get", "cracking"], CommandClass::Faster),
    (&["shake", "a", "leg"], CommandClass::Faster),
    (&["make", "it", "snappy"], CommandClass::Faster),
    (&["pedal", "to", "the", "metal"], CommandClass::Faster),
    (&["baby", "steps"], CommandClass::Slower),
    (&["baby", "it"], CommandClass::Slower),
    (&["rein", "it", "in"], CommandClass::Slower),
    (&["rein", "in"], CommandClass::Slower),
    (&["mellow", "out"], CommandClass::Slower),
    (&["hang", "about"], CommandClass::Slower),
    (&["floor", "it"], CommandClass::Faster),
    (&["get", "a", "wiggle", "on"], CommandClass::Faster),
    (&["get", "on", "with", "it"], CommandClass::Faster),
    (&["give", "it", "some", "welly"], CommandClass::Faster),
    (&["in", "check"], CommandClass::Slower),
    (&["to", "a", "walk"], CommandClass::Slower),
    (&["walking", "pace"], CommandClass::Slower),
    (&["walking", "rate"], CommandClass::Slower),
    (&["low", "gear"], CommandClass::Slower),
    (&["first", "gear"], CommandClass::Slower),
    (&["granny", "gear"], CommandClass::Slower),
    (&["drop", "a", "gear"], CommandClass::Slower),
    (&["off", "the", "accelerator"], CommandClass::Slower),
    (&["off", "the", "throttle"], CommandClass::Slower),
    (&["twice", "as", "long"], CommandClass::Slower),
    (&["take", "longer"], CommandClass::Slower),
    (&["like", "the", "clappers"], CommandClass::Faster),
];

/// Verbs that hold a motion back when the motion, the arm or a pronoun follows ("temper that",
/// "throttle the arm", "moderate the motion", "tame it").
pub(super) const RESTRAINING: &[&str] = &["temper", "tame", "restrain", "moderate", "throttle", "curb"];

/// What a [`RESTRAINING`] verb holds back.
pub(super) const RESTRAINED: &[&str] =
    &["it", "that", "this", "things", "arm", "motion", "movement", "robot", "gripper", "arm's", "robot's"];

/// Words that say how the robot moves now, so that the request is the other way ("it's
/// frantic" asks for slower, "this is sluggish" for faster): what each describes.
pub(super) const COMPLAINTS: &[(&str, CommandClass)] = &[
    ("frantic", CommandClass::Faster),
    ("hectic", CommandClass::Faster),
    ("manic", CommandClass::Faster),
    ("jerky", CommandClass::Faster),
    ("zippy", CommandClass::Faster),
    ("breakneck", CommandClass::Faster),
    ("reckless", CommandClass::Faster),
    ("frenetic", CommandClass::Faster),
    ("whirlwind", CommandClass::Faster),
    ("sluggish", CommandClass::Slower),
    ("glacial", CommandClass::Slower),
    ("lethargic", CommandClass::Slower),
];

/// Words that end a negation's reach ("don't rush and go higher").
pub(in crate::model) const CONJUNCTIONS: &[&str] = &["and", "but", "or", "then", "yet", "plus"];

/// Words that make what follows (within [`STATE_REACH`] words) a description of how the robot
/// moves now rather than a request ("you're rushing", "this is painfully slow", "the path's
/// sitting high"): a plain cue there asks for the other way.
pub(in crate::model) const STATE: &[&str] = &[
    "you're", "youre", "it's", "that's", "we're", "path's", "arm's", "tool's", "robot's", "is", "are", "was", "looks",
    "seems", "feels", "sitting", "keeps",
];

/// How many words after a [`STATE`] word a cue still describes the present motion, not counting
/// the words of [`REACH_SKIPPED`] ("it's moving at a glacial crawl").
pub(in crate::model) const STATE_REACH: usize = 3;

/// Words of going and articles that do not count towards [`STATE_REACH`].
pub(super) const REACH_SKIPPED: &[&str] =
    &["moving", "going", "travelling", "traveling", "running", "doing", "at", "a", "an", "like", "such", "just"];

/// Subjects after which a cue in the past tense or the third person describes the motion
/// ("you rushed past the cup", "it plods past the stand"), unless a modal comes first ("could
/// you slow down").
pub(super) const SUBJECTS: &[&str] = &["it", "you"];

/// Verbs of going in the past tense that end in neither "ed" nor "s".
pub(super) const IRREGULAR_PAST: &[&str] = &["tore", "sped", "flew", "ran", "shot", "went", "drove", "swept", "crept"];

/// Nouns after a possessive like "arm's" that make it one ("the arm's motion unhurried"), not
/// "arm is" ("the arm's slow").
pub(super) const MOTION_NOUNS: &[&str] =
    &["motion", "motions", "movement", "movements", "route", "path", "progress", "travel", "trajectory", "way"];

/// Second words of a "why" question about the motion, which complains about it ("why does it
/// race past the caddy?", "why is it so slow?"); not "why not" or "why don't you".
pub(super) const WHY_ABOUT_THE_MOTION: &[&str] = &["does", "did", "do", "is", "are", "was", "were", "has", "it", "you"];

/// Nouns of a height ("reduce the height", "less altitude", "the height down").
pub(super) const HEIGHT_NOUNS: &[&str] = &["height", "altitude", "elevation", "headroom", "z"];

/// Nouns of going higher or faster, which a word before them grows or shrinks ("cut the lift",
/// "reduce the haste") but a particle after them does not ("lift off" is not lower).
pub(super) const RISE_NOUNS: &[&str] = &["lift", "rise", "climb", "loft"];
pub(super) const RUSH_NOUNS: &[&str] = &["haste", "rush", "hurry"];

/// Nouns of a gap that are a height when "above" or "over" follows ("trim the gap above the jar").
pub(super) const GAP_NOUNS: &[&str] = &["clearance", "gap", "space", "margin", "air", "daylight"];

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

/// Nouns of the time a motion takes: more of it is slower ("take more time by the jar", "in
/// half the time").
pub(super) const TIME_NOUNS: &[&str] = &["time", "duration"];

/// Words before a time noun that make it an occasion, not a duration ("bigger this time", "one
/// more time").
pub(super) const OCCASIONS: &[&str] = &["this", "that", "last", "next", "every", "each", "one", "first", "any", "once"];

/// Nouns of a speed ("cut the speed", "the pace down").
pub(super) const SPEED_NOUNS: &[&str] =
    &["speed", "pace", "tempo", "velocity", "feed", "feedrate", "override", "rate", "gait"];

/// Words that make a height or speed noun smaller ("reduce", "less", "shave … off", "the speed down").
pub(in crate::model) const LESS: &[&str] = &[
    "reduce",
    "reduced",
    "decrease",
    "cut",
    "lower",
    "lowered",
    "less",
    "lessen",
    "trim",
    "shave",
    "shrink",
    "minimise",
    "minimize",
    "slacken",
    "ease",
    "drop",
    "half",
    "smaller",
    "shorten",
    "tone",
    "down",
    "back",
    "off",
    "third",
    "thirds",
    "quarter",
    "quarters",
    "lose",
    "losing",
    "shed",
    "sacrifice",
    "minimal",
    "minimum",
    "diminish",
    "limit",
    "restrict",
    "mellow",
    "cap",
    "curb",
    "moderate",
    "temper",
    "dampen",
    "relax",
    "soften",
    "reducing",
    "decreasing",
    "lowering",
    "cutting",
    "trimming",
    "dropping",
    "easing",
    "limiting",
    "shorter",
    "narrower",
    "tighter",
    "lesser",
    "halve",
    "halving",
];

/// Words that make a height or speed noun larger ("increase", "more", "up the speed").
pub(in crate::model) const MORE: &[&str] = &[
    "increase",
    "more",
    "raise",
    "boost",
    "bump",
    "add",
    "extra",
    "full",
    "greater",
    "bigger",
    "up",
    "crank",
    "much",
    "top",
    "twice",
    "double",
    "times",
    "triple",
    "gain",
    "gaining",
    "maximise",
    "maximize",
    "maximum",
    "max",
    "amplify",
    "increasing",
    "raising",
    "boosting",
    "adding",
    "longer",
    "wider",
    "lengthen",
    "extend",
    "prolong",
];

/// Words allowed between a [`LESS`] or [`MORE`] word and its noun ("shave a few centimetres off
/// the height", "ease up on the pace").
pub(in crate::model) const BETWEEN: &[&str] = &[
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
    "current",
    "present",
    "usual",
    "normal",
    "default",
    "original",
    "max",
    "maximum",
    "by",
    "millimetres",
    "millimeters",
    "metres",
    "meters",
    "traverse",
];
