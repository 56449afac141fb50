//! `cargo bench --bench physics`: time_2d (the sweep's hot function) and intercept per call.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tikitaka::physics::*;

/// Deterministic pseudo-random scenes over the field (an LCG: no dependency, same every run).
fn scenes(n: usize) -> Vec<(Vec2, Vec2, Vec2)> {
    let mut s = 0x2545_f491u32;
    let mut r = move |lo: f32, hi: f32| {
        s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        lo + (hi - lo) * (s >> 8) as f32 / (1u32 << 24) as f32
    };
    (0..n)
        .map(|_| {
            let p0 = Vec2::new(r(-6.0, 6.0), r(-4.5, 4.5));
            let v0 = Vec2::new(r(-2.5, 2.5), r(-2.5, 2.5));
            let p1 = Vec2::new(r(-6.0, 6.0), r(-4.5, 4.5));
            (p0, v0, p1)
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let cases = scenes(1024);
    let still: Vec<_> = cases
        .iter()
        .map(|&(p0, _, p1)| (p0, Vec2::zeros(), p1))
        .collect();
    for (name, set) in [("time_2d/moving", &cases), ("time_2d/at_rest", &still)] {
        c.bench_function(name, |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for &(p0, v0, p1) in set.iter() {
                    acc += time_2d(black_box(p0), black_box(v0), black_box(p1), 3.0, 4.5);
                }
                acc
            })
        });
    }
    c.bench_function("time_2d_lower_bound", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &(p0, v0, p1) in cases.iter() {
                acc += time_2d_lower_bound(black_box(p0), black_box(v0), black_box(p1), 3.0, 4.5);
            }
            acc
        })
    });
    // The paper's 4 m/s pass from (−6, 0) against robots all over the field.
    let params = BallParams::default();
    let ball = StraightBall::kicked(&params, Vec2::new(-6.0, 0.0), Vec2::new(4.0, 0.0));
    let mut samples = Vec::new();
    sample_straight(&ball, 1.0 / 60.0, &FieldBounds::DIVISION_A, &mut samples);
    c.bench_function("intercept/4mps_pass", |b| {
        b.iter(|| {
            let mut hits = 0u32;
            for &(p0, v0, _) in cases.iter() {
                let i = intercept(black_box(&samples), 1.0 / 60.0, p0, v0, 3.0, 4.5);
                hits += i.map_or(0, |i| i.k);
            }
            hits
        })
    });
    c.bench_function("sample_straight/4mps_pass", |b| {
        b.iter(|| {
            sample_straight(
                black_box(&ball),
                1.0 / 60.0,
                &FieldBounds::DIVISION_A,
                &mut samples,
            );
            samples.len()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
