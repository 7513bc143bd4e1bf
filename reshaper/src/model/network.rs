//! The reshaping networks: the paper's encoder-decoder transformer and its fully connected
//! baseline, behind one [`ReshapeModel`].

use candle_core::{D, DType, Device, Result, Tensor};
use candle_nn::{Init, Linear, Module, VarBuilder};

use super::ModelError;
use super::config::{Architecture, FcnConfig, ModelConfig, TransformerConfig};
use super::layers::{BlockShape, DecoderBlock, EncoderBlock, KeyValues, MaybeNorm, lecun, linear};

/// A batch of model inputs in the model's frame.
#[derive(Debug, Clone)]
pub struct ModelInput {
    /// Original paths, (batch, waypoints, channels): x, y and, for a motion model, the height and
    /// the speed channel ([`crate::frame::speed_to_channel`]).
    pub original: Tensor,
    /// Objects as x, y, radius and, for a motion model, height, (batch, max_objects, features);
    /// padded slots are zeros.
    pub objects: Tensor,
    /// 1 for a real object, 0 for a padded slot, (batch, max_objects) f32.
    pub object_mask: Tensor,
    /// Sentence embedding ⊕ per-object similarity, (batch, embedding_dim + max_objects).
    pub text: Tensor,
}

impl ModelInput {
    /// The batch size, after checking every tensor against `config`.
    pub fn check(&self, config: &ModelConfig) -> std::result::Result<usize, ModelError> {
        let dims = |t: &Tensor| t.dims().to_vec();
        let batch = self.original.dims().first().copied().unwrap_or(0);
        let expect = |what: &'static str, got: Vec<usize>, expected: Vec<usize>| {
            if got == expected {
                Ok(())
            } else {
                let position = got.iter().zip(&expected).position(|(a, b)| a != b).unwrap_or(0);
                Err(ModelError::Shape {
                    what,
                    got: got.get(position).copied().unwrap_or(got.len()),
                    expected: expected.get(position).copied().unwrap_or(expected.len()),
                    unit: if position == 0 { "rows" } else { "columns" },
                })
            }
        };
        expect("original paths", dims(&self.original), vec![batch, config.waypoints, config.channels()])?;
        expect("objects", dims(&self.objects), vec![batch, config.max_objects, config.object_features()])?;
        expect("object mask", dims(&self.object_mask), vec![batch, config.max_objects])?;
        expect("text features", dims(&self.text), vec![batch, config.text_dim()])?;
        Ok(batch)
    }
}

/// A reshaping network: (original path, objects, text) -> reshaped path.
#[derive(Debug, Clone)]
pub enum ReshapeModel {
    /// The encoder-decoder transformer.
    Transformer(Box<ReshapeTransformer>),
    /// The fully connected baseline.
    Fcn(FcnBaseline),
}

impl ReshapeModel {
    /// Builds the network `config` describes, its weights from `vb`.
    pub fn new(config: &ModelConfig, vb: VarBuilder) -> std::result::Result<ReshapeModel, ModelError> {
        config.validate()?;
        let context = "building the model";
        Ok(match &config.architecture {
            Architecture::Transformer(t) => ReshapeModel::Transformer(Box::new(
                ReshapeTransformer::new(config, t, vb).map_err(ModelError::tensor(context))?,
            )),
            Architecture::Fcn(f) => {
                ReshapeModel::Fcn(FcnBaseline::new(config, f, vb).map_err(ModelError::tensor(context))?)
            }
        })
    }

    /// Prediction with the true previous waypoints fed to the decoder (the training objective).
    /// (batch, waypoints, channels) target -> (batch, waypoints, channels)
    pub fn teacher_forced(&self, input: &ModelInput, target: &Tensor) -> Result<Tensor> {
        match self {
            ReshapeModel::Transformer(model) => model.teacher_forced(input, target),
            ReshapeModel::Fcn(model) => model.forward(input),
        }
    }

    /// Free-running prediction (KV-cached autoregressive decoding for the transformer).
    /// -> (batch, waypoints, channels)
    pub fn generate(&self, input: &ModelInput) -> Result<Tensor> {
        match self {
            ReshapeModel::Transformer(model) => model.generate(input),
            ReshapeModel::Fcn(model) => model.forward(input),
        }
    }
}

/// Token types, rows of the token-type embedding.
#[derive(Debug, Clone, Copy)]
enum TokenType {
    Object = 0,
    Waypoint = 1,
    Decoded = 2,
    Text = 3,
}

/// The paper's reshaping transformer, with correct attention scaling and a KV cache.
///
/// Every waypoint and object position goes through one shared linear map; object tokens also
/// get their radius and their similarity to the command (raw and as a softmax over the scene's
/// objects); a token-type embedding tells the kinds apart. The encoder reads [objects ;
/// waypoints]; the projected text feature joins the encoder output as memory token(s). The
/// decoder starts from the original's first waypoint and predicts each next waypoint as an
/// offset from the original waypoint at that index; each decoder token carries the previous
/// point and (through a second linear map) that original waypoint. Optionally a linear text
/// context is added to every encoder and decoder token, so that the command conditions every
/// token directly and not only through attention to the text memory token. A motion
/// transformer adds its [`MotionMaps`] to the same tokens and predicts height and speed offsets
/// beside the planar ones.
#[derive(Debug, Clone)]
pub struct ReshapeTransformer {
    waypoints: usize,
    max_objects: usize,
    embedding_dim: usize,
    d_model: usize,
    text_tokens: usize,
    similarity_temperature: f64,
    point_embedding: Linear,
    next_original_embedding: Linear,
    object_embedding: Linear,
    token_types: Tensor,
    encoder_positions: Tensor,
    decoder_positions: Tensor,
    text_projection: Linear,
    text_context: Option<Linear>,
    encoder: Vec<EncoderBlock>,
    encoder_norm: MaybeNorm,
    decoder: Vec<DecoderBlock>,
    decoder_norm: MaybeNorm,
    head_hidden: Linear,
    head_output: Linear,
    motion: Option<MotionMaps>,
}

/// A motion transformer's maps of the height and speed channels, each added to the token its
/// planar counterpart makes; they start at zero, so that a planar checkpoint fine-tuned with
/// them starts from exactly its planar predictions and a zero height and speed change.
#[derive(Debug, Clone)]
struct MotionMaps {
    /// A point's height and speed channel, wherever its plane position is embedded.
    point: Linear,
    /// The height and speed of the original waypoint a decoder token predicts an offset from.
    next_original: Linear,
    /// An object's height.
    object_height: Linear,
    /// The head's height and speed offsets.
    head: Linear,
}

impl MotionMaps {
    fn new(d: usize, vb: VarBuilder) -> Result<MotionMaps> {
        Ok(MotionMaps {
            point: linear(2, d, 0.0, vb.pp("point"))?,
            next_original: linear(2, d, 0.0, vb.pp("next_original"))?,
            object_height: linear(1, d, 0.0, vb.pp("object_height"))?,
            head: linear(d, 2, 0.0, vb.pp("head"))?,
        })
    }
}

/// The encoder's output and the text tokens, with the mask of padded object slots.
struct Memory {
    /// The text context added to every token (zeros without one), (batch, 1, d_model).
    context: Tensor,
    /// Per decoder block: keys and values of the memory.
    key_values: Vec<KeyValues>,
    /// Additive mask, (batch, 1, 1, memory_len).
    mask: Tensor,
}

/// An additive attention mask from a 0/1 key mask: (batch, len) -> (batch, 1, 1, len).
fn additive_key_mask(keep: &Tensor) -> Result<Tensor> {
    let (batch, len) = keep.dims2()?;
    ((keep - 1.0)? * 1e9)?.reshape((batch, 1, 1, len))
}

/// The causal mask of `len` positions: 0 on and below the diagonal, -1e9 above. (1, 1, len, len)
fn causal_mask(len: usize, device: &Device) -> Result<Tensor> {
    let values: Vec<f32> =
        (0..len).flat_map(|row| (0..len).map(move |col| if col > row { -1e9 } else { 0.0 })).collect();
    Tensor::from_vec(values, (1, 1, len, len), device)
}

impl ReshapeTransformer {
    fn new(config: &ModelConfig, t: &TransformerConfig, vb: VarBuilder) -> Result<Self> {
        let d = t.d_model;
        let residual_stdev = lecun(d) / ((2 * (t.encoder_layers + t.decoder_layers)) as f64).sqrt();
        let shape =
            BlockShape { d_model: d, ff_dim: t.ff_dim, heads: t.heads, layer_norm: t.layer_norm, residual_stdev };
        let embedding = Init::Randn { mean: 0.0, stdev: 0.5 };
        let encoder = (0..t.encoder_layers)
            .map(|i| EncoderBlock::new(shape, vb.pp(format!("encoder.{i}"))))
            .collect::<Result<Vec<_>>>()?;
        let decoder = (0..t.decoder_layers)
            .map(|i| DecoderBlock::new(shape, vb.pp(format!("decoder.{i}"))))
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            waypoints: config.waypoints,
            max_objects: config.max_objects,
            embedding_dim: config.embedding_dim,
            d_model: d,
            text_tokens: t.text_tokens,
            similarity_temperature: t.similarity_temperature,
            point_embedding: linear(2, d, 1.0, vb.pp("point_embedding"))?,
            next_original_embedding: linear(2, d, 1.0, vb.pp("next_original_embedding"))?,
            object_embedding: linear(3, d, 1.0, vb.pp("object_embedding"))?,
            token_types: vb.get_with_hints((4, d), "token_types", embedding)?,
            encoder_positions: vb.get_with_hints((config.waypoints, d), "encoder_positions", embedding)?,
            decoder_positions: vb.get_with_hints((config.waypoints - 1, d), "decoder_positions", embedding)?,
            text_projection: linear(config.text_dim(), d * t.text_tokens, 0.7, vb.pp("text_projection"))?,
            text_context: if t.text_context {
                Some(linear(config.text_dim(), d, 0.7, vb.pp("text_context"))?)
            } else {
                None
            },
            encoder,
            encoder_norm: MaybeNorm::new(t.layer_norm, d, vb.pp("encoder_norm"))?,
            decoder,
            decoder_norm: MaybeNorm::new(t.layer_norm, d, vb.pp("decoder_norm"))?,
            head_hidden: linear(d, d, (2.0f64).sqrt() * lecun(d), vb.pp("head_hidden"))?,
            head_output: linear(d, 2, 0.01 * lecun(d), vb.pp("head_output"))?,
            motion: if t.motion { Some(MotionMaps::new(d, vb.pp("motion"))?) } else { None },
        })
    }

    /// Points' tokens: the shared plane map, plus the height and speed map of a motion model.
    /// (batch, len, channels) -> (batch, len, d_model)
    fn embed_points(&self, points: &Tensor, plane: &Linear, motion: impl Fn(&MotionMaps) -> &Linear) -> Result<Tensor> {
        let planar = plane.forward(&points.narrow(2, 0, 2)?.contiguous()?)?;
        match &self.motion {
            Some(maps) => planar + motion(maps).forward(&points.narrow(2, 2, 2)?.contiguous()?)?,
            None => Ok(planar),
        }
    }

    /// The embedding of token type `kind`, (1, 1, d_model).
    fn token_type(&self, kind: TokenType) -> Result<Tensor> {
        self.token_types.narrow(0, kind as usize, 1)?.unsqueeze(0)
    }

    /// Encodes objects and waypoints and appends the text tokens; projects the memory's keys
    /// and values for every decoder block.
    fn encode(&self, input: &ModelInput) -> Result<Memory> {
        let (batch, _, _) = input.original.dims3()?;
        let similarity = input.text.narrow(1, self.embedding_dim, self.max_objects)?;
        let masked =
            (similarity.clone() / self.similarity_temperature)?.broadcast_add(&((&input.object_mask - 1.0)? * 1e4)?)?;
        let target_weight = candle_nn::ops::softmax(&masked, D::Minus1)?;
        let radius = input.objects.narrow(2, 2, 1)?;
        let object_features = Tensor::cat(&[radius, similarity.unsqueeze(2)?, target_weight.unsqueeze(2)?], 2)?;
        let object_positions = input.objects.narrow(2, 0, 2)?.contiguous()?;
        let mut objects =
            (self.point_embedding.forward(&object_positions)? + self.object_embedding.forward(&object_features)?)?;
        if let Some(maps) = &self.motion {
            objects = (objects + maps.object_height.forward(&input.objects.narrow(2, 3, 1)?.contiguous()?)?)?;
        }
        let objects = objects.broadcast_add(&self.token_type(TokenType::Object)?)?;
        let waypoints = self
            .embed_points(&input.original, &self.point_embedding, |m| &m.point)?
            .broadcast_add(&self.token_type(TokenType::Waypoint)?)?
            .broadcast_add(&self.encoder_positions.unsqueeze(0)?)?;
        let keep = Tensor::cat(
            &[&input.object_mask, &Tensor::ones((batch, self.waypoints), DType::F32, input.original.device())?],
            1,
        )?;
        let mask = additive_key_mask(&keep)?;
        let context = match &self.text_context {
            Some(map) => map.forward(&input.text)?.unsqueeze(1)?,
            None => Tensor::zeros((batch, 1, self.d_model), DType::F32, input.text.device())?,
        };
        let mut xs = Tensor::cat(&[objects, waypoints], 1)?.broadcast_add(&context)?;
        for block in &self.encoder {
            xs = block.forward(&xs, &mask)?;
        }
        let encoded = self.encoder_norm.forward(&xs)?;
        let text = self
            .text_projection
            .forward(&input.text)?
            .reshape((batch, self.text_tokens, self.d_model))?
            .broadcast_add(&self.token_type(TokenType::Text)?)?;
        let memory = Tensor::cat(&[encoded, text], 1)?;
        let keep =
            Tensor::cat(&[keep, Tensor::ones((batch, self.text_tokens), DType::F32, input.original.device())?], 1)?;
        Ok(Memory {
            context,
            key_values: self.decoder.iter().map(|block| block.memory_key_values(&memory)).collect::<Result<_>>()?,
            mask: additive_key_mask(&keep)?,
        })
    }

    /// Decoder input tokens at decoder positions `offset..offset + len`: the previous points
    /// (shared point embedding) plus the original waypoints they are to predict offsets from
    /// (their own embedding, so that the two points stay distinguishable) plus the text context.
    /// (batch, len, channels), original (batch, waypoints, channels) -> (batch, len, d_model)
    fn decoder_tokens(&self, previous: &Tensor, original: &Tensor, offset: usize, memory: &Memory) -> Result<Tensor> {
        let len = previous.dim(1)?;
        let next_original = original.narrow(1, offset + 1, len)?;
        (self.embed_points(previous, &self.point_embedding, |m| &m.point)?
            + self.embed_points(&next_original, &self.next_original_embedding, |m| &m.next_original)?)?
        .broadcast_add(&self.token_type(TokenType::Decoded)?)?
        .broadcast_add(&memory.context)?
        .broadcast_add(&self.decoder_positions.narrow(0, offset, len)?.unsqueeze(0)?)
    }

    /// Offsets of the next waypoints from the decoder's output states.
    /// (batch, len, d_model) -> (batch, len, channels)
    fn head(&self, states: &Tensor) -> Result<Tensor> {
        let states = self.decoder_norm.forward(states)?;
        let hidden = self.head_hidden.forward(&states)?.relu()?;
        let planar = self.head_output.forward(&hidden)?;
        match &self.motion {
            Some(maps) => Tensor::cat(&[planar, maps.head.forward(&hidden)?], 2),
            None => Ok(planar),
        }
    }

    /// Runs the decoder over `tokens` at positions `offset..`, with per-block caches.
    /// -> (batch, len, d_model)
    fn decode(
        &self,
        tokens: Tensor,
        memory: &Memory,
        caches: &mut [Option<KeyValues>],
        causal: Option<&Tensor>,
    ) -> Result<Tensor> {
        let mut xs = tokens;
        for ((block, cache), memory_kv) in self.decoder.iter().zip(caches.iter_mut()).zip(&memory.key_values) {
            let (out, kv) = block.forward(&xs, cache.as_ref(), causal, memory_kv, &memory.mask)?;
            *cache = Some(kv);
            xs = out;
        }
        Ok(xs)
    }

    /// Teacher forcing: the decoder reads the original's first waypoint then the target's
    /// waypoints 1..N-2 and predicts waypoints 1..N-1.
    /// (batch, waypoints, channels) -> (batch, waypoints, channels)
    pub fn teacher_forced(&self, input: &ModelInput, target: &Tensor) -> Result<Tensor> {
        let steps = self.waypoints - 1;
        let memory = self.encode(input)?;
        let start = input.original.narrow(1, 0, 1)?;
        let previous = Tensor::cat(&[&start, &target.narrow(1, 1, steps - 1)?], 1)?;
        let causal = causal_mask(steps, previous.device())?;
        let mut caches = vec![None; self.decoder.len()];
        let states = self.decode(
            self.decoder_tokens(&previous, &input.original, 0, &memory)?,
            &memory,
            &mut caches,
            Some(&causal),
        )?;
        let predicted = (input.original.narrow(1, 1, steps)? + self.head(&states)?)?;
        Tensor::cat(&[&start, &predicted], 1)
    }

    /// Greedy autoregressive decoding with a KV cache: each step feeds one new token and
    /// reuses the keys and values of the earlier ones. -> (batch, waypoints, channels)
    pub fn generate(&self, input: &ModelInput) -> Result<Tensor> {
        let memory = self.encode(input)?;
        let mut caches = vec![None; self.decoder.len()];
        let mut previous = input.original.narrow(1, 0, 1)?;
        let mut path = vec![previous.clone()];
        for step in 0..self.waypoints - 1 {
            let states = self.decode(
                self.decoder_tokens(&previous, &input.original, step, &memory)?,
                &memory,
                &mut caches,
                None,
            )?;
            previous = (input.original.narrow(1, step + 1, 1)? + self.head(&states)?)?;
            path.push(previous.clone());
        }
        Tensor::cat(&path, 1)
    }

    /// Greedy autoregressive decoding that re-runs the decoder over the whole prefix at every
    /// step (no cache): the reference the cached decoding must match. -> (batch, waypoints, channels)
    pub fn generate_uncached(&self, input: &ModelInput) -> Result<Tensor> {
        let memory = self.encode(input)?;
        let mut path = vec![input.original.narrow(1, 0, 1)?];
        for step in 0..self.waypoints - 1 {
            let prefix = Tensor::cat(&path, 1)?;
            let causal = causal_mask(step + 1, prefix.device())?;
            let mut caches = vec![None; self.decoder.len()];
            let states = self.decode(
                self.decoder_tokens(&prefix, &input.original, 0, &memory)?,
                &memory,
                &mut caches,
                Some(&causal),
            )?;
            let last = states.narrow(1, step, 1)?;
            path.push((input.original.narrow(1, step + 1, 1)? + self.head(&last)?)?);
        }
        Tensor::cat(&path, 1)
    }
}

/// The paper's fully connected baseline: text feature, objects and original path flattened
/// into one vector, ReLU layers, and offsets of waypoints 1..N-1 from the original.
#[derive(Debug, Clone)]
pub struct FcnBaseline {
    waypoints: usize,
    layers: Vec<Linear>,
}

impl FcnBaseline {
    fn new(config: &ModelConfig, f: &FcnConfig, vb: VarBuilder) -> Result<Self> {
        let mut width = config.text_dim() + 3 * config.max_objects + 2 * config.waypoints;
        let mut layers = Vec::with_capacity(f.hidden.len() + 1);
        for (index, &hidden) in f.hidden.iter().enumerate() {
            layers.push(linear(width, hidden, (2.0f64).sqrt() * lecun(width), vb.pp(format!("layers.{index}")))?);
            width = hidden;
        }
        let output = 2 * (config.waypoints - 1);
        layers.push(linear(width, output, 0.01 * lecun(width), vb.pp(format!("layers.{}", f.hidden.len())))?);
        Ok(Self { waypoints: config.waypoints, layers })
    }

    /// -> (batch, waypoints, 2)
    pub fn forward(&self, input: &ModelInput) -> Result<Tensor> {
        let (batch, _, _) = input.original.dims3()?;
        let flat =
            Tensor::cat(&[input.text.clone(), input.objects.flatten_from(1)?, input.original.flatten_from(1)?], 1)?;
        let mut xs = flat;
        for (index, layer) in self.layers.iter().enumerate() {
            xs = layer.forward(&xs)?;
            if index + 1 < self.layers.len() {
                xs = xs.relu()?;
            }
        }
        let offsets = xs.reshape((batch, self.waypoints - 1, 2))?;
        let start = input.original.narrow(1, 0, 1)?;
        let rest = (input.original.narrow(1, 1, self.waypoints - 1)? + offsets)?;
        Tensor::cat(&[&start, &rest], 1)
    }
}
