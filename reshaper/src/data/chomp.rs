//! CHOMP (Ratliff et al. 2009): covariant gradient descent on a discretised planar path.
//!
//! The path has `points` waypoints with the start and goal fixed; the `n = points - 2` interior
//! waypoints move. With `dt = 1 / (n + 1)` and the finite-difference matrix `K`, `A = KᵀK` is the
//! tridiagonal (2, -1) metric; its inverse is precomputed in closed form. The cost is
//!
//! * smoothness `λs/2 Σ |δ(t+1) − δ(t)|² / dt` of the deformation `δ = ξ − ξ₀` from the original
//!   (so an original without commands is a fixed point and the path stays close to it);
//! * obstacles `λo Σ c(d(x)) |x'| dt`, with `d` the signed distance to every object and to the
//!   map edges and CHOMP's clearance function `c` (zero beyond `clearance` ε, quadratic inside
//!   it, linear inside the object), with the curvature-corrected functional gradient;
//! * semantic `w λ Σ s(x) dt`, `w` the intensity weight: "closer" / "further" act within
//!   `distance_radius` R of the target's edge, `s = ∓½ (1 − d/R)²`; a direction `u` has `s = −x·u`.
//!
//! Each iteration steps `ξ ← ξ − α H⁻¹ ∇F` with `H = (λs/dt) A`, the whole step scaled down so no
//! waypoint moves more than `max_step`. It has converged when the full covariant step `H⁻¹∇F`
//! moves no waypoint more than `tolerance` (a stationary point in the metric of `A`, whatever
//! `α`); the arithmetic is sequential, so results are deterministic.

use serde::{Deserialize, Serialize};

use super::geometry::{PlanarScene, clearly_longer, resample_polyline};
use super::language::CommandClass;
use crate::frame::Point2;

/// CHOMP's weights and stopping rule (model units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChompParams {
    /// Waypoints of the optimised path, ends included.
    pub points: usize,
    /// Weight of the deformation's smoothness, λs.
    pub smoothness_weight: f64,
    /// Weight of the obstacle cost, λo.
    pub obstacle_weight: f64,
    /// CHOMP's clearance ε: obstacles cost nothing farther than this.
    pub clearance: f64,
    /// Weight of the closer / further term.
    pub distance_weight: f64,
    /// Reach R of the closer / further term, measured from the target's edge.
    pub distance_radius: f64,
    /// Weight of the direction term.
    pub direction_weight: f64,
    /// The closer term fades out linearly from twice this distance to this distance from the
    /// target's edge (0: it pulls all the way to the edge), so no weight pulls a path into the
    /// safety margin.
    #[serde(default)]
    pub closer_stop: f64,
    /// Fraction α of the covariant step taken per iteration.
    pub step_size: f64,
    /// Largest move of any waypoint in one iteration.
    pub max_step: f64,
    /// Converged once the full covariant step `H⁻¹∇F` moves no waypoint more than this.
    pub tolerance: f64,
    /// Iteration cap.
    pub max_iterations: usize,
}

impl Default for ChompParams {
    fn default() -> Self {
        ChompParams {
            points: 40,
            smoothness_weight: 1.0,
            obstacle_weight: 10.0,
            clearance: 0.03,
            distance_weight: 0.6,
            distance_radius: 0.25,
            direction_weight: 0.7,
            closer_stop: 0.0,
            step_size: 0.1,
            max_step: 0.01,
            tolerance: 1e-5,
            max_iterations: 1000,
        }
    }
}

impl ChompParams {
    /// The metric frame's CHOMP (one model unit is 0.6 m): ε = 5 cm (above the 2 cm safety
    /// margin plus 1 cm), the closer / further reach 25 cm, and semantic weights tuned so a
    /// normal-intensity command moves the path about 5 cm.
    pub fn metric() -> ChompParams {
        let per_metre = 1.0 / crate::frame::METRES_PER_MODEL_UNIT;
        ChompParams {
            obstacle_weight: 15.0,
            clearance: 0.05 * per_metre,
            distance_radius: 0.25 * per_metre,
            distance_weight: 3.3,
            direction_weight: 2.6,
            closer_stop: 0.028 * per_metre,
            step_size: 0.05,
            tolerance: 5e-5,
            max_iterations: 1500,
            ..ChompParams::default()
        }
    }
}

/// What the semantic terms ask for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SemanticGoal {
    /// The command class.
    pub class: CommandClass,
    /// The target object's index, for closer and further.
    pub target: Option<usize>,
    /// The intensity weight `w` (the paper's 0.7, 1.0, 1.5).
    pub intensity: f64,
}

/// Hand-set semantic weights that act together (the Prog interface: the operator programs the
/// cost instead of naming one command class): a signed closer / further weight about one target
/// object and a weight per direction.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SemanticWeights {
    /// The object the distance weight is about; needed when `distance` is not zero.
    pub target: Option<usize>,
    /// Positive pushes the path further from the target, negative pulls it closer; it scales
    /// [`ChompParams::distance_weight`] as a goal's intensity does.
    pub distance: f64,
    /// Weights of the left, right, front and back pulls (model frame, in that order), each
    /// scaling [`ChompParams::direction_weight`]; a negative weight pulls the opposite way.
    pub directions: [f64; 4],
}

impl SemanticWeights {
    /// The direction classes `directions` weights, in its order.
    pub const DIRECTIONS: [CommandClass; 4] =
        [CommandClass::Left, CommandClass::Right, CommandClass::Front, CommandClass::Back];
}

/// What the semantic terms of one optimisation are: one command's goal or hand-set weights.
#[derive(Debug, Clone, Copy)]
enum Semantics<'a> {
    Goal(&'a SemanticGoal),
    Weights(&'a SemanticWeights),
}

/// Why CHOMP could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChompError {
    /// A parameter is out of range.
    #[error("CHOMP parameter {name} = {value} is out of range ({expected})")]
    BadParameter {
        /// The parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        expected: &'static str,
    },
    /// The initial path has fewer than two points.
    #[error("the initial path has {0} point(s); at least 2 are needed")]
    TooShort(usize),
    /// A closer / further goal without a valid target.
    #[error("a '{class}' goal needs a target object index below {objects}, got {target:?}")]
    BadTarget {
        /// The command class.
        class: CommandClass,
        /// The target given.
        target: Option<usize>,
        /// How many objects the scene has.
        objects: usize,
    },
    /// Hand-set weights with a distance weight but no valid target.
    #[error("a distance weight of {distance} needs a target object index below {objects}, got {target:?}")]
    BadWeightsTarget {
        /// The distance weight given.
        distance: f64,
        /// The target given.
        target: Option<usize>,
        /// How many objects the scene has.
        objects: usize,
    },
    /// A hand-set weight is not a finite number.
    #[error("the semantic weight {name} = {value} is not a finite number")]
    BadWeight {
        /// The weight ("distance", "left", …).
        name: &'static str,
        /// The value given.
        value: f64,
    },
}

/// The optimised path and how the optimisation went.
#[derive(Debug, Clone, PartialEq)]
pub struct ChompOutcome {
    /// The optimised path, `points` waypoints, the original's ends exactly.
    pub path: Vec<Point2>,
    /// The original resampled to `points` waypoints (the optimisation's start).
    pub original: Vec<Point2>,
    /// Iterations run.
    pub iterations: usize,
    /// Whether the stopping rule was met before the cap.
    pub converged: bool,
}

/// A CHOMP optimiser for one discretisation, with its metric inverse precomputed.
#[derive(Debug, Clone)]
pub struct Chomp {
    params: ChompParams,
    /// `A⁻¹`, row-major, `n × n`.
    metric_inverse: Vec<f64>,
}

impl Chomp {
    /// Checks the parameters and precomputes `A⁻¹`.
    pub fn new(params: ChompParams) -> Result<Chomp, ChompError> {
        let positive = [
            ("smoothness_weight", params.smoothness_weight),
            ("clearance", params.clearance),
            ("distance_radius", params.distance_radius),
            ("step_size", params.step_size),
            ("max_step", params.max_step),
            ("tolerance", params.tolerance),
        ];
        for (name, value) in positive {
            if !(value > 0.0 && value.is_finite()) {
                return Err(ChompError::BadParameter { name, value, expected: "positive and finite" });
            }
        }
        for (name, value) in [
            ("obstacle_weight", params.obstacle_weight),
            ("distance_weight", params.distance_weight),
            ("direction_weight", params.direction_weight),
        ] {
            if !(value >= 0.0 && value.is_finite()) {
                return Err(ChompError::BadParameter { name, value, expected: "non-negative and finite" });
            }
        }
        if params.step_size > 1.0 {
            return Err(ChompError::BadParameter { name: "step_size", value: params.step_size, expected: "at most 1" });
        }
        if !(3..=1000).contains(&params.points) {
            return Err(ChompError::BadParameter {
                name: "points",
                value: params.points as f64,
                expected: "3 to 1000",
            });
        }
        if params.max_iterations == 0 {
            return Err(ChompError::BadParameter { name: "max_iterations", value: 0.0, expected: "at least 1" });
        }
        let n = params.points - 2;
        let mut metric_inverse = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                let (a, b) = ((i.min(j) + 1) as f64, (i.max(j) + 1) as f64);
                metric_inverse[i * n + j] = a * ((n + 1) as f64 - b) / (n + 1) as f64;
            }
        }
        Ok(Chomp { params, metric_inverse })
    }

    /// The parameters.
    pub fn params(&self) -> &ChompParams {
        &self.params
    }

    /// Optimises `initial` (resampled to `points` waypoints) in `scene` towards `goal`.
    pub fn optimise(
        &self,
        scene: &PlanarScene,
        initial: &[Point2],
        goal: &SemanticGoal,
    ) -> Result<ChompOutcome, ChompError> {
        if initial.len() < 2 {
            return Err(ChompError::TooShort(initial.len()));
        }
        let target = match (goal.class.has_target(), goal.target) {
            (true, Some(index)) if index < scene.objects.len() => Some(index),
            (false, _) => None,
            _ => {
                return Err(ChompError::BadTarget {
                    class: goal.class,
                    target: goal.target,
                    objects: scene.objects.len(),
                });
            }
        };
        self.run(scene, initial, Semantics::Goal(goal), target)
    }

    /// Optimises `initial` (resampled to `points` waypoints) in `scene` under hand-set `weights`:
    /// the distance term about the target and every direction term at once.
    pub fn optimise_weighted(
        &self,
        scene: &PlanarScene,
        initial: &[Point2],
        weights: &SemanticWeights,
    ) -> Result<ChompOutcome, ChompError> {
        if initial.len() < 2 {
            return Err(ChompError::TooShort(initial.len()));
        }
        let named = std::iter::once(("distance", weights.distance))
            .chain(SemanticWeights::DIRECTIONS.iter().map(|class| class.name()).zip(weights.directions));
        for (name, value) in named {
            if !value.is_finite() {
                return Err(ChompError::BadWeight { name, value });
            }
        }
        let target = match weights.target {
            Some(index) if index < scene.objects.len() => Some(index),
            _ if weights.distance == 0.0 => None,
            _ => {
                return Err(ChompError::BadWeightsTarget {
                    distance: weights.distance,
                    target: weights.target,
                    objects: scene.objects.len(),
                });
            }
        };
        self.run(scene, initial, Semantics::Weights(weights), target)
    }

    /// The optimisation loop shared by both kinds of semantic terms.
    fn run(
        &self,
        scene: &PlanarScene,
        initial: &[Point2],
        semantics: Semantics<'_>,
        target: Option<usize>,
    ) -> Result<ChompOutcome, ChompError> {
        let p = &self.params;
        let original = resample_polyline(initial, p.points);
        let n = p.points - 2;
        let dt = 1.0 / (n + 1) as f64;
        let mut path = original.clone();
        let mut gradient = vec![[0.0; 2]; n];
        let mut step = vec![[0.0; 2]; n];
        let mut iterations = 0;
        let mut converged = false;
        while iterations < p.max_iterations {
            iterations += 1;
            self.gradient(scene, &original, &path, semantics, target, dt, &mut gradient);
            // step = α H⁻¹ g, H = (λs / dt) A.
            let scale = p.step_size * dt / p.smoothness_weight;
            let mut largest: f64 = 0.0;
            for (i, row) in self.metric_inverse.chunks_exact(n).enumerate() {
                let mut s = [0.0, 0.0];
                for (a, g) in row.iter().zip(&gradient) {
                    s[0] += a * g[0];
                    s[1] += a * g[1];
                }
                step[i] = [scale * s[0], scale * s[1]];
                largest = largest.max(step[i][0].hypot(step[i][1]));
            }
            let shrink = if largest > p.max_step { p.max_step / largest } else { 1.0 };
            for (point, s) in path[1..=n].iter_mut().zip(&step) {
                point[0] -= shrink * s[0];
                point[1] -= shrink * s[1];
            }
            if largest / p.step_size < p.tolerance {
                converged = true;
                break;
            }
        }
        Ok(ChompOutcome { path, original, iterations, converged })
    }

    /// The gradient of the whole cost at the interior waypoints of `path`.
    #[allow(clippy::too_many_arguments)]
    fn gradient(
        &self,
        scene: &PlanarScene,
        original: &[Point2],
        path: &[Point2],
        semantics: Semantics<'_>,
        target: Option<usize>,
        dt: f64,
        out: &mut [Point2],
    ) {
        let p = &self.params;
        let delta = |t: usize| [path[t][0] - original[t][0], path[t][1] - original[t][1]];
        for (index, g) in out.iter_mut().enumerate() {
            let t = index + 1;
            let (previous, here, next) = (delta(t - 1), delta(t), delta(t + 1));
            // Smoothness: (λs / dt) (A δ)_t.
            let smooth = p.smoothness_weight / dt;
            let mut total =
                [smooth * (2.0 * here[0] - previous[0] - next[0]), smooth * (2.0 * here[1] - previous[1] - next[1])];
            // Obstacles: |x'| [(I − x̂'x̂'ᵀ) ∇c − c κ] dt.
            let x = path[t];
            let velocity =
                [(path[t + 1][0] - path[t - 1][0]) / (2.0 * dt), (path[t + 1][1] - path[t - 1][1]) / (2.0 * dt)];
            let speed = velocity[0].hypot(velocity[1]);
            if p.obstacle_weight > 0.0 && speed > 1e-12 {
                let (cost, grad) = self.obstacle_cost(scene, &x);
                if cost > 0.0 {
                    let unit = [velocity[0] / speed, velocity[1] / speed];
                    let project = |v: [f64; 2]| {
                        let along = v[0] * unit[0] + v[1] * unit[1];
                        [v[0] - along * unit[0], v[1] - along * unit[1]]
                    };
                    let acceleration = [
                        (path[t + 1][0] - 2.0 * x[0] + path[t - 1][0]) / (dt * dt),
                        (path[t + 1][1] - 2.0 * x[1] + path[t - 1][1]) / (dt * dt),
                    ];
                    let curvature = project(acceleration).map(|k| k / (speed * speed));
                    let normal = project(grad);
                    total[0] += p.obstacle_weight * speed * (normal[0] - cost * curvature[0]) * dt;
                    total[1] += p.obstacle_weight * speed * (normal[1] - cost * curvature[1]) * dt;
                }
            }
            // Semantic terms.
            match semantics {
                Semantics::Goal(goal) => {
                    let semantic_weight =
                        goal.intensity * if goal.class.has_target() { p.distance_weight } else { p.direction_weight };
                    let semantic = match (target, goal.class.direction()) {
                        // Further: descending pushes away; closer: descending pulls in.
                        (Some(index), _) => {
                            let sign = if goal.class == CommandClass::Further { -1.0 } else { 1.0 };
                            self.distance_gradient(scene, index, &x, sign)
                        }
                        (None, Some(u)) => [-u[0], -u[1]],
                        (None, None) => [0.0, 0.0],
                    };
                    total[0] += semantic_weight * semantic[0] * dt;
                    total[1] += semantic_weight * semantic[1] * dt;
                }
                Semantics::Weights(weights) => {
                    if let Some(index) = target {
                        // A positive weight descends away from the target, as "further" does.
                        let semantic = self.distance_gradient(scene, index, &x, -1.0);
                        let weight = weights.distance * p.distance_weight;
                        total[0] += weight * semantic[0] * dt;
                        total[1] += weight * semantic[1] * dt;
                    }
                    for (class, value) in SemanticWeights::DIRECTIONS.iter().zip(weights.directions) {
                        let u = class.direction().unwrap_or([0.0, 0.0]);
                        let weight = value * p.direction_weight;
                        total[0] += weight * -u[0] * dt;
                        total[1] += weight * -u[1] * dt;
                    }
                }
            }
            *g = total;
        }
    }

    /// The closer / further term's gradient at `x` for object `index`, times `sign` (−1 for
    /// further, 1 for closer): zero beyond `distance_radius` of the object's edge.
    fn distance_gradient(&self, scene: &PlanarScene, index: usize, x: &Point2, sign: f64) -> Point2 {
        let p = &self.params;
        let object = &scene.objects[index];
        let away = [x[0] - object.centre[0], x[1] - object.centre[1]];
        let length = away[0].hypot(away[1]).max(1e-12);
        let edge = length - object.radius;
        if edge < p.distance_radius {
            let mut magnitude = (1.0 - edge.max(0.0) / p.distance_radius) / p.distance_radius;
            if sign > 0.0 && p.closer_stop > 0.0 {
                // Closer fades out between 2 × closer_stop and closer_stop from the edge.
                magnitude *= ((edge - p.closer_stop) / p.closer_stop).clamp(0.0, 1.0);
            }
            [sign * magnitude * away[0] / length, sign * magnitude * away[1] / length]
        } else {
            [0.0, 0.0]
        }
    }

    /// CHOMP's clearance cost summed over every object and map edge, and its spatial gradient.
    fn obstacle_cost(&self, scene: &PlanarScene, x: &Point2) -> (f64, Point2) {
        let epsilon = self.params.clearance;
        let mut cost = 0.0;
        let mut grad = [0.0, 0.0];
        let mut add = |distance: f64, normal: Point2| {
            if distance >= epsilon {
                return;
            }
            let (c, slope) = if distance < 0.0 {
                (-distance + epsilon / 2.0, -1.0)
            } else {
                ((distance - epsilon).powi(2) / (2.0 * epsilon), (distance - epsilon) / epsilon)
            };
            cost += c;
            grad[0] += slope * normal[0];
            grad[1] += slope * normal[1];
        };
        for object in &scene.objects {
            let offset = [x[0] - object.centre[0], x[1] - object.centre[1]];
            if clearly_longer(offset, object.radius + epsilon) {
                continue;
            }
            let length = offset[0].hypot(offset[1]).max(1e-12);
            let normal = [offset[0] / length, offset[1] / length];
            add(length - object.radius, normal);
        }
        let b = &scene.bounds;
        add(x[0] - b.min[0], [1.0, 0.0]);
        add(b.max[0] - x[0], [-1.0, 0.0]);
        add(x[1] - b.min[1], [0.0, 1.0]);
        add(b.max[1] - x[1], [0.0, -1.0]);
        (cost, grad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::geometry::{Bounds, PlanarObject, centroid, min_clearance_to};

    fn scene() -> PlanarScene {
        PlanarScene {
            objects: vec![PlanarObject { label: "jug".into(), centre: [0.0, 0.12], radius: 0.07 }],
            bounds: Bounds::MAP,
            start: [-0.4, 0.0],
            goal: [0.4, 0.0],
        }
    }

    fn line() -> Vec<Point2> {
        (0..40).map(|i| [-0.4 + 0.8 * i as f64 / 39.0, 0.0]).collect()
    }

    #[test]
    fn the_metric_inverse_inverts_the_finite_difference_metric() {
        let chomp = Chomp::new(ChompParams { points: 7, ..ChompParams::default() }).unwrap();
        let n: usize = 5;
        for i in 0..n {
            for j in 0..n {
                let product: f64 = (0..n)
                    .map(|k| {
                        let a = if i == k {
                            2.0
                        } else if i.abs_diff(k) == 1 {
                            -1.0
                        } else {
                            0.0
                        };
                        a * chomp.metric_inverse[k * n + j]
                    })
                    .sum();
                assert!((product - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn without_a_push_the_original_is_kept() {
        let chomp = Chomp::new(ChompParams::default()).unwrap();
        let goal = SemanticGoal { class: CommandClass::Left, target: None, intensity: 0.0 };
        let outcome = chomp.optimise(&scene(), &line(), &goal).unwrap();
        assert!(outcome.converged);
        assert_eq!(outcome.path, outcome.original);
    }

    #[test]
    fn further_moves_away_and_closer_moves_in_without_entering() {
        let chomp = Chomp::new(ChompParams::default()).unwrap();
        let jug = &scene().objects[0];
        let before = min_clearance_to(&line(), jug);
        for (class, sign) in [(CommandClass::Further, 1.0), (CommandClass::Closer, -1.0)] {
            let goal = SemanticGoal { class, target: Some(0), intensity: 1.5 };
            let outcome = chomp.optimise(&scene(), &line(), &goal).unwrap();
            assert!(outcome.converged, "{class} did not converge");
            let after = min_clearance_to(&outcome.path, jug);
            assert!(sign * (after - before) > 0.01, "{class}: {before} -> {after}");
            assert!(after > 0.0);
            assert_eq!(outcome.path[0], [-0.4, 0.0]);
            assert_eq!(outcome.path[39], [0.4, 0.0]);
        }
    }

    #[test]
    fn a_direction_moves_the_centroid_that_way() {
        let chomp = Chomp::new(ChompParams::default()).unwrap();
        let goal = SemanticGoal { class: CommandClass::Back, target: None, intensity: 1.0 };
        let outcome = chomp.optimise(&scene(), &line(), &goal).unwrap();
        assert!(centroid(&outcome.path)[1] < -0.02);
    }

    #[test]
    fn a_closer_goal_without_target_is_an_error() {
        let chomp = Chomp::new(ChompParams::default()).unwrap();
        let goal = SemanticGoal { class: CommandClass::Closer, target: Some(3), intensity: 1.0 };
        let error = chomp.optimise(&scene(), &line(), &goal).unwrap_err();
        assert!(error.to_string().contains("Some(3)"), "{error}");
    }

    #[test]
    fn weights_of_one_class_give_that_command_s_path() {
        let chomp = Chomp::new(ChompParams::default()).unwrap();
        let further = SemanticGoal { class: CommandClass::Further, target: Some(0), intensity: 1.0 };
        let by_goal = chomp.optimise(&scene(), &line(), &further).unwrap();
        let weights = SemanticWeights { target: Some(0), distance: 1.0, directions: [0.0; 4] };
        let by_weights = chomp.optimise_weighted(&scene(), &line(), &weights).unwrap();
        assert_eq!(by_goal.path, by_weights.path);
        let back = SemanticGoal { class: CommandClass::Back, target: None, intensity: 0.7 };
        let by_goal = chomp.optimise(&scene(), &line(), &back).unwrap();
        let weights = SemanticWeights { target: None, distance: 0.0, directions: [0.0, 0.0, 0.0, 0.7] };
        let by_weights = chomp.optimise_weighted(&scene(), &line(), &weights).unwrap();
        for (a, b) in by_goal.path.iter().zip(&by_weights.path) {
            assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
        }
    }

    #[test]
    fn combined_weights_move_the_path_both_ways_at_once() {
        let chomp = Chomp::new(ChompParams::default()).unwrap();
        let jug = &scene().objects[0];
        let weights = SemanticWeights { target: Some(0), distance: 1.5, directions: [0.0, 0.0, 0.0, 1.0] };
        let outcome = chomp.optimise_weighted(&scene(), &line(), &weights).unwrap();
        assert!(outcome.converged);
        assert!(min_clearance_to(&outcome.path, jug) > min_clearance_to(&line(), jug) + 0.01);
        assert!(centroid(&outcome.path)[1] < -0.02);
        assert_eq!(outcome.path[0], [-0.4, 0.0]);
        assert_eq!(outcome.path[39], [0.4, 0.0]);
    }

    #[test]
    fn a_distance_weight_without_a_target_is_an_error_naming_it() {
        let chomp = Chomp::new(ChompParams::default()).unwrap();
        let weights = SemanticWeights { target: None, distance: -1.0, directions: [0.0; 4] };
        let error = chomp.optimise_weighted(&scene(), &line(), &weights).unwrap_err();
        assert!(error.to_string().contains("distance weight of -1"), "{error}");
        let weights = SemanticWeights { directions: [f64::NAN, 0.0, 0.0, 0.0], ..SemanticWeights::default() };
        let error = chomp.optimise_weighted(&scene(), &line(), &weights).unwrap_err();
        assert!(error.to_string().contains("left = NaN"), "{error}");
    }

    #[test]
    fn a_zero_clearance_is_rejected_by_name() {
        let error = Chomp::new(ChompParams { clearance: 0.0, ..ChompParams::default() }).unwrap_err();
        assert!(error.to_string().contains("clearance = 0"), "{error}");
    }
}
