//! What every backend shares: the sweep's inputs for one frame (kick point, robots with their
//! limits, ball model, bounds), the per-action sampling, the per-action outcome (first
//! interceptor of each team), and turning outcomes into CACOPs with features.
//!
//! Backends only differ in how they find the outcomes; judging feasibility and computing
//! features is this one code, so equal outcomes give equal CACOPs.

use super::features::{BALL_RADIUS, FeatureContext, FeatureInput, Features};
use super::grid::Action;
use super::scene::Team;
use crate::config::{Config, KickMode};
use crate::geometry::{Field, Vec2};
use crate::physics::{
    BallParams, BallSample, ChipBall, FieldBounds, StraightBall, sample_chip, sample_straight,
};
use crate::world::World;

/// One robot the sweep considers (never the leader).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepRobot {
    pub team: Team,
    pub id: u32,
    pub pos: Vec2,
    pub vel: Vec2,
    pub vmax: f32,
    pub amax: f32,
}

/// The fixed inputs of one sweep.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Where the ball is kicked from: the ball position (the leader stands at the ball; when the
    /// ball is unseen, the leader's kicker point).
    pub origin: Vec2,
    /// Ours first, then theirs; each team sorted by id.
    pub robots: Vec<SweepRobot>,
    pub n_ours: usize,
    pub leader: u32,
    pub goalie: Option<u32>,
    pub field: Field,
    pub bounds: FieldBounds,
    pub ball: BallParams,
    /// `ball.chip.launch()`, once per frame: every chip of the sweep needs it.
    pub chip_launch: (f32, f32),
    pub dt: f32,
    pub robot_height: f32,
    /// The margin in whole steps: an opponent must need at least this many more steps.
    pub margin_steps: u32,
    /// `[pass] edge_margin` and `edge_margin_per_m`: how far a feasible point keeps from the
    /// field lines and the defense areas.
    pub edge_margin: f32,
    pub edge_margin_per_m: f32,
    /// `[pass] robust_directions`: see [`super::judge_all`].
    pub robust_directions: bool,
    pub goalie_in_defense_area: bool,
    pub features: FeatureContext,
}

/// The margin `[pass] margin` (s) as whole steps of `dt`, rounded up (a hair of tolerance keeps
/// 0.1 s at 1/60 s from becoming 7 steps).
pub fn margin_steps(margin: f32, dt: f32) -> u32 {
    ((margin / dt) - 1e-3).ceil().max(0.0) as u32
}

impl Frame {
    /// The frame for `leader` kicking in `world`. Robots beyond `[pass] max_robots` are dropped,
    /// farthest from the kick point first. `None` when the leader is not on the field or there
    /// is neither a ball nor a leader to kick it.
    pub fn new(config: &Config, world: &World, leader: u32, goalie: Option<u32>) -> Option<Self> {
        let lead = world.our_robot(leader)?;
        let origin = match world.ball {
            Some(b) => b.pos,
            None => {
                let h = Vec2::new(lead.orientation.cos(), lead.orientation.sin());
                lead.pos + h * config.robot.kicker_offset
            }
        };
        let mut robots: Vec<SweepRobot> = Vec::new();
        let ours = world
            .ours
            .iter()
            .filter(|r| r.id != leader)
            .map(|r| SweepRobot {
                team: Team::Ours,
                id: r.id,
                pos: r.pos,
                vel: r.vel,
                vmax: config.robot.vel_max,
                amax: config.robot.acc_max,
            });
        let theirs = world.theirs.iter().map(|r| SweepRobot {
            team: Team::Theirs,
            id: r.id,
            pos: r.pos,
            vel: r.vel,
            vmax: config.opponent.vel_max,
            amax: config.opponent.acc_max,
        });
        robots.extend(
            ours.chain(theirs)
                .filter(|r| r.pos.iter().chain(r.vel.iter()).all(|x| x.is_finite())),
        );
        let max = config.pass.max_robots as usize;
        if robots.len() > max {
            robots.sort_by(|a, b| {
                (a.pos - origin)
                    .norm_squared()
                    .total_cmp(&(b.pos - origin).norm_squared())
            });
            robots.truncate(max);
        }
        robots.sort_by_key(|r| (r.team != Team::Ours, r.id));
        let n_ours = robots.iter().filter(|r| r.team == Team::Ours).count();
        let field = world.field;
        let ball = config.ball_params();
        Some(Self {
            origin,
            robots,
            n_ours,
            leader,
            goalie,
            field,
            bounds: FieldBounds {
                half_length: field.half_length,
                half_width: field.half_width,
            },
            chip_launch: ball.chip.launch(),
            ball,
            dt: config.pass.dt,
            robot_height: config.robot.height,
            margin_steps: margin_steps(config.pass.margin, config.pass.dt),
            edge_margin: config.pass.edge_margin,
            edge_margin_per_m: config.pass.edge_margin_per_m,
            robust_directions: config.pass.robust_directions,
            goalie_in_defense_area: config.pass.goalie_receives_in_defense_area,
            features: FeatureContext {
                field,
                opponents: world.theirs.iter().map(|r| r.pos).collect(),
                block_radius: config.robot.radius + BALL_RADIUS,
                speed_scale: config.kick.flat_max_speed,
            },
        })
    }

    /// The ball of `action` kicked from the origin.
    pub fn ball_of(&self, action: &Action) -> KickedBall {
        match action.mode {
            KickMode::Flat => KickedBall::Flat(StraightBall::along(
                &self.ball,
                self.origin,
                action.dir,
                action.speed,
                self.ball.k_switch * action.speed,
            )),
            KickMode::Chip => KickedBall::Chip(ChipBall::kicked_with(
                &self.ball,
                self.origin,
                action.dir,
                action.speed,
                self.chip_launch,
            )),
        }
    }

    /// P_0..P_n of `action` (physics sampling: stops at rest or before leaving the field).
    pub fn sample(&self, action: &Action, out: &mut Vec<BallSample>) {
        match self.ball_of(action) {
            KickedBall::Flat(b) => sample_straight(&b, self.dt, &self.bounds, out),
            KickedBall::Chip(b) => sample_chip(&b, self.dt, &self.bounds, self.robot_height, out),
        }
    }
}

/// A kicked ball of either mode.
#[derive(Clone, Copy, Debug)]
pub enum KickedBall {
    Flat(StraightBall),
    Chip(ChipBall),
}

impl KickedBall {
    pub fn vel(&self, t: f32) -> Vec2 {
        match self {
            KickedBall::Flat(b) => b.vel(t),
            KickedBall::Chip(b) => b.vel(t),
        }
    }
}

/// The first interceptor of one team for one action.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Hit {
    /// Robot id.
    pub id: u32,
    /// Step k (time k·dt).
    pub k: u32,
    /// Where it meets the ball.
    #[serde(skip)]
    pub point: Vec2,
}

/// Per action: the first interceptor of each team (earliest step, then lowest id).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Outcome {
    pub ours: Option<Hit>,
    pub theirs: Option<Hit>,
}

/// Keeps the earlier of two hits (earliest k, then lowest id).
pub fn earlier(a: Option<Hit>, b: Option<Hit>) -> Option<Hit> {
    match (a, b) {
        (Some(x), Some(y)) => Some(if (y.k, y.id) < (x.k, x.id) { y } else { x }),
        (x, None) => x,
        (None, y) => y,
    }
}

/// A feasible ⟨action, receiver⟩ pair with its features.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Cacop {
    /// Index into the action grid.
    pub action_index: usize,
    pub action: Action,
    pub receiver: u32,
    pub k: u32,
    /// k·dt (s).
    pub time: f32,
    pub point: [f32; 2],
    /// The fastest opponent's step, if any opponent gets the ball.
    pub opponent_k: Option<u32>,
    pub features: Features,
}

impl Frame {
    /// Our first interceptor, when every opponent needs at least the margin more steps.
    pub fn ours_first(&self, o: &Outcome) -> Option<Hit> {
        let ours = o.ours?;
        let beaten = o
            .theirs
            .is_some_and(|t| (t.k as u64) < ours.k as u64 + self.margin_steps as u64);
        (!beaten).then_some(ours)
    }

    /// The CACOP of `action` when its outcome is feasible: our first interceptor, ahead of every
    /// opponent by the margin, inside the field and outside both defense areas (ours allowed to
    /// the goalkeeper when `[pass] goalie_receives_in_defense_area`).
    pub fn judge(&self, index: usize, action: &Action, o: &Outcome) -> Option<Cacop> {
        let ours = self.ours_first(o)?;
        let p = ours.point;
        let m = self.edge_margin + self.edge_margin_per_m * (p - self.origin).norm();
        if !self.field.contains(p, -m) || self.field.in_their_defense_area(p, m) {
            return None;
        }
        let goalie_ok = self.goalie_in_defense_area && self.goalie == Some(ours.id);
        if !goalie_ok && self.field.in_our_defense_area(p, m) {
            return None;
        }
        let time = ours.k as f32 * self.dt;
        let ball = self.ball_of(action);
        let v = ball.vel(time);
        let features = self.features.compute(&FeatureInput {
            origin: self.origin,
            point: p,
            ball_dir: action.dir,
            ball_speed: v.norm(),
            receive_time: time,
            opponent_time: o.theirs.map(|t| t.k as f32 * self.dt),
            chip: action.mode == KickMode::Chip,
        });
        Some(Cacop {
            action_index: index,
            action: *action,
            receiver: ours.id,
            k: ours.k,
            time,
            point: [p.x, p.y],
            opponent_k: o.theirs.map(|t| t.k),
            features,
        })
    }
}

/// A stable 64-bit FNV-1a hash over every action's first interceptor per team (id and k; none
/// hashes as u32::MAX), as 16 hex digits.
pub fn digest(outcomes: &[Outcome]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: u32| {
        for b in x.to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for o in outcomes {
        for hit in [o.ours, o.theirs] {
            match hit {
                Some(x) => {
                    eat(x.id);
                    eat(x.k);
                }
                None => {
                    eat(u32::MAX);
                    eat(u32::MAX);
                }
            }
        }
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn margin_in_steps() {
        assert_eq!(margin_steps(0.1, 1.0 / 60.0), 6);
        assert_eq!(margin_steps(0.0, 1.0 / 60.0), 0);
        assert_eq!(margin_steps(0.11, 1.0 / 60.0), 7);
    }

    #[test]
    fn ties_go_to_the_lower_id() {
        let h = |id, k| {
            Some(Hit {
                id,
                k,
                point: Vec2::zeros(),
            })
        };
        assert_eq!(earlier(h(5, 3), h(2, 3)).unwrap().id, 2);
        assert_eq!(earlier(h(5, 2), h(2, 3)).unwrap().id, 5);
        assert_eq!(earlier(None, h(2, 3)).unwrap().id, 2);
    }
}
