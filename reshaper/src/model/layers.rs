//! Building blocks: linear maps with explicit initialisation, a layer norm made of basic ops
//! (candle's fused one has no backward), scaled dot-product attention with a KV cache, and the
//! encoder and decoder blocks.

use candle_core::{D, Result, Tensor};
use candle_nn::{Init, Linear, Module, VarBuilder};

/// A linear map `in_dim -> out_dim` with N(0, `stdev`²) weights and zero bias.
pub(crate) fn linear(in_dim: usize, out_dim: usize, stdev: f64, vb: VarBuilder) -> Result<Linear> {
    let weight = vb.get_with_hints((out_dim, in_dim), "weight", Init::Randn { mean: 0.0, stdev })?;
    let bias = vb.get_with_hints(out_dim, "bias", Init::Const(0.0))?;
    Ok(Linear::new(weight, Some(bias)))
}

/// LeCun initialisation scale for a map with `fan_in` inputs.
pub(crate) fn lecun(fan_in: usize) -> f64 {
    1.0 / (fan_in as f64).sqrt()
}

/// Layer normalisation over the last dimension, from basic differentiable ops.
#[derive(Debug, Clone)]
pub(crate) struct LayerNorm {
    gain: Tensor,
    shift: Tensor,
}

impl LayerNorm {
    pub(crate) fn new(dim: usize, vb: VarBuilder) -> Result<Self> {
        Ok(Self {
            gain: vb.get_with_hints(dim, "weight", Init::Const(1.0))?,
            shift: vb.get_with_hints(dim, "bias", Init::Const(0.0))?,
        })
    }

    /// (..., dim) -> (..., dim)
    pub(crate) fn forward(&self, xs: &Tensor) -> Result<Tensor> {
        let mean = xs.mean_keepdim(D::Minus1)?;
        let centred = xs.broadcast_sub(&mean)?;
        let variance = centred.sqr()?.mean_keepdim(D::Minus1)?;
        let normed = centred.broadcast_div(&(variance + 1e-5)?.sqrt()?)?;
        normed.broadcast_mul(&self.gain)?.broadcast_add(&self.shift)
    }
}

/// An optional layer norm: the identity when the model is configured without one.
#[derive(Debug, Clone)]
pub(crate) struct MaybeNorm(Option<LayerNorm>);

impl MaybeNorm {
    pub(crate) fn new(enabled: bool, dim: usize, vb: VarBuilder) -> Result<Self> {
        Ok(Self(if enabled { Some(LayerNorm::new(dim, vb)?) } else { None }))
    }

    /// (..., dim) -> (..., dim)
    pub(crate) fn forward(&self, xs: &Tensor) -> Result<Tensor> {
        match &self.0 {
            Some(norm) => norm.forward(xs),
            None => Ok(xs.clone()),
        }
    }
}

/// Multi-head scaled dot-product attention, softmax(QKᵀ/√d_head)V.
#[derive(Debug, Clone)]
pub(crate) struct Attention {
    query: Linear,
    key: Linear,
    value: Linear,
    output: Linear,
    heads: usize,
    head_dim: usize,
}

/// Keys and values of a sequence, split into heads: each (batch, heads, len, head_dim).
#[derive(Debug, Clone)]
pub(crate) struct KeyValues {
    keys: Tensor,
    values: Tensor,
}

impl KeyValues {
    /// Appends the keys and values of new positions (along the sequence axis).
    pub(crate) fn append(&self, other: &KeyValues) -> Result<KeyValues> {
        Ok(KeyValues {
            keys: Tensor::cat(&[&self.keys, &other.keys], 2)?,
            values: Tensor::cat(&[&self.values, &other.values], 2)?,
        })
    }
}

impl Attention {
    /// `output_stdev` scales the output projection (small without layer norm, to keep the
    /// residual stream from growing with depth).
    pub(crate) fn new(d_model: usize, heads: usize, output_stdev: f64, vb: VarBuilder) -> Result<Self> {
        let stdev = lecun(d_model);
        Ok(Self {
            query: linear(d_model, d_model, stdev, vb.pp("query"))?,
            key: linear(d_model, d_model, stdev, vb.pp("key"))?,
            value: linear(d_model, d_model, stdev, vb.pp("value"))?,
            output: linear(d_model, d_model, output_stdev, vb.pp("output"))?,
            heads,
            head_dim: d_model / heads,
        })
    }

    /// (batch, len, d_model) -> (batch, heads, len, head_dim)
    fn split_heads(&self, xs: &Tensor) -> Result<Tensor> {
        let (batch, len, _) = xs.dims3()?;
        xs.reshape((batch, len, self.heads, self.head_dim))?.transpose(1, 2)?.contiguous()
    }

    /// Keys and values of `context`: (batch, len, d_model) -> KeyValues.
    pub(crate) fn key_values(&self, context: &Tensor) -> Result<KeyValues> {
        Ok(KeyValues {
            keys: self.split_heads(&self.key.forward(context)?)?,
            values: self.split_heads(&self.value.forward(context)?)?,
        })
    }

    /// `queries` (batch, q_len, d_model) attend to `kv` (batch, heads, kv_len, head_dim); the
    /// optional additive `mask` broadcasts to (batch, heads, q_len, kv_len).
    /// -> (batch, q_len, d_model)
    pub(crate) fn attend(&self, queries: &Tensor, kv: &KeyValues, mask: Option<&Tensor>) -> Result<Tensor> {
        let (batch, len, d_model) = queries.dims3()?;
        let q = self.split_heads(&self.query.forward(queries)?)?;
        let scale = 1.0 / (self.head_dim as f64).sqrt();
        let scores = (q.matmul(&kv.keys.t()?)? * scale)?;
        let scores = match mask {
            Some(mask) => scores.broadcast_add(mask)?,
            None => scores,
        };
        let weights = candle_nn::ops::softmax(&scores, D::Minus1)?;
        let mixed = weights.matmul(&kv.values)?.transpose(1, 2)?.reshape((batch, len, d_model))?;
        self.output.forward(&mixed)
    }
}

/// The position-wise feed-forward block, ReLU between two linear maps.
#[derive(Debug, Clone)]
pub(crate) struct FeedForward {
    up: Linear,
    down: Linear,
}

impl FeedForward {
    pub(crate) fn new(d_model: usize, ff_dim: usize, output_stdev: f64, vb: VarBuilder) -> Result<Self> {
        Ok(Self {
            up: linear(d_model, ff_dim, (2.0f64).sqrt() * lecun(d_model), vb.pp("up"))?,
            down: linear(ff_dim, d_model, output_stdev, vb.pp("down"))?,
        })
    }

    /// (..., d_model) -> (..., d_model)
    pub(crate) fn forward(&self, xs: &Tensor) -> Result<Tensor> {
        self.down.forward(&self.up.forward(xs)?.relu()?)
    }
}

/// An encoder block: self-attention and feed-forward, each residual (pre-norm when enabled).
#[derive(Debug, Clone)]
pub(crate) struct EncoderBlock {
    attention_norm: MaybeNorm,
    attention: Attention,
    ff_norm: MaybeNorm,
    ff: FeedForward,
}

/// Sizes shared by the blocks.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BlockShape {
    pub(crate) d_model: usize,
    pub(crate) ff_dim: usize,
    pub(crate) heads: usize,
    pub(crate) layer_norm: bool,
    /// Init scale of the projections that write into the residual stream.
    pub(crate) residual_stdev: f64,
}

impl EncoderBlock {
    pub(crate) fn new(shape: BlockShape, vb: VarBuilder) -> Result<Self> {
        Ok(Self {
            attention_norm: MaybeNorm::new(shape.layer_norm, shape.d_model, vb.pp("attention_norm"))?,
            attention: Attention::new(shape.d_model, shape.heads, shape.residual_stdev, vb.pp("attention"))?,
            ff_norm: MaybeNorm::new(shape.layer_norm, shape.d_model, vb.pp("ff_norm"))?,
            ff: FeedForward::new(shape.d_model, shape.ff_dim, shape.residual_stdev, vb.pp("ff"))?,
        })
    }

    /// (batch, len, d_model), key mask (batch, 1, 1, len) -> (batch, len, d_model)
    pub(crate) fn forward(&self, xs: &Tensor, mask: &Tensor) -> Result<Tensor> {
        let normed = self.attention_norm.forward(xs)?;
        let kv = self.attention.key_values(&normed)?;
        let xs = (xs + self.attention.attend(&normed, &kv, Some(mask))?)?;
        &xs + self.ff.forward(&self.ff_norm.forward(&xs)?)?
    }
}

/// A decoder block: causal self-attention, cross-attention to the memory, feed-forward.
#[derive(Debug, Clone)]
pub(crate) struct DecoderBlock {
    self_norm: MaybeNorm,
    self_attention: Attention,
    cross_norm: MaybeNorm,
    cross_attention: Attention,
    ff_norm: MaybeNorm,
    ff: FeedForward,
}

impl DecoderBlock {
    pub(crate) fn new(shape: BlockShape, vb: VarBuilder) -> Result<Self> {
        Ok(Self {
            self_norm: MaybeNorm::new(shape.layer_norm, shape.d_model, vb.pp("self_norm"))?,
            self_attention: Attention::new(shape.d_model, shape.heads, shape.residual_stdev, vb.pp("self_attention"))?,
            cross_norm: MaybeNorm::new(shape.layer_norm, shape.d_model, vb.pp("cross_norm"))?,
            cross_attention: Attention::new(
                shape.d_model,
                shape.heads,
                shape.residual_stdev,
                vb.pp("cross_attention"),
            )?,
            ff_norm: MaybeNorm::new(shape.layer_norm, shape.d_model, vb.pp("ff_norm"))?,
            ff: FeedForward::new(shape.d_model, shape.ff_dim, shape.residual_stdev, vb.pp("ff"))?,
        })
    }

    /// The memory's keys and values for this block's cross-attention (computed once per path).
    pub(crate) fn memory_key_values(&self, memory: &Tensor) -> Result<KeyValues> {
        self.cross_attention.key_values(memory)
    }

    /// Decodes `xs` (batch, len, d_model) whose self-attention also sees `past` (the cached
    /// keys and values of earlier positions, if any); `causal` masks later positions within
    /// `xs`. Returns the outputs and the keys/values of past and new positions together.
    /// -> ((batch, len, d_model), KeyValues)
    pub(crate) fn forward(
        &self,
        xs: &Tensor,
        past: Option<&KeyValues>,
        causal: Option<&Tensor>,
        memory: &KeyValues,
        memory_mask: &Tensor,
    ) -> Result<(Tensor, KeyValues)> {
        let normed = self.self_norm.forward(xs)?;
        let new = self.self_attention.key_values(&normed)?;
        let all = match past {
            Some(past) => past.append(&new)?,
            None => new,
        };
        let xs = (xs + self.self_attention.attend(&normed, &all, causal)?)?;
        let xs = (&xs + self.cross_attention.attend(&self.cross_norm.forward(&xs)?, memory, Some(memory_mask))?)?;
        let xs = (&xs + self.ff.forward(&self.ff_norm.forward(&xs)?)?)?;
        Ok((xs, all))
    }
}
