//! Where the arm can put its tool, as the refinement keeps a proposal inside it: at each height
//! a ring around the robot's base (the scene frame's z axis) between a nearest and a farthest
//! planar radius. The reshaper knows nothing of the robot: whoever knows it (the console, from
//! the robot link's kinematics) hands these rings over.

use crate::trajectory::Point3;

/// How far inside each measured radius the refinement keeps the path (m): room for the
/// planner's denser sampling and the solver's tolerance.
pub const REACH_INSET_M: f64 = 0.01;

/// The reach at one height: every planar radius between `min_radius` and `max_radius` (m) from
/// the base's axis is reachable there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReachRing {
    /// Height above the base (m).
    pub height: f64,
    /// Nearest reachable planar radius (m).
    pub min_radius: f64,
    /// Farthest reachable planar radius (m).
    pub max_radius: f64,
}

/// The arm's reach: rings at increasing heights, linearly interpolated between them and held
/// beyond the first and last.
#[derive(Debug, Clone, PartialEq)]
pub struct Reach {
    rings: Vec<ReachRing>,
}

impl Reach {
    /// The reach given by `rings`, sorted by height; `None` without a ring or with a ring whose
    /// numbers are not finite or whose nearest radius is beyond its farthest.
    pub fn new(mut rings: Vec<ReachRing>) -> Option<Reach> {
        let valid = |r: &ReachRing| {
            [r.height, r.min_radius, r.max_radius].iter().all(|v| v.is_finite()) && r.min_radius <= r.max_radius
        };
        if rings.is_empty() || !rings.iter().all(valid) {
            return None;
        }
        rings.sort_by(|a, b| a.height.total_cmp(&b.height));
        Some(Reach { rings })
    }

    /// The nearest and farthest reachable radii (m) at `height`.
    pub fn radii_at(&self, height: f64) -> (f64, f64) {
        let after = self.rings.partition_point(|ring| ring.height <= height);
        let (below, above) = match after {
            0 => (self.rings[0], self.rings[0]),
            n if n == self.rings.len() => (self.rings[n - 1], self.rings[n - 1]),
            n => (self.rings[n - 1], self.rings[n]),
        };
        let span = above.height - below.height;
        let t = if span > 0.0 { ((height - below.height) / span).clamp(0.0, 1.0) } else { 0.0 };
        let mix = |a: f64, b: f64| a + t * (b - a);
        (mix(below.min_radius, above.min_radius), mix(below.max_radius, above.max_radius))
    }

    /// How far (m) `point` lies outside the reach shrunk by `inset`; 0 inside it.
    pub fn excess(&self, point: &Point3, inset: f64) -> f64 {
        let (near, far) = self.radii_at(point[2]);
        let radius = point[0].hypot(point[1]);
        (radius - (far - inset)).max(near + inset - radius).max(0.0)
    }

    /// Moves `point` radially into the reach shrunk by `inset` (planar only); returns how far it
    /// moved (m).
    pub fn pull_in(&self, point: &mut Point3, inset: f64) -> f64 {
        let (near, far) = self.radii_at(point[2]);
        let radius = point[0].hypot(point[1]);
        let wanted = radius.clamp((near + inset).min(far - inset), far - inset);
        if radius < 1e-9 || (wanted - radius).abs() < 1e-12 {
            return 0.0;
        }
        let scale = wanted / radius;
        point[0] *= scale;
        point[1] *= scale;
        (wanted - radius).abs()
    }

    /// One line naming where `point` is and what the arm reaches at its height.
    pub fn describe(&self, point: &Point3) -> String {
        let (near, far) = self.radii_at(point[2]);
        format!(
            "({:.3}, {:.3}) m is {:.2} m from the robot's base, where the arm reaches {:.2}–{:.2} m at {:.0} cm height",
            point[0],
            point[1],
            point[0].hypot(point[1]),
            near,
            far,
            point[2] * 100.0
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reach() -> Reach {
        Reach::new(vec![
            ReachRing { height: 0.2, min_radius: 0.3, max_radius: 0.8 },
            ReachRing { height: 0.0, min_radius: 0.2, max_radius: 0.7 },
        ])
        .unwrap()
    }

    #[test]
    fn radii_interpolate_between_rings_and_hold_beyond_them() {
        let reach = reach();
        let (near, far) = reach.radii_at(0.1);
        assert!((near - 0.25).abs() < 1e-12 && (far - 0.75).abs() < 1e-12);
        assert_eq!(reach.radii_at(-1.0), (0.2, 0.7));
        assert_eq!(reach.radii_at(3.0), (0.3, 0.8));
    }

    #[test]
    fn points_outside_are_pulled_in_radially_and_points_inside_stay() {
        let reach = reach();
        let mut far = [0.9, 0.0, 0.2];
        assert!((reach.excess(&far, 0.01) - 0.11).abs() < 1e-9);
        assert!((reach.pull_in(&mut far, 0.01) - 0.11).abs() < 1e-9);
        assert!((far[0] - 0.79).abs() < 1e-9 && reach.excess(&far, 0.01) < 1e-9);
        let mut near = [0.0, 0.1, 0.2];
        reach.pull_in(&mut near, 0.01);
        assert!(near[0].abs() < 1e-12 && (near[1] - 0.31).abs() < 1e-9);
        let mut inside = [0.5, 0.1, 0.1];
        assert_eq!(reach.pull_in(&mut inside, 0.01), 0.0);
        assert_eq!(inside, [0.5, 0.1, 0.1]);
        assert!(reach.describe(&[0.9, 0.0, 0.2]).contains("0.90 m from the robot's base"));
    }

    #[test]
    fn rings_that_say_nothing_are_refused() {
        assert!(Reach::new(Vec::new()).is_none());
        assert!(Reach::new(vec![ReachRing { height: 0.0, min_radius: 0.5, max_radius: 0.4 }]).is_none());
        assert!(Reach::new(vec![ReachRing { height: f64::NAN, min_radius: 0.1, max_radius: 0.4 }]).is_none());
    }
}
