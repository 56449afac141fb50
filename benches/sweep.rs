//! Full-size sweeps (2 × 128 × 16 actions, 11 v 11) per backend, plus the reference/fast ratio
//! on the same scenes. `cargo bench --bench sweep`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::time::Instant;
use tikitaka::config::{Config, SweepBackend};
use tikitaka::geometry::Field;
use tikitaka::pass::{Scene, Sweeper};

fn scenes() -> Vec<Scene> {
    (1..=4)
        .map(|s| Scene::random(s, Field::default()))
        .collect()
}

fn bench(c: &mut Criterion) {
    let config = Config::default();
    let scenes = scenes();
    let mut group = c.benchmark_group("sweep_full_grid");
    group.sample_size(20);
    for backend in [SweepBackend::Cpu, SweepBackend::Gpu] {
        let mut s = Sweeper::with_backend(&config, backend);
        if backend == SweepBackend::Gpu && s.gpu_unavailable.is_some() {
            eprintln!(
                "gpu backend skipped: {}",
                s.gpu_unavailable.as_deref().unwrap_or("")
            );
            continue;
        }
        let mut i = 0;
        group.bench_function(format!("{backend:?}").to_lowercase(), |b| {
            b.iter(|| {
                let sc = &scenes[i % scenes.len()];
                i += 1;
                s.sweep_with_goalie(&sc.world, sc.leader, sc.goalie)
                    .unwrap()
            })
        });
    }
    group.sample_size(10);
    let mut r = Sweeper::with_backend(&config, SweepBackend::Reference);
    group.bench_function("reference", |b| {
        b.iter(|| {
            r.sweep_with_goalie(&scenes[0].world, scenes[0].leader, scenes[0].goalie)
                .unwrap()
        })
    });
    group.finish();

    // The ratio on the same scenes, in the same run.
    let mut fast = Sweeper::with_backend(&config, SweepBackend::Cpu);
    let (mut tf, mut tr) = (0.0, 0.0);
    for sc in &scenes {
        let t = Instant::now();
        let a = r
            .sweep_with_goalie(&sc.world, sc.leader, sc.goalie)
            .unwrap();
        tr += t.elapsed().as_secs_f64();
        let t = Instant::now();
        let reps = 10;
        let mut b = None;
        for _ in 0..reps {
            b = Some(
                fast.sweep_with_goalie(&sc.world, sc.leader, sc.goalie)
                    .unwrap(),
            );
        }
        tf += t.elapsed().as_secs_f64() / reps as f64;
        assert_eq!(
            a.digest(),
            b.unwrap().digest(),
            "fast path differs from the reference"
        );
    }
    let n = scenes.len() as f64;
    println!(
        "reference {:.1} ms, fast {:.2} ms per sweep: x{:.1} (same digests on {} scenes)",
        tr / n * 1e3,
        tf / n * 1e3,
        tr / tf,
        scenes.len()
    );
}

/// The GPU path alone (upload, three kernels, readback: `GpuSweep::outcomes`), on the scenes
/// above, after checking that it gives the reference's digest on each of them.
fn bench_gpu(c: &mut Criterion) {
    use tikitaka::pass::gpu::GpuSweep;
    use tikitaka::pass::{ActionGrid, Frame, digest, reference};
    let config = Config::default();
    let grid = ActionGrid::from_config(&config);
    let mut gpu = match GpuSweep::new(&config, &grid) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("gpu_outcomes skipped: {e:#}");
            return;
        }
    };
    let frames: Vec<Frame> = scenes()
        .iter()
        .map(|s| Frame::new(&config, &s.world, s.leader, s.goalie).unwrap())
        .collect();
    let mut same = 0;
    for f in &frames {
        let a = digest(&reference::outcomes(f, grid.actions()));
        let b = digest(&gpu.outcomes(f, grid.actions()).unwrap());
        same += (a == b) as usize;
    }
    println!(
        "gpu adapter {}: same digest as the reference on {same} of {} scenes",
        gpu.adapter(),
        frames.len()
    );
    let mut group = c.benchmark_group("sweep_full_grid");
    group.sample_size(20);
    let mut i = 0;
    group.bench_function("gpu_outcomes", |b| {
        b.iter(|| {
            let f = &frames[i % frames.len()];
            i += 1;
            gpu.outcomes(f, grid.actions()).unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench, bench_gpu);
criterion_main!(benches);
