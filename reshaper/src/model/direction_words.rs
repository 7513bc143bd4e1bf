//! Left, right, front or back, read from an operator's words in their own frame: direction words
//! ("left", "rightwards", "forward", "rear"), the operator's own place ("towards me", "nearer my
//! side", "the edge I'm standing at" are back; "away from me", "the far side" are front: the
//! operator's front is the way they face), and the grammar that turns a direction around: a
//! negation ("don't drift so far right"), a degree ("too far over to the right") or a
//! description of the present motion ("you're hugging the left side", "it's way out on the far
//! side"). No training grammar says "towards me", so the intent probe reads such commands as a
//! distance to an object or the other direction; the words decide where they speak.

use super::motion_words::cues::{CONJUNCTIONS, NEGATING_DEGREES, NOT_NEGATING, STATE};
use super::motion_words::{is_negation, negated_by};
use super::naming::{ARTICLES, agreed, clauses};
use crate::data::CommandClass;

/// Direction words per class (those of the training grammar, and the operator's "left-hand").
const DIRECTIONS: &[(&[&str], CommandClass)] = &[
    (&["left", "leftward", "leftwards"], CommandClass::Left),
    (&["right", "rightward", "rightwards"], CommandClass::Right),
    (&["front", "forward", "forwards", "ahead", "onward"], CommandClass::Front),
    (&["back", "backward", "backwards", "rear", "rearward", "rearwards"], CommandClass::Back),
];

/// Words after "right" that make it an intensifier ("right up against", "right by"), and after
/// "back" that make it "again" ("bring it back left", "come back towards me").
const NOT_A_DIRECTION_AFTER: &[&str] = &[
    "up",
    "by",
    "next",
    "against",
    "over",
    "past",
    "there",
    "here",
    "in",
    "now",
    "away",
    "at",
    "on",
    "into",
    "onto",
    "round",
    "around",
    "left",
    "right",
    "to",
    "towards",
    "toward",
    "beside",
    "alongside",
    "behind",
    "off",
    "much",
    "far",
    "from",
    "down",
    "closer",
    "nearer",
    "further",
    "farther",
];

/// Words after "the left", "the right", … that keep it a direction ("the right side", "the left
/// of the cup", "the right by a lot"); any other word makes it part of a name ("the back pack").
const AFTER_A_DIRECTION: &[&str] = &[
    "side",
    "sides",
    "edge",
    "edges",
    "end",
    "corner",
    "corners",
    "half",
    "part",
    "hand",
    "of",
    "by",
    "and",
    "or",
    "please",
    "thanks",
    "thank",
    "a",
    "the",
    "more",
    "much",
    "slightly",
    "now",
    "then",
    "again",
    "too",
    "so",
    "very",
    "as",
    "than",
    "when",
    "while",
    "instead",
    "rather",
    "if",
    "for",
    "with",
    "without",
    "bit",
    "little",
    "touch",
    "cm",
    "centimetres",
    "inches",
    "inch",
    "mm",
    "just",
    "cheers",
    "ta",
    "mate",
    "kindly",
    "pal",
    "buddy",
    "folks",
    "okay",
    "ok",
    "there",
    "here",
    "whenever",
];

/// Words before "left" that make it what remains ("not much room left", "time left").
const REMAINING: &[&str] = &["room", "space", "gap", "time", "nothing", "anything", "much", "little", "some", "any"];

/// Words of going away: before the operator's place they ask for front ("away from me").
const AWAY: &[&str] = &["away", "further", "farther", "off", "from", "out"];

/// Words of going towards: before the operator's place they ask for back ("nearer my side").
const TOWARD: &[&str] = &[
    "to", "towards", "toward", "nearer", "closer", "near", "in", "into", "on", "at", "against", "by", "crowding",
    "crowd", "hugging", "hug", "lap",
];

/// Nouns of the operator's side of the table, after "my" or "the near".
const SIDES: &[&str] = &["side", "edge", "end", "spot", "place", "lap"];

/// Words allowed between a going word and the place ("nearer to the edge where I'm standing").
const BETWEEN_GOING: &[&str] = &["the", "where", "edge", "side", "end"];

/// Words before "you keep" that make it a request ("can you keep to the right").
const REQUESTING: &[&str] = &["can", "could", "would", "will", "should", "please", "to", "want", "need"];

/// How many words back a going word may stand from the place it goes to or from ("bring it a
/// bit nearer to me").
const GOING_REACH: usize = 4;

/// How many words after a [`STATE`] word a direction still describes the present path ("you're
/// way over on my right").
const DESCRIBED_REACH: usize = 6;

/// One clause being read word by word.
struct DirectionReader<'a> {
    words: Vec<&'a str>,
    negated: bool,
    degree: bool,
    state_at: Option<usize>,
}

impl<'a> DirectionReader<'a> {
    /// The classes the clause's words ask for, in order.
    fn read(mut self) -> Vec<CommandClass> {
        let mut classes = Vec::new();
        let mut index = 0;
        while index < self.words.len() {
            let (class, next) = self.read_at(index);
            classes.extend(class);
            index = next;
        }
        classes
    }

    /// What the words from `index` say, and the index of the next word to read.
    fn read_at(&mut self, index: usize) -> (Option<CommandClass>, usize) {
        let words = &self.words;
        let (word, next_word) = (words[index], words.get(index + 1).copied());
        let previous = index.checked_sub(1).map(|at| words[at]);
        if let Some(phrase) = NOT_NEGATING.iter().find(|phrase| words[index..].starts_with(phrase)) {
            return (None, index + phrase.len());
        }
        if (word == "rather" && next_word == Some("than")) || (word == "instead" && next_word == Some("of")) {
            self.negated = true;
            return (None, index + 2);
        }
        if NEGATING_DEGREES.contains(&word) {
            self.degree = true;
            return (None, index + 1);
        }
        if is_negation(word) {
            self.negated = negated_by(self.negated, previous, word);
            return (None, index + 1);
        }
        if CONJUNCTIONS.contains(&word) {
            (self.negated, self.degree) = (false, false);
            return (None, index + 1);
        }
        // "you keep veering left" describes the path as much as "it keeps" (not "can you keep
        // to the right").
        let asked = index >= 2 && REQUESTING.contains(&words[index - 2]);
        // A past run is what to go back to ("last time it was more to the right"), not a complaint.
        let present = STATE.contains(&word) && !matches!(word, "was" | "were");
        if present || (word == "keep" && previous == Some("you") && !asked) {
            self.state_at = Some(index);
            return (None, index + 1);
        }
        if let Some((class, length)) = self.place_at(index) {
            return (Some(self.turned(index, class)), index + length);
        }
        let direction = DIRECTIONS.iter().find(|(words, _)| words.contains(&word)).map(|&(_, class)| class);
        // "right by the cup", "back off from the cup"; but "hug the right by a lot".
        let an_intensifier = matches!(word, "right" | "back")
            && next_word.is_some_and(|w| NOT_A_DIRECTION_AFTER.contains(&w))
            && !(next_word == Some("by") && words.get(index + 2) == Some(&"a"));
        // "back a bit away from the cup" is further from it.
        let backing_away = word == "back" && words[index + 1..].iter().take(4).any(|w| ["away", "off"].contains(w));
        // "the back pack", "the left glove": a direction word that starts an object's name.
        let in_a_name = previous.is_some_and(|w| ARTICLES.contains(&w))
            && next_word.is_some_and(|w| !AFTER_A_DIRECTION.contains(&w) && !w.chars().all(|c| c.is_ascii_digit()));
        let remaining = word == "left" && previous.is_some_and(|w| REMAINING.contains(&w));
        let not_a_direction = an_intensifier || in_a_name || backing_away || remaining || previous == Some("all");
        match direction {
            Some(class) if !not_a_direction => (Some(self.turned(index, class)), index + 1),
            _ => (None, index + 1),
        }
    }

    /// The operator's own place or the far side at `index` ("me", "my side", "where I'm
    /// standing", "the near edge", "this way", "the far side"), read with the going word before
    /// it: the class and how many words it took.
    fn place_at(&self, index: usize) -> Option<(CommandClass, usize)> {
        let words = &self.words;
        let next = words.get(index + 1).copied();
        let side_next = next.is_some_and(|w| SIDES.contains(&w));
        let (own, length) = match words[index] {
            "me" | "myself" => (true, 1),
            "my" | "this" if side_next => (true, 2),
            "this" if next == Some("way") => (true, 2),
            // "where I'm standing", "the edge I'm at"; not "closer to the cup, I think".
            "i'm" | "i" if index > 0 && (words[index - 1] == "where" || SIDES.contains(&words[index - 1])) => (true, 1),
            "near" | "far" if side_next && index > 0 && words[index - 1] == "the" => (words[index] == "near", 2),
            _ => return None,
        };
        // The going word is the first before the place that is not a filler ("nearer to me",
        // "a bit nearer the edge I'm at"; not "closer to the cup for me").
        let mut before = words[index.saturating_sub(GOING_REACH)..index].iter().rev();
        let going = before.find(|w| !BETWEEN_GOING.contains(w)).and_then(|w| {
            if AWAY.contains(w) {
                Some(false)
            } else if TOWARD.contains(w) {
                Some(true)
            } else {
                None
            }
        });
        // "the far side" alone is where to go; the operator's own place needs a going word.
        let toward = match going {
            Some(toward) => toward,
            None if !own => true,
            None => return None,
        };
        let class = if toward == own { CommandClass::Back } else { CommandClass::Front };
        Some((class, length))
    }

    /// `class` as the clause asks for it at `index`: the other way after a degree ("too far
    /// right"), or after either a negation or a description of the present path, not both.
    fn turned(&self, index: usize, class: CommandClass) -> CommandClass {
        let described = self.state_at.is_some_and(|at| index - at <= DESCRIBED_REACH);
        if self.degree || (self.negated != described) { opposite(class) } else { class }
    }
}

/// The direction that undoes `class`.
fn opposite(class: CommandClass) -> CommandClass {
    match class {
        CommandClass::Left => CommandClass::Right,
        CommandClass::Right => CommandClass::Left,
        CommandClass::Front => CommandClass::Back,
        CommandClass::Back => CommandClass::Front,
        other => other,
    }
}

/// The words this reader knows: the directions, and the words of going towards or away.
pub(super) fn vocabulary() -> impl Iterator<Item = &'static str> {
    let directions = DIRECTIONS.iter().flat_map(|(words, _)| words.iter().copied());
    directions.chain([AWAY, TOWARD, SIDES].into_iter().flatten().copied())
}

/// The direction `command`'s words ask for in the operator's frame; `None` when they ask for
/// none, or for more than one.
pub fn direction_class_from_words(command: &str) -> Option<CommandClass> {
    agreed(clauses(command).iter().flat_map(|clause| {
        let words = clause.iter().map(String::as_str).collect();
        DirectionReader { words, negated: false, degree: false, state_at: None }.read()
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::naming::assert_reads;

    fn assert_read_as<const N: usize>(cases: [(&str, CommandClass); N]) {
        assert_reads(direction_class_from_words, cases);
    }

    #[test]
    fn the_operator_s_own_place_is_back_and_the_far_side_front() {
        assert_read_as([
            ("bring the path nearer my side of the table", CommandClass::Back),
            ("can you bring it a bit nearer to me?", CommandClass::Back),
            ("could you shift it nearer the edge i'm at", CommandClass::Back),
            ("move it away from me a bit", CommandClass::Front),
            ("push it towards the far side of the bench", CommandClass::Front),
            ("it's way out on the far side, pull it towards me", CommandClass::Back),
            ("stop crowding my edge, shift it away from me", CommandClass::Front),
            ("it's too far from me, slide it nearer the near edge", CommandClass::Back),
        ]);
    }

    #[test]
    fn negations_degrees_and_descriptions_turn_a_direction_around() {
        assert_read_as([
            ("don't drift so far right", CommandClass::Left),
            ("it's too far over to the right, shift it left", CommandClass::Left),
            ("you're hugging the left side", CommandClass::Right),
            ("you keep veering left, bring it back right", CommandClass::Right),
            ("you're way over on my right, bring it back left", CommandClass::Left),
            ("it's too far back, bring it nearer the front edge", CommandClass::Front),
            ("left by 2 cm please", CommandClass::Left),
            ("a bit more to my right than last run", CommandClass::Right),
            ("stay further back", CommandClass::Back),
            ("can you keep to the right side please", CommandClass::Right),
            ("hug the right by a wide margin", CommandClass::Right),
            ("kindly swerve miles to the left cheers", CommandClass::Left),
            ("last time it was more to the right and that worked better", CommandClass::Right),
        ]);
    }

    #[test]
    fn intensifiers_objects_and_mixed_directions_say_nothing() {
        for command in [
            "pass right by the kettle",
            "move closer to the vase",
            "go left and then right",
            "keep away from the kettle",
            "all right, a bit closer to the cup",
            "closer to the cup, i think",
            "a bit closer to the vase for me",
            "slow down by a wide margin around the back pack",
            "please back off from the plunger, thanks",
            "could you back a little bit away from the puff please",
            "by the orchid pot, slow right down",
            "come back closer to the cup",
            "there's not much room left near the kettle",
        ] {
            assert_eq!(direction_class_from_words(command), None, "{command}");
        }
    }
}
