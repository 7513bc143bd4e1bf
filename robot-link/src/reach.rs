//! Where the Panda can hold its flange gripper-down: at each height, a ring around the base
//! between a nearest and a farthest planar radius, measured with the inverse kinematics the
//! planner uses. The console hands these rings to the reshaper so that a proposal stays where
//! the arm can go instead of being refused by the safety check afterwards.

use std::sync::OnceLock;

use nalgebra::{Isometry3, Translation3};

use crate::kinematics::{PandaKinematics, READY_POSE};

/// The reach at one height above the base: the flange can be held gripper-down at every planar
/// radius between `min_radius` and `max_radius` (m) from the base's z axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarReach {
    /// Height of the flange in the base frame (m).
    pub height: f64,
    /// Nearest reachable planar radius (m).
    pub min_radius: f64,
    /// Farthest reachable planar radius (m).
    pub max_radius: f64,
}

/// Heights (m) the rings of [`panda_reach`] are measured at.
const HEIGHTS: [f64; 9] = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8];
/// Directions (rad from the base's x axis) each radius must be reachable in: straight ahead and
/// towards one side (the arm is symmetric about its x-z plane).
const AZIMUTHS: [f64; 3] = [0.0, 0.8, 1.5];
/// The radius searched from: reachable at every height of [`HEIGHTS`].
const INSIDE_RADIUS: f64 = 0.45;
/// The search ends when its bracket is this narrow (m).
const RESOLUTION: f64 = 0.002;
/// Farthest radius searched (m): beyond the Panda's 0.855 m reach.
const BEYOND_REACH: f64 = 1.1;

/// The Panda's reach rings at 10 cm steps from the base's height up to 0.8 m, the nearest
/// radius of every direction searched and the farthest radius of every direction (each
/// bracketed to 2 mm and rounded towards reachable); measured once per process (about 0.1 s).
pub fn panda_reach() -> &'static [PlanarReach] {
    static RINGS: OnceLock<Vec<PlanarReach>> = OnceLock::new();
    RINGS.get_or_init(|| {
        let kinematics = PandaKinematics::default();
        HEIGHTS.iter().filter_map(|&height| ring_at(&kinematics, height)).collect()
    })
}

/// The ring at `height`, or `None` when no direction reaches [`INSIDE_RADIUS`] there.
fn ring_at(kinematics: &PandaKinematics, height: f64) -> Option<PlanarReach> {
    let mut ring = PlanarReach { height, min_radius: 0.0, max_radius: f64::INFINITY };
    for azimuth in AZIMUTHS {
        let reachable = |radius: f64| reaches(kinematics, radius, height, azimuth);
        if !reachable(INSIDE_RADIUS) {
            return None;
        }
        let farthest = bisect(INSIDE_RADIUS, BEYOND_REACH, &reachable);
        let nearest = bisect(INSIDE_RADIUS, 0.0, &reachable);
        ring.max_radius = ring.max_radius.min(farthest);
        ring.min_radius = ring.min_radius.max(nearest);
    }
    Some(ring)
}

/// The last radius from `inside` (reachable) towards `outside` that `reachable` accepts, to
/// [`RESOLUTION`].
fn bisect(mut inside: f64, mut outside: f64, reachable: &impl Fn(f64) -> bool) -> f64 {
    while (outside - inside).abs() > RESOLUTION {
        let middle = 0.5 * (inside + outside);
        if reachable(middle) {
            inside = middle;
        } else {
            outside = middle;
        }
    }
    inside
}

/// Whether inverse kinematics from the ready posture puts the flange gripper-down at `radius`
/// from the base in direction `azimuth`, at `height`.
fn reaches(kinematics: &PandaKinematics, radius: f64, height: f64, azimuth: f64) -> bool {
    let position = Translation3::new(radius * azimuth.cos(), radius * azimuth.sin(), height);
    let target = Isometry3::from_parts(position, PandaKinematics::gripper_down());
    kinematics.inverse(&target, &READY_POSE, 0).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rings_bound_what_the_inverse_kinematics_reaches() {
        let rings = panda_reach();
        assert_eq!(rings.len(), HEIGHTS.len());
        let kinematics = PandaKinematics::default();
        for ring in rings {
            assert!(ring.min_radius < 0.3 && (0.5..0.81).contains(&ring.max_radius), "{ring:?}");
            for azimuth in AZIMUTHS {
                assert!(reaches(&kinematics, ring.max_radius, ring.height, azimuth), "{ring:?}");
                assert!(!reaches(&kinematics, ring.max_radius + 0.01, ring.height, azimuth), "{ring:?}");
                assert!(reaches(&kinematics, ring.min_radius + 0.005, ring.height, azimuth), "{ring:?}");
            }
        }
        // At a usual tool height the arm reaches about 0.8 m and not nearer than about 0.29 m.
        let at_20_cm = rings[2];
        assert!((at_20_cm.max_radius - 0.807).abs() < 0.005, "{at_20_cm:?}");
        assert!((at_20_cm.min_radius - 0.288).abs() < 0.005, "{at_20_cm:?}");
    }
}
