//! The automatic game controller for self-play: stages and halves, kickoffs, ball out → STOP →
//! ball placement → free kick, goals, the fouls a simulator can see, and a no-progress timeout.
//!
//! It reads the simulator's ground truth (global frame) and its ball events, and produces the
//! league's `Referee` message. Every decision is appended to `events` with its time, so tests
//! and tools can assert on the whole sequence. Where it needs the world changed (the ball put
//! on a spot because a team cannot place it, the kickoff position) it returns a `RefAction`
//! for the runner to apply, so it never reaches into the physics itself.

use super::world::{SimRobot, SimWorld, WorldEvent};
use crate::config::{SimRefereeConfig, TeamColor};
use crate::geometry::{Field, Vec2};
use crate::proto::Referee;
use crate::proto::referee::{Command, Point, Stage, TeamInfo};

/// Rules' numbers.
const STOP_SPEED_LIMIT: f32 = 1.5;
const STOP_DISTANCE: f32 = 0.5;
const BALL_MOVED: f32 = 0.05;
const PLACEMENT_TOLERANCE: f32 = 0.15;
const MAX_GOAL_HEIGHT: f32 = 0.15;
/// Without ball heights ([`GameController::judge_goals_without_heights`]) a ball between the
/// posts is a goal once it has stayed this long (s) within the goal's depth...
const GOAL_CONFIRM: f64 = 0.4;
/// ...and not one if it is seen this far (m) behind the goal's back: it went over the goal
/// (in grSim a shot was seen 2.7 m behind the goal line a second after crossing it). Not
/// less: a tracked ball is predicted to now, and a 4 m/s shot that bounced off the back
/// wall was seen 0.16 m behind it for a frame (three goals in grSim disallowed so).
const GOAL_BEHIND_MARGIN: f32 = 0.4;
const LINE_MARGIN: f32 = 0.2;
/// Robots closer than two radii plus this (m) are in contact.
const PUSH_CONTACT: f32 = 0.01;
/// A robot in contact driving into another faster than this (m/s) pushes it.
const PUSH_SPEED: f32 = 0.2;
/// Referee time 0 in Unix microseconds (fixed, so recorded matches are byte-for-byte the same).
pub const EPOCH_US: u64 = 1_700_000_000_000_000;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FoulKind {
    DefenseArea,
    StopSpeed,
    BallDistance,
    DoubleTouch,
    KeeperHolding,
    /// Pushing an opponent into a defense area (the pushed robot is not at fault).
    Pushing,
}

impl FoulKind {
    pub const ALL: [FoulKind; 6] = [
        FoulKind::DefenseArea,
        FoulKind::StopSpeed,
        FoulKind::BallDistance,
        FoulKind::DoubleTouch,
        FoulKind::KeeperHolding,
        FoulKind::Pushing,
    ];

    pub fn name(self) -> &'static str {
        match self {
            FoulKind::DefenseArea => "defense_area",
            FoulKind::StopSpeed => "stop_speed",
            FoulKind::BallDistance => "ball_distance",
            FoulKind::DoubleTouch => "double_touch",
            FoulKind::KeeperHolding => "keeper_holding",
            FoulKind::Pushing => "pushing",
        }
    }
}

/// Which line the ball left the field over.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Line {
    Touch,
    Goal,
}

/// One decision of the game controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RefEventKind {
    Command(Command),
    Stage(Stage),
    Goal {
        by: TeamColor,
    },
    /// A ball between the posts that does not count: it flew above 0.15 m since the last
    /// touch, or (judged without heights) it was seen behind the goal, over it.
    GoalDisallowed {
        against: TeamColor,
    },
    BallOut {
        line: Line,
        last_touch: Option<TeamColor>,
    },
    Foul {
        team: TeamColor,
        robot: u32,
        kind: FoulKind,
    },
    /// `team` gets the next free kick and places the ball itself.
    PlacementStart {
        team: TeamColor,
        target: Vec2,
    },
    PlacementSuccess {
        team: TeamColor,
    },
    PlacementFailed {
        team: TeamColor,
    },
    /// The simulator put the ball on the spot.
    PlacedBySimulator {
        target: Vec2,
    },
    NoProgress,
    /// `team`'s kickoff or free kick did not move the ball within `free_kick_seconds`.
    FreeKickTimeout {
        team: TeamColor,
    },
    /// `team` took its kickoff or free kick (the ball moved) this long after the command.
    SetPieceTaken {
        team: TeamColor,
        seconds: f32,
    },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefEvent {
    pub time: f64,
    pub kind: RefEventKind,
}

/// What the game controller needs the world to do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RefAction {
    /// Put the ball at rest here (global frame).
    PlaceBall(Vec2),
    /// The teams change halves in the break: every robot goes to its mirror image (people carry
    /// the robots across during a real half-time break).
    SwapSides,
}

/// What happens once a STOP is over.
#[derive(Clone, Copy, Debug, PartialEq)]
enum AfterStop {
    Kickoff(TeamColor),
    /// A free kick for the team at the spot: placed by the team or by the simulator first.
    FreeKick(TeamColor, Vec2),
    /// The free kick itself (ball already on the spot).
    DirectFree(TeamColor),
    ForceStart,
    HalfTime,
    End,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Stop {
        until: f64,
        then: AfterStop,
    },
    PrepareKickoff {
        team: TeamColor,
        until: f64,
    },
    /// Kickoff or free kick taken by `team`: waits for the ball to move.
    SetPiece {
        team: TeamColor,
        ball_at: Vec2,
        since: f64,
    },
    Placement {
        team: TeamColor,
        target: Vec2,
        since: f64,
    },
    Running,
    Break {
        until: f64,
    },
    PostGame,
}

/// Per-team state and counters.
#[derive(Clone, Debug, Default)]
struct TeamState {
    score: u32,
    fouls: u32,
    can_place_ball: bool,
    keeper_hold_since: Option<f64>,
    in_defense: Vec<bool>,
    /// Robots already fouled for speed / distance in the current stoppage.
    stop_fouled: Vec<bool>,
}

pub struct GameController {
    cfg: SimRefereeConfig,
    field: Field,
    ball_radius: f32,
    robot_radius: f32,
    pub events: Vec<RefEvent>,
    phase: Phase,
    stage: Stage,
    stage_start: f64,
    command: Command,
    command_counter: u32,
    command_time: f64,
    next_command: Option<Command>,
    designated: Option<Vec2>,
    blue_positive: bool,
    teams: [TeamState; 2],
    last_touch: Option<(TeamColor, u32)>,
    /// The kicker of the last set piece, until another robot touches the ball.
    set_piece_kicker: Option<(TeamColor, u32)>,
    /// Whether the ball has got clear of that kicker since the kick (a touch after that is
    /// the double touch; before, the kick is still going on).
    ball_left_kicker: bool,
    ball_max_z: f32,
    /// Goals are judged by where the ball goes after the line, not by its height (see
    /// [`GameController::judge_goals_without_heights`]).
    goals_without_heights: bool,
    /// A ball that crossed between the posts at this time, against this defender, not yet
    /// a goal (only when judging without heights).
    goal_pending: Option<(f64, TeamColor)>,
    progress_at: Vec2,
    progress_time: f64,
    time: f64,
}

pub fn team_index(t: TeamColor) -> usize {
    match t {
        TeamColor::Blue => 0,
        TeamColor::Yellow => 1,
    }
}

fn kickoff_command(t: TeamColor) -> Command {
    match t {
        TeamColor::Blue => Command::PrepareKickoffBlue,
        TeamColor::Yellow => Command::PrepareKickoffYellow,
    }
}

fn direct_command(t: TeamColor) -> Command {
    match t {
        TeamColor::Blue => Command::DirectFreeBlue,
        TeamColor::Yellow => Command::DirectFreeYellow,
    }
}

fn placement_command(t: TeamColor) -> Command {
    match t {
        TeamColor::Blue => Command::BallPlacementBlue,
        TeamColor::Yellow => Command::BallPlacementYellow,
    }
}

impl GameController {
    /// A match about to start (first half, blue on −x and kicking off), with `n` robots a team.
    pub fn new(
        cfg: &SimRefereeConfig,
        field: Field,
        n: usize,
        ball_radius: f32,
        robot_radius: f32,
    ) -> Self {
        let team = TeamState {
            in_defense: vec![false; n],
            stop_fouled: vec![false; n],
            ..Default::default()
        };
        let mut gc = Self {
            cfg: cfg.clone(),
            field,
            ball_radius,
            robot_radius,
            events: Vec::new(),
            phase: Phase::PostGame,
            stage: Stage::NormalFirstHalfPre,
            stage_start: 0.0,
            command: Command::Halt,
            command_counter: 0,
            command_time: 0.0,
            next_command: None,
            designated: None,
            blue_positive: false,
            teams: [team.clone(), team],
            last_touch: None,
            set_piece_kicker: None,
            ball_left_kicker: false,
            ball_max_z: 0.0,
            goals_without_heights: false,
            goal_pending: None,
            progress_at: Vec2::zeros(),
            progress_time: 0.0,
            time: 0.0,
        };
        gc.set_stage(Stage::NormalFirstHalfPre);
        gc.stop(AfterStop::Kickoff(TeamColor::Blue));
        gc
    }

    /// Whether `team` places the ball itself (otherwise the simulator does it).
    pub fn set_can_place_ball(&mut self, team: TeamColor, can: bool) {
        self.teams[team_index(team)].can_place_ball = can;
    }

    pub fn command(&self) -> Command {
        self.command
    }

    pub fn stage(&self) -> Stage {
        self.stage
    }

    pub fn score(&self, team: TeamColor) -> u32 {
        self.teams[team_index(team)].score
    }

    pub fn fouls(&self, team: TeamColor) -> u32 {
        self.teams[team_index(team)].fouls
    }

    pub fn blue_on_positive_half(&self) -> bool {
        self.blue_positive
    }

    pub fn is_over(&self) -> bool {
        self.phase == Phase::PostGame
    }

    /// Whether the ball is in play (the game runs).
    pub fn ball_in_play(&self) -> bool {
        matches!(self.phase, Phase::Running | Phase::SetPiece { .. })
    }

    /// Whether `team` defends the +x half now.
    pub fn on_positive_half(&self, team: TeamColor) -> bool {
        (team == TeamColor::Blue) == self.blue_positive
    }

    fn log(&mut self, kind: RefEventKind) {
        self.events.push(RefEvent {
            time: self.time,
            kind,
        });
    }

    fn set_command(&mut self, c: Command) {
        self.command = c;
        self.command_counter += 1;
        self.command_time = self.time;
        self.log(RefEventKind::Command(c));
    }

    fn set_stage(&mut self, s: Stage) {
        self.stage = s;
        self.stage_start = self.time;
        self.log(RefEventKind::Stage(s));
    }

    /// For a picture without ball heights (SSL-Vision and grSim leave `z` unset): a ball that
    /// crosses the goal line between the posts is a goal only once it has stayed within the
    /// goal's depth for [`GOAL_CONFIRM`]; seen further behind, it went over the goal and is out.
    pub fn judge_goals_without_heights(&mut self) {
        self.goals_without_heights = true;
    }

    fn stop(&mut self, then: AfterStop) {
        self.goal_pending = None;
        self.phase = Phase::Stop {
            until: self.time + self.cfg.stop_seconds as f64,
            then,
        };
        self.next_command = match then {
            AfterStop::Kickoff(t) => Some(kickoff_command(t)),
            AfterStop::FreeKick(t, _) | AfterStop::DirectFree(t) => Some(direct_command(t)),
            AfterStop::ForceStart => Some(Command::ForceStart),
            _ => None,
        };
        self.designated = match then {
            AfterStop::FreeKick(_, p) => Some(p),
            _ => None,
        };
        if self.command != Command::Stop {
            // A new stoppage: each robot may be counted once again.
            for t in &mut self.teams {
                t.stop_fouled.iter_mut().for_each(|f| *f = false);
            }
            self.set_command(Command::Stop);
        }
    }

    fn start_running(&mut self, ball: Vec2) {
        self.phase = Phase::Running;
        self.progress_at = ball;
        self.progress_time = self.time;
    }

    /// One game-controller tick after the world has stepped; `events` are the world's ball
    /// events since the last tick. Returns what the world must do.
    pub fn update(&mut self, world: &SimWorld, events: &[WorldEvent]) -> Vec<RefAction> {
        self.time = world.time;
        let mut actions = Vec::new();
        let ball = world.ball.pos;
        let double_touch = self.track_touches(world, events);
        self.ball_max_z = self.ball_max_z.max(world.ball.z);
        if let Some((team, id)) = double_touch {
            self.stopping_foul(team, id, FoulKind::DoubleTouch, ball);
        }
        match self.phase {
            Phase::Stop { until, then } => {
                self.stop_fouls(world, None);
                if self.time >= until {
                    self.after_stop(then, ball, &mut actions);
                }
            }
            Phase::PrepareKickoff { team, until } => {
                if self.time >= until {
                    match self.stage {
                        Stage::NormalFirstHalfPre => self.set_stage(Stage::NormalFirstHalf),
                        Stage::NormalSecondHalfPre => self.set_stage(Stage::NormalSecondHalf),
                        _ => {}
                    }
                    self.set_command(Command::NormalStart);
                    self.set_piece_kicker = None;
                    self.phase = Phase::SetPiece {
                        team,
                        ball_at: ball,
                        since: self.time,
                    };
                }
            }
            Phase::Placement {
                team,
                target,
                since,
            } => {
                let placed =
                    (ball - target).norm() <= PLACEMENT_TOLERANCE && world.ball.vel.norm() < 0.1;
                if placed {
                    self.log(RefEventKind::PlacementSuccess { team });
                    self.stop(AfterStop::DirectFree(team));
                } else if self.time - since >= self.cfg.placement_seconds as f64 {
                    self.log(RefEventKind::PlacementFailed { team });
                    self.log(RefEventKind::PlacedBySimulator { target });
                    actions.push(RefAction::PlaceBall(target));
                    self.stop(AfterStop::DirectFree(team));
                }
            }
            Phase::SetPiece {
                team,
                ball_at,
                since,
            } => {
                self.stop_fouls(world, Some(team));
                if (ball - ball_at).norm() > BALL_MOVED {
                    self.log(RefEventKind::SetPieceTaken {
                        team,
                        seconds: (self.time - since) as f32,
                    });
                    self.set_piece_kicker = self.last_touch.filter(|(t, _)| *t == team);
                    self.ball_left_kicker = false;
                    self.start_running(ball);
                } else if self.time - since >= self.cfg.free_kick_seconds as f64 {
                    self.log(RefEventKind::FreeKickTimeout { team });
                    self.stop(AfterStop::ForceStart);
                }
                self.in_play_checks(world, &mut actions);
            }
            Phase::Running => {
                if (ball - self.progress_at).norm() > BALL_MOVED {
                    self.progress_at = ball;
                    self.progress_time = self.time;
                } else if self.time - self.progress_time >= self.cfg.no_progress_seconds as f64 {
                    self.log(RefEventKind::NoProgress);
                    let spot = self.free_kick_spot(ball);
                    if (spot - ball).norm() > 0.01 {
                        self.log(RefEventKind::PlacedBySimulator { target: spot });
                        actions.push(RefAction::PlaceBall(spot));
                    }
                    self.stop(AfterStop::ForceStart);
                }
                self.in_play_checks(world, &mut actions);
            }
            Phase::Break { until } => {
                if self.time >= until {
                    self.set_stage(Stage::NormalSecondHalfPre);
                    self.blue_positive = !self.blue_positive;
                    actions.push(RefAction::SwapSides);
                    actions.push(RefAction::PlaceBall(Vec2::zeros()));
                    self.stop(AfterStop::Kickoff(TeamColor::Yellow));
                }
            }
            Phase::PostGame => {}
        }
        self.check_stage_time();
        actions
    }

    fn after_stop(&mut self, then: AfterStop, ball: Vec2, actions: &mut Vec<RefAction>) {
        match then {
            AfterStop::Kickoff(team) => {
                self.set_command(kickoff_command(team));
                self.next_command = Some(Command::NormalStart);
                self.phase = Phase::PrepareKickoff {
                    team,
                    until: self.time + self.cfg.prepare_seconds as f64,
                };
            }
            AfterStop::FreeKick(team, target) => {
                if self.teams[team_index(team)].can_place_ball {
                    self.log(RefEventKind::PlacementStart { team, target });
                    self.set_command(placement_command(team));
                    self.next_command = Some(direct_command(team));
                    self.phase = Phase::Placement {
                        team,
                        target,
                        since: self.time,
                    };
                } else {
                    self.log(RefEventKind::PlacedBySimulator { target });
                    actions.push(RefAction::PlaceBall(target));
                    self.stop(AfterStop::DirectFree(team));
                }
            }
            AfterStop::DirectFree(team) => {
                self.set_command(direct_command(team));
                self.next_command = None;
                self.designated = None;
                self.set_piece_kicker = None;
                self.phase = Phase::SetPiece {
                    team,
                    ball_at: ball,
                    since: self.time,
                };
            }
            AfterStop::ForceStart => {
                self.set_command(Command::ForceStart);
                self.next_command = None;
                self.set_piece_kicker = None;
                self.start_running(ball);
            }
            AfterStop::HalfTime => {
                self.set_stage(Stage::NormalHalfTime);
                self.set_command(Command::Halt);
                self.phase = Phase::Break {
                    until: self.time + self.cfg.half_time_seconds as f64,
                };
            }
            AfterStop::End => {
                self.set_stage(Stage::PostGame);
                self.set_command(Command::Halt);
                self.phase = Phase::PostGame;
            }
        }
    }

    fn check_stage_time(&mut self) {
        let elapsed = self.time - self.stage_start;
        let playing = matches!(self.stage, Stage::NormalFirstHalf | Stage::NormalSecondHalf);
        let ending = matches!(
            self.phase,
            Phase::Stop {
                then: AfterStop::HalfTime | AfterStop::End,
                ..
            }
        );
        if playing && !ending && elapsed >= self.cfg.half_seconds as f64 {
            let then = if self.stage == Stage::NormalFirstHalf {
                AfterStop::HalfTime
            } else {
                AfterStop::End
            };
            self.stop(then);
        }
    }

    /// Follows who touched the ball last; returns the set-piece kicker when it commits a
    /// double touch.
    fn track_touches(
        &mut self,
        world: &SimWorld,
        events: &[WorldEvent],
    ) -> Option<(TeamColor, u32)> {
        let mut foul = None;
        for e in events {
            if let WorldEvent::Kick {
                team,
                id,
                mode,
                speed,
                dir,
            } = *e
            {
                tracing::trace!(
                    "kick t={:.2} {team:?} {id} {mode:?} {speed:.2} m/s dir ({:.2},{:.2}) from ({:.2},{:.2})",
                    self.time,
                    dir.x,
                    dir.y,
                    world.ball.pos.x,
                    world.ball.pos.y
                );
            }
            let WorldEvent::Touch { team, id } = *e else {
                continue;
            };
            self.ball_max_z = 0.0;
            if self.last_touch != Some((team, id)) {
                tracing::trace!(
                    "touch t={:.2} {team:?} {id} ball ({:.2},{:.2}) vel ({:.2},{:.2})",
                    self.time,
                    world.ball.pos.x,
                    world.ball.pos.y,
                    world.ball.vel.x,
                    world.ball.vel.y
                );
            }
            self.last_touch = Some((team, id));
            if let Some(kicker) = self.set_piece_kicker {
                if kicker != (team, id) {
                    self.set_piece_kicker = None;
                } else if self.ball_left_kicker && matches!(self.phase, Phase::Running) {
                    self.set_piece_kicker = None;
                    foul = Some(kicker);
                }
            }
        }
        if let Some((team, id)) = self.set_piece_kicker {
            if let Some(i) = world.robot_index(team, id) {
                let gap = (world.ball.pos - world.robots[i].pos).norm();
                if gap > self.robot_radius + self.ball_radius + 0.05 {
                    self.ball_left_kicker = true;
                }
            }
        }
        foul
    }

    /// Ball out, goals and in-play fouls.
    fn in_play_checks(&mut self, world: &SimWorld, actions: &mut Vec<RefAction>) {
        let ball = world.ball.pos;
        let f = self.field;
        let br = self.ball_radius;
        let touched_by = self.last_touch.map(|(t, _)| t);
        let over_goal_line = ball.x.abs() > f.half_length + br;
        let over_touch_line = ball.y.abs() > f.half_width + br;
        let between_posts = over_goal_line && ball.y.abs() < f.goal_width / 2.0;
        if over_goal_line || over_touch_line {
            tracing::debug!(
                "out t={:.2} ball ({:.2},{:.2}) last touch {:?}{}",
                self.time,
                ball.x,
                ball.y,
                self.last_touch,
                if between_posts {
                    " (between the posts: a goal if it stayed low)"
                } else {
                    ""
                }
            );
        }
        let mut over_the_goal = false;
        if let Some((since, defender)) = self.goal_pending {
            if ball.x.abs() > f.half_length + f.goal_depth + GOAL_BEHIND_MARGIN {
                self.goal_pending = None;
                over_the_goal = true;
            } else if self.time - since >= GOAL_CONFIRM {
                // In the goal (or bounced back out of it off the back wall).
                self.goal(defender, actions);
                return;
            } else {
                return;
            }
        }
        if over_goal_line {
            let positive = ball.x > 0.0;
            let defender = if self.on_positive_half(TeamColor::Blue) == positive {
                TeamColor::Blue
            } else {
                TeamColor::Yellow
            };
            if between_posts {
                if self.ball_max_z <= MAX_GOAL_HEIGHT && !over_the_goal {
                    if self.goals_without_heights {
                        self.goal_pending = Some((self.time, defender));
                    } else {
                        self.goal(defender, actions);
                    }
                    return;
                }
                self.log(RefEventKind::GoalDisallowed { against: defender });
            }
            self.log(RefEventKind::BallOut {
                line: Line::Goal,
                last_touch: touched_by,
            });
            let team = touched_by.map(|t| t.other()).unwrap_or(defender);
            let sx = if positive { 1.0 } else { -1.0 };
            let sy = if ball.y >= 0.0 { 1.0 } else { -1.0 };
            let spot = Vec2::new(
                sx * (f.half_length - LINE_MARGIN),
                sy * (f.half_width - LINE_MARGIN),
            );
            self.stop(AfterStop::FreeKick(team, spot));
            return;
        }
        if over_touch_line {
            self.log(RefEventKind::BallOut {
                line: Line::Touch,
                last_touch: touched_by,
            });
            let team = touched_by.map(|t| t.other()).unwrap_or(TeamColor::Blue);
            let spot = self.free_kick_spot(ball);
            self.stop(AfterStop::FreeKick(team, spot));
            return;
        }
        if self.ball_in_play() && !matches!(self.phase, Phase::Stop { .. }) {
            self.defense_area_fouls(world);
            self.keeper_holding(world);
        }
    }

    /// A goal against `defender`: kickoff for it from the centre.
    fn goal(&mut self, defender: TeamColor, actions: &mut Vec<RefAction>) {
        let by = defender.other();
        self.teams[team_index(by)].score += 1;
        self.log(RefEventKind::Goal { by });
        actions.push(RefAction::PlaceBall(Vec2::zeros()));
        self.stop(AfterStop::Kickoff(defender));
    }

    /// A free-kick spot for a ball at `p`: inside the field by 0.2 m and out of both defense
    /// areas (to their edge, on the field side).
    fn free_kick_spot(&self, p: Vec2) -> Vec2 {
        let f = self.field;
        let mut s = Vec2::new(
            p.x.clamp(-(f.half_length - LINE_MARGIN), f.half_length - LINE_MARGIN),
            p.y.clamp(-(f.half_width - LINE_MARGIN), f.half_width - LINE_MARGIN),
        );
        let edge = f.half_length - f.defense_depth - LINE_MARGIN - 0.1;
        if s.x.abs() > edge && s.y.abs() < f.defense_width / 2.0 + LINE_MARGIN + 0.1 {
            s.x = edge.copysign(s.x);
        }
        s
    }

    fn foul(&mut self, team: TeamColor, robot: u32, kind: FoulKind) {
        tracing::debug!("foul t={:.2} {team:?} {robot} {}", self.time, kind.name());
        self.teams[team_index(team)].fouls += 1;
        self.log(RefEventKind::Foul { team, robot, kind });
    }

    /// A foul that stops the game: free kick for the other team where the ball is.
    fn stopping_foul(&mut self, team: TeamColor, robot: u32, kind: FoulKind, ball: Vec2) {
        self.foul(team, robot, kind);
        let spot = self.free_kick_spot(ball);
        self.stop(AfterStop::FreeKick(team.other(), spot));
    }

    fn defense_area_fouls(&mut self, world: &SimWorld) {
        let f = self.field;
        for team in [TeamColor::Blue, TeamColor::Yellow] {
            let flip = if self.on_positive_half(team) {
                -1.0
            } else {
                1.0
            };
            let ti = team_index(team);
            for r in world.robots.iter().filter(|r| r.team == team && r.present) {
                let p = r.pos * flip;
                let keeper = r.id == 0;
                let inside = (!keeper && f.in_our_defense_area(p, 0.0))
                    || f.in_their_defense_area(p, self.robot_radius);
                let idx = r.id as usize;
                if idx >= self.teams[ti].in_defense.len() {
                    continue;
                }
                let was = self.teams[ti].in_defense[idx];
                self.teams[ti].in_defense[idx] = inside;
                if inside && !was {
                    let ball = world.ball.pos;
                    tracing::debug!(
                        "in a defense area t={:.2} {team:?} {} at ({:.2},{:.2})",
                        self.time,
                        r.id,
                        r.pos.x,
                        r.pos.y
                    );
                    match self.pusher_of(world, r) {
                        Some((t, id)) => self.stopping_foul(t, id, FoulKind::Pushing, ball),
                        None => self.stopping_foul(team, r.id, FoulKind::DefenseArea, ball),
                    }
                    return;
                }
            }
        }
    }

    /// The opponent pushing `victim` now, if any: in contact with it and driving into it
    /// faster than the victim drives back (the rules' pushing; a robot pushed into a defense
    /// area is not at fault, its pusher is).
    fn pusher_of(&self, world: &SimWorld, victim: &SimRobot) -> Option<(TeamColor, u32)> {
        let contact = 2.0 * self.robot_radius + PUSH_CONTACT;
        world
            .robots
            .iter()
            .filter(|a| a.present && a.team != victim.team)
            .filter_map(|a| {
                let d = victim.pos - a.pos;
                let dist = d.norm();
                if dist > contact || dist < 1e-6 {
                    return None;
                }
                let n = d / dist;
                let drive = a.vel.dot(&n);
                (drive > PUSH_SPEED && drive > -victim.vel.dot(&n)).then_some((drive, a))
            })
            .max_by(|x, y| x.0.total_cmp(&y.0))
            .map(|(_, a)| (a.team, a.id))
    }

    fn keeper_holding(&mut self, world: &SimWorld) {
        let f = self.field;
        let ball = world.ball.pos;
        for team in [TeamColor::Blue, TeamColor::Yellow] {
            let flip = if self.on_positive_half(team) {
                -1.0
            } else {
                1.0
            };
            let ti = team_index(team);
            let holding = world.robot_index(team, 0).is_some_and(|i| {
                let k = &world.robots[i];
                f.in_our_defense_area(ball * flip, 0.0)
                    && (k.pos - ball).norm() < self.robot_radius + self.ball_radius + 0.03
            });
            match (holding, self.teams[ti].keeper_hold_since) {
                (false, _) => self.teams[ti].keeper_hold_since = None,
                (true, None) => self.teams[ti].keeper_hold_since = Some(self.time),
                (true, Some(since)) => {
                    if self.time - since >= self.cfg.keeper_hold_seconds as f64 {
                        self.teams[ti].keeper_hold_since = None;
                        self.stopping_foul(team, 0, FoulKind::KeeperHolding, ball);
                        return;
                    }
                }
            }
        }
    }

    /// STOP speed and distance (counted once per robot and stoppage, after a grace time). With
    /// `kicker` set (a set piece before the ball moved) only the other team must keep away.
    fn stop_fouls(&mut self, world: &SimWorld, kicker: Option<TeamColor>) {
        if self.time - self.command_time < self.cfg.grace_seconds as f64 {
            return;
        }
        let in_stop = kicker.is_none();
        let ball = world.ball.pos;
        let mut found = Vec::new();
        for r in world.robots.iter().filter(|r| r.present) {
            if kicker == Some(r.team) {
                continue;
            }
            let ti = team_index(r.team);
            let idx = r.id as usize;
            if idx >= self.teams[ti].stop_fouled.len() || self.teams[ti].stop_fouled[idx] {
                continue;
            }
            let kind = if in_stop && r.vel.norm() > STOP_SPEED_LIMIT {
                Some(FoulKind::StopSpeed)
            } else if (r.pos - ball).norm() < STOP_DISTANCE - self.robot_radius {
                Some(FoulKind::BallDistance)
            } else {
                None
            };
            if let Some(kind) = kind {
                self.teams[ti].stop_fouled[idx] = true;
                found.push((r.team, r.id, kind));
            }
        }
        for (team, id, kind) in found {
            self.foul(team, id, kind);
        }
    }

    /// The league message for the current state.
    pub fn message(&self) -> Referee {
        let us = |t: f64| EPOCH_US + (t * 1e6).round() as u64;
        let info = |team: TeamColor| {
            let s = &self.teams[team_index(team)];
            TeamInfo {
                name: format!(
                    "tikitaka-{}",
                    if team == TeamColor::Blue {
                        "blue"
                    } else {
                        "yellow"
                    }
                ),
                score: s.score,
                red_cards: 0,
                yellow_card_times: Vec::new(),
                yellow_cards: 0,
                timeouts: 4,
                timeout_time: 300_000_000,
                goalkeeper: 0,
                foul_counter: Some(s.fouls),
                ball_placement_failures: Some(0),
                can_place_ball: Some(s.can_place_ball),
                max_allowed_bots: Some(s.in_defense.len() as u32),
                ..Default::default()
            }
        };
        let stage_left = match self.stage {
            Stage::NormalFirstHalf | Stage::NormalSecondHalf => {
                Some(((self.cfg.half_seconds as f64 - (self.time - self.stage_start)) * 1e6) as i64)
            }
            _ => None,
        };
        let action_left = match self.phase {
            Phase::Placement { since, .. } => {
                Some(((self.cfg.placement_seconds as f64 - (self.time - since)) * 1e6) as i64)
            }
            Phase::SetPiece { since, .. } => {
                Some(((self.cfg.free_kick_seconds as f64 - (self.time - since)) * 1e6) as i64)
            }
            _ => None,
        };
        Referee {
            packet_timestamp: us(self.time),
            stage: self.stage as i32,
            stage_time_left: stage_left,
            command: self.command as i32,
            command_counter: self.command_counter,
            command_timestamp: us(self.command_time),
            yellow: info(TeamColor::Yellow),
            blue: info(TeamColor::Blue),
            designated_position: self.designated.map(|p| Point {
                x: p.x * 1000.0,
                y: p.y * 1000.0,
            }),
            blue_team_on_positive_half: Some(self.blue_positive),
            next_command: self.next_command.map(|c| c as i32),
            current_action_time_remaining: action_left,
            source_identifier: Some("tikitaka-sim".into()),
            ..Default::default()
        }
    }
}
