//! The opponents' likely receivers: the feasible-set sweep from their side.
//!
//! When an opponent holds the ball, the same sweep our leader uses is run with the field
//! mirrored and the teams swapped (their robots become "ours"), on a coarse grid: the receivers
//! of their best CACOPs (by the provisional score: their progress, open goal, safety) are the
//! robots our markers should cover. Refreshed a few times a second, kept in between.

use crate::config::{Config, KickMode, SweepBackend};
use crate::pass::{Sweeper, provisional_score};
use crate::world::{Ball, Robot, World};

/// Seconds between two opponent sweeps.
const REFRESH: f64 = 0.25;
/// An opponent this close (m) to the ball, and closer than any of ours, holds it.
const HOLD_DISTANCE: f32 = 0.5;
/// Receivers kept (best first).
const KEEP: usize = 3;

pub struct Threats {
    sweeper: Sweeper,
    /// Opponent ids, most dangerous receiver first (their normalized ids as in `World::theirs`).
    receivers: Vec<u32>,
    at: f64,
}

impl Threats {
    /// A coarse grid (flat kicks, 32 directions × 8 speeds) on the CPU: the markers need the
    /// likely receivers, not the exact best kick, and the team's tick stays short.
    pub fn new(config: &Config) -> Self {
        let mut c = config.clone();
        c.pass.backend = SweepBackend::Cpu;
        c.pass.modes = vec![KickMode::Flat];
        c.pass.directions = 32;
        c.pass.speeds = 8;
        c.robot.vel_max = config.opponent.vel_max;
        c.robot.acc_max = config.opponent.acc_max;
        c.opponent.vel_max = config.robot.vel_max;
        c.opponent.acc_max = config.robot.acc_max;
        Self {
            sweeper: Sweeper::new(&c),
            receivers: Vec::new(),
            at: f64::NEG_INFINITY,
        }
    }

    /// The likely receivers now (empty when no opponent holds the ball).
    pub fn update(&mut self, world: &World) -> &[u32] {
        let Some(ball) = world.ball else {
            self.receivers.clear();
            return &self.receivers;
        };
        let nearest = |robots: &[Robot]| {
            robots
                .iter()
                .map(|r| (r.id, (r.pos - ball.pos).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
        };
        let holder = match (nearest(&world.theirs), nearest(&world.ours)) {
            (Some((id, d)), ours) if d < HOLD_DISTANCE && ours.is_none_or(|o| o.1 > d) => id,
            _ => {
                self.receivers.clear();
                return &self.receivers;
            }
        };
        if world.time - self.at < REFRESH && world.time >= self.at {
            return &self.receivers;
        }
        self.at = world.time;
        let mirrored = mirror(world, &ball);
        self.receivers.clear();
        if let Ok(result) = self.sweeper.sweep(&mirrored, holder) {
            let mut scored: Vec<(u32, f32)> = result
                .cacops
                .iter()
                .map(|c| (c.receiver, provisional_score(&c.features)))
                .collect();
            scored.sort_by(|a, b| b.1.total_cmp(&a.1));
            for (id, _) in scored {
                if !self.receivers.contains(&id) {
                    self.receivers.push(id);
                    if self.receivers.len() == KEEP {
                        break;
                    }
                }
            }
        }
        &self.receivers
    }
}

/// The world as the opponents see it: a half turn, teams swapped.
fn mirror(world: &World, ball: &Ball) -> World {
    let flip = |r: &Robot| Robot {
        id: r.id,
        pos: -r.pos,
        vel: -r.vel,
        orientation: crate::ai::skills::wrap(r.orientation + std::f32::consts::PI),
        angular_vel: r.angular_vel,
    };
    World {
        time: world.time,
        field: world.field,
        ball: Some(Ball {
            pos: -ball.pos,
            vel: -ball.vel,
            ..*ball
        }),
        ours: world.theirs.iter().map(flip).collect(),
        theirs: world.ours.iter().map(flip).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Field, Vec2};

    #[test]
    fn the_free_opponent_ahead_of_the_holder_is_the_first_threat() {
        let config = Config::builtin().unwrap();
        let mut world = World::empty(Field::default());
        world.time = 1.0;
        // Their holder at our half's edge, one of theirs free near our goal, one boxed in by
        // three of ours; our keeper at home.
        world.ball = Some(Ball::at_rest(Vec2::new(-1.0, 0.0)));
        world
            .theirs
            .push(Robot::at_rest(3, Vec2::new(-0.8, 0.0), 0.0));
        world
            .theirs
            .push(Robot::at_rest(5, Vec2::new(-3.5, 1.5), 0.0));
        world
            .theirs
            .push(Robot::at_rest(7, Vec2::new(-2.0, -3.0), 0.0));
        world
            .ours
            .push(Robot::at_rest(0, Vec2::new(-5.8, 0.0), 0.0));
        for (i, p) in [(-2.0, -2.6), (-2.4, -3.0), (-1.6, -3.3)]
            .iter()
            .enumerate()
        {
            world
                .ours
                .push(Robot::at_rest(i as u32 + 1, Vec2::new(p.0, p.1), 0.0));
        }
        let mut threats = Threats::new(&config);
        let r = threats.update(&world).to_vec();
        assert_eq!(r.first(), Some(&5), "threats {r:?}");
        // Our robot on the ball: nobody of theirs holds it, no threats.
        world
            .ours
            .push(Robot::at_rest(9, Vec2::new(-1.1, 0.0), 0.0));
        world.time = 2.0;
        assert!(threats.update(&world).is_empty());
    }
}
