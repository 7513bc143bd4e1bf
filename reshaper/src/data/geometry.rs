//! Planar geometry in the model frame: disc objects, the map and path measures.

use serde::{Deserialize, Serialize};

use crate::frame::Point2;

/// Half the side of the model's square map: the map is [-0.5, 0.5]².
pub const MAP_HALF_SIZE: f64 = 0.5;

/// An object on the map seen from above: a labelled disc in model units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanarObject {
    /// What the object is called in commands.
    pub label: String,
    /// The disc's centre.
    pub centre: Point2,
    /// The disc's radius.
    pub radius: f64,
}

impl PlanarObject {
    /// Signed distance from `point` to the disc's edge (negative inside).
    pub fn signed_distance(&self, point: &Point2) -> f64 {
        distance2(point, &self.centre) - self.radius
    }
}

/// Axis-aligned bounds of the usable map area, model units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    /// The corner with the smallest x and y.
    pub min: Point2,
    /// The corner with the largest x and y.
    pub max: Point2,
}

impl Bounds {
    /// The whole model map, [-0.5, 0.5]².
    pub const MAP: Bounds = Bounds { min: [-MAP_HALF_SIZE; 2], max: [MAP_HALF_SIZE; 2] };

    /// Signed distance from `point` to the nearest edge (negative outside).
    pub fn signed_distance(&self, point: &Point2) -> f64 {
        (point[0] - self.min[0]).min(self.max[0] - point[0]).min(point[1] - self.min[1]).min(self.max[1] - point[1])
    }

    /// Centred bounds with the given half extents.
    pub fn centred(half_x: f64, half_y: f64) -> Bounds {
        Bounds { min: [-half_x, -half_y], max: [half_x, half_y] }
    }

    /// Half the extent along x and along y.
    pub fn half_extents(&self) -> [f64; 2] {
        [(self.max[0] - self.min[0]) / 2.0, (self.max[1] - self.min[1]) / 2.0]
    }

    /// Whether `point` lies inside or on the edge.
    pub fn contains(&self, point: &Point2) -> bool {
        self.signed_distance(point) >= 0.0
    }
}

/// A planning problem in the model frame: objects, map bounds, start and goal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlanarScene {
    /// The objects, in scene order.
    pub objects: Vec<PlanarObject>,
    /// Where paths may go.
    pub bounds: Bounds,
    /// Where every path starts.
    pub start: Point2,
    /// Where every path ends.
    pub goal: Point2,
}

impl PlanarScene {
    /// The smallest signed distance from `point` to any object (infinite without objects).
    pub fn clearance(&self, point: &Point2) -> f64 {
        self.objects.iter().map(|o| o.signed_distance(point)).fold(f64::INFINITY, f64::min)
    }

    /// The smallest clearance of the polyline `path`, along its segments, to any object.
    pub fn dense_path_clearance(&self, path: &[Point2]) -> f64 {
        self.objects.iter().map(|o| min_dense_clearance_to(path, o)).fold(f64::INFINITY, f64::min)
    }

    /// The smallest clearance of any point of `path` to any object.
    pub fn path_clearance(&self, path: &[Point2]) -> f64 {
        path.iter().map(|p| self.clearance(p)).fold(f64::INFINITY, f64::min)
    }
}

/// Euclidean distance between two planar points.
pub fn distance2(a: &Point2, b: &Point2) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Relative room around `length²` within which the squared tests below leave the answer to
/// `hypot`: far wider than the rounding of the squares (a few parts in 10¹⁶).
const SQUARED_ROOM: f64 = 1e-9;
/// Lengths and offsets whose squares are normal numbers, so that comparing squares is exact up
/// to their rounding.
const SQUARED_RANGE: std::ops::RangeInclusive<f64> = 1e-100..=1e100;

/// `offset[0].hypot(offset[1]) >= length`, the same answer for every input, without the square
/// root unless the squares are too close to tell apart (libm's `hypot` is the largest cost of the
/// loops that test many points against a few discs).
pub(crate) fn hypot_at_least(offset: [f64; 2], length: f64) -> bool {
    match squared_order(offset, length) {
        Some(longer) => longer,
        None => offset[0].hypot(offset[1]) >= length,
    }
}

/// Whether `offset` is certainly longer than `length` by more than the rounding of any
/// expression built on its `hypot` (`hypot(offset) - a >= b` where `a + b = length`).
pub(crate) fn clearly_longer(offset: [f64; 2], length: f64) -> bool {
    squared_order(offset, length) == Some(true)
}

/// `Some(true)` when `offset` is longer than `length` by more than [`SQUARED_ROOM`] relatively,
/// `Some(false)` when shorter by as much, `None` when too close (or out of [`SQUARED_RANGE`]).
fn squared_order(offset: [f64; 2], length: f64) -> Option<bool> {
    if !SQUARED_RANGE.contains(&length) || offset.iter().any(|c| c.abs() > *SQUARED_RANGE.end()) {
        return None;
    }
    let squared = offset[0] * offset[0] + offset[1] * offset[1];
    let bound = length * length;
    if squared > bound * (1.0 + SQUARED_ROOM) {
        Some(true)
    } else if squared < bound * (1.0 - SQUARED_ROOM) {
        Some(false)
    } else {
        None
    }
}

/// The smallest signed distance from any point of `path` to `object`'s edge.
pub fn min_clearance_to(path: &[Point2], object: &PlanarObject) -> f64 {
    path.iter().map(|p| object.signed_distance(p)).fold(f64::INFINITY, f64::min)
}

/// The smallest signed distance from the segment `a`–`b` to `object`'s edge (exact).
pub fn segment_clearance(a: &Point2, b: &Point2, object: &PlanarObject) -> f64 {
    object.signed_distance(&closest_on_segment(a, b, &object.centre))
}

/// The point of segment `a`–`b` closest to `p` (`a` when the segment has no length).
pub fn closest_on_segment(a: &Point2, b: &Point2, p: &Point2) -> Point2 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let length2 = d[0] * d[0] + d[1] * d[1];
    let t = if length2 > 0.0 { (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / length2).clamp(0.0, 1.0) } else { 0.0 };
    [a[0] + t * d[0], a[1] + t * d[1]]
}

/// The smallest signed distance from any point of the polyline `path` (along its segments, not
/// only at its waypoints) to `object`'s edge.
pub fn min_dense_clearance_to(path: &[Point2], object: &PlanarObject) -> f64 {
    match path {
        [] => f64::INFINITY,
        [only] => object.signed_distance(only),
        _ => path.windows(2).map(|w| segment_clearance(&w[0], &w[1], object)).fold(f64::INFINITY, f64::min),
    }
}

/// The mean of the points of `path` (the origin for an empty path).
pub fn centroid(path: &[Point2]) -> Point2 {
    if path.is_empty() {
        return [0.0, 0.0];
    }
    let sum = path.iter().fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
    [sum[0] / path.len() as f64, sum[1] / path.len() as f64]
}

/// The mean distance between corresponding points of two paths of equal length.
pub fn mean_displacement(a: &[Point2], b: &[Point2]) -> f64 {
    if a.is_empty() {
        return 0.0;
    }
    a.iter().zip(b).map(|(p, q)| distance2(p, q)).sum::<f64>() / a.len() as f64
}

/// `n` points evenly spaced by arc length along the polyline `path` (ends kept exactly).
pub fn resample_polyline(path: &[Point2], n: usize) -> Vec<Point2> {
    through_trajectory(path, |trajectory| trajectory.resample(n))
}

/// `n` points evenly spaced along a centripetal Catmull-Rom spline through `path` (ends kept).
pub fn resample_spline(path: &[Point2], n: usize) -> Vec<Point2> {
    through_trajectory(path, |trajectory| trajectory.resample_smooth(n))
}

/// Applies a world-trajectory operation to a planar path (at height 0).
fn through_trajectory(
    path: &[Point2],
    operation: impl Fn(&crate::trajectory::Trajectory) -> crate::trajectory::Trajectory,
) -> Vec<Point2> {
    let trajectory = crate::trajectory::Trajectory::new(path.iter().map(|p| [p[0], p[1], 0.0]).collect());
    operation(&trajectory).waypoints().iter().map(|p| [p[0], p[1]]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_squared_test_answers_as_hypot_does_on_and_around_the_boundary() {
        let lengths = [0.0, -0.01, 1e-300, 1e-100, 0.004, 0.0634, 0.5, 3.0, 1e100, 1e300, f64::INFINITY, f64::NAN];
        for length in lengths {
            let mut offsets = vec![[0.0, 0.0], [f64::NAN, 0.0], [f64::INFINITY, 0.01], [1e-200, 0.0], [1e200, 1e200]];
            for angle in 0..24 {
                let direction = [f64::from(angle).cos(), f64::from(angle).sin()];
                for scale in [0.5, 1.0 - 1e-9, 1.0 - 1e-15, 1.0, 1.0 + 1e-15, 1.0 + 1e-9, 2.0] {
                    offsets.push([direction[0] * length * scale, direction[1] * length * scale]);
                }
            }
            for offset in offsets {
                assert_eq!(
                    hypot_at_least(offset, length),
                    offset[0].hypot(offset[1]) >= length,
                    "{offset:?} vs {length}"
                );
            }
        }
    }

    #[test]
    fn signed_distance_is_negative_inside_a_disc() {
        let cup = PlanarObject { label: "cup".into(), centre: [0.1, 0.0], radius: 0.05 };
        assert!((cup.signed_distance(&[0.1, 0.02]) + 0.03).abs() < 1e-12);
        assert!((cup.signed_distance(&[0.3, 0.0]) - 0.15).abs() < 1e-12);
    }

    #[test]
    fn map_bounds_distance_is_measured_to_the_nearest_edge() {
        assert!((Bounds::MAP.signed_distance(&[0.4, 0.0]) - 0.1).abs() < 1e-12);
        assert!(!Bounds::MAP.contains(&[0.0, -0.6]));
    }

    #[test]
    fn dense_clearance_sees_a_segment_cutting_a_disc_between_waypoints() {
        let cup = PlanarObject { label: "cup".into(), centre: [0.0, 0.0], radius: 0.05 };
        let path = [[-0.2, 0.01], [0.2, 0.01]];
        assert!(min_clearance_to(&path, &cup) > 0.1);
        assert!((min_dense_clearance_to(&path, &cup) + 0.04).abs() < 1e-12);
    }

    #[test]
    fn spline_resampling_keeps_the_end_points_exactly() {
        let path = [[-0.42, 0.1], [0.1, 0.2], [0.3, -0.1], [0.42, 0.35]];
        let resampled = resample_spline(&path, 33);
        assert_eq!(resampled[0], path[0]);
        assert_eq!(resampled[32], path[3]);
    }

    #[test]
    fn polyline_resampling_keeps_the_end_points_exactly() {
        let path = [[-0.4, -0.3], [0.1, 0.2], [0.4, 0.35]];
        let resampled = resample_polyline(&path, 7);
        assert_eq!(resampled.len(), 7);
        assert_eq!(resampled[0], path[0]);
        assert_eq!(resampled[6], path[2]);
    }
}
