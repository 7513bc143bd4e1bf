//! Which robot cell the link talks to: the ROS 2 environment, then a cell file
//! (`--robot-config`), then the flags (`--robot-profile`, `--rmw`), each overriding the one
//! before. A cell file is TOML with any of `profile` (`panda` | `fr3`), `rmw`
//! (`rmw_fastrtps_cpp` | `rmw_cyclonedds_cpp`), `domain_id` and `namespace`; unknown keys are
//! an error.

use std::path::{Path, PathBuf};

use robot_link::{ConfigError, Rmw, RobotProfile, RosConfig, UnknownProfile, parse_domain_id};

/// The cell options of `sayshape console` and `sayshape run`.
#[derive(Debug, Clone, Default, PartialEq, clap::Args)]
pub struct CellArgs {
    /// The cell's robot: panda (panda_arm_controller, panda_joint1..7) or fr3
    /// (fr3_arm_controller, fr3_joint1..7); its tolerances are sent with every goal.
    #[arg(long, value_name = "PROFILE", value_parser = profile)]
    pub robot_profile: Option<RobotProfile>,
    /// The controller's ROS 2 middleware, rmw_fastrtps_cpp (the default) or rmw_cyclonedds_cpp;
    /// overrides RMW_IMPLEMENTATION.
    #[arg(long, value_name = "RMW", value_parser = rmw)]
    pub rmw: Option<Rmw>,
    /// A TOML cell file: profile, rmw, domain_id, namespace (the flags override it).
    #[arg(long, value_name = "FILE")]
    pub robot_config: Option<PathBuf>,
}

fn profile(text: &str) -> Result<RobotProfile, UnknownProfile> {
    RobotProfile::parse(text, "--robot-profile")
}

fn rmw(text: &str) -> Result<Rmw, ConfigError> {
    Rmw::parse(text, "--rmw")
}

/// Why the cell's settings cannot be used; each names the value and where it came from.
#[derive(Debug, thiserror::Error)]
pub enum CellError {
    /// A ROS 2 environment variable or a cell file value is not valid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A profile name is not known.
    #[error(transparent)]
    Profile(#[from] UnknownProfile),
    /// The cell file cannot be read.
    #[error("cannot read the cell file {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The cell file is not valid TOML of the cell's keys.
    #[error("the cell file {path} is not valid: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line.
        message: String,
    },
}

/// The keys of a cell file.
#[derive(Debug, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct CellFile {
    profile: Option<String>,
    rmw: Option<String>,
    domain_id: Option<i64>,
    namespace: Option<String>,
}

impl CellArgs {
    /// The ROS 2 configuration: `environment`'s variables, then the cell file, then the flags.
    pub fn ros_config(&self, environment: impl Fn(&str) -> Option<String>) -> Result<RosConfig, CellError> {
        let mut config = RosConfig::from_environment(environment)?;
        let mut profile = RobotProfile::default();
        if let Some(path) = &self.robot_config {
            let file = read(path)?;
            let given_as = |key: &str| format!("{key} in {}", path.display());
            if let Some(name) = &file.profile {
                profile = RobotProfile::parse(name, &given_as("profile"))?;
            }
            if let Some(name) = &file.rmw {
                config.rmw = Rmw::parse(name, &given_as("rmw"))?;
            }
            if let Some(id) = file.domain_id {
                config.domain_id = parse_domain_id(&id.to_string(), &given_as("domain_id"))?;
            }
            if let Some(namespace) = file.namespace {
                config.namespace = namespace;
            }
        }
        if let Some(rmw) = self.rmw {
            config.rmw = rmw;
        }
        Ok(self.robot_profile.unwrap_or(profile).apply(config))
    }
}

fn read(path: &Path) -> Result<CellFile, CellError> {
    let text = std::fs::read_to_string(path).map_err(|source| CellError::Read { path: path.to_owned(), source })?;
    toml::from_str(&text).map_err(|error| CellError::Parse { path: path.to_owned(), message: error.to_string() })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn environment(pairs: &'static [(&'static str, &'static str)]) -> impl Fn(&str) -> Option<String> {
        move |name| pairs.iter().find(|(key, _)| *key == name).map(|(_, value)| value.to_string())
    }

    fn cell_file(text: &str) -> (tempfile::TempDir, PathBuf) {
        let directory = tempfile::tempdir().unwrap();
        let path = directory.path().join("cell.toml");
        std::fs::write(&path, text).unwrap();
        (directory, path)
    }

    #[test]
    fn flags_override_the_cell_file_which_overrides_the_environment() {
        let (_directory, path) = cell_file("profile = \"fr3\"\nrmw = \"rmw_cyclonedds_cpp\"\ndomain_id = 7\n");
        let from_file = CellArgs { robot_config: Some(path.clone()), ..CellArgs::default() };
        let config = from_file.ros_config(environment(&[("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")])).unwrap();
        assert_eq!((config.rmw, config.domain_id), (Rmw::CycloneDds, 7));
        assert_eq!(config.absolute_action_name(), "/fr3_arm_controller/follow_joint_trajectory");
        let flags = CellArgs { robot_profile: Some(RobotProfile::Panda), rmw: Some(Rmw::FastRtps), ..from_file };
        let config = flags.ros_config(environment(&[])).unwrap();
        assert_eq!((config.rmw, config.joint_names()[0].as_str()), (Rmw::FastRtps, "panda_joint1"));
        let environment_only =
            CellArgs::default().ros_config(environment(&[("RMW_IMPLEMENTATION", "rmw_cyclonedds_cpp")]));
        assert_eq!(environment_only.unwrap().rmw, Rmw::CycloneDds);
    }

    #[test]
    fn a_bad_cell_file_is_refused_naming_the_key_and_the_file() {
        for (text, expected) in [
            ("rmw = \"rmw_zenoh_cpp\"", "rmw in "),
            ("profile = \"ur5\"", "profile in "),
            ("domain_id = 300", "domain_id in "),
            ("robot = \"panda\"", "unknown field `robot`"),
        ] {
            let (_directory, path) = cell_file(text);
            let error = CellArgs { robot_config: Some(path), ..CellArgs::default() }.ros_config(environment(&[]));
            let message = error.unwrap_err().to_string();
            assert!(message.contains(expected) && message.contains("cell.toml"), "{text}: {message}");
        }
        let missing = CellArgs { robot_config: Some("/nonexistent/cell.toml".into()), ..CellArgs::default() };
        assert!(missing.ros_config(environment(&[])).unwrap_err().to_string().starts_with("cannot read the cell file"));
    }
}
