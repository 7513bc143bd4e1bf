//! The fresh grammar's reserved words against everything the models and word readers were made
//! from: the fitted grammars, [`crate::model::command_vocabulary`] and the string literals of the
//! word readers' code (`model/`, `follow.rs`, `follow/`), each word with its inflections.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use super::{reserved, words};
use crate::data::command_words;
use crate::data::language::training_grammar;
use crate::data::motion_phrasing::motion_training_grammar;
use crate::data::probe_phrasing::probe_grammar;

/// The words of a reserved entry that make it the fresh grammar's own: a single word itself,
/// and of a phrase the words no fitted grammar says.
fn own_words(entry: &str, fitted: &BTreeSet<String>) -> Vec<String> {
    let all = words(entry);
    match all.len() {
        1 => all,
        _ => all.into_iter().filter(|w| !fitted.contains(w)).collect(),
    }
}

const SUFFIXES: &[&str] =
    &["s", "es", "ed", "d", "ing", "er", "ers", "est", "ier", "iest", "ily", "ly", "y", "ish", "ness"];

/// Whether `form` is `base` or an inflection of it ("zip": "zips", "zippy", "zippier").
fn inflects(base: &str, form: &str) -> bool {
    if base == form {
        return true;
    }
    let Some(last) = base.chars().last().filter(|_| base.len() >= 3) else { return false };
    let stem = &base[..base.len() - last.len_utf8()];
    SUFFIXES.iter().any(|suffix| {
        let vowel = suffix.starts_with(['a', 'e', 'i', 'o', 'u', 'y']);
        form == format!("{base}{suffix}")
            || (vowel && form == format!("{base}{last}{suffix}"))
            || (vowel && matches!(last, 'e' | 'y') && base.len() >= 4 && form == format!("{stem}{suffix}"))
            || (last == 'y' && form == format!("{stem}i{suffix}"))
    })
}

fn collides(a: &str, b: &str) -> bool {
    inflects(a, b) || inflects(b, a)
}

/// The words inside the string literals of Rust source, roughly: "…" and r#"…"# outside
/// comments, and "…" inside a comment line.
fn literal_words(source: &str) -> Vec<String> {
    let chars: Vec<char> = source.chars().collect();
    let mut literals = String::new();
    let mut i = 0;
    while i < chars.len() {
        let next = chars.get(i + 1).copied();
        match chars[i] {
            '/' if next == Some('/') || next == Some('*') => {
                let close = if next == Some('/') { "\n" } else { "*/" };
                let rest: String = chars[i..].iter().collect();
                let end = rest.find(close).map_or(rest.len(), |e| e + close.len());
                for (k, part) in rest[..end].split('"').enumerate() {
                    if k % 2 == 1 {
                        literals.push_str(part);
                        literals.push(' ');
                    }
                }
                i += rest[..end].chars().count();
            }
            '\'' => {
                i += if next == Some('\\') {
                    4
                } else if chars.get(i + 2) == Some(&'\'') {
                    3
                } else {
                    1
                }
            }
            'r' if (next == Some('#') || next == Some('"'))
                && (i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_')) =>
            {
                let hashes = chars[i + 1..].iter().take_while(|c| **c == '#').count();
                let start = i + 1 + hashes;
                if chars.get(start) != Some(&'"') {
                    i += 1;
                    continue;
                }
                let close: String = std::iter::once('"').chain(std::iter::repeat_n('#', hashes)).collect();
                let rest: String = chars[start + 1..].iter().collect();
                let end = rest.find(&close).unwrap_or(rest.len());
                literals.push_str(&rest[..end]);
                literals.push(' ');
                i = start + 1 + rest[..end].chars().count() + close.chars().count();
            }
            '"' => {
                i += 1;
                while i < chars.len() && chars[i] != '"' {
                    literals.push(if chars[i] == '\\' { ' ' } else { chars[i] });
                    i += if chars[i] == '\\' { 2 } else { 1 };
                }
                literals.push(' ');
                i += 1;
            }
            _ => i += 1,
        }
    }
    words(&literals)
}

/// Every `.rs` file of the word readers: `model/` and `follow.rs` with `follow/`.
fn reader_sources() -> Vec<PathBuf> {
    fn walk(dir: &Path, files: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("the source directory reads") {
            let path = entry.expect("a directory entry reads").path();
            if path.is_dir() {
                walk(&path, files);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
    }
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![src.join("follow.rs")];
    walk(&src.join("model"), &mut files);
    walk(&src.join("follow"), &mut files);
    files.sort();
    files
}

#[test]
fn no_fresh_word_occurs_in_a_fitted_grammar() {
    let fitted: Vec<String> = [training_grammar(), probe_grammar(), motion_training_grammar()]
        .iter()
        .flat_map(|g| g.word_sequences())
        .collect();
    let found: Vec<&str> = reserved().filter(|word| fitted.iter().any(|t| t.contains(&format!(" {word} ")))).collect();
    assert!(found.is_empty(), "fresh words in a fitted grammar: {found:?}");
    let fitted: BTreeSet<String> = command_words().into_iter().collect();
    for entry in reserved() {
        assert!(!own_words(entry, &fitted).is_empty(), "{entry:?} has no word of its own");
    }
}

#[test]
fn no_fresh_word_occurs_in_the_command_vocabulary() {
    let fitted: BTreeSet<String> = command_words().into_iter().collect();
    let vocabulary: BTreeSet<String> =
        crate::model::command_vocabulary().iter().chain(&fitted).flat_map(|w| words(w)).collect();
    let found: Vec<String> = reserved()
        .flat_map(|entry| own_words(entry, &fitted))
        .filter_map(|own| {
            let hits: Vec<&String> = vocabulary.iter().filter(|v| collides(&own, v)).collect();
            (!hits.is_empty()).then(|| format!("{own} ({hits:?})"))
        })
        .collect();
    assert!(found.is_empty(), "fresh words (or their inflections) in the command vocabulary: {found:?}");
}

#[test]
fn no_fresh_word_occurs_in_a_string_literal_of_the_word_readers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut in_files: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for path in reader_sources() {
        let source = std::fs::read_to_string(&path).expect("a source file reads");
        let name = path.strip_prefix(src).unwrap_or(&path).display().to_string();
        assert!(!source.contains("FRESH_") && !source.contains("fresh_phrasing"), "{name} reads the fresh words");
        for word in literal_words(&source) {
            in_files.entry(word).or_default().insert(name.clone());
        }
    }
    let fitted: BTreeSet<String> = command_words().into_iter().collect();
    let mut found = Vec::new();
    for own in reserved().flat_map(|entry| own_words(entry, &fitted)) {
        for (word, files) in in_files.iter().filter(|(word, _)| collides(&own, word)) {
            found.push(format!("{own} as {word:?} in {files:?}"));
        }
    }
    assert!(found.is_empty(), "fresh words in the word readers' string literals:\n{}", found.join("\n"));
}

#[test]
fn the_literal_reader_finds_strings_and_skips_code() {
    let source = "let x = \"Scooch a\\nnotch\"; // a \"quoted\" word\nlet y = r#\"raw \"words\"#; 'c'; fn skip() {}";
    assert_eq!(literal_words(source), ["scooch", "a", "notch", "quoted", "raw", "words"]);
    assert!(collides("zip", "zippier") && collides("zippy", "zip") && collides("ease", "easing"));
    assert!(!collides("tone", "ton") && !collides("nip", "snip") && !collides("the", "thing"));
    assert!(!collides("ta", "tad") && collides("easy", "easier") && collides("hop", "hopping"));
}
