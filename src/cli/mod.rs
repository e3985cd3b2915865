//! The subcommands. Each lives in its own file and returns the process exit code:
//! 0 success, 1 verification failure, 2 syntax, schema or I/O error.

mod deproject;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod ursim;

/// gazegrammar: verified action grammars for a gaze-driven assistive robot.
#[derive(Parser, Debug)]
#[command(name = "gazegrammar", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Deproject `u,v,depth` CSV rows on stdin to `x,y,z` camera-frame points on stdout.
    Deproject(deproject::DeprojectArgs),
    /// Serve a simulated UR10 controller (RTDE, script ports, dashboard) on loopback.
    Ursim(ursim::UrsimArgs),
}

/// Runs the parsed command.
pub fn run(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Deproject(args) => deproject::run(args),
        Command::Ursim(args) => ursim::run(args),
    }
}
