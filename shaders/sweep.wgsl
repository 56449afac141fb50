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
const ALPHA_MAX_ITER: u32 = 40u;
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

fn time_forward(d: f32, u: f32, vmax: f32, amax: f32) -> f32 {
    let peak2 = amax * d + 0.5 * u * u;
    if peak2 <= vmax * vmax {
        return (2.0 * sqrt(peak2) - u) / amax;
    }
    let cruise = d - (abs(vmax * vmax - u * u) + vmax * vmax) / (2.0 * amax);
    return (abs(vmax - u) + vmax) / amax + max(cruise, 0.0) / vmax;
}

fn time_1d(dx: f32, v0: f32, vmax: f32, amax: f32) -> f32 {
    var d = dx;
    var u = v0;
    if dx < 0.0 {
        d = -dx;
        u = -v0;
    }
    let brake = u * u / (2.0 * amax);
    if u < 0.0 || brake > d {
        // u != 0 here, so sign() agrees with Rust's signum.
        let sgn = select(1.0, -1.0, u < 0.0);
        let rest = abs(d - sgn * brake);
        return abs(u) / amax + time_forward(rest, 0.0, vmax, amax);
    }
    return time_forward(d, u, vmax, amax);
}

// `time_2d` = `solve_alpha(d, v, ..).2`: same seed, Illinois steps, stopping rules.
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
    let k = 0.5 / amax;
    let ex = d.x - v.x * abs(v.x) * k;
    let ey = d.y - v.y * abs(v.y) * k;
    let en = sqrt(ex * ex + ey * ey);
    var c = 0.5;
    if en > 0.0 {
        c = abs(ex) / en;
    }
    c = clamp(c, 1e-3, 1.0 - 1e-6);
    var lo = 0.0;
    var hi = 1.0;
    var g_lo = 0.0;
    var g_hi = 0.0;
    var known_lo = false;
    var known_hi = false;
    var last_side = 0;
    var best_t = F32_MAX;
    for (var it = 0u; it < ALPHA_MAX_ITER; it++) {
        let s = sqrt(max(1.0 - c * c, 0.0));
        let tx = time_1d(d.x, v.x, vmax * c, amax * c);
        let ty = time_1d(d.y, v.y, vmax * s, amax * s);
        let t = max(tx, ty);
        if t < best_t {
            best_t = t;
        }
        let g = tx - ty;
        if abs(g) <= ALPHA_TOL {
            break;
        }
        if g > 0.0 {
            lo = c;
            g_lo = g;
            known_lo = true;
            if last_side > 0 {
                g_hi *= 0.5;
            }
            last_side = 1;
        } else {
            hi = c;
            g_hi = g;
            known_hi = true;
            if last_side < 0 {
                g_lo *= 0.5;
            }
            last_side = -1;
        }
        if hi - lo < 1e-7 {
            break;
        }
        var next: f32;
        if known_lo && known_hi {
            next = lo + g_lo * (hi - lo) / (g_lo - g_hi);
        } else {
            let kx = tx * c;
            let ky = ty * s;
            next = kx / sqrt(kx * kx + ky * ky);
        }
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        c = next;
    }
    return best_t;
}

// Slack taken off every lower bound before it may reject (as `pass::fast`).
fn shrink(t: f32) -> f32 {
    return t * (1.0 - 1e-4) - 1e-4;
}

// Whether time_2d(d, v) <= tk, decided as early as possible inside a step-for-step copy of the
// α search above (`pass::fast::alpha_decides`): the best max(Tx, Ty) so far <= tk proves yes
// (the very numbers time_2d would return from), min(Tx(c2), Ty(c1)) over the bracket shrunk by
// the slack > tk proves no (Tx falls and Ty rises with c). Idle axes: time_2d itself.
fn reaches_by(d: vec2<f32>, v: vec2<f32>, vmax: f32, amax: f32, tk: f32) -> bool {
    let x_idle = d.x == 0.0 && v.x == 0.0;
    let y_idle = d.y == 0.0 && v.y == 0.0;
    if x_idle || y_idle {
        return time_2d(d, v, vmax, amax) <= tk;
    }
    let k = 0.5 / amax;
    let ex = d.x - v.x * abs(v.x) * k;
    let ey = d.y - v.y * abs(v.y) * k;
    let en = sqrt(ex * ex + ey * ey);
    var c = 0.5;
    if en > 0.0 {
        c = abs(ex) / en;
    }
    c = clamp(c, 1e-3, 1.0 - 1e-6);
    var lo = 0.0;
    var hi = 1.0;
    var g_lo = 0.0;
    var g_hi = 0.0;
    var known_lo = false;
    var known_hi = false;
    var last_side = 0;
    var best_t = F32_MAX;
    var ty_lo = 0.0;
    var tx_hi = 0.0;
    var lower = 0.0;
    for (var it = 0u; it < ALPHA_MAX_ITER; it++) {
        let s = sqrt(max(1.0 - c * c, 0.0));
        let tx = time_1d(d.x, v.x, vmax * c, amax * c);
        let ty = time_1d(d.y, v.y, vmax * s, amax * s);
        let t = max(tx, ty);
        if t < best_t {
            best_t = t;
        }
        if best_t <= tk {
            return true;
        }
        lower = max(lower, min(tx, ty));
        let g = tx - ty;
        if abs(g) <= ALPHA_TOL {
            break;
        }
        if g > 0.0 {
            lo = c;
            g_lo = g;
            known_lo = true;
            ty_lo = ty;
            if last_side > 0 {
                g_hi *= 0.5;
            }
            last_side = 1;
        } else {
            hi = c;
            g_hi = g;
            known_hi = true;
            tx_hi = tx;
            if last_side < 0 {
                g_lo *= 0.5;
            }
            last_side = -1;
        }
        if lo > 0.0 && hi < 1.0 {
            lower = max(lower, min(tx_hi, ty_lo));
        }
        if shrink(lower) > tk {
            return false;
        }
        if hi - lo < 1e-7 {
            break;
        }
        var next: f32;
        if known_lo && known_hi {
            next = lo + g_lo * (hi - lo) / (g_lo - g_hi);
        } else {
            let kx = tx * c;
            let ky = ty * s;
            next = kx / sqrt(kx * kx + ky * ky);
        }
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        c = next;
    }
    return best_t <= tk;
}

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
    let along = time_1d(dist, v_along, vmax, amax);
    let across = time_1d(0.0, v_across, vmax, amax);
    return max(along, across) * (1.0 - 1e-5);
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

// `StraightBall::with_switch_speed`.
fn straight_new(p0: vec2<f32>, v0: vec2<f32>, switch_speed: f32) -> Straight {
    let p = frame.p;
    let speed = sqrt(v0.x * v0.x + v0.y * v0.y);
    let stop = p.stop_speed;
    var dir = vec2<f32>(1.0, 0.0);
    if speed > 0.0 {
        dir = vec2<f32>(v0.x / speed, v0.y / speed);
    }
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
        // StraightBall::kicked(origin, dir * speed).
        b_chip = false;
        let v0 = vec2<f32>(a.dir.x * a.speed, a.dir.y * a.speed);
        let speed = sqrt(v0.x * v0.x + v0.y * v0.y);
        b_roll = straight_new(p.origin, v0, p.k_switch * speed);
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
    b_roll = straight_new(pos, vec2<f32>(a.dir.x * vxy, a.dir.y * vxy), vxy);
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
            if reaches_by(q.xy - r.pos, r.vel, r.vmax, r.amax, tk) {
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
