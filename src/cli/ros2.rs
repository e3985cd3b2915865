//! `gazegrammar ros2`: run as a ROS 2 node (DDS on the configured networks, loopback by
//! default) until interrupted, or until no message has arrived for `--exit-after-idle`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::Args;

use gazegrammar::ros2::node::RosNode;
use gazegrammar::ros2::{Bridge, NodeConfig};
use gazegrammar::session::NoRecorder;

/// Arguments of `gazegrammar ros2`.
#[derive(Args, Debug)]
#[command(after_help = "Examples:\n  \
    gazegrammar ros2\n  \
    gazegrammar ros2 --config lab/ros2.yaml\n  \
    gazegrammar ros2 --exit-after-idle 5\n\n\
    Exit status: 0 stopped after the idle time, 2 the configuration, grammar or DDS \
    cannot be used.")]
pub struct Ros2Args {
    /// The node's configuration (topics, QoS, networks, rig, devices).
    #[arg(long, default_value = "config/ros2.yaml")]
    config: PathBuf,
    /// Stop after this many seconds without a message (once one has arrived).
    #[arg(long, value_name = "SECONDS")]
    exit_after_idle: Option<f64>,
}

/// Runs the node.
pub fn run(args: &Ros2Args) -> ExitCode {
    let config = match NodeConfig::load(&args.config) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let node = Bridge::new(config.clone(), NoRecorder).and_then(|b| RosNode::new(&config, b));
    let mut node = match node {
        Ok(n) => n,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    eprintln!(
        "ros2: node {}{} on DDS domain {}, networks {:?}",
        config.node.namespace.trim_end_matches('/'),
        format_args!("/{}", config.node.name),
        config.dds.domain_id,
        config.dds.networks
    );
    let idle = args.exit_after_idle.map(Duration::from_secs_f64);
    let mut last_message: Option<Instant> = None;
    loop {
        match node.spin_once(Duration::from_millis(100)) {
            Ok(0) => {}
            Ok(_) => last_message = Some(Instant::now()),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        }
        if let (Some(idle), Some(last)) = (idle, last_message)
            && last.elapsed() >= idle
        {
            let c = node.counts();
            eprintln!(
                "ros2: idle; {} received ({} unreadable), {} published ({} unsent)",
                c.received, c.unreadable, c.published, c.unsent
            );
            return ExitCode::SUCCESS;
        }
    }
}
