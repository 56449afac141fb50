//! The sweep off the tick's critical path.
//!
//! A full sweep takes a few milliseconds, up to a whole frame on a busy machine; a tick that
//! waited for it would send that frame's commands late. The pipeline takes a world, sweeps it
//! (now, or on a worker thread) and hands the result back on a later call, so the tick that
//! asks never waits:
//! - [`Delivery::Worker`] (the live `run`): a thread owns the [`Sweeper`]; the result is picked
//!   up by the first tick after it finished.
//! - [`Delivery::NextTick`] (the embedded simulator): swept at once but handed back only on the
//!   next call, which is what the worker gives on an idle machine, and deterministic.
//! - [`Delivery::Inline`] (tools and tests): handed back at once.
//!
//! Whoever uses a result re-checks it against the world of the tick that uses it
//! (`ai::sweep_planner` re-judges the chosen pass).

use super::{SweepError, SweepResult, Sweeper};
use crate::geometry::Vec2;
use crate::world::World;
use std::sync::mpsc;

/// When a submitted sweep's result comes back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Delivery {
    /// At once, from the same call.
    Inline,
    /// On the next call (swept at once): a fixed delay of one tick, deterministic.
    NextTick,
    /// From a worker thread, on the first call after it finished.
    Worker,
}

/// One finished sweep and the world it was made for.
#[derive(Debug)]
pub struct Finished {
    /// World time (s) of the swept world.
    pub time: f64,
    pub leader: u32,
    pub goalie: Option<u32>,
    /// The ball where the sweep started it.
    pub ball: Vec2,
    pub result: Result<SweepResult, SweepError>,
}

struct Job {
    world: World,
    leader: u32,
    goalie: Option<u32>,
}

fn sweep(sweeper: &mut Sweeper, job: Job) -> Finished {
    Finished {
        time: job.world.time,
        leader: job.leader,
        goalie: job.goalie,
        ball: job.world.ball.map_or(Vec2::zeros(), |b| b.pos),
        result: sweeper.sweep_with_goalie(&job.world, job.leader, job.goalie),
    }
}

enum Engine {
    /// Sweeps in the caller's thread; `ready` waits for the next call (or this one, inline).
    Here {
        sweeper: Box<Sweeper>,
        ready: Option<Finished>,
    },
    Worker {
        jobs: mpsc::SyncSender<Job>,
        done: mpsc::Receiver<Finished>,
        /// A job was sent and its result has not been collected yet.
        busy: bool,
        /// A result [`SweepPipeline::wait`] received, for the next `collect`.
        parked: Option<Finished>,
    },
}

/// A sweeper behind a submit / collect interface (see the module doc).
pub struct SweepPipeline {
    delivery: Delivery,
    engine: Engine,
}

impl SweepPipeline {
    /// Wraps `sweeper`; with [`Delivery::Worker`] it moves to a new thread, which ends when the
    /// pipeline is dropped.
    pub fn new(sweeper: Sweeper, delivery: Delivery) -> Self {
        let engine = match delivery {
            Delivery::Inline | Delivery::NextTick => Engine::Here {
                sweeper: Box::new(sweeper),
                ready: None,
            },
            Delivery::Worker => {
                let (jobs, job_rx) = mpsc::sync_channel::<Job>(1);
                let (done_tx, done) = mpsc::channel();
                let config = sweeper.config().clone();
                let mut sweeper = sweeper;
                let spawned = std::thread::Builder::new()
                    .name("sweep".into())
                    .spawn(move || {
                        // A thread pool of its own: on rayon's global pool the tick's small
                        // parallel jobs (the markers' opponent sweep) would queue behind this
                        // whole sweep and the tick would wait for it after all.
                        let pool = rayon::ThreadPoolBuilder::new()
                            .num_threads(
                                std::thread::available_parallelism().map_or(2, |n| n.get()),
                            )
                            .thread_name(|i| format!("sweep-{i}"))
                            .build()
                            .ok();
                        while let Ok(job) = job_rx.recv() {
                            let finished = match &pool {
                                Some(p) => p.install(|| sweep(&mut sweeper, job)),
                                None => sweep(&mut sweeper, job),
                            };
                            if done_tx.send(finished).is_err() {
                                break;
                            }
                        }
                    });
                if let Err(e) = spawned {
                    // No thread (resource limits): sweep in the tick, a tick late, as in the
                    // simulator. The sweeper went into the failed closure: make it again.
                    tracing::warn!("sweep worker thread unavailable ({e}); sweeping in the tick");
                    return Self {
                        delivery: Delivery::NextTick,
                        engine: Engine::Here {
                            sweeper: Box::new(Sweeper::new(&config)),
                            ready: None,
                        },
                    };
                }
                Engine::Worker {
                    jobs,
                    done,
                    busy: false,
                    parked: None,
                }
            }
        };
        Self { delivery, engine }
    }

    pub fn delivery(&self) -> Delivery {
        self.delivery
    }

    /// A sweep is under way (its result has not been collected).
    pub fn busy(&self) -> bool {
        match &self.engine {
            Engine::Here { ready, .. } => ready.is_some(),
            Engine::Worker { busy, .. } => *busy,
        }
    }

    /// Starts sweeping `world` for `leader` unless a sweep is already under way (then `false`:
    /// collect that one first).
    pub fn submit(&mut self, world: &World, leader: u32, goalie: Option<u32>) -> bool {
        if self.busy() {
            return false;
        }
        let job = Job {
            world: world.clone(),
            leader,
            goalie,
        };
        match &mut self.engine {
            Engine::Here { sweeper, ready } => {
                *ready = Some(sweep(sweeper, job));
                true
            }
            Engine::Worker { jobs, busy, .. } => {
                // The channel holds one job and we only send when idle, so this never blocks;
                // a dead worker refuses and the caller keeps going without passes.
                *busy = jobs.try_send(job).is_ok();
                *busy
            }
        }
    }

    /// The finished sweep, if one is ready for this call. With [`Delivery::NextTick`] a result
    /// submitted in this tick is not ready before the next one: call `collect` before `submit`.
    pub fn collect(&mut self) -> Option<Finished> {
        match &mut self.engine {
            Engine::Here { ready, .. } => ready.take(),
            Engine::Worker {
                parked: p @ Some(_),
                busy,
                ..
            } => {
                *busy = false;
                p.take()
            }
            Engine::Worker { done, busy, .. } => match done.try_recv() {
                Ok(f) => {
                    *busy = false;
                    Some(f)
                }
                Err(mpsc::TryRecvError::Empty) => None,
                Err(mpsc::TryRecvError::Disconnected) => {
                    *busy = false;
                    None
                }
            },
        }
    }

    /// Blocks until the sweep under way has finished (its result stays for the next
    /// `collect`). For benchmarks that stand for the idle time between two frames; a tick
    /// never calls it.
    pub fn wait(&mut self) {
        if let Engine::Worker {
            done,
            busy: true,
            parked: parked @ None,
            ..
        } = &mut self.engine
        {
            *parked = done.recv().ok();
        }
    }

    /// Submits and, inline, collects at once; otherwise `None` (come back next tick).
    pub fn submit_inline(
        &mut self,
        world: &World,
        leader: u32,
        goalie: Option<u32>,
    ) -> Option<Finished> {
        let sent = self.submit(world, leader, goalie);
        if sent && self.delivery == Delivery::Inline {
            self.collect()
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{Config, SweepBackend};
    use crate::geometry::{Field, Vec2};
    use crate::world::{Ball, Robot};

    fn world() -> World {
        let mut w = World::empty(Field::default());
        w.time = 3.0;
        w.ball = Some(Ball::at_rest(Vec2::new(0.0, 0.0)));
        w.ours.push(Robot::at_rest(1, Vec2::new(-0.12, 0.0), 0.0));
        w.ours.push(Robot::at_rest(2, Vec2::new(2.0, 1.0), 0.0));
        w.theirs.push(Robot::at_rest(4, Vec2::new(1.0, -2.0), 0.0));
        w
    }

    fn sweeper() -> Sweeper {
        let mut c = Config::builtin().unwrap();
        c.pass.backend = SweepBackend::Cpu;
        c.pass.directions = 32;
        c.pass.speeds = 4;
        Sweeper::new(&c)
    }

    #[test]
    fn next_tick_hands_the_sweep_back_on_the_following_call_only() {
        let w = world();
        let mut p = SweepPipeline::new(sweeper(), Delivery::NextTick);
        assert!(p.collect().is_none());
        assert!(
            p.submit_inline(&w, 1, None).is_none(),
            "not in the same tick"
        );
        assert!(!p.submit(&w, 1, None), "one sweep at a time");
        let f = p.collect().expect("ready on the next call");
        assert_eq!((f.time, f.leader), (3.0, 1));
        let mut direct = sweeper();
        assert_eq!(
            f.result.unwrap().digest(),
            direct.sweep(&w, 1).unwrap().digest(),
            "the same sweep as a direct call"
        );
        assert!(p.collect().is_none(), "collected once");
    }

    #[test]
    fn the_worker_gives_the_same_sweep_without_blocking_the_caller() {
        let w = world();
        let mut p = SweepPipeline::new(sweeper(), Delivery::Worker);
        assert!(p.submit_inline(&w, 1, None).is_none());
        assert!(p.busy());
        let f = loop {
            if let Some(f) = p.collect() {
                break f;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        };
        assert!(!p.busy());
        let mut direct = sweeper();
        assert_eq!(
            f.result.unwrap().digest(),
            direct.sweep(&w, 1).unwrap().digest()
        );
        // A leader that is not on the field comes back as an error, not a hang.
        assert!(p.submit(&w, 9, None));
        let f = loop {
            if let Some(f) = p.collect() {
                break f;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        };
        assert!(f.result.is_err());
    }

    #[test]
    fn inline_answers_in_the_same_call() {
        let w = world();
        let mut p = SweepPipeline::new(sweeper(), Delivery::Inline);
        assert!(p.submit_inline(&w, 1, None).is_some());
        assert!(!p.busy());
    }
}
