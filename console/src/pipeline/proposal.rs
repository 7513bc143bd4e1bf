//! The proposal step of the flow: a command (or an operator's manual input) becomes one
//! [`Proposal`], checked for safety; that one value goes to the screen, the log and, once
//! confirmed, its plan to the robot.

use std::time::Instant;

use reshaper::model::{ObjectSimilarity, ReshapeOutput, Reshaper, StageTimings};
use reshaper::motion::MotionEdit;
use reshaper::{Scene, Trajectory};
use robot_link::JointVector;

use super::interface_paths::{ManualInput, drawn_path, guided_path, weighted_path};
use super::safety::{SafetyChecker, SafetyReport};

/// The scene object a proposal is about.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// The object's label.
    pub label: String,
    /// How closely the command named it (NL only; Prog's target is chosen, not matched).
    pub similarity: Option<f64>,
}

/// A reshaped path offered to the operator, with everything needed to judge it.
#[derive(Debug, Clone, PartialEq)]
pub struct Proposal {
    /// The path the command was applied to.
    pub original: Trajectory,
    /// The path the reshaper (or the operator's weights, drawing or guiding) proposes.
    pub reshaped: Trajectory,
    /// The speed factor at each waypoint of `original` (1.0 = the robot's default speed).
    pub original_speed: Vec<f64>,
    /// The speed factor at each waypoint of `reshaped`: changed by a speed command, carried
    /// along by the others; the default for Prog, Draw and Kinesthetic paths.
    pub reshaped_speed: Vec<f64>,
    /// The scene object the proposal is about; `None` for directions, drawn and guided paths.
    pub target: Option<Target>,
    /// The similarity of every scene object to the command, in scene order (NL only).
    pub similarities: Vec<ObjectSimilarity>,
    /// The safety envelope's verdict on `reshaped`, with the plan it checked.
    pub safety: SafetyReport,
    /// Latency per stage, milliseconds.
    pub timing: StageTimings,
    /// Set when the command names an object the scene does not have (the sentence saying so):
    /// the proposal cannot be sent until the operator picks the object meant.
    pub unknown_target: Option<String>,
    /// What else the operator should know: how the refinement kept the safety clearance, where
    /// the margin limited the effect.
    pub notes: Vec<String>,
    /// The model's own report (refinement, goal correction, truncation), for NL proposals.
    pub model: Option<Box<ReshapeOutput>>,
}

impl Proposal {
    /// Whether the proposal may be offered for sending: safe, and about an object the scene has.
    pub fn sendable(&self) -> bool {
        self.safety.is_ok() && self.unknown_target.is_none()
    }
}

/// Timings of a proposal made without the model: only the total.
pub fn total_only(total_ms: f64) -> StageTimings {
    StageTimings { encode: 0.0, decode: 0.0, refine: 0.0, follow: 0.0, resample: 0.0, total: total_ms }
}

/// What the operator should know about a model reshape beyond its safety verdict and an unknown
/// object: an edit the optimiser completed, the refinement, the margin's limit on the effect.
fn model_notes(reshape: &ReshapeOutput) -> Vec<String> {
    let mut notes: Vec<String> = reshape.motion.iter().map(MotionEdit::summary).collect();
    notes.extend(reshape.motion.iter().filter_map(MotionEdit::model_note));
    notes.extend(reshape.following.iter().filter_map(|following| following.note()));
    if reshape.refinement.moved() || reshape.refinement.unresolved.is_some() {
        notes.push(reshape.refinement.summary());
    }
    notes.extend(reshape.effect_limited.iter().cloned());
    notes
}

/// One command for the model: the path it applies to (with its speed factors, `None` for the
/// default speed everywhere), its words, and the operator's choice of object (a scene index)
/// when the command's was not in the scene.
#[derive(Debug, Clone, Copy)]
pub struct CommandOnPath<'a> {
    /// The current original path.
    pub original: &'a Trajectory,
    /// Its speed factors, one per waypoint.
    pub speed: Option<&'a [f64]>,
    /// The command, as typed or transcribed.
    pub command: &'a str,
    /// The object the operator picked.
    pub target: Option<usize>,
}

impl<'a> CommandOnPath<'a> {
    /// `command` on `original` at the default speed, about the object its words name.
    pub fn new(original: &'a Trajectory, command: &'a str) -> CommandOnPath<'a> {
        CommandOnPath { original, speed: None, command, target: None }
    }
}

/// Reshapes the path of `request` in `scene` by its command and checks the result.
pub fn propose(
    reshaper: &Reshaper,
    checker: &SafetyChecker,
    scene: &Scene,
    request: &CommandOnPath<'_>,
    robot_joints: Option<&JointVector>,
) -> anyhow::Result<Proposal> {
    let default_speed = vec![1.0; request.original.len()];
    let speed = request.speed.unwrap_or(&default_speed);
    let (original, command) = (request.original, request.command);
    let reshape = reshaper.reshape_with_speeds(scene, original, speed, command, request.target)?;
    let safety = checker.check_with_speeds(original, &reshape.reshaped, &reshape.reshaped_speed, robot_joints);
    let mut notes = model_notes(&reshape);
    notes.extend(safety.speed_limited.iter().cloned());
    let named = reshape.names_object && reshape.unknown_target.is_none();
    Ok(Proposal {
        original: reshape.original.clone(),
        reshaped: reshape.reshaped.clone(),
        original_speed: reshape.original_speed.clone(),
        reshaped_speed: reshape.reshaped_speed.clone(),
        target: named.then(|| Target {
            label: reshape.target.label.clone(),
            similarity: Some(f64::from(reshape.target.similarity)),
        }),
        similarities: reshape.similarities.clone(),
        safety,
        timing: reshape.timing_ms,
        unknown_target: reshape.unknown_target.as_ref().map(reshaper::model::UnknownTarget::message),
        notes,
        model: Some(Box::new(reshape)),
    })
}

/// The path of a manual input (Prog weights, a drawn stroke, a guided recording), checked.
pub fn propose_manual(
    checker: &SafetyChecker,
    scene: &Scene,
    original: &Trajectory,
    input: &ManualInput,
    robot_joints: Option<&JointVector>,
) -> Result<Proposal, String> {
    let started = Instant::now();
    let (reshaped, target) = match input {
        ManualInput::Weights(weights) => {
            let target = (weights.distance != 0.0)
                .then(|| scene.objects.get(weights.target))
                .flatten()
                .map(|object| Target { label: object.label.clone(), similarity: None });
            (weighted_path(scene, original, weights), target)
        }
        ManualInput::Drawn(stroke) => (drawn_path(scene, original, stroke), None),
        ManualInput::Guided(recorded) => (guided_path(original, recorded), None),
    };
    let reshaped = reshaped.map_err(|error| error.to_string())?;
    let total_ms = started.elapsed().as_secs_f64() * 1000.0;
    let safety = checker.check(original, &reshaped, robot_joints);
    Ok(Proposal {
        original: original.clone(),
        original_speed: vec![1.0; original.len()],
        reshaped_speed: vec![1.0; reshaped.len()],
        reshaped,
        target,
        similarities: Vec::new(),
        safety,
        timing: total_only(total_ms),
        unknown_target: None,
        notes: Vec::new(),
        model: None,
    })
}
