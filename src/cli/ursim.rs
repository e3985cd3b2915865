//! `gazegrammar ursim`: serve a simulated UR10 controller until interrupted.

use std::net::IpAddr;
use std::process::ExitCode;

use clap::Args;

use gazegrammar::drivers::sim::SimArmConfig;
use gazegrammar::engine::kinematics::Joints;
use gazegrammar::ursim::controller::{ControllerConfig, ControllerVersion};
use gazegrammar::ursim::{Ursim, UrsimConfig, bind_warning};

/// Serve a simulated UR10 controller: RTDE, the script ports and the dashboard.
///
/// Example: `gazegrammar ursim --rtde-port 30004 --dashboard-port 29999 --running`
#[derive(Args, Debug)]
pub struct UrsimArgs {
    /// Address to bind; loopback unless you mean otherwise.
    #[arg(long, default_value = "127.0.0.1")]
    bind: IpAddr,
    /// RTDE port (0 = any free port).
    #[arg(long, default_value_t = 30004)]
    rtde_port: u16,
    /// Dashboard port.
    #[arg(long, default_value_t = 29999)]
    dashboard_port: u16,
    /// Primary script port.
    #[arg(long, default_value_t = 30001)]
    primary_port: u16,
    /// Secondary script port.
    #[arg(long, default_value_t = 30002)]
    secondary_port: u16,
    /// Real-time script port.
    #[arg(long, default_value_t = 30003)]
    realtime_port: u16,
    /// Report e-Series software 5.11 (RTDE up to 500 Hz) instead of CB3 3.15.7 (125 Hz).
    #[arg(long)]
    e_series: bool,
    /// Start powered on with brakes released (robot mode RUNNING).
    #[arg(long)]
    running: bool,
    /// The joints at start, radians, comma-separated (default: where the simulated demo's arm
    /// starts, so `gazegrammar demo --arm ur` runs the same scene).
    #[arg(long, value_parser = joints)]
    initial_joints: Option<Joints>,
    /// Seconds after a protective stop before it may be unlocked.
    #[arg(long, default_value_t = 5.0, value_parser = seconds)]
    unlock_delay_s: f64,
    /// Connections each port serves at once; more are closed at once.
    #[arg(long, default_value_t = 16)]
    max_connections: usize,
    /// Seconds after which an idle dashboard connection (no command), or an RTDE connection
    /// that neither streams nor sends, is closed.
    #[arg(long, default_value_t = 60.0, value_parser = seconds)]
    idle_timeout_s: f64,
}

/// Six finite joint angles, radians, comma-separated.
fn joints(text: &str) -> Result<Joints, String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .map_err(|_| format!("{v:?} is not a number"))
        })
        .collect::<Result<_, _>>()?;
    match <[f64; 6]>::try_from(values) {
        Ok(q) if q.iter().all(|v| v.is_finite()) => Ok(q),
        _ => Err("six finite joint angles, radians, separated by commas".into()),
    }
}

/// A finite, non-negative number of seconds.
fn seconds(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .parse()
        .map_err(|_| format!("{text:?} is not a number"))?;
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(format!(
            "{text} is not a finite, non-negative number of seconds"
        ))
    }
}

/// Runs the simulated controller in the foreground.
pub fn run(args: UrsimArgs) -> ExitCode {
    let config = UrsimConfig {
        bind: args.bind,
        rtde_port: args.rtde_port,
        dashboard_port: args.dashboard_port,
        primary_port: args.primary_port,
        secondary_port: args.secondary_port,
        realtime_port: args.realtime_port,
        max_connections: args.max_connections,
        idle_timeout: std::time::Duration::from_secs_f64(args.idle_timeout_s),
        observer_rtde_port: None,
        controller: ControllerConfig {
            version: if args.e_series {
                ControllerVersion::E_SERIES
            } else {
                ControllerVersion::CB3
            },
            start_running: args.running,
            unlock_delay_s: args.unlock_delay_s,
            initial_q: args
                .initial_joints
                .unwrap_or(SimArmConfig::default().initial_joints),
        },
    };
    if let Some(warning) = bind_warning(args.bind) {
        eprintln!("{warning}");
    }
    match Ursim::start(config) {
        Ok(ursim) => {
            let a = ursim.addrs();
            outln!(
                "ursim: rtde {} dashboard {} primary {} secondary {} realtime {}",
                a.rtde,
                a.dashboard,
                a.primary,
                a.secondary,
                a.realtime
            );
            ursim.wait();
            ExitCode::SUCCESS
        }
        Err(e) => {
            eoutln!("error: ursim cannot bind: {e}");
            ExitCode::from(2)
        }
    }
}
