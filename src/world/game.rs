//! What the rules allow us to do now: the referee's messages plus the ball's movement, turned
//! into one plain `Game` value for the AI.
//!
//! The referee says *commands* (`PREPARE_KICKOFF_BLUE`, `NORMAL_START`, …); what a team needs is
//! the *state* they put the game in, seen from our side: `NORMAL_START` means "our kickoff may be
//! taken" after `PREPARE_KICKOFF_<us>`, and the game is running once the ball has moved 0.05 m
//! (or the set piece's time ran out) although the referee sends nothing new. `GameTracker` is
//! that state machine; `Game` is its output, with the rule facts as predicates.

use crate::config::{Config, GameConfig, TeamColor, TeamConfig};
use crate::geometry::Vec2;
use crate::proto::Referee;
use crate::proto::referee::{Command, Stage, TeamInfo};
use crate::world::frame::Frame;

/// Whose set piece, seen from us.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Owner {
    Ours,
    Theirs,
}

/// The game state as the AI needs it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "state", content = "team")]
pub enum GameState {
    /// No robot may move.
    Halt,
    /// Robots slow (1.5 m/s) and 0.5 m from the ball.
    Stop,
    /// Kickoff announced, not yet started: go to the positions.
    KickoffPrepare(Owner),
    /// `NORMAL_START` after a kickoff prepare; the kicker may kick.
    Kickoff(Owner),
    PenaltyPrepare(Owner),
    /// `NORMAL_START` after a penalty prepare.
    Penalty(Owner),
    /// Direct (or the deprecated indirect) free kick, until the ball moved.
    FreeKick(Owner),
    /// Ball placement to `Game::designated_position`.
    BallPlacement(Owner),
    Timeout(Owner),
    /// Normal play: `FORCE_START`, or a set piece whose ball moved or whose time ran out.
    Running,
}

/// One team's referee record, as the AI needs it.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct TeamState {
    pub name: String,
    pub score: u32,
    pub goalkeeper: u32,
    pub red_cards: u32,
    pub yellow_cards: u32,
    /// Time left on each active yellow card (s).
    pub yellow_card_times: Vec<f64>,
    /// Robots allowed on the field now (cards lower it); `max_robots` from config when the
    /// referee does not say.
    pub max_allowed_bots: u32,
    pub timeouts_left: u32,
    /// Timeout time left (s).
    pub timeout_time: f64,
    pub can_place_ball: bool,
}

impl TeamState {
    fn from_info(info: &TeamInfo, max_robots: u32) -> Self {
        Self {
            name: info.name.clone(),
            score: info.score,
            goalkeeper: info.goalkeeper,
            red_cards: info.red_cards,
            yellow_cards: info.yellow_cards,
            yellow_card_times: info
                .yellow_card_times
                .iter()
                .map(|&us| us as f64 * 1e-6)
                .collect(),
            max_allowed_bots: info.max_allowed_bots.unwrap_or(max_robots),
            timeouts_left: info.timeouts,
            timeout_time: info.timeout_time as f64 * 1e-6,
            can_place_ball: info.can_place_ball.unwrap_or(true),
        }
    }
}

/// Everything the AI needs to know about the referee, in our normalized frame.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Game {
    pub state: GameState,
    pub stage: Stage,
    /// The referee's last command and what it will send next, as sent (colours, not sides).
    pub command: Command,
    pub next_command: Option<Command>,
    /// `next_command` seen from us (e.g. `FreeKick(Ours)` while placing for our free kick).
    pub next_state: Option<GameState>,
    pub command_counter: u32,
    pub ours: TeamState,
    pub theirs: TeamState,
    /// Our goalkeeper's id (same as `ours.goalkeeper`).
    pub our_keeper: u32,
    /// Ball placement target, normalized frame (m).
    pub designated_position: Option<Vec2>,
    /// Robots we may have on the field (same as `ours.max_allowed_bots`).
    pub max_allowed_bots: u32,
    /// Time left in the stage (s), when the referee says.
    pub stage_time_left: Option<f64>,
    /// Time left for the current action (free kick, placement) (s), when the referee says.
    pub action_time_remaining: Option<f64>,
    /// Our colour and whether the field is turned: hand it to the tracker and the radio.
    pub frame: Frame,
    /// The referee packet's time (s since the epoch), 0 before the first one.
    pub time: f64,
    stop_max_speed: f32,
    stop_ball_distance: f32,
}

impl Game {
    /// What the team plays by while the referee is silent: the last state where it is safe to
    /// hold (HALT, STOP, placement, timeout, the prepare states), and STOP in place of any state
    /// with the ball in play, since nobody would tell us that the game was stopped.
    pub fn held_safe(&self) -> Game {
        let mut g = self.clone();
        if matches!(
            g.state,
            GameState::Running
                | GameState::Kickoff(_)
                | GameState::FreeKick(_)
                | GameState::Penalty(_)
        ) {
            g.state = GameState::Stop;
            g.next_state = None;
        }
        g
    }

    /// Before any referee packet: halted, sides from config.
    pub fn new(config: &Config) -> Self {
        let max = config.field.max_robots;
        let blank = TeamState {
            max_allowed_bots: max,
            can_place_ball: true,
            ..Default::default()
        };
        Self {
            state: GameState::Halt,
            stage: Stage::NormalFirstHalfPre,
            command: Command::Halt,
            next_command: None,
            next_state: None,
            command_counter: 0,
            ours: blank.clone(),
            theirs: blank,
            our_keeper: 0,
            designated_position: None,
            max_allowed_bots: max,
            stage_time_left: None,
            action_time_remaining: None,
            frame: Frame::resolve(&config.team, None),
            time: 0.0,
            stop_max_speed: config.game.stop_max_speed,
            stop_ball_distance: config.game.stop_ball_distance,
        }
    }

    /// Normal play without a referee (free play in a simulator, tests).
    pub fn free_play(config: &Config) -> Self {
        Self {
            state: GameState::Running,
            command: Command::ForceStart,
            ..Self::new(config)
        }
    }

    /// Whether any robot may move at all.
    pub fn may_move(&self) -> bool {
        self.state != GameState::Halt
    }

    /// Top speed the rules allow our robots now (m/s); `None` = no limit from the rules.
    pub fn max_speed(&self) -> Option<f32> {
        match self.state {
            GameState::Halt => Some(0.0),
            GameState::Stop | GameState::BallPlacement(Owner::Theirs) => Some(self.stop_max_speed),
            _ => None,
        }
    }

    /// Whether we may touch the ball now (kick, dribble, place).
    pub fn may_touch_ball(&self) -> bool {
        matches!(
            self.state,
            GameState::Running
                | GameState::Kickoff(Owner::Ours)
                | GameState::Penalty(Owner::Ours)
                | GameState::FreeKick(Owner::Ours)
                | GameState::BallPlacement(Owner::Ours)
        )
    }

    /// Distance our robots (except the one taking our set piece) must keep from the ball (m);
    /// 0 when there is none.
    pub fn ball_distance(&self) -> f32 {
        match self.state {
            GameState::Stop
            | GameState::FreeKick(Owner::Theirs)
            | GameState::Kickoff(Owner::Theirs)
            | GameState::KickoffPrepare(_)
            | GameState::BallPlacement(Owner::Theirs) => self.stop_ball_distance,
            GameState::FreeKick(Owner::Ours) | GameState::Kickoff(Owner::Ours) => 0.0,
            _ => 0.0,
        }
    }

    /// Whether every robot of ours must keep to its own half and, except our kicker at our
    /// kickoff, out of the centre circle.
    pub fn must_stay_in_own_half(&self) -> bool {
        matches!(
            self.state,
            GameState::KickoffPrepare(_) | GameState::Kickoff(_)
        )
    }

    /// During a penalty: all robots but the kicker and the defending keeper stay this far (m)
    /// behind the line through the penalty mark.
    pub fn penalty_line_distance(&self) -> Option<f32> {
        match self.state {
            GameState::PenaltyPrepare(_) | GameState::Penalty(_) => Some(1.0),
            _ => None,
        }
    }

    /// During the opponent's ball placement: whether `robot` is closer than 0.5 m to the
    /// segment from `ball` to the target (all normalized frame), which the rules forbid.
    pub fn violates_placement_corridor(&self, robot: Vec2, ball: Vec2) -> bool {
        let (GameState::BallPlacement(Owner::Theirs), Some(target)) =
            (self.state, self.designated_position)
        else {
            return false;
        };
        segment_distance(robot, ball, target) < self.stop_ball_distance
    }

    /// A set piece of ours is being prepared or taken.
    pub fn is_our_set_piece(&self) -> bool {
        matches!(
            self.state,
            GameState::KickoffPrepare(Owner::Ours)
                | GameState::Kickoff(Owner::Ours)
                | GameState::PenaltyPrepare(Owner::Ours)
                | GameState::Penalty(Owner::Ours)
                | GameState::FreeKick(Owner::Ours)
        )
    }

    /// A set piece of theirs is being prepared or taken.
    pub fn is_their_set_piece(&self) -> bool {
        matches!(
            self.state,
            GameState::KickoffPrepare(Owner::Theirs)
                | GameState::Kickoff(Owner::Theirs)
                | GameState::PenaltyPrepare(Owner::Theirs)
                | GameState::Penalty(Owner::Theirs)
                | GameState::FreeKick(Owner::Theirs)
        )
    }

    pub fn is_running(&self) -> bool {
        self.state == GameState::Running
    }
}

fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 < 1e-12 {
        return (p - a).norm();
    }
    let t = ((p - a).dot(&ab) / len2).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

/// Where the set piece in progress started, to tell when the ball is in play.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SetPiece {
    /// Ball position when the set piece began (or first seen after), any frame, m.
    ball_start: Option<Vec2>,
    /// Referee time of the command (s).
    started: f64,
    time_limit: f64,
}

/// The state machine from referee packets (and the ball) to `Game`.
#[derive(Clone, Debug)]
pub struct GameTracker {
    team: TeamConfig,
    rules: GameConfig,
    max_robots: u32,
    game: Game,
    last_counter: Option<u32>,
    set_piece: Option<SetPiece>,
    /// Last referee packet time (s), to drop replayed or reordered packets.
    last_packet_time: Option<f64>,
    /// A lower command counter than the last one, and the referee time it first came: ignored
    /// until it has held for `game.counter_regress_confirm`.
    counter_regress: Option<(u32, f64)>,
}

impl GameTracker {
    pub fn new(config: &Config) -> Self {
        Self {
            team: config.team.clone(),
            rules: config.game.clone(),
            max_robots: config.field.max_robots,
            game: Game::new(config),
            last_counter: None,
            set_piece: None,
            last_packet_time: None,
            counter_regress: None,
        }
    }

    /// Why the last referee packets were ignored, when a command counter went backwards and the
    /// referee has not yet kept to the lower one long enough to be believed.
    pub fn counter_warning(&self) -> Option<String> {
        let (new, _) = self.counter_regress?;
        let old = self.last_counter?;
        Some(format!(
            "referee command counter went back from {old} to {new}: keeping {:?}",
            self.game.state
        ))
    }

    /// The current state.
    pub fn game(&self) -> &Game {
        &self.game
    }

    /// The frame (our colour, flip) the tracker and radio should use now.
    pub fn frame(&self) -> Frame {
        self.game.frame
    }

    fn owner(&self, color: TeamColor) -> Owner {
        if color == self.team.color {
            Owner::Ours
        } else {
            Owner::Theirs
        }
    }

    /// The state a command puts the game in, `prev` being the state before it.
    fn state_for(&self, command: Command, prev: GameState) -> GameState {
        use TeamColor::{Blue, Yellow};
        #[allow(deprecated)]
        match command {
            Command::Halt => GameState::Halt,
            Command::Stop | Command::GoalYellow | Command::GoalBlue => GameState::Stop,
            Command::ForceStart => GameState::Running,
            Command::NormalStart => match prev {
                GameState::KickoffPrepare(o) => GameState::Kickoff(o),
                GameState::PenaltyPrepare(o) => GameState::Penalty(o),
                _ => GameState::Running,
            },
            Command::PrepareKickoffYellow => GameState::KickoffPrepare(self.owner(Yellow)),
            Command::PrepareKickoffBlue => GameState::KickoffPrepare(self.owner(Blue)),
            Command::PreparePenaltyYellow => GameState::PenaltyPrepare(self.owner(Yellow)),
            Command::PreparePenaltyBlue => GameState::PenaltyPrepare(self.owner(Blue)),
            Command::DirectFreeYellow | Command::IndirectFreeYellow => {
                GameState::FreeKick(self.owner(Yellow))
            }
            Command::DirectFreeBlue | Command::IndirectFreeBlue => {
                GameState::FreeKick(self.owner(Blue))
            }
            Command::TimeoutYellow => GameState::Timeout(self.owner(Yellow)),
            Command::TimeoutBlue => GameState::Timeout(self.owner(Blue)),
            Command::BallPlacementYellow => GameState::BallPlacement(self.owner(Yellow)),
            Command::BallPlacementBlue => GameState::BallPlacement(self.owner(Blue)),
        }
    }

    /// Takes one referee packet. Older packets than the last one (reordered, replayed) are
    /// ignored; a changed `command_counter` is a new command even when the command is the same.
    pub fn push_referee(&mut self, r: &Referee) {
        let time = r.packet_timestamp as f64 * 1e-6;
        if let Some(last) = self.last_packet_time {
            if time < last {
                return;
            }
        }
        self.last_packet_time = Some(time);
        // A counter that goes backwards is a replayed or foreign packet, or a game controller
        // that restarted. Keep the state we know until the lower counter has held for a while.
        match self.last_counter {
            Some(last) if r.command_counter < last => {
                let since = match self.counter_regress {
                    Some((c, since)) if c == r.command_counter => since,
                    _ => time,
                };
                self.counter_regress = Some((r.command_counter, since));
                if time - since < self.rules.counter_regress_confirm {
                    return;
                }
                tracing::warn!(
                    "referee command counter restarted at {} (was {last}): following it",
                    r.command_counter
                );
                self.last_counter = None;
                self.counter_regress = None;
            }
            _ => self.counter_regress = None,
        }
        let command = Command::try_from(r.command).unwrap_or(Command::Halt);
        let stage = Stage::try_from(r.stage).unwrap_or(self.game.stage);
        let frame = Frame::resolve(&self.team, r.blue_team_on_positive_half);
        let (ours, theirs) = match self.team.color {
            TeamColor::Blue => (&r.blue, &r.yellow),
            TeamColor::Yellow => (&r.yellow, &r.blue),
        };
        let g = &mut self.game;
        g.time = time;
        g.stage = stage;
        g.frame = frame;
        g.ours = TeamState::from_info(ours, self.max_robots);
        g.theirs = TeamState::from_info(theirs, self.max_robots);
        g.our_keeper = g.ours.goalkeeper;
        g.max_allowed_bots = g.ours.max_allowed_bots;
        g.designated_position = r.designated_position.map(|p| frame.mm_in(p.x, p.y));
        g.stage_time_left = r.stage_time_left.map(|us| us as f64 * 1e-6);
        g.action_time_remaining = r.current_action_time_remaining.map(|us| us as f64 * 1e-6);
        g.next_command = r.next_command.and_then(|c| Command::try_from(c).ok());
        g.command_counter = r.command_counter;

        if self.last_counter != Some(r.command_counter) {
            self.last_counter = Some(r.command_counter);
            let prev = self.game.state;
            let state = self.state_for(command, prev);
            self.game.command = command;
            self.game.state = state;
            // The set piece's clock starts at the command's own timestamp when that is on the
            // packets' clock; a referee whose command timestamp is not (years off, or in the
            // future) would otherwise end every set piece at once or never.
            let command_time = r.command_timestamp as f64 * 1e-6;
            let command_time = if command_time <= time + 1.0 && time - command_time <= 600.0 {
                command_time.min(time)
            } else {
                time
            };
            self.set_piece = match state {
                GameState::Kickoff(_) | GameState::Penalty(_) => Some(SetPiece {
                    ball_start: None,
                    started: command_time,
                    time_limit: self.rules.kickoff_time,
                }),
                GameState::FreeKick(_) => Some(SetPiece {
                    ball_start: None,
                    started: command_time,
                    time_limit: self.rules.free_kick_time,
                }),
                _ => None,
            };
        }
        let state = self.game.state;
        self.game.next_state = self.game.next_command.map(|c| self.state_for(c, state));
        // The set piece's time ran out: the game runs (the referee will judge the delay).
        if let Some(sp) = self.set_piece {
            let out_of_time = match self.game.action_time_remaining {
                Some(left) if matches!(state, GameState::FreeKick(_)) => left <= 0.0,
                _ => time - sp.started >= sp.time_limit,
            };
            if out_of_time {
                self.enter_running();
            }
        }
    }

    /// Takes the ball's position (any frame, the same every call) so set pieces end when the
    /// ball has moved `game.ball_moved_distance`. `None`: ball not seen.
    pub fn push_ball(&mut self, ball: Option<Vec2>) {
        let (Some(sp), Some(ball)) = (self.set_piece.as_mut(), ball) else {
            return;
        };
        match sp.ball_start {
            None => sp.ball_start = Some(ball),
            Some(start) => {
                if (ball - start).norm() >= self.rules.ball_moved_distance {
                    self.enter_running();
                }
            }
        }
    }

    fn enter_running(&mut self) {
        self.set_piece = None;
        self.game.state = GameState::Running;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::SideChoice;
    use crate::proto::referee::Point;

    struct Script {
        counter: u32,
        time_us: u64,
        command: Command,
        command_time_us: u64,
        stage: Stage,
        blue_positive: Option<bool>,
        designated: Option<Point>,
        action_left_us: Option<i64>,
        next: Option<Command>,
    }

    impl Script {
        fn new() -> Self {
            Self {
                counter: 0,
                time_us: 1_000_000,
                command: Command::Halt,
                command_time_us: 1_000_000,
                stage: Stage::NormalFirstHalfPre,
                blue_positive: Some(false),
                designated: None,
                action_left_us: None,
                next: None,
            }
        }
        fn packet(&self) -> Referee {
            let team = |name: &str, keeper: u32| TeamInfo {
                name: name.into(),
                score: if name == "B" { 2 } else { 1 },
                goalkeeper: keeper,
                max_allowed_bots: Some(if name == "B" { 10 } else { 11 }),
                ..Default::default()
            };
            Referee {
                packet_timestamp: self.time_us,
                stage: self.stage as i32,
                command: self.command as i32,
                command_counter: self.counter,
                command_timestamp: self.command_time_us,
                yellow: team("Y", 5),
                blue: team("B", 3),
                designated_position: self.designated,
                blue_team_on_positive_half: self.blue_positive,
                current_action_time_remaining: self.action_left_us,
                next_command: self.next.map(|c| c as i32),
                ..Default::default()
            }
        }
        /// Sends a new command at `dt` seconds after the last packet.
        fn command(&mut self, g: &mut GameTracker, command: Command, dt: f64) -> GameState {
            self.time_us += (dt * 1e6) as u64;
            self.command = command;
            self.counter += 1;
            self.command_time_us = self.time_us;
            g.push_referee(&self.packet());
            g.game().state
        }
        /// Repeats the last packet `dt` later (the referee sends at ~10 Hz).
        fn tick(&mut self, g: &mut GameTracker, dt: f64) -> GameState {
            self.time_us += (dt * 1e6) as u64;
            g.push_referee(&self.packet());
            g.game().state
        }
    }

    fn blue() -> Config {
        let mut c = Config::default();
        c.team = TeamConfig {
            color: TeamColor::Blue,
            side: SideChoice::Referee,
            ..Default::default()
        };
        c
    }

    #[test]
    fn counter_that_goes_backwards_keeps_the_state_until_it_holds() {
        let mut g = GameTracker::new(&blue());
        let mut s = Script::new();
        s.counter = 40;
        assert_eq!(s.command(&mut g, Command::Stop, 0.1), GameState::Stop);
        // A stray packet with an older counter and another command: ignored, and said so.
        s.counter = 3;
        s.command = Command::ForceStart;
        assert_eq!(s.tick(&mut g, 0.1), GameState::Stop);
        let warning = g
            .counter_warning()
            .expect("a warning while the counter is lower");
        assert!(warning.contains("41") && warning.contains('3'), "{warning}");
        assert_eq!(
            s.tick(&mut g, 0.5),
            GameState::Stop,
            "0.6 s: not yet believed"
        );
        // The game controller really restarted: after 1 s of the lower counter it is followed.
        assert_eq!(s.tick(&mut g, 0.6), GameState::Running);
        assert_eq!(g.counter_warning(), None);
        // And a normal increase afterwards is a new command again.
        assert_eq!(s.command(&mut g, Command::Halt, 0.1), GameState::Halt);
    }

    #[test]
    fn held_safe_stops_ball_in_play_states_and_keeps_the_others() {
        let mut g = GameTracker::new(&blue());
        let mut s = Script::new();
        assert_eq!(
            s.command(&mut g, Command::ForceStart, 0.1),
            GameState::Running
        );
        assert_eq!(g.game().held_safe().state, GameState::Stop);
        s.command(&mut g, Command::DirectFreeBlue, 0.1);
        assert_eq!(g.game().held_safe().state, GameState::Stop);
        s.command(&mut g, Command::Halt, 0.1);
        assert_eq!(g.game().held_safe().state, GameState::Halt);
        s.command(&mut g, Command::BallPlacementBlue, 0.1);
        assert_eq!(
            g.game().held_safe().state,
            GameState::BallPlacement(Owner::Ours)
        );
    }

    #[test]
    fn kickoff_prepare_start_then_ball_moves() {
        let mut g = GameTracker::new(&blue());
        let mut s = Script::new();
        assert_eq!(g.game().state, GameState::Halt);
        assert!(!g.game().may_move());
        assert_eq!(s.command(&mut g, Command::Stop, 0.1), GameState::Stop);
        assert_eq!(g.game().max_speed(), Some(1.5));
        assert_eq!(g.game().ball_distance(), 0.5);
        let st = s.command(&mut g, Command::PrepareKickoffBlue, 0.1);
        assert_eq!(st, GameState::KickoffPrepare(Owner::Ours));
        assert!(!g.game().may_touch_ball() && g.game().must_stay_in_own_half());
        // Repeated packets with the same counter change nothing.
        assert_eq!(s.tick(&mut g, 0.1), GameState::KickoffPrepare(Owner::Ours));
        assert_eq!(
            s.command(&mut g, Command::NormalStart, 0.1),
            GameState::Kickoff(Owner::Ours)
        );
        assert!(g.game().may_touch_ball());
        g.push_ball(Some(Vec2::new(0.0, 0.0)));
        g.push_ball(Some(Vec2::new(0.03, 0.0)));
        assert_eq!(
            g.game().state,
            GameState::Kickoff(Owner::Ours),
            "0.03 m is not in play"
        );
        g.push_ball(Some(Vec2::new(0.051, 0.0)));
        assert_eq!(g.game().state, GameState::Running);
        assert_eq!(
            s.tick(&mut g, 0.1),
            GameState::Running,
            "stays running until a new command"
        );
        assert_eq!(g.game().our_keeper, 3);
        assert_eq!(g.game().ours.score, 2);
        assert_eq!(g.game().theirs.score, 1);
        assert_eq!(g.game().max_allowed_bots, 10);
    }

    #[test]
    fn their_kickoff_and_free_kick_timeouts() {
        let mut g = GameTracker::new(&blue());
        let mut s = Script::new();
        s.command(&mut g, Command::PrepareKickoffYellow, 0.1);
        assert_eq!(g.game().state, GameState::KickoffPrepare(Owner::Theirs));
        assert_eq!(
            s.command(&mut g, Command::NormalStart, 0.1),
            GameState::Kickoff(Owner::Theirs)
        );
        assert!(!g.game().may_touch_ball());
        assert_eq!(g.game().ball_distance(), 0.5);
        assert_eq!(s.tick(&mut g, 9.9), GameState::Kickoff(Owner::Theirs));
        assert_eq!(
            s.tick(&mut g, 0.2),
            GameState::Running,
            "kickoff time ran out"
        );
        // Free kick: the referee's action time, when given, decides.
        s.command(&mut g, Command::Stop, 1.0);
        s.action_left_us = Some(5_000_000);
        assert_eq!(
            s.command(&mut g, Command::DirectFreeYellow, 0.1),
            GameState::FreeKick(Owner::Theirs)
        );
        s.action_left_us = Some(0);
        assert_eq!(s.tick(&mut g, 0.1), GameState::Running);
    }

    #[test]
    fn command_timestamp_on_another_clock_does_not_end_their_kickoff() {
        // A referee whose command timestamps count from another epoch (years before its packet
        // timestamps): their kickoff must still last its 10 s, not end at once.
        let mut g = GameTracker::new(&blue());
        let mut s = Script::new();
        s.time_us = 1_766_000_000_000_000;
        s.command(&mut g, Command::PrepareKickoffYellow, 0.1);
        s.time_us += 100_000;
        s.command = Command::NormalStart;
        s.counter += 1;
        s.command_time_us = 1_700_000_000_000_000;
        g.push_referee(&s.packet());
        assert_eq!(g.game().state, GameState::Kickoff(Owner::Theirs));
        assert_eq!(s.tick(&mut g, 5.0), GameState::Kickoff(Owner::Theirs));
        assert_eq!(s.tick(&mut g, 5.1), GameState::Running);
    }

    #[test]
    fn free_kick_ball_moved_then_running() {
        let mut g = GameTracker::new(&blue());
        let mut s = Script::new();
        s.command(&mut g, Command::Stop, 0.1);
        assert_eq!(
            s.command(&mut g, Command::DirectFreeBlue, 0.1),
            GameState::FreeKick(Owner::Ours)
        );
        assert!(g.game().may_touch_ball() && g.game().is_our_set_piece());
        g.push_ball(None);
        g.push_ball(Some(Vec2::new(1.0, 1.0)));
        g.push_ball(Some(Vec2::new(1.02, 1.02)));
        assert_eq!(g.game().state, GameState::FreeKick(Owner::Ours));
        g.push_ball(Some(Vec2::new(1.2, 1.0)));
        assert_eq!(g.game().state, GameState::Running);
        // FORCE_START runs at once; a stale NORMAL_START (no prepare before it) runs too.
        s.command(&mut g, Command::Stop, 0.1);
        assert_eq!(
            s.command(&mut g, Command::ForceStart, 0.1),
            GameState::Running
        );
        s.command(&mut g, Command::Stop, 0.1);
        assert_eq!(
            s.command(&mut g, Command::NormalStart, 0.1),
            GameState::Running
        );
        // The same command again with a new counter is a new command: a second free kick.
        s.command(&mut g, Command::DirectFreeYellow, 0.1);
        g.push_ball(Some(Vec2::zeros()));
        g.push_ball(Some(Vec2::new(0.1, 0.0)));
        assert_eq!(g.game().state, GameState::Running);
        assert_eq!(
            s.command(&mut g, Command::DirectFreeYellow, 0.1),
            GameState::FreeKick(Owner::Theirs)
        );
    }

    #[test]
    fn ball_placement_target_is_normalized() {
        let mut g = GameTracker::new(&blue());
        let mut s = Script::new();
        s.blue_positive = Some(true); // we are blue on +x: the field is turned
        s.designated = Some(Point {
            x: 1000.0,
            y: -2000.0,
        });
        s.command(&mut g, Command::Stop, 0.1);
        assert_eq!(
            s.command(&mut g, Command::BallPlacementYellow, 0.1),
            GameState::BallPlacement(Owner::Theirs)
        );
        let target = g.game().designated_position.unwrap();
        assert!((target - Vec2::new(-1.0, 2.0)).norm() < 1e-6, "{target:?}");
        assert_eq!(g.game().max_speed(), Some(1.5));
        let ball = Vec2::new(1.0, 2.0);
        assert!(
            g.game()
                .violates_placement_corridor(Vec2::new(0.0, 2.3), ball)
        );
        assert!(
            !g.game()
                .violates_placement_corridor(Vec2::new(0.0, 2.6), ball)
        );
        s.next = Some(Command::DirectFreeBlue);
        assert_eq!(
            s.command(&mut g, Command::BallPlacementBlue, 0.1),
            GameState::BallPlacement(Owner::Ours)
        );
        assert!(g.game().may_touch_ball());
        assert_eq!(g.game().next_state, Some(GameState::FreeKick(Owner::Ours)));
    }

    #[test]
    fn penalty_and_halt_and_timeout() {
        let mut g = GameTracker::new(&blue());
        let mut s = Script::new();
        let st = s.command(&mut g, Command::PreparePenaltyYellow, 0.1);
        assert_eq!(st, GameState::PenaltyPrepare(Owner::Theirs));
        assert_eq!(g.game().penalty_line_distance(), Some(1.0));
        assert_eq!(
            s.command(&mut g, Command::NormalStart, 0.1),
            GameState::Penalty(Owner::Theirs)
        );
        assert!(!g.game().may_touch_ball());
        g.push_ball(Some(Vec2::new(2.0, 0.0)));
        g.push_ball(Some(Vec2::new(1.5, 0.0)));
        assert_eq!(g.game().state, GameState::Running);
        assert_eq!(s.command(&mut g, Command::Halt, 0.1), GameState::Halt);
        assert_eq!(g.game().max_speed(), Some(0.0));
        assert_eq!(
            s.command(&mut g, Command::TimeoutBlue, 0.1),
            GameState::Timeout(Owner::Ours)
        );
        // HALT after STOP after a penalty prepare: NORMAL_START no longer starts a penalty.
        s.command(&mut g, Command::PreparePenaltyBlue, 0.1);
        s.command(&mut g, Command::Halt, 0.1);
        assert_eq!(
            s.command(&mut g, Command::NormalStart, 0.1),
            GameState::Running
        );
    }

    #[test]
    fn side_switch_at_half_time_and_stale_packets() {
        let mut cfg = blue();
        cfg.team.color = TeamColor::Yellow;
        let mut g = GameTracker::new(&cfg);
        let mut s = Script::new();
        s.stage = Stage::NormalFirstHalf;
        s.blue_positive = Some(true); // yellow on −x: no flip
        s.designated = Some(Point { x: 500.0, y: 0.0 });
        s.command(&mut g, Command::Stop, 0.1);
        assert!(!g.frame().flip);
        assert_eq!(g.game().our_keeper, 5);
        assert!((g.game().designated_position.unwrap().x - 0.5).abs() < 1e-6);
        s.stage = Stage::NormalHalfTime;
        s.blue_positive = Some(false); // sides switched: yellow now defends +x
        s.tick(&mut g, 60.0);
        assert!(g.frame().flip);
        assert_eq!(g.game().stage, Stage::NormalHalfTime);
        assert!((g.game().designated_position.unwrap().x + 0.5).abs() < 1e-6);
        // A packet from before is ignored.
        let mut old = s.packet();
        old.packet_timestamp -= 10_000_000;
        old.blue_team_on_positive_half = Some(true);
        g.push_referee(&old);
        assert!(g.frame().flip);
        // Yellow's kickoff is ours.
        s.stage = Stage::NormalSecondHalfPre;
        assert_eq!(
            s.command(&mut g, Command::PrepareKickoffYellow, 0.1),
            GameState::KickoffPrepare(Owner::Ours)
        );
    }

    #[test]
    fn config_side_overrides_referee() {
        let mut cfg = blue();
        cfg.team.side = SideChoice::Positive;
        let mut g = GameTracker::new(&cfg);
        let mut s = Script::new();
        s.blue_positive = Some(false);
        s.command(&mut g, Command::Stop, 0.1);
        assert!(g.frame().flip);
        assert_eq!(Game::free_play(&cfg).state, GameState::Running);
    }
}
