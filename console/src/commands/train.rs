//! `sayshape train`: trains the reshaping transformer (or the FCN baseline) on a dataset
//! written by `sayshape data generate`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::Context;
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use reshaper::data::{Dataset, Split};
use reshaper::model::{
    Architecture, Augmentation, Checkpoint, DataSource, FcnConfig, HistoryPoint, LOSS_PLOT_FILE, ModelConfig, Stage,
    StepReport, TrainConfig, TrainObserver, Trainer, TransformerConfig, load_split,
};
use reshaper::text::{BertEncoder, TextEncoder};

/// Which network to train.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelKind {
    /// The encoder-decoder transformer.
    Transformer,
    /// The fully connected baseline.
    Fcn,
}

/// Arguments of `sayshape train`.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// The dataset directory (`sayshape data generate --out DIR`).
    #[arg(long)]
    pub data: PathBuf,
    /// The run directory: best checkpoint, resumable snapshot, history and loss curve.
    #[arg(long)]
    pub out: PathBuf,
    /// The network.
    #[arg(long, value_enum, default_value_t = ModelKind::Transformer)]
    pub model: ModelKind,
    /// Waypoints per path in the model (dataset paths are resampled by arc length).
    #[arg(long, default_value_t = 10)]
    pub waypoints: usize,
    /// Transformer token width.
    #[arg(long, default_value_t = 256)]
    pub d_model: usize,
    /// Transformer feed-forward width.
    #[arg(long, default_value_t = 512)]
    pub ff_dim: usize,
    /// Attention heads.
    #[arg(long, default_value_t = 8)]
    pub heads: usize,
    /// Encoder blocks.
    #[arg(long, default_value_t = 2)]
    pub encoder_layers: usize,
    /// Decoder blocks.
    #[arg(long, default_value_t = 4)]
    pub decoder_layers: usize,
    /// Pre-norm layer normalisation (the paper trained without).
    #[arg(long)]
    pub layer_norm: bool,
    /// Memory tokens made from the text feature.
    #[arg(long, default_value_t = 1)]
    pub text_tokens: usize,
    /// Add a linear map of the text feature to every transformer token.
    #[arg(long)]
    pub text_context: bool,
    /// Read and write heights and speeds too (`[x, y, height, speed]` waypoints; the dataset's
    /// height and speed samples are learnt). `--init-from` may name a planar checkpoint.
    #[arg(long)]
    pub motion: bool,
    /// FCN hidden widths, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "1024,512,512,512,512,512")]
    pub fcn_hidden: Vec<usize>,
    /// Seed of initialisation, batches and augmentation.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Samples per step.
    #[arg(long, default_value_t = 64)]
    pub batch: usize,
    /// Peak learning rate of the augmented stage.
    #[arg(long, default_value_t = 5e-4)]
    pub lr: f64,
    /// Linear warm-up steps.
    #[arg(long, default_value_t = 200)]
    pub warmup: usize,
    /// Steps of the augmented stage.
    #[arg(long, default_value_t = 4000)]
    pub steps: usize,
    /// Steps of the fine-tune stage (no augmentation).
    #[arg(long, default_value_t = 1000)]
    pub finetune_steps: usize,
    /// Learning rate at the start of the fine-tune stage.
    #[arg(long, default_value_t = 1.5e-4)]
    pub finetune_lr: f64,
    /// AdamW weight decay.
    #[arg(long, default_value_t = 0.01)]
    pub weight_decay: f64,
    /// Huber loss threshold (model units).
    #[arg(long, default_value_t = 0.02)]
    pub huber_delta: f64,
    /// Loss weight of closer / further samples relative to direction samples.
    #[arg(long, default_value_t = 5.0)]
    pub distance_weight: f64,
    /// Loss weight of height and speed samples relative to direction samples.
    #[arg(long, default_value_t = 1.0)]
    pub motion_weight: f64,
    /// Noise (model units) added to the decoder's teacher-forced input waypoints.
    #[arg(long, default_value_t = 0.0)]
    pub decoder_input_noise: f64,
    /// Fraction of each batch whose decoder reads the model's own free-running decoding
    /// (scheduled sampling) instead of the target's waypoints.
    #[arg(long, default_value_t = 0.0)]
    pub self_feed: f64,
    /// Global gradient-norm clip (0: none).
    #[arg(long, default_value_t = 1.0)]
    pub gradient_clip: f64,
    /// Steps between validations and snapshots.
    #[arg(long, default_value_t = 250)]
    pub eval_every: usize,
    /// Validations without improvement that end a stage (0: never).
    #[arg(long, default_value_t = 6)]
    pub patience: usize,
    /// Validation samples decoded free-running at each validation.
    #[arg(long, default_value_t = 512)]
    pub validation_samples: usize,
    /// Train without rotation, mirroring and scaling.
    #[arg(long)]
    pub no_augmentation: bool,
    /// Rotate and mirror but never scale (a metric-frame dataset's centimetres keep their
    /// meaning, and no scaled path comes closer to an object than the safety margin).
    #[arg(long, conflicts_with = "no_augmentation")]
    pub no_scaling: bool,
    /// Start from the weights of this checkpoint directory (same model flags) instead of a seeded
    /// initialisation: a fine-tune, e.g. of the release checkpoint on a new dataset.
    #[arg(long, value_name = "DIR")]
    pub init_from: Option<PathBuf>,
    /// Continue the run in `--out` from its last snapshot.
    #[arg(long)]
    pub resume: bool,
    /// Also write the best checkpoint with f16 weights to this directory, and fit its target
    /// gate and probes there.
    #[arg(long)]
    pub release: Option<PathBuf>,
    /// With `--release`: write only the weights and keep the gate and probe files already in the
    /// release directory (they read sentence embeddings alone; `sayshape gate` fits them).
    #[arg(long, requires = "release")]
    pub keep_probes: bool,
    /// A BERT-family sentence encoder directory instead of all-MiniLM-L6-v2 from the store.
    #[arg(long)]
    pub text_model: Option<PathBuf>,
}

/// The sentence encoder: a user directory, or all-MiniLM-L6-v2 from the model store.
pub fn text_encoder(dir: Option<&Path>) -> anyhow::Result<Arc<dyn TextEncoder>> {
    let encoder = match dir {
        Some(dir) => {
            BertEncoder::from_dir(dir).with_context(|| format!("loading the text encoder in {}", dir.display()))?
        }
        None => {
            let store = model_store::ModelStore::open_default().context("opening the model store")?;
            BertEncoder::all_minilm_l6_v2(&store).context("loading all-MiniLM-L6-v2")?
        }
    };
    Ok(Arc::new(encoder))
}

impl TrainArgs {
    fn model_config(&self, max_objects: usize, embedding_dim: usize) -> ModelConfig {
        let architecture = match self.model {
            ModelKind::Transformer => Architecture::Transformer(TransformerConfig {
                d_model: self.d_model,
                ff_dim: self.ff_dim,
                heads: self.heads,
                encoder_layers: self.encoder_layers,
                decoder_layers: self.decoder_layers,
                layer_norm: self.layer_norm,
                text_tokens: self.text_tokens,
                similarity_temperature: 0.05,
                text_context: self.text_context,
                motion: self.motion,
            }),
            ModelKind::Fcn => Architecture::Fcn(FcnConfig { hidden: self.fcn_hidden.clone() }),
        };
        ModelConfig { waypoints: self.waypoints, max_objects, embedding_dim, architecture }
    }

    fn train_config(&self) -> TrainConfig {
        TrainConfig {
            seed: self.seed,
            batch_size: self.batch,
            learning_rate: self.lr,
            warmup_steps: self.warmup,
            steps: self.steps,
            finetune_steps: self.finetune_steps,
            finetune_learning_rate: self.finetune_lr,
            weight_decay: self.weight_decay,
            huber_delta: self.huber_delta,
            distance_weight: self.distance_weight,
            motion_weight: self.motion_weight,
            decoder_input_noise: self.decoder_input_noise,
            self_feed: self.self_feed,
            gradient_clip: self.gradient_clip,
            eval_every: self.eval_every,
            patience: self.patience,
            validation_generation_samples: self.validation_samples,
            init_from: self.init_from.as_ref().map(|dir| dir.display().to_string()),
            augmentation: if self.no_augmentation {
                Augmentation { rotate: false, mirror: false, min_scale: 1.0, max_scale: 1.0 }
            } else if self.no_scaling {
                Augmentation { min_scale: 1.0, max_scale: 1.0, ..Augmentation::standard() }
            } else {
                Augmentation::standard()
            },
        }
    }
}

/// Draws the progress bar and prints a line per validation.
struct Progress {
    bar: ProgressBar,
}

impl TrainObserver for Progress {
    fn on_step(&mut self, report: &StepReport) {
        if self.bar.length() != Some(report.total_steps as u64) {
            self.bar.set_length(report.total_steps as u64);
        }
        self.bar.set_position(report.step as u64);
        let stage = match report.stage {
            Stage::Augmented => "augmented",
            Stage::FineTune => "fine-tune",
        };
        self.bar.set_message(format!(
            "{stage} loss {:.2e} mse {:.2e} lr {:.1e}",
            report.loss, report.mse, report.learning_rate
        ));
    }

    fn on_validation(&mut self, point: &HistoryPoint, improved: bool) {
        let line = format!(
            "step {:>6}  train {:.3e}/{:.3e}  validation {:.3e}/{:.3e}  generation mse {:.3e}{}  ({:.0} s)",
            point.step,
            point.train_loss,
            point.train_mse,
            point.validation_loss,
            point.validation_mse,
            point.validation_generation_mse,
            if improved { "  best" } else { "" },
            point.elapsed_s,
        );
        // A hidden bar (output not a terminal, e.g. a log file) drops `println`.
        if self.bar.is_hidden() {
            eprintln!("{line}");
        } else {
            self.bar.println(line);
        }
    }
}

/// Runs `sayshape train`.
pub fn run(args: TrainArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        args.resume || !Trainer::has_snapshot(&args.out),
        "{} already holds a training run; pass --resume to continue it, or choose another --out",
        args.out.display()
    );
    let dataset =
        Dataset::load(&args.data).with_context(|| format!("reading the dataset in {}", args.data.display()))?;
    let encoder = text_encoder(args.text_model.as_deref())?;
    let config = args.model_config(dataset.manifest.config.scene.max_objects, encoder.dim());
    eprintln!("computing or reading the text features of the train and validation splits");
    let train = load_split(&dataset, &args.data, Split::Train, encoder.clone(), &config)
        .context("preparing the train split")?;
    let validation = load_split(&dataset, &args.data, Split::Validation, encoder.clone(), &config)
        .context("preparing the validation split")?;
    let source = DataSource {
        path: args.data.display().to_string(),
        seed: dataset.manifest.config.seed,
        generator_version: dataset.manifest.generator_version.clone(),
        text_encoder: encoder.identity().to_string(),
        frame: dataset.manifest.config.frame,
    };
    eprintln!(
        "training on {} samples, validating on {}; {:.1} MFLOP per reshape",
        train.len(),
        validation.len(),
        config.flops_per_reshape() as f64 / 1e6
    );
    let trainer = Trainer::new(config, args.train_config(), source, &args.out)?;
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} {msg} (eta {eta})")
            .expect("the progress template is valid")
            .progress_chars("=> "),
    );
    let mut progress = Progress { bar };
    let summary = trainer.run(&train, &validation, args.resume, &mut progress)?;
    progress.bar.finish_and_clear();
    println!(
        "{} parameters, {} steps; best validation generation MSE {:.4e} at step {}",
        summary.parameters, summary.steps, summary.best_generation_mse, summary.best_step
    );
    println!("checkpoint: {}; loss curve: {}", summary.dir.display(), summary.dir.join(LOSS_PLOT_FILE).display());
    if let Some(release) = &args.release {
        Checkpoint::export_f16(&summary.dir, release)
            .with_context(|| format!("writing the release checkpoint to {}", release.display()))?;
        println!("release checkpoint (f16): {}", release.display());
        if args.keep_probes {
            println!("kept the gate and probe files in {}", release.display());
            return Ok(());
        }
        let present = super::gate::present_target_similarities(
            &dataset,
            encoder.clone(),
            dataset.manifest.config.scene.max_objects,
        )?;
        let extra = super::gate::probe_grammar_commands(encoder.as_ref())?;
        let held_out = super::gate::held_out_motion_commands(encoder.as_ref())?;
        super::gate::fit_and_save(&train, &extra, &validation, &present, &held_out, &[&summary.dir, release])?;
    }
    Ok(())
}
