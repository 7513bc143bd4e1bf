//! `sayshape sim-panda`: the simulated Panda as a stand-alone ROS 2 node, until Ctrl-C. It
//! prints one line per goal event (accepted, ended and how) with the wall-clock time, in the
//! session log's format, so a run can be checked against what the arm was doing.

use anyhow::Context;
use chrono::{DateTime, SecondsFormat, Utc};
use robot_link::{GoalActivity, GoalEvent, NetworkScope, Rmw, RosConfig, SimPanda, SimPandaConfig, parse_domain_id};
use tokio::sync::broadcast;

/// Arguments of `sayshape sim-panda`.
#[derive(Debug, Clone, clap::Args)]
pub struct SimPandaArgs {
    /// DDS domain, 0 to 232; defaults to ROS_DOMAIN_ID or 0.
    #[arg(long, value_parser = domain_id)]
    pub domain_id: Option<u16>,
    /// Node namespace of the action and topics.
    #[arg(long, default_value = "/")]
    pub namespace: String,
    /// Controller name; the action is <controller>/follow_joint_trajectory.
    #[arg(long, default_value = "panda_arm_controller")]
    pub controller: String,
    /// Joint name prefix: panda_ (Panda) or fr3_ (FR3).
    #[arg(long, default_value = "panda_")]
    pub joint_prefix: String,
    /// Simulated seconds per wall second (1 = real time).
    #[arg(long, default_value_t = 1.0)]
    pub time_scale: f64,
    /// Talk DDS on every network interface (a real cell's LAN) instead of this machine only.
    #[arg(long)]
    pub ros_network: bool,
    /// The middleware whose service mapping to serve, rmw_fastrtps_cpp or rmw_cyclonedds_cpp;
    /// defaults to RMW_IMPLEMENTATION or rmw_fastrtps_cpp.
    #[arg(long, value_name = "RMW", value_parser = rmw)]
    pub rmw: Option<Rmw>,
}

/// `--rmw`, one of the supported middlewares.
fn rmw(text: &str) -> Result<Rmw, robot_link::ConfigError> {
    Rmw::parse(text, "--rmw")
}

/// `--domain-id`, checked as ROS 2 allows (0..=232).
fn domain_id(text: &str) -> Result<u16, robot_link::ConfigError> {
    parse_domain_id(text, "--domain-id")
}

/// Runs the simulated Panda until interrupted.
pub fn run(args: SimPandaArgs) -> anyhow::Result<()> {
    let mut ros =
        RosConfig::from_environment(|name| std::env::var(name).ok()).context("reading the ROS 2 environment")?;
    if let Some(domain_id) = args.domain_id {
        ros.domain_id = domain_id;
    }
    if args.ros_network {
        ros.network = NetworkScope::Network;
    }
    if let Some(rmw) = args.rmw {
        ros.rmw = rmw;
    }
    ros.namespace = args.namespace;
    ros.controller = args.controller;
    ros.joint_prefix = args.joint_prefix;
    let summary = format!(
        "sim panda: serving {} ({}) and {}joint_states on ROS domain {} ({}); Ctrl-C stops",
        ros.absolute_action_name(),
        ros.rmw,
        ros.namespace_prefix(),
        ros.domain_id,
        match ros.network {
            NetworkScope::Localhost => "this machine only",
            NetworkScope::Network => "all network interfaces",
        },
    );
    let sim = SimPanda::spawn(SimPandaConfig { ros, time_scale: args.time_scale, ..SimPandaConfig::default() })
        .context("starting the simulated Panda")?;
    eprintln!("{summary}");
    let mut goals = sim.goal_events();
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .context("starting the signal handler")?
        .block_on(async {
            loop {
                tokio::select! {
                    stopped = tokio::signal::ctrl_c() => return stopped,
                    event = goals.recv() => match event {
                        Ok(event) => eprintln!("{}", goal_line(&event)),
                        Err(broadcast::error::RecvError::Lagged(missed)) => {
                            eprintln!("sim panda: {missed} goal events not shown");
                        }
                        Err(broadcast::error::RecvError::Closed) => return Ok(()),
                    },
                }
            }
        })
        .context("waiting for Ctrl-C")?;
    sim.kill();
    Ok(())
}

/// `sim panda: 2026-05-04T11:00:35.050Z goal 3f… executing (4.20 s planned)`.
fn goal_line(event: &GoalEvent) -> String {
    let at = DateTime::<Utc>::from(event.at).to_rfc3339_opts(SecondsFormat::Millis, true);
    let what = match &event.activity {
        GoalActivity::Executing { planned } => format!("executing ({planned:.2} s planned)"),
        GoalActivity::Succeeded => "succeeded".to_owned(),
        GoalActivity::Cancelled => "cancelled; holding position".to_owned(),
        GoalActivity::Refused { detail } => format!("refused: {detail}"),
    };
    format!("sim panda: {at} goal {} {what}", event.goal)
}

#[cfg(test)]
mod tests {
    use std::time::{Duration, UNIX_EPOCH};

    use super::*;

    #[test]
    fn a_goal_line_has_the_session_log_time_format() {
        let at = UNIX_EPOCH + Duration::from_millis(1_777_892_435_050);
        let event = GoalEvent { goal: "ab".repeat(16), activity: GoalActivity::Executing { planned: 4.2 }, at };
        assert_eq!(
            goal_line(&event),
            format!("sim panda: 2026-05-04T11:00:35.050Z goal {} executing (4.20 s planned)", "ab".repeat(16))
        );
    }

    #[test]
    fn a_domain_id_above_232_is_refused_naming_the_flag() {
        assert_eq!(domain_id("232"), Ok(232));
        let refused = domain_id("300").unwrap_err().to_string();
        assert_eq!(refused, "--domain-id '300' is not a ROS domain id: ROS 2 allows 0 to 232");
    }
}
