//! The safety step of the flow: a proposed path planned for the Panda and judged by the robot
//! link's safety envelope, each violation kept as what it is (the envelope's finding, with its
//! numbers) and where it is on the path the operator sees.

use reshaper::{Point3, Scene, Trajectory};
use robot_link::kinematics::READY_POSE;
use robot_link::{
    IkError, JointTrajectory, JointVector, Obstacle, PandaKinematics, PlanError, ProposalToCheck, SafetyEnvelope,
    TimeParameterisation, TimingError, Violation, Workspace, plan_cartesian_path, plan_cartesian_path_with_speeds,
};

/// The longest Cartesian step between the points the IK follows, metres.
const MAX_IK_STEP_M: f64 = 0.02;

/// Two arc lengths this close (m) are the same place on the path.
const SAME_PLACE_M: f64 = 1e-3;

/// Where a finding lies on the displayed path (waypoints numbered from 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPlace {
    /// The displayed waypoint at or before the place.
    pub waypoint: usize,
    /// Whether the place is the waypoint itself (otherwise it lies between it and the next).
    pub at_waypoint: bool,
    /// How many waypoints the displayed path has.
    pub waypoints: usize,
    /// The place's position (m).
    pub position: Point3,
}

impl std::fmt::Display for PathPlace {
    /// "at waypoint 3 of 9, at (x, y, z) m" or "between waypoints 4 and 5 of 9, at (x, y, z) m".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [x, y, z] = self.position;
        if self.at_waypoint {
            write!(f, "at waypoint {} of {}", self.waypoint, self.waypoints)?;
        } else {
            write!(f, "between waypoints {} and {} of {}", self.waypoint, self.waypoint + 1, self.waypoints)?;
        }
        write!(f, ", at ({x:.3}, {y:.3}, {z:.3}) m")
    }
}

/// One reason a path must not be sent: what the envelope found (with its numbers) and where.
#[derive(Debug, Clone, PartialEq)]
pub struct SafetyViolation {
    /// The envelope's finding; indices in it count the densified points the check followed.
    pub what: Violation,
    /// Where it is on the displayed path, for findings that have a place.
    pub place: Option<PathPlace>,
}

impl SafetyViolation {
    /// The finding as one sentence for the operator, its place named on the displayed path.
    pub fn message(&self) -> String {
        let at = self.place.map(|place| place.to_string()).unwrap_or_default();
        match &self.what {
            Violation::OutsideTableArea { area, .. } => format!(
                "the path leaves the table area {at}; table x {:.2}..{:.2}, y {:.2}..{:.2} m",
                area.x[0], area.x[1], area.y[0], area.y[1]
            ),
            Violation::OutsideHeightBand { min, max, .. } => {
                format!("the path leaves the height band {at}; allowed z {min:.3}..{max:.3} m")
            }
            Violation::TooCloseToObject { object, distance, required, .. } => {
                format!(
                    "path passes {distance:.3} m from the centre of '{object}' {at}; needs at least {required:.3} m"
                )
            }
            Violation::PlanningFailed(PlanError::Ik(IkError::Unreachable {
                position_error_mm,
                orientation_error_deg,
                ..
            })) => format!(
                "no joint trajectory: the path is not reachable {at}: residual {position_error_mm:.2} mm, \
                 {orientation_error_deg:.2}°"
            ),
            Violation::PlanningFailed(PlanError::Ik(IkError::JointJump { joint, jump, threshold, .. })) => {
                format!("no joint trajectory: joint {joint} jumps {jump:.3} rad {at} (threshold {threshold:.3} rad)")
            }
            Violation::PlanningFailed(PlanError::Ik(IkError::NonFinite { point, .. })) => {
                format!("no joint trajectory: the path has a non-finite coordinate: {point:?}")
            }
            Violation::PlanningFailed(PlanError::Timing(TimingError::NoMotion(_))) => {
                "no joint trajectory: the path does not move any joint".to_string()
            }
            other => other.to_string(),
        }
    }
}

/// The densified index a finding is about, for the findings that have a place.
fn checked_index(violation: &Violation) -> Option<usize> {
    match violation {
        Violation::OutsideTableArea { first_index, .. } | Violation::OutsideHeightBand { first_index, .. } => {
            Some(*first_index)
        }
        Violation::TooCloseToObject { closest_index, .. } => Some(*closest_index),
        Violation::PlanningFailed(PlanError::Ik(
            IkError::Unreachable { index, .. } | IkError::JointJump { index, .. },
        )) => Some(*index),
        _ => None,
    }
}

/// The safety envelope's verdict on a proposed path, and the joint trajectory it checked.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SafetyReport {
    /// Every violation; empty when the path may be sent.
    pub violations: Vec<SafetyViolation>,
    /// The joint trajectory (IK + time parameterisation), when planning succeeded: the plan that
    /// is sent once the operator confirms and the live joints still match its start.
    pub plan: Option<JointTrajectory>,
    /// Whether no robot state was known and the robot was assumed at rest at the path's start.
    pub assumed_robot_at_start: bool,
    /// The speed factor the plan achieves at each displayed waypoint, when the path has a speed
    /// profile (empty at the default speed everywhere).
    pub achieved_speed: Vec<f64>,
    /// Where the robot's limits keep the plan from the speed asked for, in words.
    pub speed_limited: Option<String>,
}

impl SafetyReport {
    /// Whether the path may be sent.
    pub fn is_ok(&self) -> bool {
        self.violations.is_empty()
    }

    /// One sentence per violation, in the order found.
    pub fn messages(&self) -> Vec<String> {
        self.violations.iter().map(SafetyViolation::message).collect()
    }
}

/// The densified path the safety check followed, and where its points lie on the displayed path.
#[derive(Debug, Clone)]
struct CheckedPath {
    /// The points the check followed (m).
    points: Vec<Point3>,
    /// Cumulative arc length at each displayed waypoint (m).
    displayed_lengths: Vec<f64>,
}

impl CheckedPath {
    fn new(displayed: &Trajectory, checked: &Trajectory) -> CheckedPath {
        CheckedPath { points: checked.waypoints().to_vec(), displayed_lengths: displayed.cumulative_lengths() }
    }

    /// Where checked point `index` lies on the displayed path.
    fn place(&self, index: usize) -> PathPlace {
        let waypoints = self.displayed_lengths.len();
        let total = self.displayed_lengths.last().copied().unwrap_or(0.0);
        let last_checked = self.points.len().saturating_sub(1);
        let position = self.points.get(index.min(last_checked)).copied().unwrap_or_default();
        // The check resamples the displayed path uniformly in arc length, ends kept.
        let along = if last_checked == 0 { 0.0 } else { total * index.min(last_checked) as f64 / last_checked as f64 };
        match self.displayed_lengths.iter().position(|length| (length - along).abs() <= SAME_PLACE_M) {
            Some(at) => PathPlace { waypoint: at + 1, at_waypoint: true, waypoints, position },
            None => {
                let after = self.displayed_lengths.iter().rposition(|length| *length < along).unwrap_or(0);
                PathPlace { waypoint: after + 1, at_waypoint: false, waypoints, position }
            }
        }
    }

    fn locate(&self, what: Violation) -> SafetyViolation {
        let place = checked_index(&what).map(|index| self.place(index));
        SafetyViolation { what, place }
    }
}

/// The Panda's reach (robot-link's inverse kinematics, gripper down), as the reshaper's
/// refinement keeps every proposal inside it.
pub fn panda_reach() -> Option<reshaper::reach::Reach> {
    let rings = robot_link::panda_reach().iter().map(|ring| reshaper::reach::ReachRing {
        height: ring.height,
        min_radius: ring.min_radius,
        max_radius: ring.max_radius,
    });
    reshaper::reach::Reach::new(rings.collect())
}

/// Checks proposals in one scene against the safety envelope; built once per scene.
#[derive(Debug, Clone)]
pub struct SafetyChecker {
    envelope: SafetyEnvelope,
    obstacles: Vec<Obstacle>,
    kinematics: PandaKinematics,
    timing: TimeParameterisation,
}

impl SafetyChecker {
    /// The envelope of `scene`: its table area and height band, its objects as obstacles.
    pub fn for_scene(scene: &Scene) -> SafetyChecker {
        let table = &scene.table;
        let workspace = Workspace {
            x: [table.min[0], table.max[0]],
            y: [table.min[1], table.max[1]],
            z: [table.min_height, table.max_height],
        };
        let obstacles = scene
            .objects
            .iter()
            .map(|object| Obstacle {
                name: object.label.clone(),
                centre: object.position,
                radius: object.radius,
                top: object.height,
            })
            .collect();
        SafetyChecker {
            envelope: SafetyEnvelope::new(workspace, reshaper::scene::CLEARANCE_MARGIN_M),
            obstacles,
            kinematics: PandaKinematics::default(),
            timing: TimeParameterisation::default(),
        }
    }

    /// Plans `proposed` (followed at 2 cm steps) from the robot's joints and names every
    /// violation. The start and goal must stay those of `original`. Without a robot state the
    /// robot is assumed at rest at the path's start (and the report says so).
    pub fn check(
        &self,
        original: &Trajectory,
        proposed: &Trajectory,
        robot_joints: Option<&JointVector>,
    ) -> SafetyReport {
        self.check_with_speeds(original, proposed, &[], robot_joints)
    }

    /// [`check`](Self::check) for a path with a speed profile: `speed` holds one factor per
    /// waypoint of `proposed` (empty, or every factor 1.0: the default speed), followed along the
    /// checked points by arc length and timed with it.
    pub fn check_with_speeds(
        &self,
        original: &Trajectory,
        proposed: &Trajectory,
        speed: &[f64],
        robot_joints: Option<&JointVector>,
    ) -> SafetyReport {
        let dense = densify(proposed);
        let path = dense.waypoints();
        let start_joints = match robot_joints {
            Some(joints) => Ok(*joints),
            None => self
                .kinematics
                .inverse_path(&path[..path.len().min(1)], &PandaKinematics::gripper_down(), &READY_POSE)
                .map(|solutions| solutions.first().copied().unwrap_or(READY_POSE)),
        };
        let profiled = !speed.iter().all(|&s| s == 1.0);
        let dense_speed = if profiled { speeds_along(proposed, speed, &dense) } else { Vec::new() };
        let mut achieved = None;
        let plan = start_joints.map_err(PlanError::from).and_then(|start| {
            let gripper = PandaKinematics::gripper_down();
            if !profiled {
                return plan_cartesian_path(&self.kinematics, &self.timing, path, &gripper, &start);
            }
            let timed =
                plan_cartesian_path_with_speeds(&self.kinematics, &self.timing, path, &dense_speed, &gripper, &start)?;
            achieved = Some((timed.requested, timed.achieved));
            Ok(timed.trajectory)
        });
        let robot = match (robot_joints, &plan) {
            (Some(joints), _) => Some(*joints),
            (None, Ok(trajectory)) => trajectory.points.first().map(|point| point.positions),
            (None, Err(_)) => None,
        };
        let mut report = self.judge(original, proposed, &dense, &plan, robot.as_ref());
        report.assumed_robot_at_start = robot_joints.is_none();
        if let Some((requested, achieved)) = achieved {
            report.speed_limited = speed_limit_note(&requested, &achieved);
            report.achieved_speed = speeds_along(&dense, &achieved, proposed);
        }
        report
    }

    /// Checks the plan `report` made at proposal time once more against the robot's live
    /// joints, without planning again: the same envelope, the same path, the robot where it is now.
    pub fn recheck(
        &self,
        original: &Trajectory,
        proposed: &Trajectory,
        plan: &JointTrajectory,
        robot_joints: &JointVector,
    ) -> SafetyReport {
        self.judge(original, proposed, &densify(proposed), &Ok(plan.clone()), Some(robot_joints))
    }

    fn judge(
        &self,
        original: &Trajectory,
        proposed: &Trajectory,
        dense: &Trajectory,
        plan: &Result<JointTrajectory, PlanError>,
        robot_joints: Option<&JointVector>,
    ) -> SafetyReport {
        let found = self.envelope.check(&ProposalToCheck {
            path: dense.waypoints(),
            expected_start: original.start().unwrap_or_default(),
            expected_goal: original.goal().unwrap_or_default(),
            obstacles: &self.obstacles,
            plan,
            robot_joints,
        });
        let checked = CheckedPath::new(proposed, dense);
        SafetyReport {
            violations: found.into_iter().map(|what| checked.locate(what)).collect(),
            plan: plan.as_ref().ok().cloned(),
            ..SafetyReport::default()
        }
    }
}

/// `values` (one per waypoint of `from`) at each waypoint of `to`, a path along the same line,
/// matched by arc-length fraction.
fn speeds_along(from: &Trajectory, values: &[f64], to: &Trajectory) -> Vec<f64> {
    let lengths = from.cumulative_lengths();
    let total = lengths.last().copied().unwrap_or(0.0).max(1e-12);
    let to_lengths = to.cumulative_lengths();
    let to_total = to_lengths.last().copied().unwrap_or(0.0).max(1e-12);
    let at: Vec<f64> = to_lengths.iter().map(|&s| s / to_total * total).collect();
    reshaper::motion::values_at_lengths(&lengths, values, &at)
}

/// The sentence saying how far the limits keep a faster request from its speed, when they keep
/// it more than 5 % below it on average where it asked for more than the default.
fn speed_limit_note(requested: &[f64], achieved: &[f64]) -> Option<String> {
    let faster: Vec<(f64, f64)> =
        requested.iter().zip(achieved).filter(|(r, _)| **r > 1.0).map(|(r, a)| (*r, *a)).collect();
    let mean = |values: &mut dyn Iterator<Item = f64>| values.sum::<f64>() / faster.len().max(1) as f64;
    let (asked, got) = (mean(&mut faster.iter().map(|p| p.0)), mean(&mut faster.iter().map(|p| p.1)));
    let least = faster.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    (!faster.is_empty() && got < 0.95 * asked).then(|| {
        format!(
            "the robot's joint and speed limits allow {:.0} % faster on average where {:.0} % was asked ({:.0} % in \
             places)",
            (got - 1.0).max(0.0) * 100.0,
            (asked - 1.0) * 100.0,
            (least - 1.0).max(0.0) * 100.0
        )
    })
}

/// `proposed` resampled at no more than [`MAX_IK_STEP_M`] between points, so the joints move
/// smoothly between sparse waypoints; every displayed waypoint count is kept at least.
fn densify(proposed: &Trajectory) -> Trajectory {
    let steps = (proposed.arc_length() / MAX_IK_STEP_M).ceil() as usize;
    proposed.resample(steps.max(proposed.len().saturating_sub(1)) + 1)
}

/// A clearance violation at no particular place, for tests that only need a proposal blocked.
#[cfg(test)]
pub(crate) fn too_close_to_the_glasses() -> SafetyViolation {
    let what = Violation::TooCloseToObject {
        object: "crystal glasses".into(),
        distance: 0.01,
        required: 0.07,
        closest_index: 3,
    };
    SafetyViolation { what, place: None }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_checked_point_is_named_by_the_displayed_waypoints_around_it() {
        let displayed = Trajectory::new(vec![[0.0, 0.0, 0.2], [0.1, 0.0, 0.2], [0.3, 0.0, 0.2]]);
        let checked = CheckedPath::new(&displayed, &displayed.resample(16));
        assert_eq!(checked.place(0).to_string(), "at waypoint 1 of 3, at (0.000, 0.000, 0.200) m");
        assert_eq!(checked.place(5).to_string(), "at waypoint 2 of 3, at (0.100, 0.000, 0.200) m");
        assert_eq!(checked.place(8).to_string(), "between waypoints 2 and 3 of 3, at (0.160, 0.000, 0.200) m");
        assert_eq!(checked.place(15).to_string(), "at waypoint 3 of 3, at (0.300, 0.000, 0.200) m");
    }

    #[test]
    fn a_path_through_an_object_names_the_displayed_waypoints_not_the_densified_ones() {
        let scene = Scene::demo();
        let original = super::super::original_trajectory(&scene).unwrap();
        let glasses = scene.objects.iter().find(|object| object.label == "crystal glasses").unwrap();
        let mut waypoints = original.waypoints().to_vec();
        waypoints[4] = [glasses.position[0], glasses.position[1], waypoints[4][2]];
        let report = SafetyChecker::for_scene(&scene).check(&original, &Trajectory::new(waypoints), None);
        let too_close = report
            .violations
            .iter()
            .find(|violation| matches!(&violation.what, Violation::TooCloseToObject { object, .. } if object == "crystal glasses"))
            .unwrap_or_else(|| panic!("no clearance violation: {:?}", report.messages()));
        let place = too_close.place.expect("a clearance violation has a place");
        assert!((4..=5).contains(&place.waypoint), "{place}");
        assert!(!report.messages().iter().any(|message| message.contains('#')), "{:?}", report.messages());
    }

    #[test]
    fn the_kept_plan_passes_the_recheck_while_the_robot_stays_at_its_start_and_fails_once_it_moved() {
        let scene = Scene::demo();
        let original = super::super::original_trajectory(&scene).unwrap();
        let checker = SafetyChecker::for_scene(&scene);
        let report = checker.check(&original, &original, None);
        let plan = report.plan.clone().expect("the demo path plans");
        let start = plan.points[0].positions;
        assert!(checker.recheck(&original, &original, &plan, &start).is_ok());
        let mut moved = start;
        moved[0] += 0.2;
        let recheck = checker.recheck(&original, &original, &plan, &moved);
        assert!(
            recheck.violations.iter().any(|violation| matches!(violation.what, Violation::RobotMoved { .. })),
            "{:?}",
            recheck.messages()
        );
    }
}
