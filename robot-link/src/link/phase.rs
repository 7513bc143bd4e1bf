//! The link's one state machine: which controller it follows, what that controller is doing
//! with the link's goal, and what refuses a send. Pure: the ROS 2 side feeds it events.
//!
//! ```text
//! Connecting ──bind──▶ Idle ──start──▶ Executing ──end──▶ Succeeded | Cancelled | Failed ──rest──▶ Idle
//!      │                 │                 │                              │ (cancel unconfirmed)
//!      └──timeout──▶ Lost ◀──silent───────┴──────────────silent──────────┴────────▶ Lost
//!                    Lost ──bind (a live controller, no goal of ours unresolved on it)──▶ Idle
//! ```

use std::fmt;

use ros2_client::action::GoalId;
use rustdds::GUID;

use super::JointStateSample;
use crate::error::LinkError;
use crate::kinematics::JointVector;

/// Largest joint velocity (rad/s) of a robot at rest (joint_trajectory_controller's default
/// `stopped_velocity_tolerance`).
pub const REST_VELOCITY: f64 = 0.01;
/// Largest difference (rad, any joint) between the robot and a trajectory's first point (the
/// safety envelope's staleness tolerance).
pub const START_TOLERANCE: f64 = 0.01;

/// The controller the link follows: one DDS participant (its GUID prefix), which serves the
/// action and publishes `/joint_states`. Messages from its writers, and only those, keep the
/// link alive.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ControllerId([u8; 12]);

impl ControllerId {
    /// The participant of an endpoint (its GUID's first 12 bytes, the participant's prefix).
    pub(crate) fn of(endpoint: GUID) -> Self {
        let bytes = endpoint.to_bytes();
        Self(std::array::from_fn(|i| bytes[i]))
    }
}

impl fmt::Display for ControllerId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.iter().try_for_each(|byte| write!(f, "{byte:02x}"))
    }
}

impl fmt::Debug for ControllerId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "ControllerId({self})")
    }
}

/// Where the link stands.
#[derive(Debug, Clone, PartialEq)]
pub enum LinkPhase {
    /// Looking for the controller (at start).
    Connecting,
    /// Following a live controller; no goal of the link's is active. The only phase that sends.
    Idle {
        /// The controller.
        controller: ControllerId,
    },
    /// A goal of the link's is on the controller.
    Executing {
        /// The controller that has the goal.
        controller: ControllerId,
    },
    /// The controller reported success; waiting for the robot to come to rest.
    Succeeded {
        /// The controller.
        controller: ControllerId,
    },
    /// The goal was cancelled; waiting for the robot to come to rest.
    Cancelled {
        /// The controller.
        controller: ControllerId,
    },
    /// The goal failed, or the link gave up on it and is cancelling it.
    Failed {
        /// The controller.
        controller: ControllerId,
        /// Why.
        reason: String,
    },
    /// The controller was never found or is gone; nothing can be sent until one is bound again.
    Lost {
        /// Why.
        cause: LinkError,
    },
}

impl LinkPhase {
    /// The controller the link follows, when it follows one.
    pub fn controller(&self) -> Option<ControllerId> {
        match self {
            Self::Idle { controller }
            | Self::Executing { controller }
            | Self::Succeeded { controller }
            | Self::Cancelled { controller }
            | Self::Failed { controller, .. } => Some(*controller),
            Self::Connecting | Self::Lost { .. } => None,
        }
    }

    /// What refuses a send in this phase (`Ok` only when idle); the robot's own state is judged
    /// separately, by [`check_robot`].
    pub fn ready(&self) -> Result<ControllerId, NotReady> {
        match self {
            Self::Idle { controller } => Ok(*controller),
            Self::Connecting => Err(NotReady::Connecting),
            Self::Lost { cause } => Err(NotReady::Lost(Box::new(cause.clone()))),
            Self::Executing { .. } => Err(NotReady::Busy("executing a trajectory")),
            Self::Succeeded { .. } | Self::Cancelled { .. } => {
                Err(NotReady::Busy("waiting for the robot to come to rest"))
            }
            Self::Failed { .. } => Err(NotReady::Busy("stopping a failed execution")),
        }
    }
}

/// Why nothing was sent.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NotReady {
    /// The link has not found the controller yet.
    #[error("the link is still looking for the controller")]
    Connecting,
    /// The controller was lost (or never found).
    #[error("the controller is lost: {0}")]
    Lost(Box<LinkError>),
    /// The link has a goal in flight or is ending one.
    #[error("the link is {0}")]
    Busy(&'static str),
    /// The controller executes a goal the link did not send.
    #[error("the controller is executing another client's goal ({goal})")]
    ControllerBusy {
        /// The goal's id.
        goal: String,
    },
    /// More than one live participant serves the action.
    #[error("{0} controllers serve the action: a goal would reach every one")]
    SeveralControllers(usize),
    /// No joint state from the controller has arrived.
    #[error("no joint state from the controller yet")]
    NoJointState,
    /// The robot moves.
    #[error("the robot is still moving: joint {joint} at {velocity:.3} rad/s (at rest below {tolerance:.3} rad/s)")]
    Moving {
        /// Joint number, 1-based.
        joint: usize,
        /// Its velocity (rad/s).
        velocity: f64,
        /// The rest tolerance (rad/s).
        tolerance: f64,
    },
    /// The robot is not where the trajectory starts.
    #[error(
        "the robot is not where the trajectory starts: joint {joint} is at {actual:.3} rad, the trajectory starts at {planned:.3} rad (tolerance {tolerance:.3} rad)"
    )]
    NotAtStart {
        /// Joint number, 1-based.
        joint: usize,
        /// Where the trajectory starts (rad).
        planned: f64,
        /// Where the robot is (rad).
        actual: f64,
        /// The tolerance (rad).
        tolerance: f64,
    },
}

/// Whether the robot, as the controller last reported it, may start a trajectory at `start`:
/// at rest and there.
pub fn check_robot(robot: Option<&JointStateSample>, start: &JointVector) -> Result<(), NotReady> {
    let robot = robot.ok_or(NotReady::NoJointState)?;
    if let Some((index, velocity)) = largest(&robot.velocities.map(f64::abs)).filter(|(_, v)| *v > REST_VELOCITY) {
        return Err(NotReady::Moving { joint: index + 1, velocity, tolerance: REST_VELOCITY });
    }
    let gaps: JointVector = std::array::from_fn(|j| (robot.positions[j] - start[j]).abs());
    match largest(&gaps).filter(|(_, gap)| *gap > START_TOLERANCE) {
        Some((index, _)) => Err(NotReady::NotAtStart {
            joint: index + 1,
            planned: start[index],
            actual: robot.positions[index],
            tolerance: START_TOLERANCE,
        }),
        None => Ok(()),
    }
}

/// Whether the robot is at rest.
pub(crate) fn at_rest(robot: &JointStateSample) -> bool {
    robot.velocities.iter().all(|v| v.abs() <= REST_VELOCITY)
}

fn largest(values: &JointVector) -> Option<(usize, f64)> {
    values.iter().copied().enumerate().max_by(|a, b| a.1.total_cmp(&b.1))
}

/// How a goal ended, as far as the phase goes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Ending {
    Succeeded,
    Cancelled,
    Failed(String),
}

/// The phase and the goals the transitions need to remember. Each method is one transition;
/// it returns whether the phase changed (a transition that does not apply changes nothing).
#[derive(Debug)]
pub(crate) struct Machine {
    phase: LinkPhase,
    /// The goal in flight (Executing, Failed).
    goal: Option<GoalId>,
    /// A goal the link gave up on whose end its controller never confirmed.
    unresolved: Option<(ControllerId, GoalId)>,
}

impl Machine {
    pub(crate) fn new() -> Self {
        Self { phase: LinkPhase::Connecting, goal: None, unresolved: None }
    }

    pub(crate) fn phase(&self) -> &LinkPhase {
        &self.phase
    }

    /// Whether `controller` may be bound: a goal of the link's it left unresolved blocks it.
    pub(crate) fn may_bind(&self, controller: ControllerId) -> bool {
        self.unresolved.is_none_or(|(blocked, _)| blocked != controller)
    }

    /// Connecting | Lost → Idle. Binding another controller than the one with an unresolved goal
    /// forgets that goal (its participant is gone).
    pub(crate) fn bind(&mut self, controller: ControllerId) -> bool {
        if !matches!(self.phase, LinkPhase::Connecting | LinkPhase::Lost { .. }) || !self.may_bind(controller) {
            return false;
        }
        self.unresolved = None;
        self.phase = LinkPhase::Idle { controller };
        true
    }

    /// Any phase → Lost; a goal in flight becomes unresolved.
    pub(crate) fn lose(&mut self, cause: LinkError) -> bool {
        if let (Some(goal), Some(controller)) = (self.goal.take(), self.phase.controller()) {
            self.unresolved = Some((controller, goal));
        }
        let changed = !matches!(&self.phase, LinkPhase::Lost { cause: old } if *old == cause);
        self.phase = LinkPhase::Lost { cause };
        changed
    }

    /// Idle → Executing with `goal`.
    pub(crate) fn start(&mut self, goal: GoalId) -> Result<ControllerId, NotReady> {
        let controller = self.phase.ready()?;
        self.goal = Some(goal);
        self.phase = LinkPhase::Executing { controller };
        Ok(controller)
    }

    /// Executing → Succeeded | Cancelled | Failed. A failed goal stays in flight (it is being
    /// cancelled); the others are over.
    pub(crate) fn end(&mut self, how: Ending) -> bool {
        let LinkPhase::Executing { controller } = self.phase else { return false };
        self.phase = match how {
            Ending::Succeeded => LinkPhase::Succeeded { controller },
            Ending::Cancelled => LinkPhase::Cancelled { controller },
            Ending::Failed(reason) => return self.fail(controller, reason),
        };
        self.goal = None;
        true
    }

    fn fail(&mut self, controller: ControllerId, reason: String) -> bool {
        self.phase = LinkPhase::Failed { controller, reason };
        true
    }

    /// Succeeded | Cancelled | Failed → Idle: the controller confirmed the end.
    pub(crate) fn rest(&mut self) -> bool {
        match self.phase {
            LinkPhase::Succeeded { controller }
            | LinkPhase::Cancelled { controller }
            | LinkPhase::Failed { controller, .. } => {
                self.goal = None;
                self.phase = LinkPhase::Idle { controller };
                true
            }
            _ => false,
        }
    }

    /// The controller reported `goal` ended: it no longer blocks binding.
    pub(crate) fn resolve(&mut self, controller: ControllerId, goal: GoalId) {
        if self.unresolved == Some((controller, goal)) {
            self.unresolved = None;
        }
    }
}

#[cfg(test)]
mod tests {
    use std::time::{Duration, Instant};

    use super::*;
    use crate::kinematics::READY_POSE;

    fn controller(byte: u8) -> ControllerId {
        ControllerId([byte; 12])
    }

    fn silent() -> LinkError {
        LinkError::ControllerSilent { silent_for: Duration::from_millis(600) }
    }

    fn robot(positions: JointVector, velocities: JointVector) -> JointStateSample {
        JointStateSample { positions, velocities, received: Instant::now() }
    }

    #[test]
    fn a_goal_goes_connecting_idle_executing_ended_idle_and_only_idle_sends() {
        let mut machine = Machine::new();
        assert_eq!(machine.start(GoalId::new_random()), Err(NotReady::Connecting));
        assert!(machine.bind(controller(1)));
        let goal = GoalId::new_random();
        assert_eq!(machine.start(goal), Ok(controller(1)));
        assert_eq!(machine.start(GoalId::new_random()), Err(NotReady::Busy("executing a trajectory")));
        for (how, busy) in [
            (Ending::Succeeded, "waiting for the robot to come to rest"),
            (Ending::Cancelled, "waiting for the robot to come to rest"),
            (Ending::Failed("no result".into()), "stopping a failed execution"),
        ] {
            assert!(machine.end(how));
            assert_eq!(machine.phase().ready(), Err(NotReady::Busy(busy)));
            assert!(!machine.bind(controller(2)), "a bound link does not rebind");
            assert!(machine.rest());
            assert_eq!(machine.phase(), &LinkPhase::Idle { controller: controller(1) });
            machine.start(GoalId::new_random()).unwrap();
        }
    }

    #[test]
    fn a_controller_lost_mid_goal_is_not_rebound_until_it_confirms_the_goal_ended() {
        let mut machine = Machine::new();
        machine.bind(controller(1));
        let goal = GoalId::new_random();
        machine.start(goal).unwrap();
        assert!(machine.lose(silent()));
        assert!(!machine.lose(silent()), "the same cause again changes nothing");
        assert!(matches!(machine.phase().ready(), Err(NotReady::Lost(cause)) if *cause == silent()));
        assert!(!machine.end(Ending::Succeeded) && !machine.rest(), "a lost link ends nothing");
        assert!(!machine.bind(controller(1)), "the frozen controller may still execute the goal");
        machine.resolve(controller(1), goal);
        assert!(machine.bind(controller(1)));
    }

    #[test]
    fn a_new_controller_replaces_one_that_left_a_goal_unresolved() {
        let mut machine = Machine::new();
        machine.bind(controller(1));
        machine.start(GoalId::new_random()).unwrap();
        machine.end(Ending::Failed("no result".into()));
        machine.lose(silent());
        assert!(machine.bind(controller(2)));
        machine.lose(silent());
        assert!(machine.bind(controller(1)), "the old goal was forgotten with its controller");
    }

    #[test]
    fn a_lost_idle_link_has_nothing_unresolved() {
        let mut machine = Machine::new();
        machine.bind(controller(1));
        machine.lose(silent());
        assert!(machine.bind(controller(1)));
        machine.start(GoalId::new_random()).unwrap();
        machine.end(Ending::Succeeded);
        machine.lose(silent());
        assert!(machine.bind(controller(1)), "a succeeded goal is over");
    }

    #[test]
    fn a_moving_robot_or_one_away_from_the_start_refuses_naming_the_joint() {
        assert_eq!(check_robot(None, &READY_POSE), Err(NotReady::NoJointState));
        assert_eq!(check_robot(Some(&robot(READY_POSE, [0.0; 7])), &READY_POSE), Ok(()));
        let mut moving = [0.0; 7];
        moving[2] = -0.2;
        let refusal = check_robot(Some(&robot(READY_POSE, moving)), &READY_POSE).unwrap_err();
        assert!(matches!(refusal, NotReady::Moving { joint: 3, .. }), "{refusal:?}");
        assert!(refusal.to_string().contains("joint 3 at 0.200 rad/s"), "{refusal}");
        let mut elsewhere = READY_POSE;
        elsewhere[5] += 0.02;
        let refusal = check_robot(Some(&robot(elsewhere, [0.0; 7])), &READY_POSE).unwrap_err();
        assert!(matches!(refusal, NotReady::NotAtStart { joint: 6, .. }), "{refusal:?}");
    }

    #[test]
    fn a_controller_id_prints_its_guid_prefix_in_hex() {
        assert_eq!(controller(0xab).to_string(), "ab".repeat(12));
    }
}
