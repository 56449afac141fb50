//! The paper's pass choice: the best CACOP of the feasible collaborative behaviour set.
//!
//! The sweep (`pass::Sweeper`) gives every feasible ⟨action, receiver⟩ with its features; a
//! scorer ranks them (linear weights now, the learned MLP where configured); the best one
//! becomes the leader's pass and the receiver's target.

use super::attack::{Decision, PassKick, PassPlanner, lane_blocked, shot_score};
use super::skills::best_shot;
use super::view::{FeasiblePoint, ShownFeasible};
use crate::command::Kick;
use crate::config::Config;
use crate::geometry::Vec2;
use crate::pass::pipeline::{Delivery, Finished, SweepPipeline};
use crate::pass::{Cacop, Frame, Sweeper, provisional_score, reference};
use crate::world::World;

/// Ranks CACOPs; higher is better.
pub trait CacopScorer {
    fn score(&mut self, cacops: &[Cacop]) -> Vec<f32>;
}

/// The sweep's provisional linear score of the features.
pub struct ProvisionalScorer;

impl CacopScorer for ProvisionalScorer {
    fn score(&mut self, cacops: &[Cacop]) -> Vec<f32> {
        cacops
            .iter()
            .map(|c| provisional_score(&c.features))
            .collect()
    }
}

/// The team's linear scorer: forward progress, the receiver's open shot, safety, speed of play.
/// Weights are per metre, radian and second, so they read as trade-offs (0.35 per metre of
/// progress ≈ 0.06 rad of open goal).
pub struct TeamScorer {
    pub field: crate::geometry::Field,
    pub ball: Vec2,
}

impl CacopScorer for TeamScorer {
    fn score(&mut self, cacops: &[Cacop]) -> Vec<f32> {
        let f = &self.field;
        cacops
            .iter()
            .map(|c| {
                let p = Vec2::new(c.point[0], c.point[1]);
                let features = &c.features;
                let progress = p.x - self.ball.x;
                let open = features.open_angle * std::f32::consts::PI;
                let near_touch =
                    (f.half_width - p.y.abs()) < 0.5 || (f.half_length - p.x.abs()) < 0.4;
                let near_own_goal = p.x < -f.half_length + f.defense_depth + 1.0;
                0.8 * progress + 5.0 * open + 1.0 * features.time_margin
                    - 0.3 * c.time
                    - if near_touch { 1.0 } else { 0.0 }
                    - if near_own_goal { 2.0 } else { 0.0 }
                    - 0.3 * features.chip
            })
            .collect()
    }
}

/// Fastest ball (m/s) a receiver is asked to take; harder passes bounce off.
const MAX_ARRIVAL_SPEED: f32 = 3.5;
/// Shortest pass worth playing (m).
const MIN_PASS_DISTANCE: f32 = 0.7;

/// How old (s) a finished sweep may be when a tick uses it, and how far (m) the ball may have
/// moved since: beyond either the sweep is done again for the world of now.
const MAX_SWEEP_AGE: f64 = 0.1;
const MAX_BALL_SHIFT: f32 = 0.1;
/// Best-scored passes of an older sweep re-judged against the world of now, best first.
const RECHECKED: usize = 8;

/// The pass planner of the real team.
pub struct SweepPassPlanner {
    pipeline: SweepPipeline,
    /// The sweeper's config (the re-check judges with the same frame settings).
    config: Config,
    /// `None`: the team's own linear scorer ([`TeamScorer`]).
    scorer: Option<Box<dyn CacopScorer + Send>>,
    /// Our goalkeeper, who alone may receive in our defense area (when configured).
    pub goalie: Option<u32>,
    /// The last call found no usable sweep and one is under way.
    pending: bool,
    /// The last ranked feasible set, for the viewer.
    shown: ShownFeasible,
}

impl SweepPassPlanner {
    /// With a given scorer, or the team's own linear one (`None`); `delivery` says when a sweep
    /// comes back ([`Delivery::Inline`] for tools and tests, [`Delivery::NextTick`] in the
    /// embedded simulator, [`Delivery::Worker`] live).
    pub fn new(
        config: &Config,
        scorer: Option<Box<dyn CacopScorer + Send>>,
        delivery: Delivery,
    ) -> Self {
        Self {
            pipeline: SweepPipeline::new(Sweeper::new(config), delivery),
            config: config.clone(),
            scorer,
            goalie: None,
            pending: false,
            shown: ShownFeasible::default(),
        }
    }

    /// Whether a sweep made for another world still fits this one (same leader and goalkeeper,
    /// recent, the ball about where it was).
    fn fits(&self, f: &Finished, world: &World, leader: u32) -> bool {
        let age = world.time - f.time;
        f.leader == leader
            && f.goalie == self.goalie
            && (0.0..=MAX_SWEEP_AGE).contains(&age)
            && world
                .ball
                .is_some_and(|b| (b.pos - f.ball).norm() <= MAX_BALL_SHIFT)
    }

    /// The best playable CACOP of `cacops`; when they were swept from an earlier world
    /// (`recheck`), the best that is still feasible, with the same receiver, in this one.
    fn choose(
        &mut self,
        world: &World,
        leader: u32,
        config: &Config,
        cacops: Vec<Cacop>,
        recheck: bool,
    ) -> Option<(Decision, f32)> {
        let origin = world.ball?.pos;
        let speed_scale = config.kick.flat_max_speed;
        let playable: Vec<Cacop> = cacops
            .into_iter()
            .filter(|c| c.features.ball_speed * speed_scale <= MAX_ARRIVAL_SPEED)
            .filter(|c| (Vec2::new(c.point[0], c.point[1]) - origin).norm() >= MIN_PASS_DISTANCE)
            .filter(|c| {
                !config.pass.body_check
                    || !lane_blocked(
                        world,
                        origin,
                        Vec2::new(c.point[0], c.point[1]),
                        c.action.mode,
                        c.action.speed,
                        leader,
                        c.receiver,
                    )
            })
            .collect();
        if playable.is_empty() {
            return None;
        }
        let mut team_scorer = TeamScorer {
            field: world.field,
            ball: origin,
        };
        let scores = match self.scorer.as_mut() {
            Some(s) => s.score(&playable),
            None => team_scorer.score(&playable),
        };
        // Forward passes first: the scores rescaled to 0..1 over this feasible set, plus
        // `pass.progress_weight` per metre gained towards their goal (a team that only keeps the
        // ball keeps it in its own half, where a pressing opponent wins it back).
        let w = config.pass.progress_weight;
        let scores: Vec<f32> = if w != 0.0 {
            let (lo, hi) = scores
                .iter()
                .fold((f32::MAX, f32::MIN), |(a, b), s| (a.min(*s), b.max(*s)));
            let span = (hi - lo).max(1e-6);
            playable
                .iter()
                .zip(&scores)
                .map(|(c, s)| (s - lo) / span + w * (c.point[0] - origin.x))
                .collect()
        } else {
            scores
        };
        let mut ranked: Vec<(&Cacop, f32)> = playable.iter().zip(scores).collect();
        ranked.sort_by(|a, b| b.1.total_cmp(&a.1));
        self.show(world.time, &ranked);
        let best = if recheck {
            let frame = Frame::new(&self.config, world, leader, self.goalie)?;
            ranked.iter().take(RECHECKED).find_map(|(c, _)| {
                let outcome =
                    *reference::outcomes(&frame, std::slice::from_ref(&c.action)).first()?;
                frame
                    .judge(c.action_index, &c.action, &outcome)
                    .filter(|now| now.receiver == c.receiver)
            })?
        } else {
            ranked.first()?.0.clone()
        };
        let point = Vec2::new(best.point[0], best.point[1]);
        let angle = best_shot(world, point, Some(best.receiver)).map_or(0.0, |(_, a)| a);
        // A pass is worth what the receiver's shot will be worth, a little less for the risk.
        let value = shot_score(world, point, angle) - 0.05 + 0.1 * best.features.time_margin;
        let kick = PassKick {
            dir: best.action.dir,
            kick: Kick {
                mode: best.action.mode,
                speed: best.action.speed,
            },
        };
        Some((
            Decision::Pass {
                receiver: best.receiver,
                point,
                kick,
            },
            value,
        ))
    }
}

impl SweepPassPlanner {
    /// Keeps the ranked set for the viewer, its scores rescaled to 0..1.
    fn show(&mut self, time: f64, ranked: &[(&Cacop, f32)]) {
        let (lo, hi) = ranked.iter().fold((f32::MAX, f32::MIN), |(a, b), (_, s)| {
            (a.min(*s), b.max(*s))
        });
        let span = (hi - lo).max(1e-6);
        self.shown.time = time;
        self.shown.points.clear();
        self.shown
            .points
            .extend(ranked.iter().map(|(c, s)| FeasiblePoint {
                point: Vec2::new(c.point[0], c.point[1]),
                chip: c.action.mode == crate::config::KickMode::Chip,
                receiver: c.receiver,
                score: (s - lo) / span,
            }));
    }
}

impl PassPlanner for SweepPassPlanner {
    fn best_pass(
        &mut self,
        world: &World,
        leader: u32,
        config: &Config,
    ) -> Option<(Decision, f32)> {
        self.pending = false;
        // The newest finished sweep when it fits this world; otherwise sweep this world (inline
        // it answers at once, else a later tick collects it).
        let finished = match self.pipeline.collect() {
            Some(f) if self.fits(&f, world, leader) => Some(f),
            _ => self.pipeline.submit_inline(world, leader, self.goalie),
        };
        let Some(f) = finished else {
            self.pending = self.pipeline.busy();
            return None;
        };
        let recheck = f.time != world.time;
        let cacops = f.result.ok()?.cacops;
        self.choose(world, leader, config, cacops, recheck)
    }

    fn pending(&self) -> bool {
        self.pending
    }

    fn wait(&mut self) {
        self.pipeline.wait();
    }

    fn feasible(&self) -> Option<&ShownFeasible> {
        Some(&self.shown)
    }
}
