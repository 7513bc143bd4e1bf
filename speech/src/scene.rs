//! Domain and scene awareness: the command vocabulary, the initial prompt that biases whisper
//! towards it, and snapping a misheard object phrase to the nearest object label of the scene.

/// Words of robot-motion commands: verbs, directions, intensities and speeds. They go into the
/// initial prompt, and they are never taken for (part of) an object name.
pub const COMMAND_WORDS: &[&str] = &[
    "move", "go", "stay", "keep", "pass", "fly", "slow", "speed", "get", "come", "stop", "turn", "closer", "close",
    "further", "farther", "away", "near", "nearer", "around", "over", "under", "above", "below", "left", "right", "up",
    "down", "higher", "lower", "high", "low", "toward", "towards", "back", "forward", "behind", "faster", "slower",
    "fast", "slow", "quickly", "slowly", "bit", "little", "lot", "much", "more", "less", "slightly", "far", "safe",
    "distance", "very",
];

/// Verbs a command starts with: the command grammar is imperative.
pub const COMMAND_VERBS: &[&str] =
    &["move", "go", "stay", "keep", "pass", "fly", "slow", "speed", "get", "come", "stop", "turn"];

/// Function words that never start, end or belong to an object phrase.
pub(crate) const FUNCTION_WORDS: &[&str] = &[
    "the", "a", "an", "to", "of", "from", "at", "on", "in", "into", "onto", "with", "and", "or", "it", "its", "this",
    "that", "please", "when", "while", "then", "is", "be", "you", "your", "me", "my", "by", "for", "as", "so", "too",
    "now", "there", "here", "out", "off", "side",
];

/// The initial prompt for whisper: an example of the command style with its vocabulary and, when
/// the scene is known, the names of its objects.
pub fn initial_prompt(with_commands: bool, labels: &[String]) -> String {
    let mut prompt = String::new();
    if with_commands {
        prompt.push_str(
            "Move closer. Stay a bit further away. Go to the left, go to the right. Go higher, go lower. \
             Move a little faster, slow down.",
        );
    }
    if !labels.is_empty() {
        if !prompt.is_empty() {
            prompt.push(' ');
        }
        prompt.push_str("Objects: ");
        prompt.push_str(&labels.join(", "));
        prompt.push('.');
    }
    prompt
}

/// Lower-case words of `text`: letters, digits and apostrophes; everything else separates.
pub fn words(text: &str) -> Vec<String> {
    word_positions(text).into_iter().map(|(word, _)| word).collect()
}

/// The words of `text` (as [`words`]) with their byte ranges in `text`.
pub(crate) fn word_positions(text: &str) -> Vec<(String, std::ops::Range<usize>)> {
    let mut positions = Vec::new();
    let mut start = None;
    for (index, character) in text.char_indices().chain([(text.len(), ' ')]) {
        let in_word = character.is_alphanumeric() || character == '\'';
        match (start, in_word) {
            (None, true) => start = Some(index),
            (Some(begin), false) => {
                positions.push((text[begin..index].to_lowercase(), begin..index));
                start = None;
            }
            _ => {}
        }
    }
    positions
}

/// A span of the transcript that names an object of the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectMatch {
    /// The scene label the span names.
    pub label: String,
    /// The transcript's words, as heard.
    pub heard: String,
    /// The label's words the span stands for (the whole label, or its last words: "bottle").
    pub corrected: String,
    /// Byte range of the span in the transcript.
    pub span: std::ops::Range<usize>,
    /// Similarity in [0, 1]; 1 for an exact match.
    pub score: f32,
}

/// Least similarity for snapping a misheard phrase to a label.
pub const SNAP_THRESHOLD: f32 = 0.45;

/// Words after which an object phrase may follow (with a determiner between or not): "from the
/// glasses", "near the phone", "to the left of the mug".
pub const OBJECT_SLOT_WORDS: &[&str] = &[
    "from", "to", "near", "nearer", "past", "around", "round", "of", "towards", "toward", "by", "beside", "over",
    "under", "above", "below", "behind", "at", "into", "onto", "on", "about", "across", "beyond", "between", "with",
];

/// Determiners that may stand between an object slot word and the object phrase.
pub(crate) const DETERMINERS: &[&str] = &["the", "a", "an", "that", "this", "those", "these"];

/// Words that name a direction of motion; "left" in "to the left of the mug" names a side of an
/// object instead (it is followed by "of").
pub const DIRECTION_WORDS: &[&str] =
    &["left", "right", "front", "back", "forward", "forwards", "backward", "backwards", "up", "down"];

/// Where an object phrase starting at word `start` of `words` stands: after an object slot word
/// ("from the X", "near X"), after a determiner only ("avoid the X"), or neither ("Board a
/// little …").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    Object,
    Determined,
    None,
}

fn slot_before(words: &[&String], start: usize) -> Slot {
    let mut index = start;
    let mut determined = false;
    while index > 0 && DETERMINERS.contains(&words[index - 1].as_str()) {
        determined = true;
        index -= 1;
    }
    match index.checked_sub(1).map(|before| words[before].as_str()) {
        Some(before) if OBJECT_SLOT_WORDS.contains(&before) => Slot::Object,
        _ if determined => Slot::Determined,
        _ => Slot::None,
    }
}

/// Words that relate the path to an object: how close, how far, around or past it.
pub const DISTANCE_WORDS: &[&str] =
    &["closer", "close", "nearer", "near", "further", "farther", "far", "away", "distance", "around", "past", "from"];

/// Whether `words` are about an object: they say how close to it, how far from it, around or past
/// it ([`DISTANCE_WORDS`]), or name one of its sides ("to the left of").
pub fn relates_to_an_object(words: &[&String]) -> bool {
    words.iter().enumerate().any(|(index, word)| {
        DISTANCE_WORDS.contains(&word.as_str())
            || (DIRECTION_WORDS.contains(&word.as_str())
                && words.get(index + 1).is_some_and(|next| next.as_str() == "of"))
    })
}

/// Whether `words` move the path in a direction ("go a bit to the left", "drift towards the
/// back") rather than relative to an object's side ("to the left of the mug").
pub fn names_a_direction(words: &[&String]) -> bool {
    words.iter().enumerate().any(|(index, word)| {
        DIRECTION_WORDS.contains(&word.as_str()) && words.get(index + 1).is_none_or(|next| next.as_str() != "of")
    })
}

/// Finds the object of the scene the transcript `text` refers to. Only a phrase in an object slot
/// counts: an exact mention (the whole label, its last words, or the end of a compound: "phone"
/// for "cellphone") after a determiner or an [`OBJECT_SLOT_WORDS`] word, a misheard one (with
/// `fuzzy` on, the closest phrase by spelling and sound whose similarity reaches
/// [`SNAP_THRESHOLD`]) only right after an object slot word, in a command that
/// [`relates_to_an_object`], and never in one that [`names_a_direction`]: snapping must not turn
/// a direction command ("drift towards the back" heard as "… towards the mag") into one about an
/// object.
pub fn find_object(text: &str, labels: &[String], fuzzy: bool) -> Option<ObjectMatch> {
    let positions = word_positions(text);
    let words: Vec<&String> = positions.iter().map(|(word, _)| word).collect();
    let content = |word: &String| !COMMAND_WORDS.contains(&word.as_str()) && !FUNCTION_WORDS.contains(&word.as_str());
    let fuzzy = fuzzy && relates_to_an_object(&words) && !names_a_direction(&words);
    let mut best: Option<ObjectMatch> = None;
    for start in 0..words.len() {
        let slot = slot_before(&words, start);
        if slot == Slot::None {
            continue;
        }
        let fuzzy_here = fuzzy && slot == Slot::Object;
        for end in start + 1..=(start + 3).min(words.len()) {
            if !words[start..end].iter().all(|word| content(word)) {
                break;
            }
            let span = positions[start].1.start..positions[end - 1].1.end;
            let heard = words[start..end].iter().map(|word| word.as_str()).collect::<Vec<_>>().join(" ");
            for label in labels {
                for alias in aliases(label) {
                    let score = similarity(&heard, &alias);
                    let exact = score >= 1.0 || is_compound_end(&heard, label);
                    let score = if exact { 1.0 } else { score };
                    if !exact && (!fuzzy_here || score < SNAP_THRESHOLD) {
                        continue;
                    }
                    let better = match &best {
                        None => true,
                        Some(current) => {
                            score > current.score || (score == current.score && span.len() > current.span.len())
                        }
                    };
                    if better {
                        best = Some(ObjectMatch {
                            label: label.clone(),
                            corrected: replacement(&heard, &alias, label, exact),
                            heard: heard.clone(),
                            span: span.clone(),
                            score,
                        });
                    }
                }
            }
        }
    }
    best
}

/// The words that replace `heard`, matched to `alias` of `label`. A mention spelled apart ("cell
/// phone") takes the label's spelling and the end of a compound ("phone") is kept as said; a
/// misheard phrase becomes the label's last words as many as were heard ("metal" → "bottle",
/// "wind glasses" → "crystal glasses"), or `alias` when the label has fewer words.
fn replacement(heard: &str, alias: &str, label: &str, exact: bool) -> String {
    if letters(heard) == letters(alias) {
        return alias.to_string();
    }
    if exact {
        return heard.to_string();
    }
    let heard_count = words(heard).len();
    aliases(label)
        .into_iter()
        .find(|candidate| words(candidate).len() == heard_count)
        .unwrap_or_else(|| alias.to_string())
}

/// The ways a transcript may name `label`: the whole label and each of its word suffixes
/// ("crystal glasses", "glasses").
fn aliases(label: &str) -> Vec<String> {
    let label_words = words(label);
    (0..label_words.len()).map(|start| label_words[start..].join(" ")).collect()
}

/// Whether `heard` (at least four letters) is the end of the label written as one word:
/// "phone" for "cellphone", "box" is too short to count for "toolbox".
fn is_compound_end(heard: &str, label: &str) -> bool {
    let heard = letters(heard);
    let label = letters(label);
    heard.len() >= 4 && label.ends_with(&heard)
}

fn letters(text: &str) -> String {
    text.chars().filter(|character| character.is_alphanumeric()).flat_map(char::to_lowercase).collect()
}

/// Similarity of two phrases in [0, 1]: the mean of their spelling similarity and their sound
/// similarity (of [`phonetic_key`]s), both from edit distance, spaces ignored.
pub fn similarity(heard: &str, label: &str) -> f32 {
    let (heard, label) = (letters(heard), letters(label));
    if heard == label {
        return 1.0;
    }
    let spelling = normalized_similarity(&heard, &label);
    let sound = normalized_similarity(&phonetic_key(&heard), &phonetic_key(&label));
    (spelling + 2.0 * sound) / 3.0
}

/// 1 − edit distance / longer length; 0 when both are empty.
fn normalized_similarity(left: &str, right: &str) -> f32 {
    let (left, right): (Vec<char>, Vec<char>) = (left.chars().collect(), right.chars().collect());
    let longest = left.len().max(right.len());
    if longest == 0 {
        return 0.0;
    }
    1.0 - edit_distance(&left, &right) as f32 / longest as f32
}

/// Levenshtein distance between two sequences.
pub(crate) fn edit_distance<T: PartialEq>(left: &[T], right: &[T]) -> usize {
    let mut previous: Vec<usize> = (0..=right.len()).collect();
    let mut current = vec![0; right.len() + 1];
    for (i, left_item) in left.iter().enumerate() {
        current[0] = i + 1;
        for (j, right_item) in right.iter().enumerate() {
            let substitution = previous[j] + usize::from(left_item != right_item);
            current[j + 1] = substitution.min(previous[j + 1] + 1).min(current[j] + 1);
        }
        std::mem::swap(&mut previous, &mut current);
    }
    previous[right.len()]
}

/// A consonant skeleton of an English word that sounds alike for words that sound alike:
/// similar consonants share a class (the bilabials b/p/m, f/v/ph, c/k/g/q/j, s/z/x and soft c,
/// d/t/th), vowels and h/w/y are dropped and repeats collapse ("bottle" and "model" → "PTL").
/// m goes with b and p, where it is made, rather than with n: whisper hears a synthetic b as m.
pub fn phonetic_key(word: &str) -> String {
    let letters: Vec<char> = letters(word).chars().collect();
    let mut key = String::new();
    let mut index = 0;
    while index < letters.len() {
        let letter = letters[index];
        let next = letters.get(index + 1).copied();
        let (class, width) = match (letter, next) {
            ('p', Some('h')) => (Some('F'), 2),
            ('t', Some('h')) => (Some('T'), 2),
            ('s', Some('h')) | ('c', Some('h')) => (Some('S'), 2),
            ('c', Some('k')) => (Some('K'), 2),
            ('c', Some('e' | 'i' | 'y')) => (Some('S'), 1),
            ('b' | 'p' | 'm', _) => (Some('P'), 1),
            ('f' | 'v', _) => (Some('F'), 1),
            ('c' | 'k' | 'g' | 'q' | 'j', _) => (Some('K'), 1),
            ('s' | 'z' | 'x', _) => (Some('S'), 1),
            ('d' | 't', _) => (Some('T'), 1),
            ('n', _) => (Some('N'), 1),
            ('l', _) => (Some('L'), 1),
            ('r', _) => (Some('R'), 1),
            (digit, _) if digit.is_ascii_digit() => (Some(digit), 1),
            _ => (None, 1),
        };
        if let Some(class) = class
            && !key.ends_with(class)
        {
            key.push(class);
        }
        index += width;
    }
    key
}

/// `text` with the object phrase of `found` replaced by the label words it stands for.
pub fn apply_correction(text: &str, found: &ObjectMatch) -> String {
    apply_replacements(text, &[(found.span.clone(), found.corrected.as_str())])
}

/// `text` with each byte range replaced by its words; ranges that overlap an earlier one are
/// skipped.
pub fn apply_replacements(text: &str, replacements: &[(std::ops::Range<usize>, &str)]) -> String {
    let mut sorted: Vec<&(std::ops::Range<usize>, &str)> = replacements.iter().collect();
    sorted.sort_by_key(|(span, _)| span.start);
    let mut result = String::with_capacity(text.len());
    let mut copied = 0;
    for (span, words) in sorted {
        if span.start < copied || span.end > text.len() {
            continue;
        }
        result.push_str(&text[copied..span.start]);
        result.push_str(words);
        copied = span.end;
    }
    result.push_str(&text[copied..]);
    result
}

/// Least similarity for replacing a sentence's first word by a command verb.
pub const VERB_THRESHOLD: f32 = 0.55;

/// A sentence's first word taken for a misheard command verb.
#[derive(Debug, Clone, PartialEq)]
pub struct VerbMatch {
    /// The word as heard.
    pub heard: String,
    /// The verb that replaces it, capitalised like the heard word.
    pub corrected: String,
    /// Byte range of the word in the transcript.
    pub span: std::ops::Range<usize>,
    /// Similarity in [0, 1].
    pub score: f32,
}

/// The sentences of `text` that do not start with a command verb (neither their first nor their
/// second word is one: "Slowly, move left" is fine) and whose first word is, by [`similarity`],
/// at least [`VERB_THRESHOLD`] close to one: "Low down" → "Slow down", "past close" → "pass
/// close". The words are compared with the fixed verb list only, never with the scene.
pub fn find_misheard_verbs(text: &str) -> Vec<VerbMatch> {
    let positions = word_positions(text);
    let mut found = Vec::new();
    for (index, (word, span)) in positions.iter().enumerate() {
        let starts_sentence = index == 0 || text[positions[index - 1].1.end..span.start].contains(['.', '!', '?']);
        if !starts_sentence {
            continue;
        }
        let next = positions
            .get(index + 1)
            .filter(|(_, next_span)| !text[span.end..next_span.start].contains(['.', '!', '?']));
        let is_verb = |word: &str| COMMAND_VERBS.contains(&word);
        if is_verb(word) || next.is_some_and(|(next_word, _)| is_verb(next_word)) {
            continue;
        }
        let best = COMMAND_VERBS
            .iter()
            .map(|verb| (*verb, similarity(word, verb)))
            .max_by(|left, right| left.1.total_cmp(&right.1));
        if let Some((verb, score)) = best
            && score >= VERB_THRESHOLD
        {
            let heard = text[span.clone()].to_string();
            let capitalised = heard.chars().next().is_some_and(char::is_uppercase);
            let corrected = if capitalised { capitalise(verb) } else { verb.to_string() };
            found.push(VerbMatch { heard, corrected, span: span.clone(), score });
        }
    }
    found
}

/// `text` with its first character in upper case.
pub(crate) fn capitalise(text: &str) -> String {
    let mut characters = text.chars();
    characters.next().map(|first| first.to_uppercase().chain(characters).collect()).unwrap_or_default()
}
