//! The reshaping networks: gradients reach every parameter, KV-cached decoding equals full
//! re-decoding, and a tiny model trained on generated data gets better.

use std::sync::Arc;

use candle_core::{DType, Device, Tensor};
use candle_nn::VarMap;
use reshaper::data::{Dataset, GeneratorConfig, Split};
use reshaper::model::{
    Architecture, Augmentation, DataSource, FcnConfig, HistoryPoint, ModelConfig, ModelInput, ModelSamples,
    ReshapeModel, StepReport, TrainConfig, TrainObserver, Trainer, TransformerConfig, precompute_text_features,
    seeded_var_builder,
};
use reshaper::text::{BertEncoder, TextEncoder};

const WAYPOINTS: usize = 8;
const OBJECTS: usize = 4;
const EMBEDDING: usize = 16;

fn tiny_transformer(layer_norm: bool) -> ModelConfig {
    ModelConfig {
        waypoints: WAYPOINTS,
        max_objects: OBJECTS,
        embedding_dim: EMBEDDING,
        architecture: Architecture::Transformer(TransformerConfig {
            d_model: 32,
            ff_dim: 64,
            heads: 4,
            encoder_layers: 2,
            decoder_layers: 2,
            layer_norm,
            text_tokens: 2,
            similarity_temperature: 0.05,
            text_context: true,
            motion: false,
        }),
    }
}

/// The tiny transformer reading and writing heights and speeds.
fn tiny_motion() -> ModelConfig {
    let mut config = tiny_transformer(false);
    if let Architecture::Transformer(t) = &mut config.architecture {
        t.motion = true;
    }
    config
}

fn tiny_fcn() -> ModelConfig {
    ModelConfig { architecture: Architecture::Fcn(FcnConfig { hidden: vec![64, 32] }), ..tiny_transformer(false) }
}

/// A random batch of the documented shapes, with one padded object slot per sample.
fn random_input(batch: usize, device: &Device) -> (ModelInput, Tensor) {
    random_input_for(&tiny_transformer(false), batch, device)
}

/// A random batch of `config`'s channels and object features.
fn random_input_for(config: &ModelConfig, batch: usize, device: &Device) -> (ModelInput, Tensor) {
    let channels = config.channels();
    let original = (Tensor::rand(-0.5f32, 0.5, (batch, WAYPOINTS, channels), device).unwrap()).clone();
    let target = (&original + Tensor::randn(0f32, 0.05, (batch, WAYPOINTS, channels), device).unwrap()).unwrap();
    let mask: Vec<f32> =
        (0..batch).flat_map(|_| (0..OBJECTS).map(|i| if i + 1 < OBJECTS { 1.0 } else { 0.0 })).collect();
    let input = ModelInput {
        original,
        objects: Tensor::rand(-0.4f32, 0.4, (batch, OBJECTS, config.object_features()), device).unwrap(),
        object_mask: Tensor::from_vec(mask, (batch, OBJECTS), device).unwrap(),
        text: Tensor::randn(0f32, 0.3, (batch, EMBEDDING + OBJECTS), device).unwrap(),
    };
    (input, target)
}

fn assert_every_parameter_gets_a_gradient(config: &ModelConfig) {
    let device = Device::Cpu;
    let varmap = VarMap::new();
    let model = ReshapeModel::new(config, seeded_var_builder(&varmap, 7, &device)).unwrap();
    let (input, target) = random_input_for(config, 4, &device);
    let predicted = model.teacher_forced(&input, &target).unwrap();
    let loss = candle_nn::loss::huber(&predicted, &target, 0.05).unwrap();
    let grads = loss.backward().unwrap();
    let data = varmap.data().lock().unwrap();
    let mut missing: Vec<&str> = data
        .iter()
        .filter(|(_, var)| {
            grads.get(var).is_none_or(|g| g.abs().unwrap().sum_all().unwrap().to_scalar::<f32>().unwrap() == 0.0)
        })
        .map(|(name, _)| name.as_str())
        .collect();
    missing.sort_unstable();
    assert!(missing.is_empty(), "parameters without gradient: {missing:?}");
    assert!(data.len() >= 6, "only {} parameter tensors", data.len());
}

#[test]
fn every_transformer_parameter_gets_a_gradient_without_layer_norm() {
    assert_every_parameter_gets_a_gradient(&tiny_transformer(false));
}

#[test]
fn every_transformer_parameter_gets_a_gradient_with_layer_norm() {
    assert_every_parameter_gets_a_gradient(&tiny_transformer(true));
}

#[test]
fn every_fcn_parameter_gets_a_gradient() {
    assert_every_parameter_gets_a_gradient(&tiny_fcn());
}

#[test]
fn every_motion_transformer_parameter_gets_a_gradient() {
    assert_every_parameter_gets_a_gradient(&tiny_motion());
}

#[test]
fn a_motion_model_started_from_planar_weights_predicts_the_planar_path_and_no_height_or_speed_change() {
    let device = Device::Cpu;
    // Weights are seeded by name: the motion model has the planar one's plus its zero maps.
    let planar = ReshapeModel::new(&tiny_transformer(false), seeded_var_builder(&VarMap::new(), 4, &device)).unwrap();
    let motion = ReshapeModel::new(&tiny_motion(), seeded_var_builder(&VarMap::new(), 4, &device)).unwrap();
    let (input, _) = random_input_for(&tiny_motion(), 3, &device);
    let planar_input = ModelInput {
        original: input.original.narrow(2, 0, 2).unwrap().contiguous().unwrap(),
        objects: input.objects.narrow(2, 0, 3).unwrap().contiguous().unwrap(),
        ..input.clone()
    };
    let both = motion.generate(&input).unwrap();
    assert_eq!(both.dims(), &[3, WAYPOINTS, 4]);
    let plane = (both.narrow(2, 0, 2).unwrap() - planar.generate(&planar_input).unwrap()).unwrap();
    let max = |t: Tensor| t.abs().unwrap().max_all().unwrap().to_scalar::<f32>().unwrap();
    assert!(max(plane) <= 1e-6);
    assert!(max((both.narrow(2, 2, 2).unwrap() - input.original.narrow(2, 2, 2).unwrap()).unwrap()) <= 1e-6);
    assert!(input.check(&tiny_transformer(false)).is_err() && input.check(&tiny_motion()).is_ok());
}

#[test]
fn kv_cached_decoding_equals_full_redecoding() {
    for layer_norm in [false, true] {
        let device = Device::Cpu;
        let varmap = VarMap::new();
        let config = tiny_transformer(layer_norm);
        let ReshapeModel::Transformer(model) =
            ReshapeModel::new(&config, seeded_var_builder(&varmap, 3, &device)).unwrap()
        else {
            unreachable!("a transformer config builds a transformer")
        };
        // Make the head's output large enough that decoding errors would show.
        for (name, var) in varmap.data().lock().unwrap().iter() {
            if name.starts_with("head_output") {
                var.set(&(var.as_tensor() * 30.0).unwrap()).unwrap();
            }
        }
        let (input, _) = random_input(5, &device);
        let cached = model.generate(&input).unwrap();
        let full = model.generate_uncached(&input).unwrap();
        let moved = (&cached - &input.original).unwrap().abs().unwrap().max_all().unwrap().to_scalar::<f32>().unwrap();
        assert!(moved > 1e-3, "the decoder must move the path for the comparison to mean anything");
        let difference = (cached - full).unwrap().abs().unwrap().max_all().unwrap().to_scalar::<f32>().unwrap();
        assert!(difference <= 1e-5, "layer norm {layer_norm}: cached and full decoding differ by {difference}");
    }
}

#[test]
fn generation_starts_at_the_original_start_and_teacher_forcing_matches_shapes() {
    let device = Device::Cpu;
    let model = ReshapeModel::new(&tiny_transformer(true), seeded_var_builder(&VarMap::new(), 1, &device)).unwrap();
    let (input, target) = random_input(3, &device);
    let generated = model.generate(&input).unwrap();
    assert_eq!(generated.dims(), &[3, WAYPOINTS, 2]);
    assert_eq!(model.teacher_forced(&input, &target).unwrap().dims(), &[3, WAYPOINTS, 2]);
    let start_error = (generated.narrow(1, 0, 1).unwrap() - input.original.narrow(1, 0, 1).unwrap())
        .unwrap()
        .abs()
        .unwrap()
        .max_all()
        .unwrap()
        .to_scalar::<f32>()
        .unwrap();
    assert_eq!(start_error, 0.0);
}

#[test]
fn the_same_seed_gives_the_same_initial_weights() {
    let device = Device::Cpu;
    let weights = |seed| {
        let varmap = VarMap::new();
        ReshapeModel::new(&tiny_transformer(false), seeded_var_builder(&varmap, seed, &device)).unwrap();
        let data = varmap.data().lock().unwrap();
        let var = &data["decoder.0.cross_attention.query.weight"];
        var.as_tensor().flatten_all().unwrap().to_vec1::<f32>().unwrap()
    };
    assert_eq!(weights(5), weights(5));
    assert_ne!(weights(5), weights(6));
}

#[test]
fn mismatched_inputs_are_rejected_with_the_bad_size() {
    let device = Device::Cpu;
    let (mut input, _) = random_input(2, &device);
    input.text = Tensor::zeros((2, EMBEDDING), DType::F32, &device).unwrap();
    let error = input.check(&tiny_transformer(false)).unwrap_err().to_string();
    assert!(error.contains("text features") && error.contains(&EMBEDDING.to_string()), "{error}");
}

struct LossLog(Vec<f64>);

impl TrainObserver for LossLog {
    fn on_step(&mut self, report: &StepReport) {
        self.0.push(report.loss);
    }
    fn on_validation(&mut self, _point: &HistoryPoint, _improved: bool) {}
}

/// Teacher-forced MSE of `model` on `samples`.
fn teacher_forced_mse(model: &ReshapeModel, samples: &ModelSamples) -> f32 {
    let (input, target) = samples.to_tensors(&Device::Cpu).unwrap();
    let predicted = model.teacher_forced(&input, &target).unwrap();
    candle_nn::loss::mse(&predicted, &target).unwrap().to_scalar::<f32>().unwrap()
}

#[test]
fn a_tiny_model_trains_on_generated_data_and_its_loss_falls() {
    let generator = GeneratorConfig { samples: 120, seed: 11, waypoints: 12, ..GeneratorConfig::default() };
    let (dataset, _) = Dataset::generate(generator, &|_| {}).unwrap();
    let max_objects = dataset.manifest.config.scene.max_objects;
    let encoder: Arc<dyn TextEncoder> = Arc::new(minilm());
    let config = ModelConfig { max_objects, embedding_dim: encoder.dim(), ..tiny_transformer(false) };
    let samples = |split| {
        let data = dataset.split(split);
        let text = precompute_text_features(encoder.clone(), data, max_objects).unwrap();
        ModelSamples::from_split(data, text, &config).unwrap()
    };
    let (train, validation) = (samples(Split::Train), samples(Split::Validation));
    assert!(!train.is_empty() && !validation.is_empty());
    let seed = 1;
    // The trainer initialises from the seed alone, so this is its starting point.
    let initial = ReshapeModel::new(&config, seeded_var_builder(&VarMap::new(), seed, &Device::Cpu)).unwrap();
    let train_config = TrainConfig {
        seed,
        batch_size: 32,
        learning_rate: 5e-3,
        warmup_steps: 5,
        steps: 20,
        finetune_steps: 60,
        finetune_learning_rate: 3e-3,
        weight_decay: 0.0,
        huber_delta: 0.05,
        distance_weight: 4.0,
        motion_weight: 1.0,
        decoder_input_noise: 0.002,
        self_feed: 0.25,
        gradient_clip: 1.0,
        eval_every: 80,
        patience: 0,
        validation_generation_samples: 8,
        augmentation: Augmentation::standard(),
        init_from: None,
    };
    let dir = tempfile::tempdir().unwrap();
    let source = DataSource {
        path: "generated".into(),
        seed: 11,
        generator_version: "test".into(),
        text_encoder: encoder.identity().into(),
        frame: reshaper::FrameScale::Table,
    };
    let trainer = Trainer::new(config, train_config.clone(), source.clone(), dir.path()).unwrap();
    let mut log = LossLog(Vec::new());
    let summary = trainer.run(&train, &validation, false, &mut log).unwrap();
    assert_eq!(summary.steps, 80);
    assert_eq!(log.0.len(), 80);
    assert!(dir.path().join("model.safetensors").exists() && dir.path().join("loss.png").exists());
    let trained = reshaper::model::Checkpoint::load(dir.path()).unwrap();
    let (before, after) = (teacher_forced_mse(&initial, &train), teacher_forced_mse(&trained.model, &train));
    assert!(after < 0.8 * before, "training MSE fell from {before:.3e} to {after:.3e} only");

    // A fine-tune starts from the trained weights, not from its own seed.
    let fine_tune = TrainConfig {
        seed: 2,
        learning_rate: 1e-9,
        finetune_learning_rate: 1e-9,
        steps: 1,
        finetune_steps: 0,
        warmup_steps: 0,
        eval_every: 1,
        init_from: Some(dir.path().display().to_string()),
        ..train_config.clone()
    };
    let tuned_dir = tempfile::tempdir().unwrap();
    let tuner = Trainer::new(trained.info.model.clone(), fine_tune.clone(), source.clone(), tuned_dir.path()).unwrap();
    let tuned = tuner.run(&train, &validation, false, &mut LossLog(Vec::new())).unwrap();
    let (started, expected) =
        (tuned.history[0].validation_mse, f64::from(teacher_forced_mse(&trained.model, &validation)));
    assert!(
        (started - expected).abs() <= 1e-3 * expected,
        "the fine-tune started at {started:.4e}, not {expected:.4e}"
    );
    let empty = tempfile::tempdir().unwrap();
    let missing = TrainConfig { init_from: Some(empty.path().display().to_string()), ..fine_tune };
    let refused = Trainer::new(trained.info.model.clone(), missing, source, tempfile::tempdir().unwrap().path())
        .unwrap()
        .run(&train, &validation, false, &mut LossLog(Vec::new()))
        .unwrap_err();
    assert!(refused.to_string().contains("model.safetensors"), "{refused}");
}

/// all-MiniLM-L6-v2: `SAYSHAPE_MINILM_DIR` when set, else the model store's copy.
fn minilm() -> BertEncoder {
    let dir = match std::env::var_os("SAYSHAPE_MINILM_DIR") {
        Some(dir) => std::path::PathBuf::from(dir),
        None => model_store::ModelStore::open_default()
            .expect("the model store opens")
            .ensure(&model_store::MINILM_L6_V2)
            .expect("the model store provides all-MiniLM-L6-v2"),
    };
    BertEncoder::from_dir(&dir).expect("MiniLM loads")
}
