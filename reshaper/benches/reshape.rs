//! Reshape latency on the demo scene with the committed release checkpoint, per stage
//! (text encoding, model decoding, the safety refinement, total), single-threaded inference, next to the model's FLOP
//! count. Every command is new to the encoder's cache (object labels are cached after the first
//! reshape, as in the console).
//!
//! `cargo bench -p reshaper --bench reshape` prints p50/p95 per stage, then criterion's own
//! measurement of the whole call.

use std::path::PathBuf;

use criterion::{Criterion, criterion_group};
use reshaper::Scene;
use reshaper::model::Reshaper;

/// Distinct commands: templates × intensities × targets.
fn commands() -> Vec<String> {
    let objects = ["glasses", "crystal glasses", "wine bottle", "bottle", "cellphone", "phone"];
    let intensities = ["", "a bit ", "a little ", "much ", "a lot "];
    let verbs = ["stay", "pass", "walk", "drive"];
    let mut out = Vec::new();
    for object in objects {
        for intensity in intensities {
            for verb in verbs {
                out.push(format!("{verb} {intensity}closer to the {object}"));
                out.push(format!("{verb} {intensity}further away from the {object}"));
            }
        }
    }
    out
}

fn percentile(values: &mut [f64], q: f64) -> f64 {
    values.sort_by(f64::total_cmp);
    values[((values.len() - 1) as f64 * q).round() as usize]
}

fn bench_reshape(c: &mut Criterion) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/reshaper");
    let reshaper = Reshaper::with_default_encoder(&dir).expect("the release checkpoint and MiniLM load");
    let scene = Scene::demo();
    let original = scene.trajectory().expect("the demo scene has waypoints").clone();
    let commands = commands();
    reshaper.reshape(&scene, &original, "warm up the label cache").expect("a reshape runs");
    let (mut encode, mut decode, mut refine, mut total) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for command in &commands {
        let output = reshaper.reshape(&scene, &original, command).expect("a reshape runs");
        encode.push(output.timing_ms.encode);
        decode.push(output.timing_ms.decode);
        refine.push(output.timing_ms.refine);
        total.push(output.timing_ms.total);
    }
    let flops = reshaper.checkpoint().info.model.flops_per_reshape();
    println!("reshape on the demo scene, {} distinct commands, single-threaded:", commands.len());
    let stages = [("encode", &mut encode), ("decode", &mut decode), ("refine", &mut refine), ("total", &mut total)];
    for (stage, values) in stages {
        println!("  {stage:>6}: p50 {:6.2} ms  p95 {:6.2} ms", percentile(values, 0.5), percentile(values, 0.95));
    }
    println!(
        "  model: {} parameters, {:.2} MFLOP per reshape ({:.2} GFLOP/s achieved in decode at p50)",
        reshaper.checkpoint().info.parameters,
        flops as f64 / 1e6,
        flops as f64 / 1e9 / (percentile(&mut decode, 0.5) / 1e3)
    );
    let mut index = 0;
    c.bench_function("reshape demo scene (new command each call)", |b| {
        b.iter(|| {
            index += 1;
            let command = format!("{} {}", commands[index % commands.len()], index);
            reshaper.reshape(&scene, &original, &command).expect("a reshape runs")
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = bench_reshape
}
fn main() {
    // SAFETY: the first statement of `main`, before any thread starts.
    unsafe { reshaper::threads::settle_candle_thread_count() };
    benches();
    Criterion::default().configure_from_args().final_summary();
}
