//! GGML whisper files: converting a CTranslate2 whisper model into one, and checking that a file
//! is one before whisper.cpp sees it.
//!
//! The layout is the one whisper.cpp's loader reads: magic, eleven int32 hyper-parameters, the
//! mel filter bank, the byte-level vocabulary, then every tensor with its name, type and shape.

use std::io::{BufWriter, Read, Write};
use std::path::Path;

use half::f16;

use crate::SpeechError;
use crate::ct2::{Ct2Dtype, Ct2Files, Ct2Model, Ct2Variable};
use crate::mel::slaney_mel_filters;

/// The first four bytes of every GGML file, read as a little-endian u32.
pub const GGML_MAGIC: u32 = 0x6767_6d6c;

/// Sample rate whisper works at.
const SAMPLE_RATE: u32 = 16_000;
/// FFT size of whisper's short-time Fourier transform.
const N_FFT: usize = 400;
/// ggml type code for 32-bit floats.
const GGML_TYPE_F32: i32 = 0;
/// ggml type code for 16-bit floats.
const GGML_TYPE_F16: i32 = 1;
/// ggml type code for 8-bit blocks (`q8_0`): 32 signed bytes sharing one f16 scale.
const GGML_TYPE_Q8_0: i32 = 8;
/// Values per `q8_0` block.
const Q8_0_BLOCK: usize = 32;
/// ggml's quantisation format version, stored as `ftype / 1000` in quantised files.
const GGML_QUANTISATION_VERSION: i32 = 2;

/// How a converted file stores the matrices of the linear layers and the token embedding (the
/// convolutions stay f16, as whisper.cpp expects).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum MatrixFormat {
    /// 16-bit floats, as the CTranslate2 model stores them.
    F16,
    /// ggml's `q8_0`: blocks of 32 signed bytes with an f16 scale each, which whisper.cpp
    /// multiplies with integer instructions.
    Q8_0,
}

impl MatrixFormat {
    /// The header's `ftype` for a file in this format.
    fn ftype(self) -> i32 {
        match self {
            MatrixFormat::F16 => 1,
            MatrixFormat::Q8_0 => 7 + 1000 * GGML_QUANTISATION_VERSION,
        }
    }

    /// The ggml type code of a matrix in this format.
    fn ggml_type(self) -> i32 {
        match self {
            MatrixFormat::F16 => GGML_TYPE_F16,
            MatrixFormat::Q8_0 => GGML_TYPE_Q8_0,
        }
    }
}

/// The hyper-parameters at the start of a GGML whisper file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct GgmlHeader {
    /// Vocabulary size including special tokens (51864 English-only, 51865+ multilingual).
    pub n_vocab: i32,
    /// Encoder positions (1500 for a 30 s window).
    pub n_audio_ctx: i32,
    /// Encoder width.
    pub n_audio_state: i32,
    /// Encoder attention heads.
    pub n_audio_head: i32,
    /// Encoder layers.
    pub n_audio_layer: i32,
    /// Decoder positions.
    pub n_text_ctx: i32,
    /// Decoder width.
    pub n_text_state: i32,
    /// Decoder attention heads.
    pub n_text_head: i32,
    /// Decoder layers.
    pub n_text_layer: i32,
    /// Mel bands of the input spectrogram.
    pub n_mels: i32,
    /// Storage type of the matrices (1 = f16; quantised files use larger codes).
    pub ftype: i32,
}

impl GgmlHeader {
    fn fields(&self) -> [i32; 11] {
        [
            self.n_vocab,
            self.n_audio_ctx,
            self.n_audio_state,
            self.n_audio_head,
            self.n_audio_layer,
            self.n_text_ctx,
            self.n_text_state,
            self.n_text_head,
            self.n_text_layer,
            self.n_mels,
            self.ftype,
        ]
    }

    /// The first hyper-parameter that makes no sense for a whisper model, described.
    fn implausibility(&self) -> Option<String> {
        let positive = [
            ("n_vocab", self.n_vocab),
            ("n_audio_ctx", self.n_audio_ctx),
            ("n_audio_state", self.n_audio_state),
            ("n_audio_head", self.n_audio_head),
            ("n_audio_layer", self.n_audio_layer),
            ("n_text_ctx", self.n_text_ctx),
            ("n_text_state", self.n_text_state),
            ("n_text_head", self.n_text_head),
            ("n_text_layer", self.n_text_layer),
        ];
        if let Some((name, value)) = positive.iter().find(|(_, value)| *value <= 0 || *value > 1 << 20) {
            return Some(format!("{name} is {value}"));
        }
        if self.n_vocab < 51864 {
            return Some(format!("n_vocab is {}, whisper models have at least 51864 tokens", self.n_vocab));
        }
        if self.n_mels != 80 && self.n_mels != 128 {
            return Some(format!("n_mels is {}, whisper uses 80 or 128", self.n_mels));
        }
        if self.n_audio_state != self.n_text_state {
            return Some(format!(
                "n_audio_state {} differs from n_text_state {}",
                self.n_audio_state, self.n_text_state
            ));
        }
        if self.n_audio_state % self.n_audio_head != 0 {
            return Some(format!(
                "n_audio_state {} is not a multiple of n_audio_head {}",
                self.n_audio_state, self.n_audio_head
            ));
        }
        let ftype = self.ftype % 1000;
        if !(0..=40).contains(&ftype) {
            return Some(format!("ftype is {}", self.ftype));
        }
        None
    }
}

/// Checks that `path` is a GGML whisper file: magic, plausible hyper-parameters, a mel filter bank
/// matching them and a complete vocabulary. Tensors are left to whisper.cpp.
pub fn inspect_ggml(path: &Path) -> Result<GgmlHeader, SpeechError> {
    let file = match std::fs::File::open(path) {
        Ok(file) => file,
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => {
            return Err(SpeechError::ModelNotFound { path: path.to_path_buf() });
        }
        Err(source) => return Err(SpeechError::io(path, source)),
    };
    if file.metadata().map(|meta| meta.is_dir()).unwrap_or(false) {
        return Err(SpeechError::InvalidGgml {
            path: path.to_path_buf(),
            detail: "it is a directory, not a file".into(),
        });
    }
    let mut reader = std::io::BufReader::new(file);
    let mut magic = Vec::with_capacity(4);
    (&mut reader).take(4).read_to_end(&mut magic).map_err(|source| SpeechError::io(path, source))?;
    if magic.len() < 4 || u32::from_le_bytes([magic[0], magic[1], magic[2], magic[3]]) != GGML_MAGIC {
        return Err(SpeechError::NotGgml { path: path.to_path_buf(), found: magic });
    }
    let invalid = |detail: String| SpeechError::InvalidGgml { path: path.to_path_buf(), detail };
    let read_i32 = |reader: &mut std::io::BufReader<std::fs::File>, what: &str| -> Result<i32, SpeechError> {
        let mut buffer = [0u8; 4];
        reader.read_exact(&mut buffer).map_err(|_| invalid(format!("the file ends inside the {what}")))?;
        Ok(i32::from_le_bytes(buffer))
    };
    let mut fields = [0i32; 11];
    for field in &mut fields {
        *field = read_i32(&mut reader, "header")?;
    }
    let header = GgmlHeader {
        n_vocab: fields[0],
        n_audio_ctx: fields[1],
        n_audio_state: fields[2],
        n_audio_head: fields[3],
        n_audio_layer: fields[4],
        n_text_ctx: fields[5],
        n_text_state: fields[6],
        n_text_head: fields[7],
        n_text_layer: fields[8],
        n_mels: fields[9],
        ftype: fields[10],
    };
    if let Some(problem) = header.implausibility() {
        return Err(invalid(format!("implausible header: {problem}")));
    }
    let filter_mels = read_i32(&mut reader, "mel filter shape")?;
    let filter_bins = read_i32(&mut reader, "mel filter shape")?;
    if filter_mels != header.n_mels || filter_bins != (N_FFT / 2 + 1) as i32 {
        return Err(invalid(format!(
            "mel filters are {filter_mels}×{filter_bins}, expected {}×{}",
            header.n_mels,
            N_FFT / 2 + 1
        )));
    }
    skip(&mut reader, filter_mels as u64 * filter_bins as u64 * 4)
        .map_err(|_| invalid("the file ends inside the mel filters".into()))?;
    let vocabulary = read_i32(&mut reader, "vocabulary size")?;
    if vocabulary < 0 || vocabulary > header.n_vocab {
        return Err(invalid(format!("vocabulary holds {vocabulary} tokens, n_vocab is {}", header.n_vocab)));
    }
    for index in 0..vocabulary {
        let length = read_i32(&mut reader, "vocabulary")? as u32;
        skip(&mut reader, u64::from(length))
            .map_err(|_| invalid(format!("the file ends inside vocabulary token {index}")))?;
    }
    Ok(header)
}

fn skip(reader: &mut impl Read, count: u64) -> std::io::Result<()> {
    let copied = std::io::copy(&mut reader.take(count), &mut std::io::sink())?;
    if copied == count { Ok(()) } else { Err(std::io::ErrorKind::UnexpectedEof.into()) }
}

/// GPT-2's byte-to-character table, reversed: maps each printable stand-in character of a
/// byte-level BPE token back to the byte it stands for.
fn unicode_to_byte() -> std::collections::HashMap<char, u8> {
    let printable = |byte: u32| {
        (u32::from('!')..=u32::from('~')).contains(&byte)
            || (u32::from('¡')..=u32::from('¬')).contains(&byte)
            || (u32::from('®')..=u32::from('ÿ')).contains(&byte)
    };
    let mut table = std::collections::HashMap::with_capacity(256);
    let mut shifted = 0u32;
    for byte in 0u32..256 {
        let stand_in = if printable(byte) {
            byte
        } else {
            shifted += 1;
            256 + shifted - 1
        };
        table.insert(char::from_u32(stand_in).expect("valid code point"), byte as u8);
    }
    table
}

/// The byte strings of the ordinary BPE tokens in `vocabulary.txt`: every line before the first
/// special token (`<|endoftext|>`); whisper.cpp adds the special tokens itself.
fn read_vocabulary(path: &Path) -> Result<Vec<Vec<u8>>, SpeechError> {
    let text = std::fs::read_to_string(path).map_err(|source| SpeechError::io(path, source))?;
    let table = unicode_to_byte();
    let mut tokens = Vec::new();
    for (line_number, token) in text.lines().enumerate() {
        if token.starts_with("<|") && token.ends_with("|>") {
            return Ok(tokens);
        }
        let bytes =
            token.chars().map(|character| table.get(&character).copied()).collect::<Option<Vec<u8>>>().ok_or_else(
                || SpeechError::InvalidCt2 {
                    path: path.to_path_buf(),
                    detail: format!("line {} ({token:?}) is not a byte-level BPE token", line_number + 1),
                },
            )?;
        tokens.push(bytes);
    }
    Err(SpeechError::InvalidCt2 { path: path.to_path_buf(), detail: "no <|endoftext|> token found".into() })
}

/// How a GGML tensor is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Storage {
    /// Matrix of a linear layer, or the token embedding: in the file's [`MatrixFormat`].
    Matrix,
    /// Kernel of a convolution: f16.
    Convolution,
    /// Bias, layer norm or positional embedding: f32, shape unchanged.
    Vector,
    /// Convolution bias: f32, shaped `(n, 1)`.
    ConvBias,
}

/// One tensor to write: its whisper.cpp name and where its values come from.
struct TensorPlan {
    name: String,
    source: String,
    /// Rows of a fused CTranslate2 projection (q, k, v stacked) that belong to this tensor.
    rows: Option<std::ops::Range<usize>>,
    storage: Storage,
}

impl TensorPlan {
    fn new(name: impl Into<String>, source: impl Into<String>, storage: Storage) -> Self {
        Self { name: name.into(), source: source.into(), rows: None, storage }
    }

    fn rows(mut self, rows: std::ops::Range<usize>) -> Self {
        self.rows = Some(rows);
        self
    }
}

/// Plans a linear layer `ggml` from CTranslate2 `ct2` (rows `rows`, or all), with or without bias.
fn linear(plan: &mut Vec<TensorPlan>, ggml: &str, ct2: &str, rows: Option<std::ops::Range<usize>>, with_bias: bool) {
    let mut weight = TensorPlan::new(format!("{ggml}.weight"), format!("{ct2}/weight"), Storage::Matrix);
    let mut bias = TensorPlan::new(format!("{ggml}.bias"), format!("{ct2}/bias"), Storage::Vector);
    if let Some(rows) = rows {
        weight = weight.rows(rows.clone());
        bias = bias.rows(rows);
    }
    plan.push(weight);
    if with_bias {
        plan.push(bias);
    }
}

fn layer_norm(plan: &mut Vec<TensorPlan>, ggml: &str, ct2: &str) {
    plan.push(TensorPlan::new(format!("{ggml}.weight"), format!("{ct2}/gamma"), Storage::Vector));
    plan.push(TensorPlan::new(format!("{ggml}.bias"), format!("{ct2}/beta"), Storage::Vector));
}

/// Plans query/key/value/out of an attention block; `sources` name the CTranslate2 projection and
/// row block (0, 1, 2) that q, k and v come from.
fn attention(plan: &mut Vec<TensorPlan>, ggml: &str, state: usize, sources: [(&str, usize); 3], out: &str) {
    for ((role, with_bias), (source, block)) in
        [("query", true), ("key", false), ("value", true)].into_iter().zip(sources)
    {
        let rows = block * state..(block + 1) * state;
        linear(plan, &format!("{ggml}.{role}"), source, Some(rows), with_bias);
    }
    linear(plan, &format!("{ggml}.out"), out, None, true);
}

/// Number of `prefix/layer_N/` blocks in the model.
fn count_layers(model: &Ct2Model, prefix: &str) -> usize {
    (0..).take_while(|index| model.has(&format!("{prefix}/layer_{index}/ffn/linear_0/weight"))).count()
}

/// The layer norm and fused q/k/v self-attention of one transformer block.
fn self_attention(plan: &mut Vec<TensorPlan>, ggml: &str, ct2: &str, state: usize) {
    let fused = format!("{ct2}/self_attention/linear_0");
    layer_norm(plan, &format!("{ggml}.attn_ln"), &format!("{ct2}/self_attention/layer_norm"));
    attention(
        plan,
        &format!("{ggml}.attn"),
        state,
        [(&fused, 0), (&fused, 1), (&fused, 2)],
        &format!("{ct2}/self_attention/linear_1"),
    );
}

fn tensor_plan(encoder_layers: usize, decoder_layers: usize, state: usize) -> Vec<TensorPlan> {
    let mut plan = Vec::new();
    for conv in ["conv1", "conv2"] {
        plan.push(TensorPlan::new(
            format!("encoder.{conv}.weight"),
            format!("encoder/{conv}/weight"),
            Storage::Convolution,
        ));
        plan.push(TensorPlan::new(format!("encoder.{conv}.bias"), format!("encoder/{conv}/bias"), Storage::ConvBias));
    }
    plan.push(TensorPlan::new("encoder.positional_embedding", "encoder/position_encodings/encodings", Storage::Vector));
    for layer in 0..encoder_layers {
        let ggml = format!("encoder.blocks.{layer}");
        let ct2 = format!("encoder/layer_{layer}");
        self_attention(&mut plan, &ggml, &ct2, state);
        feed_forward(&mut plan, &ggml, &ct2);
    }
    layer_norm(&mut plan, "encoder.ln_post", "encoder/layer_norm");

    plan.push(TensorPlan::new("decoder.token_embedding.weight", "decoder/embeddings/weight", Storage::Matrix));
    plan.push(TensorPlan::new("decoder.positional_embedding", "decoder/position_encodings/encodings", Storage::Vector));
    for layer in 0..decoder_layers {
        let ggml = format!("decoder.blocks.{layer}");
        let ct2 = format!("decoder/layer_{layer}");
        self_attention(&mut plan, &ggml, &ct2, state);
        let query = format!("{ct2}/attention/linear_0");
        let key_value = format!("{ct2}/attention/linear_1");
        layer_norm(&mut plan, &format!("{ggml}.cross_attn_ln"), &format!("{ct2}/attention/layer_norm"));
        attention(
            &mut plan,
            &format!("{ggml}.cross_attn"),
            state,
            [(&query, 0), (&key_value, 0), (&key_value, 1)],
            &format!("{ct2}/attention/linear_2"),
        );
        feed_forward(&mut plan, &ggml, &ct2);
    }
    layer_norm(&mut plan, "decoder.ln", "decoder/layer_norm");
    plan
}

fn feed_forward(plan: &mut Vec<TensorPlan>, ggml: &str, ct2: &str) {
    layer_norm(plan, &format!("{ggml}.mlp_ln"), &format!("{ct2}/ffn/layer_norm"));
    linear(plan, &format!("{ggml}.mlp.0"), &format!("{ct2}/ffn/linear_0"), None, true);
    linear(plan, &format!("{ggml}.mlp.2"), &format!("{ct2}/ffn/linear_1"), None, true);
}

/// The values of `variable` (rows `rows` of its first dimension, or all) in the requested type.
fn tensor_bytes(
    model: &Ct2Model,
    name: &str,
    variable: &Ct2Variable,
    rows: Option<&std::ops::Range<usize>>,
    as_f16: bool,
) -> Result<Vec<u8>, SpeechError> {
    let element_size = match variable.dtype {
        Ct2Dtype::F16 => 2,
        Ct2Dtype::F32 => 4,
        other => {
            return Err(SpeechError::InvalidCt2 {
                path: model.path().to_path_buf(),
                detail: format!("{name} is stored as {other:?}; only f16 and f32 models convert"),
            });
        }
    };
    let bytes = model.bytes(variable);
    let bytes = match rows {
        None => bytes,
        Some(rows) => {
            let row_bytes = variable.dims[1..].iter().product::<usize>() * element_size;
            let range = rows.start * row_bytes..rows.end * row_bytes;
            bytes.get(range).ok_or_else(|| SpeechError::InvalidCt2 {
                path: model.path().to_path_buf(),
                detail: format!("{name} has no rows {rows:?} (shape {:?})", variable.dims),
            })?
        }
    };
    let out = match (element_size, as_f16) {
        (2, true) | (4, false) => bytes.to_vec(),
        (2, false) => bytes
            .chunks_exact(2)
            .flat_map(|pair| f16::from_le_bytes([pair[0], pair[1]]).to_f32().to_le_bytes())
            .collect(),
        _ => bytes
            .chunks_exact(4)
            .flat_map(|quad| f16::from_f32(f32::from_le_bytes([quad[0], quad[1], quad[2], quad[3]])).to_le_bytes())
            .collect(),
    };
    Ok(out)
}

/// Little-endian f32 `values`, in rows of `row` values, as ggml `q8_0` blocks (ggml's reference
/// rounding: scale = max |x| / 127, each value rounded to the nearest multiple of it); `None` when
/// a row does not split into whole blocks, as ggml needs.
fn quantise_q8_0(values: &[u8], row: usize) -> Option<Vec<u8>> {
    let floats: Vec<f32> =
        values.chunks_exact(4).map(|quad| f32::from_le_bytes([quad[0], quad[1], quad[2], quad[3]])).collect();
    if floats.is_empty() || row == 0 || !row.is_multiple_of(Q8_0_BLOCK) || !floats.len().is_multiple_of(row) {
        return None;
    }
    let mut out = Vec::with_capacity(floats.len() / Q8_0_BLOCK * (2 + Q8_0_BLOCK));
    for block in floats.chunks_exact(Q8_0_BLOCK) {
        let largest = block.iter().fold(0.0f32, |largest, value| largest.max(value.abs()));
        let scale = largest / 127.0;
        let inverse = if scale > 0.0 { 1.0 / scale } else { 0.0 };
        out.extend_from_slice(&f16::from_f32(scale).to_le_bytes());
        out.extend(block.iter().map(|value| (value * inverse).round() as i8 as u8));
    }
    Some(out)
}

/// Ordinary (non-special) tokens whisper.cpp expects before the special ones for a model of
/// `n_vocab` tokens: it tells a multilingual model by `n_vocab >= 51865` and then numbers
/// end-of-text 50257 (50256 in the English-only models), the language tokens after
/// start-of-transcript, and the task and timestamp tokens after those. The vocabulary section
/// must hold exactly the ordinary tokens, or every special token id would be off by the
/// difference.
pub(crate) fn ordinary_tokens(n_vocab: i32) -> usize {
    if n_vocab >= 51865 { 50257 } else { 50256 }
}

/// The hyper-parameters of `model` as a GGML header for matrices in `format`, checked; `source`
/// names the model in errors.
fn header_of(model: &Ct2Model, format: MatrixFormat, source: &Path) -> Result<GgmlHeader, SpeechError> {
    let invalid = |detail: String| SpeechError::InvalidCt2 { path: source.to_path_buf(), detail };
    let as_i32 = |value: usize, what: &str| {
        i32::try_from(value).map_err(|_| invalid(format!("{what} {value} does not fit in int32")))
    };
    let embedding = model.variable("decoder/embeddings/weight")?;
    let audio_positions = model.variable("encoder/position_encodings/encodings")?;
    let text_positions = model.variable("decoder/position_encodings/encodings")?;
    let conv1 = model.variable("encoder/conv1/weight")?;
    if embedding.dims.len() != 2
        || audio_positions.dims.len() != 2
        || text_positions.dims.len() != 2
        || conv1.dims.len() != 3
    {
        return Err(invalid("embedding, positional or conv1 tensors have unexpected ranks".into()));
    }
    let header = GgmlHeader {
        n_vocab: as_i32(embedding.dims[0], "n_vocab")?,
        n_audio_ctx: as_i32(audio_positions.dims[0], "n_audio_ctx")?,
        n_audio_state: as_i32(audio_positions.dims[1], "n_audio_state")?,
        n_audio_head: model.scalar("encoder/num_heads")? as i32,
        n_audio_layer: as_i32(count_layers(model, "encoder"), "n_audio_layer")?,
        n_text_ctx: as_i32(text_positions.dims[0], "n_text_ctx")?,
        n_text_state: as_i32(text_positions.dims[1], "n_text_state")?,
        n_text_head: model.scalar("decoder/num_heads")? as i32,
        n_text_layer: as_i32(count_layers(model, "decoder"), "n_text_layer")?,
        n_mels: as_i32(conv1.dims[1], "n_mels")?,
        ftype: format.ftype(),
    };
    if let Some(problem) = header.implausibility() {
        return Err(invalid(format!("implausible hyper-parameters: {problem}")));
    }
    Ok(header)
}

/// Converts the CTranslate2 whisper model in `model_dir` (`model.bin` or its parts
/// `model.bin.part1`, `model.bin.part2`, …, and `vocabulary.txt`) into a GGML file at `output`
/// that whisper.cpp loads, its matrices stored as `format`; returns the header written.
pub fn convert_ct2_to_ggml(model_dir: &Path, output: &Path, format: MatrixFormat) -> Result<GgmlHeader, SpeechError> {
    convert_ct2_files_to_ggml(&Ct2Files::in_dir(model_dir)?, output, format)
}

/// Converts the CTranslate2 whisper model in `files` (its weights joined in order, so the parts
/// may lie in different directories) into a GGML file at `output`, as [`convert_ct2_to_ggml`].
/// English-only (n_vocab 51864) and multilingual (51865 and more) models convert alike; the
/// vocabulary must hold the number of ordinary tokens whisper.cpp expects for the model's n_vocab.
pub fn convert_ct2_files_to_ggml(
    files: &Ct2Files,
    output: &Path,
    format: MatrixFormat,
) -> Result<GgmlHeader, SpeechError> {
    let model = Ct2Model::read_joined(&files.weights)?;
    let vocabulary = read_vocabulary(&files.vocabulary)?;
    let header = header_of(&model, format, model.path())?;
    let expected = ordinary_tokens(header.n_vocab);
    if vocabulary.len() != expected {
        let kind = if header.n_vocab >= 51865 { "multilingual" } else { "English-only" };
        return Err(SpeechError::InvalidCt2 {
            path: files.vocabulary.clone(),
            detail: format!(
                "{} ordinary tokens before <|endoftext|>; whisper.cpp needs {expected} for an {kind} model \
                 (n_vocab {})",
                vocabulary.len(),
                header.n_vocab
            ),
        });
    }
    let file = std::fs::File::create(output).map_err(|source| SpeechError::io(output, source))?;
    let mut out = BufWriter::new(file);
    let io = |source| SpeechError::io(output, source);
    write_preamble(&mut out, &header, &vocabulary).map_err(io)?;
    write_tensors(&mut out, &model, &header, format, output)?;
    out.flush().map_err(io)?;
    Ok(header)
}

/// Magic, header, mel filter bank and vocabulary.
fn write_preamble(out: &mut impl Write, header: &GgmlHeader, vocabulary: &[Vec<u8>]) -> std::io::Result<()> {
    out.write_all(&GGML_MAGIC.to_le_bytes())?;
    for field in header.fields() {
        out.write_all(&field.to_le_bytes())?;
    }
    let n_mels = header.n_mels as usize;
    out.write_all(&(n_mels as i32).to_le_bytes())?;
    out.write_all(&((N_FFT / 2 + 1) as i32).to_le_bytes())?;
    for weight in slaney_mel_filters(SAMPLE_RATE, N_FFT, n_mels) {
        out.write_all(&weight.to_le_bytes())?;
    }
    out.write_all(&(vocabulary.len() as i32).to_le_bytes())?;
    for token in vocabulary {
        out.write_all(&(token.len() as u32).to_le_bytes())?;
        out.write_all(token)?;
    }
    Ok(())
}

/// Every tensor of whisper.cpp's layout, each with its dimensions, type and name.
fn write_tensors(
    out: &mut impl Write,
    model: &Ct2Model,
    header: &GgmlHeader,
    format: MatrixFormat,
    output: &Path,
) -> Result<(), SpeechError> {
    let io = |source| SpeechError::io(output, source);
    let invalid = |detail: String| SpeechError::InvalidCt2 { path: model.path().to_path_buf(), detail };
    let plan = tensor_plan(header.n_audio_layer as usize, header.n_text_layer as usize, header.n_audio_state as usize);
    for tensor in plan {
        let variable = model.variable(&tensor.source)?;
        let mut dims = variable.dims.clone();
        if let Some(rows) = &tensor.rows {
            dims[0] = rows.len();
        }
        if tensor.storage == Storage::ConvBias {
            dims.push(1);
        }
        let ggml_type = match tensor.storage {
            Storage::Matrix => format.ggml_type(),
            Storage::Convolution => GGML_TYPE_F16,
            Storage::Vector | Storage::ConvBias => GGML_TYPE_F32,
        };
        let as_f16 = ggml_type == GGML_TYPE_F16;
        let mut data = tensor_bytes(model, &tensor.source, variable, tensor.rows.as_ref(), as_f16)?;
        if ggml_type == GGML_TYPE_Q8_0 {
            let row = dims.last().copied().unwrap_or(0);
            data = quantise_q8_0(&data, row).ok_or_else(|| {
                invalid(format!("{}: rows of {:?} do not split into blocks of {Q8_0_BLOCK}", tensor.name, dims))
            })?;
        }
        out.write_all(&(dims.len() as i32).to_le_bytes()).map_err(io)?;
        out.write_all(&(tensor.name.len() as i32).to_le_bytes()).map_err(io)?;
        out.write_all(&ggml_type.to_le_bytes()).map_err(io)?;
        for &dim in dims.iter().rev() {
            let dim =
                i32::try_from(dim).map_err(|_| invalid(format!("{}: dimension {dim} is too large", tensor.name)))?;
            out.write_all(&dim.to_le_bytes()).map_err(io)?;
        }
        out.write_all(tensor.name.as_bytes()).map_err(io)?;
        out.write_all(&data).map_err(io)?;
    }
    Ok(())
}

#[cfg(test)]
mod quantisation_tests {
    use super::{Q8_0_BLOCK, quantise_q8_0};
    use half::f16;

    fn as_bytes(values: &[f32]) -> Vec<u8> {
        values.iter().flat_map(|value| value.to_le_bytes()).collect()
    }

    #[test]
    fn q8_0_blocks_hold_a_scale_and_32_rounded_values() {
        let values: Vec<f32> = (0..2 * Q8_0_BLOCK).map(|index| (index as f32 - 20.0) * 0.01).collect();
        let blocks = quantise_q8_0(&as_bytes(&values), 2 * Q8_0_BLOCK).unwrap();
        assert_eq!(blocks.len(), 2 * 34);
        for (block, originals) in blocks.chunks_exact(34).zip(values.chunks_exact(Q8_0_BLOCK)) {
            let scale = f16::from_le_bytes([block[0], block[1]]).to_f32();
            let largest = originals.iter().fold(0.0f32, |largest, value| largest.max(value.abs()));
            assert!((scale - largest / 127.0).abs() <= largest / 127.0 * 1e-3);
            for (&byte, &original) in block[2..].iter().zip(originals) {
                let restored = byte as i8 as f32 * scale;
                assert!((restored - original).abs() <= scale * 0.51, "{original} came back as {restored}");
            }
        }
        // The largest magnitude of a block maps to ±127.
        assert_eq!(blocks[34 + 2 + Q8_0_BLOCK - 1] as i8, 127);
    }

    #[test]
    fn zero_blocks_and_rows_that_split_a_block() {
        let zeros = quantise_q8_0(&as_bytes(&[0.0; Q8_0_BLOCK]), Q8_0_BLOCK).unwrap();
        assert!(zeros.iter().all(|&byte| byte == 0));
        assert!(quantise_q8_0(&as_bytes(&[1.0; Q8_0_BLOCK + 1]), Q8_0_BLOCK + 1).is_none());
        // Two rows of 48 make 96 values, three blocks' worth, but each row would split a block.
        assert!(quantise_q8_0(&as_bytes(&[1.0; 96]), 48).is_none());
        assert!(quantise_q8_0(&[], Q8_0_BLOCK).is_none());
    }
}
