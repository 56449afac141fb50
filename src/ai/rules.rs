//! What the rules ask of every robot of ours, situation by situation: the obstacles each
//! one plans around, the rule guard over the finished commands, the way out of the STOP
//! circle, stepping aside for a ball rolling in a stoppage, and targets moved to where the
//! situation allows them.

use super::{
    Context, DEFENSE_CLEARANCE, GUARD_BALL_DISTANCE, GUARD_OWN_AREA_MARGIN,
    GUARD_THEIR_AREA_MARGIN, LEADER_AREA_CLEARANCE, NO_TOUCH_BALL_CLEARANCE,
    SET_PIECE_BALL_CLEARANCE, STOP_DISTANCE, STOP_SPEED, Situation, Team, guard, motion, skills,
};
use crate::command::RobotCommand;
use crate::geometry::{Field, Vec2};
use crate::physics::StraightBall;
use crate::world::{Ball, World};
use motion::Obstacle;
use skills::SkillContext;

impl Team {
    /// The obstacles robot `id` must avoid in this situation.
    pub(super) fn obstacles(
        &self,
        world: &World,
        id: u32,
        ctx: &Context,
        is_goalie: bool,
    ) -> Vec<Obstacle> {
        let f = &world.field;
        let mut obs: Vec<Obstacle> = world
            .ours
            .iter()
            .filter(|r| r.id != id)
            .chain(world.theirs.iter())
            .map(|r| Obstacle::Circle {
                center: r.pos + r.vel * 0.1,
                radius: 0.18,
            })
            .collect();
        obs.push(area_obstacle(f, false, DEFENSE_CLEARANCE));
        if !is_goalie {
            obs.push(our_area_obstacle(f));
        }
        if let Some(ball) = world.ball {
            match ctx.situation {
                Situation::Stop if self.designated.is_some() => {
                    let target = self.designated.unwrap_or(ball.pos);
                    obs.push(Obstacle::Capsule {
                        a: ball.pos,
                        b: target,
                        radius: STOP_DISTANCE - 0.09,
                    });
                }
                Situation::Stop
                | Situation::KickoffPrepare { ours: false }
                | Situation::Kickoff { ours: false }
                | Situation::FreeKick { ours: false }
                | Situation::PenaltyPrepare { .. }
                | Situation::Penalty { .. } => {
                    obs.push(Obstacle::Circle {
                        center: ball.pos,
                        radius: STOP_DISTANCE - 0.09,
                    });
                    // A ball still rolling (STOP right after a kick): out of its way too.
                    if ball.vel.norm() > 0.5 {
                        obs.push(Obstacle::Capsule {
                            a: ball.pos,
                            b: ball.pos + ball.vel * 1.5,
                            radius: STOP_DISTANCE - 0.09,
                        });
                    }
                }
                Situation::Placement {
                    ours: false,
                    target,
                } => {
                    obs.push(Obstacle::Capsule {
                        a: ball.pos,
                        b: target,
                        radius: STOP_DISTANCE - 0.09,
                    });
                }
                // The kicker of our last set piece may not touch the ball again before
                // another robot has.
                Situation::Running if self.no_touch == Some(id) => {
                    obs.push(Obstacle::Circle {
                        center: ball.pos,
                        radius: NO_TOUCH_BALL_CLEARANCE,
                    });
                }
                // Our set piece: only the kicker goes to the ball (a teammate's touch would
                // make it the kicker, and its next touch a double touch).
                Situation::KickoffPrepare { ours: true }
                | Situation::Kickoff { ours: true }
                | Situation::FreeKick { ours: true }
                | Situation::Placement { ours: true, .. }
                    if !self.roles.iter().any(|r| r.0 == id && r.1 == "leader") =>
                {
                    obs.push(Obstacle::Circle {
                        center: ball.pos,
                        radius: SET_PIECE_BALL_CLEARANCE,
                    });
                }
                _ => {}
            }
        }
        obs
    }

    /// The rule guard over every command (see `guard`): the ball's circle in STOP and in their
    /// set pieces (and the way to the designated position), the defense areas always, the ball
    /// for everyone but the kicker in our set pieces.
    pub(super) fn guard(
        &self,
        world: &World,
        ctx: &Context,
        goalie: Option<u32>,
        skill: &SkillContext,
        out: &mut [RobotCommand],
    ) {
        let f = &world.field;
        let leader = self.roles.iter().find(|r| r.1 == "leader").map(|r| r.0);
        let placing = matches!(ctx.situation, Situation::Placement { ours: true, .. });
        let ball = world.ball;
        let ball_zone = |radius: f32| {
            ball.map(|b| guard::Zone::Circle {
                center: b.pos,
                radius,
                vel: b.vel,
            })
        };
        let keep = GUARD_BALL_DISTANCE;
        let mut common: Vec<guard::Zone> = Vec::new();
        let mut non_leader: Vec<guard::Zone> = Vec::new();
        match ctx.situation {
            Situation::Stop
            | Situation::FreeKick { ours: false }
            | Situation::KickoffPrepare { ours: false }
            | Situation::Kickoff { ours: false } => {
                common.extend(ball_zone(keep));
                // Where the ball will be put (the planner keeps clear of the whole way there;
                // the guard only of the spot, so that a robot may still cross that way).
                if ctx.situation == Situation::Stop
                    && let Some(t) = self.designated
                {
                    common.push(guard::Zone::Circle {
                        center: t,
                        radius: keep,
                        vel: Vec2::zeros(),
                    });
                }
            }
            Situation::Placement {
                ours: false,
                target,
            } => {
                if let Some(b) = ball {
                    common.push(guard::Zone::Capsule {
                        a: b.pos,
                        b: target,
                        radius: keep,
                    });
                }
            }
            Situation::KickoffPrepare { ours: true }
            | Situation::Kickoff { ours: true }
            | Situation::FreeKick { ours: true }
            | Situation::Placement { ours: true, .. } => {
                non_leader.extend(ball_zone(SET_PIECE_BALL_CLEARANCE - 0.1));
            }
            _ => {}
        }
        let banned = ball
            .filter(|_| ctx.situation == Situation::Running)
            .and(self.no_touch)
            .zip(ball_zone(NO_TOUCH_BALL_CLEARANCE - 0.1));
        let ours_area = guard::defense_zone(f, true, GUARD_OWN_AREA_MARGIN);
        let their_area = guard::defense_zone(f, false, GUARD_THEIR_AREA_MARGIN);
        let delay = skill.period.max(skill.config.robot.reaction_time);
        guard::apply(out, &world.ours, delay, skill.limits.vel_max, |id| {
            let is_leader = Some(id) == leader;
            let mut z = common.clone();
            if !is_leader {
                z.extend(non_leader.iter().copied());
            }
            // The set-piece kicker under the double-touch ban keeps off the ball.
            if let Some((kicker, zone)) = banned
                && kicker == id
            {
                z.push(zone);
            }
            if !(placing && is_leader) {
                if Some(id) != goalie {
                    z.push(ours_area);
                }
                z.push(their_area);
            }
            z
        });
    }
}

/// The keeper's spot when it must keep the STOP distance: `target` if that is far enough from
/// the ball, else the nearest point of the circle round the ball that lies in the field (a ball
/// that rolled into the goal or along the goal line would otherwise pin the keeper beside it).
pub(super) fn keeper_clear_of_ball(f: &Field, target: Vec2, ball: Vec2) -> Vec2 {
    let keep = STOP_DISTANCE + 0.1;
    if (target - ball).norm() >= keep {
        return target;
    }
    let d = target - ball;
    let base = if d.norm() > 1e-3 { d.y.atan2(d.x) } else { 0.0 };
    nearest_on_circle(ball, keep, base, |p| f.contains(p, -0.12))
        .unwrap_or(ball + Vec2::new(keep, 0.0))
}

/// The point of the circle (`center`, `radius`) nearest the direction `base` (an angle) where
/// `ok` holds: tried in steps of 0.17 rad to either side, up to half a turn.
fn nearest_on_circle(
    center: Vec2,
    radius: f32,
    base: f32,
    ok: impl Fn(Vec2) -> bool,
) -> Option<Vec2> {
    (0..=18)
        .flat_map(|i| [i as f32, -(i as f32)])
        .map(|i| {
            let a = base + i * 0.17;
            center + Vec2::new(a.cos(), a.sin()) * radius
        })
        .find(|p| ok(*p))
}

/// Robots closer than this (m, centre to ball) in STOP get out of the circle by [`escape_ball_circle`].
const ESCAPE_DISTANCE: f32 = 0.6;

/// In STOP (and before the opponents' free kick) a robot inside the STOP circle that is not
/// already leaving it drives straight out, the open way: to the nearest exit point on a circle
/// beyond [`ESCAPE_DISTANCE`] that it reaches on a straight line without leaving the run-off
/// area, crossing a goal's walls, entering a defense area (ours: field robots) or brushing the
/// ball. The planner, whose goal lies outside the circle, stalls inside it when the ball pins
/// the robot against the walls (a run-off corner, the keeper in its goal); choosing by the way
/// out, not by the first step, keeps a robot in a corner from heading deeper into it.
pub(super) fn escape_ball_circle(
    world: &World,
    ball: Vec2,
    goalie: Option<u32>,
    skill: &SkillContext,
    out: &mut [RobotCommand],
) {
    let f = &world.field;
    let radius = skill.config.robot.radius;
    let speed = skill.limits.vel_max.min(STOP_SPEED);
    let (xmax, ymax) = (
        f.half_length + f.boundary_width - radius - 0.02,
        f.half_width + f.boundary_width - radius - 0.02,
    );
    let in_goal_walls = |p: Vec2| {
        p.x.abs() > f.half_length
            && p.y.abs() > f.goal_width / 2.0 - radius - 0.01
            && p.y.abs() < f.goal_width / 2.0 + radius + 0.03
    };
    // Closest a way out may pass the ball (centres): clear of a touch.
    let brush = radius + skills::BALL_RADIUS + 0.03;
    for c in out.iter_mut() {
        let Some(r) = world.our_robot(c.id) else {
            continue;
        };
        let away = r.pos - ball;
        let dist = away.norm();
        if !(1e-4..ESCAPE_DISTANCE).contains(&dist) || c.vel.dot(&(away / dist)) > 0.3 {
            continue;
        }
        let keeper = Some(r.id) == goalie;
        let open = |p: Vec2| {
            p.x.abs() <= xmax
                && p.y.abs() <= ymax
                && !in_goal_walls(p)
                && (keeper || !f.in_our_defense_area(p, GUARD_OWN_AREA_MARGIN))
                && !f.in_their_defense_area(p, GUARD_THEIR_AREA_MARGIN)
        };
        let way_open = |exit: Vec2| {
            (1..=8).all(|i| {
                let p = r.pos + (exit - r.pos) * (i as f32 / 8.0);
                open(p) && (p - ball).norm() >= brush.min(dist)
            })
        };
        let exit = (0..32)
            .map(|i| {
                let a = i as f32 * std::f32::consts::TAU / 32.0;
                ball + Vec2::new(a.cos(), a.sin()) * (ESCAPE_DISTANCE + 0.05)
            })
            .filter(|e| way_open(*e))
            .min_by(|a, b| (a - r.pos).norm().total_cmp(&(b - r.pos).norm()));
        if let Some(e) = exit {
            c.vel = (e - r.pos).normalize() * speed;
        }
    }
}

/// A ball rolling during a stoppage must pass every robot at the STOP distance too: a robot
/// near the rest of its path (or heading to a spot near it) steps aside, square to the path,
/// on its own side of it.
pub(super) fn dodge_rolling_ball(
    target: Vec2,
    pos: Vec2,
    ball: &Ball,
    skill: &SkillContext,
) -> Vec2 {
    let speed = ball.vel.norm();
    if speed < 0.3 {
        return target;
    }
    let dir = ball.vel / speed;
    let roll = StraightBall::tracked(&skill.ball_params, ball.pos, ball.vel, ball.sliding);
    let end = ball.pos + dir * roll.stop_distance();
    let keep = STOP_DISTANCE + 0.15;
    let near = |p: Vec2| motion::dist_point_segment(p, ball.pos, end) < keep;
    if !near(pos) && !near(target) {
        return target;
    }
    let normal = Vec2::new(-dir.y, dir.x);
    let side = if (pos - ball.pos).dot(&normal) >= 0.0 {
        1.0
    } else {
        -1.0
    };
    let along = (target - ball.pos).dot(&dir);
    let across = (target - ball.pos).dot(&normal) * side;
    ball.pos + dir * along + normal * side * across.max(keep + 0.1)
}

/// Moves a position target so it obeys the situation's placement rules.
pub(super) fn clamp_to_situation(mut t: Vec2, f: &Field, ctx: &Context, ball: Vec2) -> Vec2 {
    match ctx.situation {
        Situation::KickoffPrepare { .. } | Situation::Kickoff { .. } => {
            // Own half, outside the centre circle.
            t.x = t.x.min(-0.15);
            if t.norm() < f.center_circle_radius + 0.25 {
                t = t.normalize() * (f.center_circle_radius + 0.25);
                t.x = t.x.min(-0.15);
            }
        }
        Situation::Stop | Situation::FreeKick { ours: false } => {
            let d = t - ball;
            let keep = STOP_DISTANCE + 0.15;
            if d.norm() < keep {
                let dir = if d.norm() > 1e-3 {
                    d.normalize()
                } else {
                    (f.our_goal() - ball).normalize()
                };
                // On the circle around the ball, the nearest spot that is outside both defense
                // areas (near our area the straight push would land inside it, and the area
                // then pushes the robot back into the circle).
                let clear = |p: Vec2| {
                    !f.in_our_defense_area(p, DEFENSE_CLEARANCE + 0.05)
                        && !f.in_their_defense_area(p, DEFENSE_CLEARANCE + 0.05)
                        && f.contains(p, 0.0)
                };
                let base = dir.y.atan2(dir.x);
                t = nearest_on_circle(ball, keep, base, clear).unwrap_or(ball + dir * keep);
            }
        }
        _ => {}
    }
    t
}

/// Our defense area's obstacle as every field robot has it ([`Team::obstacles`]).
pub(super) fn our_area_obstacle(f: &Field) -> Obstacle {
    area_obstacle(f, true, DEFENSE_CLEARANCE)
}

/// Our defense area's obstacle shrunk to [`LEADER_AREA_CLEARANCE`] in `obstacles`, for a
/// leader that must line up between the ball and the area: with the usual clearance (and the
/// planner's on top, 0.33 m in all) it cannot stand behind a ball that lies less than ~0.55 m
/// off the area. The rule guard still keeps the whole robot out of the area.
pub(super) fn slim_our_area(obstacles: &mut [Obstacle], f: &Field) {
    let usual = our_area_obstacle(f);
    for o in obstacles.iter_mut().filter(|o| **o == usual) {
        *o = slim_area_obstacle(f);
    }
}

/// Our defense area's obstacle as [`slim_our_area`] leaves it.
pub(super) fn slim_area_obstacle(f: &Field) -> Obstacle {
    area_obstacle(f, true, LEADER_AREA_CLEARANCE)
}

/// A defense area as an obstacle for the path planner, grown by `clearance` (the robot's
/// centre keeps that far off it, plus the planner's own clearance for goals).
fn area_obstacle(f: &Field, ours: bool, clearance: f32) -> Obstacle {
    let (near, far) = if ours {
        (
            -f.half_length + f.defense_depth + clearance,
            -f.half_length - 1.0,
        )
    } else {
        (
            f.half_length - f.defense_depth - clearance,
            f.half_length + 1.0,
        )
    };
    Obstacle::Rect {
        min: Vec2::new(near.min(far), -f.defense_width / 2.0 - clearance),
        max: Vec2::new(near.max(far), f.defense_width / 2.0 + clearance),
    }
}
