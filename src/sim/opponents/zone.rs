//! `zone`: a compact block between ball and goal that blocks passing lanes, and counter-attacks
//! with long passes.
//!
//! In open play, per tick (normalized frame, own goal at −x):
//! - the keeper (id 0) plays as our keeper does (`ai::skills::goalie`);
//! - the field robot that meets the ball first plays it, but only when the ball is in its own
//!   half, near the block, or when it gets there before any opponent; else it screens, between
//!   ball and goal at [`SCREEN_DISTANCE`], without tackling. With the ball it shoots from up to
//!   [`SHOT_RANGE`], else passes long to the outlet (flat when the lane is open, chipped over it
//!   otherwise), else chips long up the field;
//! - the outlet waits high, on the far side of the ball, in the space farthest from the
//!   opponents: the target of the counter-attack;
//! - the rest form the block: two rows across the line from their goal to the ball, centred
//!   [`BLOCK_SHARE`] of the way out and never beyond their own half; each slot moves onto the
//!   passing lane from the ball to the nearest opponent in its zone. Slots are filled by travel
//!   time (Hungarian, with hysteresis), so the shape holds without robots swapping places.

use super::{keeper, obstacles, off_ball, skill_context, wait_at_area_edge};
use crate::ai::motion::dist_point_segment;
use crate::ai::roles::{RoleAssigner, Slot};
use crate::ai::skills::{self, SkillContext};
use crate::command::{Commands, Kick, RobotCommand};
use crate::config::{Config, KickMode, TeamColor};
use crate::geometry::{Field, Vec2};
use crate::physics::{ChipBall, time_2d};
use crate::proto::Referee;
use crate::sim::baseline::{BaselineAi, Mode, out_of_defense_areas};
use crate::sim::team::TeamAi;
use crate::world::{Ball, Robot, World};
use std::sync::Arc;

/// Shots from up to this far from the opponent goal (m).
pub const SHOT_RANGE: f32 = 5.0;
/// Flat shot speed (m/s).
const SHOT_SPEED: f32 = 6.0;
/// Smallest open goal angle (rad) worth a shot; below it the ball goes to the outlet.
const MIN_SHOT_OPEN: f32 = 0.06;
/// The block's centre: this share of the way from their goal to the ball.
pub const BLOCK_SHARE: f32 = 0.45;
/// Distance (m) of the two rows from the block's centre, and between robots in a row.
const ROW_GAP: f32 = 0.45;
const ROW_SPACING: f32 = 0.8;
/// With the ball on the block, one line this far outside our defense area (m), robots this far
/// apart along it.
const AREA_LINE_GAP: f32 = 0.25;
const AREA_LINE_SPACING: f32 = 0.3;
/// A slot watches the opponents this close (m) and moves onto the lane to the nearest, by at
/// most [`LANE_SHIFT`].
const LANE_ZONE: f32 = 1.5;
const LANE_SHIFT: f32 = 0.7;
/// The ball is engaged when it is this close (m) to the block's centre (or in their own half).
const ENGAGE_DISTANCE: f32 = 2.0;
/// A screen stands this far from the ball, towards the goal (m).
pub const SCREEN_DISTANCE: f32 = 0.9;
/// A pass lane is open when no opponent is this close to it (m).
const LANE_CLEAR: f32 = 0.35;
/// The outlet stands this far ahead of the ball (m), and at least at this x.
const OUTLET_AHEAD: f32 = 3.5;
const OUTLET_MIN_X: f32 = 0.5;
/// A ball this fast (m/s) and not at our kicker is received, not played where it lies.
const MOVING_BALL: f32 = 0.8;

pub struct ZoneAi {
    config: Arc<Config>,
    /// Referee compliance outside open play.
    rules: BaselineAi,
    /// Fills the outlet and block slots, keeping last frame's choice when it is nearly as good.
    roles: RoleAssigner,
    /// Where the outlet stood last frame (its spot changes only for a clearly better one).
    outlet_spot: Option<Vec2>,
}

impl ZoneAi {
    pub fn new(color: TeamColor, config: &Config) -> Self {
        Self {
            config: Arc::new(config.clone()),
            rules: BaselineAi::new(color, config),
            roles: RoleAssigner::new(0.4),
            outlet_spot: None,
        }
    }
}

impl TeamAi for ZoneAi {
    fn name(&self) -> &str {
        "zone"
    }

    fn tick(&mut self, world: &World, referee: &Referee) -> Commands {
        if self.rules.mode(world, referee) != Mode::Play {
            self.outlet_spot = None;
            return self.rules.tick(world, referee);
        }
        let Some(ball) = world.ball else {
            return Commands::stop_all(world.ours.iter().map(|r| r.id));
        };
        let field = world.field;
        // Shared, so the context does not borrow `self` (the outlet's memory changes below).
        let config = Arc::clone(&self.config);
        let ctx = skill_context(&config, &field);
        let limits = ctx.limits;
        let mut out = Vec::with_capacity(world.ours.len());
        out.extend(keeper(&ctx, world, &ball));
        // Field robots by the time they need to meet the ball.
        let mut field_robots: Vec<(&Robot, f32)> = world
            .ours
            .iter()
            .filter(|r| r.id != 0)
            .map(|r| (r, meet_time(&ctx, r, &ball)))
            .collect();
        field_robots.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.id.cmp(&b.0.id)));
        let Some(&(player, our_time)) = field_robots.first() else {
            return Commands { robots: out };
        };
        let their_time = world
            .theirs
            .iter()
            .map(|r| meet_time(&ctx, r, &ball))
            .fold(f32::INFINITY, f32::min);
        let centre = block_centre(&field, ball.pos);
        let engage = ball.pos.x < 0.0
            || (ball.pos - centre).norm() < ENGAGE_DISTANCE
            || our_time + 0.1 < their_time;
        out.push(self.ball_player(&ctx, world, player, &ball, engage));

        // The outlet and the block share the other field robots.
        let rest: Vec<&Robot> = field_robots.iter().skip(1).map(|(r, _)| *r).collect();
        let mut slots = Vec::new();
        if rest.len() >= 2 {
            let spot = self.outlet(world, &ball);
            slots.push(Slot {
                name: "outlet".into(),
                target: spot,
            });
        }
        let n_block = rest.len() - slots.len();
        for (k, target) in block_slots(world, &ball, centre, n_block)
            .into_iter()
            .enumerate()
        {
            slots.push(Slot {
                name: format!("block{k}"),
                target,
            });
        }
        let robots: Vec<(u32, Vec2)> = rest.iter().map(|r| (r.id, r.pos)).collect();
        let assigned = self.roles.assign(&robots, &slots, |j, target| {
            time_2d(
                rest[j].pos,
                rest[j].vel,
                target,
                limits.vel_max,
                limits.acc_max,
            )
        });
        for (name, id) in assigned {
            let (Some(r), Some(slot)) = (
                rest.iter().find(|r| r.id == id),
                slots.iter().find(|s| s.name == name),
            ) else {
                continue;
            };
            out.push(off_ball(&ctx, world, r, slot.target, ball.pos));
        }
        Commands { robots: out }
    }
}

impl ZoneAi {
    /// The robot that meets the ball first: plays it when the block engages, else screens.
    fn ball_player(
        &self,
        ctx: &SkillContext,
        world: &World,
        r: &Robot,
        ball: &Ball,
        engage: bool,
    ) -> RobotCommand {
        let field = world.field;
        let obs = obstacles(world, r.id, &field, ctx, false);
        if let Some(cmd) = wait_at_area_edge(ctx, r, ball.pos, &obs) {
            return cmd;
        }
        if !engage {
            let goal = field.our_goal();
            let screen = ball.pos + (goal - ball.pos).normalize() * SCREEN_DISTANCE;
            return off_ball(
                ctx,
                world,
                r,
                out_of_defense_areas(&field, screen),
                ball.pos,
            );
        }
        if ball.vel.norm() > MOVING_BALL && !skills::ball_at_kicker(ctx, r, ball) {
            let near_goal = (field.their_goal() - ball.pos).norm() < SHOT_RANGE;
            if near_goal
                && let Some(cmd) = skills::one_touch_shot(ctx, world, r, ball, &obs, &ctx.limits)
            {
                return cmd;
            }
            return skills::receive(ctx, r, ball, &obs, &ctx.limits);
        }
        let (dir, kick) = self.with_the_ball(ctx, world, r, ball);
        skills::kick_ball(ctx, r, ball, dir, Some(kick), true, &obs, &ctx.limits)
    }

    /// What the ball player does with the ball: a shot, a long pass to the outlet, or a long
    /// chip forward.
    fn with_the_ball(
        &self,
        ctx: &SkillContext,
        world: &World,
        r: &Robot,
        ball: &Ball,
    ) -> (Vec2, Kick) {
        let field = world.field;
        let from = ball.pos;
        let goal = field.their_goal();
        if (goal - from).norm() <= SHOT_RANGE
            && let Some((aim, open)) = skills::best_shot(world, from, Some(r.id))
            && open >= MIN_SHOT_OPEN
        {
            return (
                aim - from,
                Kick {
                    mode: KickMode::Flat,
                    speed: SHOT_SPEED,
                },
            );
        }
        let outlet = world
            .ours
            .iter()
            .filter(|m| m.id != r.id && m.id != 0 && m.pos.x > from.x + 1.0)
            .max_by(|a, b| a.pos.x.total_cmp(&b.pos.x).then(b.id.cmp(&a.id)));
        if let Some(m) = outlet {
            let d = (m.pos - from).norm();
            if lane_open(world, from, m.pos) {
                let speed = (1.2 + 0.55 * d).clamp(2.5, 5.5);
                return (
                    m.pos - from,
                    Kick {
                        mode: KickMode::Flat,
                        speed,
                    },
                );
            }
            // Over the lane: the first landing at about two thirds of the way.
            let speed = chip_speed_for(ctx, from, m.pos - from, 0.67 * d);
            return (
                m.pos - from,
                Kick {
                    mode: KickMode::Chip,
                    speed,
                },
            );
        }
        let side = if from.y >= 0.0 { 1.0 } else { -1.0 };
        let aim = Vec2::new(field.half_length - 2.0, side * field.half_width * 0.5);
        (
            aim - from,
            Kick {
                mode: KickMode::Chip,
                speed: ctx.config.kick.chip_max_speed,
            },
        )
    }

    /// The outlet's spot: ahead of the ball, on its far side, where the nearest opponent is
    /// farthest; last frame's spot is kept unless a candidate is clearly freer.
    fn outlet(&mut self, world: &World, ball: &Ball) -> Vec2 {
        let f = world.field;
        let x = (ball.pos.x + OUTLET_AHEAD)
            .max(OUTLET_MIN_X)
            .min(f.half_length - f.defense_depth - 0.8);
        let far_side = if ball.pos.y >= 0.0 { -1.0 } else { 1.0 };
        let freedom = |p: Vec2| {
            world
                .theirs
                .iter()
                .map(|o| (o.pos - p).norm())
                .fold(3.0f32, f32::min)
        };
        let mut best = None::<(Vec2, f32)>;
        for dx in [-0.5f32, 0.0, 0.5] {
            for share in [0.0f32, 0.25, 0.5, 0.7] {
                let p = Vec2::new(x + dx, far_side * share * f.half_width);
                let p = out_of_defense_areas(&f, p);
                let score = freedom(p);
                if best.is_none_or(|(_, s)| score > s) {
                    best = Some((p, score));
                }
            }
        }
        let (mut spot, score) = best.unwrap_or((Vec2::new(x, 0.0), 0.0));
        if let Some(last) = self.outlet_spot {
            // Keep last frame's spot while it is nearly as free and still ahead of the ball.
            if (last.x - x).abs() < 0.8 && freedom(last) + 0.3 >= score {
                spot = last;
            }
        }
        self.outlet_spot = Some(spot);
        spot
    }
}

/// When robot `r` can meet the ball: its interception time for a moving ball, else the time to
/// drive to it.
fn meet_time(ctx: &SkillContext, r: &Robot, ball: &Ball) -> f32 {
    let limits = &ctx.limits;
    if ball.vel.norm() > 0.3 {
        if let Some((_, t)) = skills::interception(ctx, r, ball) {
            return t;
        }
    }
    time_2d(r.pos, r.vel, ball.pos, limits.vel_max, limits.acc_max)
}

/// The block's centre: [`BLOCK_SHARE`] of the way from our goal to the ball, in front of our
/// defense area and in our own half.
pub fn block_centre(field: &Field, ball: Vec2) -> Vec2 {
    let goal = field.our_goal();
    let d = ball - goal;
    let len = d.norm();
    let dir = if len > 1e-3 {
        d / len
    } else {
        Vec2::new(1.0, 0.0)
    };
    let near = field.defense_depth + ROW_GAP + 0.6;
    let far = field.half_length - 0.3;
    let mut c = goal + dir * (len * BLOCK_SHARE).clamp(near, far.max(near));
    c.x = c.x.min(-0.3);
    c.y = c.y.clamp(-field.half_width + 0.5, field.half_width - 0.5);
    c
}

/// The `n` block spots: a front row (towards the ball) of n/2 and a back row of the rest,
/// across the line from our goal to the ball, each moved onto the passing lane from the ball
/// to the nearest opponent in its zone (one slot per lane).
pub fn block_slots(world: &World, ball: &Ball, centre: Vec2, n: usize) -> Vec<Vec2> {
    let f = world.field;
    let axis = (ball.pos - f.our_goal())
        .try_normalize(1e-6)
        .unwrap_or(Vec2::new(1.0, 0.0));
    let across = Vec2::new(-axis.y, axis.x);
    let mut spots = Vec::with_capacity(n);
    if (ball.pos - centre).norm() < ROW_GAP + 0.6 {
        // The ball is on the block: one line along our defense area, between ball and goal.
        for k in 0..n {
            let offset = (k as f32 - (n as f32 - 1.0) / 2.0) * AREA_LINE_SPACING;
            spots.push(skills::defender_spot(&f, ball.pos, AREA_LINE_GAP, offset));
        }
    } else {
        let front = n / 2;
        let back = n - front;
        for (count, along) in [(back, -ROW_GAP), (front, ROW_GAP)] {
            for k in 0..count {
                let offset = (k as f32 - (count as f32 - 1.0) / 2.0) * ROW_SPACING;
                spots.push(centre + axis * along + across * offset);
            }
        }
    }
    // Their robots that could receive a pass (not the one on the ball, not their keeper).
    let holder = world
        .theirs
        .iter()
        .min_by(|a, b| {
            (a.pos - ball.pos)
                .norm()
                .total_cmp(&(b.pos - ball.pos).norm())
        })
        .map(|r| r.id);
    let mut receivers: Vec<Vec2> = world
        .theirs
        .iter()
        .filter(|r| Some(r.id) != holder && !f.in_their_defense_area(r.pos, 0.3))
        .map(|r| r.pos)
        .collect();
    for spot in spots.iter_mut() {
        let nearest = receivers
            .iter()
            .enumerate()
            .map(|(i, p)| (i, (*p - *spot).norm()))
            .filter(|(_, d)| *d < LANE_ZONE)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((i, _)) = nearest {
            let on_lane = closest_on_segment(ball.pos, receivers[i], *spot);
            let shift = on_lane - *spot;
            *spot += shift * (LANE_SHIFT / shift.norm().max(LANE_SHIFT));
            receivers.remove(i);
        }
        *spot = keep_on_field(&f, out_of_defense_areas(&f, *spot));
    }
    spots
}

/// The point of the lane from `ball` to `receiver` nearest `p`, away from both ends (a robot on
/// the ball or on the receiver does not block the lane, it fouls or marks).
fn closest_on_segment(ball: Vec2, receiver: Vec2, p: Vec2) -> Vec2 {
    let d = receiver - ball;
    let len = d.norm();
    if len < 1.0 {
        return p;
    }
    let t = ((p - ball).dot(&d) / (len * len)).clamp(0.5 / len, 1.0 - 0.3 / len);
    ball + d * t
}

fn keep_on_field(f: &Field, p: Vec2) -> Vec2 {
    Vec2::new(
        p.x.clamp(-f.half_length + 0.2, f.half_length - 0.2),
        p.y.clamp(-f.half_width + 0.2, f.half_width - 0.2),
    )
}

/// Whether no opponent stands within [`LANE_CLEAR`] of the way from `a` to `b`.
fn lane_open(world: &World, a: Vec2, b: Vec2) -> bool {
    world
        .theirs
        .iter()
        .all(|o| dist_point_segment(o.pos, a, b) > LANE_CLEAR)
}

/// The chip speed whose first landing is nearest `distance` along `dir` (at most the kicker's
/// chip limit).
fn chip_speed_for(ctx: &SkillContext, from: Vec2, dir: Vec2, distance: f32) -> f32 {
    let dir = dir.try_normalize(1e-6).unwrap_or(Vec2::new(1.0, 0.0));
    let max = ctx.config.kick.chip_max_speed;
    let mut best = (max, f32::INFINITY);
    for k in 1..=20 {
        let speed = max * k as f32 / 20.0;
        let landing = ChipBall::kicked(&ctx.ball_params, from, dir, speed).hops()[0].point;
        let err = ((landing - from).norm() - distance).abs();
        if err < best.1 {
            best = (speed, err);
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world(ball: Vec2, theirs: &[Vec2]) -> (World, Ball) {
        let mut w = World::empty(Field::default());
        let b = Ball::at_rest(ball);
        w.ball = Some(b);
        for (i, p) in theirs.iter().enumerate() {
            w.theirs.push(Robot::at_rest(i as u32 + 1, *p, 0.0));
        }
        (w, b)
    }

    /// The block stands between ball and goal: every slot nearer our goal than the ball, in
    /// our half, out of our defense area, and compact (within 2 m of the block's centre).
    #[test]
    fn block_stays_between_ball_and_goal() {
        for ball in [
            Vec2::new(3.0, 2.0),
            Vec2::new(-1.0, -3.5),
            Vec2::new(-3.5, 0.5),
            Vec2::new(5.0, 0.0),
        ] {
            let (w, b) = world(ball, &[]);
            let f = w.field;
            let centre = block_centre(&f, ball);
            let slots = block_slots(&w, &b, centre, 8);
            assert_eq!(slots.len(), 8);
            let goal = f.our_goal();
            for s in &slots {
                assert!(
                    (*s - goal).norm() < (ball - goal).norm(),
                    "slot {s:?} not between ball {ball:?} and goal"
                );
                assert!(s.x < 0.5, "slot {s:?} beyond our half (ball {ball:?})");
                assert!(!f.in_our_defense_area(*s, 0.1), "slot {s:?} in our area");
                assert!((*s - centre).norm() < 2.0, "slot {s:?} far from the block");
            }
        }
    }

    /// A slot near an open receiver steps onto the lane from the ball to it.
    #[test]
    fn slot_moves_onto_a_passing_lane() {
        let ball = Vec2::new(2.0, 0.0);
        let (open, _) = world(ball, &[]);
        let centre = block_centre(&open.field, ball);
        let plain = block_slots(&open, &open.ball.unwrap(), centre, 2);
        // A receiver 1 m beside the first slot, and one on the ball (the holder, ignored).
        let receiver = plain[0] + Vec2::new(-0.5, 0.9);
        let (w, b) = world(ball, &[ball + Vec2::new(0.1, 0.0), receiver]);
        let moved = block_slots(&w, &b, centre, 2);
        let lane_gap = |p: Vec2| (closest_on_segment(ball, receiver, p) - p).norm();
        assert!(
            lane_gap(moved[0]) < lane_gap(plain[0]) - 0.3,
            "slot {:?} (was {:?}) did not close the lane to {receiver:?}",
            moved[0],
            plain[0]
        );
    }

    #[test]
    fn lane_open_sees_a_robot_on_the_way() {
        let (w, _) = world(Vec2::zeros(), &[Vec2::new(1.0, 0.1)]);
        assert!(!lane_open(&w, Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0)));
        assert!(lane_open(&w, Vec2::new(0.0, 1.0), Vec2::new(2.0, 1.0)));
    }
}
