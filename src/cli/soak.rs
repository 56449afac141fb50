//! `tikitaka soak`: the live team for a long time against the embedded simulator, with a
//! referee that cycles through every command, watching what an hour at a competition would
//! show: resident memory that grows, ticks that get slow, robots left without commands.
//!
//! Everything runs in this process on the configured ports (loopback by default): the
//! simulator (`tikitaka sim` without its own game controller) on a thread, both teams' `run`
//! loops and the cycling referee as tokio tasks. Memory is the whole process's, so the
//! figure is an upper bound for `run` alone.

use crate::config::{Config, RadioBackend, TeamColor};
use crate::io::multicast::{Endpoint, sender};
use crate::live::{RunTotals, run_with_totals};
use crate::proto::Referee;
use crate::proto::referee::{Command, Point, Stage, TeamInfo};
use crate::sim::server::{ServerOptions, serve};
use anyhow::Context as _;
use prost::Message;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

#[derive(Debug, Clone, clap::Args)]
pub struct SoakArgs {
    /// How long to run (wall-clock seconds).
    #[arg(long, default_value_t = 3600.0)]
    pub seconds: f64,
    /// Seconds between referee commands.
    #[arg(long, default_value_t = 4.0)]
    pub command_seconds: f64,
    /// Fail (exit 1) when memory grew more than this after the first minute (MB).
    #[arg(long, default_value_t = 5.0)]
    pub max_rss_growth_mb: f64,
    /// Fail when a tick took longer than this (ms); 0 = report only.
    #[arg(long, default_value_t = 5.0)]
    pub max_tick_ms: f64,
    /// One JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// What the soak saw.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct SoakReport {
    pub seconds: f64,
    pub referee_commands: u64,
    /// Resident memory when the baseline was taken (after the first minute, or half the run
    /// when it is shorter than two minutes), at the end, and the highest seen (MB).
    pub rss_baseline_mb: f64,
    pub rss_end_mb: f64,
    pub rss_max_mb: f64,
    pub rss_growth_mb: f64,
    pub blue: RunTotals,
    pub yellow: RunTotals,
    pub simulator_frames: u64,
    pub ok: bool,
}

/// Resident memory of this process (MB), from /proc; 0 where there is none.
pub fn rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(0.0, |kb| kb / 1024.0)
}

/// Every referee command, in an order a match could produce (placements before free kicks,
/// prepares before normal starts), both colours.
// The indirect free kicks are deprecated in the rules but older game controllers still send
// them, so the team must hold them too.
#[allow(deprecated)]
const CYCLE: [Command; 22] = [
    Command::Halt,
    Command::Stop,
    Command::PrepareKickoffBlue,
    Command::NormalStart,
    Command::ForceStart,
    Command::Stop,
    Command::BallPlacementYellow,
    Command::DirectFreeYellow,
    Command::Stop,
    Command::BallPlacementBlue,
    Command::DirectFreeBlue,
    Command::Stop,
    Command::IndirectFreeYellow,
    Command::Stop,
    Command::IndirectFreeBlue,
    Command::TimeoutYellow,
    Command::TimeoutBlue,
    Command::Stop,
    Command::PreparePenaltyYellow,
    Command::NormalStart,
    Command::Stop,
    Command::PrepareKickoffYellow,
];

/// The referee packet for command number `n` of the cycle, sent at `now_us`.
fn referee_packet(n: u64, command_start_us: u64, now_us: u64) -> Referee {
    let command = CYCLE[(n % CYCLE.len() as u64) as usize];
    let info = |name: &str| TeamInfo {
        name: name.into(),
        goalkeeper: 0,
        timeouts: 4,
        timeout_time: 300_000_000,
        can_place_ball: Some(true),
        max_allowed_bots: Some(11),
        ..Default::default()
    };
    let placing = matches!(
        command,
        Command::BallPlacementBlue | Command::BallPlacementYellow
    );
    Referee {
        packet_timestamp: now_us,
        stage: Stage::NormalFirstHalf as i32,
        command: command as i32,
        command_counter: n as u32,
        command_timestamp: command_start_us,
        yellow: info("soak-yellow"),
        blue: info("soak-blue"),
        designated_position: placing.then_some(Point {
            x: if n % 2 == 0 { 1500.0 } else { -1500.0 },
            y: 1000.0,
        }),
        blue_team_on_positive_half: Some(false),
        source_identifier: Some("tikitaka-soak".into()),
        ..Default::default()
    }
}

/// Runs the soak and returns its figures.
pub fn soak(args: &SoakArgs, config: &Config) -> anyhow::Result<SoakReport> {
    super::ensure_positive("seconds", args.seconds)?;
    super::ensure_positive("command-seconds", args.command_seconds)?;
    let n = &config.network;
    let vision = Endpoint::new(n.vision_group, n.vision_port).on(n.interface);
    let referee = Endpoint::new(n.referee_group, n.referee_port).on(n.interface);

    // The simulator: vision where `run` listens, no game controller of its own.
    let mut opts = ServerOptions::from_config(config);
    opts.vision = vision;
    opts.referee = None;
    let stop = Arc::new(AtomicBool::new(false));
    let sim = {
        let (config, stop) = (config.clone(), stop.clone());
        std::thread::Builder::new()
            .name("soak-sim".into())
            .spawn(move || serve(&config, &opts, stop))?
    };

    let team_config = |color: TeamColor| {
        let mut c = config.clone();
        c.team.color = color;
        c.radio.backend = RadioBackend::Grsim;
        c
    };
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    let totals = [
        Arc::new(Mutex::new(RunTotals::default())),
        Arc::new(Mutex::new(RunTotals::default())),
    ];
    let started = Instant::now();
    let baseline_at = if args.seconds >= 120.0 {
        60.0
    } else {
        args.seconds / 2.0
    };
    let (commands, rss_baseline, rss_max) = runtime.block_on(async {
        let blue = tokio::spawn(run_with_totals(
            team_config(TeamColor::Blue),
            Some(args.seconds),
            totals[0].clone(),
        ));
        let yellow = tokio::spawn(run_with_totals(
            team_config(TeamColor::Yellow),
            Some(args.seconds),
            totals[1].clone(),
        ));
        let socket = sender(&referee, 1).with_context(|| format!("referee sender {referee}"))?;
        let now_us = || (crate::live::unix_now() * 1e6) as u64;
        let (mut command, mut command_start) = (1u64, now_us());
        let mut last_switch = Instant::now();
        let mut ticker = tokio::time::interval(Duration::from_millis(100));
        let (mut baseline, mut max) = (None::<f64>, 0.0f64);
        while started.elapsed().as_secs_f64() < args.seconds {
            ticker.tick().await;
            if last_switch.elapsed().as_secs_f64() >= args.command_seconds {
                command += 1;
                command_start = now_us();
                last_switch = Instant::now();
            }
            let _ = socket
                .send(&referee_packet(command, command_start, now_us()).encode_to_vec())
                .await;
            let rss = rss_mb();
            max = max.max(rss);
            if baseline.is_none() && started.elapsed().as_secs_f64() >= baseline_at {
                baseline = Some(rss);
            }
        }
        blue.await.context("blue team task")??;
        yellow.await.context("yellow team task")??;
        anyhow::Ok((command, baseline.unwrap_or(max), max))
    })?;
    let rss_end = rss_mb();
    stop.store(true, Ordering::SeqCst);
    let stats = sim
        .join()
        .map_err(|_| anyhow::anyhow!("the simulator thread panicked"))??;
    let read = |t: &Arc<Mutex<RunTotals>>| t.lock().map(|t| *t).unwrap_or_default();
    let (blue, yellow) = (read(&totals[0]), read(&totals[1]));
    let mut r = SoakReport {
        seconds: started.elapsed().as_secs_f64(),
        referee_commands: commands,
        rss_baseline_mb: rss_baseline,
        rss_end_mb: rss_end,
        rss_max_mb: rss_max.max(rss_end),
        rss_growth_mb: rss_end - rss_baseline,
        blue,
        yellow,
        simulator_frames: stats.frames,
        ok: false,
    };
    let worst = blue.worst_tick_ms.max(yellow.worst_tick_ms);
    r.ok = r.rss_growth_mb <= args.max_rss_growth_mb
        && (args.max_tick_ms <= 0.0 || worst <= args.max_tick_ms)
        && blue.robots_left_without_command == 0
        && yellow.robots_left_without_command == 0
        && blue.ticks > 0
        && yellow.ticks > 0;
    Ok(r)
}

/// `tikitaka soak`: prints the figures; fails when a limit was passed.
pub fn run(args: &SoakArgs, config: &Config) -> anyhow::Result<()> {
    let r = soak(args, config)?;
    if args.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "soak: {:.0} s, {} referee commands, simulator {} frames",
            r.seconds, r.referee_commands, r.simulator_frames
        );
        println!(
            "  memory: {:.1} MB after the first minute, {:.1} MB at the end (growth {:+.2} MB, limit {}), highest {:.1} MB",
            r.rss_baseline_mb, r.rss_end_mb, r.rss_growth_mb, args.max_rss_growth_mb, r.rss_max_mb
        );
        for (name, t) in [("blue", &r.blue), ("yellow", &r.yellow)] {
            println!("  {name:>6}: {t}");
        }
        println!("  {}", if r.ok { "ok" } else { "FAILED" });
    }
    anyhow::ensure!(r.ok, "the soak passed a limit (see above)");
    Ok(())
}
