//! ROS 2 settings shared by the link and the simulated Panda, and where DDS may talk.

use std::net::{IpAddr, Ipv4Addr};

use crate::kinematics::JOINT_COUNT;

/// Topic of the joint states (relative to the namespace).
pub const JOINT_STATES_TOPIC: &str = "joint_states";
/// Topic of the original path preview (relative to the namespace).
pub const ORIGINAL_PATH_TOPIC: &str = "sayshape/original_path";
/// Topic of the reshaped path preview (relative to the namespace).
pub const RESHAPED_PATH_TOPIC: &str = "sayshape/reshaped_path";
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

/// A ROS 2 setting from the environment that cannot be honoured.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// `ROS_DOMAIN_ID` is not a valid domain.
    #[error("ROS_DOMAIN_ID '{0}' is not a domain id between 0 and 232")]
    DomainId(String),
    /// `ROS_AUTOMATIC_DISCOVERY_RANGE` has a value this link does not support.
    #[error("ROS_AUTOMATIC_DISCOVERY_RANGE '{0}' is not supported; use LOCALHOST or SUBNET")]
    DiscoveryRange(String),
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
}

impl Default for RosConfig {
    fn default() -> Self {
        Self {
            domain_id: 0,
            namespace: "/".into(),
            controller: "panda_arm_controller".into(),
            joint_prefix: "panda_".into(),
            network: NetworkScope::Localhost,
        }
    }
}

impl RosConfig {
    /// Defaults with the domain and network scope taken from the ROS 2 environment variables.
    pub fn from_environment(variable: impl Fn(&str) -> Option<String>) -> Result<Self, ConfigError> {
        let domain_id = match variable("ROS_DOMAIN_ID").map(|v| v.trim().to_owned()) {
            None => 0,
            Some(text) if text.is_empty() => 0,
            Some(text) => text.parse::<u16>().ok().filter(|id| *id <= 232).ok_or(ConfigError::DomainId(text))?,
        };
        Ok(Self { domain_id, network: NetworkScope::from_environment(variable)?, ..Self::default() })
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
        assert_eq!(
            RosConfig::from_environment(environment(&[("ROS_DOMAIN_ID", "300")])),
            Err(ConfigError::DomainId("300".into()))
        );
    }

    #[test]
    fn joint_prefix_names_all_seven_joints() {
        let config = RosConfig { joint_prefix: "fr3_".into(), ..RosConfig::default() };
        assert_eq!(config.joint_names()[6], "fr3_joint7");
        assert_eq!(config.action_name(), "panda_arm_controller/follow_joint_trajectory");
    }
}
