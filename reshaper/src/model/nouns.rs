//! Object names by kind: whether two names are one kind of thing, by WordNet 3.0's hierarchy
//! of the nouns of artifacts, foods, plants, natural objects and substances
//! (`reshaper/data/object_nouns.tsv`, written by `examples/derive_nouns.rs`), and what that
//! says of the object a command names. The sentence encoder cannot tell: it puts "tamper"
//! nearer "grinder" (0.37) than "tin" is to "can" (0.20).

use std::collections::HashMap;
use std::sync::OnceLock;

use super::naming::{can_name_a_thing, named_object, names_label, same_name, singular, words};

/// The hierarchy file: per synset its one-word lemmas with their sense ranks (`pot:4`), a tab,
/// and its hypernyms' line numbers.
const NOUNS: &str = include_str!("../../data/object_nouns.tsv");
/// Hypernym steps from a name up to the label's name it can be a kind of ("planter" to "pot",
/// "cellphone" to "phone" by way of "radiotelephone"): the file keeps this many above each
/// synset. A name more general than the label's may be only one step above it ("urn" for
/// "samovar"; not "machine" for "grinder").
const KIND_STEPS: usize = 2;
/// The senses of a word looked at, most frequent first: "can" as a tin can, not as a toilet
/// (its fifth), "cup" as a container, not a trophy (its eighth); "tin" names a can fourth.
const SENSES: usize = 4;

/// The parsed hierarchy.
struct Nouns {
    /// Each lemma's synsets (line numbers) among its first [`SENSES`] senses.
    senses: HashMap<&'static str, Vec<usize>>,
    /// Each synset's hypernyms.
    hypernyms: Vec<Vec<usize>>,
}

/// The hierarchy, parsed once.
fn nouns() -> &'static Nouns {
    static NOUNS_TABLE: OnceLock<Nouns> = OnceLock::new();
    NOUNS_TABLE.get_or_init(|| {
        let mut senses: HashMap<&'static str, Vec<usize>> = HashMap::new();
        let mut hypernyms = Vec::new();
        for (line, text) in NOUNS.lines().filter(|line| !line.starts_with('#')).enumerate() {
            let (lemmas, parents) = text.split_once('\t').unwrap_or((text, ""));
            for (lemma, rank) in lemmas.split_whitespace().filter_map(|lemma| lemma.split_once(':')) {
                if rank.parse::<usize>().is_ok_and(|rank| rank <= SENSES) {
                    senses.entry(lemma).or_default().push(line);
                }
            }
            hypernyms.push(parents.split_whitespace().filter_map(|p| p.parse().ok()).collect());
        }
        Nouns { senses, hypernyms }
    })
}

/// Parses the hierarchy now (about as long as a command's encoding), so that no command waits
/// for it; later calls do nothing.
pub(crate) fn parse_once() {
    nouns();
}

impl Nouns {
    /// The synsets `word` names, singular or as written.
    fn senses_of(&self, word: &str) -> &[usize] {
        let singular = singular(word);
        self.senses.get(singular.as_str()).or_else(|| self.senses.get(word)).map_or(&[], Vec::as_slice)
    }

    /// The hypernyms of `synset` up to `steps` above it.
    fn ancestors(&self, synset: usize, steps: usize) -> Vec<usize> {
        let mut found = Vec::new();
        let mut frontier = vec![synset];
        for _ in 0..steps {
            frontier = frontier.iter().flat_map(|&s| self.hypernyms.get(s).into_iter().flatten()).copied().collect();
            found.extend(&frontier);
        }
        found
    }
}

/// Whether `name` can name a thing called `label_name`: a sense of each is one synset ("tin"
/// and "can"), `name`'s is a kind of `label_name`'s within [`KIND_STEPS`] ("planter" and
/// "pot"), or one step more general ("urn" and "samovar"). Not "tamper" and "grinder", "sifter"
/// and "sack", "machine" and "grinder".
pub(crate) fn one_kind(name: &str, label_name: &str) -> bool {
    let nouns = nouns();
    let (names, labels) = (nouns.senses_of(name), nouns.senses_of(label_name));
    names.iter().any(|&named| {
        let above = nouns.ancestors(named, KIND_STEPS);
        labels
            .iter()
            .any(|&label| named == label || above.contains(&label) || nouns.ancestors(label, 1).contains(&named))
    })
}

/// The head of `command`'s named object phrase and of `label`, when the phrase shares a word
/// with the label but its head is none of the label's words ("the coffee tamper" beside a
/// coffee grinder → "tamper", "grinder"; the head of "bucket of tulips" is "bucket"): the shared
/// word makes the command similar to the label, and only the heads tell whether they are the
/// same thing. `None` when the label names it ([`names_label`]), they share no word, or WordNet
/// knows the heads as one kind of thing ("paint tin" and "paint can").
pub(crate) fn borrowed_name(command: &str, label: &str) -> Option<BorrowedName> {
    if names_label(command, label) {
        return None;
    }
    let label_words = words(label);
    let phrase = named_object(command)?;
    let naming: Vec<&String> = phrase.iter().filter(|word| can_name_a_thing(word)).collect();
    let (head, modifiers) = naming.split_last()?;
    let shared = label_words.iter().find(|label_word| modifiers.iter().any(|word| same_name(word, label_word)))?;
    let label_head = label_heads(label).into_iter().next()?;
    let head_named = label_words.iter().any(|label_word| same_name(head, label_word));
    let one_kind = one_kind(head, &label_head);
    (!head_named && !one_kind).then(|| BorrowedName { head: singular(head), label_head, shared: shared.clone() })
}

/// The heads of `label`: its last word, and around an "of" both nouns ("bucket" and "tulips" of
/// "bucket of tulips").
fn label_heads(label: &str) -> Vec<String> {
    let words = words(label);
    match words.iter().position(|word| word == "of") {
        Some(of) => words[..of].last().into_iter().chain(words.last()).cloned().collect(),
        None => words.last().into_iter().cloned().collect(),
    }
}

/// The head of `command`'s named object phrase: its last word that can name a thing.
fn named_head(command: &str) -> Option<String> {
    named_object(command)?.into_iter().rev().find(|word| can_name_a_thing(word))
}

/// The one label `command` names by kind, not by its words: the head of its named object
/// phrase is, in WordNet, one kind of thing with one label's head and with no other's ("keep
/// further from the tea urn" beside a samovar, "the clay planter" for a terracotta pot, "the
/// paint tin" for a paint can). `None` when no label or more than one is of its kind.
pub(crate) fn label_of_kind(command: &str, labels: &[&str]) -> Option<usize> {
    let head = named_head(command)?;
    let mut of_kind = labels
        .iter()
        .enumerate()
        .filter(|(_, label)| label_heads(label).iter().any(|label_head| one_kind(&head, label_head)));
    let (index, _) = of_kind.next()?;
    of_kind.next().is_none().then_some(index)
}

/// An object phrase's head and a label's, when the phrase shares only the word `shared` with
/// the label ([`borrowed_name`]).
#[derive(Debug, PartialEq)]
pub(crate) struct BorrowedName {
    /// The phrase's head, singular ("tamper").
    pub head: String,
    /// The label's head ("grinder"; "spool" of "spool of solder").
    pub label_head: String,
    /// The label's word the phrase also says ("coffee").
    pub shared: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_of_one_kind_are_told_from_names_of_two() {
        for (a, b) in
            [("tin", "can"), ("urn", "samovar"), ("planter", "pot"), ("pail", "bucket"), ("cellphone", "phone")]
        {
            assert!(one_kind(a, b), "{a} can name a {b}");
        }
        for (a, b) in
            [("tamper", "grinder"), ("sifter", "sack"), ("machine", "grinder"), ("can", "pot"), ("cup", "trophy")]
        {
            assert!(!one_kind(a, b), "{a} and {b} are two kinds");
        }
        assert!(one_kind("tins", "cans"), "plurals are their singulars");
        assert!(!one_kind("kitchenaid", "mixer"), "a name WordNet lacks is no kind");
    }

    #[test]
    fn a_name_sharing_only_a_modifier_with_a_label_is_told_by_its_head() {
        let heads = |command: &str, label: &str| borrowed_name(command, label).map(|b| (b.head, b.label_head));
        let pair = |a: &str, b: &str| Some((a.to_string(), b.to_string()));
        assert_eq!(heads("skim closer to the coffee tamper", "coffee grinder"), pair("tamper", "grinder"));
        assert_eq!(heads("keep away from the flower press", "flower vase"), pair("press", "vase"));
        assert_eq!(heads("closer to the tulip pail", "bucket of tulips"), None);
        assert_eq!(heads("stay away from the cake tins", "cake stand"), pair("tin", "stand"));
        assert_eq!(heads("closer to the coffee grinder", "coffee grinder"), None);
        assert_eq!(heads("closer to the grinder", "coffee grinder"), None);
        assert_eq!(heads("avoid the teapot", "coffee grinder"), None);
        assert_eq!(heads("go a bit to the left", "coffee grinder"), None);
        assert_eq!(heads("closer to the paint tin, mate", "paint can"), None);
    }

    #[test]
    fn a_label_is_named_by_another_name_of_its_kind_when_no_other_label_is_of_it() {
        let labels = ["samovar", "coffee grinder", "terracotta pot", "paint can", "bucket of tulips"];
        assert_eq!(label_of_kind("tuck in near the clay planter", &labels), Some(2));
        assert_eq!(label_of_kind("mind the tin", &labels), Some(3));
        assert_eq!(label_of_kind("closer to the pail", &labels), Some(4));
        assert_eq!(label_of_kind("skim closer to the coffee tamper", &labels), None);
        assert_eq!(label_of_kind("go a bit to the left", &labels), None);
        // An urn is a kind of pot, and a samovar a kind of urn: two labels, so neither.
        assert_eq!(label_of_kind("keep further from the tea urn", &labels), None);
        assert_eq!(label_of_kind("keep further from the tea urn", &["samovar", "tea caddy"]), Some(0));
    }
}
