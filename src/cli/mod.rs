//! Handlers of the command-line subcommands (plain functions over parsed arguments and config).

pub mod sweep;
