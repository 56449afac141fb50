//! The tracker against known trajectories seen through noisy, lossy, overlapping cameras:
//! Gaussian noise per camera, 30 % of packets dropped, some duplicated and some delivered
//! late, one camera dead half-way. The error bounds hold and no filter is ever restarted.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tikitaka::config::{Config, TeamColor};
use tikitaka::geometry::Vec2;
use tikitaka::physics::{BallParams, StraightBall};
use tikitaka::proto::{SslDetectionBall, SslDetectionFrame, SslDetectionRobot};
use tikitaka::world::{Frame, Tracker};

const DT: f64 = 1.0 / 60.0;
const KICK_T: f64 = 1.0;
const KICK_POS: Vec2 = Vec2::new(-1.0, -0.5);

fn gauss(rng: &mut impl Rng) -> f32 {
    let u1: f32 = rng.random_range(1e-7..1.0);
    let u2: f32 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos()
}

/// Truth: (position, velocity, heading) of blue 0 (circle), yellow 3 (back and forth).
fn blue0(t: f64) -> (Vec2, Vec2, f32) {
    let (r, w) = (1.5f32, 1.0f32);
    let a = w * t as f32;
    let p = Vec2::new(r * a.cos(), r * a.sin());
    let v = Vec2::new(-r * w * a.sin(), r * w * a.cos());
    (p, v, a + std::f32::consts::FRAC_PI_2)
}

fn yellow3(t: f64) -> (Vec2, Vec2, f32) {
    // x = 2 + 1.2 sin(0.8 t), heading turning at 0.5 rad/s through ±π.
    let p = Vec2::new(2.0 + 1.2 * (0.8 * t as f32).sin(), -2.0);
    let v = Vec2::new(1.2 * 0.8 * (0.8 * t as f32).cos(), 0.0);
    (p, v, 3.0 + 0.5 * t as f32)
}

fn ball(params: &BallParams, t: f64) -> (Vec2, Vec2) {
    if t < KICK_T {
        return (KICK_POS, Vec2::zeros());
    }
    let b = StraightBall::kicked(params, KICK_POS, Vec2::new(4.0, 0.8));
    let s = (t - KICK_T) as f32;
    (b.pos(s), b.vel(s))
}

/// Camera i sees: 0 x < 0.5, 1 x > −0.5, 2 y < 0.5, 3 y > −0.5 (every point by two or more).
fn sees(cam: u32, p: Vec2) -> bool {
    match cam {
        0 => p.x < 0.5,
        1 => p.x > -0.5,
        2 => p.y < 0.5,
        _ => p.y > -0.5,
    }
}

fn detection(rng: &mut impl Rng, p: Vec2, heading: f32, id: u32) -> SslDetectionRobot {
    let sigma = 0.003;
    SslDetectionRobot {
        confidence: 0.9,
        robot_id: Some(id),
        x: (p.x + sigma * gauss(rng)) * 1000.0,
        y: (p.y + sigma * gauss(rng)) * 1000.0,
        orientation: Some(tikitaka::world::frame::wrap_angle(
            heading + 0.01 * gauss(rng),
        )),
        pixel_x: 0.0,
        pixel_y: 0.0,
        height: None,
    }
}

#[test]
fn noisy_lossy_reordered_cameras_keep_the_error_bounds_without_resets() {
    let params = BallParams::default();
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut tracker = Tracker::new(&Config::default());
    let frame = Frame::new(TeamColor::Blue, false);
    let mut held_back: Vec<SslDetectionFrame> = Vec::new();
    let (mut worst_pos, mut worst_speed, mut sum_speed2, mut n) = (0.0f32, 0.0f32, 0.0f32, 0);
    let (mut worst_ball_pos, mut worst_ball_speed) = (0.0f32, 0.0f32);
    let mut sent = (0, 0, 0, 0); // delivered, dropped, duplicated, late
    let steps = 360; // 6 s
    for k in 0..steps {
        let t = 100.0 + k as f64 * DT; // the source clock does not start at 0
        let mut next_late = Vec::new();
        for cam in 0..4u32 {
            if cam == 2 && t > 103.0 {
                continue; // camera 2 dies half-way
            }
            let mut f = SslDetectionFrame {
                frame_number: k,
                t_capture: t,
                t_sent: t,
                camera_id: cam,
                ..Default::default()
            };
            let (p, _, h) = blue0(t - 100.0);
            if sees(cam, p) {
                f.robots_blue.push(detection(&mut rng, p, h, 0));
            }
            let (p, _, h) = yellow3(t - 100.0);
            if sees(cam, p) {
                f.robots_yellow.push(detection(&mut rng, p, h, 3));
            }
            let (p, _) = ball(&params, t - 100.0);
            if sees(cam, p) {
                f.balls.push(SslDetectionBall {
                    confidence: 0.95,
                    area: None,
                    x: (p.x + 0.003 * gauss(&mut rng)) * 1000.0,
                    y: (p.y + 0.003 * gauss(&mut rng)) * 1000.0,
                    z: None,
                    pixel_x: 0.0,
                    pixel_y: 0.0,
                });
            }
            let roll: f32 = rng.random();
            if roll < 0.3 {
                sent.1 += 1;
                continue;
            }
            if roll < 0.35 {
                next_late.push(f); // delivered one frame late, after newer frames
                sent.3 += 1;
                continue;
            }
            tracker.push_detection(&f, t);
            sent.0 += 1;
            if roll > 0.95 {
                tracker.push_detection(&f, t + 0.002);
                sent.2 += 1;
            }
        }
        // Late frames from the previous instant arrive now.
        // Frames held back at the previous instant arrive now, after this instant's.
        for f in std::mem::replace(&mut held_back, next_late) {
            tracker.push_detection(&f, t + 0.005);
        }
        if k < 30 {
            continue; // 0.5 s to converge
        }
        let w = tracker.world_at(t, &frame);
        let ts = t - 100.0;
        for (r, (p, v, _)) in [(w.our_robot(0), blue0(ts)), (w.their_robot(3), yellow3(ts))] {
            let r = r.expect("robot tracked all along");
            worst_pos = worst_pos.max((r.pos - p).norm());
            let e = (r.vel - v).norm();
            worst_speed = worst_speed.max(e);
            sum_speed2 += e * e;
            n += 1;
        }
        let (bp, bv) = ball(&params, ts);
        let b = w.ball.expect("ball tracked all along");
        if !(KICK_T - 0.02..KICK_T + 0.15).contains(&ts) {
            worst_ball_pos = worst_ball_pos.max((b.pos - bp).norm());
            worst_ball_speed = worst_ball_speed.max((b.vel - bv).norm());
        }
    }
    let rms_speed = (sum_speed2 / n as f32).sqrt();
    eprintln!(
        "synthetic: {sent:?} (delivered, dropped, duplicated, late); robots: worst position {worst_pos:.4} m, worst speed {worst_speed:.3} m/s, rms speed {rms_speed:.3} m/s; ball: worst position {worst_ball_pos:.4} m, worst speed {worst_ball_speed:.3} m/s; {:?}",
        tracker.stats()
    );
    assert!(worst_pos <= 0.02, "robot position error {worst_pos}");
    assert!(rms_speed <= 0.1, "robot speed error rms {rms_speed}");
    assert!(worst_speed <= 0.3, "robot speed error {worst_speed}");
    assert!(
        worst_ball_pos <= 0.02,
        "ball position error {worst_ball_pos}"
    );
    assert!(
        worst_ball_speed <= 0.2,
        "ball speed error {worst_ball_speed}"
    );
    let s = tracker.stats();
    assert_eq!(s.robots_started, 2, "no robot filter restarted: {s:?}");
    assert_eq!(s.balls_started, 1, "no ball filter restarted: {s:?}");
    assert_eq!(s.reinits, 0, "{s:?}");
    assert_eq!(s.duplicates, sent.2 as u64, "every duplicate recognised");
    assert!(s.late_applied > 0, "late frames were folded in");
    // The kick is seen once, with its speed (4.08 m/s).
    let kicks = tracker.take_kicks();
    assert_eq!(kicks.len(), 1, "{kicks:#?}");
    assert!((kicks[0].speed - 4.08).abs() < 0.3, "{:?}", kicks[0]);
    assert!(
        (kicks[0].time - (100.0 + KICK_T)).abs() < 0.03,
        "{:?}",
        kicks[0]
    );
}
