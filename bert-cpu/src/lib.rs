//! A BERT encoder's forward pass on the CPU for a few short sentences at a time.
//!
//! A general tensor library spends most of one short sentence's encoding on per-operation
//! overhead and on re-arranging weight matrices for its matrix products. This crate does the
//! same arithmetic as Hugging Face's `BertModel` (post-norm layers, absolute positions,
//! token type 0) with every weight matrix packed once, at load, into the panels its product
//! streams through, and with only the real (unmasked) tokens computed. It knows nothing of files or tokenizers: the
//! caller hands it the weight values, named as Hugging Face names them.

mod kernels;

use kernels::{Kernel, Panels};

/// The sizes and settings of a BERT encoder (the fields of its `config.json` this pass uses).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BertConfig {
    /// Width of every token vector.
    pub hidden_size: usize,
    /// Attention heads per layer; must divide `hidden_size`.
    pub num_attention_heads: usize,
    /// Width of each layer's feed-forward part.
    pub intermediate_size: usize,
    /// Number of encoder layers.
    pub num_hidden_layers: usize,
    /// Number of rows of the word embedding table.
    pub vocab_size: usize,
    /// Longest input, in tokens.
    pub max_position_embeddings: usize,
    /// The epsilon of every layer normalisation.
    pub layer_norm_eps: f32,
    /// The feed-forward activation.
    pub activation: Activation,
}

/// A feed-forward activation of a BERT layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Activation {
    /// `gelu` in Hugging Face configs: `x · Φ(x)` with the exact error function.
    GeluErf,
    /// `gelu_new` / approximate gelu: the tanh approximation.
    GeluTanh,
    /// `relu`.
    Relu,
}

impl Activation {
    fn apply(self, values: &mut [f32]) {
        match self {
            Self::GeluErf => values
                .iter_mut()
                .for_each(|v| *v = (kernels::erf(*v * std::f32::consts::FRAC_1_SQRT_2) + 1.0) * 0.5 * *v),
            Self::GeluTanh => {
                let scale = (2.0 / std::f32::consts::PI).sqrt();
                values
                    .iter_mut()
                    .for_each(|v| *v = 0.5 * *v * (1.0 + (scale * (*v + 0.044_715 * *v * *v * *v)).tanh()));
            }
            Self::Relu => values.iter_mut().for_each(|v| *v = v.max(0.0)),
        }
    }
}

/// A weight array whose length does not fit the configuration.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum WeightError {
    /// A weight array has the wrong number of values.
    #[error("{what} has {got} values, expected {expected}")]
    Shape {
        /// Which weight (Hugging Face name).
        what: String,
        /// Values given.
        got: usize,
        /// Values the configuration calls for.
        expected: usize,
    },
    /// The configuration's head count does not divide its width, or a size is zero.
    #[error("a hidden size of {hidden} cannot be split into {heads} attention heads")]
    Heads {
        /// `hidden_size`.
        hidden: usize,
        /// `num_attention_heads`.
        heads: usize,
    },
    /// The number of layers given differs from the configuration's.
    #[error("{got} encoder layers given, the configuration has {expected}")]
    Layers {
        /// Layers given.
        got: usize,
        /// `num_hidden_layers`.
        expected: usize,
    },
}

/// Token ids and a mask that cannot be encoded.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum InputError {
    /// Ids and mask differ in length, or are not whole rows of the given width.
    #[error("{ids} token ids and {mask} mask values do not make rows of {width}")]
    Rows {
        /// Number of ids.
        ids: usize,
        /// Number of mask values.
        mask: usize,
        /// The row width given.
        width: usize,
    },
    /// A row is longer than the model's positions.
    #[error("rows of {width} tokens are longer than the model's {max} positions")]
    TooLong {
        /// The row width given.
        width: usize,
        /// `max_position_embeddings`.
        max: usize,
    },
    /// A token id outside the vocabulary.
    #[error("token id {id} is outside the vocabulary of {vocab}")]
    UnknownToken {
        /// The id.
        id: u32,
        /// `vocab_size`.
        vocab: usize,
    },
}

/// A dense layer `y = x · weightᵀ + bias`, its weight row-major (outputs × inputs) as trained.
#[derive(Debug, Clone, PartialEq)]
pub struct Linear {
    weight: Vec<f32>,
    bias: Vec<f32>,
    inputs: usize,
    outputs: usize,
}

impl Linear {
    /// A dense layer from its weight (outputs × inputs, row-major) and bias; `name` is used in
    /// the error when a length does not fit.
    pub fn new(
        name: &str,
        weight: Vec<f32>,
        bias: Vec<f32>,
        inputs: usize,
        outputs: usize,
    ) -> Result<Self, WeightError> {
        check_len(&format!("{name}.weight"), weight.len(), inputs * outputs)?;
        check_len(&format!("{name}.bias"), bias.len(), outputs)?;
        Ok(Self { weight, bias, inputs, outputs })
    }

    /// The layers' outputs side by side: one layer whose output is each part's in turn.
    fn stacked(parts: [Linear; 3]) -> Linear {
        let inputs = parts[0].inputs;
        let outputs = parts.iter().map(|part| part.outputs).sum();
        let weight = parts.iter().flat_map(|part| part.weight.iter().copied()).collect();
        let bias = parts.iter().flat_map(|part| part.bias.iter().copied()).collect();
        Linear { weight, bias, inputs, outputs }
    }

    fn check(&self, name: &str, inputs: usize, outputs: usize) -> Result<(), WeightError> {
        check_len(&format!("{name}.weight"), self.inputs * self.outputs, inputs * outputs)?;
        check_len(&format!("{name}.weight rows"), self.outputs, outputs)
    }
}

/// A [`Linear`] with its weight packed for the matrix products.
struct Dense {
    weight: Panels,
    bias: Vec<f32>,
}

impl Dense {
    fn new(linear: Linear) -> Self {
        Self { weight: Panels::pack(&linear.weight, linear.inputs, linear.outputs), bias: linear.bias }
    }

    fn forward(&self, kernel: Kernel, x: &[f32]) -> Vec<f32> {
        let mut y = vec![0.0; x.len() / self.weight.inputs() * self.weight.outputs()];
        kernels::matmul(kernel, x, &self.weight, Some(&self.bias), &mut y);
        y
    }
}

/// A layer normalisation's scale and shift.
#[derive(Debug, Clone, PartialEq)]
pub struct LayerNorm {
    weight: Vec<f32>,
    bias: Vec<f32>,
}

impl LayerNorm {
    /// A layer normalisation of `width` values; `name` is used in the error when a length does
    /// not fit.
    pub fn new(name: &str, weight: Vec<f32>, bias: Vec<f32>, width: usize) -> Result<Self, WeightError> {
        check_len(&format!("{name}.weight"), weight.len(), width)?;
        check_len(&format!("{name}.bias"), bias.len(), width)?;
        Ok(Self { weight, bias })
    }

    fn apply(&self, x: &mut [f32], eps: f32) {
        kernels::layer_norm(x, &self.weight, &self.bias, eps);
    }
}

/// The embedding tables and their normalisation (`embeddings.*`).
#[derive(Debug, Clone, PartialEq)]
pub struct EmbeddingWeights {
    /// `word_embeddings.weight`, vocab_size × hidden_size.
    pub words: Vec<f32>,
    /// `position_embeddings.weight`, max_position_embeddings × hidden_size.
    pub positions: Vec<f32>,
    /// The first row of `token_type_embeddings.weight` (token type 0), hidden_size values.
    pub token_type: Vec<f32>,
    /// `LayerNorm`.
    pub norm: LayerNorm,
}

/// One encoder layer's weights (`encoder.layer.N.*`).
#[derive(Debug, Clone, PartialEq)]
pub struct EncoderLayerWeights {
    /// `attention.self.query`.
    pub query: Linear,
    /// `attention.self.key`.
    pub key: Linear,
    /// `attention.self.value`.
    pub value: Linear,
    /// `attention.output.dense`.
    pub attention_output: Linear,
    /// `attention.output.LayerNorm`.
    pub attention_norm: LayerNorm,
    /// `intermediate.dense`.
    pub intermediate: Linear,
    /// `output.dense`.
    pub output: Linear,
    /// `output.LayerNorm`.
    pub output_norm: LayerNorm,
}

/// An encoder layer ready to run: query, key and value in one product.
struct EncoderLayer {
    query_key_value: Dense,
    attention_output: Dense,
    attention_norm: LayerNorm,
    intermediate: Dense,
    output: Dense,
    output_norm: LayerNorm,
}

/// A BERT encoder: embeddings, then its layers; [`Bert::forward`] gives the last hidden state.
pub struct Bert {
    config: BertConfig,
    embeddings: EmbeddingWeights,
    layers: Vec<EncoderLayer>,
}

impl Bert {
    /// Checks every weight against `config` and prepares the layers.
    pub fn new(
        config: BertConfig,
        embeddings: EmbeddingWeights,
        layers: Vec<EncoderLayerWeights>,
    ) -> Result<Self, WeightError> {
        let (hidden, heads) = (config.hidden_size, config.num_attention_heads);
        if hidden == 0 || heads == 0 || !hidden.is_multiple_of(heads) || config.intermediate_size == 0 {
            return Err(WeightError::Heads { hidden, heads });
        }
        if layers.len() != config.num_hidden_layers {
            return Err(WeightError::Layers { got: layers.len(), expected: config.num_hidden_layers });
        }
        check_len("embeddings.word_embeddings.weight", embeddings.words.len(), config.vocab_size * hidden)?;
        let positions = config.max_position_embeddings * hidden;
        check_len("embeddings.position_embeddings.weight", embeddings.positions.len(), positions)?;
        check_len("embeddings.token_type_embeddings.weight row 0", embeddings.token_type.len(), hidden)?;
        check_len("embeddings.LayerNorm.weight", embeddings.norm.weight.len(), hidden)?;
        let layers = layers
            .into_iter()
            .enumerate()
            .map(|(index, layer)| EncoderLayer::new(&config, index, layer))
            .collect::<Result<_, _>>()?;
        Ok(Self { config, embeddings, layers })
    }

    /// The configuration this encoder was built with.
    pub fn config(&self) -> &BertConfig {
        &self.config
    }

    /// The last hidden state, row-major (rows × width × hidden_size), of `ids` laid out in rows
    /// of `width` tokens; `mask` is 1 for a real token and 0 for padding. Padded positions are
    /// zeros; real tokens get what `BertModel` gives them with this mask and token type 0.
    pub fn forward(&self, ids: &[u32], mask: &[u32], width: usize) -> Result<Vec<f32>, InputError> {
        let hidden = self.config.hidden_size;
        if ids.len() != mask.len() || (width == 0 && !ids.is_empty()) || !ids.len().is_multiple_of(width.max(1)) {
            return Err(InputError::Rows { ids: ids.len(), mask: mask.len(), width });
        }
        if width > self.config.max_position_embeddings {
            return Err(InputError::TooLong { width, max: self.config.max_position_embeddings });
        }
        if let Some(&id) = ids.iter().find(|&&id| id as usize >= self.config.vocab_size) {
            return Err(InputError::UnknownToken { id, vocab: self.config.vocab_size });
        }
        let real: Vec<usize> = (0..ids.len()).filter(|&index| mask[index] != 0).collect();
        let segments: Vec<usize> =
            mask.chunks(width.max(1)).map(|row| row.iter().filter(|&&m| m != 0).count()).collect();
        let kernel = Kernel::detect();
        let mut states = self.embed(ids, &real, width);
        for layer in &self.layers {
            states = layer.forward(&self.config, kernel, &states, &segments);
        }
        let mut out = vec![0.0; ids.len() * hidden];
        for (state, &index) in states.chunks_exact(hidden).zip(&real) {
            out[index * hidden..(index + 1) * hidden].copy_from_slice(state);
        }
        Ok(out)
    }

    /// The normalised input vectors of the real tokens (at flat `real` indices).
    fn embed(&self, ids: &[u32], real: &[usize], width: usize) -> Vec<f32> {
        let hidden = self.config.hidden_size;
        let table = &self.embeddings;
        let mut states = Vec::with_capacity(real.len() * hidden);
        for &index in real {
            let (id, position) = (ids[index] as usize, index % width);
            let word = &table.words[id * hidden..(id + 1) * hidden];
            let place = &table.positions[position * hidden..(position + 1) * hidden];
            states.extend(word.iter().zip(&table.token_type).zip(place).map(|((w, t), p)| w + t + p));
        }
        table.norm.apply(&mut states, self.config.layer_norm_eps);
        states
    }
}

impl EncoderLayer {
    fn new(config: &BertConfig, index: usize, weights: EncoderLayerWeights) -> Result<Self, WeightError> {
        let (hidden, inner) = (config.hidden_size, config.intermediate_size);
        let name = |part: &str| format!("encoder.layer.{index}.{part}");
        weights.query.check(&name("attention.self.query"), hidden, hidden)?;
        weights.key.check(&name("attention.self.key"), hidden, hidden)?;
        weights.value.check(&name("attention.self.value"), hidden, hidden)?;
        weights.attention_output.check(&name("attention.output.dense"), hidden, hidden)?;
        weights.intermediate.check(&name("intermediate.dense"), hidden, inner)?;
        weights.output.check(&name("output.dense"), inner, hidden)?;
        check_len(&name("attention.output.LayerNorm.weight"), weights.attention_norm.weight.len(), hidden)?;
        check_len(&name("output.LayerNorm.weight"), weights.output_norm.weight.len(), hidden)?;
        Ok(Self {
            query_key_value: Dense::new(Linear::stacked([weights.query, weights.key, weights.value])),
            attention_output: Dense::new(weights.attention_output),
            attention_norm: weights.attention_norm,
            intermediate: Dense::new(weights.intermediate),
            output: Dense::new(weights.output),
            output_norm: weights.output_norm,
        })
    }

    /// One layer over the real tokens of every row (`segments`: each row's count, in order).
    fn forward(&self, config: &BertConfig, kernel: Kernel, states: &[f32], segments: &[usize]) -> Vec<f32> {
        let query_key_value = self.query_key_value.forward(kernel, states);
        let context = attention(config, kernel, &query_key_value, segments);
        let mut attended = self.attention_output.forward(kernel, &context);
        kernels::add_assign(&mut attended, states);
        self.attention_norm.apply(&mut attended, config.layer_norm_eps);
        let mut inner = self.intermediate.forward(kernel, &attended);
        config.activation.apply(&mut inner);
        let mut out = self.output.forward(kernel, &inner);
        kernels::add_assign(&mut out, &attended);
        self.output_norm.apply(&mut out, config.layer_norm_eps);
        out
    }
}

/// Scaled dot-product attention of each row's tokens among themselves, head by head, from the
/// stacked query, key and value vectors (tokens × 3·hidden).
fn attention(config: &BertConfig, kernel: Kernel, query_key_value: &[f32], segments: &[usize]) -> Vec<f32> {
    let (hidden, heads) = (config.hidden_size, config.num_attention_heads);
    let head_width = hidden / heads;
    let scale = (head_width as f32).sqrt();
    let mut context = vec![0.0; query_key_value.len() / 3];
    let mut first = 0;
    for &tokens in segments.iter().filter(|&&tokens| tokens > 0) {
        let mut parts =
            [vec![0.0; tokens * head_width], vec![0.0; tokens * head_width], vec![0.0; tokens * head_width]];
        let (mut scores, mut mixed) = (vec![0.0; tokens * tokens], vec![0.0; tokens * head_width]);
        for head in 0..heads {
            for token in 0..tokens {
                let row = &query_key_value[(first + token) * 3 * hidden..(first + token + 1) * 3 * hidden];
                for (which, part) in parts.iter_mut().enumerate() {
                    let source = &row[which * hidden + head * head_width..][..head_width];
                    part[token * head_width..(token + 1) * head_width].copy_from_slice(source);
                }
            }
            let [queries, keys, values] = &parts;
            kernels::matmul(kernel, queries, &Panels::pack(keys, head_width, tokens), None, &mut scores);
            scores.iter_mut().for_each(|score| *score /= scale);
            kernels::softmax_rows(&mut scores, tokens);
            kernels::matmul(kernel, &scores, &Panels::pack_transposed(values, tokens, head_width), None, &mut mixed);
            for token in 0..tokens {
                let out = &mut context[(first + token) * hidden + head * head_width..][..head_width];
                out.copy_from_slice(&mixed[token * head_width..(token + 1) * head_width]);
            }
        }
        first += tokens;
    }
    context
}

fn check_len(what: &str, got: usize, expected: usize) -> Result<(), WeightError> {
    if got == expected { Ok(()) } else { Err(WeightError::Shape { what: what.to_string(), got, expected }) }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HIDDEN: usize = 8;
    const INNER: usize = 12;

    fn values(len: usize, seed: usize) -> Vec<f32> {
        (0..len).map(|i| ((i * 7919 + seed * 104_729) % 997) as f32 / 997.0 - 0.5).collect()
    }

    fn linear(name: &str, inputs: usize, outputs: usize, seed: usize) -> Linear {
        Linear::new(name, values(inputs * outputs, seed), values(outputs, seed + 1), inputs, outputs).unwrap()
    }

    fn norm(seed: usize) -> LayerNorm {
        let weight = values(HIDDEN, seed).iter().map(|v| 1.0 + v).collect();
        LayerNorm::new("norm", weight, values(HIDDEN, seed + 1), HIDDEN).unwrap()
    }

    fn config() -> BertConfig {
        BertConfig {
            hidden_size: HIDDEN,
            num_attention_heads: 2,
            intermediate_size: INNER,
            num_hidden_layers: 1,
            vocab_size: 20,
            max_position_embeddings: 6,
            layer_norm_eps: 1e-12,
            activation: Activation::GeluErf,
        }
    }

    fn embeddings() -> EmbeddingWeights {
        EmbeddingWeights {
            words: values(20 * HIDDEN, 1),
            positions: values(6 * HIDDEN, 2),
            token_type: values(HIDDEN, 3),
            norm: norm(4),
        }
    }

    fn layer() -> EncoderLayerWeights {
        EncoderLayerWeights {
            query: linear("q", HIDDEN, HIDDEN, 10),
            key: linear("k", HIDDEN, HIDDEN, 12),
            value: linear("v", HIDDEN, HIDDEN, 14),
            attention_output: linear("o", HIDDEN, HIDDEN, 16),
            attention_norm: norm(18),
            intermediate: linear("i", HIDDEN, INNER, 20),
            output: linear("out", INNER, HIDDEN, 22),
            output_norm: norm(24),
        }
    }

    fn tiny() -> Bert {
        Bert::new(config(), embeddings(), vec![layer()]).unwrap()
    }

    #[test]
    fn padding_gives_zeros_and_leaves_the_real_tokens_as_they_are_alone() {
        let bert = tiny();
        let alone = bert.forward(&[1, 5, 7], &[1, 1, 1], 3).unwrap();
        let padded = bert.forward(&[1, 5, 7, 0, 0, 2, 3, 0, 0, 0], &[1, 1, 1, 0, 0, 1, 1, 0, 0, 0], 5).unwrap();
        assert_eq!(padded.len(), 10 * HIDDEN);
        for (got, want) in padded[..3 * HIDDEN].iter().zip(&alone) {
            assert!((got - want).abs() < 1e-6, "{got} vs {want}");
        }
        assert!(padded[3 * HIDDEN..5 * HIDDEN].iter().all(|&v| v == 0.0));
        let second = bert.forward(&[2, 3], &[1, 1], 2).unwrap();
        for (got, want) in padded[5 * HIDDEN..7 * HIDDEN].iter().zip(&second) {
            assert!((got - want).abs() < 1e-6, "{got} vs {want}");
        }
        assert!(padded.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn bad_input_is_an_error_naming_it() {
        let bert = tiny();
        assert_eq!(bert.forward(&[1, 2], &[1], 2), Err(InputError::Rows { ids: 2, mask: 1, width: 2 }));
        assert_eq!(bert.forward(&[1, 2, 3], &[1, 1, 1], 2), Err(InputError::Rows { ids: 3, mask: 3, width: 2 }));
        assert_eq!(bert.forward(&[1; 7], &[1; 7], 7), Err(InputError::TooLong { width: 7, max: 6 }));
        assert_eq!(bert.forward(&[1, 20], &[1, 1], 2), Err(InputError::UnknownToken { id: 20, vocab: 20 }));
        assert_eq!(bert.forward(&[], &[], 0), Ok(Vec::new()));
    }

    #[test]
    fn weights_that_do_not_fit_the_configuration_are_named() {
        let error = Linear::new("encoder.layer.0.output.dense", vec![0.0; 5], vec![0.0; 2], 3, 2).unwrap_err();
        assert_eq!(error.to_string(), "encoder.layer.0.output.dense.weight has 5 values, expected 6");
        let mut wrong = layer();
        wrong.intermediate = linear("i", HIDDEN, INNER + 1, 20);
        let error = Bert::new(config(), embeddings(), vec![wrong]).err().unwrap();
        assert!(error.to_string().starts_with("encoder.layer.0.intermediate.dense.weight"), "{error}");
        let error = Bert::new(BertConfig { num_attention_heads: 3, ..config() }, embeddings(), vec![layer()]).err();
        assert_eq!(error, Some(WeightError::Heads { hidden: HIDDEN, heads: 3 }));
        let error = Bert::new(config(), embeddings(), vec![layer(), layer()]).err();
        assert_eq!(error, Some(WeightError::Layers { got: 2, expected: 1 }));
    }
}
