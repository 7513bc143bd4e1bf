//! `TextFeaturizer`, the embedding cache, `target_accuracy` and the byte decoding, on a
//! deterministic stand-in encoder (no model files needed).

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use reshaper::text::{
    DEFAULT_SIMILARITY_FILL, EmbeddingCache, Embeddings, TargetCase, TextEncoder, TextError, TextFeatureConfig,
    TextFeaturizer, command_from_bytes, target_accuracy,
};

const WORDS: [&str; 4] = ["glass", "bottle", "phone", "go"];

/// Embeds a text as its normalised counts of [`WORDS`] plus a constant (so no text has zero
/// length), and counts how many texts it was asked to encode.
struct WordCounter {
    identity: String,
    encoded: AtomicUsize,
}

impl WordCounter {
    fn new(identity: &str) -> Arc<Self> {
        Arc::new(Self { identity: identity.to_string(), encoded: AtomicUsize::new(0) })
    }

    fn encoded(&self) -> usize {
        self.encoded.load(Ordering::SeqCst)
    }
}

impl TextEncoder for WordCounter {
    fn embed(&self, texts: &[&str]) -> Result<Embeddings, TextError> {
        self.encoded.fetch_add(texts.len(), Ordering::SeqCst);
        let mut values = Vec::new();
        for text in texts {
            let mut row: Vec<f32> = WORDS.iter().map(|word| text.matches(word).count() as f32).collect();
            row.push(0.1);
            let norm = row.iter().map(|x| x * x).sum::<f32>().sqrt();
            values.extend(row.iter().map(|x| x / norm));
        }
        Embeddings::new(5, values, vec![false; texts.len()], vec![0; texts.len()])
    }

    fn dim(&self) -> usize {
        5
    }

    fn identity(&self) -> &str {
        &self.identity
    }
}

fn featurizer(max_objects: usize) -> (Arc<WordCounter>, TextFeaturizer) {
    let encoder = WordCounter::new("word-counter");
    let config = TextFeatureConfig { max_objects, similarity_fill: DEFAULT_SIMILARITY_FILL };
    (encoder.clone(), TextFeaturizer::new(encoder, config))
}

#[test]
fn features_concatenate_embedding_and_padded_similarity_in_scene_order() {
    let (_, featurizer) = featurizer(4);
    let features = featurizer.features("keep away from the bottle", &["glass", "bottle", "phone"]).unwrap();
    assert_eq!(features.target_index, 1);
    assert_eq!(features.similarity.len(), 4);
    assert_eq!(features.object_mask, vec![true, true, true, false]);
    assert_eq!(features.similarity[3], DEFAULT_SIMILARITY_FILL);
    assert!(features.similarity[1] > features.similarity[0]);
    assert!(features.similarity[1] > features.similarity[2]);
    assert_eq!(features.target_similarity, features.similarity[1]);
    let input = features.model_input();
    assert_eq!(input.len(), featurizer.input_dim());
    assert_eq!(input.len(), 5 + 4);
    assert_eq!(&input[..5], features.command_embedding.as_slice());
    assert_eq!(&input[5..], features.similarity.as_slice());
}

#[test]
fn reordering_the_scene_reorders_the_similarity_vector() {
    let (_, featurizer) = featurizer(3);
    let forward = featurizer.features("go to the phone", &["glass", "phone"]).unwrap();
    let backward = featurizer.features("go to the phone", &["phone", "glass"]).unwrap();
    assert_eq!(forward.similarity[0], backward.similarity[1]);
    assert_eq!(forward.similarity[1], backward.similarity[0]);
    assert_eq!(forward.target_index, 1);
    assert_eq!(backward.target_index, 0);
}

#[test]
fn a_separate_label_encoder_scores_similarity_but_not_the_sentence_embedding() {
    let sentence = WordCounter::new("sentence");
    let labels = WordCounter::new("labels");
    let config = TextFeatureConfig::default();
    let featurizer = TextFeaturizer::new(sentence.clone(), config).with_label_encoder(labels.clone());
    featurizer.features("go to the glass", &["glass", "phone"]).unwrap();
    assert_eq!(sentence.encoded(), 1, "only the command");
    assert_eq!(labels.encoded(), 3, "command and both labels");
}

#[test]
fn recurring_labels_are_encoded_once() {
    let (encoder, featurizer) = featurizer(4);
    featurizer.features("go to the glass", &["glass", "phone"]).unwrap();
    let after_first = encoder.encoded();
    assert_eq!(after_first, 3);
    featurizer.features("go to the phone", &["glass", "phone"]).unwrap();
    assert_eq!(encoder.encoded(), after_first + 1, "only the new command is encoded");
    let stats = featurizer.cache().stats();
    assert_eq!(stats.entries, 4);
    assert!(stats.hits >= 3);
}

#[test]
fn cache_keeps_models_apart() {
    let cache = EmbeddingCache::new(16);
    let first = WordCounter::new("first");
    let second = WordCounter::new("second");
    cache.embed(first.as_ref(), &["glass"]).unwrap();
    cache.embed(second.as_ref(), &["glass"]).unwrap();
    assert_eq!(first.encoded(), 1);
    assert_eq!(second.encoded(), 1, "same text, other model: encoded again");
    assert_eq!(cache.stats().entries, 2);
}

#[test]
fn cache_returns_the_encoder_rows_in_request_order_with_duplicates() {
    let cache = EmbeddingCache::new(16);
    let encoder = WordCounter::new("order");
    let direct = encoder.embed(&["phone", "glass", "phone"]).unwrap();
    cache.embed(encoder.as_ref(), &["glass"]).unwrap();
    let cached = cache.embed(encoder.as_ref(), &["phone", "glass", "phone"]).unwrap();
    assert_eq!(cached, direct);
    assert_eq!(encoder.encoded(), 3 + 1 + 1, "\"phone\" encoded once, though asked twice");
}

#[test]
fn cache_evicts_the_least_recently_used_entry_beyond_capacity() {
    let cache = EmbeddingCache::new(2);
    let encoder = WordCounter::new("lru");
    cache.embed(encoder.as_ref(), &["glass"]).unwrap();
    cache.embed(encoder.as_ref(), &["phone"]).unwrap();
    cache.embed(encoder.as_ref(), &["glass"]).unwrap();
    cache.embed(encoder.as_ref(), &["bottle"]).unwrap();
    assert_eq!(cache.stats().entries, 2);
    let before = encoder.encoded();
    cache.embed(encoder.as_ref(), &["glass", "bottle"]).unwrap();
    assert_eq!(encoder.encoded(), before, "the recently used entries stayed");
    cache.embed(encoder.as_ref(), &["phone"]).unwrap();
    assert_eq!(encoder.encoded(), before + 1, "the least recently used one was evicted");
}

#[test]
fn empty_command_is_rejected() {
    let (_, featurizer) = featurizer(4);
    for command in ["", "   \t\n"] {
        let error = featurizer.features(command, &["glass"]).unwrap_err();
        assert!(matches!(error, TextError::EmptyCommand), "{command:?}: {error}");
    }
}

#[test]
fn empty_label_is_rejected_naming_its_index() {
    let (_, featurizer) = featurizer(4);
    let error = featurizer.features("go to the glass", &["glass", " "]).unwrap_err();
    assert!(matches!(error, TextError::EmptyLabel { index: 1 }), "{error}");
}

#[test]
fn scene_without_objects_is_rejected() {
    let (_, featurizer) = featurizer(4);
    let error = featurizer.features("go to the glass", &[]).unwrap_err();
    assert!(matches!(error, TextError::NoObjects), "{error}");
}

#[test]
fn more_objects_than_slots_is_rejected_naming_both_counts() {
    let (_, featurizer) = featurizer(2);
    let error = featurizer.features("go", &["glass", "phone", "bottle"]).unwrap_err();
    assert!(matches!(error, TextError::TooManyObjects { count: 3, max: 2 }), "{error}");
    assert!(error.to_string().contains('3') && error.to_string().contains('2'));
}

#[test]
fn target_accuracy_counts_argmax_hits() {
    let (_, featurizer) = featurizer(4);
    let labels = ["glass", "bottle", "phone"];
    let cases = [
        TargetCase { command: "away from the glass", labels: &labels, target: 0 },
        TargetCase { command: "closer to the phone", labels: &labels, target: 2 },
        TargetCase { command: "closer to the phone", labels: &labels, target: 1 },
    ];
    let accuracy = target_accuracy(&featurizer, cases).unwrap();
    assert_eq!((accuracy.correct, accuracy.total), (2, 3));
    assert!((accuracy.fraction() - 2.0 / 3.0).abs() < 1e-12);
}

#[test]
fn target_accuracy_rejects_a_target_outside_the_labels() {
    let (_, featurizer) = featurizer(4);
    let labels = ["glass"];
    let cases = [TargetCase { command: "go to the glass", labels: &labels, target: 1 }];
    let error = target_accuracy(&featurizer, cases).unwrap_err();
    assert!(matches!(error, TextError::TargetOutOfRange { case: 0, target: 1, labels: 1 }), "{error}");
}

#[test]
fn utf8_bytes_decode_to_the_command() {
    assert_eq!(command_from_bytes("go to the café".as_bytes()).unwrap(), "go to the café");
}

#[test]
fn invalid_utf8_is_rejected_naming_the_offset_and_byte() {
    let error = command_from_bytes(b"go \xff left").unwrap_err();
    assert!(matches!(error, TextError::NotUtf8 { offset: 3, byte: 0xff }), "{error}");
    assert!(error.to_string().contains("0xff") && error.to_string().contains("offset 3"));
}

#[test]
fn embeddings_reject_rows_of_the_wrong_length() {
    let error = Embeddings::new(3, vec![1.0; 5], vec![false; 2], vec![0; 2]).unwrap_err();
    assert!(matches!(error, TextError::LengthMismatch { expected: 6, found: 5, .. }), "{error}");
}
