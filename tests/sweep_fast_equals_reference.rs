//! The CPU fast path returns exactly the reference's outcomes (first interceptor and step per
//! team for every action), hence the same feasible set and features.

use tikitaka::config::{Config, KickMode, SweepBackend};
use tikitaka::geometry::{Field, Vec2};
use tikitaka::pass::{ActionGrid, Scene, Sweeper};
use tikitaka::world::Robot;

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

/// Compares the two backends on one scene; returns the number of feasible CACOPs.
fn check(c: &Config, grid: &ActionGrid, scene: &Scene, what: &str) -> usize {
    let mut r = Sweeper::with_grid(c, SweepBackend::Reference, grid.clone());
    let mut f = Sweeper::with_grid(c, SweepBackend::Cpu, grid.clone());
    let a = r
        .sweep_with_goalie(&scene.world, scene.leader, scene.goalie)
        .unwrap();
    let b = f
        .sweep_with_goalie(&scene.world, scene.leader, scene.goalie)
        .unwrap();
    for (i, (x, y)) in a.outcomes.iter().zip(&b.outcomes).enumerate() {
        assert_eq!(x, y, "{what}: action {i} {:?}", grid.actions()[i]);
    }
    assert_eq!(a.digest(), b.digest(), "{what}");
    assert_eq!(a.cacops.len(), b.cacops.len(), "{what}");
    for (x, y) in a.cacops.iter().zip(&b.cacops) {
        assert_eq!(
            (x.action_index, x.receiver, x.k),
            (y.action_index, y.receiver, y.k),
            "{what}"
        );
        for (u, v) in x.features.to_array().iter().zip(y.features.to_array()) {
            assert!((u - v).abs() <= 1e-4, "{what}: features {u} vs {v}");
        }
    }
    a.cacops.len()
}

/// Edge cases layered over a random scene.
fn edge_case(seed: u64, field: Field) -> (Scene, &'static str) {
    let mut s = Scene::random(seed, field);
    let ball = s.world.ball.unwrap().pos;
    let (hl, hw) = (field.half_length, field.half_width);
    let name = match seed % 8 {
        0 => {
            // One of ours and one of theirs right on the ball.
            s.world.ours[2].pos = ball + Vec2::new(0.01, 0.0);
            s.world.theirs[3].pos = ball - Vec2::new(0.0, 0.02);
            "robot on the ball"
        }
        1 => {
            // Ball in a corner.
            let b = Vec2::new(hl - 0.05, -(hw - 0.05));
            s.world.ball.as_mut().unwrap().pos = b;
            s.world.ours[1].pos = b + Vec2::new(0.09, 0.0);
            "ball near a corner"
        }
        2 => {
            s.world.theirs.clear();
            "no opponents"
        }
        3 => {
            s.world.ours.retain(|r| r.id == s.leader);
            "only opponents"
        }
        4 => {
            // Everyone running away from the ball at full speed.
            for r in s.world.ours.iter_mut().chain(s.world.theirs.iter_mut()) {
                let d = r.pos - ball;
                if d.norm() > 1e-3 {
                    r.vel = d.normalize() * 3.0;
                }
            }
            "robots moving fast away"
        }
        5 => {
            // Robots just behind the kicker, on the line of every kick through the ball.
            let lead = s.world.our_robot(s.leader).unwrap().pos;
            let back = (lead - ball).normalize();
            s.world.ours[3].pos = lead + back * 0.2;
            s.world.theirs[4].pos = lead + back * 0.4;
            "robots behind the kicker"
        }
        6 => {
            // Robots exactly on axis-aligned lines through the ball, at rest.
            s.world.ours[4] = Robot::at_rest(s.world.ours[4].id, ball + Vec2::new(1.0, 0.0), 0.0);
            s.world.theirs[5] =
                Robot::at_rest(s.world.theirs[5].id, ball + Vec2::new(0.0, 1.5), 0.0);
            "robots on axis lines"
        }
        _ if seed % 16 == 7 => {
            // Everyone at rest, as in a set play (the bounds then start from an exact seed).
            for r in s.world.ours.iter_mut().chain(s.world.theirs.iter_mut()) {
                r.vel = Vec2::zeros();
            }
            "every robot at rest"
        }
        _ => "random",
    };
    s.world.ours.retain(|r| field.contains(r.pos, 0.5));
    s.world.theirs.retain(|r| field.contains(r.pos, 0.5));
    (s, name)
}

#[test]
fn fast_path_equals_reference_on_500_scenes_reduced_grid() {
    let c = Config::default();
    let grid = reduced_grid(&c);
    let mut feasible = 0;
    for seed in 0..500 {
        let (scene, name) = edge_case(seed, Field::default());
        feasible += check(&c, &grid, &scene, &format!("seed {seed} ({name})"));
    }
    // The comparison must have something to compare.
    assert!(feasible > 500, "only {feasible} CACOPs in 500 scenes");
}

#[test]
fn fast_path_equals_reference_on_full_grid() {
    let c = Config::default();
    let grid = ActionGrid::from_config(&c);
    for seed in [1000, 1001, 1002, 1005, 1015] {
        let (scene, name) = edge_case(seed, Field::default());
        check(
            &c,
            &grid,
            &scene,
            &format!("full grid, seed {seed} ({name})"),
        );
    }
}
