//! `tikitaka sim`: the embedded simulator as a grSim-compatible network server.

use crate::config::Config;
use crate::sim::server::{ServerOptions, serve};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

#[derive(Debug, Clone, Default, clap::Args)]
pub struct SimArgs {
    /// Vision multicast group and port (grSim's: 224.5.23.2:10020).
    #[arg(long, value_name = "ADDR:PORT")]
    pub vision: Option<SocketAddrV4>,
    /// Interface to send multicast from and to bind the command ports on [config:
    /// network.interface, default 127.0.0.1: this machine only; 0.0.0.0 opens every network].
    #[arg(long, value_name = "IP")]
    pub interface: Option<Ipv4Addr>,
    /// Do not run the game controller (no referee messages).
    #[arg(long)]
    pub no_referee: bool,
    /// Stop after this many simulated seconds (default: run until killed).
    #[arg(long)]
    pub seconds: Option<f64>,
}

pub fn run(args: &SimArgs, config: &Config) -> anyhow::Result<()> {
    let mut opts = ServerOptions::from_config(config);
    if let Some(v) = args.vision {
        opts.vision.group = *v.ip();
        opts.vision.port = v.port();
    }
    if let Some(i) = args.interface {
        opts.vision.interface = i;
        opts.bind = i;
        if let Some(r) = opts.referee.as_mut() {
            r.interface = i;
        }
    }
    if args.no_referee {
        opts.referee = None;
    }
    opts.seconds = args.seconds;
    eprintln!(
        "tikitaka sim: vision {}, grSim commands on {}:{}, simulation protocol {}/{}/{}{}",
        opts.vision,
        opts.bind,
        opts.grsim_command_port,
        opts.control_port,
        opts.blue_port,
        opts.yellow_port,
        opts.referee
            .map(|r| format!(", referee {r}"))
            .unwrap_or_default()
    );
    let stats = serve(config, &opts, Arc::new(AtomicBool::new(false)))?;
    eprintln!("{}", serde_json::to_string(&stats)?);
    Ok(())
}
