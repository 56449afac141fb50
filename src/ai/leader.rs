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
        candidates
            .map(|r| {
                let t = if ball.vel.norm() > 0.3 {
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
                let bonus = if Some(r.id) == current { 0.3 } else { 0.0 };
                (*r, t - bonus)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(r, _)| r)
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
        let set_piece = matches!(
            ctx.situation,
            Situation::Kickoff { .. } | Situation::FreeKick { .. } | Situation::Penalty { .. }
        );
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
        let decision = if matches!(ctx.situation, Situation::Penalty { .. }) {
            attack::shoot_decision(world, ball.pos, leader.id, &self.config).unwrap_or(
                Decision::Shoot {
                    point: world.field.their_goal(),
                    speed: self.config.kick.flat_max_speed,
                },
            )
        } else {
            self.decide(world, leader, ball, skill)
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
        let cmd = skills::kick_ball_with_run_up(
            skill,
            leader,
            ball,
            dir,
            kick,
            !set_piece,
            &obs_no_ball,
            &skill.limits,
            run_up,
        );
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

    /// A still ball just off our defense area, to be kicked away from it: the usual run-up
    /// spot lies in the area's obstacle, where the planner never lets the leader stand (in
    /// grSim ours circled such balls until their attacker took one and scored). Then, and only
    /// then, the leader plans with the area slimmed ([`rules::slim_our_area`]) and lines up
    /// with a shorter run-up or a turned kick ([`skills::line_up`]); a turned kick is a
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
        if !rules::our_area_obstacle(f).contains(usual_spot, clearance) {
            return (dir, kick, skills::RUN_UP, obstacles);
        }
        // (Their area lies metres away from a ball this close to ours.)
        let slim = rules::slim_area_obstacle(f);
        let blocked = |p: Vec2| slim.contains(p, clearance);
        let clear_speed = skills::clearance_speed(&self.config);
        let usable =
            |d: Vec2| attack::chip_rests_in_field(world, &self.config, ball.pos, d, clear_speed);
        let Some((turned, run_up)) = skills::line_up(skill, ball.pos, unit, blocked, usable) else {
            return (dir, kick, skills::RUN_UP, obstacles);
        };
        rules::slim_our_area(&mut obstacles, f);
        tracing::debug!(
            "line up t={:.2} robot {} ball ({:.2},{:.2}) by our area: run-up {run_up:.2}, turned {:.0} deg",
            world.time,
            leader.id,
            ball.pos.x,
            ball.pos.y,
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
    ) -> Decision {
        // An opponent at the ball: no time to walk round it to a pass or a shot; play it away
        // first time, from the side the leader comes from (in grSim a lone attacker kept the
        // ball in our half for minutes while ours circled it).
        if ball.pos.x < 0.0 && attack::contested(world, ball) {
            self.pass = None;
            self.held = None;
            return attack::clearance(world, leader, ball, &self.config);
        }
        // Keep an unkicked plan for a while, so the receiver can get there.
        // (Unless a robot has walked into its way since: then choose again.)
        if let Some(p) = self.pass
            && !p.kicked
            && p.kicker == leader.id
            && world.time - p.since < 1.5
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
        let d = attack::decide(world, leader, ball, &self.config, self.planner.as_mut());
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
