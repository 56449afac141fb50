//! Sparring teams for the embedded simulator (`--blue/--yellow NAME`), stronger than the
//! baseline, each built on the same skills as our team (`ai::skills`, `ai::motion`). Outside of
//! open play (HALT, STOP, kickoffs, the other side's set pieces) they obey the referee like the
//! baseline does; the game controller counts their fouls too. Deterministic per seed.
//!
//! - `press` ([`press`]): chases the ball holder with two robots, marks the likeliest receivers
//!   man to man, a wall of three in front of its defense area, the keeper on the line; shoots
//!   hard from up to 6 m and clears long under pressure. The style that beat us in grSim.
//! - `zone` ([`zone`]): a compact block of two rows between ball and goal that pulls onto the
//!   passing lanes near it, engages only a ball that comes into its zone, and counters with
//!   long passes (flat when the lane is open, chipped over it otherwise) to a forward outlet.
//! - `idle` ([`idle`]): sends nothing; its robots stand where they are.
//!
//! The helpers below are what the sparring teams share: their skill context and move limits,
//! their keeper, their obstacles, moving off the ball, and waiting at a defense area's edge.

pub mod idle;
pub mod press;
pub mod zone;

use crate::ai::motion::{MoveLimits, Obstacle};
use crate::ai::skills::{self, SkillContext, angle_of};
use crate::command::RobotCommand;
use crate::config::Config;
use crate::geometry::{Field, Vec2};
use crate::sim::baseline::out_of_defense_areas;
use crate::world::{Ball, Robot, World};

/// The skill context of a sparring team: the configured robot and ball, on `field`.
pub(crate) fn skill_context<'a>(config: &'a Config, field: &'a Field) -> SkillContext<'a> {
    let limits = move_limits(config);
    SkillContext {
        config,
        field,
        ball_params: config.ball_params(),
        limits,
        period: limits.period,
    }
}

/// The keeper (id 0) in open play: as our keeper plays (`skills::goalie`), staying nearer its
/// line (`skills::LINE_KEEPER`: no going out for rebounds).
pub(crate) fn keeper(ctx: &SkillContext, world: &World, ball: &Ball) -> Option<RobotCommand> {
    let k = world.ours.iter().find(|r| r.id == 0)?;
    let opponents: Vec<Vec2> = world.theirs.iter().map(|r| r.pos).collect();
    Some(skills::goalie(
        ctx,
        k,
        Some(ball),
        &opponents,
        &[],
        &ctx.limits,
        skills::LINE_KEEPER,
    ))
}

/// The move limits of a sparring team: the configured robot's, at the radio rate.
pub(crate) fn move_limits(config: &Config) -> MoveLimits {
    MoveLimits {
        vel_max: config.robot.vel_max,
        acc_max: config.robot.acc_max,
        clearance: config.robot.radius + 0.03,
        period: 1.0 / config.radio.rate_hz as f32,
    }
}

/// A robot off the ball: to `spot`, facing the ball, round the other robots and out of the
/// defense areas.
pub(crate) fn off_ball(
    ctx: &SkillContext,
    world: &World,
    r: &Robot,
    spot: Vec2,
    ball: Vec2,
) -> RobotCommand {
    let obs = obstacles(world, r.id, &world.field, ctx, true);
    skills::go_to(ctx, r, spot, angle_of(ball - r.pos), &obs, &ctx.limits)
}

/// The ball player's move while the ball lies in (or within 0.1 m of) a defense area: not in
/// after it (a foul for a field robot), but to the area's edge nearest it, facing it. `None`
/// when the ball is out of both areas.
pub(crate) fn wait_at_area_edge(
    ctx: &SkillContext,
    r: &Robot,
    ball: Vec2,
    obs: &[Obstacle],
) -> Option<RobotCommand> {
    let f = ctx.field;
    if !f.in_our_defense_area(ball, 0.1) && !f.in_their_defense_area(ball, 0.1) {
        return None;
    }
    let spot = out_of_defense_areas(f, ball);
    Some(skills::go_to(
        ctx,
        r,
        spot,
        angle_of(ball - r.pos),
        obs,
        &ctx.limits,
    ))
}

/// Takes the robot of `rest` nearest `p` out of it.
pub(crate) fn take_nearest<'a>(rest: &mut Vec<&'a Robot>, p: Vec2) -> Option<&'a Robot> {
    let (i, _) = rest
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1.pos - p).norm().total_cmp(&(b.1.pos - p).norm()))?;
    Some(rest.remove(i))
}

/// Both defense areas (rules: no field robot inside) and, for robots off the ball, the other
/// robots.
pub(crate) fn obstacles(
    world: &World,
    id: u32,
    field: &Field,
    ctx: &SkillContext,
    robots: bool,
) -> Vec<Obstacle> {
    let m = ctx.limits.clearance;
    let hl = field.half_length;
    let hw = field.defense_width / 2.0;
    let mut obs = vec![
        Obstacle::Rect {
            min: Vec2::new(-hl - 1.0, -hw - m),
            max: Vec2::new(-hl + field.defense_depth + m, hw + m),
        },
        Obstacle::Rect {
            min: Vec2::new(hl - field.defense_depth - m, -hw - m),
            max: Vec2::new(hl + 1.0, hw + m),
        },
    ];
    if robots {
        let r = 2.0 * ctx.config.robot.radius;
        obs.extend(
            world
                .ours
                .iter()
                .filter(|o| o.id != id)
                .chain(world.theirs.iter())
                .map(|o| Obstacle::Circle {
                    center: o.pos,
                    radius: r,
                }),
        );
    }
    obs
}
