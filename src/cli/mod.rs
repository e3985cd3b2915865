//! The subcommands. Each lives in its own file and returns the process exit code:
//! 0 success, 1 verification failure, 2 syntax, schema or I/O error.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[macro_use]
mod output;

mod check;
mod demo;
mod deproject;
mod eval;
mod export;
mod fmt;
mod graph;
mod info;
mod input;
mod record;
mod replay;
#[cfg(feature = "ros2")]
mod ros2;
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
    /// Verify a grammar against the catalogue: names, reachability, determinism, plans,
    /// grasp failure, properties (with the shortest counterexample).
    Check(check::CheckArgs),
    /// Print the canonical form of a grammar, or check files are in it.
    Fmt(fmt::FmtArgs),
    /// Deproject `u,v,depth` CSV rows on stdin to `x,y,z` camera-frame points on stdout.
    Deproject(deproject::DeprojectArgs),
    /// Run the paper's tasks in the simulated scene, narrating every step.
    Demo(demo::DemoArgs),
    /// The paper's experiments on the simulated scene: `eval gaze`, `eval tasks`.
    Eval(eval::EvalArgs),
    /// Serve a simulated UR10 controller (RTDE, script ports, dashboard) on loopback.
    Ursim(ursim::UrsimArgs),
    /// Print the machine as a Graphviz or Mermaid diagram.
    Graph(graph::GraphArgs),
    /// Print the machine as a Promela model for the SPIN model checker.
    Export(export::ExportArgs),
    /// Run as a ROS 2 node: gaze, depth, head pose, detections and glove state in; 3D gaze,
    /// observations, events, state, markers and /tf out (feature `ros2`).
    #[cfg(feature = "ros2")]
    Ros2(ros2::Ros2Args),
    /// Replay a recorded session through perception and the engine; compare its decisions.
    Replay(replay::ReplayArgs),
    /// A recording's channels, message counts, duration and grammar.
    Info(info::InfoArgs),
}

/// Runs the parsed command; a closed stdout is not an error (see [`output`]).
pub fn run(cli: Cli) -> ExitCode {
    let status = match cli.command {
        Command::Check(args) => check::run(args),
        Command::Fmt(args) => fmt::run(&args),
        Command::Deproject(args) => deproject::run(args),
        Command::Demo(args) => demo::run(&args),
        Command::Eval(args) => eval::run(&args),
        Command::Ursim(args) => ursim::run(args),
        Command::Graph(args) => graph::run(&args),
        Command::Export(args) => export::run(&args),
        #[cfg(feature = "ros2")]
        Command::Ros2(args) => ros2::run(&args),
        Command::Replay(args) => replay::run(&args),
        Command::Info(args) => info::run(&args),
    };
    output::finish(status)
}
