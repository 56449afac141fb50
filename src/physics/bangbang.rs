//! Time-optimal bang-bang robot motion.
//!
//! 1D: the minimal time from (x0, v0) to x1 at rest with |v| ≤ vmax, |a| ≤ amax, in closed form.
//! 2D: Purwin & D'Andrea / Kalmár-Nagy: the axes get the limits scaled by cos α (x) and sin α (y),
//! and α is chosen so that both axes finish together. Each axis is then an independent 1D
//! problem. The motion obeys |a| ≤ amax, and |v| ≤ vmax when each axis starts within its share
//! (an axis that starts faster than its share brakes down to it at its share of amax). It is
//! near-optimal, not the optimum of the circle-constrained problem (which has no closed form).
//! α is the global minimiser of max(Tx, Ty), found without trigonometry (see `solve_alpha`).

use super::Vec2;
use serde::{Deserialize, Serialize};

/// Robot motion limits. `Default` = the values the team plans with.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotLimits {
    /// Maximal translational speed (m/s).
    pub vel_max: f32,
    /// Maximal translational acceleration (m/s²).
    pub acc_max: f32,
    /// Maximal angular speed (rad/s).
    pub vel_max_w: f32,
    /// Maximal angular acceleration (rad/s²).
    pub acc_max_w: f32,
    /// Robot radius (m).
    pub radius: f32,
}

impl Default for RobotLimits {
    fn default() -> Self {
        Self {
            vel_max: 3.0,
            acc_max: 4.5,
            vel_max_w: 15.0,
            acc_max_w: 15.0,
            radius: 0.09,
        }
    }
}

impl RobotLimits {
    /// Checks that every limit is finite and positive; the error names the bad field.
    ///
    /// The planners divide by the limits, so values from files must pass through here.
    pub fn validate(&self) -> Result<(), String> {
        let fields = [
            ("vel_max", self.vel_max),
            ("acc_max", self.acc_max),
            ("vel_max_w", self.vel_max_w),
            ("acc_max_w", self.acc_max_w),
            ("radius", self.radius),
        ];
        for (name, v) in fields {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v}: must be finite and > 0"));
            }
        }
        Ok(())
    }
}

/// Time to cover `d ≥ 0` starting at speed `u ≥ 0` towards the target, where braking at once
/// would not overshoot (u²/2a ≤ d): accelerate (or decelerate when u > vmax), cruise, brake.
/// `inv_a` = 1 / `amax`.
///
/// Branch-light: the trapezoid formula with |vmax − u| covers both u ≤ vmax and u > vmax.
#[inline(always)]
fn time_forward(d: f32, u: f32, vmax: f32, amax: f32, inv_a: f32) -> f32 {
    let peak2 = amax * d + 0.5 * u * u;
    if peak2 <= vmax * vmax {
        // Triangle: accelerate to the peak speed, brake.
        (2.0 * peak2.sqrt() - u) * inv_a
    } else {
        let cruise = d - ((vmax * vmax - u * u).abs() + vmax * vmax) * (0.5 * inv_a);
        ((vmax - u).abs() + vmax) * inv_a + cruise.max(0.0) / vmax
    }
}

/// Minimal time from velocity `v0` to cover the signed distance `dx` and end at rest, with
/// |v| ≤ `vmax`, |a| ≤ `amax` (both > 0).
///
/// Handles v0 > vmax (brake down first), moving away from the target, overshoot (brake, come
/// back) and `dx = 0` with v0 ≠ 0. Closed form, no allocation: this is the inner loop of
/// [`time_2d`]. One reciprocal of `amax` serves every division by it (at most one other
/// division remains): the α search's steps depend on each other, so division latency is
/// what it waits for.
#[inline]
pub fn time_1d(dx: f32, v0: f32, vmax: f32, amax: f32) -> f32 {
    // Mirror so that the target lies ahead (d ≥ 0).
    let (d, u) = if dx < 0.0 { (-dx, -v0) } else { (dx, v0) };
    let inv_a = 1.0 / amax;
    let brake = u * u * (0.5 * inv_a);
    if u < 0.0 || brake > d {
        // Moving away, or too fast to stop in time: brake to rest, then go rest to rest.
        let rest = (d - u.signum() * brake).abs();
        u.abs() * inv_a + time_forward(rest, 0.0, vmax, amax, inv_a)
    } else {
        time_forward(d, u, vmax, amax, inv_a)
    }
}

/// The most constant-acceleration phases a [`Traj1d`] needs: brake, accelerate, cruise, brake.
const MAX_PHASES: usize = 4;

/// A time-optimal 1D trajectory: up to four constant-acceleration phases, then rest at the target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Traj1d {
    n: usize,
    /// End time of each phase (cumulative).
    t_end: [f32; MAX_PHASES],
    acc: [f32; MAX_PHASES],
    /// Position and velocity at the start of each phase.
    x_start: [f32; MAX_PHASES],
    v_start: [f32; MAX_PHASES],
    x1: f32,
}

/// Phases (duration, acceleration) being collected by [`Traj1d::plan`].
struct Phases {
    n: usize,
    dur: [f32; MAX_PHASES],
    acc: [f32; MAX_PHASES],
}

impl Phases {
    fn push(&mut self, dur: f32, acc: f32) {
        if dur > 0.0 && self.n < MAX_PHASES {
            self.dur[self.n] = dur;
            self.acc[self.n] = acc;
            self.n += 1;
        }
    }

    /// The phases of [`time_forward`]: `sign` = +1 for motion towards +x.
    fn forward(&mut self, d: f32, u: f32, vmax: f32, amax: f32, sign: f32) {
        let peak2 = amax * d + 0.5 * u * u;
        if peak2 <= vmax * vmax {
            let peak = peak2.sqrt();
            self.push((peak - u) / amax, sign * amax);
            self.push(peak / amax, -sign * amax);
        } else {
            let cruise = d - ((vmax * vmax - u * u).abs() + vmax * vmax) / (2.0 * amax);
            let first = if u <= vmax { amax } else { -amax };
            self.push((vmax - u).abs() / amax, sign * first);
            self.push(cruise.max(0.0) / vmax, 0.0);
            self.push(vmax / amax, -sign * amax);
        }
    }
}

impl Traj1d {
    /// Plans the time-optimal motion from (x0, v0) to x1 at rest (same cases as [`time_1d`]).
    pub fn plan(x0: f32, v0: f32, x1: f32, vmax: f32, amax: f32) -> Self {
        let dx = x1 - x0;
        let s = if dx < 0.0 { -1.0 } else { 1.0 };
        let (d, u) = (s * dx, s * v0);
        let mut ph = Phases {
            n: 0,
            dur: [0.0; MAX_PHASES],
            acc: [0.0; MAX_PHASES],
        };
        if d > 0.0 || u != 0.0 {
            let brake = u * u / (2.0 * amax);
            if u < 0.0 || brake > d {
                ph.push(u.abs() / amax, -u.signum() * s * amax);
                let rest = d - u.signum() * brake;
                ph.forward(rest.abs(), 0.0, vmax, amax, s * rest.signum());
            } else {
                ph.forward(d, u, vmax, amax, s);
            }
        }
        let mut traj = Self {
            n: ph.n,
            t_end: [0.0; MAX_PHASES],
            acc: [0.0; MAX_PHASES],
            x_start: [x1; MAX_PHASES],
            v_start: [0.0; MAX_PHASES],
            x1,
        };
        let (mut t, mut x, mut v) = (0.0, x0, v0);
        for i in 0..ph.n {
            let (dt, a) = (ph.dur[i], ph.acc[i]);
            traj.x_start[i] = x;
            traj.v_start[i] = v;
            traj.acc[i] = a;
            t += dt;
            traj.t_end[i] = t;
            x += dt * (v + 0.5 * a * dt);
            v += a * dt;
        }
        traj
    }

    /// Total duration (s).
    pub fn duration(&self) -> f32 {
        if self.n == 0 {
            0.0
        } else {
            self.t_end[self.n - 1]
        }
    }

    /// The phase at time `t` and the time since its start; `None` once the motion is over.
    #[inline]
    fn phase(&self, t: f32) -> Option<(usize, f32)> {
        let i = (0..self.n).find(|&i| t < self.t_end[i])?;
        let start = if i == 0 { 0.0 } else { self.t_end[i - 1] };
        Some((i, (t - start).max(0.0)))
    }

    /// Position at time `t` (the target once the motion is over).
    pub fn pos(&self, t: f32) -> f32 {
        match self.phase(t.max(0.0)) {
            Some((i, tau)) => self.x_start[i] + tau * (self.v_start[i] + 0.5 * self.acc[i] * tau),
            None => self.x1,
        }
    }

    /// Velocity at time `t` (0 once the motion is over).
    pub fn vel(&self, t: f32) -> f32 {
        match self.phase(t.max(0.0)) {
            Some((i, tau)) => self.v_start[i] + self.acc[i] * tau,
            None => 0.0,
        }
    }

    /// Acceleration at time `t` (0 once the motion is over).
    pub fn acc(&self, t: f32) -> f32 {
        match self.phase(t.max(0.0)) {
            Some((i, _)) => self.acc[i],
            None => 0.0,
        }
    }
}

/// Stop the α search once the two axis times differ by less than this (s). The returned time
/// then exceeds the best time of its monotone interval by at most this much (and is never
/// below): no split the search could evaluate beats [`time_2d`] by more.
const ALPHA_TOL: f32 = 1e-4;
/// Regula-falsi steps of one crossing search; after them it bisects the floats' bit patterns,
/// which brings any bracket in [0, 1] down to two adjacent floats within 30 more steps (the
/// bit patterns of floats in [0, 1] are below 2^30). So every search ends on one of its
/// proper stops, and [`time_2d`]'s guarantee holds (see [`cross`]).
const ALPHA_FALSI_STEPS: usize = 16;
/// A loop bound only: [`ALPHA_FALSI_STEPS`] + 30 evaluations always end the search first.
const ALPHA_MAX_ITER: usize = ALPHA_FALSI_STEPS + 32;

/// Where one axis' time stops being monotone in its share k of the limits (k = cos α for x,
/// sin α for y).
///
/// An axis that moves towards its target faster than its share k·vmax must brake down to it at
/// k·amax; a *smaller* share brakes more gently and so stays fast for longer. For such an axis
/// (u > 0 towards the target, d > u·vmax/amax) the time falls with k up to k_b = u²/(2 amax d)
/// (braking exactly onto the target), rises up to k* = u²/(u vmax + amax d), and falls again
/// after. Elsewhere it never rises with k. Returns (k_b, k*) where that window exists.
#[inline]
fn axis_window(d: f32, v: f32, vmax: f32, amax: f32) -> Option<(f32, f32)> {
    let (d, u) = if d < 0.0 { (-d, -v) } else { (d, v) };
    if u <= 0.0 || d * amax <= u * vmax {
        return None;
    }
    let kb = u * u / (2.0 * amax * d);
    (kb < 1.0).then(|| (kb, (u * u / (u * vmax + amax * d)).min(1.0)))
}

/// Axis times at c = cos α and s = sin α, for axes that both have something to do: a zero
/// share (c or s rounded to 0) means never (∞, not the NaN that `time_1d` would give, which
/// `f32::max` would silently drop).
#[inline(always)]
fn axis_times(d: Vec2, v: Vec2, vmax: f32, amax: f32, c: f32, s: f32) -> (f32, f32) {
    #[cfg(test)]
    tests::EVALS.with(|e| e.set(e.get() + 1));
    let share = |dx: f32, v0: f32, k: f32| {
        if k > 0.0 {
            time_1d(dx, v0, vmax * k, amax * k)
        } else {
            f32::INFINITY
        }
    };
    (share(d.x, v.x, c), share(d.y, v.y, s))
}

/// Best (time, cos α, sin α) seen so far.
#[derive(Clone, Copy)]
struct Best {
    t: f32,
    c: f32,
    s: f32,
}

impl Best {
    #[inline(always)]
    fn offer(&mut self, t: f32, c: f32, s: f32) {
        if t < self.t {
            *self = Self { t, c, s };
        }
    }
}

/// Shares at a window's braking point are nudged up by this factor: there the axis brakes
/// exactly onto its target, and its time has a square-root singularity on the overshoot side
/// (a return trip of 2·sqrt(overshoot/a)), so rounding must fall on the braking side.
const BRAKE_POINT_NUDGE: f32 = 1.0 + 2e-6;

/// What an α search is run for.
#[derive(Clone, Copy)]
enum Goal {
    /// The best time ([`time_2d`]).
    Optimum,
    /// Only whether the best time is at most this ([`time_2d_at_most`]): the search stops as
    /// soon as that is settled either way.
    AtMost(f32),
}

/// A lower bound on the times a search may still offer, shrunk against f32 rounding: the
/// evaluated axis times are monotone only up to rounding, and the nudged braking points leave
/// a sliver of the next monotone piece inside an interval (see [`BRAKE_POINT_NUDGE`]).
#[inline(always)]
fn settled_floor(floor: f32) -> f32 {
    floor * (1.0 - 1e-5) - 1e-5
}

/// Whether `goal` is already settled: an offer at most its time was made, or nothing the
/// search may still evaluate (each offer ≥ `floor`) can be.
#[inline(always)]
fn settled(goal: Goal, best: &Best, floor: f32) -> bool {
    match goal {
        Goal::Optimum => false,
        Goal::AtMost(t) => best.t <= t || settled_floor(floor) > t,
    }
}

/// Finds where g(c) = Tx − Ty changes sign in (a, b), g(a) and g(b) of opposite signs (±∞ at
/// c = 0 and 1), starting at `c`; every evaluated max(Tx, Ty) is offered to `best`. Each end
/// comes with its axis times (Tx, Ty), which bound every later offer from below (both are
/// monotone on the interval).
///
/// Anderson–Björck regula falsi while both ends are finite. While one is infinite (the search
/// has stayed on one side of the crossing), the secant through the last two evaluations, else
/// a scale-invariant step (as if each time were inversely proportional to its share); that
/// step alone converges only linearly for a moving robot (g halves per evaluation), the
/// secant superlinearly. Bisection is the safeguard; after
/// [`ALPHA_FALSI_STEPS`] it bisects the bit patterns of the ends. It stops only where
/// |g| ≤ [`ALPHA_TOL`] (then no split of the interval beats the offer by more than that) or
/// where no float lies between the ends (then both were offered, and nothing lies between):
/// this is [`time_2d`]'s guarantee, which `time_2d_decide`'s "yes" rests on.
///
/// With [`Goal::AtMost`], returns true once the goal is settled; `later` bounds every offer
/// the caller may still make after this search, so a "no" may only be given when it too is
/// too late. The sequence of evaluations up to that point is the same as for
/// [`Goal::Optimum`], so the answer is exactly `solve_alpha(..).2 <= t`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn cross(
    d: Vec2,
    v: Vec2,
    vmax: f32,
    amax: f32,
    (mut a, mut ga, mut ta): (f32, f32, (f32, f32)),
    (mut b, mut gb, mut tb): (f32, f32, (f32, f32)),
    mut c: f32,
    best: &mut Best,
    goal: Goal,
    later: f32,
) -> bool {
    let mut last = 0i8;
    // The previous evaluation (c, g), for the secant; none before the first.
    let mut prev = (f32::NAN, f32::NAN);
    for step in 0..ALPHA_MAX_ITER {
        let s = (1.0 - c * c).max(0.0).sqrt();
        let (tx, ty) = axis_times(d, v, vmax, amax, c, s);
        best.offer(tx.max(ty), c, s);
        let g = tx - ty;
        if g.abs() <= ALPHA_TOL || !g.is_finite() {
            return settled(goal, best, later);
        }
        let (c_prev, g_prev) = std::mem::replace(&mut prev, (c, g));
        // Replace the end with the same sign. When the same end is replaced twice in a row,
        // the stale end's value is scaled (Anderson–Björck: by 1 − g/g_replaced, else by ½ as
        // Illinois does), which needs ≈ 14 % fewer evaluations than Illinois' plain ½.
        if (g > 0.0) == (ga > 0.0) {
            if last == 1 {
                let m = 1.0 - g / ga;
                gb *= if m > 0.0 { m } else { 0.5 };
            }
            a = c;
            ga = g;
            ta = (tx, ty);
            last = 1;
        } else {
            if last == -1 {
                let m = 1.0 - g / gb;
                ga *= if m > 0.0 { m } else { 0.5 };
            }
            b = c;
            gb = g;
            tb = (tx, ty);
            last = -1;
        }
        // No float lies between the ends: both were offered, and nothing between is left.
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        let gap = hi.to_bits().saturating_sub(lo.to_bits());
        if gap <= 1 {
            return settled(goal, best, later);
        }
        let floor = ta.0.min(tb.0).max(ta.1.min(tb.1));
        if settled(goal, best, floor.min(later)) {
            return true;
        }
        c = if step >= ALPHA_FALSI_STEPS {
            // Bisection of the bit patterns (ordered like the values for floats ≥ 0).
            f32::from_bits(lo.to_bits() + gap / 2)
        } else {
            let inside = |x: f32| x > lo && x < hi;
            if ga.is_finite() && gb.is_finite() {
                let next = a + ga * (b - a) / (ga - gb);
                if inside(next) { next } else { 0.5 * (lo + hi) }
            } else {
                // NaN without a previous evaluation (or with g = g_prev): not inside.
                let secant = c - g * (c - c_prev) / (g - g_prev);
                if inside(secant) {
                    secant
                } else {
                    let (kx, ky) = (tx * c, ty * s);
                    let scaled = kx / (kx * kx + ky * ky).sqrt();
                    if inside(scaled) {
                        scaled
                    } else {
                        0.5 * (lo + hi)
                    }
                }
            }
        };
    }
    settled(goal, best, later)
}

/// The α split of [`time_2d`]: (cos α, sin α, time) minimising max(Tx, Ty).
///
/// Works in c = cos α (s = sqrt(1 − c²): no sin/cos). [`axis_window`] cuts (0, 1) into at most
/// five intervals on which Tx and Ty are each monotone; on each, the minimum of max(Tx, Ty) is at
/// a sign change of g = Tx − Ty or at an end. In the common case (no window) that is one
/// crossing search seeded with the direction from the braking point (exact for a robot at rest).
///
/// With [`Goal::AtMost`] the search may stop early (see [`cross`]); the time returned is then
/// only the best found so far, on the right side of the goal's bound.
#[inline(always)]
fn solve_alpha(d: Vec2, v: Vec2, vmax: f32, amax: f32, goal: Goal) -> (f32, f32, f32) {
    let x_idle = d.x == 0.0 && v.x == 0.0;
    let y_idle = d.y == 0.0 && v.y == 0.0;
    if x_idle && y_idle {
        return (
            std::f32::consts::FRAC_1_SQRT_2,
            std::f32::consts::FRAC_1_SQRT_2,
            0.0,
        );
    }
    if x_idle {
        return (0.0, 1.0, time_1d(d.y, v.y, vmax, amax));
    }
    if y_idle {
        return (1.0, 0.0, time_1d(d.x, v.x, vmax, amax));
    }
    // Breakpoints as exact (c, s) pairs: x's window in c, y's in s.
    let mut pts = [(0.0f32, 1.0f32); 6];
    let mut n = 1;
    let mut add = |c: f32, s: f32| {
        // A breakpoint that rounds onto an end is that end.
        if c > 0.0 && s > 0.0 && c < 1.0 {
            pts[n] = (c, s);
            n += 1;
        }
    };
    let other = |k: f32| (1.0 - k * k).max(0.0).sqrt();
    if let Some((kb, ks)) = axis_window(d.x, v.x, vmax, amax) {
        let kb = (kb * BRAKE_POINT_NUDGE).min(ks);
        add(kb, other(kb));
        add(ks, other(ks));
    }
    if let Some((kb, ks)) = axis_window(d.y, v.y, vmax, amax) {
        let kb = (kb * BRAKE_POINT_NUDGE).min(ks);
        add(other(kb), kb);
        add(other(ks), ks);
    }
    let mut best = Best {
        t: f32::INFINITY,
        c: 0.5,
        s: other(0.5),
    };
    if n == 1 {
        let seed = braking_seed(d, v, amax).clamp(1e-3, 1.0 - 1e-6);
        // The ends' axis times (one axis with no share never arrives, the other has the full
        // limits) bound the search from below; only a decision needs them.
        let (t0, t1) = match goal {
            Goal::Optimum => ((f32::INFINITY, 0.0), (0.0, f32::INFINITY)),
            Goal::AtMost(_) => (
                (f32::INFINITY, time_1d(d.y, v.y, vmax, amax)),
                (time_1d(d.x, v.x, vmax, amax), f32::INFINITY),
            ),
        };
        if settled(goal, &best, t0.1.max(t1.0)) {
            return (best.c, best.s, best.t);
        }
        cross(
            d,
            v,
            vmax,
            amax,
            (0.0, f32::INFINITY, t0),
            (1.0, f32::NEG_INFINITY, t1),
            seed,
            &mut best,
            goal,
            f32::INFINITY,
        );
    } else {
        pts[n] = (1.0, 0.0);
        n += 1;
        pts[..n].sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        // Axis times at every breakpoint; at the ends an axis with no share never arrives and
        // the other has the full limits.
        let mut tx = [f32::INFINITY; 6];
        let mut ty = [f32::INFINITY; 6];
        ty[0] = time_1d(d.y, v.y, vmax, amax);
        tx[n - 1] = time_1d(d.x, v.x, vmax, amax);
        for i in 1..n - 1 {
            let (c, s) = pts[i];
            (tx[i], ty[i]) = axis_times(d, v, vmax, amax, c, s);
            best.offer(tx[i].max(ty[i]), c, s);
        }
        // Lower bounds on what the intervals from i on may still offer (decisions only).
        let mut later = [f32::INFINITY; 6];
        if let Goal::AtMost(_) = goal {
            for i in (0..n - 1).rev() {
                let floor = tx[i].min(tx[i + 1]).max(ty[i].min(ty[i + 1]));
                later[i] = later[i + 1].min(floor);
            }
            if settled(goal, &best, later[0]) {
                return (best.c, best.s, best.t);
            }
        }
        for i in 0..n - 1 {
            let (a, b) = (pts[i].0, pts[i + 1].0);
            let (ga, gb) = (tx[i] - ty[i], tx[i + 1] - ty[i + 1]);
            // Both axes are monotone on the interval: this bounds max(Tx, Ty) on it from below.
            let floor = tx[i].min(tx[i + 1]).max(ty[i].min(ty[i + 1]));
            if (ga > 0.0) != (gb > 0.0) && b > a && floor < best.t - ALPHA_TOL {
                let ends = ((a, ga, (tx[i], ty[i])), (b, gb, (tx[i + 1], ty[i + 1])));
                let c = 0.5 * (a + b);
                if cross(
                    d,
                    v,
                    vmax,
                    amax,
                    ends.0,
                    ends.1,
                    c,
                    &mut best,
                    goal,
                    later[i + 1],
                ) {
                    break;
                }
            }
            if settled(goal, &best, later[i + 1]) {
                break;
            }
        }
    }
    (best.c, best.s, best.t)
}

/// Time for a robot at `p0` moving at `v0` to reach `p1` and stop there (α model, see the module
/// doc). The hot function of the pass sweep: no allocation, a handful of 1D evaluations.
///
/// The result is an achievable time: it is at most 0.1 ms above the α model's optimum.
#[inline]
pub fn time_2d(p0: Vec2, v0: Vec2, p1: Vec2, vmax: f32, amax: f32) -> f32 {
    solve_alpha(p1 - p0, v0, vmax, amax, Goal::Optimum).2
}

/// Exactly `time_2d(p0, v0, p1, vmax, amax) <= t`, usually with far fewer evaluations: the same
/// search, stopped as soon as an evaluated split arrives by `t` or no split it would still try
/// can (each is bounded from below by the axis times at the ends of its monotone interval).
/// The interception test of the sweep, where most calls are a clear yes or no.
#[inline]
pub fn time_2d_at_most(p0: Vec2, v0: Vec2, p1: Vec2, vmax: f32, amax: f32, t: f32) -> bool {
    solve_alpha(p1 - p0, v0, vmax, amax, Goal::AtMost(t)).2 <= t
}

/// Exactly `time_2d(p0, v0, p1, vmax, amax) <= t`, as [`time_2d_at_most`] but with the split
/// probes of [`time_2d_decide`] first (warm from `hint`, which they update): most calls are
/// settled there, either way, and only the close ones run the search.
#[inline]
pub fn time_2d_within(
    p0: Vec2,
    v0: Vec2,
    p1: Vec2,
    vmax: f32,
    amax: f32,
    t: f32,
    hint: &mut f32,
) -> bool {
    time_2d_decide(p0, v0, p1, vmax, amax, t, hint)
        .unwrap_or_else(|| time_2d_at_most(p0, v0, p1, vmax, amax, t))
}

/// A cheap lower bound on [`time_2d`] for pruning: the larger of the 1D times along the line to
/// the target and across it, with the full acceleration.
///
/// Valid because the α model accelerates at most at amax and each axis is never faster than
/// max(its start speed, its share of vmax), so |v| ≤ v_bound = max(|v0|, sqrt(vmax² + max(v0x²,
/// v0y²))) (= vmax for a robot at rest): its projection onto any direction is a feasible 1D
/// motion with limits (v_bound, amax). Shrunk by 1e-5 (relative) against rounding so that it
/// never exceeds [`time_2d`].
#[inline]
pub fn time_2d_lower_bound(p0: Vec2, v0: Vec2, p1: Vec2, vmax: f32, amax: f32) -> f32 {
    time_2d_lower_bound_capped(p0, v0, p1, lower_bound_speed(v0, vmax), amax)
}

/// [`time_2d_lower_bound`] with its speed cap given (`lower_bound_speed(v0, vmax)`, which a
/// caller testing many targets of one robot computes once): the same value, bit for bit.
#[inline]
pub fn time_2d_lower_bound_capped(p0: Vec2, v0: Vec2, p1: Vec2, v_bound: f32, amax: f32) -> f32 {
    let d = p1 - p0;
    let dist = d.norm();
    let (v_along, v_across) = if dist > 0.0 {
        let u = d / dist;
        (v0.dot(&u), u.x * v0.y - u.y * v0.x)
    } else {
        (0.0, v0.norm())
    };
    let along = time_1d(dist, v_along, v_bound, amax);
    let across = time_1d(0.0, v_across, v_bound, amax);
    along.max(across) * (1.0 - 1e-5)
}

/// The speed cap v_bound of [`time_2d_lower_bound`] for a robot at `v0` with limit `vmax`
/// (see there); shared with the fast path's batched copy of that bound, which must use the
/// same value.
#[inline]
pub fn lower_bound_speed(v0: Vec2, vmax: f32) -> f32 {
    let v_big = (v0.x * v0.x).max(v0.y * v0.y);
    if v_big > 0.0 {
        (vmax * vmax + v_big).max(v0.norm_squared()).sqrt()
    } else {
        vmax
    }
}

/// Probes of the split search in [`time_2d_decide`]: enough to settle most clear cases from
/// a warm hint; the rest are left to the exact decision.
const SPLIT_PROBES: usize = 4;

/// One axis at share `k` (k > 0): its time, and a lower bound on its time at every share
/// k' ≤ k (the envelope the split bound needs).
///
/// Without a window ([`axis_window`]) the time never rises with the share, so the envelope is
/// the time itself. With one, the time falls up to the braking point k_b, rises to k* and falls
/// again: the only other candidate for the minimum over (0, k] is the braking point itself,
/// where the axis brakes from u straight onto its target, in time 2d/u (whatever the share:
/// one constant deceleration over d). It is taken as soon as k is within 1e-4 (relative) of
/// k_b, so that rounding near the square-root singularity there never matters.
#[inline(always)]
fn axis_probe(dx: f32, v0: f32, vmax: f32, amax: f32, k: f32) -> (f32, f32) {
    let t = time_1d(dx, v0, vmax * k, amax * k);
    let (d, u) = if dx < 0.0 { (-dx, -v0) } else { (dx, v0) };
    // The window's conditions, and k ≥ k_b·(1 − 1e-4) with k_b = u²/(2·amax·d).
    if u > 0.0 && d * amax > u * vmax && k * (2.0 * amax * d) >= u * u * (1.0 - 1e-4) {
        (t, t.min(2.0 * d / u))
    } else {
        (t, t)
    }
}

/// Settles `time_2d(p0, v0, p1, vmax, amax) <= t` where a few split probes can: `Some(false)`
/// when it is proven false, `Some(true)` when proven true, `None` when neither (then only the
/// exact decision, [`time_2d_at_most`], can tell). Cheap: at most [`SPLIT_PROBES`] pairs of 1D
/// times, no window or seed set-up, and usually one pair when `hint` (a cos α, carried from
/// call to call by the caller; NaN for none) comes from a nearby target.
///
/// Why a "no" is valid: write X(c) for the lowest x time at any share c' ≤ c and Y(c) for the
/// lowest y time at any split c' ≥ c, i.e. any sin α ≤ sqrt(1 − c²) (both from
/// [`axis_probe`]). With probes c_lo ≤ c_hi, every split below c_lo has Tx ≥ X(c_lo), every
/// split above c_hi has Ty ≥ Y(c_hi), and every split between has Tx ≥ X(c_hi) and
/// Ty ≥ Y(c_lo). So
/// min(X(c_lo), Y(c_hi), max(X(c_hi), Y(c_lo))) bounds every split's time from below, and
/// `time_2d` returns one split's time. The bound is shrunk by 1e-4 (relative and absolute s),
/// far above the rounding of the 1D times (the same monotonicity the exact search's own
/// floors rest on, see [`settled_floor`]). Robots with an idle axis (`solve_alpha`'s 1D
/// cases) give X = 0 or Y = 0, so they are never rejected here.
///
/// Why a "yes" is valid: [`time_2d`] is never more than [`ALPHA_TOL`] above the time of any
/// split c it could evaluate (with s = sqrt(1 − c²) computed as it does): on each monotone
/// interval its crossing search stops within the tolerance of the crossing, or at adjacent
/// floats (see [`cross`]), and the intervals it skips cannot beat its best by more. So a
/// probe whose time is at most t − [`ALPHA_TOL`] (less 2e-5, relative and absolute, for
/// rounding) proves the answer. Robots with an idle axis are left to the exact decision:
/// `time_2d` gives them the 1D time with the full limits, which a split may beat.
///
/// The probes refine the split like the exact search's first step (as if each time were
/// inversely proportional to its share), bracketed by the probes so far; the last probe is
/// left in `hint`.
#[inline]
pub fn time_2d_decide(
    p0: Vec2,
    v0: Vec2,
    p1: Vec2,
    vmax: f32,
    amax: f32,
    t: f32,
    hint: &mut f32,
) -> Option<bool> {
    let d = p1 - p0;
    let mut c = first_split(*hint, d, v0, amax);
    let mut bracket = SplitBracket::new();
    let mut s = (1.0 - c * c).max(0.0).sqrt();
    for _ in 0..SPLIT_PROBES {
        *hint = c;
        let (tx, x) = axis_probe(d.x, v0.x, vmax, amax, c);
        let (ty, y) = axis_probe(d.y, v0.y, vmax, amax, s);
        if x.is_nan() || y.is_nan() {
            return None;
        }
        bracket.add(c, x, y);
        if bracket.floor() > t {
            return Some(false);
        }
        let f = tx.max(ty);
        if f <= t {
            // This split arrives in time: a "yes" if it has the margin, else most likely a
            // close "yes", for the exact decision.
            // Each axis on its own: a NaN fails the test (f32::max would drop it).
            let limit = proving_split_time(t);
            let sure = tx <= limit && ty <= limit && !has_idle_axis(d.x, d.y, v0);
            return sure.then_some(true);
        }
        c = bracket.next(f32::NAN, c, s, x, y);
        s = (1.0 - c * c).max(0.0).sqrt();
    }
    None
}

/// The first split of a probe sequence: `hint` (NaN for none) or, without one and for a
/// robot at rest (for which it is exact), the α search's seed; kept off the ends.
#[inline(always)]
fn first_split(hint: f32, d: Vec2, v0: Vec2, amax: f32) -> f32 {
    let c = if hint.is_nan() || (v0.x == 0.0 && v0.y == 0.0) {
        braking_seed(d, v0, amax)
    } else {
        hint
    };
    c.clamp(1e-4, 1.0 - 1e-6)
}

/// The bracket of a probe sequence (see [`time_2d_decide`]): the last probe whose x envelope
/// is at least its y (below the crossing, `lo`) and the last one where it is not (`hi`), with
/// their envelopes (X, Y) from [`axis_probe`].
#[derive(Clone, Copy)]
struct SplitBracket {
    lo: (f32, f32, f32),
    hi: (f32, f32, f32),
}

impl SplitBracket {
    /// At c = 0 the x axis has no share (X = ∞), at c = 1 the y axis has none.
    #[inline(always)]
    fn new() -> Self {
        Self {
            lo: (0.0, f32::INFINITY, f32::NEG_INFINITY),
            hi: (1.0, f32::NEG_INFINITY, f32::INFINITY),
        }
    }

    /// Takes the probe at split `c` with envelopes `x` and `y`.
    #[inline(always)]
    fn add(&mut self, c: f32, x: f32, y: f32) {
        if x >= y {
            self.lo = (c, x, y);
        } else {
            self.hi = (c, x, y);
        }
    }

    /// min(X(c_lo), Y(c_hi), max(X(c_hi), Y(c_lo))), shrunk by 1e-4 (relative and absolute
    /// s): a lower bound on every split's time (see [`time_2d_decide`]).
    #[inline(always)]
    fn floor(&self) -> f32 {
        let ((_, x_lo, y_lo), (_, x_hi, y_hi)) = (self.lo, self.hi);
        let floor = x_lo.min(y_hi).min(x_hi.max(y_lo));
        floor * (1.0 - 1e-4) - 1e-4
    }

    /// The next split after the probe (c, s) with envelopes (x, y): `preferred` where it lies
    /// inside the bracket (NaN never does), else the step as if each time were inversely
    /// proportional to its share, else the bracket's middle.
    #[inline(always)]
    fn next(&self, preferred: f32, c: f32, s: f32, x: f32, y: f32) -> f32 {
        let (c_lo, c_hi) = (self.lo.0, self.hi.0);
        let inside = |v: f32| v > c_lo && v < c_hi;
        if inside(preferred) {
            return preferred;
        }
        let (kx, ky) = (x * c, y * s);
        let scaled = kx / (kx * kx + ky * ky).sqrt();
        if inside(scaled) {
            scaled
        } else {
            0.5 * (c_lo + c_hi)
        }
    }
}

/// Bounds lo ≤ [`time_2d`] ≤ hi from split probes (warm from `hint`, which is left at the
/// probe with the lowest time), refined until `enough(lo, hi)` or [`BOUND_PROBES`] probes:
/// for a caller that needs only what `time_2d` rounds to (the step of the rest rule), which
/// loose bounds often settle at a fraction of the search's cost.
///
/// The bounds are those of [`time_2d_decide`]: lo is its split bound (shrunk alike), valid for
/// every robot; hi is the least time that one of the probes proves (see
/// [`proving_split_time`]), valid only for robots with no idle axis: `None` for the others,
/// and where a time is NaN. The probes step by the secant through the last two probes on
/// (Tx − Ty) / (Tx + Ty) (bounded, so that a probe where one axis barely has a share does not
/// stall it, as Tx − Ty would), else as `time_2d_decide` does; where the next split falls
/// outside the bracket, its middle.
#[inline]
pub fn time_2d_bounds(
    p0: Vec2,
    v0: Vec2,
    p1: Vec2,
    vmax: f32,
    amax: f32,
    hint: &mut f32,
    mut enough: impl FnMut(f32, f32) -> bool,
) -> Option<(f32, f32)> {
    let d = p1 - p0;
    if has_idle_axis(d.x, d.y, v0) {
        return None;
    }
    let mut c = first_split(*hint, d, v0, amax);
    let mut bracket = SplitBracket::new();
    let mut s = (1.0 - c * c).max(0.0).sqrt();
    let (mut lo, mut up) = (0.0f32, f32::INFINITY);
    let mut prev = (f32::NAN, f32::NAN);
    for _ in 0..BOUND_PROBES {
        let (tx, x) = axis_probe(d.x, v0.x, vmax, amax, c);
        let (ty, y) = axis_probe(d.y, v0.y, vmax, amax, s);
        if x.is_nan() || y.is_nan() || tx.is_nan() || ty.is_nan() {
            return None;
        }
        if tx.max(ty) < up {
            up = tx.max(ty);
            *hint = c;
        }
        bracket.add(c, x, y);
        lo = lo.max(bracket.floor());
        if enough(lo, proven_time(up)) {
            break;
        }
        // The secant (NaN without a previous probe: not inside). (A secant of ln(Tx / Ty)
        // over ln(c / s), exact where the times are powers of the shares, needs fewer probes
        // from a bad hint but costs more than it saves from the sweep's hints.)
        let g = (tx - ty) / (tx + ty);
        let (c_prev, g_prev) = std::mem::replace(&mut prev, (c, g));
        let secant = c - g * (c - c_prev) / (g - g_prev);
        c = bracket.next(secant, c, s, x, y);
        s = (1.0 - c * c).max(0.0).sqrt();
    }
    Some((lo, proven_time(up)))
}

/// Probes of [`time_2d_bounds`] at most.
pub const BOUND_PROBES: usize = 6;

/// The least time t with `proving_split_time(t) >= f`: what a split probe of time `f` proves
/// `time_2d` to be at most (∞ for ∞).
#[inline]
fn proven_time(f: f32) -> f32 {
    if !f.is_finite() {
        return f32::INFINITY;
    }
    // 1 / (1 − 2e-5) rounded up a little; rounding may still leave it a float or two short.
    let mut t = (f + ALPHA_TOL + 2e-5) * (1.0 + 2.0001e-5);
    while proving_split_time(t) < f {
        t = t.next_up();
    }
    t
}

/// [`time_2d`] and the cos α of its split: the same search, for callers that keep the split
/// as the next search's hint.
#[inline]
pub fn time_2d_split(p0: Vec2, v0: Vec2, p1: Vec2, vmax: f32, amax: f32) -> (f32, f32) {
    let (c, _, t) = solve_alpha(p1 - p0, v0, vmax, amax, Goal::Optimum);
    (t, c)
}

/// The longest time of a split (a float c in (0, 1), with s = sqrt(max(1 − c², 0)) computed
/// as the α search does) that proves `time_2d(..) <= t` for a robot with no idle axis (see
/// [`time_2d_decide`]): t less [`ALPHA_TOL`], less 2e-5 (relative and absolute) for rounding.
#[inline(always)]
pub fn proving_split_time(t: f32) -> f32 {
    t * (1.0 - 2e-5) - ALPHA_TOL - 2e-5
}

/// Whether a robot at offset (dx, dy) from its target, moving at `v0`, has an axis with
/// nothing to do: the α search's 1D cases, where [`proving_split_time`] proves nothing.
#[inline(always)]
pub fn has_idle_axis(dx: f32, dy: f32, v0: Vec2) -> bool {
    (dx == 0.0 && v0.x == 0.0) || (dy == 0.0 && v0.y == 0.0)
}

/// The cos α of the direction from the braking point to the target (exact for a robot at
/// rest): the α search's first guess.
#[inline(always)]
fn braking_seed(d: Vec2, v: Vec2, amax: f32) -> f32 {
    let k = 0.5 / amax;
    let e = Vec2::new(d.x - v.x * v.x.abs() * k, d.y - v.y * v.y.abs() * k);
    let en = e.norm();
    if en > 0.0 { e.x.abs() / en } else { 0.5 }
}

/// A 2D trajectory: two [`Traj1d`] with the α-split limits, finishing together.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Traj2d {
    x: Traj1d,
    y: Traj1d,
    alpha: f32,
    duration: f32,
}

impl Traj2d {
    /// Plans the motion of [`time_2d`].
    pub fn plan(p0: Vec2, v0: Vec2, p1: Vec2, vmax: f32, amax: f32) -> Self {
        let (c, s, _) = solve_alpha(p1 - p0, v0, vmax, amax, Goal::Optimum);
        let x = Traj1d::plan(p0.x, v0.x, p1.x, vmax * c, amax * c);
        let y = Traj1d::plan(p0.y, v0.y, p1.y, vmax * s, amax * s);
        Self {
            x,
            y,
            alpha: s.atan2(c),
            duration: x.duration().max(y.duration()),
        }
    }

    /// Total duration (s): the later of the two axes.
    pub fn duration(&self) -> f32 {
        self.duration
    }

    /// Position at time `t`.
    pub fn pos(&self, t: f32) -> Vec2 {
        Vec2::new(self.x.pos(t), self.y.pos(t))
    }

    /// Velocity at time `t`.
    pub fn vel(&self, t: f32) -> Vec2 {
        Vec2::new(self.x.vel(t), self.y.vel(t))
    }

    /// Acceleration at time `t`.
    pub fn acc(&self, t: f32) -> Vec2 {
        Vec2::new(self.x.acc(t), self.y.acc(t))
    }

    /// The split angle: x gets cos α of the limits, y gets sin α.
    pub fn alpha(&self) -> f32 {
        self.alpha
    }
}

/// Time to turn by `dtheta` (wrapped to [−π, π]) from angular speed `w0`, ending at rest.
pub fn time_rotation(dtheta: f32, w0: f32, limits: &RobotLimits) -> f32 {
    let tau = std::f32::consts::TAU;
    let wrapped = dtheta - tau * (dtheta / tau).round();
    time_1d(wrapped, w0, limits.vel_max_w, limits.acc_max_w)
}

#[cfg(test)]
mod tests {
    use super::*;

    thread_local! {
        /// α evaluations (pairs of 1D times), counted to keep the solver's cost in check.
        pub(super) static EVALS: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
    }

    /// A reproducible uniform draw in [lo, hi) (a small LCG: no dependency for a test).
    fn uniform(seed: u32) -> impl FnMut(f32, f32) -> f32 {
        let mut s = seed;
        move |lo, hi| {
            s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            lo + (hi - lo) * (s >> 8) as f32 / (1u32 << 24) as f32
        }
    }

    #[test]
    fn alpha_solver_needs_few_evaluations() {
        let mut r = uniform(0x2545_f491);
        for vel in [0.0, 2.5] {
            EVALS.with(|e| e.set(0));
            let n = 4000;
            for _ in 0..n {
                let d = Vec2::new(r(-12.0, 12.0), r(-9.0, 9.0));
                let v = Vec2::new(r(-vel, vel), r(-vel, vel));
                time_2d(Vec2::zeros(), v, d, 3.0, 4.5);
            }
            let mean = EVALS.with(|e| e.get()) as f32 / n as f32;
            println!("speed up to {vel}: {mean} evaluations a call");
            assert!(mean < if vel == 0.0 { 4.0 } else { 12.0 }, "{mean}");
        }
    }

    /// The decision twin follows the search exactly: over many random cases (moving robots,
    /// windows, goals at and around the answer) it agrees with `time_2d(..) <= t`, and it is
    /// cheaper on average.
    #[test]
    fn at_most_equals_time_2d_and_is_cheaper() {
        let mut r = uniform(0x1234_5678);
        let (mut full, mut decided, mut n) = (0u32, 0u32, 0u32);
        for _ in 0..20_000 {
            let d = Vec2::new(r(-12.0, 12.0), r(-9.0, 9.0));
            let v = Vec2::new(r(-4.0, 4.0), r(-4.0, 4.0));
            EVALS.with(|e| e.set(0));
            let t = time_2d(Vec2::zeros(), v, d, 3.0, 4.5);
            let evals = EVALS.with(|e| e.get());
            for goal in [t, t * r(0.9, 1.1), t + r(-1e-3, 1e-3), t * r(0.0, 2.0)] {
                EVALS.with(|e| e.set(0));
                let yes = time_2d_at_most(Vec2::zeros(), v, d, 3.0, 4.5, goal);
                assert_eq!(yes, t <= goal, "d {d:?} v {v:?} t {t} goal {goal}");
                full += evals;
                decided += EVALS.with(|e| e.get());
                n += 1;
            }
        }
        println!(
            "evaluations a call: full {} decided {}",
            full as f32 / n as f32,
            decided as f32 / n as f32
        );
        assert!(decided < full, "{decided} vs {full}");
    }

    /// The split probes never settle a case against `time_2d(..) <= goal`, whatever the hint
    /// (goals on both sides of the time, close and far; robots with windows and idle axes),
    /// and they settle most clear cases.
    #[test]
    fn decide_never_contradicts_time_2d() {
        let mut r = uniform(0x0bad_5eed);
        let (mut proven_no, mut clear_no, mut proven_yes, mut clear_yes) = (0u32, 0, 0, 0);
        for case in 0..50_000 {
            let scale = if case % 5 == 0 { 0.3 } else { 10.0 };
            let mut d = Vec2::new(r(-scale, scale), r(-scale, scale));
            let mut v = Vec2::new(r(-4.0, 4.0), r(-4.0, 4.0));
            if case % 7 == 0 {
                (d.x, v.x) = (0.0, 0.0);
            }
            let t = time_2d(Vec2::zeros(), v, d, 3.0, 4.5);
            let goals = [
                t * r(0.5, 1.0),
                t - r(0.0, 1e-3),
                t * r(0.0, 1.5),
                t + r(0.0, 1e-3),
                t * r(1.0, 1.5) + ALPHA_TOL,
            ];
            for goal in goals {
                let mut hint = if r(0.0, 1.0) < 0.2 {
                    f32::NAN
                } else {
                    r(-0.5, 1.5)
                };
                let said = time_2d_decide(Vec2::zeros(), v, d, 3.0, 4.5, goal, &mut hint);
                if let Some(yes) = said {
                    assert_eq!(yes, t <= goal, "d {d:?} v {v:?} t {t} goal {goal}");
                }
                if t > goal * 1.05 {
                    clear_no += 1;
                    proven_no += (said == Some(false)) as u32;
                }
                if t * 1.05 < goal {
                    clear_yes += 1;
                    proven_yes += (said == Some(true)) as u32;
                }
            }
        }
        println!("proven {proven_no} of {clear_no} clear no's, {proven_yes} of {clear_yes} yes's");
        assert!(proven_no * 2 > clear_no, "{proven_no} of {clear_no}");
        assert!(proven_yes * 2 > clear_yes, "{proven_yes} of {clear_yes}");
    }

    /// [`time_2d`]'s guarantee, which [`time_2d_decide`]'s "yes" rests on: no split (a float
    /// c in (0, 1), s as the search computes it) arrives more than [`ALPHA_TOL`] (plus
    /// rounding) before the returned time. Splits are drawn anywhere, near the search's own
    /// optimum and near the windows' braking points, for robots at rest, moving and fast.
    #[test]
    fn no_split_beats_time_2d_by_more_than_the_tolerance() {
        let mut r = uniform(0x5eed_1e55);
        let (vmax, amax) = (3.0, 4.5);
        let mut worst = f32::NEG_INFINITY;
        for case in 0..40_000 {
            let scale = [0.05, 1.0, 12.0][case % 3];
            let d = Vec2::new(r(-scale, scale), r(-scale, scale));
            let speed = [0.0, 1.0, 4.0, 6.0][case % 4];
            let v = Vec2::new(r(-speed, speed), r(-speed, speed));
            let (c_best, _, t) = solve_alpha(d, v, vmax, amax, Goal::Optimum);
            let mut probes = vec![c_best];
            for _ in 0..4 {
                probes.push(r(0.0, 1.0));
                probes.push(c_best * (1.0 + r(-1e-2, 1e-2)));
                probes.push(c_best * (1.0 + r(-1e-5, 1e-5)));
            }
            for (dx, vx, is_x) in [(d.x, v.x, true), (d.y, v.y, false)] {
                if let Some((kb, ks)) = axis_window(dx, vx, vmax, amax) {
                    for k in [kb, ks, kb * (1.0 + r(-1e-4, 1e-4))] {
                        let other = (1.0 - k * k).max(0.0).sqrt();
                        probes.push(if is_x { k } else { other });
                    }
                }
            }
            for c in probes {
                if !(c > 0.0 && c < 1.0) {
                    continue;
                }
                let s = (1.0 - c * c).max(0.0).sqrt();
                let (tx, ty) = axis_times(d, v, vmax, amax, c, s);
                let f = tx.max(ty);
                worst = worst.max((t - f) / ALPHA_TOL);
                assert!(
                    t <= (f + ALPHA_TOL) * (1.0 + 1e-5) + 1e-5,
                    "d {d:?} v {v:?} t {t} c {c} f {f}"
                );
            }
        }
        println!("worst (time_2d - split time) / ALPHA_TOL: {worst}");
    }

    /// `time_2d_bounds` brackets `time_2d` whatever the hint (the seed, a random split, the
    /// ends), and its bounds close in on a goal of 2 ms in most cases.
    #[test]
    fn time_2d_bounds_bracket_time_2d() {
        let mut r = uniform(0xb00d_5eed);
        let (vmax, amax) = (3.0, 4.5);
        let (mut narrow, mut total, mut none) = ([0u32; 4], [0u32; 4], 0);
        let mut seeded = (0u32, 0u32);
        for case in 0..40_000 {
            let scale = [0.05, 1.0, 12.0][case % 3];
            let d = Vec2::new(r(-scale, scale), r(-scale, scale));
            let speed = [0.0, 1.0, 4.0, 6.0][case % 4];
            let v = Vec2::new(r(-speed, speed), r(-speed, speed));
            let p0 = Vec2::new(r(-6.0, 6.0), r(-4.5, 4.5));
            let t = time_2d(p0, v, p0 + d, vmax, amax);
            let mut hint = [f32::NAN, r(0.0, 1.0), 0.0, 1.0][case / 4 % 4];
            let Some((lo, hi)) = time_2d_bounds(p0, v, p0 + d, vmax, amax, &mut hint, |lo, hi| {
                hi - lo < 2e-3
            }) else {
                none += 1;
                continue;
            };
            assert!(lo <= t && t <= hi, "d {d:?} v {v:?}: {lo} {t} {hi}");
            assert!(hint > 0.0 && hint < 1.0, "hint {hint}");
            total[case % 4] += 1;
            narrow[case % 4] += (hi - lo < 2e-3) as u32;
            if case / 4 % 4 == 0 {
                seeded.0 += (hi - lo < 2e-3) as u32;
                seeded.1 += 1;
            }
        }
        println!(
            "bounds within 2 ms, by speed 0, 1, 4, 6 m/s: {narrow:?} of {total:?}; seeded {seeded:?}"
        );
        // From the α search's own seed most are settled, and from any hint many.
        assert!(seeded.0 * 100 > seeded.1 * 85, "{seeded:?}");
        for (n, t) in narrow.iter().zip(total) {
            assert!(n * 2 > t, "{narrow:?} of {total:?}");
        }
        assert!(none < 100, "{none}");
    }

    #[test]
    fn rest_to_rest_triangle_and_trapezoid() {
        // Triangle: 2 sqrt(d/a).
        assert!((time_1d(1.0, 0.0, 10.0, 4.0) - 1.0).abs() < 1e-6);
        // Trapezoid: d/v + v/a.
        assert!((time_1d(-6.0, 0.0, 3.0, 4.5) - (2.0 + 3.0 / 4.5)).abs() < 1e-5);
    }

    #[test]
    fn special_cases() {
        // At the target, moving: brake (v/a) and come back (2 sqrt(d/a), d = v²/2a).
        let t = time_1d(0.0, 3.0, 3.0, 4.5);
        let d: f32 = 9.0 / 9.0;
        assert!((t - (3.0 / 4.5 + 2.0 * (d / 4.5).sqrt())).abs() < 1e-5);
        assert_eq!(time_1d(0.0, 0.0, 3.0, 4.5), 0.0);
        // Faster than vmax towards a far target: brake to vmax, cruise, brake.
        let t = time_1d(10.0, 5.0, 3.0, 4.5);
        assert!((t - (5.0 / 4.5 + (10.0 - 25.0 / 9.0) / 3.0)).abs() < 1e-5);
        // Symmetry.
        assert!((time_1d(-2.0, -1.0, 3.0, 4.5) - time_1d(2.0, 1.0, 3.0, 4.5)).abs() < 1e-6);
    }

    #[test]
    fn rotation_wraps() {
        let l = RobotLimits::default();
        let a = time_rotation(3.0 * std::f32::consts::PI / 2.0, 0.0, &l);
        let b = time_rotation(-std::f32::consts::PI / 2.0, 0.0, &l);
        assert!((a - b).abs() < 1e-5);
    }

    #[test]
    fn traj_ends_at_target_at_rest() {
        let cases = [
            (0.0, 0.0, 2.0),
            (0.0, 4.0, 0.5),
            (1.0, -2.0, 3.0),
            (0.0, 2.0, 0.0),
            (0.0, 0.0, 0.0),
        ];
        for (x0, v0, x1) in cases {
            let tr = Traj1d::plan(x0, v0, x1, 3.0, 4.5);
            let t = tr.duration();
            assert!((t - time_1d(x1 - x0, v0, 3.0, 4.5)).abs() < 1e-5);
            assert!((tr.pos(t - 1e-6) - x1).abs() < 1e-4, "{x0} {v0} {x1}");
            assert!(tr.vel(t - 1e-6).abs() < 1e-3);
            assert_eq!(tr.pos(t + 1.0), x1);
        }
    }

    #[test]
    fn time_2d_axis_aligned_equals_1d() {
        let t = time_2d(Vec2::zeros(), Vec2::zeros(), Vec2::new(3.0, 0.0), 3.0, 4.5);
        assert!((t - time_1d(3.0, 0.0, 3.0, 4.5)).abs() < 1e-5);
        let t = time_2d(Vec2::zeros(), Vec2::zeros(), Vec2::zeros(), 3.0, 4.5);
        assert_eq!(t, 0.0);
    }
}
