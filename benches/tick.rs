//! Full team tick, 11 v 11, as `run` ticks: our AI plays a match against the baseline in the
//! embedded simulator and every tick of ours is timed. The sweep runs on its worker thread as
//! in `run` (`pass.sweep_worker`), outside the tick; the bench waits for it between ticks, as
//! the live loop waits for the next frame. Prints p50 / p99 / max.
//!
//! `cargo bench --bench tick [-- SECONDS]` (default 120 simulated seconds).

use std::time::Instant;
use tikitaka::ai::Team;
use tikitaka::ai::sim_team::SimTeam;
use tikitaka::command::Commands;
use tikitaka::config::{Config, SweepBackend, TeamColor};
use tikitaka::proto::Referee;
use tikitaka::sim::match_runner::MatchRunner;
use tikitaka::sim::team::{self, TeamAi};
use tikitaka::world::World;

/// Our team, timed.
struct Timed {
    inner: SimTeam,
    micros: std::sync::Arc<std::sync::Mutex<Vec<u64>>>,
}

impl TeamAi for Timed {
    fn tick(&mut self, world: &World, referee: &Referee) -> Commands {
        let t = Instant::now();
        let c = self.inner.tick(world, referee);
        if let Ok(mut m) = self.micros.lock() {
            m.push(t.elapsed().as_micros() as u64);
        }
        // Live, the worker sweeps while the loop waits for the next frame: stand for that
        // wait here (untimed), so the result is there on the next tick as it would be live.
        self.inner.wait_for_sweep();
        c
    }
    fn can_place_ball(&self) -> bool {
        self.inner.can_place_ball()
    }
    fn name(&self) -> &str {
        self.inner.name()
    }
}

fn main() {
    let seconds: f64 = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(120.0);
    let mut config = Config::builtin().expect("built-in config");
    config.pass.backend = SweepBackend::Cpu;
    config.sim.referee.half_seconds = (seconds / 2.0) as f32;
    let micros = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let blue = Box::new(Timed {
        inner: SimTeam::with_team(TeamColor::Blue, &config, "ai", Team::live),
        micros: micros.clone(),
    });
    let yellow = team::create("baseline", TeamColor::Yellow, &config).expect("baseline");
    let mut runner: MatchRunner<std::fs::File> = MatchRunner::new(&config, 1, blue, yellow);
    runner.run(seconds + 60.0, false).expect("match");
    let mut t = micros.lock().map(|m| m.clone()).unwrap_or_default();
    t.sort_unstable();
    if t.is_empty() {
        println!("no ticks timed");
        return;
    }
    let pct = |p: f64| t[((t.len() - 1) as f64 * p).round() as usize] as f64 / 1000.0;
    println!(
        "full tick (11 v 11, sweep on its worker thread as in run), {} ticks: p50 {:.3} ms, p99 {:.3} ms, max {:.3} ms",
        t.len(),
        pct(0.5),
        pct(0.99),
        pct(1.0)
    );
}
