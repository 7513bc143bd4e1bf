//! Model configuration, stored next to every checkpoint as JSON.

use serde::{Deserialize, Serialize};

use super::ModelError;

/// The largest width (`d_model`, `ff_dim`, `heads`, `embedding_dim`, an FCN hidden width) a
/// configuration may give: 64 times the release model's, and small enough that no size or FLOP
/// count computed from a configuration overflows.
pub const MAX_CONFIG_WIDTH: usize = 16_384;
/// The most waypoints, object slots or text tokens a configuration may give.
pub const MAX_CONFIG_COUNT: usize = 1_024;
/// The most encoder, decoder or FCN hidden layers a configuration may give.
pub const MAX_CONFIG_LAYERS: usize = 128;

/// Everything needed to rebuild a reshaping model's modules from its weights.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelConfig {
    /// Waypoints per path the model reads and writes (paths are resampled to this count).
    pub waypoints: usize,
    /// Object slots; scenes may have fewer objects (masked), never more.
    pub max_objects: usize,
    /// Width of the sentence embedding at the start of the text feature.
    pub embedding_dim: usize,
    /// The network itself.
    pub architecture: Architecture,
}

/// Which network maps (original path, objects, text) to the reshaped path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Architecture {
    /// The paper's encoder-decoder transformer with autoregressive decoding.
    Transformer(TransformerConfig),
    /// The paper's fully connected regression baseline.
    Fcn(FcnConfig),
}

/// Sizes of the reshaping transformer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TransformerConfig {
    /// Token width.
    pub d_model: usize,
    /// Hidden width of each feed-forward block.
    pub ff_dim: usize,
    /// Attention heads (must divide `d_model`).
    pub heads: usize,
    /// Encoder blocks over [objects ; waypoints].
    pub encoder_layers: usize,
    /// Decoder blocks.
    pub decoder_layers: usize,
    /// Pre-norm layer normalisation in every block (the paper removed it).
    pub layer_norm: bool,
    /// Memory tokens the projected text feature becomes.
    pub text_tokens: usize,
    /// Temperature of the softmax over object similarities given to each object token.
    pub similarity_temperature: f64,
    /// Also add a linear map of the text feature to every encoder and decoder token.
    #[serde(default)]
    pub text_context: bool,
    /// Read and write `[x, y, height, speed]` waypoints and objects with their heights, not
    /// only the plane (checkpoints made before it are planar).
    #[serde(default)]
    pub motion: bool,
}

/// Sizes of the fully connected baseline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FcnConfig {
    /// Hidden layer widths, input side first (the paper: 1024 then five of 512).
    pub hidden: Vec<usize>,
}

impl TransformerConfig {
    /// The paper's sizes: d_model 256, ff 512, 8 heads, 2 encoder / 4 decoder blocks, no layer norm.
    pub fn paper() -> TransformerConfig {
        TransformerConfig {
            d_model: 256,
            ff_dim: 512,
            heads: 8,
            encoder_layers: 2,
            decoder_layers: 4,
            layer_norm: false,
            text_tokens: 1,
            similarity_temperature: 0.05,
            text_context: false,
            motion: false,
        }
    }
}

impl FcnConfig {
    /// The paper's baseline: 1024 → 5 × 512.
    pub fn paper() -> FcnConfig {
        FcnConfig { hidden: vec![1024, 512, 512, 512, 512, 512] }
    }
}

impl ModelConfig {
    /// Width of the text feature: sentence embedding ⊕ one similarity per object slot.
    pub fn text_dim(&self) -> usize {
        self.embedding_dim + self.max_objects
    }

    /// Whether the network reads and writes heights and speeds as well as the plane.
    pub fn motion(&self) -> bool {
        matches!(&self.architecture, Architecture::Transformer(t) if t.motion)
    }

    /// Values per waypoint the network reads and writes: x, y, and with
    /// [`motion`](Self::motion) the height and the speed channel.
    pub fn channels(&self) -> usize {
        if self.motion() { 4 } else { 2 }
    }

    /// Values per object slot: x, y, radius, and with [`motion`](Self::motion) the height.
    pub fn object_features(&self) -> usize {
        if self.motion() { 4 } else { 3 }
    }

    /// Checks that the sizes can build a model, naming the first bad value.
    pub fn validate(&self) -> Result<(), ModelError> {
        self.check_upper_bounds()?;
        let bad =
            |field: &'static str, value: usize, rule: &'static str| Err(ModelError::BadConfig { field, value, rule });
        if self.waypoints < 3 {
            return bad("waypoints", self.waypoints, "at least 3");
        }
        if self.max_objects == 0 {
            return bad("max_objects", 0, "at least 1");
        }
        if self.embedding_dim == 0 {
            return bad("embedding_dim", 0, "at least 1");
        }
        match &self.architecture {
            Architecture::Transformer(t) => {
                if t.d_model == 0 || t.heads == 0 || t.d_model % t.heads != 0 {
                    return bad("d_model", t.d_model, "a positive multiple of heads");
                }
                if t.ff_dim == 0 {
                    return bad("ff_dim", 0, "at least 1");
                }
                if t.decoder_layers == 0 {
                    return bad("decoder_layers", 0, "at least 1");
                }
                if t.text_tokens == 0 {
                    return bad("text_tokens", 0, "at least 1");
                }
            }
            Architecture::Fcn(f) => {
                if let Some(&width) = f.hidden.iter().find(|&&w| w == 0) {
                    return bad("hidden", width, "every width at least 1");
                }
            }
        }
        Ok(())
    }

    /// Refuses any size over [`MAX_CONFIG_WIDTH`], [`MAX_CONFIG_COUNT`] or [`MAX_CONFIG_LAYERS`].
    fn check_upper_bounds(&self) -> Result<(), ModelError> {
        let mut sizes = vec![
            ("waypoints", self.waypoints, MAX_CONFIG_COUNT),
            ("max_objects", self.max_objects, MAX_CONFIG_COUNT),
            ("embedding_dim", self.embedding_dim, MAX_CONFIG_WIDTH),
        ];
        match &self.architecture {
            Architecture::Transformer(t) => sizes.extend([
                ("d_model", t.d_model, MAX_CONFIG_WIDTH),
                ("ff_dim", t.ff_dim, MAX_CONFIG_WIDTH),
                ("heads", t.heads, MAX_CONFIG_WIDTH),
                ("encoder_layers", t.encoder_layers, MAX_CONFIG_LAYERS),
                ("decoder_layers", t.decoder_layers, MAX_CONFIG_LAYERS),
                ("text_tokens", t.text_tokens, MAX_CONFIG_COUNT),
            ]),
            Architecture::Fcn(f) => {
                sizes.push(("hidden (layer count)", f.hidden.len(), MAX_CONFIG_LAYERS));
                sizes.extend(f.hidden.iter().map(|&width| ("hidden", width, MAX_CONFIG_WIDTH)));
            }
        }
        match sizes.into_iter().find(|&(_, value, max)| value > max) {
            Some((field, value, max)) => Err(ModelError::ConfigTooLarge { field, value, max }),
            None => Ok(()),
        }
    }

    /// Multiply-add FLOPs (2 per multiply-add) of one reshape of one path: the matrix products
    /// of a KV-cached autoregressive decode for the transformer, one forward for the FCN. Call it on
    /// a configuration that passes [`validate`](Self::validate): its bounds keep every product far
    /// below `u64::MAX` (a loaded checkpoint's configuration always has).
    pub fn flops_per_reshape(&self) -> u64 {
        let n = self.waypoints as u64;
        let m = self.max_objects as u64;
        let text_dim = self.text_dim() as u64;
        match &self.architecture {
            Architecture::Fcn(f) => {
                let mut width = text_dim + 3 * m + 2 * n;
                let mut flops = 0;
                for &hidden in f.hidden.iter().chain(std::iter::once(&(2 * self.waypoints))) {
                    flops += 2 * width * hidden as u64;
                    width = hidden as u64;
                }
                flops
            }
            Architecture::Transformer(t) => {
                let d = t.d_model as u64;
                let ff = t.ff_dim as u64;
                let tokens = m + n;
                let memory = tokens + t.text_tokens as u64;
                let steps = n - 1;
                // The height and speed maps double the point embeddings and add the objects'
                // heights and the head's two outputs.
                let motion = u64::from(t.motion);
                let embed = 2 * (tokens + 2 * steps) * 2 * d * (1 + motion)
                    + 2 * m * (3 + motion) * d
                    + 2 * text_dim * d * (t.text_tokens + usize::from(t.text_context)) as u64;
                let block =
                    |count: u64, context: u64| 2 * count * (4 * d * d + 2 * d * ff) + 2 * 2 * count * context * d;
                let encoder = t.encoder_layers as u64 * block(tokens, tokens);
                // Each decoding step: self-attention over the prefix (mean length steps/2 + 1),
                // cross-attention over the memory, whose keys and values are projected once.
                let per_step = 2 * (6 * d * d + 2 * d * ff) + 2 * 2 * (steps / 2 + 1) * d + 2 * 2 * memory * d;
                let cross_kv = 2 * memory * 2 * d * d;
                let decoder = t.decoder_layers as u64 * (steps * per_step + cross_kv);
                let head = steps * 2 * (d * d + 2 * (1 + motion) * d);
                embed + encoder + decoder + head
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(architecture: Architecture) -> ModelConfig {
        ModelConfig { waypoints: 10, max_objects: 6, embedding_dim: 384, architecture }
    }

    #[test]
    fn the_papers_sizes_validate() {
        assert!(config(Architecture::Transformer(TransformerConfig::paper())).validate().is_ok());
        assert!(config(Architecture::Fcn(FcnConfig::paper())).validate().is_ok());
    }

    #[test]
    fn a_size_beyond_its_limit_is_refused_naming_the_field_before_any_product_overflows() {
        let huge = TransformerConfig { d_model: usize::MAX, ..TransformerConfig::paper() };
        let error = config(Architecture::Transformer(huge)).validate().unwrap_err();
        assert!(matches!(error, ModelError::ConfigTooLarge { field: "d_model", max: MAX_CONFIG_WIDTH, .. }), "{error}");
        let deep = FcnConfig { hidden: vec![8; MAX_CONFIG_LAYERS + 1] };
        let error = config(Architecture::Fcn(deep)).validate().unwrap_err();
        assert_eq!(error.to_string(), "model config field `hidden (layer count)` is 129; the largest accepted is 128");
    }
}
