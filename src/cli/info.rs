//! `gazegrammar info`: what a recording holds.

use std::fs::File;
use std::io::BufReader;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use gazegrammar::record::info::info;

/// Arguments of `gazegrammar info`.
#[derive(Args, Debug)]
#[command(after_help = "Example:\n  gazegrammar info target/demo.mcap\n\n\
    Exit status: 0 read to its end, 2 unreadable or damaged (what came before is shown).")]
pub struct InfoArgs {
    /// The recording (MCAP).
    file: PathBuf,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Runs the command.
pub fn run(args: &InfoArgs) -> ExitCode {
    let file = match File::open(&args.file) {
        Ok(f) => f,
        Err(e) => {
            eoutln!("error: {}: {e}", args.file.display());
            return ExitCode::from(2);
        }
    };
    let info = info(BufReader::new(file));
    if args.json {
        match serde_json::to_string_pretty(&info) {
            Ok(text) => outln!("{text}"),
            Err(e) => {
                eoutln!("error: {e}");
                return ExitCode::from(2);
            }
        }
    } else {
        outln!("file:       {}", args.file.display());
        outln!(
            "grammar:    {} ({})",
            info.metadata.get("grammar").map_or("?", String::as_str),
            info.grammar.as_deref().unwrap_or("no grammar attachment")
        );
        outln!("messages:   {}", info.messages);
        outln!(
            "duration:   {:.3} s ({:.3} .. {:.3})",
            info.duration_s(),
            info.start_s,
            info.end_s
        );
        match (&info.setup, &info.setup_error) {
            (Some(s), _) => {
                for line in s.to_string().lines() {
                    outln!("set-up:     {line}");
                }
            }
            (None, Some(e)) => outln!("set-up:     unusable: {e}"),
            (None, None) => outln!("set-up:     none stored (replay uses the simulator's)"),
        }
        for (k, v) in &info.metadata {
            outln!("metadata:   {k} = {v}");
        }
        for (name, size) in &info.attachments {
            outln!("attachment: {name} ({size} bytes)");
        }
        outln!("channels:");
        for (topic, c) in &info.channels {
            outln!("  {topic:<20} {:>8}  {}", c.messages, c.schema);
        }
    }
    if let Some(damage) = &info.damage {
        eoutln!("error: {}: damaged: {damage}", args.file.display());
        return ExitCode::from(2);
    }
    ExitCode::SUCCESS
}
