//! A BERT checkpoint's weights, read through a `VarBuilder`, as the `bert-cpu` forward pass.

use bert_cpu::{Activation, Bert, BertConfig, EmbeddingWeights, EncoderLayerWeights, LayerNorm, Linear};
use candle_core::Result;
use candle_nn::VarBuilder;
use candle_transformers::models::bert;

/// Builds the encoder of `config` from `vb`, whose names are Hugging Face's with or without the
/// model type as a prefix (`embeddings.…` or `bert.embeddings.…`), as `BertModel::load` accepts.
pub(crate) fn load_bert(vb: VarBuilder, config: &bert::Config) -> Result<Bert> {
    let vb = match &config.model_type {
        Some(prefix) if !vb.contains_tensor("embeddings.word_embeddings.weight") => vb.pp(prefix),
        _ => vb,
    };
    let hidden = config.hidden_size;
    let settings = BertConfig {
        hidden_size: hidden,
        num_attention_heads: config.num_attention_heads,
        intermediate_size: config.intermediate_size,
        num_hidden_layers: config.num_hidden_layers,
        vocab_size: config.vocab_size,
        max_position_embeddings: config.max_position_embeddings,
        layer_norm_eps: config.layer_norm_eps as f32,
        activation: match config.hidden_act {
            bert::HiddenAct::Gelu => Activation::GeluErf,
            bert::HiddenAct::GeluApproximate => Activation::GeluTanh,
            bert::HiddenAct::Relu => Activation::Relu,
        },
    };
    let table = vb.pp("embeddings");
    let token_types = values(&table, "token_type_embeddings.weight", (config.type_vocab_size, hidden))?;
    let embeddings = EmbeddingWeights {
        words: values(&table, "word_embeddings.weight", (config.vocab_size, hidden))?,
        positions: values(&table, "position_embeddings.weight", (config.max_position_embeddings, hidden))?,
        token_type: token_types.get(..hidden).map(<[f32]>::to_vec).unwrap_or_default(),
        norm: layer_norm(&table.pp("LayerNorm"), hidden)?,
    };
    let layers = (0..config.num_hidden_layers)
        .map(|index| encoder_layer(&vb.pp(format!("encoder.layer.{index}")), config))
        .collect::<Result<Vec<_>>>()?;
    Bert::new(settings, embeddings, layers).map_err(candle_core::Error::wrap)
}

fn encoder_layer(vb: &VarBuilder, config: &bert::Config) -> Result<EncoderLayerWeights> {
    let (hidden, inner) = (config.hidden_size, config.intermediate_size);
    Ok(EncoderLayerWeights {
        query: linear(&vb.pp("attention.self.query"), hidden, hidden)?,
        key: linear(&vb.pp("attention.self.key"), hidden, hidden)?,
        value: linear(&vb.pp("attention.self.value"), hidden, hidden)?,
        attention_output: linear(&vb.pp("attention.output.dense"), hidden, hidden)?,
        attention_norm: layer_norm(&vb.pp("attention.output.LayerNorm"), hidden)?,
        intermediate: linear(&vb.pp("intermediate.dense"), hidden, inner)?,
        output: linear(&vb.pp("output.dense"), inner, hidden)?,
        output_norm: layer_norm(&vb.pp("output.LayerNorm"), hidden)?,
    })
}

fn linear(vb: &VarBuilder, inputs: usize, outputs: usize) -> Result<Linear> {
    let weight = values(vb, "weight", (outputs, inputs))?;
    let bias = values(vb, "bias", outputs)?;
    Linear::new(&vb.prefix(), weight, bias, inputs, outputs).map_err(candle_core::Error::wrap)
}

fn layer_norm(vb: &VarBuilder, width: usize) -> Result<LayerNorm> {
    let (weight, bias) = (values(vb, "weight", width)?, values(vb, "bias", width)?);
    LayerNorm::new(&vb.prefix(), weight, bias, width).map_err(candle_core::Error::wrap)
}

/// The values of tensor `name` under `vb`, checked to have `shape`, in row-major order.
fn values<S: Into<candle_core::Shape>>(vb: &VarBuilder, name: &str, shape: S) -> Result<Vec<f32>> {
    vb.get(shape, name)?.flatten_all()?.to_vec1::<f32>()
}
