//! `tikitaka match --simulator sim|grsim`: a whole match over the network, as it is played in
//! the league: both teams through the real `run` path (UDP vision and referee in, grSim
//! commands out, each team a task of its own), our game controller (`tikitaka referee`) in a
//! thread, and the simulator: ours in-process (`sim`, started here without its own referee) or
//! a grSim that is already running (`grsim`: use `--config config/grsim.toml`).

use super::referee::{RefereeArgs, RefereeReport, referee};
use crate::config::{Config, RadioBackend, TeamColor};
use crate::io::multicast::Endpoint;
use crate::live::{RunTotals, run_with_totals};
use crate::sim::server::{ServerOptions, serve};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// Where a networked match is played.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Simulator {
    /// In-process, as fast as the CPU allows (the default).
    Embedded,
    /// Our simulator as a network server, started here (real time).
    Sim,
    /// A grSim already running on this machine (real time).
    Grsim,
}

/// Plays the match: each colour's AI by name (`team.ai`: ours, "ai", or a sparring team), run
/// through the real `run` path; "idle" runs nothing for that colour (its robots stand still).
pub fn play(
    seconds: f64,
    blue: &str,
    yellow: &str,
    simulator: Simulator,
    config: &Config,
) -> anyhow::Result<(RefereeReport, [RunTotals; 2])> {
    for (color, name) in [(TeamColor::Blue, blue), (TeamColor::Yellow, yellow)] {
        crate::sim::team::create(name, color, config)
            .map_err(|e| anyhow::anyhow!("--{}: {e}", super::referee::name(color)))?;
    }
    let first = if blue != "idle" {
        TeamColor::Blue
    } else {
        TeamColor::Yellow
    };
    let n = &config.network;
    let stop = Arc::new(AtomicBool::new(false));
    let sim = if simulator == Simulator::Sim {
        let mut opts = ServerOptions::from_config(config);
        opts.vision = Endpoint::new(n.vision_group, n.vision_port).on(n.interface);
        opts.referee = None;
        // The viewer is the first team's (it has the AI's layers).
        opts.view = false;
        let (config, stop) = (config.clone(), stop.clone());
        Some(
            std::thread::Builder::new()
                .name("match-sim".into())
                .spawn(move || serve(&config, &opts, stop))?,
        )
    } else {
        None
    };
    let team_config = |color: TeamColor, ai: &str| {
        let mut c = config.clone();
        c.team.color = color;
        c.team.ai = ai.to_string();
        c.radio.backend = RadioBackend::Grsim;
        // One viewer: the first team that plays (it has the AI's layers).
        c.view.enabled &= color == first;
        c
    };
    let totals = [
        Arc::new(Mutex::new(RunTotals::default())),
        Arc::new(Mutex::new(RunTotals::default())),
    ];
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    let args = RefereeArgs {
        seconds,
        no_replacement: false,
        json: false,
    };
    let report = runtime.block_on(async {
        let teams: Vec<_> = [(TeamColor::Blue, blue), (TeamColor::Yellow, yellow)]
            .into_iter()
            .filter(|(_, name)| *name != "idle")
            .map(|(color, name)| {
                tokio::spawn(run_with_totals(
                    team_config(color, name),
                    None,
                    totals[crate::sim::referee::team_index(color)].clone(),
                ))
            })
            .collect();
        let mut config = config.clone();
        config.view.enabled = false;
        let result = tokio::task::spawn_blocking(move || referee(&args, &config)).await;
        for t in teams {
            t.abort();
        }
        result
    });
    stop.store(true, Ordering::Relaxed);
    if let Some(s) = sim {
        match s.join() {
            Ok(r) => {
                r?;
            }
            Err(_) => anyhow::bail!("the simulator thread panicked"),
        }
    }
    let report = report.map_err(|e| anyhow::anyhow!("the referee task failed: {e}"))??;
    let totals = totals.map(|t| t.lock().map(|t| *t).unwrap_or_default());
    Ok((report, totals))
}
