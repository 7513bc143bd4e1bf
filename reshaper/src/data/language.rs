//! Command classes, intensities, templates and the object-name vocabulary.
//!
//! Templates are the paper's (`{stay|pass|walk|drive} {a bit|a little|much|a lot|very|-}
//! {closer to the|further away from the} <obj>`, `keep a {smaller|bigger} distance from the
//! <obj>`, `{stay on the|go to the|-} {left|right|front|back}`) plus our paraphrases. Some
//! templates and some intensity words are **novel**: they are only used in the novel split, as
//! are the object names of every tenth ImageNet class (class id ≡ 7 mod 10) that no other class
//! shares.

use std::fmt;

use rand::Rng;
use rand::seq::IndexedRandom;
use serde::{Deserialize, Serialize};

use crate::frame::Point2;

/// The ImageNet class list, `class_id<TAB>name|synonym|...` per line after a header.
pub const IMAGENET_CLASS_NAMES: &str = include_str!("../../data/imagenet_class_names.tsv");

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
}

impl CommandClass {
    /// Every class, in index order.
    pub const ALL: [CommandClass; 6] = [
        CommandClass::Closer,
        CommandClass::Further,
        CommandClass::Left,
        CommandClass::Right,
        CommandClass::Front,
        CommandClass::Back,
    ];

    /// The class's index in [`CommandClass::ALL`] (the dataset's `class` array).
    pub fn index(self) -> u32 {
        CommandClass::ALL
            .iter()
            .position(|c| *c == self)
            .unwrap_or(0) as u32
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
        }
    }

    /// Whether the command names a target object (closer and further).
    pub fn has_target(self) -> bool {
        matches!(self, CommandClass::Closer | CommandClass::Further)
    }

    /// The direction in the model frame, for direction classes.
    pub fn direction(self) -> Option<Point2> {
        match self {
            CommandClass::Closer | CommandClass::Further => None,
            CommandClass::Left => Some([-1.0, 0.0]),
            CommandClass::Right => Some([1.0, 0.0]),
            CommandClass::Front => Some([0.0, 1.0]),
            CommandClass::Back => Some([0.0, -1.0]),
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
    /// "a bit", "a little": weight 0.7.
    ABit,
    /// No intensity word: weight 1.0.
    Normal,
    /// "much", "a lot", "very": weight 1.5.
    Much,
}

impl Intensity {
    /// Every intensity, weakest first.
    pub const ALL: [Intensity; 3] = [Intensity::ABit, Intensity::Normal, Intensity::Much];

    /// The paper's weight of the semantic cost.
    pub fn weight(self) -> f64 {
        match self {
            Intensity::ABit => 0.7,
            Intensity::Normal => 1.0,
            Intensity::Much => 1.5,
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

/// Where a template puts its intensity words.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    /// Before a comparative: "{a bit} closer", "{much} further"; nothing for normal.
    Comparative,
    /// A quantity of "more": "{a little more} room"; "more" for normal.
    More,
    /// After the phrase: "hug the cup{ a bit}"; nothing for normal.
    Trailing,
    /// After an article, before a comparative: "a {much} bigger"; nothing for normal.
    Article,
    /// No intensity slot: the template only says normal-intensity commands.
    None,
}

/// One phrasing of a command.
#[derive(Debug, Clone, Copy)]
struct Template {
    id: &'static str,
    pattern: &'static str,
    slot: Slot,
    novel: bool,
}

const fn t(id: &'static str, pattern: &'static str, slot: Slot, novel: bool) -> Template {
    Template {
        id,
        pattern,
        slot,
        novel,
    }
}

const CLOSER: &[Template] = &[
    t(
        "closer/paper-comparative",
        "{verb} {int} closer to the {obj}",
        Slot::Comparative,
        false,
    ),
    t(
        "closer/paper-distance",
        "keep a {int} smaller distance from the {obj}",
        Slot::Article,
        false,
    ),
    t(
        "closer/get-closer",
        "get {int} closer to the {obj}",
        Slot::Comparative,
        false,
    ),
    t(
        "closer/nearer",
        "move {int} nearer to the {obj}",
        Slot::Comparative,
        false,
    ),
    t("closer/hug", "hug the {obj}{int}", Slot::Trailing, false),
    t(
        "closer/approach",
        "approach the {obj}{int}",
        Slot::Trailing,
        false,
    ),
    t(
        "closer/brush-past",
        "brush past the {obj}{int}",
        Slot::Trailing,
        true,
    ),
    t(
        "closer/less-room",
        "leave the {obj} {int} less room",
        Slot::Comparative,
        true,
    ),
    t(
        "closer/tighter",
        "swing {int} tighter around the {obj}",
        Slot::Comparative,
        true,
    ),
];

const FURTHER: &[Template] = &[
    t(
        "further/paper-comparative",
        "{verb} {int} further away from the {obj}",
        Slot::Comparative,
        false,
    ),
    t(
        "further/paper-distance",
        "keep a {int} bigger distance from the {obj}",
        Slot::Article,
        false,
    ),
    t(
        "further/steer-clear",
        "steer clear of the {obj}{int}",
        Slot::Trailing,
        false,
    ),
    t(
        "further/farther",
        "move {int} farther from the {obj}",
        Slot::Comparative,
        false,
    ),
    t(
        "further/avoid",
        "avoid the {obj}{int}",
        Slot::Trailing,
        false,
    ),
    t(
        "further/more-space",
        "keep {int} space from the {obj}",
        Slot::More,
        false,
    ),
    t(
        "further/more-room",
        "give the {obj} {int} room",
        Slot::More,
        true,
    ),
    t(
        "further/wider",
        "swing {int} wider around the {obj}",
        Slot::Comparative,
        true,
    ),
    t(
        "further/stay-away",
        "stay away from the {obj}{int}",
        Slot::Trailing,
        true,
    ),
];

const DIRECTION: &[Template] = &[
    t(
        "direction/paper-stay",
        "stay on the {dir}",
        Slot::None,
        false,
    ),
    t("direction/paper-go", "go to the {dir}", Slot::None, false),
    t("direction/paper-bare", "{dir}", Slot::None, false),
    t(
        "direction/more-to",
        "move {int} to the {dir}",
        Slot::More,
        false,
    ),
    t(
        "direction/shift",
        "shift the path {int} to the {dir}",
        Slot::More,
        false,
    ),
    t(
        "direction/keep-to",
        "keep {int} to the {dir}",
        Slot::More,
        false,
    ),
    t(
        "direction/veer",
        "veer {int} towards the {dir}",
        Slot::More,
        true,
    ),
    t(
        "direction/favour",
        "favour the {dir} side{int}",
        Slot::Trailing,
        true,
    ),
];

const VERBS: &[&str] = &["stay", "pass", "walk", "drive"];

/// Intensity phrases per slot: (intensity, phrase, novel).
const COMPARATIVE: &[(Intensity, &str, bool)] = &[
    (Intensity::ABit, "a bit", false),
    (Intensity::ABit, "a little", false),
    (Intensity::ABit, "slightly", false),
    (Intensity::ABit, "somewhat", true),
    (Intensity::Normal, "", false),
    (Intensity::Much, "much", false),
    (Intensity::Much, "a lot", false),
    (Intensity::Much, "very", false),
    (Intensity::Much, "far", false),
    (Intensity::Much, "way", true),
];

const MORE: &[(Intensity, &str, bool)] = &[
    (Intensity::ABit, "a bit more", false),
    (Intensity::ABit, "a little more", false),
    (Intensity::ABit, "slightly more", false),
    (Intensity::ABit, "somewhat more", true),
    (Intensity::Normal, "more", false),
    (Intensity::Much, "much more", false),
    (Intensity::Much, "a lot more", false),
    (Intensity::Much, "far more", false),
    (Intensity::Much, "way more", true),
];

const ARTICLE: &[(Intensity, &str, bool)] = &[
    (Intensity::ABit, "slightly", false),
    (Intensity::ABit, "somewhat", true),
    (Intensity::Normal, "", false),
    (Intensity::Much, "much", false),
    (Intensity::Much, "far", false),
    (Intensity::Much, "very much", false),
    (Intensity::Much, "way", true),
];

const TRAILING: &[(Intensity, &str, bool)] = &[
    (Intensity::ABit, " a bit", false),
    (Intensity::ABit, " a little", false),
    (Intensity::ABit, " slightly", false),
    (Intensity::ABit, " just a touch", true),
    (Intensity::Normal, "", false),
    (Intensity::Much, " a lot", false),
    (Intensity::Much, " by a wide margin", false),
    (Intensity::Much, " by a mile", true),
];

/// The object names of ImageNet, split into names used in training and names kept for the
/// novel split.
#[derive(Debug, Clone, PartialEq)]
pub struct Vocabulary {
    /// Per training class, its names (synonyms).
    pub train_classes: Vec<Vec<String>>,
    /// Per novel class, its names that no training class uses.
    pub novel_classes: Vec<Vec<String>>,
}

/// A problem with the class-name list.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VocabularyError {
    /// A line is not `id<TAB>names`.
    #[error("class-name line {line} is malformed: {text:?}")]
    Malformed {
        /// 1-based line number.
        line: usize,
        /// The line.
        text: String,
    },
}

impl Vocabulary {
    /// The built-in ImageNet vocabulary.
    pub fn imagenet() -> Vocabulary {
        Vocabulary::parse(IMAGENET_CLASS_NAMES).expect("the built-in class list is well formed")
    }

    /// Parses a `class_id<TAB>name|synonym|...` list (first line a header). Classes with id ≡ 7
    /// (mod 10) are novel; a novel name that a training class also uses is dropped.
    pub fn parse(text: &str) -> Result<Vocabulary, VocabularyError> {
        let mut train_classes = Vec::new();
        let mut novel = Vec::new();
        for (number, line) in text.lines().enumerate().skip(1) {
            if line.trim().is_empty() {
                continue;
            }
            let malformed = || VocabularyError::Malformed {
                line: number + 1,
                text: line.to_string(),
            };
            let (id, names) = line.split_once('\t').ok_or_else(malformed)?;
            let id: u32 = id.trim().parse().map_err(|_| malformed())?;
            let names: Vec<String> = names
                .split('|')
                .map(str::trim)
                .filter(|n| !n.is_empty())
                .map(String::from)
                .collect();
            if names.is_empty() {
                return Err(malformed());
            }
            if id % 10 == 7 {
                novel.push(names)
            } else {
                train_classes.push(names)
            }
        }
        let train_names: std::collections::HashSet<&String> =
            train_classes.iter().flatten().collect();
        let novel_classes = novel
            .iter()
            .map(|names| {
                names
                    .iter()
                    .filter(|n| !train_names.contains(n))
                    .cloned()
                    .collect::<Vec<_>>()
            })
            .filter(|names| !names.is_empty())
            .collect();
        Ok(Vocabulary {
            train_classes,
            novel_classes,
        })
    }

    /// `count` distinct object names from distinct classes of the chosen part.
    pub fn draw_labels(&self, rng: &mut impl Rng, count: usize, novel: bool) -> Vec<String> {
        let classes = if novel {
            &self.novel_classes
        } else {
            &self.train_classes
        };
        let mut labels: Vec<String> = Vec::with_capacity(count);
        let chosen = rand::seq::index::sample(rng, classes.len(), count.min(classes.len()));
        for class in chosen.iter() {
            let names = &classes[class];
            let name = names.choose(rng).expect("a class has names");
            let fallback = names.iter().find(|n| !labels.contains(n));
            match (labels.contains(name), fallback) {
                (false, _) => labels.push(name.clone()),
                (true, Some(other)) => labels.push(other.clone()),
                (true, None) => {}
            }
        }
        labels
    }
}

/// A command sentence and how it was made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Phrase {
    /// The command text.
    pub text: String,
    /// The template's id ("further/steer-clear").
    pub template: String,
    /// Whether the template or an intensity word is reserved for the novel split.
    pub novel_phrasing: bool,
}

/// Writes command sentences from templates.
#[derive(Debug, Clone, Copy, Default)]
pub struct LabelGenerator;

impl LabelGenerator {
    /// A sentence saying `class` at `intensity` about `object` (ignored for directions). With
    /// `allow_novel`, novel templates are picked about half the time and novel words may appear;
    /// without it they never do.
    pub fn phrase(
        &self,
        rng: &mut impl Rng,
        class: CommandClass,
        intensity: Intensity,
        object: &str,
        allow_novel: bool,
    ) -> Phrase {
        let templates = match class {
            CommandClass::Closer => CLOSER,
            CommandClass::Further => FURTHER,
            _ => DIRECTION,
        };
        let usable =
            |template: &&Template| intensity == Intensity::Normal || template.slot != Slot::None;
        let known: Vec<&Template> = templates
            .iter()
            .filter(|t| !t.novel)
            .filter(usable)
            .collect();
        let novel: Vec<&Template> = templates
            .iter()
            .filter(|t| t.novel)
            .filter(usable)
            .collect();
        let pool = if allow_novel && !novel.is_empty() && rng.random_bool(0.5) {
            &novel
        } else {
            &known
        };
        let template = **pool.choose(rng).expect("every class has a usable template");
        let words = match template.slot {
            Slot::Comparative => COMPARATIVE,
            Slot::More => MORE,
            Slot::Trailing => TRAILING,
            Slot::Article => ARTICLE,
            Slot::None => &[(Intensity::Normal, "", false)][..],
        };
        let options: Vec<&(Intensity, &str, bool)> = words
            .iter()
            .filter(|(i, _, novel)| *i == intensity && (allow_novel || !novel))
            .collect();
        let &(_, word, novel_word) = *options
            .choose(rng)
            .expect("every slot has words for every intensity");
        let verb = *VERBS.choose(rng).expect("verbs exist");
        let text = template
            .pattern
            .replace("{verb}", verb)
            .replace("{int}", word)
            .replace("{obj}", object)
            .replace("{dir}", class.name());
        let text = text.split_whitespace().collect::<Vec<_>>().join(" ");
        Phrase {
            text,
            template: template.id.to_string(),
            novel_phrasing: template.novel || novel_word,
        }
    }

    /// The ids of every template, with whether each is novel.
    pub fn templates(&self) -> Vec<(&'static str, bool)> {
        CLOSER
            .iter()
            .chain(FURTHER)
            .chain(DIRECTION)
            .map(|t| (t.id, t.novel))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    use super::*;

    #[test]
    fn the_imagenet_vocabulary_keeps_novel_names_out_of_training() {
        let vocabulary = Vocabulary::imagenet();
        assert_eq!(vocabulary.train_classes.len(), 900);
        assert!(vocabulary.novel_classes.len() > 90);
        let train: std::collections::HashSet<&String> =
            vocabulary.train_classes.iter().flatten().collect();
        assert!(
            vocabulary
                .novel_classes
                .iter()
                .flatten()
                .all(|n| !train.contains(n))
        );
    }

    #[test]
    fn a_malformed_line_is_reported_with_its_number() {
        let error = Vocabulary::parse("header\n0\tcup\nnot a line\n").unwrap_err();
        assert!(error.to_string().contains("line 3"), "{error}");
    }

    #[test]
    fn drawn_labels_are_distinct() {
        let vocabulary = Vocabulary::imagenet();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..200 {
            let labels = vocabulary.draw_labels(&mut rng, 6, false);
            assert_eq!(labels.len(), 6);
            let unique: std::collections::HashSet<&String> = labels.iter().collect();
            assert_eq!(unique.len(), 6);
        }
    }

    #[test]
    fn phrases_without_novel_allowed_never_use_novel_phrasing() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..2000 {
            let class = *CommandClass::ALL.choose(&mut rng).unwrap();
            let intensity = *Intensity::ALL.choose(&mut rng).unwrap();
            let phrase = LabelGenerator.phrase(&mut rng, class, intensity, "teapot", false);
            assert!(!phrase.novel_phrasing, "{phrase:?}");
            assert!(!phrase.text.contains("  ") && !phrase.text.is_empty());
            if class.has_target() {
                assert!(phrase.text.contains("teapot"), "{phrase:?}");
            } else {
                assert!(phrase.text.contains(class.name()), "{phrase:?}");
            }
        }
    }

    #[test]
    fn no_phrase_doubles_an_article_or_an_intensity_word() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        for _ in 0..3000 {
            let class = *CommandClass::ALL.choose(&mut rng).unwrap();
            let intensity = *Intensity::ALL.choose(&mut rng).unwrap();
            let text = LabelGenerator
                .phrase(&mut rng, class, intensity, "cup", true)
                .text;
            assert!(
                !text.contains("a a ")
                    && !text.contains("more more")
                    && !text.contains("more less"),
                "{text}"
            );
        }
    }

    #[test]
    fn intensity_words_match_the_intensity() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for _ in 0..500 {
            let phrase = LabelGenerator.phrase(
                &mut rng,
                CommandClass::Further,
                Intensity::ABit,
                "cup",
                true,
            );
            let soft = ["a bit", "a little", "slightly", "somewhat", "a touch"];
            assert!(soft.iter().any(|w| phrase.text.contains(w)), "{phrase:?}");
        }
    }
}
