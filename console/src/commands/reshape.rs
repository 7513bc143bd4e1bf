//! `sayshape reshape`: one reshape of a scene's path by a command, printed or as JSON.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use reshaper::model::ReshapeOutput;
use reshaper::{Scene, Trajectory};
use serde::Serialize;

use crate::pipeline::{
    CommandOnPath, ModelChoice, Proposal, SafetyChecker, load_scene, object_index, original_trajectory, propose,
};

/// Arguments of `sayshape reshape`.
#[derive(Debug, Args)]
pub struct ReshapeArgs {
    /// Scene file (TOML, see the README) [default: the built-in bartender demo].
    #[arg(long, value_name = "FILE")]
    pub scene: Option<PathBuf>,
    /// The correction, e.g. "stay a bit further away from the glasses" (at most 1,000
    /// characters).
    #[arg(long, value_name = "TEXT")]
    pub command: String,
    /// The object (scene label) the command is about, when the command names one the scene
    /// does not have.
    #[arg(long, value_name = "LABEL")]
    pub target: Option<String>,
    /// Print one JSON object (fields `original`, `reshaped`, `original_speed`, `reshaped_speed`
    /// (one factor per waypoint, 1.0 = the robot's default speed), `motion`, `target`,
    /// `similarities`, `safety`, `timing_ms`, ...) instead of a report.
    #[arg(long)]
    pub json: bool,
    /// Which model files to use.
    #[command(flatten)]
    pub models: ModelChoice,
}

/// The JSON document of one reshape; other tools read these field names.
#[derive(Debug, Serialize)]
struct ReshapeJson<'a> {
    scene: &'a str,
    command: &'a str,
    command_truncated: bool,
    original: &'a [[f64; 3]],
    reshaped: &'a [[f64; 3]],
    original_speed: &'a [f64],
    reshaped_speed: &'a [f64],
    motion: Option<MotionJson<'a>>,
    target: TargetJson<'a>,
    names_object: bool,
    unknown_target: Option<UnknownJson<'a>>,
    sendable: bool,
    notes: Vec<String>,
    following: Option<&'a reshaper::follow::Following>,
    refinement: &'a reshaper::refine::Refinement,
    similarities: Vec<TargetJson<'a>>,
    clearances: Vec<ClearanceJson<'a>>,
    safety: SafetyJson,
    timing_ms: reshaper::model::StageTimings,
}

/// What a height or speed command changed.
#[derive(Debug, Serialize)]
struct MotionJson<'a> {
    #[serde(flatten)]
    edit: &'a reshaper::motion::MotionEdit,
    summary: String,
}

/// An object the command names that the scene does not have.
#[derive(Debug, Serialize)]
struct UnknownJson<'a> {
    named: Option<&'a str>,
    closest: TargetJson<'a>,
    threshold: f32,
    shared_word: Option<&'a str>,
    message: String,
}

#[derive(Debug, Serialize)]
struct TargetJson<'a> {
    label: &'a str,
    similarity: f32,
}

/// The smallest planar clearance of a path to one object's edge, before and after.
#[derive(Debug, Serialize)]
struct ClearanceJson<'a> {
    label: &'a str,
    original_m: f64,
    reshaped_m: f64,
}

#[derive(Debug, Serialize)]
struct SafetyJson {
    ok: bool,
    violations: Vec<String>,
    assumed_robot_at_start: bool,
}

/// Runs `sayshape reshape`; a command over
/// [`MAX_COMMAND_CHARS`](reshaper::limits::MAX_COMMAND_CHARS) characters is refused first.
pub fn run(args: ReshapeArgs) -> anyhow::Result<()> {
    reshaper::limits::check_command(&args.command)?;
    let scene = load_scene(args.scene.as_deref())?;
    let original = original_trajectory(&scene)?;
    let reshaper = args.models.load()?;
    let checker = SafetyChecker::for_scene(&scene);
    let target = args.target.as_deref().map(|label| object_index(&scene, label)).transpose()?;
    let request = CommandOnPath { target, ..CommandOnPath::new(&original, &args.command) };
    let proposal = propose(&reshaper, &checker, &scene, &request, None)?;
    let reshape = proposal.model.as_deref().context("the model gave no report of its reshape")?;
    let mut out = std::io::stdout().lock();
    let written = if args.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&to_json(&scene, &args.command, &proposal, reshape))?)
    } else {
        print_report(&mut out, &scene, &args.command, &proposal, reshape)
    };
    match written {
        // A reader that stops early (`| head`) is not an error.
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => Ok(other?),
    }
}

/// The minimum clearance of `path` to each object's edge, followed along its segments (not only
/// at the waypoints), in scene order.
fn clearances<'a>(scene: &'a Scene, original: &Trajectory, reshaped: &Trajectory) -> Vec<ClearanceJson<'a>> {
    let min_clearance = |path: &Trajectory, object: &reshaper::Object| {
        reshaper::refine::planar_edge_clearance(path.waypoints(), object)
    };
    scene
        .objects
        .iter()
        .map(|object| ClearanceJson {
            label: &object.label,
            original_m: min_clearance(original, object),
            reshaped_m: min_clearance(reshaped, object),
        })
        .collect()
}

fn to_json<'a>(
    scene: &'a Scene,
    command: &'a str,
    proposal: &'a Proposal,
    reshape: &'a ReshapeOutput,
) -> ReshapeJson<'a> {
    ReshapeJson {
        scene: &scene.name,
        command,
        command_truncated: reshape.command_truncated,
        original: reshape.original.waypoints(),
        reshaped: reshape.reshaped.waypoints(),
        original_speed: &reshape.original_speed,
        reshaped_speed: &reshape.reshaped_speed,
        motion: reshape.motion.as_ref().map(|edit| MotionJson { edit, summary: edit.summary() }),
        target: TargetJson { label: &reshape.target.label, similarity: reshape.target.similarity },
        names_object: reshape.names_object,
        unknown_target: reshape.unknown_target.as_ref().map(|unknown| UnknownJson {
            named: unknown.named.as_deref(),
            closest: TargetJson { label: &unknown.closest.label, similarity: unknown.closest.similarity },
            threshold: unknown.threshold,
            shared_word: unknown.shared_word.as_deref(),
            message: unknown.message(),
        }),
        sendable: proposal.sendable(),
        notes: proposal.notes.clone(),
        following: reshape.following.as_ref(),
        refinement: &reshape.refinement,
        similarities: reshape
            .similarities
            .iter()
            .map(|s| TargetJson { label: &s.label, similarity: s.similarity })
            .collect(),
        clearances: clearances(scene, &reshape.original, &reshape.reshaped),
        safety: SafetyJson {
            ok: proposal.safety.is_ok(),
            violations: proposal.safety.messages(),
            assumed_robot_at_start: proposal.safety.assumed_robot_at_start,
        },
        timing_ms: reshape.timing_ms,
    }
}

fn print_report(
    out: &mut impl Write,
    scene: &Scene,
    command: &str,
    proposal: &Proposal,
    reshape: &ReshapeOutput,
) -> std::io::Result<()> {
    writeln!(out, "scene    {}", scene.name)?;
    writeln!(out, "command  \"{command}\"{}", if reshape.command_truncated { " (truncated)" } else { "" })?;
    if reshape.names_object {
        writeln!(out, "target   {} (similarity {:.2})", reshape.target.label, reshape.target.similarity)?;
    } else {
        writeln!(
            out,
            "target   none: a direction command (most similar {}, {:.2})",
            reshape.target.label, reshape.target.similarity
        )?;
    }
    for similarity in &reshape.similarities {
        writeln!(out, "           {:<24} {:.2}", similarity.label, similarity.similarity)?;
    }
    writeln!(out, "clearance to each object's edge (m), original -> reshaped:")?;
    for c in clearances(scene, &reshape.original, &reshape.reshaped) {
        writeln!(out, "           {:<24} {:+.3} -> {:+.3}", c.label, c.original_m, c.reshaped_m)?;
    }
    writeln!(out, "reshaped path ({} waypoints, m):", reshape.reshaped.len())?;
    for point in reshape.reshaped.waypoints() {
        writeln!(out, "           [{:.3}, {:.3}, {:.3}]", point[0], point[1], point[2])?;
    }
    if proposal.safety.is_ok() {
        writeln!(out, "safety   ok")?;
    } else {
        writeln!(out, "safety   {} violation(s):", proposal.safety.violations.len())?;
        for message in proposal.safety.messages() {
            writeln!(out, "           - {message}")?;
        }
    }
    if let Some(unknown) = &reshape.unknown_target {
        writeln!(out, "unknown  {} (rerun with --target LABEL)", unknown.message())?;
    }
    for note in &proposal.notes {
        writeln!(out, "note     {note}")?;
    }
    if !proposal.sendable() {
        writeln!(out, "not sendable as it is")?;
    }
    if proposal.safety.assumed_robot_at_start {
        writeln!(out, "           (no robot connected: the robot is assumed at rest at the path's start)")?;
    }
    let t = reshape.timing_ms;
    writeln!(
        out,
        "timing   encode {:.1} ms, decode {:.1} ms, refine {:.1} ms, total {:.1} ms",
        t.encode, t.decode, t.refine, t.total
    )?;
    Ok(())
}
