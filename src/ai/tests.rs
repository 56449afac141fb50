//! Team-level unit tests on hand-built worlds (whole-match tests run in the simulator).

use super::*;
use crate::world::Robot;

fn world_with_ball(ball: Vec2) -> World {
    let mut w = World::empty(Field::default());
    w.ball = Some(Ball::at_rest(ball));
    for i in 0..6 {
        w.ours.push(Robot::at_rest(
            i,
            Vec2::new(-1.0 - i as f32 * 0.5, 1.0),
            0.0,
        ));
        w.theirs.push(Robot::at_rest(
            i,
            Vec2::new(1.0 + i as f32 * 0.5, -1.0),
            std::f32::consts::PI,
        ));
    }
    w
}

fn ctx(situation: Situation) -> Context {
    Context {
        situation,
        goalie: 0,
        max_robots: 11,
    }
}

#[test]
fn halt_stops_every_robot_at_once() {
    let w = world_with_ball(Vec2::new(0.0, 0.0));
    let mut team = Team::new(&Config::default());
    let c = team.tick(&w, &ctx(Situation::Halt));
    assert_eq!(c.robots.len(), 6);
    assert!(
        c.robots
            .iter()
            .all(|r| r.vel == Vec2::zeros() && r.kick.is_none() && r.angular == 0.0)
    );
}

#[test]
fn stop_commands_stay_slow() {
    let w = world_with_ball(Vec2::new(-1.5, 1.0));
    let mut team = Team::new(&Config::default());
    let c = team.tick(&w, &ctx(Situation::Stop));
    for r in &c.robots {
        assert!(
            r.vel.norm() <= STOP_SPEED + 1e-4,
            "robot {} at {}",
            r.id,
            r.vel.norm()
        );
        assert!(r.kick.is_none());
    }
}

#[test]
fn extra_robots_park_when_a_card_lowers_the_limit() {
    let w = world_with_ball(Vec2::new(0.0, 0.0));
    let mut team = Team::new(&Config::default());
    let mut c = ctx(Situation::Running);
    c.max_robots = 4;
    let cmds = team.tick(&w, &c);
    assert_eq!(cmds.robots.len(), 6);
    // Robots 4 and 5 (highest ids) head for the touch line at y < -half_width.
    for id in [4u32, 5] {
        let r = cmds.robots.iter().find(|r| r.id == id).unwrap();
        assert!(
            r.vel.y < 0.0,
            "robot {id} should leave towards the side: {:?}",
            r.vel
        );
    }
}

#[test]
fn the_sweep_planner_passes_to_the_free_teammate() {
    use crate::ai::attack::PassPlanner;
    let mut config = Config::default();
    config.pass.backend = crate::config::SweepBackend::Cpu;
    let mut w = World::empty(Field::default());
    w.ball = Some(Ball::at_rest(Vec2::new(0.0, 0.0)));
    w.ours.push(Robot::at_rest(1, Vec2::new(-0.12, 0.0), 0.0));
    w.ours.push(Robot::at_rest(2, Vec2::new(2.5, 1.5), 0.0));
    w.theirs
        .push(Robot::at_rest(0, Vec2::new(5.5, 0.0), std::f32::consts::PI));
    let mut planner = sweep_planner::SweepPassPlanner::new(
        &config,
        None,
        crate::pass::pipeline::Delivery::Inline,
    );
    let (decision, _) = planner
        .best_pass(&w, 1, &config)
        .expect("a free teammate gives a pass");
    match decision {
        attack::Decision::Pass {
            receiver,
            point,
            kick,
        } => {
            assert_eq!(receiver, 2);
            assert!((point - Vec2::new(2.5, 1.5)).norm() < 2.0, "{point:?}");
            assert!(kick.kick.speed > 0.0);
        }
        other => panic!("expected a pass, got {other:?}"),
    }
}
