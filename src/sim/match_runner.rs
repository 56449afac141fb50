//! Whole matches in-process: the simulator, the game controller and two team AIs, as fast as
//! the CPU allows (or in real time), with statistics and an optional SSL log recording.
//!
//! Each tick (1 / `tick_hz`): the referee message and each team's view (its normalized frame)
//! go to the team AIs, their commands go to the robots, the physics steps `step_hz / tick_hz`
//! times, then the game controller judges the new state and the statistics are updated.

use super::referee::{EPOCH_US, FoulKind, GameController, RefAction, RefEventKind, team_index};
use super::team::{TeamAi, apply_commands, team_view};
use super::vision::{Timed, VisionSim};
use super::world::{SimWorld, WorldEvent, robots_per_team};
use crate::ai::skills::BALL_RADIUS;
use crate::config::{Config, TeamColor};
use crate::geometry::Vec2;
use crate::io::logfile::{LogError, LogWriter, MessageType};
use crate::io::radio::KickLatch;
use crate::proto::Referee;
use crate::proto::referee::Command;
use crate::world::World;
use prost::Message;
use std::collections::BTreeMap;
use std::io::Write;

/// What a team's AI sees: the simulator's ground truth (fast default), or what a tracker
/// makes of the simulated vision packets.
pub trait Perception {
    /// `packets` are this tick's vision packets (global frame, mm), `truth` the ground truth in
    /// the team's frame (for perceptions that only add noise or delay).
    fn perceive(&mut self, packets: &[Timed], truth: &World, referee: &Referee) -> World;
}

/// Passes the ground truth through.
pub struct GroundTruth;

impl Perception for GroundTruth {
    fn perceive(&mut self, _packets: &[Timed], truth: &World, _referee: &Referee) -> World {
        truth.clone()
    }
}

/// One team in a match.
pub struct Player {
    pub color: TeamColor,
    pub ai: Box<dyn TeamAi>,
    pub perception: Box<dyn Perception>,
}

impl Player {
    pub fn new(color: TeamColor, ai: Box<dyn TeamAi>) -> Self {
        Self {
            color,
            ai,
            perception: Box::new(GroundTruth),
        }
    }
}

/// Per-team figures of a match.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct PassCount {
    pub attempted: u32,
    pub completed: u32,
}

#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct TeamFigures {
    pub goals: u32,
    pub shots: u32,
    /// Shots whose straight path crosses the goal line between the posts.
    pub shots_on_target: u32,
    /// Shots the opponent's keeper (id 0) touched first.
    pub shots_saved: u32,
    /// Shots an opponent's field robot touched first.
    pub shots_blocked: u32,
    pub passes: PassCount,
    pub fouls: u32,
    pub fouls_by_kind: BTreeMap<&'static str, u32>,
    /// Seconds of ball-in-play time this team touched the ball last.
    pub possession_seconds: f64,
    /// Balls this team lost to an opponent's touch, by where (thirds of the field from this
    /// team's own goal: own, middle, theirs).
    pub balls_lost: [u32; 3],
    /// Seconds of ball-in-play time the ball was in this team's own half.
    pub ball_in_own_half_seconds: f64,
    /// Balls this team touched last before they left the field (goals not counted).
    pub balls_out: u32,
    /// Kickoffs and free kicks this team took (the ball moved), and how long each took from
    /// the referee's command: the sum and the longest (s).
    pub set_pieces: u32,
    pub set_piece_seconds: f64,
    pub set_piece_seconds_max: f64,
    /// Kickoffs and free kicks not taken within the referee's limit (then FORCE_START).
    pub set_pieces_timed_out: u32,
}

impl TeamFigures {
    /// Mean time (s) from a set piece's command to the ball moving; 0 without set pieces.
    pub fn set_piece_seconds_mean(&self) -> f64 {
        if self.set_pieces == 0 {
            0.0
        } else {
            self.set_piece_seconds / self.set_pieces as f64
        }
    }
}

/// One touch of the ball, for the goal records.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TouchRecord {
    pub time: f64,
    pub team: TeamColor,
    pub robot: u32,
    /// The ball where it was touched (global frame, m).
    pub ball: [f32; 2],
}

/// A goal and the touches before it, so a summary can say how it came about.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct GoalRecord {
    pub time: f64,
    /// The team that scored.
    pub by: TeamColor,
    /// The last touches before the goal, oldest first (at most [`TOUCHES_PER_GOAL`]).
    pub touches: Vec<TouchRecord>,
}

/// Touches kept per goal record.
pub const TOUCHES_PER_GOAL: usize = 4;

/// Shot and pass bookkeeping from the world's kick and touch events.
#[derive(Default)]
struct Stats {
    teams: [TeamFigures; 2],
    /// The latest touches, newest last (a new robot's touch only: a dribble is one touch).
    touches: std::collections::VecDeque<TouchRecord>,
    goals: Vec<GoalRecord>,
    /// A pass on its way: who kicked it.
    pass_in_flight: Option<(TeamColor, u32)>,
    /// A shot on its way: who shot it (cleared by the next touch).
    shot_in_flight: Option<TeamColor>,
    last_touch: Option<(TeamColor, u32)>,
}

impl Stats {
    fn on_events(&mut self, events: &[WorldEvent], world: &SimWorld, gc: &GameController) {
        for e in events {
            match *e {
                WorldEvent::Kick { team, id, dir, .. } => {
                    self.pass_in_flight = None;
                    self.shot_in_flight = None;
                    let ti = team_index(team);
                    let half_goal = world.field.goal_width / 2.0;
                    let crossing = goal_line_crossing(world, gc, team, world.ball.pos, dir);
                    if let Some(y) = crossing.filter(|y| *y <= half_goal + SHOT_MARGIN) {
                        self.teams[ti].shots += 1;
                        if y <= half_goal - BALL_RADIUS {
                            self.teams[ti].shots_on_target += 1;
                        }
                        self.shot_in_flight = Some(team);
                    } else {
                        tracing::debug!(
                            "kicked by {team:?} {id} t={:.2} at ({:.2},{:.2}) {:?}",
                            world.time,
                            world.ball.pos.x,
                            world.ball.pos.y,
                            e
                        );
                        self.teams[ti].passes.attempted += 1;
                        self.pass_in_flight = Some((team, id));
                    }
                }
                WorldEvent::Touch { team, id } => {
                    if let Some(shooter) = self.shot_in_flight.take()
                        && shooter != team
                    {
                        let t = &mut self.teams[team_index(shooter)];
                        if id == 0 {
                            t.shots_saved += 1;
                        } else {
                            t.shots_blocked += 1;
                        }
                    }
                    if let Some((kt, kid)) = self.pass_in_flight {
                        if (kt, kid) != (team, id) {
                            tracing::debug!(
                                "pass by {kt:?} {kid} t={:.2} ended at {team:?} {id} at ({:.2},{:.2})",
                                world.time,
                                world.ball.pos.x,
                                world.ball.pos.y
                            );
                            if kt == team {
                                self.teams[team_index(team)].passes.completed += 1;
                            }
                            self.pass_in_flight = None;
                        }
                    }
                    if let Some((prev, _)) = self.last_touch
                        && prev != team
                    {
                        // `prev` lost the ball here; thirds from its own goal.
                        let f = world.field;
                        let x =
                            world.ball.pos.x * if gc.on_positive_half(prev) { -1.0 } else { 1.0 };
                        let third =
                            (((x + f.half_length) / (2.0 * f.half_length) * 3.0) as usize).min(2);
                        self.teams[team_index(prev)].balls_lost[third] += 1;
                    }
                    if self.last_touch != Some((team, id)) {
                        if self.touches.len() == TOUCHES_PER_GOAL {
                            self.touches.pop_front();
                        }
                        self.touches.push_back(TouchRecord {
                            time: world.time,
                            team,
                            robot: id,
                            ball: [world.ball.pos.x, world.ball.pos.y],
                        });
                    }
                    self.last_touch = Some((team, id));
                }
            }
        }
    }
}

/// A kick aimed this far (m) wide of a post still counts as a shot.
const SHOT_MARGIN: f32 = 0.1;

/// How far from the centre (|y|, m) a kick from `from` along `dir` crosses the goal line of the
/// goal `team` attacks; `None` for a kick away from it or from outside the attacking half (a
/// clearance from our own half towards their goal is not a shot).
fn goal_line_crossing(
    world: &SimWorld,
    gc: &GameController,
    team: TeamColor,
    from: Vec2,
    dir: Vec2,
) -> Option<f32> {
    let f = world.field;
    let goal_x = if gc.on_positive_half(team) {
        -f.half_length
    } else {
        f.half_length
    };
    if dir.x * (goal_x - from.x) <= 0.0 || (goal_x - from.x).abs() > f.half_length {
        return None;
    }
    let t = (goal_x - from.x) / dir.x;
    Some((from.y + dir.y * t).abs())
}

/// Where the match goes as an SSL log.
pub struct Recorder<W: Write> {
    writer: LogWriter<W>,
    /// Seconds between two records of the AI's layers (`view.record_hz`), and the last one.
    layers_every: f64,
    layers_last: Option<f64>,
}

/// Members of the feasible set a recorded frame of AI layers keeps at most (a log stays small).
const RECORDED_FEASIBLE: usize = 256;

impl<W: Write> Recorder<W> {
    pub fn new(writer: LogWriter<W>) -> Self {
        Self {
            writer,
            layers_every: 0.1,
            layers_last: None,
        }
    }

    /// AI layers at most `hz` times a simulated second.
    pub fn with_layers_rate(mut self, hz: f32) -> Self {
        self.layers_every = 1.0 / hz.max(0.01) as f64;
        self
    }

    fn layers_due(&self, time: f64) -> bool {
        self.layers_last
            .is_none_or(|t| time - t >= self.layers_every - 1e-9)
    }

    /// Our AI's layers beside vision and referee (`view::AI_LAYERS_MESSAGE_TYPE`).
    fn layers(&mut self, time: f64, layers: &crate::view::frame::AiView) -> Result<(), LogError> {
        self.layers_last = Some(time);
        let json = serde_json::to_vec(layers).map_err(|e| LogError::Io {
            offset: 0,
            source: std::io::Error::other(e),
        })?;
        self.writer.write(
            Self::ns(time),
            MessageType::Other(crate::view::AI_LAYERS_MESSAGE_TYPE),
            &json,
        )
    }

    fn ns(time: f64) -> i64 {
        (EPOCH_US as i64) * 1000 + (time * 1e9).round() as i64
    }

    fn vision(&mut self, packets: &[Timed]) -> Result<(), LogError> {
        for p in packets {
            self.writer.write(
                Self::ns(p.time),
                MessageType::Vision,
                &p.packet.encode_to_vec(),
            )?;
        }
        Ok(())
    }

    fn referee(&mut self, time: f64, msg: &Referee) -> Result<(), LogError> {
        self.writer
            .write(Self::ns(time), MessageType::Referee, &msg.encode_to_vec())
    }

    pub fn finish(self) -> Result<W, LogError> {
        self.writer.finish()
    }
}

/// The outcome of a match.
#[derive(Clone, Debug, serde::Serialize)]
pub struct MatchReport {
    pub blue: TeamFigures,
    pub yellow: TeamFigures,
    pub blue_ai: String,
    pub yellow_ai: String,
    pub sim_seconds: f64,
    pub wall_seconds: f64,
    pub speedup: f64,
    pub referee_events: usize,
    /// Every goal with the touches before it.
    pub goals: Vec<GoalRecord>,
}

/// Simulated seconds after which a match of `seconds` playing time is cut off: two halves, the
/// break, and room for the stoppage that ends each half.
pub fn match_limit(config: &Config, seconds: f64) -> f64 {
    let r = &config.sim.referee;
    seconds + (r.half_time_seconds + 4.0 * (r.stop_seconds + r.prepare_seconds)) as f64 + 60.0
}

pub struct MatchRunner<W: Write> {
    pub world: SimWorld,
    pub gc: GameController,
    /// The simulator's kick and touch events of the last tick (for tools that follow a match).
    pub tick_events: Vec<WorldEvent>,
    players: [Player; 2],
    stats: Stats,
    vision: Option<VisionSim>,
    recorder: Option<Recorder<W>>,
    steps_per_tick: u32,
    tick_dt: f64,
    /// Both teams' kicks are wanted ball speeds; the simulated kickers get them divided by
    /// this (`kick.efficiency`), as a radio does.
    kick_efficiency: f32,
    /// Per team (blue, yellow): what a radio does to kick requests before they reach the
    /// robots (sent once, then held off), so that a team meets the same kicker as in grSim.
    kick_latches: [KickLatch; 2],
    /// The web viewer of a match played in real time (`match --realtime`).
    viewer: Option<crate::view::Viewer>,
    max_feasible: usize,
}

impl<W: Write> MatchRunner<W> {
    /// A match between `blue` and `yellow`; the game controller's halves are `config`'s.
    pub fn new(config: &Config, seed: u64, blue: Box<dyn TeamAi>, yellow: Box<dyn TeamAi>) -> Self {
        let world = SimWorld::new(config, seed);
        let n = robots_per_team(config.sim.division) as usize;
        let mut gc = GameController::new(
            &config.sim.referee,
            world.field,
            n,
            config.sim.ball_radius,
            world.body.radius,
        );
        gc.set_can_place_ball(TeamColor::Blue, blue.can_place_ball());
        gc.set_can_place_ball(TeamColor::Yellow, yellow.can_place_ball());
        Self {
            kick_efficiency: config.kick.efficiency,
            kick_latches: [
                KickLatch::new(config.radio.kick_rearm),
                KickLatch::new(config.radio.kick_rearm),
            ],
            steps_per_tick: config.sim.step_hz / config.sim.tick_hz,
            tick_dt: 1.0 / config.sim.tick_hz as f64,
            world,
            gc,
            tick_events: Vec::new(),
            players: [
                Player::new(TeamColor::Blue, blue),
                Player::new(TeamColor::Yellow, yellow),
            ],
            stats: Stats::default(),
            vision: None,
            recorder: None,
            viewer: None,
            max_feasible: config.view.max_feasible,
        }
    }

    /// Shows the match in the web viewer (the simulator's truth, the referee, and the layers
    /// of the first team whose AI has some).
    pub fn with_viewer(mut self, viewer: Option<crate::view::Viewer>) -> Self {
        self.viewer = viewer;
        self
    }

    /// Generates vision packets every tick (for recording or a vision-fed perception).
    pub fn with_vision(mut self, config: &Config, seed: u64) -> Self {
        self.vision = Some(VisionSim::new(
            &config.sim.vision,
            &self.world.field,
            &self.world.ball_params,
            seed,
        ));
        self
    }

    /// Records vision and referee messages (turns vision on).
    pub fn with_recorder(mut self, config: &Config, seed: u64, recorder: Recorder<W>) -> Self {
        if self.vision.is_none() {
            self = self.with_vision(config, seed);
        }
        self.recorder = Some(recorder);
        self
    }

    /// Replaces what `color` sees (e.g. a tracker fed with the vision packets; turns vision on
    /// with `with_vision`).
    pub fn set_perception(&mut self, color: TeamColor, perception: Box<dyn Perception>) {
        self.players[team_index(color)].perception = perception;
    }

    /// One tick: teams decide, physics steps, the referee judges.
    pub fn tick(&mut self) -> Result<(), LogError> {
        let referee = self.gc.message();
        let packets = match self.vision.as_mut() {
            Some(v) => v.capture(&self.world),
            None => Vec::new(),
        };
        if let Some(r) = self.recorder.as_mut() {
            r.vision(&packets)?;
            r.referee(self.world.time, &referee)?;
        }
        for p in &mut self.players {
            let positive = self.gc.on_positive_half(p.color);
            let truth = team_view(&self.world, p.color, positive);
            let view = p.perception.perceive(&packets, &truth, &referee);
            let mut commands =
                p.ai.tick(&view, &referee)
                    .with_kicker_speeds(self.kick_efficiency);
            let latch = &mut self.kick_latches[team_index(p.color)];
            for c in &mut commands.robots {
                c.kick = latch.filter(c.id, c.kick, self.world.time);
            }
            apply_commands(&mut self.world, p.color, positive, &commands);
        }
        self.show(&referee)?;
        let mut events = Vec::new();
        for _ in 0..self.steps_per_tick {
            self.world.step();
            events.extend(self.world.take_events());
        }
        self.stats.on_events(&events, &self.world, &self.gc);
        let known = self.gc.events.len();
        let actions = self.gc.update(&self.world, &events);
        if !self.gc.ball_in_play() {
            // A stoppage ends a shot's flight: the next touch is a restart, not a save.
            self.stats.shot_in_flight = None;
        }
        for e in &self.gc.events[known..] {
            match e.kind {
                RefEventKind::Goal { by } => self.stats.goals.push(GoalRecord {
                    time: e.time,
                    by,
                    touches: self.stats.touches.iter().copied().collect(),
                }),
                RefEventKind::SetPieceTaken { team, seconds } => {
                    tracing::debug!(
                        "set piece taken t={:.2} by {team:?} after {seconds:.2} s at ({:.2},{:.2})",
                        e.time,
                        self.world.ball.pos.x,
                        self.world.ball.pos.y
                    );
                    let t = &mut self.stats.teams[team_index(team)];
                    t.set_pieces += 1;
                    t.set_piece_seconds += seconds as f64;
                    t.set_piece_seconds_max = t.set_piece_seconds_max.max(seconds as f64);
                }
                RefEventKind::FreeKickTimeout { team } => {
                    self.stats.teams[team_index(team)].set_pieces_timed_out += 1;
                }
                RefEventKind::BallOut { line, last_touch } => tracing::debug!(
                    "ball out t={:.2} over the {line:?} line at ({:.2},{:.2}), last touch {:?}",
                    e.time,
                    self.world.ball.pos.x,
                    self.world.ball.pos.y,
                    self.stats
                        .last_touch
                        .filter(|(t, _)| Some(*t) == last_touch)
                ),
                _ => {}
            }
        }
        for action in actions {
            match action {
                RefAction::PlaceBall(p) => self.world.teleport_ball(p, Vec2::zeros()),
                RefAction::SwapSides => {
                    let robots: Vec<_> = self
                        .world
                        .robots
                        .iter()
                        .filter(|r| r.present)
                        .map(|r| (r.team, r.id, -r.pos, r.orientation + std::f32::consts::PI))
                        .collect();
                    for (team, id, pos, orientation) in robots {
                        self.world.teleport_robot(team, id, pos, orientation);
                    }
                }
            }
        }
        self.tick_events = events;
        if self.gc.ball_in_play() {
            if let Some((team, _)) = self.stats.last_touch {
                self.stats.teams[team_index(team)].possession_seconds += self.tick_dt;
            }
            let x = self.world.ball.pos.x;
            for color in [TeamColor::Blue, TeamColor::Yellow] {
                if (x > 0.0) == self.gc.on_positive_half(color) {
                    self.stats.teams[team_index(color)].ball_in_own_half_seconds += self.tick_dt;
                }
            }
        }
        if self.gc.command() == Command::Stop {
            self.stats.pass_in_flight = None;
        }
        Ok(())
    }

    /// The AI's layers into the recording and the viewer, when either wants them.
    fn show(&mut self, referee: &Referee) -> Result<(), LogError> {
        let record = self
            .recorder
            .as_ref()
            .is_some_and(|r| r.layers_due(self.world.time));
        let view = self.viewer.as_ref().is_some_and(|v| v.due());
        if !record && !view {
            return Ok(());
        }
        let shown = self.players.iter().find_map(|p| {
            let frame = crate::world::Frame::new(p.color, self.gc.on_positive_half(p.color));
            p.ai.view_layers(&frame, self.max_feasible)
                .map(|layers| (p.color, layers))
        });
        if record && let (Some(r), Some((_, layers))) = (self.recorder.as_mut(), shown.as_ref()) {
            let mut layers = layers.clone();
            layers.feasible.truncate(RECORDED_FEASIBLE);
            r.layers(self.world.time, &layers)?;
        }
        if view && let Some(v) = self.viewer.as_mut() {
            let color = shown.as_ref().map_or(TeamColor::Blue, |s| s.0);
            let truth = team_view(&self.world, color, false);
            let mut f = crate::view::ViewFrame::from_vision_world(
                "match",
                &truth,
                color,
                &self.world.ball_params,
            );
            f.our_goal_x = if self.gc.on_positive_half(color) {
                1.0
            } else {
                -1.0
            };
            f.referee = Some(crate::view::frame::RefereeView::from_packet(referee));
            f.ai = shown.map(|s| s.1);
            f.stat("blue", self.players[0].ai.name());
            f.stat("yellow", self.players[1].ai.name());
            v.publish(f);
        }
        Ok(())
    }

    /// Plays until the game controller ends the match (or `max_seconds` of simulated time),
    /// sleeping between ticks when `realtime`.
    pub fn run(&mut self, max_seconds: f64, realtime: bool) -> Result<MatchReport, LogError> {
        let start = std::time::Instant::now();
        while !self.gc.is_over() && self.world.time < max_seconds {
            self.tick()?;
            if realtime {
                let ahead = self.world.time - start.elapsed().as_secs_f64();
                if ahead > 0.0 {
                    std::thread::sleep(std::time::Duration::from_secs_f64(ahead));
                }
            }
        }
        // A last referee message with the final state.
        let last = self.gc.message();
        if let Some(r) = self.recorder.as_mut() {
            r.referee(self.world.time, &last)?;
        }
        let wall = start.elapsed().as_secs_f64();
        Ok(self.report(wall))
    }

    pub fn take_recorder(&mut self) -> Option<Recorder<W>> {
        self.recorder.take()
    }

    fn report(&self, wall: f64) -> MatchReport {
        let mut teams = self.stats.teams.clone();
        for (i, color) in [TeamColor::Blue, TeamColor::Yellow].into_iter().enumerate() {
            teams[i].goals = self.gc.score(color);
            teams[i].fouls = self.gc.fouls(color);
            for k in FoulKind::ALL {
                teams[i].fouls_by_kind.insert(k.name(), 0);
            }
        }
        for e in &self.gc.events {
            if let RefEventKind::BallOut {
                last_touch: Some(team),
                ..
            } = e.kind
            {
                teams[team_index(team)].balls_out += 1;
            }
            if let RefEventKind::Foul { team, kind, .. } = e.kind {
                *teams[team_index(team)]
                    .fouls_by_kind
                    .entry(kind.name())
                    .or_default() += 1;
            }
        }
        let [blue, yellow] = teams;
        MatchReport {
            blue,
            yellow,
            blue_ai: self.players[0].ai.name().to_string(),
            yellow_ai: self.players[1].ai.name().to_string(),
            sim_seconds: self.world.time,
            wall_seconds: wall,
            speedup: if wall > 0.0 {
                self.world.time / wall
            } else {
                f64::INFINITY
            },
            referee_events: self.gc.events.len(),
            goals: self.stats.goals.clone(),
        }
    }
}
