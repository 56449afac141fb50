//! Team-level unit tests on hand-built worlds (whole-match tests run in the simulator).

use super::*;
use crate::world::{Ball, Robot};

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

#[test]
fn a_ball_at_an_opponent_in_our_half_is_played_away_first_time() {
    // grSim, against the baseline: its lone attacker stood at the ball in our half (ball at
    // (-2.51, 1.99), attacker at (-2.37, 2.06), one of ours at (-2.38, 2.35)) and the ball stayed
    // there for minutes while ours circled it to line up a pass to a free teammate.
    let mut w = World::empty(Field::default());
    let ball = Ball::at_rest(Vec2::new(-2.51, 1.99));
    w.ball = Some(ball);
    w.ours.push(Robot::at_rest(0, Vec2::new(-5.8, 0.0), 0.0));
    w.ours.push(Robot::at_rest(1, Vec2::new(-2.38, 2.35), -1.9));
    w.ours.push(Robot::at_rest(2, Vec2::new(0.5, 2.5), 0.0));
    w.theirs.push(Robot::at_rest(
        5,
        Vec2::new(-2.37, 2.06),
        std::f32::consts::PI,
    ));
    w.theirs
        .push(Robot::at_rest(0, Vec2::new(5.8, 0.0), std::f32::consts::PI));
    let config = Config::default();
    let mut team = Team::new(&config);
    let skill = Team::skill_context(&config, &w.field, Situation::Running);
    let leader = w.ours[1];
    match team.decide(&w, &leader, &ball, &skill, Situation::Running) {
        Decision::Clear { dir, .. } => {
            // Up the field (never towards our goal), from the side the leader is on.
            assert!(dir.x > 0.3, "cleared towards {dir:?}");
            assert!(dir.y < 0.0, "cleared towards {dir:?}");
        }
        d => panic!("not played away first time: {d:?}"),
    }
}

/// Seed 101 vs press at 117 s: our robot 9, coming up the touch line side, cleared a pressed
/// ball at 70° and chipped it over the touch line (a free kick for them). A clearance comes to
/// rest inside the field, turned towards up the field as little as that takes.
#[test]
fn a_pressed_clearance_stays_in_the_field() {
    let config = Config::default();
    let mut w = World::empty(Field::default());
    let ball = Ball::at_rest(Vec2::new(-2.39, 1.98));
    w.ball = Some(ball);
    // Ours approaches from below-left, so the first-time way is steeply towards +y.
    let leader = Robot::at_rest(9, Vec2::new(-2.45, 1.82), 1.2);
    w.ours.push(leader);
    w.theirs.push(Robot::at_rest(3, Vec2::new(-2.0, 2.3), 0.0));
    let Decision::Clear { dir, speed } = attack::clearance(&w, &leader, &ball, &config) else {
        panic!("a clearance");
    };
    let rest =
        crate::physics::ChipBall::kicked(&config.ball_params(), ball.pos, dir, speed).stop_pos();
    let f = w.field;
    assert!(
        rest.x.abs() < f.half_length && rest.y.abs() < f.half_width,
        "the clearance along {dir:?} rests at {rest:?}, outside the field"
    );
    // Still towards the approach's side, not straight up the field.
    assert!(dir.y > 0.3, "{dir:?}");
}

/// Against `press`, a third of our lost passes hit the presser standing in front of the ball
/// within 0.05 s of the kick: the sweep counts an opponent only once it can bring its centre
/// onto the ball, and from 8 cm beside the lane it cannot before the ball is past, though the
/// ball runs into its body. With `pass.body_check` no flat pass of the ranked set runs into it.
#[test]
fn the_planner_does_not_pass_into_a_body_beside_the_ball() {
    use crate::ai::attack::PassPlanner;
    let mut w = World::empty(Field::default());
    w.ball = Some(Ball::at_rest(Vec2::new(0.0, 0.0)));
    w.ours.push(Robot::at_rest(1, Vec2::new(-0.12, 0.0), 0.0));
    w.ours.push(Robot::at_rest(2, Vec2::new(3.0, 0.0), 0.0));
    w.ours.push(Robot::at_rest(3, Vec2::new(0.5, 2.5), 0.0));
    w.theirs.push(Robot::at_rest(
        4,
        Vec2::new(0.3, 0.08),
        std::f32::consts::PI,
    ));
    w.theirs
        .push(Robot::at_rest(0, Vec2::new(5.5, 0.0), std::f32::consts::PI));
    // The flat passes of the ranked set whose ball runs into a body (robots at rest: the
    // kick's speed does not matter).
    let blocked_with = |body_check: bool| {
        let mut config = Config::default();
        config.pass.backend = crate::config::SweepBackend::Cpu;
        config.pass.body_check = body_check;
        let mut planner = sweep_planner::SweepPassPlanner::new(
            &config,
            None,
            crate::pass::pipeline::Delivery::Inline,
        );
        assert!(planner.best_pass(&w, 1, &config).is_some(), "a pass");
        let shown = planner.feasible().expect("the ranked set");
        let flat: Vec<_> = shown.points.iter().filter(|p| !p.chip).collect();
        assert!(!flat.is_empty());
        flat.iter()
            .filter(|p| {
                attack::lane_blocked(
                    &w,
                    Vec2::zeros(),
                    p.point,
                    crate::config::KickMode::Flat,
                    4.0,
                    1,
                    p.receiver,
                )
            })
            .count()
    };
    assert!(
        blocked_with(false) > 0,
        "the sweep alone keeps passes into it"
    );
    assert_eq!(blocked_with(true), 0);
}

/// Their free kick by our corner: one robot stands on the line from the ball to our goal,
/// at the wall distance; in play nobody takes that role.
#[test]
fn a_wall_stands_between_their_free_kick_and_our_goal() {
    let f = Field::default();
    let ball = Vec2::new(-f.half_length + 0.2, -f.half_width + 0.2);
    let w = world_with_ball(ball);
    let mut team = Team::new(&Config::default());
    team.tick(&w, &ctx(Situation::FreeKick { ours: false }));
    let wall = team.roles.iter().find(|r| r.1.starts_with("wall"));
    let Some((_, _, spot)) = wall else {
        panic!("no wall: {:?}", team.roles);
    };
    let to_goal = (f.our_goal() - ball).normalize();
    let along = (spot - ball).dot(&to_goal);
    let off_line = (spot - ball - to_goal * along).norm();
    assert!(off_line < 0.05, "{spot:?} is {off_line} m off the line");
    assert!(
        along > STOP_DISTANCE && along < STOP_DISTANCE + 0.4,
        "{along} m out"
    );
    team.tick(&w, &ctx(Situation::Running));
    assert!(!team.roles.iter().any(|r| r.1.starts_with("wall")));
}

/// A kick from our corner that hits the wall robot's front bounces up the field, not back
/// along the goal line.
#[test]
fn a_wall_robot_turns_its_front_to_send_a_blocked_kick_up_the_field() {
    let f = Field::default();
    let ball = Vec2::new(-f.half_length + 0.2, -f.half_width + 0.2);
    let wall = ball + (f.our_goal() - ball).normalize() * 0.9;
    let face = skills::deflecting_face(wall, ball);
    let n = Vec2::new(face.cos(), face.sin());
    let incoming = (wall - ball).normalize();
    assert!(n.dot(&-incoming) > 0.7, "still faces the ball: {face}");
    let out = incoming - n * (2.0 * incoming.dot(&n));
    assert!(out.x > 0.3, "bounces {out:?}");
}

#[test]
fn the_kickers_ban_lifts_once_another_robot_touched_the_ball() {
    let mut w = world_with_ball(Vec2::new(2.0, 0.0));
    let mut team = Team::new(&Config::default());
    team.no_touch = Some(3);
    // A teammate passing 0.13 m from the ball (as by our corner in grSim): not a touch.
    w.ours[1].pos = Vec2::new(2.0, 0.13);
    team.update_no_touch(&w);
    assert_eq!(team.no_touch, Some(3));
    // An opponent with the ball at its front (0.073 + 0.0215): a touch.
    w.theirs[2].pos = Vec2::new(2.095, 0.0);
    team.update_no_touch(&w);
    assert_eq!(team.no_touch, None);
}

#[test]
fn a_stoppage_ends_the_last_kickers_ban() {
    let w = world_with_ball(Vec2::new(2.0, 0.0));
    let mut team = Team::new(&Config::default());
    team.tick(&w, &ctx(Situation::Running));
    team.no_touch = Some(3);
    team.tick(&w, &ctx(Situation::Stop));
    assert_eq!(
        team.no_touch, None,
        "the next set piece's kicker must be banned in turn"
    );
}

#[test]
fn the_trace_names_all_robots_or_a_list_and_nothing_else() {
    assert_eq!(TraceRobots::parse("all"), Some(TraceRobots::All));
    let some = TraceRobots::parse("0, 3").unwrap();
    assert!(some.wants(3) && some.wants(0) && !some.wants(1));
    assert_eq!(TraceRobots::parse("keeper"), None);
    assert_eq!(TraceRobots::parse("1,x"), None);
}

/// grSim against `press`: their attacker dribbled the ball along the edge of our defense area,
/// 0.08 m off it at about 1 m/s, for two seconds and shot from it; too fast for our keeper to
/// play and inside the keeper's margin, so no field robot of ours went for it.
#[test]
fn a_ball_dribbled_along_our_area_is_the_fields_and_a_slow_one_the_keepers() {
    let config = Config::default();
    let mut w = World::empty(Field::default());
    w.ours.push(Robot::at_rest(0, Vec2::new(-5.83, -0.1), 0.0));
    w.ours.push(Robot::at_rest(1, Vec2::new(-4.7, -2.1), 0.0));
    w.ours.push(Robot::at_rest(2, Vec2::new(-2.0, -0.9), 0.0));
    w.theirs
        .push(Robot::at_rest(2, Vec2::new(-3.94, -1.42), 2.0));
    let mut team = Team::new(&config);
    let skill = Team::skill_context(&config, &w.field, Situation::Running);
    let field: Vec<&Robot> = w.ours[1..].iter().collect();
    let running = ctx(Situation::Running);
    let mut moving = Ball::at_rest(Vec2::new(-4.12, -0.99));
    moving.vel = Vec2::new(0.31, 1.21);
    w.ball = Some(moving);
    assert!(
        team.pick_leader(&w, &field, &running, &skill, &moving)
            .is_some(),
        "nobody of ours goes for a ball dribbled past our area"
    );
    // Still, 0.14 m off the area with their attacker nearer to it than our keeper: the
    // field's too (the keeper guards the goal: `skills::keeper_leaves_contested`).
    let still = Ball::at_rest(Vec2::new(-4.06, -0.99));
    w.ball = Some(still);
    assert!(
        team.pick_leader(&w, &field, &running, &skill, &still)
            .is_some(),
        "nobody of ours goes for a contested still ball by our area"
    );
    // 0.08 m off, too close for a field robot to line up behind it: the keeper's, contested
    // or not.
    let still = Ball::at_rest(moving.pos);
    w.ball = Some(still);
    assert!(
        team.pick_leader(&w, &field, &running, &skill, &still)
            .is_none(),
        "a contested still ball 0.08 m off our area is the keeper's"
    );
    // Still and nobody of theirs nearer: the keeper's.
    w.theirs[0].pos = Vec2::new(-1.0, -3.0);
    assert!(
        team.pick_leader(&w, &field, &running, &skill, &still)
            .is_none(),
        "a still ball by our area is the keeper's"
    );
}
