//! Cell profiles: the controller and joint names a robot's ROS 2 stack uses, and the tolerances
//! sent with every goal.

use crate::config::RosConfig;

/// Per-goal tolerances sent in `FollowJointTrajectory` (rad, s). The controller aborts a goal
/// that leaves them (`PATH_TOLERANCE_VIOLATED`, `GOAL_TOLERANCE_VIOLATED`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// How far any joint may be from the commanded position during motion (rad).
    pub path_position: f64,
    /// How far any joint may be from the final position at the end (rad).
    pub goal_position: f64,
    /// How long after the planned end the goal tolerance must be met (s).
    pub goal_time: f64,
}

/// A robot cell's ROS 2 stack.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RobotProfile {
    /// A Franka Panda (FER): `panda_arm_controller`, joints `panda_joint1..7` (the common
    /// naming of Panda cells, which run libfranka up to 0.9.2 and their own controller config).
    #[default]
    Panda,
    /// A Franka Research 3 under franka_ros2: `fr3_arm_controller`, joints `fr3_joint1..7`.
    Fr3,
}

/// A profile name that is not one of [`RobotProfile::ALL`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{given_as} '{value}' is not a robot profile: use panda or fr3")]
pub struct UnknownProfile {
    /// Where the value came from: `--robot-profile`, a configuration file.
    pub given_as: String,
    /// The value as given.
    pub value: String,
}

impl RobotProfile {
    /// Every profile.
    pub const ALL: [RobotProfile; 2] = [RobotProfile::Panda, RobotProfile::Fr3];

    /// The profile's name: `panda` or `fr3`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Panda => "panda",
            Self::Fr3 => "fr3",
        }
    }

    /// The profile named `text` (given as `given_as`, named in the error).
    pub fn parse(text: &str, given_as: &str) -> Result<Self, UnknownProfile> {
        let text = text.trim();
        Self::ALL
            .into_iter()
            .find(|profile| profile.name() == text)
            .ok_or_else(|| UnknownProfile { given_as: given_as.to_owned(), value: text.to_owned() })
    }

    /// The controller serving `follow_joint_trajectory`.
    pub fn controller(self) -> &'static str {
        match self {
            Self::Panda => "panda_arm_controller",
            Self::Fr3 => "fr3_arm_controller",
        }
    }

    /// The prefix of the joint names (`<prefix>joint1` … `<prefix>joint7`).
    pub fn joint_prefix(self) -> &'static str {
        match self {
            Self::Panda => "panda_",
            Self::Fr3 => "fr3_",
        }
    }

    /// The tolerances sent with each goal: 0.1 rad off the path during motion, 0.01 rad at the
    /// goal, met within 0.5 s of the planned end (both arms share the joint limits and the
    /// 1 kHz torque loop, so one set serves both).
    pub fn tolerances(self) -> Tolerances {
        Tolerances { path_position: 0.1, goal_position: 0.01, goal_time: 0.5 }
    }

    /// `config` with this profile's controller, joint names and tolerances.
    pub fn apply(self, config: RosConfig) -> RosConfig {
        RosConfig {
            controller: self.controller().to_owned(),
            joint_prefix: self.joint_prefix().to_owned(),
            tolerances: self.tolerances(),
            ..config
        }
    }
}

impl std::fmt::Display for RobotProfile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_profile_names_its_controller_joints_and_tolerances() {
        let fr3 = RobotProfile::parse("fr3", "--robot-profile").unwrap().apply(RosConfig::default());
        assert_eq!(fr3.absolute_action_name(), "/fr3_arm_controller/follow_joint_trajectory");
        assert_eq!(fr3.joint_names()[0], "fr3_joint1");
        let panda = RobotProfile::Panda.apply(fr3);
        assert_eq!(panda, RosConfig::default(), "the default configuration is the Panda profile");
        assert!(panda.tolerances.goal_position > 0.0 && panda.tolerances.goal_time > 0.0);
        let unknown = RobotProfile::parse("ur5", "--robot-profile").unwrap_err();
        assert_eq!(unknown.to_string(), "--robot-profile 'ur5' is not a robot profile: use panda or fr3");
    }
}
