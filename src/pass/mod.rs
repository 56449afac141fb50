//! The feasible collaborative behaviour set (the paper's pass search).
//!
//! For every action ⟨mode, direction, speed⟩ of the grid ([`grid`]) and every robot (both teams,
//! the leader excluded) the first interception is predicted with the physics definition
//! ([`crate::physics::intercept`]); per action the first interceptor of each team is kept
//! ([`Outcome`]); an action whose first interceptor is ours, ahead of every opponent by the
//! margin, inside the field and outside the defense areas, gives a CACOP with a feature vector
//! ([`features`]).
//!
//! Three backends find the outcomes and must agree: [`reference`] (the obvious loops, the
//! oracle), [`fast`] (CPU, pruned with valid lower bounds, exact), [`gpu`] (wgpu compute,
//! `shaders/sweep.wgsl`, f32: equal except at near-ties). Judging and features are shared
//! ([`frame`]). Entry point: [`Sweeper`].

pub mod fast;
pub mod features;
pub mod frame;
pub mod gpu;
pub mod grid;
pub mod pipeline;
pub mod reference;
pub mod scene;

pub use features::{Features, N_FEATURES};
pub use frame::{Cacop, Frame, Hit, Outcome, digest};
pub use grid::{Action, ActionGrid};
pub use scene::{Scene, Team};

use crate::config::{Config, SweepBackend};
use crate::world::World;
use std::time::Instant;

/// Which backend produced a result.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    Reference,
    Cpu,
    Gpu,
}

impl Backend {
    pub fn name(self) -> &'static str {
        match self {
            Backend::Reference => "reference",
            Backend::Cpu => "cpu",
            Backend::Gpu => "gpu",
        }
    }
}

/// Wall-clock times of one sweep (ms).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Timings {
    /// Finding every action's first interceptors.
    pub outcomes_ms: f64,
    /// Judging feasibility and computing features.
    pub judge_ms: f64,
    pub total_ms: f64,
}

/// Everything one sweep found.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SweepResult {
    pub backend: Backend,
    /// Per action (grid order): the first interceptor of each team.
    pub outcomes: Vec<Outcome>,
    /// The feasible set B, in grid order.
    pub cacops: Vec<Cacop>,
    pub timings: Timings,
}

impl SweepResult {
    /// Stable hash over every action's first interceptor per team (id and step).
    pub fn digest(&self) -> String {
        digest(&self.outcomes)
    }

    /// The best CACOPs by [`provisional_score`], best first.
    pub fn best(&self, n: usize) -> Vec<&Cacop> {
        let mut v: Vec<&Cacop> = self.cacops.iter().collect();
        v.sort_by(|a, b| provisional_score(&b.features).total_cmp(&provisional_score(&a.features)));
        v.truncate(n);
        v
    }
}

/// A provisional linear score of the normalized features (higher is better), until the scorer
/// module replaces it: open goal, close to the goal, quick, safe, easy to redirect.
pub fn provisional_score(f: &Features) -> f32 {
    1.5 * f.open_fraction + 1.0 * f.open_angle - 1.0 * f.goal_distance - 0.5 * f.receive_time
        + 0.8 * f.time_margin
        - 0.3 * f.redirect_angle
}

/// Why a sweep could not run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("leader {0} is not one of our robots on the field")]
    NoLeader(u32),
}

/// Why `auto` fell back to the CPU, once this process has probed: later sweepers (a match has
/// several) reuse the answer instead of probing the adapters again.
static AUTO_FALLBACK: std::sync::OnceLock<String> = std::sync::OnceLock::new();

/// Holds the action grid, the config and (for the GPU) the device, pipelines and buffers.
pub struct Sweeper {
    config: Config,
    grid: ActionGrid,
    backend: Backend,
    gpu: Option<gpu::GpuSweep>,
    /// Why the GPU is not used, when `auto` or `gpu` was asked for and none came up.
    pub gpu_unavailable: Option<String>,
}

impl Sweeper {
    /// Picks the backend from `[pass] backend`; `auto` and `gpu` fall back to the CPU fast path
    /// (logging why) when no adapter is found; `auto` also passes over a software adapter.
    pub fn new(config: &Config) -> Self {
        Self::with_backend(config, config.pass.backend)
    }

    pub fn with_backend(config: &Config, choice: SweepBackend) -> Self {
        Self::with_grid(config, choice, ActionGrid::from_config(config))
    }

    /// A sweeper over an explicit grid (tests use reduced grids).
    pub fn with_grid(config: &Config, choice: SweepBackend, grid: ActionGrid) -> Self {
        let (backend, gpu, why) = match choice {
            SweepBackend::Reference => (Backend::Reference, None, None),
            SweepBackend::Cpu => (Backend::Cpu, None, None),
            SweepBackend::Auto if AUTO_FALLBACK.get().is_some() => {
                // This process already probed and settled on the CPU: no second probe, no
                // second line.
                return Self {
                    config: config.clone(),
                    grid,
                    backend: Backend::Cpu,
                    gpu: None,
                    gpu_unavailable: AUTO_FALLBACK.get().cloned(),
                };
            }
            SweepBackend::Auto | SweepBackend::Gpu => match gpu::GpuSweep::new(config, &grid) {
                Ok(g) if choice == SweepBackend::Auto && g.is_software() => {
                    let why = format!(
                        "the only GPU adapter is a software one ({}), slower than the CPU",
                        g.adapter()
                    );
                    (Backend::Cpu, None, Some(why))
                }
                Ok(g) => (Backend::Gpu, Some(g), None),
                Err(e) => (
                    Backend::Cpu,
                    None,
                    Some(format!("the GPU is unavailable ({e:#})")),
                ),
            },
        };
        if choice == SweepBackend::Auto
            && let Some(why) = &why
        {
            let _ = AUTO_FALLBACK.set(why.clone());
        }
        // One line a user can read at start-up: which backend, and why.
        let asked = format!("{choice:?}").to_lowercase();
        match (&backend, &why, &gpu) {
            (Backend::Gpu, _, Some(g)) => {
                tracing::info!(
                    "sweep backend: GPU on {} (pass.backend = {asked})",
                    g.adapter()
                )
            }
            (_, Some(why), _) => tracing::info!(
                "sweep backend: CPU fast path, because {why} (pass.backend = {asked})"
            ),
            (b, _, _) => tracing::debug!("sweep backend: {b:?} (pass.backend = {asked})"),
        }
        Self {
            config: config.clone(),
            grid,
            backend,
            gpu,
            gpu_unavailable: why,
        }
    }

    pub fn backend(&self) -> Backend {
        self.backend
    }

    pub fn grid(&self) -> &ActionGrid {
        &self.grid
    }

    pub fn config(&self) -> &Config {
        &self.config
    }

    /// The sweep for `leader` kicking in `world` (no goalkeeper privilege).
    pub fn sweep(&mut self, world: &World, leader: u32) -> Result<SweepResult, SweepError> {
        self.sweep_with_goalie(world, leader, None)
    }

    /// The sweep, knowing our goalkeeper's id (from the referee).
    pub fn sweep_with_goalie(
        &mut self,
        world: &World,
        leader: u32,
        goalie: Option<u32>,
    ) -> Result<SweepResult, SweepError> {
        let t0 = Instant::now();
        let frame =
            Frame::new(&self.config, world, leader, goalie).ok_or(SweepError::NoLeader(leader))?;
        let actions = self.grid.actions();
        let outcomes = match (self.backend, self.gpu.as_mut()) {
            (Backend::Reference, _) => reference::outcomes(&frame, actions),
            (Backend::Gpu, Some(g)) => match g.outcomes(&frame, actions) {
                Ok(o) => o,
                Err(e) => {
                    // A lost device: answer from the CPU this time, the next sweep retries.
                    tracing::warn!("GPU sweep failed ({e:#}); using the CPU fast path");
                    fast::outcomes(&frame, actions, self.grid.speeds as usize)
                }
            },
            _ => fast::outcomes(&frame, actions, self.grid.speeds as usize),
        };
        let t1 = Instant::now();
        let cacops = judge_all(&frame, actions, &outcomes);
        let t2 = Instant::now();
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        Ok(SweepResult {
            backend: self.backend,
            outcomes,
            cacops,
            timings: Timings {
                outcomes_ms: ms(t0, t1),
                judge_ms: ms(t1, t2),
                total_ms: ms(t0, t2),
            },
        })
    }
}

/// The CACOPs of all outcomes, in grid order.
///
/// With `[pass] robust_directions`, a CACOP also needs its receiver to get the ball first (by
/// the margin) when the same kick goes one grid direction to either side (2.8° at 128
/// directions, about the 2σ of a kicker's direction error): a pass that only works when the
/// kick is exact is lost to the first slightly crooked kick.
pub fn judge_all(frame: &Frame, actions: &[Action], outcomes: &[Outcome]) -> Vec<Cacop> {
    use rayon::prelude::*;
    let (dirs, speeds) = if frame.robust_directions {
        let size = |f: fn(&Action) -> u32| actions.iter().map(|a| f(a) + 1).max().unwrap_or(0);
        (
            size(|a| a.dir_index) as usize,
            size(|a| a.speed_index) as usize,
        )
    } else {
        (0, 0)
    };
    // The same mode and speed, direction d (grid order: mode blocks × directions × speeds).
    let neighbour = |i: usize, d: usize| -> Option<usize> {
        let a = &actions[i];
        let base = i.checked_sub(a.dir_index as usize * speeds + a.speed_index as usize)?;
        let j = base + d * speeds + a.speed_index as usize;
        let b = actions.get(j)?;
        (b.mode == a.mode && b.dir_index as usize == d && b.speed_index == a.speed_index)
            .then_some(j)
    };
    let holds = |j: usize, receiver: u32| {
        frame
            .ours_first(&outcomes[j])
            .is_some_and(|h| h.id == receiver)
    };
    actions
        .par_iter()
        .zip(outcomes)
        .enumerate()
        .filter_map(|(i, (a, o))| {
            let c = frame.judge(i, a, o)?;
            if frame.robust_directions && dirs > 2 {
                let d = a.dir_index as usize;
                for n in [(d + dirs - 1) % dirs, (d + 1) % dirs] {
                    if neighbour(i, n).is_some_and(|j| !holds(j, c.receiver)) {
                        return None;
                    }
                }
            }
            Some(c)
        })
        .collect()
}
