//! Temporary measurement harness (deleted before hand-off).

use std::time::Instant;

use candle_core::{Device, Tensor};
use candle_nn::VarMap;
use reshaper::data::{Dataset, GeneratorConfig};
use reshaper::model::*;

#[test]
#[ignore]
fn probe_generate() {
    let samples: usize = std::env::var("PROBE_SAMPLES").ok().and_then(|s| s.parse().ok()).unwrap_or(30000);
    let out = std::env::var("PROBE_OUT").unwrap_or("/tmp/sayshape-data".into());
    let t = Instant::now();
    let (dataset, times) = Dataset::generate(GeneratorConfig { samples, seed: 1, ..GeneratorConfig::default() }, &|_| {}).unwrap();
    dataset.write(&out).unwrap();
    eprintln!("generated {samples} in {:.1} s: {times:?}", t.elapsed().as_secs_f64());
}

#[test]
#[ignore]
fn probe_speed() {
    let device = Device::Cpu;
    for (d, ff, heads, n, ln) in [(256, 512, 8, 10, false), (128, 256, 4, 10, false), (128, 256, 4, 20, false), (256, 512, 8, 20, false), (256, 512, 8, 10, true)] {
        let config = ModelConfig {
            waypoints: n,
            max_objects: 6,
            embedding_dim: 384,
            architecture: Architecture::Transformer(TransformerConfig { d_model: d, ff_dim: ff, heads, layer_norm: ln, ..TransformerConfig::paper() }),
        };
        let varmap = VarMap::new();
        let model = ReshapeModel::new(&config, seeded_var_builder(&varmap, 0, &device)).unwrap();
        let b = 64;
        let input = ModelInput {
            original: Tensor::rand(-0.5f32, 0.5, (b, n, 2), &device).unwrap(),
            objects: Tensor::rand(-0.4f32, 0.4, (b, 6, 3), &device).unwrap(),
            object_mask: Tensor::ones((b, 6), candle_core::DType::F32, &device).unwrap(),
            text: Tensor::randn(0f32, 0.05, (b, 390), &device).unwrap(),
        };
        let target = input.original.clone();
        let mut opt = candle_nn::AdamW::new_lr(varmap.all_vars(), 1e-4).unwrap();
        use candle_nn::Optimizer;
        let mut times = Vec::new();
        for i in 0..7 {
            let t = Instant::now();
            let p = model.teacher_forced(&input, &target).unwrap();
            let loss = candle_nn::loss::huber(&p, &target, 0.02).unwrap();
            opt.backward_step(&loss).unwrap();
            if i >= 2 {
                times.push(t.elapsed().as_secs_f64());
            }
        }
        times.sort_by(f64::total_cmp);
        let t = Instant::now();
        let one = ModelInput {
            original: input.original.narrow(0, 0, 1).unwrap(),
            objects: input.objects.narrow(0, 0, 1).unwrap(),
            object_mask: input.object_mask.narrow(0, 0, 1).unwrap(),
            text: input.text.narrow(0, 0, 1).unwrap(),
        };
        for _ in 0..5 {
            model.generate(&one).unwrap();
        }
        eprintln!(
            "d {d} ff {ff} n {n} ln {ln}: params {} step {:.3} s, generate(1) {:.1} ms, {:.2} MFLOP",
            parameter_count(&varmap),
            times[2],
            t.elapsed().as_secs_f64() * 200.0,
            config.flops_per_reshape() as f64 / 1e6
        );
    }
}
