//! `sayshape sim-panda`: the simulated Panda as a stand-alone ROS 2 node, until Ctrl-C.

use anyhow::Context;
use robot_link::{NetworkScope, RosConfig, SimPanda, SimPandaConfig};

/// Arguments of `sayshape sim-panda`.
#[derive(Debug, Clone, clap::Args)]
pub struct SimPandaArgs {
    /// DDS domain; defaults to ROS_DOMAIN_ID or 0.
    #[arg(long)]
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
    ros.namespace = args.namespace;
    ros.controller = args.controller;
    ros.joint_prefix = args.joint_prefix;
    let summary = format!(
        "sim panda: serving {}{} and {}joint_states on ROS domain {} ({}); Ctrl-C stops",
        if ros.namespace.ends_with('/') { ros.namespace.clone() } else { format!("{}/", ros.namespace) },
        ros.action_name(),
        if ros.namespace.ends_with('/') { ros.namespace.clone() } else { format!("{}/", ros.namespace) },
        ros.domain_id,
        match ros.network {
            NetworkScope::Localhost => "this machine only",
            NetworkScope::Network => "all network interfaces",
        },
    );
    let sim = SimPanda::spawn(SimPandaConfig { ros, time_scale: args.time_scale, ..SimPandaConfig::default() })
        .context("starting the simulated Panda")?;
    eprintln!("{summary}");
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .context("starting the signal handler")?
        .block_on(tokio::signal::ctrl_c())
        .context("waiting for Ctrl-C")?;
    sim.kill();
    Ok(())
}
