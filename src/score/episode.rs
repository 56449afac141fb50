//! Pass episodes in a small embedded world: the paper's 4 v 4 passing experiment and the
//! self-play that trains Q.
//!
//! Four attackers only pass (no shots); four defenders only defend. Each decision sweeps the
//! leader's feasible set ([`crate::pass::Sweeper`]), a chooser picks one CACOP from its
//! values, and the pass is played out at the sweep's Δt: the kick gets execution noise
//! (direction and speed), every robot moves with the bang-bang model of `[robot]`/`[opponent]`
//! limits, and whoever's body first touches the rolling (or low enough) ball gets it.
//! Receivers and, when active, defenders see the real ball after a reaction delay and run to
//! their own interception point of it; static defenders stand. Active defenders also mark the
//! attackers between passes (a point 0.4 m goalside-of-ball of the nearest unmarked attacker)
//! and never go for the ball at the leader's feet. The episode ends when the ball is lost, no
//! feasible pass exists, or after `passes` completed passes.

use super::reward::{self, Outcome};
use super::{FeatureVec, replay::Transition};
use crate::config::{Config, KickMode};
use crate::geometry::{Field, Vec2};
use crate::pass::{Cacop, Sweeper};
use crate::physics::ball::{ChipBall, StraightBall};
use crate::physics::bangbang::{Traj2d, time_2d, time_2d_lower_bound};
use crate::physics::intercept::{FieldBounds, intercept, sample_chip, sample_straight};
use crate::world::{Ball, Robot, World};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What the defenders do.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Defenders {
    /// Stand where they are.
    Static,
    /// Intercept every pass they can and mark between passes.
    Active,
}

/// Knobs of the episode world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EpisodeParams {
    pub defenders: Defenders,
    /// Completed passes after which the episode stops.
    pub passes: usize,
    /// Standard deviation of the kick direction (rad).
    pub dir_noise: f32,
    /// Relative standard deviation of the kick speed.
    pub speed_noise: f32,
    /// Time before robots other than the planned receiver react to the kicked ball (s).
    pub reaction: f32,
    /// Time the leader needs to control the ball before the next kick (s); active defenders
    /// mark meanwhile.
    pub control: f32,
    /// Drop CACOPs whose ball passes within an opponent's reach (robot + ball radius) before
    /// the receiver gets it, see [`body_safe`].
    pub body_check: bool,
}

impl EpisodeParams {
    pub fn new(defenders: Defenders) -> Self {
        Self {
            defenders,
            passes: 4,
            dir_noise: 1.0f32.to_radians(),
            speed_noise: 0.03,
            reaction: 0.1,
            control: 0.3,
            body_check: true,
        }
    }
}

/// One decision and how it went.
#[derive(Clone, Debug)]
pub struct Step {
    /// The feasible set's features (all candidates), the chosen one at `chosen`.
    pub candidates: Vec<FeatureVec>,
    pub chosen: usize,
    /// The planned interception point.
    pub planned: Vec2,
    /// Where the ball ended (caught, or where it was when lost).
    pub end: Vec2,
    pub outcome: Outcome,
    /// Why the ball was lost (`None` when received).
    pub loss: Option<Loss>,
    pub reward: f32,
}

/// How a pass was lost.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Loss {
    /// A defender touched it first.
    Intercepted,
    /// It left the field.
    Out,
    /// Our robot would have caught it inside the opponent defense area, where attackers may
    /// not touch it.
    DefenseArea,
    /// Nobody got it within 8 s.
    Timeout,
}

impl Step {
    pub fn features(&self) -> FeatureVec {
        self.candidates[self.chosen]
    }
}

/// A reproducible 4 v 4 start: attackers spread over the field, defenders near them, the ball
/// at the leader (our robot 0).
pub fn random_4v4(seed: u64, field: &Field) -> World {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (hl, hw) = (field.half_length - 0.5, field.half_width - 0.5);
    let mut w = World::empty(field.clone());
    for id in 0..4u32 {
        let p = Vec2::new(rng.random_range(-hl..hl * 0.8), rng.random_range(-hw..hw));
        w.ours.push(Robot::at_rest(id, p, 0.0));
    }
    for id in 0..4u32 {
        // Each defender near an attacker, on the goal side, or anywhere in front of our goal.
        let near = w.ours[rng.random_range(0..4)].pos;
        let p = if rng.random_bool(0.7) {
            near + Vec2::new(rng.random_range(0.3..1.5), rng.random_range(-1.0..1.0))
        } else {
            Vec2::new(rng.random_range(-hl..hl), rng.random_range(-hw..hw))
        };
        let p = Vec2::new(p.x.clamp(-hl, hl), p.y.clamp(-hw, hw));
        w.theirs.push(Robot::at_rest(id, p, std::f32::consts::PI));
    }
    let lead = w.ours[0].pos;
    w.ball = Some(Ball::at_rest(lead + Vec2::new(0.09, 0.0)));
    w
}

/// Plays one episode from `world` with `leader` holding the ball. `choose` gets the feasible
/// set and returns the index to play (it must be in range).
pub fn play(
    config: &Config,
    sweeper: &mut Sweeper,
    mut world: World,
    mut leader: u32,
    params: &EpisodeParams,
    rng: &mut ChaCha8Rng,
    choose: &mut dyn FnMut(&[Cacop], &[FeatureVec], &mut ChaCha8Rng) -> usize,
) -> Vec<Step> {
    let mut steps = Vec::new();
    for _ in 0..params.passes {
        if params.defenders == Defenders::Active {
            mark(config, &mut world, leader, params.control);
        }
        let Ok(result) = sweeper.sweep(&world, leader) else {
            break;
        };
        if result.cacops.is_empty() {
            break;
        }
        let result_cacops: Vec<Cacop> = if params.body_check {
            body_safe(config, &world, result.cacops)
        } else {
            result.cacops
        };
        if result_cacops.is_empty() {
            break;
        }
        let features: Vec<FeatureVec> = result_cacops
            .iter()
            .map(|c| c.features.to_array())
            .collect();
        let chosen = choose(&result_cacops, &features, rng).min(features.len() - 1);
        let cacop = &result_cacops[chosen];
        let (outcome, loss, end, catcher) = execute(config, &mut world, leader, cacop, params, rng);
        let reward = reward::reward(&world.field, end, outcome);
        steps.push(Step {
            candidates: features,
            chosen,
            planned: Vec2::new(cacop.point[0], cacop.point[1]),
            end,
            outcome,
            loss,
            reward,
        });
        if reward::is_terminal(outcome) {
            break;
        }
        // The receiver controls the ball where it caught it; everybody stops.
        leader = catcher;
        for r in world.ours.iter_mut().chain(world.theirs.iter_mut()) {
            r.vel = Vec2::zeros();
        }
        let recv = world.our_robot(leader).map_or(end, |r| r.pos);
        let dir = (end - recv)
            .try_normalize(1e-6)
            .unwrap_or(Vec2::new(1.0, 0.0));
        world.ball = Some(Ball::at_rest(recv + dir * config.robot.kicker_offset));
    }
    steps
}

/// The episode as MDP transitions: the next state's candidates are the next decision's
/// feasible set; losing the ball (or a goal) ends it.
pub fn transitions(steps: &[Step]) -> Vec<Transition> {
    steps
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let done = reward::is_terminal(s.outcome);
            let next = if done {
                Vec::new()
            } else {
                steps
                    .get(i + 1)
                    .map(|n| n.candidates.clone())
                    .unwrap_or_default()
            };
            Transition {
                state: s.features(),
                reward: s.reward,
                next_candidates: next,
                done,
            }
        })
        .collect()
}

/// Active defenders walk towards marking points for `time` seconds.
fn mark(config: &Config, world: &mut World, leader: u32, time: f32) {
    let ball = world.ball.map_or(Vec2::zeros(), |b| b.pos);
    let mut free: Vec<Vec2> = world
        .ours
        .iter()
        .filter(|r| r.id != leader)
        .map(|r| r.pos)
        .collect();
    let lim = config.opponent_limits();
    for d in world.theirs.iter_mut() {
        let Some((i, _)) = free
            .iter()
            .enumerate()
            .map(|(i, p)| (i, (p - d.pos).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
        else {
            break;
        };
        let a = free.swap_remove(i);
        let target = a + (ball - a).try_normalize(1e-6).unwrap_or_default() * 0.4;
        let traj = Traj2d::plan(d.pos, d.vel, target, lim.vel_max, lim.acc_max);
        d.pos = traj.pos(time);
        d.vel = traj.vel(time);
    }
}

/// The CACOPs that stay feasible when opponents need only to touch the ball with their body:
/// the sweep's interception asks an opponent to bring its centre onto the ball, so a defender
/// standing 10 cm from the pass line counts as too slow although the ball runs into it. Here an
/// opponent gets the ball at step j when it can reach the point `reach` short of the ball
/// (bang-bang time) by j·Δt plus the sweep's margin, at any step up to the receiver's.
pub fn body_safe(config: &Config, world: &World, cacops: Vec<Cacop>) -> Vec<Cacop> {
    let params_ball = config.ball_params();
    let origin = world.ball.map_or(Vec2::zeros(), |b| b.pos);
    let dt = config.pass.dt;
    let height = config.robot.height;
    let reach = config.robot.radius + crate::pass::features::BALL_RADIUS;
    let lim = config.opponent_limits();
    let margin = config.pass.margin;
    let bounds = FieldBounds {
        half_length: world.field.half_length,
        half_width: world.field.half_width,
    };
    let mut samples = Vec::new();
    cacops
        .into_iter()
        .filter(|c| {
            let a = c.action;
            match a.mode {
                KickMode::Flat => sample_straight(
                    &StraightBall::kicked(&params_ball, origin, a.dir * a.speed),
                    dt,
                    &bounds,
                    &mut samples,
                ),
                KickMode::Chip => sample_chip(
                    &ChipBall::kicked(&params_ball, origin, a.dir, a.speed),
                    dt,
                    &bounds,
                    height,
                    &mut samples,
                ),
            }
            let upto = (c.k as usize + 1).min(samples.len());
            !samples[..upto].iter().enumerate().any(|(j, s)| {
                s.reachable
                    && world.theirs.iter().any(|d| {
                        let t = j as f32 * dt + margin;
                        let gap = s.pos - d.pos;
                        let dist = gap.norm();
                        if dist <= reach {
                            return true;
                        }
                        let p = s.pos - gap / dist * reach;
                        time_2d_lower_bound(d.pos, d.vel, p, lim.vel_max, lim.acc_max) <= t
                            && time_2d(d.pos, d.vel, p, lim.vel_max, lim.acc_max) <= t
                    })
            })
        })
        .collect()
}

/// Steps between re-aims of the moving robots.
const REPLAN_STEPS: u32 = 3;

fn gauss(rng: &mut ChaCha8Rng) -> f32 {
    // Box–Muller.
    let u1: f32 = rng.random_range(f32::EPSILON..1.0);
    let u2: f32 = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos()
}

enum Flight {
    Flat(StraightBall),
    Chip(ChipBall),
}

impl Flight {
    fn at(&self, t: f32, height: f32) -> (Vec2, bool) {
        match self {
            Flight::Flat(b) => (b.pos(t), true),
            Flight::Chip(b) => {
                let (p, z) = b.pos3(t);
                (p, z <= height)
            }
        }
    }
}

/// Plays one kick: (outcome, where the ball ended, who caught it when ours).
fn execute(
    config: &Config,
    world: &mut World,
    leader: u32,
    cacop: &Cacop,
    params: &EpisodeParams,
    rng: &mut ChaCha8Rng,
) -> (Outcome, Option<Loss>, Vec2, u32) {
    let params_ball = config.ball_params();
    let origin = world.ball.map_or(Vec2::zeros(), |b| b.pos);
    let a = cacop.action;
    let turn = gauss(rng) * params.dir_noise;
    let (s, c) = turn.sin_cos();
    let dir = Vec2::new(a.dir.x * c - a.dir.y * s, a.dir.x * s + a.dir.y * c);
    let speed = (a.speed * (1.0 + gauss(rng) * params.speed_noise)).max(0.1);
    let flight = match a.mode {
        KickMode::Flat => Flight::Flat(StraightBall::kicked(&params_ball, origin, dir * speed)),
        KickMode::Chip => Flight::Chip(ChipBall::kicked(&params_ball, origin, dir, speed)),
    };
    let dt = config.pass.dt;
    let height = config.robot.height;
    let reach = config.robot.radius + crate::pass::features::BALL_RADIUS;
    let bounds = FieldBounds {
        half_length: world.field.half_length,
        half_width: world.field.half_width,
    };
    let planned = Vec2::new(cacop.point[0], cacop.point[1]);
    let (ours_lim, theirs_lim) = (config.robot_limits(), config.opponent_limits());
    // Where each robot runs to: the receiver to the planned point from the start; after the
    // reaction time, everybody who moves to its interception of the real ball.
    let mut targets: Vec<Option<Vec2>> = world
        .ours
        .iter()
        .map(|r| (r.id == cacop.receiver).then_some(planned))
        .collect();
    let mut their_targets: Vec<Option<Vec2>> = vec![None; world.theirs.len()];
    let react_step = (params.reaction / dt).round() as u32;
    let max_steps = (8.0 / dt) as u32;
    let mut samples = Vec::new();
    match &flight {
        Flight::Flat(b) => sample_straight(b, dt, &bounds, &mut samples),
        Flight::Chip(b) => sample_chip(b, dt, &bounds, height, &mut samples),
    }
    for k in 1..=max_steps {
        let t = k as f32 * dt;
        // From the reaction time on, every few steps: the receiver (and a teammate who is the
        // quicker option near the plan) and the active defenders re-aim at their first
        // interception of the real ball from where they are.
        if k >= react_step.max(1) && (k - react_step.max(1)) % REPLAN_STEPS == 0 {
            let from = (k as usize).min(samples.len());
            let rest = &samples[from..];
            for (r, tgt) in world.ours.iter().zip(targets.iter_mut()) {
                if r.id == leader {
                    continue;
                }
                match intercept(rest, dt, r.pos, r.vel, ours_lim.vel_max, ours_lim.acc_max) {
                    Some(i) => {
                        if r.id == cacop.receiver
                            || tgt.is_some()
                            || (i.point - planned).norm() < 1.0
                        {
                            *tgt = Some(i.point);
                        }
                    }
                    // The centre cannot get onto the real ball in time (the kick went off
                    // by a degree or two): the body may still be put into its path, within
                    // reach of the ball, at the first sample it can get to in time.
                    None if r.id == cacop.receiver => {
                        let reach_in = 0.8 * reach;
                        let body = rest
                            .iter()
                            .enumerate()
                            .filter(|(_, s)| s.reachable)
                            .find_map(|(j, s)| {
                                let off = r.pos - s.pos;
                                let d = off.norm();
                                let q = if d > reach_in {
                                    s.pos + off / d * reach_in
                                } else {
                                    r.pos
                                };
                                let t =
                                    time_2d(r.pos, r.vel, q, ours_lim.vel_max, ours_lim.acc_max);
                                (t <= j as f32 * dt).then_some(q)
                            });
                        if body.is_some() {
                            *tgt = body;
                        }
                    }
                    None => {}
                }
            }
            if params.defenders == Defenders::Active {
                for (d, tgt) in world.theirs.iter().zip(their_targets.iter_mut()) {
                    *tgt = intercept(
                        rest,
                        dt,
                        d.pos,
                        d.vel,
                        theirs_lim.vel_max,
                        theirs_lim.acc_max,
                    )
                    .map(|i| i.point);
                }
            }
        }
        for (r, tgt) in world.ours.iter_mut().zip(&targets) {
            if let Some(p) = tgt {
                advance(r, *p, ours_lim.vel_max, ours_lim.acc_max, dt);
            }
        }
        for (d, tgt) in world.theirs.iter_mut().zip(&their_targets) {
            if let Some(p) = tgt {
                advance(d, *p, theirs_lim.vel_max, theirs_lim.acc_max, dt);
            }
        }
        let prev = world.ball.map_or(origin, |b| b.pos);
        let (ball, low) = flight.at(t, height);
        world.ball = Some(Ball::at_rest(ball));
        if !world.field.contains(ball, 0.0) {
            return (Outcome::Lost, Some(Loss::Out), ball, leader);
        }
        if !low {
            continue;
        }
        // Touches along the ball's path this step (no tunnelling); defenders first: a tie is
        // theirs.
        if world
            .theirs
            .iter()
            .any(|d| dist_to_segment(d.pos, prev, ball) <= reach)
        {
            return (Outcome::Lost, Some(Loss::Intercepted), ball, leader);
        }
        // The leader's own body does not catch the ball it just kicked.
        if let Some(r) = world
            .ours
            .iter()
            .filter(|r| r.id != leader || t > 0.5)
            .find(|r| dist_to_segment(r.pos, prev, ball) <= reach)
        {
            if world.field.in_their_defense_area(ball, 0.0) {
                return (Outcome::Lost, Some(Loss::DefenseArea), ball, leader);
            }
            return (Outcome::Received, None, ball, r.id);
        }
    }
    let end = world.ball.map_or(origin, |b| b.pos);
    (Outcome::Lost, Some(Loss::Timeout), end, leader)
}

/// Distance from `p` to the segment `a`–`b`.
fn dist_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t - p).norm()
}

fn advance(r: &mut Robot, target: Vec2, vmax: f32, amax: f32, dt: f32) {
    let traj = Traj2d::plan(r.pos, r.vel, target, vmax, amax);
    r.pos = traj.pos(dt);
    r.vel = traj.vel(dt);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SweepBackend;
    use crate::pass::{ActionGrid, Sweeper};

    fn scene(defender: Vec2) -> World {
        let field = Field::default();
        let mut w = World::empty(field);
        w.ours.push(Robot::at_rest(0, Vec2::new(-2.0, 0.0), 0.0));
        w.ours.push(Robot::at_rest(1, Vec2::new(1.0, 0.0), 0.0));
        w.theirs.push(Robot::at_rest(0, defender, 0.0));
        w.ball = Some(Ball::at_rest(Vec2::new(-1.91, 0.0)));
        w
    }

    #[test]
    fn body_check_drops_passes_that_run_into_a_defender() {
        let mut config = Config::builtin().unwrap();
        // The body check alone: the robust-direction test would drop the pass as well.
        config.pass.robust_directions = false;
        let mut sweeper = Sweeper::with_backend(&config, SweepBackend::Cpu);
        // A defender 8 cm off the straight line to robot 1: its body blocks the direct pass.
        let w = scene(Vec2::new(-0.5, 0.08));
        let all = sweeper.sweep(&w, 0).unwrap().cacops;
        let safe = body_safe(&config, &w, all.clone());
        assert!(safe.len() < all.len(), "{} of {}", safe.len(), all.len());
        // Flat only: a chip flies over the body.
        let through = |c: &Cacop| {
            c.receiver == 1
                && c.action.mode == KickMode::Flat
                && c.action.dir.y.abs() < 0.02
                && c.action.dir.x > 0.0
        };
        assert!(
            all.iter().any(through),
            "the sweep keeps a direct pass past the body"
        );
        assert!(!safe.iter().any(through), "the body check removes it");
        // A kick one grid direction (2.8°) towards the defender is its ball: with
        // robust_directions the sweep itself drops the direct pass.
        let mut robust = Config::builtin().unwrap();
        robust.pass.robust_directions = true;
        let mut sweeper = Sweeper::with_backend(&robust, SweepBackend::Cpu);
        let kept = sweeper.sweep(&w, 0).unwrap().cacops;
        assert!(!kept.iter().any(through), "robust directions drop it");
        assert!(
            kept.iter().any(|c| c.receiver == 1),
            "other passes to 1 stay"
        );
        // Far off the lines it removes only passes towards it; with no opponent, nothing.
        let w = scene(Vec2::new(-0.5, 3.5));
        let all = sweeper.sweep(&w, 0).unwrap().cacops;
        let kept = body_safe(&config, &w, all.clone()).len();
        assert!(
            kept < all.len() && kept * 100 > all.len() * 95,
            "{kept} of {}",
            all.len()
        );
        let mut w = scene(Vec2::new(-0.5, 3.5));
        w.theirs.clear();
        let all = sweeper.sweep(&w, 0).unwrap().cacops;
        assert_eq!(body_safe(&config, &w, all.clone()).len(), all.len());
    }

    #[test]
    fn an_open_pass_is_completed_and_chains_into_transitions() {
        let mut config = Config::builtin().unwrap();
        config.pass.directions = 64;
        config.pass.speeds = 8;
        let grid = ActionGrid::from_config(&config);
        let mut sweeper = Sweeper::with_grid(&config, SweepBackend::Cpu, grid);
        let mut params = EpisodeParams::new(Defenders::Static);
        params.passes = 3;
        params.dir_noise = 0.0;
        params.speed_noise = 0.0;
        let w = scene(Vec2::new(-4.0, 3.5));
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        // Always the quickest pass.
        let steps = play(
            &config,
            &mut sweeper,
            w,
            0,
            &params,
            &mut rng,
            &mut |c, _, _| {
                (0..c.len())
                    .min_by(|&a, &b| c[a].time.total_cmp(&c[b].time))
                    .unwrap()
            },
        );
        assert_eq!(steps.len(), 3, "three passes back and forth");
        assert!(
            steps.iter().all(|s| s.outcome == Outcome::Received),
            "{steps:?}"
        );
        let ts = transitions(&steps);
        assert_eq!(ts.len(), 3);
        assert_eq!(ts[0].next_candidates, steps[1].candidates);
        assert!(!ts[0].done && ts[2].next_candidates.is_empty());
        for (t, s) in ts.iter().zip(&steps) {
            assert_eq!(t.state, s.features());
            assert!((t.reward - reward::threat(&Field::default(), s.end)).abs() < 1e-6);
        }
    }

    #[test]
    fn starts_are_reproducible() {
        let f = Field::default();
        assert_eq!(random_4v4(3, &f), random_4v4(3, &f));
        assert_ne!(random_4v4(3, &f), random_4v4(4, &f));
        let w = random_4v4(3, &f);
        assert_eq!((w.ours.len(), w.theirs.len()), (4, 4));
        assert!(
            w.ours
                .iter()
                .chain(&w.theirs)
                .all(|r| f.contains(r.pos, 0.0))
        );
    }
}
