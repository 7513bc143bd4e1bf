//! Height and speed edits: "go a bit higher over the bottle", "stay low", "slow down near the
//! glasses", "speed up".
//!
//! The intent probe reads the class (higher, lower, slower, faster) and the intensity; a command
//! that names an object acts near it, one that does not acts along the whole path. The edit is
//! one smooth channel per waypoint, found by the same optimiser for both channels: the desired
//! change (a raised-cosine window around the object, or the whole path with its ends held)
//! traded against CHOMP's smoothness metric (the sum of squared differences of successive
//! changes), with hard bounds — for height the table's height band and, where the path passes
//! over an object, the object's top plus the safety margin; for speed [`MIN_SPEED_FACTOR`] to
//! [`MAX_SPEED_FACTOR`]. The planar path is kept exactly; the path is subdivided so that
//! successive waypoints are at most [`MOTION_SPACING_M`] apart, every original waypoint kept.
//!
//! | intensity | height | slower | faster |
//! |---|---|---|---|
//! | "a bit" | 3 cm | × 0.75 | × 1.25 |
//! | plain | 6 cm | × 0.55 | × 1.5 |
//! | "much" | 10 cm | × 0.35 | × 2 |

use serde::{Deserialize, Serialize};

use crate::data::{Channel, CommandClass, Intensity};
use crate::scene::{CLEARANCE_MARGIN_M, Object, Scene};
use crate::trajectory::{Point3, Trajectory, distance};

/// Largest distance (m) between successive waypoints of an edited path.
pub const MOTION_SPACING_M: f64 = 0.02;
/// Slowest speed factor a path may have (of the robot's default speed).
pub const MIN_SPEED_FACTOR: f64 = 0.2;
/// Fastest speed factor a path may ask for (the time parameterisation caps it where the
/// robot's limits bind).
pub const MAX_SPEED_FACTOR: f64 = 2.0;
/// How far (m) beyond the path's closest approach to a named object a speed change reaches.
pub const SPEED_NEAR_M: f64 = 0.10;
/// The least height change (m) in the asked sense that counts as doing a height command (the
/// generator's samples make at least it, the dataset evaluation asks for it).
pub const HEIGHT_EFFECT_M: f64 = 0.01;
/// The least change of a speed factor, as a share of the original's, in the asked sense that
/// counts as doing a speed command.
pub const SPEED_EFFECT: f64 = 0.10;
/// How far (m) beyond the path's closest approach to a named object a height change is whole.
const HEIGHT_NEAR_M: f64 = 0.05;
/// Width (m) of the raised-cosine ramp at the edge of a window.
const WINDOW_RAMP_M: f64 = 0.06;
/// Arc length (m) over which a whole-path height change ramps up from each fixed end.
const END_RAMP_M: f64 = 0.10;
/// Extra height (m) kept above an object's top plus the margin, so replanning never lands on it.
const HEIGHT_SLACK_M: f64 = 0.005;
/// Weight of the smoothness term against the desired change (per waypoint).
const SMOOTHNESS: f64 = 2.0;
/// Sweeps of the projected Gauss-Seidel solve.
const SWEEPS: usize = 300;

/// The height change (m) of an intensity.
pub fn height_change_m(intensity: Intensity) -> f64 {
    match intensity {
        Intensity::ABit => 0.03,
        Intensity::Normal => 0.06,
        Intensity::Much => 0.10,
    }
}

/// The speed factor of a slower or faster command at an intensity.
pub fn speed_factor(class: CommandClass, intensity: Intensity) -> f64 {
    let faster = class == CommandClass::Faster;
    match intensity {
        Intensity::ABit if faster => 1.25,
        Intensity::Normal if faster => 1.5,
        Intensity::Much if faster => 2.0,
        Intensity::ABit => 0.75,
        Intensity::Normal => 0.55,
        Intensity::Much => 0.35,
    }
}

/// Heights (m) and speed factors, one each per waypoint of a path.
pub type Profile<'a> = (&'a [f64], &'a [f64]);

/// The change a height or speed command of `class` makes from `before` to `after` at each
/// waypoint, in the asked sense and in units of its least effect ([`HEIGHT_EFFECT_M`],
/// [`SPEED_EFFECT`] of the speed there): 1.0 or more does the command there, a negative value
/// goes the other way. `None` for a planar class.
pub fn effect_changes(class: CommandClass, before: Profile<'_>, after: Profile<'_>) -> Option<Vec<f64>> {
    let sign = if matches!(class, CommandClass::Lower | CommandClass::Slower) { -1.0 } else { 1.0 };
    let changes: Vec<f64> = match class.channel() {
        Channel::Height => before.0.iter().zip(after.0).map(|(a, b)| (b - a) / HEIGHT_EFFECT_M).collect(),
        Channel::Speed => before.1.iter().zip(after.1).map(|(a, b)| (b / a - 1.0) / SPEED_EFFECT).collect(),
        Channel::Plane => return None,
    };
    Some(changes.into_iter().map(|c| sign * c).collect())
}

/// A command's effect from `before` to `after` at its best waypoint ([`effect_changes`]): 1.0
/// or more does the command; `None` for a planar class.
pub fn motion_effect(class: CommandClass, before: Profile<'_>, after: Profile<'_>) -> Option<f64> {
    effect_changes(class, before, after).map(|changes| changes.into_iter().fold(f64::NEG_INFINITY, f64::max))
}

/// `heights` (m, one per waypoint of `path`, such as a model's) held inside the bounds a height
/// edit keeps: the table's band and, over an object the path passes over, its top plus the
/// margin; the ends keep the path's own heights.
pub fn bounded_heights(scene: &Scene, path: &[Point3], heights: &[f64]) -> Vec<f64> {
    let (floor, ceiling, _) = height_bounds(scene, path);
    let last = path.len().saturating_sub(1);
    heights
        .iter()
        .enumerate()
        .map(|(i, &z)| {
            let own = path[i][2];
            if i == 0 || i == last { own } else { z.clamp(floor[i].min(own), ceiling[i].max(own)) }
        })
        .collect()
}

/// `speeds` (such as a model's) within [`MIN_SPEED_FACTOR`] to [`MAX_SPEED_FACTOR`].
pub fn bounded_speeds(speeds: &[f64]) -> Vec<f64> {
    speeds.iter().map(|s| s.clamp(MIN_SPEED_FACTOR, MAX_SPEED_FACTOR)).collect()
}

/// What a height or speed edit did, for the operator and the log.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MotionEdit {
    /// Higher, lower, slower or faster.
    pub class: CommandClass,
    /// How strongly it was asked.
    pub intensity: Intensity,
    /// The object it acts near (`None`: the whole path).
    pub target: Option<String>,
    /// Height: the largest change in the asked sense (m, positive is as asked). Speed: the
    /// factor asked for in the window.
    pub amount: f64,
    /// What the intensity asks for (m for height, the factor for speed).
    pub asked: f64,
    /// How far (m) from the object's edge the change reaches, for a named object.
    pub within_m: Option<f64>,
    /// Why the change is smaller than asked, when it is.
    pub limited: Option<String>,
    /// How the reshaping transformer's own edit measured, for a motion checkpoint.
    #[serde(default)]
    pub model: Option<ModelMotion>,
}

/// How a motion transformer's own height or speed edit measured against the command.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModelMotion {
    /// The share of the least effect ([`effect_changes`]) its edit made, at its best waypoint
    /// near an object or on average along the whole path: 1.0 or more does the command, a
    /// negative share went the other way.
    pub effect: f64,
    /// The optimiser's edit measured the same way.
    #[serde(default)]
    pub optimiser_effect: f64,
    /// Whether, about an object, it left the path alone where the optimiser's edit changes
    /// nothing (always true for the whole path).
    #[serde(default = "yes")]
    pub local: bool,
    /// Whether the optimiser's edit replaced it: it went the other way, fell short of the least
    /// effect, made less than half of what the optimiser's makes, or was not local.
    pub replaced: bool,
}

/// True, for records made before a field existed.
fn yes() -> bool {
    true
}

impl MotionEdit {
    /// What a command of `class` at `intensity` about `target` (a scene index) asks for, before
    /// the edit: nothing done yet and no limit.
    fn asked(
        scene: &Scene,
        (class, intensity): (CommandClass, Intensity),
        target: Option<usize>,
        asked: f64,
        within_m: Option<f64>,
    ) -> MotionEdit {
        let target = target.and_then(|i| scene.objects.get(i)).map(|o| o.label.clone());
        MotionEdit { class, intensity, target, amount: 0.0, asked, within_m, limited: None, model: None }
    }

    /// One line for the operator when the optimiser's edit replaced the model's.
    pub fn model_note(&self) -> Option<String> {
        let model = self.model.filter(|m| m.replaced)?;
        let channel = if self.class.channel() == Channel::Height { "height" } else { "speed" };
        let percent = |share: f64| format!("{:.0} %", share * 100.0);
        let how = if model.effect < 0.0 {
            format!("went the other way ({} of the least change that counts)", percent(model.effect))
        } else if model.effect < 1.0 {
            format!("was too small ({} of the least change that counts)", percent(model.effect))
        } else if !model.local {
            "also changed the path away from the object, where the optimiser's edit changes nothing".to_string()
        } else {
            format!(
                "made less than half of the optimiser's change ({} against {} of the least change that counts)",
                percent(model.effect),
                percent(model.optimiser_effect)
            )
        };
        Some(format!("the model's {channel} edit {how}; the optimiser's edit, which the model imitates, is used"))
    }

    /// One line for the operator: "up to 6.0 cm higher over the wine bottle", "45 % slower
    /// within 10 cm of the crystal glasses".
    pub fn summary(&self) -> String {
        let place = |over: &str| match (&self.target, self.within_m) {
            (Some(label), Some(within)) if over == "within" => {
                format!(" within {:.0} cm of the {label}", within * 100.0)
            }
            (Some(label), _) => format!(" {over} the {label}"),
            (None, _) => " along the whole path".to_string(),
        };
        let text = match self.class {
            CommandClass::Higher => format!("up to {:.1} cm higher{}", self.amount * 100.0, place("over")),
            CommandClass::Lower => format!("up to {:.1} cm lower{}", self.amount * 100.0, place("over")),
            _ => {
                let percent = ((self.amount - 1.0) * 100.0).abs().round();
                let way = if self.amount < 1.0 { "slower" } else { "faster" };
                format!("{percent:.0} % {way}{}", place("within"))
            }
        };
        match &self.limited {
            Some(reason) => format!("{text} ({reason})"),
            None => text,
        }
    }
}

/// A path subdivided so that no two successive waypoints are more than `spacing` apart, with
/// every waypoint of `path` kept exactly; returns it with, for each new waypoint, the fractional
/// index into `path` it lies at.
pub fn subdivide(path: &Trajectory, spacing: f64) -> (Trajectory, Vec<f64>) {
    let points = path.waypoints();
    let mut dense = Vec::with_capacity(points.len());
    let mut at = Vec::with_capacity(points.len());
    for (index, pair) in points.windows(2).enumerate() {
        let parts = (distance(&pair[0], &pair[1]) / spacing).ceil().max(1.0) as usize;
        for part in 0..parts {
            let t = part as f64 / parts as f64;
            dense.push(std::array::from_fn(|k| pair[0][k] + (pair[1][k] - pair[0][k]) * t));
            at.push(index as f64 + t);
        }
    }
    if let Some(last) = points.last() {
        dense.push(*last);
        at.push((points.len() - 1) as f64);
    }
    (Trajectory::new(dense), at)
}

/// `values` (one per waypoint of a path) read at fractional waypoint indices, linearly.
pub fn values_at(values: &[f64], at: &[f64]) -> Vec<f64> {
    let Some(last) = values.len().checked_sub(1) else { return vec![1.0; at.len()] };
    at.iter()
        .map(|&position| {
            let position = position.clamp(0.0, last as f64);
            let low = position.floor() as usize;
            let high = (low + 1).min(last);
            let t = position - low as f64;
            values[low] + (values[high] - values[low]) * t
        })
        .collect()
}

/// `values` (one per point whose cumulative arc length from the start is `lengths`) at each arc
/// length of `at`, linearly between points and held at the ends.
pub fn values_at_lengths(lengths: &[f64], values: &[f64], at: &[f64]) -> Vec<f64> {
    if lengths.len() < 2 {
        return values_at(values, &vec![0.0; at.len()]);
    }
    let positions: Vec<f64> = at
        .iter()
        .map(|&s| {
            let i = lengths.partition_point(|&l| l < s).clamp(1, lengths.len() - 1);
            let (l0, l1) = (lengths[i - 1], lengths[i]);
            (i - 1) as f64 + if l1 > l0 { ((s - l0) / (l1 - l0)).clamp(0.0, 1.0) } else { 0.0 }
        })
        .collect();
    values_at(values, &positions)
}

/// A speed profile of `from` carried onto a path of `count` waypoints by arc-length fraction
/// (how a planar reshape keeps the speeds an earlier command asked for).
pub fn resample_profile(from: &[f64], count: usize) -> Vec<f64> {
    if from.len() < 2 || count < 2 {
        return vec![from.first().copied().unwrap_or(1.0); count];
    }
    let scale = (from.len() - 1) as f64 / (count - 1) as f64;
    values_at(from, &(0..count).map(|i| i as f64 * scale).collect::<Vec<_>>())
}

/// Raised-cosine weight in [0, 1]: 1 up to `full`, 0 from `full + ramp`.
fn window(value: f64, full: f64, ramp: f64) -> f64 {
    if value <= full {
        1.0
    } else if value >= full + ramp {
        0.0
    } else {
        0.5 * (1.0 + (std::f64::consts::PI * (value - full) / ramp).cos())
    }
}

/// Weights near `object`: whole within `near` of the path's closest approach to its edge;
/// returns them with how far (m) from the edge the whole part reaches.
fn near_object(path: &[Point3], object: &Object, near: f64) -> (Vec<f64>, f64) {
    let edges: Vec<f64> = path.iter().map(|p| object.clearance(p)).collect();
    let closest = edges.iter().copied().fold(f64::INFINITY, f64::min).max(0.0);
    let reach = closest + near;
    (edges.iter().map(|&d| window(d, reach, WINDOW_RAMP_M)).collect(), reach)
}

/// Weights that hold both ends of the path and are whole from [`END_RAMP_M`] of arc length in.
fn held_ends(path: &Trajectory) -> Vec<f64> {
    let lengths = path.cumulative_lengths();
    let total = lengths.last().copied().unwrap_or(0.0);
    let ramp = END_RAMP_M.min(0.3 * total).max(1e-9);
    lengths.iter().map(|&s| window(ramp - s.min(total - s), 0.0, ramp)).collect()
}

/// Minimises `Σ (x − desired)² + SMOOTHNESS Σ (x[i+1] − x[i])²` within `[lower, upper]` at
/// every waypoint, the first and last held at `desired`'s, by projected Gauss-Seidel (a convex
/// problem: the sweeps converge to its one minimum; sequential, so deterministic).
fn smooth_within(desired: &[f64], lower: &[f64], upper: &[f64]) -> Vec<f64> {
    let n = desired.len();
    let mut x: Vec<f64> = (0..n).map(|i| desired[i].clamp(lower[i], upper[i].max(lower[i]))).collect();
    if n < 3 {
        return x;
    }
    for _ in 0..SWEEPS {
        for i in 1..n - 1 {
            let value = (desired[i] + SMOOTHNESS * (x[i - 1] + x[i + 1])) / (1.0 + 2.0 * SMOOTHNESS);
            x[i] = value.clamp(lower[i], upper[i].max(lower[i]));
        }
    }
    x
}

/// The tool's height bounds at each waypoint: the table's band, and above every object the path
/// passes over (inside its disc plus the margin, above its top plus the margin) that top.
fn height_bounds(scene: &Scene, path: &[Point3]) -> (Vec<f64>, Vec<f64>, Vec<Option<usize>>) {
    let table = &scene.table;
    let mut lower = vec![table.min_height; path.len()];
    let mut holder = vec![None; path.len()];
    for (i, point) in path.iter().enumerate() {
        for (index, object) in scene.objects.iter().enumerate() {
            let over = object.height + CLEARANCE_MARGIN_M;
            // Every waypoint from which a segment could reach into the disc plus the margin.
            let inside = object.clearance(point) < CLEARANCE_MARGIN_M + MOTION_SPACING_M + HEIGHT_SLACK_M;
            if inside && point[2] >= over && over + HEIGHT_SLACK_M > lower[i] {
                lower[i] = (over + HEIGHT_SLACK_M).min(point[2]);
                holder[i] = Some(index);
            }
        }
    }
    (lower, vec![table.max_height; path.len()], holder)
}

/// Raises or lowers `path` (planar path kept, subdivided to [`MOTION_SPACING_M`]) as a higher or
/// lower command at `intensity` asks, near `target` (a scene index) or along the whole path.
/// Returns the edited path, the fractional original index of each of its waypoints, and what
/// was done.
pub fn edit_height(
    scene: &Scene,
    path: &Trajectory,
    class: CommandClass,
    intensity: Intensity,
    target: Option<usize>,
) -> (Trajectory, Vec<f64>, MotionEdit) {
    let (dense, at) = subdivide(path, MOTION_SPACING_M);
    let points = dense.waypoints();
    let sign = if class == CommandClass::Lower { -1.0 } else { 1.0 };
    let asked = height_change_m(intensity);
    let ends = held_ends(&dense);
    let (weights, within) = match target.and_then(|i| scene.objects.get(i)) {
        Some(object) => {
            let (near, reach) = near_object(points, object, HEIGHT_NEAR_M);
            (near.iter().zip(&ends).map(|(a, b)| a * b).collect(), Some(reach))
        }
        None => (ends, None),
    };
    // The change is smoothed, not the heights: an original's own height profile is kept.
    let desired: Vec<f64> = weights.iter().map(|w| sign * asked * w).collect();
    let (floor, ceiling, holder) = height_bounds(scene, points);
    // A path already outside the band is not moved further out by the bounds.
    let mut lower: Vec<f64> = points.iter().zip(&floor).map(|(p, f)| (f - p[2]).min(0.0)).collect();
    let mut upper: Vec<f64> = points.iter().zip(&ceiling).map(|(p, c)| (c - p[2]).max(0.0)).collect();
    let last = points.len() - 1;
    for end in [0, last] {
        (lower[end], upper[end]) = (0.0, 0.0);
    }
    let changes = smooth_within(&desired, &lower, &upper);
    let edited: Vec<Point3> = points.iter().zip(&changes).map(|(p, dz)| [p[0], p[1], p[2] + dz]).collect();
    let amount = changes.iter().map(|dz| sign * dz).fold(0.0, f64::max);
    let limited = (amount < 0.9 * asked).then(|| height_limit(scene, &weights, &holder, class));
    let edit = MotionEdit { amount, limited, ..MotionEdit::asked(scene, (class, intensity), target, asked, within) };
    (Trajectory::new(edited), at, edit)
}

/// Why a height change came out smaller than asked.
fn height_limit(scene: &Scene, weights: &[f64], holder: &[Option<usize>], class: CommandClass) -> String {
    if class == CommandClass::Higher {
        return format!("the table's height band ends at {:.0} cm", scene.table.max_height * 100.0);
    }
    let held_by = holder.iter().zip(weights).filter(|(_, w)| **w > 0.0).find_map(|(h, _)| *h);
    match held_by.and_then(|i| scene.objects.get(i)) {
        Some(object) => format!(
            "the path passes over the {}, whose top with the margin is at {:.0} cm",
            object.label,
            (object.height + CLEARANCE_MARGIN_M) * 100.0
        ),
        None => format!("the table's height band starts at {:.0} cm", scene.table.min_height * 100.0),
    }
}

/// Scales the speed profile `speeds` (one factor per waypoint of `path`) as a slower or faster
/// command at `intensity` asks, near `target` (a scene index: within [`SPEED_NEAR_M`] of the
/// path's closest approach to its edge) or along the whole path. `path` should be subdivided
/// (see [`subdivide`]) so the window has waypoints to act on.
pub fn edit_speed(
    scene: &Scene,
    path: &Trajectory,
    speeds: &[f64],
    class: CommandClass,
    intensity: Intensity,
    target: Option<usize>,
) -> (Vec<f64>, MotionEdit) {
    let points = path.waypoints();
    let asked = speed_factor(class, intensity);
    let (weights, within) = match target.and_then(|i| scene.objects.get(i)) {
        Some(object) => {
            let (near, reach) = near_object(points, object, SPEED_NEAR_M);
            (near, Some(reach))
        }
        None => (vec![1.0; points.len()], None),
    };
    let current = resample_profile(speeds, points.len());
    // The multiplier is smoothed, not the speeds: an earlier command's profile is kept.
    let desired: Vec<f64> = weights.iter().map(|w| 1.0 + (asked - 1.0) * w).collect();
    let lower: Vec<f64> = current.iter().map(|s| MIN_SPEED_FACTOR / s).collect();
    let upper: Vec<f64> = current.iter().map(|s| MAX_SPEED_FACTOR / s).collect();
    let multipliers = if target.is_some() {
        smooth_within(&desired, &lower, &upper)
    } else {
        // The ends of a whole-path change are not held: the robot starts and stops at rest.
        desired.iter().zip(lower.iter().zip(&upper)).map(|(m, (lo, hi))| m.clamp(*lo, *hi)).collect()
    };
    // A multiplier at its bound times the speed can round past the bound (0.19999999999999998).
    let profile: Vec<f64> = bounded_speeds(&current.iter().zip(&multipliers).map(|(s, m)| s * m).collect::<Vec<_>>());
    let ratios = multipliers.iter().zip(&weights).filter(|(_, w)| **w >= 1.0).map(|(m, _)| *m);
    let amount =
        if class == CommandClass::Slower { ratios.fold(f64::INFINITY, f64::min) } else { ratios.fold(0.0, f64::max) };
    let amount = if amount.is_finite() && amount > 0.0 { amount } else { 1.0 };
    let limited = ((amount - asked).abs() > 0.02)
        .then(|| format!("speeds stay between {MIN_SPEED_FACTOR:.1} and {MAX_SPEED_FACTOR:.1} times the default"));
    let edit = MotionEdit { amount, limited, ..MotionEdit::asked(scene, (class, intensity), target, asked, within) };
    (profile, edit)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Scene {
        Scene::demo()
    }

    fn glasses(scene: &Scene) -> usize {
        scene.objects.iter().position(|o| o.label == "crystal glasses").expect("the demo has glasses")
    }

    #[test]
    fn subdividing_keeps_every_waypoint_and_the_spacing() {
        let path = scene().trajectory().cloned().expect("the demo has a path");
        let (dense, at) = subdivide(&path, MOTION_SPACING_M);
        assert!(dense.waypoints().windows(2).all(|w| distance(&w[0], &w[1]) <= MOTION_SPACING_M + 1e-12));
        for (index, point) in path.waypoints().iter().enumerate() {
            let position = at.iter().position(|&a| a == index as f64).expect("kept");
            assert_eq!(dense.waypoints()[position], *point);
        }
        assert_eq!(values_at(&[1.0, 3.0], &[0.5]), vec![2.0]);
    }

    #[test]
    fn higher_over_an_object_raises_the_path_there_and_keeps_the_ends_and_the_plane() {
        let scene = scene();
        let path = scene.trajectory().cloned().expect("a path");
        let (edited, _, edit) =
            edit_height(&scene, &path, CommandClass::Higher, Intensity::Normal, Some(glasses(&scene)));
        let (dense, _) = subdivide(&path, MOTION_SPACING_M);
        assert_eq!(edited.start(), path.start());
        assert_eq!(edited.goal(), path.goal());
        let lifts: Vec<f64> = edited.waypoints().iter().zip(dense.waypoints()).map(|(a, b)| a[2] - b[2]).collect();
        assert!(lifts.iter().all(|&l| l >= -1e-9), "{lifts:?}");
        assert!((edit.amount - 0.06).abs() < 0.005, "{edit:?}");
        assert!(edited.waypoints().iter().zip(dense.waypoints()).all(|(a, b)| a[0] == b[0] && a[1] == b[1]));
        let object = &scene.objects[glasses(&scene)];
        let far = edited.waypoints().iter().zip(&lifts).filter(|(p, _)| object.clearance(p) > 0.25);
        assert!(far.clone().count() > 0 && far.into_iter().all(|(_, l)| *l < 1e-3));
        assert!(edit.summary().starts_with("up to 6.0 cm higher over the crystal glasses"), "{}", edit.summary());
    }

    #[test]
    fn an_edit_keeps_the_original_s_own_height_profile_away_from_the_object() {
        let scene = scene();
        let zigzag: Vec<Point3> =
            (0..41).map(|i| [0.3 + 0.016 * f64::from(i), -0.35, 0.2 + 0.03 * f64::from(i % 2)]).collect();
        let path = Trajectory::new(zigzag);
        let bottle = scene.objects.iter().position(|o| o.label == "wine bottle").expect("a bottle");
        let (edited, _, edit) = edit_height(&scene, &path, CommandClass::Higher, Intensity::Much, Some(bottle));
        assert!(edit.amount > 0.09, "{edit:?}");
        let object = &scene.objects[bottle];
        let (dense, _) = subdivide(&path, MOTION_SPACING_M);
        let far: Vec<(&Point3, &Point3)> =
            dense.waypoints().iter().zip(edited.waypoints()).filter(|(p, _)| object.clearance(p) > 0.25).collect();
        assert!(far.len() >= 8, "{}", far.len());
        for (before, after) in far {
            assert!((after[2] - before[2]).abs() < 1e-6, "{before:?} -> {after:?}");
        }
    }

    #[test]
    fn lower_never_goes_below_the_band_or_into_an_object_it_passes_over() {
        let mut scene = scene();
        scene.table.min_height = 0.18;
        let path = scene.trajectory().cloned().expect("a path");
        let (edited, _, edit) = edit_height(&scene, &path, CommandClass::Lower, Intensity::Much, None);
        assert!(edited.waypoints().iter().all(|p| p[2] >= 0.18 - 1e-9));
        assert!(edit.limited.as_deref().is_some_and(|l| l.contains("18 cm")), "{edit:?}");
        let phone = scene.objects.iter().find(|o| o.label == "cellphone").expect("a phone").clone();
        for p in edited.waypoints() {
            if phone.clearance(p) < CLEARANCE_MARGIN_M {
                assert!(p[2] >= phone.height + CLEARANCE_MARGIN_M, "{p:?}");
            }
        }
    }

    #[test]
    fn slower_near_an_object_slows_only_there_and_smoothly() {
        let scene = scene();
        let path = scene.trajectory().cloned().expect("a path");
        let (dense, _) = subdivide(&path, MOTION_SPACING_M);
        let ones = vec![1.0; dense.len()];
        let target = glasses(&scene);
        let (profile, edit) = edit_speed(&scene, &dense, &ones, CommandClass::Slower, Intensity::Normal, Some(target));
        let object = &scene.objects[target];
        let reach = edit.within_m.expect("a window");
        for (point, &factor) in dense.waypoints().iter().zip(&profile) {
            let edge = object.clearance(point);
            if edge <= reach - 0.02 {
                assert!(factor < 0.7, "{edge} {factor}");
            }
            if edge >= reach + WINDOW_RAMP_M + 0.05 {
                assert!((factor - 1.0).abs() < 0.05, "{edge} {factor}");
            }
        }
        assert!(profile.windows(2).all(|w| (w[1] - w[0]).abs() < 0.15), "{profile:?}");
        assert!(edit.summary().contains("% slower within"), "{}", edit.summary());
        let (faster, edit) = edit_speed(&scene, &dense, &profile, CommandClass::Faster, Intensity::Much, None);
        assert!(faster.iter().zip(&profile).all(|(f, p)| (f / p - 2.0).abs() < 1e-9 || *f == MAX_SPEED_FACTOR));
        assert_eq!(edit.summary(), "100 % faster along the whole path");
        assert_eq!(resample_profile(&[1.0, 0.5, 1.0], 5), vec![1.0, 0.75, 0.5, 0.75, 1.0]);
    }

    #[test]
    fn speeds_held_at_a_bound_stay_inside_it_after_more_edits() {
        let scene = scene();
        let path = scene.trajectory().cloned().expect("a path");
        let (dense, _) = subdivide(&path, MOTION_SPACING_M);
        let mut profile = vec![1.0; dense.len()];
        let target = Some(glasses(&scene));
        for (class, target) in [
            (CommandClass::Slower, target),
            (CommandClass::Slower, target),
            (CommandClass::Slower, None),
            (CommandClass::Faster, None),
            (CommandClass::Slower, target),
            (CommandClass::Slower, None),
        ] {
            profile = edit_speed(&scene, &dense, &profile, class, Intensity::Much, target).0;
            let bad = profile.iter().find(|s| !(MIN_SPEED_FACTOR..=MAX_SPEED_FACTOR).contains(*s));
            assert!(bad.is_none(), "{class:?} {bad:?}");
        }
    }
}
