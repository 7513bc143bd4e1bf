//! The one mapping between the world frame and the model's normalised planar frame.
//!
//! The model sees the scene from above in [-0.5, 0.5]², as in the paper: model +x is the
//! operator's right and model +y the operator's front. A planar model never sees heights: on the
//! way back each reshaped waypoint takes the original's height at the same arc-length fraction.
//! A motion model also reads and writes each waypoint's height (world z in model units, the same
//! scale as the plane) and speed channel ([`speed_to_channel`]).

use serde::{Deserialize, Serialize};

use crate::scene::{Scene, View};
use crate::trajectory::{Point3, Trajectory};

/// A point in the model's planar frame.
pub type Point2 = [f64; 2];

/// Where the paper's fine-tune stage fixes the start, in the model frame.
pub const FIXED_START: Point2 = [-0.4, -0.4];
/// Where the paper's fine-tune stage fixes the goal, in the model frame.
pub const FIXED_GOAL: Point2 = [0.4, 0.4];

/// Metres of the world per model unit in the [`FrameScale::Metric`] frame: a 0.6 m table (the
/// shipped scenes' size) spans the model's unit square exactly as in the table frame.
pub const METRES_PER_MODEL_UNIT: f64 = 0.6;

/// Speed channel per unit of speed factor: the channel is `(factor − 1) ×` this, so that the
/// default speed is 0 and "much slower" (× 0.35) moves it about as far as "much higher" (10 cm)
/// moves the height channel.
pub const SPEED_CHANNEL_PER_FACTOR: f64 = 0.2;

/// A speed factor (1.0 = the robot's default speed) as the motion model's speed channel.
pub fn speed_to_channel(factor: f64) -> f64 {
    (factor - 1.0) * SPEED_CHANNEL_PER_FACTOR
}

/// The motion model's speed channel as a speed factor.
pub fn channel_to_speed(channel: f64) -> f64 {
    1.0 + channel / SPEED_CHANNEL_PER_FACTOR
}

/// How a scene's lengths become model units.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrameScale {
    /// The paper's frame: the table, whatever its size, fills [-0.5, 0.5]² (lengths scale with
    /// the table).
    #[default]
    Table,
    /// Metric: one model unit is [`METRES_PER_MODEL_UNIT`] on every table, centred on the
    /// table, so clearances and effects mean the same centimetres on a 0.4 m and a 1.2 m table.
    Metric,
}

/// A similarity transform (rotation or reflection, uniform scale, translation) of the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarFrame {
    /// Model units per metre.
    scale: f64,
    /// The model's +x axis as a world-plane unit vector.
    axis_x: Point2,
    /// The model's +y axis as a world-plane unit vector.
    axis_y: Point2,
    /// The world point that maps to `origin_model`.
    origin_world: Point2,
    /// The model point that `origin_world` maps to.
    origin_model: Point2,
}

impl PlanarFrame {
    /// The table frame: the table, seen from the operator's view, fits [-0.5, 0.5]² centred.
    pub fn for_scene(scene: &Scene) -> PlanarFrame {
        PlanarFrame::for_scene_scaled(scene, FrameScale::Table)
    }

    /// The scene's frame at the given scale: the operator's view, centred on the table.
    pub fn for_scene_scaled(scene: &Scene, scale: FrameScale) -> PlanarFrame {
        let (axis_x, axis_y) = view_axes(&scene.view);
        let size = scene.table.size();
        let extent_x = (axis_x[0] * size[0]).abs() + (axis_x[1] * size[1]).abs();
        let extent_y = (axis_y[0] * size[0]).abs() + (axis_y[1] * size[1]).abs();
        let scale = match scale {
            FrameScale::Table => 1.0 / extent_x.max(extent_y),
            FrameScale::Metric => 1.0 / METRES_PER_MODEL_UNIT,
        };
        PlanarFrame { scale, axis_x, axis_y, origin_world: scene.table.centre(), origin_model: [0.0, 0.0] }
    }

    /// The paper's fine-tune frame: `start` maps to [`FIXED_START`] and `goal` to [`FIXED_GOAL`]
    /// by a proper rotation and uniform scale. `None` when start and goal coincide in the plane.
    pub fn for_start_goal(start: &Point3, goal: &Point3) -> Option<PlanarFrame> {
        let d = [goal[0] - start[0], goal[1] - start[1]];
        let length = d[0].hypot(d[1]);
        if length < 1e-9 {
            return None;
        }
        let unit = [d[0] / length, d[1] / length];
        let (c, s) = (std::f64::consts::FRAC_1_SQRT_2, std::f64::consts::FRAC_1_SQRT_2);
        // The model's diagonal (1, 1)/sqrt(2) is the world direction `unit`.
        let axis_x = [c * unit[0] + s * unit[1], -s * unit[0] + c * unit[1]];
        let axis_y = [-axis_x[1], axis_x[0]];
        let model_length = (FIXED_GOAL[0] - FIXED_START[0]).hypot(FIXED_GOAL[1] - FIXED_START[1]);
        Some(PlanarFrame {
            scale: model_length / length,
            axis_x,
            axis_y,
            origin_world: [start[0], start[1]],
            origin_model: FIXED_START,
        })
    }

    /// Model units per metre.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// A world point's planar position in the model frame.
    pub fn to_model(&self, point: &Point3) -> Point2 {
        let dx = point[0] - self.origin_world[0];
        let dy = point[1] - self.origin_world[1];
        [
            self.origin_model[0] + self.scale * (dx * self.axis_x[0] + dy * self.axis_x[1]),
            self.origin_model[1] + self.scale * (dx * self.axis_y[0] + dy * self.axis_y[1]),
        ]
    }

    /// A model point back in the world, at height `z`.
    pub fn to_world(&self, point: &Point2, z: f64) -> Point3 {
        let u = (point[0] - self.origin_model[0]) / self.scale;
        let v = (point[1] - self.origin_model[1]) / self.scale;
        [
            self.origin_world[0] + u * self.axis_x[0] + v * self.axis_y[0],
            self.origin_world[1] + u * self.axis_x[1] + v * self.axis_y[1],
            z,
        ]
    }

    /// A world length (a radius, a clearance) in model units.
    pub fn length_to_model(&self, metres: f64) -> f64 {
        metres * self.scale
    }

    /// A world-plane direction in model axes (e.g. the operator's "left").
    pub fn direction_to_model(&self, direction: &Point2) -> Point2 {
        [
            direction[0] * self.axis_x[0] + direction[1] * self.axis_x[1],
            direction[0] * self.axis_y[0] + direction[1] * self.axis_y[1],
        ]
    }

    /// Every waypoint of `trajectory` in the model frame.
    pub fn trajectory_to_model(&self, trajectory: &Trajectory) -> Vec<Point2> {
        trajectory.waypoints().iter().map(|p| self.to_model(p)).collect()
    }

    /// Model points back to a world trajectory, each taking the height of `heights_from` at the
    /// same arc-length fraction (the paper's real-robot procedure).
    pub fn trajectory_to_world(&self, points: &[Point2], heights_from: &Trajectory) -> Trajectory {
        let planar = Trajectory::new(points.iter().map(|p| [p[0], p[1], 0.0]).collect());
        let lengths = planar.cumulative_lengths();
        let total = lengths.last().copied().unwrap_or(0.0);
        let waypoints = points
            .iter()
            .zip(&lengths)
            .map(|(point, length)| {
                let fraction = if total > 0.0 { length / total } else { 0.0 };
                let z = heights_from.point_at_fraction(fraction).map_or(0.0, |p| p[2]);
                self.to_world(point, z)
            })
            .collect();
        Trajectory::new(waypoints)
    }
}

/// The model's axes for a view: +x is the operator's right, +y the operator's front.
fn view_axes(view: &View) -> (Point2, Point2) {
    (view.right(), view.front())
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    fn close(a: &Point3, b: &Point3, tolerance: f64) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tolerance)
    }

    #[test]
    fn the_demo_table_fills_the_unit_square() {
        let scene = Scene::demo();
        let frame = PlanarFrame::for_scene(&scene);
        let t = scene.table;
        let corner = frame.to_model(&[t.min[0], t.min[1], 0.0]);
        let opposite = frame.to_model(&[t.max[0], t.max[1], 0.0]);
        for value in corner.iter().chain(&opposite) {
            assert!((value.abs() - 0.5).abs() < 1e-12);
        }
    }

    #[test]
    fn the_operators_right_is_model_plus_x() {
        let scene = Scene::demo();
        let frame = PlanarFrame::for_scene(&scene);
        let right = frame.direction_to_model(&scene.view.right());
        assert!((right[0] - 1.0).abs() < 1e-12 && right[1].abs() < 1e-12);
        let front = frame.direction_to_model(&scene.view.front());
        assert!((front[1] - 1.0).abs() < 1e-12 && front[0].abs() < 1e-12);
    }

    #[test]
    fn start_goal_frame_places_the_end_points_like_the_paper() {
        let start = [0.3, 0.2, 0.1];
        let goal = [0.6, -0.25, 0.3];
        let frame = PlanarFrame::for_start_goal(&start, &goal).unwrap();
        let s = frame.to_model(&start);
        let g = frame.to_model(&goal);
        assert!((s[0] - FIXED_START[0]).abs() < 1e-12 && (s[1] - FIXED_START[1]).abs() < 1e-12);
        assert!((g[0] - FIXED_GOAL[0]).abs() < 1e-12 && (g[1] - FIXED_GOAL[1]).abs() < 1e-12);
        assert!(PlanarFrame::for_start_goal(&start, &[0.3, 0.2, 0.9]).is_none());
    }

    #[test]
    fn heights_follow_the_original_by_arc_length() {
        let scene = Scene::demo();
        let frame = PlanarFrame::for_scene(&scene);
        let original = Trajectory::new(vec![[0.3, -0.3, 0.1], [0.7, 0.3, 0.3]]);
        let model = frame.trajectory_to_model(&original.resample(3));
        let back = frame.trajectory_to_world(&model, &original);
        let heights: Vec<f64> = back.waypoints().iter().map(|p| p[2]).collect();
        for (h, expected) in heights.iter().zip([0.1, 0.2, 0.3]) {
            assert!((h - expected).abs() < 1e-12);
        }
    }

    proptest! {
        #[test]
        fn map_in_and_out_returns_the_input(
            x in -2.0f64..2.0, y in -2.0f64..2.0, z in -1.0f64..1.0,
            sx in -1.0f64..1.0, sy in -1.0f64..1.0, gx in -1.0f64..1.0, gy in -1.0f64..1.0,
        ) {
            let point = [x, y, z];
            let table_frame = PlanarFrame::for_scene(&Scene::demo());
            prop_assert!(close(&table_frame.to_world(&table_frame.to_model(&point), z), &point, 1e-9));
            if let Some(frame) = PlanarFrame::for_start_goal(&[sx, sy, 0.0], &[gx, gy, 0.0])
                && (gx - sx).hypot(gy - sy) > 1e-3
            {
                prop_assert!(close(&frame.to_world(&frame.to_model(&point), z), &point, 1e-9));
            }
        }
    }
}
