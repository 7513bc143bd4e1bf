//! The text tower of a CLIP model (openai/clip-vit-base-patch32 layout) as a [`TextEncoder`].

use std::path::Path;

use candle_core::{Device, Tensor};
use candle_nn::{Linear, Module};
use candle_transformers::models::clip::text_model::{Activation, ClipTextConfig, ClipTextTransformer};
use serde::Deserialize;

use super::bert::{normalise, parse_json, read_to_string, required_file};
use super::tokenizer::{BatchTokenizer, TokenBatch};
use super::weights::load_weights;
use super::{Embeddings, TextEncoder, TextError};

/// The CLIP text tower with its projection: a text's embedding is the final hidden state at its
/// end-of-text token, projected and L2-normalised. Texts are cut at the model's context length
/// (77 tokens for OpenAI's checkpoints).
pub struct ClipTextEncoder {
    transformer: ClipTextTransformer,
    projection: Linear,
    tokenizer: BatchTokenizer,
    dim: usize,
    identity: String,
    device: Device,
}

/// `config.json` of a full CLIP model (`model_type` "clip", text settings under
/// `text_config`) or of a text-only one (`model_type` "clip_text_model").
#[derive(Deserialize)]
struct ClipConfigFile {
    model_type: Option<String>,
    text_config: Option<TextConfigFile>,
    projection_dim: Option<usize>,
    #[serde(flatten)]
    top_level: TextConfigFile,
}

/// The text settings, with OpenAI ViT-B/32's values as defaults (older configuration files
/// omit the defaults).
#[derive(Deserialize)]
#[serde(default)]
struct TextConfigFile {
    vocab_size: usize,
    hidden_size: usize,
    intermediate_size: usize,
    max_position_embeddings: usize,
    num_hidden_layers: usize,
    num_attention_heads: usize,
    hidden_act: String,
    pad_token_id: u32,
}

impl Default for TextConfigFile {
    fn default() -> Self {
        let base = ClipTextConfig::vit_base_patch32();
        Self {
            vocab_size: base.vocab_size,
            hidden_size: base.embed_dim,
            intermediate_size: base.intermediate_size,
            max_position_embeddings: base.max_position_embeddings,
            num_hidden_layers: base.num_hidden_layers,
            num_attention_heads: base.num_attention_heads,
            hidden_act: "quick_gelu".to_string(),
            pad_token_id: 1,
        }
    }
}

impl ClipTextEncoder {
    /// Loads the text tower from `dir` (`config.json`, `model.safetensors`, `tokenizer.json`);
    /// tensors are read from `text_model.*` and `text_projection.weight`, so a full CLIP
    /// checkpoint and a text-only one both load.
    pub fn from_dir(dir: &Path) -> Result<Self, TextError> {
        let config_path = required_file(dir, "config.json")?;
        let weights_path = required_file(dir, "model.safetensors")?;
        let tokenizer_path = required_file(dir, "tokenizer.json")?;
        let file: ClipConfigFile = parse_json(&config_path, &read_to_string(&config_path)?)?;
        let unsupported = |model_type: String| TextError::UnsupportedModel { path: config_path.clone(), model_type };
        let text = match file.model_type.as_deref() {
            Some("clip") => file.text_config.unwrap_or_default(),
            Some("clip_text_model") => file.top_level,
            other => return Err(unsupported(other.unwrap_or_default().to_string())),
        };
        let projection_dim = file.projection_dim.unwrap_or(text.hidden_size);
        if text.hidden_act != "quick_gelu" {
            return Err(unsupported(format!("clip with hidden_act {}", text.hidden_act)));
        }
        let config = ClipTextConfig {
            vocab_size: text.vocab_size,
            embed_dim: text.hidden_size,
            activation: Activation::QuickGelu,
            intermediate_size: text.intermediate_size,
            max_position_embeddings: text.max_position_embeddings,
            pad_with: None,
            num_hidden_layers: text.num_hidden_layers,
            num_attention_heads: text.num_attention_heads,
            projection_dim,
        };
        let tokenizer = BatchTokenizer::load(&tokenizer_path, text.max_position_embeddings, text.pad_token_id)?;

        let device = Device::Cpu;
        let weights = load_weights(&weights_path, &device)?;
        let vb = weights.var_builder;
        let load_context = format!("loading {}", weights_path.display());
        let transformer =
            ClipTextTransformer::new(vb.pp("text_model"), &config).map_err(TextError::model(load_context.clone()))?;
        let projection = candle_nn::linear_no_bias(text.hidden_size, projection_dim, vb.pp("text_projection"))
            .map_err(TextError::model(load_context))?;
        let canonical = dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf());
        Ok(Self {
            transformer,
            projection,
            tokenizer,
            dim: projection_dim,
            identity: format!("clip-text:{}:{}", canonical.display(), weights.file_len),
            device,
        })
    }

    /// The maximum number of tokens per text, start and end tokens included.
    pub fn max_tokens(&self) -> usize {
        self.tokenizer.max_tokens()
    }

    /// (rows, width) ids -> (rows, dim) projected end-of-text states.
    fn projected(&self, batch: &TokenBatch) -> candle_core::Result<Tensor> {
        let ids = Tensor::from_slice(&batch.ids, (batch.rows, batch.width), &self.device)?;
        // Causal attention: right padding cannot change the states of the real tokens.
        let hidden = self.transformer.forward_with_mask(&ids, usize::MAX)?;
        let end_positions: Vec<u32> = batch
            .lengths
            .iter()
            .enumerate()
            .map(|(row, &length)| (row * batch.width + length.max(1) - 1) as u32)
            .collect();
        let end_positions = Tensor::from_slice(&end_positions, batch.rows, &self.device)?;
        let hidden_size = hidden.dim(2)?;
        let ends = hidden.reshape((batch.rows * batch.width, hidden_size))?.index_select(&end_positions, 0)?;
        self.projection.forward(&ends)
    }
}

impl TextEncoder for ClipTextEncoder {
    fn embed(&self, texts: &[&str]) -> Result<Embeddings, TextError> {
        if texts.is_empty() {
            return Ok(Embeddings::empty(self.dim));
        }
        let batch = self.tokenizer.encode(texts)?;
        let mut values = self
            .projected(&batch)
            .and_then(|projected| projected.flatten_all()?.to_vec1::<f32>())
            .map_err(TextError::model(format!("running {}", self.identity)))?;
        values.chunks_exact_mut(self.dim).for_each(normalise);
        Embeddings::new(self.dim, values, batch.truncated, batch.unknown_tokens)
    }

    fn dim(&self) -> usize {
        self.dim
    }

    fn identity(&self) -> &str {
        &self.identity
    }
}
