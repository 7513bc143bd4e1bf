//! Reading `model.safetensors` into a `VarBuilder` laid out for fast small-batch inference.

use std::collections::HashMap;
use std::path::Path;

use candle_core::{DType, Device, Tensor};
use candle_nn::VarBuilder;

use super::TextError;

/// Model weights read from one safetensors file.
pub(crate) struct Weights {
    /// The weights, ready for the candle model constructors.
    pub var_builder: VarBuilder<'static>,
    /// Size of the file in bytes (part of the encoder identity).
    pub file_len: u64,
}

/// Loads every tensor of `path` as f32 on `device`, storing each linear layer's weight matrix
/// column-major.
///
/// `candle_nn::Linear` multiplies by the transpose of its `(out, in)` weight. Stored row-major,
/// that transpose is strided, and gemm re-packs the whole matrix on every call, which costs more
/// than the product itself when only a few tokens go through (about 60% of one command's time).
/// Stored column-major, the transpose is contiguous and the weights are used in place. The
/// values and shapes are unchanged. Embedding tables (looked up by row) stay row-major. This
/// matters for the models that run on candle (DistilBERT, CLIP); BERT reads the values in
/// logical order and packs them for its own forward pass (`bert_weights`).
pub(crate) fn load_weights(path: &Path, device: &Device) -> Result<Weights, TextError> {
    let bytes = std::fs::read(path).map_err(|source| TextError::Read { path: path.to_path_buf(), source })?;
    let context = format!("loading {}", path.display());
    let tensors = candle_core::safetensors::load_buffer(&bytes, device)
        .and_then(|tensors| {
            tensors
                .into_iter()
                .map(|(name, tensor)| {
                    let tensor = tensor.to_dtype(DType::F32)?;
                    let is_linear_weight =
                        tensor.rank() == 2 && name.ends_with(".weight") && !name.contains("embedding");
                    let tensor = if is_linear_weight { tensor.t()?.contiguous()?.t()? } else { tensor };
                    Ok((name, tensor))
                })
                .collect::<candle_core::Result<HashMap<String, Tensor>>>()
        })
        .map_err(TextError::model(context))?;
    Ok(Weights { var_builder: VarBuilder::from_tensors(tensors, DType::F32, device), file_len: bytes.len() as u64 })
}
