//! The field players: who leads, who receives the planned pass, and the spots everyone else
//! takes (defenders, markers, supporters, kickoff and penalty lines), assigned by the role
//! assigner on travel time.

use super::roles::Slot;
use super::rules::{clamp_to_situation, dodge_rolling_ball};
use super::{
    Context, DEFENDER_OFFSET, DEFENSE_CLEARANCE, GUARD_OWN_AREA_MARGIN, MARKER_MIN_GAP,
    STOP_DISTANCE, Situation, Team, guard, skills, support,
};

/// Supporters' points keep this far (m) outside both defense areas (as the shape's spots do).
const SUPPORT_AREA_MARGIN: f32 = 0.4;
use crate::command::RobotCommand;
use crate::geometry::{Field, Vec2};
use crate::world::{Robot, World};
use skills::{SkillContext, angle_of};

impl Team {
    pub(super) fn field_players(
        &mut self,
        world: &World,
        robots: &[&Robot],
        ctx: &Context,
        skill: &SkillContext,
        keeper_kicks: bool,
    ) -> Vec<RobotCommand> {
        if robots.is_empty() {
            return Vec::new();
        }
        let f = world.field;
        let ball = world.ball;
        let ball_pos = ball.map_or(Vec2::zeros(), |b| b.pos);
        // Who plays the ball in this situation (if anyone may).
        let active = match ctx.situation {
            Situation::Running
            | Situation::Kickoff { ours: true }
            | Situation::KickoffPrepare { ours: true }
            | Situation::FreeKick { ours: true }
            | Situation::PenaltyPrepare { ours: true }
            | Situation::Penalty { ours: true }
            | Situation::Placement { ours: true, .. } => ball.is_some() && !keeper_kicks,
            _ => false,
        };
        let mut commands = Vec::with_capacity(robots.len());
        let mut rest: Vec<&Robot> = robots.to_vec();
        if active && let Some(ball) = ball {
            let leader = self.pick_leader(world, &rest, ctx, skill, &ball);
            if let Some(leader) = leader {
                rest.retain(|r| r.id != leader.id);
                let receiver = self
                    .pass
                    .filter(|p| p.kicker == leader.id || p.kicked)
                    .map(|p| p.receiver);
                self.roles.push((leader.id, "leader".into(), ball.pos));
                commands.push(self.lead(world, leader, ctx, skill, &ball, false));
                // The planned receiver waits at the pass point.
                if let Some(rid) = receiver
                    && let Some(r) = rest.iter().find(|r| r.id == rid).copied()
                    && let Some(plan) = self.pass
                {
                    rest.retain(|x| x.id != rid);
                    let obs = self.obstacles(world, r.id, ctx, false);
                    let cmd = if plan.kicked && ball.vel.norm() > 0.3 {
                        skills::one_touch_shot(skill, world, r, &ball, &obs, &skill.limits)
                            .unwrap_or_else(|| {
                                skills::receive(skill, r, &ball, &obs, &skill.limits)
                            })
                    } else {
                        let face = angle_of(ball.pos - plan.point);
                        let goal = plan.point - plan.dir * skill.touch_distance();
                        skills::go_to(
                            skill,
                            r,
                            goal,
                            face + std::f32::consts::PI * 0.0,
                            &obs,
                            &skill.limits,
                        )
                    };
                    commands.push(cmd);
                    self.roles.push((r.id, "receiver".into(), plan.point));
                }
            }
        }
        // Everyone else takes a position: defenders, markers, supporters.
        let mut slots = self.position_slots(world, ctx, rest.len(), ball_pos);
        self.open_support_spots(world, ctx, &mut slots, ball_pos);
        let robot_list: Vec<(u32, Vec2)> = rest.iter().map(|r| (r.id, r.pos)).collect();
        let limits = skill.limits;
        let assigned = self.assigner.assign(&robot_list, &slots, |j, t| {
            crate::physics::time_2d(rest[j].pos, rest[j].vel, t, limits.vel_max, limits.acc_max)
        });
        for (name, id) in assigned {
            let Some(r) = rest.iter().find(|r| r.id == id) else {
                continue;
            };
            let target = slots
                .iter()
                .find(|s| s.name == name)
                .map_or(r.pos, |s| s.target);
            let obs = self.obstacles(world, r.id, ctx, false);
            let mut target = clamp_to_situation(target, &f, ctx, ball_pos);
            if matches!(
                ctx.situation,
                Situation::Stop | Situation::FreeKick { ours: false }
            ) && let Some(b) = ball
            {
                target = dodge_rolling_ball(target, r.pos, &b, skill);
            }
            self.roles.push((r.id, name.clone(), target));
            let face = if name.starts_with("wall") {
                skills::deflecting_face(r.pos, ball_pos)
            } else {
                angle_of(ball_pos - r.pos)
            };
            commands.push(skills::go_to(skill, r, target, face, &obs, &skill.limits));
        }
        // Robots without a slot stand still (more robots than slots cannot happen; be safe).
        for r in &rest {
            if !commands.iter().any(|c| c.id == r.id) {
                commands.push(RobotCommand::stop(r.id));
            }
        }
        commands
    }

    /// Moves the supporters' spots to where they offer an open pass (`support::open_spots`),
    /// while we play the ball (`pass.supporters_seek_open`).
    fn open_support_spots(&mut self, world: &World, ctx: &Context, slots: &mut [Slot], ball: Vec2) {
        let ours_to_play = matches!(
            ctx.situation,
            Situation::Running | Situation::FreeKick { ours: true }
        );
        if !self.config.pass.supporters_seek_open || !ours_to_play {
            self.support_last.clear();
            return;
        }
        let f = world.field;
        let spots: Vec<(String, Vec2)> = slots
            .iter()
            .filter(|s| s.name.starts_with("support"))
            .map(|s| (s.name.clone(), s.target))
            .collect();
        let limits = support::OpponentLimits {
            acc: self.config.opponent.acc_max,
            vel: self.config.opponent.vel_max,
        };
        let keep = |p: Vec2| {
            !f.in_our_defense_area(p, SUPPORT_AREA_MARGIN)
                && !f.in_their_defense_area(p, SUPPORT_AREA_MARGIN)
        };
        let open = support::open_spots(world, ball, &spots, limits, &mut self.support_last, keep);
        for ((name, _), p) in spots.iter().zip(open) {
            if let Some(s) = slots.iter_mut().find(|s| &s.name == name) {
                s.target = p;
            }
        }
    }

    /// Positions for the robots that do not play the ball, best first.
    fn position_slots(&self, world: &World, ctx: &Context, n: usize, ball: Vec2) -> Vec<Slot> {
        let f = &world.field;
        let mut slots = Vec::new();
        let mut push = |name: String, target: Vec2| slots.push(Slot { name, target });
        match ctx.situation {
            Situation::KickoffPrepare { .. } | Situation::Kickoff { .. } => {
                let spots = [
                    (-0.9, 0.0),
                    (-1.2, 1.5),
                    (-1.2, -1.5),
                    (-2.5, 0.6),
                    (-2.5, -0.6),
                    (-0.3, 2.5),
                    (-0.3, -2.5),
                    (-3.5, 1.5),
                    (-3.5, -1.5),
                    (-2.0, 3.0),
                ];
                for (i, (x, y)) in spots.iter().enumerate() {
                    push(format!("kickoff{i}"), Vec2::new(*x, *y));
                }
            }
            Situation::PenaltyPrepare { ours } | Situation::Penalty { ours } => {
                // Everyone else 1 m behind the penalty mark line (towards the kicker's own half).
                let (line_x, sign) = if ours {
                    (f.their_penalty_mark().x - 1.0 - 0.3, -1.0)
                } else {
                    (f.our_penalty_mark().x + 1.0 + 0.3, 1.0)
                };
                for i in 0..n.max(1) {
                    let row = (i / 5) as f32;
                    let col = (i % 5) as f32 - 2.0;
                    push(
                        format!("penalty{i}"),
                        Vec2::new(line_x + sign * 0.4 * row, col * 0.6),
                    );
                }
            }
            _ => {
                let danger = ball.x < 1.0;
                push(
                    "defender0".into(),
                    skills::defender_spot(f, ball, 0.25, -DEFENDER_OFFSET),
                );
                push(
                    "defender1".into(),
                    skills::defender_spot(f, ball, 0.25, DEFENDER_OFFSET),
                );
                if danger {
                    // Mark, between them and the ball, the opponents their sweep says are the
                    // likeliest receivers, then those nearest our goal.
                    let mut threats: Vec<&Robot> = world
                        .theirs
                        .iter()
                        .filter(|t| (t.pos - ball).norm() > 0.6 && t.pos.x < 2.0)
                        .collect();
                    let rank = |t: &Robot| {
                        self.threat_ids
                            .iter()
                            .position(|&id| id == t.id)
                            .unwrap_or(usize::MAX)
                    };
                    threats.sort_by(|a, b| {
                        rank(a).cmp(&rank(b)).then(
                            (a.pos - f.our_goal())
                                .norm()
                                .total_cmp(&(b.pos - f.our_goal()).norm()),
                        )
                    });
                    // Not on the edge of our defense area: a marker there ends up pushing its
                    // man (or being pushed) into it. A man whose spot that clamp brings within
                    // touching distance stands at the area itself: the keeper and the
                    // defenders cover him, the marker takes the next.
                    let zone = guard::defense_zone(f, true, GUARD_OWN_AREA_MARGIN + 0.2);
                    let spots = threats.iter().filter_map(|t| {
                        let mut spot = t.pos + (ball - t.pos).normalize() * 0.35;
                        let (dist, n) = zone.distance(spot);
                        if dist < 0.0 {
                            spot -= n * dist;
                        }
                        ((spot - t.pos).norm() >= MARKER_MIN_GAP).then_some(spot)
                    });
                    for (i, spot) in spots.take(2).enumerate() {
                        push(format!("marker{i}"), spot);
                    }
                }
                // Their free kick in our half: a wall on the line from the ball to our goal.
                if ctx.situation == (Situation::FreeKick { ours: false }) {
                    if let Some(spot) = wall_spot(f, ball) {
                        push("wall0".into(), spot);
                    }
                }
                // Supporters: spread over the opponent half, ahead of the ball.
                let base_x = (ball.x + 1.5).clamp(-1.0, f.half_length - f.defense_depth - 0.6);
                let spots = [
                    (base_x + 0.8, 1.8),
                    (base_x + 0.8, -1.8),
                    (base_x - 0.8, 2.8),
                    (base_x - 0.8, -2.8),
                    (base_x + 1.5, 0.2),
                    (base_x - 1.8, 0.9),
                    (base_x - 1.8, -0.9),
                    (base_x - 3.0, 0.0),
                    (base_x - 3.0, 2.5),
                    (base_x - 3.0, -2.5),
                ];
                for (i, &(x, y)) in spots.iter().enumerate() {
                    let (x, y): (f32, f32) = (x, y);
                    let p = Vec2::new(
                        x.clamp(
                            -f.half_length + f.defense_depth + 0.4,
                            f.half_length - f.defense_depth - 0.4,
                        ),
                        y.clamp(-f.half_width + 0.3, f.half_width - 0.3),
                    );
                    push(format!("support{i}"), p);
                }
            }
        }
        slots.truncate(n);
        slots
    }
}

/// A free-kick wall's centre stands this far (m) from the ball: the STOP distance the guard
/// keeps and a little more, so that the wall need not move when the kick is taken.
const WALL_DISTANCE: f32 = STOP_DISTANCE + 0.2;

/// The spot of a one-robot wall against a free kick from `ball` in our half: on the line from
/// the ball to our goal's centre, [`WALL_DISTANCE`] from the ball; none where it would stand in
/// our defense area (the defenders and the keeper cover that) or off the field. Both goals in a
/// grSim match against `press` came from their direct free kicks by our corner, with nobody
/// between the ball and the goal. A second robot beside it sent more balls out (7.2 a match
/// against 5.0 on seeds 101..300 against `press`) and won fewer (docs/history.md).
fn wall_spot(f: &Field, ball: Vec2) -> Option<Vec2> {
    let to_goal = f.our_goal() - ball;
    if ball.x >= 0.0 || to_goal.norm() < 1e-3 {
        return None;
    }
    let spot = ball + to_goal.normalize() * WALL_DISTANCE;
    (!f.in_our_defense_area(spot, DEFENSE_CLEARANCE) && f.contains(spot, -0.1)).then_some(spot)
}
