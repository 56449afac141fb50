//! Judging the feasible set: the edge margins keep pass points away from the field lines and
//! the defense areas, by a margin that grows with the pass length.

use tikitaka::config::{Config, SweepBackend};
use tikitaka::geometry::{Field, Vec2};
use tikitaka::pass::Sweeper;
use tikitaka::world::{Ball, Robot, World};

/// The leader mid-field, receivers on the side line and in front of their defense area.
fn scene() -> World {
    let mut w = World::empty(Field::default());
    w.ours.push(Robot::at_rest(0, Vec2::new(0.0, 0.0), 0.0));
    w.ours.push(Robot::at_rest(1, Vec2::new(1.5, 4.45), 0.0));
    w.ours.push(Robot::at_rest(2, Vec2::new(4.5, 0.5), 0.0));
    w.theirs.push(Robot::at_rest(0, Vec2::new(-3.0, -3.0), 0.0));
    w.ball = Some(Ball::at_rest(Vec2::new(0.09, 0.0)));
    w
}

/// How far inside the field lines and outside the defense areas a point is (m; < 0 outside
/// the field or inside an area).
fn clearance(f: &Field, p: Vec2) -> f32 {
    let lines = (f.half_length - p.x.abs()).min(f.half_width - p.y.abs());
    let area_x = (f.half_length - f.defense_depth) - p.x.abs();
    let area_y = p.y.abs() - f.defense_width / 2.0;
    lines.min(area_x.max(area_y))
}

#[test]
fn pass_points_keep_the_edge_margin() {
    let w = scene();
    let origin = Vec2::new(0.09, 0.0);
    let mut none = Config::default();
    none.pass.edge_margin = 0.0;
    none.pass.edge_margin_per_m = 0.0;
    let config = Config::default();
    let (m0, m1) = (config.pass.edge_margin, config.pass.edge_margin_per_m);
    assert!(m0 > 0.0 && m1 > 0.0);
    let needed = |p: Vec2| m0 + m1 * (p - origin).norm();
    let points = |c: &Config| {
        let mut s = Sweeper::with_backend(c, SweepBackend::Cpu);
        let r = s.sweep(&w, 0).unwrap();
        r.cacops
            .iter()
            .map(|c| Vec2::new(c.point[0], c.point[1]))
            .collect::<Vec<_>>()
    };
    let loose = points(&none);
    let kept = points(&config);
    assert!(!kept.is_empty());
    // Without the margin some points lie closer to a line or an area than the margin asks.
    assert!(loose.iter().any(|&p| clearance(&w.field, p) < needed(p)));
    for p in kept {
        assert!(clearance(&w.field, p) >= needed(p) - 1e-4, "{p:?}");
    }
}
