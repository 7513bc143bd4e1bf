//! Measuring a motion's speed profile from its joint positions, planned (a trajectory sampled)
//! or executed (`/joint_states` recorded), so that the two can be compared.
//!
//! How it is measured:
//! 1. Each sample's flange position (forward kinematics) is projected onto the polyline of the
//!    Cartesian waypoints, which gives its arc position `s` along the path (m). The projection
//!    searches forward from the previous sample's segment, at most [`PROJECTION_LOOKAHEAD`] of
//!    path ahead, and `s` never goes back (a running maximum), so a path passing near itself
//!    is followed in order. Samples farther than [`OFF_PATH`] from the path (the move to its
//!    start, say) leave `s` where it was; the first sample on the path is searched for along
//!    all of it, and samples before it are not used.
//! 2. The speed at a waypoint at arc position `s_k` is the mean speed over the path window
//!    `[s_k − h, s_k + h]` (`h` the half-width, normally [`SPEED_WINDOW_HALF_WIDTH`]), clipped to
//!    the path 0.1 mm inside its ends: the window's length divided by the time between entering
//!    and leaving it, each crossing time interpolated linearly between the two samples around it.
//!    There is no other smoothing and no filtering of the positions.
//! 3. The speed profile is that speed divided by the speed the reference (the default timing of
//!    the same path), sampled every millisecond, has over the same window. A window the samples
//!    never enter or leave has no value.

use super::{JointTrajectory, sample_times};
use crate::kinematics::{JointVector, PandaKinematics};

/// Half-width of the path window over which the speed at a waypoint is averaged (m).
pub const SPEED_WINDOW_HALF_WIDTH: f64 = 0.025;
/// How far along the path (m) one sample's projection may be beyond the previous one's; at
/// 50 Hz that is 5 m/s, three times the flange's speed limit.
const PROJECTION_LOOKAHEAD: f64 = 0.1;
/// Samples farther than this from the path's polyline (m) are not on it.
const OFF_PATH: f64 = 0.02;
/// Windows end this far inside the path's ends (m), which a tracking error may not quite reach.
const END_MARGIN: f64 = 1e-4;
/// Period at which the reference trajectory is sampled to be measured (s).
const REFERENCE_SAMPLE_PERIOD: f64 = 0.001;

/// Joint positions at known times: a recording of `/joint_states` or a sampled trajectory.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointSamples {
    /// Sample times (s, any origin), increasing.
    pub times: Vec<f64>,
    /// Joint positions at those times (rad), one per time.
    pub positions: Vec<JointVector>,
}

impl JointSamples {
    /// Appends one sample.
    pub fn push(&mut self, time: f64, positions: JointVector) {
        self.times.push(time);
        self.positions.push(positions);
    }

    /// `trajectory` sampled every `period` seconds from its start to its end.
    pub fn of_trajectory(trajectory: &JointTrajectory, period: f64) -> Self {
        let mut samples = Self::default();
        for t in sample_times(trajectory.duration(), period) {
            if let Some(point) = trajectory.sample(t) {
                samples.push(t, point.positions);
            }
        }
        samples
    }
}

/// The flange's mean speed (m/s) in the path window of half-width `half_width` around each
/// waypoint, measured as the module documentation says; `None` for a window the samples do not
/// cross (or for every waypoint of a path with fewer than two).
pub fn flange_speeds_at_waypoints(samples: &JointSamples, waypoints: &[[f64; 3]], half_width: f64) -> Vec<Option<f64>> {
    if waypoints.len() < 2 {
        return vec![None; waypoints.len()];
    }
    let kinematics = PandaKinematics::default();
    let flange: Vec<[f64; 3]> =
        samples.positions.iter().map(|joints| kinematics.forward(joints).translation.vector.into()).collect();
    let path = Polyline::through(waypoints);
    let (first, arcs) = path.follow(&flange);
    let times = samples.times.get(first..(first + arcs.len()).min(samples.times.len())).unwrap_or_default();
    let length = path.length();
    path.arc
        .iter()
        .map(|&at| {
            let (from, to) = ((at - half_width).max(END_MARGIN), (at + half_width).min(length - END_MARGIN));
            if to <= from {
                return None;
            }
            let (entered, left) = (crossing_time(times, &arcs, from)?, crossing_time(times, &arcs, to)?);
            (left > entered).then(|| (to - from) / (left - entered))
        })
        .collect()
}

/// The speed at each waypoint relative to `reference`'s there (the default timing of the same
/// path, [`crate::TimeParameterisation::parameterise`]): 1.0 is the default speed, 0.6 slower.
/// Both are measured by [`flange_speeds_at_waypoints`] over the same windows.
pub fn speed_profile_at_waypoints(
    samples: &JointSamples,
    waypoints: &[[f64; 3]],
    reference: &JointTrajectory,
    half_width: f64,
) -> Vec<Option<f64>> {
    let measured = flange_speeds_at_waypoints(samples, waypoints, half_width);
    let reference = JointSamples::of_trajectory(reference, REFERENCE_SAMPLE_PERIOD);
    let default = flange_speeds_at_waypoints(&reference, waypoints, half_width);
    measured
        .iter()
        .zip(&default)
        .map(|(speed, default)| Some(speed.as_ref()? / default.filter(|d| *d > 0.0)?))
        .collect()
}

/// When the arc positions (never decreasing) first reach `at`, interpolated; `None` when the
/// first sample is already there or no sample gets there.
fn crossing_time(times: &[f64], arcs: &[f64], at: f64) -> Option<f64> {
    let next = arcs.partition_point(|s| *s < at);
    if next == 0 || next >= times.len() {
        return None;
    }
    let (before, after) = (arcs[next - 1], arcs[next]);
    Some(times[next - 1] + (at - before) / (after - before) * (times[next] - times[next - 1]))
}

/// The waypoints as a polyline with the arc position of each.
struct Polyline<'a> {
    points: &'a [[f64; 3]],
    arc: Vec<f64>,
}

impl<'a> Polyline<'a> {
    fn through(points: &'a [[f64; 3]]) -> Self {
        let mut arc = vec![0.0];
        for pair in points.windows(2) {
            arc.push(arc.last().copied().unwrap_or(0.0) + distance(&pair[0], &pair[1]));
        }
        Self { points, arc }
    }

    fn length(&self) -> f64 {
        self.arc.last().copied().unwrap_or(0.0)
    }

    /// Distance from `point` to segment `k` and the arc position of its nearest point there.
    fn project(&self, k: usize, point: &[f64; 3]) -> (f64, f64) {
        let (a, b) = (&self.points[k], &self.points[k + 1]);
        let along: [f64; 3] = std::array::from_fn(|i| b[i] - a[i]);
        let squared: f64 = along.iter().map(|d| d * d).sum();
        let dot: f64 = (0..3).map(|i| (point[i] - a[i]) * along[i]).sum();
        let fraction = if squared > 0.0 { (dot / squared).clamp(0.0, 1.0) } else { 0.0 };
        let nearest: [f64; 3] = std::array::from_fn(|i| a[i] + fraction * along[i]);
        (distance(point, &nearest), self.arc[k] + fraction * (self.arc[k + 1] - self.arc[k]))
    }

    /// The index of the first flange position on the path (searched along all of it), and the
    /// arc positions from there on, followed forward along the path.
    fn follow(&self, flange: &[[f64; 3]]) -> (usize, Vec<f64>) {
        let nearest = |from: usize, horizon: f64, point: &[f64; 3]| {
            (from..self.points.len() - 1)
                .take_while(|&k| k == from || self.arc[k] <= horizon)
                .map(|k| (k, self.project(k, point)))
                .min_by(|a, b| a.1.0.total_cmp(&b.1.0))
                .filter(|(_, (off, _))| *off <= OFF_PATH)
        };
        let Some((first, (mut segment, (_, mut reached)))) =
            flange.iter().enumerate().find_map(|(i, point)| Some((i, nearest(0, f64::INFINITY, point)?)))
        else {
            return (flange.len(), Vec::new());
        };
        let mut arcs = Vec::with_capacity(flange.len() - first);
        for point in &flange[first..] {
            if let Some((k, (_, arc))) = nearest(segment, reached + PROJECTION_LOOKAHEAD, point) {
                segment = k;
                reached = reached.max(arc);
            }
            arcs.push(reached);
        }
        (first, arcs)
    }
}

fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TimeParameterisation;
    use crate::kinematics::READY_POSE;
    use crate::timing::tests::path;

    /// The flange positions of the joint test path.
    fn cartesian_path() -> Vec<[f64; 3]> {
        let kinematics = PandaKinematics::default();
        let mut points = vec![kinematics.forward(&READY_POSE).translation.vector.into()];
        points.extend(path().iter().map(|joints| <[f64; 3]>::from(kinematics.forward(joints).translation.vector)));
        points
    }

    fn default_trajectory() -> JointTrajectory {
        TimeParameterisation::default().parameterise(&READY_POSE, &path()).unwrap()
    }

    fn measured(trajectory: &JointTrajectory, period: f64) -> Vec<Option<f64>> {
        let samples = JointSamples::of_trajectory(trajectory, period);
        speed_profile_at_waypoints(&samples, &cartesian_path(), &default_trajectory(), SPEED_WINDOW_HALF_WIDTH)
    }

    #[test]
    fn the_default_timing_measures_one_and_half_the_speed_scale_one_half() {
        let half = TimeParameterisation { speed_scale: 0.5, ..TimeParameterisation::default() };
        let slow = half.parameterise(&READY_POSE, &path()).unwrap();
        for (profile, expected) in [(measured(&default_trajectory(), 0.001), 1.0), (measured(&slow, 0.001), 0.5)] {
            let values: Vec<f64> = profile.iter().flatten().copied().collect();
            assert!(values.len() >= 19, "{profile:?}");
            assert!(values.iter().all(|v| (v - expected).abs() < 1e-3), "{profile:?}");
        }
    }

    #[test]
    fn a_speed_profile_measures_its_factors_also_at_fifty_hertz() {
        let mut speeds = [1.0; 20];
        speeds[8..].fill(0.5);
        let profiled = TimeParameterisation::default().parameterise_with_speeds(&READY_POSE, &path(), &speeds).unwrap();
        let fine = measured(&profiled.trajectory, 0.001);
        let coarse = measured(&profiled.trajectory, 0.02);
        // Waypoint k of the Cartesian path is joint waypoint k - 1.
        for k in 12..20 {
            let value = fine[k].expect("measured");
            assert!((value - 0.5).abs() < 0.005, "waypoint {k}: {value}");
            let sampled = coarse[k].expect("measured");
            assert!((sampled / value - 1.0).abs() < 0.01, "waypoint {k}: {sampled} at 50 Hz, {value} at 1 kHz");
        }
    }

    #[test]
    fn samples_off_the_path_before_it_change_nothing() {
        let on_path = JointSamples::of_trajectory(&default_trajectory(), 0.001);
        let mut away = READY_POSE;
        away[1] += 0.3;
        let mut recorded = JointSamples::default();
        (1..=20).for_each(|i| recorded.push(-0.05 * i as f64, away));
        recorded.times.reverse();
        recorded.times.extend(&on_path.times);
        recorded.positions.extend(&on_path.positions);
        let profile = |samples: &JointSamples| {
            speed_profile_at_waypoints(samples, &cartesian_path(), &default_trajectory(), SPEED_WINDOW_HALF_WIDTH)
        };
        assert_eq!(profile(&recorded), profile(&on_path));
    }

    #[test]
    fn a_recording_that_starts_late_has_no_value_where_it_was_not_seen() {
        let mut samples = JointSamples::of_trajectory(&default_trajectory(), 0.001);
        let late = samples.times.len() / 2;
        samples.times.drain(..late);
        samples.positions.drain(..late);
        let profile =
            speed_profile_at_waypoints(&samples, &cartesian_path(), &default_trajectory(), SPEED_WINDOW_HALF_WIDTH);
        assert_eq!(profile[1], None);
        assert!(profile[18].is_some_and(|v| (v - 1.0).abs() < 1e-3), "{profile:?}");
        assert_eq!(flange_speeds_at_waypoints(&samples, &cartesian_path()[..1], SPEED_WINDOW_HALF_WIDTH), vec![None]);
    }
}
