//! Scorer throughput on one frame's worth of candidates (4096 CACOPs, the default grid):
//! the fast MLP forward pass (the live path), burn's forward pass on the same weights, and the
//! linear scorer. `cargo bench --bench score`.

use criterion::{Criterion, criterion_group, criterion_main};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use tikitaka::config::Config;
use tikitaka::score::linear::LinearScorer;
use tikitaka::score::mlp::{QNet, cpu};
use tikitaka::score::{FeatureVec, N, Scorer};

fn rows(n: usize) -> Vec<FeatureVec> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    (0..n)
        .map(|_| std::array::from_fn(|_| rng.random_range(0.0..1.0)))
        .collect()
}

fn bench(c: &mut Criterion) {
    let config = Config::builtin().expect("built-in config");
    let x = rows(4096);
    let device = cpu();
    let hidden = config.score.hidden.clone();
    let net = QNet::init(&hidden, &mut ChaCha8Rng::seed_from_u64(2), &device);
    let fast = net.export();
    let mut out = vec![0.0; x.len()];
    c.bench_function(&format!("mlp_fast_4096_{hidden:?}"), |b| {
        b.iter(|| fast.forward_into(black_box(&x), &mut out))
    });
    c.bench_function(&format!("mlp_burn_4096_{hidden:?}"), |b| {
        b.iter(|| net.values(black_box(&x), &device))
    });
    let wide = QNet::init(&[64, 64], &mut ChaCha8Rng::seed_from_u64(3), &device).export();
    c.bench_function("mlp_fast_4096_[64, 64]", |b| {
        b.iter(|| wide.forward_into(black_box(&x), &mut out))
    });
    let mut lin = LinearScorer::from_config(&config.score).expect("weights");
    c.bench_function("linear_4096", |b| b.iter(|| lin.score_batch(black_box(&x))));
    assert_eq!(x[0].len(), N);
}

criterion_group!(benches, bench);
criterion_main!(benches);
