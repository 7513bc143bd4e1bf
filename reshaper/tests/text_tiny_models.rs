//! Loading and running BERT, DistilBERT and CLIP text directories, on tiny randomly
//! initialised checkpoints (config.json + model.safetensors + tokenizer.json) written here.

use std::path::Path;

use candle_core::{DType, Device, IndexOp, Module, Tensor};
use candle_nn::{VarBuilder, VarMap};
use candle_transformers::models::clip::text_model::{Activation, ClipTextConfig, ClipTextTransformer};
use candle_transformers::models::{bert, distilbert};
use reshaper::text::{BertEncoder, ClipTextEncoder, TextEncoder, TextError};
use serde_json::{Value, json};

const WORDS: [&str; 8] = ["go", "to", "the", "left", "glass", "bottle", "phone", "away"];

fn write_json(path: &Path, value: &Value) {
    std::fs::write(path, serde_json::to_string_pretty(value).unwrap()).unwrap();
}

/// A WordPiece tokenizer: [PAD] 0, [UNK] 1, [CLS] 2, [SEP] 3, then [`WORDS`].
fn write_wordpiece_tokenizer(dir: &Path) {
    let mut vocab = serde_json::Map::new();
    for (id, token) in ["[PAD]", "[UNK]", "[CLS]", "[SEP]"].iter().chain(&WORDS).enumerate() {
        vocab.insert(token.to_string(), json!(id));
    }
    write_json(
        &dir.join("tokenizer.json"),
        &json!({
            "version": "1.0",
            "truncation": null,
            "padding": null,
            "added_tokens": [],
            "normalizer": {"type": "BertNormalizer", "clean_text": true,
                "handle_chinese_chars": true, "strip_accents": null, "lowercase": true},
            "pre_tokenizer": {"type": "BertPreTokenizer"},
            "post_processor": {"type": "BertProcessing", "sep": ["[SEP]", 3], "cls": ["[CLS]", 2]},
            "decoder": null,
            "model": {"type": "WordPiece", "unk_token": "[UNK]",
                "continuing_subword_prefix": "##", "max_input_chars_per_word": 100,
                "vocab": vocab}
        }),
    );
}

/// A word-level tokenizer in CLIP's style: <unk> 0, [`WORDS`], then <|startoftext|> and
/// <|endoftext|> as the two highest ids (as in OpenAI's vocabulary).
fn write_clip_tokenizer(dir: &Path) -> u32 {
    let mut vocab = serde_json::Map::new();
    vocab.insert("<unk>".to_string(), json!(0));
    for (index, word) in WORDS.iter().enumerate() {
        vocab.insert(word.to_string(), json!(index + 1));
    }
    let start = WORDS.len() as u32 + 1;
    let end = start + 1;
    vocab.insert("<|startoftext|>".to_string(), json!(start));
    vocab.insert("<|endoftext|>".to_string(), json!(end));
    let special = |token: &str| json!({"SpecialToken": {"id": token, "type_id": 0}});
    let sequence = |id: &str| json!({"Sequence": {"id": id, "type_id": 0}});
    write_json(
        &dir.join("tokenizer.json"),
        &json!({
            "version": "1.0",
            "truncation": null,
            "padding": null,
            "added_tokens": [],
            "normalizer": {"type": "Lowercase"},
            "pre_tokenizer": {"type": "WhitespaceSplit"},
            "post_processor": {
                "type": "TemplateProcessing",
                "single": [special("<|startoftext|>"), sequence("A"), special("<|endoftext|>")],
                "pair": [special("<|startoftext|>"), sequence("A"), sequence("B"),
                    special("<|endoftext|>")],
                "special_tokens": {
                    "<|startoftext|>": {"id": "<|startoftext|>", "ids": [start],
                        "tokens": ["<|startoftext|>"]},
                    "<|endoftext|>": {"id": "<|endoftext|>", "ids": [end],
                        "tokens": ["<|endoftext|>"]}
                }
            },
            "decoder": null,
            "model": {"type": "WordLevel", "unk_token": "<unk>", "vocab": vocab}
        }),
    );
    end + 1
}

fn tiny_bert_config() -> Value {
    json!({
        "architectures": ["BertModel"], "model_type": "bert",
        "vocab_size": 4 + WORDS.len(), "hidden_size": 16, "num_hidden_layers": 2,
        "num_attention_heads": 2, "intermediate_size": 32, "hidden_act": "gelu",
        "hidden_dropout_prob": 0.1, "max_position_embeddings": 10, "type_vocab_size": 2,
        "initializer_range": 0.02, "layer_norm_eps": 1e-12, "pad_token_id": 0
    })
}

/// Writes a tiny random BERT directory; returns its model for reference computations.
fn write_tiny_bert(dir: &Path) -> bert::BertModel {
    let config_json = tiny_bert_config();
    write_json(&dir.join("config.json"), &config_json);
    write_wordpiece_tokenizer(dir);
    let config: bert::Config = serde_json::from_value(config_json).unwrap();
    let varmap = VarMap::new();
    let model = bert::BertModel::load(VarBuilder::from_varmap(&varmap, DType::F32, &Device::Cpu), &config).unwrap();
    varmap.save(dir.join("model.safetensors")).unwrap();
    model
}

fn write_tiny_distilbert(dir: &Path) {
    let config_json = json!({
        "architectures": ["DistilBertModel"], "model_type": "distilbert",
        "vocab_size": 4 + WORDS.len(), "dim": 16, "n_layers": 2, "n_heads": 2,
        "hidden_dim": 32, "activation": "gelu", "max_position_embeddings": 10,
        "initializer_range": 0.02, "pad_token_id": 0
    });
    write_json(&dir.join("config.json"), &config_json);
    write_wordpiece_tokenizer(dir);
    let config: distilbert::Config = serde_json::from_value(config_json).unwrap();
    let varmap = VarMap::new();
    distilbert::DistilBertModel::load(VarBuilder::from_varmap(&varmap, DType::F32, &Device::Cpu), &config).unwrap();
    varmap.save(dir.join("model.safetensors")).unwrap();
}

/// Writes a tiny random CLIP directory (full-model config layout, text tower only in the
/// weights); returns the tower and projection for reference computations.
fn write_tiny_clip(dir: &Path) -> (ClipTextTransformer, candle_nn::Linear) {
    let vocab_size = write_clip_tokenizer(dir);
    write_json(
        &dir.join("config.json"),
        &json!({
            "model_type": "clip", "projection_dim": 8,
            "text_config": {"vocab_size": vocab_size, "hidden_size": 16,
                "intermediate_size": 32, "max_position_embeddings": 8,
                "num_hidden_layers": 2, "num_attention_heads": 2,
                "hidden_act": "quick_gelu", "pad_token_id": 0},
            "vision_config": {"hidden_size": 32}
        }),
    );
    let config = ClipTextConfig {
        vocab_size: vocab_size as usize,
        embed_dim: 16,
        activation: Activation::QuickGelu,
        intermediate_size: 32,
        max_position_embeddings: 8,
        pad_with: None,
        num_hidden_layers: 2,
        num_attention_heads: 2,
        projection_dim: 8,
    };
    let varmap = VarMap::new();
    let vb = VarBuilder::from_varmap(&varmap, DType::F32, &Device::Cpu);
    let tower = ClipTextTransformer::new(vb.pp("text_model"), &config).unwrap();
    let projection = candle_nn::linear_no_bias(16, 8, vb.pp("text_projection")).unwrap();
    varmap.save(dir.join("model.safetensors")).unwrap();
    (tower, projection)
}

fn unit(values: Vec<f32>) -> Vec<f32> {
    let norm = values.iter().map(|x| x * x).sum::<f32>().sqrt();
    values.into_iter().map(|x| x / norm).collect()
}

fn assert_close(got: &[f32], want: &[f32], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}");
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() < 1e-5, "{what}: {got:?} vs {want:?}");
    }
}

/// A text embedded alone and next to a longer one (so padded) gives the same row.
fn assert_padding_does_not_change_embeddings(encoder: &dyn TextEncoder) {
    let alone = encoder.embed(&["go left"]).unwrap();
    let padded = encoder.embed(&["go left", "go away to the left glass"]).unwrap();
    assert_close(padded.row(0), alone.row(0), "padded row");
    assert!(padded.row(0) != padded.row(1), "different texts, different embeddings");
}

#[test]
fn tiny_bert_matches_mean_pooled_model_output() {
    let dir = tempfile::tempdir().unwrap();
    let model = write_tiny_bert(dir.path());
    let encoder = BertEncoder::from_dir(dir.path()).unwrap();
    assert_eq!(encoder.dim(), 16);
    assert_eq!(encoder.max_tokens(), 10, "capped by max_position_embeddings");
    assert!(encoder.identity().starts_with("bert:"));

    // [CLS] go to the glass [SEP]
    let ids = Tensor::new(&[[2u32, 4, 5, 6, 8, 3]], &Device::Cpu).unwrap();
    let hidden = model.forward(&ids, &ids.zeros_like().unwrap(), None).unwrap();
    let expected = unit(hidden.mean(1).unwrap().i(0).unwrap().to_vec1().unwrap());
    let embeddings = encoder.embed(&["Go to the GLASS"]).unwrap();
    assert_close(embeddings.row(0), &expected, "mean-pooled BERT output");
}

#[test]
fn tiny_bert_padding_is_masked_out() {
    let dir = tempfile::tempdir().unwrap();
    write_tiny_bert(dir.path());
    assert_padding_does_not_change_embeddings(&BertEncoder::from_dir(dir.path()).unwrap());
}

#[test]
fn tiny_bert_reports_truncation_and_unknown_words() {
    let dir = tempfile::tempdir().unwrap();
    write_tiny_bert(dir.path());
    let encoder = BertEncoder::from_dir(dir.path()).unwrap();
    let embeddings = encoder.embed(&["go to the left glass go to the left glass", "go to the teapot"]).unwrap();
    assert!(embeddings.truncated(0), "12 tokens > 10");
    assert!(!embeddings.truncated(1));
    assert_eq!(embeddings.unknown_tokens(1), 1, "teapot is not in the vocabulary");
}

#[test]
fn tiny_bert_honours_cls_pooling_config() {
    let dir = tempfile::tempdir().unwrap();
    let model = write_tiny_bert(dir.path());
    std::fs::create_dir(dir.path().join("1_Pooling")).unwrap();
    write_json(
        &dir.path().join("1_Pooling/config.json"),
        &json!({"word_embedding_dimension": 16, "pooling_mode_cls_token": true,
            "pooling_mode_mean_tokens": false}),
    );
    let encoder = BertEncoder::from_dir(dir.path()).unwrap();
    let ids = Tensor::new(&[[2u32, 4, 7, 3]], &Device::Cpu).unwrap();
    let hidden = model.forward(&ids, &ids.zeros_like().unwrap(), None).unwrap();
    let expected = unit(hidden.i((0, 0)).unwrap().to_vec1().unwrap());
    assert_close(encoder.embed(&["go left"]).unwrap().row(0), &expected, "[CLS] vector");
}

#[test]
fn pooling_config_with_two_modes_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    write_tiny_bert(dir.path());
    std::fs::create_dir(dir.path().join("1_Pooling")).unwrap();
    write_json(
        &dir.path().join("1_Pooling/config.json"),
        &json!({"pooling_mode_cls_token": true, "pooling_mode_mean_tokens": true}),
    );
    let error = BertEncoder::from_dir(dir.path()).err().unwrap();
    assert!(matches!(error, TextError::UnsupportedPooling { modes: 2, .. }), "{error}");
}

#[test]
fn tiny_distilbert_loads_and_masks_padding() {
    let dir = tempfile::tempdir().unwrap();
    write_tiny_distilbert(dir.path());
    let encoder = BertEncoder::from_dir(dir.path()).unwrap();
    assert_eq!(encoder.dim(), 16);
    assert!(encoder.identity().starts_with("distilbert:"));
    assert_padding_does_not_change_embeddings(&encoder);
}

#[test]
fn unsupported_model_type_is_named_in_the_error() {
    let dir = tempfile::tempdir().unwrap();
    write_tiny_bert(dir.path());
    let mut config = tiny_bert_config();
    config["model_type"] = json!("roberta");
    write_json(&dir.path().join("config.json"), &config);
    let error = BertEncoder::from_dir(dir.path()).err().unwrap();
    assert!(matches!(&error, TextError::UnsupportedModel { model_type, .. } if model_type == "roberta"));
    assert!(error.to_string().contains("roberta"));
}

#[test]
fn weights_that_do_not_match_the_config_are_an_error() {
    let dir = tempfile::tempdir().unwrap();
    write_tiny_bert(dir.path());
    let mut config = tiny_bert_config();
    config["hidden_size"] = json!(32);
    write_json(&dir.path().join("config.json"), &config);
    let error = BertEncoder::from_dir(dir.path()).err().unwrap();
    assert!(matches!(error, TextError::Model { .. }), "{error}");
    assert!(error.to_string().contains("model.safetensors"));
}

#[test]
fn tiny_clip_matches_projected_end_of_text_state() {
    let dir = tempfile::tempdir().unwrap();
    let (tower, projection) = write_tiny_clip(dir.path());
    let encoder = ClipTextEncoder::from_dir(dir.path()).unwrap();
    assert_eq!(encoder.dim(), 8);
    assert_eq!(encoder.max_tokens(), 8);

    // <|startoftext|> go to the phone <|endoftext|>; candle's own pooling picks the highest id.
    let ids = Tensor::new(&[[9u32, 1, 2, 3, 7, 10]], &Device::Cpu).unwrap();
    let pooled = tower.forward(&ids).unwrap();
    let expected = unit(projection.forward(&pooled).unwrap().i(0).unwrap().to_vec1().unwrap());
    assert_close(encoder.embed(&["go to the phone"]).unwrap().row(0), &expected, "CLIP text");
}

#[test]
fn tiny_clip_padding_does_not_change_embeddings() {
    let dir = tempfile::tempdir().unwrap();
    write_tiny_clip(dir.path());
    assert_padding_does_not_change_embeddings(&ClipTextEncoder::from_dir(dir.path()).unwrap());
}

#[test]
fn tiny_clip_cuts_text_at_its_context_length() {
    let dir = tempfile::tempdir().unwrap();
    write_tiny_clip(dir.path());
    let encoder = ClipTextEncoder::from_dir(dir.path()).unwrap();
    let embeddings = encoder.embed(&["go to the left go to the left glass", "go"]).unwrap();
    assert!(embeddings.truncated(0), "11 tokens > 8");
    assert!(!embeddings.truncated(1));
    let norm: f32 = embeddings.row(0).iter().map(|x| x * x).sum::<f32>().sqrt();
    assert!((norm - 1.0).abs() < 1e-5);
}

#[test]
fn clip_config_with_another_activation_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    write_tiny_clip(dir.path());
    let path = dir.path().join("config.json");
    let mut config: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    config["text_config"]["hidden_act"] = json!("gelu");
    write_json(&path, &config);
    let error = ClipTextEncoder::from_dir(dir.path()).err().unwrap();
    assert!(error.to_string().contains("gelu"), "{error}");
}
