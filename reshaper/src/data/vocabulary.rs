//! The object-name vocabulary: ImageNet class names and synonyms, split into names used in
//! training and names kept for the novel split (every class with id ≡ 7 mod 10, minus names
//! another class shares).

use rand::Rng;
use rand::seq::IndexedRandom;

/// The ImageNet class list, `class_id<TAB>name|synonym|...` per line after a header.
pub const IMAGENET_CLASS_NAMES: &str = include_str!("../../data/imagenet_class_names.tsv");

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
            let malformed = || VocabularyError::Malformed { line: number + 1, text: line.to_string() };
            let (id, names) = line.split_once('\t').ok_or_else(malformed)?;
            let id: u32 = id.trim().parse().map_err(|_| malformed())?;
            let names: Vec<String> =
                names.split('|').map(str::trim).filter(|n| !n.is_empty()).map(String::from).collect();
            if names.is_empty() {
                return Err(malformed());
            }
            if id % 10 == 7 { novel.push(names) } else { train_classes.push(names) }
        }
        let train_names: std::collections::HashSet<&String> = train_classes.iter().flatten().collect();
        let novel_classes = novel
            .iter()
            .map(|names| names.iter().filter(|n| !train_names.contains(n)).cloned().collect::<Vec<_>>())
            .filter(|names| !names.is_empty())
            .collect();
        Ok(Vocabulary { train_classes, novel_classes })
    }

    /// `count` distinct object names from distinct classes of the chosen part.
    pub fn draw_labels(&self, rng: &mut impl Rng, count: usize, novel: bool) -> Vec<String> {
        let classes = if novel { &self.novel_classes } else { &self.train_classes };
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
        let train: std::collections::HashSet<&String> = vocabulary.train_classes.iter().flatten().collect();
        assert!(vocabulary.novel_classes.iter().flatten().all(|n| !train.contains(n)));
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
}
