//! ROS 2 settings shared by the link and the simulated Panda, and where DDS may talk.

use std::net::{IpAddr, Ipv4Addr};

use crate::kinematics::JOINT_COUNT;
use crate::profile::{RobotProfile, Tolerances};

/// Topic of the joint states (relative to the namespace).
pub const JOINT_STATES_TOPIC: &str = "joint_states";
/// Topic of the original path preview (relative to the namespace).
pub const ORIGINAL_PATH_TOPIC: &str = "sayshape/original_path";
/// Topic of the reshaped path preview (relative to the namespace).
pub const RESHAPED_PATH_TOPIC: &str = "sayshape/reshaped_path";
/// Topic of the planned joint trajectory (`moveit_msgs/DisplayTrajectory`, relative to the
/// namespace), where MoveIt publishes its plans for RViz.
pub const DISPLAY_TRAJECTORY_TOPIC: &str = "display_planned_path";
/// Frame of the previews: the robot base.
pub const BASE_FRAME: &str = "panda_link0";

/// Where DDS discovery and traffic may go.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NetworkScope {
    /// Only this machine: multicast and advertised locators restricted to 127.0.0.1, peers found
    /// through RustDDS's localhost unicast discovery. The default.
    Localhost,
    /// Every network interface (a real robot cell). Only on explicit request.
    Network,
}

/// The largest DDS domain id ROS 2 allows (the RTPS port mapping overflows above it).
pub const MAX_DOMAIN_ID: u16 = 232;

/// A ROS 2 setting that cannot be honoured.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A domain id (from `ROS_DOMAIN_ID`, a flag or a configuration) is not a valid domain.
    #[error("{given_as} '{value}' is not a ROS domain id: ROS 2 allows 0 to 232")]
    DomainId {
        /// Where the value came from: `ROS_DOMAIN_ID`, `--domain-id`, `RosConfig::domain_id`.
        given_as: String,
        /// The value as given.
        value: String,
    },
    /// `ROS_AUTOMATIC_DISCOVERY_RANGE` has a value this link does not support.
    #[error("ROS_AUTOMATIC_DISCOVERY_RANGE '{0}' is not supported; use LOCALHOST or SUBNET")]
    DiscoveryRange(String),
    /// A ROS 2 middleware (from `RMW_IMPLEMENTATION` or `--rmw`) whose service mapping this link
    /// does not speak.
    #[error(
        "{given_as} '{value}' is not supported: use rmw_fastrtps_cpp (the ROS 2 default) or rmw_cyclonedds_cpp, whichever the cell's controller runs"
    )]
    Rmw {
        /// Where the value came from: `RMW_IMPLEMENTATION` or `--rmw`.
        given_as: String,
        /// The value as given.
        value: String,
    },
}

/// The ROS 2 middleware the cell's controller runs. Topics interoperate across middlewares, but
/// services and actions do not: each one matches a reply to its request its own way, so the
/// link must use the controller's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Rmw {
    /// `rmw_fastrtps_cpp`, the ROS 2 default: the reply names its request in an inline QoS
    /// parameter (the RTPS sample identity); no header in the payload.
    #[default]
    FastRtps,
    /// `rmw_cyclonedds_cpp` (MoveIt's recommendation): every request and reply payload starts
    /// with a header `{ uint64 client id; int64 sequence number }` that the server copies back.
    CycloneDds,
}

impl Rmw {
    /// Every middleware this link speaks, by its `RMW_IMPLEMENTATION` name.
    pub const SUPPORTED: [Rmw; 2] = [Rmw::FastRtps, Rmw::CycloneDds];

    /// The `RMW_IMPLEMENTATION` name, e.g. `rmw_cyclonedds_cpp`.
    pub fn name(self) -> &'static str {
        match self {
            Self::FastRtps => "rmw_fastrtps_cpp",
            Self::CycloneDds => "rmw_cyclonedds_cpp",
        }
    }

    /// The middleware named `text` (given as `given_as`, named in the error).
    pub fn parse(text: &str, given_as: &str) -> Result<Self, ConfigError> {
        let text = text.trim();
        Self::SUPPORTED
            .into_iter()
            .find(|rmw| rmw.name() == text)
            .ok_or_else(|| ConfigError::Rmw { given_as: given_as.to_owned(), value: text.to_owned() })
    }

    /// ros2-client's mapping of services onto DDS for this middleware.
    pub(crate) fn service_mapping(self) -> ros2_client::ServiceMapping {
        match self {
            Self::FastRtps => ros2_client::ServiceMapping::Enhanced,
            Self::CycloneDds => ros2_client::ServiceMapping::Cyclone,
        }
    }
}

impl std::fmt::Display for Rmw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl NetworkScope {
    /// The scope the ROS 2 environment variables ask for; [`NetworkScope::Localhost`] unless
    /// `ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET` opts into the network. `ROS_LOCALHOST_ONLY=1` and
    /// `ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST` (or `SYSTEM_DEFAULT`, or nothing) stay local.
    pub fn from_environment(variable: impl Fn(&str) -> Option<String>) -> Result<Self, ConfigError> {
        let localhost_only = variable("ROS_LOCALHOST_ONLY").is_some_and(|v| v.trim() == "1");
        match variable("ROS_AUTOMATIC_DISCOVERY_RANGE").map(|v| v.trim().to_ascii_uppercase()) {
            None => Ok(Self::Localhost),
            Some(range) => match range.as_str() {
                "" | "SYSTEM_DEFAULT" | "LOCALHOST" => Ok(Self::Localhost),
                "SUBNET" if !localhost_only => Ok(Self::Network),
                "SUBNET" => Ok(Self::Localhost),
                _ => Err(ConfigError::DiscoveryRange(range)),
            },
        }
    }

    /// The interface addresses RustDDS may use, `None` for all of them.
    pub(crate) fn only_networks(self) -> Option<Vec<IpAddr>> {
        match self {
            Self::Localhost => Some(vec![IpAddr::V4(Ipv4Addr::LOCALHOST)]),
            Self::Network => None,
        }
    }
}

/// The domain id `text` (given as `given_as`, named in the error), checked against 0..=232.
pub fn parse_domain_id(text: &str, given_as: &str) -> Result<u16, ConfigError> {
    let text = text.trim();
    text.parse::<u16>()
        .ok()
        .filter(|id| *id <= MAX_DOMAIN_ID)
        .ok_or_else(|| ConfigError::DomainId { given_as: given_as.to_owned(), value: text.to_owned() })
}

/// Names and domain of the ROS 2 interfaces.
#[derive(Debug, Clone, PartialEq)]
pub struct RosConfig {
    /// DDS domain (ROS_DOMAIN_ID).
    pub domain_id: u16,
    /// Node namespace, e.g. `/` or `/cell1`; every topic and the action are relative to it.
    pub namespace: String,
    /// Controller name; the action is `<controller>/follow_joint_trajectory`.
    pub controller: String,
    /// Joint name prefix: `panda_` for the Panda, `fr3_` for the FR3.
    pub joint_prefix: String,
    /// Where DDS may talk.
    pub network: NetworkScope,
    /// The controller's middleware (`RMW_IMPLEMENTATION`): how services and actions are mapped.
    pub rmw: Rmw,
    /// The tolerances sent with every goal (see [`crate::RobotProfile::tolerances`]).
    pub tolerances: Tolerances,
}

impl Default for RosConfig {
    fn default() -> Self {
        Self {
            domain_id: 0,
            namespace: "/".into(),
            controller: RobotProfile::Panda.controller().into(),
            joint_prefix: RobotProfile::Panda.joint_prefix().into(),
            network: NetworkScope::Localhost,
            rmw: Rmw::default(),
            tolerances: RobotProfile::Panda.tolerances(),
        }
    }
}

impl RosConfig {
    /// Defaults with the domain, the network scope and the middleware taken from the ROS 2
    /// environment variables (`ROS_DOMAIN_ID`, `ROS_AUTOMATIC_DISCOVERY_RANGE`,
    /// `RMW_IMPLEMENTATION`).
    pub fn from_environment(variable: impl Fn(&str) -> Option<String>) -> Result<Self, ConfigError> {
        let domain_id = match variable("ROS_DOMAIN_ID") {
            Some(text) if !text.trim().is_empty() => parse_domain_id(&text, "ROS_DOMAIN_ID")?,
            _ => 0,
        };
        let rmw = match variable("RMW_IMPLEMENTATION") {
            Some(text) if !text.trim().is_empty() => Rmw::parse(&text, "RMW_IMPLEMENTATION")?,
            _ => Rmw::default(),
        };
        Ok(Self { domain_id, network: NetworkScope::from_environment(&variable)?, rmw, ..Self::default() })
    }

    /// Checks what DDS would otherwise panic on: the domain id.
    pub fn validate(&self) -> Result<(), ConfigError> {
        parse_domain_id(&self.domain_id.to_string(), "RosConfig::domain_id").map(|_| ())
    }

    /// The namespace with a trailing slash, the prefix of every name in it (`/`, `/cell1/`).
    pub fn namespace_prefix(&self) -> String {
        if self.namespace.ends_with('/') { self.namespace.clone() } else { format!("{}/", self.namespace) }
    }

    /// The action's absolute name, e.g. `/panda_arm_controller/follow_joint_trajectory`.
    pub fn absolute_action_name(&self) -> String {
        format!("{}{}", self.namespace_prefix(), self.action_name())
    }

    /// The seven arm joint names, e.g. `panda_joint1` … `panda_joint7`.
    pub fn joint_names(&self) -> Vec<String> {
        (1..=JOINT_COUNT).map(|i| format!("{}joint{i}", self.joint_prefix)).collect()
    }

    /// The action name relative to the namespace.
    pub fn action_name(&self) -> String {
        format!("{}/follow_joint_trajectory", self.controller)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn environment(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> + use<> {
        let pairs: Vec<(String, String)> = pairs.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        move |name| pairs.iter().find(|(k, _)| k == name).map(|(_, v)| v.clone())
    }

    #[test]
    fn network_stays_local_unless_subnet_is_requested() {
        assert_eq!(NetworkScope::from_environment(environment(&[])), Ok(NetworkScope::Localhost));
        assert_eq!(
            NetworkScope::from_environment(environment(&[("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")])),
            Ok(NetworkScope::Localhost)
        );
        assert_eq!(
            NetworkScope::from_environment(environment(&[("ROS_AUTOMATIC_DISCOVERY_RANGE", "subnet")])),
            Ok(NetworkScope::Network)
        );
        assert_eq!(
            NetworkScope::from_environment(environment(&[
                ("ROS_AUTOMATIC_DISCOVERY_RANGE", "SUBNET"),
                ("ROS_LOCALHOST_ONLY", "1")
            ])),
            Ok(NetworkScope::Localhost)
        );
        assert_eq!(
            NetworkScope::from_environment(environment(&[("ROS_AUTOMATIC_DISCOVERY_RANGE", "OFF")])),
            Err(ConfigError::DiscoveryRange("OFF".into()))
        );
    }

    #[test]
    fn domain_id_comes_from_the_environment_and_is_checked() {
        assert_eq!(RosConfig::from_environment(environment(&[("ROS_DOMAIN_ID", "42")])).unwrap().domain_id, 42);
        let refused = RosConfig::from_environment(environment(&[("ROS_DOMAIN_ID", "300")])).unwrap_err();
        assert_eq!(refused, ConfigError::DomainId { given_as: "ROS_DOMAIN_ID".into(), value: "300".into() });
        assert_eq!(refused.to_string(), "ROS_DOMAIN_ID '300' is not a ROS domain id: ROS 2 allows 0 to 232");
        assert!(RosConfig::from_environment(environment(&[("ROS_DOMAIN_ID", "-1")])).is_err());
        assert_eq!(RosConfig::from_environment(environment(&[("ROS_DOMAIN_ID", " ")])).unwrap().domain_id, 0);
    }

    #[test]
    fn every_way_of_giving_a_domain_id_is_checked_against_232() {
        assert_eq!(parse_domain_id("232", "--domain-id"), Ok(232));
        let flag = parse_domain_id("233", "--domain-id").unwrap_err();
        assert!(flag.to_string().starts_with("--domain-id '233'"), "{flag}");
        assert!(parse_domain_id("seven", "--domain-id").is_err());
        let config = RosConfig { domain_id: 300, ..RosConfig::default() };
        assert!(config.validate().unwrap_err().to_string().contains("'300'"));
        assert_eq!(RosConfig::default().validate(), Ok(()));
    }

    #[test]
    fn the_middleware_comes_from_rmw_implementation_and_others_are_refused_by_name() {
        assert_eq!(RosConfig::from_environment(environment(&[])).unwrap().rmw, Rmw::FastRtps);
        let cyclone = environment(&[("RMW_IMPLEMENTATION", "rmw_cyclonedds_cpp")]);
        assert_eq!(RosConfig::from_environment(cyclone).unwrap().rmw, Rmw::CycloneDds);
        let zenoh = RosConfig::from_environment(environment(&[("RMW_IMPLEMENTATION", "rmw_zenoh_cpp")])).unwrap_err();
        let message = zenoh.to_string();
        assert!(message.starts_with("RMW_IMPLEMENTATION 'rmw_zenoh_cpp' is not supported"), "{message}");
        assert!(message.contains("rmw_fastrtps_cpp") && message.contains("rmw_cyclonedds_cpp"), "{message}");
        assert_eq!(Rmw::parse(" rmw_fastrtps_cpp ", "--rmw"), Ok(Rmw::FastRtps));
        assert!(Rmw::parse("cyclonedds", "--rmw").unwrap_err().to_string().starts_with("--rmw 'cyclonedds'"));
    }

    #[test]
    fn joint_prefix_names_all_seven_joints() {
        let config = RosConfig { joint_prefix: "fr3_".into(), ..RosConfig::default() };
        assert_eq!(config.joint_names()[6], "fr3_joint7");
        assert_eq!(config.action_name(), "panda_arm_controller/follow_joint_trajectory");
        assert_eq!(config.absolute_action_name(), "/panda_arm_controller/follow_joint_trajectory");
        let cell = RosConfig { namespace: "/cell1".into(), ..RosConfig::default() };
        assert_eq!(cell.absolute_action_name(), "/cell1/panda_arm_controller/follow_joint_trajectory");
    }
}
