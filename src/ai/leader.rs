//! The leader, the robot that plays the ball: who it is, and what it does with the ball in
//! each situation (set-piece kicks, placement, passes, shots, clearances).

use super::attack::{self, Decision};
use super::motion::Obstacle;
use super::{Context, PassPlan, Situation, Team, rules, skills};
use crate::command::{Kick, RobotCommand};
use crate::config::KickMode;
use crate::geometry::Vec2;
use crate::world::{Ball, Robot, World};
use skills::SkillContext;

/// A leader this close to a contested ball (m, centre to centre) that must turn its kick by
/// more than [`GRAB_TURN`] away from the side it comes from takes the ball on the dribbler and
/// pivots ([`grab_first`]).
const GRAB_WITHIN: f32 = 0.5;
/// See [`GRAB_WITHIN`] (rad).
const GRAB_TURN: f32 = 0.7;
/// Never within this (m) of our defense area: in grSim a leader pivoting with the ball 0.12 m
/// off the area's corner lost it (grSim's dribbler did not carry it round) and their attacker
/// scored from it.
const GRAB_OFF_OUR_AREA: f32 = 0.6;

/// How many 10° steps either way [`Team::escape_body_at_ball`] looks for a free direction.
const ESCAPE_STEPS: usize = 18;
/// ... and never further than this (rad) from straight up the field.
const ESCAPE_MAX_OFF_FORWARD: f32 = 110.0 * std::f32::consts::PI / 180.0;
/// The softer chip (m/s) an escape takes where the clearance's would go out (it rests ~2.2 m
/// away, the clearance's ~4 m).
const ESCAPE_SOFT_SPEED: f32 = 3.0;
/// How much (m) wider than their bodies [`Team::escape_body_at_ball`] takes robots when it
/// starts an escape (for the kick's error).
const ESCAPE_MARGIN: f32 = 0.015;
/// A kept escape is dropped only when a body, taken this much (m) slimmer than it is, is in its
/// way: the ball and the presser shift by centimetres while the leader turns.
const ESCAPE_KEEP_MARGIN: f32 = -0.02;
/// How long (s) taking the ball on the dribbler goes on at most once begun.
const TAKE_KEPT: f64 = 1.0;
/// How long (s) an escape is kept at most while its way stays free.
const ESCAPE_KEPT: f64 = 1.0;
/// An escape's ball never comes to rest within this (m) of our defense area.
const ESCAPE_KEEPS_OFF_OUR_AREA: f32 = 1.0;

/// How long (s) an unkicked pass plan is kept.
const PLAN_KEPT: f64 = 1.5;
/// ... in a set piece with the kicker lined up for it ([`lined_up`]); short of the 3 s after
/// which [`Team::pick_leader`] drops an unkicked plan.
const SET_PIECE_PLAN_KEPT: f64 = 2.8;

/// Whether `leader` is close to the ball and facing about along `dir`: a kick that way is a
/// moment away.
fn lined_up(leader: &Robot, ball: &Ball, dir: Vec2) -> bool {
    let off = skills::wrap(skills::angle_of(dir) - leader.orientation).abs();
    (leader.pos - ball.pos).norm() < 0.4 && off < 0.35
}

/// Time (s) `robot` needs to line up behind a still `ball` for a kick along `dir`: to the run-up
/// spot, plus [`WALK_ROUND`] when it stands on the ball's far side and must go round it.
fn set_piece_reach(skill: &SkillContext, robot: &Robot, ball: &Ball, dir: Vec2) -> f32 {
    let dir = skills::unit(dir);
    let spot = skills::run_up_spot(skill, ball.pos, dir, skills::RUN_UP);
    let t = crate::physics::time_2d(
        robot.pos,
        robot.vel,
        spot,
        skill.limits.vel_max,
        skill.limits.acc_max,
    );
    let rel = robot.pos - ball.pos;
    let far_side = rel.dot(&dir) > -skill.touch_distance() && rel.norm() < 1.0;
    t + if far_side { WALK_ROUND } else { 0.0 }
}

/// See [`Team::pick_leader`]: our set-piece kicker is kept once this close to the ball (m) ...
const KICKER_AT_BALL: f32 = 0.5;
/// ... else unless another robot lines up this much sooner (s).
const KICKER_KEPT: f32 = 1.0;

/// What going round the ball to its near side costs (s) on top of the way to the run-up spot:
/// slow, at the ball's clearance (a corner's kicker took 2 s for it).
const WALK_ROUND: f32 = 1.0;

/// Whether `situation` is a set piece: a kickoff, free kick or penalty (the kick not yet taken).
fn is_set_piece(situation: Situation) -> bool {
    matches!(
        situation,
        Situation::Kickoff { .. } | Situation::FreeKick { .. } | Situation::Penalty { .. }
    )
}

/// Whether the leader should take the ball on its dribbler from the side it comes from, and
/// turn with it, rather than walk round it to kick along `dir`: with an opponent at the ball
/// ([`attack::contested`]), close to it, for a turn over [`GRAB_TURN`], not by our area
/// ([`GRAB_OFF_OUR_AREA`]). Walking round the ball
/// next to a robot is what the planner's robot clearance forbids (a leader stood still by a
/// presser), and slow; a pivot with the ball takes a third of a second.
fn grab_first(world: &World, skill: &SkillContext, leader: &Robot, ball: &Ball, dir: Vec2) -> bool {
    let to_ball = ball.pos - leader.pos;
    dir.norm() > 1e-6
        && to_ball.norm() < GRAB_WITHIN
        && to_ball.norm() > 1e-6
        && !skills::ball_at_kicker(skill, leader, ball)
        && attack::contested(world, ball)
        && !world.field.in_our_defense_area(ball.pos, GRAB_OFF_OUR_AREA)
        && to_ball.normalize().dot(&dir.normalize()) < GRAB_TURN.cos()
}

impl Team {
    /// The robot that plays the ball: the pass receiver once the ball is on its way, else the
    /// one that reaches the ball first (never the set-piece kicker under the double-touch ban).
    pub(super) fn pick_leader<'a>(
        &mut self,
        world: &World,
        robots: &[&'a Robot],
        ctx: &Context,
        skill: &SkillContext,
        ball: &Ball,
    ) -> Option<&'a Robot> {
        if let Some(plan) = self.pass {
            let expired = world.time - plan.since > if plan.kicked { 4.0 } else { 3.0 };
            if expired {
                self.pass = None;
            } else if plan.kicked {
                // The ball is travelling: the receiver becomes the leader once it is close.
                if let Some(r) = robots.iter().find(|r| r.id == plan.receiver)
                    && ((r.pos - ball.pos).norm() < 0.5 || ball.vel.norm() < 0.3)
                {
                    self.pass = None;
                    return Some(*r);
                }
            }
        }
        // Balls inside a defense area are the keeper's (ours) or out of reach (theirs); so are
        // those just off ours that the keeper plays (`skills::keeper_plays_off_its_area`).
        let f = &world.field;
        let placing = matches!(ctx.situation, Situation::Placement { .. });
        let keeper = world.our_robot(ctx.goalie);
        let opponents: Vec<Vec2> = world.theirs.iter().map(|r| r.pos).collect();
        if !placing
            && (f.in_our_defense_area(ball.pos, 0.0)
                || skills::keeper_plays_off_its_area(skill, keeper, ball, &opponents)
                || f.in_their_defense_area(ball.pos, 0.05))
        {
            return None;
        }
        let candidates = robots.iter().filter(|r| Some(r.id) != self.no_touch);
        let current = self.pass.filter(|p| !p.kicked).map(|p| p.kicker);
        // Our set piece: who gets behind the ball soonest for the kick (the planned one, else
        // one at their goal), not who reaches the ball: in a corner the robot that reached the
        // ball first stood on its far side and took 2 s to walk round it, while the one that
        // had nearly lined up was sent away.
        let our_set_piece = matches!(
            ctx.situation,
            Situation::Kickoff { ours: true } | Situation::FreeKick { ours: true }
        );
        let kick_dir = self
            .pass
            .filter(|p| !p.kicked)
            .map(|p| p.dir)
            .unwrap_or_else(|| world.field.their_goal() - ball.pos);
        if !our_set_piece {
            self.set_piece_kicker = None;
        }
        let kicker = self.set_piece_kicker;
        // The chosen set-piece kicker stays once it is at the ball, else unless another robot
        // lines up [`KICKER_KEPT`] sooner: its receivers walk towards the ball and would take
        // the kick over one after the other (a corner went from robot to robot for 7 s).
        if our_set_piece
            && let Some(k) = kicker.and_then(|id| robots.iter().find(|r| r.id == id))
            && Some(k.id) != self.no_touch
            && (k.pos - ball.pos).norm() < KICKER_AT_BALL
        {
            return Some(*k);
        }
        let chosen = candidates
            .map(|r| {
                let t = if our_set_piece && ball.vel.norm() <= 0.3 {
                    set_piece_reach(skill, r, ball, kick_dir)
                } else if ball.vel.norm() > 0.3 {
                    skills::interception(skill, r, ball).map_or(1e3, |(_, t)| t)
                } else {
                    crate::physics::time_2d(
                        r.pos,
                        r.vel,
                        ball.pos,
                        skill.limits.vel_max,
                        skill.limits.acc_max,
                    )
                };
                let bonus = if our_set_piece && Some(r.id) == kicker {
                    KICKER_KEPT
                } else if Some(r.id) == current {
                    0.3
                } else {
                    0.0
                };
                (*r, t - bonus)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(r, _)| r);
        if our_set_piece {
            self.set_piece_kicker = chosen.map(|r| r.id);
        }
        chosen
    }

    /// The leader's command: set-piece kicks, placement, passes and shots.
    pub(super) fn lead(
        &mut self,
        world: &World,
        leader: &Robot,
        ctx: &Context,
        skill: &SkillContext,
        ball: &Ball,
        is_goalie: bool,
    ) -> RobotCommand {
        let obs = self.obstacles(world, leader.id, ctx, is_goalie);
        let obs_no_ball: Vec<Obstacle> = obs
            .iter()
            .filter(|o| !matches!(o, Obstacle::Circle { center, .. } if (*center - ball.pos).norm() < 1e-3))
            .copied()
            .collect();
        match ctx.situation {
            Situation::Placement { target, .. } => {
                // The placer may cross defense areas (they are only fouls in play).
                let robots_only: Vec<Obstacle> = obs_no_ball
                    .iter()
                    .filter(|o| matches!(o, Obstacle::Circle { .. }))
                    .copied()
                    .collect();
                return self.place_ball(leader, ball, target, skill, &robots_only);
            }
            Situation::KickoffPrepare { .. } | Situation::PenaltyPrepare { .. } => {
                // Wait behind the ball, facing the opponent goal, without touching it.
                let spot = ball.pos - Vec2::new(0.25, 0.0);
                let mut no_ball = obs_no_ball.clone();
                no_ball.push(Obstacle::Circle {
                    center: ball.pos,
                    radius: 0.12,
                });
                return skills::go_to(skill, leader, spot, 0.0, &no_ball, &skill.limits);
            }
            _ => {}
        }
        // A moving ball (not our own kick leaving): go and meet it first.
        let just_kicked = self.pass.is_some_and(|p| p.kicked && p.kicker == leader.id);
        // (A ball on the leader's own dribbler moves with it: that one it keeps.)
        if ball.vel.norm() > 0.6 && !just_kicked && !skills::ball_at_kicker(skill, leader, ball) {
            return skills::receive(skill, leader, ball, &obs_no_ball, &skill.limits);
        }
        let set_piece = is_set_piece(ctx.situation);
        // The first contact in a set piece counts as the kick even when it is only a push:
        // from then on this robot may not touch the ball before another robot has.
        // The ball left its set-piece spot: whoever of ours stood at the spot took the kick
        // (even a push counts) and may not touch it again before another robot has.
        if set_piece
            && self.no_touch.is_none()
            && let Some(spot) = self.set_piece_ball
            && (spot - ball.pos).norm() > 0.02
            && (leader.pos - spot).norm() < skill.touch_distance() + 0.1
        {
            self.no_touch = Some(leader.id);
        }
        // The plan being replaced: while the next one is searched for, a set-piece kicker
        // keeps facing its way rather than turn to the shot's aim and back.
        let previous_dir = self
            .pass
            .filter(|p| !p.kicked && p.kicker == leader.id)
            .map(|p| p.dir);
        let decision = if matches!(ctx.situation, Situation::Penalty { .. }) {
            attack::shoot_decision(world, ball.pos, leader.id, &self.config).unwrap_or(
                Decision::Shoot {
                    point: world.field.their_goal(),
                    speed: self.config.kick.flat_max_speed,
                },
            )
        } else {
            self.decide(world, leader, ball, skill, ctx.situation)
        };
        self.shown.decision = Some((leader.id, ball.pos, decision));
        let (dir, kick): (Vec2, Option<Kick>) = match decision {
            Decision::Shoot { point, speed } => (
                point - ball.pos,
                Some(Kick {
                    mode: KickMode::Flat,
                    speed,
                }),
            ),
            Decision::Pass {
                receiver,
                point,
                kick,
            } => {
                let dir = kick.dir;
                let plan = self.pass.get_or_insert(PassPlan {
                    kicker: leader.id,
                    receiver,
                    point,
                    dir,
                    kick: kick.kick,
                    since: world.time,
                    kicked: false,
                });
                plan.point = point;
                plan.dir = dir;
                plan.kick = kick.kick;
                plan.receiver = receiver;
                (dir, Some(kick.kick))
            }
            Decision::Clear { dir, speed } => (
                dir,
                Some(Kick {
                    mode: KickMode::Chip,
                    speed,
                }),
            ),
            Decision::Hold { dir } if set_piece => (previous_dir.unwrap_or(dir), None),
            Decision::Hold { dir } => (dir, None),
        };
        let (dir, kick, run_up, obs_no_ball) = self.line_up_by_our_area(
            world,
            leader,
            skill,
            ball,
            dir,
            kick,
            obs_no_ball,
            is_goalie,
        );
        let (dir, kick) = if set_piece {
            (dir, kick)
        } else {
            self.escape_body_at_ball(world, leader, ball, dir, kick)
        };
        // Once begun, taking the ball goes on until it is on the dribbler (or a second passes):
        // in grSim a leader switching between taking the ball and walking round it as the
        // escape's direction moved stood 2 s beside a presser without a kick.
        let taking = self.taking.is_some_and(|(id, since)| {
            id == leader.id
                && world.time - since < TAKE_KEPT
                && (ball.pos - leader.pos).norm() < GRAB_WITHIN
                && !skills::ball_at_kicker(skill, leader, ball)
        });
        let grab =
            !set_piece && kick.is_some() && (taking || grab_first(world, skill, leader, ball, dir));
        if !grab {
            self.taking = None;
        } else if !taking {
            self.taking = Some((leader.id, world.time));
        }
        let hold = matches!(decision, Decision::Hold { .. });
        let cmd = if set_piece && hold {
            // Any touch of a set piece's ball is its kick: wait without one.
            skills::wait_to_kick(
                skill,
                leader,
                ball,
                dir,
                &obs_no_ball,
                &skill.limits,
                run_up,
            )
        } else if grab {
            // Take the ball on the dribbler from the side the leader comes from; once it is
            // there, the turn is a pivot (`kick_ball`'s dribble branch).
            skills::take_on_dribbler(skill, leader, ball, &obs_no_ball, &skill.limits)
        } else {
            skills::kick_ball_with_run_up(
                skill,
                leader,
                ball,
                dir,
                kick,
                !set_piece,
                &obs_no_ball,
                &skill.limits,
                run_up,
            )
        };
        if let Some(k) = cmd.kick {
            tracing::debug!(
                "kick t={:.2} robot {} at ({:.2},{:.2}) facing {:.1} deg, wanted {:.1} deg: {k:?} ({decision:?})",
                world.time,
                leader.id,
                leader.pos.x,
                leader.pos.y,
                leader.orientation.to_degrees(),
                dir.y.atan2(dir.x).to_degrees()
            );
            // Not yet `kicked`, nor the set-piece kick taken: a kicker fires only if the ball
            // touches it as the command arrives, so the kick counts once the ball is seen to
            // go (`observe_kick`, and the set-piece spot check above).
        }
        cmd
    }

    /// A kick that would run into a body standing at the ball ([`attack::kick_hits_body`],
    /// e.g. a presser against the ball's far side): the leader turns it instead, to the free
    /// direction nearest the way it faces once at the ball, the wanted one before (10° steps,
    /// within 110° of straight up the field, never at our goal), as a clearance chip (or a softer one, [`ESCAPE_SOFT_SPEED`]) that comes to
    /// rest in the field and off our area; the pass planned along the old line is
    /// dropped, and the escape kept (`escape`, up to [`ESCAPE_KEPT`]) while the leader turns.
    /// Otherwise, and when no direction is free, everything is passed through.
    fn escape_body_at_ball(
        &mut self,
        world: &World,
        leader: &Robot,
        ball: &Ball,
        dir: Vec2,
        kick: Option<Kick>,
    ) -> (Vec2, Option<Kick>) {
        let Some(k) = kick.filter(|_| dir.norm() > 1e-6) else {
            return (dir, kick);
        };
        let unit = dir.normalize();
        let config = &self.config;
        let chip = |speed| Kick {
            mode: KickMode::Chip,
            speed,
        };
        // An escape under way is kept while its way stays free (a clearance "from the side the
        // leader comes from" turns as the leader pivots, and a new escape from it would swing
        // back and forth).
        if let Some((id, d, speed, since)) = self.escape
            && id == leader.id
            && world.time - since < ESCAPE_KEPT
            && !attack::kick_hits_body(
                world,
                config,
                ball.pos,
                d,
                KickMode::Chip,
                speed,
                id,
                ESCAPE_KEEP_MARGIN,
            )
        {
            return (d, Some(chip(speed)));
        }
        self.escape = None;
        let margin = ESCAPE_MARGIN;
        if !attack::kick_hits_body(
            world, config, ball.pos, unit, k.mode, k.speed, leader.id, margin,
        ) {
            return (dir, kick);
        }
        let f = &world.field;
        let at_our_goal = |d: Vec2| {
            d.x < 0.0 && {
                let y = ball.pos.y + d.y * (-f.half_length - ball.pos.x) / d.x;
                y.abs() < f.goal_width / 2.0 + 0.5
            }
        };
        // Where a clearance may come to rest: in the field, and not before our goal.
        let rests_well = |d: Vec2, speed: f32| {
            let rest = crate::physics::ChipBall::kicked(&config.ball_params(), ball.pos, d, speed)
                .stop_pos();
            attack::chip_rests_in_field(world, config, ball.pos, d, speed)
                && !f.in_our_defense_area(rest, ESCAPE_KEEPS_OFF_OUR_AREA)
        };
        let speeds = [skills::clearance_speed(config), ESCAPE_SOFT_SPEED];
        // Turned from the way the leader faces once it is at the ball (the pivot is what takes
        // the time), from the wanted way before.
        let heading = Vec2::new(leader.orientation.cos(), leader.orientation.sin());
        let from_dir = if (ball.pos - leader.pos).norm() < GRAB_WITHIN {
            heading
        } else {
            unit
        };
        let free = std::iter::once(0.0)
            .chain((1..=ESCAPE_STEPS).flat_map(|k| [k as f32, -(k as f32)]))
            .map(|k| nalgebra::Rotation2::new((k * 10.0f32).to_radians()) * from_dir)
            .filter(|d| d.x >= ESCAPE_MAX_OFF_FORWARD.cos() && !at_our_goal(*d))
            .flat_map(|d| speeds.map(|s| (d, s)))
            .find(|&(d, speed)| {
                !attack::kick_hits_body(
                    world,
                    config,
                    ball.pos,
                    d,
                    KickMode::Chip,
                    speed,
                    leader.id,
                    margin,
                ) && rests_well(d, speed)
            });
        let Some((turned, speed)) = free else {
            return (dir, kick);
        };
        tracing::debug!(
            "escape t={:.2} robot {} ball ({:.2},{:.2}): a body in the kick's way, turned {:.0} deg",
            world.time,
            leader.id,
            ball.pos.x,
            ball.pos.y,
            turned.dot(&unit).clamp(-1.0, 1.0).acos().to_degrees(),
        );
        self.pass = None;
        self.held = None;
        self.escape = Some((leader.id, turned, speed, world.time));
        (turned, Some(chip(speed)))
    }

    /// A still ball whose usual run-up spot lies where the leader may not stand: in our
    /// defense area's obstacle (a ball just off the area, kicked away from it; the planner
    /// never lets the leader stand there, and in grSim ours circled such balls until their
    /// attacker took one and scored), or beyond the usable run-off by a touch or goal line
    /// (`motion::clamp_to_field`: a corner kick played back along the goal line; the leader
    /// went to and fro round the ball for 5 s, seed 385 against `press`). Then, and only then,
    /// the leader lines up with a shorter run-up or a turned kick ([`skills::line_up`]), by
    /// our area planning with it slimmed ([`rules::slim_our_area`]); a turned kick is a
    /// clearance (the pass planned along the old line is dropped). Otherwise everything is
    /// passed through, with the usual run-up.
    #[allow(clippy::too_many_arguments)]
    fn line_up_by_our_area(
        &mut self,
        world: &World,
        leader: &Robot,
        skill: &SkillContext,
        ball: &Ball,
        dir: Vec2,
        kick: Option<Kick>,
        mut obstacles: Vec<Obstacle>,
        is_goalie: bool,
    ) -> (Vec2, Option<Kick>, f32, Vec<Obstacle>) {
        if is_goalie || dir.norm() < 1e-6 || skills::ball_at_kicker(skill, leader, ball) {
            return (dir, kick, skills::RUN_UP, obstacles);
        }
        let unit = dir.normalize();
        let f = &world.field;
        let clearance = skill.limits.clearance;
        let usual_spot = skills::run_up_spot(skill, ball.pos, unit, skills::RUN_UP);
        let beyond_run_off = |p: Vec2| (super::motion::clamp_to_field(p, f) - p).norm() > 1e-4;
        let by_our_area = rules::our_area_obstacle(f).contains(usual_spot, clearance);
        if !by_our_area && !beyond_run_off(usual_spot) {
            return (dir, kick, skills::RUN_UP, obstacles);
        }
        // (Their area lies metres away from a ball this close to ours.)
        let slim = rules::slim_area_obstacle(f);
        let blocked = |p: Vec2| by_our_area && slim.contains(p, clearance) || beyond_run_off(p);
        let clear_speed = skills::clearance_speed(&self.config);
        let usable =
            |d: Vec2| attack::chip_rests_in_field(world, &self.config, ball.pos, d, clear_speed);
        let Some((turned, run_up)) = skills::line_up(skill, ball.pos, unit, blocked, usable) else {
            return (dir, kick, skills::RUN_UP, obstacles);
        };
        if by_our_area {
            rules::slim_our_area(&mut obstacles, f);
        }
        tracing::debug!(
            "line up t={:.2} robot {} ball ({:.2},{:.2}) by {}: run-up {run_up:.2}, turned {:.0} deg",
            world.time,
            leader.id,
            ball.pos.x,
            ball.pos.y,
            if by_our_area { "our area" } else { "a line" },
            turned.dot(&unit).clamp(-1.0, 1.0).acos().to_degrees()
        );
        let kick = if turned.dot(&unit) < 0.999 {
            self.pass = None;
            self.held = None;
            Some(Kick {
                mode: KickMode::Chip,
                speed: clear_speed,
            })
        } else {
            kick
        };
        (turned, kick, run_up, obstacles)
    }

    pub(super) fn decide(
        &mut self,
        world: &World,
        leader: &Robot,
        ball: &Ball,
        skill: &SkillContext,
        situation: Situation,
    ) -> Decision {
        let set_piece = is_set_piece(situation);
        // An opponent at the ball: no time to walk round it to a pass or a shot; play it away
        // first time, from the side the leader comes from (in grSim a lone attacker kept the
        // ball in our half for minutes while ours circled it).
        if ball.pos.x < 0.0 && attack::contested(world, ball) {
            self.pass = None;
            self.held = None;
            return attack::clearance(world, leader, ball, &self.config);
        }
        // Keep an unkicked plan for a while, so the receiver can get there; in a set piece
        // longer once the kicker is lined up for it (opponents keep their distance, and each
        // new direction sends the kicker round the ball again: a free kick took 4.7 s as its
        // pass turned 40° and back every 1.5 s).
        // (Unless a robot has walked into its way since: then choose again.)
        if let Some(p) = self.pass
            && !p.kicked
            && p.kicker == leader.id
            && world.time - p.since
                < if set_piece && lined_up(leader, ball, p.dir) {
                    SET_PIECE_PLAN_KEPT
                } else {
                    PLAN_KEPT
                }
            && !(self.config.pass.body_check
                && attack::lane_blocked(
                    world,
                    ball.pos,
                    p.point,
                    p.kick.mode,
                    p.kick.speed,
                    leader.id,
                    p.receiver,
                ))
        {
            return Decision::Pass {
                receiver: p.receiver,
                point: p.point,
                kick: attack::PassKick {
                    dir: p.dir,
                    kick: p.kick,
                },
            };
        }
        self.pass = None;
        let _ = skill;
        if let Some((id, d, since)) = self.held
            && id == leader.id
            && world.time - since < 0.8
        {
            // A held shot follows the goal's open stretch as the defenders move (with the goal
            // shut for now, it keeps its aim).
            let Decision::Shoot { speed, .. } = d else {
                return d;
            };
            return match skills::best_shot(world, ball.pos, Some(leader.id)) {
                Some((point, _)) => Decision::Shoot { point, speed },
                None => d,
            };
        }
        let kickoff = matches!(situation, Situation::Kickoff { .. });
        let d = attack::decide(
            world,
            leader,
            ball,
            &self.config,
            self.planner.as_mut(),
            kickoff,
        );
        if matches!(d, Decision::Shoot { .. } | Decision::Clear { .. }) {
            self.held = Some((leader.id, d, world.time));
        }
        tracing::debug!(
            "decide t={:.2} leader {} ball ({:.2},{:.2}): {d:?}",
            world.time,
            leader.id,
            ball.pos.x,
            ball.pos.y
        );
        d
    }
}
