use clap::{Parser, Subcommand};
use std::process::ExitCode;
use tikitaka::cli;

#[derive(Debug, Parser)]
#[command(name = "tikitaka", version, about = "RoboCup SSL team AI")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Physics models: ball figures, interception.
    Model(cli::model::ModelArgs),
    /// PNG heatmaps of the models.
    Heatmap(cli::heatmap::HeatmapArgs),
}

fn main() -> ExitCode {
    let args = Cli::parse();
    let result = match &args.command {
        Command::Model(a) => cli::model::run(a),
        Command::Heatmap(a) => cli::heatmap::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
