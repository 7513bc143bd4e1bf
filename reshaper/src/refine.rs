//! The refinement after the model: keeps the model's edit but makes the path keep the safety
//! clearance from every object, densely between waypoints, with the start and goal fixed and the
//! path inside the table and, where the caller knows the arm, inside its reach ([`Reach`]).
//!
//! The model's path is followed at a few millimetres' spacing. Each iteration smooths the
//! displacement from the model's path (so a push spreads along the path instead of making a
//! kink) and then projects every point that lies too close to an object radially out to the
//! required distance, every point off the table back onto it and every point out of reach
//! radially into it. A path that already keeps the
//! clearance is returned unchanged. Objects are vertical cylinders as in the safety envelope: a
//! point above an object's top plus the margin passes over it.

use serde::{Deserialize, Serialize};

use crate::data::{closest_on_segment, hypot_at_least};
use crate::reach::{REACH_INSET_M, Reach};
use crate::scene::{CLEARANCE_MARGIN_M, Object, Scene, Table};
use crate::trajectory::{Point3, Trajectory};

/// How the refinement works.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RefineParams {
    /// Distance to keep beyond every object's radius (m): the safety envelope's margin.
    pub clearance_margin: f64,
    /// Extra distance the refinement keeps on top of the margin (m), so that resampling the
    /// path for the robot never lands on the line.
    pub slack: f64,
    /// How far inside the table's edge refined points stay (m).
    pub table_inset: f64,
    /// Spacing of the points the refinement follows (m).
    pub spacing: f64,
    /// Iteration cap.
    pub max_iterations: usize,
}

impl Default for RefineParams {
    fn default() -> Self {
        RefineParams {
            clearance_margin: CLEARANCE_MARGIN_M,
            slack: 0.004,
            table_inset: 0.002,
            spacing: 0.005,
            max_iterations: 400,
        }
    }
}

impl RefineParams {
    /// How near (m) to an object's edge the refinement lets a path come: the margin plus the
    /// slack.
    pub fn keep_out_m(&self) -> f64 {
        self.clearance_margin + self.slack
    }
}

/// Most points the refinement follows, however long the path.
const MAX_DENSE_POINTS: usize = 4_000;
/// Smoothing sweeps of the displacement per iteration.
const SMOOTHING_SWEEPS: usize = 4;
/// A point this much (m) inside the required distance counts as a violation.
const TOLERANCE_M: f64 = 1e-6;

/// What the refinement did to a path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Refinement {
    /// Largest distance (m) any point of the model's path moved.
    pub moved_max_m: f64,
    /// Mean distance (m) the points of the model's path moved.
    pub moved_mean_m: f64,
    /// Iterations run (0 when the model's path already kept the clearance).
    pub iterations: usize,
    /// The objects whose clearance made the refinement move the path, in scene order.
    pub pushed_from: Vec<String>,
    /// Whether the arm's reach made the refinement move the path.
    #[serde(default)]
    pub pulled_into_reach: bool,
    /// Why no safe path could be made, when none could.
    pub unresolved: Option<String>,
}

impl Refinement {
    /// Whether the refinement changed the path.
    pub fn moved(&self) -> bool {
        self.iterations > 0
    }

    /// One line for the operator: what the refinement did.
    pub fn summary(&self) -> String {
        match (&self.unresolved, self.moved()) {
            (Some(reason), _) => format!("no safe path: {reason}"),
            (None, false) => "the model's path already keeps the safety clearance".to_string(),
            (None, true) => {
                let moved = format!(
                    "refined: moved up to {:.1} cm (mean {:.1} cm)",
                    self.moved_max_m * 100.0,
                    self.moved_mean_m * 100.0
                );
                let clearance =
                    format!("keep {} from {}", format_cm(CLEARANCE_MARGIN_M), quoted_list(&self.pushed_from));
                match (self.pulled_into_reach, self.pushed_from.is_empty()) {
                    (true, true) => format!("{moved} to stay within the arm's reach"),
                    (true, false) => format!("{moved} to {clearance} and stay within the arm's reach"),
                    (false, _) => format!("{moved} to {clearance}"),
                }
            }
        }
    }
}

/// An object as the refinement sees it: the planar disc to stay out of below its ceiling.
#[derive(Debug, Clone)]
struct Keepout {
    label: String,
    centre: [f64; 2],
    /// Radius plus margin plus slack.
    required: f64,
    /// Points above this height pass over the object.
    ceiling: f64,
}

/// Where the refined points must stay: on the table and, when known, within the arm's reach.
#[derive(Clone, Copy)]
struct Bounds<'a> {
    table: &'a Table,
    reach: Option<&'a Reach>,
}

impl Bounds<'_> {
    fn contain(&self, points: &[Point3]) -> bool {
        let in_reach = |p: &Point3| self.reach.is_none_or(|reach| reach.excess(p, 0.5 * REACH_INSET_M) <= TOLERANCE_M);
        points.iter().all(|p| self.table.contains(p[0], p[1]) && in_reach(p))
    }
}

/// Makes `path` keep `params`' clearance from every object of `scene` and stay on its table
/// (and within `reach`, when given), as close to `path` as the constraints allow. The returned
/// trajectory has `path`'s waypoint count when that suffices to keep the clearance between
/// waypoints, more otherwise.
pub fn refine(
    scene: &Scene,
    path: &Trajectory,
    params: &RefineParams,
    reach: Option<&Reach>,
) -> (Trajectory, Refinement) {
    let keepouts: Vec<Keepout> = scene.objects.iter().map(|object| keepout(object, params)).collect();
    let bounds = Bounds { table: &scene.table, reach };
    let mut refinement = Refinement {
        moved_max_m: 0.0,
        moved_mean_m: 0.0,
        iterations: 0,
        pushed_from: Vec::new(),
        pulled_into_reach: false,
        unresolved: None,
    };
    let (Some(start), Some(goal)) = (path.start(), path.goal()) else { return (path.clone(), refinement) };
    if let Some(reason) = blocked_endpoint(&start, &goal, &keepouts, params, reach) {
        refinement.unresolved = Some(reason);
        return (path.clone(), refinement);
    }
    if path_is_clear(path.waypoints(), &keepouts, 0.0) && bounds.contain(path.waypoints()) {
        return (path.clone(), refinement);
    }
    let count = dense_count(path, params);
    let reference = path.resample(count);
    let mut points = reference.waypoints().to_vec();
    // One flag per object, and the last for the reach.
    let mut pushed = vec![false; keepouts.len() + 1];
    let mut displacement = Vec::with_capacity(points.len());
    for iteration in 1..=params.max_iterations {
        smooth_displacement(&mut points, reference.waypoints(), &mut displacement);
        let worst = project(&mut points, &keepouts, bounds, params, &mut pushed);
        refinement.iterations = iteration;
        if worst <= TOLERANCE_M {
            break;
        }
    }
    let dense = Trajectory::new(points);
    let refined = sparse_enough(&dense, path.len(), &keepouts, params.slack * 0.5);
    refinement.pulled_into_reach = pushed[keepouts.len()];
    let moved: Vec<f64> = dense.waypoints().iter().zip(reference.waypoints()).map(|(a, b)| planar(a, b)).collect();
    refinement.moved_max_m = moved.iter().copied().fold(0.0, f64::max);
    refinement.moved_mean_m = moved.iter().sum::<f64>() / moved.len().max(1) as f64;
    refinement.pushed_from =
        keepouts.iter().zip(&pushed).filter(|(_, pushed)| **pushed).map(|(k, _)| k.label.clone()).collect();
    if !path_is_clear(refined.waypoints(), &keepouts, params.slack) {
        refinement.unresolved = Some(format!(
            "no path between the start and goal keeps {} from {} (the objects leave no room)",
            format_cm(params.clearance_margin),
            quoted_list(&refinement.pushed_from)
        ));
    } else if let Some(outside) = reach.and_then(|reach| {
        refined.waypoints().iter().find(|p| reach.excess(p, 0.0) > TOLERANCE_M).map(|p| reach.describe(p))
    }) {
        refinement.unresolved =
            Some(format!("no path between the start and goal stays within the arm's reach: {outside}"));
    }
    (refined, refinement)
}

/// The smallest planar distance (m) from the path, followed along its segments, to the edge of
/// `object`, counting only the parts of the path below the object's top plus the margin.
/// `f64::INFINITY` when the whole path passes over it.
pub fn edge_clearance(path: &[Point3], object: &Object, margin: f64) -> f64 {
    let ceiling = object.height + margin;
    path.windows(2)
        .filter(|pair| pair[0][2].min(pair[1][2]) <= ceiling)
        .map(|pair| segment_distance(&pair[0], &pair[1], &object.position))
        .fold(f64::INFINITY, f64::min)
        - object.radius
}

/// The smallest planar distance (m) from the path, followed along its segments, to the edge of
/// `object`, whatever the heights (negative inside its disc).
pub fn planar_edge_clearance(path: &[Point3], object: &Object) -> f64 {
    edge_clearance(path, object, f64::INFINITY)
}

fn keepout(object: &Object, params: &RefineParams) -> Keepout {
    Keepout {
        label: object.label.clone(),
        centre: object.position,
        required: object.radius + params.keep_out_m(),
        ceiling: object.height + params.clearance_margin,
    }
}

/// Why the start or the goal already breaks the clearance or lies out of reach (they are never
/// moved).
fn blocked_endpoint(
    start: &Point3,
    goal: &Point3,
    keepouts: &[Keepout],
    params: &RefineParams,
    reach: Option<&Reach>,
) -> Option<String> {
    for (name, point) in [("start", start), ("goal", goal)] {
        if let Some(reach) = reach.filter(|reach| reach.excess(point, 0.0) > TOLERANCE_M) {
            return Some(format!("the path's {name} is out of the arm's reach: {}", reach.describe(point)));
        }
        for keepout in keepouts.iter().filter(|k| point[2] <= k.ceiling) {
            let distance = (point[0] - keepout.centre[0]).hypot(point[1] - keepout.centre[1]);
            let needed = keepout.required - params.slack;
            if distance < needed {
                return Some(format!(
                    "the {name} is {:.1} cm from the centre of '{}', which needs {:.1} cm",
                    distance * 100.0,
                    keepout.label,
                    needed * 100.0
                ));
            }
        }
    }
    None
}

/// Whether every segment below each object's ceiling keeps `required - slack_allowance`.
fn path_is_clear(points: &[Point3], keepouts: &[Keepout], slack_allowance: f64) -> bool {
    keepouts.iter().all(|keepout| {
        points.windows(2).filter(|pair| pair[0][2].min(pair[1][2]) <= keepout.ceiling).all(|pair| {
            hypot_at_least(segment_offset(&pair[0], &pair[1], &keepout.centre), keepout.required - slack_allowance)
        })
    })
}

fn dense_count(path: &Trajectory, params: &RefineParams) -> usize {
    let wanted = (path.arc_length() / params.spacing).ceil() as usize + 1;
    wanted.clamp(path.len().max(3), MAX_DENSE_POINTS)
}

/// Diffuses the displacement from `reference` along the path (ends fixed), so that pushes
/// spread into smooth bends; `displacement` is scratch space, reused between calls.
fn smooth_displacement(points: &mut [Point3], reference: &[Point3], displacement: &mut Vec<[f64; 2]>) {
    let last = points.len() - 1;
    for _ in 0..SMOOTHING_SWEEPS {
        displacement.clear();
        displacement.extend(points.iter().zip(reference).map(|(p, r)| [p[0] - r[0], p[1] - r[1]]));
        for i in 1..last {
            for axis in 0..2 {
                let average = 0.5 * (displacement[i - 1][axis] + displacement[i + 1][axis]);
                points[i][axis] = reference[i][axis] + 0.5 * (displacement[i][axis] + average);
            }
        }
    }
}

/// Moves every interior point out of every keep-out disc below its ceiling, onto the table and
/// into reach; returns the deepest violation found (m) and marks the objects (and, last, the
/// reach) that pushed.
fn project(
    points: &mut [Point3],
    keepouts: &[Keepout],
    bounds: Bounds<'_>,
    params: &RefineParams,
    pushed: &mut [bool],
) -> f64 {
    let last = points.len() - 1;
    let mut worst: f64 = 0.0;
    for i in 1..last {
        for (k, keepout) in keepouts.iter().enumerate() {
            if points[i][2] > keepout.ceiling {
                continue;
            }
            let offset = [points[i][0] - keepout.centre[0], points[i][1] - keepout.centre[1]];
            if hypot_at_least(offset, keepout.required) {
                continue;
            }
            let distance = offset[0].hypot(offset[1]);
            worst = worst.max(keepout.required - distance);
            pushed[k] = true;
            let direction = if distance > 1e-9 {
                [offset[0] / distance, offset[1] / distance]
            } else {
                path_normal(&points[i - 1], &points[i + 1])
            };
            points[i][0] = keepout.centre[0] + direction[0] * keepout.required;
            points[i][1] = keepout.centre[1] + direction[1] * keepout.required;
        }
        let inset = params.table_inset;
        // x and y only: the table's corners have two coordinates.
        for ((value, min), max) in points[i].iter_mut().zip(bounds.table.min).zip(bounds.table.max) {
            let clamped = value.clamp(min + inset, max - inset);
            worst = worst.max((clamped - *value).abs());
            *value = clamped;
        }
        if let Some(reach) = bounds.reach {
            let moved = reach.pull_in(&mut points[i], REACH_INSET_M);
            if moved > 0.0 {
                // Pulled to the inset line: only a point beyond the measured reach violates.
                worst = worst.max(moved - REACH_INSET_M);
                pushed[keepouts.len()] = true;
            }
        }
    }
    worst
}

fn path_normal(before: &Point3, after: &Point3) -> [f64; 2] {
    let along = [after[0] - before[0], after[1] - before[1]];
    let length = along[0].hypot(along[1]).max(1e-12);
    [-along[1] / length, along[0] / length]
}

/// The refined dense path with as few waypoints as keep the clearance between them (using at
/// most `slack_allowance` of the slack): `wanted` if that is enough, more otherwise (up to
/// every dense point).
fn sparse_enough(dense: &Trajectory, wanted: usize, keepouts: &[Keepout], slack_allowance: f64) -> Trajectory {
    let mut count = wanted.max(2);
    while count < dense.len() {
        let candidate = dense.resample(count);
        if path_is_clear(candidate.waypoints(), keepouts, slack_allowance) {
            return candidate;
        }
        count = (count * 3).div_ceil(2);
    }
    dense.clone()
}

/// Planar distance from `c` to the segment `a`–`b`.
fn segment_distance(a: &Point3, b: &Point3, c: &[f64; 2]) -> f64 {
    let offset = segment_offset(a, b, c);
    offset[0].hypot(offset[1])
}

/// Planar offset from the point of the segment `a`–`b` closest to `c` to `c`.
fn segment_offset(a: &Point3, b: &Point3, c: &[f64; 2]) -> [f64; 2] {
    let closest = closest_on_segment(&[a[0], a[1]], &[b[0], b[1]], c);
    [c[0] - closest[0], c[1] - closest[1]]
}

fn planar(a: &Point3, b: &Point3) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn format_cm(metres: f64) -> String {
    format!("{:.0} cm", metres * 100.0)
}

fn quoted_list(labels: &[String]) -> String {
    if labels.is_empty() {
        return "the table's edge".to_string();
    }
    labels.iter().map(|l| format!("'{l}'")).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Object;

    fn scene_with(objects: Vec<Object>) -> Scene {
        let mut scene = Scene::demo();
        scene.objects = objects;
        scene
    }

    fn cup(position: [f64; 2], radius: f64, height: f64) -> Object {
        Object { label: "cup".into(), position, radius, height }
    }

    fn straight(z: f64) -> Trajectory {
        Trajectory::new((0..9).map(|i| [0.35 + 0.3 * f64::from(i) / 8.0, 0.0, z]).collect())
    }

    #[test]
    fn a_path_through_an_object_keeps_the_margin_between_waypoints_with_its_ends_fixed() {
        let scene = scene_with(vec![cup([0.5, 0.01], 0.04, 0.3)]);
        let path = straight(0.2);
        let (refined, report) = refine(&scene, &path, &RefineParams::default(), None);
        assert!(report.moved() && report.unresolved.is_none(), "{report:?}");
        let clearance = edge_clearance(refined.waypoints(), &scene.objects[0], CLEARANCE_MARGIN_M);
        assert!(clearance >= CLEARANCE_MARGIN_M, "clearance {clearance}");
        assert_eq!(refined.start(), path.start());
        assert_eq!(refined.goal(), path.goal());
        assert!(report.moved_max_m > 0.05 && report.pushed_from == vec!["cup".to_string()], "{report:?}");
        assert!(refined.waypoints().iter().all(|p| scene.table.contains(p[0], p[1])));
    }

    #[test]
    fn a_path_that_keeps_the_margin_or_passes_over_the_top_is_left_alone() {
        let far = scene_with(vec![cup([0.5, 0.2], 0.04, 0.3)]);
        let (same, report) = refine(&far, &straight(0.2), &RefineParams::default(), None);
        assert_eq!(same, straight(0.2));
        assert!(!report.moved());
        let low = scene_with(vec![cup([0.5, 0.0], 0.04, 0.1)]);
        let (over, report) = refine(&low, &straight(0.2), &RefineParams::default(), None);
        assert_eq!(over, straight(0.2));
        assert!(!report.moved());
    }

    #[test]
    fn a_start_inside_the_margin_is_reported_not_moved() {
        let scene = scene_with(vec![cup([0.36, 0.0], 0.03, 0.3)]);
        let (same, report) = refine(&scene, &straight(0.2), &RefineParams::default(), None);
        assert_eq!(same, straight(0.2));
        let reason = report.unresolved.expect("a blocked start is reported");
        assert!(reason.contains("start") && reason.contains("'cup'"), "{reason}");
    }

    fn reach_to(max_radius: f64) -> Reach {
        Reach::new(vec![crate::reach::ReachRing { height: 0.2, min_radius: 0.3, max_radius }]).unwrap()
    }

    #[test]
    fn a_path_out_of_reach_is_pulled_in_and_an_endpoint_out_of_reach_is_reported() {
        let scene = scene_with(Vec::new());
        let bulge = Trajectory::new(
            (0..9)
                .map(|i| {
                    [0.5 + 0.3 * (f64::from(i) * std::f64::consts::FRAC_PI_8).sin(), -0.2 + 0.05 * f64::from(i), 0.2]
                })
                .collect(),
        );
        let reach = reach_to(0.75);
        let (refined, report) = refine(&scene, &bulge, &RefineParams::default(), Some(&reach));
        assert!(report.moved() && report.pulled_into_reach && report.unresolved.is_none(), "{report:?}");
        assert!(refined.waypoints().iter().all(|p| reach.excess(p, 0.0) == 0.0));
        assert_eq!((refined.start(), refined.goal()), (bulge.start(), bulge.goal()));
        assert!(report.summary().ends_with("to stay within the arm's reach"), "{}", report.summary());
        let (same, unchanged) = refine(&scene, &bulge, &RefineParams::default(), None);
        assert!(same == bulge && !unchanged.moved());
        let (_, blocked) = refine(&scene, &straight(0.2), &RefineParams::default(), Some(&reach_to(0.6)));
        let reason = blocked.unresolved.expect("a goal out of reach is reported");
        assert!(
            reason.contains("goal is out of the arm's reach") && reason.contains("0.65 m from the robot's base"),
            "{reason}"
        );
    }

    #[test]
    fn the_clearance_is_measured_along_segments_not_only_at_waypoints() {
        let object = cup([0.5, 0.0], 0.02, 0.3);
        let sparse = vec![[0.3, 0.0, 0.2], [0.7, 0.0, 0.2]];
        assert!((edge_clearance(&sparse, &object, CLEARANCE_MARGIN_M) + 0.02).abs() < 1e-12);
        assert!((planar_edge_clearance(&sparse, &object) + 0.02).abs() < 1e-12);
    }
}
