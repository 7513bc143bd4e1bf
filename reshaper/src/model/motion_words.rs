//! The height or speed change a command's words ask for, read from an operator's everyday
//! vocabulary rather than the training grammars: cue words per class ("hoist", "dip",
//! "dawdle", "hurry"), cue pairs ("slow down", "speed up", "cut the speed"), and a negation or
//! "too" before a cue in its clause turning it around ("don't rush" → slower, "way too low" →
//! higher).
//!
//! A height or speed noun takes its sense from the word that grows or shrinks it ("reduce the
//! clearance above the jar", "turn the speed down"), idioms say their class whole ("take your
//! time", "get a move on"), and a cue in a description of the present motion asks for the other
//! way ("you're rushing", "this is painfully slow", "you're way up in the air").
//!
//! It only ever adds a reading the motion probe missed: a command whose words also say a planar
//! direction or distance ("left", "closer", "away from") is left to the probes, and so is one
//! whose cues disagree.

pub(super) mod cues;

use self::cues::*;
use super::naming::{
    TABLE_SURFACES, TOPS, TOUCHING, agreed, can_name_a_thing, clauses, is_bystander, names_a_thing, object_phrases,
    words,
};
use super::numbers::{SETTING_WORDS, percent_at};
use crate::data::CommandClass;

/// Whether the table is what the words before `rest` are about: the first of `rest` that is
/// not an article, a preposition or a particle is a table word ([`TABLE_SURFACES`], [`DESKS`])
/// ending its noun phrase
/// ("closer to the table", "further up off the counter"; not "closer to the cup on the table"
/// or "hug the ground beetle"), and no word of the scene's `label_words` ("the desk" is an
/// object in a scene with a desk on the table).
fn table_follows(rest: &[&str], label_words: &[String]) -> bool {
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
        "around",
        "near",
        "past",
        "over",
        "above",
        "beside",
    ];
    let Some(at) = rest.iter().position(|w| !SKIPPED.contains(w)) else { return false };
    let word = rest[at];
    let table = (TABLE_SURFACES.contains(&word) || DESKS.contains(&word)) && !label_words.iter().any(|w| w == word);
    table && rest.get(at + 1).is_none_or(|next| AFTER_A_NOUN.contains(next))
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

/// Whether `word` negates what follows it ("not", "don't", "never").
pub(super) fn is_negation(word: &str) -> bool {
    NEGATIONS.contains(&word) || word.ends_with("n't")
}

/// Whether a clause is negated after its negation `word` (with `previous` before it), when it
/// was `negated` before: two negations cancel ("I don't see why you couldn't go higher", "don't
/// fail to keep clear"), but a "no", "not" or "never" right after another only repeats it ("no
/// not so high").
pub(super) fn negated_by(negated: bool, previous: Option<&str>, word: &str) -> bool {
    let repeated = previous.is_some_and(is_negation) && ["no", "not", "never"].contains(&word);
    repeated || !negated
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

/// The class a height or speed noun at `at` asks for when `grows` it or not, if `words[at]` is
/// one ("gap" only with a preposition of height after it, which it then uses; the nouns of
/// going higher or faster only when a word before them, not a particle after them, grows or
/// shrinks them); with the index of the last word it used.
fn quantity_class(words: &[&str], at: usize, grows: bool, by_particle: bool) -> Option<(CommandClass, usize)> {
    let word = words.get(at)?;
    let gap_height = GAP_NOUNS.contains(word) && words.get(at + 1).is_some_and(|w| GAP_PREPOSITIONS.contains(w));
    let (rise, rush) = (!by_particle && RISE_NOUNS.contains(word), !by_particle && RUSH_NOUNS.contains(word));
    let (more, less) = if HEIGHT_NOUNS.contains(word) || gap_height || rise {
        (CommandClass::Higher, CommandClass::Lower)
    } else if SPEED_NOUNS.contains(word) || rush {
        (CommandClass::Faster, CommandClass::Slower)
    } else if TIME_NOUNS.contains(word) && !by_particle {
        (CommandClass::Slower, CommandClass::Faster)
    } else {
        return None;
    };
    Some((if grows { more } else { less }, if gap_height { at + 1 } else { at }))
}

/// A height or speed noun grown or shrunk at `index`: by the word there ("reduce the height",
/// "ease up on the pace") or by a particle or an adjective of amount after the noun there ("the
/// speed down", "speed it up", "the speed minimal"); the class and the index of the last word it used.
fn quantity_at(words: &[&str], index: usize) -> Option<(CommandClass, usize)> {
    let word = words[index];
    if LESS.contains(&word) || MORE.contains(&word) {
        let between = |word: &str| BETWEEN.contains(&word) || word.chars().all(|c| c.is_ascii_digit());
        let noun = (index + 1..words.len()).find(|&at| !between(words[at]))?;
        // "make the gap bigger this time", "one more time".
        let occasion = |at: usize| at.checked_sub(1).is_some_and(|before| OCCASIONS.contains(&words[before]));
        if TIME_NOUNS.contains(&words[noun]) && (occasion(noun) || occasion(index)) {
            return None;
        }
        // A particle after the noun says which way ("crank the pace down").
        if let Some(found) = quantity_at(words, noun) {
            return Some(found);
        }
        if let Some(found) = quantity_class(words, noun, MORE.contains(&word), false) {
            return Some(found);
        }
    }
    let particle = if words.get(index + 1) == Some(&"it") { index + 2 } else { index + 1 };
    let grows = match words.get(particle) {
        Some(&("up" | "maximal" | "maximum" | "plus")) => true,
        Some(&("down" | "back" | "off" | "minimal" | "minimum" | "minus")) => false,
        _ => return None,
    };
    quantity_class(words, index, grows, true).map(|(class, _)| (class, particle))
}

/// The idiom starting at `index` of `words`, with its length.
fn idiom_at(words: &[&str], index: usize) -> Option<(CommandClass, usize)> {
    IDIOMS.iter().find(|(idiom, _)| words[index..].starts_with(idiom)).map(|&(idiom, class)| (class, idiom.len()))
}

/// The speed a setting at `index` asks for ("drop to 30 percent", "run at 200 percent"): slower
/// under a hundred (or the percentage it goes from: "from 50% to 80%" is faster), faster over;
/// with the index of the word after it.
fn speed_setting_at(words: &[&str], index: usize) -> Option<(Option<CommandClass>, usize)> {
    if !SETTING_WORDS.contains(&words[index]) || words.iter().any(|w| HEIGHT_NOUNS.contains(w)) {
        return None;
    }
    let (percent, next) = percent_at(words, index + 1)?;
    let from = (0..index).rev().find(|&at| words[at] == "from").and_then(|at| percent_at(words, at + 1));
    let reference = from.map_or(100.0, |(percent, _)| percent);
    let class = if percent < reference {
        Some(CommandClass::Slower)
    } else {
        (percent > reference).then_some(CommandClass::Faster)
    };
    Some((class, next))
}

/// A motion held back at `index` ("temper that", "throttle the arm", "moderate the motion"): the
/// index after what it holds back.
fn restrained_at(words: &[&str], index: usize) -> Option<usize> {
    if !RESTRAINING.contains(&words[index]) {
        return None;
    }
    let object = if words.get(index + 1) == Some(&"the") { index + 2 } else { index + 1 };
    words.get(object).is_some_and(|w| RESTRAINED.contains(w)).then_some(object + 1)
}

/// A dial turned at `index` ("crank it up", "dial it back", "tone that down") or an easing
/// before a place on the path ("ease up near the syrup"): the class and the index after it.
fn dial_at(words: &[&str], index: usize) -> Option<(CommandClass, usize)> {
    let (word, next) = (words[index], words.get(index + 1).copied());
    if word == "ease" && matches!(next, Some("off" | "up")) {
        return words
            .get(index + 2)
            .is_some_and(|w| AFTER_EASING.contains(w))
            .then_some((CommandClass::Slower, index + 2));
    }
    if !DIALS.contains(&word) || !next.is_some_and(|w| DIALED.contains(&w)) {
        return None;
    }
    match words.get(index + 2) {
        Some(&"up") => Some((CommandClass::Faster, index + 3)),
        Some(&("down" | "back")) => Some((CommandClass::Slower, index + 3)),
        _ => None,
    }
}

/// What a clause's words say as they are read: a class, nothing, or a planar command (the
/// whole command is then left to the probes).
enum Reading {
    Class(CommandClass),
    Nothing,
    Planar,
}

/// One clause being read word by word.
struct ClauseReader<'a> {
    words: Vec<&'a str>,
    /// Words of the command's object phrases that can name an object.
    phrase_words: &'a [&'a str],
    /// The words of the scene's object labels, lower case.
    label_words: &'a [String],
    /// The clause names a part of the table, so distance to it is planar.
    table_parts: bool,
    /// The clause has a height cue, so "closer" there says no planar direction.
    has_height_cue: bool,
    /// The clause is about speed, so its height cues are speed ("keep the speed low").
    about_speed: bool,
    /// A negation earlier in the clause, since its last conjunction (or a word that negates
    /// the whole clause, [`POINTLESS`], or a complaining question: "does it have to ...").
    negated: bool,
    /// Where the last [`STATE`] word was.
    state_at: Option<usize>,
}

impl<'a> ClauseReader<'a> {
    fn new(words: Vec<&'a str>, phrase_words: &'a [&'a str], label_words: &'a [String]) -> Self {
        let table_parts = words.iter().any(|w| TABLE_PARTS.contains(w));
        let has_height_cue = words
            .iter()
            .any(|w| !PARTICLES.contains(w) && matches!(cue(w), Some(CommandClass::Higher | CommandClass::Lower)));
        let about_speed = words.iter().any(|w| SPEED_NOUNS.contains(w))
            || (0..words.len()).any(|at| speed_setting_at(&words, at).is_some());
        let complaining_question = words.first().is_some_and(|w| COMPLAINING_QUESTIONS.contains(w))
            && words.windows(2).any(|pair| ["have", "has", "need", "needs"].contains(&pair[0]) && pair[1] == "to");
        // "why does it race past the caddy?", "why's it charging past the tap?"
        let complaining_why = match words.as_slice() {
            [first, ..] if ["why's", "whys"].contains(first) => true,
            [first, second, ..] => *first == "why" && WHY_ABOUT_THE_MOTION.contains(second),
            _ => false,
        };
        let unwanted = (0..words.len()).any(|at| UNWANTED.iter().any(|phrase| words[at..].starts_with(phrase)));
        let negated =
            complaining_question || complaining_why || unwanted || words.iter().any(|w| POINTLESS.contains(w));
        Self { words, phrase_words, label_words, table_parts, has_height_cue, about_speed, negated, state_at: None }
    }

    /// The classes the clause's words ask for, in order; `None` when it is a planar command.
    fn read(mut self) -> Option<Vec<CommandClass>> {
        let mut classes = Vec::new();
        let mut index = 0;
        while index < self.words.len() {
            let (reading, next) = self.read_at(index);
            match reading {
                Reading::Class(class) => classes.push(class),
                Reading::Nothing => {}
                Reading::Planar => return None,
            }
            index = next;
        }
        Some(classes)
    }

    /// `class` turned around after a negation (which holds to the clause's end or the next
    /// conjunction: "don't lift it so high" is lower twice over).
    fn negate(&self, class: CommandClass) -> Reading {
        Reading::Class(if self.negated { opposite(class) } else { class })
    }

    /// What the words from `index` say, and the index of the next word to read.
    fn read_at(&mut self, index: usize) -> (Reading, usize) {
        if let Some(read) = self.read_phrase_at(index) {
            return read;
        }
        // After the pairs: "throttle it back" is one.
        if let Some(next) = restrained_at(&self.words, index) {
            return (self.negate(CommandClass::Slower), next);
        }
        if let Some(next) = self.read_grammar_at(index) {
            return (Reading::Nothing, next);
        }
        self.read_word_at(index)
    }

    /// An idiom, a height or speed noun grown or shrunk, or a pair starting at `index`, and the
    /// index of the next word to read.
    fn read_phrase_at(&self, index: usize) -> Option<(Reading, usize)> {
        let words = &self.words;
        if let Some((class, length)) = idiom_at(words, index) {
            // As a cue: "the arm is going like the clappers" describes it.
            return Some((self.cue_reading(index, class), index + length));
        }
        if let Some((class, last)) = quantity_at(words, index) {
            return Some((self.negate(class), last + 1));
        }
        if let Some((class, next)) = speed_setting_at(words, index) {
            return Some((class.map_or(Reading::Nothing, |class| self.negate(class)), next));
        }
        if let Some((class, next)) = dial_at(words, index) {
            return Some((self.negate(class), next));
        }
        let word = words[index];
        let next = words[index + 1..].iter().position(|w| !FILLERS.contains(w)).map(|at| index + 1 + at)?;
        let &(_, _, class) = PAIRS.iter().find(|(first, second, _)| *first == word && *second == words[next])?;
        // "slow it down", "throttle it back": the particle belongs to the pair.
        let last = if words.get(next + 1).is_some_and(|w| PARTICLES.contains(w)) { next + 1 } else { next };
        Some((self.negate(class), last + 1))
    }

    /// A word at `index` that changes how the clause's later cues read (a negation, a
    /// conjunction, a description of the present motion); the index of the next word to read.
    fn read_grammar_at(&mut self, index: usize) -> Option<usize> {
        let words = &self.words;
        let word = words[index];
        let (previous, next_word) = (index.checked_sub(1).map(|at| words[at]), words.get(index + 1).copied());
        if (word == "rather" && next_word == Some("than")) || (word == "instead" && next_word == Some("of")) {
            self.negated = true;
            return Some(index + 2);
        }
        if let Some(phrase) = NOT_NEGATING.iter().find(|phrase| words[index..].starts_with(phrase)) {
            return Some(index + phrase.len());
        }
        let complaining_why = word == "why" && next_word.is_some_and(|w| COMPLAINING_WHY.contains(&w));
        if NEGATING_DEGREES.contains(&word) || complaining_why {
            self.negated = true;
            return Some(index + 1);
        }
        let avoid_doing = word == "avoid" && next_word.is_some_and(|w| w.ends_with("ing") || cue(w).is_some());
        if is_negation(word) || avoid_doing {
            self.negated = negated_by(self.negated, previous, word);
            return Some(index + 1);
        }
        if CONJUNCTIONS.contains(&word) {
            // Cues of one class joined by a conjunction share their negation ("no need to go so
            // slowly and gingerly"; not "don't rush and slow down").
            let joins_cues = previous.and_then(cue).is_some_and(|class| next_word.and_then(cue) == Some(class));
            self.negated &= joins_cues;
            return Some(index + 1);
        }
        // "the vise is low" describes the vise, not the motion.
        let after_an_object = previous.is_some_and(|w| self.phrase_words.contains(&w) && !is_bystander(w));
        // "the arm's motion" is the arm's, not "the arm is".
        let possessive = word.ends_with("'s")
            && next_word
                .is_some_and(|w| MOTION_NOUNS.contains(&w) || SPEED_NOUNS.contains(&w) || HEIGHT_NOUNS.contains(&w));
        if STATE.contains(&word) && !after_an_object && !possessive {
            self.state_at = Some(index);
            return Some(index + 1);
        }
        None
    }

    /// A complaint, a planar word or a cue at `index`, and the index of the next word to read.
    fn read_word_at(&self, index: usize) -> (Reading, usize) {
        let words = &self.words;
        let word = words[index];
        let (previous, next_word) = (index.checked_sub(1).map(|at| words[at]), words.get(index + 1).copied());
        if let Some(&(_, described)) = COMPLAINTS.iter().find(|(complaint, _)| *complaint == word) {
            // "make the arm more sluggish" asks for what the word describes.
            let asked = previous.is_some_and(|w| ASKING_FOR.contains(&w));
            return (Reading::Class(if asked { described } else { opposite(described) }), index + 1);
        }
        // "stay well clear above the burner".
        if word == "clear" && next_word.is_some_and(|w| ["above", "over"].contains(&w)) {
            return (self.cue_reading(index, CommandClass::Higher), index + 2);
        }
        let table_cue = self.table_cue(index);
        // "your approach" is a noun, not a planar verb.
        let a_noun = word == "approach" && previous.is_some_and(|w| ["your", "the", "my"].contains(&w));
        let ignored = table_cue.is_some() || (self.has_height_cue && DISTANCE.contains(&word)) || a_noun;
        let near_by_degree =
            ["near", "close"].contains(&word) && previous.is_some_and(|w| DISTANCE_DEGREES.contains(&w));
        if (PLANAR.contains(&word) || near_by_degree) && !ignored {
            return (Reading::Planar, index + 1);
        }
        let toward_an_object = PARTICLES.contains(&word) && next_word.is_some_and(|w| TOWARD_AN_OBJECT.contains(&w));
        // "tighten up around the cup", "so the camera can keep up", "bolted down".
        let up_of_a_verb =
            word == "up" && previous.is_some_and(|w| UP_VERBS.contains(&w) || (w == "keep" && next_word.is_none()));
        let down_of_a_verb = word == "down" && previous.is_some_and(|w| DOWN_VERBS.contains(&w));
        if self.phrase_words.contains(&word) || toward_an_object || up_of_a_verb || down_of_a_verb {
            return (Reading::Nothing, index + 1);
        }
        let Some(class) = table_cue.or_else(|| self.cue_at(index)) else { return (Reading::Nothing, index + 1) };
        (self.cue_reading(index, class), index + 1)
    }

    /// The class the word at `index` asks for, alone or with its neighbours: touching an
    /// object's top is lower ("skim the top of the jar"), "above" after a verb of going is
    /// higher ("stay above them"), "speed" before a preposition is faster ("speed past the
    /// cup"; not "the speed over the cup") and "ease" or "inch" slower ("ease past the cup").
    fn cue_at(&self, index: usize) -> Option<CommandClass> {
        let words = &self.words;
        let word = words[index];
        let (previous, next_word) = (index.checked_sub(1).map(|at| words[at]), words.get(index + 1).copied());
        let touches_a_top = || words[index + 1..].iter().take(4).any(|w| TOPS.contains(&w.trim_end_matches("'s")));
        if TOUCHING.contains(&word) && touches_a_top() {
            return Some(CommandClass::Lower);
        }
        if word == "above" && previous.is_some_and(|w| ABOVE_VERBS.contains(&w)) {
            return Some(CommandClass::Higher);
        }
        let verb_of_speed = next_word.is_some_and(|w| SPEED_VERB_PREPOSITIONS.contains(&w))
            && previous.is_none_or(|w| !FILLERS.contains(&w));
        match word {
            // "within easy reach" is a distance.
            "easy" if next_word == Some("reach") => None,
            "speed" if verb_of_speed => Some(CommandClass::Faster),
            // "rip past the drill", "barrel on past it", "tearing along".
            fast if FAST_BEFORE_A_PASS.contains(&fast) && (verb_of_speed || next_word == Some("on")) => {
                Some(CommandClass::Faster)
            }
            "ease" if verb_of_speed => Some(CommandClass::Slower),
            // Not "an inch over the cup".
            "inch" if verb_of_speed && next_word != Some("over") && previous.is_none_or(|w| w != "an") => {
                Some(CommandClass::Slower)
            }
            _ => cue(word),
        }
    }

    /// Height from distance to the table at `index` ("closer to the table" is lower), if any.
    fn table_cue(&self, index: usize) -> Option<CommandClass> {
        let word = self.words[index];
        if self.table_parts || !table_follows(&self.words[index + 1..], self.label_words) {
            None
        } else if TOWARD_THE_TABLE.contains(&word) {
            Some(CommandClass::Lower)
        } else if FROM_THE_TABLE.contains(&word) {
            Some(CommandClass::Higher)
        } else {
            None
        }
    }

    /// What the cue of `class` at `index` asks for: as a speed in a clause about speed, turned
    /// around after a negation or in a description of the present motion ("you're rushing");
    /// with "enough" after it, only after a negation ("not high enough").
    fn cue_reading(&self, index: usize, class: CommandClass) -> Reading {
        let class = match class {
            CommandClass::Higher if self.about_speed => CommandClass::Faster,
            CommandClass::Lower if self.about_speed => CommandClass::Slower,
            other => other,
        };
        if self.words.get(index + 1) == Some(&"enough") {
            return if self.negated { Reading::Class(class) } else { Reading::Nothing };
        }
        let word = self.words[index];
        let comparative = word.ends_with("er");
        let reach = |at: usize| index - at - self.words[at..index].iter().filter(|w| REACH_SKIPPED.contains(w)).count();
        let described_state = self
            .state_at
            .is_some_and(|at| reach(at) <= STATE_REACH && !comparative && !self.words[at..index].contains(&"to"));
        // "you rushed past the cup", "it plods past the stand": a subject opening the clause (or
        // after a conjunction) and a verb in the past or the third person.
        let conjugated = word.ends_with("ed") || word.ends_with('s') || IRREGULAR_PAST.contains(&word);
        let subject_opens = index.checked_sub(1).is_some_and(|at| {
            SUBJECTS.contains(&self.words[at])
                && at.checked_sub(1).is_none_or(|before| CONJUNCTIONS.contains(&self.words[before]))
        });
        let described = described_state || (conjugated && subject_opens);
        Reading::Class(if self.negated || described { opposite(class) } else { class })
    }
}

/// The words these readers know as cues, idioms and the nouns they grow or shrink.
pub(super) fn vocabulary() -> impl Iterator<Item = &'static str> {
    let lists = [HIGHER, LOWER, SLOWER, FASTER, FAST_BEFORE_A_PASS, DIALS, RESTRAINING, SPEED_NOUNS, HEIGHT_NOUNS];
    let phrases = IDIOMS.iter().flat_map(|(idiom, _)| idiom.iter().copied());
    let pairs = PAIRS.iter().flat_map(|(first, second, _)| [*first, *second]);
    let complaints = COMPLAINTS.iter().map(|(word, _)| *word);
    lists.into_iter().chain([GAP_NOUNS, LESS, MORE]).flatten().copied().chain(phrases).chain(pairs).chain(complaints)
}

/// The height or speed class `command`'s words ask for in a scene with objects `labels`; `None`
/// when they ask for none, for more than one, or also say a planar direction or distance
/// (outside a pair: "throttle back").
pub fn motion_class_from_words(command: &str, labels: &[&str]) -> Option<CommandClass> {
    let label_words: Vec<String> = labels.iter().flat_map(|label| words(label)).collect();
    // Words of an object phrase name the object ("the race car", "the disc brake", "the
    // drop"; a cue word heading its phrase only where a label has it: not "the load anywhere
    // low"), words of a gap's phrase describe the gap
    // ("a careful margin"), and a manner word
    // describes its noun unless that is a speed ("a cautious route", but "a gentler pace"); not
    // an adverb after the name ("past the iron quickly") nor words that name no object ("at a
    // crawl", "a slow pass").
    let phrases = object_phrases(command);
    let known = label_words.as_slice();
    let phrase_words: Vec<&str> = phrases
        .iter()
        .flat_map(|phrase| {
            let head = phrase.last().map_or("", String::as_str);
            let whole = names_a_thing(phrase) || GAPS.contains(&head);
            let manner_described = !SPEED_NOUNS.contains(&head);
            phrase.iter().map(String::as_str).filter(move |word| {
                let a_label_word = cue(word).is_none() || *word != head || known.iter().any(|w| w == word);
                let named = whole && !word.ends_with("ly") && can_name_a_thing(word) && a_label_word;
                named || (manner_described && MANNER.contains(word))
            })
        })
        .collect();
    let mut classes = Vec::new();
    for clause in clauses(command) {
        let words: Vec<&str> = clause.iter().map(String::as_str).collect();
        classes.extend(ClauseReader::new(words, &phrase_words, &label_words).read()?);
    }
    agreed(classes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::naming::assert_reads;

    /// Asserts that each command's words, in a scene without labels, ask for its class.
    fn assert_read_as<const N: usize>(cases: [(&str, CommandClass); N]) {
        assert_reads(|command| motion_class_from_words(command, &[]), cases);
    }

    #[test]
    fn everyday_words_say_their_height_or_speed() {
        assert_read_as([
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
        ]);
    }

    #[test]
    fn a_height_or_speed_noun_takes_its_sense_from_what_grows_or_shrinks_it() {
        assert_read_as([
            ("reduce the clearance above the jar a little", CommandClass::Lower),
            ("shave a few centimetres off the height over the holder", CommandClass::Lower),
            ("less altitude please", CommandClass::Lower),
            ("bring the height down by the can", CommandClass::Lower),
            ("a bit more headroom over the lamp", CommandClass::Higher),
            ("turn the speed down a notch", CommandClass::Slower),
            ("ease up on the pace near the pot", CommandClass::Slower),
            ("dial the speed back a touch", CommandClass::Slower),
            ("up the tempo", CommandClass::Faster),
            ("speed it up", CommandClass::Faster),
            ("don't cut the speed", CommandClass::Faster),
            ("the speed is way too high", CommandClass::Slower),
        ]);
    }

    #[test]
    fn idioms_complaints_and_descriptions_of_the_present_motion_ask_the_other_way() {
        assert_read_as([
            ("take your time around the tulips", CommandClass::Slower),
            ("hold your horses", CommandClass::Slower),
            ("hit the brakes near the lamp", CommandClass::Slower),
            ("ease off the gas a little", CommandClass::Slower),
            ("let's do this one at a crawl", CommandClass::Slower),
            ("we haven't got all day", CommandClass::Faster),
            ("get a move on", CommandClass::Faster),
            ("don't take your time", CommandClass::Faster),
            ("you're rushing, take it slow", CommandClass::Slower),
            ("this is painfully slow", CommandClass::Faster),
            ("it's a bit frantic, bring the speed down", CommandClass::Slower),
            ("way too sluggish, speed the arm up", CommandClass::Faster),
            ("you're way up in the air, come down", CommandClass::Lower),
            ("the path's sitting high, shave a bit off", CommandClass::Lower),
            ("skim just above the pot instead of sailing way up there", CommandClass::Lower),
            ("graze the top of the vase rather than towering over it", CommandClass::Lower),
            ("you're not going high enough", CommandClass::Higher),
            ("don't lift it so high over the cup", CommandClass::Lower),
            ("don't dip so low near the lamp", CommandClass::Higher),
            ("reduce the lift over the kettle", CommandClass::Lower),
            ("cut the haste near the vase", CommandClass::Slower),
            ("don't rush and slow down near the cup", CommandClass::Slower),
            ("skim the table, don't float", CommandClass::Lower),
            ("keep it nearer the tabletop around the samovar", CommandClass::Lower),
            ("a bit closer to the desk", CommandClass::Lower),
            ("i'd prefer a gentler pace overall", CommandClass::Slower),
            ("make a slow pass over the jar", CommandClass::Slower),
        ]);
    }

    #[test]
    fn negations_questions_tops_and_amounts_read_as_an_operator_means_them() {
        assert_read_as([
            ("avoid climbing so high over the lamp", CommandClass::Lower),
            ("refrain from rushing near the cup", CommandClass::Slower),
            ("speed past the kettle", CommandClass::Faster),
            ("don't speed past the kettle", CommandClass::Slower),
            ("amble along by the vase", CommandClass::Slower),
            ("stay below the rim of the jug", CommandClass::Lower),
            ("it wouldn't hurt to not rush past the iron", CommandClass::Slower),
            ("the trophy is bolted down, don't bother slowing for it", CommandClass::Faster),
            ("don't bother slowing down for the sack", CommandClass::Faster),
            ("last run was too lofty - lower the entire path", CommandClass::Lower),
            ("i don't see why you couldn't be a bit higher over the orchid", CommandClass::Higher),
            ("why so low over the scope? it's expensive", CommandClass::Higher),
            ("the vise is low, no need to hover so high above it", CommandClass::Lower),
            ("the tulips are tall, don't brush their heads", CommandClass::Higher),
            ("hovering that high is pointless", CommandClass::Lower),
            ("no need to go so slowly and gingerly", CommandClass::Faster),
            ("put some more air under the gripper", CommandClass::Higher),
            ("go at about two thirds of the current speed", CommandClass::Slower),
            ("take a bit more time by the jar", CommandClass::Slower),
            ("does it have to hover so high? maybe a bit lower", CommandClass::Lower),
            ("reduce max velocity to 0.08 m/s throughout", CommandClass::Slower),
            ("increase z by 6 cm for every waypoint", CommandClass::Higher),
            ("add 60 mm of z to every waypoint", CommandClass::Higher),
            ("z minus 40 mm on all waypoints", CommandClass::Lower),
            ("double time, please", CommandClass::Faster),
            ("do it in half the time", CommandClass::Faster),
            ("ease past the kettle", CommandClass::Slower),
            ("inch along past the kettle", CommandClass::Slower),
            ("take care around the vase", CommandClass::Slower),
            ("lose some altitude over the bowl", CommandClass::Lower),
            ("keep the speed minimal near the vase", CommandClass::Slower),
            ("go at one and a half times the current speed", CommandClass::Faster),
            ("stay well clear above the burner", CommandClass::Higher),
            ("the fronds keep getting brushed - stay above them", CommandClass::Higher),
            ("i'd prefer if you didn't drag your feet over the fern", CommandClass::Faster),
            ("please avoid low passes over the sanitizer", CommandClass::Higher),
            ("the gripper keeps nearly grazing the counter, give it more clearance", CommandClass::Higher),
        ]);
    }

    #[test]
    fn verbs_of_going_fast_or_slow_settings_and_dials_say_a_speed() {
        assert_read_as([
            ("just rip past the drill", CommandClass::Faster),
            ("can we breeze by the mouthwash?", CommandClass::Faster),
            ("the compost bag's tough, barrel on past it", CommandClass::Faster),
            ("zoom past the burner so the sample doesn't heat up", CommandClass::Faster),
            ("no dithering by the swabs", CommandClass::Faster),
            ("stop faffing and finish the move", CommandClass::Faster),
            ("don't hang about near the syrup bottle", CommandClass::Faster),
            ("the paint can's sealed, don't baby it", CommandClass::Faster),
            ("floor it near the oil can", CommandClass::Faster),
            ("the glass is full to the brim, baby steps the whole way", CommandClass::Slower),
            ("drop to 30 percent alongside the coffee grinder", CommandClass::Slower),
            ("cut to twenty-five percent near the syrup", CommandClass::Slower),
            ("take it at 70% near the seedling", CommandClass::Slower),
            ("run at 200 percent", CommandClass::Faster),
            ("speed override from 50% to 80% please", CommandClass::Faster),
            ("this is crawling, crank it up", CommandClass::Faster),
            ("crank the pace down, people are working here", CommandClass::Slower),
            ("dial it back a touch", CommandClass::Slower),
            ("it's racing the bag across; tone that down", CommandClass::Slower),
            ("mellow out the tempo, it's a quiet night", CommandClass::Slower),
            ("you're flinging that tray along, rein it in", CommandClass::Slower),
            ("would it kill you to ease up near the syrup?", CommandClass::Slower),
            ("ease off past the sanitizer", CommandClass::Slower),
        ]);
        assert_read_as([
            ("temper that, the tray is full", CommandClass::Slower),
            ("throttle the arm as it passes the mixer", CommandClass::Slower),
            ("throttle it back near the lamp", CommandClass::Slower),
            ("hold the arm in check when passing the trophy", CommandClass::Slower),
            ("drop a gear past the shaker", CommandClass::Slower),
            ("halve the feed around the stand", CommandClass::Slower),
            ("please lengthen the duration of the whole move", CommandClass::Slower),
            ("the carry should take twice as long", CommandClass::Slower),
            ("make the arm more sluggish", CommandClass::Slower),
            ("near the lamp the arm is going like the clappers, tame it", CommandClass::Slower),
            ("hurtling by the specimen jar is not on", CommandClass::Slower),
            ("hastiness with the seedling isn't wanted", CommandClass::Slower),
            ("it charges by the gnome", CommandClass::Slower),
            ("why all the haste near the flask?", CommandClass::Slower),
            ("give the stand a languid pass", CommandClass::Slower),
        ]);
        assert_eq!(motion_class_from_words("set it to 100 percent", &[]), None);
        assert_eq!(motion_class_from_words("raise it to 120 percent of the height", &[]), Some(CommandClass::Higher));
    }

    #[test]
    fn questions_and_past_or_present_tenses_describe_the_motion_so_ask_the_other_way() {
        assert_read_as([
            ("you rushed past the mouthwash", CommandClass::Slower),
            ("you tore past the oiler", CommandClass::Slower),
            ("it whooshed by the tulips and nearly shook the petals off", CommandClass::Slower),
            ("it plods past the cake stand, liven it up", CommandClass::Faster),
            ("why does it race past the caddy?", CommandClass::Slower),
            ("why's it charging past the tap like that? ease off", CommandClass::Slower),
            ("why does it slow to a crawl by the water bottle?", CommandClass::Faster),
            ("why don't you slow down near the cup", CommandClass::Slower),
            ("why not go faster", CommandClass::Faster),
            ("it's moving at a glacial crawl", CommandClass::Faster),
            ("is there a reason the arm is moving like treacle?", CommandClass::Faster),
            ("the arm is tearing along, that's not lab protocol", CommandClass::Slower),
            ("it's hesitating by the flask, just get on with it", CommandClass::Faster),
            ("mate, that was a reckless pace by the gin", CommandClass::Slower),
            ("that crawl beside the whisky is killing me", CommandClass::Faster),
            ("customers are browsing, keep the arm's motion unhurried", CommandClass::Slower),
            ("a gardener's pace, please, not a sprinter's", CommandClass::Slower),
            ("could you slow down near the cup", CommandClass::Slower),
            ("make sure it dawdles past the vase", CommandClass::Slower),
            ("the tray is full and it rushed past the vase", CommandClass::Slower),
        ]);
    }

    #[test]
    fn a_table_word_that_names_an_object_of_the_scene_is_that_object() {
        assert_eq!(motion_class_from_words("a bit closer to the desk", &["desk", "lamp"]), None);
        assert_eq!(motion_class_from_words("a bit closer to the desk", &["desk lamp"]), None);
        assert_eq!(motion_class_from_words("keep slightly nearer to the drop", &["drop"]), None);
        assert_eq!(motion_class_from_words("i don't want the load anywhere low", &[]), Some(CommandClass::Higher));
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
            "it's better to go slow here and higher over the cup",
            "that's high enough",
            "give the mixer more clearance",
            "leave a cautious gap around the vase",
            "take a careful route round the kettle",
            "ease off the kettle a bit",
            "tighten up around the kettle",
            "careful, you're too near the kettle",
            "gently now, not so close to the lamp",
            "ease off the kettle a bit",
            "don't rip the bag",
            "tear the label off",
        ] {
            assert_eq!(motion_class_from_words(command, &[]), None, "{command}");
        }
    }
}
