//! `sayshape data generate|show`: the synthetic dataset, made from a seed and drawn for people.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, bail};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use reshaper::data::{Dataset, GeneratorConfig, Split, draw_contact_sheet, draw_sample};

/// Arguments of `sayshape data`.
#[derive(Debug, Args)]
pub struct DataArgs {
    /// What to do with the synthetic dataset.
    #[command(subcommand)]
    pub command: DataCommand,
}

/// The subcommands of `sayshape data`.
#[derive(Debug, Subcommand)]
pub enum DataCommand {
    /// Generate a dataset: random scenes, A* originals, CHOMP reshapes, command sentences.
    Generate(GenerateArgs),
    /// Draw one sample (or a contact sheet of 16) of a dataset as a PNG.
    Show(ShowArgs),
}

/// Arguments of `sayshape data generate`.
#[derive(Debug, Args)]
pub struct GenerateArgs {
    /// Planar samples (closer, further, directions) over all splits.
    #[arg(long, default_value_t = 10_000)]
    pub samples: usize,
    /// Height and speed samples over all splits, on scenes of their own after the planar ones
    /// (the planar samples stay exactly those of the same command without it).
    #[arg(long, default_value_t = 0)]
    pub motion_samples: usize,
    /// The seed; the same seed and options give byte-identical files.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output directory (created if needed; existing dataset files are overwritten).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Waypoints per stored path.
    #[arg(long, default_value_t = 20)]
    pub waypoints: usize,
    /// Commands per scene (all samples of a scene land in one split).
    #[arg(long, default_value_t = 5)]
    pub per_scene: usize,
    /// Most objects per scene (also the padded object count of the arrays).
    #[arg(long, default_value_t = 6)]
    pub max_objects: usize,
    /// Print the time per stage (A*, CHOMP, labels) and the counts when done.
    #[arg(long)]
    pub stats: bool,
}

/// Arguments of `sayshape data show`.
#[derive(Debug, Args)]
pub struct ShowArgs {
    /// The dataset directory.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// The sample's index in the split (the first of 16 with --contact-sheet).
    #[arg(long, default_value_t = 0)]
    pub index: usize,
    /// The split: train, validation, test, novel or phrasing.
    #[arg(long, default_value = "train")]
    pub split: String,
    /// The PNG file to write.
    #[arg(long, value_name = "FILE")]
    pub png: PathBuf,
    /// Draw 16 samples (index, index + stride, ...) as a 4 × 4 contact sheet.
    #[arg(long)]
    pub contact_sheet: bool,
    /// Index step between the contact sheet's samples (the samples of one scene are consecutive).
    #[arg(long, default_value_t = 1)]
    pub stride: usize,
}

/// Runs `sayshape data`.
pub fn run(args: DataArgs) -> anyhow::Result<()> {
    match args.command {
        DataCommand::Generate(args) => generate(args),
        DataCommand::Show(args) => show(args),
    }
}

fn generate(args: GenerateArgs) -> anyhow::Result<()> {
    let mut config = GeneratorConfig {
        samples: args.samples,
        motion_samples: args.motion_samples,
        seed: args.seed,
        waypoints: args.waypoints,
        samples_per_scene: args.per_scene,
        ..GeneratorConfig::default()
    };
    config.scene.max_objects = args.max_objects;
    config.scene.min_objects = config.scene.min_objects.min(args.max_objects.max(1));
    let bar = ProgressBar::new((args.samples + args.motion_samples) as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} samples (eta {eta})")
            .context("building the progress bar")?,
    );
    let clock = Instant::now();
    let (dataset, times) =
        Dataset::generate(config, &|samples| bar.inc(samples as u64)).context("generating the synthetic dataset")?;
    bar.finish_and_clear();
    let elapsed = clock.elapsed();
    dataset.write(&args.out).with_context(|| format!("writing the dataset to {}", args.out.display()))?;
    let manifest = &dataset.manifest;
    println!(
        "wrote {} samples ({} scenes) to {} in {:.1} s",
        args.samples + args.motion_samples,
        config.scene_count(),
        args.out.display(),
        elapsed.as_secs_f64()
    );
    for (split, summary) in &manifest.splits {
        println!("  {split:<10} {:>6} samples {:>5} scenes  {:?}", summary.samples, summary.scenes, summary.per_class);
    }
    if args.stats {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        println!("stage times (CPU seconds summed over {threads} threads):");
        println!("  A* (scenes + planning) {:>8.2} s", times.astar.as_secs_f64());
        println!("  CHOMP (+ checks)       {:>8.2} s", times.chomp.as_secs_f64());
        println!("  labels                 {:>8.2} s", times.labels.as_secs_f64());
        println!("  rejected scenes {}, rejected commands {}", manifest.rejected_scenes, manifest.rejected_commands);
        println!("  per class {:?}", manifest.per_class);
    }
    Ok(())
}

fn show(args: ShowArgs) -> anyhow::Result<()> {
    let split: Split = args.split.parse()?;
    let dataset = Dataset::load(&args.dir).with_context(|| format!("loading the dataset in {}", args.dir.display()))?;
    let data = dataset.split(split);
    if args.contact_sheet {
        let stride = args.stride.max(1);
        let indices: Vec<usize> = (0..16).map(|k| args.index + k * stride).collect();
        if indices[15] >= data.len() {
            bail!("a contact sheet needs sample {} but the {split} split has {}", indices[15], data.len());
        }
        draw_contact_sheet(data, split, &indices, 4, &args.png)?;
    } else {
        draw_sample(data, split, args.index, &args.png)?;
    }
    println!(
        "drew {} of the {split} split to {}",
        if args.contact_sheet { "16 samples" } else { "1 sample" },
        args.png.display()
    );
    Ok(())
}
