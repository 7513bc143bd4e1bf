//! The middle of the one flow: command (or manual input) → reshape proposal → safety check.
//!
//! The console never computes geometry itself: the reshaper makes the proposal and the robot
//! link's safety envelope judges it. This module converts the scene into the envelope's terms
//! and keeps the two calls together, so `sayshape reshape`, the console and headless scripts
//! judge proposals the same way.
//!
//! - [`models`]: where the model files come from;
//! - [`proposal`]: the [`Proposal`] type and the functions that make one;
//! - [`safety`]: the [`SafetyChecker`] and its structured verdict;
//! - [`interface_paths`]: the paths of the Prog, Draw and Kinesthetic interfaces.

pub mod interface_paths;
pub mod models;
pub mod proposal;
pub mod safety;

use std::path::Path;

use anyhow::Context;
use reshaper::{Scene, Trajectory};

pub use models::ModelChoice;
pub use proposal::{CommandOnPath, Proposal, Target, propose, propose_manual};
pub use safety::{SafetyChecker, SafetyReport, SafetyViolation};

/// The scene index of the object labelled `label`, or an error listing the labels.
pub fn object_index(scene: &Scene, label: &str) -> anyhow::Result<usize> {
    scene
        .objects
        .iter()
        .position(|object| object.label == label)
        .ok_or_else(|| anyhow::anyhow!("the scene has no object '{label}'; its objects: {}", scene.labels().join(", ")))
}

/// The scene at `path`, or the built-in demo scene when no path is given.
pub fn load_scene(path: Option<&Path>) -> anyhow::Result<Scene> {
    match path {
        Some(path) => Scene::load(path).with_context(|| format!("loading the scene {}", path.display())),
        None => Ok(Scene::demo()),
    }
}

/// The scene's original trajectory: its waypoints, or the A* plan between its start and goal.
pub fn original_trajectory(scene: &Scene) -> anyhow::Result<Trajectory> {
    match scene.trajectory() {
        Some(trajectory) => Ok(trajectory.clone()),
        None => reshaper::data::plan_route(scene)
            .with_context(|| format!("planning the original path of scene '{}'", scene.name)),
    }
}
