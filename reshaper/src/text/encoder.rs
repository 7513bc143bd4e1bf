//! The [`TextEncoder`] trait and the embeddings it returns.

use candle_core::{Device, Tensor};

use super::TextError;

/// A batch of L2-normalised text embeddings, one row per input text, with what the tokenizer
/// had to do to each text.
#[derive(Debug, Clone, PartialEq)]
pub struct Embeddings {
    dim: usize,
    values: Vec<f32>,
    truncated: Vec<bool>,
    unknown_tokens: Vec<usize>,
}

impl Embeddings {
    /// Builds a batch from row-major `values` (`rows * dim`, each row unit length) and the
    /// per-row tokenizer reports (`rows` each); other lengths are an error.
    pub fn new(
        dim: usize,
        values: Vec<f32>,
        truncated: Vec<bool>,
        unknown_tokens: Vec<usize>,
    ) -> Result<Self, TextError> {
        let rows = truncated.len();
        if unknown_tokens.len() != rows {
            return Err(TextError::LengthMismatch {
                what: "unknown-token counts per row",
                expected: rows,
                found: unknown_tokens.len(),
            });
        }
        if values.len() != rows * dim {
            return Err(TextError::LengthMismatch {
                what: "embedding values (rows * dim)",
                expected: rows * dim,
                found: values.len(),
            });
        }
        Ok(Self { dim, values, truncated, unknown_tokens })
    }

    /// An empty batch of the given width.
    pub(crate) fn empty(dim: usize) -> Self {
        Self { dim, values: Vec::new(), truncated: Vec::new(), unknown_tokens: Vec::new() }
    }

    /// Number of rows (texts).
    pub fn len(&self) -> usize {
        self.truncated.len()
    }

    /// True when the batch holds no rows.
    pub fn is_empty(&self) -> bool {
        self.truncated.is_empty()
    }

    /// Embedding width.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The embedding of text `index` (unit length). Panics if `index >= len()`.
    pub fn row(&self, index: usize) -> &[f32] {
        &self.values[index * self.dim..(index + 1) * self.dim]
    }

    /// All rows, row-major, `len() * dim()` values.
    pub fn values(&self) -> &[f32] {
        &self.values
    }

    /// Whether text `index` was longer than the encoder's maximum token count and was cut.
    pub fn truncated(&self, index: usize) -> bool {
        self.truncated[index]
    }

    /// How many tokens of text `index` the tokenizer could only map to its unknown token.
    pub fn unknown_tokens(&self, index: usize) -> usize {
        self.unknown_tokens[index]
    }

    /// The batch as a `(len, dim)` f32 tensor.
    pub fn to_tensor(&self, device: &Device) -> Result<Tensor, TextError> {
        Tensor::from_slice(&self.values, (self.len(), self.dim), device)
            .map_err(TextError::model("building the embedding tensor"))
    }

    /// Appends one row with its reports.
    pub(crate) fn push(&mut self, row: &[f32], truncated: bool, unknown_tokens: usize) {
        debug_assert_eq!(row.len(), self.dim);
        self.values.extend_from_slice(row);
        self.truncated.push(truncated);
        self.unknown_tokens.push(unknown_tokens);
    }
}

/// Turns texts into fixed-width, L2-normalised embeddings.
///
/// Texts are taken as they are: an empty text is embedded like any other (the tokenizer's
/// special tokens alone), words outside the vocabulary become sub-word pieces or the unknown
/// token (counted in [`Embeddings::unknown_tokens`]), and texts beyond the encoder's maximum
/// length are cut (reported by [`Embeddings::truncated`]).
pub trait TextEncoder: Send + Sync {
    /// Embeds `texts`, returning one unit-length row per text, in order.
    fn embed(&self, texts: &[&str]) -> Result<Embeddings, TextError>;

    /// Embedding width.
    fn dim(&self) -> usize;

    /// A string that names the model and its weights, so that embeddings from different
    /// models never mix in a cache.
    fn identity(&self) -> &str;
}

/// Cosine similarity of two vectors (0 when either has zero length).
pub fn cosine(a: &[f32], b: &[f32]) -> f32 {
    let dot: f32 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let norm_a = a.iter().map(|x| x * x).sum::<f32>().sqrt();
    let norm_b = b.iter().map(|x| x * x).sum::<f32>().sqrt();
    if norm_a == 0.0 || norm_b == 0.0 { 0.0 } else { dot / (norm_a * norm_b) }
}
