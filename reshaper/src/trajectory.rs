//! Trajectories: ordered Cartesian waypoints in metres, with arc-length resampling.

use serde::{Deserialize, Serialize};

/// A point in the world frame (`panda_link0`), metres: x forward, y left, z up.
pub type Point3 = [f64; 3];

/// An ordered list of Cartesian waypoints.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Trajectory {
    waypoints: Vec<Point3>,
}

impl Trajectory {
    /// Wraps waypoints as a trajectory (no checks: see `Scene` validation for those).
    pub fn new(waypoints: Vec<Point3>) -> Trajectory {
        Trajectory { waypoints }
    }

    /// The waypoints, in order.
    pub fn waypoints(&self) -> &[Point3] {
        &self.waypoints
    }

    /// The number of waypoints.
    pub fn len(&self) -> usize {
        self.waypoints.len()
    }

    /// Whether there are no waypoints.
    pub fn is_empty(&self) -> bool {
        self.waypoints.is_empty()
    }

    /// The first waypoint.
    pub fn start(&self) -> Option<Point3> {
        self.waypoints.first().copied()
    }

    /// The last waypoint.
    pub fn goal(&self) -> Option<Point3> {
        self.waypoints.last().copied()
    }

    /// Cumulative arc length at each waypoint (starts at 0), in metres.
    pub fn cumulative_lengths(&self) -> Vec<f64> {
        let mut lengths = Vec::with_capacity(self.waypoints.len());
        let mut total = 0.0;
        for (index, point) in self.waypoints.iter().enumerate() {
            if index > 0 {
                total += distance(&self.waypoints[index - 1], point);
            }
            lengths.push(total);
        }
        lengths
    }

    /// Total path length in metres.
    pub fn arc_length(&self) -> f64 {
        self.cumulative_lengths().last().copied().unwrap_or(0.0)
    }

    /// The point at arc-length fraction `t` in [0, 1], linearly interpolated.
    pub fn point_at_fraction(&self, t: f64) -> Option<Point3> {
        let lengths = self.cumulative_lengths();
        point_at_length(&self.waypoints, &lengths, t.clamp(0.0, 1.0) * lengths.last()?)
    }

    /// `n` points evenly spaced by arc length along the polyline (first and last kept exactly).
    ///
    /// Returns a copy of this trajectory when it has fewer than two waypoints or `n < 2`.
    pub fn resample(&self, n: usize) -> Trajectory {
        if self.waypoints.len() < 2 || n < 2 {
            return self.clone();
        }
        let lengths = self.cumulative_lengths();
        let total = *lengths.last().unwrap_or(&0.0);
        let mut points: Vec<Point3> = (0..n)
            .filter_map(|i| point_at_length(&self.waypoints, &lengths, total * i as f64 / (n - 1) as f64))
            .collect();
        points[0] = self.waypoints[0];
        points[n - 1] = self.waypoints[self.waypoints.len() - 1];
        Trajectory::new(points)
    }

    /// `n` points evenly spaced by arc length along a centripetal Catmull-Rom spline through the
    /// waypoints: a smooth curve back to a denser sampling (first and last kept exactly).
    pub fn resample_smooth(&self, n: usize) -> Trajectory {
        if self.waypoints.len() < 3 || n < 2 {
            return self.resample(n);
        }
        const SAMPLES_PER_SEGMENT: usize = 16;
        let p = &self.waypoints;
        let mut dense = Vec::with_capacity((p.len() - 1) * SAMPLES_PER_SEGMENT + 1);
        for segment in 0..p.len() - 1 {
            let p0 = if segment == 0 { reflect(&p[1], &p[0]) } else { p[segment - 1] };
            let p3 = if segment + 2 < p.len() { p[segment + 2] } else { reflect(&p[segment], &p[segment + 1]) };
            for step in 0..SAMPLES_PER_SEGMENT {
                let u = step as f64 / SAMPLES_PER_SEGMENT as f64;
                dense.push(catmull_rom(&p0, &p[segment], &p[segment + 1], &p3, u));
            }
        }
        dense.push(p[p.len() - 1]);
        let mut smooth = Trajectory::new(dense).resample(n);
        // The spline evaluated at u = 0 can be an ulp off the waypoint: keep the ends exact.
        smooth.waypoints[0] = p[0];
        smooth.waypoints[n - 1] = p[p.len() - 1];
        smooth
    }

    /// The largest angle, in radians, between successive segments (0 for a straight line).
    pub fn max_turn_angle(&self) -> f64 {
        self.waypoints
            .windows(3)
            .filter_map(|w| {
                let a = sub(&w[1], &w[0]);
                let b = sub(&w[2], &w[1]);
                let norms = norm(&a) * norm(&b);
                (norms > 1e-12).then(|| (dot(&a, &b) / norms).clamp(-1.0, 1.0).acos())
            })
            .fold(0.0, f64::max)
    }
}

/// Euclidean distance between two points.
pub fn distance(a: &Point3, b: &Point3) -> f64 {
    norm(&sub(a, b))
}

/// Planar (x, y) distance between two points.
pub fn planar_distance(a: &Point3, b: &Point3) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn sub(a: &Point3, b: &Point3) -> Point3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: &Point3, b: &Point3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: &Point3) -> f64 {
    dot(a, a).sqrt()
}

fn lerp(a: &Point3, b: &Point3, t: f64) -> Point3 {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t]
}

/// The mirror image of `a` through `centre` (a phantom end point for the spline).
fn reflect(a: &Point3, centre: &Point3) -> Point3 {
    [2.0 * centre[0] - a[0], 2.0 * centre[1] - a[1], 2.0 * centre[2] - a[2]]
}

fn point_at_length(points: &[Point3], lengths: &[f64], target: f64) -> Option<Point3> {
    let last = points.len().checked_sub(1)?;
    let segment = lengths.partition_point(|&l| l < target).clamp(1, last.max(1));
    if last == 0 {
        return Some(points[0]);
    }
    let (l0, l1) = (lengths[segment - 1], lengths[segment]);
    let t = if l1 > l0 { (target - l0) / (l1 - l0) } else { 0.0 };
    Some(lerp(&points[segment - 1], &points[segment], t.clamp(0.0, 1.0)))
}

/// Centripetal Catmull-Rom between `p1` and `p2` at `u` in [0, 1] (Barry-Goldman form).
fn catmull_rom(p0: &Point3, p1: &Point3, p2: &Point3, p3: &Point3, u: f64) -> Point3 {
    let knot = |a: &Point3, b: &Point3| distance(a, b).sqrt().max(1e-9);
    let t0 = 0.0;
    let t1 = t0 + knot(p0, p1);
    let t2 = t1 + knot(p1, p2);
    let t3 = t2 + knot(p2, p3);
    let t = t1 + (t2 - t1) * u;
    let mix = |a: &Point3, b: &Point3, ta: f64, tb: f64| lerp(a, b, (t - ta) / (tb - ta));
    let a1 = mix(p0, p1, t0, t1);
    let a2 = mix(p1, p2, t1, t2);
    let a3 = mix(p2, p3, t2, t3);
    let b1 = mix(&a1, &a2, t0, t2);
    let b2 = mix(&a2, &a3, t1, t3);
    mix(&b1, &b2, t1, t2)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l_shape() -> Trajectory {
        Trajectory::new(vec![[0.0, 0.0, 0.1], [1.0, 0.0, 0.1], [1.0, 1.0, 0.3]])
    }

    #[test]
    fn resample_spaces_points_evenly_and_keeps_the_ends() {
        let resampled = l_shape().resample(5);
        assert_eq!(resampled.len(), 5);
        assert_eq!(resampled.start(), Some([0.0, 0.0, 0.1]));
        assert_eq!(resampled.goal(), Some([1.0, 1.0, 0.3]));
        let lengths = resampled.cumulative_lengths();
        let steps: Vec<f64> = lengths.windows(2).map(|w| w[1] - w[0]).collect();
        // Points are equally spaced along the path; chords shorten only across the corner.
        let spacing = l_shape().arc_length() / 4.0;
        assert!((steps[0] - spacing).abs() < 1e-12);
        assert!((steps[2] - steps[3]).abs() < 1e-12 && steps[1] < spacing);
        assert!((resampled.waypoints()[2][0] - 1.0).abs() < 1e-9);
    }

    #[test]
    fn resample_of_a_straight_line_is_exact() {
        let line = Trajectory::new(vec![[0.0, 0.0, 0.0], [0.3, 0.0, 0.0], [1.0, 0.0, 0.0]]);
        let resampled = line.resample(11);
        for (i, p) in resampled.waypoints().iter().enumerate() {
            assert!((p[0] - i as f64 / 10.0).abs() < 1e-12);
        }
    }

    #[test]
    fn smooth_resampling_passes_near_the_waypoints_and_keeps_the_ends() {
        let smooth = l_shape().resample_smooth(101);
        assert_eq!(smooth.start(), Some([0.0, 0.0, 0.1]));
        assert_eq!(smooth.goal(), Some([1.0, 1.0, 0.3]));
        let closest = smooth.waypoints().iter().map(|p| distance(p, &[1.0, 0.0, 0.1])).fold(f64::INFINITY, f64::min);
        assert!(closest < 0.02, "the spline passes the corner waypoint, got {closest}");
        assert!(smooth.max_turn_angle() < l_shape().max_turn_angle());
    }

    #[test]
    fn degenerate_trajectories_resample_to_themselves() {
        let single = Trajectory::new(vec![[1.0, 2.0, 3.0]]);
        assert_eq!(single.resample(10), single);
        assert_eq!(Trajectory::new(vec![]).arc_length(), 0.0);
    }
}
