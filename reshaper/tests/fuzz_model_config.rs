//! Fuzz harness of a checkpoint's `config.json` reader (`read_info`) and of the configuration's
//! checks (`ModelConfig::validate`) and sizes: mutations of the committed release and FCN
//! configurations and configurations with random sizes. `cargo xtask fuzz` runs it longer.

use std::path::Path;
use std::time::Duration;

use fuzz_support::{Fuzz, Rng, read_corpus};
use reshaper::model::{
    Architecture, CONFIG_FILE, MAX_CONFIG_BYTES, MAX_CONFIG_COUNT, MAX_CONFIG_LAYERS, MAX_CONFIG_WIDTH, ModelConfig,
    read_info,
};
use serde_json::{Value, json};

fn corpus() -> Vec<Vec<u8>> {
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    read_corpus([models.join("reshaper").join(CONFIG_FILE), models.join("fcn").join(CONFIG_FILE)])
}

/// A size: mostly a plausible one, sometimes zero, a limit's neighbour or far too large.
fn size(rng: &mut Rng) -> Value {
    let sizes = [0, 1, 2, 3, 8, 64, 384, 1_024, 1_025, 16_384, 16_385, 1 << 32, u64::MAX];
    match rng.below(10) {
        0 => json!(-1),
        1 => json!(2.5),
        2..=5 => json!(rng.pick(&sizes)),
        _ => json!(1 + rng.below(512)),
    }
}

/// The release configuration with random sizes in its model section.
fn generated_config(rng: &mut Rng, release: &Value) -> Vec<u8> {
    let mut config = release.clone();
    let model = &mut config["model"];
    for field in ["waypoints", "max_objects", "embedding_dim"] {
        model[field] = size(rng);
    }
    model["architecture"] = if rng.one_in(2) {
        let hidden: Vec<Value> = (0..rng.below(8)).map(|_| size(rng)).collect();
        json!({ "kind": "fcn", "hidden": hidden })
    } else {
        let mut transformer = release["model"]["architecture"].clone();
        for field in ["d_model", "ff_dim", "heads", "encoder_layers", "decoder_layers", "text_tokens"] {
            transformer[field] = size(rng);
        }
        transformer
    };
    serde_json::to_vec_pretty(&config).unwrap()
}

/// Reads `input` as a checkpoint's configuration; for one that validates, its sizes are within
/// the limits and its FLOP count is computed without overflow.
fn check(input: &[u8], dir: &Path) -> bool {
    std::fs::write(dir.join(CONFIG_FILE), input).unwrap();
    let Ok(info) = read_info(dir) else { return false };
    if info.model.validate().is_ok() {
        assert_bounded(&info.model);
        assert!(info.model.flops_per_reshape() > 0);
    }
    true
}

fn assert_bounded(config: &ModelConfig) {
    assert!(config.waypoints <= MAX_CONFIG_COUNT && config.max_objects <= MAX_CONFIG_COUNT);
    assert!(config.text_dim() <= MAX_CONFIG_WIDTH + MAX_CONFIG_COUNT);
    match &config.architecture {
        Architecture::Transformer(t) => {
            assert!(t.d_model <= MAX_CONFIG_WIDTH && t.ff_dim <= MAX_CONFIG_WIDTH && t.d_model % t.heads == 0);
            assert!(t.encoder_layers <= MAX_CONFIG_LAYERS && t.decoder_layers <= MAX_CONFIG_LAYERS);
        }
        Architecture::Fcn(f) => assert!(f.hidden.len() <= MAX_CONFIG_LAYERS && f.hidden.iter().all(|&w| w > 0)),
    }
}

#[test]
fn fuzz_model_config_reader_never_panics_and_validates_only_bounded_sizes() {
    let dir = tempfile::tempdir().unwrap();
    let corpus = corpus();
    let release: Value = serde_json::from_slice(&corpus[0]).unwrap();
    let report = Fuzz::new("model-config", corpus)
        .generator(|rng| generated_config(rng, &release))
        .max_len(MAX_CONFIG_BYTES as usize + 4096)
        .case_limit(Duration::from_secs(1))
        .cases(8_000)
        .run(|input| check(input, dir.path()));
    assert!(report.accepted > 0, "no case was accepted: {report}");
}
