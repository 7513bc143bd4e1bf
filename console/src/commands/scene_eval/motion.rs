//! Judging height and speed commands: by the path's heights and its speed profile, matched to
//! the original's by planar arc length (a height or speed edit keeps the planar path).
//!
//! - Higher / lower about an object: the largest change of height in the asked sense within
//!   5 cm (beyond the path's closest approach) of the object's edge must exceed
//!   [`EFFECT_MARGIN_M`]; about the whole path, the median change over the middle 60 % of it.
//! - Slower / faster about an object: the mean speed within [`SPEED_NEAR_M`] (beyond the closest
//!   approach) of its edge must change by more than [`SPEED_CHANGE_MARGIN`] of the original's the
//!   asked way, and everywhere farther than [`SPEED_ELSEWHERE_M`] stay within that share of it;
//!   about the whole path, the mean over the whole path.

use reshaper::data::CommandClass;
use reshaper::motion::{SPEED_NEAR_M, values_at_lengths};
use reshaper::scene::CLEARANCE_MARGIN_M;
use reshaper::{Object, Scene, Trajectory};

use super::{EFFECT_MARGIN_M, Verdict, endpoints_kept, enters_disc};

/// How much a speed command must change the speed where it asks, as a share of the original's,
/// and how close to the original's the speed must stay elsewhere.
pub const SPEED_CHANGE_MARGIN: f64 = 0.10;
/// Beyond the closest approach plus this (m), a speed command about an object must leave the
/// speed as it was (its window plus the ramp out of it).
pub const SPEED_ELSEWHERE_M: f64 = SPEED_NEAR_M + 0.11;
/// How far (m) beyond the closest approach a height change about an object is looked for.
const HEIGHT_WINDOW_M: f64 = 0.05;

/// The path as a height or speed command changed it.
#[derive(Debug, Clone, Copy)]
pub struct Motion<'a> {
    /// The path.
    pub path: &'a Trajectory,
    /// Its speed factor per waypoint.
    pub speed: &'a [f64],
}

/// Planar cumulative arc length at each waypoint.
fn planar_lengths(path: &Trajectory) -> Vec<f64> {
    let mut total = 0.0;
    let points = path.waypoints();
    (0..points.len())
        .map(|i| {
            if i > 0 {
                total += (points[i][0] - points[i - 1][0]).hypot(points[i][1] - points[i - 1][1]);
            }
            total
        })
        .collect()
}

/// `values` (one per waypoint of `original`) at each waypoint of `edited`, by planar arc length.
fn carried(original: &Trajectory, values: &[f64], edited: &Trajectory) -> Vec<f64> {
    values_at_lengths(&planar_lengths(original), values, &planar_lengths(edited))
}

/// Which waypoints of `path` lie within `reach` (beyond the closest approach) of `object`'s edge.
fn within(path: &Trajectory, object: &Object, reach: f64) -> Vec<bool> {
    let edges: Vec<f64> = path.waypoints().iter().map(|p| object.clearance(p)).collect();
    let closest = edges.iter().copied().fold(f64::INFINITY, f64::min).max(0.0);
    edges.iter().map(|&d| d <= closest + reach).collect()
}

/// The lowest a path may go at `point`: the table's band, and above an object it passes over
/// that object's top plus the margin.
fn floor_at(scene: &Scene, point: &[f64; 3]) -> f64 {
    let over = scene.objects.iter().filter(|o| o.clearance(point) < CLEARANCE_MARGIN_M);
    over.map(|o| o.height + CLEARANCE_MARGIN_M).fold(scene.table.min_height, f64::max)
}

/// Judges a height or speed command's path against the original.
pub fn judge_motion(
    class: CommandClass,
    target: Option<&Object>,
    scene: &Scene,
    original: Motion<'_>,
    edited: Motion<'_>,
) -> Verdict {
    let (effect_m, possible) = if matches!(class, CommandClass::Higher | CommandClass::Lower) {
        height_effect(class, target, scene, original.path, edited.path)
    } else {
        (speed_effect(class, target, original, edited), true)
    };
    let margin =
        if matches!(class, CommandClass::Higher | CommandClass::Lower) { EFFECT_MARGIN_M } else { SPEED_CHANGE_MARGIN };
    Verdict {
        effect_m,
        semantic_ok: effect_m > margin,
        endpoints_ok: endpoints_kept(original.path, edited.path),
        entered_disc: enters_disc(edited.path, &scene.objects),
        possible,
    }
}

/// The height change in the asked sense (m), and whether the band and the objects leave room
/// for more than [`EFFECT_MARGIN_M`] of it.
fn height_effect(
    class: CommandClass,
    target: Option<&Object>,
    scene: &Scene,
    original: &Trajectory,
    edited: &Trajectory,
) -> (f64, bool) {
    let sign = if class == CommandClass::Lower { -1.0 } else { 1.0 };
    let heights: Vec<f64> = original.waypoints().iter().map(|p| p[2]).collect();
    let before = carried(original, &heights, edited);
    let points = edited.waypoints();
    let lengths = planar_lengths(edited);
    let total = lengths.last().copied().unwrap_or(0.0).max(1e-12);
    let asked: Vec<bool> = match target {
        Some(object) => within(edited, object, HEIGHT_WINDOW_M),
        None => lengths.iter().map(|s| (0.2..=0.8).contains(&(s / total))).collect(),
    };
    let mut changes: Vec<f64> =
        (0..points.len()).filter(|&i| asked[i]).map(|i| sign * (points[i][2] - before[i])).collect();
    let room = (0..points.len()).filter(|&i| asked[i]).map(|i| {
        let point = [points[i][0], points[i][1], before[i]];
        if sign > 0.0 { scene.table.max_height - before[i] } else { before[i] - floor_at(scene, &point) }
    });
    let possible = room.fold(f64::NEG_INFINITY, f64::max) > EFFECT_MARGIN_M;
    changes.sort_by(f64::total_cmp);
    let effect = match (target, changes.is_empty()) {
        (_, true) => 0.0,
        (Some(_), false) => changes[changes.len() - 1],
        (None, false) => changes[changes.len() / 2],
    };
    (effect, possible)
}

/// The speed change in the asked sense, as a share of the original's (0.45: 45 % slower for a
/// slower command); below zero when the speed elsewhere strayed more than the margin.
fn speed_effect(class: CommandClass, target: Option<&Object>, original: Motion<'_>, edited: Motion<'_>) -> f64 {
    let before = carried(original.path, original.speed, edited.path);
    let ratios: Vec<f64> = edited.speed.iter().zip(&before).map(|(s, b)| s / b.max(1e-9)).collect();
    let sign = if class == CommandClass::Slower { -1.0 } else { 1.0 };
    let (inside, outside): (Vec<bool>, Vec<bool>) = match target {
        Some(object) => (
            within(edited.path, object, SPEED_NEAR_M),
            within(edited.path, object, SPEED_ELSEWHERE_M).iter().map(|w| !w).collect(),
        ),
        None => (vec![true; ratios.len()], vec![false; ratios.len()]),
    };
    let near: Vec<f64> = ratios.iter().zip(&inside).filter(|(_, w)| **w).map(|(r, _)| *r).collect();
    if near.is_empty() {
        return 0.0;
    }
    let strayed = ratios.iter().zip(&outside).any(|(r, o)| *o && (r - 1.0).abs() > SPEED_CHANGE_MARGIN);
    let change = sign * (near.iter().sum::<f64>() / near.len() as f64 - 1.0);
    if strayed { change.min(-(SPEED_CHANGE_MARGIN + 1e-9)) } else { change }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn straight(z: f64, count: usize) -> Trajectory {
        Trajectory::new((0..count).map(|i| [0.1 + 0.8 * i as f64 / (count - 1) as f64, 0.0, z]).collect())
    }

    #[test]
    fn a_bump_over_an_object_counts_there_and_a_whole_path_lift_by_its_median() {
        let scene = Scene { objects: Vec::new(), ..Scene::demo() };
        let cup = Object { label: "cup".into(), position: [0.5, 0.1], radius: 0.03, height: 0.1 };
        let original = straight(0.2, 3);
        let bumped: Vec<[f64; 3]> = straight(0.2, 41)
            .waypoints()
            .iter()
            .map(|p| [p[0], p[1], if (p[0] - 0.5).abs() < 0.03 { 0.24 } else { 0.2 }])
            .collect();
        let bumped = Trajectory::new(bumped);
        let ones = [1.0; 41];
        let (before, after) = (Motion { path: &original, speed: &[1.0; 3] }, Motion { path: &bumped, speed: &ones });
        let verdict = judge_motion(CommandClass::Higher, Some(&cup), &scene, before, after);
        assert!(verdict.semantic_ok && (verdict.effect_m - 0.04).abs() < 1e-9, "{verdict:?}");
        let verdict = judge_motion(CommandClass::Higher, None, &scene, before, after);
        assert!(!verdict.semantic_ok && verdict.effect_m.abs() < 1e-9, "{verdict:?}");
        let verdict = judge_motion(CommandClass::Lower, Some(&cup), &scene, before, after);
        assert!(!verdict.semantic_ok, "{verdict:?}");
    }

    #[test]
    fn slowing_near_an_object_counts_only_when_the_rest_keeps_its_speed() {
        let scene = Scene { objects: Vec::new(), ..Scene::demo() };
        let cup = Object { label: "cup".into(), position: [0.5, 0.1], radius: 0.03, height: 0.1 };
        let original = straight(0.2, 3);
        let dense = straight(0.2, 41);
        let near: Vec<f64> = dense.waypoints().iter().map(|p| if cup.clearance(p) < 0.2 { 0.6 } else { 1.0 }).collect();
        let before = Motion { path: &original, speed: &[1.0; 3] };
        let verdict =
            judge_motion(CommandClass::Slower, Some(&cup), &scene, before, Motion { path: &dense, speed: &near });
        assert!(verdict.semantic_ok && (verdict.effect_m - 0.4).abs() < 1e-9, "{verdict:?}");
        let everywhere = vec![0.6; 41];
        let verdict =
            judge_motion(CommandClass::Slower, Some(&cup), &scene, before, Motion { path: &dense, speed: &everywhere });
        assert!(!verdict.semantic_ok, "{verdict:?}");
        let verdict =
            judge_motion(CommandClass::Slower, None, &scene, before, Motion { path: &dense, speed: &everywhere });
        assert!(verdict.semantic_ok, "{verdict:?}");
        let verdict =
            judge_motion(CommandClass::Faster, None, &scene, before, Motion { path: &dense, speed: &everywhere });
        assert!(!verdict.semantic_ok, "{verdict:?}");
    }
}
