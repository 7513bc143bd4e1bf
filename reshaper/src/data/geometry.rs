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
