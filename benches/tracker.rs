//! Tracker update cost for one full frame: 4 cameras × 22 robots + ball (every object seen by
//! two cameras, as in the overlaps of a real field), then `world_at`. Target ≤ 100 µs.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tikitaka::config::{Config, TeamColor};
use tikitaka::proto::{SslDetectionBall, SslDetectionFrame, SslDetectionRobot};
use tikitaka::world::{Frame, Tracker};

fn frames(k: u32) -> Vec<SslDetectionFrame> {
    let t = k as f64 / 60.0;
    (0..4u32)
        .map(|cam| {
            let robot = |id: u32, team: f32| SslDetectionRobot {
                confidence: 0.9,
                robot_id: Some(id),
                x: team * (500.0 + 400.0 * id as f32) + 500.0 * (t as f32).sin() + cam as f32,
                y: -4000.0 + 700.0 * id as f32 + 3.0 * ((k * 7 + id + cam) % 5) as f32,
                orientation: Some(0.1 * id as f32 + t as f32),
                pixel_x: 0.0,
                pixel_y: 0.0,
                height: None,
            };
            SslDetectionFrame {
                frame_number: k,
                t_capture: t,
                t_sent: t,
                camera_id: cam,
                robots_blue: (0..11).map(|i| robot(i, -1.0)).collect(),
                robots_yellow: (0..11).map(|i| robot(i, 1.0)).collect(),
                balls: vec![SslDetectionBall {
                    confidence: 0.9,
                    area: None,
                    x: 100.0 + 2000.0 * (t as f32).sin() + cam as f32,
                    y: 50.0,
                    z: None,
                    pixel_x: 0.0,
                    pixel_y: 0.0,
                }],
                ..Default::default()
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut tracker = Tracker::new(&Config::default());
    let frame = Frame::new(TeamColor::Blue, false);
    // Pre-built input: the bench measures the tracker, not the test data.
    let input: Vec<Vec<SslDetectionFrame>> = (0..600).map(frames).collect();
    for f in input.iter().take(60).flatten() {
        tracker.push_detection(f, f.t_capture);
    }
    let mut input = input;
    let mut k = 60usize;
    c.bench_function("tracker: 4 cameras x 22 robots + ball, then world", |b| {
        b.iter(|| {
            if k >= input.len() {
                // Replay the input later in time, so every frame stays new to the tracker.
                let shift = input.len() as f64 / 60.0;
                input
                    .iter_mut()
                    .flatten()
                    .for_each(|f| f.t_capture += shift);
                k = 0;
            }
            for f in &input[k] {
                tracker.push_detection(black_box(f), f.t_capture);
            }
            k += 1;
            black_box(tracker.world_at(input[k - 1][0].t_capture, &frame))
        })
    });
    let s = tracker.stats();
    assert_eq!(s.robots_started, 22, "every robot tracked all along: {s:?}");
    assert_eq!(s.ignored_detections, 0, "{s:?}");
}

criterion_group!(benches, bench);
criterion_main!(benches);
