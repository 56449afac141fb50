//! The simulator's physics against the figures grSim shows (see shared/protocols.md).

use tikitaka::command::Kick;
use tikitaka::config::{Config, KickMode, TeamColor};
use tikitaka::geometry::Vec2;
use tikitaka::sim::world::{RobotInput, SimWorld, WorldEvent};

/// A world with only blue robot 0, at `pos` facing +x, and the ball at rest at its kicker.
fn lone_robot(pos: Vec2) -> SimWorld {
    let config = Config::builtin().unwrap();
    let mut w = SimWorld::new(&config, 7);
    for r in &mut w.robots {
        r.present = false;
    }
    w.teleport_robot(TeamColor::Blue, 0, pos, 0.0);
    let front = w.body.front + w.cfg.ball_radius;
    w.teleport_ball(pos + Vec2::new(front, 0.0), Vec2::zeros());
    w
}

fn blue0(w: &SimWorld) -> usize {
    w.robot_index(TeamColor::Blue, 0).unwrap()
}

#[test]
fn flat_kick_of_4_m_s_goes_5_89_m_and_stops_after_4_06_s() {
    let mut w = lone_robot(Vec2::new(-4.0, 0.0));
    let start = w.ball.pos;
    let kick = Kick {
        mode: KickMode::Flat,
        speed: 4.0,
    };
    w.set_input(
        TeamColor::Blue,
        0,
        RobotInput {
            kick: Some(kick),
            ..Default::default()
        },
    );
    w.step();
    let kicked = w
        .take_events()
        .iter()
        .any(|e| matches!(e, WorldEvent::Kick { .. }));
    assert!(kicked, "the kick fired on the first step");
    let t0 = w.time;
    while w.ball.vel.norm() > 0.0 {
        w.step();
        assert!(w.time < 10.0);
    }
    let distance = (w.ball.pos - start).norm();
    let time = (w.time - t0) as f32;
    assert!(
        (distance - 5.89).abs() <= 0.02 * 5.89,
        "distance {distance}"
    );
    assert!((time - 4.06).abs() <= 0.02 * 4.06, "stop time {time}");
}

#[test]
fn a_kick_sent_before_the_ball_touches_the_kicker_is_lost() {
    // grSim kicks only if the ball touches the kicker in the step the command arrives; a robot
    // that asks a frame early and then runs into the ball only pushes it.
    let mut w = lone_robot(Vec2::new(-4.0, 0.0));
    let i = blue0(&w);
    let ball = w.ball.pos;
    w.teleport_robot(TeamColor::Blue, 0, Vec2::new(-4.05, 0.0), 0.0);
    let kick = Kick {
        mode: KickMode::Flat,
        speed: 4.0,
    };
    let drive = |kick| RobotInput {
        vel: Vec2::new(0.8, 0.0),
        kick,
        ..Default::default()
    };
    w.set_input(TeamColor::Blue, 0, drive(Some(kick)));
    w.step();
    assert!(w.robots[i].input.kick.is_none(), "a request lives one step");
    // Keep driving into the ball without asking again.
    for _ in 0..30 {
        w.set_input(TeamColor::Blue, 0, drive(None));
        w.step();
    }
    let kicked = w
        .take_events()
        .iter()
        .any(|e| matches!(e, WorldEvent::Kick { .. }));
    assert!(!kicked, "no kick without a request while the ball touches");
    assert!(
        (w.ball.pos - ball).norm() > 0.01,
        "the robot pushed the ball on"
    );
}

#[test]
fn kick_is_capped_and_fires_once() {
    let mut w = lone_robot(Vec2::new(-4.0, 0.0));
    let kick = Kick {
        mode: KickMode::Flat,
        speed: 20.0,
    };
    w.set_input(
        TeamColor::Blue,
        0,
        RobotInput {
            kick: Some(kick),
            ..Default::default()
        },
    );
    w.step();
    let v = w.ball.vel.norm();
    assert!(v <= w.cfg.kick_max_speed * 1.05 && v > 8.0, "speed {v}");
    assert!(
        w.robots[blue0(&w)].input.kick.is_none(),
        "the kick is consumed"
    );
}

#[test]
fn chip_kick_flies_over_a_robot() {
    let mut w = lone_robot(Vec2::new(-4.0, 0.0));
    // An opponent 1 m ahead: a chip at 4 m/s lands ~1.6 m out.
    w.teleport_robot(
        TeamColor::Yellow,
        0,
        Vec2::new(-3.0, 0.0),
        std::f32::consts::PI,
    );
    let kick = Kick {
        mode: KickMode::Chip,
        speed: 4.0,
    };
    w.set_input(
        TeamColor::Blue,
        0,
        RobotInput {
            kick: Some(kick),
            ..Default::default()
        },
    );
    let mut max_z = 0.0f32;
    for _ in 0..240 {
        w.step();
        max_z = max_z.max(w.ball.z);
    }
    assert!(max_z > 0.3, "max height {max_z}");
    assert!(
        w.ball.pos.x > -2.5,
        "ball passed the robot: {:?}",
        w.ball.pos
    );
    let touched_yellow = w.take_events().iter().any(|e| {
        matches!(
            e,
            WorldEvent::Touch {
                team: TeamColor::Yellow,
                ..
            }
        )
    });
    assert!(!touched_yellow);
}

#[test]
fn robot_follows_a_1_m_s_command_within_its_limits() {
    let mut w = lone_robot(Vec2::new(0.0, 2.0));
    w.teleport_ball(Vec2::new(3.0, -3.0), Vec2::zeros());
    let i = blue0(&w);
    let cmd = RobotInput {
        vel: Vec2::new(0.0, 1.0),
        ..Default::default()
    };
    w.set_input(TeamColor::Blue, 0, cmd);
    let dt = w.dt();
    let mut prev = w.robots[i].vel;
    for _ in 0..120 {
        w.step();
        let v = w.robots[i].vel;
        assert!(
            (v - prev).norm() <= w.cfg.acc_max * dt * 1.001,
            "acceleration limit"
        );
        prev = v;
    }
    assert!(
        (w.robots[i].vel - Vec2::new(0.0, 1.0)).norm() < 1e-4,
        "{:?}",
        w.robots[i].vel
    );
    // 1 s at 1 m/s after 0.25 s of acceleration at 4 m/s^2: 1 - 0.125 m.
    let moved = w.robots[i].pos.y - 2.0;
    assert!((moved - 0.875).abs() < 0.01, "moved {moved}");
    // Too fast a command is capped at vel_max.
    w.set_input(
        TeamColor::Blue,
        0,
        RobotInput {
            vel: Vec2::new(-9.0, 0.0),
            ..Default::default()
        },
    );
    for _ in 0..360 {
        w.step();
    }
    let v = w.robots[i].vel.norm();
    assert!(
        (v - w.cfg.vel_max).abs() < 1e-3 || w.robots[i].pos.x < -5.0,
        "speed {v}"
    );
    assert!(v <= w.cfg.vel_max + 1e-4);
}

#[test]
fn dribbler_keeps_the_ball_at_the_front_while_turning_slowly() {
    let mut w = lone_robot(Vec2::new(0.0, 0.0));
    let i = blue0(&w);
    let input = RobotInput {
        vel: Vec2::new(0.5, 0.0),
        angular: 1.0,
        dribbler: 1.0,
        kick: None,
    };
    w.set_input(TeamColor::Blue, 0, input);
    for _ in 0..240 {
        w.step();
    }
    assert_eq!(w.dribbling, Some(i));
    let r = w.robots[i];
    let dir = Vec2::new(r.orientation.cos(), r.orientation.sin());
    let expected = r.pos + dir * (w.body.front + w.cfg.ball_radius);
    assert!((w.ball.pos - expected).norm() < 1e-4);
    // Spinning faster than the limit loses the ball.
    w.set_input(
        TeamColor::Blue,
        0,
        RobotInput {
            angular: 15.0,
            dribbler: 1.0,
            ..Default::default()
        },
    );
    for _ in 0..60 {
        w.step();
    }
    assert_eq!(w.dribbling, None);
}

#[test]
fn a_slow_chip_kicked_with_the_dribbler_on_leaves_at_once() {
    // As the leader does: walking forward with the ball on the dribbler, it chips at 2.9 m/s
    // (2 m/s along the ground, slower than the roller's catch speed) and keeps the dribbler on.
    let mut w = lone_robot(Vec2::new(0.0, 0.0));
    let i = blue0(&w);
    let walk = RobotInput {
        vel: Vec2::new(0.5, 0.0),
        dribbler: 1.0,
        ..Default::default()
    };
    w.set_input(TeamColor::Blue, 0, walk);
    for _ in 0..60 {
        w.step();
    }
    assert_eq!(w.dribbling, Some(i), "holding the ball before the kick");
    w.take_events();
    let chip = Kick {
        mode: KickMode::Chip,
        speed: 2.9,
    };
    w.set_input(
        TeamColor::Blue,
        0,
        RobotInput {
            kick: Some(chip),
            ..walk
        },
    );
    w.step();
    w.set_input(TeamColor::Blue, 0, walk);
    for _ in 0..30 {
        w.step();
    }
    let kicks = w
        .take_events()
        .iter()
        .filter(|e| matches!(e, WorldEvent::Kick { .. }))
        .count();
    assert_eq!(kicks, 1, "one kick sends the ball away");
    assert_eq!(w.dribbling, None, "the dribbler did not catch it again");
    let ahead = (w.ball.pos - w.robots[i].pos).x;
    assert!(ahead > 0.35, "the ball is {ahead} m ahead after 0.25 s");
}

#[test]
fn ball_bounces_off_a_robot_with_restitution_and_off_the_walls() {
    let mut w = lone_robot(Vec2::new(0.0, 0.0));
    // Ball coming at the robot's back at 2 m/s.
    w.teleport_ball(Vec2::new(-1.0, 0.0), Vec2::zeros());
    w.ball.set_rolling(Vec2::new(2.0, 0.0));
    w.teleport_robot(
        TeamColor::Blue,
        0,
        Vec2::new(0.0, 0.0),
        std::f32::consts::PI / 2.0,
    );
    let mut min_vx = 0.0f32;
    for _ in 0..120 {
        w.step();
        min_vx = min_vx.min(w.ball.vel.x);
    }
    assert!(w.ball.pos.x < -0.1, "bounced back: {:?}", w.ball.pos);
    assert!(min_vx < -0.3 && min_vx > -1.5, "rebound speed {min_vx}");
    // A ball rolling into the touch-line wall comes back into the field.
    let hw = w.field.half_width + w.field.boundary_width;
    w.teleport_ball(Vec2::new(2.0, hw - 0.5), Vec2::new(0.0, 3.0));
    for _ in 0..120 {
        w.step();
        assert!(w.ball.pos.y <= hw, "through the wall");
    }
    assert!(w.ball.vel.y <= 0.0);
}

#[test]
fn ball_enters_the_goal_and_bounces_off_its_back_wall() {
    let mut w = lone_robot(Vec2::new(0.0, 3.0));
    w.teleport_ball(Vec2::new(5.0, 0.0), Vec2::new(5.0, 0.0));
    let f = w.field;
    let mut entered = false;
    for _ in 0..240 {
        w.step();
        entered |= f.in_goal(w.ball.pos) == Some(tikitaka::geometry::Side::Theirs);
        assert!(
            w.ball.pos.x < f.half_length + f.goal_depth,
            "through the back wall"
        );
    }
    assert!(entered);
    assert!(w.ball.vel.x <= 0.0);
}

#[test]
fn same_seed_same_world() {
    let config = Config::builtin().unwrap();
    let run = |seed| {
        let mut w = SimWorld::new(&config, seed);
        for k in 0..600u32 {
            for id in 0..11 {
                let a = (k as f32 * 0.01 + id as f32).sin();
                let input = RobotInput {
                    vel: Vec2::new(a * 2.0, (a * 3.0).cos()),
                    angular: a,
                    kick: Some(Kick {
                        mode: KickMode::Flat,
                        speed: 5.0,
                    }),
                    dribbler: 0.0,
                };
                w.set_input(TeamColor::Blue, id, input);
            }
            w.step();
        }
        (
            w.ball.pos,
            w.robots.iter().map(|r| r.pos).collect::<Vec<_>>(),
        )
    };
    assert_eq!(run(3), run(3));
}
