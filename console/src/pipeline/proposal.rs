//! The proposal step of the flow: a command (or an operator's manual input) becomes one
//! [`Proposal`], checked for safety; that one value goes to the screen, the log and, once
//! confirmed, its plan to the robot.

use std::time::Instant;

use reshaper::model::{ObjectSimilarity, ReshapeOutput, Reshaper, StageTimings};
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
    let mut notes: Vec<String> = reshape.following.iter().filter_map(|following| following.note()).collect();
    if reshape.refinement.moved() || reshape.refinement.unresolved.is_some() {
        notes.push(reshape.refinement.summary());
    }
    notes.extend(reshape.effect_limited.iter().cloned());
    notes
}

/// Reshapes `original` in `scene` by `command` and checks the result; `target` (a scene object
/// index) is the operator's choice of object when the command's was not in the scene.
pub fn propose(
    reshaper: &Reshaper,
    checker: &SafetyChecker,
    scene: &Scene,
    original: &Trajectory,
    command: &str,
    target: Option<usize>,
    robot_joints: Option<&JointVector>,
) -> anyhow::Result<Proposal> {
    let reshape = match target {
        Some(index) => reshaper.reshape_about(scene, original, command, index)?,
        None => reshaper.reshape(scene, original, command)?,
    };
    let safety = checker.check(original, &reshape.reshaped, robot_joints);
    let named = reshape.names_object && reshape.unknown_target.is_none();
    Ok(Proposal {
        original: reshape.original.clone(),
        reshaped: reshape.reshaped.clone(),
        target: named.then(|| Target {
            label: reshape.target.label.clone(),
            similarity: Some(f64::from(reshape.target.similarity)),
        }),
        similarities: reshape.similarities.clone(),
        safety,
        timing: reshape.timing_ms,
        unknown_target: reshape.unknown_target.as_ref().map(reshaper::model::UnknownTarget::message),
        notes: model_notes(&reshape),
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
