//! `tikitaka referee`: our game controller over the network, for matches in grSim (or in
//! `tikitaka sim --no-referee`) between any two teams.
//!
//! It watches the simulator's vision (multicast, `network.vision_*`), tracks both teams and the
//! ball in the vision frame, and runs the embedded game controller (`sim::referee`) on that
//! picture: stages and halves, kickoffs, goals, outs, ball placement, no progress, and the fouls
//! it can see (defense area, STOP speed and distance, double touch from contacts, keeper holding,
//! pushing). It sends `Referee` packets (`network.referee_*`, 10 Hz and on every change) and puts
//! the ball where the game controller wants it with grSim's legacy replacement
//! (`network.simulator_host:grsim_command_port`), which `tikitaka sim` speaks too; at half
//! time it carries the robots to the other half the same way. At the end it prints the score,
//! the fouls and the goals (`--json`: one object).
//!
//! Touches are seen, not simulated: a robot whose centre comes within its radius, the ball's
//! and [`CONTACT_MARGIN`] of the ball touches it.

use super::simlink::{VisionIn, grsim_command_socket};
use crate::config::{Config, TeamColor};
use crate::geometry::Vec2;
use crate::io::multicast::{Endpoint, sender_std};
use crate::proto::{GrSimBallReplacement, GrSimPacket, GrSimReplacement, GrSimRobotReplacement};
use crate::sim::referee::{FoulKind, GameController, RefAction, RefEvent, RefEventKind};
use crate::sim::world::{SimRobot, SimWorld, WorldEvent, robots_per_team};
use anyhow::Context;
use prost::Message;
use std::collections::{BTreeMap, BTreeSet};
use std::time::{Duration, Instant};

/// A robot this much (m) beyond touching distance still counts as touching the ball (vision
/// noise, the ball rolling off the dribbler).
pub const CONTACT_MARGIN: f32 = 0.012;

/// Without a single vision frame for this long the referee gives up with an error.
const NO_VISION_TIMEOUT: Duration = Duration::from_secs(10);

/// A ball replacement is sent again this often until vision shows the ball at its target.
const PLACEMENT_RESEND: Duration = Duration::from_millis(500);
/// At most this many sends of one replacement.
const PLACEMENT_TRIES: u32 = 10;
/// A ball seen this close (m) to a replacement's target has been put there.
const PLACED_WITHIN: f32 = 0.15;
/// While the ball is in play but not seen, the game controller waits this long before it
/// judges the last picture again (its rules would read a stale ball: in grSim a shot flew
/// out of the cameras' view behind the goal, the first replacement did not take, and the
/// stale ball behind the goal line was a second goal at the next kickoff).
const BALL_LOST_GRACE: Duration = Duration::from_secs(3);

/// A ball replacement that vision has not yet shown carried out.
#[derive(Debug, Clone, Copy)]
struct PendingPlacement {
    target: Vec2,
    last_sent: Instant,
    tries: u32,
}

impl PendingPlacement {
    fn sent(target: Vec2, now: Instant) -> Self {
        Self {
            target,
            last_sent: now,
            tries: 1,
        }
    }

    /// The target to send again now, if any; `None` in `slot` once the ball is seen there
    /// or the tries are spent. A ball seen elsewhere while in play is play, not a failed
    /// replacement: nothing is sent then.
    fn due(
        slot: &mut Option<Self>,
        ball: Option<Vec2>,
        in_play: bool,
        now: Instant,
    ) -> Option<Vec2> {
        let p = slot.as_mut()?;
        if ball.is_some_and(|b| (b - p.target).norm() <= PLACED_WITHIN) {
            *slot = None;
            return None;
        }
        if (in_play && ball.is_some()) || now.duration_since(p.last_sent) < PLACEMENT_RESEND {
            return None;
        }
        if p.tries >= PLACEMENT_TRIES {
            tracing::warn!(
                "the ball was not seen at ({:.2}, {:.2}) after {} replacements",
                p.target.x,
                p.target.y,
                p.tries
            );
            *slot = None;
            return None;
        }
        p.tries += 1;
        p.last_sent = now;
        Some(p.target)
    }
}

#[derive(Debug, Clone, clap::Args)]
pub struct RefereeArgs {
    /// Playing time (wall-clock seconds of the two halves; stoppages and the break on top).
    #[arg(long, default_value_t = 300.0)]
    pub seconds: f64,
    /// Do not move the ball or the robots (a simulator without grSim's replacement port, or a
    /// real field): placements are left to the teams, or time out.
    #[arg(long)]
    pub no_replacement: bool,
    /// Print the result as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Moves every timestamp of a game-controller message (which counts from its own epoch) onto
/// the wall clock, as the league's game controller sends them: a team that measures a set
/// piece's time from `command_timestamp` against `packet_timestamp` needs both on one clock.
fn to_wall_clock(msg: &mut crate::proto::Referee) {
    let now = (crate::live::unix_now() * 1e6) as u64;
    let shift = |t: u64| (t as i128 + now as i128 - msg.packet_timestamp as i128).max(0) as u64;
    msg.command_timestamp = shift(msg.command_timestamp);
    msg.packet_timestamp = now;
}

/// One line of the event log: when, what, and for a foul where the robot and the ball were.
fn describe(e: &RefEvent, world: &SimWorld) -> String {
    let at = |p: crate::geometry::Vec2| format!("({:.2}, {:.2})", p.x, p.y);
    let what = match e.kind {
        RefEventKind::Foul { team, robot, kind } => {
            let pos = world
                .robot_index(team, robot)
                .map(|i| at(world.robots[i].pos))
                .unwrap_or_else(|| "?".into());
            format!(
                "foul {} by {} {robot} at {pos}, ball at {}",
                kind.name(),
                name(team),
                at(world.ball.pos)
            )
        }
        RefEventKind::Goal { by } => format!("goal for {}", name(by)),
        RefEventKind::BallOut { line, last_touch } => format!(
            "ball out over the {line:?} line at {}, last touched by {}",
            at(world.ball.pos),
            last_touch.map_or("nobody", name)
        ),
        RefEventKind::PlacementStart { team, target } => {
            format!("placement for {} to {}", name(team), at(target))
        }
        RefEventKind::PlacedBySimulator { target } => format!("ball put at {}", at(target)),
        other => format!("{other:?}"),
    };
    format!("referee {:7.2} s: {what}", e.time)
}

/// The vision picture as the game controller reads it (global frame), kept in a `SimWorld`
/// that is never stepped.
struct Mirror {
    world: SimWorld,
    /// Robots touching the ball in the last tick.
    touching: BTreeSet<(u8, u32)>,
}

fn color_key(c: TeamColor) -> u8 {
    match c {
        TeamColor::Blue => 0,
        TeamColor::Yellow => 1,
    }
}

impl Mirror {
    /// Copies the tracked world in and returns the new touches.
    fn update(
        &mut self,
        tracked: &crate::world::World,
        time: f64,
        ball_radius: f32,
    ) -> Vec<WorldEvent> {
        let w = &mut self.world;
        w.time = time;
        let robot_radius = w.body.radius;
        let n = robots_per_team(w.cfg.division);
        w.robots = tracked
            .ours
            .iter()
            .map(|r| (TeamColor::Blue, r))
            .chain(tracked.theirs.iter().map(|r| (TeamColor::Yellow, r)))
            .filter(|(_, r)| r.id < n)
            .map(|(team, r)| SimRobot {
                team,
                id: r.id,
                pos: r.pos,
                vel: r.vel,
                orientation: r.orientation,
                angular_vel: r.angular_vel,
                present: true,
                input: Default::default(),
            })
            .collect();
        let mut events = Vec::new();
        let mut touching = BTreeSet::new();
        if let Some(b) = tracked.ball {
            w.ball.pos = b.pos;
            w.ball.vel = b.vel;
            w.ball.z = b.z;
            for r in &w.robots {
                if (r.pos - b.pos).norm() < robot_radius + ball_radius + CONTACT_MARGIN {
                    let key = (color_key(r.team), r.id);
                    if !self.touching.contains(&key) {
                        events.push(WorldEvent::Touch {
                            team: r.team,
                            id: r.id,
                        });
                    }
                    touching.insert(key);
                }
            }
        }
        self.touching = touching;
        events
    }
}

/// The grSim replacement packet that does a game controller action.
fn replacement(action: &RefAction, world: &SimWorld) -> GrSimPacket {
    let mut r = GrSimReplacement::default();
    match action {
        RefAction::PlaceBall(p) => {
            r.ball = Some(GrSimBallReplacement {
                x: Some(p.x as f64),
                y: Some(p.y as f64),
                vx: Some(0.0),
                vy: Some(0.0),
            });
        }
        RefAction::SwapSides => {
            r.robots = world
                .robots
                .iter()
                .map(|rb| GrSimRobotReplacement {
                    x: -rb.pos.x as f64,
                    y: -rb.pos.y as f64,
                    dir: (rb.orientation + std::f32::consts::PI).to_degrees() as f64,
                    id: rb.id,
                    yellowteam: rb.team == TeamColor::Yellow,
                    turnon: None,
                })
                .collect();
        }
    }
    GrSimPacket {
        commands: None,
        replacement: Some(r),
    }
}

/// What the referee saw, at the end.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RefereeReport {
    pub score: BTreeMap<&'static str, u32>,
    pub fouls: BTreeMap<&'static str, BTreeMap<&'static str, u32>>,
    /// (time s, team) of every goal.
    pub goals: Vec<(f64, &'static str)>,
    pub commands_sent: u64,
    pub referee_events: usize,
    pub placements: u64,
    pub vision_frames: u64,
    pub bad_datagrams: u64,
    pub wall_seconds: f64,
    pub ended: bool,
}

pub(crate) fn name(c: TeamColor) -> &'static str {
    match c {
        TeamColor::Blue => "blue",
        TeamColor::Yellow => "yellow",
    }
}

/// Runs the game controller until the match ends (or the playing time plus stoppages runs out).
pub fn referee(args: &RefereeArgs, config: &Config) -> anyhow::Result<RefereeReport> {
    super::ensure_positive("seconds", args.seconds)?;
    let mut config = config.clone();
    config.sim.referee.half_seconds = (args.seconds / 2.0) as f32;
    let n = &config.network;
    let referee_ep = Endpoint::new(n.referee_group, n.referee_port).on(n.interface);
    let mut vision = VisionIn::open(&config)?;
    let out = sender_std(&referee_ep, 1).with_context(|| format!("referee sender {referee_ep}"))?;
    let (replace, sim_addr) = grsim_command_socket(&config)?;

    let sim_world = SimWorld::new(&config, config.sim.seed);
    let ball_radius = config.sim.ball_radius;
    let robots = robots_per_team(config.sim.division) as usize;
    let mut gc = GameController::new(
        &config.sim.referee,
        sim_world.field,
        robots,
        ball_radius,
        sim_world.body.radius,
    );
    // Vision gives no heights: a goal is a ball that stays in the goal, not one that flies
    // over it.
    gc.judge_goals_without_heights();
    let mut mirror = Mirror {
        world: sim_world,
        touching: BTreeSet::new(),
    };
    let r = &config.sim.referee;
    let limit = args.seconds
        + (r.half_time_seconds + 8.0 * (r.stop_seconds + r.prepare_seconds)) as f64
        + 120.0;
    let started = Instant::now();
    let period = Duration::from_secs_f64(1.0 / 60.0);
    let mut next_tick = Instant::now();
    let mut last_sent: Option<(Instant, u32)> = None;
    let (mut commands_sent, mut placements) = (0u64, 0u64);
    let mut logged = 0;
    let mut viewer = crate::view::Viewer::start(&config.view, "referee");
    let mut pending_placement: Option<PendingPlacement> = None;
    let mut ball_lost_since: Option<Instant> = None;
    let ball_params = config.ball_params();
    while !gc.is_over() && started.elapsed().as_secs_f64() < limit {
        anyhow::ensure!(
            vision.frames > 0 || started.elapsed() < NO_VISION_TIMEOUT,
            "no vision on {} for {} s: is the simulator running (grSim: its \
             grsim.sh start; ours: tikitaka sim --no-referee)?",
            vision.endpoint,
            NO_VISION_TIMEOUT.as_secs()
        );
        // Everything vision sent since the last tick.
        vision.pump(|_| {})?;
        let saw_vision = vision.frames > 0;
        let time = started.elapsed().as_secs_f64();
        // The clock runs only with a picture: without vision the game waits (HALT is sent).
        if saw_vision {
            let tracked = vision.world();
            let now = Instant::now();
            let ball = tracked.ball.map(|b| b.pos);
            if ball.is_some() {
                ball_lost_since = None;
            } else {
                ball_lost_since.get_or_insert(now);
            }
            let in_play = gc.ball_in_play();
            // A ball in play that vision has lost is not judged from its last picture for a
            // while (the clock stops with it).
            let judge = !in_play
                || ball_lost_since.is_none_or(|t| now.duration_since(t) >= BALL_LOST_GRACE);
            let mut actions = Vec::new();
            if judge {
                let events = mirror.update(&tracked, time, ball_radius);
                actions = gc.update(&mirror.world, &events);
                for e in &gc.events[logged..] {
                    tracing::info!("{}", describe(e, &mirror.world));
                }
                logged = gc.events.len();
            }
            let again = PendingPlacement::due(&mut pending_placement, ball, in_play, now);
            if let Some(target) = again {
                tracing::info!(
                    "ball not seen at ({:.2}, {:.2}) yet: replacement sent again",
                    target.x,
                    target.y
                );
                actions.push(RefAction::PlaceBall(target));
            }
            for action in actions {
                if args.no_replacement {
                    continue;
                }
                let bytes = replacement(&action, &mirror.world).encode_to_vec();
                if let Err(e) = replace.send_to(&bytes, sim_addr) {
                    tracing::warn!("replacement to {sim_addr} failed: {e}");
                } else {
                    placements += 1;
                }
                if let RefAction::PlaceBall(target) = action
                    && Some(target) != again
                {
                    pending_placement = Some(PendingPlacement::sent(target, now));
                }
            }
        }
        let mut msg = gc.message();
        if !saw_vision {
            msg.command = crate::proto::referee::Command::Halt as i32;
        }
        let changed = last_sent.is_none_or(|(_, c)| c != msg.command_counter);
        let due = last_sent.is_none_or(|(t, _)| t.elapsed() >= Duration::from_millis(100));
        if changed || due {
            to_wall_clock(&mut msg);
            if let Err(e) = out.send_to(&msg.encode_to_vec(), referee_ep.target()) {
                tracing::warn!("referee packet to {referee_ep} failed: {e}");
            }
            commands_sent += u64::from(changed);
            last_sent = Some((Instant::now(), msg.command_counter));
        }
        crate::view::Viewer::offer(&mut viewer, || {
            let tracked = vision.world();
            let mut f = crate::view::ViewFrame::from_vision_world(
                "referee",
                &tracked,
                TeamColor::Blue,
                &ball_params,
            );
            f.referee = Some(crate::view::frame::RefereeView::from_packet(&msg));
            f.stat("vision frames", vision.frames);
            f.stat("commands sent", commands_sent);
            f.stat("placements", placements);
            f
        });
        next_tick += period;
        let now = Instant::now();
        if next_tick > now {
            std::thread::sleep(next_tick - now);
        } else {
            next_tick = now;
        }
    }
    // The final state, once more.
    let mut last = gc.message();
    to_wall_clock(&mut last);
    let _ = out.send_to(&last.encode_to_vec(), referee_ep.target());
    let mut fouls: BTreeMap<&'static str, BTreeMap<&'static str, u32>> = BTreeMap::new();
    for c in [TeamColor::Blue, TeamColor::Yellow] {
        fouls.insert(
            name(c),
            FoulKind::ALL.iter().map(|k| (k.name(), 0)).collect(),
        );
    }
    let mut goals = Vec::new();
    for e in &gc.events {
        match e.kind {
            RefEventKind::Foul { team, kind, .. } => {
                *fouls
                    .entry(name(team))
                    .or_default()
                    .entry(kind.name())
                    .or_default() += 1;
            }
            RefEventKind::Goal { by } => goals.push((e.time, name(by))),
            _ => {}
        }
    }
    Ok(RefereeReport {
        score: [TeamColor::Blue, TeamColor::Yellow]
            .into_iter()
            .map(|c| (name(c), gc.score(c)))
            .collect(),
        fouls,
        goals,
        commands_sent,
        referee_events: gc.events.len(),
        placements,
        vision_frames: vision.frames,
        bad_datagrams: vision.counters.bad,
        wall_seconds: started.elapsed().as_secs_f64(),
        ended: gc.is_over(),
    })
}

/// `tikitaka referee`: runs the match and prints the result.
pub fn run(args: &RefereeArgs, config: &Config) -> anyhow::Result<()> {
    let r = referee(args, config)?;
    if args.json {
        println!("{}", serde_json::to_string(&r)?);
        return Ok(());
    }
    print(&r);
    Ok(())
}

/// The text summary of a refereed match.
pub fn print(r: &RefereeReport) {
    let (b, y) = (r.score["blue"], r.score["yellow"]);
    println!(
        "blue {b} : {y} yellow  ({}; {:.0} s, {} commands, {} placements, {} vision frames, {} bad datagrams)",
        if r.ended {
            "match over"
        } else {
            "stopped before the end"
        },
        r.wall_seconds,
        r.commands_sent,
        r.placements,
        r.vision_frames,
        r.bad_datagrams
    );
    for (t, by) in &r.goals {
        println!("  goal {t:>5.1} s by {by}");
    }
    for (team, kinds) in &r.fouls {
        let list: Vec<String> = kinds
            .iter()
            .filter(|(_, n)| **n > 0)
            .map(|(k, n)| format!("{k} {n}"))
            .collect();
        println!(
            "  fouls {team}: {}",
            if list.is_empty() {
                "none".into()
            } else {
                list.join(", ")
            }
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_replacement_is_sent_again_until_the_ball_is_seen_at_its_target() {
        let t0 = Instant::now();
        let target = Vec2::zeros();
        let behind_the_goal = Some(Vec2::new(8.7, 0.0));
        let mut p = Some(PendingPlacement::sent(target, t0));
        let at = |ms: u64| t0 + Duration::from_millis(ms);
        assert_eq!(
            PendingPlacement::due(&mut p, None, false, at(100)),
            None,
            "too soon"
        );
        assert_eq!(
            PendingPlacement::due(&mut p, None, false, at(600)),
            Some(target)
        );
        assert_eq!(
            PendingPlacement::due(&mut p, behind_the_goal, false, at(1200)),
            Some(target),
            "seen elsewhere during a stoppage: again"
        );
        assert_eq!(
            PendingPlacement::due(&mut p, behind_the_goal, true, at(1800)),
            None,
            "seen elsewhere in play: that is play"
        );
        assert!(p.is_some());
        assert_eq!(
            PendingPlacement::due(&mut p, Some(Vec2::new(0.1, 0.0)), false, at(2400)),
            None
        );
        assert!(p.is_none(), "seen at the target: done");
        let mut q = Some(PendingPlacement::sent(target, t0));
        let sends = (1..=30)
            .filter(|k| PendingPlacement::due(&mut q, None, false, at(600 * k)).is_some())
            .count();
        assert_eq!(sends as u32, PLACEMENT_TRIES - 1, "then it gives up");
        assert!(q.is_none());
    }

    #[test]
    fn a_robot_at_the_ball_touches_it_once_until_it_lets_go() {
        let config = Config::builtin().unwrap();
        let mut m = Mirror {
            world: SimWorld::new(&config, 1),
            touching: BTreeSet::new(),
        };
        let mut w = crate::world::World::empty(m.world.field);
        w.ball = Some(crate::world::Ball::at_rest(Vec2::new(1.0, 0.0)));
        w.ours
            .push(crate::world::Robot::at_rest(3, Vec2::new(0.9, 0.0), 0.0));
        w.theirs
            .push(crate::world::Robot::at_rest(3, Vec2::new(2.0, 0.0), 0.0));
        let r = config.sim.ball_radius;
        let e = m.update(&w, 0.0, r);
        assert_eq!(
            e,
            vec![WorldEvent::Touch {
                team: TeamColor::Blue,
                id: 3
            }]
        );
        assert!(m.update(&w, 0.1, r).is_empty(), "still the same touch");
        w.ours[0].pos = Vec2::new(0.5, 0.0);
        assert!(m.update(&w, 0.2, r).is_empty());
        w.ours[0].pos = Vec2::new(0.9, 0.0);
        assert_eq!(m.update(&w, 0.3, r).len(), 1, "a new touch");
        assert_eq!(m.world.robots.len(), 2);
    }

    #[test]
    fn the_ball_placement_becomes_a_grsim_ball_replacement() {
        let config = Config::builtin().unwrap();
        let w = SimWorld::new(&config, 1);
        let p = replacement(&RefAction::PlaceBall(Vec2::new(1.5, -2.0)), &w);
        let b = p.replacement.unwrap().ball.unwrap();
        assert_eq!(
            (b.x, b.y, b.vx),
            (Some(1.5f32 as f64), Some(-2.0), Some(0.0))
        );
    }
}
