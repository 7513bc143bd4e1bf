//! `sayshape bench console|speech|study|reshape`, as JSON on standard output: the console's speed targets — the
//! time to render one frame (goal ≤ 5 ms) and the CPU the idle event loop uses (goal < 2 %) — and
//! speech latency per clip against bare whisper with the full 30 s window (goal ≤ 0.4 s for 3 s);
//! and the study export and figures of 1,000 synthetic session logs (goal ≤ 2 s).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::{Args, Subcommand};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use serde::Serialize;

use crate::core::boundary::Services;
use crate::core::queue::ActionQueue;
use crate::core::state::StudyLabels;
use crate::logs::session::Interface;
use crate::tui::bench::frame_times;
use crate::tui::event_loop;
use crate::tui::keys::KeyConfig;
use crate::tui::screen::Screen;
use crate::wiring::ConsoleBuilder;

/// Clock ticks per second of the times in `/proc/self/stat` (USER_HZ, 100 on Linux).
const USER_HZ: f64 = 100.0;

/// Arguments of `sayshape bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// What to measure.
    #[command(subcommand)]
    pub command: BenchCommand,
}

/// The benchmarks of `sayshape bench`.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Frame render time on the demo scene and idle CPU of the event loop.
    Console(ConsoleBenchArgs),
    /// Transcription latency and real-time factor per clip of a recordings set, against bare
    /// whisper-rs with the full 30 s window on the same clips in the same run; accuracy (WER,
    /// targets, wrong and confident wrong commands, confirmations asked) and endpointing delay.
    Speech(SpeechBenchArgs),
    /// Export (CSV, per-trial CSV, JSON, Markdown) and figures of synthetic session logs, against
    /// only reading the same files in the same run.
    Study(StudyBenchArgs),
    /// Reshape latency per stage on the scene-level evaluation commands, with the follow step
    /// and without it (the same checkpoint, its intent probe left out) in the same run.
    Reshape(super::bench_reshape::ReshapeBenchArgs),
}

/// Arguments of `sayshape bench study`.
#[derive(Debug, Args)]
pub struct StudyBenchArgs {
    /// Synthetic session logs to generate (four per participant, three trials each).
    #[arg(long, default_value_t = 1_000)]
    pub logs: usize,
    /// Runs; the median counts.
    #[arg(long, default_value_t = 3)]
    pub repeats: usize,
}

/// The JSON report of `sayshape bench study`, seconds (median of the runs).
#[derive(Debug, Serialize)]
struct StudyBench {
    logs: usize,
    log_bytes: u64,
    baseline_read_files_s: f64,
    load_s: f64,
    export_s: f64,
    plot_s: f64,
    total_s: f64,
    goal_total_s: f64,
}

/// Arguments of `sayshape bench speech`.
#[derive(Debug, Args)]
pub struct SpeechBenchArgs {
    /// The recordings directory (with its `manifest.toml`).
    #[arg(long, default_value = "recordings")]
    pub recordings: PathBuf,
    /// Runs per clip and method; the fastest counts.
    #[arg(long, default_value_t = 3)]
    pub repeats: usize,
    /// The whisper model: `tiny.en` (the store's, the default), `base` (the store's optional
    /// multilingual base) or a GGML file's path; bare whisper runs on the same model.
    #[arg(long, value_name = "tiny.en|base|PATH", default_value = "tiny.en")]
    pub whisper_model: speech::WhisperModel,
}

/// Arguments of `sayshape bench console`.
#[derive(Debug, Args)]
pub struct ConsoleBenchArgs {
    /// Frames rendered per terminal size.
    #[arg(long, default_value_t = 200)]
    pub frames: usize,
    /// Seconds the idle event loop is watched.
    #[arg(long, default_value_t = 5.0)]
    pub idle_seconds: f64,
}

/// Frame times on one terminal size, milliseconds.
#[derive(Debug, Serialize)]
struct FrameStats {
    width: u16,
    height: u16,
    frames: usize,
    median_ms: f64,
    p95_ms: f64,
    max_ms: f64,
}

/// The JSON report.
#[derive(Debug, Serialize)]
struct ConsoleBench {
    frame_render: Vec<FrameStats>,
    frame_goal_ms: f64,
    idle_seconds: f64,
    idle_cpu_percent: f64,
    idle_cpu_goal_percent: f64,
}

/// Runs `sayshape bench`.
pub fn run(args: BenchArgs) -> anyhow::Result<()> {
    match args.command {
        BenchCommand::Console(args) => console(args),
        BenchCommand::Speech(args) => speech_latency(args),
        BenchCommand::Study(args) => study(args),
        BenchCommand::Reshape(args) => super::bench_reshape::run(args),
    }
}

fn study(args: StudyBenchArgs) -> anyhow::Result<()> {
    anyhow::ensure!(args.logs > 0 && args.repeats > 0, "--logs and --repeats must be at least 1");
    let dir = tempfile::tempdir().context("creating a temporary directory")?;
    let log_bytes = crate::study::synthetic::write_logs(dir.path(), args.logs, 3, 1).context("writing the logs")?;
    let figures = dir.path().join("figures");
    let mut runs: Vec<[f64; 4]> = Vec::new();
    for _ in 0..args.repeats {
        let started = Instant::now();
        for entry in std::fs::read_dir(dir.path())? {
            let path = entry?.path();
            if path.is_file() {
                std::hint::black_box(std::fs::read(&path)?);
            }
        }
        let read = started.elapsed().as_secs_f64();
        let started = Instant::now();
        let loaded = crate::study::load_sessions(dir.path(), crate::study::InvalidLogs::Fail)?;
        let load = started.elapsed().as_secs_f64();
        let started = Instant::now();
        let table = crate::study::StudyTable::from_sessions(&loaded.sessions);
        std::hint::black_box([table.to_csv(), table.to_trials_csv(), table.to_json(), table.to_markdown()]);
        let export = started.elapsed().as_secs_f64();
        let started = Instant::now();
        crate::study::plot::write_figures(&table, &figures)?;
        runs.push([read, load, export, started.elapsed().as_secs_f64()]);
    }
    let median = |column: usize| {
        let mut values: Vec<f64> = runs.iter().map(|run| run[column]).collect();
        values.sort_by(f64::total_cmp);
        values[values.len() / 2]
    };
    let report = StudyBench {
        logs: args.logs,
        log_bytes,
        baseline_read_files_s: median(0),
        load_s: median(1),
        export_s: median(2),
        plot_s: median(3),
        total_s: median(1) + median(2) + median(3),
        goal_total_s: 2.0,
    };
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}

fn speech_latency(args: SpeechBenchArgs) -> anyhow::Result<()> {
    anyhow::ensure!(args.repeats > 0, "--repeats must be at least 1");
    let set = speech::evaluation::RecordingSet::load(&args.recordings)
        .with_context(|| format!("reading the recordings in {}", args.recordings.display()))?;
    let mut transcriber = super::transcribe::load_transcriber(&args.whisper_model)?;
    let latency = speech::benchmark::compare_with_bare_whisper(&mut transcriber, &set, args.repeats)
        .context("timing the recordings")?;
    let options = transcriber.options().clone();
    let accuracy = speech::evaluation::evaluate(&mut transcriber, &set, options).context("scoring the recordings")?;
    let endpointing = speech::benchmark::endpointing(&set, speech::endpoint::EndpointSettings::default())
        .context("endpointing the recordings")?;
    let report = serde_json::json!({ "latency": latency, "accuracy": accuracy, "endpointing": endpointing });
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}

/// The demo scene's console, as `sayshape console` would show it, without services.
fn demo_screen() -> anyhow::Result<Screen> {
    let labels = StudyLabels { participant: "bench".into(), interface: Interface::Nl, first_trial: 1 };
    Ok(Screen::new(ConsoleBuilder::load(None, labels)?.app(), KeyConfig::default()))
}

fn frame_stats(screen: &Screen, width: u16, height: u16, frames: usize) -> anyhow::Result<FrameStats> {
    let mut times: Vec<f64> =
        frame_times(screen, width, height, frames)?.iter().map(|time| time.as_secs_f64() * 1000.0).collect();
    times.sort_by(f64::total_cmp);
    let at = |fraction: f64| times[((times.len() - 1) as f64 * fraction).round() as usize];
    Ok(FrameStats { width, height, frames, median_ms: at(0.5), p95_ms: at(0.95), max_ms: at(1.0) })
}

/// User plus system CPU time of this process so far, from `/proc/self/stat`.
fn process_cpu_time() -> anyhow::Result<Duration> {
    let stat = std::fs::read_to_string("/proc/self/stat").context("reading /proc/self/stat")?;
    // The command name (field 2) may hold spaces; the fields after its ')' are plain.
    let after_name = stat.rsplit_once(')').map(|(_, rest)| rest).context("parsing /proc/self/stat")?;
    let fields: Vec<&str> = after_name.split_whitespace().collect();
    // utime and stime are fields 14 and 15 of the whole line, 12 and 13 after the name.
    let ticks = |index: usize| -> anyhow::Result<f64> {
        fields.get(index).and_then(|field| field.parse::<f64>().ok()).context("parsing /proc/self/stat")
    };
    Ok(Duration::from_secs_f64((ticks(11)? + ticks(12)?) / USER_HZ))
}

fn idle_cpu_percent(screen: &mut Screen, seconds: f64) -> anyhow::Result<f64> {
    let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build().context("starting tokio")?;
    let Ok(mut terminal) = Terminal::new(TestBackend::new(160, 48));
    let mut queue = ActionQueue::new();
    let mut services = Services::default();
    let events = futures::stream::pending::<std::io::Result<crossterm::event::Event>>();
    let cpu_before = process_cpu_time()?;
    let started = Instant::now();
    runtime.block_on(async {
        let mut unobserved = ();
        let idle = event_loop::run(&mut terminal, screen, events, &mut queue, &mut services, &mut unobserved);
        // The loop never ends by itself while idle: the timeout is the measurement window.
        let _ = tokio::time::timeout(Duration::from_secs_f64(seconds), idle).await;
    });
    let wall = started.elapsed().as_secs_f64();
    let cpu = (process_cpu_time()? - cpu_before).as_secs_f64();
    Ok(100.0 * cpu / wall)
}

fn console(args: ConsoleBenchArgs) -> anyhow::Result<()> {
    anyhow::ensure!(args.frames > 0, "--frames must be at least 1");
    anyhow::ensure!(
        args.idle_seconds.is_finite() && args.idle_seconds >= 1.0,
        "--idle-seconds must be at least 1, not {}",
        args.idle_seconds
    );
    let mut screen = demo_screen()?;
    let frame_render = vec![frame_stats(&screen, 80, 24, args.frames)?, frame_stats(&screen, 160, 48, args.frames)?];
    let idle_cpu_percent = idle_cpu_percent(&mut screen, args.idle_seconds)?;
    let report = ConsoleBench {
        frame_render,
        frame_goal_ms: 5.0,
        idle_seconds: args.idle_seconds,
        idle_cpu_percent,
        idle_cpu_goal_percent: 2.0,
    };
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}
