//! Behaviour of the physics models against independent references: a time-stepped simulation of
//! the time-optimal feedback law (1D), a fine search over α (2D), and grSim's recorded ball.

use proptest::prelude::*;
use tikitaka::physics::*;

const VMAX: f32 = 3.0;
const AMAX: f32 = 4.5;

/// Time-stepped simulation (f64) of the time-optimal 1D feedback law: steer the velocity at full
/// acceleration towards sign(r)·min(vmax, v_curve(r)), v_curve = the braking curve sqrt(2 a |r|)
/// evaluated where the step ends (so that tracking it never overshoots). Returns the time to
/// reach the target at rest (to 1 nm: at an exact braking point a µm of overshoot costs ms).
fn simulate_1d(dx: f64, v0: f64, vmax: f64, amax: f64) -> f64 {
    let dt = 2e-5;
    let (mut x, mut v, mut t) = (0.0f64, v0, 0.0f64);
    while t < 60.0 {
        let r = dx - x;
        if r.abs() < 1e-9 && v.abs() < 1e-6 {
            return t;
        }
        let (sg, rr, vv) = (r.signum(), r.abs(), v * r.signum());
        // On the braking curve (up to a cruise shorter than a step): the rest is exact braking.
        // Stepping it to the end would chatter around the target for a few ms. Outside the
        // curve, however slightly, the overshoot and its return trip are real: keep stepping.
        let gap = rr - vv * vv / (2.0 * amax);
        if vv > 0.0 && gap > -1e-12 && gap < 1.5 * vv * dt {
            return t + vv / amax;
        }
        // Speed after this step such that the state ends on the curve: v² = 2a(r − (v0+v)dt/2).
        let q = rr - 0.5 * vv * dt;
        let curve = if q > 0.0 {
            0.5 * (-amax * dt + (amax * amax * dt * dt + 8.0 * amax * q).sqrt())
        } else {
            0.0
        };
        let v_des = sg * vmax.min(curve);
        let a = ((v_des - v) / dt).clamp(-amax, amax);
        x += dt * (v + 0.5 * a * dt);
        v += a * dt;
        t += dt;
    }
    f64::INFINITY
}

/// Fine search over α of max(Tx, Ty) with the closed-form 1D times: a grid of 20 000 steps, then
/// a 100× finer grid around its best point (the optimum can sit in a narrow dip where an axis
/// brakes exactly onto its target).
fn brute_2d(d: Vec2, v: Vec2, vmax: f32, amax: f32) -> (f32, f32) {
    let f = |alpha: f64| {
        let (c, s) = (alpha.cos() as f32, alpha.sin() as f32);
        let tx = axis_time(d.x, v.x, vmax * c, amax * c);
        let ty = axis_time(d.y, v.y, vmax * s, amax * s);
        tx.max(ty)
    };
    let grid = |lo: f64, hi: f64, n: usize| {
        let mut best = (f32::INFINITY, lo);
        for i in 0..=n {
            let alpha = lo + (hi - lo) * i as f64 / n as f64;
            let t = f(alpha);
            if t < best.0 {
                best = (t, alpha);
            }
        }
        best
    };
    let step = std::f64::consts::FRAC_PI_2 / 20_000.0;
    let (_, a) = grid(0.0, std::f64::consts::FRAC_PI_2, 20_000);
    let (t, a) = grid(
        (a - step).max(0.0),
        (a + step).min(std::f64::consts::FRAC_PI_2),
        200,
    );
    (t, a as f32)
}

/// 1D time where an axis with zero limits can only stay put.
fn axis_time(dx: f32, v0: f32, vmax: f32, amax: f32) -> f32 {
    if dx == 0.0 && v0 == 0.0 {
        0.0
    } else if vmax <= 0.0 {
        f32::INFINITY
    } else {
        time_1d(dx, v0, vmax, amax)
    }
}

fn vec2(range: f32) -> impl Strategy<Value = Vec2> {
    (-range..range, -range..range).prop_map(|(x, y)| Vec2::new(x, y))
}

/// 96 cases a property unless `PROPTEST_CASES` says otherwise (e.g. 5000 for a long soak).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(96)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn time_1d_matches_simulation(dx in -8.0f32..8.0, v0 in -5.0f32..5.0) {
        let t = time_1d(dx, v0, VMAX, AMAX);
        let sim = simulate_1d(dx as f64, v0 as f64, VMAX as f64, AMAX as f64) as f32;
        prop_assert!((t - sim).abs() <= 1e-3, "closed {t} sim {sim}");
    }

    #[test]
    fn traj_1d_follows_limits_and_ends_at_rest(x0 in -5.0f32..5.0, v0 in -5.0f32..5.0, x1 in -5.0f32..5.0) {
        let tr = Traj1d::plan(x0, v0, x1, VMAX, AMAX);
        let t = tr.duration();
        prop_assert!((t - time_1d(x1 - x0, v0, VMAX, AMAX)).abs() < 1e-4);
        prop_assert!((tr.pos(t) - x1).abs() < 1e-6 && tr.vel(t) == 0.0);
        // Continuous at the end: no jump onto the target.
        prop_assert!((tr.pos(t - 1e-4) - x1).abs() < 1e-3, "{} vs {x1}", tr.pos(t - 1e-4));
        for i in 0..200 {
            let s = t * i as f32 / 200.0;
            prop_assert!(tr.acc(s).abs() <= AMAX * 1.0001);
            // Only a start above vmax may exceed it, and then only while braking down.
            prop_assert!(tr.vel(s).abs() <= VMAX.max(v0.abs()) * 1.0001 + 1e-4);
        }
    }

    #[test]
    fn time_2d_matches_fine_alpha_search(p1 in vec2(6.0), v0 in vec2(3.5)) {
        let t = time_2d(Vec2::zeros(), v0, p1, VMAX, AMAX);
        let (brute, alpha) = brute_2d(p1, v0, VMAX, AMAX);
        prop_assert!(t <= brute + 1e-3 && t >= brute - 1e-3, "fast {t} brute {brute}");
        // The brute optimum's axes, simulated step by step, agree with their closed forms.
        let (c, s) = (alpha.cos(), alpha.sin());
        for (d, v, k) in [(p1.x, v0.x, c), (p1.y, v0.y, s)] {
            if k > 1e-3 {
                let sim = simulate_1d(d as f64, v as f64, (VMAX * k) as f64, (AMAX * k) as f64);
                let closed = axis_time(d, v, VMAX * k, AMAX * k);
                prop_assert!((sim as f32 - closed).abs() < 1e-3, "axis d {d} v {v} k {k}: sim {sim} closed {closed}");
            }
        }
    }

    #[test]
    fn at_most_decides_exactly_like_time_2d(
        p0 in vec2(6.0), v0 in vec2(4.0), p1 in vec2(6.0), rel in -0.02f32..0.02, abs in -2e-3f32..2e-3,
    ) {
        // Times close to the answer (where an early stop could go wrong) and far from it.
        let t = time_2d(p0, v0, p1, VMAX, AMAX);
        for goal in [t, t * (1.0 + rel), t + abs, t * 0.5, t * 2.0, 0.0, t - 1e-6, t + 1e-6] {
            prop_assert_eq!(time_2d_at_most(p0, v0, p1, VMAX, AMAX, goal), t <= goal, "t {} goal {}", t, goal);
        }
    }

    #[test]
    fn lower_bound_never_exceeds_time_2d(p0 in vec2(6.0), v0 in vec2(4.0), p1 in vec2(6.0)) {
        let t = time_2d(p0, v0, p1, VMAX, AMAX);
        let lb = time_2d_lower_bound(p0, v0, p1, VMAX, AMAX);
        prop_assert!(lb <= t, "lb {lb} > t {t}");
        prop_assert!(lb >= 0.0);
    }

    #[test]
    fn traj_2d_ends_at_target_at_rest_within_limits(p0 in vec2(6.0), v0 in vec2(2.0), p1 in vec2(6.0)) {
        let tr = Traj2d::plan(p0, v0, p1, VMAX, AMAX);
        let t = tr.duration();
        prop_assert!((t - time_2d(p0, v0, p1, VMAX, AMAX)).abs() < 1e-4);
        prop_assert!((tr.pos(t) - p1).norm() < 1e-5 && tr.vel(t).norm() == 0.0);
        prop_assert!((tr.pos(t - 1e-4) - p1).norm() < 1e-3);
        let (c, s) = (tr.alpha().cos(), tr.alpha().sin());
        for i in 0..100 {
            let t = t * i as f32 / 100.0;
            prop_assert!(tr.acc(t).norm() <= AMAX * 1.001);
            // Each axis: within its share of vmax, or braking down from its start speed.
            let v = tr.vel(t);
            prop_assert!(v.x.abs() <= (VMAX * c).max(v0.x.abs()) * 1.001 + 1e-4);
            prop_assert!(v.y.abs() <= (VMAX * s).max(v0.y.abs()) * 1.001 + 1e-4);
        }
    }

    #[test]
    fn interception_is_the_first_feasible_step(
        ball_p in vec2(5.0), ball_v in vec2(5.0), robot in vec2(5.5), robot_v in vec2(2.0),
    ) {
        let dt = 1.0 / 60.0;
        let ball = StraightBall::kicked(&BallParams::default(), ball_p, ball_v);
        let mut s = Vec::new();
        sample_straight(&ball, dt, &FieldBounds::DIVISION_A, &mut s);
        let found = intercept(&s, dt, robot, robot_v, VMAX, AMAX);
        let t_at = |p: Vec2| time_2d(robot, robot_v, p, VMAX, AMAX);
        let first = (0..s.len()).find(|&k| t_at(s[k].pos) <= k as f32 * dt);
        match (found, first) {
            (Some(i), Some(k)) => {
                prop_assert_eq!(i.k as usize, k);
                prop_assert!(t_at(i.point) <= i.time);
            }
            (Some(i), None) => {
                // Only the rest point can be reached after the last step.
                let last = s.last().unwrap();
                prop_assert!(last.at_rest && i.point == last.pos);
                prop_assert!(i.time >= t_at(last.pos) && i.time < t_at(last.pos) + dt + 1e-4);
            }
            (None, Some(k)) => prop_assert!(false, "missed step {k}"),
            (None, None) => prop_assert!(!s.last().is_some_and(|b| b.at_rest)),
        }
    }

    #[test]
    fn chip_steps_above_robot_height_are_skipped(speed in 2.0f32..8.0, robot in vec2(5.5)) {
        let dt = 1.0 / 60.0;
        let ball = ChipBall::kicked(&BallParams::default(), Vec2::new(-3.0, 0.0), Vec2::new(1.0, 0.0), speed);
        let mut s = Vec::new();
        sample_chip(&ball, dt, &FieldBounds::DIVISION_A, 0.15, &mut s);
        for (k, b) in s.iter().enumerate() {
            prop_assert_eq!(b.reachable, ball.pos3(k as f32 * dt).1 <= 0.15);
        }
        if let Some(i) = intercept(&s, dt, robot, Vec2::zeros(), VMAX, AMAX) {
            let k = (i.k as usize).min(s.len() - 1);
            prop_assert!(s[k].reachable);
        }
    }
}

#[test]
fn robot_under_a_chip_waits_for_it_to_come_down() {
    let dt = 1.0 / 60.0;
    let ball = ChipBall::kicked(
        &BallParams::default(),
        Vec2::zeros(),
        Vec2::new(1.0, 0.0),
        5.0,
    );
    let mut s = Vec::new();
    sample_chip(&ball, dt, &FieldBounds::DIVISION_A, 0.15, &mut s);
    assert!(s.iter().any(|b| !b.reachable));
    // A robot standing right at the kick point would touch the ball at k = 0.
    let i = intercept(&s, dt, Vec2::new(0.3, 0.0), Vec2::zeros(), VMAX, AMAX).unwrap();
    assert!(s[i.k as usize].reachable);
    let first_landing = ball.hops()[0].time;
    assert!(i.time < 0.1 || i.time >= first_landing - 0.1, "{i:?}");
}

#[test]
fn ball_position_is_monotone_and_stops() {
    let p = BallParams::default();
    let b = StraightBall::kicked(&p, Vec2::zeros(), Vec2::new(4.0, 0.0));
    let mut last = -1.0;
    for i in 0..=5000 {
        let d = b.distance(i as f32 * 1e-3);
        assert!(d >= last);
        last = d;
    }
    assert_eq!(b.speed(b.stop_time()), 0.0);
}

/// Stop distance and time from the fitted model: (v0² − vs²)/(2 a_s) + vs²/(2 a_r).
#[test]
fn stop_figures_at_1_2_4_mps() {
    let p = BallParams::default();
    for v0 in [1.0f32, 2.0, 4.0] {
        let b = StraightBall::kicked(&p, Vec2::zeros(), Vec2::new(v0, 0.0));
        let vs = v0 * 5.0 / 7.0;
        let d = (v0 * v0 - vs * vs) / (2.0 * 10.3) + vs * vs / (2.0 * 0.7);
        assert!((b.stop_distance() / d - 1.0).abs() < 0.01);
    }
}

/// grSim's figure (protocols.md): a 4 m/s flat pass goes 5.89 m and stops after 4.06 s. The
/// figure is for a 4 m/s kick *command*: the ball leaves at `kick.efficiency` of it (the same
/// kicker loss that turns 12 m/s into 11.7), and from there the fitted model (10.3 / 0.70 / 5/7)
/// holds it within 1 %.
#[test]
fn grsim_four_metre_per_second_pass() {
    let config = tikitaka::config::Config::default();
    let p = config.ball_params();
    let command = 4.0;
    let ball_speed = command * config.kick.efficiency;
    assert!((config.kick_command_speed(ball_speed) - command).abs() < 1e-6);
    let b = StraightBall::kicked(&p, Vec2::zeros(), Vec2::new(ball_speed, 0.0));
    assert!(
        (b.stop_distance() / 5.89 - 1.0).abs() < 0.01,
        "{}",
        b.stop_distance()
    );
    assert!(
        (b.stop_time() / 4.06 - 1.0).abs() < 0.01,
        "{}",
        b.stop_time()
    );
}

/// grSim's recorded ball (tests/data/grsim/vision_10s.json): once rolling, the model predicts
/// where and when it is. Timeline points: t = 1.1 s (-4.748, -2.153) at 2.108 m/s, at rest at
/// (-1.621, -1.526) by ≈4.1 s; t = 7.5 s (2.52, 2.5) at 1.844 m/s, t = 9.9 s x = 4.932 at 0.197.
#[test]
fn rolling_ball_matches_grsim_capture() {
    let p = BallParams::default();
    let (a, b) = (Vec2::new(-4.748, -2.153), Vec2::new(-1.621, -1.526));
    let v = (b - a).normalize() * 2.108;
    let ball = StraightBall::with_switch_speed(&p, a, v, v.norm());
    assert!(((ball.stop_pos() - a).norm() / (b - a).norm() - 1.0).abs() < 0.01);
    assert!((1.1 + ball.stop_time() - 4.1).abs() < 0.05);
    let ball =
        StraightBall::with_switch_speed(&p, Vec2::new(2.52, 2.5), Vec2::new(1.844, 0.0), 1.844);
    assert!((ball.pos(2.4).x - 4.932).abs() < 0.02);
    assert!((ball.speed(2.4) - 0.197).abs() < 0.04);
}
