//! Loading `tokenizer.json` with the padding and truncation sentence-transformers uses, and
//! turning a batch of texts into id and mask rows.

use std::path::Path;

use tokenizers::models::ModelWrapper;
use tokenizers::{
    PaddingDirection, PaddingParams, PaddingStrategy, Tokenizer, TruncationDirection, TruncationParams,
    TruncationStrategy,
};

use super::TextError;

/// A tokenizer set to pad a batch to its longest member and cut texts at `max_tokens`.
pub(crate) struct BatchTokenizer {
    tokenizer: Tokenizer,
    unknown_id: Option<u32>,
    max_tokens: usize,
}

/// A tokenized batch: `rows` rows of `width` token ids, right-padded.
pub(crate) struct TokenBatch {
    /// Number of texts.
    pub rows: usize,
    /// Tokens per row (the longest text's token count).
    pub width: usize,
    /// Token ids, row-major.
    pub ids: Vec<u32>,
    /// 1 for a real token, 0 for padding, row-major.
    pub mask: Vec<u32>,
    /// Real tokens per row.
    pub lengths: Vec<usize>,
    /// Whether each text was cut at the maximum length.
    pub truncated: Vec<bool>,
    /// Unknown-token count per text.
    pub unknown_tokens: Vec<usize>,
}

impl BatchTokenizer {
    /// Loads `path`, replacing its padding with "pad to the longest" (keeping its pad token, or
    /// using `fallback_pad_id` when it has none) and its truncation with `max_tokens`.
    pub fn load(path: &Path, max_tokens: usize, fallback_pad_id: u32) -> Result<Self, TextError> {
        let tokenizer_error = |message: String| TextError::Tokenizer { path: path.to_path_buf(), message };
        let mut tokenizer = Tokenizer::from_file(path).map_err(|error| tokenizer_error(error.to_string()))?;
        let (pad_id, pad_type_id, pad_token) = match tokenizer.get_padding() {
            Some(padding) => (padding.pad_id, padding.pad_type_id, padding.pad_token.clone()),
            None => {
                let token = tokenizer.id_to_token(fallback_pad_id).ok_or_else(|| {
                    tokenizer_error(format!("pad token id {fallback_pad_id} is not in the vocabulary"))
                })?;
                (fallback_pad_id, 0, token)
            }
        };
        tokenizer.with_padding(Some(PaddingParams {
            strategy: PaddingStrategy::BatchLongest,
            direction: PaddingDirection::Right,
            pad_to_multiple_of: None,
            pad_id,
            pad_type_id,
            pad_token,
        }));
        tokenizer
            .with_truncation(Some(TruncationParams {
                direction: TruncationDirection::Right,
                max_length: max_tokens,
                strategy: TruncationStrategy::LongestFirst,
                stride: 0,
            }))
            .map_err(|error| tokenizer_error(error.to_string()))?;
        let unknown_token = match tokenizer.get_model() {
            ModelWrapper::WordPiece(model) => Some(model.unk_token.clone()),
            ModelWrapper::WordLevel(model) => Some(model.unk_token.clone()),
            ModelWrapper::BPE(model) => model.unk_token.clone(),
            ModelWrapper::Unigram(_) => None,
        };
        let unknown_id = unknown_token.and_then(|token| tokenizer.token_to_id(&token));
        Ok(Self { tokenizer, unknown_id, max_tokens })
    }

    /// The maximum number of tokens per text, special tokens included.
    pub fn max_tokens(&self) -> usize {
        self.max_tokens
    }

    /// Tokenizes `texts` (with special tokens) into one right-padded batch.
    pub fn encode(&self, texts: &[&str]) -> Result<TokenBatch, TextError> {
        let encodings = self.tokenizer.encode_batch(texts.to_vec(), true).map_err(|error| TextError::Tokenize {
            text: texts.first().map(|text| text.to_string()).unwrap_or_default(),
            message: error.to_string(),
        })?;
        let rows = encodings.len();
        let width = encodings.first().map_or(0, |encoding| encoding.len());
        let mut batch = TokenBatch {
            rows,
            width,
            ids: Vec::with_capacity(rows * width),
            mask: Vec::with_capacity(rows * width),
            lengths: Vec::with_capacity(rows),
            truncated: Vec::with_capacity(rows),
            unknown_tokens: Vec::with_capacity(rows),
        };
        for encoding in &encodings {
            let ids = encoding.get_ids();
            let mask = encoding.get_attention_mask();
            batch.ids.extend_from_slice(ids);
            batch.mask.extend_from_slice(mask);
            batch.lengths.push(mask.iter().filter(|&&m| m != 0).count());
            batch.truncated.push(!encoding.get_overflowing().is_empty());
            let unknown = match self.unknown_id {
                Some(unknown_id) => ids
                    .iter()
                    .zip(encoding.get_special_tokens_mask())
                    .filter(|&(&id, &special)| id == unknown_id && special == 0)
                    .count(),
                None => 0,
            };
            batch.unknown_tokens.push(unknown);
        }
        Ok(batch)
    }
}
