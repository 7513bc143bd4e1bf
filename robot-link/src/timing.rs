//! Time parameterisation of a joint path.
//!
//! The joint waypoints are joined by a natural cubic spline over their cumulative joint-space
//! distance `u`, and `u` is driven through time by a smooth profile that rises from rest, cruises
//! and comes back to rest with zero acceleration at both ends. The profile is stretched uniformly
//! until every joint velocity and acceleration limit and the Cartesian speed limit hold (with a
//! margin), then sampled at a fixed period into [`JointTrajectory`] points.
//!
//! [`TimeParameterisation::parameterise_with_speeds`] times the same path by a speed profile
//! (one factor per waypoint, see [`speed_profile`]); [`measure`] finds the speed profile a
//! recorded or planned motion has.

mod measure;
mod speed_profile;

pub use measure::{JointSamples, SPEED_WINDOW_HALF_WIDTH, flange_speeds_at_waypoints, speed_profile_at_waypoints};
pub(crate) use speed_profile::check_speed_profile;
pub use speed_profile::{MAX_SPEED_FACTOR, Shortfall, SpeedProfiledTrajectory};

use crate::kinematics::{
    CARTESIAN_SPEED_MAX, JOINT_ACCELERATION_MAX, JOINT_COUNT, JOINT_VELOCITY_MAX, JointVector, PandaKinematics,
};

/// One timed state of a joint trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryPoint {
    /// Time since the start of the trajectory (s).
    pub time_from_start: f64,
    /// Joint positions (rad).
    pub positions: JointVector,
    /// Joint velocities (rad/s).
    pub velocities: JointVector,
    /// Joint accelerations (rad/s²).
    pub accelerations: JointVector,
}

/// A timed joint trajectory for joints 1..7, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrajectory {
    /// Points with strictly increasing `time_from_start`, the first at time 0.
    pub points: Vec<TrajectoryPoint>,
}

impl JointTrajectory {
    /// Duration of the trajectory (s).
    pub fn duration(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.time_from_start)
    }

    /// State at time `t` (clamped to the trajectory), by quintic Hermite interpolation of the
    /// neighbouring points. `None` for an empty trajectory.
    pub fn sample(&self, t: f64) -> Option<TrajectoryPoint> {
        let first = self.points.first()?;
        let last = self.points.last()?;
        if t <= first.time_from_start {
            return Some(first.clone());
        }
        if t >= last.time_from_start {
            return Some(last.clone());
        }
        let next = self.points.partition_point(|p| p.time_from_start <= t);
        let (a, b) = (&self.points[next - 1], &self.points[next]);
        let span = b.time_from_start - a.time_from_start;
        let local = t - a.time_from_start;
        let mut point = TrajectoryPoint {
            time_from_start: t,
            positions: [0.0; JOINT_COUNT],
            velocities: [0.0; JOINT_COUNT],
            accelerations: [0.0; JOINT_COUNT],
        };
        for j in 0..JOINT_COUNT {
            let (p, v, acc) = quintic_hermite(
                (a.positions[j], a.velocities[j], a.accelerations[j]),
                (b.positions[j], b.velocities[j], b.accelerations[j]),
                span,
                local,
            );
            point.positions[j] = p;
            point.velocities[j] = v;
            point.accelerations[j] = acc;
        }
        Some(point)
    }
}

/// Position, velocity and acceleration at `t` of the quintic through two (p, v, a) states.
fn quintic_hermite((p0, v0, a0): (f64, f64, f64), (p1, v1, a1): (f64, f64, f64), span: f64, t: f64) -> (f64, f64, f64) {
    let (t2, t3) = (span * span, span * span * span);
    let c3 = (20.0 * (p1 - p0) - (8.0 * v1 + 12.0 * v0) * span - (3.0 * a0 - a1) * t2) / (2.0 * t3);
    let c4 = (30.0 * (p0 - p1) + (14.0 * v1 + 16.0 * v0) * span + (3.0 * a0 - 2.0 * a1) * t2) / (2.0 * t3 * span);
    let c5 = (12.0 * (p1 - p0) - 6.0 * (v1 + v0) * span - (a0 - a1) * t2) / (2.0 * t3 * t2);
    let c2 = a0 / 2.0;
    let position = p0 + t * (v0 + t * (c2 + t * (c3 + t * (c4 + t * c5))));
    let velocity = v0 + t * (2.0 * c2 + t * (3.0 * c3 + t * (4.0 * c4 + t * 5.0 * c5)));
    let acceleration = 2.0 * c2 + t * (6.0 * c3 + t * (12.0 * c4 + t * 20.0 * c5));
    (position, velocity, acceleration)
}

/// Why a joint path could not be timed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimingError {
    /// The speed scale must lie in (0, 1].
    #[error("speed scale {0} is outside (0, 1]")]
    InvalidSpeedScale(f64),
    /// The sample period must be positive and finite.
    #[error("sample period {0} s is not a positive duration")]
    InvalidSamplePeriod(f64),
    /// Start and every waypoint coincide: there is nothing to move.
    #[error("the path does not move any joint (all {0} waypoints equal the start)")]
    NoMotion(usize),
    /// A joint value is NaN or infinite.
    #[error("joint waypoint {0} has a non-finite value")]
    NonFinite(usize),
    /// The speed profile does not have one factor per waypoint.
    #[error("the speed profile has {factors} factor(s) for {waypoints} waypoint(s); it needs one per waypoint")]
    SpeedCountMismatch {
        /// Factors given.
        factors: usize,
        /// Waypoints of the path.
        waypoints: usize,
    },
    /// A speed factor is NaN or infinite.
    #[error("the speed factor of waypoint {index} is {factor}, not a finite number")]
    NonFiniteSpeed {
        /// Index of the waypoint.
        index: usize,
        /// The factor given.
        factor: f64,
    },
    /// A speed factor is not in (0, [`MAX_SPEED_FACTOR`]].
    #[error("the speed factor of waypoint {index} is {factor}; factors must lie in (0, {MAX_SPEED_FACTOR}]")]
    SpeedFactorOutOfRange {
        /// Index of the waypoint.
        index: usize,
        /// The factor given.
        factor: f64,
    },
}

/// Settings of the time parameterisation.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeParameterisation {
    /// User speed scale in (0, 1]: 0.5 makes the trajectory exactly twice as long as at 1.0.
    pub speed_scale: f64,
    /// Period between output points (s).
    pub sample_period: f64,
    /// Fraction of each limit the trajectory may use (e.g. 0.95).
    pub limit_margin: f64,
}

impl Default for TimeParameterisation {
    fn default() -> Self {
        Self { speed_scale: 1.0, sample_period: 0.05, limit_margin: 0.95 }
    }
}

/// Ramp fractions of the profile tried; the fastest admissible one wins.
const RAMP_FRACTIONS: [f64; 4] = [0.1, 0.2, 0.3, 0.45];
/// Samples of the profile used to find the peak velocity and acceleration.
const CHECK_SAMPLES: usize = 1000;

impl TimeParameterisation {
    /// Timed trajectory from `start` (the robot's current joints, at rest) through `waypoints`,
    /// ending at rest with zero acceleration at the last waypoint.
    pub fn parameterise(&self, start: &JointVector, waypoints: &[JointVector]) -> Result<JointTrajectory, TimingError> {
        let timing = self.default_timing(start, waypoints)?;
        let points = sample_times(timing.duration, self.sample_period).map(|t| timing.state(t)).collect();
        Ok(JointTrajectory { points })
    }

    /// The path's spline and the fastest admissible profile for it, stretched by the speed scale.
    fn default_timing(&self, start: &JointVector, waypoints: &[JointVector]) -> Result<DefaultTiming, TimingError> {
        if !(self.speed_scale > 0.0 && self.speed_scale <= 1.0) {
            return Err(TimingError::InvalidSpeedScale(self.speed_scale));
        }
        if !(self.sample_period > 0.0 && self.sample_period.is_finite()) {
            return Err(TimingError::InvalidSamplePeriod(self.sample_period));
        }
        if let Some(index) = waypoints.iter().position(|w| w.iter().any(|v| !v.is_finite())) {
            return Err(TimingError::NonFinite(index));
        }
        let spline = PathSpline::through(start, waypoints).ok_or(TimingError::NoMotion(waypoints.len()))?;
        let kinematics = PandaKinematics::default();
        let margin = self.margin();
        let (duration, ramp) = RAMP_FRACTIONS
            .iter()
            .map(|&ramp| (spline.minimum_duration(&kinematics, &Profile::new(ramp), margin), ramp))
            .fold(
                (f64::INFINITY, RAMP_FRACTIONS[0]),
                |best, candidate| {
                    if candidate.0 < best.0 { candidate } else { best }
                },
            );
        Ok(DefaultTiming { spline, profile: Profile::new(ramp), duration: duration / self.speed_scale })
    }

    /// The fraction of each limit a trajectory may use.
    fn margin(&self) -> f64 {
        self.limit_margin.clamp(0.01, 1.0)
    }
}

/// Output times `0, period, 2·period, …` up to and including `duration`.
fn sample_times(duration: f64, period: f64) -> impl Iterator<Item = f64> {
    let steps = (duration / period).ceil().max(1.0) as usize;
    (0..=steps).map(move |step| (step as f64 * period).min(duration))
}

/// The default timing of one path: its spline driven by one profile over `duration`.
struct DefaultTiming {
    spline: PathSpline,
    profile: Profile,
    duration: f64,
}

impl DefaultTiming {
    /// State at default time `t`.
    fn state(&self, t: f64) -> TrajectoryPoint {
        self.spline.state(&self.profile, self.duration, t)
    }

    /// Path parameter (cumulative joint-space distance) reached at default time `t`.
    fn path_position(&self, t: f64) -> f64 {
        self.spline.length() * self.profile.at(t / self.duration).0
    }

    /// The default time at which the path parameter reaches `u` (by bisection: it only grows).
    fn time_at_path_position(&self, u: f64) -> f64 {
        if u >= self.spline.length() {
            return self.duration;
        }
        let (mut early, mut late) = (0.0, self.duration);
        for _ in 0..60 {
            let middle = 0.5 * (early + late);
            if self.path_position(middle) < u {
                early = middle;
            } else {
                late = middle;
            }
        }
        late
    }
}

/// The segment `[nodes[k], nodes[k + 1]]` holding `x` (the first or last one beyond the ends).
fn segment_index(nodes: &[f64], x: f64) -> usize {
    nodes.partition_point(|node| *node <= x).clamp(1, nodes.len() - 1) - 1
}

/// Profile `s(τ)` on τ ∈ [0, 1] from 0 to 1: smoothstep velocity ramps around a cruise.
struct Profile {
    ramp: f64,
    cruise: f64,
}

impl Profile {
    fn new(ramp: f64) -> Self {
        Self { ramp, cruise: 1.0 / (1.0 - ramp) }
    }

    /// (s, ds/dτ, d²s/dτ²) at τ.
    fn at(&self, tau: f64) -> (f64, f64, f64) {
        let (rho, v) = (self.ramp, self.cruise);
        let ramp_up = |x: f64| {
            (
                v * rho * (x.powi(3) - x.powi(4) / 2.0),
                v * (3.0 * x * x - 2.0 * x.powi(3)),
                v / rho * 6.0 * x * (1.0 - x),
            )
        };
        let tau = tau.clamp(0.0, 1.0);
        if tau < rho {
            ramp_up(tau / rho)
        } else if tau > 1.0 - rho {
            let (s, ds, dds) = ramp_up((1.0 - tau) / rho);
            (1.0 - s, ds, -dds)
        } else {
            (v * rho / 2.0 + v * (tau - rho), v, 0.0)
        }
    }
}

/// Natural cubic spline of the joints over cumulative joint-space distance.
struct PathSpline {
    knots: Vec<f64>,
    values: Vec<JointVector>,
    curvature: Vec<JointVector>,
    /// The knot of each waypoint: a waypoint equal to the one before it shares that one's knot
    /// (the start's knot is 0).
    waypoint_knots: Vec<usize>,
}

impl PathSpline {
    /// `None` when the path has no length.
    fn through(start: &JointVector, waypoints: &[JointVector]) -> Option<Self> {
        let mut values = vec![*start];
        let mut knots = vec![0.0];
        let mut waypoint_knots = Vec::with_capacity(waypoints.len());
        for waypoint in waypoints {
            let last = values.last().copied().unwrap_or(*start);
            let step = distance(&last, waypoint);
            if step > 1e-9 {
                knots.push(knots.last().copied().unwrap_or(0.0) + step);
                values.push(*waypoint);
            }
            waypoint_knots.push(knots.len() - 1);
        }
        if values.len() < 2 {
            return None;
        }
        let curvature = natural_spline_curvature(&knots, &values);
        Some(Self { knots, values, curvature, waypoint_knots })
    }

    fn length(&self) -> f64 {
        self.knots.last().copied().unwrap_or(0.0)
    }

    /// (q, dq/du, d²q/du²) at u.
    fn at(&self, u: f64) -> (JointVector, JointVector, JointVector) {
        let u = u.clamp(0.0, self.length());
        let segment = segment_index(&self.knots, u);
        let (u0, u1) = (self.knots[segment], self.knots[segment + 1]);
        let h = u1 - u0;
        let (a, b) = ((u1 - u) / h, (u - u0) / h);
        let (y0, y1) = (&self.values[segment], &self.values[segment + 1]);
        let (m0, m1) = (&self.curvature[segment], &self.curvature[segment + 1]);
        let mut q = [0.0; JOINT_COUNT];
        let mut dq = [0.0; JOINT_COUNT];
        let mut ddq = [0.0; JOINT_COUNT];
        for j in 0..JOINT_COUNT {
            q[j] = a * y0[j] + b * y1[j] + ((a.powi(3) - a) * m0[j] + (b.powi(3) - b) * m1[j]) * h * h / 6.0;
            dq[j] = (y1[j] - y0[j]) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0[j] + (3.0 * b * b - 1.0) / 6.0 * h * m1[j];
            ddq[j] = a * m0[j] + b * m1[j];
        }
        (q, dq, ddq)
    }

    /// Shortest duration for which `profile` keeps every limit, scaled by `margin`.
    fn minimum_duration(&self, kinematics: &PandaKinematics, profile: &Profile, margin: f64) -> f64 {
        let length = self.length();
        let mut needed: f64 = 0.0;
        for i in 0..=CHECK_SAMPLES {
            let tau = i as f64 / CHECK_SAMPLES as f64;
            let (s, ds, dds) = profile.at(tau);
            let (q, dq, ddq) = self.at(length * s);
            // At duration 1: velocity = dq·L·ds, acceleration = ddq·(L·ds)² + dq·L·dds.
            for j in 0..JOINT_COUNT {
                let velocity = dq[j] * length * ds;
                let acceleration = ddq[j] * (length * ds).powi(2) + dq[j] * length * dds;
                needed = needed
                    .max(velocity.abs() / (JOINT_VELOCITY_MAX[j] * margin))
                    .max((acceleration.abs() / (JOINT_ACCELERATION_MAX[j] * margin)).sqrt());
            }
            let cartesian_speed = kinematics.flange_speed(&q, &dq.map(|d| d * (length * ds)));
            needed = needed.max(cartesian_speed / (CARTESIAN_SPEED_MAX * margin));
        }
        needed.max(1e-3)
    }

    fn state(&self, profile: &Profile, duration: f64, t: f64) -> TrajectoryPoint {
        let length = self.length();
        let (s, ds, dds) = profile.at(t / duration);
        let (q, dq, ddq) = self.at(length * s);
        let rate = length * ds / duration;
        let rate_change = length * dds / (duration * duration);
        TrajectoryPoint {
            time_from_start: t,
            positions: q,
            velocities: std::array::from_fn(|j| dq[j] * rate),
            accelerations: std::array::from_fn(|j| ddq[j] * rate * rate + dq[j] * rate_change),
        }
    }
}

fn distance(a: &JointVector, b: &JointVector) -> f64 {
    a.iter().zip(b.iter()).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

/// Second derivatives at the knots of the natural cubic spline (zero at both ends).
fn natural_spline_curvature(knots: &[f64], values: &[JointVector]) -> Vec<JointVector> {
    let n = knots.len();
    let mut curvature = vec![[0.0; JOINT_COUNT]; n];
    if n < 3 {
        return curvature;
    }
    // Thomas algorithm on the interior knots, all joints at once.
    let interior = n - 2;
    let mut diagonal = vec![0.0; interior];
    let mut upper = vec![0.0; interior];
    let mut rhs = vec![[0.0; JOINT_COUNT]; interior];
    for i in 0..interior {
        let (h0, h1) = (knots[i + 1] - knots[i], knots[i + 2] - knots[i + 1]);
        diagonal[i] = 2.0 * (h0 + h1);
        upper[i] = h1;
        for j in 0..JOINT_COUNT {
            rhs[i][j] = 6.0 * ((values[i + 2][j] - values[i + 1][j]) / h1 - (values[i + 1][j] - values[i][j]) / h0);
        }
        if i > 0 {
            let lower = h0;
            let factor = lower / diagonal[i - 1];
            diagonal[i] -= factor * upper[i - 1];
            let previous = rhs[i - 1];
            for j in 0..JOINT_COUNT {
                rhs[i][j] -= factor * previous[j];
            }
        }
    }
    for i in (0..interior).rev() {
        for j in 0..JOINT_COUNT {
            let next = if i + 1 < interior { curvature[i + 2][j] } else { 0.0 };
            curvature[i + 1][j] = (rhs[i][j] - upper[i] * next) / diagonal[i];
        }
    }
    curvature
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::READY_POSE;

    /// Twenty joint waypoints along a straight joint-space line from the ready pose.
    pub(super) fn path() -> Vec<JointVector> {
        (1..=20)
            .map(|i| {
                let f = i as f64 / 20.0;
                std::array::from_fn(|j| READY_POSE[j] + 0.6 * f * ((j as f64) - 3.0) / 3.0)
            })
            .collect()
    }

    #[test]
    fn trajectory_starts_and_ends_at_rest_on_the_requested_states() {
        let waypoints = path();
        let trajectory = TimeParameterisation::default().parameterise(&READY_POSE, &waypoints).unwrap();
        let (first, last) = (&trajectory.points[0], trajectory.points.last().unwrap());
        assert_eq!(first.time_from_start, 0.0);
        assert_eq!(first.positions, READY_POSE);
        for (j, goal) in waypoints[19].iter().enumerate() {
            assert_eq!(first.velocities[j], 0.0);
            assert!(first.accelerations[j].abs() < 1e-9);
            assert!((last.positions[j] - goal).abs() < 1e-9);
            assert!(last.velocities[j].abs() < 1e-9);
            assert!(last.accelerations[j].abs() < 1e-9);
        }
    }

    /// Every joint velocity and acceleration and the flange's speed within the limits, densely
    /// between the points too.
    pub(super) fn assert_within_limits(trajectory: &JointTrajectory) {
        let kinematics = PandaKinematics::default();
        let dense = (0..=2000).map(|i| trajectory.duration() * i as f64 / 2000.0);
        for t in dense {
            let point = trajectory.sample(t).unwrap();
            for j in 0..JOINT_COUNT {
                assert!(point.velocities[j].abs() <= JOINT_VELOCITY_MAX[j], "joint {j} v at {t}");
                assert!(point.accelerations[j].abs() <= JOINT_ACCELERATION_MAX[j], "joint {j} a at {t}");
            }
            let speed = kinematics.flange_speed(&point.positions, &point.velocities);
            assert!(speed <= CARTESIAN_SPEED_MAX, "flange at {speed} m/s at {t}");
        }
    }

    #[test]
    fn trajectory_respects_velocity_and_acceleration_limits() {
        let trajectory = TimeParameterisation::default().parameterise(&READY_POSE, &path()).unwrap();
        assert_within_limits(&trajectory);
        // Not needlessly slow: some limit is used to at least 80 %.
        let peak = trajectory
            .points
            .iter()
            .flat_map(|p| {
                (0..JOINT_COUNT).map(move |j| {
                    (p.velocities[j].abs() / JOINT_VELOCITY_MAX[j])
                        .max(p.accelerations[j].abs() / JOINT_ACCELERATION_MAX[j])
                })
            })
            .fold(0.0, f64::max);
        assert!(peak > 0.8, "peak limit use {peak}");
    }

    #[test]
    fn half_speed_scale_doubles_the_duration() {
        let full = TimeParameterisation::default().parameterise(&READY_POSE, &path()).unwrap();
        let half =
            TimeParameterisation { speed_scale: 0.5, ..Default::default() }.parameterise(&READY_POSE, &path()).unwrap();
        assert!((half.duration() - 2.0 * full.duration()).abs() < 1e-9);
    }

    #[test]
    fn invalid_speed_scale_and_empty_motion_are_errors() {
        let zero = TimeParameterisation { speed_scale: 0.0, ..Default::default() };
        assert_eq!(zero.parameterise(&READY_POSE, &path()), Err(TimingError::InvalidSpeedScale(0.0)));
        let standing = TimeParameterisation::default().parameterise(&READY_POSE, &[READY_POSE]);
        assert_eq!(standing, Err(TimingError::NoMotion(1)));
    }

    #[test]
    fn sampling_between_points_reproduces_the_points() {
        let trajectory = TimeParameterisation::default().parameterise(&READY_POSE, &path()).unwrap();
        let point = &trajectory.points[5];
        let sampled = trajectory.sample(point.time_from_start).unwrap();
        for j in 0..JOINT_COUNT {
            assert!((sampled.positions[j] - point.positions[j]).abs() < 1e-12);
        }
    }
}
