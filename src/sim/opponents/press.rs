//! `press`: pressure on the ball, man marking, a wall, hard shots from range.
//!
//! In open play, per tick (normalized frame, own goal at −x):
//! - the keeper (id 0) plays as our keeper does (`ai::skills::goalie`: on the line between ball
//!   and goal, on a shot's path, clearing a slow ball out of its area);
//! - the field robot that reaches the ball first plays it: a hard flat shot (6 m/s) at the open
//!   part of the goal when within [`SHOT_RANGE`], a long chip forward when an opponent is close,
//!   else a flat pass to the most advanced teammate ahead of the ball;
//! - the second fastest closes down the ball from the side of its own goal;
//! - three form a wall where the line from their goal to the ball meets their defense area;
//! - the rest mark the opponents nearest their goal, man to man, on the ball side of each.

use super::{keeper, obstacles, off_ball, skill_context, take_nearest, wait_at_area_edge};
use crate::ai::motion::Obstacle;
use crate::ai::skills::{self, SkillContext};
use crate::command::{Commands, Kick, RobotCommand};
use crate::config::{Config, KickMode, TeamColor};
use crate::geometry::Vec2;
use crate::proto::Referee;
use crate::sim::baseline::{BaselineAi, Mode, out_of_defense_areas};
use crate::sim::team::TeamAi;
use crate::world::{Ball, Robot, World};

/// Shots from up to this far from the opponent goal (m).
pub const SHOT_RANGE: f32 = 6.0;
/// Flat shot speed (m/s).
const SHOT_SPEED: f32 = 6.0;
/// An opponent this close to the ball (m) is pressure: clear long.
const PRESSURE: f32 = 0.7;
/// Wall robots: how far outside the defense area, and their spacing along it (m).
const WALL_GAP: f32 = 0.2;
const WALL_SPACING: f32 = 0.22;
/// A marker stands this far from its man, towards the ball (m).
const MARK_DISTANCE: f32 = 0.35;

pub struct PressAi {
    config: Config,
    /// Referee compliance outside open play.
    rules: BaselineAi,
}

impl PressAi {
    pub fn new(color: TeamColor, config: &Config) -> Self {
        Self {
            config: config.clone(),
            rules: BaselineAi::new(color, config),
        }
    }
}

impl TeamAi for PressAi {
    fn name(&self) -> &str {
        "press"
    }

    fn tick(&mut self, world: &World, referee: &Referee) -> Commands {
        if self.rules.mode(world, referee) != Mode::Play {
            return self.rules.tick(world, referee);
        }
        let Some(ball) = world.ball else {
            return Commands::stop_all(world.ours.iter().map(|r| r.id));
        };
        let field = world.field;
        let ctx = skill_context(&self.config, &field);
        let limits = ctx.limits;
        let mut out = Vec::with_capacity(world.ours.len());
        out.extend(keeper(&ctx, world, &ball));
        // Field robots by the time they need to reach the ball.
        let mut field_robots: Vec<(&Robot, f32)> = world
            .ours
            .iter()
            .filter(|r| r.id != 0)
            .map(|r| {
                let t =
                    crate::physics::time_2d(r.pos, r.vel, ball.pos, limits.vel_max, limits.acc_max);
                (r, t)
            })
            .collect();
        field_robots.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.id.cmp(&b.0.id)));
        let mut rest: Vec<&Robot> = field_robots.iter().map(|(r, _)| *r).collect();
        if !rest.is_empty() {
            let chaser = rest.remove(0);
            let obs = obstacles(world, chaser.id, &field, &ctx, false);
            out.push(
                wait_at_area_edge(&ctx, chaser, ball.pos, &obs)
                    .unwrap_or_else(|| play_ball(&ctx, world, chaser, &ball, &obs)),
            );
        }
        if !rest.is_empty() {
            // Close down from the side of our own goal, off the ball.
            let second = rest.remove(0);
            let goal = field.our_goal();
            let cover = ball.pos + (goal - ball.pos).normalize() * 0.55;
            let spot = out_of_defense_areas(&field, cover);
            out.push(off_ball(&ctx, world, second, spot, ball.pos));
        }
        // The wall: the three nearest their spots.
        let wall_spots: Vec<Vec2> = [-1.0f32, 0.0, 1.0]
            .iter()
            .map(|k| skills::defender_spot(&field, ball.pos, WALL_GAP, k * WALL_SPACING))
            .collect();
        for spot in wall_spots {
            let Some(r) = take_nearest(&mut rest, spot) else {
                break;
            };
            out.push(off_ball(&ctx, world, r, spot, ball.pos));
        }
        // Markers: the opponents nearest our goal, except the one on the ball.
        let holder = world
            .theirs
            .iter()
            .min_by(|a, b| {
                (a.pos - ball.pos)
                    .norm()
                    .total_cmp(&(b.pos - ball.pos).norm())
            })
            .map(|r| r.id);
        let mut men: Vec<&Robot> = world
            .theirs
            .iter()
            .filter(|r| Some(r.id) != holder && !field.in_their_defense_area(r.pos, 0.3))
            .collect();
        men.sort_by(|a, b| a.pos.x.total_cmp(&b.pos.x).then(a.id.cmp(&b.id)));
        for man in men {
            let Some(r) = take_nearest(&mut rest, man.pos) else {
                break;
            };
            let towards_ball = (ball.pos - man.pos)
                .try_normalize(1e-6)
                .unwrap_or(Vec2::new(1.0, 0.0));
            let spot = out_of_defense_areas(&field, man.pos + towards_ball * MARK_DISTANCE);
            out.push(off_ball(&ctx, world, r, spot, ball.pos));
        }
        // More robots than men: hold the midfield.
        for (k, r) in rest.into_iter().enumerate() {
            let spot = Vec2::new(-1.0, (k as f32 - 1.0) * 1.5);
            out.push(off_ball(&ctx, world, r, spot, ball.pos));
        }
        Commands { robots: out }
    }
}

/// The ball holder: shoot from range, clear long under pressure, else pass forward.
fn play_ball(
    ctx: &SkillContext,
    world: &World,
    r: &Robot,
    ball: &Ball,
    obs: &[Obstacle],
) -> RobotCommand {
    let field = world.field;
    let goal = field.their_goal();
    let from = ball.pos;
    let pressed = world
        .theirs
        .iter()
        .any(|o| (o.pos - from).norm() < PRESSURE);
    let (dir, kick) = if (goal - from).norm() <= SHOT_RANGE {
        let aim = skills::best_shot(world, from, Some(r.id)).map_or(goal, |(p, _)| p);
        (
            aim - from,
            Kick {
                mode: KickMode::Flat,
                speed: SHOT_SPEED,
            },
        )
    } else if pressed {
        let side = if from.y >= 0.0 { 1.0 } else { -1.0 };
        let aim = Vec2::new(field.half_length - 2.0, side * field.half_width * 0.5);
        (
            aim - from,
            Kick {
                mode: KickMode::Chip,
                speed: ctx.config.kick.chip_max_speed,
            },
        )
    } else {
        match world
            .ours
            .iter()
            .filter(|m| m.id != r.id && m.id != 0 && m.pos.x > from.x + 0.5)
            .max_by(|a, b| a.pos.x.total_cmp(&b.pos.x).then(b.id.cmp(&a.id)))
        {
            Some(m) => {
                let d = (m.pos - from).norm();
                (
                    m.pos - from,
                    Kick {
                        mode: KickMode::Flat,
                        speed: (1.0 + 0.6 * d).clamp(2.5, 5.0),
                    },
                )
            }
            None => (
                goal - from,
                Kick {
                    mode: KickMode::Chip,
                    speed: ctx.config.kick.chip_max_speed,
                },
            ),
        }
    };
    skills::kick_ball(ctx, r, ball, dir, Some(kick), true, obs, &ctx.limits)
}
