//! The `tikitaka` command line: one binary for the live team, the embedded simulator, the
//! tools that read league files, and the measurements.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use tikitaka::config::Config;

#[derive(Parser)]
#[command(
    name = "tikitaka",
    version,
    about = "RoboCup SSL team AI (feasible collaborative behaviour sets)"
)]
struct Cli {
    /// Config files layered over config/default.toml, in order.
    #[arg(long, global = true)]
    config: Vec<PathBuf>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print the effective configuration (defaults with --config files layered over them).
    Config,
    /// Inspect, record, replay and dump SSL log files.
    #[command(subcommand)]
    Log(tikitaka::cli::log::LogCommand),
    /// Inspect raw captures (u64 LE ns, u32 LE length, payload).
    #[command(subcommand)]
    Capture(tikitaka::cli::log::CaptureCommand),
    /// Play a whole match in the embedded simulator and print the result.
    Match(tikitaka::cli::match_::MatchArgs),
    /// Run the embedded simulator as a grSim-compatible network server.
    Sim(tikitaka::cli::sim::SimArgs),
}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .with_writer(std::io::stderr)
        .init();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    let config = Config::load(&cli.config)?;
    match cli.command {
        Command::Config => print!("{config}"),
        Command::Log(c) => tikitaka::cli::log::run(c, &config)?,
        Command::Capture(c) => tikitaka::cli::log::run_capture(c)?,
        Command::Match(a) => tikitaka::cli::match_::run(&a, &config)?,
        Command::Sim(a) => tikitaka::cli::sim::run(&a, &config)?,
    }
    Ok(())
}
