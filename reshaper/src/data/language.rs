//! Command classes, intensities, the command grammar and the object-name vocabulary.
//!
//! Commands come from a compositional grammar: *frames* (sentence shapes such as
//! `(stay|pass|go|…) {cmp} (closer to|nearer to|nearer) the {obj}`) whose alternation groups
//! expand into *surface patterns* (every fixed word chosen), each with at most one intensity slot
//! (`{cmp}` "a bit" / "" / "much", `{more}` "a bit more" / "more" / "much more", …), the object
//! `{obj}` and the direction `{dir}`. On top come politeness forms ("please …", "could you …",
//! "would you mind" + gerund, "…, thanks"). The frames cover the paper's templates, paraphrases,
//! object-first word order ("the cup, stay away from it"), negations ("don't get so close to the
//! cup" is further, "not so far from the cup" is closer) and direction synonyms ("bear left",
//! "drift forward", "further back").
//!
//! The training grammar is here; the held-out grammar, with its own verbs, intensity words and
//! politeness forms, is in `heldout_phrasing.rs` and says the phrasing split and half the novel
//! split. The novel split also uses the object names of every tenth ImageNet class (class id ≡ 7
//! mod 10) that no other class shares.

use std::fmt;

use rand::Rng;
use rand::seq::IndexedRandom;
use serde::{Deserialize, Serialize};

use super::heldout_phrasing::held_out_grammar;
use super::motion_phrasing::motion_training_grammar;
use super::probe_phrasing::probe_grammar;
use crate::frame::Point2;

/// What a command asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CommandClass {
    /// Pass closer to the target object.
    Closer,
    /// Pass further from the target object.
    Further,
    /// Move the path towards the operator's left, model (-1, 0).
    Left,
    /// Towards the operator's right, model (1, 0).
    Right,
    /// Towards the operator's front, model (0, 1).
    Front,
    /// Towards the operator's back, model (0, -1).
    Back,
    /// Raise the path: overall, or over a named object.
    Higher,
    /// Lower the path (never below an object's top where it passes over one, nor the table's band).
    Lower,
    /// Move more slowly: overall, or near a named object.
    Slower,
    /// Move faster: overall, or near a named object (as far as the robot's limits allow).
    Faster,
}

/// Which part of a motion a command class changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Channel {
    /// The path in the table's plane (the reshaping transformer's classes).
    Plane,
    /// The tool's height along the path.
    Height,
    /// The speed along the path.
    Speed,
}

impl CommandClass {
    /// Every class, in index order: the planar ones first, then height and speed.
    pub const ALL: [CommandClass; 10] = {
        let mut all = [CommandClass::Closer; 10];
        let mut i = 0;
        while i < all.len() {
            all[i] = if i < 6 { CommandClass::PLANAR[i] } else { CommandClass::MOTION[i - 6] };
            i += 1;
        }
        all
    };

    /// The planar classes, in index order: the ones the dataset's paths and the reshaping
    /// transformer know (a planar-only intent probe reads these).
    pub const PLANAR: [CommandClass; 6] = [
        CommandClass::Closer,
        CommandClass::Further,
        CommandClass::Left,
        CommandClass::Right,
        CommandClass::Front,
        CommandClass::Back,
    ];

    /// The height and speed classes.
    pub const MOTION: [CommandClass; 4] =
        [CommandClass::Higher, CommandClass::Lower, CommandClass::Slower, CommandClass::Faster];

    /// The class's index in [`CommandClass::ALL`] (the dataset's `class` array).
    pub fn index(self) -> u32 {
        CommandClass::ALL.iter().position(|c| *c == self).unwrap_or(0) as u32
    }

    /// The class with this index.
    pub fn from_index(index: u32) -> Option<CommandClass> {
        CommandClass::ALL.get(index as usize).copied()
    }

    /// The lower-case name ("closer").
    pub fn name(self) -> &'static str {
        match self {
            CommandClass::Closer => "closer",
            CommandClass::Further => "further",
            CommandClass::Left => "left",
            CommandClass::Right => "right",
            CommandClass::Front => "front",
            CommandClass::Back => "back",
            CommandClass::Higher => "higher",
            CommandClass::Lower => "lower",
            CommandClass::Slower => "slower",
            CommandClass::Faster => "faster",
        }
    }

    /// Whether the command must name a target object (closer and further); height and speed
    /// commands may name one ("higher over the bottle") or not ("a bit slower").
    pub fn has_target(self) -> bool {
        matches!(self, CommandClass::Closer | CommandClass::Further)
    }

    /// The direction in the model frame, for direction classes.
    pub fn direction(self) -> Option<Point2> {
        match self {
            CommandClass::Left => Some([-1.0, 0.0]),
            CommandClass::Right => Some([1.0, 0.0]),
            CommandClass::Front => Some([0.0, 1.0]),
            CommandClass::Back => Some([0.0, -1.0]),
            _ => None,
        }
    }

    /// The part of the motion the class changes.
    pub fn channel(self) -> Channel {
        match self {
            CommandClass::Higher | CommandClass::Lower => Channel::Height,
            CommandClass::Slower | CommandClass::Faster => Channel::Speed,
            _ => Channel::Plane,
        }
    }
}

impl fmt::Display for CommandClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(self.name())
    }
}

/// How strongly a command asks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Intensity {
    /// "a bit", "a little": weight 0.4.
    ABit,
    /// No intensity word: weight 1.0.
    Normal,
    /// "much", "a lot", "far": weight 2.0.
    Much,
}

impl Intensity {
    /// Every intensity, weakest first.
    pub const ALL: [Intensity; 3] = [Intensity::ABit, Intensity::Normal, Intensity::Much];

    /// The weight of the semantic cost (the paper's 0.7 / 1.0 / 1.5, spread to 0.4 / 1.0 / 2.0
    /// in generator 2 so the metric effects are about 2–3, 4–6 and 7–10 cm).
    pub fn weight(self) -> f64 {
        match self {
            Intensity::ABit => 0.4,
            Intensity::Normal => 1.0,
            Intensity::Much => 2.0,
        }
    }

    /// The snake-case name ("a_bit").
    pub fn name(self) -> &'static str {
        match self {
            Intensity::ABit => "a_bit",
            Intensity::Normal => "normal",
            Intensity::Much => "much",
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The grammar engine, shared by the training grammar below and the held-out grammar in
// `heldout_phrasing.rs`.
// ---------------------------------------------------------------------------------------------

/// Which command classes a frame can say.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Classes {
    /// Closer only.
    Closer,
    /// Further only.
    Further,
    /// Every direction class; `{dir}` is the class's name.
    Directions,
    /// Left and right only (`{dir}` is "left" or "right").
    LeftRight,
    /// One class only (its own direction words are in the pattern).
    Only(CommandClass),
}

impl Classes {
    fn says(self, class: CommandClass) -> bool {
        match self {
            Classes::Closer => class == CommandClass::Closer,
            Classes::Further => class == CommandClass::Further,
            Classes::Directions => class.direction().is_some(),
            Classes::LeftRight => matches!(class, CommandClass::Left | CommandClass::Right),
            Classes::Only(only) => class == only,
        }
    }
}

/// Which politeness forms a frame takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Politeness {
    /// Every prefix ("please", "could you", "would you mind" + gerund, …) and suffix.
    Full,
    /// Only the "please"-like prefixes and the suffixes (negations: "please don't …").
    Light,
    /// Only suffixes (object-first word order, bare phrases).
    SuffixOnly,
}

/// One frame of a grammar: a pattern with alternation groups `(a|b|)` (an empty alternative makes
/// the group optional), placeholders `{obj}`, `{dir}` and at most one intensity slot `{name}`
/// (a name of the grammar's slot table).
#[derive(Debug, Clone, Copy)]
pub(super) struct Frame {
    pub(super) id: &'static str,
    pub(super) classes: Classes,
    pub(super) pattern: &'static str,
    pub(super) politeness: Politeness,
    /// The one intensity the frame says when its words fix it ("don't come anywhere near").
    pub(super) fixed: Option<Intensity>,
}

pub(super) const fn frame(id: &'static str, classes: Classes, pattern: &'static str, politeness: Politeness) -> Frame {
    Frame { id, classes, pattern, politeness, fixed: None }
}

/// An intensity slot's words: (intensity, words).
pub(super) type SlotWords = &'static [(Intensity, &'static str)];

/// A whole grammar's words.
#[derive(Debug)]
pub(super) struct GrammarSpec {
    pub(super) frames: &'static [Frame],
    /// Intensity slots by placeholder name.
    pub(super) slots: &'static [(&'static str, SlotWords)],
    /// Prefixes that need the pattern to start with a verb ("could you"); `true` when the verb
    /// becomes a gerund ("would you mind staying …").
    pub(super) verb_prefixes: &'static [(&'static str, bool)],
    /// Prefixes that go before anything imperative, negations included ("please").
    pub(super) light_prefixes: &'static [&'static str],
    /// Suffixes (", please", " thanks").
    pub(super) suffixes: &'static [&'static str],
    /// Whether the phrases are reserved for held-out evaluation.
    pub(super) held_out: bool,
}

/// One concrete surface pattern: a frame with every fixed-word choice made; only the object,
/// the direction and the intensity words are left to fill.
#[derive(Debug, Clone)]
pub(super) struct Pattern {
    pub(super) id: String,
    pub(super) frame: usize,
    pub(super) text: String,
    /// Index into the grammar's slot table.
    pub(super) slot: Option<usize>,
}

/// A grammar with every frame expanded into its surface patterns.
#[derive(Debug)]
pub(super) struct Grammar {
    pub(super) spec: &'static GrammarSpec,
    pub(super) patterns: Vec<Pattern>,
    /// Pattern indices per frame.
    pub(super) by_frame: Vec<Vec<usize>>,
}

/// Expands the alternation groups of `pattern` into every surface form, in order.
pub(super) fn expand(pattern: &str) -> Vec<String> {
    let mut forms = vec![String::new()];
    let mut rest = pattern;
    while !rest.is_empty() {
        if let Some(inner) = rest.strip_prefix('(') {
            let close = inner.find(')').expect("an alternation group is closed");
            let options: Vec<&str> = inner[..close].split('|').collect();
            forms = forms.iter().flat_map(|form| options.iter().map(move |o| format!("{form}{o}"))).collect();
            rest = &inner[close + 1..];
        } else {
            let next = rest.find('(').unwrap_or(rest.len());
            for form in &mut forms {
                form.push_str(&rest[..next]);
            }
            rest = &rest[next..];
        }
    }
    forms.into_iter().map(|f| tidy(&f)).collect()
}

/// Single spaces, no space before a comma, trimmed.
pub(super) fn tidy(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ").replace(" ,", ",")
}

impl Grammar {
    pub(super) fn build(spec: &'static GrammarSpec) -> Grammar {
        let mut patterns = Vec::new();
        let mut by_frame = Vec::new();
        for (index, frame) in spec.frames.iter().enumerate() {
            let mut mine = Vec::new();
            for (k, text) in expand(frame.pattern).into_iter().enumerate() {
                let slot = spec.slots.iter().position(|(name, _)| text.contains(&format!("{{{name}}}")));
                mine.push(patterns.len());
                patterns.push(Pattern { id: format!("{}#{k}", frame.id), frame: index, text, slot });
            }
            by_frame.push(mine);
        }
        Grammar { spec, patterns, by_frame }
    }

    /// Whether `frame` can say `intensity`.
    fn frame_says(&self, frame: usize, intensity: Intensity) -> bool {
        let f = &self.spec.frames[frame];
        match f.fixed {
            Some(fixed) => fixed == intensity,
            None => {
                let slot = self.patterns[self.by_frame[frame][0]].slot;
                intensity == Intensity::Normal || slot.is_some()
            }
        }
    }

    /// The politeness forms (prefix, gerund, suffix) `pattern` takes, the plain form first.
    fn politeness_forms(&self, pattern: &Pattern) -> Vec<(&'static str, bool, &'static str)> {
        let spec = self.spec;
        let frame = &spec.frames[pattern.frame];
        let mut prefixes: Vec<(&'static str, bool)> = vec![("", false)];
        if frame.politeness != Politeness::SuffixOnly {
            prefixes.extend(spec.light_prefixes.iter().map(|p| (*p, false)));
        }
        if frame.politeness == Politeness::Full {
            let first = pattern.text.split(' ').next().unwrap_or("");
            for &(prefix, gerund) in spec.verb_prefixes {
                if !gerund || gerund_of(first).is_some() {
                    prefixes.push((prefix, gerund));
                }
            }
        }
        let mut forms = Vec::new();
        for &(prefix, gerund) in &prefixes {
            for suffix in std::iter::once(&"").chain(spec.suffixes) {
                let doubled = prefix.contains("please") && suffix.contains("please");
                if !doubled {
                    forms.push((prefix, gerund, *suffix));
                }
            }
        }
        forms
    }

    /// Every word sequence of the grammar: each pattern with its slot words filled in every way,
    /// and every politeness form, as space-padded lower-case text (placeholders as `obj` and
    /// `dir`).
    pub(super) fn word_sequences(&self) -> Vec<String> {
        let mut texts = Vec::new();
        for pattern in &self.patterns {
            let (name, fills): (&str, Vec<&str>) = match pattern.slot {
                Some(slot) => (self.spec.slots[slot].0, self.spec.slots[slot].1.iter().map(|(_, w)| *w).collect()),
                None => ("", vec![""]),
            };
            for fill in fills {
                let text = pattern.text.replace(&format!("{{{name}}}"), fill);
                texts.push(text.replace(['{', '}', ','], " "));
            }
        }
        let spec = self.spec;
        for prefix in spec.light_prefixes.iter().chain(spec.verb_prefixes.iter().map(|(p, _)| p)) {
            texts.push(format!(" {prefix} "));
        }
        for suffix in spec.suffixes {
            texts.push(format!(" {} ", suffix.replace(',', " ")));
        }
        texts.into_iter().map(|t| format!(" {} ", t.split_whitespace().collect::<Vec<_>>().join(" "))).collect()
    }

    /// Whether the pattern `template` (a [`Phrase::template`]) has the object slot.
    pub(super) fn names_object(&self, template: &str) -> bool {
        self.patterns.iter().any(|p| p.id == template && p.text.contains("{obj}"))
    }

    /// Distinct surface patterns without politeness forms.
    pub(super) fn pattern_count(&self) -> usize {
        self.patterns.iter().map(|p| p.text.as_str()).collect::<std::collections::HashSet<_>>().len()
    }

    /// Distinct surface patterns counting every politeness form as its own pattern.
    pub(super) fn polite_pattern_count(&self) -> usize {
        self.patterns.iter().map(|p| self.politeness_forms(p).len()).sum()
    }

    /// A sentence for `class` at `intensity` about `object`: a frame that can say both uniformly,
    /// one of its patterns uniformly, the plain form 60 % of the time and otherwise a random
    /// politeness form.
    pub(super) fn phrase(&self, rng: &mut impl Rng, class: CommandClass, intensity: Intensity, object: &str) -> Phrase {
        let frames: Vec<usize> = (0..self.spec.frames.len())
            .filter(|&f| self.spec.frames[f].classes.says(class) && self.frame_says(f, intensity))
            .collect();
        let frame = *frames.choose(rng).expect("every class and intensity has a frame");
        let pattern = &self.patterns[*self.by_frame[frame].choose(rng).expect("a frame has patterns")];
        let word = match pattern.slot {
            Some(slot) => {
                let options: Vec<&str> =
                    self.spec.slots[slot].1.iter().filter(|(i, _)| *i == intensity).map(|(_, w)| *w).collect();
                *options.choose(rng).expect("every slot has words for every intensity")
            }
            None => "",
        };
        let mut text = pattern.text.clone();
        if let Some(slot) = pattern.slot {
            text = text.replace(&format!("{{{}}}", self.spec.slots[slot].0), word);
        }
        let text = text.replace("{obj}", object).replace("{dir}", class.name());
        let mut text = tidy(&text);
        if !rng.random_bool(0.6) {
            let forms = self.politeness_forms(pattern);
            let &(prefix, gerund, suffix) = forms.choose(rng).expect("the plain form exists");
            if gerund {
                let (first, rest) = text.split_once(' ').unwrap_or((text.as_str(), ""));
                let first = gerund_of(first).unwrap_or(first);
                text = tidy(&format!("{prefix} {first} {rest}{suffix}"));
            } else {
                text = tidy(&format!("{prefix} {text}{suffix}"));
            }
        }
        Phrase { text, template: pattern.id.clone(), novel_phrasing: self.spec.held_out }
    }
}

/// The "-ing" form of the verbs that begin imperative patterns.
const GERUNDS: &[(&str, &str)] = &[
    ("approach", "approaching"),
    ("avoid", "avoiding"),
    ("back", "backing"),
    ("bear", "bearing"),
    ("brush", "brushing"),
    ("come", "coming"),
    ("curve", "curving"),
    ("cut", "cutting"),
    ("drift", "drifting"),
    ("drive", "driving"),
    ("ease", "easing"),
    ("favor", "favoring"),
    ("favour", "favouring"),
    ("get", "getting"),
    ("give", "giving"),
    ("go", "going"),
    ("head", "heading"),
    ("hug", "hugging"),
    ("keep", "keeping"),
    ("lean", "leaning"),
    ("leave", "leaving"),
    ("maintain", "maintaining"),
    ("move", "moving"),
    ("nudge", "nudging"),
    ("pass", "passing"),
    ("prefer", "preferring"),
    ("pull", "pulling"),
    ("push", "pushing"),
    ("run", "running"),
    ("shave", "shaving"),
    ("shift", "shifting"),
    ("skim", "skimming"),
    ("stay", "staying"),
    ("steer", "steering"),
    ("swing", "swinging"),
    ("tuck", "tucking"),
    ("turn", "turning"),
    ("veer", "veering"),
    ("walk", "walking"),
    ("arc", "arcing"),
    ("stick", "sticking"),
    ("cling", "clinging"),
    ("hold", "holding"),
    ("bring", "bringing"),
    ("draw", "drawing"),
    ("take", "taking"),
    ("narrow", "narrowing"),
    ("shrink", "shrinking"),
    ("reduce", "reducing"),
    ("tighten", "tightening"),
    ("widen", "widening"),
    ("increase", "increasing"),
    ("retreat", "retreating"),
    ("use", "using"),
    ("follow", "following"),
    ("sidle", "sidling"),
    ("edge", "edging"),
    ("inch", "inching"),
    ("creep", "creeping"),
    ("scoot", "scooting"),
    ("slide", "sliding"),
    ("swerve", "swerving"),
    ("shun", "shunning"),
    ("dodge", "dodging"),
    ("sidestep", "sidestepping"),
    ("skirt", "skirting"),
    ("cosy", "cosying"),
    ("snuggle", "snuggling"),
    ("close", "closing"),
    ("crowd", "crowding"),
    ("shadow", "shadowing"),
];

fn gerund_of(verb: &str) -> Option<&'static str> {
    GERUNDS.iter().find(|(v, _)| *v == verb).map(|(_, g)| *g)
}

// ---------------------------------------------------------------------------------------------
// The training grammar (training, validation and test splits; half the novel split).
// ---------------------------------------------------------------------------------------------

use Classes::{Closer as C, Directions as D, Further as F, LeftRight as LR};
use Politeness::{Full, Light, SuffixOnly};

const fn fixed(mut frame: Frame, intensity: Intensity) -> Frame {
    frame.fixed = Some(intensity);
    frame
}

/// Before a comparative: "{a bit} closer", "{much} further"; nothing for normal.
pub(super) const CMP: SlotWords = &[
    (Intensity::ABit, "a bit"),
    (Intensity::ABit, "a little"),
    (Intensity::ABit, "slightly"),
    (Intensity::ABit, "a tad"),
    (Intensity::ABit, "just a bit"),
    (Intensity::ABit, "a little bit"),
    (Intensity::Normal, ""),
    (Intensity::Much, "much"),
    (Intensity::Much, "a lot"),
    (Intensity::Much, "far"),
    (Intensity::Much, "a good deal"),
    (Intensity::Much, "lots"),
];

/// A quantity of "more": "{a little more} room"; "more" for normal.
pub(super) const MORE: SlotWords = &[
    (Intensity::ABit, "a bit more"),
    (Intensity::ABit, "a little more"),
    (Intensity::ABit, "slightly more"),
    (Intensity::ABit, "a tad more"),
    (Intensity::Normal, "more"),
    (Intensity::Much, "much more"),
    (Intensity::Much, "a lot more"),
    (Intensity::Much, "far more"),
    (Intensity::Much, "lots more"),
    (Intensity::Much, "plenty more"),
];

/// A quantity of "less": "leave the cup {a bit less} room"; "less" for normal.
pub(super) const LESS: SlotWords = &[
    (Intensity::ABit, "a bit less"),
    (Intensity::ABit, "a little less"),
    (Intensity::ABit, "slightly less"),
    (Intensity::Normal, "less"),
    (Intensity::Much, "much less"),
    (Intensity::Much, "a lot less"),
    (Intensity::Much, "far less"),
];

/// After the phrase: "hug the cup {a bit}"; nothing for normal.
pub(super) const TRAIL: SlotWords = &[
    (Intensity::ABit, "a bit"),
    (Intensity::ABit, "a little"),
    (Intensity::ABit, "slightly"),
    (Intensity::ABit, "a tad"),
    (Intensity::ABit, "just a little"),
    (Intensity::Normal, ""),
    (Intensity::Much, "a lot"),
    (Intensity::Much, "by a wide margin"),
    (Intensity::Much, "by a lot"),
];

/// After an article, before a comparative: "a {much} bigger distance"; nothing for normal.
const ART: SlotWords = &[
    (Intensity::ABit, "slightly"),
    (Intensity::ABit, "marginally"),
    (Intensity::Normal, ""),
    (Intensity::Much, "much"),
    (Intensity::Much, "far"),
    (Intensity::Much, "very much"),
];

/// Before a direction: "move {a bit} to the left", "bear {hard} left"; nothing for normal.
const ADV: SlotWords = &[
    (Intensity::ABit, "a bit"),
    (Intensity::ABit, "a little"),
    (Intensity::ABit, "slightly"),
    (Intensity::ABit, "a tad"),
    (Intensity::ABit, "just a bit"),
    (Intensity::Normal, ""),
    (Intensity::Much, "far"),
    (Intensity::Much, "well"),
    (Intensity::Much, "a lot"),
    (Intensity::Much, "much further"),
];

/// Before a bare "left" / "right": "bear {slightly} left", "veer {hard} right".
const TURN: SlotWords = &[
    (Intensity::ABit, "slightly"),
    (Intensity::ABit, "a little"),
    (Intensity::ABit, "a bit"),
    (Intensity::ABit, "gently"),
    (Intensity::Normal, ""),
    (Intensity::Much, "hard"),
    (Intensity::Much, "sharply"),
    (Intensity::Much, "far"),
];

const TRAINING_FRAMES: &[Frame] = &[
    // Closer.
    frame(
        "closer/comparative",
        C,
        "(stay|pass|go|move|drive|walk|get|come|keep|run) {cmp} (closer to|nearer to|nearer) the {obj}",
        Full,
    ),
    frame(
        "closer/distance",
        C,
        "(keep|maintain) a {art} (smaller|shorter|tighter) (distance|gap) from the {obj}",
        Full,
    ),
    frame(
        "closer/hug",
        C,
        "(hug|skim|shave|brush past|brush by|pass close by|cut close to|tuck in by) the {obj} {trail}",
        Full,
    ),
    frame("closer/approach", C, "approach the {obj} {cmp} (more closely|closer)", Full),
    frame("closer/less-room", C, "(leave|give) the {obj} {less} (room|space|clearance|berth)", Full),
    frame("closer/tighter", C, "(swing|pass|curve|cut|go) {cmp} (tighter|closer) (around|past) the {obj}", Full),
    frame("closer/towards", C, "(lean|drift|move|pull) {more} (towards|toward) the {obj}", Full),
    frame("closer/bare", C, "{cmp} (closer|nearer) to the {obj}", SuffixOnly),
    frame("closer/object-first", C, "the {obj}, (get|go|come|stay|move) {cmp} closer to it", SuffixOnly),
    frame("closer/object-first-hug", C, "the {obj}, (hug|approach) it {trail}", SuffixOnly),
    frame("closer/free-to", C, "(you can|feel free to) (get|go|pass) {cmp} closer to the {obj}", SuffixOnly),
    frame("closer/not-so-far", C, "(don't|do not) stay so far (from|away from) the {obj}", Light),
    frame("closer/not-so-far-bare", C, "not so far (from|away from) the {obj}", SuffixOnly),
    frame("closer/not-such-distance", C, "(don't|do not) keep (such a|so much) distance from the {obj}", Light),
    frame("closer/stop-avoiding", C, "stop (avoiding|keeping away from|shying away from) the {obj}", Light),
    frame("closer/too-far", C, "you are too far (from|away from) the {obj}", SuffixOnly),
    // Further.
    frame(
        "further/comparative",
        F,
        "(stay|pass|go|move|drive|walk|get|keep|run) {cmp} (further away from|farther away from|further from|farther from) the {obj}",
        Full,
    ),
    frame("further/distance", F, "(keep|maintain) a {art} (bigger|larger|wider) (distance|gap) from the {obj}", Full),
    frame("further/berth", F, "give the {obj} a {art} wider berth", Full),
    frame("further/steer-clear", F, "(steer|keep|stay) clear of the {obj} {trail}", Full),
    frame(
        "further/away",
        F,
        "(avoid|stay away from|keep away from|back off from|get away from|keep off) the {obj} {trail}",
        Full,
    ),
    frame("further/more-room", F, "(give|leave) the {obj} {more} (room|space|clearance|berth)", Full),
    frame("further/keep-more", F, "keep {more} (space|distance|room) from the {obj}", Full),
    frame("further/wider", F, "(swing|pass|curve|go|arc) {cmp} wider (around|of|past) the {obj}", Full),
    frame("further/pull-away", F, "(pull|ease|move|back) {cmp} away from the {obj}", Full),
    frame("further/bare", F, "{cmp} (further|farther) (away from|from) the {obj}", SuffixOnly),
    frame(
        "further/object-first",
        F,
        "the {obj}, (stay|keep|move|get) {cmp} (further|farther) away from it",
        SuffixOnly,
    ),
    frame(
        "further/object-first-avoid",
        F,
        "the {obj}, (avoid|steer clear of|stay away from|keep away from) it {trail}",
        SuffixOnly,
    ),
    frame("further/dont-get-close", F, "(don't|do not) (get|go|come) (so close to|too close to|near) the {obj}", Light),
    fixed(
        frame("further/anywhere-near", F, "(don't|do not) (come|get|go) anywhere near the {obj}", Light),
        Intensity::Much,
    ),
    frame("further/not-so-close", F, "not (so|that|this) close to the {obj}", SuffixOnly),
    frame("further/stop-hugging", F, "stop (hugging|brushing past|skimming|cutting so close to) the {obj}", Light),
    frame("further/dont-hug", F, "(don't|do not) (hug|brush past) the {obj}", Light),
    frame("further/too-close", F, "you are too close to the {obj}", SuffixOnly),
    // Directions ({dir} is left, right, front or back).
    frame("direction/paper-stay", D, "stay on the {dir}", Full),
    frame("direction/paper-go", D, "go to the {dir}", Full),
    frame("direction/paper-bare", D, "{dir}", SuffixOnly),
    frame("direction/bare-trailing", D, "{dir} {trail}", SuffixOnly),
    frame("direction/more-to", D, "{more} to the {dir}", SuffixOnly),
    frame(
        "direction/move",
        D,
        "(move|go|shift|drift|swing|bear|veer|head|pass|ease) {adv} (to the|towards the|toward the|over to the) {dir}",
        Full,
    ),
    frame(
        "direction/shift-path",
        D,
        "(shift|nudge|move|push|swing) the (path|route) {adv} (to the|towards the) {dir}",
        Full,
    ),
    frame("direction/keep-side", D, "(keep to|stay on) the {dir} side", Full),
    frame("direction/keep-more", D, "(keep|stay) {more} to the {dir} (side|)", Full),
    frame("direction/favour", D, "(favour|favor|prefer|hug) the {dir} (side|) {trail}", Full),
    frame("direction/should", D, "the (path|route) should (go|be|run) {more} to the {dir}", SuffixOnly),
    frame("direction/turn", LR, "(bear|veer|turn|swing|keep|go) {turn} {dir}", Full),
    frame(
        "direction/forward",
        Classes::Only(CommandClass::Front),
        "(move|go|shift|drift|head|push|ease|nudge) {adv} (forward|forwards|toward the front|towards the front)",
        Full,
    ),
    frame(
        "direction/further-forward",
        Classes::Only(CommandClass::Front),
        "(stay|keep|go|move) {cmp} further forward",
        Full,
    ),
    frame(
        "direction/backward",
        Classes::Only(CommandClass::Back),
        "(move|go|shift|drift|pull|ease|nudge) {adv} (back|backward|backwards|toward the back|towards the back)",
        Full,
    ),
    frame("direction/further-back", Classes::Only(CommandClass::Back), "(stay|keep|go|move) {cmp} further back", Full),
];

static TRAINING_SPEC: GrammarSpec = GrammarSpec {
    frames: TRAINING_FRAMES,
    slots: &[
        ("cmp", CMP),
        ("more", MORE),
        ("less", LESS),
        ("trail", TRAIL),
        ("art", ART),
        ("adv", ADV),
        ("turn", TURN),
    ],
    verb_prefixes: &[("could you", false), ("can you", false), ("could you please", false), ("would you mind", true)],
    light_prefixes: &["please"],
    suffixes: &[", please", " please", ", thanks", " thanks", ", thank you"],
    held_out: false,
};

/// The training grammar, expanded once.
pub(super) fn training_grammar() -> &'static Grammar {
    static GRAMMAR: std::sync::OnceLock<Grammar> = std::sync::OnceLock::new();
    GRAMMAR.get_or_init(|| Grammar::build(&TRAINING_SPEC))
}

/// A command sentence and how it was made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Phrase {
    /// The command text.
    pub text: String,
    /// The surface pattern's id ("further/steer-clear#2"; held-out ones start "heldout/").
    pub template: String,
    /// Whether it comes from the held-out phrasing grammar.
    pub novel_phrasing: bool,
}

/// Which grammar a sentence comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phrasing {
    /// The training grammar (training, validation and test splits).
    Training,
    /// The held-out grammar ([`super::heldout_phrasing`]; the phrasing split).
    HeldOut,
}

/// How many templates each grammar has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct TemplateCounts {
    /// Training frames (a sentence shape with its alternation groups).
    pub training_frames: usize,
    /// Distinct training surface patterns: a frame with every fixed word chosen (verb,
    /// preposition, noun), before the object, direction and intensity words are filled in and
    /// without politeness forms.
    pub training_patterns: usize,
    /// The same, counting each politeness form ("please …", "could you …", "…, thanks") of a
    /// pattern as its own pattern.
    pub training_patterns_with_politeness: usize,
    /// Held-out frames.
    pub held_out_frames: usize,
    /// Distinct held-out surface patterns (without politeness forms).
    pub held_out_patterns: usize,
}

/// The template counts of both grammars (the lead prints them in `eval` and the README).
pub fn template_counts() -> TemplateCounts {
    let (training, held_out) = (training_grammar(), held_out_grammar());
    TemplateCounts {
        training_frames: training.spec.frames.len(),
        training_patterns: training.pattern_count(),
        training_patterns_with_politeness: training.polite_pattern_count(),
        held_out_frames: held_out.spec.frames.len(),
        held_out_patterns: held_out.pattern_count(),
    }
}

/// Every word the reshaper's command reading was fitted on: the words of the training grammar,
/// the probe grammar and the height and speed training grammar (verbs, prepositions, intensity
/// words, politeness forms) and the four direction names; lower case, sorted, each once, without
/// object names.
pub fn command_words() -> Vec<String> {
    let mut words: std::collections::BTreeSet<String> =
        CommandClass::PLANAR[2..].iter().map(|c| c.name().to_string()).collect();
    for grammar in [training_grammar(), probe_grammar(), motion_training_grammar()] {
        for text in grammar.word_sequences() {
            for word in text.split(|c: char| !c.is_alphanumeric() && c != '\'') {
                let word = word.trim_matches('\'');
                if !word.is_empty() && word != "obj" && word != "dir" {
                    words.insert(word.to_string());
                }
            }
        }
    }
    words.into_iter().collect()
}

/// Distinct training surface patterns, without politeness forms (see [`TemplateCounts`]).
pub fn training_template_count() -> usize {
    training_grammar().pattern_count()
}

/// Writes command sentences from the grammars.
#[derive(Debug, Clone, Copy, Default)]
pub struct LabelGenerator;

impl LabelGenerator {
    /// A sentence saying `class` at `intensity` about `object` (ignored for directions). With
    /// `allow_novel`, the held-out grammar is used about half the time; without it, never.
    pub fn phrase(
        &self,
        rng: &mut impl Rng,
        class: CommandClass,
        intensity: Intensity,
        object: &str,
        allow_novel: bool,
    ) -> Phrase {
        let phrasing = if allow_novel && rng.random_bool(0.5) { Phrasing::HeldOut } else { Phrasing::Training };
        self.phrase_in(rng, phrasing, class, intensity, object)
    }

    /// A sentence from the chosen grammar.
    pub fn phrase_in(
        &self,
        rng: &mut impl Rng,
        phrasing: Phrasing,
        class: CommandClass,
        intensity: Intensity,
        object: &str,
    ) -> Phrase {
        let grammar = match phrasing {
            Phrasing::Training => training_grammar(),
            Phrasing::HeldOut => held_out_grammar(),
        };
        grammar.phrase(rng, class, intensity, object)
    }

    /// The id of every surface pattern of both grammars, with whether it is held out.
    pub fn templates(&self) -> Vec<(&'static str, bool)> {
        [training_grammar(), held_out_grammar()]
            .into_iter()
            .flat_map(|g| g.patterns.iter().map(move |p| (p.id.as_str(), g.spec.held_out)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::*;

    #[test]
    fn phrases_without_novel_allowed_never_use_novel_phrasing() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..4000 {
            let class = *CommandClass::PLANAR.choose(&mut rng).unwrap();
            let intensity = *Intensity::ALL.choose(&mut rng).unwrap();
            let phrase = LabelGenerator.phrase(&mut rng, class, intensity, "teapot", false);
            assert!(!phrase.novel_phrasing, "{phrase:?}");
            assert!(!phrase.template.starts_with("heldout/"), "{phrase:?}");
            check_phrase(&phrase.text, class);
        }
    }

    /// Says the right object or direction word, and no other direction's word.
    fn check_phrase(text: &str, class: CommandClass) {
        assert!(!text.contains("  ") && !text.is_empty() && !text.contains('{'), "{text}");
        assert!(!text.contains(['(', ')', '|']), "{text}");
        let words: Vec<&str> = text.split(|c: char| !c.is_alphanumeric()).collect();
        let says = |w: &[&str]| words.iter().any(|x| w.contains(x));
        let of = |c: CommandClass| -> &[&str] {
            match c {
                CommandClass::Left => &["left", "leftward", "leftwards"],
                CommandClass::Right => &["right", "rightward", "rightwards"],
                CommandClass::Front => &["front", "forward", "forwards", "ahead", "onward"],
                CommandClass::Back => &["back", "backward", "backwards", "rear", "rearward", "rearwards"],
                _ => &[],
            }
        };
        if class.has_target() {
            assert!(text.contains("teapot"), "{text}");
            for other in &CommandClass::PLANAR[2..] {
                if *other != CommandClass::Back {
                    assert!(!says(of(*other)), "{class}: {text}");
                }
            }
        } else {
            assert!(says(of(class)), "{class}: {text}");
            assert!(!text.contains("teapot"), "{text}");
            for other in &CommandClass::PLANAR[2..] {
                if *other != class {
                    assert!(!says(of(*other)), "{class}: {text}");
                }
            }
        }
    }

    #[test]
    fn held_out_phrases_are_well_formed_and_marked() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        for _ in 0..3000 {
            let class = *CommandClass::PLANAR.choose(&mut rng).unwrap();
            let intensity = *Intensity::ALL.choose(&mut rng).unwrap();
            let phrase = LabelGenerator.phrase_in(&mut rng, Phrasing::HeldOut, class, intensity, "teapot");
            assert!(phrase.novel_phrasing && phrase.template.starts_with("heldout/"));
            check_phrase(&phrase.text, class);
        }
    }

    #[test]
    fn no_phrase_doubles_an_article_or_an_intensity_word() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        for _ in 0..5000 {
            let class = *CommandClass::PLANAR.choose(&mut rng).unwrap();
            let intensity = *Intensity::ALL.choose(&mut rng).unwrap();
            let text = LabelGenerator.phrase(&mut rng, class, intensity, "cup", true).text;
            assert!(
                !text.contains("a a ")
                    && !text.contains("more more")
                    && !text.contains("more less")
                    && !text.contains("please please")
                    && !text.contains("please, please")
                    && !text.contains("please would")
                    && !text.contains(" ,"),
                "{text}"
            );
        }
    }

    #[test]
    fn intensity_words_match_the_intensity() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let soft = [
            "a bit",
            "a little",
            "slightly",
            "a tad",
            "marginally",
            "gently",
            "somewhat",
            "a smidge",
            "a hair",
            "mildly",
        ];
        let strong = [
            "much",
            "a lot",
            "far ",
            "far,",
            "lots",
            "a good deal",
            "plenty",
            "by a wide margin",
            "well",
            "hard",
            "sharply",
            "anywhere near",
            "way",
            "loads",
            "heaps",
            "considerably",
            "mile",
            "massively",
        ];
        for _ in 0..3000 {
            let class = *CommandClass::PLANAR.choose(&mut rng).unwrap();
            let allow_novel = rng.random_bool(0.5);
            let a_bit = LabelGenerator.phrase(&mut rng, class, Intensity::ABit, "cup", allow_novel);
            assert!(soft.iter().any(|w| a_bit.text.contains(w)), "{a_bit:?}");
            let much = LabelGenerator.phrase(&mut rng, class, Intensity::Much, "cup", allow_novel);
            let text = format!("{} ", much.text);
            assert!(strong.iter().any(|w| text.contains(w)), "{much:?}");
        }
    }

    #[test]
    fn the_training_grammar_has_at_least_300_distinct_patterns_and_no_duplicate() {
        let counts = template_counts();
        assert!(counts.training_patterns >= 300, "{counts:?}");
        assert_eq!(training_template_count(), counts.training_patterns);
        assert!(counts.training_patterns_with_politeness > counts.training_patterns);
        for grammar in [training_grammar(), held_out_grammar(), probe_grammar()] {
            assert_eq!(grammar.pattern_count(), grammar.patterns.len(), "a duplicate pattern");
            let ids: std::collections::HashSet<&str> = grammar.patterns.iter().map(|p| p.id.as_str()).collect();
            assert_eq!(ids.len(), grammar.patterns.len());
            for pattern in &grammar.patterns {
                let frame = &grammar.spec.frames[pattern.frame];
                let slots =
                    grammar.spec.slots.iter().filter(|(name, _)| pattern.text.contains(&format!("{{{name}}}"))).count();
                assert!(slots <= 1, "{}", pattern.text);
                let has_obj = pattern.text.contains("{obj}");
                let has_dir = pattern.text.contains("{dir}");
                match frame.classes {
                    Classes::Closer | Classes::Further => assert!(has_obj && !has_dir),
                    Classes::Directions | Classes::LeftRight => assert!(has_dir && !has_obj),
                    Classes::Only(_) => assert!(!has_dir && !has_obj),
                }
            }
            for (name, words) in grammar.spec.slots {
                for intensity in Intensity::ALL {
                    assert!(words.iter().any(|(i, _)| *i == intensity), "{name} {intensity:?}");
                }
            }
            for class in CommandClass::PLANAR {
                for intensity in Intensity::ALL {
                    assert!(
                        (0..grammar.spec.frames.len())
                            .any(|f| grammar.spec.frames[f].classes.says(class) && grammar.frame_says(f, intensity)),
                        "no frame for {class} {intensity:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn would_you_mind_takes_a_gerund() {
        let mut rng = ChaCha8Rng::seed_from_u64(12);
        let mut seen = 0;
        for _ in 0..4000 {
            let class = *CommandClass::PLANAR.choose(&mut rng).unwrap();
            let text = LabelGenerator.phrase(&mut rng, class, Intensity::Normal, "cup", false).text;
            if let Some(rest) = text.strip_prefix("would you mind ") {
                let verb = rest.split(' ').next().unwrap();
                assert!(verb.ends_with("ing"), "{text}");
                seen += 1;
            }
        }
        assert!(seen > 10);
    }

    #[test]
    fn alternation_groups_expand_in_order_with_optional_parts() {
        assert_eq!(
            expand("(stay|go) on the {dir} (side|)"),
            vec!["stay on the {dir} side", "stay on the {dir}", "go on the {dir} side", "go on the {dir}"]
        );
    }
}
