//! The tracker on a real grSim capture (noise off): positions, speeds and the kick against the
//! scripted ground truth in vision_10s.json.

use std::path::Path;
use tikitaka::cli::track::{Input, read_inputs};
use tikitaka::config::{Config, TeamColor};
use tikitaka::geometry::Vec2;
use tikitaka::world::kick::RobotKey;
use tikitaka::world::{Frame, Tracker, World};

const CAPTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/grsim/vision_10s.bin"
);
const TRUTH: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/grsim/vision_10s.json"
);

/// One merged frame: capture time, first receive time, the world after it.
struct Merged {
    t_capture: f64,
    receive: f64,
    world: World,
}

fn run() -> (Vec<Merged>, Tracker, Vec<tikitaka::world::KickEvent>) {
    let (inputs, bad) = read_inputs(Path::new(CAPTURE)).expect("capture reads");
    assert_eq!(bad, 0);
    let mut tracker = Tracker::new(&Config::default());
    let frame = Frame::new(TeamColor::Blue, false);
    let mut out: Vec<Merged> = Vec::new();
    let mut kicks = Vec::new();
    let mut current: Option<(f64, f64)> = None;
    for i in &inputs {
        let Input::Vision(p, recv) = i else { continue };
        if let Some(g) = &p.geometry {
            tracker.push_geometry(g);
        }
        let Some(d) = &p.detection else { continue };
        if let Some((t, r)) = current {
            if d.t_capture > t + 1e-4 {
                out.push(Merged {
                    t_capture: t,
                    receive: r,
                    world: tracker.world_at(t, &frame),
                });
                kicks.extend(tracker.take_kicks());
                current = None;
            }
        }
        tracker.push_detection(d, *recv);
        if current.is_none() {
            current = Some((d.t_capture, *recv));
        }
    }
    if let Some((t, r)) = current {
        out.push(Merged {
            t_capture: t,
            receive: r,
            world: tracker.world_at(t, &frame),
        });
        kicks.extend(tracker.take_kicks());
    }
    (out, tracker, kicks)
}

fn truth() -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(TRUTH).expect("truth file")).expect("json")
}

fn xy(v: &serde_json::Value) -> Vec2 {
    Vec2::new(v[0].as_f64().unwrap() as f32, v[1].as_f64().unwrap() as f32)
}

/// The timeline is sampled in receive time: entry `t_s` is the first merged frame received at
/// or after `t_s` seconds from the first datagram (this maps all 21 entries to frames whose
/// positions match to < 1 mm; simulated time runs ~2 % slower than the wall clock).
fn frame_at(frames: &[Merged], t_s: f64) -> &Merged {
    let r0 = frames[0].receive;
    frames
        .iter()
        .find(|f| f.receive - r0 >= t_s - 1e-6)
        .expect("frame for timeline entry")
}

/// Scripted speeds (m/s) where the motion is steady; `None` while a robot accelerates.
fn scripted_speed(object: &str, t: f64) -> Option<f32> {
    match object {
        "blue0" => match t {
            t if (0.5..=1.5).contains(&t) => Some(1.5),
            t if (3.0..=3.5).contains(&t) => Some(1.5),
            t if (5.0..=5.6).contains(&t) => Some(1.5),
            t if t >= 6.5 => Some(0.0),
            _ => None,
        },
        "blue1" => (t >= 0.5).then_some(1.0),
        "yellow0" => match t {
            t if (0.5..=2.1).contains(&t) => Some(1.118),
            t if t >= 7.0 => Some(0.0),
            _ => None,
        },
        _ => None,
    }
}

#[test]
fn robots_and_rolling_ball_match_the_timeline() {
    let (frames, tracker, _) = run();
    assert_eq!(frames.len(), 589, "one merged frame per capture instant");
    let truth = truth();
    let mut checked = (0, 0, 0, 0);
    let mut worst = [0.0f32; 4]; // robot pos, robot speed, ball pos, ball speed
    for e in truth["timeline"].as_array().unwrap() {
        let t = e["t_s"].as_f64().unwrap();
        let f = frame_at(&frames, t);
        let w = &f.world;
        for (key, robot) in [
            ("blue0", w.our_robot(0)),
            ("blue1", w.our_robot(1)),
            ("yellow0", w.their_robot(0)),
        ] {
            let r = robot.unwrap_or_else(|| panic!("{key} tracked at {t}"));
            let want = xy(&e[key]);
            let err = (r.pos - want).norm();
            assert!(
                err <= 0.02,
                "{key} at t={t}: {:?} vs {want:?}: {err:.4} m",
                r.pos
            );
            worst[0] = worst[0].max(err);
            checked.0 += 1;
            let heading = e[key][2].as_f64().unwrap() as f32;
            let d = tikitaka::world::frame::wrap_angle(r.orientation - heading).abs();
            assert!(
                d <= 0.02,
                "{key} heading at t={t}: {} vs {heading}",
                r.orientation
            );
            if let Some(speed) = scripted_speed(key, t) {
                let err = (r.vel.norm() - speed).abs();
                assert!(
                    err <= 0.1,
                    "{key} at t={t}: speed {} vs {speed}",
                    r.vel.norm()
                );
                worst[1] = worst[1].max(err);
                checked.1 += 1;
            }
        }
        // The ball while it rolls (first roll 1.11..4.1 s, second from 7.36 s).
        let rolling = (1.5..=4.0).contains(&t) || t >= 7.5;
        let b = w.ball.unwrap_or_else(|| panic!("ball tracked at {t}"));
        let want = xy(&e["ball"]);
        if rolling {
            let err = (b.pos - want).norm();
            assert!(
                err <= 0.02,
                "ball at t={t}: {:?} vs {want:?}: {err:.4} m",
                b.pos
            );
            worst[2] = worst[2].max(err);
            let speed = e["ball_speed_mps"].as_f64().unwrap() as f32;
            let err = (b.vel.norm() - speed).abs();
            assert!(
                err <= 0.1,
                "ball at t={t}: speed {} vs {speed}",
                b.vel.norm()
            );
            worst[3] = worst[3].max(err);
            assert!(!b.sliding, "rolling at {t}");
            checked.2 += 1;
        } else if e["ball_speed_mps"].as_f64().unwrap() == 0.0 && t > 0.0 {
            assert!((b.pos - want).norm() <= 0.02, "ball at rest at t={t}");
            checked.3 += 1;
        }
    }
    assert!(
        checked.0 == 63 && checked.1 >= 40 && checked.2 == 10 && checked.3 >= 6,
        "{checked:?}"
    );
    eprintln!(
        "worst errors: robot position {:.4} m, robot speed {:.4} m/s, ball position {:.4} m, ball speed {:.4} m/s",
        worst[0], worst[1], worst[2], worst[3]
    );
    let s = tracker.stats();
    // grSim repeats objects in the camera overlaps: all must merge, with no spurious re-init
    // (the one re-init is the ball teleported across the field at 5.5 s).
    assert_eq!(s.robots_started, 22, "{s:?}");
    assert_eq!(s.reinits, 1, "{s:?}");
}

#[test]
fn kick_of_blue_2_is_detected_with_its_speed() {
    let (frames, _, kicks) = run();
    let r0 = frames[0].receive;
    let wall = |t_capture: f64| {
        let f = frames
            .iter()
            .min_by(|a, b| {
                (a.t_capture - t_capture)
                    .abs()
                    .total_cmp(&(b.t_capture - t_capture).abs())
            })
            .unwrap();
        f.receive - r0 + (t_capture - f.t_capture)
    };
    let blue2: Vec<_> = kicks
        .iter()
        .filter(|k| {
            k.kicker
                == Some(RobotKey {
                    color: TeamColor::Blue,
                    id: 2,
                })
        })
        .collect();
    assert_eq!(blue2.len(), 1, "exactly one kick by blue 2: {kicks:#?}");
    let k = blue2[0];
    let t = wall(k.time);
    assert!(
        (t - 7.267).abs() < 0.05,
        "kick at {t} (wall) / {} (capture)",
        k.time
    );
    assert!((k.speed - 2.73).abs() <= 0.3, "kick speed {}", k.speed);
    assert!(k.direction.abs() < 0.05, "kicked along +x: {}", k.direction);
    assert!(!k.chip);
    eprintln!(
        "blue 2 kick: t = {t:.3} s (wall), speed {:.3} m/s, direction {:.4} rad",
        k.speed, k.direction
    );
    // The ball teleported with 3.06 m/s at 1.0 s is a kick without a kicker.
    let first = kicks
        .iter()
        .find(|k| (wall(k.time) - 1.0).abs() < 0.05)
        .expect("teleport kick");
    assert!(first.kicker.is_none());
    assert!((first.speed - 3.06).abs() < 0.3, "{}", first.speed);
    assert_eq!(kicks.len(), 2, "{kicks:#?}");
}
