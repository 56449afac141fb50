//! Scripted situations give the expected game-controller sequence.

use tikitaka::command::Kick;
use tikitaka::config::{Config, KickMode, TeamColor};
use tikitaka::geometry::Vec2;
use tikitaka::proto::referee::Command;
use tikitaka::sim::referee::{FoulKind, GameController, Line, RefAction, RefEventKind};
use tikitaka::sim::world::{RobotInput, SimWorld};

struct Script {
    world: SimWorld,
    gc: GameController,
    seen: usize,
}

impl Script {
    fn new() -> Self {
        let config = Config::builtin().unwrap();
        let mut world = SimWorld::new(&config, 1);
        // Everyone off the field except what a scene puts back.
        for r in &mut world.robots {
            r.present = false;
        }
        let gc = GameController::new(
            &config.sim.referee,
            world.field,
            11,
            world.cfg.ball_radius,
            world.body.radius,
        );
        Self { world, gc, seen: 0 }
    }

    fn run(&mut self, seconds: f64) {
        let end = self.world.time + seconds;
        while self.world.time < end {
            let mut events = Vec::new();
            for _ in 0..2 {
                self.world.step();
                events.extend(self.world.take_events());
            }
            for a in self.gc.update(&self.world, &events) {
                let RefAction::PlaceBall(p) = a else {
                    continue;
                };
                self.world.teleport_ball(p, Vec2::zeros());
            }
        }
    }

    /// Runs until the game controller issues `c` (at most 60 s).
    fn until(&mut self, c: Command) {
        let end = self.world.time + 60.0;
        while self.gc.command() != c {
            self.run(1.0 / 60.0);
            assert!(
                self.world.time < end,
                "no {c:?}; events {:?}",
                self.new_events()
            );
        }
    }

    /// Robot `id` of `team` at the ball, facing `dir`, kicking at `speed` (flat or chip).
    fn kick(&mut self, team: TeamColor, id: u32, dir: Vec2, mode: KickMode, speed: f32) {
        let dir = dir.normalize();
        let front = self.world.body.front + self.world.cfg.ball_radius;
        let ball = self.world.ball.pos;
        self.world
            .teleport_robot(team, id, ball - dir * front, dir.y.atan2(dir.x));
        let input = RobotInput {
            kick: Some(Kick { mode, speed }),
            ..Default::default()
        };
        self.world.set_input(team, id, input);
    }

    /// The decisions since the last call.
    fn new_events(&mut self) -> Vec<RefEventKind> {
        let out = self.gc.events[self.seen..].iter().map(|e| e.kind).collect();
        self.seen = self.gc.events.len();
        out
    }

    fn commands(events: &[RefEventKind]) -> Vec<Command> {
        events
            .iter()
            .filter_map(|e| {
                if let RefEventKind::Command(c) = e {
                    Some(*c)
                } else {
                    None
                }
            })
            .collect()
    }

    /// Kickoff taken by blue 1 with a short pass backwards; the game then runs.
    fn kickoff(&mut self) {
        self.until(Command::NormalStart);
        self.kick(
            TeamColor::Blue,
            1,
            Vec2::new(-1.0, 0.3),
            KickMode::Flat,
            1.0,
        );
        self.run(0.5);
        assert!(self.gc.ball_in_play());
        self.new_events();
    }
}

#[test]
fn match_starts_with_stop_kickoff_and_normal_start() {
    let mut s = Script::new();
    s.until(Command::NormalStart);
    let ev = s.new_events();
    assert_eq!(
        Script::commands(&ev),
        vec![
            Command::Stop,
            Command::PrepareKickoffBlue,
            Command::NormalStart
        ]
    );
}

#[test]
fn ball_over_the_touch_line_gives_stop_placement_and_free_kick_to_the_other_team() {
    let mut s = Script::new();
    s.kickoff();
    s.world.teleport_ball(Vec2::new(1.0, 3.5), Vec2::zeros());
    s.kick(TeamColor::Blue, 3, Vec2::new(0.0, 1.0), KickMode::Flat, 3.0);
    s.until(Command::DirectFreeYellow);
    let ev = s.new_events();
    assert_eq!(
        ev[0],
        RefEventKind::BallOut {
            line: Line::Touch,
            last_touch: Some(TeamColor::Blue)
        }
    );
    assert_eq!(
        Script::commands(&ev),
        vec![Command::Stop, Command::DirectFreeYellow]
    );
    let spot = ev.iter().find_map(|e| {
        if let RefEventKind::PlacedBySimulator { target } = e {
            Some(*target)
        } else {
            None
        }
    });
    let spot = spot.expect("the simulator placed the ball");
    assert!(
        (spot.y - (s.world.field.half_width - 0.2)).abs() < 1e-4,
        "{spot:?}"
    );
    assert!((s.world.ball.pos - spot).norm() < 1e-4);
}

#[test]
fn a_team_that_can_place_gets_ball_placement() {
    let mut s = Script::new();
    s.gc.set_can_place_ball(TeamColor::Yellow, true);
    s.kickoff();
    s.world.teleport_ball(Vec2::new(1.0, 3.5), Vec2::zeros());
    s.kick(TeamColor::Blue, 3, Vec2::new(0.0, 1.0), KickMode::Flat, 3.0);
    s.until(Command::BallPlacementYellow);
    let target = match s.new_events().iter().find_map(|e| match e {
        RefEventKind::PlacementStart {
            team: TeamColor::Yellow,
            target,
        } => Some(*target),
        _ => None,
    }) {
        Some(t) => t,
        None => panic!("no placement start"),
    };
    assert!(s.gc.message().designated_position.is_some());
    // "Yellow" brings the ball there.
    s.world
        .teleport_ball(target + Vec2::new(0.05, 0.0), Vec2::zeros());
    s.until(Command::DirectFreeYellow);
    let ev = s.new_events();
    assert!(
        ev.contains(&RefEventKind::PlacementSuccess {
            team: TeamColor::Yellow
        }),
        "{ev:?}"
    );
}

#[test]
fn goal_gives_stop_and_kickoff_for_the_other_team() {
    let mut s = Script::new();
    s.kickoff();
    s.world.teleport_ball(Vec2::new(3.0, 0.2), Vec2::zeros());
    s.kick(TeamColor::Blue, 4, Vec2::new(1.0, 0.0), KickMode::Flat, 5.0);
    s.until(Command::PrepareKickoffYellow);
    s.until(Command::NormalStart);
    let ev = s.new_events();
    assert_eq!(
        ev[0],
        RefEventKind::Goal {
            by: TeamColor::Blue
        }
    );
    assert_eq!(
        Script::commands(&ev),
        vec![
            Command::Stop,
            Command::PrepareKickoffYellow,
            Command::NormalStart
        ]
    );
    assert_eq!(s.gc.score(TeamColor::Blue), 1);
    assert_eq!(s.gc.message().blue.score, 1);
    assert!(
        s.world.ball.pos.norm() < 1e-4,
        "ball back on the centre spot"
    );
}

#[test]
fn chip_into_the_goal_does_not_count() {
    let mut s = Script::new();
    s.kickoff();
    s.world.teleport_ball(Vec2::new(3.5, 0.0), Vec2::zeros());
    s.kick(TeamColor::Blue, 4, Vec2::new(1.0, 0.0), KickMode::Chip, 4.0);
    s.until(Command::DirectFreeYellow);
    let ev = s.new_events();
    assert!(
        ev.contains(&RefEventKind::GoalDisallowed {
            against: TeamColor::Yellow
        }),
        "{ev:?}"
    );
    assert_eq!(s.gc.score(TeamColor::Blue), 0);
}

#[test]
fn defense_area_entry_is_a_foul_with_a_free_kick_for_the_other_team() {
    let mut s = Script::new();
    s.kickoff();
    // Blue 2 (not the keeper) drives into blue's own defense area (−x).
    s.world
        .teleport_robot(TeamColor::Blue, 2, Vec2::new(-3.5, 0.5), 0.0);
    s.world.set_input(
        TeamColor::Blue,
        2,
        RobotInput {
            vel: Vec2::new(-2.0, 0.0),
            ..Default::default()
        },
    );
    s.until(Command::DirectFreeYellow);
    let ev = s.new_events();
    assert_eq!(
        ev[0],
        RefEventKind::Foul {
            team: TeamColor::Blue,
            robot: 2,
            kind: FoulKind::DefenseArea
        }
    );
    assert_eq!(
        Script::commands(&ev),
        vec![Command::Stop, Command::DirectFreeYellow]
    );
    assert_eq!(s.gc.fouls(TeamColor::Blue), 1);
    assert_eq!(s.gc.fouls(TeamColor::Yellow), 0);
}

#[test]
fn a_robot_pushed_into_a_defense_area_is_not_at_fault_its_pusher_is() {
    let mut s = Script::new();
    s.kickoff();
    // Blue 2 stands still outside blue's defense area (−x); yellow 3 drives into it from the
    // field side and pushes it in.
    s.world
        .teleport_robot(TeamColor::Blue, 2, Vec2::new(-3.9, 0.5), 0.0);
    s.world
        .teleport_robot(TeamColor::Yellow, 3, Vec2::new(-3.3, 0.5), 0.0);
    s.world.set_input(
        TeamColor::Yellow,
        3,
        RobotInput {
            vel: Vec2::new(-1.5, 0.0),
            ..Default::default()
        },
    );
    s.until(Command::DirectFreeBlue);
    let ev = s.new_events();
    assert_eq!(
        ev[0],
        RefEventKind::Foul {
            team: TeamColor::Yellow,
            robot: 3,
            kind: FoulKind::Pushing
        },
        "events {ev:?}"
    );
    assert_eq!(s.gc.fouls(TeamColor::Blue), 0);
    assert_eq!(s.gc.fouls(TeamColor::Yellow), 1);
}

#[test]
fn without_heights_a_shot_into_the_goal_counts_and_a_ball_seen_behind_it_went_over() {
    // Judged as from SSL-Vision (no z): a flat shot that stays in the goal is a goal.
    let mut s = Script::new();
    s.gc.judge_goals_without_heights();
    s.kickoff();
    s.world.teleport_ball(Vec2::new(3.0, 0.2), Vec2::zeros());
    s.kick(TeamColor::Blue, 4, Vec2::new(1.0, 0.0), KickMode::Flat, 5.0);
    s.until(Command::Stop);
    let ev = s.new_events();
    assert_eq!(
        ev[0],
        RefEventKind::Goal {
            by: TeamColor::Blue
        },
        "{ev:?}"
    );

    // A shot that bounced off the goal's back wall, seen (predicted to now) a little behind
    // the wall for a frame and then back in the field, is a goal.
    let mut s = Script::new();
    s.gc.judge_goals_without_heights();
    s.kickoff();
    let (hl, depth) = (s.world.field.half_length, s.world.field.goal_depth);
    for x in [
        hl - 0.1,
        hl + 0.1,
        hl + depth + 0.16,
        hl + 0.1,
        hl - 0.05,
        hl - 0.2,
    ] {
        s.world.ball.pos = Vec2::new(x, 0.1);
        s.world.time += 1.0 / 60.0;
        s.gc.update(&s.world, &[]);
    }
    for _ in 0..30 {
        s.world.time += 1.0 / 60.0;
        s.gc.update(&s.world, &[]);
    }
    let ev = s.new_events();
    assert!(
        ev.iter().any(|e| matches!(
            e,
            RefEventKind::Goal {
                by: TeamColor::Blue
            }
        )),
        "{ev:?}"
    );

    // A ball seen crossing between the posts and then 2.7 m behind the goal line flew over
    // the goal: out over the goal line, no goal.
    let mut s = Script::new();
    s.gc.judge_goals_without_heights();
    s.kickoff();
    let hl = s.world.field.half_length;
    for x in [hl - 0.1, hl + 0.05, hl + 0.4, hl + 1.2, hl + 2.7] {
        s.world.ball.pos = Vec2::new(x, 0.1);
        s.world.time += 1.0 / 60.0;
        s.gc.update(&s.world, &[]);
    }
    let ev = s.new_events();
    assert!(
        !ev.iter().any(|e| matches!(e, RefEventKind::Goal { .. })),
        "{ev:?}"
    );
    assert!(
        ev.iter().any(|e| matches!(
            e,
            RefEventKind::BallOut {
                line: Line::Goal,
                ..
            }
        )),
        "{ev:?}"
    );
    assert_eq!(s.gc.score(TeamColor::Blue), 0);
}

#[test]
fn stop_speed_and_distance_fouls_are_counted_once_per_robot() {
    let mut s = Script::new();
    s.kickoff();
    s.world.teleport_ball(Vec2::new(1.0, 3.5), Vec2::zeros());
    s.kick(TeamColor::Blue, 3, Vec2::new(0.0, 1.0), KickMode::Flat, 3.0);
    s.until(Command::Stop);
    // Yellow 5 races around during STOP.
    s.world
        .teleport_robot(TeamColor::Yellow, 5, Vec2::new(-2.0, -2.0), 0.0);
    s.world.set_input(
        TeamColor::Yellow,
        5,
        RobotInput {
            vel: Vec2::new(2.5, 0.0),
            ..Default::default()
        },
    );
    s.until(Command::DirectFreeYellow);
    let fouls: Vec<_> = s
        .new_events()
        .into_iter()
        .filter(|e| matches!(e, RefEventKind::Foul { .. }))
        .collect();
    assert_eq!(
        fouls,
        vec![RefEventKind::Foul {
            team: TeamColor::Yellow,
            robot: 5,
            kind: FoulKind::StopSpeed
        }]
    );
}

#[test]
fn double_touch_by_the_free_kick_taker() {
    let mut s = Script::new();
    s.kickoff();
    s.world.teleport_ball(Vec2::new(1.0, 3.5), Vec2::zeros());
    s.kick(TeamColor::Blue, 3, Vec2::new(0.0, 1.0), KickMode::Flat, 3.0);
    s.until(Command::DirectFreeYellow);
    s.new_events();
    // Yellow 6 kicks softly and drives after the ball to touch it again.
    s.kick(
        TeamColor::Yellow,
        6,
        Vec2::new(-1.0, 0.0),
        KickMode::Flat,
        1.0,
    );
    s.run(0.3);
    s.world.set_input(
        TeamColor::Yellow,
        6,
        RobotInput {
            vel: Vec2::new(-2.0, 0.0),
            ..Default::default()
        },
    );
    s.until(Command::Stop);
    let ev = s.new_events();
    assert!(
        ev.contains(&RefEventKind::Foul {
            team: TeamColor::Yellow,
            robot: 6,
            kind: FoulKind::DoubleTouch
        }),
        "{ev:?}"
    );
}

#[test]
fn no_progress_gives_force_start() {
    let mut s = Script::new();
    s.kickoff();
    s.world.teleport_ball(Vec2::new(2.0, 1.0), Vec2::zeros());
    s.until(Command::ForceStart);
    let ev = s.new_events();
    assert!(ev.contains(&RefEventKind::NoProgress), "{ev:?}");
    assert_eq!(
        Script::commands(&ev),
        vec![Command::Stop, Command::ForceStart]
    );
}

#[test]
fn halves_half_time_side_swap_and_end() {
    let mut config = Config::builtin().unwrap();
    config.sim.referee.half_seconds = 20.0;
    let mut world = SimWorld::new(&config, 1);
    let mut gc = GameController::new(
        &config.sim.referee,
        world.field,
        11,
        world.cfg.ball_radius,
        world.body.radius,
    );
    while !gc.is_over() {
        world.step();
        let ev = world.take_events();
        gc.update(&world, &ev);
        assert!(world.time < 200.0);
    }
    use tikitaka::proto::referee::Stage;
    let stages: Vec<Stage> = gc
        .events
        .iter()
        .filter_map(|e| {
            if let RefEventKind::Stage(s) = e.kind {
                Some(s)
            } else {
                None
            }
        })
        .collect();
    assert_eq!(
        stages,
        vec![
            Stage::NormalFirstHalfPre,
            Stage::NormalFirstHalf,
            Stage::NormalHalfTime,
            Stage::NormalSecondHalfPre,
            Stage::NormalSecondHalf,
            Stage::PostGame
        ]
    );
    assert!(gc.blue_on_positive_half(), "sides swapped at half time");
}

#[test]
fn a_set_piece_is_timed_from_its_command_to_the_ball_moving() {
    let mut s = Script::new();
    s.until(Command::NormalStart);
    s.new_events();
    // Blue waits 1.5 s, then kicks off.
    s.run(1.5);
    s.kick(
        TeamColor::Blue,
        1,
        Vec2::new(-1.0, 0.3),
        KickMode::Flat,
        1.0,
    );
    s.run(0.5);
    let taken: Vec<_> = s
        .new_events()
        .into_iter()
        .filter_map(|e| match e {
            RefEventKind::SetPieceTaken { team, seconds } => Some((team, seconds)),
            _ => None,
        })
        .collect();
    assert_eq!(taken.len(), 1, "{taken:?}");
    assert_eq!(taken[0].0, TeamColor::Blue);
    assert!((taken[0].1 - 1.5).abs() < 0.1, "{taken:?}");
}

#[test]
fn a_set_piece_not_taken_in_time_is_the_kickers_timeout() {
    let mut s = Script::new();
    s.until(Command::NormalStart);
    s.new_events();
    s.until(Command::ForceStart);
    let ev = s.new_events();
    assert!(
        ev.contains(&RefEventKind::FreeKickTimeout {
            team: TeamColor::Blue
        }),
        "{ev:?}"
    );
    assert!(
        !ev.iter()
            .any(|e| matches!(e, RefEventKind::SetPieceTaken { .. }))
    );
}
