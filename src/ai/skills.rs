//! Skills: what one robot does for one frame, as a pure function of the world.
//!
//! Each skill returns a `RobotCommand`. State that must outlive a frame (who kicked last, the
//! pass in flight) lives in the team (`ai::Team`), not here, so a skill can be tested alone.

use super::motion::{MoveLimits, Obstacle, move_to, turn_to};
use crate::command::{Kick, RobotCommand};
use crate::config::{Config, KickMode};
use crate::geometry::{Field, Vec2};
use crate::physics::{
    BallParams, BallSample, FieldBounds, StraightBall, intercept, sample_straight,
};
use crate::world::{Ball, Robot, World};

/// Ball radius (m): the rules' 43 mm ball.
pub const BALL_RADIUS: f32 = 0.0215;

/// Everything a skill needs besides the world.
pub struct SkillContext<'a> {
    pub config: &'a Config,
    pub field: &'a Field,
    pub ball_params: BallParams,
    pub limits: MoveLimits,
    /// Control period (s).
    pub period: f32,
}

impl SkillContext<'_> {
    /// Distance from a robot's centre to the ball's centre when the ball touches the kicker.
    pub fn touch_distance(&self) -> f32 {
        self.config.robot.kicker_offset + BALL_RADIUS
    }
}

/// Drives to `goal` facing `face` (an angle), around `obstacles`.
pub fn go_to(
    ctx: &SkillContext,
    robot: &Robot,
    goal: Vec2,
    face: f32,
    obstacles: &[Obstacle],
    limits: &MoveLimits,
) -> RobotCommand {
    let vel = move_to(robot.pos, robot.vel, goal, obstacles, ctx.field, limits);
    RobotCommand {
        id: robot.id,
        vel,
        angular: face_towards(ctx, robot, face),
        kick: None,
        dribbler: 0.0,
    }
}

/// The turn rate (rad/s) that brings `robot` to face `face` within the robot's turn limits.
fn face_towards(ctx: &SkillContext, robot: &Robot, face: f32) -> f32 {
    turn_to(
        robot.orientation,
        robot.angular_vel,
        face,
        ctx.config.robot.vel_max_w,
        ctx.config.robot.acc_max_w,
        ctx.period,
    )
}

/// `v` scaled to length 1 (+x for a zero vector).
pub fn unit(v: Vec2) -> Vec2 {
    v.try_normalize(1e-6).unwrap_or_else(|| Vec2::new(1.0, 0.0))
}

/// Angle of a direction vector.
pub fn angle_of(v: Vec2) -> f32 {
    v.y.atan2(v.x)
}

/// Wraps an angle to (−π, π].
pub fn wrap(a: f32) -> f32 {
    let tau = std::f32::consts::TAU;
    a - tau * (a / tau).round()
}

/// Heading error (rad) at which a pivoting robot kicks: it is still turning then, so tighter
/// than a kick from behind the ball.
const PIVOT_KICK_ERROR: f32 = 0.035;
/// Gap (m) between the ball and the kicker face at `touch_distance` within which a kick
/// fires: grSim's kicker senses the ball up to ~1.8 cm beyond it (its plate sits 7.5 mm
/// further out), and holds a ball on the dribbler 1.7 cm out.
const KICK_GAP: f32 = 0.018;

/// How far (m) behind the ball's touch point a kicker lines up before it creeps in.
pub const RUN_UP: f32 = 0.12;

/// How far off the kick's line (m) a robot behind the ball, facing the kick, still creeps in
/// along it rather than going back round to its run-up spot ([`kick_ball_with_run_up`]).
const IN_LANE: f32 = 0.045;

/// Whether the ball sits at `robot`'s kicker (on the dribbler), moving with the robot.
pub fn ball_at_kicker(ctx: &SkillContext, robot: &Robot, ball: &Ball) -> bool {
    let heading = Vec2::new(robot.orientation.cos(), robot.orientation.sin());
    let front = robot.pos + heading * ctx.touch_distance();
    (ball.pos - front).norm() < 0.03 && (ball.vel - robot.vel).norm() < 1.0
}

/// Approaches the ball from behind along `dir`, aligns, and kicks once with `kick` when the
/// ball is at the kicker. With `kick = None` it pushes the ball with the dribbler on instead
/// (ball placement, dribbling). With `may_dribble`, a ball already on the dribbler is kept
/// there while the robot pivots round it to face `dir` (much faster than driving round the
/// ball); set pieces forbid it, since the kicker may touch the ball only once.
#[allow(clippy::too_many_arguments)]
pub fn kick_ball(
    ctx: &SkillContext,
    robot: &Robot,
    ball: &Ball,
    dir: Vec2,
    kick: Option<Kick>,
    may_dribble: bool,
    obstacles: &[Obstacle],
    limits: &MoveLimits,
) -> RobotCommand {
    kick_ball_with_run_up(
        ctx,
        robot,
        ball,
        dir,
        kick,
        may_dribble,
        obstacles,
        limits,
        RUN_UP,
    )
}

/// [`kick_ball`] lining up `run_up` (m) behind the ball's touch point instead of [`RUN_UP`]
/// (see [`line_up`]).
#[allow(clippy::too_many_arguments)]
pub fn kick_ball_with_run_up(
    ctx: &SkillContext,
    robot: &Robot,
    ball: &Ball,
    dir: Vec2,
    kick: Option<Kick>,
    may_dribble: bool,
    obstacles: &[Obstacle],
    limits: &MoveLimits,
    run_up: f32,
) -> RobotCommand {
    let dir = unit(dir);
    let face = angle_of(dir);
    let rel = robot.pos - ball.pos;
    let (along, lateral) = kick_line_offsets(robot, ball, dir);
    let heading_err = wrap(face - robot.orientation).abs();
    let touch = ctx.touch_distance();
    // Kick only when the ball will touch the kicker as the command arrives (within `KICK_GAP`
    // a frame from now): grSim kicks only then, and a kick sent early is lost while the robot
    // runs on into the ball and bumps it away.
    let gap = -along - touch;
    let closing = (robot.vel - ball.vel).dot(&dir).max(0.0);
    let kick_lands = gap <= 0.025 && gap - closing * ctx.period <= KICK_GAP;
    if may_dribble && kick.is_some() && ball_at_kicker(ctx, robot, ball) {
        let mut cmd = pivot_with_ball(ctx, robot, ball, face, obstacles, limits);
        if heading_err < PIVOT_KICK_ERROR && kick_lands {
            cmd.kick = kick;
        }
        return cmd;
    }
    let aligned = along < -touch + 0.03 && lateral < 0.025 && heading_err < 0.12;
    let angular = face_towards(ctx, robot, face);
    if aligned {
        // Final approach: straight through the ball at a moderate speed, correcting sideways.
        let side = rel - dir * along;
        let approach = if kick.is_some() { 0.8 } else { 0.5 };
        let vel = dir * approach - side * 4.0 + ball.vel;
        let at_kicker = kick_lands && lateral < 0.03 && heading_err < 0.12;
        let vel = super::motion::cap(vel, limits.vel_max);
        return RobotCommand {
            id: robot.id,
            vel: super::motion::keep_out_of_areas(robot.pos, vel, obstacles, limits),
            angular,
            kick: if at_kicker { kick } else { None },
            dribbler: if kick.is_none() { 1.0 } else { 0.0 },
        };
    }
    // Get behind the ball first, keeping clear of it while on the wrong side.
    let behind = run_up_spot(ctx, ball.pos, dir, run_up);
    // Already in the lane behind the ball, facing the kick, between the run-up spot and the
    // ball: creep in along the line. Without this the robot that came a few cm off the line
    // while creeping counted as beside the ball, went back to its spot and came in again: a
    // corner kick took 4.8 s of such to-and-fro.
    let in_lane = heading_err < 0.12
        && lateral < IN_LANE
        && along < -touch + 0.005
        && along > -(touch + run_up + 0.04);
    let mut obs: Vec<Obstacle> = obstacles.to_vec();
    let wrong_side = !in_lane && (along > -touch - 0.05 || lateral > 0.08);
    if wrong_side {
        // A short run-up's spot lies closer to the ball: a smaller circle round the ball, so
        // that the planner does not push that spot away.
        let radius = if run_up < RUN_UP {
            (touch + run_up - limits.clearance - 0.005).clamp(0.0, 0.1)
        } else {
            0.1
        };
        obs.push(Obstacle::Circle {
            center: ball.pos,
            radius,
        });
    }
    let goal = if in_lane || (robot.pos - behind).norm() < 0.04 && heading_err < 0.12 {
        // Lined up at the pre-kick point: creep in.
        ball.pos - dir * (touch + 0.01)
    } else {
        behind
    };
    let mut vel = move_to(robot.pos, robot.vel, goal, &obs, ctx.field, limits);
    if wrong_side {
        // Never brush the ball on the way round (in a set piece that touch would be the kick,
        // and the real kick then a double touch): brake before its body distance.
        let zone = super::guard::Zone::Circle {
            center: ball.pos,
            radius: 0.09 + BALL_RADIUS + 0.025,
            vel: ball.vel,
        };
        // Not a rule zone: one frame of delay (the reaction time would keep the robot from
        // ever closing in to take a ball off the goal line).
        vel = super::guard::limit(robot, vel, &[zone], ctx.period, limits.vel_max);
    }
    RobotCommand {
        id: robot.id,
        vel,
        angular,
        kick: None,
        dribbler: 0.0,
    }
}

/// Where `robot` stands relative to a kick of `ball` along the unit vector `dir`: how far along
/// the kick's line (m; negative behind the ball) and how far off it.
fn kick_line_offsets(robot: &Robot, ball: &Ball, dir: Vec2) -> (f32, f32) {
    let rel = robot.pos - ball.pos;
    let along = rel.dot(&dir);
    (along, (rel - dir * along).norm())
}

/// Waits to kick along `dir` without touching the ball: the set-piece kicker's command while
/// the pass search for its next plan runs ([`super::attack::Decision::Hold`]). Near the ball
/// on its near side it stands, facing the kick; elsewhere it goes to its run-up spot as
/// [`kick_ball_with_run_up`] does. Holding with the dribbler on (open play's hold) pushed a
/// free kick's ball 4 cm: our keeper counted that as its kick, the referee did not, and the
/// free kick took 5.4 s.
pub fn wait_to_kick(
    ctx: &SkillContext,
    robot: &Robot,
    ball: &Ball,
    dir: Vec2,
    obstacles: &[Obstacle],
    limits: &MoveLimits,
    run_up: f32,
) -> RobotCommand {
    let dir = unit(dir);
    let (along, lateral) = kick_line_offsets(robot, ball, dir);
    let touch = ctx.touch_distance();
    let near_side = along < -touch + 0.03 && along > -(touch + run_up + 0.04) && lateral < 0.08;
    if near_side {
        return RobotCommand {
            id: robot.id,
            vel: Vec2::zeros(),
            angular: face_towards(ctx, robot, angle_of(dir)),
            kick: None,
            dribbler: 0.0,
        };
    }
    kick_ball_with_run_up(
        ctx, robot, ball, dir, None, false, obstacles, limits, run_up,
    )
}

/// The chip speed of every clearance (the leader's and the keeper's): at most 4 m/s, short of
/// the chip limit.
pub fn clearance_speed(config: &Config) -> f32 {
    config.kick.chip_max_speed.min(4.0)
}

/// Where [`kick_ball_with_run_up`] lines up (the robot's centre) to kick a ball at `ball` along
/// the unit vector `dir`.
pub fn run_up_spot(ctx: &SkillContext, ball: Vec2, dir: Vec2, run_up: f32) -> Vec2 {
    ball - dir * (ctx.touch_distance() + run_up)
}

/// The shortest run-up (m) [`line_up`] takes: its spot stays clear of the zone that keeps a
/// robot on the ball's wrong side from brushing it (0.137 m from the ball's centre).
const SHORTEST_RUN_UP: f32 = 0.06;

/// A kick along `dir` whose run-up spot lies where the robot may not stand (`blocked`, e.g. in
/// our defense area's clearance, for a ball just off the area kicked away from it): the
/// direction and run-up to take instead. A shorter run-up (down to [`SHORTEST_RUN_UP`]) along
/// `dir`, else the nearest direction up to 90° off (10° steps) that `usable` accepts with a
/// spot the robot can reach with some run-up; `None` when none can. A spot the planner pushes
/// away is never reached: in grSim ours circled such still balls until their attacker took one
/// and scored.
pub fn line_up(
    ctx: &SkillContext,
    ball: Vec2,
    dir: Vec2,
    blocked: impl Fn(Vec2) -> bool,
    usable: impl Fn(Vec2) -> bool,
) -> Option<(Vec2, f32)> {
    let longest = |dir: Vec2| {
        let mut r = RUN_UP;
        while r > SHORTEST_RUN_UP + 1e-4 && blocked(run_up_spot(ctx, ball, dir, r)) {
            r -= 0.01;
        }
        (!blocked(run_up_spot(ctx, ball, dir, r))).then_some(r)
    };
    longest(dir).map(|r| (dir, r)).or_else(|| {
        (1..=9)
            .flat_map(|k| [k as f32, -(k as f32)])
            .map(|k| nalgebra::Rotation2::new((k * 10.0f32).to_radians()) * dir)
            .filter(|d| usable(*d))
            .find_map(|d| longest(d).map(|r| (d, r)))
    })
}

/// The speed (m/s) at which [`take_on_dribbler`] meets the ball: slow enough for the dribbler
/// to catch it (within 2 m/s of it, grSim's and ours), not so slow that the last centimetres
/// take long.
const TAKE_SPEED: f32 = 0.4;

/// Drives straight onto the ball from where the robot is, facing it, dribbler on, braking to
/// [`TAKE_SPEED`] as it arrives, so that the ball ends up on the dribbler without a walk round
/// it; then [`kick_ball`]'s pivot turns with it. A leader that must turn its kick a long way
/// next to an opponent at the ball takes it this way. Only the defense areas are kept out of
/// (the robots round the ball are what it is taken from).
pub fn take_on_dribbler(
    ctx: &SkillContext,
    robot: &Robot,
    ball: &Ball,
    obstacles: &[Obstacle],
    limits: &MoveLimits,
) -> RobotCommand {
    let to_ball = ball.pos - robot.pos;
    let dist = to_ball.norm();
    let u = if dist > 1e-6 {
        to_ball / dist
    } else {
        Vec2::new(robot.orientation.cos(), robot.orientation.sin())
    };
    let face = angle_of(u);
    // Not yet facing the ball: stop 5 cm short, so that the body's side does not bump it away.
    let short = if wrap(face - robot.orientation).abs() > 0.3 {
        0.05
    } else {
        0.0
    };
    let gap = (dist - ctx.touch_distance() - short).max(0.0);
    let speed = (2.0 * limits.acc_max * gap)
        .sqrt()
        .clamp(0.0, limits.vel_max);
    let speed = if short > 0.0 {
        speed
    } else {
        speed.max(TAKE_SPEED)
    };
    let vel = super::motion::cap(u * speed + ball.vel, limits.vel_max);
    RobotCommand {
        id: robot.id,
        vel: super::motion::keep_out_of_areas(robot.pos, vel, obstacles, limits),
        angular: face_towards(ctx, robot, face),
        kick: None,
        dribbler: 1.0,
    }
}

/// Turns towards `face` with the ball on the dribbler, the robot's centre circling the ball so
/// the ball stays where it is.
fn pivot_with_ball(
    ctx: &SkillContext,
    robot: &Robot,
    ball: &Ball,
    face: f32,
    obstacles: &[Obstacle],
    limits: &MoveLimits,
) -> RobotCommand {
    let w = turn_to(
        robot.orientation,
        robot.angular_vel,
        face,
        ctx.config.robot.pivot_turn,
        ctx.config.robot.acc_max_w,
        ctx.period,
    );
    // The centre moves as `−w × (ball − centre)`, plus a pull that keeps the ball at the
    // kicker's distance.
    let offset = ball.pos - robot.pos;
    let heading = Vec2::new(robot.orientation.cos(), robot.orientation.sin());
    let want = ball.pos - heading * ctx.touch_distance();
    let vel = Vec2::new(offset.y, -offset.x) * w + (want - robot.pos) * 4.0;
    let vel = super::motion::cap(vel, limits.vel_max.min(1.0));
    RobotCommand {
        id: robot.id,
        vel: super::motion::keep_out_of_areas(robot.pos, vel, obstacles, limits),
        angular: w,
        kick: None,
        dribbler: 1.0,
    }
}

/// The ball's predicted path sampled at the pass step, for interception.
pub fn ball_samples(ctx: &SkillContext, ball: &Ball, out: &mut Vec<BallSample>) {
    let model = StraightBall::tracked(&ctx.ball_params, ball.pos, ball.vel, ball.sliding);
    let f = ctx.field;
    let bounds = FieldBounds {
        half_length: f.half_length,
        half_width: f.half_width,
    };
    sample_straight(&model, ctx.config.pass.dt, &bounds, out);
}

/// Where and when `robot` can first meet the moving ball (the models' interception point).
pub fn interception(ctx: &SkillContext, robot: &Robot, ball: &Ball) -> Option<(Vec2, f32)> {
    let mut samples = Vec::with_capacity(512);
    ball_samples(ctx, ball, &mut samples);
    intercept(
        &samples,
        ctx.config.pass.dt,
        robot.pos,
        robot.vel,
        ctx.config.robot.vel_max,
        ctx.config.robot.acc_max,
    )
    .map(|i| (i.point, i.time))
}

/// Largest turn (rad) from the ball's way to the shot that a one-touch redirect takes; wider
/// turns are received first.
const MAX_REDIRECT: f32 = 1.0;
/// Smallest open goal angle (rad) from the interception point worth a one-touch shot.
const MIN_REDIRECT_OPEN: f32 = 0.08;

/// A one-touch shot at the goal: when the goal is open from where `robot` meets the moving ball
/// and the redirect angle is small, it stands at the interception point facing the best open
/// point, with the kick armed: the kicker fires as the ball arrives. `None` when a one-touch
/// shot is not on (then [`receive`]).
pub fn one_touch_shot(
    ctx: &SkillContext,
    world: &World,
    robot: &Robot,
    ball: &Ball,
    obstacles: &[Obstacle],
    limits: &MoveLimits,
) -> Option<RobotCommand> {
    let speed = ball.vel.norm();
    if speed < 0.5 {
        return None;
    }
    let (point, _) = interception(ctx, robot, ball)?;
    let (aim, open) = best_shot(world, point, Some(robot.id))?;
    let out = aim - point;
    if open < MIN_REDIRECT_OPEN || out.norm() < 1e-3 {
        return None;
    }
    let out = out.normalize();
    // The turn the kick gives the ball: 0 when it runs on straight at the goal.
    let along = ball.vel / speed;
    if along.dot(&out).clamp(-1.0, 1.0).acos() > MAX_REDIRECT {
        return None;
    }
    let goal = point - out * ctx.touch_distance();
    let mut cmd = go_to(ctx, robot, goal, angle_of(out), obstacles, limits);
    cmd.kick = Some(Kick {
        mode: KickMode::Flat,
        speed: ctx.config.kick.flat_max_speed,
    });
    // The dribbler catches the ball if the kick misses the moment it arrives (grSim fires
    // only while the ball touches the kicker, a few ms for a ball that bounces off).
    cmd.dribbler = 1.0;
    Some(cmd)
}

/// Receives a moving ball: stands on its path at the interception point, facing it, with the
/// dribbler on to damp it.
pub fn receive(
    ctx: &SkillContext,
    robot: &Robot,
    ball: &Ball,
    obstacles: &[Obstacle],
    limits: &MoveLimits,
) -> RobotCommand {
    let point = interception(ctx, robot, ball)
        .map(|(p, _)| p)
        .unwrap_or(ball.pos);
    let face = angle_of(ball.pos - robot.pos);
    // Stand so the kicker, not the centre, meets the ball.
    let back = if ball.vel.norm() > 0.1 {
        ball.vel.normalize()
    } else {
        Vec2::zeros()
    };
    let mut goal = point + back * ctx.touch_distance();
    // Meet it inside the lines: a ball met where it crosses one is already out. In grSim a
    // defender that met a slow ball rolling to our goal line stood beyond the line, and the
    // ball went out for a corner.
    let f = ctx.field;
    let r = ctx.config.robot.radius;
    goal.x = goal.x.clamp(-f.half_length + r, f.half_length - r);
    goal.y = goal.y.clamp(-f.half_width + r, f.half_width - r);
    let mut cmd = go_to(ctx, robot, goal, face, obstacles, limits);
    cmd.dribbler = 1.0;
    cmd
}

/// The best open point of the goal we attack, seen from `from`, and the open angle (rad)
/// around it. Robots block with their radius plus the ball's.
pub fn best_shot(world: &World, from: Vec2, exclude: Option<u32>) -> Option<(Vec2, f32)> {
    let f = &world.field;
    let [low, high] = f.their_posts();
    let n = 41;
    let margin = 0.05;
    let blockers: Vec<Vec2> = world
        .theirs
        .iter()
        .chain(world.ours.iter().filter(|r| Some(r.id) != exclude))
        .map(|r| r.pos)
        .collect();
    let clearance = 0.09 + BALL_RADIUS + 0.01;
    let open: Vec<bool> = (0..n)
        .map(|i| {
            let t = i as f32 / (n - 1) as f32;
            let p = Vec2::new(low.x, low.y + margin + (high.y - low.y - 2.0 * margin) * t);
            blockers
                .iter()
                .all(|b| super::motion::dist_point_segment(*b, from, p) > clearance)
        })
        .collect();
    // The longest run of open points.
    let (mut best_start, mut best_len, mut start) = (0, 0, None);
    for (i, o) in open.iter().chain(std::iter::once(&false)).enumerate() {
        match (o, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                if i - s > best_len {
                    best_len = i - s;
                    best_start = s;
                }
                start = None;
            }
            _ => {}
        }
    }
    if best_len == 0 {
        return None;
    }
    let point_at = |i: usize| {
        let t = i as f32 / (n - 1) as f32;
        Vec2::new(low.x, low.y + margin + (high.y - low.y - 2.0 * margin) * t)
    };
    let a = point_at(best_start);
    let b = point_at(best_start + best_len - 1);
    let angle = wrap(angle_of(b - from) - angle_of(a - from)).abs();
    Some(((a + b) / 2.0, angle))
}

/// Balls this close (m) outside our defense area are the keeper's: field robots leave them
/// alone. A field robot's centre keeps 0.11 m off the area (the rule guard; its path planner
/// 0.21 m) and must stand 0.1 m behind the ball to kick it, so closer balls it can only play
/// from the field side; in grSim one lay 0.08 m off the corner for 10 s with an opponent on
/// that side, and nobody of ours played it. At 0.05 m a still ball 0.1 m off the area lay
/// there for over a second, the keeper at home and ours unable to line up, until an attacker
/// shot from it (seeds 109 at 29 s and 157 at 177 s against `press`).
pub const KEEPER_BALL_MARGIN: f32 = 0.15;

/// How far a keeper goes for the ball. Ours meets rebounds in its area and plays balls up to
/// [`KEEPER_BALL_MARGIN`] off it; the sparring teams' keepers stay on their line as the ladder
/// issue describes them (they play only slow balls up to 0.05 m off the area, and, like ours,
/// a ball they carry). Ours also splits the goal's angle ([`keeper_spot`]); theirs stand on
/// the line to the goal's centre ([`centre_line_spot`]), so the ladder's yardstick stays what
/// it was measured with (their keepers given ours saved 40 % more of our shots: docs/history.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeeperReach {
    pub margin: f32,
    pub meets_rebounds: bool,
    pub splits_angle: bool,
    /// Leaves a ball outside its area that an opponent is nearer to ([`keeper_leaves_contested`]).
    pub leaves_contested: bool,
}

pub const OUR_KEEPER: KeeperReach = KeeperReach {
    margin: KEEPER_BALL_MARGIN,
    meets_rebounds: true,
    splits_angle: true,
    leaves_contested: true,
};

pub const LINE_KEEPER: KeeperReach = KeeperReach {
    margin: 0.05,
    meets_rebounds: false,
    splits_angle: false,
    leaves_contested: false,
};
/// A ball in our defense area slower than this (m/s) is the keeper's to play.
pub const KEEPER_SLOW_BALL: f32 = 0.6;

/// The goalkeeper: on the line between ball and goal centre, on the ball's path when a shot
/// comes, clearing a slow ball out of the defense area away from the `opponents` (their
/// robots' positions; empty: towards the side of the field).
pub fn goalie(
    ctx: &SkillContext,
    robot: &Robot,
    ball: Option<&Ball>,
    opponents: &[Vec2],
    obstacles: &[Obstacle],
    limits: &MoveLimits,
    reach: KeeperReach,
) -> RobotCommand {
    let f = ctx.field;
    let line_x = -f.half_length + 0.12;
    let Some(ball) = ball else {
        return go_to(ctx, robot, Vec2::new(line_x, 0.0), 0.0, obstacles, limits);
    };
    let hw = f.goal_width / 2.0;
    // A shot: the ball's path crosses our goal line near the goal (also a shot along the goal
    // line from a corner, which hardly moves in x): stand on the path, at its point nearest
    // the keeper (the shortest move that blocks it), inside the defense area.
    if ball.vel.x < -0.05 && ball.vel.norm() > 0.5 {
        let t = (-f.half_length - ball.pos.x) / ball.vel.x;
        let y = ball.pos.y + ball.vel.y * t;
        if t > 0.0 && t < 3.0 && y.abs() < hw + 0.15 {
            let cross = Vec2::new(-f.half_length, y);
            let path = cross - ball.pos;
            // The first point of the path the keeper reaches before the ball, in front of the
            // line (a ball met on the line, or deflected off a keeper standing on it, is half
            // in); else the path's point nearest it. Only the part of the path in front of
            // `front_x` counts: clamping the point's x instead would move it off a shot played
            // along the goal line.
            let front_x = -f.half_length + ctx.config.robot.radius + 0.02;
            let k_front = if ball.pos.x > front_x {
                (ball.pos.x - front_x) / (ball.pos.x - cross.x).max(1e-6)
            } else {
                0.0
            };
            let along = |p: Vec2| (p - ball.pos).dot(&path) / path.norm_squared().max(1e-6);
            let block = reach
                .splits_angle
                .then(|| tight_angle_block(ctx, ball.pos))
                .flatten();
            let mut target = match block {
                // From a tight angle the keeper already stands by the near post: it steps onto
                // the path there, a little on the goal's side of it, so the ball glances off
                // into the field (met with its centre on the field side of the path, the ball
                // went off the keeper's back into the goal in grSim).
                Some(block) => {
                    let mut p = ball.pos + path * along(block).clamp(0.0, 1.0);
                    p.x = (p.x - 0.02).max(-f.half_length + 0.03);
                    p
                }
                None => ball.pos + path * along(robot.pos).clamp(0.0, k_front.clamp(0.0, 1.0)),
            };
            target.x = target.x.min(-f.half_length + f.defense_depth - 0.12);
            target.y = target
                .y
                .clamp(-f.defense_width / 2.0 + 0.12, f.defense_width / 2.0 - 0.12);
            let mut l = *limits;
            l.vel_max = ctx.config.robot.vel_max;
            let mut cmd = go_to(ctx, robot, target, angle_of(ball.pos - robot.pos), &[], &l);
            // Full speed sideways: the bang-bang command brakes only at the very end.
            cmd.dribbler = 1.0;
            return cmd;
        }
    }
    // A slow ball in our defense area, or so close to it that no field robot plays it (see
    // `KEEPER_BALL_MARGIN`): chip it clear (`keeper_clearance`: towards the side of the field,
    // away from an attacker waiting where it would come down).
    let leaves = reach.leaves_contested && keeper_leaves_contested(ctx, robot, ball, opponents);
    if keeper_takes_ball(ctx, robot, ball, opponents, reach) {
        let kick = Kick {
            mode: KickMode::Chip,
            speed: clearance_speed(ctx.config),
        };
        let dir = keeper_clearance(ctx, ball.pos, kick.speed, opponents);
        if keeper_can_get_behind(ctx, ball.pos, dir) || ball_at_kicker(ctx, robot, ball) {
            return kick_ball(ctx, robot, ball, dir, Some(kick), true, &[], limits);
        }
        // On the goal line or against a post the point behind the ball lies where the keeper
        // cannot go: take the ball on the dribbler from a side it can reach; with the ball at
        // the kicker the branch above turns with it and clears.
        let reach = approach_from_field(ctx, ball.pos, dir);
        return kick_ball(ctx, robot, ball, reach, None, true, &[], limits);
    }
    // A ball going through or out of the area that is no shot (a save's rebound rolling out
    // to the attackers at the area's edge): meet it where the keeper first can, if that is in
    // the area; slowed or on the dribbler, the branch above then clears it.
    if reach.meets_rebounds
        && !leaves
        && f.in_our_defense_area(ball.pos, reach.margin)
        && let Some((point, _)) = interception(ctx, robot, ball)
        && f.in_our_defense_area(point, reach.margin)
    {
        return receive(ctx, robot, ball, &[], limits);
    }
    // Otherwise: at the keeper's spot (ours on the bisector of the goal's angle, the sparring
    // keepers on the line from the goal centre towards the ball).
    let target = if reach.splits_angle {
        keeper_spot(ctx, ball.pos)
    } else {
        centre_line_spot(ctx, ball.pos)
    };
    go_to(
        ctx,
        robot,
        target,
        angle_of(ball.pos - robot.pos),
        obstacles,
        limits,
    )
}

/// Most a blocking robot turns its front (rad) away from facing the ball.
const DEFLECT_TILT_MAX: f32 = 0.7;

/// Where a robot at `pos` that blocks a kick from `ball` faces: towards the ball, turned by up
/// to [`DEFLECT_TILT_MAX`] so that a ball bouncing off its flat front goes up the field (a flat
/// front reflects the ball at twice its tilt), not back along the line it came. A free-kick
/// wall by our corner stands on a line along the goal line, and a kick it blocked face on went
/// out for another corner.
pub fn deflecting_face(pos: Vec2, ball: Vec2) -> f32 {
    let to_ball = angle_of(ball - pos);
    let tilt = (wrap(-to_ball) / 2.0).clamp(-DEFLECT_TILT_MAX, DEFLECT_TILT_MAX);
    to_ball + tilt
}

/// Whether the keeper plays a ball by its defense area instead of guarding the goal: a slow
/// ball, or one on its own dribbler however fast the keeper carries it. A keeper that ran into
/// a still ball caught it moving with it at ~0.7 m/s; taking that for a pass going by, it let
/// go, and the ball rolled out of the area to the attacker waiting at its edge (seeds 119 at
/// 57 s and 102 at 197 s against `press`, both goals).
fn keeper_may_play(ctx: &SkillContext, robot: &Robot, ball: &Ball) -> bool {
    ball.vel.norm() < KEEPER_SLOW_BALL || ball_at_kicker(ctx, robot, ball)
}

/// Whether a ball just outside our defense area (within [`KEEPER_BALL_MARGIN`]) is the
/// keeper's to play, so field robots leave it alone: a slow one, or one on its dribbler. A
/// faster ball there is the field's: in grSim an attacker dribbled the ball along the edge of
/// our area for two seconds, too fast for the keeper and inside the margin for the field
/// robots, and shot from it unchallenged.
/// A contested one the keeper leaves to them too ([`keeper_leaves_contested`]).
pub fn keeper_plays_off_its_area(
    ctx: &SkillContext,
    keeper: Option<&Robot>,
    ball: &Ball,
    opponents: &[Vec2],
) -> bool {
    match keeper {
        Some(k) => keeper_takes_ball(ctx, k, ball, opponents, OUR_KEEPER),
        None => {
            ctx.field.in_our_defense_area(ball.pos, KEEPER_BALL_MARGIN)
                && ball.vel.norm() < KEEPER_SLOW_BALL
        }
    }
}

/// Whether a keeper of this `reach` goes to play the ball in or just off its area (the
/// goalie's rule, which the field robots' leader choice asks too, so the two always agree).
fn keeper_takes_ball(
    ctx: &SkillContext,
    keeper: &Robot,
    ball: &Ball,
    opponents: &[Vec2],
    reach: KeeperReach,
) -> bool {
    ctx.field.in_our_defense_area(ball.pos, reach.margin)
        && keeper_may_play(ctx, keeper, ball)
        && !(reach.leaves_contested && keeper_leaves_contested(ctx, keeper, ball, opponents))
}

/// A contested ball nearer our defense area than this (m) stays the keeper's: a field robot's
/// centre keeps 0.11 m off the area (the rule guard), so it cannot line up behind a ball that
/// close to kick it away from the area. In grSim a still ball 0.10 m off the front of our
/// area, their robot 0.16 m from it, was played by nobody of ours for ten seconds.
const KEEPER_KEEPS_CONTESTED_WITHIN: f32 = 0.12;

/// Whether the keeper leaves a ball outside its area to the field robots and guards the goal:
/// an opponent is nearer the ball than the keeper is (a ball on the keeper's dribbler it
/// keeps, and one too close to the area for the field, [`KEEPER_KEEPS_CONTESTED_WITHIN`]). In
/// grSim our keeper went for a still ball 0.14 m off the side of its area by the goal line
/// with an attacker 0.2 m from it; the attacker shot along the goal line into the goal the
/// keeper had left.
fn keeper_leaves_contested(
    ctx: &SkillContext,
    keeper: &Robot,
    ball: &Ball,
    opponents: &[Vec2],
) -> bool {
    let mine = (keeper.pos - ball.pos).norm();
    !ctx.field
        .in_our_defense_area(ball.pos, KEEPER_KEEPS_CONTESTED_WITHIN)
        && !ball_at_kicker(ctx, keeper, ball)
        && opponents.iter().any(|o| (o - ball.pos).norm() < mine)
}

/// A keeper's clearance that lands this much (m) farther from the nearest opponent than the
/// plain one (towards the side of the field) is taken instead.
const CLEARANCE_GAIN: f32 = 0.3;

/// How far inside the lines (m) a keeper's clearance must come to rest.
const KEEPER_CLEAR_REST_MARGIN: f32 = 0.3;

/// The direction of the keeper's chip from `ball` at `speed`: towards the side of the field,
/// unless an opponent waits where it comes down (by our defense area, where a chip at 4 m/s
/// lands; 9 of 26 goals against `press` came 3–5 s after a keeper touch, shot from just outside
/// the area): then, within 70° of straight up the field and not back across the face of our
/// goal, the way whose first two landings are farthest from every opponent and on the field.
fn keeper_clearance(ctx: &SkillContext, ball: Vec2, speed: f32, opponents: &[Vec2]) -> Vec2 {
    let f = ctx.field;
    let side = if ball.y >= 0.0 { 1.0 } else { -1.0 };
    let plain = Vec2::new(1.0, 0.6 * side).normalize();
    let room = |dir: Vec2| {
        let chip = crate::physics::ChipBall::kicked(&ctx.ball_params, ball, dir, speed);
        let hops = chip.hops();
        // Where it comes to rest counts too: steep clearances landed in the field and rolled
        // over the touch line (a free kick for them by our defense area; 5 of the 36 balls we
        // sent out in 6 matches against `press`).
        if hops.iter().any(|h| !f.contains(h.point, -0.1))
            || !f.contains(chip.stop_pos(), -KEEPER_CLEAR_REST_MARGIN)
        {
            return f32::NEG_INFINITY;
        }
        opponents
            .iter()
            .flat_map(|o| hops.iter().map(move |h| (*o - h.point).norm()))
            .fold(f32::INFINITY, f32::min)
    };
    let plain_room = room(plain);
    (-7..=7)
        .map(|k| (k as f32 * 10.0).to_radians())
        .map(|a| Vec2::new(a.cos(), a.sin()))
        // Not back across the face of our goal.
        .filter(|d| d.y * side > -0.35)
        .map(|d| (d, room(d)))
        .filter(|(_, r)| *r > plain_room + CLEARANCE_GAIN)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(plain, |(d, _)| d)
}

/// The keeper's spot while no shot is under way (in play, in STOP and before their set
/// pieces): 0.1–0.2 m out along the line from the goal centre towards the ball (further the
/// wider the ball's angle), on the bisector of the goal's angle seen from the ball
/// ([`bisector_y`]), within the goal's width; from a tight angle by the near post, shutting
/// the whole mouth ([`post_to_post_block`]).
///
/// Tried instead: the spot that leaves the worst shot the most room to be blocked in time (a
/// maximin over shot lines with the keeper's reach after its reaction time). Against the
/// pressing team it let in more: 52–86 goals in 100 matches for depths 0.1–0.8 m in play,
/// against 50 here; used only before their free kicks, 209 against 174 in 300 matches.
pub fn keeper_spot(ctx: &SkillContext, ball: Vec2) -> Vec2 {
    let usual = bisector_spot(ctx, ball);
    post_to_post_block(ctx, ball, usual).unwrap_or(usual)
}

/// The spot from a tight angle that shuts the whole mouth, where there is one
/// ([`post_to_post_block`] against [`bisector_spot`]); `keeper_spot` is then this spot.
fn tight_angle_block(ctx: &SkillContext, ball: Vec2) -> Option<Vec2> {
    post_to_post_block(ctx, ball, bisector_spot(ctx, ball))
}

/// The centre-line spot's depth, moved sideways onto the bisector of the goal's angle.
fn bisector_spot(ctx: &SkillContext, ball: Vec2) -> Vec2 {
    let f = ctx.field;
    let mut target = centre_line_spot(ctx, ball);
    if let Some(y) = bisector_y(f, ball, target.x) {
        target.y = y.clamp(-f.goal_width / 2.0, f.goal_width / 2.0);
    }
    target
}

/// The sparring keepers' spot: on the line from the goal centre towards the ball, 0.1–0.2 m
/// out, further along the line the wider the ball's angle, within the goal's width.
pub fn centre_line_spot(ctx: &SkillContext, ball: Vec2) -> Vec2 {
    let f = ctx.field;
    let goal = f.our_goal();
    let hw = f.goal_width / 2.0;
    let line_x = -f.half_length + 0.12;
    let to_ball = ball - goal;
    let dist = to_ball.norm().max(1e-3);
    let depth = (0.1 + 0.1 * (dist / 3.0).min(1.0)).min(f.defense_depth * 0.5);
    let mut target = goal + to_ball / dist * (depth / (to_ball.x / dist).max(0.3));
    target.x = target
        .x
        .max(line_x - 0.02)
        .min(-f.half_length + f.defense_depth - 0.15);
    target.y = target.y.clamp(-hw, hw);
    target
}

/// Where the bisector of the goal mouth's angle seen from `ball` (the line that leaves the
/// same gap to either post) crosses `x`; `None` for a ball on or behind our goal line. The line
/// to the goal's centre lies nearer the far post the wider the ball stands: in grSim a keeper
/// on it stood 0.66 m from the near post's line and 0.40 m from the far one's, and a shot
/// from (4.27, −2.11) beat it at the near post.
fn bisector_y(f: &Field, ball: Vec2, x: f32) -> Option<f32> {
    let (dir, _) = goal_angle_from(f, ball);
    (dir.x < -1e-3 && ball.x > x).then(|| ball.y + (x - ball.x) * dir.y / dir.x)
}

/// Our goal mouth seen from `ball`: the unit direction of the bisector of the angle between the
/// posts, and half that angle (rad).
fn goal_angle_from(f: &Field, ball: Vec2) -> (Vec2, f32) {
    let hw = f.goal_width / 2.0;
    let a = angle_of(Vec2::new(-f.half_length, -hw) - ball);
    let b = angle_of(Vec2::new(-f.half_length, hw) - ball);
    let bisector = a + wrap(b - a) / 2.0;
    (
        Vec2::new(bisector.cos(), bisector.sin()),
        wrap(b - a).abs() / 2.0,
    )
}

/// The keeper's centre stands at least this far (m) in front of the goal line.
const KEEPER_DEEPEST: f32 = 0.05;

/// Where the keeper's body shuts the whole goal mouth seen from `ball`, when that needs no
/// stepping out: on the bisector of the angle between the posts, at the distance whose shadow
/// spans both posts, brought no deeper than [`KEEPER_DEEPEST`] in front of the line and no
/// nearer a post than its own radius. From a tight angle (a free kick by our corner) that is
/// by the near post; `None` when the angle is too open for the body to shut it from the line.
/// In grSim the free kick from (−5.81, −2.15) went in between the near post and our keeper
/// standing 0.23 m inside it on the centre-line rule ([`centre_line_spot`]). Only where that spot
/// is no farther from the line than `usual` (the bisector rule's spot): a keeper that went
/// out to shut the whole angle of a central ball would stand at the shooter's feet.
fn post_to_post_block(ctx: &SkillContext, ball: Vec2, usual: Vec2) -> Option<Vec2> {
    let f = ctx.field;
    let hw = f.goal_width / 2.0;
    let r = ctx.config.robot.radius;
    if ball.x <= -f.half_length {
        return None;
    }
    let (dir, half) = goal_angle_from(f, ball);
    // Shadow of a disc of the body's radius less a centimetre, for the ball's own width and
    // the tracker's noise.
    let dist = (r - 0.01) / half.sin().max(1e-3);
    let mut spot = ball + dir * dist;
    let deepest = -f.half_length + KEEPER_DEEPEST;
    if spot.x < deepest {
        if dir.x >= -1e-4 {
            return None;
        }
        spot = ball + dir * ((deepest - ball.x) / dir.x);
    }
    spot.y = spot.y.clamp(-(hw - r - 0.01), hw - r - 0.01);
    let line = |to: Vec2| {
        let d = (to - ball).normalize();
        let rel = spot - ball;
        (rel.x * d.y - rel.y * d.x).abs()
    };
    let shuts = line(Vec2::new(-f.half_length, -hw)) < r && line(Vec2::new(-f.half_length, hw)) < r;
    (shuts && spot.x <= usual.x).then_some(spot)
}

/// Whether the keeper's centre can stand where `kick_ball` lines up to kick the ball at `ball`
/// along `dir`: within the usable run-off (`motion::clamp_to_field`), clear of our goal's posts
/// and walls.
fn keeper_can_get_behind(ctx: &SkillContext, ball: Vec2, dir: Vec2) -> bool {
    let f = ctx.field;
    let behind = run_up_spot(ctx, ball, dir, RUN_UP);
    let run_off = f.boundary_width * 0.5 - 0.02;
    let inside = behind.x >= -f.half_length - run_off && behind.y.abs() <= f.half_width + run_off;
    // The posts and side walls: a robot centre needs its radius and a little more from them.
    let clear = ctx.config.robot.radius + 0.05;
    let by_goal = behind.x < -f.half_length + clear && behind.y.abs() < f.goal_width / 2.0 + clear;
    inside && !by_goal
}

/// The approach direction nearest `dir` (10° steps, up to 90° either way) along which the
/// keeper can get behind the ball; straight up the field when none.
fn approach_from_field(ctx: &SkillContext, ball: Vec2, dir: Vec2) -> Vec2 {
    let a0 = angle_of(dir);
    (0..=9)
        .flat_map(|k| [1.0f32, -1.0].map(|s| a0 + s * k as f32 * 10f32.to_radians()))
        .map(|a| Vec2::new(a.cos(), a.sin()))
        .find(|d| d.x > 0.0 && keeper_can_get_behind(ctx, ball, *d))
        .unwrap_or(Vec2::new(1.0, 0.0))
}

/// A defender's spot: where the line from our goal centre to the ball leaves our defense area
/// (grown by `gap`), moved sideways by `offset` along the area's edge.
pub fn defender_spot(field: &Field, ball: Vec2, gap: f32, offset: f32) -> Vec2 {
    let goal = field.our_goal();
    let d = ball - goal;
    let dir = if d.norm() > 1e-3 {
        d.normalize()
    } else {
        Vec2::new(1.0, 0.0)
    };
    let depth = field.defense_depth + gap;
    let half_w = field.defense_width / 2.0 + gap;
    // Exit point of the ray through the grown rectangle [goal.x, goal.x+depth] × [−half_w, half_w].
    let tx = if dir.x > 1e-6 {
        depth / dir.x
    } else {
        f32::INFINITY
    };
    let ty = if dir.y.abs() > 1e-6 {
        half_w / dir.y.abs()
    } else {
        f32::INFINITY
    };
    let t = tx.min(ty);
    let mut p = goal + dir * t;
    let tangent = if tx <= ty {
        Vec2::new(0.0, 1.0)
    } else {
        // On a side edge: the pair stays whole in front of the goal line. Clamping each spot
        // instead put two defenders 0.1 m apart by the corner, each inside the other's robot
        // obstacle: both fled up the field just as a corner kick came along the line.
        p.x = p.x.max(-field.half_length + 0.1 + offset.abs());
        Vec2::new(1.0, 0.0)
    };
    let mut q = p + tangent * offset * if tx <= ty { 1.0 } else { -dir.y.signum() };
    q.x = q.x.max(-field.half_length + 0.1);
    q.y = q.y.clamp(-field.half_width, field.half_width);
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_shot_finds_the_open_half_of_the_goal() {
        let mut world = World::empty(Field::default());
        world
            .theirs
            .push(Robot::at_rest(0, Vec2::new(5.8, -0.3), 0.0));
        let (p, angle) = best_shot(&world, Vec2::new(3.0, 0.0), None).unwrap();
        assert!(p.y > 0.1, "aims at the open upper half, got {p:?}");
        assert!(angle > 0.05);
        // Fully blocked: a wall of robots.
        for (i, y) in [-0.8f32, -0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8]
            .iter()
            .enumerate()
        {
            world
                .theirs
                .push(Robot::at_rest(i as u32 + 1, Vec2::new(5.9, *y), 0.0));
        }
        assert!(best_shot(&world, Vec2::new(3.0, 0.0), None).is_none());
    }

    #[test]
    fn defender_spot_is_outside_the_defense_area_on_the_ball_line() {
        let f = Field::default();
        let s = defender_spot(&f, Vec2::new(0.0, 0.0), 0.2, 0.0);
        assert!(!f.in_our_defense_area(s, 0.1), "{s:?}");
        assert!(
            s.y.abs() < 1e-4 && (s.x - (-6.0 + 2.0)).abs() < 1e-4,
            "{s:?}"
        );
        let s = defender_spot(&f, Vec2::new(-5.5, 3.5), 0.2, 0.0);
        assert!(!f.in_our_defense_area(s, 0.1), "{s:?}");
    }

    #[test]
    fn the_defender_pair_stays_shoulder_to_shoulder_by_our_corner() {
        // A corner kick: the ball-goal line leaves the area's side edge by the goal line.
        let f = Field::default();
        let ball = Vec2::new(-f.half_length + 0.2, -f.half_width + 0.2);
        let a = defender_spot(&f, ball, 0.25, -0.1);
        let b = defender_spot(&f, ball, 0.25, 0.1);
        assert!((a - b).norm() > 0.19, "{a:?} {b:?}");
        for s in [a, b] {
            assert!(s.x >= -f.half_length + 0.1 - 1e-4, "{s:?}");
            assert!(!f.in_our_defense_area(s, 0.2), "{s:?}");
        }
    }

    fn test_context<'a>(config: &'a Config, field: &'a Field) -> SkillContext<'a> {
        let period = 1.0 / 60.0;
        SkillContext {
            config,
            field,
            ball_params: config.ball_params(),
            limits: MoveLimits {
                vel_max: 3.0,
                acc_max: 4.0,
                clearance: 0.12,
                period,
            },
            period,
        }
    }

    /// The keeper chips towards the side of the field, unless an opponent waits where that
    /// chip comes down: then it chips where it lands farther from every opponent.
    #[test]
    fn keeper_clears_away_from_an_opponent_waiting_by_the_area() {
        let config = Config::builtin().unwrap();
        let field = Field::default();
        let ctx = test_context(&config, &field);
        let ball = Vec2::new(-5.6, 0.7);
        let plain = keeper_clearance(&ctx, ball, 4.0, &[]);
        assert!(
            plain.x > 0.0 && plain.y > 0.3,
            "towards the side: {plain:?}"
        );
        let landing =
            |d: Vec2| crate::physics::ChipBall::kicked(&ctx.ball_params, ball, d, 4.0).hops()[0];
        let waiting = landing(plain).point;
        let dir = keeper_clearance(&ctx, ball, 4.0, &[waiting]);
        let lands = landing(dir).point;
        assert!(
            (lands - waiting).norm() > 0.5,
            "lands at {lands:?}, the opponent waits at {waiting:?}"
        );
        assert!(dir.x > 0.3, "still up the field: {dir:?}");
    }

    /// From the side of the area, with the plain chip's landing taken, the keeper still keeps
    /// the ball in play: a steeper chip that lands in the field but rolls over the touch line
    /// is a free kick for them by our area.
    #[test]
    fn keeper_clearance_comes_to_rest_inside_the_field() {
        let config = Config::builtin().unwrap();
        let field = Field::default();
        let ctx = test_context(&config, &field);
        let hl = field.half_length;
        let ball = Vec2::new(-hl + 0.34, 1.7);
        let chip = |d: Vec2| crate::physics::ChipBall::kicked(&ctx.ball_params, ball, d, 4.0);
        let waiting = chip(keeper_clearance(&ctx, ball, 4.0, &[])).hops()[0].point;
        // One where the plain chip lands, one in front of the area, one out by the touch line.
        let opponents = [
            waiting,
            Vec2::new(-hl + 2.2, 0.5),
            Vec2::new(-hl + 1.8, 3.0),
        ];
        let dir = keeper_clearance(&ctx, ball, 4.0, &opponents);
        let rest = chip(dir).stop_pos();
        assert!(
            field.contains(rest, -0.3),
            "rests at {rest:?} (dir {dir:?})"
        );
        assert!(dir.x > 0.3, "up the field: {dir:?}");
    }

    /// Our keeper's command with nobody else on the field.
    fn lone_keeper(keeper: &Robot, ball: &Ball) -> RobotCommand {
        let config = Config::builtin().unwrap();
        let field = Field::default();
        let ctx = test_context(&config, &field);
        goalie(&ctx, keeper, Some(ball), &[], &[], &ctx.limits, OUR_KEEPER)
    }

    #[test]
    fn the_keeper_splits_the_angle_and_shuts_the_near_post_from_a_tight_one() {
        let config = Config::default();
        let field = Field::default();
        let ctx = test_context(&config, &field);
        let r = config.robot.radius;
        let hw = field.goal_width / 2.0;
        // The grSim free kick that went in between the near post and our keeper.
        for ball in [
            Vec2::new(-5.81, -2.15),
            Vec2::new(-5.8, -4.3),
            Vec2::new(-5.9, 1.5),
        ] {
            let spot = keeper_spot(&ctx, ball);
            for post in [-hw, hw] {
                let d = (Vec2::new(-field.half_length, post) - ball).normalize();
                let rel = spot - ball;
                let off_line = (rel.x * d.y - rel.y * d.x).abs();
                assert!(
                    off_line < r,
                    "ball {ball:?}: keeper {spot:?} leaves the post at {post} open by {off_line}"
                );
            }
            assert!(spot.y.abs() < hw - r, "{spot:?} in the post");
        }
        // A wide ball (the grSim shot that beat the keeper at the near post): the keeper
        // leaves the same gap to either post's line.
        let ball = Vec2::new(-4.27, 2.11);
        let spot = keeper_spot(&ctx, ball);
        let gap = |post: f32| {
            let d = (Vec2::new(-field.half_length, post) - ball).normalize();
            let rel = spot - ball;
            (rel.x * d.y - rel.y * d.x).abs()
        };
        assert!(
            (gap(hw) - gap(-hw)).abs() < 0.02,
            "{spot:?}: {} / {}",
            gap(hw),
            gap(-hw)
        );
        // A central ball 3 m out: the usual spot, not out at the shooter.
        let spot = keeper_spot(&ctx, Vec2::new(-3.0, 0.2));
        assert!(spot.x < -field.half_length + 0.25, "{spot:?}");
    }

    /// A keeper that runs into a still ball by its area's edge catches it on the dribbler,
    /// moving with it at the keeper's speed: it must go on and clear it, not let go of it as a
    /// fast ball going by (seed 102 at 197 s against `press`: it rolled out to an attacker).
    #[test]
    fn keeper_keeps_clearing_a_ball_it_carries_on_its_dribbler() {
        let config = Config::builtin().unwrap();
        let field = Field::default();
        let ctx = test_context(&config, &field);
        let heading = 1.22f32;
        let forward = Vec2::new(heading.cos(), heading.sin());
        let mut keeper = Robot::at_rest(0, Vec2::new(-4.71, 1.49), heading);
        keeper.vel = forward * 0.75;
        let ball = Ball {
            pos: keeper.pos + forward * ctx.touch_distance(),
            vel: keeper.vel,
            z: 0.0,
            sliding: false,
        };
        assert!(ball.vel.norm() > KEEPER_SLOW_BALL);
        let cmd = lone_keeper(&keeper, &ball);
        assert!(
            cmd.dribbler > 0.0 || cmd.kick.is_some(),
            "the keeper lets go of the ball on its dribbler: {cmd:?}"
        );
    }

    /// A set-piece kicker lined up right behind the ball while its next pass is searched for
    /// stands still, dribbler off; the hold of open play pushes the ball (in a free kick that
    /// push is the kick: our keeper's took 5.4 s, seed 190 against `press`).
    #[test]
    fn a_set_piece_kicker_waiting_for_its_pass_does_not_touch_the_ball() {
        let config = Config::builtin().unwrap();
        let field = Field::default();
        let ctx = test_context(&config, &field);
        let ball = Ball {
            pos: Vec2::new(-3.87, 0.68),
            vel: Vec2::zeros(),
            z: 0.0,
            sliding: false,
        };
        let dir = Vec2::new(1.0, 0.0);
        let robot = Robot::at_rest(0, ball.pos - dir * (ctx.touch_distance() + 0.01), 0.0);
        let push = kick_ball_with_run_up(
            &ctx,
            &robot,
            &ball,
            dir,
            None,
            false,
            &[],
            &ctx.limits,
            RUN_UP,
        );
        assert!(push.vel.x > 0.2 && push.dribbler > 0.0, "{push:?}");
        let wait = wait_to_kick(&ctx, &robot, &ball, dir, &[], &ctx.limits, RUN_UP);
        assert!(
            wait.vel.norm() < 1e-6 && wait.dribbler == 0.0 && wait.kick.is_none(),
            "{wait:?}"
        );
        // On the far side it still walks round to its run-up spot.
        let far = Robot::at_rest(0, ball.pos + dir * 0.3, 0.0);
        let round = wait_to_kick(&ctx, &far, &ball, dir, &[], &ctx.limits, RUN_UP);
        assert!(round.vel.norm() > 0.03 && round.kick.is_none(), "{round:?}");
    }

    /// A save's rebound rolling out of the area, no shot: the keeper goes to meet it instead
    /// of going home while it rolls out to the attackers at the area's edge (seeds 154 at
    /// 132.6 s and 157 at 175.3 s against `press`: a goal each, 3 s later).
    #[test]
    fn keeper_meets_a_rebound_rolling_out_of_the_area() {
        let keeper = Robot::at_rest(0, Vec2::new(-5.6, -0.3), 0.0);
        let ball = Ball {
            pos: Vec2::new(-5.4, -0.25),
            vel: Vec2::new(1.3, 0.05),
            z: 0.0,
            sliding: false,
        };
        let cmd = lone_keeper(&keeper, &ball);
        assert!(
            cmd.vel.x > 0.03 && cmd.dribbler > 0.0,
            "the keeper lets the rebound roll out: {cmd:?}"
        );
    }

    /// A still ball 0.1 m off our area is the keeper's: a field robot cannot line up behind
    /// it without entering the area's clearance (seeds 109 at 29 s and 157 at 177 s against
    /// `press`: it lay there for over a second until an attacker shot from it).
    #[test]
    fn keeper_plays_a_still_ball_just_off_its_area() {
        let field = Field::default();
        let keeper = Robot::at_rest(0, Vec2::new(-5.6, 0.0), 0.0);
        let edge = -field.half_length + field.defense_depth;
        let ball = Ball::at_rest(Vec2::new(edge + 0.1, 0.07));
        let cmd = lone_keeper(&keeper, &ball);
        assert!(cmd.vel.x > 0.03, "the keeper stays home: {cmd:?}");
    }

    #[test]
    fn one_touch_shot_only_when_the_goal_is_open_and_the_turn_small() {
        let config = Config::builtin().unwrap();
        let field = Field::default();
        let ctx = test_context(&config, &field);
        let mut world = World::empty(field);
        let robot = Robot::at_rest(2, Vec2::new(3.0, -0.5), 0.0);
        let rolling = |pos: Vec2, vel: Vec2| Ball {
            pos,
            vel,
            z: 0.0,
            sliding: false,
        };
        // From behind on the left, running on towards the goal's side: a ~40° turn.
        let from_behind = rolling(Vec2::new(1.0, 1.0), Vec2::new(2.4, -1.8));
        let cmd = one_touch_shot(&ctx, &world, &robot, &from_behind, &[], &ctx.limits)
            .expect("a one-touch shot is on");
        assert!(cmd.kick.is_some_and(|k| k.mode == KickMode::Flat));
        // From the goal's side the turn is ~180°: receive instead.
        let from_goal = rolling(Vec2::new(5.0, -0.5), Vec2::new(-3.0, 0.0));
        assert!(one_touch_shot(&ctx, &world, &robot, &from_goal, &[], &ctx.limits).is_none());
        // The goal walled off: no shot to redirect to.
        for (i, y) in [-0.8f32, -0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8]
            .iter()
            .enumerate()
        {
            world
                .theirs
                .push(Robot::at_rest(i as u32, Vec2::new(5.9, *y), 0.0));
        }
        assert!(one_touch_shot(&ctx, &world, &robot, &from_behind, &[], &ctx.limits).is_none());
    }
}
