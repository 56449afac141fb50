//! The ball holder's choice: shoot, pass (the paper's best CACOP), or clear.

use super::motion::{dist_point_segment, dist_segment_segment};
use super::skills::{self, best_shot};
use crate::command::Kick;
use crate::config::{Config, KickMode};
use crate::geometry::Vec2;
use crate::physics::StraightBall;
use crate::world::{Ball, Robot, World};

/// A kick along a direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassKick {
    /// Unit direction of the kick.
    pub dir: Vec2,
    pub kick: Kick,
}

/// What the leader does with the ball.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Decision {
    /// Shoot at `point` on the goal line.
    Shoot { point: Vec2, speed: f32 },
    /// Pass to `receiver`, who meets the ball at `point`.
    Pass {
        receiver: u32,
        point: Vec2,
        kick: PassKick,
    },
    /// Nothing good: chip it away along `dir`.
    Clear { dir: Vec2, speed: f32 },
    /// The pass search for this world is still under way (a tick, on an idle machine): keep
    /// the ball, face `dir`, decide on the next tick.
    Hold { dir: Vec2 },
}

/// A pass planner proposes the best pass from the ball for the leader, with a score that is
/// comparable with [`shot_score`].
pub trait PassPlanner {
    fn best_pass(&mut self, world: &World, leader: u32, config: &Config)
    -> Option<(Decision, f32)>;

    /// `best_pass` had no answer yet because its search is still running (see
    /// `pass::pipeline`): ask again next tick rather than clear the ball.
    fn pending(&self) -> bool {
        false
    }

    /// Blocks until a search under way has finished (benchmarks: the idle time between frames).
    fn wait(&mut self) {}

    /// The feasible set of the last answered search, ranked, for the viewer.
    fn feasible(&self) -> Option<&super::view::ShownFeasible> {
        None
    }
}

/// How good a shot from `from` with this open angle is, on the planners' score scale.
pub fn shot_score(world: &World, from: Vec2, open_angle: f32) -> f32 {
    let dist = (world.field.their_goal() - from).norm();
    open_angle * 8.0 - dist * 0.15
}

/// A shot at the best open point, if the goal is open enough to be worth it.
pub fn shoot_decision(
    world: &World,
    from: Vec2,
    shooter: u32,
    config: &Config,
) -> Option<Decision> {
    let (point, angle) = best_shot(world, from, Some(shooter))?;
    let _ = angle;
    Some(Decision::Shoot {
        point,
        speed: config.kick.flat_max_speed,
    })
}

/// A shot whose open angle (rad) beats the one for its distance (m) to their goal's centre is
/// taken at once, pass or no pass. Halved from (2.5, 0.035), (4.5, 0.07), (6.5, 0.14): against
/// `press`'s wall ours shot 3.5–3.9 times a match with the old ones (the issue asks one a
/// minute), 5.0–5.3 with these. Beyond 6 m (the centre mark and behind it) still 0.14: a
/// leader at the centre mark in play past a formation standing still (the viewer's browser
/// test, no referee) shot at once and never searched a pass. Not from our kickoff at all (see
/// [`decide`]).
const SHOOT_OPEN_ANGLES: [(f32, f32); 4] = [(2.5, 0.0175), (4.5, 0.035), (6.0, 0.07), (6.5, 0.14)];

/// The leader's decision: a clearly open shot wins, else the planner's pass when it beats the
/// shot, else the shot when there is one, else a clearance forward. From our `kickoff` the
/// clearly open shot is not taken: 6 m out past a formation that stands still (and a keeper
/// set on its line) it is no chance.
pub fn decide(
    world: &World,
    leader: &Robot,
    ball: &Ball,
    config: &Config,
    planner: &mut dyn PassPlanner,
    kickoff: bool,
) -> Decision {
    let from = ball.pos;
    let goal_dist = (world.field.their_goal() - from).norm();
    let shot = best_shot(world, from, Some(leader.id));
    if !kickoff
        && let Some((point, angle)) = shot
        && SHOOT_OPEN_ANGLES
            .iter()
            .any(|&(within, open)| goal_dist < within && angle > open)
    {
        return Decision::Shoot {
            point,
            speed: config.kick.flat_max_speed,
        };
    }
    let pass = planner.best_pass(world, leader.id, config);
    if pass.is_none() && planner.pending() {
        let aim = shot.map_or(world.field.their_goal(), |(p, _)| p);
        let dir = aim - from;
        return Decision::Hold {
            dir: skills::unit(dir),
        };
    }
    let shot_value = shot
        .map(|(_, a)| shot_score(world, from, a))
        .filter(|_| goal_dist < 6.0);
    match (pass, shot, shot_value) {
        (Some((p, ps)), _, Some(ss)) if ps >= ss => p,
        (Some((p, _)), _, None) => p,
        (_, Some((point, _)), Some(_)) => Decision::Shoot {
            point,
            speed: config.kick.flat_max_speed,
        },
        _ => clearance(world, leader, ball, config),
    }
}

/// A ball passing this close (m) to a robot's centre hits its body (radius 0.09, the ball's
/// 0.0215, and a little for the kick's error).
pub const BODY_REACH: f32 = 0.09 + 0.0215 + 0.02;
/// The kick leaves this long (s) after the decision: the kicker still lines up.
const KICK_DELAY: f32 = 0.15;
/// Robots are followed along their velocity at most this long (s).
const LANE_LOOKAHEAD: f32 = 0.6;

/// Whether a robot other than `kicker` and `receiver` stands, or walks at its present velocity,
/// in the way of a flat ball kicked from `from` at `speed` to `to`: the sweep counts a robot
/// as an interceptor only once it can bring its centre onto the ball, but a ball that passes
/// within its body's reach ([`BODY_REACH`]) hits it (against `press`, a third of our lost passes
/// hit the presser in front of the ball within 0.05 s of the kick). Teammates count too: a
/// pass deflected off one of ours goes anywhere (once into our own goal). A chip flies over.
pub fn lane_blocked(
    world: &World,
    from: Vec2,
    to: Vec2,
    mode: KickMode,
    speed: f32,
    kicker: u32,
    receiver: u32,
) -> bool {
    if mode == KickMode::Chip {
        return false;
    }
    let d = to - from;
    let len = d.norm();
    if len < 1e-6 {
        return false;
    }
    let u = d / len;
    let mean_speed = (0.8 * speed).max(0.5);
    let others = world.theirs.iter().chain(
        world
            .ours
            .iter()
            .filter(|r| r.id != kicker && r.id != receiver),
    );
    others.into_iter().any(|r| {
        // Where the robot is by the time the ball passes it, walking as it walks now.
        let along = (r.pos - from).dot(&u).clamp(0.0, len);
        let t = (KICK_DELAY + along / mean_speed).min(LANE_LOOKAHEAD);
        dist_segment_segment(r.pos, r.pos + r.vel * t, from, to) < BODY_REACH
    })
}

/// How far along the ground (m) a chip kicked at `speed` flies lower than a robot's top: until
/// the ball's underside rises above `robot.height` it hits a body in its way like a flat ball
/// (about 0.19 m at 4–5 m/s). The whole flight when it never rises that high.
pub fn chip_low_reach(config: &Config, speed: f32) -> f32 {
    let angle = config.ball.chip.angle_deg.to_radians();
    let g = config.ball.chip.gravity;
    let (vh, vz) = (speed * angle.cos(), speed * angle.sin());
    let clear = config.robot.height + crate::ai::skills::BALL_RADIUS;
    let disc = vz * vz - 2.0 * g * clear;
    if disc >= 0.0 && g > 0.0 {
        vh * (vz - disc.sqrt()) / g
    } else {
        f32::MAX
    }
}

/// A ball whose centre passes this close (m) to a robot's centre touches its body (radius 0.09,
/// the ball's 0.0215).
pub const CONTACT_REACH: f32 = 0.09 + 0.0215;
/// How far (m) from the ball [`kick_hits_body`] looks for bodies in a flat kick's way (beyond,
/// [`lane_blocked`] and the shot's open angle judge the lane).
const FLAT_NEAR_PATH: f32 = 0.4;

/// Whether a kick from `from` along the unit vector `dir` runs into a robot's body (either
/// team's, not the `kicker`'s) before it is clear of bodies: a chip before it rises over them
/// ([`chip_low_reach`]), a flat ball within [`FLAT_NEAR_PATH`]. Against `press` a leader chipped
/// into the presser standing against the ball, again and again (six matches: 125 kicks, a third
/// of all our kicks that were not shots; some bounced out or back towards our goal): the sweep
/// counts a robot only once its centre reaches the ball, and a chip was thought to fly over.
/// Bodies level with or behind the ball are never hit: the ball moves away from them. `margin`
/// (m) widens the bodies (for the kick's error).
#[allow(clippy::too_many_arguments)]
pub fn kick_hits_body(
    world: &World,
    config: &Config,
    from: Vec2,
    dir: Vec2,
    mode: KickMode,
    speed: f32,
    kicker: u32,
    margin: f32,
) -> bool {
    let len = match mode {
        KickMode::Chip => chip_low_reach(config, speed).min(FLAT_NEAR_PATH),
        KickMode::Flat => FLAT_NEAR_PATH,
    };
    let to = from + dir * len;
    let others = world
        .theirs
        .iter()
        .chain(world.ours.iter().filter(|r| r.id != kicker));
    others.into_iter().any(|r| {
        (r.pos - from).dot(&dir) > 0.0
            && dist_point_segment(r.pos, from, to) < CONTACT_REACH + margin
    })
}

/// An opponent's centre this close to the ball (m) has it or is about to play it.
pub const CONTESTED_WITHIN: f32 = 0.3;

/// Whether an opponent is at the ball (see [`CONTESTED_WITHIN`]).
pub fn contested(world: &World, ball: &Ball) -> bool {
    world
        .theirs
        .iter()
        .any(|t| (t.pos - ball.pos).norm() < CONTESTED_WITHIN)
}

/// Opponents nearer the ball than this (m) press the leader: it clears the way it faces.
pub const PRESSED_WITHIN: f32 = 1.2;

/// Nothing to pass to and no shot: chip it forward. Unpressed, towards the far half away from
/// the nearest opponent; pressed, the first-time way: the forward direction nearest to the one
/// the leader already comes from, so it kicks before the opponent arrives instead of walking
/// round the ball.
pub fn clearance(world: &World, leader: &Robot, ball: &Ball, config: &Config) -> Decision {
    let from = ball.pos;
    let nearest = world
        .theirs
        .iter()
        .min_by(|a, b| (a.pos - from).norm().total_cmp(&(b.pos - from).norm()));
    let side = match nearest {
        Some(n) if n.pos.y > from.y => -1.0,
        _ => 1.0,
    };
    let aim = Vec2::new(
        world.field.half_length - 1.5,
        side * world.field.half_width * 0.5,
    );
    let angle = (aim - from).y.atan2((aim - from).x);
    let pressed = nearest.is_some_and(|n| (n.pos - from).norm() < PRESSED_WITHIN);
    if pressed {
        return first_time_clearance(world, leader, ball, config);
    }
    let speed = skills::clearance_speed(config);
    let dir = stay_in_field(world, config, from, angle, speed);
    Decision::Clear { dir, speed }
}

/// A chip from the side the leader already comes from: within 70° of straight up the field,
/// as close as possible to its approach, so it kicks without walking round the ball.
fn first_time_clearance(world: &World, leader: &Robot, ball: &Ball, config: &Config) -> Decision {
    let approach = ball.pos - leader.pos;
    let angle = if approach.norm() > 1e-3 {
        approach.y.atan2(approach.x).clamp(-1.2, 1.2)
    } else {
        0.0
    };
    let speed = skills::clearance_speed(config);
    let dir = stay_in_field(world, config, ball.pos, angle, speed);
    Decision::Clear { dir, speed }
}

/// How far inside the lines (m) a cleared ball must come to rest: a ball sent out is a free
/// kick for them.
const CLEAR_IN_FIELD_MARGIN: f32 = 0.3;

/// Whether a chip from `from` along the unit vector `dir` at `speed` comes to rest
/// [`CLEAR_IN_FIELD_MARGIN`] inside the lines.
pub fn chip_rests_in_field(
    world: &World,
    config: &Config,
    from: Vec2,
    dir: Vec2,
    speed: f32,
) -> bool {
    let f = &world.field;
    let rest = crate::physics::ChipBall::kicked(&config.ball_params(), from, dir, speed).stop_pos();
    rest.x.abs() <= f.half_length - CLEAR_IN_FIELD_MARGIN
        && rest.y.abs() <= f.half_width - CLEAR_IN_FIELD_MARGIN
}

/// The direction nearest to `angle`, turned towards straight up the field in steps of about 6°,
/// along which a chip of `speed` from `from` comes to rest inside the field; `angle` itself when
/// none does (a ball in their corner: it goes out whatever we do).
fn stay_in_field(world: &World, config: &Config, from: Vec2, angle: f32, speed: f32) -> Vec2 {
    let along = |a: f32| Vec2::new(a.cos(), a.sin());
    let stays = |a: f32| chip_rests_in_field(world, config, from, along(a), speed);
    const STEPS: usize = 20;
    (0..=STEPS)
        .map(|i| angle * (1.0 - i as f32 / STEPS as f32))
        .find(|a| stays(*a))
        .map_or_else(|| along(angle), along)
}

/// The flat kick speed that makes the ball arrive at distance `d` with about `arrive` m/s
/// (bisection over the two-phase model), capped by the kick limit.
pub fn pass_speed(config: &Config, d: f32, arrive: f32) -> f32 {
    let params = config.ball_params();
    let (mut lo, mut hi) = (config.kick.min_speed, config.kick.flat_max_speed);
    let speed_at = |v0: f32| {
        let b = StraightBall::kicked(&params, Vec2::zeros(), Vec2::new(v0, 0.0));
        b.time_to_distance(d).map_or(0.0, |t| b.speed(t))
    };
    if speed_at(hi) < arrive {
        return hi;
    }
    for _ in 0..24 {
        let mid = 0.5 * (lo + hi);
        if speed_at(mid) < arrive {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// A simple planner: a flat pass straight to a teammate's feet when no opponent is near the
/// line. The feasible-set sweep (`pass::`) replaces it in the real team.
#[derive(Default)]
pub struct LinePassPlanner;

impl PassPlanner for LinePassPlanner {
    fn best_pass(
        &mut self,
        world: &World,
        leader: u32,
        config: &Config,
    ) -> Option<(Decision, f32)> {
        let from = world.ball?.pos;
        let f = &world.field;
        world
            .ours
            .iter()
            .filter(|r| r.id != leader)
            .filter(|r| !f.in_our_defense_area(r.pos, 0.2) && !f.in_their_defense_area(r.pos, 0.2))
            .filter_map(|r| {
                let d = (r.pos - from).norm();
                if !(0.8..7.0).contains(&d) {
                    return None;
                }
                let clear = world
                    .theirs
                    .iter()
                    .all(|t| dist_point_segment(t.pos, from, r.pos) > 0.3 + 0.06 * d);
                if !clear {
                    return None;
                }
                let angle = best_shot(world, r.pos, Some(r.id)).map_or(0.0, |(_, a)| a);
                let score = shot_score(world, r.pos, angle) + 0.1 * (r.pos.x - from.x);
                let dir = (r.pos - from) / d;
                let speed = pass_speed(config, d, 1.5);
                let kick = PassKick {
                    dir,
                    kick: Kick {
                        mode: KickMode::Flat,
                        speed,
                    },
                };
                Some((
                    Decision::Pass {
                        receiver: r.id,
                        point: r.pos,
                        kick,
                    },
                    score,
                ))
            })
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Field;

    fn world() -> World {
        let mut w = World::empty(Field::default());
        w.ball = Some(Ball::at_rest(Vec2::zeros()));
        w.ours.push(Robot::at_rest(1, Vec2::new(-0.11, 0.0), 0.0));
        w.ours.push(Robot::at_rest(2, Vec2::new(3.0, 0.0), 0.0));
        w
    }

    fn blocked(w: &World, mode: KickMode) -> bool {
        lane_blocked(w, Vec2::zeros(), Vec2::new(2.9, 0.0), mode, 4.0, 1, 2)
    }

    #[test]
    fn a_body_beside_the_lane_blocks_a_flat_pass_not_a_chip() {
        let mut w = world();
        assert!(
            !blocked(&w, KickMode::Flat),
            "kicker and receiver do not count"
        );
        w.theirs.push(Robot::at_rest(7, Vec2::new(1.2, 0.1), 0.0));
        assert!(blocked(&w, KickMode::Flat));
        assert!(!blocked(&w, KickMode::Chip));
        w.theirs[0].pos.y = 0.3;
        assert!(!blocked(&w, KickMode::Flat), "0.3 m off: the ball passes");
    }

    #[test]
    fn a_robot_walking_into_the_lane_blocks_it_and_so_does_a_teammate() {
        let mut w = world();
        let mut runner = Robot::at_rest(7, Vec2::new(0.8, 0.6), 0.0);
        runner.vel = Vec2::new(0.0, -2.5);
        w.theirs.push(runner);
        assert!(blocked(&w, KickMode::Flat), "it gets there before the ball");
        w.theirs[0].vel = Vec2::new(0.0, 2.5);
        assert!(!blocked(&w, KickMode::Flat), "walking away");
        w.theirs.clear();
        w.ours.push(Robot::at_rest(3, Vec2::new(2.0, -0.08), 0.0));
        assert!(
            blocked(&w, KickMode::Flat),
            "a teammate in the way deflects it"
        );
    }

    /// A chip hits a body standing at the ball before it rises over it; one beside the ball's
    /// way, level with the ball or behind it, it misses.
    #[test]
    fn a_kick_hits_a_body_at_the_ball_only_in_its_way() {
        let config = Config::builtin().unwrap();
        let low = chip_low_reach(&config, 4.0);
        assert!(
            (0.15..0.25).contains(&low),
            "a 4 m/s chip is low for {low:.3} m"
        );
        let mut w = world();
        w.theirs.push(Robot::at_rest(7, Vec2::new(0.13, 0.0), 0.0));
        let hits = |w: &World, dir: Vec2, mode| {
            kick_hits_body(w, &config, Vec2::zeros(), dir, mode, 4.0, 1, 0.0)
        };
        let along = |deg: f32| Vec2::new(deg.to_radians().cos(), deg.to_radians().sin());
        assert!(
            hits(&w, along(0.0), KickMode::Chip),
            "a chip into the presser"
        );
        assert!(hits(&w, along(0.0), KickMode::Flat));
        assert!(
            hits(&w, along(50.0), KickMode::Chip),
            "50° off still grazes it"
        );
        assert!(!hits(&w, along(70.0), KickMode::Chip), "70° off it passes");
        assert!(!hits(&w, along(180.0), KickMode::Chip), "away from it");
        // 0.6 m ahead: a chip is over it by then, a flat ball beyond the near stretch.
        w.theirs[0].pos = Vec2::new(0.6, 0.0);
        assert!(!hits(&w, along(0.0), KickMode::Chip));
        assert!(!hits(&w, along(0.0), KickMode::Flat));
        // The kicker itself (robot 1, behind the ball) never counts; a teammate ahead does.
        w.theirs.clear();
        w.ours.push(Robot::at_rest(3, Vec2::new(0.12, 0.05), 0.0));
        assert!(hits(&w, along(0.0), KickMode::Chip));
    }

    /// With a narrow gap in a wall (about 0.05 rad open from 4 m) the leader shoots rather
    /// than pass to a teammate with a good shot of its own (before, it passed: it shot from
    /// 4 m only through 0.07 rad); through a gap of a third of that it passes.
    #[test]
    fn a_narrow_open_angle_from_four_metres_is_shot() {
        let config = Config::builtin().unwrap();
        let field = Field::default();
        let goal = field.their_goal();
        let from = goal - Vec2::new(4.0, 0.0);
        let decide_with_gap = |gap: f32| {
            let mut w = World::empty(field);
            let ball = Ball::at_rest(from);
            w.ball = Some(ball);
            let leader = Robot::at_rest(1, from - Vec2::new(0.11, 0.0), 0.0);
            w.ours.push(leader);
            w.ours
                .push(Robot::at_rest(2, Vec2::new(goal.x - 2.0, 2.5), 0.0));
            // A wall 1 m out that leaves `gap` (m) open between two robots' reach.
            let wall_x = goal.x - 1.0;
            let reach = 0.09 + crate::ai::skills::BALL_RADIUS + 0.01;
            for k in 0..6 {
                let y = gap / 2.0 + reach + k as f32 * 0.18;
                w.theirs
                    .push(Robot::at_rest(10 + k, Vec2::new(wall_x, y), 0.0));
                w.theirs
                    .push(Robot::at_rest(20 + k, Vec2::new(wall_x, -y), 0.0));
            }
            decide(&w, &leader, &ball, &config, &mut LinePassPlanner, false)
        };
        // Seen from 3 m before the wall a gap g opens about g · 4 / 3 wide at the goal.
        let open = decide_with_gap(0.16);
        assert!(matches!(open, Decision::Shoot { .. }), "{open:?}");
        let shut = decide_with_gap(0.06);
        assert!(
            matches!(shut, Decision::Pass { receiver: 2, .. }),
            "{shut:?}"
        );
    }

    /// From the centre mark with their goal empty (open beyond 0.14 rad) the leader shoots at
    /// once in open play, but in our kickoff it plays its pass.
    #[test]
    fn a_clearly_open_shot_is_taken_at_once_in_open_play_but_not_in_our_kickoff() {
        let config = Config::builtin().unwrap();
        let field = Field::default();
        let mut w = World::empty(field);
        let ball = Ball::at_rest(Vec2::zeros());
        w.ball = Some(ball);
        let leader = Robot::at_rest(1, Vec2::new(-0.11, 0.0), 0.0);
        w.ours.push(leader);
        w.ours.push(Robot::at_rest(2, Vec2::new(-1.0, 2.0), 0.0));
        let open_play = decide(&w, &leader, &ball, &config, &mut LinePassPlanner, false);
        assert!(matches!(open_play, Decision::Shoot { .. }), "{open_play:?}");
        let kickoff = decide(&w, &leader, &ball, &config, &mut LinePassPlanner, true);
        assert!(
            matches!(kickoff, Decision::Pass { receiver: 2, .. }),
            "{kickoff:?}"
        );
    }
}
