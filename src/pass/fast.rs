//! The CPU fast path: the reference's answer, found with far fewer model evaluations.
//!
//! Exactness rests on three facts:
//! 1. A step is accepted by exactly the test [`crate::physics::intercept`] applies (reachable,
//!    `time_2d_lower_bound ≤ k·Δt`, `time_2d ≤ k·Δt`), on exactly the same samples. Its
//!    second half is mostly settled by a proof rather than the search: `time_2d` is never
//!    more than its tolerance above the time of any split the α search could evaluate, so a
//!    split probe that arrives by k·Δt with that margin proves it
//!    ([`crate::physics::time_2d_decide`], and the same probes in [`lanes::bound_2d`]).
//! 2. Steps and robots are only skipped on a *valid* lower bound of `time_2d`, shrunk by a slack
//!    far above f32 rounding. The bounds work in the frame of the kick line (unit u, normal n):
//!    the α model's motion has |a| ≤ amax and |v| ≤ V = sqrt(|v0|² + vmax²) (each axis keeps
//!    |v_axis| ≤ max(|v0_axis|, vmax·share)), so its projection on any direction is a 1D motion
//!    with those limits that ends at rest, and `time_1d` with (V, amax) is a lower bound.
//!    - across the line: every sample lies on the line, so T ≥ T⊥ = time_1d(−n·(p−O), n·v0) for
//!      all steps: no step below k⊥ = ceil(T⊥/Δt) can be accepted, and neither can the rest point.
//!      The ball only moves forward from O, so a robot behind O must also come back to it:
//!      k⊥ uses the larger of the two bounds.
//!    - along the line: T ≥ time_1d(s_k − u·(p−O), u·v0) for the sample at distance s_k.
//! 3. Per team, robots are visited in order of (k⊥, id); a robot is searched only over steps that
//!    could still beat the best (step, id) found so far, and the visit stops at the first robot
//!    whose k⊥ already loses. So the first interceptor of each team (the one the margin test and
//!    the digest need) is exactly the reference's, while most robots cost one `time_1d`.
//!
//! Work is split over (mode, direction) with rayon: the 16 speeds of a direction share the
//! per-robot line bounds.

use super::frame::{Frame, Hit, Outcome};
use super::grid::Action;
use super::scene::Team;
use crate::geometry::Vec2;
use crate::physics::{
    ceil_u32, has_idle_axis, lower_bound_speed, proving_split_time, rest_step, time_1d,
    time_2d_bounds, time_2d_lower_bound_capped, time_2d_split, time_2d_within,
};
use rayon::prelude::*;

mod lanes;
mod paths;
use lanes::LANES;
use paths::{ALONG_PAD, Fallback, Path, PathTables};

/// Relative and absolute slack (s) taken off every lower bound before it may reject.
const REL_SLACK: f32 = 1e-4;
const ABS_SLACK: f32 = 1e-4;

/// No sample lies further behind the kick point along the kick line than this (m): the ball
/// only moves forward, from the kick point itself; this is rounding's share, doubled.
const BEHIND: f32 = -2.0 * ALONG_PAD;

#[inline]
fn shrink(t: f32) -> f32 {
    t * (1.0 - REL_SLACK) - ABS_SLACK
}

/// Per robot, for one kick direction.
#[derive(Clone, Copy)]
struct LineBound {
    robot: usize,
    id: u32,
    /// No step below this can be accepted.
    k_min: u32,
    /// u·(p − O): where the robot stands along the line.
    along: f32,
    /// u·v0.
    v_along: f32,
    /// The speed cap V of the bound.
    vcap: f32,
}

/// The outcome of every action, in grid order. `speeds` = actions per direction.
pub fn outcomes(frame: &Frame, actions: &[Action], speeds: usize) -> Vec<Outcome> {
    outcomes_on(frame, actions, speeds, true)
}

/// [`outcomes`], with the AVX2 code where `allow_avx2` is set and the CPU has it.
fn outcomes_on(frame: &Frame, actions: &[Action], speeds: usize, allow_avx2: bool) -> Vec<Outcome> {
    let mut out = vec![Outcome::default(); actions.len()];
    let speeds = speeds.max(1);
    let paths = PathTables::new(frame, actions);
    let lines = LineTables::new(frame, actions, speeds);
    #[cfg(target_arch = "x86_64")]
    let avx2 = allow_avx2 && std::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    let _ = allow_avx2;
    out.par_chunks_mut(speeds)
        .zip(actions.par_chunks(speeds))
        .enumerate()
        .for_each_init(
            || -> Worker {
                let hints = SplitHints {
                    samples: vec![f32::NAN; frame.robots.len()],
                    rest: vec![f32::NAN; frame.robots.len()],
                };
                (Fallback::default(), hints)
            },
            |state, (chunk, (out, acts))| {
                let first = chunk * speeds;
                let line = lines.of_chunk(chunk);
                #[cfg(target_arch = "x86_64")]
                if avx2 {
                    // SAFETY: the CPU has AVX2 (checked above).
                    unsafe { direction_avx2(frame, &paths, line, first, acts, out, state) };
                    return;
                }
                direction_plain(frame, &paths, line, first, acts, out, state);
            },
        );
    out
}

/// What a worker keeps from direction to direction: the fallback sampling buffers and each
/// robot's split hints.
type Worker = (Fallback, SplitHints);

/// Per robot (frame index), the split (cos α) where its last search ended, for the next one
/// (see `time_2d_within`): one for the path's samples, one for the ball at rest, whose
/// targets lie elsewhere. Hints only steer bounds, so which thread saw which robot last
/// changes no answer.
struct SplitHints {
    samples: Vec<f32>,
    rest: Vec<f32>,
}

/// The line bounds of one kick direction, per team (ours, theirs), each sorted by (k_min, id).
type Lines = (Vec<LineBound>, Vec<LineBound>);

/// The line bounds of every distinct kick direction, made once: the kick modes share the
/// grid's directions, and a direction's bounds do not depend on the mode or the speed.
struct LineTables {
    lines: Vec<Lines>,
    /// Per chunk of `speeds` actions: index into `lines`.
    of_chunk: Vec<usize>,
}

impl LineTables {
    fn new(frame: &Frame, actions: &[Action], speeds: usize) -> Self {
        let mut index: rustc_hash::FxHashMap<(u32, u32), usize> = Default::default();
        let mut dirs = Vec::new();
        let of_chunk = actions
            .chunks(speeds)
            .map(|c| {
                let u = c[0].dir;
                *index
                    .entry((u.x.to_bits(), u.y.to_bits()))
                    .or_insert_with(|| {
                        dirs.push(u);
                        dirs.len() - 1
                    })
            })
            .collect();
        let lines = dirs
            .par_iter()
            .map(|&u| {
                let n = frame.robots.len();
                let mut lines = (Vec::with_capacity(n), Vec::with_capacity(n));
                line_bounds(frame, u, &mut lines.0, &mut lines.1);
                lines
            })
            .collect();
        Self { lines, of_chunk }
    }

    fn of_chunk(&self, chunk: usize) -> &Lines {
        &self.lines[self.of_chunk[chunk]]
    }
}

/// The outcomes of one direction's actions (`acts`, the first at grid index `first`).
#[inline(always)]
fn direction<const AVX: bool>(
    frame: &Frame,
    paths: &PathTables,
    (ours, theirs): &Lines,
    first: usize,
    acts: &[Action],
    out: &mut [Outcome],
    (fallback, hints): &mut Worker,
) {
    let (mut hint_ours, mut hint_theirs) = (None, None);
    for (j, (o, a)) in out.iter_mut().zip(acts).enumerate() {
        let path = paths.path(frame, first + j, a, fallback);
        *o = Outcome {
            ours: first_of_team::<AVX>(frame, &path, ours, &mut hint_ours, hints),
            theirs: first_of_team::<AVX>(frame, &path, theirs, &mut hint_theirs, hints),
        };
    }
}

/// [`direction`] for any x86-64 (or other) CPU.
#[inline(never)]
fn direction_plain(
    frame: &Frame,
    paths: &PathTables,
    lines: &Lines,
    first: usize,
    acts: &[Action],
    out: &mut [Outcome],
    worker: &mut Worker,
) {
    direction::<false>(frame, paths, lines, first, acts, out, worker)
}

/// [`direction`] compiled for AVX2, so that the batch bounds ([`lanes`]) run 8 lanes wide.
/// The exact test ([`reaches_by`]) stays out of line, compiled like the reference (and AVX2
/// alone has no fused multiply-add, so even inlined code would round the same).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn direction_avx2(
    frame: &Frame,
    paths: &PathTables,
    lines: &Lines,
    first: usize,
    acts: &[Action],
    out: &mut [Outcome],
    worker: &mut Worker,
) {
    direction::<true>(frame, paths, lines, first, acts, out, worker)
}

/// The line bounds of every robot for direction `u`, per team, sorted by (k_min, id).
fn line_bounds(frame: &Frame, u: Vec2, ours: &mut Vec<LineBound>, theirs: &mut Vec<LineBound>) {
    ours.clear();
    theirs.clear();
    for (i, r) in frame.robots.iter().enumerate() {
        let w = r.pos - frame.origin;
        let perp = u.x * w.y - u.y * w.x;
        let v_perp = u.x * r.vel.y - u.y * r.vel.x;
        let vcap = (r.vel.norm_squared() + r.vmax * r.vmax).sqrt();
        // Samples lie within ALONG_PAD of the line: the bound at the nearest such offset.
        let stop = v_perp * v_perp.abs() / (2.0 * r.amax);
        let x = stop.max(-perp - ALONG_PAD).min(-perp + ALONG_PAD);
        let t_perp = shrink(time_1d(x, v_perp, vcap, r.amax));
        // Along the line, every sample lies ahead of the kick point (the ball only moves
        // forward): a robot behind it must at least come back to it.
        let (along, v_along) = (w.dot(&u), r.vel.dot(&u));
        let stop_along = v_along * v_along.abs() / (2.0 * r.amax);
        let x_along = stop_along.max(BEHIND - along);
        let t_along = shrink(time_1d(x_along, v_along, vcap, r.amax));
        let t_line = t_perp.max(t_along);
        let k_min = if t_line > 0.0 {
            ceil_u32(t_line / frame.dt)
        } else {
            0
        };
        let b = LineBound {
            robot: i,
            id: r.id,
            k_min,
            along,
            v_along,
            vcap,
        };
        match r.team {
            Team::Ours => ours.push(b),
            Team::Theirs => theirs.push(b),
        }
    }
    ours.sort_unstable_by_key(|b| (b.k_min, b.id));
    theirs.sort_unstable_by_key(|b| (b.k_min, b.id));
}

/// Exactly `time_2d_lower_bound(..) <= tk && time_2d(..) <= tk` (the acceptance test of
/// `physics::intercept`). The split probes (`time_2d_within`, warm from this robot's last
/// call in `split`) settle most cases first, either way, each a proof of the reference's own
/// answer, and the α search's early-deciding twin the close calls. The lower-bound test comes
/// last: the screens have already applied it (shrunk), so it almost never fails. `v_bound` is
/// the robot's `lower_bound_speed`, computed once per batch.
#[inline(never)]
fn reaches_by(
    r: &super::frame::SweepRobot,
    p1: Vec2,
    tk: f32,
    v_bound: f32,
    split: &mut f32,
) -> bool {
    let (p0, v, vmax, amax) = (r.pos, r.vel, r.vmax, r.amax);
    time_2d_within(p0, v, p1, vmax, amax, tk, split)
        && time_2d_lower_bound_capped(p0, v, p1, v_bound, amax) <= tk
}

/// A valid lower bound (shrunk) on `time_2d` from robot `r` to `p`: the 1D time along the
/// straight line to `p` with the limits (V, amax) of the line bounds. For the rest rule,
/// which has no lower-bound screen of its own.
#[inline]
fn rest_lower_bound(r: &super::frame::SweepRobot, p: Vec2, vcap: f32) -> f32 {
    let d = p - r.pos;
    let dist = d.norm();
    let v_along = if dist > 0.0 {
        r.vel.dot(&d) / dist
    } else {
        0.0
    };
    shrink(time_1d(dist, v_along, vcap, r.amax))
}

/// Steps per block of the block bound.
const BLOCK: usize = 16;

/// The first accepted step of `robot` in `start..end`, [`LANES`] steps at a time: the 2D
/// bound ([`lanes::bound_2d`]) screens every reachable step of a batch (its split probes also
/// prove most "yes"es), and the exact test ([`reaches_by`]) settles the rest, in order. (The
/// along-line bound screens whole blocks before, in [`search_samples`]; per step it rejected
/// too little to pay for itself.)
#[inline(always)]
fn scan<const AVX: bool>(
    frame: &Frame,
    path: &Path,
    b: &LineBound,
    r: &super::frame::SweepRobot,
    start: usize,
    end: usize,
    split: &mut f32,
) -> Option<Hit> {
    let mover = lanes::Mover {
        vel: (r.vel.x, r.vel.y),
        vmax: r.vmax,
        amax: r.amax,
        v_bound: lower_bound_speed(r.vel, r.vmax),
    };
    let mut k0 = start;
    while k0 < end {
        let n = (end - k0).min(LANES);
        // Steps past `end` are masked off.
        let mut reach = [false; LANES];
        if n == LANES {
            reach.copy_from_slice(&path.reach[k0..k0 + LANES]);
        } else {
            reach[..n].copy_from_slice(&path.reach[k0..k0 + n]);
        }
        let mut tk = [0.0; LANES];
        let mut live = 0u32;
        for j in 0..LANES {
            // Exactly `k as f32 * dt`: integers this small are exact in f32, and so is their
            // sum (which vectorizes where the conversion of k0 + j would not).
            tk[j] = (k0 as f32 + j as f32) * frame.dt;
            live |= (reach[j] as u32) << j;
        }
        if live != 0 {
            let (mut dx, mut dy) = ([0.0; LANES], [0.0; LANES]);
            // Positions as two arrays (x, y), which the bounds read lane by lane.
            let (mut px, mut py) = ([0.0; LANES], [0.0; LANES]);
            match path.rolling(k0, LANES) {
                Some((start, dir, dist)) if n == LANES => {
                    // `Path::pos`'s own expression, lane by lane.
                    for j in 0..LANES {
                        px[j] = start.x + dir.x * dist[j];
                        py[j] = start.y + dir.y * dist[j];
                    }
                }
                _ => {
                    for j in 0..n {
                        if live & (1 << j) != 0 {
                            let p = path.pos(k0 + j);
                            (px[j], py[j]) = (p.x, p.y);
                        }
                    }
                }
            }
            for j in 0..LANES {
                dx[j] = px[j] - r.pos.x;
                dy[j] = py[j] - r.pos.y;
            }
            // The split hint, else a middling split (any is valid).
            let c0 = if split.is_nan() { 0.7 } else { *split };
            let c0 = c0.clamp(1e-4, 1.0 - 1e-6);
            let mut proving = [0.0; LANES];
            for j in 0..LANES {
                proving[j] = proving_split_time(tk[j]);
            }
            let (bound, probed, sure) =
                lanes::bound_2d::<AVX>(&dx, &dy, &mover, c0, &tk, &proving, live, shrink);
            live &= lanes::keep::<AVX>(&bound, &tk, shrink);
            if live != 0 {
                *split = probed[live.trailing_zeros() as usize];
            }
            while live != 0 {
                let j = live.trailing_zeros() as usize;
                live &= live - 1;
                let p = Vec2::new(px[j], py[j]);
                let idle = has_idle_axis(dx[j], dy[j], r.vel);
                let in_time = if sure & (1 << j) != 0 && !idle {
                    // A probe arrived with the margin of time_2d's guarantee: only the
                    // acceptance test's lower bound is left (inline: a call here costs 1 %).
                    *split = probed[j];
                    time_2d_lower_bound_capped(r.pos, r.vel, p, mover.v_bound, r.amax) <= tk[j]
                } else {
                    reaches_by(r, p, tk[j], mover.v_bound, split)
                };
                if in_time {
                    return Some(Hit {
                        id: b.id,
                        k: (k0 + j) as u32,
                        point: p,
                    });
                }
            }
        }
        k0 += n;
    }
    None
}

/// The team's first interceptor (earliest step, then lowest id) by branch and bound.
///
/// `hint` (an index into `team`: the previous speed's winner) is searched first: its hit
/// usually bounds every other robot's search at once. The order of the visits changes nothing
/// in the answer (each robot is only cut where it provably cannot beat the best so far); it is
/// updated to this action's winner.
///
/// Two rounds: the path's samples, then (only when no robot reaches any of them) the ball at
/// rest. A rest hit of a robot that misses every sample has T > (n − 1)·Δt, so k ≥ n: it loses
/// to any sample hit, and its exact time is only worth computing when there is none.
#[inline(always)]
fn first_of_team<const AVX: bool>(
    frame: &Frame,
    path: &Path,
    team: &[LineBound],
    hint: &mut Option<usize>,
    hints: &mut SplitHints,
) -> Option<Hit> {
    if path.n == 0 {
        *hint = None;
        return None;
    }
    let first = hint.filter(|&i| i < team.len());
    let order = first
        .into_iter()
        .chain((0..team.len()).filter(|&i| Some(i) != first));
    let mut best: Option<Hit> = None;
    let mut winner = None;
    // The rounds in a loop rather than a closure: so that the searches are inlined (and
    // compiled for the CPU of `direction_avx2`).
    for rest in [false, true] {
        if rest && !(best.is_none() && path.last_at_rest && path.reach[path.n - 1]) {
            break;
        }
        for i in order.clone() {
            let b = &team[i];
            if let Some(h) = best {
                // Sorted by (k_min, id): this robot and every later one lose (the hint, out
                // of order, comes first, before there is a best).
                if (b.k_min, b.id) > (h.k, h.id) {
                    break;
                }
            }
            let hit = if rest {
                search_rest(frame, path, b, best, &mut hints.rest[b.robot])
            } else {
                search_samples::<AVX>(frame, path, b, best, &mut hints.samples[b.robot])
            };
            if let Some(h) = hit {
                best = Some(h);
                winner = Some(i);
            }
        }
    }
    *hint = winner;
    best
}

/// The first sample robot `b` reaches if it beats `best` (earlier step, or the same step and
/// a lower id); `None` when it provably does not.
#[inline(always)]
fn search_samples<const AVX: bool>(
    frame: &Frame,
    path: &Path,
    b: &LineBound,
    best: Option<Hit>,
    split: &mut f32,
) -> Option<Hit> {
    let along = path.along;
    let dt = frame.dt;
    // Steps at or beyond this cannot win; u64 avoids overflow at u32::MAX.
    let bound: u64 = match best {
        Some(h) => {
            if (b.k_min, b.id) > (h.k, h.id) {
                return None;
            }
            h.k as u64 + (b.id < h.id) as u64
        }
        None => u64::MAX,
    };
    let r = &frame.robots[b.robot];
    let end = (bound.min(path.n as u64)) as usize; // exclusive
    // Where the robot would stop along the line if it braked now: time_1d is smallest there
    // and grows on both sides, so over a block of samples (along-line distances s_lo..s_hi,
    // monotone in k) the bound is smallest at the clamp of this point.
    let x_stop = b.along + b.v_along * b.v_along.abs() / (2.0 * r.amax);
    let mut k = b.k_min as usize;
    while k < end {
        let block_end = (k + BLOCK).min(end);
        let (s_lo, s_hi) = (
            along[k].min(along[block_end - 1]),
            along[k].max(along[block_end - 1]),
        );
        let x = x_stop.max(s_lo - ALONG_PAD).min(s_hi + ALONG_PAD);
        let t_last = (block_end - 1) as f32 * dt;
        if shrink(time_1d(x - b.along, b.v_along, b.vcap, r.amax)) <= t_last {
            if let Some(h) = scan::<AVX>(frame, path, b, r, k, block_end, split) {
                return Some(h);
            }
        }
        k = block_end;
    }
    None
}

/// Robot `b` reaching the ball at rest (the last sample), as `physics::intercept` defines it,
/// if that beats `best`; for a robot that reaches no sample of the path.
///
/// The step is `rest_step` of `time_2d`, which never falls as the time grows: so bounds on
/// the time that give the same step give the step, and a lower bound whose step already
/// loses proves the robot loses. The straight line's 1D time, then the split probes of
/// `time_2d_bounds` (warm from this robot's last rest search, `hint`) settle most robots;
/// the search itself runs only where they cannot.
#[inline]
fn search_rest(
    frame: &Frame,
    path: &Path,
    b: &LineBound,
    best: Option<Hit>,
    hint: &mut f32,
) -> Option<Hit> {
    let bound: u64 = match best {
        Some(h) => h.k as u64 + (b.id < h.id) as u64,
        None => u64::MAX,
    };
    let (n, dt) = (path.n, frame.dt);
    let k_rest = (n - 1) as u32;
    let step = |t: f32| rest_step(t, dt, k_rest) as u64;
    let r = &frame.robots[b.robot];
    let last_pos = path.pos(n - 1);
    if step(rest_lower_bound(r, last_pos, b.vcap)) >= bound {
        return None;
    }
    let settled = time_2d_bounds(r.pos, r.vel, last_pos, r.vmax, r.amax, hint, |lo, hi| {
        let k = step(lo);
        k >= bound || k == step(hi)
    });
    let k = match settled.map(|(lo, hi)| (step(lo), step(hi))) {
        Some((k_lo, _)) if k_lo >= bound => return None,
        Some((k_lo, k_hi)) if k_lo == k_hi => k_lo,
        _ => {
            let (t, c) = time_2d_split(r.pos, r.vel, last_pos, r.vmax, r.amax);
            *hint = c;
            step(t)
        }
    };
    (k < bound).then_some(Hit {
        id: b.id,
        k: k as u32,
        point: last_pos,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{Config, KickMode};
    use crate::geometry::Field;
    use crate::pass::{ActionGrid, Scene, reference};

    /// The plain and the AVX2 code give the same outcomes, and so does the reference on a
    /// reduced grid (the AVX2 one is what the other tests see on a machine that has it).
    #[test]
    fn plain_and_avx2_code_agree_with_the_reference() {
        let config = Config::default();
        let full = ActionGrid::from_config(&config);
        let reduced = ActionGrid::new(
            &[KickMode::Flat, KickMode::Chip],
            16,
            4,
            config.kick.min_speed,
            config.kick.flat_max_speed,
            config.kick.chip_max_speed,
        );
        for seed in 1..=3 {
            let scene = Scene::random(seed, Field::default());
            let frame = Frame::new(&config, &scene.world, scene.leader, scene.goalie).unwrap();
            let plain = outcomes_on(&frame, full.actions(), full.speeds as usize, false);
            let avx2 = outcomes_on(&frame, full.actions(), full.speeds as usize, true);
            assert_eq!(plain, avx2, "seed {seed}");
            assert!(plain.iter().filter(|o| o.ours.is_some()).count() > 100);
            let fast = outcomes_on(&frame, reduced.actions(), reduced.speeds as usize, false);
            assert_eq!(
                fast,
                reference::outcomes(&frame, reduced.actions()),
                "seed {seed}"
            );
        }
    }
}
