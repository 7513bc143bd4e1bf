//! How often the text features' argmax similarity picks the command's target object, on the
//! distance commands of a generated dataset's test and novel splits:
//! `cargo run --release -p reshaper --example target_accuracy -- DATASET_DIR`.

use std::sync::Arc;

use reshaper::data::{Dataset, Split};
use reshaper::text::{BertEncoder, TargetCase, TextFeatureConfig, TextFeaturizer, target_accuracy};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).ok_or("usage: target_accuracy DATASET_DIR")?;
    let dataset = Dataset::load(&dir)?;
    let store = model_store::ModelStore::open_default()?;
    let encoder = Arc::new(BertEncoder::all_minilm_l6_v2(&store)?);
    let featurizer = TextFeaturizer::new(encoder, TextFeatureConfig::default());
    for split in [Split::Test, Split::Novel] {
        let records = &dataset.split(split).records;
        let labels: Vec<Vec<&str>> = records.iter().map(|r| r.labels.iter().map(String::as_str).collect()).collect();
        let cases = records.iter().zip(&labels).filter_map(|(record, labels)| {
            record.target.map(|target| TargetCase { command: &record.text, labels, target })
        });
        let accuracy = target_accuracy(&featurizer, cases)?;
        println!(
            "{split:?}: {} of {} distance commands ({:.2} %)",
            accuracy.correct,
            accuracy.total,
            100.0 * accuracy.fraction()
        );
    }
    Ok(())
}
