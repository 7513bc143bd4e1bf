//! Timing a joint path by a speed profile: one factor per waypoint, 1.0 being the speed of the
//! default timing ([`TimeParameterisation::parameterise`]).
//!
//! The default trajectory `q_d(σ)` is re-timed: its time σ runs at the rate `r = dσ/dt`, the
//! local factor. Joint velocities become `q_d'(σ)·r` and accelerations `q_d''(σ)·r² + q_d'(σ)·ṙ`,
//! so the path stays the same and only the speed along it changes. The factors are interpolated
//! between waypoints by a monotone cubic (PCHIP) over the path parameter (cumulative joint-space
//! distance), which stays within the neighbouring factors; the start takes the first waypoint's
//! factor. The rate is computed on a grid of [`WARP_SEGMENTS`] equal steps of σ, `r²` linear in σ
//! (constant `ṙ`) within a step, so the velocity is continuous and the motion starts and ends
//! at rest as the default one does.
//!
//! Limits: at each grid node `r²` is capped so that every joint velocity and the flange's speed
//! stay within the limits times `limit_margin` (and `q_d''·r²` within the acceleration limits);
//! then a backward and a forward pass over the grid bound `ṙ` by the joint acceleration limits,
//! slowing down early where a slower part comes (the reachability passes of time-optimal path
//! parameterisation). The rate is then smoothed, never upwards, so that its changes spread over
//! at least two output periods: the points are interpolated as quintics (by
//! [`JointTrajectory::sample`] and by a `joint_trajectory_controller`), which overshoot a sudden
//! change of acceleration between two points. The interpolated trajectory is checked between its
//! points; if it breaks a limit, the rate changes get a smaller share of the acceleration
//! headroom (see [`ACCELERATION_SHARES`]). The default trajectory's own use of each limit is
//! always allowed, so with every factor 1.0 the result is the default trajectory, point for
//! point. Where a limit binds, the factor achieved is lower than the one asked for; both are
//! reported per waypoint.

use super::{DefaultTiming, JointTrajectory, PathSpline, TimeParameterisation, TimingError, TrajectoryPoint};
use super::{sample_times, segment_index};
use crate::kinematics::{
    CARTESIAN_SPEED_MAX, JOINT_ACCELERATION_MAX, JOINT_COUNT, JOINT_VELOCITY_MAX, JointVector, PandaKinematics,
};

/// The largest speed factor a waypoint may ask for (three times the default speed); the limits
/// usually bind well before it.
pub const MAX_SPEED_FACTOR: f64 = 3.0;
/// Shares of the acceleration headroom the rate changes may use, tried largest first until the
/// smoothed trajectory keeps every limit between its points too; if none does, the whole path
/// runs at its slowest factor (at most 1), which keeps the default timing's limits.
const ACCELERATION_SHARES: [f64; 5] = [1.0, 0.8, 0.6, 0.4, 0.2];
/// Grid steps of the re-timing (a power of two, so that the grid's nodes are exact fractions of
/// the default duration).
const WARP_SEGMENTS: usize = 2048;
/// Relative shortfall below which a waypoint counts as having got its factor.
const SHORTFALL_TOLERANCE: f64 = 1e-3;

/// A trajectory timed by a speed profile, and what the limits let it achieve.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedProfiledTrajectory {
    /// The timed trajectory.
    pub trajectory: JointTrajectory,
    /// The factor asked for at each waypoint.
    pub requested: Vec<f64>,
    /// The factor achieved at each waypoint: the requested one unless a limit binds there (or
    /// the arm must already slow down for a slower part ahead, or cannot yet have sped up).
    pub achieved: Vec<f64>,
    /// When the trajectory passes each waypoint (s from its start).
    pub waypoint_times: Vec<f64>,
}

/// Where the limits kept a waypoint furthest below its requested factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shortfall {
    /// Index of the waypoint.
    pub waypoint: usize,
    /// The factor asked for there.
    pub requested: f64,
    /// The factor achieved there.
    pub achieved: f64,
}

impl std::fmt::Display for Shortfall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "waypoint {} runs at {:.2}x the default speed instead of {:.2}x: the joint and flange limits bind",
            self.waypoint, self.achieved, self.requested
        )
    }
}

impl SpeedProfiledTrajectory {
    /// The waypoint whose achieved factor falls furthest (relatively) below the requested one;
    /// `None` when every waypoint got its factor (to 0.1 %).
    pub fn largest_shortfall(&self) -> Option<Shortfall> {
        self.requested
            .iter()
            .zip(&self.achieved)
            .enumerate()
            .map(|(waypoint, (&requested, &achieved))| Shortfall { waypoint, requested, achieved })
            .filter(|s| s.achieved < s.requested * (1.0 - SHORTFALL_TOLERANCE))
            .min_by(|a, b| (a.achieved / a.requested).total_cmp(&(b.achieved / b.requested)))
    }
}

impl TimeParameterisation {
    /// Timed trajectory from `start` (at rest) through `waypoints`, like
    /// [`TimeParameterisation::parameterise`], with the speed along the path scaled by `speeds`:
    /// one factor per waypoint in (0, [`MAX_SPEED_FACTOR`]], 1.0 the default speed (which already
    /// includes `speed_scale`). Every limit still holds: where a factor would break one, the
    /// speed there is lowered only as far as needed, and the result says what was achieved.
    pub fn parameterise_with_speeds(
        &self,
        start: &JointVector,
        waypoints: &[JointVector],
        speeds: &[f64],
    ) -> Result<SpeedProfiledTrajectory, TimingError> {
        check_speed_profile(speeds, waypoints.len())?;
        let timing = self.default_timing(start, waypoints)?;
        let grid = RateGrid::new(&timing, &FactorCurve::at_knots(&timing.spline, speeds), self.margin());
        let period = self.sample_period;
        let sample = |warp: TimeWarp| {
            let points = sample_times(warp.duration(), period).map(|t| warp.state(&timing, t)).collect();
            (JointTrajectory { points }, warp)
        };
        let (trajectory, warp) = ACCELERATION_SHARES
            .iter()
            .map(|&share| sample(grid.smoothed_warp(share, period)))
            .find(|(trajectory, _)| keeps_limits_between_points(trajectory))
            .unwrap_or_else(|| {
                let slowest = speeds.iter().copied().fold(1.0, f64::min);
                sample(TimeWarp::through(grid.sigma.clone(), vec![slowest; grid.sigma.len()]))
            });
        let passes: Vec<f64> = timing
            .spline
            .waypoint_knots
            .iter()
            .map(|&knot| timing.time_at_path_position(timing.spline.knots[knot]))
            .collect();
        Ok(SpeedProfiledTrajectory {
            trajectory,
            requested: speeds.to_vec(),
            achieved: passes.iter().map(|&sigma| warp.rate_at(sigma)).collect(),
            waypoint_times: passes.iter().map(|&sigma| warp.time_at(sigma)).collect(),
        })
    }
}

/// One factor per waypoint, each finite and in (0, [`MAX_SPEED_FACTOR`]].
pub(crate) fn check_speed_profile(speeds: &[f64], waypoints: usize) -> Result<(), TimingError> {
    if speeds.len() != waypoints {
        return Err(TimingError::SpeedCountMismatch { factors: speeds.len(), waypoints });
    }
    for (index, &factor) in speeds.iter().enumerate() {
        if !factor.is_finite() {
            return Err(TimingError::NonFiniteSpeed { index, factor });
        }
        if !(factor > 0.0 && factor <= MAX_SPEED_FACTOR) {
            return Err(TimingError::SpeedFactorOutOfRange { index, factor });
        }
    }
    Ok(())
}

/// The requested factor along the path parameter: a monotone cubic (Fritsch–Carlson) through
/// one factor per spline knot.
struct FactorCurve {
    knots: Vec<f64>,
    values: Vec<f64>,
    slopes: Vec<f64>,
}

impl FactorCurve {
    /// Each knot takes the smallest factor of the waypoints on it; the start's knot also the
    /// first waypoint's.
    fn at_knots(spline: &PathSpline, speeds: &[f64]) -> Self {
        let mut values = vec![f64::INFINITY; spline.knots.len()];
        values[0] = speeds[0];
        for (&knot, &speed) in spline.waypoint_knots.iter().zip(speeds) {
            values[knot] = values[knot].min(speed);
        }
        let knots = spline.knots.clone();
        let secants: Vec<f64> =
            (1..knots.len()).map(|k| (values[k] - values[k - 1]) / (knots[k] - knots[k - 1])).collect();
        let mut slopes = vec![0.0; knots.len()];
        slopes[0] = secants[0];
        slopes[knots.len() - 1] = secants[secants.len() - 1];
        for k in 1..knots.len() - 1 {
            let (before, after) = (secants[k - 1], secants[k]);
            if before * after > 0.0 {
                let (h0, h1) = (knots[k] - knots[k - 1], knots[k + 1] - knots[k]);
                let (w0, w1) = (2.0 * h1 + h0, h1 + 2.0 * h0);
                slopes[k] = (w0 + w1) / (w0 / before + w1 / after);
            }
        }
        Self { knots, values, slopes }
    }

    /// The factor at path parameter `u`. Between equal factors it is exactly that factor.
    fn at(&self, u: f64) -> f64 {
        let k = segment_index(&self.knots, u);
        let h = self.knots[k + 1] - self.knots[k];
        let x = ((u - self.knots[k]) / h).clamp(0.0, 1.0);
        let (x2, x3) = (x * x, x * x * x);
        let rise = 3.0 * x2 - 2.0 * x3;
        let (start_tangent, end_tangent) = (x3 - 2.0 * x2 + x, x3 - x2);
        self.values[k]
            + (self.values[k + 1] - self.values[k]) * rise
            + h * (self.slopes[k] * start_tangent + self.slopes[k + 1] * end_tangent)
    }
}

/// What limits the rate at one node of the grid.
struct NodeLimits {
    /// Largest allowed squared rate: the requested factor squared, lowered by the velocity,
    /// flange speed and (at zero `ṙ`) acceleration limits.
    cap: f64,
    /// The default trajectory's joint velocities there (dq/dσ).
    velocity: JointVector,
    /// The default trajectory's joint accelerations there (d²q/dσ²).
    acceleration: JointVector,
    /// Allowed |acceleration| per joint: the limit with margin, or the default's own use of it
    /// where that is higher.
    acceleration_limit: JointVector,
}

impl NodeLimits {
    fn at(
        timing: &DefaultTiming,
        factors: &FactorCurve,
        kinematics: &PandaKinematics,
        margin: f64,
        sigma: f64,
    ) -> Self {
        let point = timing.state(sigma);
        // The largest multiple of the default's use of a limit that keeps within it (at least 1).
        let headroom = |limit: f64, used: f64| if used > 0.0 { (limit / used).max(1.0) } else { f64::INFINITY };
        let flange_speed = kinematics.flange_speed(&point.positions, &point.velocities);
        let mut cap = factors
            .at(timing.path_position(sigma))
            .powi(2)
            .min(headroom(CARTESIAN_SPEED_MAX * margin, flange_speed).powi(2));
        let mut acceleration_limit = [0.0; JOINT_COUNT];
        for j in 0..JOINT_COUNT {
            let limit = JOINT_ACCELERATION_MAX[j] * margin;
            let used = point.accelerations[j].abs();
            acceleration_limit[j] = limit.max(used);
            cap = cap
                .min(headroom(JOINT_VELOCITY_MAX[j] * margin, point.velocities[j].abs()).powi(2))
                .min(headroom(limit, used));
        }
        Self { cap, velocity: point.velocities, acceleration: point.accelerations, acceleration_limit }
    }

    /// The range of `ṙ` that keeps every joint acceleration within its limit at squared rate
    /// `squared_rate`. It contains 0 whenever `squared_rate` is within the cap.
    fn rate_change_range(&self, squared_rate: f64) -> (f64, f64) {
        let mut range = (f64::NEG_INFINITY, f64::INFINITY);
        for j in 0..JOINT_COUNT {
            let (velocity, limit) = (self.velocity[j], self.acceleration_limit[j]);
            if velocity == 0.0 {
                continue;
            }
            let curvature_part = self.acceleration[j] * squared_rate;
            let (a, b) = ((-limit - curvature_part) / velocity, (limit - curvature_part) / velocity);
            let (low, high) = if velocity > 0.0 { (a, b) } else { (b, a) };
            range = (range.0.max(low), range.1.min(high));
        }
        range
    }
}

/// The grid of the re-timing: default time σ and the limits at each node.
struct RateGrid {
    sigma: Vec<f64>,
    nodes: Vec<NodeLimits>,
}

impl RateGrid {
    fn new(timing: &DefaultTiming, factors: &FactorCurve, margin: f64) -> Self {
        let kinematics = PandaKinematics::default();
        let sigma: Vec<f64> =
            (0..=WARP_SEGMENTS).map(|k| timing.duration * (k as f64 / WARP_SEGMENTS as f64)).collect();
        let nodes = sigma.iter().map(|&s| NodeLimits::at(timing, factors, &kinematics, margin, s)).collect();
        Self { sigma, nodes }
    }

    /// The largest squared rates within the caps whose changes keep `share` of the acceleration
    /// headroom: backward (slow down in time for what comes), then forward (speed up no faster
    /// than allowed).
    fn reachable_squared_rates(&self, share: f64) -> Vec<f64> {
        let (nodes, sigma) = (&self.nodes, &self.sigma);
        let mut squared: Vec<f64> = nodes.iter().map(|node| node.cap).collect();
        for k in (0..nodes.len() - 1).rev() {
            let (slowest, _) = nodes[k + 1].rate_change_range(squared[k + 1]);
            squared[k] = squared[k].min(squared[k + 1] - 2.0 * (sigma[k + 1] - sigma[k]) * slowest * share);
        }
        for k in 0..nodes.len() - 1 {
            let (_, fastest) = nodes[k].rate_change_range(squared[k]);
            squared[k + 1] = squared[k + 1].min(squared[k] + 2.0 * (sigma[k + 1] - sigma[k]) * fastest * share);
        }
        squared
    }

    /// The reachable rates, smoothed so that their changes spread over at least two output
    /// periods (the trajectory's points are interpolated as quintics, which overshoot a sudden
    /// change of acceleration between two points), never above the reachable rates.
    fn smoothed_warp(&self, share: f64, period: f64) -> TimeWarp {
        let rate: Vec<f64> = self.reachable_squared_rates(share).iter().map(|w| w.sqrt()).collect();
        let fastest = rate.iter().copied().fold(0.0, f64::max);
        let step = self.sigma[1] - self.sigma[0];
        let half_width = ((period * fastest / 2.0 / step).ceil() as usize).min(WARP_SEGMENTS / 4);
        TimeWarp::through(self.sigma.clone(), smoothed_below(&rate, half_width))
    }
}

/// `values` eroded (moving minimum over ±2·`half_width` nodes), then box-averaged twice over
/// ±`half_width` nodes: never above `values` (every node averaged has the node itself within
/// its erosion window), with a continuous slope; a constant stays exactly that constant.
fn smoothed_below(values: &[f64], half_width: usize) -> Vec<f64> {
    let window = |k: usize, reach: usize| k.saturating_sub(reach)..(k + reach + 1).min(values.len());
    let eroded: Vec<f64> = (0..values.len())
        .map(|k| values[window(k, 2 * half_width)].iter().copied().fold(f64::INFINITY, f64::min))
        .collect();
    let average = |of: &[f64]| -> Vec<f64> {
        (0..of.len())
            .map(|k| {
                let part = &of[window(k, half_width)];
                part.iter().sum::<f64>() / part.len() as f64
            })
            .collect()
    };
    average(&average(&eroded))
}

/// Sub-steps per output interval at which the interpolated trajectory is checked.
const CHECK_SUBSTEPS: usize = 8;

/// Whether the trajectory at its points and as interpolated between them
/// ([`JointTrajectory::sample`]) keeps every joint velocity and acceleration limit and the flange's speed limit.
fn keeps_limits_between_points(trajectory: &JointTrajectory) -> bool {
    let kinematics = PandaKinematics::default();
    trajectory.points.windows(2).all(|pair| {
        (0..CHECK_SUBSTEPS).all(|i| {
            let t = pair[0].time_from_start
                + (pair[1].time_from_start - pair[0].time_from_start) * i as f64 / CHECK_SUBSTEPS as f64;
            trajectory.sample(t).is_some_and(|point| {
                (0..JOINT_COUNT).all(|j| {
                    point.velocities[j].abs() <= JOINT_VELOCITY_MAX[j]
                        && point.accelerations[j].abs() <= JOINT_ACCELERATION_MAX[j]
                }) && kinematics.flange_speed(&point.positions, &point.velocities) <= CARTESIAN_SPEED_MAX
            })
        })
    })
}

/// The re-timing: default time σ, profiled time and rate `dσ/dt` at each grid node; within a
/// step the rate changes at a constant `ṙ`.
struct TimeWarp {
    sigma: Vec<f64>,
    time: Vec<f64>,
    rate: Vec<f64>,
}

impl TimeWarp {
    /// The warp with `rate` at the nodes `sigma`.
    fn through(sigma: Vec<f64>, rate: Vec<f64>) -> Self {
        let mut time = vec![0.0; sigma.len()];
        for k in 1..sigma.len() {
            // r² linear in σ over the step: Δt = 2Δσ / (r_k + r_{k+1}).
            time[k] = time[k - 1] + 2.0 * (sigma[k] - sigma[k - 1]) / (rate[k - 1] + rate[k]);
        }
        Self { sigma, time, rate }
    }

    fn duration(&self) -> f64 {
        self.time.last().copied().unwrap_or(0.0)
    }

    /// The profiled trajectory's state at time `t`.
    fn state(&self, timing: &DefaultTiming, t: f64) -> TrajectoryPoint {
        let k = segment_index(&self.time, t);
        let change = (self.rate[k + 1] - self.rate[k]) / (self.time[k + 1] - self.time[k]);
        let elapsed = t - self.time[k];
        let sigma = self.sigma[k] + elapsed * (self.rate[k] + change * elapsed / 2.0);
        let rate = self.rate[k] + change * elapsed;
        let default = timing.state(sigma);
        TrajectoryPoint {
            time_from_start: t,
            positions: default.positions,
            velocities: default.velocities.map(|v| v * rate),
            accelerations: std::array::from_fn(|j| {
                default.accelerations[j] * rate * rate + default.velocities[j] * change
            }),
        }
    }

    /// The rate (the achieved factor) at default time `sigma`.
    fn rate_at(&self, sigma: f64) -> f64 {
        let k = segment_index(&self.sigma, sigma);
        let fraction = (sigma - self.sigma[k]) / (self.sigma[k + 1] - self.sigma[k]);
        let (w0, w1) = (self.rate[k].powi(2), self.rate[k + 1].powi(2));
        (w0 + fraction * (w1 - w0)).sqrt()
    }

    /// The profiled time at default time `sigma`.
    fn time_at(&self, sigma: f64) -> f64 {
        let k = segment_index(&self.sigma, sigma);
        self.time[k] + 2.0 * (sigma - self.sigma[k]) / (self.rate[k] + self.rate_at(sigma))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::READY_POSE;
    use crate::timing::tests::{assert_within_limits, path};

    fn profiled(speeds: &[f64]) -> SpeedProfiledTrajectory {
        TimeParameterisation::default().parameterise_with_speeds(&READY_POSE, &path(), speeds).unwrap()
    }

    #[test]
    fn every_factor_one_is_the_default_trajectory_point_for_point() {
        let default = TimeParameterisation::default().parameterise(&READY_POSE, &path()).unwrap();
        let ones = profiled(&[1.0; 20]);
        assert_eq!(ones.trajectory, default);
        assert!(ones.achieved.iter().all(|&f| f == 1.0), "{:?}", ones.achieved);
        assert_eq!(ones.largest_shortfall(), None);
        assert!(ones.waypoint_times.windows(2).all(|w| w[1] > w[0]));
        assert!((ones.waypoint_times[19] - default.duration()).abs() < 1e-9);
    }

    #[test]
    fn half_speed_over_the_middle_third_doubles_its_time_and_leaves_the_rest() {
        let mut speeds = [1.0; 20];
        speeds[7..=13].fill(0.5);
        let slow = profiled(&speeds);
        let default = profiled(&[1.0; 20]);
        let span = |p: &SpeedProfiledTrajectory, from: usize, to: usize| p.waypoint_times[to] - p.waypoint_times[from];
        let middle = span(&slow, 7, 13) / span(&default, 7, 13);
        assert!((middle - 2.0).abs() < 0.01, "middle third took {middle}x as long");
        // The arm slows down ahead of the slow third and speeds up after it as fast as the
        // acceleration limits let it; further away the timing is the default one.
        let before = span(&slow, 0, 2) / span(&default, 0, 2);
        let after = span(&slow, 17, 19) / span(&default, 17, 19);
        assert!((before - 1.0).abs() < 0.01 && (after - 1.0).abs() < 0.01, "outer parts: {before}x, {after}x");
        assert!(slow.achieved[..2].iter().chain(&slow.achieved[18..]).all(|&f| f == 1.0), "{:?}", slow.achieved);
        for (k, (&asked, &got)) in slow.requested.iter().zip(&slow.achieved).enumerate() {
            assert!(got <= asked * (1.0 + 1e-6), "waypoint {k}: {got} above {asked}");
        }
        assert_within_limits(&slow.trajectory);
    }

    #[test]
    fn a_factor_above_what_the_limits_allow_is_capped_and_the_cap_reported() {
        let fast = profiled(&[MAX_SPEED_FACTOR; 20]);
        let default = profiled(&[1.0; 20]);
        assert_within_limits(&fast.trajectory);
        assert!(fast.trajectory.duration() < default.trajectory.duration());
        let shortfall = fast.largest_shortfall().expect("the limits bind somewhere");
        assert!(shortfall.achieved >= 1.0 - 1e-9 && shortfall.achieved < MAX_SPEED_FACTOR, "{shortfall:?}");
        assert!(shortfall.to_string().contains("limits bind"), "{shortfall}");
        let ends = [fast.trajectory.points[0].clone(), fast.trajectory.points.last().unwrap().clone()];
        assert!(ends.iter().all(|p| p.velocities.iter().all(|v| v.abs() < 1e-9)), "starts and ends at rest");
    }

    #[test]
    fn velocity_is_continuous_where_the_factor_changes() {
        let mut speeds = [1.0; 20];
        speeds[10..].fill(0.4);
        let trajectory = profiled(&speeds).trajectory;
        let step = 1e-4;
        for i in 1..1000 {
            let t = trajectory.duration() * i as f64 / 1000.0;
            let (a, b) = (trajectory.sample(t - step).unwrap(), trajectory.sample(t + step).unwrap());
            for (j, limit) in JOINT_ACCELERATION_MAX.iter().enumerate() {
                let jump = (b.velocities[j] - a.velocities[j]).abs();
                assert!(jump <= 2.0 * step * limit + 1e-6, "joint {j} velocity jumps {jump} at {t}");
            }
        }
    }

    #[test]
    fn malformed_speed_profiles_are_errors_naming_the_problem() {
        let timing = TimeParameterisation::default();
        let waypoints = path();
        let attempt = |speeds: &[f64]| timing.parameterise_with_speeds(&READY_POSE, &waypoints, speeds).unwrap_err();
        let short = attempt(&[1.0; 19]);
        assert_eq!(short, TimingError::SpeedCountMismatch { factors: 19, waypoints: 20 });
        assert!(short.to_string().contains("19 factor(s) for 20 waypoint(s)"), "{short}");
        let mut speeds = [1.0; 20];
        speeds[3] = f64::NAN;
        assert!(matches!(attempt(&speeds), TimingError::NonFiniteSpeed { index: 3, .. }));
        for bad in [0.0, -0.5, MAX_SPEED_FACTOR + 0.1] {
            speeds[3] = bad;
            let error = attempt(&speeds);
            assert_eq!(error, TimingError::SpeedFactorOutOfRange { index: 3, factor: bad });
            assert!(error.to_string().contains("must lie in (0, 3]"), "{error}");
        }
        speeds[3] = f64::INFINITY;
        assert!(attempt(&speeds).to_string().contains("is inf, not a finite number"));
    }
}
