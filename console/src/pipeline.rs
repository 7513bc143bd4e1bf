//! The middle of the one flow: command → reshape proposal → safety check.
//!
//! The console never computes geometry itself: the reshaper makes the proposal and the robot
//! link's safety envelope judges it. This module only converts the scene into the envelope's
//! terms and keeps the two calls together, so `sayshape reshape`, the TUI and headless scripts
//! judge proposals the same way.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::Context;
use reshaper::model::{ReshapeOutput, Reshaper};
use reshaper::text::BertEncoder;
use reshaper::{Point3, Scene, Trajectory};
use robot_link::kinematics::READY_POSE;
use robot_link::{
    IkError, JointTrajectory, JointVector, Obstacle, PandaKinematics, PlanError, ProposalToCheck, SafetyEnvelope,
    TimeParameterisation, TimingError, Violation, Workspace, plan_cartesian_path,
};

/// The release checkpoint committed with the source.
pub const DEFAULT_CHECKPOINT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/reshaper");

/// The longest Cartesian step between the points the IK follows, metres.
const MAX_IK_STEP_M: f64 = 0.02;

/// Where the model files come from: the defaults, or the user's own directories.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ModelChoice {
    /// Reshaper checkpoint directory (safetensors + config JSON) [default: the committed release
    /// checkpoint, or $SAYSHAPE_CHECKPOINT].
    #[arg(long, value_name = "DIR")]
    pub checkpoint: Option<PathBuf>,
    /// Your own Hugging Face BERT-family directory (config.json, model.safetensors,
    /// tokenizer.json) instead of the model store's all-MiniLM-L6-v2; it must be the encoder the
    /// checkpoint was trained with.
    #[arg(long, value_name = "DIR")]
    pub bert_dir: Option<PathBuf>,
}

impl ModelChoice {
    /// The checkpoint directory to load.
    pub fn checkpoint_dir(&self) -> PathBuf {
        self.checkpoint
            .clone()
            .or_else(|| std::env::var_os("SAYSHAPE_CHECKPOINT").map(PathBuf::from))
            .unwrap_or_else(|| PathBuf::from(DEFAULT_CHECKPOINT))
    }

    /// Loads the reshaper, fetching the default text encoder into the model store on first use.
    pub fn load(&self) -> anyhow::Result<Reshaper> {
        self.prepare()?;
        self.load_prepared()
    }

    /// Fetches the default text encoder into the model store if it is missing, with progress on
    /// standard error; nothing to do with `--bert-dir`. Call it before a terminal UI starts.
    pub fn prepare(&self) -> anyhow::Result<()> {
        if self.bert_dir.is_none() {
            let store = model_store::ModelStore::open_default()?;
            crate::commands::models::fetch_with_progress(&store, &model_store::MINILM_L6_V2)?;
        }
        Ok(())
    }

    /// Loads the reshaper from the files [`prepare`](Self::prepare) put in place; prints nothing,
    /// so a worker thread may call it while the terminal UI runs.
    pub fn load_prepared(&self) -> anyhow::Result<Reshaper> {
        let checkpoint = self.checkpoint_dir();
        let context = || format!("loading the reshaper checkpoint {}", checkpoint.display());
        match &self.bert_dir {
            Some(dir) => {
                let encoder = BertEncoder::from_dir(dir)
                    .with_context(|| format!("loading the BERT directory {}", dir.display()))?;
                Reshaper::new(&checkpoint, Arc::new(encoder)).with_context(context)
            }
            None => Reshaper::with_default_encoder(&checkpoint).with_context(context),
        }
    }
}

/// The safety envelope's verdict on a proposed path, and the joint trajectory it checked.
#[derive(Debug, Clone)]
pub struct SafetyReport {
    /// Every violation; empty when the path may be sent.
    pub violations: Vec<Violation>,
    /// The joint trajectory (IK + time parameterisation), when planning succeeded.
    pub plan: Option<JointTrajectory>,
    /// Whether no robot state was known and the robot was assumed at rest at the path's start.
    pub assumed_robot_at_start: bool,
    /// The points the check followed, placed on the path the operator sees.
    checked: CheckedPath,
}

impl SafetyReport {
    /// Whether the path may be sent.
    pub fn is_ok(&self) -> bool {
        self.violations.is_empty()
    }

    /// One sentence per violation; a place on the path is named by the displayed waypoints
    /// (numbered from 1) and its position in metres, not by the densified points the check followed.
    pub fn messages(&self) -> Vec<String> {
        self.violations.iter().map(|violation| self.checked.message(violation)).collect()
    }
}

/// The densified path the safety check followed, and where its points lie on the displayed path.
#[derive(Debug, Clone)]
struct CheckedPath {
    /// The points the check followed (m).
    points: Vec<Point3>,
    /// Cumulative arc length at each displayed waypoint (m).
    displayed_lengths: Vec<f64>,
}

/// Two arc lengths this close (m) are the same place on the path.
const SAME_PLACE_M: f64 = 1e-3;

impl CheckedPath {
    fn new(displayed: &Trajectory, checked: &Trajectory) -> CheckedPath {
        CheckedPath { points: checked.waypoints().to_vec(), displayed_lengths: displayed.cumulative_lengths() }
    }

    /// Where checked point `index` lies: "at waypoint 3 of 9" or "between waypoints 4 and 5 of 9",
    /// then its position.
    fn place(&self, index: usize) -> String {
        let count = self.displayed_lengths.len();
        let total = self.displayed_lengths.last().copied().unwrap_or(0.0);
        let last_checked = self.points.len().saturating_sub(1);
        let position = self
            .points
            .get(index)
            .map(|p| format!(", at ({:.3}, {:.3}, {:.3}) m", p[0], p[1], p[2]))
            .unwrap_or_default();
        // The check resamples the displayed path uniformly in arc length, ends kept.
        let along = if last_checked == 0 { 0.0 } else { total * index.min(last_checked) as f64 / last_checked as f64 };
        let at = self.displayed_lengths.iter().position(|length| (length - along).abs() <= SAME_PLACE_M);
        match at {
            Some(waypoint) => format!("at waypoint {} of {count}{position}", waypoint + 1),
            None => {
                let after = self.displayed_lengths.iter().rposition(|length| *length < along).unwrap_or(0);
                format!("between waypoints {} and {} of {count}{position}", after + 1, after + 2)
            }
        }
    }

    /// The violation's sentence, its places named on the displayed path.
    fn message(&self, violation: &Violation) -> String {
        match violation {
            Violation::OutsideTableArea { first_index, area, .. } => format!(
                "the path leaves the table area {}; table x {:.2}..{:.2}, y {:.2}..{:.2} m",
                self.place(*first_index),
                area.x[0],
                area.x[1],
                area.y[0],
                area.y[1]
            ),
            Violation::OutsideHeightBand { first_index, min, max, .. } => {
                format!("the path leaves the height band {}; allowed z {min:.3}..{max:.3} m", self.place(*first_index))
            }
            Violation::TooCloseToObject { object, distance, required, closest_index } => format!(
                "path passes {distance:.3} m from the centre of '{object}' {}; needs at least {required:.3} m",
                self.place(*closest_index)
            ),
            Violation::PlanningFailed(PlanError::Ik(IkError::Unreachable {
                index,
                position_error_mm,
                orientation_error_deg,
                ..
            })) => format!(
                "no joint trajectory: the path is not reachable {}: residual {position_error_mm:.2} mm, \
                 {orientation_error_deg:.2}°",
                self.place(*index)
            ),
            Violation::PlanningFailed(PlanError::Ik(IkError::JointJump { index, joint, jump, threshold })) => format!(
                "no joint trajectory: joint {joint} jumps {jump:.3} rad {} (threshold {threshold:.3} rad)",
                self.place(*index)
            ),
            Violation::PlanningFailed(PlanError::Ik(IkError::NonFinite { point, .. })) => {
                format!("no joint trajectory: the path has a non-finite coordinate: {point:?}")
            }
            Violation::PlanningFailed(PlanError::Timing(TimingError::NoMotion(_))) => {
                "no joint trajectory: the path does not move any joint".to_string()
            }
            other => other.to_string(),
        }
    }
}

/// Checks proposals in one scene against the safety envelope.
#[derive(Debug, Clone)]
pub struct SafetyChecker {
    envelope: SafetyEnvelope,
    obstacles: Vec<Obstacle>,
    kinematics: PandaKinematics,
    timing: TimeParameterisation,
}

impl SafetyChecker {
    /// The envelope of `scene`: its table area and height band, its objects as obstacles.
    pub fn for_scene(scene: &Scene) -> SafetyChecker {
        let table = &scene.table;
        let envelope = SafetyEnvelope::new(Workspace {
            x: [table.min[0], table.max[0]],
            y: [table.min[1], table.max[1]],
            z: [table.min_height, table.max_height],
        }, reshaper::scene::CLEARANCE_MARGIN_M);
        let obstacles = scene
            .objects
            .iter()
            .map(|object| Obstacle {
                name: object.label.clone(),
                centre: object.position,
                radius: object.radius,
                top: object.height,
            })
            .collect();
        SafetyChecker {
            envelope,
            obstacles,
            kinematics: PandaKinematics::default(),
            timing: TimeParameterisation::default(),
        }
    }

    /// Plans `proposed` (followed at 2 cm steps) from the robot's joints and names every
    /// violation. The start and goal must stay those of `original`. Without a robot state the robot is assumed at rest at the
    /// path's start (and the report says so).
    pub fn check(
        &self,
        original: &Trajectory,
        proposed: &Trajectory,
        robot_joints: Option<&JointVector>,
    ) -> SafetyReport {
        // IK follows the path at 2 cm steps, so the joints move smoothly between sparse waypoints.
        let steps = (proposed.arc_length() / MAX_IK_STEP_M).ceil() as usize;
        let dense = proposed.resample(steps.max(proposed.len().saturating_sub(1)) + 1);
        let path = dense.waypoints();
        let orientation = PandaKinematics::gripper_down();
        let assumed = robot_joints.is_none();
        let start_joints = match robot_joints {
            Some(joints) => Ok(*joints),
            None => self
                .kinematics
                .inverse_path(&path[..path.len().min(1)], &orientation, &READY_POSE)
                .map(|solutions| solutions.first().copied().unwrap_or(READY_POSE)),
        };
        let plan = start_joints
            .map_err(robot_link::PlanError::from)
            .and_then(|start| plan_cartesian_path(&self.kinematics, &self.timing, path, &orientation, &start));
        let robot = match (robot_joints, &plan) {
            (Some(joints), _) => Some(*joints),
            (None, Ok(trajectory)) => trajectory.points.first().map(|point| point.positions),
            (None, Err(_)) => None,
        };
        let violations = self.envelope.check(&ProposalToCheck {
            path,
            expected_start: original.start().unwrap_or_default(),
            expected_goal: original.goal().unwrap_or_default(),
            obstacles: &self.obstacles,
            plan: &plan,
            robot_joints: robot.as_ref(),
        });
        SafetyReport {
            violations,
            plan: plan.ok(),
            assumed_robot_at_start: assumed,
            checked: CheckedPath::new(proposed, &dense),
        }
    }
}

/// A reshape and its safety verdict: what the operator is asked to confirm.
#[derive(Debug, Clone)]
pub struct CheckedProposal {
    /// The reshaper's output (original, reshaped, target, similarities, timings).
    pub reshape: ReshapeOutput,
    /// The safety envelope's verdict on the reshaped path.
    pub safety: SafetyReport,
}

impl CheckedProposal {
    /// Whether the proposal may be offered for sending: safe, and about an object the scene has.
    pub fn sendable(&self) -> bool {
        self.safety.is_ok() && self.reshape.unknown_target.is_none()
    }

    /// What the operator should know beyond the safety verdict and the unknown object: the
    /// refinement, the margin's limit on the effect.
    pub fn notes(&self) -> Vec<String> {
        let reshape = &self.reshape;
        let mut notes = Vec::new();
        if reshape.refinement.moved() || reshape.refinement.unresolved.is_some() {
            notes.push(reshape.refinement.summary());
        }
        notes.extend(reshape.effect_limited.iter().cloned());
        notes
    }
}

/// The scene index of the object labelled `label`, or an error listing the labels.
pub fn object_index(scene: &Scene, label: &str) -> anyhow::Result<usize> {
    scene.objects.iter().position(|object| object.label == label).ok_or_else(|| {
        anyhow::anyhow!("the scene has no object '{label}'; its objects: {}", scene.labels().join(", "))
    })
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
) -> anyhow::Result<CheckedProposal> {
    let reshape = match target {
        Some(index) => reshaper.reshape_about(scene, original, command, index)?,
        None => reshaper.reshape(scene, original, command)?,
    };
    let safety = checker.check(original, &reshape.reshaped, robot_joints);
    Ok(CheckedProposal { reshape, safety })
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_checked_point_is_named_by_the_displayed_waypoints_around_it() {
        let displayed = Trajectory::new(vec![[0.0, 0.0, 0.2], [0.1, 0.0, 0.2], [0.3, 0.0, 0.2]]);
        let checked = CheckedPath::new(&displayed, &displayed.resample(16));
        assert_eq!(checked.place(0), "at waypoint 1 of 3, at (0.000, 0.000, 0.200) m");
        assert_eq!(checked.place(5), "at waypoint 2 of 3, at (0.100, 0.000, 0.200) m");
        assert_eq!(checked.place(8), "between waypoints 2 and 3 of 3, at (0.160, 0.000, 0.200) m");
        assert_eq!(checked.place(15), "at waypoint 3 of 3, at (0.300, 0.000, 0.200) m");
    }

    #[test]
    fn a_path_through_an_object_names_the_displayed_waypoints_not_the_densified_ones() {
        let scene = Scene::demo();
        let original = original_trajectory(&scene).unwrap();
        let glasses = scene.objects.iter().find(|object| object.label == "crystal glasses").unwrap();
        let mut waypoints = original.waypoints().to_vec();
        waypoints[4] = [glasses.position[0], glasses.position[1], waypoints[4][2]];
        let report = SafetyChecker::for_scene(&scene).check(&original, &Trajectory::new(waypoints), None);
        let messages = report.messages();
        let too_close = messages
            .iter()
            .find(|message| message.contains("'crystal glasses'"))
            .unwrap_or_else(|| panic!("no clearance violation: {messages:?}"));
        assert!(
            ["at waypoint 5 of 9", "between waypoints 4 and 5 of 9", "between waypoints 5 and 6 of 9"]
                .iter()
                .any(|place| too_close.contains(place)),
            "{too_close}"
        );
        assert!(!messages.iter().any(|message| message.contains('#')), "{messages:?}");
    }
}
