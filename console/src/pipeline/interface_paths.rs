//! The paths of the interfaces other than NL, made from what the operator gave instead of a
//! command: cost weights (Prog, optimised by the reshaper's CHOMP in the model frame), a stroke
//! drawn on the plot (Draw) and the flange positions recorded while the arm was guided by hand
//! (Kinesthetic). The console only converts; the geometry is the reshaper's (`Chomp`,
//! `PlanarFrame`, `Trajectory::resample_smooth`).
//!
//! Every path keeps the original's start and goal exactly: weights cannot move them, a drawn
//! stroke is pinned to them, and a guided path that ends within [`SNAP_M`] of them is snapped
//! onto them (one guided farther away keeps its ends, and the safety check names the gap).

use reshaper::data::{Chomp, ChompError, ChompParams, SemanticWeights, planar_scene};
use reshaper::frame::PlanarFrame;
use reshaper::{Point3, Scene, Trajectory};

/// The Prog interface's hand-set cost weights for the optimiser (CHOMP).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CostWeights {
    /// The scene object the distance weight is about (index in scene order).
    pub target: usize,
    /// Positive keeps the path further from the target, negative brings it closer.
    pub distance: f64,
    /// Pull towards the operator's left.
    pub left: f64,
    /// Pull towards the operator's right.
    pub right: f64,
    /// Pull towards the operator's front (away from them).
    pub front: f64,
    /// Pull towards the operator's back.
    pub back: f64,
}

impl CostWeights {
    /// The direction weights in the optimiser's order: left, right, front, back.
    pub fn directions(&self) -> [f64; 4] {
        [self.left, self.right, self.front, self.back]
    }

    /// What the weights ask for, in words, with the target named from `scene`
    /// ("weights: further 1.00 from crystal glasses, left 0.50").
    pub fn describe(&self, scene: &Scene) -> String {
        let mut parts = Vec::new();
        let target = scene.objects.get(self.target).map_or("?", |object| object.label.as_str());
        if self.distance > 0.0 {
            parts.push(format!("further {:.2} from {target}", self.distance));
        } else if self.distance < 0.0 {
            parts.push(format!("closer {:.2} to {target}", -self.distance));
        }
        for (name, value) in ["left", "right", "front", "back"].iter().zip(self.directions()) {
            if value != 0.0 {
                parts.push(format!("{name} {value:.2}"));
            }
        }
        if parts.is_empty() { "weights: none".to_string() } else { format!("weights: {}", parts.join(", ")) }
    }
}

/// What the operator gave instead of a command, for the interfaces other than NL.
#[derive(Debug, Clone, PartialEq)]
pub enum ManualInput {
    /// Prog: optimise the original under these weights.
    Weights(CostWeights),
    /// Draw: a path drawn on the plot, table coordinates `[x, y]` in metres, in drawing order.
    Drawn(Vec<[f64; 2]>),
    /// Kinesthetic: flange positions recorded from `/joint_states` while the arm was guided.
    Guided(Vec<Point3>),
}

/// Waypoints of a drawn or guided path after smoothing.
pub const MANUAL_WAYPOINTS: usize = 40;
/// Spacing of the control points a stroke or a recording is thinned to before the spline: it
/// averages out the plot's cell steps and the hand's key-press steps (m).
pub const CONTROL_SPACING_M: f64 = 0.05;
/// A guided path's end this close to the original's start or goal is snapped onto it (m).
pub const SNAP_M: f64 = 0.02;
/// Recorded positions closer than this to the previous one are the arm standing still (m).
const STILL_M: f64 = 0.001;

/// Why a manual input gave no path.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ManualPathError {
    /// Too few distinct points to make a path of.
    #[error("the {what} has {count} distinct point(s); at least 2 are needed")]
    TooFewPoints {
        /// What was given ("drawn stroke", "guided recording").
        what: &'static str,
        /// How many distinct points it had.
        count: usize,
    },
    /// The optimiser refused the weights.
    #[error("the optimiser refused the weights: {0}")]
    Optimiser(#[from] ChompError),
}

/// The original optimised by CHOMP under the Prog weights; heights follow the original by arc
/// length, as the NL path's do.
pub fn weighted_path(
    scene: &Scene,
    original: &Trajectory,
    weights: &CostWeights,
) -> Result<Trajectory, ManualPathError> {
    let (planar, frame) = planar_scene(scene);
    let chomp = Chomp::new(ChompParams::default())?;
    let semantic =
        SemanticWeights { target: Some(weights.target), distance: weights.distance, directions: weights.directions() };
    let outcome = chomp.optimise_weighted(&planar, &frame.trajectory_to_model(original), &semantic)?;
    Ok(pinned(frame.trajectory_to_world(&outcome.path, original), original))
}

/// A stroke drawn on the table (`[x, y]`, metres) as a path from the original's start to its
/// goal: thinned, smoothed and resampled, its ends replaced by the start and the goal, heights
/// from the original by arc length.
pub fn drawn_path(scene: &Scene, original: &Trajectory, stroke: &[[f64; 2]]) -> Result<Trajectory, ManualPathError> {
    let points: Vec<Point3> = stroke.iter().map(|p| [p[0], p[1], 0.0]).collect();
    let mut control = thinned(&points, "drawn stroke")?.waypoints().to_vec();
    let last = control.len() - 1;
    let (start, goal) = ends(original);
    control[0] = [start[0], start[1], 0.0];
    control[last] = [goal[0], goal[1], 0.0];
    let planar = Trajectory::new(control).resample_smooth(MANUAL_WAYPOINTS);
    let frame = PlanarFrame::for_scene(scene);
    Ok(pinned(frame.trajectory_to_world(&frame.trajectory_to_model(&planar), original), original))
}

/// Flange positions recorded while the arm was guided, as a path: still moments dropped,
/// thinned, smoothed and resampled, with the recorded heights; ends within [`SNAP_M`] of the
/// original's start and goal are snapped onto them.
pub fn guided_path(original: &Trajectory, recorded: &[Point3]) -> Result<Trajectory, ManualPathError> {
    let smooth = thinned(recorded, "guided recording")?.resample_smooth(MANUAL_WAYPOINTS);
    let mut waypoints = smooth.waypoints().to_vec();
    let last = waypoints.len() - 1;
    let (start, goal) = ends(original);
    if reshaper::trajectory::distance(&waypoints[0], &start) <= SNAP_M {
        waypoints[0] = start;
    }
    if reshaper::trajectory::distance(&waypoints[last], &goal) <= SNAP_M {
        waypoints[last] = goal;
    }
    Ok(Trajectory::new(waypoints))
}

fn ends(original: &Trajectory) -> (Point3, Point3) {
    (original.start().unwrap_or_default(), original.goal().unwrap_or_default())
}

/// `points` without repeats, resampled to control points about [`CONTROL_SPACING_M`] apart.
fn thinned(points: &[Point3], what: &'static str) -> Result<Trajectory, ManualPathError> {
    let mut distinct: Vec<Point3> = Vec::with_capacity(points.len());
    for point in points {
        if distinct.last().is_none_or(|last| reshaper::trajectory::distance(last, point) >= STILL_M) {
            distinct.push(*point);
        }
    }
    if distinct.len() < 2 {
        return Err(ManualPathError::TooFewPoints { what, count: distinct.len() });
    }
    let path = Trajectory::new(distinct);
    let controls = ((path.arc_length() / CONTROL_SPACING_M).ceil() as usize + 1).clamp(2, MANUAL_WAYPOINTS);
    Ok(path.resample(controls))
}

/// `path` with the original's start and goal exactly (mapping in and out of the model frame can
/// move them by rounding).
fn pinned(path: Trajectory, original: &Trajectory) -> Trajectory {
    let mut waypoints = path.waypoints().to_vec();
    let last = waypoints.len() - 1;
    let (start, goal) = ends(original);
    waypoints[0] = start;
    waypoints[last] = goal;
    Trajectory::new(waypoints)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo() -> (Scene, Trajectory) {
        let scene = Scene::demo();
        let path = scene.trajectory().unwrap().clone();
        (scene, path)
    }

    fn clearance_to(path: &Trajectory, scene: &Scene, label: &str) -> f64 {
        let object = scene.objects.iter().find(|object| object.label == label).unwrap();
        path.waypoints()
            .iter()
            .map(|p| (p[0] - object.position[0]).hypot(p[1] - object.position[1]) - object.radius)
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn a_further_weight_moves_the_path_away_from_the_target_keeping_its_ends_and_heights() {
        let (scene, original) = demo();
        let glasses = scene.objects.iter().position(|object| object.label == "crystal glasses").unwrap();
        let weights = CostWeights { target: glasses, distance: 1.5, ..CostWeights::default() };
        let path = weighted_path(&scene, &original, &weights).unwrap();
        assert_eq!(path.start(), original.start());
        assert_eq!(path.goal(), original.goal());
        let (before, after) =
            (clearance_to(&original, &scene, "crystal glasses"), clearance_to(&path, &scene, "crystal glasses"));
        assert!(after > before + 0.01, "clearance {before} -> {after}");
        let highest = original.waypoints().iter().map(|p| p[2]).fold(f64::MIN, f64::max);
        assert!(path.waypoints().iter().all(|p| p[2] <= highest + 1e-9 && p[2] >= 0.2 - 1e-9));
    }

    #[test]
    fn zero_weights_keep_the_original() {
        let (scene, original) = demo();
        let path = weighted_path(&scene, &original, &CostWeights::default()).unwrap();
        let resampled = original.resample(path.len());
        for (a, b) in path.waypoints().iter().zip(resampled.waypoints()) {
            assert!(reshaper::trajectory::distance(a, b) < 0.005, "{a:?} vs {b:?}");
        }
    }

    #[test]
    fn a_drawn_stroke_is_pinned_to_the_start_and_goal_and_smoothed() {
        let (scene, original) = demo();
        // A rough stroke bulging 12 cm towards the robot, zig-zagging by a plot cell (1 cm),
        // starting and ending a little off S and G.
        let stroke: Vec<[f64; 2]> = (0..=34)
            .map(|i| {
                let t = i as f64 / 34.0;
                let zigzag = 0.01 * (i % 2) as f64;
                [0.43 + 0.11 * t - 0.12 * (t * std::f64::consts::PI).sin() + zigzag, -0.41 + 0.82 * t]
            })
            .collect();
        let path = drawn_path(&scene, &original, &stroke).unwrap();
        assert_eq!(path.len(), MANUAL_WAYPOINTS);
        assert_eq!(path.start(), original.start());
        assert_eq!(path.goal(), original.goal());
        assert!(path.max_turn_angle() < 0.6, "the zig-zag is smoothed: {}", path.max_turn_angle());
        let middle = path.waypoints()[MANUAL_WAYPOINTS / 2];
        assert!((middle[0] - 0.365).abs() < 0.03 && (middle[2] - 0.25).abs() < 0.02, "{middle:?}");
    }

    #[test]
    fn a_guided_recording_keeps_its_heights_and_snaps_near_ends_only() {
        let (_, original) = demo();
        let start = original.start().unwrap();
        let goal = original.goal().unwrap();
        let mut recorded: Vec<Point3> = (0..=50)
            .map(|i| {
                let t = i as f64 / 50.0;
                let bulge = 0.1 * (t * std::f64::consts::PI).sin();
                let lift = 0.03 * t;
                std::array::from_fn(|axis| start[axis] + t * (goal[axis] - start[axis]) - [bulge, 0.0, -lift][axis])
            })
            .collect();
        recorded[0][0] += 0.01;
        recorded.insert(1, recorded[0]);
        let path = guided_path(&original, &recorded).unwrap();
        assert_eq!(path.start(), Some(start), "1 cm off: snapped");
        let end = path.goal().unwrap();
        assert!((end[2] - (goal[2] + 0.03)).abs() < 1e-9, "3 cm off: the recorded end is kept: {end:?}");
        let middle = path.waypoints()[MANUAL_WAYPOINTS / 2];
        assert!(middle[0] < (start[0] + goal[0]) / 2.0 - 0.08, "the bulge is kept: {middle:?}");
        let error = guided_path(&original, &[start, start]).unwrap_err();
        assert_eq!(error.to_string(), "the guided recording has 1 distinct point(s); at least 2 are needed");
    }
}
