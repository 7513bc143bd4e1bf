//! Height and speed in words nobody listed: a lexicon derived from WordNet 3.0
//! (`reshaper/data/motion_lexicon.tsv`, written by `examples/derive_lexicon.rs`) of the verbs
//! and adverbs whose main sense's gloss is a way of moving slowly or fast, up or down ("amble":
//! "walk leisurely"; "scurry": "to move about or proceed hurriedly"; "climb": "go upward").
//!
//! The sentence encoder does not place such words near slow or fast, so the motion probe cannot
//! read them; the lexicon is asked only where every word reader is silent.

use std::collections::{HashMap, HashSet};
use std::sync::OnceLock;

use super::naming::words;
use crate::data::CommandClass;

/// The lexicon file: `word<TAB>class` lines, `#` comments.
const LEXICON: &str = include_str!("../../data/motion_lexicon.tsv");

/// The lexicon, parsed once.
fn lexicon() -> &'static HashMap<&'static str, CommandClass> {
    static MAP: OnceLock<HashMap<&'static str, CommandClass>> = OnceLock::new();
    MAP.get_or_init(|| {
        LEXICON
            .lines()
            .filter(|line| !line.starts_with('#'))
            .filter_map(|line| {
                let (word, class) = line.split_once('\t')?;
                let class = CommandClass::MOTION.into_iter().find(|c| c.name() == class)?;
                Some((word, class))
            })
            .collect()
    })
}

/// The words the word readers and grammars know ([`super::command_vocabulary`]), once.
fn known_words() -> &'static HashSet<String> {
    static WORDS: OnceLock<HashSet<String>> = OnceLock::new();
    WORDS.get_or_init(|| super::command_vocabulary().into_iter().collect())
}

/// The height or speed class the lexicon gives `command`'s words that no word reader knows (in
/// any form) and that are not the scene's `labels`' words, when they agree on one ("mosey past
/// the jar", "they scurried by the kettle"). A word the readers know is theirs to read, even
/// where they say nothing of it ("what's the hurry, slow it down" is not the lexicon's "hurry").
pub fn lexicon_class(command: &str, labels: &[&str]) -> Option<CommandClass> {
    let label_words: Vec<String> = labels.iter().flat_map(|label| words(label)).collect();
    let mut found = words(command).into_iter().filter(|word| !label_words.contains(word)).filter_map(|word| {
        let forms = lemma_forms(&word);
        if forms.iter().any(|form| known_words().contains(form)) {
            return None;
        }
        forms.into_iter().find_map(|form| lexicon().get(form.as_str()).copied())
    });
    let first = found.next()?;
    found.all(|class| class == first).then_some(first)
}

/// `word` and the forms it may be an inflection of: "scurries", "scurried" → "scurry";
/// "ambling", "ambled" → "amble"; "zipping" → "zip"; "dashes" → "dash".
fn lemma_forms(word: &str) -> Vec<String> {
    let mut forms = vec![word.to_string()];
    for (ending, replacement) in
        [("ies", "y"), ("ied", "y"), ("es", ""), ("s", ""), ("ed", ""), ("ed", "e"), ("ing", ""), ("ing", "e")]
    {
        if let Some(stem) = word.strip_suffix(ending).filter(|stem| stem.len() >= 2) {
            forms.push(format!("{stem}{replacement}"));
            // A doubled last consonant: "zipping", "zipped" → "zip".
            let bytes = stem.as_bytes();
            if replacement.is_empty() && bytes.len() >= 3 && bytes[bytes.len() - 1] == bytes[bytes.len() - 2] {
                forms.push(stem[..stem.len() - 1].to_string());
            }
        }
    }
    forms
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A lexicon word of `class` that no reader knows, taken from the file (no word is written
    /// here: the fresh held-out grammar's words must not appear in the readers' code).
    fn unknown_word_of(class: CommandClass) -> &'static str {
        let mut entries: Vec<(&str, CommandClass)> = lexicon().iter().map(|(w, c)| (*w, *c)).collect();
        entries.sort();
        entries.into_iter().find(|(word, c)| *c == class && !known_words().contains(*word)).expect("an unknown word").0
    }

    #[test]
    fn words_no_reader_knows_read_as_the_lexicon_says_in_any_form() {
        for class in [CommandClass::Slower, CommandClass::Faster] {
            let word = unknown_word_of(class);
            assert_eq!(lexicon_class(&format!("please {word} past the jar"), &["jar"]), Some(class), "{word}");
            assert_eq!(lexicon_class(&format!("it {word}s by the kettle"), &["jar"]), Some(class), "{word}s");
        }
        let (slow, fast) = (unknown_word_of(CommandClass::Slower), unknown_word_of(CommandClass::Faster));
        assert_eq!(lexicon_class(&format!("{slow} then {fast}"), &[]), None, "classes that disagree say nothing");
        assert_eq!(lexicon_class(&format!("avoid the {fast}"), &[fast]), None, "a label's words are its name");
        assert_eq!(lexicon_class("mosey past the jar", &["jar"]), None, "the readers' words are theirs");
        assert_eq!(lexicon_class("what's the hurry, slow it down", &[]), None);
        assert_eq!(lexicon_class("move a little to the left", &["jar"]), None);
        assert!(lexicon().len() > 30 && lexicon().values().all(|class| class.channel() != crate::data::Channel::Plane));
    }

    #[test]
    fn inflections_lead_back_to_the_lemma() {
        for (word, lemma) in
            [("scurries", "scurry"), ("ambling", "amble"), ("zipping", "zip"), ("dashes", "dash"), ("climbed", "climb")]
        {
            assert!(lemma_forms(word).iter().any(|form| form == lemma), "{word}");
        }
    }
}
