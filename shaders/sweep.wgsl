// The pass sweep on the GPU (src/pass/gpu.rs drives it).
//
// Three kernels per frame:
// `sample_main`: one invocation per action builds the kicked ball exactly as `physics::ball` does
// (StraightBall::kicked / ChipBall::kicked) and writes the samples P_k = P(k·dt) with the stop
// rules of `pass::frame::Frame::sample` (stop before the first sample outside the field, stop
// after the sample where the ball is at rest; chip: reachable at or below robot height).
// `intercept_main`: one invocation per (action, robot) applies `physics::intercept` to them: the
// first reachable k with lower bound ≤ k·dt and T_k ≤ k·dt, else the rest point at
// max(ceil(T/dt), n − 1) (+1 when k·dt < T). Two exact shortcuts skip work that cannot change
// the answer (see there).
// `reduce_main`: one invocation per action: the first interceptor of each team, earliest k, ties
// to the lower id (`pass::frame::earlier`, folded in robot order).
//
// Every formula is written in the same order of f32 operations as the Rust code so that the
// results agree bit for bit wherever the GPU rounds as IEEE does; vector norms are spelled out
// (sqrt(x*x + y*y), as nalgebra) instead of `length`. WGSL may assume that no NaN or infinity
// occurs, so the "unknown bracket end" of the α search is a flag, not a NaN.

struct Params {
    origin: vec2<f32>,
    dt: f32,
    half_length: f32,
    half_width: f32,
    robot_height: f32,
    n_actions: u32,
    n_robots: u32,
    acc_slide: f32,
    acc_roll: f32,
    k_switch: f32,
    stop_speed: f32,
    // cos and sin of the chip angle, computed on the CPU as `ChipBall::kicked` does.
    chip_cos: f32,
    chip_sin: f32,
    damping_z: f32,
    damping_xy_first_hop: f32,
    damping_xy_other_hops: f32,
    min_hop_height: f32,
    gravity: f32,
    // Invocations per row of the 2D dispatch grid, per kernel.
    stride_intercept: u32,
    stride_reduce: u32,
    // Samples per action in `samples` (the longest path of the grid, plus margin).
    sample_cap: u32,
    _pad1: u32,
    _pad2: u32,
}

struct Robot {
    pos: vec2<f32>,
    vel: vec2<f32>,
    vmax: f32,
    amax: f32,
    id: u32,
    // 0: ours, 1: theirs.
    team: u32,
}

struct FrameData {
    p: Params,
    robots: array<Robot>,
}

struct Action {
    // 0: flat, 1: chip.
    mode: u32,
    speed: f32,
    dir: vec2<f32>,
}

// Per action and robot: (found, k, sample index of the point, 0).
// Per action: (ours robot index, k, sample index, theirs robot index, k, sample index, 0, 0);
// a robot index of NONE means no interceptor.
const NONE: u32 = 0xffffffffu;
const MAX_SAMPLES: u32 = 65536u;
const MAX_HOPS: u32 = 8u;
const ALPHA_TOL: f32 = 1e-4;
// Rust's ALPHA_FALSI_STEPS (regula falsi, then bisection of the bit patterns) and its bound.
const ALPHA_FALSI_STEPS: u32 = 16u;
const ALPHA_MAX_ITER: u32 = 48u;
// 1 + 2e-6 in f32 arithmetic, as Rust's BRAKE_POINT_NUDGE.
const BRAKE_POINT_NUDGE: f32 = 1.0f + 2e-6f;
const F32_MAX: f32 = 3.40282347e38;

@group(0) @binding(0) var<storage, read> frame: FrameData;
@group(0) @binding(1) var<storage, read> actions: array<Action>;
@group(0) @binding(2) var<storage, read_write> per_robot: array<vec4<u32>>;
@group(0) @binding(3) var<storage, read_write> per_action: array<vec4<u32>>;
// Per action and team: !k of the best step found so far (0, i.e. !u32::MAX, when none; zeroed
// before each frame). Lets an invocation stop once it can no longer win (see intercept_main).
@group(0) @binding(4) var<storage, read_write> team_best: array<atomic<u32>>;
// Per action, `sample_cap` samples: (x, y, reachable ? 1 : 0, 0).
@group(0) @binding(5) var<storage, read_write> samples: array<vec4<f32>>;
// Per action: (n samples, 1 if the last one is at rest and reachable, 1 if the cap cut it, 0).
@group(0) @binding(6) var<storage, read_write> paths: array<vec4<u32>>;

// ---------------------------------------------------------------- bang-bang (physics::bangbang)

fn time_forward(d: f32, u: f32, vmax: f32, amax: f32, inv_a: f32) -> f32 {
    let peak2 = amax * d + 0.5 * u * u;
    if peak2 <= vmax * vmax {
        return (2.0 * sqrt(peak2) - u) * inv_a;
    }
    let cruise = d - (abs(vmax * vmax - u * u) + vmax * vmax) * (0.5 * inv_a);
    return (abs(vmax - u) + vmax) * inv_a + max(cruise, 0.0) / vmax;
}

fn time_1d(dx: f32, v0: f32, vmax: f32, amax: f32) -> f32 {
    var d = dx;
    var u = v0;
    if dx < 0.0 {
        d = -dx;
        u = -v0;
    }
    let inv_a = 1.0 / amax;
    let brake = u * u * (0.5 * inv_a);
    if u < 0.0 || brake > d {
        // u != 0 here, so sign() agrees with Rust's signum.
        let sgn = select(1.0, -1.0, u < 0.0);
        let rest = abs(d - sgn * brake);
        return abs(u) * inv_a + time_forward(rest, 0.0, vmax, amax, inv_a);
    }
    return time_forward(d, u, vmax, amax, inv_a);
}

// `axis_window`: where one axis' time stops being monotone in its share k (x: c, y: s).
// `ok` false = no window (Rust's None).
struct Window {
    ok: bool,
    kb: f32,
    ks: f32,
}

fn axis_window(d_in: f32, v: f32, vmax: f32, amax: f32) -> Window {
    var d = d_in;
    var u = v;
    if d_in < 0.0 {
        d = -d_in;
        u = -v;
    }
    var w: Window;
    w.ok = false;
    w.kb = 0.0;
    w.ks = 0.0;
    if u <= 0.0 || d * amax <= u * vmax {
        return w;
    }
    let kb = u * u / (2.0 * amax * d);
    if kb < 1.0 {
        w.ok = true;
        w.kb = kb;
        w.ks = min(u * u / (u * vmax + amax * d), 1.0);
    }
    return w;
}

// `axis_times` at c = cos α, s = sin α. A zero share means never: Rust's ∞ is the flag
// `x_inf` / `y_inf` here (the time is then F32_MAX and must not be used).
struct AxisTimes {
    tx: f32,
    ty: f32,
    x_inf: bool,
    y_inf: bool,
}

fn axis_times(d: vec2<f32>, v: vec2<f32>, vmax: f32, amax: f32, c: f32, s: f32) -> AxisTimes {
    var r: AxisTimes;
    r.tx = F32_MAX;
    r.ty = F32_MAX;
    r.x_inf = !(c > 0.0);
    r.y_inf = !(s > 0.0);
    if !r.x_inf {
        r.tx = time_1d(d.x, v.x, vmax * c, amax * c);
    }
    if !r.y_inf {
        r.ty = time_1d(d.y, v.y, vmax * s, amax * s);
    }
    return r;
}

// s (or c) from the other share: `other` in `solve_alpha`.
fn other_share(k: f32) -> f32 {
    return sqrt(max(1.0 - k * k, 0.0));
}

// `cross`: Anderson–Björck regula falsi for the sign change of g = Tx − Ty in (a, b), starting at c0;
// returns the best max(Tx, Ty) seen, starting from `best_in` (only the time of Rust's `Best` is
// needed). An infinite bracket end (Rust's ±∞) is `ga_inf` / `gb_inf`, its sign in ga / gb.
fn cross(
    d: vec2<f32>,
    v: vec2<f32>,
    vmax: f32,
    amax: f32,
    a_in: f32,
    ga_in: f32,
    ga_inf_in: bool,
    b_in: f32,
    gb_in: f32,
    gb_inf_in: bool,
    c0: f32,
    best_in: f32,
) -> f32 {
    var a = a_in;
    var ga = ga_in;
    var ga_inf = ga_inf_in;
    var b = b_in;
    var gb = gb_in;
    var gb_inf = gb_inf_in;
    var c = c0;
    var best = best_in;
    var last = 0;
    // The previous evaluation (c, g), for the secant while one end is infinite.
    var has_prev = false;
    var c_prev = 0.0;
    var g_prev = 0.0;
    for (var it = 0u; it < ALPHA_MAX_ITER; it++) {
        let s = sqrt(max(1.0 - c * c, 0.0));
        let at = axis_times(d, v, vmax, amax, c, s);
        if at.x_inf || at.y_inf {
            // max(Tx, Ty) = ∞ is never offered; g is not finite: stop.
            return best;
        }
        let tx = at.tx;
        let ty = at.ty;
        let t = max(tx, ty);
        if t < best {
            best = t;
        }
        let g = tx - ty;
        // `!g.is_finite()`: written as a comparison (false for ∞ and NaN).
        if abs(g) <= ALPHA_TOL || !(abs(g) <= F32_MAX) {
            return best;
        }
        let had_prev = has_prev;
        let cp = c_prev;
        let gp = g_prev;
        has_prev = true;
        c_prev = c;
        g_prev = g;
        // Anderson–Björck: the end replaced twice in a row was set last time, so it is finite.
        if (g > 0.0) == (ga > 0.0) {
            if last == 1 && !gb_inf {
                let m = 1.0 - g / ga;
                gb *= select(0.5, m, m > 0.0);
            }
            a = c;
            ga = g;
            ga_inf = false;
            last = 1;
        } else {
            if last == -1 && !ga_inf {
                let m = 1.0 - g / gb;
                ga *= select(0.5, m, m > 0.0);
            }
            b = c;
            gb = g;
            gb_inf = false;
            last = -1;
        }
        var lo = a;
        var hi = b;
        if !(a < b) {
            lo = b;
            hi = a;
        }
        // No float between the ends (both ≥ 0, so their bits are ordered like their values).
        let lo_bits = bitcast<u32>(lo);
        let hi_bits = bitcast<u32>(hi);
        let gap = select(0u, hi_bits - lo_bits, hi_bits > lo_bits);
        if gap <= 1u {
            return best;
        }
        if it >= ALPHA_FALSI_STEPS {
            c = bitcast<f32>(lo_bits + gap / 2u);
            continue;
        }
        var next: f32;
        if !ga_inf && !gb_inf {
            next = a + ga * (b - a) / (ga - gb);
        } else {
            // The secant through the last two evaluations where it lies inside, else the
            // scale-invariant step. Rust's NaN or ∞ (no previous evaluation, g = g_prev)
            // fails its bracket test: skipped here.
            var secant_inside = false;
            if had_prev && (g - gp) != 0.0 {
                next = c - g * (c - cp) / (g - gp);
                secant_inside = next > lo && next < hi;
            }
            if !secant_inside {
                let kx = tx * c;
                let ky = ty * s;
                let den = sqrt(kx * kx + ky * ky);
                // Rust divides by 0 into NaN, which the bracket test below rejects: same here.
                next = a;
                if den > 0.0 {
                    next = kx / den;
                }
            }
        }
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        c = next;
    }
    return best;
}

// `time_2d` = `solve_alpha(d, v, ..).2`: the same breakpoints, intervals, pruning and crossings.
fn time_2d(d: vec2<f32>, v: vec2<f32>, vmax: f32, amax: f32) -> f32 {
    let x_idle = d.x == 0.0 && v.x == 0.0;
    let y_idle = d.y == 0.0 && v.y == 0.0;
    if x_idle && y_idle {
        return 0.0;
    }
    if x_idle {
        return time_1d(d.y, v.y, vmax, amax);
    }
    if y_idle {
        return time_1d(d.x, v.x, vmax, amax);
    }
    // Breakpoints as exact (c, s) pairs: x's window in c, y's in s. A breakpoint that rounds
    // onto an end is that end (not added).
    var pc = array<f32, 6>(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    var ps = array<f32, 6>(1.0, 1.0, 1.0, 1.0, 1.0, 1.0);
    var n = 1u;
    let wx = axis_window(d.x, v.x, vmax, amax);
    if wx.ok {
        let kb = min(wx.kb * BRAKE_POINT_NUDGE, wx.ks);
        var bc = array<f32, 2>(kb, wx.ks);
        for (var j = 0u; j < 2u; j++) {
            let c = bc[j];
            let s = other_share(c);
            if c > 0.0 && s > 0.0 && c < 1.0 {
                pc[n] = c;
                ps[n] = s;
                n += 1u;
            }
        }
    }
    let wy = axis_window(d.y, v.y, vmax, amax);
    if wy.ok {
        let kb = min(wy.kb * BRAKE_POINT_NUDGE, wy.ks);
        var bs = array<f32, 2>(kb, wy.ks);
        for (var j = 0u; j < 2u; j++) {
            let s = bs[j];
            let c = other_share(s);
            if c > 0.0 && s > 0.0 && c < 1.0 {
                pc[n] = c;
                ps[n] = s;
                n += 1u;
            }
        }
    }
    var best = F32_MAX;
    if n == 1u {
        let k = 0.5 / amax;
        let ex = d.x - v.x * abs(v.x) * k;
        let ey = d.y - v.y * abs(v.y) * k;
        let en = sqrt(ex * ex + ey * ey);
        var seed = 0.5;
        if en > 0.0 {
            seed = abs(ex) / en;
        }
        seed = clamp(seed, 1e-3f, 1.0f - 1e-6f);
        // Brackets (0, +∞) and (1, −∞).
        return cross(d, v, vmax, amax, 0.0, 1.0, true, 1.0, -1.0, true, seed, best);
    }
    pc[n] = 1.0;
    ps[n] = 0.0;
    n += 1u;
    // Sort by c (insertion sort; Rust sorts unstably: only exact ties in c could order
    // differently). pts[0] = (0, 1) and pts[n − 1] = (1, 0) stay in place (0 < c < 1 between).
    for (var i = 2u; i < n - 1u; i++) {
        let kc = pc[i];
        let ks = ps[i];
        var j = i;
        while j > 1u && pc[j - 1u] > kc {
            pc[j] = pc[j - 1u];
            ps[j] = ps[j - 1u];
            j -= 1u;
        }
        pc[j] = kc;
        ps[j] = ks;
    }
    // Axis times at every breakpoint; at the ends an axis with no share never arrives (∞ in
    // Rust: F32_MAX here, only ever passed through min) and the other has the full limits.
    var tx = array<f32, 6>(F32_MAX, F32_MAX, F32_MAX, F32_MAX, F32_MAX, F32_MAX);
    var ty = array<f32, 6>(F32_MAX, F32_MAX, F32_MAX, F32_MAX, F32_MAX, F32_MAX);
    ty[0] = time_1d(d.y, v.y, vmax, amax);
    tx[n - 1u] = time_1d(d.x, v.x, vmax, amax);
    for (var i = 1u; i < n - 1u; i++) {
        let at = axis_times(d, v, vmax, amax, pc[i], ps[i]);
        tx[i] = at.tx;
        ty[i] = at.ty;
        let t = max(at.tx, at.ty);
        if t < best {
            best = t;
        }
    }
    for (var i = 0u; i < n - 1u; i++) {
        let a = pc[i];
        let b = pc[i + 1u];
        // g at the ends: +∞ at c = 0 (Tx = ∞), −∞ at c = 1 (Ty = ∞); finite in between.
        let ga_inf = i == 0u;
        let gb_inf = i + 1u == n - 1u;
        var ga = 1.0;
        if !ga_inf {
            ga = tx[i] - ty[i];
        }
        var gb = -1.0;
        if !gb_inf {
            gb = tx[i + 1u] - ty[i + 1u];
        }
        // Both axes are monotone on the interval: this bounds max(Tx, Ty) on it from below.
        let lowest = max(min(tx[i], tx[i + 1u]), min(ty[i], ty[i + 1u]));
        if (ga > 0.0) != (gb > 0.0) && b > a && lowest < best - ALPHA_TOL {
            best = cross(d, v, vmax, amax, a, ga, ga_inf, b, gb, gb_inf, 0.5 * (a + b), best);
        }
    }
    return best;
}

// `time_2d_lower_bound`: 1D times along and across the line to the target with the full
// acceleration and the speed bound v_bound of the α model, shrunk by 1e-5.
fn time_2d_lower_bound(p0: vec2<f32>, v0: vec2<f32>, p1: vec2<f32>, vmax: f32, amax: f32) -> f32 {
    let d = p1 - p0;
    let dist = sqrt(d.x * d.x + d.y * d.y);
    var v_along = 0.0;
    var v_across = sqrt(v0.x * v0.x + v0.y * v0.y);
    if dist > 0.0 {
        let u = vec2<f32>(d.x / dist, d.y / dist);
        v_along = v0.x * u.x + v0.y * u.y;
        v_across = u.x * v0.y - u.y * v0.x;
    }
    let v_big = max(v0.x * v0.x, v0.y * v0.y);
    var v_bound = vmax;
    if v_big > 0.0 {
        v_bound = sqrt(max(vmax * vmax + v_big, v0.x * v0.x + v0.y * v0.y));
    }
    let along = time_1d(dist, v_along, v_bound, amax);
    let across = time_1d(0.0, v_across, v_bound, amax);
    return max(along, across) * (1.0 - 1e-5);
}

// Slack taken off a lower bound before it may reject (as `pass::fast`).
fn shrink(t: f32) -> f32 {
    return t * (1.0 - 1e-4) - 1e-4;
}

// ---------------------------------------------------------------- balls (physics::ball)

struct Straight {
    p0: vec2<f32>,
    dir: vec2<f32>,
    v0: f32,
    vs: f32,
    t_slide: f32,
    t_roll: f32,
}

// `StraightBall::along`: direction and speed given apart (every kick is built this way).
fn straight_along(p0: vec2<f32>, dir: vec2<f32>, speed: f32, switch_speed: f32) -> Straight {
    let p = frame.p;
    let stop = p.stop_speed;
    var v0s = stop;
    if speed > stop {
        v0s = speed;
    }
    let vs = clamp(switch_speed, stop, v0s);
    var b: Straight;
    b.p0 = p0;
    b.dir = dir;
    b.v0 = v0s;
    b.vs = vs;
    b.t_slide = (v0s - vs) / p.acc_slide;
    b.t_roll = (vs - stop) / p.acc_roll;
    return b;
}

fn straight_pos(b: Straight, t: f32) -> vec2<f32> {
    let a_s = frame.p.acc_slide;
    let a_r = frame.p.acc_roll;
    let t1 = clamp(t, 0.0, b.t_slide);
    let t2 = clamp(t - b.t_slide, 0.0, b.t_roll);
    let dist = t1 * (b.v0 - 0.5 * a_s * t1) + t2 * (b.vs - 0.5 * a_r * t2);
    return vec2<f32>(b.p0.x + b.dir.x * dist, b.p0.y + b.dir.y * dist);
}

fn straight_stop_time(b: Straight) -> f32 {
    return b.t_slide + b.t_roll;
}

// The kicked ball of either mode, as module-scope private variables (one set per invocation):
// scalars apart from the hop tables, so that only the hop tables live in indexed memory (a
// software rasterizer such as lavapipe spills whole indexed aggregates to scratch memory).
var<private> b_chip: bool;
var<private> b_dir: vec2<f32>;
var<private> b_n_hops: u32;
var<private> b_roll_t: f32;
var<private> b_roll: Straight;
var<private> b_stop_time: f32;
var<private> hop_t: array<f32, 8>;
var<private> hop_p: array<vec2<f32>, 8>;
var<private> hop_vxy: array<f32, 8>;
var<private> hop_vz: array<f32, 8>;

fn ball_of(a: Action) {
    let p = frame.p;
    b_dir = a.dir;
    b_n_hops = 0u;
    b_roll_t = 0.0;
    if a.mode == 0u {
        // StraightBall::along(origin, dir, speed, k_switch · speed).
        b_chip = false;
        b_roll = straight_along(p.origin, a.dir, a.speed, p.k_switch * a.speed);
        b_stop_time = straight_stop_time(b_roll);
        return;
    }
    // ChipBall::kicked(origin, dir, speed).
    b_chip = true;
    let g = p.gravity;
    var vxy = a.speed * p.chip_cos;
    var vz = a.speed * p.chip_sin;
    var t = 0.0;
    var pos = p.origin;
    var n = 0u;
    while n < MAX_HOPS && vz * vz / (2.0 * g) >= p.min_hop_height {
        let flight = 2.0 * vz / g;
        hop_t[n] = t;
        hop_p[n] = pos;
        hop_vxy[n] = vxy;
        hop_vz[n] = vz;
        t += flight;
        let step = vxy * flight;
        pos = vec2<f32>(pos.x + a.dir.x * step, pos.y + a.dir.y * step);
        vz *= p.damping_z;
        if n == 0u {
            vxy *= p.damping_xy_first_hop;
        } else {
            vxy *= p.damping_xy_other_hops;
        }
        n += 1u;
    }
    b_n_hops = n;
    b_roll_t = t;
    b_roll = straight_along(pos, a.dir, vxy, vxy);
    b_stop_time = b_roll_t + straight_stop_time(b_roll);
}

// Ground position (xy) and height (z) at time t (`ChipBall::pos3`; flat: height 0).
fn ball_pos3(t_in: f32) -> vec3<f32> {
    if !b_chip {
        return vec3<f32>(straight_pos(b_roll, t_in), 0.0);
    }
    let t = max(t_in, 0.0);
    if t < b_roll_t {
        var i = b_n_hops;
        loop {
            if i == 0u {
                break;
            }
            i -= 1u;
            if t >= hop_t[i] {
                let tau = t - hop_t[i];
                let z = tau * (hop_vz[i] - 0.5 * frame.p.gravity * tau);
                let step = hop_vxy[i] * tau;
                let hp = hop_p[i];
                return vec3<f32>(hp.x + b_dir.x * step, hp.y + b_dir.y * step, max(z, 0.0));
            }
        }
    }
    return vec3<f32>(straight_pos(b_roll, t - b_roll_t), 0.0);
}

fn in_bounds(q: vec2<f32>) -> bool {
    return abs(q.x) <= frame.p.half_length && abs(q.y) <= frame.p.half_width;
}

// ---------------------------------------------------------------- kernels

// P_0..P_{n-1} of one action (`Frame::sample`: stop before the first sample outside the field,
// stop after the sample where the ball is at rest; a chip sample is reachable at or below the
// robot height).
@compute @workgroup_size(64)
fn sample_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = frame.p;
    let ai = gid.x + gid.y * p.stride_reduce;
    if ai >= p.n_actions {
        return;
    }
    ball_of(actions[ai]);
    let dt = p.dt;
    var n_max = 1u;
    if dt > 0.0 {
        n_max = MAX_SAMPLES;
    }
    let t_step = max(dt, 0.0);
    let base = ai * p.sample_cap;
    var n = 0u;
    var rest = 0u;
    var cut = 1u;
    for (var i = 0u; i < n_max; i++) {
        let t = f32(i) * t_step;
        let q = ball_pos3(t);
        if !in_bounds(q.xy) {
            cut = 0u;
            break;
        }
        if i >= p.sample_cap {
            // The CPU sized the buffer too small: report it, the caller falls back.
            break;
        }
        let reachable = q.z <= p.robot_height;
        samples[base + i] = vec4<f32>(q.x, q.y, select(0.0, 1.0, reachable), 0.0);
        n = i + 1u;
        if t >= b_stop_time {
            rest = select(0u, 1u, reachable);
            cut = 0u;
            break;
        }
    }
    if n == n_max {
        cut = 0u;
    }
    paths[ai] = vec4<u32>(n, rest, cut, 0u);
}

// The best step of the team so far for `slot` (u32::MAX: none yet).
fn best_of(slot: u32) -> u32 {
    return ~atomicLoad(&team_best[slot]);
}

// One robot's first interception of one action (physics::intercept on the samples), with two
// exact shortcuts:
// * Steps below k_min are not tested: every sample lies on the kick line, so the robot needs at
//   least the 1D time across the line (speed cap sqrt(|v0|² + vmax²), shrunk by the slack).
// * Once the step passes the best step its team has found for this action it stops: its own
//   step would be later, so it cannot be the first interceptor (ties in k are played out, the
//   reduction gives them to the lower id). Written as `Pruned` (2).
@compute @workgroup_size(64)
fn intercept_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = frame.p;
    let idx = gid.x + gid.y * p.stride_intercept;
    if p.n_robots == 0u || idx >= p.n_actions * p.n_robots {
        return;
    }
    let ai = idx / p.n_robots;
    let r = frame.robots[idx % p.n_robots];
    let u = actions[ai].dir;
    let path = paths[ai];
    let n = path.x;
    let slot = 2u * ai + min(r.team, 1u);
    let dt = p.dt;

    let w = r.pos - p.origin;
    let perp = u.x * w.y - u.y * w.x;
    let v_perp = u.x * r.vel.y - u.y * r.vel.x;
    let vcap = sqrt(r.vel.x * r.vel.x + r.vel.y * r.vel.y + r.vmax * r.vmax);
    let t_perp = shrink(time_1d(-perp, v_perp, vcap, r.amax));
    var k_min = 0u;
    if t_perp > 0.0 && dt > 0.0 {
        k_min = u32(ceil(t_perp / dt));
    }
    let base = ai * p.sample_cap;
    for (var i = k_min; i < n; i++) {
        if i > best_of(slot) {
            per_robot[idx] = vec4<u32>(2u, 0u, 0u, 0u);
            return;
        }
        let q = samples[base + i];
        let tk = f32(i) * dt;
        if q.z > 0.5 && !(time_2d_lower_bound(r.pos, r.vel, q.xy, r.vmax, r.amax) > tk) {
            if time_2d(q.xy - r.pos, r.vel, r.vmax, r.amax) <= tk {
                atomicMax(&team_best[slot], ~i);
                per_robot[idx] = vec4<u32>(1u, i, i, 0u);
                return;
            }
        }
    }
    if n > 0u && path.y == 1u {
        let k_rest = n - 1u;
        if max(k_rest, k_min) > best_of(slot) {
            per_robot[idx] = vec4<u32>(2u, 0u, 0u, 0u);
            return;
        }
        let last = samples[base + k_rest].xy;
        let t = time_2d(last - r.pos, r.vel, r.vmax, r.amax);
        var k = max(u32(ceil(t / dt)), k_rest);
        if f32(k) * dt < t && k != NONE {
            k += 1u;
        }
        atomicMax(&team_best[slot], ~k);
        per_robot[idx] = vec4<u32>(1u, k, k_rest, 0u);
        return;
    }
    per_robot[idx] = vec4<u32>(0u, 0u, 0u, 0u);
}

@compute @workgroup_size(64)
fn reduce_main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let p = frame.p;
    let ai = gid.x + gid.y * p.stride_reduce;
    if ai >= p.n_actions {
        return;
    }
    // Per team: robot index (NONE: none yet), k, id, sample index.
    var best_r = array<u32, 2>(NONE, NONE);
    var best_k = array<u32, 2>(0u, 0u);
    var best_id = array<u32, 2>(0u, 0u);
    var best_s = array<u32, 2>(0u, 0u);
    for (var ri = 0u; ri < p.n_robots; ri++) {
        let h = per_robot[ai * p.n_robots + ri];
        // 0: no interception, 2: pruned (cannot win).
        if h.x != 1u {
            continue;
        }
        let rb = frame.robots[ri];
        let tm = min(rb.team, 1u);
        let k = h.y;
        let better = best_r[tm] == NONE || k < best_k[tm] || (k == best_k[tm] && rb.id < best_id[tm]);
        if better {
            best_r[tm] = ri;
            best_k[tm] = k;
            best_id[tm] = rb.id;
            best_s[tm] = h.z;
        }
    }
    per_action[2u * ai] = vec4<u32>(best_r[0], best_k[0], best_s[0], best_r[1]);
    per_action[2u * ai + 1u] = vec4<u32>(best_k[1], best_s[1], paths[ai].z, 0u);
}
