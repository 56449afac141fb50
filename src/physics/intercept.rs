//! First interception of a sampled ball path (the paper's definition).
//!
//! The ball path is sampled at P_k = P(k·dt), k = 0, 1, ...; a robot intercepts at the first k
//! with T_k ≤ k·dt, where T_k = [`time_2d`] from the robot's position and velocity to P_k.
//!
//! Conventions (kept simple on purpose, the shader does the same): the robot's target is the
//! ball centre itself (no kicker offset, no robot radius), the robot must arrive at rest, and a
//! chip sample only counts while the ball is at or below the robot's height.

use super::Vec2;
use super::ball::{ChipBall, StraightBall};
use super::bangbang::{time_2d, time_2d_at_most, time_2d_lower_bound};

/// Cap on the samples of one path (18 min at 60 Hz): keeps a degenerate `dt` or a ball that
/// crawls for hours from filling memory.
pub const MAX_SAMPLES: usize = 1 << 16;

/// A predicted interception.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interception {
    /// Sample index.
    pub k: u32,
    /// k·dt (s).
    pub time: f32,
    /// Where the robot meets the ball (the ball centre).
    pub point: Vec2,
}

/// The playing area, inside the field lines, centred on the origin.
#[derive(Clone, Copy, Debug)]
pub struct FieldBounds {
    pub half_length: f32,
    pub half_width: f32,
}

impl FieldBounds {
    /// The Division A field: 12 × 9 m.
    pub const DIVISION_A: Self = Self {
        half_length: 6.0,
        half_width: 4.5,
    };

    /// Whether `p` lies inside (or on) the lines.
    #[inline]
    pub fn contains(&self, p: Vec2) -> bool {
        p.x.abs() <= self.half_length && p.y.abs() <= self.half_width
    }
}

/// One sample of a ball path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallSample {
    pub pos: Vec2,
    /// False while a chip is above robot height.
    pub reachable: bool,
    /// True only on the last sample of a path whose ball came to rest inside the field: the
    /// ball stays there, so it can be reached after the last step too (see [`intercept`]).
    pub at_rest: bool,
}

impl BallSample {
    /// A sample of a moving ball.
    pub fn new(pos: Vec2, reachable: bool) -> Self {
        Self {
            pos,
            reachable,
            at_rest: false,
        }
    }
}

/// Samples `at(t) = (position, reachable)` at i·dt until the ball rests or leaves `bounds`.
fn sample_with(
    dt: f32,
    stop_time: f32,
    bounds: &FieldBounds,
    out: &mut Vec<BallSample>,
    at: impl Fn(f32) -> (Vec2, bool),
) {
    out.clear();
    // A bad dt (0, negative, NaN) would never reach the stop time: sample the start only.
    let n = if dt > 0.0 && dt.is_finite() {
        MAX_SAMPLES
    } else {
        1
    };
    for i in 0..n {
        let t = i as f32 * dt.max(0.0);
        let (pos, reachable) = at(t);
        if !bounds.contains(pos) {
            return;
        }
        let at_rest = t >= stop_time;
        out.push(BallSample {
            pos,
            reachable,
            at_rest,
        });
        if at_rest {
            return;
        }
    }
}

/// Samples P_0..P_n of a straight ball at i·dt into `out` (cleared first; no allocation once its
/// capacity suffices). Stops after the step where the ball is at rest (that sample is last, with
/// `at_rest`) or before the first step outside `bounds`.
pub fn sample_straight(
    ball: &StraightBall,
    dt: f32,
    bounds: &FieldBounds,
    out: &mut Vec<BallSample>,
) {
    sample_with(dt, ball.stop_time(), bounds, out, |t| (ball.pos(t), true));
}

/// Samples a chip ball like [`sample_straight`]; a sample is `reachable` when the ball is at or
/// below `robot_height`. The stopping rule looks at the ground position only (a chip that flies
/// over the line ends the path).
pub fn sample_chip(
    ball: &ChipBall,
    dt: f32,
    bounds: &FieldBounds,
    robot_height: f32,
    out: &mut Vec<BallSample>,
) {
    sample_with(dt, ball.stop_time(), bounds, out, |t| {
        let (p, z) = ball.pos3(t);
        (p, z <= robot_height)
    });
}

/// The first interception: the first reachable k with T_k ≤ k·dt (T_k = [`time_2d`] from the
/// robot to P_k, target = the ball centre, arriving at rest).
///
/// If no step qualifies and the path ends with the ball at rest (`at_rest`), the robot gets the
/// ball where it lies, at k = ceil(T_rest / dt). `None`: no interception inside the field.
///
/// Each step is first screened with [`time_2d_lower_bound`], which is cheaper and never larger
/// than T_k, so the answer is the same as testing every step exactly.
pub fn intercept(
    samples: &[BallSample],
    dt: f32,
    robot_pos: Vec2,
    robot_vel: Vec2,
    vmax: f32,
    amax: f32,
) -> Option<Interception> {
    for (k, s) in samples.iter().enumerate() {
        let tk = k as f32 * dt;
        if !s.reachable || time_2d_lower_bound(robot_pos, robot_vel, s.pos, vmax, amax) > tk {
            continue;
        }
        if time_2d_at_most(robot_pos, robot_vel, s.pos, vmax, amax, tk) {
            return Some(Interception {
                k: k as u32,
                time: tk,
                point: s.pos,
            });
        }
    }
    let last = samples.last()?;
    if !(last.at_rest && last.reachable) {
        return None;
    }
    let t = time_2d(robot_pos, robot_vel, last.pos, vmax, amax);
    let k = rest_step(t, dt, (samples.len() - 1) as u32);
    Some(Interception {
        k,
        time: k as f32 * dt,
        point: last.pos,
    })
}

/// The step at which a robot that needs `t` to reach the ball at rest gets it: the first step
/// k (at least `k_rest`, the rest sample's) with k·dt ≥ t, as [`intercept`] computes it. Never
/// falls as `t` grows (the division and `ceil` are monotone, and so is the correction), so
/// bounds on `t` that give the same step give the step of every `t` between them.
#[inline]
pub fn rest_step(t: f32, dt: f32, k_rest: u32) -> u32 {
    // `as` saturates, so a zero dt gives u32::MAX rather than a panic.
    let mut k = ceil_u32(t / dt).max(k_rest);
    if (k as f32) * dt < t {
        k = k.saturating_add(1);
    }
    k
}

/// `x.ceil() as u32` (saturating, NaN to 0) without `ceil`, which is a library call on
/// x86-64 CPUs without SSE4.1: the truncation, plus one where it fell short. Exact: below
/// 2^24 the truncation converts back exactly, and above it every float is an integer.
#[inline]
pub fn ceil_u32(x: f32) -> u32 {
    let t = x as u32;
    if (t as f32) < x {
        t.saturating_add(1)
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::BallParams;

    #[test]
    fn robot_on_the_path_intercepts_at_once() {
        let p = BallParams::default();
        let ball = StraightBall::kicked(&p, Vec2::new(-2.0, 0.0), Vec2::new(1.0, 0.0));
        let mut s = Vec::new();
        sample_straight(&ball, 1.0 / 60.0, &FieldBounds::DIVISION_A, &mut s);
        let r = Vec2::new(-1.9, 0.0);
        let i = intercept(&s, 1.0 / 60.0, r, Vec2::zeros(), 3.0, 4.5).unwrap();
        assert!(i.k <= 8, "{i:?}");
        assert!(s.last().unwrap().at_rest);
    }

    #[test]
    fn ball_leaving_the_field_is_cut_off() {
        let p = BallParams::default();
        let ball = StraightBall::kicked(&p, Vec2::new(5.0, 0.0), Vec2::new(6.0, 0.0));
        let mut s = Vec::new();
        sample_straight(&ball, 1.0 / 60.0, &FieldBounds::DIVISION_A, &mut s);
        assert!(!s.last().unwrap().at_rest);
        assert!(s.iter().all(|b| b.pos.x <= 6.0));
        let far = Vec2::new(-5.0, 4.0);
        assert_eq!(
            intercept(&s, 1.0 / 60.0, far, Vec2::zeros(), 3.0, 4.5),
            None
        );
    }

    #[test]
    fn ceil_u32_is_ceil_as_u32() {
        let mut cases = vec![
            0.0f32,
            -0.0,
            -0.5,
            -1e30,
            0.5,
            1.0,
            1.0f32.next_up(),
            1.0f32.next_down(),
            16_777_215.5,
            16_777_216.0,
            16_777_218.0,
            4_294_967_040.0,
            4_294_967_296.0,
            1e30,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            f32::MIN_POSITIVE,
        ];
        let mut s = 12_345u32;
        for _ in 0..100_000 {
            s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            cases.push(f32::from_bits(s));
            cases.push((s >> 8) as f32 / 1024.0);
        }
        for x in cases {
            assert_eq!(ceil_u32(x), x.ceil() as u32, "{x:e}");
        }
    }

    #[test]
    fn rest_point_is_reached_late() {
        let p = BallParams::default();
        let ball = StraightBall::kicked(&p, Vec2::new(0.0, 0.0), Vec2::new(0.5, 0.0));
        let mut s = Vec::new();
        sample_straight(&ball, 1.0 / 60.0, &FieldBounds::DIVISION_A, &mut s);
        let r = Vec2::new(-5.5, -4.0);
        let i = intercept(&s, 1.0 / 60.0, r, Vec2::zeros(), 3.0, 4.5).unwrap();
        let t = time_2d(r, Vec2::zeros(), ball.stop_pos(), 3.0, 4.5);
        assert_eq!(i.point, s.last().unwrap().pos);
        assert!(i.time >= t && i.time < t + 1.0 / 60.0 + 1e-5);
        assert!(i.k as usize >= s.len());
    }

    #[test]
    fn bad_dt_does_not_hang() {
        let p = BallParams::default();
        let ball = StraightBall::kicked(&p, Vec2::zeros(), Vec2::new(1.0, 0.0));
        let mut s = Vec::new();
        for dt in [0.0, -1.0, f32::NAN] {
            sample_straight(&ball, dt, &FieldBounds::DIVISION_A, &mut s);
            assert_eq!(s.len(), 1);
        }
    }
}
