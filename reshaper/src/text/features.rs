//! The text part of the reshaping model's input, built in one place: the command's sentence
//! embedding followed by its similarity to each scene object's label.

use std::sync::Arc;

use super::{EmbeddingCache, TextEncoder, TextError, cosine};

/// Similarity given to the slots beyond the scene's objects: the lowest possible cosine, so an
/// absent object never looks like the best match.
pub const DEFAULT_SIMILARITY_FILL: f32 = -1.0;

/// Embeddings the featurizer's cache holds by default.
pub const DEFAULT_CACHE_CAPACITY: usize = 4096;

/// Layout of the similarity part of the features.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextFeatureConfig {
    /// Length of the similarity vector; scenes may have fewer objects, never more.
    pub max_objects: usize,
    /// Value of the similarity slots with no object behind them.
    pub similarity_fill: f32,
}

impl Default for TextFeatureConfig {
    fn default() -> Self {
        Self { max_objects: 8, similarity_fill: DEFAULT_SIMILARITY_FILL }
    }
}

/// The text features of one command in one scene.
#[derive(Debug, Clone, PartialEq)]
pub struct TextFeatures {
    /// The command's unit-length sentence embedding.
    pub command_embedding: Vec<f32>,
    /// Cosine similarity of the command to each object label, in scene order, padded to
    /// `max_objects` with the configured fill value.
    pub similarity: Vec<f32>,
    /// `true` for the slots that hold a real object.
    pub object_mask: Vec<bool>,
    /// Scene index of the object most similar to the command (the first on a tie).
    pub target_index: usize,
    /// Its similarity.
    pub target_similarity: f32,
    /// Whether the command was longer than the sentence encoder's maximum and was cut.
    pub command_truncated: bool,
    /// Tokens of the command the sentence encoder could only map to its unknown token.
    pub command_unknown_tokens: usize,
}

impl TextFeatures {
    /// The model's text input: `command_embedding` followed by `similarity`
    /// (length [`TextFeaturizer::input_dim`]).
    pub fn model_input(&self) -> Vec<f32> {
        let mut input = Vec::with_capacity(self.command_embedding.len() + self.similarity.len());
        input.extend_from_slice(&self.command_embedding);
        input.extend_from_slice(&self.similarity);
        input
    }
}

/// Builds [`TextFeatures`] from a sentence encoder and, optionally, a separate encoder for
/// command-to-label similarity (e.g. a CLIP text tower); embeddings are cached.
pub struct TextFeaturizer {
    sentence_encoder: Arc<dyn TextEncoder>,
    label_encoder: Option<Arc<dyn TextEncoder>>,
    cache: EmbeddingCache,
    config: TextFeatureConfig,
}

impl TextFeaturizer {
    /// A featurizer whose sentence encoder also scores labels, with a cache of
    /// [`DEFAULT_CACHE_CAPACITY`] embeddings.
    pub fn new(sentence_encoder: Arc<dyn TextEncoder>, config: TextFeatureConfig) -> Self {
        Self { sentence_encoder, label_encoder: None, cache: EmbeddingCache::new(DEFAULT_CACHE_CAPACITY), config }
    }

    /// Scores command-to-label similarity with `label_encoder` instead of the sentence encoder.
    pub fn with_label_encoder(mut self, label_encoder: Arc<dyn TextEncoder>) -> Self {
        self.label_encoder = Some(label_encoder);
        self
    }

    /// Replaces the embedding cache (e.g. to share one between featurizers or change its size).
    pub fn with_cache(mut self, cache: EmbeddingCache) -> Self {
        self.cache = cache;
        self
    }

    /// The similarity layout.
    pub fn config(&self) -> TextFeatureConfig {
        self.config
    }

    /// Length of [`TextFeatures::model_input`]: sentence embedding width + `max_objects`.
    pub fn input_dim(&self) -> usize {
        self.sentence_encoder.dim() + self.config.max_objects
    }

    /// The sentence encoder (shared: a clone of the `Arc` uses the same weights).
    pub fn sentence_encoder(&self) -> &Arc<dyn TextEncoder> {
        &self.sentence_encoder
    }

    /// The embedding cache (for its statistics).
    pub fn cache(&self) -> &EmbeddingCache {
        &self.cache
    }

    /// Text features of `command` in a scene whose objects are `labels`, in scene order.
    ///
    /// Errors: an empty or whitespace-only command or label, no labels, or more labels than
    /// `max_objects`.
    pub fn features(&self, command: &str, labels: &[&str]) -> Result<TextFeatures, TextError> {
        if labels.len() > self.config.max_objects {
            return Err(TextError::TooManyObjects { count: labels.len(), max: self.config.max_objects });
        }
        let similarity_to_labels = self.similarities(command, labels)?;
        let command_embedding = self.cache.embed(self.sentence_encoder.as_ref(), &[command])?;
        let (target_index, target_similarity) = argmax(&similarity_to_labels);
        let mut similarity = similarity_to_labels;
        let mut object_mask = vec![true; similarity.len()];
        similarity.resize(self.config.max_objects, self.config.similarity_fill);
        object_mask.resize(self.config.max_objects, false);
        Ok(TextFeatures {
            command_embedding: command_embedding.row(0).to_vec(),
            similarity,
            object_mask,
            target_index,
            target_similarity,
            command_truncated: command_embedding.truncated(0),
            command_unknown_tokens: command_embedding.unknown_tokens(0),
        })
    }

    /// Cosine similarity of `command` to each of `labels` (unpadded, scene order).
    ///
    /// Errors: an empty or whitespace-only command or label, or no labels.
    pub fn similarities(&self, command: &str, labels: &[&str]) -> Result<Vec<f32>, TextError> {
        if command.trim().is_empty() {
            return Err(TextError::EmptyCommand);
        }
        if labels.is_empty() {
            return Err(TextError::NoObjects);
        }
        if let Some(index) = labels.iter().position(|label| label.trim().is_empty()) {
            return Err(TextError::EmptyLabel { index });
        }
        let encoder = self.label_encoder.as_deref().unwrap_or(self.sentence_encoder.as_ref());
        let mut texts = Vec::with_capacity(labels.len() + 1);
        texts.push(command);
        texts.extend_from_slice(labels);
        let embeddings = self.cache.embed(encoder, &texts)?;
        let command_row = embeddings.row(0);
        Ok((1..embeddings.len()).map(|row| cosine(command_row, embeddings.row(row))).collect())
    }
}

/// Index and value of the largest element (the first on a tie); `values` is non-empty.
fn argmax(values: &[f32]) -> (usize, f32) {
    values.iter().copied().enumerate().fold(
        (0, f32::NEG_INFINITY),
        |best, (index, value)| {
            if value > best.1 { (index, value) } else { best }
        },
    )
}

/// Reads a command given as raw bytes (a terminal, a file, a socket). Invalid UTF-8 is
/// rejected, naming the first bad byte and its offset, rather than guessed at: a mangled
/// object name would silently pick the wrong target.
pub fn command_from_bytes(bytes: &[u8]) -> Result<&str, TextError> {
    std::str::from_utf8(bytes).map_err(|error| {
        let offset = error.valid_up_to();
        TextError::NotUtf8 { offset, byte: bytes[offset] }
    })
}

/// One command with its scene's labels and the object it is about.
#[derive(Debug, Clone, Copy)]
pub struct TargetCase<'a> {
    /// The command text.
    pub command: &'a str,
    /// The scene's object labels, in scene order.
    pub labels: &'a [&'a str],
    /// Index into `labels` of the object the command refers to.
    pub target: usize,
}

/// How often argmax similarity picked the command's target object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TargetAccuracy {
    /// Cases where the most similar label was the target.
    pub correct: usize,
    /// Cases evaluated.
    pub total: usize,
}

impl TargetAccuracy {
    /// `correct / total` (0 when there were no cases).
    pub fn fraction(&self) -> f64 {
        if self.total == 0 { 0.0 } else { self.correct as f64 / self.total as f64 }
    }
}

/// Scores argmax label similarity against each case's target (the paper's check that the
/// similarity vector points at the right object).
pub fn target_accuracy<'a>(
    featurizer: &TextFeaturizer,
    cases: impl IntoIterator<Item = TargetCase<'a>>,
) -> Result<TargetAccuracy, TextError> {
    let mut accuracy = TargetAccuracy::default();
    for (case_index, case) in cases.into_iter().enumerate() {
        if case.target >= case.labels.len() {
            return Err(TextError::TargetOutOfRange {
                case: case_index,
                target: case.target,
                labels: case.labels.len(),
            });
        }
        let similarity = featurizer.similarities(case.command, case.labels)?;
        accuracy.total += 1;
        if argmax(&similarity).0 == case.target {
            accuracy.correct += 1;
        }
    }
    Ok(accuracy)
}
