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
use reshaper::{Scene, Trajectory};
use robot_link::kinematics::READY_POSE;
use robot_link::{
    JointTrajectory, JointVector, Obstacle, PandaKinematics, ProposalToCheck, SafetyEnvelope,
    TimeParameterisation, Violation, Workspace, plan_cartesian_path,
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
}

impl SafetyReport {
    /// Whether the path may be sent.
    pub fn is_ok(&self) -> bool {
        self.violations.is_empty()
    }

    /// One sentence per violation.
    pub fn messages(&self) -> Vec<String> {
        self.violations.iter().map(ToString::to_string).collect()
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
        });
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

    /// Plans `proposed` (followed at 2 cm steps) from the robot's joints and names every violation. The start and goal
    /// must stay those of `original`. Without a robot state the robot is assumed at rest at the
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
        SafetyReport { violations, plan: plan.ok(), assumed_robot_at_start: assumed }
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

/// Reshapes `original` in `scene` by `command` and checks the result.
pub fn propose(
    reshaper: &Reshaper,
    checker: &SafetyChecker,
    scene: &Scene,
    original: &Trajectory,
    command: &str,
    robot_joints: Option<&JointVector>,
) -> anyhow::Result<CheckedProposal> {
    let reshape = reshaper.reshape(scene, original, command)?;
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
