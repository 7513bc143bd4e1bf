//! How sure the transcriber is of a transcript: whisper's probability for each word it decoded,
//! lowered where a correction replaced the word (by the correction's similarity), and the
//! threshold below which the operator is asked "did you say …?".

use std::ops::Range;

use serde::Serialize;

use crate::scene::{
    COMMAND_WORDS, DETERMINERS, DIRECTION_WORDS, DISTANCE_WORDS, FUNCTION_WORDS, OBJECT_SLOT_WORDS, word_positions,
    words,
};

/// Transcripts whose [`Transcript::confidence`](crate::Transcript::confidence) is below this are
/// confirmed by the operator before anything is reshaped. Calibrated on the tuning set
/// (`recordings/`, never on `recordings/heldout/`) with `examples/calibrate.rs`
/// ([`crate::evaluation::calibrate_threshold`]): the most confident wrong command there ("go down
/// a bit" heard as "Go higher, mid.") has 0.394, rounded up.
pub const CONFIDENCE_THRESHOLD: f32 = 0.4;

/// Each word of a transcript outside the command vocabulary and the scene's labels
/// ([`command_reading`]) multiplies the transcript's confidence by this: an unknown word is as
/// doubtful as a phrase only just close enough to be snapped to a label
/// ([`SNAP_THRESHOLD`](crate::scene::SNAP_THRESHOLD) 0.45), so two of them make any transcript
/// ask "did you say …?".
pub const UNKNOWN_WORD_FACTOR: f32 = 0.5;

/// Words of politeness forms, auxiliaries and interjections that may stand in a command but
/// never make a sentence one, even where the caller's extra command words
/// ([`TranscriberOptions::command_words`](crate::TranscriberOptions::command_words)) hold them:
/// "Thank you, the kettle." names no motion.
pub const COURTESY_WORDS: &[&str] = &[
    "please", "thanks", "thank", "kindly", "cheers", "hey", "ok", "okay", "alright", "fine", "good", "great", "yes",
    "no", "could", "can", "would", "will", "mind", "if", "do", "don't", "not", "are", "is", "should", "be", "feel",
    "free", "just", "i", "i'd", "we", "we're", "you're", "it's", "that's", "there's", "want", "like", "need", "what",
    "how", "me", "my", "your",
];

/// How a transcript reads against the command vocabulary: the words of robot-motion commands
/// ([`COMMAND_WORDS`], [`DIRECTION_WORDS`], [`DISTANCE_WORDS`]; with an object of the scene named,
/// also the caller's extra command words outside [`COURTESY_WORDS`] and the function words), the
/// words around them (function words, determiners, [`OBJECT_SLOT_WORDS`], every extra word) and
/// the words of the scene's object labels.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CommandReading {
    /// Words of the transcript that name a motion, direction, distance, intensity or speed.
    pub command_words: usize,
    /// Words of the transcript outside the vocabulary, in order, lower case.
    pub unknown_words: Vec<String>,
}

impl CommandReading {
    /// What the reading does to the transcript's confidence: 0 when no word names a motion (the
    /// transcript is not a command: "Thank you."), otherwise [`UNKNOWN_WORD_FACTOR`] to the power
    /// of the unknown words.
    pub fn factor(&self) -> f32 {
        if self.command_words == 0 {
            return 0.0;
        }
        let unknown = i32::try_from(self.unknown_words.len()).unwrap_or(i32::MAX);
        UNKNOWN_WORD_FACTOR.powi(unknown)
    }
}

/// How `text` (the transcript after corrections) reads against the command vocabulary, the
/// caller's `extra` command words (lower case: the words of the reshaper's command grammar) and
/// the scene's object `labels`. Every extra word is known. An extra word names a motion only in a
/// transcript that names an object of the scene, and only when it is no function word,
/// determiner, object-slot word or courtesy word: the grammar's verbs ("avoid", "hug",
/// "approach") act on objects, while directions have words of their own ([`DIRECTION_WORDS`]).
/// Hyphenated words count as their parts ("left-hand"); numbers in digits are known words.
pub(crate) fn command_reading(text: &str, labels: &[String], extra: &[String]) -> CommandReading {
    let label_words: Vec<String> = labels.iter().flat_map(|label| words(&label.replace('-', " "))).collect();
    let is_label = |word: &str| label_words.iter().any(|label| label == word);
    let is_surrounding =
        |word: &str| FUNCTION_WORDS.contains(&word) || DETERMINERS.contains(&word) || OBJECT_SLOT_WORDS.contains(&word);
    let is_extra = |word: &str| extra.iter().any(|extra_word| extra_word == word);
    let is_listed_command =
        |word: &str| COMMAND_WORDS.contains(&word) || DIRECTION_WORDS.contains(&word) || DISTANCE_WORDS.contains(&word);
    let heard = words(&text.replace('-', " "));
    let names_an_object = heard.iter().any(|word| is_label(word) && !is_listed_command(word));
    let is_command = |word: &str| {
        is_listed_command(word)
            || (names_an_object
                && is_extra(word)
                && !is_label(word)
                && !is_surrounding(word)
                && !COURTESY_WORDS.contains(&word))
    };
    // Amounts in digits ("30%", "6 cm") are known words, though no motion.
    let is_number = |word: &str| word.chars().all(|c| c.is_ascii_digit());
    let is_known =
        |word: &str| is_command(word) || is_surrounding(word) || is_extra(word) || is_label(word) || is_number(word);
    CommandReading {
        command_words: heard.iter().filter(|word| is_command(word)).count(),
        unknown_words: heard.into_iter().filter(|word| !is_known(word)).collect(),
    }
}

/// One decoded text token: its text and whisper's probability for it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DecodedToken {
    /// The token's text, with its leading space.
    pub text: String,
    /// Probability whisper gave the token when it chose it.
    pub probability: f32,
}

/// One word of the transcript and how sure the transcriber is of it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WordConfidence {
    /// The word as whisper heard it (lower case).
    pub word: String,
    /// Whisper's probability for the word (its least likely token), times the similarity of the
    /// correction that replaced it, if one did.
    pub confidence: f32,
}

/// The confidence of each word of `heard` (whisper's text after repetitions were collapsed, so a
/// subsequence of the tokens' words), from the decoded `tokens`: a word's probability is that of
/// its least likely token. A word of `heard` the tokens do not hold gets 0.
pub(crate) fn word_probabilities(tokens: &[DecodedToken], heard: &str) -> Vec<(Range<usize>, f32)> {
    let mut raw = String::new();
    let mut token_spans = Vec::with_capacity(tokens.len());
    for token in tokens {
        let start = raw.len();
        raw.push_str(&token.text);
        token_spans.push((start..raw.len(), token.probability));
    }
    let raw_words: Vec<(String, f32)> = word_positions(&raw)
        .into_iter()
        .map(|(word, span)| {
            let probability = token_spans
                .iter()
                .filter(|(token, _)| token.start < span.end && span.start < token.end)
                .map(|(_, probability)| *probability)
                .fold(1.0_f32, f32::min);
            (word, probability)
        })
        .collect();
    let mut next = 0;
    word_positions(heard)
        .into_iter()
        .map(|(word, span)| {
            match raw_words[next.min(raw_words.len())..].iter().position(|(raw_word, _)| *raw_word == word) {
                Some(offset) => {
                    let probability = raw_words[next + offset].1;
                    next += offset + 1;
                    (span, probability)
                }
                None => (span, 0.0),
            }
        })
        .collect()
}

/// The words of `heard` with their confidence: whisper's probability, times the similarity of
/// each correction (a byte range of `heard` and its similarity) overlapping the word.
pub(crate) fn word_confidences(
    heard: &str,
    probabilities: &[(Range<usize>, f32)],
    corrections: &[(Range<usize>, f32)],
) -> Vec<WordConfidence> {
    probabilities
        .iter()
        .map(|(span, probability)| {
            let penalty: f32 = corrections
                .iter()
                .filter(|(corrected, _)| corrected.start < span.end && span.start < corrected.end)
                .map(|(_, similarity)| *similarity)
                .product();
            WordConfidence { word: heard[span.clone()].to_lowercase(), confidence: probability * penalty }
        })
        .collect()
}

/// The transcript's confidence: that of its least sure word (1 for no words).
pub(crate) fn transcript_confidence(words: &[WordConfidence]) -> f32 {
    words.iter().map(|word| word.confidence).fold(1.0, f32::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tokens(pieces: &[(&str, f32)]) -> Vec<DecodedToken> {
        pieces
            .iter()
            .map(|(text, probability)| DecodedToken { text: text.to_string(), probability: *probability })
            .collect()
    }

    #[test]
    fn a_word_takes_its_least_likely_token_and_repeats_dropped_from_the_text_are_skipped() {
        let decoded = tokens(&[(" Go", 0.9), (" to", 0.8), (" the", 0.95), (" le", 0.6), ("ft", 0.4), (".", 0.9)]);
        let words = word_probabilities(&decoded, "Go to the left.");
        let probabilities: Vec<f32> = words.iter().map(|(_, probability)| *probability).collect();
        assert_eq!(probabilities, vec![0.9, 0.8, 0.95, 0.4]);
        let repeated = tokens(&[(" Go", 0.9), (" left", 0.7), (".", 0.9), (" Go", 0.2), (" left", 0.1)]);
        let words = word_probabilities(&repeated, "Go left.");
        assert_eq!(words.iter().map(|(_, probability)| *probability).collect::<Vec<_>>(), vec![0.9, 0.7]);
    }

    #[test]
    fn a_word_whisper_did_not_decode_has_no_confidence() {
        let words = word_probabilities(&tokens(&[(" Go", 0.9)]), "Go left");
        assert_eq!(words[1].1, 0.0);
    }

    fn labels(names: &[&str]) -> Vec<String> {
        names.iter().map(|name| name.to_string()).collect()
    }

    #[test]
    fn a_command_in_the_vocabulary_keeps_its_confidence() {
        let scene = labels(&["coffee mug", "fruit bowl", "kettle"]);
        for text in [
            "Keep it away from the kettle.",
            "Go to the right of the coffee mug.",
            "Move a bit faster.",
            "Stop.",
            "Slow down to 30%.",
        ] {
            let reading = command_reading(text, &scene, &[]);
            assert!(reading.unknown_words.is_empty(), "{text}: {:?}", reading.unknown_words);
            assert_eq!(reading.factor(), 1.0, "{text}");
        }
    }

    #[test]
    fn unknown_words_halve_the_confidence_and_no_motion_word_zeroes_it() {
        let scene = labels(&["cutting board", "mug"]);
        let nonsense = command_reading("The O'Bark went slightly.", &scene, &[]);
        assert_eq!(nonsense.unknown_words, vec!["o'bark", "went"]);
        assert_eq!(nonsense.factor(), 0.25);
        let one_verb = command_reading("Swerve to the left of the mug.", &scene, &[]);
        assert_eq!(one_verb.unknown_words, vec!["swerve"]);
        assert_eq!(one_verb.factor(), 0.5);
        let not_a_command = command_reading("Thank you.", &scene, &[]);
        assert_eq!(not_a_command.command_words, 0);
        assert_eq!(not_a_command.factor(), 0.0);
        assert_eq!(command_reading("", &scene, &[]).factor(), 0.0);
    }

    /// Words of the reshaper's grammar, as the console passes them (a sample).
    fn grammar_words() -> Vec<String> {
        [
            "approach", "avoid", "clear", "could", "okay", "please", "steer", "thank", "thanks", "the", "you", "room",
            "give",
        ]
        .map(String::from)
        .to_vec()
    }

    #[test]
    fn the_grammars_verbs_make_a_command_read_as_one() {
        let scene = labels(&["cable reel", "cutting board"]);
        for text in
            ["Avoid the cable reel.", "Could you approach the cutting board, please?", "Steer clear of the cable reel."]
        {
            let without = command_reading(text, &scene, &[]);
            assert!(without.factor() < 0.5, "{text}: {without:?}");
            let with = command_reading(text, &scene, &grammar_words());
            assert!(with.unknown_words.is_empty(), "{text}: {:?}", with.unknown_words);
            assert_eq!(with.factor(), 1.0, "{text}");
        }
    }

    #[test]
    fn courtesy_words_of_the_grammar_name_no_motion() {
        let scene = labels(&["kettle"]);
        for text in ["Thank you.", "Thanks, you.", "Could you, please?", "Okay, the kettle.", "Thank you, kettle."] {
            let reading = command_reading(text, &scene, &grammar_words());
            assert!(reading.unknown_words.is_empty(), "{text}: {:?}", reading.unknown_words);
            assert_eq!(reading.command_words, 0, "{text}");
            assert_eq!(reading.factor(), 0.0, "{text}");
        }
        // A word outside both vocabularies still halves the confidence.
        assert_eq!(command_reading("Avoid the kettle, mate.", &scene, &grammar_words()).factor(), 0.5);
    }

    #[test]
    fn a_grammar_verb_without_an_object_of_the_scene_names_no_motion() {
        let scene = labels(&["kettle"]);
        let words = grammar_words();
        let no_object = command_reading("Avoid the mug.", &scene, &words);
        assert_eq!((no_object.command_words, no_object.unknown_words.clone()), (0, vec!["mug".to_string()]));
        assert_eq!(no_object.factor(), 0.0);
        assert_eq!(command_reading("Avoid the kettle.", &scene, &words).factor(), 1.0);
        // Directions keep their own words.
        assert_eq!(command_reading("Steer to the left.", &scene, &words).factor(), 1.0);
    }

    #[test]
    fn a_corrected_word_loses_confidence_by_the_correction_similarity() {
        let heard = "move closer to the model";
        let probabilities = word_probabilities(
            &tokens(&[(" move", 0.9), (" closer", 0.9), (" to", 0.9), (" the", 0.9), (" model", 0.8)]),
            heard,
        );
        let words = word_confidences(heard, &probabilities, &[(19..24, 0.5)]);
        assert_eq!(words[4].word, "model");
        assert!((words[4].confidence - 0.4).abs() < 1e-6);
        assert!((transcript_confidence(&words) - 0.4).abs() < 1e-6);
        assert_eq!(transcript_confidence(&[]), 1.0);
    }
}
