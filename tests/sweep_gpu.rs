//! The GPU sweep (wgpu, `shaders/sweep.wgsl`) returns the reference's outcomes: every action's
//! first interceptor per team (id, k, point), hence the same feasible set, except where a
//! decision T_k ≤ k·Δt lies within 1e-5 s of a tie (f32 on the GPU may round differently).
//! Those near-ties are proven to be near-ties robot by robot, counted, printed and bounded.
//!
//! Without an adapter the test is skipped (it prints why), unless TIKITAKA_REQUIRE_GPU=1 (CI,
//! which installs lavapipe), where it fails with the reason.

use tikitaka::config::{Config, KickMode, SweepBackend};
use tikitaka::geometry::{Field, Vec2};
use tikitaka::pass::frame::{Outcome, earlier};
use tikitaka::pass::gpu::{GpuSweep, RobotStep};
use tikitaka::pass::{ActionGrid, Frame, Hit, Scene, Sweeper, Team, judge_all, reference};
use tikitaka::physics::{Interception, intercept, time_2d};

/// A decision within this of a tie (s) may go either way in f32.
const NEAR_TIE_S: f32 = 1e-5;

fn reduced_grid(c: &Config) -> ActionGrid {
    ActionGrid::new(
        &[KickMode::Flat, KickMode::Chip],
        16,
        4,
        c.kick.min_speed,
        c.kick.flat_max_speed,
        c.kick.chip_max_speed,
    )
}

/// CI sets TIKITAKA_REQUIRE_GPU=1: there a missing adapter is a failure, not a skip.
fn gpu_required() -> bool {
    std::env::var("TIKITAKA_REQUIRE_GPU").as_deref() == Ok("1")
}

/// The GPU sweep, or `None` (skip) when no adapter exists and the GPU is not required.
fn gpu_or_skip(c: &Config, grid: &ActionGrid) -> Option<GpuSweep> {
    match GpuSweep::new(c, grid) {
        Ok(g) => {
            eprintln!("GPU adapter: {}", g.adapter());
            Some(g)
        }
        Err(e) => {
            if gpu_required() {
                panic!("TIKITAKA_REQUIRE_GPU=1 but the GPU sweep is unavailable: {e:#}");
            }
            eprintln!("skipped: GPU sweep unavailable ({e:#}); set TIKITAKA_REQUIRE_GPU=1 to fail");
            None
        }
    }
}

/// A few edge cases layered over random scenes (as the CPU equality test does).
fn scene(seed: u64, field: Field) -> Scene {
    let mut s = Scene::random(seed, field);
    let ball = s.world.ball.unwrap().pos;
    match seed % 6 {
        0 => {
            s.world.ours[2].pos = ball + Vec2::new(0.01, 0.0);
            s.world.theirs[3].pos = ball - Vec2::new(0.0, 0.02);
        }
        1 => {
            let b = Vec2::new(field.half_length - 0.05, -(field.half_width - 0.05));
            s.world.ball.as_mut().unwrap().pos = b;
            s.world.ours[1].pos = b + Vec2::new(0.09, 0.0);
        }
        2 => {
            for r in s.world.ours.iter_mut().chain(s.world.theirs.iter_mut()) {
                let d = r.pos - ball;
                if d.norm() > 1e-3 {
                    r.vel = d.normalize() * 3.0;
                }
            }
        }
        _ => {}
    }
    s.world.ours.retain(|r| field.contains(r.pos, 0.5));
    s.world.theirs.retain(|r| field.contains(r.pos, 0.5));
    s
}

#[derive(Default, Debug)]
struct Tally {
    actions: usize,
    /// Actions whose outcome differs from the reference at a proven near-tie.
    near_tie_actions: usize,
    /// Robot steps that differ at a proven near-tie.
    near_tie_robots: usize,
    /// Robot steps the GPU did not finish because they could no longer win.
    pruned_robots: usize,
    feasible: usize,
}

/// The robot's own first interception on the CPU (the physics definition).
fn cpu_step(
    frame: &Frame,
    samples: &[tikitaka::physics::BallSample],
    r: usize,
) -> Option<Interception> {
    let rb = &frame.robots[r];
    intercept(samples, frame.dt, rb.pos, rb.vel, rb.vmax, rb.amax)
}

/// Whether the GPU's step `g` and the CPU's step `c` of robot `r` differ only at a near-tie:
/// at the earlier of the two steps, T lies within [`NEAR_TIE_S`] of k·Δt.
fn is_near_tie(
    frame: &Frame,
    samples: &[tikitaka::physics::BallSample],
    r: usize,
    g: Option<u32>,
    c: Option<u32>,
) -> bool {
    let Some(k) = [g, c].into_iter().flatten().min() else {
        return false;
    };
    if samples.is_empty() {
        return false;
    }
    let j = (k as usize).min(samples.len() - 1);
    let rb = &frame.robots[r];
    let t = time_2d(rb.pos, rb.vel, samples[j].pos, rb.vmax, rb.amax);
    (t - k as f32 * frame.dt).abs() <= NEAR_TIE_S
}

/// Compares one scene; adds to the tally; panics with details on a real difference.
fn check(c: &Config, gpu: &mut GpuSweep, grid: &ActionGrid, sc: &Scene, what: &str, t: &mut Tally) {
    let frame = Frame::new(c, &sc.world, sc.leader, sc.goalie).expect("leader on the field");
    let actions = grid.actions();
    let want = reference::outcomes(&frame, actions);
    let (got, steps) = gpu
        .outcomes_and_robot_steps(&frame, actions)
        .expect("GPU sweep runs");
    assert_eq!(got.len(), actions.len(), "{what}");
    let nr = frame.robots.len();
    assert_eq!(steps.len(), actions.len() * nr, "{what}");
    let mut samples = Vec::new();
    let mut near = vec![false; actions.len()];
    for (i, a) in actions.iter().enumerate() {
        let row = &steps[i * nr..(i + 1) * nr];
        // The reduction is exactly `earlier` folded over the robots in frame order.
        let mut folded = Outcome::default();
        for (r, s) in row.iter().enumerate() {
            if let RobotStep::Hit { k, .. } = s {
                let hit = Some(Hit {
                    id: frame.robots[r].id,
                    k: *k,
                    point: Vec2::zeros(),
                });
                match frame.robots[r].team {
                    Team::Ours => folded.ours = earlier(folded.ours, hit),
                    Team::Theirs => folded.theirs = earlier(folded.theirs, hit),
                }
            }
        }
        let key = |h: Option<Hit>| h.map(|h| (h.id, h.k));
        assert_eq!(
            key(folded.ours),
            key(got[i].ours),
            "{what}: reduction, action {i}"
        );
        assert_eq!(
            key(folded.theirs),
            key(got[i].theirs),
            "{what}: reduction, action {i}"
        );
        if got[i] == want[i] {
            continue;
        }
        // A difference must come from robots whose own step differs at a near-tie.
        frame.sample(a, &mut samples);
        let mut all_near = true;
        let mut any = false;
        for (r, s) in row.iter().enumerate() {
            let cpu = cpu_step(&frame, &samples, r).map(|x| x.k);
            let g = match *s {
                RobotStep::Hit { k, .. } => Some(k),
                RobotStep::Miss => None,
                RobotStep::Pruned => continue,
            };
            if g != cpu {
                any = true;
                if is_near_tie(&frame, &samples, r, g, cpu) {
                    t.near_tie_robots += 1;
                } else {
                    all_near = false;
                    eprintln!(
                        "{what}: action {i} {a:?} robot {} GPU {g:?} CPU {cpu:?}",
                        frame.robots[r].id
                    );
                }
            }
        }
        assert!(
            any && all_near,
            "{what}: action {i} {a:?}: GPU {:?} reference {:?}",
            got[i],
            want[i]
        );
        near[i] = true;
        t.near_tie_actions += 1;
    }
    // Pruned robots could not have won: their own step is not earlier than their team's best.
    for (i, a) in actions.iter().enumerate() {
        let row = &steps[i * nr..(i + 1) * nr];
        if !row.contains(&RobotStep::Pruned) {
            continue;
        }
        frame.sample(a, &mut samples);
        for (r, s) in row.iter().enumerate() {
            if *s != RobotStep::Pruned {
                continue;
            }
            t.pruned_robots += 1;
            let best = match frame.robots[r].team {
                Team::Ours => got[i].ours,
                Team::Theirs => got[i].theirs,
            };
            let (Some(best), Some(own)) = (best, cpu_step(&frame, &samples, r)) else {
                continue;
            };
            let id = frame.robots[r].id;
            assert!(
                (own.k, id) > (best.k, best.id) || near[i],
                "{what}: action {i}: pruned robot {id} would win at k {} over {best:?}",
                own.k
            );
        }
    }
    // The feasible set is the same apart from the near-tie actions.
    let b_want = judge_all(&frame, actions, &want);
    let b_got = judge_all(&frame, actions, &got);
    let keep = |v: Vec<tikitaka::pass::Cacop>| -> Vec<_> {
        v.into_iter().filter(|x| !near[x.action_index]).collect()
    };
    let (b_want, b_got) = (keep(b_want), keep(b_got));
    assert_eq!(b_want, b_got, "{what}: feasible sets differ");
    t.actions += actions.len();
    t.feasible += b_got.len();
}

fn report(t: &Tally, what: &str) {
    println!(
        "{what}: {} actions, {} feasible, near-ties: {} actions ({:.3} %), {} robot steps; {} robot steps pruned",
        t.actions,
        t.feasible,
        t.near_tie_actions,
        100.0 * t.near_tie_actions as f64 / t.actions.max(1) as f64,
        t.near_tie_robots,
        t.pruned_robots
    );
    assert!(
        t.near_tie_actions as f64 <= 0.005 * t.actions as f64,
        "{what}: too many near-ties: {t:?}"
    );
}

#[test]
fn gpu_equals_reference_on_60_scenes_reduced_grid() {
    let c = Config::default();
    let grid = reduced_grid(&c);
    let Some(mut gpu) = gpu_or_skip(&c, &grid) else {
        return;
    };
    let mut t = Tally::default();
    for seed in 0..60 {
        check(
            &c,
            &mut gpu,
            &grid,
            &scene(seed, Field::default()),
            &format!("seed {seed}"),
            &mut t,
        );
    }
    report(&t, "reduced grid, 60 scenes");
    assert!(t.feasible > 60, "only {} CACOPs in 60 scenes", t.feasible);
}

#[test]
fn gpu_equals_reference_on_full_grid_scenes() {
    let c = Config::default();
    let grid = ActionGrid::from_config(&c);
    let Some(mut gpu) = gpu_or_skip(&c, &grid) else {
        return;
    };
    let mut t = Tally::default();
    for seed in [7u64, 42, 1001] {
        check(
            &c,
            &mut gpu,
            &grid,
            &scene(seed, Field::default()),
            &format!("full grid, seed {seed}"),
            &mut t,
        );
    }
    report(&t, "full grid, 3 scenes");
}

#[test]
fn sweeper_gpu_backend_matches_reference_digest_or_falls_back() {
    let c = Config::default();
    let grid = reduced_grid(&c);
    let mut s = Sweeper::with_grid(&c, SweepBackend::Gpu, grid.clone());
    if let Some(why) = &s.gpu_unavailable {
        // The Sweeper falls back to the CPU and says why.
        assert!(
            !gpu_required(),
            "TIKITAKA_REQUIRE_GPU=1 but the Sweeper fell back: {why}"
        );
        assert_eq!(s.backend(), tikitaka::pass::Backend::Cpu);
        eprintln!("GPU unavailable, Sweeper fell back to the CPU: {why}");
        return;
    }
    assert_eq!(s.backend(), tikitaka::pass::Backend::Gpu);
    let mut r = Sweeper::with_grid(&c, SweepBackend::Reference, grid);
    // Buffers are reused across frames: several different scenes through the same sweeper.
    for seed in 100..106 {
        let sc = Scene::random(seed, Field::default());
        let a = s
            .sweep_with_goalie(&sc.world, sc.leader, sc.goalie)
            .unwrap();
        let b = r
            .sweep_with_goalie(&sc.world, sc.leader, sc.goalie)
            .unwrap();
        assert_eq!(a.backend, tikitaka::pass::Backend::Gpu);
        let differ = a
            .outcomes
            .iter()
            .zip(&b.outcomes)
            .filter(|(x, y)| x != y)
            .count();
        // The near-tie analysis is above; here a handful at most.
        assert!(differ <= 1, "seed {seed}: {differ} actions differ");
    }
}
