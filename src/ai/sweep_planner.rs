//! The paper's pass choice: the best CACOP of the feasible collaborative behaviour set.
//!
//! The sweep (`pass::Sweeper`) gives every feasible ⟨action, receiver⟩ with its features; a
//! scorer ranks them (linear weights now, the learned MLP where configured); the best one
//! becomes the leader's pass and the receiver's target.

use super::attack::{Decision, PassKick, PassPlanner, shot_score};
use super::skills::best_shot;
use crate::command::Kick;
use crate::config::Config;
use crate::geometry::Vec2;
use crate::pass::{Cacop, Sweeper, provisional_score};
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

/// The pass planner of the real team.
pub struct SweepPassPlanner {
    sweeper: Sweeper,
    /// `None`: the team's own linear scorer ([`TeamScorer`]).
    scorer: Option<Box<dyn CacopScorer + Send>>,
    /// Our goalkeeper, who alone may receive in our defense area (when configured).
    pub goalie: Option<u32>,
}

impl SweepPassPlanner {
    /// With a given scorer, or the team's own linear one (`None`).
    pub fn new(config: &Config, scorer: Option<Box<dyn CacopScorer + Send>>) -> Self {
        Self {
            sweeper: Sweeper::new(config),
            scorer,
            goalie: None,
        }
    }

    pub fn with_sweeper(sweeper: Sweeper, scorer: Option<Box<dyn CacopScorer + Send>>) -> Self {
        Self {
            sweeper,
            scorer,
            goalie: None,
        }
    }
}

impl PassPlanner for SweepPassPlanner {
    fn best_pass(
        &mut self,
        world: &World,
        leader: u32,
        config: &Config,
    ) -> Option<(Decision, f32)> {
        let origin = world.ball?.pos;
        let result = self
            .sweeper
            .sweep_with_goalie(world, leader, self.goalie)
            .ok()?;
        let speed_scale = config.kick.flat_max_speed;
        let playable: Vec<Cacop> = result
            .cacops
            .into_iter()
            .filter(|c| c.features.ball_speed * speed_scale <= MAX_ARRIVAL_SPEED)
            .filter(|c| (Vec2::new(c.point[0], c.point[1]) - origin).norm() >= MIN_PASS_DISTANCE)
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
        let (best, _) = playable
            .iter()
            .zip(&scores)
            .max_by(|a, b| a.1.total_cmp(b.1))?;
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
