//! Text features: sentence embeddings of commands and command-to-object-label similarity.
//!
//! The default encoder is sentence-transformers all-MiniLM-L6-v2 ([`BertEncoder`]); any
//! Hugging Face BERT or DistilBERT directory loads the same way, and a CLIP text tower
//! ([`ClipTextEncoder`]) can score labels instead. [`TextFeaturizer`] builds the model's text
//! input (sentence embedding ⊕ similarity vector in scene order) in one place.
//!
//! Edge cases, by design: an empty text embeds like sentence-transformers embeds it (special
//! tokens only), but an empty command or label is an error for [`TextFeaturizer`]; unknown
//! words become sub-word pieces or the unknown token, counted per text; texts beyond the
//! encoder's maximum length are cut and flagged (`truncated`); bytes that are not UTF-8 are
//! rejected by [`command_from_bytes`].

mod bert;
mod bert_weights;
mod cache;
mod clip;
mod encoder;
mod error;
mod features;
mod tokenizer;
mod weights;

pub use bert::{BertEncoder, DEFAULT_TEXT_THREADS, Pooling};
pub use cache::{CacheStats, EmbeddingCache};
pub use clip::ClipTextEncoder;
pub use encoder::{Embeddings, TextEncoder, cosine};
pub use error::TextError;
pub use features::{
    DEFAULT_CACHE_CAPACITY, DEFAULT_SIMILARITY_FILL, TargetAccuracy, TargetCase, TextFeatureConfig, TextFeatures,
    TextFeaturizer, command_from_bytes, target_accuracy,
};
