//! Text encoder speed: one command, a batch of object labels, a command in a scene whose labels
//! are cached, and model load time. The model comes from `SAYSHAPE_MINILM_DIR` when set, else
//! from the model store. `minilm/one_command` runs on the encoder's default single thread,
//! `minilm/one_command_two_threads` on two; `minilm/one_command_candle_bert_model` is the
//! baseline, the same command through candle-transformers' `BertModel` (what the encoder ran
//! before its own forward pass), tokenized and pooled the same way. The median of each is in
//! `target/criterion/<name>/new/estimates.json`.

use std::hint::black_box;
use std::path::PathBuf;
use std::sync::Arc;

use criterion::{Criterion, criterion_group};

#[path = "../tests/text_support/candle_bert.rs"]
mod candle_bert;
use candle_bert::CandleBert;
use reshaper::text::{BertEncoder, TextEncoder, TextFeatureConfig, TextFeaturizer};

const COMMAND: &str = "stay a bit further away from the crystal glasses";
const LABELS: [&str; 8] =
    ["crystal glasses", "wine bottle", "cellphone", "laptop", "teapot", "tiger shark", "umbrella", "computer keyboard"];

fn minilm_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("SAYSHAPE_MINILM_DIR") {
        return PathBuf::from(dir);
    }
    model_store::ModelStore::open_default()
        .and_then(|store| store.ensure(&model_store::MINILM_L6_V2))
        .expect("the model store provides all-MiniLM-L6-v2")
}

fn text_benches(criterion: &mut Criterion) {
    let dir = minilm_dir();
    let encoder = Arc::new(BertEncoder::from_dir(&dir).expect("MiniLM loads"));

    criterion
        .bench_function("minilm/one_command", |bench| bench.iter(|| encoder.embed(black_box(&[COMMAND])).unwrap()));
    let two_threads = BertEncoder::from_dir(&dir).and_then(|encoder| encoder.with_threads(2)).expect("MiniLM loads");
    criterion.bench_function("minilm/one_command_two_threads", |bench| {
        bench.iter(|| two_threads.embed(black_box(&[COMMAND])).unwrap())
    });
    let baseline = CandleBert::load(&dir);
    criterion.bench_function("minilm/one_command_candle_bert_model", |bench| {
        bench.iter(|| baseline.embed(black_box(COMMAND)))
    });
    criterion.bench_function("minilm/eight_labels", |bench| bench.iter(|| encoder.embed(black_box(&LABELS)).unwrap()));

    let featurizer = TextFeaturizer::new(encoder.clone(), TextFeatureConfig::default());
    featurizer.features(COMMAND, &LABELS).unwrap();
    let mut variant = 0u64;
    criterion.bench_function("minilm/features_new_command_cached_labels", |bench| {
        bench.iter(|| {
            variant += 1;
            let command = format!("{COMMAND} {variant}");
            featurizer.features(black_box(&command), &LABELS).unwrap()
        })
    });

    let mut group = criterion.benchmark_group("minilm/load");
    group.sample_size(10);
    group.bench_function("from_dir", |bench| bench.iter(|| BertEncoder::from_dir(black_box(&dir)).unwrap()));
    group.finish();
}

criterion_group!(benches, text_benches);
fn main() {
    // SAFETY: the first statement of `main`, before any thread starts.
    unsafe { reshaper::threads::settle_candle_thread_count() };
    benches();
    Criterion::default().configure_from_args().final_summary();
}
