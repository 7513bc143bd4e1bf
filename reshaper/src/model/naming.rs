//! How a command's words name scene objects: its object phrases ("the kettle", "my cup"),
//! whether one of them is a place or an intensity rather than an object ("the right edge",
//! "a bit"), and whether one names a given label by one of its words ("the shaker" for
//! "cocktail shaker", "the scope" for "oscilloscope", "the glass" for "crystal glasses").
//!
//! The words decide only one way: a command that names a label this way names an object that
//! is there, and one with no object phrase names none. Whether an object named otherwise is
//! there is left to the label similarity and the target gate's threshold.

/// The words that start an object phrase.
pub(crate) const ARTICLES: [&str; 8] = ["the", "a", "an", "that", "this", "my", "your", "those"];

/// Words that end an object phrase (besides punctuation and the next article): prepositions,
/// conjunctions, adverbs and comparatives ("the cup a bit", "the arm closer", "the path
/// higher").
const ENDS: &[&str] = &[
    "please",
    "by",
    "much",
    "more",
    "less",
    "thanks",
    "now",
    "slightly",
    "it",
    "so",
    "and",
    "or",
    "then",
    "of",
    "to",
    "from",
    "with",
    "on",
    "in",
    "at",
    "near",
    "nearer",
    "for",
    "is",
    "as",
    "when",
    "while",
    "up",
    "down",
    "higher",
    "lower",
    "further",
    "closer",
    "faster",
    "slower",
    "pls",
    "plz",
    "thx",
    "cheers",
    "needs",
    "need",
    "has",
    "have",
    "gets",
    "sits",
    "looks",
    "seems",
    "deserves",
    "wants",
    "requires",
    "tighter",
    "tightly",
    "closely",
    "carefully",
    "gently",
    "everywhere",
    "over",
    "above",
    "below",
    "under",
    "around",
    "past",
    "through",
    "along",
    "away",
    "off",
    "out",
    "again",
    "too",
    "very",
    "all",
    "considerably",
    "instead",
    "rather",
    "than",
    "like",
    "are",
    "was",
    "were",
    "be",
    "been",
    "will",
    "would",
    "could",
    "should",
    "might",
    "must",
    "you",
    "you're",
    "we",
    "we're",
    "i",
    "they",
    "them",
    "it's",
    "it'll",
    "what",
    "which",
    "who",
];

/// Nouns in an object phrase that are not scene objects, and end the phrase: intensities ("a
/// bit"), the robot's own motion ("the arm", "the whole path"), the table and its parts and
/// sides ("the surface", "the right edge") and the path's parts ("the rest of the way").
const NOT_OBJECT_NOUNS: &[&str] = &[
    "bit",
    "lot",
    "touch",
    "tad",
    "smidge",
    "hair",
    "notch",
    "fraction",
    "path",
    "arm",
    "tool",
    "gripper",
    "robot",
    "speed",
    "pace",
    "route",
    "motion",
    "movement",
    "trajectory",
    "height",
    "way",
    "time",
    "moment",
    "move",
    "workspace",
    "start",
    "end",
    "goal",
    "beginning",
    "rest",
    "middle",
    "inch",
    "centimetre",
    "centimetres",
    "centimeter",
    "centimeters",
    "cm",
    "couple",
    "smidgen",
    "level",
    "step",
    "pass",
    "trip",
    "run",
    "journey",
    "lift",
    "bunch",
    "margin",
    "clearance",
    "separation",
    "offset",
    "interval",
    "remove",
    "standoff",
    "edge",
    "edges",
    "side",
    "sides",
    "corner",
    "corners",
    "centre",
    "center",
    "berth",
    "room",
    "space",
    "distance",
    "gap",
    "thing",
    "things",
    "crawl",
    "hurry",
    "rush",
    "horses",
    "altitude",
    "elevation",
    "headroom",
    "tempo",
    "velocity",
    "ceiling",
    "sky",
    "air",
    "roof",
    "clouds",
    "brakes",
    "gas",
    "accelerator",
    "throttle",
    "gear",
    "gears",
    "ride",
    "flight",
    "leg",
    "section",
    "segment",
    "stretch",
    "descent",
    "climb",
    "ascent",
    "sweep",
    "transit",
    "traverse",
    "limit",
    "job",
    "task",
    "one",
    "mile",
    "miles",
    "metre",
    "metres",
    "feet",
    "yards",
    "width",
    "breadth",
    "length",
    "hump",
    "arc",
    "curve",
    "profile",
];

/// Nouns of what a height or speed command is not about, though they can head an object
/// phrase: the robot and its hand, what it carries, the people around it and the cell's camera
/// ("carry the load higher", "the people watching can't follow it, go slower").
const BYSTANDERS: &[&str] = &[
    "load",
    "payload",
    "cargo",
    "part",
    "parts",
    "piece",
    "workpiece",
    "tray",
    "item",
    "items",
    "object",
    "objects",
    "stuff",
    "everything",
    "fingers",
    "jaws",
    "claw",
    "wrist",
    "effector",
    "camera",
    "cameras",
    "people",
    "person",
    "colleague",
    "colleagues",
    "coworker",
    "operator",
    "operators",
    "everyone",
    "everybody",
    "someone",
    "boss",
    "supervisor",
    "customer",
    "customers",
    "audience",
    "visitors",
    "folks",
    "team",
    "cell",
    "queue",
    "hand",
    "face",
];

/// Whether `word` (or its possessive) is one of the [`BYSTANDERS`]: the robot, its load,
/// people or the camera.
pub(crate) fn is_bystander(word: &str) -> bool {
    BYSTANDERS.contains(&word.trim_end_matches("'s"))
}

/// Adjectives and adverbs of degree: after "that" or "this" they say how much ("that high the
/// whole way"), not which object.
const DEGREES: &[&str] =
    &["high", "low", "fast", "slow", "slowly", "quickly", "quick", "close", "near", "far", "much", "tall", "wide"];

/// The table and its like, which are not scene objects.
pub(crate) const TABLE_SURFACES: &[&str] =
    &["table", "tabletop", "bench", "benchtop", "counter", "countertop", "worktop", "surface", "ground", "floor"];

/// Whether `word` is a noun that names no object ([`NOT_OBJECT_NOUNS`], [`TABLE_SURFACES`]).
fn names_no_object(word: &str) -> bool {
    NOT_OBJECT_NOUNS.contains(&word) || TABLE_SURFACES.contains(&word)
}

/// Words that describe a place or an amount rather than an object, inside a phrase ("the right
/// edge", "a little", "the whole way").
const NOT_OBJECT_WORDS: &[&str] = &[
    "little", "good", "few", "tiny", "slight", "whole", "entire", "full", "second", "last", "first", "next", "same",
    "wee", "left", "right", "front", "back", "far", "top", "bottom", "wide", "wider", "shy",
];

/// Whether `word` (a possessive as its noun: "the path's") is in neither list of words that
/// name no object.
pub(crate) fn can_name_a_thing(word: &str) -> bool {
    let word = word.trim_end_matches("'s");
    !names_no_object(word) && !NOT_OBJECT_WORDS.contains(&word)
}

/// A command's words, lower case, with punctuation as phrase breaks (`None`).
fn tokens(command: &str) -> Vec<Option<String>> {
    let mut tokens = Vec::new();
    let mut word = String::new();
    for c in command.chars().chain([' ']) {
        if c.is_alphanumeric() || c == '\'' {
            word.extend(c.to_lowercase());
            continue;
        }
        if !word.is_empty() {
            tokens.push(Some(std::mem::take(&mut word)));
        }
        if !c.is_whitespace() {
            tokens.push(None);
        }
    }
    tokens
}

/// `text`'s words, lower case, without punctuation.
pub(crate) fn words(text: &str) -> Vec<String> {
    tokens(text).into_iter().flatten().collect()
}

/// Whether `command` names one of `labels` ([`names_label`]).
pub(crate) fn names_a_label(command: &str, labels: &[&str]) -> bool {
    labels.iter().any(|label| names_label(command, label))
}

/// `command`'s clauses (split at punctuation), each its words in lower case ("30%" is "30 percent").
pub(crate) fn clauses(command: &str) -> Vec<Vec<String>> {
    // A hyphen between spaces is a dash ("too lofty - lower the path").
    command
        .to_lowercase()
        .replace(" - ", " — ")
        .replace('%', " percent")
        .split([',', '.', ';', ':', '!', '?', '—'])
        .map(|clause| {
            clause
                .split(|c: char| !c.is_alphanumeric() && c != '\'')
                .filter(|w| !w.is_empty())
                .map(String::from)
                .collect()
        })
        .collect()
}

/// The command's object phrases: the words after each article, up to the next article, an
/// ending word or punctuation, or through a noun that names no object ("approach the conical
/// flask a touch more" → "conical flask", "touch"; "the path sit higher" → "path").
pub(crate) fn object_phrases(command: &str) -> Vec<Vec<String>> {
    led_object_phrases(command).into_iter().map(|(_, phrase)| phrase).collect()
}

/// [`object_phrases`], each with the words before its article (up to two, nearest last).
fn led_object_phrases(command: &str) -> Vec<(Vec<String>, Vec<String>)> {
    let tokens = tokens(command);
    let mut phrases = Vec::new();
    for (index, token) in tokens.iter().enumerate() {
        if !token.as_deref().is_some_and(|word| ARTICLES.contains(&word)) {
            continue;
        }
        let degree = tokens.get(index + 1).and_then(|t| t.as_deref()).is_some_and(|word| DEGREES.contains(&word));
        if degree && matches!(token.as_deref(), Some("that" | "this")) {
            continue;
        }
        let mut phrase: Vec<String> = Vec::new();
        for word in tokens[index + 1..].iter().map_while(|token| token.as_deref()) {
            if ends_a_phrase(word) {
                break;
            }
            phrase.push(word.to_string());
            if names_no_object(word.trim_end_matches("'s")) {
                break;
            }
        }
        let lead: Vec<String> = tokens[index.saturating_sub(2)..index].iter().flatten().cloned().collect();
        if !phrase.is_empty() {
            phrases.push((lead, phrase));
        }
    }
    phrases
}

/// Whether `word` ends an object phrase before it: an article, a preposition, a conjunction,
/// an adverb, a comparative or a negated verb ("the space around", "the gap from").
pub(crate) fn ends_a_phrase(word: &str) -> bool {
    ARTICLES.contains(&word) || ENDS.contains(&word) || word.ends_with("n't")
}

/// The one reading all of `readings` agree on (a command's clauses, read one by one); `None`
/// when there is none or two disagree.
pub(crate) fn agreed<T: PartialEq>(readings: impl IntoIterator<Item = T>) -> Option<T> {
    let mut found = None;
    for reading in readings {
        if found.as_ref().is_some_and(|seen| *seen != reading) {
            return None;
        }
        found = Some(reading);
    }
    found
}

/// Whether `word`, after `previous`, stands inside an object phrase whose words are `naming`
/// ([`naming_words`]): after its article or another of its words ("the stop watch").
pub(crate) fn inside_a_name(naming: &[String], previous: Option<&str>, word: &str) -> bool {
    let named = |w: &str| naming.iter().any(|n| n == w);
    named(word) && previous.is_some_and(|w| ARTICLES.contains(&w) || named(w))
}

/// Asserts that `read` reads each command of `cases` as its value (the word readers' tests).
#[cfg(test)]
pub(crate) fn assert_reads<T: PartialEq + std::fmt::Debug, const N: usize>(
    read: impl Fn(&str) -> Option<T>,
    cases: [(&str, T); N],
) {
    for (command, expected) in cases {
        assert_eq!(read(command), Some(expected), "{command}");
    }
}

/// The words of `command`'s object phrases that name an object ("the stop watch" → "stop",
/// "watch"), which say nothing of how to move.
pub(crate) fn naming_words(command: &str) -> Vec<String> {
    let phrases = object_phrases(command);
    let naming = phrases.into_iter().filter(|phrase| names_a_thing(phrase));
    naming.flatten().filter(|word| can_name_a_thing(word)).collect()
}

/// Whether a phrase has a word that can name an object (not only places and intensities) and
/// is not headed by a noun that names none ("a gentler pace", "a safe distance"; but "the
/// kettle's side").
pub(crate) fn names_a_thing(phrase: &[String]) -> bool {
    let Some((head, modifiers)) = phrase.split_last() else { return false };
    let possessive = modifiers.iter().any(|word| word.ends_with("'s") && !is_bystander(word));
    let headed_by_no_object = names_no_object(head);
    (possessive || !headed_by_no_object) && phrase.iter().any(|word| can_name_a_thing(word))
}

/// Whether `command` has an object phrase that is not only a place, a part of the table or the
/// path, or an intensity ("near the cup" does; "a bit", "the right edge of the counter" do not).
pub(crate) fn mentions_an_object(command: &str) -> bool {
    object_phrases(command).iter().any(|phrase| names_a_thing(phrase))
}

/// Whether `command` has an object phrase a height or speed change could be about: one
/// [`mentions_an_object`] counts, after a word of place or touch ([`PLACES`]: "slow down near
/// the cup", "don't brush the fern", "the top of the jar"), that does not start or end with
/// the robot, its load, people or the camera. "Carry the glass higher, the punters are
/// leaning on the bar" names none: the glass is carried, not passed.
pub(crate) fn mentions_a_passed_object(command: &str) -> bool {
    led_object_phrases(command).iter().any(|(lead, phrase)| {
        let bystander = |word: Option<&String>| word.is_some_and(|w| is_bystander(w));
        let placed = match lead.as_slice() {
            [.., before, last] if last == "to" => NEAR_TO.contains(&before.as_str()),
            [.., before, last] if last == "of" => TOPS.contains(&before.as_str()),
            [.., last] => PLACES.contains(&last.as_str()) || TOUCHING.contains(&last.as_str()),
            [] => false,
        };
        placed && names_a_thing(phrase) && !bystander(phrase.first()) && !bystander(phrase.last())
    })
}

/// Prepositions before an object phrase that make it where a height or speed change applies
/// (as do the verbs of [`TOUCHING`]).
const PLACES: &[&str] = &[
    "over",
    "above",
    "near",
    "nearer",
    "by",
    "past",
    "around",
    "round",
    "beside",
    "alongside",
    "under",
    "underneath",
    "below",
    "beneath",
    "across",
    "passing",
    "approaching",
];

/// Words before "to" that make it a place ("next to the kettle").
const NEAR_TO: &[&str] = &["next", "close", "closer", "up", "near", "nearer"];

/// Verbs of touching: the object after one is where the path passes ("don't brush the fern"),
/// touching an object's top ([`TOPS`]) is a matter of height, and in an "if" clause a touch is a
/// warning, not a request.
pub(crate) const TOUCHING: &[&str] = &[
    "skim", "skimming", "graze", "grazing", "scrape", "scraping", "brush", "brushing", "clip", "clipping", "touch",
    "touching", "kiss", "kissing", "nick", "nicking", "knock", "knocking", "hit", "hitting", "bump", "bumping",
];

/// Tops of objects: "the top of the jar" is where the jar is, and touching one is a height.
pub(crate) const TOPS: &[&str] =
    &["top", "tops", "rim", "rims", "lid", "lids", "cap", "caps", "head", "heads", "tip", "tips"];

/// The words of the last object phrase of `command` that can name an object ("give the
/// sanitiser a wide berth" → "sanitiser"); `None` when it has none.
pub(crate) fn named_object(command: &str) -> Option<Vec<String>> {
    object_phrases(command).into_iter().rev().find(|phrase| names_a_thing(phrase))
}

/// [`named_object`] as one string, for saying which object the scene lacks.
pub(crate) fn named_object_phrase(command: &str) -> Option<String> {
    named_object(command).map(|phrase| phrase.join(" "))
}

/// A word without its plural or possessive ending ("glasses" → "glass", "berries" → "berry").
pub(crate) fn singular(word: &str) -> String {
    let word = word.trim_end_matches("'s").trim_end_matches('\'');
    if let Some(stem) = word.strip_suffix("ies").filter(|stem| stem.len() >= 2) {
        return format!("{stem}y");
    }
    for ending in ["sses", "xes", "ches", "shes"] {
        if word.ends_with(ending) {
            return word[..word.len() - 2].to_string();
        }
    }
    match word.strip_suffix('s') {
        Some(stem) if stem.len() >= 3 && !stem.ends_with('s') && !stem.ends_with('u') => stem.to_string(),
        _ => word.to_string(),
    }
}

/// Whether a command's word and a label's word are the same name: equal in the singular,
/// one the other's ending ("scope" and "oscilloscope", "phone" and "cellphone"; four letters at
/// least), sharing their first six letters ("magnifier" and "magnifying") or one typing slip
/// apart ([`one_slip_apart`]: "kettel" and "kettle").
pub(crate) fn same_name(word: &str, label_word: &str) -> bool {
    let (word, other) = (singular(word), singular(label_word));
    let shorter = word.len().min(other.len());
    let common_start = word.chars().zip(other.chars()).take_while(|(a, b)| a == b).count();
    word == other
        || (shorter >= 4 && (word.ends_with(&other) || other.ends_with(&word)))
        || common_start >= 6
        || one_slip_apart(&word, &other)
}

/// Whether two words with the same first letter differ by one typing slip: in words of five
/// letters or more a letter left out, doubled or added, or changed, and from four letters two
/// neighbours swapped ("micrscope", "kettel", "chesse", "trail" for "trial", "sakc"). Typed
/// commands have them; the first letter is rarely wrong, and keeping it apart keeps "candle"
/// from "handle".
fn one_slip_apart(a: &str, b: &str) -> bool {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    if a.len().min(b.len()) < 4 || a.len().abs_diff(b.len()) > 1 || a[0] != b[0] || a == b {
        return false;
    }
    let prefix = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let suffix = a.iter().rev().zip(b.iter().rev()).take_while(|(x, y)| x == y).count();
    let longer = a.len().max(b.len());
    let swapped = a.len() == b.len()
        && prefix + 2 <= a.len()
        && a[prefix] == b[prefix + 1]
        && a[prefix + 1] == b[prefix]
        && a[prefix + 2..] == b[prefix + 2..];
    (longer > 4 && prefix + suffix + 1 >= longer) || swapped
}

/// Whether `command` names `label`: a word of one of its object phrases is one of the label's
/// words under another form ("the shaker", "the scope", "the magnifier" for "magnifying
/// lamp", "the compost" for "bag of compost"). A shared modifier alone does not count: "the
/// coffee grinder" does not name "coffee mug" (neither word ends its phrase).
pub fn names_label(command: &str, label: &str) -> bool {
    let label_words = words(label);
    object_phrases(command).iter().any(|phrase| {
        let words: Vec<&String> = phrase.iter().filter(|word| can_name_a_thing(word)).collect();
        words.iter().enumerate().any(|(index, word)| {
            label_words.iter().enumerate().any(|(position, label_word)| {
                let ends_either = index + 1 == words.len() || position + 1 == label_words.len();
                ends_either && same_name(word, label_word)
            })
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intensities_places_and_the_robot_s_own_motion_are_not_objects() {
        for whole_path in [
            "slow down a bit",
            "lift the arm a little",
            "raise the whole path",
            "speed up, thanks",
            "hug the right edge of the counter",
            "keep to the far side of the table",
            "step on it",
            "a touch higher everywhere please",
            "could the path sit higher above the bench",
            "bring the arm closer to the table",
            "way too low, take the whole thing up",
            "do this one at a crawl",
            "you're way up in the air",
            "hit the brakes a bit",
            "does it need to be that high the whole way",
            "go up a hand's width",
        ] {
            assert!(!mentions_an_object(whole_path), "{whole_path}");
        }
        for whole_path in [
            "carry the load a bit higher",
            "the people watching can't follow it, go slower",
            "my colleague says it's too sluggish",
            "keep the part up so the camera can see it",
            "keep the glass higher, the punters lean on this counter",
            "slow down, the sample sloshes",
        ] {
            assert!(mentions_an_object(whole_path) && !mentions_a_passed_object(whole_path), "{whole_path}");
        }
        for passing in [
            "slow down near the cup, the load is fragile",
            "don't brush the fern",
            "skim the top of the jar",
            "go lower when you're next to the kettle",
        ] {
            assert!(mentions_a_passed_object(passing), "{passing}");
        }
        for naming in ["slow down near the cup a bit", "go higher over my kettle", "give the vase more headroom"] {
            assert!(mentions_an_object(naming), "{naming}");
        }
    }

    #[test]
    fn the_named_object_is_the_last_phrase_that_can_name_one() {
        assert_eq!(named_object_phrase("keep away from the kettle, please").as_deref(), Some("kettle"));
        assert_eq!(named_object_phrase("give the sanitiser a wide berth").as_deref(), Some("sanitiser"));
        assert_eq!(named_object_phrase("approach the conical flask a touch more").as_deref(), Some("conical flask"));
        assert_eq!(named_object_phrase("move a bit to the left"), None);
    }

    #[test]
    fn short_names_of_a_label_name_it() {
        for (command, label) in [
            ("give the shaker loads of space", "cocktail shaker"),
            ("keep your distance from the scope", "oscilloscope"),
            ("not so near the magnifier", "magnifying lamp"),
            ("stay away from the glass", "crystal glasses"),
            ("give the solder spool a bit more room", "spool of solder"),
            ("could you please pass nearer the compost", "bag of compost"),
            ("bring it in tight by the mortar", "mortar and pestle"),
            ("move closer to the phone", "cellphone"),
            ("avoid the berries", "bowl of berries"),
            ("hug the drill press tighter", "drill press"),
            ("careful, that shiny cocktail shaker needs more clearance", "cocktail shaker"),
            ("closer to the cough syurp pls", "cough syrup"),
        ] {
            assert!(names_label(command, label), "{command:?} should name {label:?}");
        }
    }

    #[test]
    fn a_typing_slip_still_names_the_label_but_another_first_letter_does_not() {
        for (command, label) in [
            ("keep away from the kettel", "kettle"),
            ("move closer to the micrscope", "microscope"),
            ("go nearer the trail lens case", "trial lens case"),
            ("stay clear of the chesse", "cheese wheel"),
            ("avoid the crackr box", "cracker box"),
            ("go nearer the flour sakc", "flour sack"),
        ] {
            assert!(names_label(command, label), "{command:?} should name {label:?}");
        }
        for (command, label) in
            [("avoid the handle", "candle"), ("avoid the clock", "knife block"), ("avoid the mug", "jug")]
        {
            assert!(!names_label(command, label), "{command:?} should not name {label:?}");
        }
        assert!(
            one_slip_apart("cutter", "cuter")
                && one_slip_apart("sauce", "suace")
                && !one_slip_apart("sauce", "sauces!")
        );
    }

    #[test]
    fn other_objects_and_modifiers_alone_do_not_name_a_label() {
        for (command, label) in [
            ("stay away from the stethoscope", "otoscope stand"),
            ("keep away from the stethoscope", "otoscope"),
            ("stay away from the teacups", "tea caddy"),
            ("move closer to the sugar dispenser", "sugar bowl"),
            ("head closer to the test tube rack", "conical flask"),
            ("keep clear of the coffee grinder", "coffee mug"),
            ("move to the right edge", "right angle ruler"),
            ("go a bit to the left", "bit holder"),
        ] {
            assert!(!names_label(command, label), "{command:?} should not name {label:?}");
        }
    }
}
