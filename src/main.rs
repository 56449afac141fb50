//! The `tikitaka` binary: parses the command line and dispatches to the handlers in
//! `tikitaka::cli`. No logic lives here.

use clap::{Parser, Subcommand};
use tikitaka::cli;

#[derive(Debug, Parser)]
#[command(name = "tikitaka", version, about = "RoboCup SSL team AI")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Inspect, record, replay and dump SSL log files.
    #[command(subcommand)]
    Log(cli::log::LogCommand),
    /// Inspect raw captures (u64 LE ns, u32 LE length, payload).
    #[command(subcommand)]
    Capture(cli::log::CaptureCommand),
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().command {
        Command::Log(c) => cli::log::run(c),
        Command::Capture(c) => cli::log::run_capture(c),
    }
}
