//! The follow step of height and speed commands: a motion transformer's change of the command's
//! channel, carried onto the subdivided original and held inside the edit's bounds, is kept when
//! it does what the command asks as the optimiser's edit ([`crate::motion`]) is judged — at
//! least the least effect that counts and half of the optimiser's, near the object (its best
//! waypoint) or along the whole path (its mean), and about an object no more than the least
//! effect where the optimiser's edit changes nothing. Otherwise the optimiser's edit, which the
//! model imitates, is the proposal, and the edit says so. Without a model it is the proposal.

use crate::data::{Channel, CommandClass, Intensity};
use crate::frame::channel_to_speed;
use crate::motion::{
    HEIGHT_EFFECT_M, MOTION_SPACING_M, ModelMotion, MotionEdit, Profile, SPEED_EFFECT, bounded_heights, bounded_speeds,
    edit_height, edit_speed, effect_changes, subdivide, values_at, values_at_lengths,
};
use crate::scene::Scene;
use crate::trajectory::Trajectory;

/// A height or speed command as the probes read it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionCommand {
    /// Higher, lower, slower or faster.
    pub class: CommandClass,
    /// How strongly.
    pub intensity: Intensity,
    /// The object it is about (a scene index; `None`: the whole path).
    pub target: Option<usize>,
}

/// A motion transformer's reading of one path: the channels it read and wrote (x, y, height,
/// speed channel per waypoint, flat) and the frame's model units per metre.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelChannels {
    /// What it read.
    pub input: Vec<f32>,
    /// What it wrote.
    pub output: Vec<f32>,
    /// Model units per metre of its frame.
    pub model_per_metre: f64,
}

/// The proposal of `command` on `trajectory` (with `speeds`, one factor per waypoint): the
/// planar path kept and subdivided, with its heights and speeds, and what was done.
pub fn follow_motion(
    scene: &Scene,
    trajectory: &Trajectory,
    speeds: &[f64],
    command: MotionCommand,
    model: Option<&ModelChannels>,
) -> (Trajectory, Vec<f64>, MotionEdit) {
    let MotionCommand { class, intensity, target } = command;
    let (dense, at) = subdivide(trajectory, MOTION_SPACING_M);
    let carried = values_at(speeds, &at);
    let optimised = if class.channel() == Channel::Height {
        let (path, _, edit) = edit_height(scene, trajectory, class, intensity, target);
        (path, carried.clone(), edit)
    } else {
        let (profile, edit) = edit_speed(scene, &dense, &carried, class, intensity, target);
        (dense.clone(), profile, edit)
    };
    match model {
        Some(model) => {
            prefer_model(class, (&dense, &carried), carried_onto(scene, model, (&dense, &carried)), optimised)
        }
        None => optimised,
    }
}

/// The model's heights (m) and speed factors on `dense` (the subdivided original, with
/// `dense_speeds`): its change at its waypoints carried onto `dense` by planar arc-length
/// fraction, then held inside the edit's bounds.
fn carried_onto(scene: &Scene, model: &ModelChannels, (dense, dense_speeds): Profile3<'_>) -> (Vec<f64>, Vec<f64>) {
    let rows = model.input.chunks_exact(4).zip(model.output.chunks_exact(4));
    let (height_changes, speed_ratios): (Vec<f64>, Vec<f64>) = rows
        .map(|(was, now)| {
            let height = f64::from(now[2] - was[2]) / model.model_per_metre;
            (height, channel_to_speed(f64::from(now[3])) / channel_to_speed(f64::from(was[3])))
        })
        .unzip();
    let count = height_changes.len();
    let fractions: Vec<f64> = (0..count).map(|i| i as f64 / (count.max(2) - 1) as f64).collect();
    let along = planar_fractions(dense);
    let heights_changed = values_at_lengths(&fractions, &height_changes, &along);
    let ratios = values_at_lengths(&fractions, &speed_ratios, &along);
    let points = dense.waypoints();
    let heights: Vec<f64> = points.iter().zip(&heights_changed).map(|(p, dz)| p[2] + dz).collect();
    let speeds: Vec<f64> = dense_speeds.iter().zip(&ratios).map(|(s, r)| s * r).collect();
    (bounded_heights(scene, points, &heights), bounded_speeds(&speeds))
}

/// A subdivided path with its speed factors.
type Profile3<'a> = (&'a Trajectory, &'a [f64]);

/// The planar arc-length fraction (0 at the start, 1 at the goal) of each waypoint of `path`.
pub fn planar_fractions(path: &Trajectory) -> Vec<f64> {
    let points = path.waypoints();
    let mut lengths = Vec::with_capacity(points.len());
    let mut total = 0.0;
    for (i, point) in points.iter().enumerate() {
        if i > 0 {
            total += (point[0] - points[i - 1][0]).hypot(point[1] - points[i - 1][1]);
        }
        lengths.push(total);
    }
    lengths.iter().map(|l| if total > 0.0 { l / total } else { 0.0 }).collect()
}

/// The model's edit of the command's channel (`heights` or `speeds` on the subdivided original
/// `dense` with `dense_speeds`) when it does what `class` asks as the `optimised` edit is judged
/// (see the module), else the optimised edit; the edit says which was kept.
fn prefer_model(
    class: CommandClass,
    (dense, dense_speeds): Profile3<'_>,
    (heights, speeds): (Vec<f64>, Vec<f64>),
    optimised: (Trajectory, Vec<f64>, MotionEdit),
) -> (Trajectory, Vec<f64>, MotionEdit) {
    let points = dense.waypoints();
    let original_heights: Vec<f64> = points.iter().map(|p| p[2]).collect();
    let (model_heights, model_speeds) = match class.channel() {
        Channel::Height => (heights, dense_speeds.to_vec()),
        _ => (original_heights.clone(), speeds),
    };
    let (path, optimised_speeds, edit) = optimised;
    let optimised_heights: Vec<f64> = path.waypoints().iter().map(|p| p[2]).collect();
    let before = (original_heights.as_slice(), dense_speeds);
    let changes = |after: Profile<'_>| effect_changes(class, before, after).unwrap_or_default();
    let (model, teacher) = (changes((&model_heights, &model_speeds)), changes((&optimised_heights, &optimised_speeds)));
    let whole_path = edit.target.is_none();
    let measure = |c: &[f64]| {
        if whole_path {
            c.iter().sum::<f64>() / c.len().max(1) as f64
        } else {
            c.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        }
    };
    let model_effect = measure(&model);
    let untouched = teacher.iter().map(|c| c.abs()).fold(0.0, f64::max) * 0.05;
    let local = whole_path || model.iter().zip(&teacher).all(|(m, t)| t.abs() > untouched || m.abs() <= 1.0);
    let optimiser_effect = measure(&teacher);
    let kept = local && model_effect >= 1.0 && model_effect >= 0.5 * optimiser_effect;
    let measured = |replaced| Some(ModelMotion { effect: model_effect, optimiser_effect, local, replaced });
    if !kept {
        let model = measured(true);
        return (path, optimised_speeds, MotionEdit { model, ..edit });
    }
    // What the summary reports: the largest change near an object, the mean along the whole path.
    let reported = if whole_path { model_effect } else { model.iter().copied().fold(f64::NEG_INFINITY, f64::max) };
    let amount = match class.channel() {
        Channel::Height => reported * HEIGHT_EFFECT_M,
        _ => 1.0 + (reported * SPEED_EFFECT).copysign(edit.asked - 1.0),
    };
    let model = measured(false);
    let path = Trajectory::new(points.iter().zip(&model_heights).map(|(p, z)| [p[0], p[1], *z]).collect());
    (path, model_speeds, MotionEdit { amount, limited: None, model, ..edit })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glasses_edit() -> (Scene, Trajectory, (Trajectory, Vec<f64>, MotionEdit)) {
        let scene = Scene::demo();
        let trajectory = scene.trajectory().expect("the demo has waypoints").clone();
        let glasses = scene.objects.iter().position(|o| o.label == "crystal glasses");
        let (path, _, edit) = edit_height(&scene, &trajectory, CommandClass::Higher, Intensity::Normal, glasses);
        let speeds = vec![1.0; path.len()];
        (scene, trajectory, (path, speeds, edit))
    }

    #[test]
    fn a_model_edit_that_does_what_the_optimiser_s_does_is_kept_and_one_that_does_nothing_is_replaced() {
        let (_, trajectory, optimised) = glasses_edit();
        let (dense, _) = subdivide(&trajectory, MOTION_SPACING_M);
        let ones = vec![1.0; dense.len()];
        let heights = |path: &Trajectory| path.waypoints().iter().map(|p| p[2]).collect::<Vec<_>>();
        let copy = (heights(&optimised.0), ones.clone());
        let (_, _, kept) = prefer_model(CommandClass::Higher, (&dense, &ones), copy, optimised.clone());
        assert_eq!(kept.model.map(|m| m.replaced), Some(false), "{kept:?}");
        assert!((kept.amount - optimised.2.amount).abs() < 1e-9);
        let nothing = (heights(&dense), ones.clone());
        let (path, _, replaced) = prefer_model(CommandClass::Higher, (&dense, &ones), nothing, optimised.clone());
        assert!(replaced.model.is_some_and(|m| m.replaced && m.effect == 0.0 && m.local), "{replaced:?}");
        assert_eq!(path, optimised.0);
        assert!(replaced.model_note().is_some_and(|note| note.contains("too small")));
    }

    #[test]
    fn a_model_edit_about_an_object_that_moves_the_whole_path_is_replaced() {
        let (scene, trajectory, optimised) = glasses_edit();
        let (dense, _) = subdivide(&trajectory, MOTION_SPACING_M);
        let ones = vec![1.0; dense.len()];
        let raised: Vec<f64> = dense.waypoints().iter().map(|p| p[2] + 0.06).collect();
        let everywhere = (bounded_heights(&scene, dense.waypoints(), &raised), ones.clone());
        let (_, _, edit) = prefer_model(CommandClass::Higher, (&dense, &ones), everywhere, optimised);
        assert!(edit.model.is_some_and(|m| m.replaced && m.effect >= 1.0 && !m.local), "{edit:?}");
        assert!(edit.model_note().is_some_and(|note| note.contains("away from the object")), "{edit:?}");
    }
}
