//! The team in whole situations, played in the embedded simulator (deterministic seeds).
//!
//! Blue runs `ai::Team` with a fixed `Context` (no referee needed); yellow robots stand still.

use tikitaka::ai::{Context, Situation, Team};
use tikitaka::config::{Config, SweepBackend, TeamColor};
use tikitaka::geometry::Vec2;
use tikitaka::sim::team::{apply_commands, team_view};
use tikitaka::sim::world::{SimWorld, WorldEvent};

struct Scenario {
    world: SimWorld,
    team: Team,
    events: Vec<(f64, WorldEvent)>,
    steps_per_tick: u32,
}

impl Scenario {
    /// Only the given robots are on the field; the ball lies at `ball`.
    fn new(blue: &[(u32, Vec2)], yellow: &[(u32, Vec2)], ball: Vec2, ball_vel: Vec2) -> Self {
        let mut config = Config::builtin().unwrap();
        config.pass.backend = SweepBackend::Cpu;
        let mut world = SimWorld::new(&config, 3);
        for r in &mut world.robots {
            r.present = false;
        }
        for &(id, p) in blue {
            world.teleport_robot(TeamColor::Blue, id, p, 0.0);
        }
        for &(id, p) in yellow {
            world.teleport_robot(TeamColor::Yellow, id, p, std::f32::consts::PI);
        }
        world.teleport_ball(ball, ball_vel);
        let steps_per_tick = config.sim.step_hz / config.sim.tick_hz;
        Self {
            world,
            team: Team::new(&config),
            events: Vec::new(),
            steps_per_tick,
        }
    }

    /// One team tick and the physics steps until the next.
    fn tick(&mut self, ctx: &Context) {
        let view = team_view(&self.world, TeamColor::Blue, false);
        let commands = self.team.tick(&view, ctx);
        apply_commands(&mut self.world, TeamColor::Blue, false, &commands);
        for _ in 0..self.steps_per_tick {
            self.world.step();
            let t = self.world.time;
            self.events
                .extend(self.world.take_events().into_iter().map(|e| (t, e)));
        }
    }

    /// Ticks until `done` holds or `seconds` pass; returns the time it took.
    fn run_until(
        &mut self,
        ctx: &Context,
        seconds: f64,
        mut done: impl FnMut(&Self) -> bool,
    ) -> Option<f64> {
        let start = self.world.time;
        while self.world.time - start < seconds {
            self.tick(ctx);
            if done(self) {
                return Some(self.world.time - start);
            }
        }
        None
    }

    fn robot(&self, team: TeamColor, id: u32) -> &tikitaka::sim::world::SimRobot {
        let i = self.world.robot_index(team, id).unwrap();
        &self.world.robots[i]
    }
}

fn ctx(situation: Situation) -> Context {
    Context {
        situation,
        goalie: 9,
        max_robots: 11,
    }
}

#[test]
fn a_pass_between_two_free_robots_is_completed() {
    // Ball deep in our half (no shot from there), a free teammate ahead, one opponent far away.
    let mut s = Scenario::new(
        &[
            (9, Vec2::new(-5.8, 0.0)),
            (1, Vec2::new(-3.4, 0.0)),
            (2, Vec2::new(-0.5, 2.0)),
        ],
        &[(0, Vec2::new(5.8, 0.0))],
        Vec2::new(-3.0, 0.0),
        Vec2::zeros(),
    );
    let running = ctx(Situation::Running);
    let received = s.run_until(&running, 8.0, |s| {
        let kicked = s.events.iter().any(|(_, e)| matches!(e, WorldEvent::Kick { team: TeamColor::Blue, id: 1, .. }));
        kicked
            && s.events.iter().any(|(_, e)| matches!(e, WorldEvent::Touch { team: TeamColor::Blue, id, .. } if *id != 1))
    });
    assert!(
        received.is_some(),
        "no completed pass; events: {:?}",
        s.events.iter().take(20).collect::<Vec<_>>()
    );
    assert!(!s.events.iter().any(|(_, e)| matches!(
        e,
        WorldEvent::Touch {
            team: TeamColor::Yellow,
            ..
        }
    )));
}

#[test]
fn stop_is_obeyed_within_one_second() {
    let blue: Vec<(u32, Vec2)> = (1..=5)
        .map(|i| (i, Vec2::new(-2.0 + 0.5 * i as f32, -1.0)))
        .chain([(9, Vec2::new(-5.8, 0.0))])
        .collect();
    let mut s = Scenario::new(
        &blue,
        &[(0, Vec2::new(5.8, 0.0))],
        Vec2::new(0.0, 0.0),
        Vec2::zeros(),
    );
    // Everyone rushes around the ball in play, then the referee says STOP.
    s.run_until(&ctx(Situation::Running), 1.0, |_| false);
    let stop = ctx(Situation::Stop);
    s.run_until(&stop, 1.0, |_| false);
    for second in 0..3 {
        for _ in 0..60 {
            s.tick(&stop);
            let ball = s.world.ball.pos;
            for r in s
                .world
                .robots
                .iter()
                .filter(|r| r.present && r.team == TeamColor::Blue)
            {
                assert!(
                    r.vel.norm() <= 1.5,
                    "robot {} at {:.2} m/s in STOP (s {second})",
                    r.id,
                    r.vel.norm()
                );
                assert!(
                    (r.pos - ball).norm() >= 0.5,
                    "robot {} {:.2} m from the ball in STOP",
                    r.id,
                    (r.pos - ball).norm()
                );
            }
        }
    }
}

#[test]
fn ball_placement_succeeds_within_30_s_from_3_m() {
    let target = Vec2::new(2.0, 2.2);
    let ball = Vec2::new(0.0, 0.0);
    assert!(((target - ball).norm() - 3.0).abs() < 0.1);
    let mut s = Scenario::new(
        &[
            (9, Vec2::new(-5.8, 0.0)),
            (1, Vec2::new(-1.0, -1.0)),
            (2, Vec2::new(-2.0, 1.0)),
        ],
        &[],
        ball,
        Vec2::zeros(),
    );
    let placing = ctx(Situation::Placement { ours: true, target });
    let took = s.run_until(&placing, 30.0, |s| {
        let b = &s.world.ball;
        let clear = s
            .world
            .robots
            .iter()
            .filter(|r| r.present)
            .all(|r| (r.pos - b.pos).norm() > 0.05 + 0.09);
        (b.pos - target).norm() < 0.15 && b.vel.norm() < 0.05 && clear
    });
    assert!(
        took.is_some(),
        "ball at {:?}, target {target:?}",
        s.world.ball.pos
    );
}

/// A ball against the wall behind our goal line, in the corner: nobody can get behind it, so
/// the placer must take it on its dribbler from the field side and pull it out (seed 11 once
/// lost 30 s here: the placer hovered 3 cm short of the ball, switching between creeping in
/// and carrying).
#[test]
fn a_ball_against_the_wall_behind_the_goal_line_is_placed() {
    let target = Vec2::new(-5.8, -4.3);
    let ball = Vec2::new(-6.27, -4.31);
    let mut s = Scenario::new(
        &[(9, Vec2::new(-5.8, 0.0)), (1, Vec2::new(-5.1, -4.0))],
        &[],
        ball,
        Vec2::zeros(),
    );
    let placing = ctx(Situation::Placement { ours: true, target });
    let took = s.run_until(&placing, 15.0, |s| {
        let b = &s.world.ball;
        (b.pos - target).norm() < 0.15 && b.vel.norm() < 0.05
    });
    assert!(
        took.is_some(),
        "ball at {:?}, placer at {:?}",
        s.world.ball.pos,
        s.robot(TeamColor::Blue, 1).pos
    );
}

/// A robot caught in the run-off corner behind the ball when STOP begins leaves the circle
/// the open way (towards the field), not deeper into the corner where 0.5 m cannot be had.
#[test]
fn a_robot_in_the_corner_behind_the_ball_gets_out_of_the_stop_circle() {
    let ball = Vec2::new(-5.8, -4.3);
    let mut s = Scenario::new(
        &[(9, Vec2::new(-5.8, 0.0)), (1, Vec2::new(-6.16, -4.35))],
        &[],
        ball,
        Vec2::zeros(),
    );
    let stop = ctx(Situation::Stop);
    let out = s.run_until(&stop, 2.0, |s| {
        (s.robot(TeamColor::Blue, 1).pos - s.world.ball.pos).norm() > 0.55
    });
    assert!(
        out.is_some(),
        "robot at {:?}, ball at {:?}",
        s.robot(TeamColor::Blue, 1).pos,
        s.world.ball.pos
    );
}

#[test]
fn the_keeper_stops_a_straight_shot_at_4_m_s() {
    let start = Vec2::new(-2.0, 0.3);
    let aim = Vec2::new(-6.0, 0.2);
    let vel = (aim - start).normalize() * 4.0;
    let mut s = Scenario::new(
        &[(9, Vec2::new(-5.7, -0.4))],
        &[(3, Vec2::new(-1.0, 2.0))],
        start,
        vel,
    );
    let running = ctx(Situation::Running);
    let goal = s.run_until(&running, 3.0, |s| {
        let b = s.world.ball.pos;
        b.x < -6.0 && b.y.abs() < 0.9
    });
    assert!(goal.is_none(), "the shot went in");
    assert!(
        s.events.iter().any(|(_, e)| matches!(
            e,
            WorldEvent::Touch {
                team: TeamColor::Blue,
                id: 9
            }
        )),
        "the keeper never touched the ball"
    );
}

#[test]
fn a_penalty_is_scored_against_an_idle_keeper() {
    let config = Config::builtin().unwrap();
    let mark = Vec2::new(
        config.field.length / 2.0 - config.field.penalty_mark_distance,
        0.0,
    );
    let mut s = Scenario::new(
        &[(9, Vec2::new(-5.8, 0.0)), (1, mark - Vec2::new(0.6, 0.3))],
        &[(0, Vec2::new(5.95, 0.0))],
        mark,
        Vec2::zeros(),
    );
    s.run_until(&ctx(Situation::PenaltyPrepare { ours: true }), 2.0, |_| {
        false
    });
    let kicker = s.robot(TeamColor::Blue, 1).pos;
    assert!(
        (kicker - mark).norm() < 0.5,
        "kicker not at the ball: {kicker:?}"
    );
    let scored = s.run_until(&ctx(Situation::Penalty { ours: true }), 8.0, |s| {
        let b = s.world.ball.pos;
        b.x > config.field.length / 2.0 && b.y.abs() < config.field.goal_width / 2.0
    });
    assert!(scored.is_some(), "no goal; ball at {:?}", s.world.ball.pos);
}

#[test]
fn a_robot_with_the_ball_on_its_back_turns_with_it_and_scores_quickly() {
    // Blue 1 faces its own goal with the ball at its kicker (as after receiving a pass from
    // the front); the open goal is behind it. It must turn with the ball on the dribbler, not
    // drive round it: the kick comes within a second and the ball never leaves the kicker.
    let config = Config::builtin().unwrap();
    let robot = Vec2::new(2.5, 0.3);
    let ball = robot - Vec2::new(config.robot.kicker_offset + 0.0215, 0.0);
    let mut s = Scenario::new(
        &[(9, Vec2::new(-5.8, 0.0)), (1, robot)],
        &[(0, Vec2::new(-4.0, 3.0))],
        ball,
        Vec2::zeros(),
    );
    s.world
        .teleport_robot(TeamColor::Blue, 1, robot, std::f32::consts::PI);
    let running = ctx(Situation::Running);
    let kicked = s.run_until(&running, 3.0, |s| {
        s.events.iter().any(|(_, e)| {
            matches!(
                e,
                WorldEvent::Kick {
                    team: TeamColor::Blue,
                    id: 1,
                    ..
                }
            )
        })
    });
    let t = kicked.expect("no kick within 3 s");
    assert!(t < 1.0, "the kick took {t:.2} s");
    let moved = (s.robot(TeamColor::Blue, 1).pos - robot).norm();
    assert!(
        moved < 0.3,
        "the robot drove {moved:.2} m instead of pivoting"
    );
    let half = config.field.length / 2.0;
    let scored = s.run_until(&running, 3.0, |s| {
        let b = s.world.ball.pos;
        b.x > half && b.y.abs() < config.field.goal_width / 2.0
    });
    assert!(scored.is_some(), "no goal; ball at {:?}", s.world.ball.pos);
}

/// The ball is out of our defense area (grown by the ball's radius) and not in our goal.
fn cleared(s: &Scenario) -> bool {
    let f = tikitaka::geometry::Field::default();
    let b = s.world.ball.pos;
    !f.in_our_defense_area(b, 0.03) && !(b.x < -f.half_length && b.y.abs() < f.goal_width / 2.0)
}

fn in_our_goal(s: &Scenario) -> bool {
    let f = tikitaka::geometry::Field::default();
    let b = s.world.ball.pos;
    b.x < -f.half_length && b.y.abs() < f.goal_width / 2.0
}

#[test]
fn a_ball_at_rest_on_our_goal_line_beside_the_post_is_cleared_within_5_s() {
    // grSim, third match: the ball lay 4 cm from our goal line just beside the post for 170 s
    // with one of theirs next to it; our keeper never cleared it.
    let mut s = Scenario::new(
        &[(9, Vec2::new(-5.8, 0.0)), (1, Vec2::new(-3.0, 1.0))],
        &[(3, Vec2::new(-5.55, -1.35)), (4, Vec2::new(-3.0, -2.0))],
        Vec2::new(-5.96, -1.09),
        Vec2::zeros(),
    );
    let t = s.run_until(&ctx(Situation::Running), 5.0, cleared);
    assert!(
        t.is_some(),
        "still in our defense area after 5 s: ball {:?}, keeper {:?}",
        s.world.ball.pos,
        s.robot(TeamColor::Blue, 9).pos
    );
    // And it does not end up in our own goal afterwards.
    assert!(
        s.run_until(&ctx(Situation::Running), 2.0, in_our_goal)
            .is_none()
    );
}

#[test]
fn a_ball_at_rest_deep_in_our_defense_area_is_cleared_away_from_goal() {
    for ball in [
        Vec2::new(-5.9, 0.3),
        Vec2::new(-5.4, 0.8),
        Vec2::new(-4.5, -1.6),
        Vec2::new(-5.97, 1.7),
    ] {
        let mut s = Scenario::new(
            &[(9, Vec2::new(-5.85, 0.0))],
            &[(3, ball + Vec2::new(0.25, 0.1))],
            ball,
            Vec2::zeros(),
        );
        let t = s.run_until(&ctx(Situation::Running), 5.0, cleared);
        assert!(
            t.is_some(),
            "ball from {ball:?} not cleared within 5 s: at {:?}",
            s.world.ball.pos
        );
        assert!(
            s.run_until(&ctx(Situation::Running), 2.0, in_our_goal)
                .is_none(),
            "ball from {ball:?} went into our goal"
        );
    }
}

#[test]
fn a_loose_ball_near_our_goal_is_played_by_the_nearest_of_ours() {
    // grSim, fifth match: the ball lay still 2 m and 4 m from our goal with one of ours 0.2–0.4 m
    // from it; nobody played it and their attacker walked up and scored.
    for (ours, ball) in [
        (Vec2::new(-3.87, -1.15), Vec2::new(-3.6, -1.0)),
        (Vec2::new(-2.70, 3.12), Vec2::new(-2.4, 3.0)),
    ] {
        let theirs = ball + Vec2::new(1.2, 0.2);
        let mut s = Scenario::new(
            &[
                (9, Vec2::new(-5.8, 0.0)),
                (1, ours),
                (2, Vec2::new(-1.0, -2.0)),
                (3, Vec2::new(0.5, 1.5)),
            ],
            &[(5, theirs)],
            ball,
            Vec2::zeros(),
        );
        let touched = s.run_until(&ctx(Situation::Running), 1.5, |s| {
            s.events.iter().any(|(_, e)| {
                matches!(
                    e,
                    WorldEvent::Touch {
                        team: TeamColor::Blue,
                        ..
                    }
                )
            })
        });
        assert!(
            touched.is_some(),
            "nobody of ours touched the ball at {ball:?} within 1.5 s"
        );
    }
}

/// Seed 25 against zone at 88 s: our free kick 0.2 m from the touch line, the leader 1.5 m
/// away with an opponent standing against its back. It jittered on the spot for 10 s and the
/// free kick timed out. The kick is taken within 5 s.
#[test]
fn a_free_kick_by_the_touch_line_is_taken_with_an_opponent_behind_the_leader() {
    let ball = Vec2::new(1.07, 4.29);
    let mut s = Scenario::new(
        &[
            (0, Vec2::new(-5.8, 0.0)),
            (7, Vec2::new(2.33, 3.14)),
            (8, Vec2::new(1.65, 2.89)),
        ],
        &[(1, Vec2::new(1.8, 2.7))],
        ball,
        Vec2::zeros(),
    );
    let took = s.run_until(&ctx(Situation::FreeKick { ours: true }), 8.0, |s| {
        (s.world.ball.pos - ball).norm() > 0.05
    });
    assert!(
        took.is_some_and(|t| t < 5.0),
        "the free kick was not taken: {took:?}; leader at {:?}",
        s.robot(TeamColor::Blue, 8).pos
    );
}

/// Seed 385 against press: our corner kick 0.04 m from the touch line, the pass played back
/// along the goal line to a receiver by their area. Its run-up spot lay beyond the usable
/// run-off, where the planner never lets a robot stand: the kicker went to and fro round the
/// ball for 5 s. It lines up with a shorter run-up; the corner is taken within 4 s from each
/// of these starts.
#[test]
fn a_corner_kick_whose_run_up_spot_lies_beyond_the_run_off_is_taken() {
    let ball = Vec2::new(5.77, -4.46);
    let mut slow = Vec::new();
    for kicker in [
        Vec2::new(5.79, -4.02),
        Vec2::new(5.3, -4.2),
        Vec2::new(6.1, -4.3),
    ] {
        let mut s = Scenario::new(
            &[
                (9, Vec2::new(-5.8, 0.0)),
                (7, kicker),
                (4, Vec2::new(5.2, -3.8)),
                (2, Vec2::new(4.2, -3.2)),
            ],
            &[
                (0, Vec2::new(5.85, -0.3)),
                (1, Vec2::new(4.6, -1.2)),
                (3, Vec2::new(4.7, -2.3)),
            ],
            ball,
            Vec2::zeros(),
        );
        let took = s.run_until(&ctx(Situation::FreeKick { ours: true }), 6.0, |s| {
            (s.world.ball.pos - ball).norm() > 0.05
        });
        if !took.is_some_and(|t| t < 4.0) {
            slow.push((kicker, took, s.robot(TeamColor::Blue, 7).pos));
        }
    }
    assert!(slow.is_empty(), "not taken within 4 s: {slow:?}");
}

/// grSim against press (ninth session): a still ball 0.10 m off the front of our defense
/// area, their robot 0.16 m from it on the field side. No field robot can line up behind a
/// ball that close to the area (its centre must keep 0.11 m off it), and the keeper left it
/// because the opponent was nearer: nobody played it for ten seconds. The keeper takes a
/// contested ball that close to its area; it is played away within 3 s, not into our goal.
#[test]
fn a_contested_ball_too_close_to_our_area_for_the_field_is_the_keepers() {
    let ball = Vec2::new(-4.10, -1.67);
    let mut s = Scenario::new(
        &[
            (9, Vec2::new(-5.82, -0.34)),
            (1, Vec2::new(-3.78, -1.93)),
            (3, Vec2::new(-4.10, -1.91)),
            (6, Vec2::new(-3.81, -1.37)),
        ],
        &[(8, Vec2::new(-3.94, -1.67)), (7, Vec2::new(-3.55, -1.58))],
        ball,
        Vec2::zeros(),
    );
    let kicked = s.run_until(&ctx(Situation::Running), 3.0, |s| first_kicker(s).is_some());
    let kicker = first_kicker(&s);
    let own_goal = s.run_until(&ctx(Situation::Running), 2.0, in_our_goal);
    assert!(
        kicked.is_some() && own_goal.is_none(),
        "kicked after {kicked:?} by {kicker:?}, in our goal: {}; ball {:?}, keeper {:?}",
        own_goal.is_some(),
        s.world.ball.pos,
        s.robot(TeamColor::Blue, 9).pos
    );
}

/// Which of ours kicked first, if any did.
fn first_kicker(s: &Scenario) -> Option<u32> {
    s.events.iter().find_map(|(_, e)| match e {
        WorldEvent::Kick {
            team: TeamColor::Blue,
            id,
            ..
        } => Some(*id),
        _ => None,
    })
}

/// grSim against press: twice our robots circled a still ball 0.3–0.4 m off our defense area
/// for about a second, lining up a kick whose run-up spot lay in the area's clearance, until
/// their attacker took it and scored. The field robot plays such a ball away within 2.5 s from
/// 1.3 m away, ball on the far side (1.2–2.1 s), 0.15–0.4 m off the area (nearer ones are the
/// keeper's); before, four of these seven it never played.
#[test]
fn a_still_ball_just_off_our_defense_area_is_played() {
    // Edge of the area: x = −4.2, |y| = 1.8 (division A).
    let mut missed = Vec::new();
    for (ours, ball) in [
        (Vec2::new(-3.0, 1.2), Vec2::new(-3.9, 0.4)),
        (Vec2::new(-3.2, -1.2), Vec2::new(-3.85, -0.9)),
        (Vec2::new(-3.4, 3.0), Vec2::new(-4.7, 2.15)),
        (Vec2::new(-4.0, -3.2), Vec2::new(-5.3, -2.1)),
        (Vec2::new(-2.8, -2.6), Vec2::new(-3.95, -2.05)),
        (Vec2::new(-3.0, 0.9), Vec2::new(-4.0, 0.1)),
        (Vec2::new(-3.0, -0.5), Vec2::new(-4.02, -0.6)),
    ] {
        let theirs = ball + Vec2::new(1.3, 0.0);
        let mut s = Scenario::new(
            &[
                (9, Vec2::new(-5.8, 0.0)),
                (1, ours),
                (2, Vec2::new(-1.0, 2.0)),
            ],
            &[(5, theirs), (6, Vec2::new(1.0, 0.0))],
            ball,
            Vec2::zeros(),
        );
        let kicked = s.run_until(&ctx(Situation::Running), 2.5, |s| first_kicker(s).is_some());
        let kicker = first_kicker(&s);
        // Played away: not into our goal, and off the spot within the next second.
        let own_goal = s.run_until(&ctx(Situation::Running), 1.0, in_our_goal);
        let moved = (s.world.ball.pos - ball).norm();
        if kicked.is_none() || kicker != Some(1) || own_goal.is_some() || moved < 0.5 {
            missed.push(format!(
                "ball at {ball:?}: kicked after {kicked:?} by {kicker:?}, in our goal: {}; \
                 now {:?}, robot 1 at {:?}, keeper at {:?}",
                own_goal.is_some(),
                s.world.ball.pos,
                s.robot(TeamColor::Blue, 1).pos,
                s.robot(TeamColor::Blue, 9).pos
            ));
        }
    }
    assert!(missed.is_empty(), "not played within 2.5 s: {missed:#?}");
}

/// grSim against press (eighth session): a still ball 0.14 m off the side of our defense area
/// by the goal line, an attacker 0.2 m from it. Our keeper left the goal for it, the attacker
/// shot along the goal line into the goal. The keeper stays by its post; a field robot plays it.
#[test]
fn the_keeper_leaves_a_contested_ball_off_its_area_to_the_field() {
    let ball = Vec2::new(-5.76, 1.94);
    let mut s = Scenario::new(
        &[
            (9, Vec2::new(-5.8, 0.13)),
            (1, Vec2::new(-4.6, 2.9)),
            (2, Vec2::new(-2.0, 0.0)),
        ],
        &[(3, Vec2::new(-5.68, 2.11)), (4, Vec2::new(0.0, 1.0))],
        ball,
        Vec2::zeros(),
    );
    let half_goal = 0.9;
    let mut keeper_farthest = 0.0f32;
    let kicked = s.run_until(&ctx(Situation::Running), 3.0, |s| {
        keeper_farthest = keeper_farthest.max(s.robot(TeamColor::Blue, 9).pos.y);
        first_kicker(s).is_some()
    });
    let kicker = first_kicker(&s);
    assert!(
        kicked.is_some() && kicker == Some(1),
        "kicked after {kicked:?} by {kicker:?}; ball {:?}, robot 1 {:?}",
        s.world.ball.pos,
        s.robot(TeamColor::Blue, 1).pos
    );
    assert!(
        keeper_farthest < half_goal + 0.2,
        "the keeper left its goal for the ball: y up to {keeper_farthest}"
    );
}

/// Against `press`, a third of our kicks that were not shots went into the presser standing
/// against the ball's far side (six matches: 125; a chip only rises over a body after ~0.2 m),
/// and bounced back, out, or to them. With a robot of theirs against the ball, in our half and
/// theirs, from straight behind and from the side, ours turns the kick away from it (taking
/// the ball on the dribbler and pivoting): the first kick comes within 2 s and never touches
/// the presser; before, every one of these hit it.
#[test]
fn a_ball_with_a_presser_against_its_far_side_is_kicked_past_it() {
    let mut failed = Vec::new();
    for (ours, ball, presser) in [
        (
            Vec2::new(-1.5, 0.0),
            Vec2::new(-1.0, 0.0),
            Vec2::new(-0.87, 0.0),
        ),
        (
            Vec2::new(-1.5, 0.3),
            Vec2::new(-1.0, 0.0),
            Vec2::new(-0.88, -0.05),
        ),
        (
            Vec2::new(0.5, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.13, 0.0),
        ),
        (
            Vec2::new(0.5, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.12, 1.05),
        ),
        (
            Vec2::new(-3.0, 2.0),
            Vec2::new(-2.5, 2.0),
            Vec2::new(-2.4, 1.93),
        ),
    ] {
        let mut s = Scenario::new(
            &[
                (9, Vec2::new(-5.8, 0.0)),
                (1, ours),
                (2, Vec2::new(2.0, 2.5)),
                (3, Vec2::new(1.0, -2.5)),
            ],
            &[(0, Vec2::new(5.8, 0.0)), (1, presser)],
            ball,
            Vec2::zeros(),
        );
        let running = ctx(Situation::Running);
        let kicked = s.run_until(&running, 2.0, |s| first_kicker(s).is_some());
        // What the ball touches in the half second after the kick.
        s.run_until(&running, 0.5, |_| false);
        let hit_presser = s.events.iter().any(|(_, e)| {
            matches!(
                e,
                WorldEvent::Touch {
                    team: TeamColor::Yellow,
                    ..
                }
            )
        });
        if kicked.is_none() || hit_presser {
            failed.push(format!(
                "ours {ours:?} ball {ball:?}: kicked after {kicked:?}, hit the presser: {hit_presser}"
            ));
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}
