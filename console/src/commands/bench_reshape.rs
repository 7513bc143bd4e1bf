//! `sayshape bench reshape`: reshape latency per stage on every command of the scene-level
//! evaluation set (goal: total p50 ≤ 15 ms), with the follow step and, as the baseline in the same
//! run, without it (the same checkpoint with its intent probe left out), the two alternating
//! command by command.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use reshaper::model::StageTimings;
use serde::Serialize;

use super::scene_eval::prepare;
use crate::pipeline::ModelChoice;
use crate::stats::quantile;

/// Arguments of `sayshape bench reshape`.
#[derive(Debug, Args)]
pub struct ReshapeBenchArgs {
    /// The scenes directory.
    #[arg(long, default_value = "scenes/eval")]
    pub scenes: PathBuf,
    /// The commands file (see `sayshape eval --scenes`).
    #[arg(long, default_value = "scenes/eval/commands.toml")]
    pub commands: PathBuf,
    /// Times every command is reshaped by each variant (each round by freshly loaded variants,
    /// so that every command is new to them).
    #[arg(long, default_value_t = 1)]
    pub rounds: usize,
    /// The reshaping model.
    #[command(flatten)]
    pub models: ModelChoice,
}

/// Percentiles of one stage, milliseconds.
#[derive(Debug, Serialize)]
struct StageStats {
    p50: f64,
    p95: f64,
}

/// One variant's figures: each stage of [`StageTimings`], with `refine_ms` split into the follow
/// step, resampling and the safety refinement proper, and what `total_ms` holds beyond the
/// stages (input checks, frame mapping, the proposal's notes).
#[derive(Debug, Serialize)]
struct VariantStats {
    reshapes: usize,
    encode_ms: StageStats,
    decode_ms: StageStats,
    refine_ms: StageStats,
    follow_ms: StageStats,
    resample_ms: StageStats,
    refinement_ms: StageStats,
    other_ms: StageStats,
    total_ms: StageStats,
    /// Reshapes whose model path the follow step replaced.
    replaced: usize,
}

/// The benchmark's output.
#[derive(Debug, Serialize)]
struct ReshapeBench {
    commands: usize,
    rounds: usize,
    with_follow: VariantStats,
    without_follow: VariantStats,
}

/// Runs `sayshape bench reshape`.
pub fn run(args: ReshapeBenchArgs) -> anyhow::Result<()> {
    let (scenes, commands) = prepare(&args.scenes, &args.commands)?;
    let loaded = args.models.load()?;
    let mut timings: [Vec<StageTimings>; 2] = [Vec::new(), Vec::new()];
    let mut replaced = [0usize; 2];
    for _ in 0..args.rounds {
        // Reloaded each round, with empty embedding caches: every command is new to each.
        let variants = [loaded.reloaded()?, loaded.without_intent_probe()?];
        for reshaper in &variants {
            for scene in scenes.values() {
                reshaper.warm_up(&scene.scene)?;
            }
        }
        for command in &commands {
            let loaded = &scenes[&command.scene];
            for (variant, reshaper) in variants.iter().enumerate() {
                let output = reshaper
                    .reshape(&loaded.scene, &loaded.original, &command.text)
                    .with_context(|| format!("command {} (\"{}\")", command.number, command.text))?;
                replaced[variant] += usize::from(output.following.as_ref().is_some_and(|f| f.replaced));
                timings[variant].push(output.timing_ms);
            }
        }
    }
    let report = ReshapeBench {
        commands: commands.len(),
        rounds: args.rounds,
        with_follow: stats(&timings[0], replaced[0]),
        without_follow: stats(&timings[1], replaced[1]),
    };
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}

fn stats(timings: &[StageTimings], replaced: usize) -> VariantStats {
    let stage = |pick: fn(&StageTimings) -> f64| {
        let values: Vec<f64> = timings.iter().map(pick).collect();
        let at = |q: f64| quantile(&values, q).unwrap_or(0.0);
        StageStats { p50: at(0.5), p95: at(0.95) }
    };
    VariantStats {
        reshapes: timings.len(),
        encode_ms: stage(|t| t.encode),
        decode_ms: stage(|t| t.decode),
        refine_ms: stage(|t| t.refine),
        follow_ms: stage(|t| t.follow),
        resample_ms: stage(|t| t.resample),
        refinement_ms: stage(|t| t.refine - t.follow - t.resample),
        other_ms: stage(|t| t.total - t.encode - t.decode - t.refine),
        total_ms: stage(|t| t.total),
        replaced,
    }
}
