//! The live loop (`tikitaka run`): vision and referee in over multicast, the tracker and the
//! referee state machine, the team's tick, and commands out over the radio at a fixed rate.
//!
//! Receiving runs in tokio tasks that only decode and forward, so a slow tick never drops
//! datagrams; the loop itself is one task that owns every piece of state. A watchdog stops
//! every robot when no vision frame arrived for `radio.vision_timeout`.

pub mod radio;

use crate::ai::{Context, Team};
use crate::command::Commands;
use crate::config::Config;
use crate::io::decode::{Counters, decode_referee, decode_vision};
use crate::io::multicast::{Endpoint, receiver};
use crate::proto::{Referee, SslWrapperPacket};
use crate::view::Viewer;
use crate::view::frame::{RefereeView, ViewFrame};
use crate::world::game::GameTracker;
use crate::world::tracker::Tracker;
use anyhow::Context as _;
use radio::Radio;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};
use tokio::sync::mpsc;

/// Seconds since the Unix epoch: the receive clock of the tracker.
pub fn unix_now() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// What the receiving tasks forward.
pub(crate) enum Input {
    Vision(SslWrapperPacket, f64),
    Referee(Referee),
}

/// Per-second figures for the status line.
#[derive(Default)]
struct Stats {
    frames: u32,
    tick_us: Vec<u32>,
    /// Command frames sent later than one period after their scheduled time.
    late: u32,
}

/// Figures over the whole run, printed at exit.
#[derive(Default, Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RunTotals {
    pub ticks: u64,
    /// Median and 99th percentile of the tick time over the whole run (10 µs resolution).
    pub p50_tick_ms: f64,
    pub p99_tick_ms: f64,
    pub worst_tick_ms: f64,
    pub late_frames: u64,
    /// Ticks in which at least one robot of ours that vision sees got no command.
    pub robots_left_without_command: u64,
}

impl std::fmt::Display for RunTotals {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ticks, tick p50 {:.2} ms p99 {:.2} ms worst {:.2} ms, {} command frames late, {} ticks with a robot left without a command",
            self.ticks,
            self.p50_tick_ms,
            self.p99_tick_ms,
            self.worst_tick_ms,
            self.late_frames,
            self.robots_left_without_command
        )
    }
}

/// Tick times over a whole run in a fixed histogram (10 µs bins up to 50 ms), so an hour of
/// ticks costs no memory growth.
struct TickHistogram {
    bins: Vec<u32>,
    count: u64,
}

impl TickHistogram {
    const BIN_US: u32 = 10;
    const BINS: usize = 5000;

    fn new() -> Self {
        Self {
            bins: vec![0; Self::BINS],
            count: 0,
        }
    }

    fn record(&mut self, us: u32) {
        let i = ((us / Self::BIN_US) as usize).min(Self::BINS - 1);
        self.bins[i] += 1;
        self.count += 1;
    }

    /// The `p` quantile (ms), the upper edge of its bin.
    fn quantile(&self, p: f64) -> f64 {
        let want = ((self.count as f64) * p).ceil().max(1.0) as u64;
        let mut seen = 0u64;
        for (i, n) in self.bins.iter().enumerate() {
            seen += *n as u64;
            if seen >= want {
                return ((i as u32 + 1) * Self::BIN_US) as f64 / 1000.0;
            }
        }
        0.0
    }
}

impl Stats {
    fn percentile(&mut self, p: f64) -> f64 {
        if self.tick_us.is_empty() {
            return 0.0;
        }
        self.tick_us.sort_unstable();
        let i = ((self.tick_us.len() - 1) as f64 * p).round() as usize;
        self.tick_us[i] as f64 / 1000.0
    }
}

/// Spawns a task that receives one stream, decodes it and forwards it; bad datagrams are
/// counted and skipped (the counters are logged every second by the loop).
pub(crate) fn spawn_receiver<T: Send + 'static>(
    ep: Endpoint,
    decode: fn(&[u8]) -> Result<T, crate::io::decode::DecodeError>,
    wrap: fn(T, f64) -> Input,
    tx: mpsc::Sender<Input>,
    counters: std::sync::Arc<std::sync::Mutex<Counters>>,
) -> anyhow::Result<()> {
    let socket = receiver(&ep).with_context(|| format!("listening on {ep}"))?;
    tokio::spawn(async move {
        let mut buf = vec![0u8; 65536];
        loop {
            let n = match socket.recv(&mut buf).await {
                Ok(n) => n,
                Err(e) => {
                    tracing::warn!("receive on {ep} failed: {e}");
                    tokio::time::sleep(Duration::from_millis(10)).await;
                    continue;
                }
            };
            let decoded = decode(&buf[..n]);
            let item = match counters.lock() {
                Ok(mut c) => c.record(decoded),
                Err(_) => decoded.ok(),
            };
            if let Some(msg) = item
                && tx.send(wrap(msg, unix_now())).await.is_err()
            {
                return;
            }
        }
    });
    Ok(())
}

/// What decides: our team, or a sparring team (`team.ai`) for practice matches over the
/// network. A sparring team reads the referee packets as they come, as in the embedded
/// simulator; without a referee it plays as after FORCE_START, like ours does.
enum Brain {
    Ours(Box<Team>),
    Sparring {
        ai: Box<dyn crate::sim::team::TeamAi>,
        /// The newest referee packet; FORCE_START until the first arrives.
        referee: Referee,
    },
}

impl Brain {
    fn new(config: &Config) -> anyhow::Result<Self> {
        Ok(match config.team.ai.as_str() {
            "ai" => Brain::Ours(Box::new(Team::live(config))),
            name => Brain::Sparring {
                ai: crate::sim::team::create(name, config.team.color, config)
                    .map_err(|e| anyhow::anyhow!("team.ai: {e}"))?,
                referee: Referee {
                    command: crate::proto::referee::Command::ForceStart as i32,
                    ..Default::default()
                },
            },
        })
    }

    fn name(&self) -> &str {
        match self {
            Brain::Ours(_) => "ai",
            Brain::Sparring { ai, .. } => ai.name(),
        }
    }

    /// The AI's layers for the viewer (ours, or a sparring team that has some).
    fn view_layers(
        &self,
        frame: &crate::world::Frame,
        max_feasible: usize,
    ) -> Option<crate::view::frame::AiView> {
        match self {
            Brain::Ours(team) => Some(team.view_layers(frame, max_feasible)),
            Brain::Sparring { ai, .. } => ai.view_layers(frame, max_feasible),
        }
    }

    fn push_referee(&mut self, r: Referee) {
        if let Brain::Sparring { referee, .. } = self {
            *referee = r;
        }
    }

    fn tick(
        &mut self,
        world: &crate::world::World,
        ctx: &Context,
        designated: Option<crate::geometry::Vec2>,
    ) -> Commands {
        match self {
            Brain::Ours(team) => {
                // Where the referee will put the ball: kept clear in STOP, as in the sim.
                team.set_designated(designated);
                team.tick(world, ctx)
            }
            Brain::Sparring { ai, referee } => ai.tick(world, referee),
        }
    }
}

/// Runs the team until Ctrl-C (or for `seconds`, when given), then prints the run's totals.
pub async fn run(config: Config, seconds: Option<f64>) -> anyhow::Result<()> {
    let totals = std::sync::Arc::new(std::sync::Mutex::new(RunTotals::default()));
    let result = run_with_totals(config, seconds, totals.clone()).await;
    if let Ok(t) = totals.lock() {
        tracing::info!("run ended: {t}");
    }
    result
}

/// The loop of [`run`]; `totals` is kept up to date every tick, so a caller that stops the
/// loop from outside (Ctrl-C, a soak test) still reads the figures.
pub async fn run_with_totals(
    config: Config,
    seconds: Option<f64>,
    totals: std::sync::Arc<std::sync::Mutex<RunTotals>>,
) -> anyhow::Result<()> {
    let n = &config.network;
    let vision_ep = Endpoint::new(n.vision_group, n.vision_port).on(n.interface);
    let referee_ep = Endpoint::new(n.referee_group, n.referee_port).on(n.interface);
    let (tx, mut rx) = mpsc::channel::<Input>(1024);
    let vision_counters = std::sync::Arc::new(std::sync::Mutex::new(Counters::default()));
    let referee_counters = std::sync::Arc::new(std::sync::Mutex::new(Counters::default()));
    spawn_receiver(
        vision_ep,
        decode_vision,
        Input::Vision,
        tx.clone(),
        vision_counters.clone(),
    )?;
    spawn_receiver(
        referee_ep,
        decode_referee,
        |r, _| Input::Referee(r),
        tx,
        referee_counters.clone(),
    )?;

    let mut tracker = Tracker::new(&config);
    let mut game = GameTracker::new(&config);
    let mut brain = Brain::new(&config)?;
    let mut radio = Radio::open(&config, config.team.color).await?;
    tracing::info!(
        "running as {:?} ({}): vision {vision_ep}, referee {referee_ep}, radio {}",
        config.team.color,
        brain.name(),
        radio.name()
    );
    let period = Duration::from_secs_f64(1.0 / config.radio.rate_hz);
    let mut ticker = tokio::time::interval(period);
    ticker.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let mut last_vision: Option<f64> = None;
    let mut saw_referee = false;
    let mut last_referee = Instant::now();
    let mut referee_was_silent = false;
    let mut stats = Stats::default();
    let mut histogram = TickHistogram::new();
    let mut last_status = Instant::now();
    let started = Instant::now();
    let mut last_commands = Commands::default();
    let mut viewer = Viewer::start(&config.view, "run");
    let mut last_referee_packet: Option<Referee> = None;
    let ball_params = config.ball_params();
    loop {
        tokio::select! {
            input = rx.recv() => match input {
                Some(Input::Vision(packet, t)) => {
                    if let Some(g) = &packet.geometry {
                        tracker.push_geometry(g);
                    }
                    if let Some(d) = &packet.detection {
                        tracker.push_detection(d, t);
                        last_vision = Some(t);
                        stats.frames += 1;
                    }
                }
                Some(Input::Referee(r)) => {
                    game.push_referee(&r);
                    if viewer.is_some() {
                        last_referee_packet = Some(r.clone());
                    }
                    brain.push_referee(r);
                    saw_referee = true;
                    last_referee = Instant::now();
                }
                None => anyhow::bail!("the receivers stopped"),
            },
            scheduled = ticker.tick() => {
                let now = unix_now();
                let referee_silent = saw_referee
                    && last_referee.elapsed().as_secs_f64() > config.game.referee_timeout;
                if referee_silent != referee_was_silent {
                    if referee_silent {
                        tracing::warn!(
                            "no referee packet for {:.1} s: holding the last safe state ({:?})",
                            last_referee.elapsed().as_secs_f64(),
                            game.game().held_safe().state
                        );
                    } else {
                        tracing::info!("referee packets are back");
                    }
                    referee_was_silent = referee_silent;
                }
                let frame = game.frame();
                let silent = last_vision.is_none_or(|t| now - t > config.radio.vision_timeout);
                let tick_start = Instant::now();
                let world = tracker.world(now, &frame);
                let commands = if silent {
                    // Vision is gone: every robot we commanded stops.
                    Commands::stop_all(last_commands.robots.iter().map(|c| c.id).chain(world.ours.iter().map(|r| r.id)).collect::<std::collections::BTreeSet<_>>())
                } else {
                    game.push_ball(world.ball.map(|b| b.pos));
                    let ctx = if referee_silent {
                        Context::from_game(&game.game().held_safe())
                    } else if saw_referee {
                        Context::from_game(game.game())
                    } else {
                        Context::free_play(&config)
                    };
                    brain.tick(&world, &ctx, game.game().designated_position)
                };
                let tick_us = tick_start.elapsed().as_micros() as u32;
                stats.tick_us.push(tick_us);
                tracker.set_commands(&commands, now, &frame);
                let sent = commands.with_kicker_speeds(config.kick.efficiency);
                radio.send(&sent, now, |id| world.our_robot(id).map(|r| r.orientation)).await;
                radio.poll_replies();
                let behind = scheduled.elapsed();
                let late = behind > period;
                if late {
                    tracing::debug!(
                        "command frame sent {:.1} ms after its tick was due ({:.1} s into the run, this tick {:.2} ms)",
                        behind.as_secs_f64() * 1e3,
                        started.elapsed().as_secs_f64(),
                        tick_us as f64 / 1e3
                    );
                }
                stats.late += late as u32;
                // A robot we see but do not command would keep its last wheel speeds (or, in
                // grSim, stop dead): count it.
                let forgotten = world
                    .ours
                    .iter()
                    .any(|r| commands.robots.iter().all(|c| c.id != r.id));
                histogram.record(tick_us);
                Viewer::offer(&mut viewer, || {
                    let mut f = ViewFrame::from_world("run", &world, frame, &ball_params);
                    f.referee = last_referee_packet.as_ref().map(RefereeView::from_packet);
                    f.ai = brain.view_layers(&frame, config.view.max_feasible);
                    f.stat("team", format!("{:?} ({})", config.team.color, brain.name()).to_lowercase());
                    f.stat("radio", radio.name());
                    f.stat("tick", format!("{:.2} ms", tick_us as f64 / 1e3));
                    f.stat("late frames", stats.late);
                    f.stat("bad vision packets", vision_counters.lock().map(|c| c.bad).unwrap_or(0));
                    f.stat("bad referee packets", referee_counters.lock().map(|c| c.bad).unwrap_or(0));
                    if silent {
                        f.stat("vision", "SILENT: robots stopped");
                    }
                    f
                });
                if let Ok(mut t) = totals.lock() {
                    t.ticks += 1;
                    if t.ticks % 60 == 1 {
                        t.p50_tick_ms = histogram.quantile(0.5);
                        t.p99_tick_ms = histogram.quantile(0.99);
                    }
                    t.worst_tick_ms = t.worst_tick_ms.max(tick_us as f64 / 1000.0);
                    t.late_frames += late as u64;
                    t.robots_left_without_command += forgotten as u64;
                }
                last_commands = commands;
                if last_status.elapsed() >= Duration::from_secs(1) {
                    let secs = last_status.elapsed().as_secs_f64();
                    let (p50, p99, max) =
                        (stats.percentile(0.5), stats.percentile(0.99), stats.percentile(1.0));
                    let bad_vision = vision_counters.lock().map(|c| c.bad).unwrap_or(0);
                    tracing::info!(
                        "vision {:.0} camera frames/s (bad {}), tick p50 {:.2} ms p99 {:.2} ms max {:.2} ms, late frames {}, state {}{}, ours {} theirs {} ball {}",
                        stats.frames as f64 / secs,
                        bad_vision,
                        p50,
                        p99,
                        max,
                        stats.late,
                        if referee_silent {
                            format!("{:?} [REFEREE SILENT {:.0} s: holding the last safe state]", game.game().held_safe().state, last_referee.elapsed().as_secs_f64())
                        } else if let Some(w) = game.counter_warning() {
                            format!("{:?} [{w}]", game.game().state)
                        } else if saw_referee {
                            format!("{:?}", game.game().state)
                        } else {
                            "free play (no referee)".into()
                        },
                        if silent { " [NO VISION: robots stopped]" } else { "" },
                        world.ours.len(),
                        world.theirs.len(),
                        world.ball.map_or("lost".to_string(), |b| format!("({:.2}, {:.2})", b.pos.x, b.pos.y)),
                    );
                    stats = Stats::default();
                    last_status = Instant::now();
                }
                if seconds.is_some_and(|s| started.elapsed().as_secs_f64() >= s) {
                    // Leave the robots standing.
                    radio.send(&Commands::stop_all(last_commands.robots.iter().map(|c| c.id)), now, |_| None).await;
                    return Ok(());
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::TickHistogram;

    #[test]
    fn tick_quantiles_come_from_the_bins() {
        let mut h = TickHistogram::new();
        for us in 1..=1000u32 {
            h.record(us);
        }
        assert!(
            (h.quantile(0.5) - 0.50).abs() < 0.011,
            "{}",
            h.quantile(0.5)
        );
        assert!(
            (h.quantile(0.99) - 0.99).abs() < 0.011,
            "{}",
            h.quantile(0.99)
        );
        h.record(1_000_000);
        assert_eq!(h.quantile(1.0), 50.0, "beyond the last bin counts in it");
    }
}
