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

struct Print;
impl TrainObserver for Print {
    fn on_step(&mut self, r: &StepReport) {
        if r.step % 20 == 0 {
            eprintln!("step {} loss {:.3e} mse {:.3e} lr {:.1e}", r.step, r.loss, r.mse, r.learning_rate);
        }
    }
    fn on_validation(&mut self, p: &HistoryPoint, improved: bool) {
        eprintln!("VAL {p:?} {improved}");
    }
}

fn env(name: &str, default: f64) -> f64 {
    std::env::var(name).ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

#[test]
#[ignore]
fn probe_train() {
    use reshaper::data::Split;
    use std::sync::Arc;
    let data = std::path::PathBuf::from("/tmp/sayshape-data");
    let dataset = Dataset::load(&data).unwrap();
    let store = model_store::ModelStore::open_default().unwrap();
    let encoder: Arc<dyn reshaper::text::TextEncoder> = Arc::new(reshaper::text::BertEncoder::all_minilm_l6_v2(&store).unwrap());
    let fcn = env("FCN", 0.0) > 0.0;
    let d = env("D", 128.0) as usize;
    let architecture = if fcn {
        Architecture::Fcn(FcnConfig::paper())
    } else {
        Architecture::Transformer(TransformerConfig {
            d_model: d,
            ff_dim: 2 * d,
            heads: env("HEADS", 4.0) as usize,
            encoder_layers: 2,
            decoder_layers: env("DEC", 4.0) as usize,
            layer_norm: env("LN", 0.0) > 0.0,
            text_tokens: 1,
            similarity_temperature: 0.05,
            text_context: false,
        })
    };
    let config = ModelConfig { waypoints: env("N", 10.0) as usize, max_objects: 6, embedding_dim: 384, architecture };
    let t = Instant::now();
    let train = load_split(&dataset, &data, Split::Train, encoder.clone(), &config).unwrap();
    let validation = load_split(&dataset, &data, Split::Validation, encoder.clone(), &config).unwrap();
    eprintln!("features in {:.1} s; naive val mse {:.3e}", t.elapsed().as_secs_f64(), {
        let a = &validation.original; let b = &validation.reshaped;
        a.iter().zip(b).map(|(x, y)| ((x - y) as f64).powi(2)).sum::<f64>() / a.len() as f64
    });
    let train_config = TrainConfig {
        seed: 0,
        batch_size: 64,
        learning_rate: env("LR", 5e-4),
        warmup_steps: 100,
        steps: env("STEPS", 400.0) as usize,
        finetune_steps: env("FT", 100.0) as usize,
        finetune_learning_rate: env("LR", 5e-4) / 3.0,
        weight_decay: 0.01,
        huber_delta: 0.02,
        distance_weight: env("DW", 5.0),
        decoder_input_noise: 0.0,
        gradient_clip: 1.0,
        eval_every: env("EVAL", 100.0) as usize,
        patience: 0,
        validation_generation_samples: 256,
        augmentation: Augmentation::standard(),
    };
    let source = DataSource { path: data.display().to_string(), seed: 1, generator_version: dataset.manifest.generator_version.clone(), text_encoder: encoder.identity().into() };
    let out = std::env::var("PROBE_OUT").unwrap_or("/tmp/run-probe".into());
    let trainer = Trainer::new(config, train_config, source, &out).unwrap();
    let summary = trainer.run(&train, &validation, false, &mut Print).unwrap();
    eprintln!("done: best {:.3e} at {} params {} in {:.0} s", summary.best_generation_mse, summary.best_step, summary.parameters, t.elapsed().as_secs_f64());
}

#[test]
#[ignore]
fn probe_demo() {
    let dir = std::path::PathBuf::from(std::env::var("CKPT").unwrap());
    let r = Reshaper::with_default_encoder(&dir).unwrap();
    let scene = reshaper::Scene::demo();
    let original = if std::env::var("ASTAR").is_ok() { reshaper::data::plan_route(&scene).unwrap() } else { scene.trajectory().unwrap().clone() };
    let glasses = scene.object("crystal glasses").unwrap().clone();
    let clear = |t: &reshaper::Trajectory| t.resample(400).waypoints().iter().map(|p| glasses.clearance(p)).fold(f64::INFINITY, f64::min);
    eprintln!("original clearance {:.4}", clear(&original));
    for cmd in ["stay further away from the glasses", "get closer to the glasses", "stay much further away from the glasses", "go to the left", "go to the right", "stay away from the wine bottle", "move closer to the phone"] {
        let out = r.reshape(&scene, &original, cmd).unwrap();
        eprintln!("{cmd:45} target {:16} {:.2} clearance {:.4} goal corr {:.4} timing {:?}", out.target.label, out.target.similarity, clear(&out.reshaped), out.goal_correction_m, out.timing_ms);
    }
    let far = r.reshape(&scene, &original, "stay much further away from the glasses").unwrap().reshaped;
    let out = r.reshape(&scene, &far, "get closer to the glasses").unwrap();
    eprintln!("far {:.4} -> closer {:.4}", clear(&far), clear(&out.reshaped));
}
