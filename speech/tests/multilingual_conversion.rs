//! CTranslate2 → GGML conversion of multilingual and split models, on small synthetic models the
//! test writes itself (one layer, 64-d, the real vocabulary sizes), so it runs without the store:
//! the joined parts, the header and vocabulary whisper.cpp needs to tell multilingual from
//! English-only, and whisper.cpp loading the result.

use std::path::{Path, PathBuf};

use half::f16;
use speech::{
    Ct2Files, MatrixFormat, SpeechError, Transcriber, TranscriberOptions, convert_ct2_files_to_ggml,
    convert_ct2_to_ggml, inspect_ggml,
};

const STATE: usize = 64;
const HEADS: i32 = 2;
const AUDIO_CTX: usize = 1500;
const TEXT_CTX: usize = 448;
const MELS: usize = 80;
/// Bytes before the vocabulary size in a GGML file: magic, 11 header fields, the filter shape
/// and the 80 × 201 filters.
const VOCABULARY_OFFSET: usize = 4 + 11 * 4 + 8 + MELS * 201 * 4;

/// A CTranslate2 `model.bin` (format 6, `WhisperSpec`) being written.
struct Ct2Writer {
    variables: Vec<(String, Vec<usize>, u8, Vec<u8>)>,
}

impl Ct2Writer {
    /// An f16 variable of shape `dims` with small values that depend on the name's length.
    fn f16(&mut self, name: &str, dims: &[usize]) {
        let count: usize = dims.iter().product();
        let step = 1e-3 * (name.len() % 7 + 1) as f32;
        let data =
            (0..count).flat_map(|index| f16::from_f32(((index % 17) as f32 - 8.0) * step).to_le_bytes()).collect();
        self.variables.push((name.to_string(), dims.to_vec(), 4, data));
    }

    fn layer_norm(&mut self, prefix: &str) {
        self.f16(&format!("{prefix}/gamma"), &[STATE]);
        self.f16(&format!("{prefix}/beta"), &[STATE]);
    }

    fn linear(&mut self, prefix: &str, rows: usize, columns: usize) {
        self.f16(&format!("{prefix}/weight"), &[rows, columns]);
        self.f16(&format!("{prefix}/bias"), &[rows]);
    }

    fn block(&mut self, prefix: &str, cross_attention: bool) {
        self.layer_norm(&format!("{prefix}/self_attention/layer_norm"));
        self.linear(&format!("{prefix}/self_attention/linear_0"), 3 * STATE, STATE);
        self.linear(&format!("{prefix}/self_attention/linear_1"), STATE, STATE);
        if cross_attention {
            self.layer_norm(&format!("{prefix}/attention/layer_norm"));
            self.linear(&format!("{prefix}/attention/linear_0"), STATE, STATE);
            self.linear(&format!("{prefix}/attention/linear_1"), 2 * STATE, STATE);
            self.linear(&format!("{prefix}/attention/linear_2"), STATE, STATE);
        }
        self.layer_norm(&format!("{prefix}/ffn/layer_norm"));
        self.linear(&format!("{prefix}/ffn/linear_0"), 4 * STATE, STATE);
        self.linear(&format!("{prefix}/ffn/linear_1"), STATE, 4 * STATE);
    }

    /// A one-layer whisper with `n_vocab` tokens.
    fn whisper(n_vocab: usize) -> Vec<u8> {
        let mut model = Ct2Writer { variables: Vec::new() };
        model.f16("encoder/conv1/weight", &[STATE, MELS, 3]);
        model.f16("encoder/conv1/bias", &[STATE]);
        model.f16("encoder/conv2/weight", &[STATE, STATE, 3]);
        model.f16("encoder/conv2/bias", &[STATE]);
        model.f16("encoder/position_encodings/encodings", &[AUDIO_CTX, STATE]);
        model.block("encoder/layer_0", false);
        model.layer_norm("encoder/layer_norm");
        model.f16("decoder/embeddings/weight", &[n_vocab, STATE]);
        model.f16("decoder/position_encodings/encodings", &[TEXT_CTX, STATE]);
        model.block("decoder/layer_0", true);
        model.layer_norm("decoder/layer_norm");
        for prefix in ["encoder", "decoder"] {
            model.variables.push((format!("{prefix}/num_heads"), Vec::new(), 3, HEADS.to_le_bytes().to_vec()));
        }
        model.bytes()
    }

    fn bytes(&self) -> Vec<u8> {
        let string = |out: &mut Vec<u8>, text: &str| {
            out.extend_from_slice(&(text.len() as u16 + 1).to_le_bytes());
            out.extend_from_slice(text.as_bytes());
            out.push(0);
        };
        let mut out = 6i32.to_le_bytes().to_vec();
        string(&mut out, "WhisperSpec");
        out.extend_from_slice(&3i32.to_le_bytes());
        out.extend_from_slice(&(self.variables.len() as i32).to_le_bytes());
        for (name, dims, dtype, data) in &self.variables {
            string(&mut out, name);
            out.push(dims.len() as u8);
            for &dim in dims {
                out.extend_from_slice(&(dim as u32).to_le_bytes());
            }
            out.push(*dtype);
            out.extend_from_slice(&(data.len() as u32).to_le_bytes());
            out.extend_from_slice(data);
        }
        out.extend_from_slice(&0i32.to_le_bytes());
        out
    }
}

/// A `vocabulary.txt` with `ordinary` byte-level tokens (the last one empty, as in the
/// multilingual vocabulary) and then the special tokens.
fn vocabulary(ordinary: usize) -> String {
    let mut lines: Vec<String> = (0..ordinary - 1).map(|index| format!("t{index}")).collect();
    lines.push(String::new());
    lines.extend(["<|endoftext|>", "<|startoftranscript|>", "<|en|>"].map(String::from));
    lines.join("\n") + "\n"
}

/// Writes `model` into `dir` as `model.bin`, or split at `split` into `model.bin.part1` and
/// `model.bin.part2`, with a vocabulary of `ordinary` tokens.
fn write_model(dir: &Path, model: &[u8], split: Option<usize>, ordinary: usize) {
    std::fs::create_dir_all(dir).unwrap();
    match split {
        None => std::fs::write(dir.join("model.bin"), model).unwrap(),
        Some(at) => {
            std::fs::write(dir.join("model.bin.part1"), &model[..at]).unwrap();
            std::fs::write(dir.join("model.bin.part2"), &model[at..]).unwrap();
        }
    }
    std::fs::write(dir.join("vocabulary.txt"), vocabulary(ordinary)).unwrap();
}

fn vocabulary_size_written(ggml: &Path) -> i32 {
    let bytes = std::fs::read(ggml).unwrap();
    i32::from_le_bytes(bytes[VOCABULARY_OFFSET..][..4].try_into().unwrap())
}

#[test]
fn a_multilingual_model_split_in_two_converts_like_the_whole_file_and_loads_as_multilingual() {
    let tmp = tempfile::tempdir().unwrap();
    let model = Ct2Writer::whisper(51865);
    // An odd split point inside a tensor's data, as a package splitting by size would cut.
    let split = model.len() / 2 + 3;
    let [whole, same_dir, first, second] = ["whole", "parts", "first", "second"].map(|name| tmp.path().join(name));
    write_model(&whole, &model, None, 50257);
    write_model(&same_dir, &model, Some(split), 50257);
    write_model(&first, &model, Some(split), 50257);
    std::fs::create_dir_all(&second).unwrap();
    std::fs::rename(first.join("model.bin.part2"), second.join("model.bin.part2")).unwrap();

    let outputs: Vec<PathBuf> =
        ["whole", "parts", "apart"].iter().map(|n| tmp.path().join(format!("{n}.ggml"))).collect();
    let header = convert_ct2_to_ggml(&whole, &outputs[0], MatrixFormat::Q8_0).unwrap();
    assert_eq!(convert_ct2_to_ggml(&same_dir, &outputs[1], MatrixFormat::Q8_0).unwrap(), header);
    let apart = Ct2Files {
        weights: vec![first.join("model.bin.part1"), second.join("model.bin.part2")],
        vocabulary: first.join("vocabulary.txt"),
    };
    assert_eq!(convert_ct2_files_to_ggml(&apart, &outputs[2], MatrixFormat::Q8_0).unwrap(), header);
    let converted: Vec<Vec<u8>> = outputs.iter().map(|path| std::fs::read(path).unwrap()).collect();
    assert!(converted[1] == converted[0] && converted[2] == converted[0], "joined parts convert differently");

    assert_eq!(
        (header.n_vocab, header.n_audio_ctx, header.n_audio_state, header.n_audio_head, header.n_audio_layer),
        (51865, AUDIO_CTX as i32, STATE as i32, HEADS, 1)
    );
    assert_eq!(
        (header.n_text_ctx, header.n_text_state, header.n_text_head, header.n_text_layer, header.n_mels, header.ftype),
        (TEXT_CTX as i32, STATE as i32, HEADS, 1, MELS as i32, 2007)
    );
    assert_eq!(inspect_ggml(&outputs[0]).unwrap(), header);
    // End-of-text is token 50257 in a multilingual model: 50257 ordinary tokens come before it.
    assert_eq!(vocabulary_size_written(&outputs[0]), 50257);
    let transcriber = Transcriber::load(&outputs[0], TranscriberOptions::default()).unwrap();
    assert!(transcriber.is_multilingual());
}

#[test]
fn an_english_only_model_keeps_50256_ordinary_tokens_and_loads_as_english_only() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("en");
    write_model(&dir, &Ct2Writer::whisper(51864), None, 50256);
    let output = tmp.path().join("en.ggml");
    assert_eq!(convert_ct2_to_ggml(&dir, &output, MatrixFormat::F16).unwrap().n_vocab, 51864);
    assert_eq!(vocabulary_size_written(&output), 50256);
    assert!(!Transcriber::load(&output, TranscriberOptions::default()).unwrap().is_multilingual());
}

#[test]
fn a_vocabulary_that_does_not_fit_the_model_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("mismatch");
    // The English-only vocabulary with a multilingual embedding: every special token would be
    // one id off in whisper.cpp.
    write_model(&dir, &Ct2Writer::whisper(51865), None, 50256);
    let output = tmp.path().join("mismatch.ggml");
    let error = convert_ct2_to_ggml(&dir, &output, MatrixFormat::Q8_0).unwrap_err();
    assert!(matches!(error, SpeechError::InvalidCt2 { .. }), "{error:?}");
    let message = error.to_string();
    assert!(message.contains("50256 ordinary tokens") && message.contains("needs 50257"), "{message}");
}

#[test]
fn a_missing_or_lone_part_is_reported() {
    let tmp = tempfile::tempdir().unwrap();
    let model = Ct2Writer::whisper(51865);
    let dir = tmp.path().join("split");
    write_model(&dir, &model, Some(model.len() / 2), 50257);
    std::fs::remove_file(dir.join("model.bin.part2")).unwrap();
    let output = tmp.path().join("out.ggml");
    let error = convert_ct2_to_ggml(&dir, &output, MatrixFormat::Q8_0).unwrap_err();
    assert!(error.to_string().contains("model.bin.part1 + model.bin.part2"), "{error}");
    let lone = Ct2Files { weights: vec![dir.join("model.bin.part1")], vocabulary: dir.join("vocabulary.txt") };
    let error = convert_ct2_files_to_ggml(&lone, &output, MatrixFormat::Q8_0).unwrap_err();
    assert!(error.to_string().contains("file ends at byte"), "{error}");
}
