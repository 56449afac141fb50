//! The fast path's per-step bounds and proofs, [`LANES`] steps at a time.
//!
//! Plain loops over fixed-size arrays, branch-free (both sides of every case computed, then
//! selected), so that the compiler turns them into vector instructions. A step they reject
//! provably fails (each bound is the same formula as its scalar twin, shrunk by far more than
//! the rounding of either), so how the compiler vectorizes or rounds those cannot change an
//! answer. A step they prove in time (see [`bound_2d`]) rests on a split's time computed by
//! exactly the operations of the α search's own evaluation ([`time_1d`] here is
//! `physics::time_1d` operation for operation, and Rust neither reorders nor fuses float
//! operations), with the margin of `time_2d`'s guarantee; every other step goes through the
//! exact test.

/// Steps per batch.
pub const LANES: usize = 8;

/// One value per lane.
pub type Lanes = [f32; LANES];

/// [`crate::physics::time_1d`], lane by lane, without branches: the same cases (mirror so the
/// target lies ahead; moving away or too fast to stop: brake, then rest to rest; otherwise
/// accelerate, cruise, brake), each computed for every lane and then selected.
#[inline(always)]
pub fn time_1d(dx: &Lanes, v0: &Lanes, vmax: &Lanes, amax: &Lanes) -> Lanes {
    let mut out = [0.0; LANES];
    for i in 0..LANES {
        let (a, vm) = (amax[i], vmax[i]);
        let inv_a = 1.0 / a;
        let neg = dx[i] < 0.0;
        let d = if neg { -dx[i] } else { dx[i] };
        let u = if neg { -v0[i] } else { v0[i] };
        let brake = u * u * (0.5 * inv_a);
        let back = (u < 0.0) | (brake > d);
        let rest = (d - 1f32.copysign(u) * brake).abs();
        let (d, u0) = if back { (rest, 0.0) } else { (d, u) };
        // time_forward(d, u0, vm, a): triangle or trapezoid.
        let peak2 = a * d + 0.5 * u0 * u0;
        let triangle = (2.0 * peak2.sqrt() - u0) * inv_a;
        let cruise = d - ((vm * vm - u0 * u0).abs() + vm * vm) * (0.5 * inv_a);
        let trapezoid = ((vm - u0).abs() + vm) * inv_a + cruise.max(0.0) / vm;
        let forward = if peak2 <= vm * vm {
            triangle
        } else {
            trapezoid
        };
        out[i] = if back {
            u.abs() * inv_a + forward
        } else {
            forward
        };
    }
    out
}

/// Every lane set to `x`.
#[inline(always)]
pub fn splat(x: f32) -> Lanes {
    [x; LANES]
}

/// The lanes whose bound `t`, shrunk like the fast path's other bounds, does not exceed `tk`
/// (bit i = lane i); a NaN bound keeps its lane.
///
/// With `AVX` the test is one vector compare and a sign-bit move: the compiler builds the mask
/// bit by bit otherwise (≈ 50 instructions). `AVX` may only be true in code compiled for AVX
/// (the fast path's `direction_avx2`), where the intrinsics inline.
#[inline(always)]
pub fn keep<const AVX: bool>(t: &Lanes, tk: &Lanes, shrink: impl Fn(f32) -> f32) -> u32 {
    let mut shrunk = [0.0; LANES];
    for i in 0..LANES {
        shrunk[i] = shrink(t[i]);
    }
    #[cfg(target_arch = "x86_64")]
    if AVX {
        use std::arch::x86_64::{_CMP_GT_OQ, _mm256_cmp_ps, _mm256_loadu_ps, _mm256_movemask_ps};
        // SAFETY: `AVX` is only set where the CPU has AVX2 (see above); the loads read
        // exactly the 8 lanes of the two arrays. "Greater, ordered" is false for NaN, as is
        // the plain test below.
        let rejected = unsafe {
            _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_GT_OQ>(
                _mm256_loadu_ps(shrunk.as_ptr()),
                _mm256_loadu_ps(tk.as_ptr()),
            ))
        };
        return !(rejected as u32) & ((1 << LANES) - 1);
    }
    let mut mask = 0;
    for i in 0..LANES {
        // Written so that NaN keeps its lane.
        let rejected = shrunk[i] > tk[i];
        mask |= (!rejected as u32) << i;
    }
    mask
}

/// The lanes with `t <= limit` (bit i = lane i); a NaN is never within. One vector compare
/// and a sign-bit move with `AVX` (see [`keep`]).
#[inline(always)]
pub fn within<const AVX: bool>(t: &Lanes, limit: &Lanes) -> u32 {
    #[cfg(target_arch = "x86_64")]
    if AVX {
        use std::arch::x86_64::{_CMP_LE_OQ, _mm256_cmp_ps, _mm256_loadu_ps, _mm256_movemask_ps};
        // SAFETY: as in `keep`; "less or equal, ordered" is false for NaN, as is the plain
        // test below.
        return unsafe {
            _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(
                _mm256_loadu_ps(t.as_ptr()),
                _mm256_loadu_ps(limit.as_ptr()),
            ))
        } as u32;
    }
    let mut mask = 0;
    for i in 0..LANES {
        mask |= ((t[i] <= limit[i]) as u32) << i;
    }
    mask
}

/// A robot, as the 2D bound of [`bound_2d`] sees it.
pub struct Mover {
    pub vel: (f32, f32),
    pub vmax: f32,
    pub amax: f32,
    /// The speed cap of [`crate::physics::time_2d_lower_bound`].
    pub v_bound: f32,
}

/// Split probes per lane in [`bound_2d`].
const PROBES: usize = 8;

/// The smaller of `a` and `b` (either when one is NaN), as one vector instruction.
#[inline(always)]
pub fn min(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// The larger of `a` and `b` (either when one is NaN), as one vector instruction.
#[inline(always)]
pub fn max(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// A lower bound on `time_2d` to the targets at offsets (dx, dy) from the robot, lane by
/// lane, for the lanes in `live` (the others are not computed to any purpose): the larger of
/// [`crate::physics::time_2d_lower_bound`] (1D times along and across the line to the
/// target) and the split bound of [`crate::physics::time_2d_decide`] with [`PROBES`] probes
/// from the split `c0` (cos α), lane by lane (see there why it is valid: the lower of the two
/// axes' envelopes at a probe bounds every split beyond it, and a bracket of two probes
/// every split between). Stops early once every lane in `live` is either rejected or proven
/// in time (see below).
///
/// Returns the bounds, the last split probed in each lane, and the lanes that a probe proved
/// to arrive by `tk` (its time at most `proving[i]`, see
/// [`crate::physics::proving_split_time`]): the probes are splits exactly as the α search
/// evaluates them (s = sqrt(max(1 − c², 0)), the same 1D formula, the same operations), so
/// this is `time_2d_decide`'s "yes", valid for robots with no idle axis (the caller's test).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn bound_2d<const AVX: bool>(
    dx: &Lanes,
    dy: &Lanes,
    m: &Mover,
    c0: f32,
    tk: &Lanes,
    proving: &Lanes,
    live: u32,
    shrink: impl Fn(f32) -> f32 + Copy,
) -> (Lanes, Lanes, u32) {
    let (vx, vy) = m.vel;
    let mut dist = [0.0; LANES];
    let mut v_along = [0.0; LANES];
    let mut v_across = [0.0; LANES];
    let speed = (vx * vx + vy * vy).sqrt();
    for i in 0..LANES {
        let n = (dx[i] * dx[i] + dy[i] * dy[i]).sqrt();
        // Where n = 0 so are dx and dy: scaling by 1 / the least normal number instead gives
        // u = 0 without a branch (and |u| < 1 for a subnormal n, which only shrinks both
        // speeds, and so the bound).
        let inv = 1.0 / max(n, f32::MIN_POSITIVE);
        let (ux, uy) = (dx[i] * inv, dy[i] * inv);
        dist[i] = n;
        v_along[i] = vx * ux + vy * uy;
        let across = ux * vy - uy * vx;
        v_across[i] = if n > 0.0 { across } else { speed };
    }
    let (vb, a) = (splat(m.v_bound), splat(m.amax));
    let along = time_1d(&dist, &v_along, &vb, &a);
    let mut out = [0.0; LANES];
    let inv_a = 1.0 / m.amax;
    for i in 0..LANES {
        // time_1d(0, v_across, v_bound, amax) in closed form: brake (|v|/a) and come back
        // rest to rest over v²/2a, a triangle (its peak |v|/√2 stays below v_bound ≥ |v|).
        let across = v_across[i].abs() * (1.0 + std::f32::consts::SQRT_2) * inv_a;
        out[i] = max(along[i], across);
    }
    // The split bound, bracketed lane by lane: at c = 0 the x axis has no share, at c = 1
    // the y axis has none. A robot at rest starts from the direction to each target (the α
    // search's seed, exact for it), any other from `c0`.
    let mut c = splat(c0);
    if vx == 0.0 && vy == 0.0 {
        for i in 0..LANES {
            let seed = dx[i].abs() / max(dist[i], f32::MIN_POSITIVE);
            c[i] = seed.clamp(1e-4, 1.0 - 1e-6);
        }
    }
    let mut s = splat(0.0);
    for i in 0..LANES {
        s[i] = max(1.0 - c[i] * c[i], 0.0).sqrt();
    }
    let (mut c_lo, mut x_lo, mut y_lo) = (splat(0.0), splat(f32::INFINITY), splat(0.0));
    let (mut c_hi, mut x_hi, mut y_hi) = (splat(1.0), splat(0.0), splat(f32::INFINITY));
    let mut sure = 0;
    for _ in 0..PROBES {
        if keep::<AVX>(&out, tk, shrink) & live & !sure == 0 {
            break;
        }
        let (x, tx) = axis_floor(dx, vx, m.vmax, m.amax, &c);
        let (y, ty) = axis_floor(dy, vy, m.vmax, m.amax, &s);
        // The split's own axis times, where its shares were not raised to the least share
        // (each axis tested on its own, so that a NaN fails).
        let mut split_x = [0.0; LANES];
        for i in 0..LANES {
            let exact = (c[i] >= MIN_SHARE) & (s[i] >= MIN_SHARE);
            split_x[i] = if exact { tx[i] } else { f32::INFINITY };
        }
        sure |= within::<AVX>(&split_x, proving) & within::<AVX>(&ty, proving);
        // Simple select loops (rather than one loop with many), which vectorize.
        for i in 0..LANES {
            let lo = x[i] >= y[i];
            c_lo[i] = if lo { c[i] } else { c_lo[i] };
            x_lo[i] = if lo { x[i] } else { x_lo[i] };
            y_lo[i] = if lo { y[i] } else { y_lo[i] };
        }
        for i in 0..LANES {
            let lo = x[i] >= y[i];
            c_hi[i] = if lo { c_hi[i] } else { c[i] };
            x_hi[i] = if lo { x_hi[i] } else { x[i] };
            y_hi[i] = if lo { y_hi[i] } else { y[i] };
        }
        for i in 0..LANES {
            let floor = min(min(x_lo[i], y_hi[i]), max(x_hi[i], y_lo[i]));
            out[i] = max(out[i], floor);
        }
        // The next probe: as if each time were inversely proportional to its share, else
        // the bracket's middle; s from c as the α search computes it.
        for i in 0..LANES {
            let (kx, ky) = (x[i] * c[i], y[i] * s[i]);
            let nc = kx / (kx * kx + ky * ky).sqrt();
            let mid = 0.5 * (c_lo[i] + c_hi[i]);
            let inside = (nc > c_lo[i]) & (nc < c_hi[i]);
            c[i] = if inside { nc } else { mid };
            s[i] = max(1.0 - c[i] * c[i], 0.0).sqrt();
        }
    }
    (out, c, sure & live)
}

/// Shares below this are raised to it by [`axis_floor`].
const MIN_SHARE: f32 = 1e-6;

/// The lowest time of one axis at any share up to `k` (lane by lane; see
/// `physics::bangbang::axis_probe`): its time at `k`, or the braking point's 2d/u where a
/// window may lie below `k` (taken 1e-3 early, relative, against rounding); and the time at
/// `k` itself.
///
/// Shares are taken at least [`MIN_SHARE`]: a share that rounded to 0 would give 0/0 (a NaN
/// that the bracket's min and max would silently drop), and a larger share only lowers the
/// envelope (it covers more shares), so the bound stays valid.
#[inline(always)]
fn axis_floor(dx: &Lanes, v0: f32, vmax: f32, amax: f32, k: &Lanes) -> (Lanes, Lanes) {
    let mut k = *k;
    let mut vk = [0.0; LANES];
    let mut ak = [0.0; LANES];
    for i in 0..LANES {
        k[i] = max(k[i], MIN_SHARE);
        vk[i] = vmax * k[i];
        ak[i] = amax * k[i];
    }
    let t = time_1d(dx, &splat(v0), &vk, &ak);
    let mut out = [0.0; LANES];
    for i in 0..LANES {
        let d = dx[i].abs();
        let u = if dx[i] < 0.0 { -v0 } else { v0 };
        let window = (u > 0.0) & (d * amax > u * vmax) & (k[i] * (2.0 * amax * d) >= u * u * 0.999);
        let brake = 2.0 * d / u;
        out[i] = if window { min(t[i], brake) } else { t[i] };
    }
    (out, t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Vec2;
    use crate::physics::{time_1d as time_1d_scalar, time_2d};

    fn uniform(seed: u32) -> impl FnMut(f32, f32) -> f32 {
        let mut s = seed;
        move |lo, hi| {
            s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            lo + (hi - lo) * (s >> 8) as f32 / (1u32 << 24) as f32
        }
    }

    fn shrink(t: f32) -> f32 {
        t * (1.0 - 1e-4) - 1e-4
    }

    /// The lane formula is the scalar one (up to rounding).
    #[test]
    fn time_1d_lanes_match_scalar() {
        let mut r = uniform(7);
        for _ in 0..20_000 {
            let dx: Lanes = std::array::from_fn(|_| r(-10.0, 10.0));
            let v: Lanes = std::array::from_fn(|_| r(-5.0, 5.0));
            let t = time_1d(&dx, &v, &splat(3.0), &splat(4.5));
            for i in 0..LANES {
                let s = time_1d_scalar(dx[i], v[i], 3.0, 4.5);
                assert!(
                    (t[i] - s).abs() <= 1e-5 * s.max(1.0),
                    "{} {} {s}",
                    dx[i],
                    v[i]
                );
            }
        }
    }

    /// The 2D bound never exceeds `time_2d` (once shrunk), whatever the split it starts
    /// from, for moving robots, targets on an axis and robots idle on one axis; and a lane
    /// it proves in time (no idle axis) is in time, while most clear cases are proven.
    #[test]
    fn bound_2d_is_a_lower_bound() {
        let mut r = uniform(11);
        let (mut proven, mut clear) = (0u32, 0u32);
        for case in 0..20_000 {
            let v = match case % 4 {
                0 => Vec2::zeros(),
                1 => Vec2::new(0.0, r(-4.0, 4.0)),
                _ => Vec2::new(r(-4.0, 4.0), r(-4.0, 4.0)),
            };
            let dx: Lanes = std::array::from_fn(|i| if i == 0 { 0.0 } else { r(-12.0, 12.0) });
            let dy: Lanes = std::array::from_fn(|i| if i == 1 { 0.0 } else { r(-9.0, 9.0) });
            let m = Mover {
                vel: (v.x, v.y),
                vmax: 3.0,
                amax: 4.5,
                v_bound: (9.0 + v.x.powi(2).max(v.y.powi(2)))
                    .max(v.norm_squared())
                    .sqrt(),
            };
            let c0 = r(1e-4, 1.0 - 1e-6);
            let t: Lanes = std::array::from_fn(|i| {
                time_2d(Vec2::zeros(), v, Vec2::new(dx[i], dy[i]), 3.0, 4.5)
            });
            let goal: Lanes = std::array::from_fn(|i| t[i] * r(0.5, 1.5));
            let proving = goal.map(crate::physics::proving_split_time);
            let (bound, _, sure) =
                bound_2d::<false>(&dx, &dy, &m, c0, &goal, &proving, 0xff, shrink);
            for i in 0..LANES {
                assert!(
                    !(shrink(bound[i]) > t[i]),
                    "v {v:?} d {} {} t {} bound {}",
                    dx[i],
                    dy[i],
                    t[i],
                    bound[i]
                );
                let idle = crate::physics::has_idle_axis(dx[i], dy[i], v);
                if sure & (1 << i) != 0 && !idle {
                    assert!(
                        t[i] <= goal[i],
                        "v {v:?} d {} {} t {} goal {}",
                        dx[i],
                        dy[i],
                        t[i],
                        goal[i]
                    );
                    proven += 1;
                }
                clear += (t[i] * 1.05 < goal[i]) as u32;
            }
        }
        println!("proven in time: {proven} of {clear} clear cases");
        assert!(proven * 2 > clear, "{proven} of {clear}");
    }
}
