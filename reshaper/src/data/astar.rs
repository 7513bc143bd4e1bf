//! A* on an 8-connected occupancy grid, line-of-sight shortcuts, spline smoothing and resampling.
//!
//! Cells whose centre is closer than `margin` to an object (or outside the map bounds) are
//! blocked; cells near the start or goal are exempt as long as they are outside every object, so
//! a start placed close to an object can still leave it. Diagonal moves may not cut a blocked
//! corner. Ties in the open list break on the larger cost-so-far, then on the cell index, so the
//! same problem always gives the same path.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use serde::{Deserialize, Serialize};

use super::geometry::{Bounds, PlanarObject, PlanarScene, resample_polyline, resample_spline};
use crate::frame::{FrameScale, PlanarFrame, Point2};
use crate::scene::Scene;
use crate::trajectory::Trajectory;

/// The number of waypoints [`plan_route`] returns.
pub const DEFAULT_ROUTE_WAYPOINTS: usize = 20;

/// The most grid cells the planner searches (a 500 × 500 grid): a scene's table is at most
/// [`MAX_TABLE_SIDE_M`](crate::scene::MAX_TABLE_SIDE_M) a side, which needs 50 × 50 cells in the
/// table frame and 250 × 250 in the metric frame at the generator's 1.2 cm cells.
pub const MAX_GRID_CELLS: usize = 250_000;

/// The most points the planner smooths or returns.
pub const MAX_PLAN_POINTS: usize = 10_000;

/// Why no path was planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// A planner parameter is out of range.
    #[error("planner parameter {name} = {value} is out of range ({expected})")]
    BadParameter {
        /// The parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        expected: &'static str,
    },
    /// The start or goal lies inside an object's disc.
    #[error("the {which} [{x:.3}, {y:.3}] (model frame) is inside '{label}'")]
    EndpointInsideObject {
        /// "start" or "goal".
        which: &'static str,
        /// Model-frame x.
        x: f64,
        /// Model-frame y.
        y: f64,
        /// The object's label.
        label: String,
    },
    /// The start or goal lies outside the map bounds.
    #[error("the {which} [{x:.3}, {y:.3}] (model frame) is outside the map bounds {bounds:?}")]
    EndpointOutsideMap {
        /// "start" or "goal".
        which: &'static str,
        /// Model-frame x.
        x: f64,
        /// Model-frame y.
        y: f64,
        /// The usable area.
        bounds: Bounds,
    },
    /// The map's bounds at the planner's resolution need more than [`MAX_GRID_CELLS`] cells.
    #[error("the map needs a {columns} x {rows} grid at resolution {resolution}; grids over {max} cells are refused")]
    GridTooLarge {
        /// Columns needed (infinite for unbounded bounds).
        columns: f64,
        /// Rows needed.
        rows: f64,
        /// The grid's cell size.
        resolution: f64,
        /// The limit, [`MAX_GRID_CELLS`].
        max: usize,
    },
    /// Every grid route is blocked.
    #[error("no collision-free path from the start to the goal on a {resolution} grid with margin {margin}")]
    NoPath {
        /// The grid's cell size.
        resolution: f64,
        /// The clearance kept from objects.
        margin: f64,
    },
}

/// The grid planner's parameters (model units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GridPlanner {
    /// Cell size (the paper's 3-unit grid on a 100-unit map is 0.03).
    pub resolution: f64,
    /// Clearance kept between the path and every object's edge.
    pub margin: f64,
    /// Dense points of the smoothed path before the final resampling.
    pub smoothing_points: usize,
}

impl Default for GridPlanner {
    fn default() -> Self {
        GridPlanner { resolution: 0.02, margin: 0.05, smoothing_points: 96 }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct OpenEntry {
    estimate: f64,
    cost: f64,
    cell: usize,
}

impl Eq for OpenEntry {}

impl Ord for OpenEntry {
    /// Reversed for the max-heap: smallest estimate first, then largest cost, then smallest cell.
    fn cmp(&self, other: &Self) -> Ordering {
        other.estimate.total_cmp(&self.estimate).then(self.cost.total_cmp(&other.cost)).then(other.cell.cmp(&self.cell))
    }
}

impl PartialOrd for OpenEntry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl GridPlanner {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), PlanError> {
        if !(self.resolution > 1e-4 && self.resolution <= 0.25) {
            return Err(PlanError::BadParameter {
                name: "resolution",
                value: self.resolution,
                expected: "0.0001 < resolution <= 0.25",
            });
        }
        if !(self.margin >= 0.0 && self.margin < 0.5) {
            return Err(PlanError::BadParameter { name: "margin", value: self.margin, expected: "0 <= margin < 0.5" });
        }
        if !(3..=MAX_PLAN_POINTS).contains(&self.smoothing_points) {
            return Err(PlanError::BadParameter {
                name: "smoothing_points",
                value: self.smoothing_points as f64,
                expected: "3 <= smoothing_points <= 10000",
            });
        }
        Ok(())
    }

    /// The planned path: A* cells, shortcut, spline-smoothed where that keeps half the margin,
    /// then resampled to `waypoints` points by arc length. Start and goal are kept exactly.
    pub fn plan(&self, scene: &PlanarScene, waypoints: usize) -> Result<Vec<Point2>, PlanError> {
        self.validate()?;
        if !(2..=MAX_PLAN_POINTS).contains(&waypoints) {
            return Err(PlanError::BadParameter {
                name: "waypoints",
                value: waypoints as f64,
                expected: "2 <= waypoints <= 10000",
            });
        }
        for (which, point) in [("start", scene.start), ("goal", scene.goal)] {
            if !scene.bounds.contains(&point) {
                return Err(PlanError::EndpointOutsideMap { which, x: point[0], y: point[1], bounds: scene.bounds });
            }
            if let Some(object) = scene.objects.iter().find(|o| o.signed_distance(&point) < 0.0) {
                return Err(PlanError::EndpointInsideObject {
                    which,
                    x: point[0],
                    y: point[1],
                    label: object.label.clone(),
                });
            }
        }
        let corners = self.shortcut(scene, &self.grid_path(scene)?);
        let smooth = resample_spline(&corners, self.smoothing_points);
        let keeps_half_margin = smooth.iter().all(|p| self.is_free(scene, p, self.margin / 2.0));
        let dense = if keeps_half_margin { smooth } else { resample_polyline(&corners, self.smoothing_points) };
        Ok(resample_polyline(&dense, waypoints))
    }

    /// Whether `point` keeps `margin` from every object and lies in the bounds; near the start or
    /// goal it need only be outside every object.
    fn is_free(&self, scene: &PlanarScene, point: &Point2, margin: f64) -> bool {
        if !scene.bounds.contains(point) {
            return false;
        }
        let clearance = scene.clearance(point);
        if clearance >= margin {
            return true;
        }
        let near_end = |end: &Point2| super::geometry::distance2(point, end) <= self.margin + 1.5 * self.resolution;
        clearance >= 0.0 && (near_end(&scene.start) || near_end(&scene.goal))
    }

    /// The grid's columns and rows over `bounds`, refusing more than [`MAX_GRID_CELLS`] cells.
    fn grid_size(&self, bounds: &Bounds) -> Result<(usize, usize), PlanError> {
        let columns = ((bounds.max[0] - bounds.min[0]) / self.resolution).ceil().max(1.0);
        let rows = ((bounds.max[1] - bounds.min[1]) / self.resolution).ceil().max(1.0);
        // Both are at least 1 (`max` drops a NaN), so the product is never NaN.
        if columns * rows > MAX_GRID_CELLS as f64 {
            return Err(PlanError::GridTooLarge { columns, rows, resolution: self.resolution, max: MAX_GRID_CELLS });
        }
        Ok((columns as usize, rows as usize))
    }

    /// The A* cell sequence as points, with the exact start and goal at the ends.
    fn grid_path(&self, scene: &PlanarScene) -> Result<Vec<Point2>, PlanError> {
        let bounds = scene.bounds;
        let (side, rows) = self.grid_size(&bounds)?;
        let centre = |cell: usize| -> Point2 {
            [
                bounds.min[0] + ((cell % side) as f64 + 0.5) * self.resolution,
                bounds.min[1] + ((cell / side) as f64 + 0.5) * self.resolution,
            ]
        };
        let cell_of = |p: &Point2| -> usize {
            let column = (((p[0] - bounds.min[0]) / self.resolution).floor().max(0.0) as usize).min(side - 1);
            let row = (((p[1] - bounds.min[1]) / self.resolution).floor().max(0.0) as usize).min(rows - 1);
            row * side + column
        };
        let (start, goal) = (cell_of(&scene.start), cell_of(&scene.goal));
        let mut free: Vec<bool> =
            (0..side * rows).map(|cell| self.is_free(scene, &centre(cell), self.margin)).collect();
        free[start] = true;
        free[goal] = true;
        let heuristic = |cell: usize| {
            let (dx, dy) = ((cell % side).abs_diff(goal % side) as f64, (cell / side).abs_diff(goal / side) as f64);
            (dx.max(dy) + (std::f64::consts::SQRT_2 - 1.0) * dx.min(dy)) * self.resolution
        };
        let mut cost = vec![f64::INFINITY; side * rows];
        let mut parent = vec![usize::MAX; side * rows];
        let mut open = BinaryHeap::new();
        cost[start] = 0.0;
        open.push(OpenEntry { estimate: heuristic(start), cost: 0.0, cell: start });
        while let Some(OpenEntry { cost: so_far, cell, .. }) = open.pop() {
            if cell == goal {
                break;
            }
            if so_far > cost[cell] {
                continue;
            }
            let (column, row) = ((cell % side) as isize, (cell / side) as isize);
            for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
                let (c, r) = (column + dx, row + dy);
                if c < 0 || r < 0 || c >= side as isize || r >= rows as isize {
                    continue;
                }
                let next = r as usize * side + c as usize;
                let diagonal = dx != 0 && dy != 0;
                let corner_free =
                    !diagonal || (free[row as usize * side + c as usize] && free[r as usize * side + column as usize]);
                if !free[next] || !corner_free {
                    continue;
                }
                let step = if diagonal { std::f64::consts::SQRT_2 } else { 1.0 } * self.resolution;
                let candidate = so_far + step;
                if candidate < cost[next] {
                    cost[next] = candidate;
                    parent[next] = cell;
                    open.push(OpenEntry { estimate: candidate + heuristic(next), cost: candidate, cell: next });
                }
            }
        }
        if !cost[goal].is_finite() {
            return Err(PlanError::NoPath { resolution: self.resolution, margin: self.margin });
        }
        let mut cells = vec![goal];
        while let Some(&last) = cells.last() {
            if parent[last] == usize::MAX {
                break;
            }
            cells.push(parent[last]);
        }
        cells.reverse();
        let mut points: Vec<Point2> = cells.iter().map(|&cell| centre(cell)).collect();
        points[0] = scene.start;
        let last = points.len() - 1;
        points[last] = scene.goal;
        if points.len() == 1 {
            points.push(scene.goal);
        }
        Ok(points)
    }

    /// Greedy line-of-sight pruning: from each kept point, jump to the farthest visible one.
    fn shortcut(&self, scene: &PlanarScene, points: &[Point2]) -> Vec<Point2> {
        let mut kept = vec![points[0]];
        let mut anchor = 0;
        while anchor < points.len() - 1 {
            let farthest = (anchor + 1..points.len())
                .rev()
                .find(|&j| self.segment_free(scene, &points[anchor], &points[j]))
                .unwrap_or(anchor + 1);
            kept.push(points[farthest]);
            anchor = farthest;
        }
        kept
    }

    fn segment_free(&self, scene: &PlanarScene, a: &Point2, b: &Point2) -> bool {
        let length = super::geometry::distance2(a, b);
        let steps = (length / (self.resolution / 4.0)).ceil().max(1.0) as usize;
        (0..=steps).all(|i| {
            let t = i as f64 / steps as f64;
            self.is_free(scene, &[a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t], self.margin)
        })
    }
}

/// The scene in the model's table frame, as a planning problem between its route's end points.
pub fn planar_scene(scene: &Scene) -> (PlanarScene, PlanarFrame) {
    planar_scene_scaled(scene, FrameScale::Table)
}

/// The scene in the model frame at `scale` (the metric frame for models trained on metric
/// data), as a planning problem between its route's end points; the bounds are the table's.
pub fn planar_scene_scaled(scene: &Scene, scale: FrameScale) -> (PlanarScene, PlanarFrame) {
    let frame = PlanarFrame::for_scene_scaled(scene, scale);
    let objects = scene
        .objects
        .iter()
        .map(|o| PlanarObject {
            label: o.label.clone(),
            centre: frame.to_model(&[o.position[0], o.position[1], 0.0]),
            radius: frame.length_to_model(o.radius),
        })
        .collect();
    let corner_a = frame.to_model(&[scene.table.min[0], scene.table.min[1], 0.0]);
    let corner_b = frame.to_model(&[scene.table.max[0], scene.table.max[1], 0.0]);
    let bounds = Bounds {
        min: [corner_a[0].min(corner_b[0]), corner_a[1].min(corner_b[1])],
        max: [corner_a[0].max(corner_b[0]), corner_a[1].max(corner_b[1])],
    };
    let (start, goal) = route_ends(scene);
    let planar = PlanarScene { objects, bounds, start: frame.to_model(&start), goal: frame.to_model(&goal) };
    (planar, frame)
}

fn route_ends(scene: &Scene) -> ([f64; 3], [f64; 3]) {
    match &scene.route {
        crate::scene::Route::StartGoal { start, goal } => (*start, *goal),
        crate::scene::Route::Waypoints(trajectory) => {
            let points = trajectory.waypoints();
            (points[0], points[points.len() - 1])
        }
    }
}

/// Plans the original route between the scene's start and goal (the end waypoints when it gives
/// waypoints) with the default planner: [`DEFAULT_ROUTE_WAYPOINTS`] world waypoints, heights
/// interpolated linearly from the start's to the goal's along the path.
pub fn plan_route(scene: &Scene) -> Result<Trajectory, PlanError> {
    let (planar, frame) = planar_scene(scene);
    let points = GridPlanner::default().plan(&planar, DEFAULT_ROUTE_WAYPOINTS)?;
    let (start, goal) = route_ends(scene);
    let mut trajectory = frame.trajectory_to_world(&points, &Trajectory::new(vec![start, goal]));
    let last = trajectory.len() - 1;
    let mut waypoints = trajectory.waypoints().to_vec();
    waypoints[0] = start;
    waypoints[last] = goal;
    trajectory = Trajectory::new(waypoints);
    Ok(trajectory)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_disc() -> PlanarScene {
        PlanarScene {
            objects: vec![PlanarObject { label: "vase".into(), centre: [0.0, 0.0], radius: 0.1 }],
            bounds: Bounds::MAP,
            start: [-0.4, 0.0],
            goal: [0.4, 0.0],
        }
    }

    #[test]
    fn a_path_around_a_disc_keeps_the_margin_and_the_end_points() {
        let planner = GridPlanner::default();
        let path = planner.plan(&one_disc(), 20).unwrap();
        assert_eq!(path.len(), 20);
        assert_eq!(path[0], [-0.4, 0.0]);
        assert_eq!(path[19], [0.4, 0.0]);
        let clearance = one_disc().path_clearance(&path);
        assert!(clearance >= planner.margin / 2.0, "clearance {clearance}");
        assert!(clearance < 0.1, "the detour hugs the disc, clearance {clearance}");
    }

    #[test]
    fn a_start_inside_an_object_is_rejected_with_its_label() {
        let mut scene = one_disc();
        scene.start = [0.05, 0.0];
        let error = GridPlanner::default().plan(&scene, 10).unwrap_err();
        assert!(error.to_string().contains("vase"), "{error}");
    }

    #[test]
    fn a_wall_of_objects_gives_no_path() {
        let mut scene = one_disc();
        scene.objects = (0..6)
            .map(|i| PlanarObject { label: format!("o{i}"), centre: [0.0, -0.5 + 0.2 * i as f64], radius: 0.12 })
            .collect();
        let error = GridPlanner::default().plan(&scene, 10).unwrap_err();
        assert!(matches!(error, PlanError::NoPath { .. }), "{error}");
    }

    #[test]
    fn a_map_needing_too_many_cells_is_refused_before_allocating_them() {
        let mut scene = one_disc();
        scene.bounds = Bounds { min: [-1e6, -1e6], max: [1e6, 1e6] };
        let error = GridPlanner::default().plan(&scene, 10).unwrap_err();
        assert!(matches!(error, PlanError::GridTooLarge { max: MAX_GRID_CELLS, .. }), "{error}");
        assert!(error.to_string().contains("grids over 250000 cells are refused"), "{error}");
    }

    #[test]
    fn a_bad_resolution_names_the_value() {
        let planner = GridPlanner { resolution: 0.0, ..GridPlanner::default() };
        let error = planner.plan(&one_disc(), 10).unwrap_err();
        assert!(error.to_string().contains("resolution = 0"), "{error}");
    }

    #[test]
    fn the_workbench_route_is_planned_in_world_coordinates() {
        let scene = Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/workbench.toml")).unwrap();
        let route = plan_route(&scene).unwrap();
        assert_eq!(route.len(), DEFAULT_ROUTE_WAYPOINTS);
        assert_eq!(route.start(), Some([0.5, -0.32, 0.2]));
        assert_eq!(route.goal(), Some([0.5, 0.32, 0.2]));
        for point in route.waypoints() {
            assert!(scene.objects.iter().all(|o| o.clearance(point) > 0.0), "{point:?} collides");
            assert!(scene.table.contains(point[0], point[1]));
            assert!((point[2] - 0.2).abs() < 1e-12);
        }
    }
}
