//! Q-learning from SSL log files (`tikitaka train offline LOG…`).
//!
//! Each log (official SSL log format, plain or gzip; `match --record` writes the same) is
//! replayed in file order through the vision [`Tracker`] and the referee state machine
//! ([`GameTracker`]). Every merged camera instant becomes a [`Snapshot`] (the world in the
//! vision frame plus the referee facts we need); the tracker's kick detector gives the kicks.
//!
//! Then, per kick, in the kicker's normalized frame (its goal at −x: the field is turned by π
//! for the team defending +x, as [`Frame`] does everywhere else, so both teams are learnt
//! from):
//!
//! * **Where the ball went** ([`resolve`]): the snapshots after the kick are scanned for the
//!   first robot whose centre comes within `touch_distance` of a low ball (the kicker itself
//!   only once the ball has left it), the ball in a goal, the ball out of the field, the
//!   referee stopping play (a goal by the kicker's team when its score went up), or the next
//!   kick; the first point where the ball entered the opponent defense area is kept.
//! * **The decision**: the world at the last snapshot before the kick, the ball at rest at the
//!   kick point, the kicker as leader, the team's goalkeeper from the referee; the sweep gives
//!   the feasible set. A kick whose first toucher is the kicker itself (a dribble) is no
//!   decision.
//! * **The matched CACOP** ([`match_cacop`]): among the CACOPs whose receiver is the real one
//!   (when a teammate got the ball; any receiver otherwise), the one nearest in direction
//!   (at most `max_direction_error`) and horizontal speed, a mode different from the seen one
//!   (chip when the ball was seen in the air) costing 3 grid steps.
//! * **The transition**: state = the matched CACOP's features; reward
//!   ([`super::reward`]): e^(−x/4.33) at the reception point (+10 when the ball entered the
//!   opponent defense area on the way), e^(−x/4.33) + 10 + 50 for a goal, 0 for a lost ball
//!   (an opponent touched it first, it left the field, play was stopped) except that a ball
//!   that entered the opponent defense area before it was lost still earns e^(−x/4.33) + 10 at
//!   the entry point (a shot the keeper saved). The next state is the team's next decision's
//!   feasible set when a teammate received it and the same team kicked next with no opponent
//!   touch in between; otherwise the episode ends (`done`).

use super::dqn::{Dqn, DqnParams};
use super::replay::{ReplayBuffer, Transition};
use super::reward::{self, Outcome};
use super::{FeatureVec, mlp};
use crate::config::{Config, KickMode, SideChoice, SweepBackend, TeamColor};
use crate::geometry::{Side, Vec2};
use crate::io::decode::{decode_referee, decode_vision};
use crate::io::logfile::{LogReader, MessageType};
use crate::pass::features::BALL_RADIUS;
use crate::pass::{Cacop, Sweeper};
use crate::world::frame::wrap_angle;
use crate::world::kick::KickEvent;
use crate::world::{Ball, Frame, GameState, GameTracker, Robot, Tracker, World};
use anyhow::Context as _;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// Which teams' kicks are learnt from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Teams {
    Blue,
    Yellow,
    Both,
}

impl Teams {
    pub fn includes(self, c: TeamColor) -> bool {
        match self {
            Teams::Both => true,
            Teams::Blue => c == TeamColor::Blue,
            Teams::Yellow => c == TeamColor::Yellow,
        }
    }
}

/// Knobs of the log → transitions pass.
#[derive(Clone, Debug, PartialEq)]
pub struct OfflineParams {
    pub teams: Teams,
    /// Kicks slower than this (m/s) are touches, not decisions.
    pub min_kick_speed: f32,
    /// A robot touches the ball when its centre is this close to the ball (m).
    pub touch_distance: f32,
    /// Balls higher than this (m) fly over robots.
    pub touch_height: f32,
    /// Largest direction difference between the real kick and its matched CACOP (rad).
    pub max_direction_error: f32,
    /// Longest time a kick is followed without an outcome (s).
    pub horizon: f64,
    /// What the next state's value is taken over.
    pub bootstrap: Bootstrap,
}

/// The next state of a transition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Bootstrap {
    /// The whole feasible set of the next decision: max_a' Q(s', a') (Q-learning).
    Max,
    /// Only the CACOP the team really played next (fitted evaluation of the logged team; no
    /// max over candidates the logs never tried). An unmatched next decision (a shot) gives
    /// y = r.
    Taken,
}

impl OfflineParams {
    pub fn new(config: &Config, teams: Teams) -> Self {
        Self {
            teams,
            min_kick_speed: 1.0,
            touch_distance: config.robot.radius + BALL_RADIUS + 0.02,
            touch_height: config.robot.height,
            max_direction_error: 10f32.to_radians(),
            horizon: 8.0,
            bootstrap: Bootstrap::Max,
        }
    }
}

/// The referee facts of one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefereeFacts {
    /// Whether any referee message was seen so far (without one, play is taken as running).
    pub seen: bool,
    pub state: GameState,
    pub blue_positive: bool,
    /// Goalkeeper ids, [blue, yellow].
    pub keepers: [u32; 2],
    /// Scores, [blue, yellow].
    pub scores: [u32; 2],
}

impl RefereeFacts {
    /// Whether a kick now is a decision of open play or of a set piece being taken.
    pub fn playable(&self) -> bool {
        !self.seen
            || matches!(
                self.state,
                GameState::Running
                    | GameState::FreeKick(_)
                    | GameState::Kickoff(_)
                    | GameState::Penalty(_)
            )
    }

    /// The normalized frame of `color` (its goal at −x).
    pub fn frame(&self, color: TeamColor) -> Frame {
        let blue_flip = self.blue_positive;
        Frame::new(
            color,
            if color == TeamColor::Blue {
                blue_flip
            } else {
                !blue_flip
            },
        )
    }

    pub fn keeper(&self, color: TeamColor) -> Option<u32> {
        self.seen.then_some(self.keepers[team_index(color)])
    }

    pub fn score(&self, color: TeamColor) -> u32 {
        self.scores[team_index(color)]
    }
}

fn team_index(c: TeamColor) -> usize {
    match c {
        TeamColor::Blue => 0,
        TeamColor::Yellow => 1,
    }
}

/// One merged camera instant: the world in the vision frame with blue as `ours`, and the
/// referee facts.
#[derive(Clone, Debug)]
pub struct Snapshot {
    pub world: World,
    pub referee: RefereeFacts,
}

impl Snapshot {
    pub fn time(&self) -> f64 {
        self.world.time
    }
}

/// A log replayed through the tracker.
#[derive(Clone, Debug)]
pub struct Replay {
    pub path: PathBuf,
    /// Records read (all types).
    pub messages: u64,
    /// Vision and referee records that did not decode (skipped).
    pub bad_messages: u64,
    /// Why reading stopped before the end of the file (a truncated or corrupt tail).
    pub stopped: Option<String>,
    pub snapshots: Vec<Snapshot>,
    /// Kicks in time order (vision frame).
    pub kicks: Vec<KickEvent>,
}

/// Turns a world in the vision frame (blue = ours) into `frame`'s normalized frame.
pub fn normalize(w: &World, frame: &Frame) -> World {
    let turn = |r: &Robot| Robot {
        pos: frame.pos_in(r.pos),
        vel: frame.vel_in(r.vel),
        orientation: frame.angle_in(r.orientation),
        ..*r
    };
    let (ours, theirs) = match frame.color {
        TeamColor::Blue => (&w.ours, &w.theirs),
        TeamColor::Yellow => (&w.theirs, &w.ours),
    };
    World {
        time: w.time,
        field: w.field,
        ball: w.ball.map(|b| Ball {
            pos: frame.pos_in(b.pos),
            vel: frame.vel_in(b.vel),
            ..b
        }),
        ours: ours.iter().map(turn).collect(),
        theirs: theirs.iter().map(turn).collect(),
    }
}

/// Replays one log file. A file that cannot be opened or is not an SSL log is an error naming
/// it; undecodable messages are counted and skipped; a torn tail ends the replay early with
/// the reason in [`Replay::stopped`].
pub fn replay_log(path: &Path, config: &Config) -> anyhow::Result<Replay> {
    let reader =
        LogReader::open(path).with_context(|| format!("cannot read SSL log {}", path.display()))?;
    let mut gcfg = config.clone();
    gcfg.team.color = TeamColor::Blue;
    gcfg.team.side = SideChoice::Referee;
    let mut tracker = Tracker::new(config);
    let mut game = GameTracker::new(&gcfg);
    let vision_frame = Frame::new(TeamColor::Blue, false);
    let mut out = Replay {
        path: path.to_path_buf(),
        messages: 0,
        bad_messages: 0,
        stopped: None,
        snapshots: Vec::new(),
        kicks: Vec::new(),
    };
    let mut seen_referee = false;
    let mut instant: Option<f64> = None;
    let facts = |game: &GameTracker, seen: bool| {
        let g = game.game();
        RefereeFacts {
            seen,
            state: g.state,
            blue_positive: g.frame.flip,
            keepers: [g.ours.goalkeeper, g.theirs.goalkeeper],
            scores: [g.ours.score, g.theirs.score],
        }
    };
    let emit =
        |t: f64, tracker: &mut Tracker, game: &mut GameTracker, seen: bool, out: &mut Replay| {
            let w = tracker.world_at(t, &vision_frame);
            game.push_ball(w.ball.map(|b| b.pos));
            out.snapshots.push(Snapshot {
                world: w,
                referee: facts(game, seen),
            });
            out.kicks.extend(tracker.take_kicks());
        };
    for rec in reader {
        let rec = match rec {
            Ok(r) => r,
            Err(e) => {
                out.stopped = Some(e.to_string());
                break;
            }
        };
        out.messages += 1;
        match rec.kind {
            MessageType::Referee => match decode_referee(&rec.payload) {
                Ok(r) => {
                    seen_referee = true;
                    game.push_referee(&r);
                }
                Err(_) => out.bad_messages += 1,
            },
            MessageType::Vision => {
                let Ok(p) = decode_vision(&rec.payload) else {
                    out.bad_messages += 1;
                    continue;
                };
                if let Some(g) = &p.geometry {
                    tracker.push_geometry(g);
                }
                let Some(d) = &p.detection else { continue };
                if !d.t_capture.is_finite() {
                    out.bad_messages += 1;
                    continue;
                }
                if let Some(t) = instant {
                    if d.t_capture > t + 1e-4 {
                        emit(t, &mut tracker, &mut game, seen_referee, &mut out);
                    }
                }
                tracker.push_detection(d, rec.t_ns as f64 * 1e-9);
                if instant.is_none_or(|t| d.t_capture > t + 1e-4) {
                    instant = Some(d.t_capture);
                }
            }
            _ => {}
        }
    }
    if let Some(t) = instant {
        emit(t, &mut tracker, &mut game, seen_referee, &mut out);
    }
    // A source restart (clock back) would break time order; keep the longest ordered run.
    out.snapshots
        .dedup_by(|later, kept| later.time() <= kept.time());
    out.kicks.sort_by(|a, b| a.time.total_cmp(&b.time));
    Ok(out)
}

/// How the ball's journey after a kick ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum End {
    /// A robot touched it: (team, id), where, when.
    Touch(TeamColor, u32, Vec2, f64),
    /// Into the goal the kicker attacks (or the kicker's team's score went up).
    Goal(Vec2),
    /// Into the kicker's own goal.
    OwnGoal(Vec2),
    /// Out of the field.
    Out(Vec2),
    /// The referee stopped play.
    Stopped(Vec2),
    /// Nothing within the horizon (or the ball was lost to vision).
    Unresolved,
}

/// Where a kick's ball went, in the kicker's normalized frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resolution {
    pub end: End,
    /// First point where the ball entered the opponent defense area.
    pub defense_area: Option<Vec2>,
}

/// Index of the last snapshot at or before `t` (the first one when all are later).
fn snapshot_at(s: &[Snapshot], t: f64) -> usize {
    s.partition_point(|x| x.time() <= t).saturating_sub(1)
}

/// The robot (team, id, distance) touching a low ball at `p`, the nearest one; `skip` is left
/// out.
fn toucher(
    w: &World,
    color: TeamColor,
    p: Vec2,
    params: &OfflineParams,
    skip: Option<u32>,
) -> Option<(TeamColor, u32, f32)> {
    let ours = w
        .ours
        .iter()
        .filter(|r| Some(r.id) != skip)
        .map(|r| (color, r));
    let theirs = w.theirs.iter().map(|r| (color.other(), r));
    ours.chain(theirs)
        .map(|(c, r)| (c, r.id, (r.pos - p).norm()))
        .filter(|(_, _, d)| *d <= params.touch_distance)
        .min_by(|a, b| a.2.total_cmp(&b.2))
}

/// Follows the ball from `kick` (by `color`, robot `kicker`) until something happens.
/// `next_kick`: time of the next detected kick (the ball was touched by then at the latest).
pub fn resolve(
    snaps: &[Snapshot],
    kick: &KickEvent,
    color: TeamColor,
    kicker: u32,
    next_kick: Option<(f64, Option<(TeamColor, u32)>, Vec2)>,
    params: &OfflineParams,
) -> Resolution {
    let start = snapshot_at(snaps, kick.time);
    let facts0 = snaps[start].referee;
    let frame = facts0.frame(color);
    let score0 = facts0.score(color);
    let mut res = Resolution {
        end: End::Unresolved,
        defense_area: None,
    };
    let mut left = false;
    let mut last_p = frame.pos_in(kick.pos);
    for s in &snaps[start..] {
        let t = s.time();
        if t <= kick.time {
            continue;
        }
        if t - kick.time > params.horizon {
            break;
        }
        if let Some((tn, who, pn)) = next_kick {
            if t >= tn {
                res.end = match who {
                    Some((c, id)) => End::Touch(c, id, frame.pos_in(pn), tn),
                    None => End::Unresolved,
                };
                return res;
            }
        }
        if s.referee.seen && s.referee.score(color) > score0 {
            res.end = End::Goal(last_p);
            return res;
        }
        if !s.referee.playable() {
            res.end = End::Stopped(last_p);
            return res;
        }
        let w = normalize(&s.world, &frame);
        let Some(ball) = w.ball else { continue };
        let p = ball.pos;
        last_p = p;
        let field = &w.field;
        if res.defense_area.is_none() && field.in_their_defense_area(p, 0.0) {
            res.defense_area = Some(p);
        }
        match field.in_goal(p) {
            Some(Side::Theirs) => {
                res.end = End::Goal(p);
                return res;
            }
            Some(Side::Ours) => {
                res.end = End::OwnGoal(p);
                return res;
            }
            None => {}
        }
        if !field.contains(p, BALL_RADIUS) {
            res.end = End::Out(p);
            return res;
        }
        if ball.z > params.touch_height {
            continue;
        }
        if !left {
            let near = w
                .our_robot(kicker)
                .is_some_and(|r| (r.pos - p).norm() <= params.touch_distance + 0.05);
            left = !near || t - kick.time > 0.3;
        }
        let skip = (!left).then_some(kicker);
        if let Some((c, id, _)) = toucher(&w, color, p, params, skip) {
            res.end = End::Touch(c, id, p, t);
            return res;
        }
    }
    res
}

/// Whether `color` keeps the ball from `from` to `to`: no opponent touch, still in play, ball
/// in the field.
fn kept(snaps: &[Snapshot], color: TeamColor, from: f64, to: f64, params: &OfflineParams) -> bool {
    let i = snapshot_at(snaps, from);
    for s in &snaps[i..] {
        let t = s.time();
        if t <= from {
            continue;
        }
        if t >= to {
            break;
        }
        if !s.referee.playable() {
            return false;
        }
        let frame = s.referee.frame(color);
        let w = normalize(&s.world, &frame);
        let Some(b) = w.ball else { continue };
        if !w.field.contains(b.pos, BALL_RADIUS) {
            return false;
        }
        if b.z <= params.touch_height
            && w.theirs
                .iter()
                .any(|r| (r.pos - b.pos).norm() <= params.touch_distance)
        {
            return false;
        }
    }
    true
}

/// The CACOP that best matches a real kick, `None` when none is within the direction limit.
/// `receiver`: the real receiver when a teammate got the ball (only CACOPs to it count).
pub fn match_cacop(
    cacops: &[Cacop],
    config: &Config,
    direction: f32,
    speed: f32,
    chip: bool,
    receiver: Option<u32>,
    max_direction_error: f32,
) -> Option<usize> {
    let dir_step = 2.0 * std::f32::consts::PI / config.pass.directions.max(1) as f32;
    let speed_step = ((config.kick.flat_max_speed - config.kick.min_speed)
        / (config.pass.speeds.max(2) - 1) as f32)
        .max(1e-3);
    let chip_cos = config.ball.chip.angle_deg.to_radians().cos();
    let mut best: Option<(usize, f32)> = None;
    for (i, c) in cacops.iter().enumerate() {
        if receiver.is_some_and(|r| r != c.receiver) {
            continue;
        }
        let da = wrap_angle(c.action.angle - direction).abs();
        if da > max_direction_error {
            continue;
        }
        let is_chip = c.action.mode == KickMode::Chip;
        let ground = if is_chip {
            c.action.speed * chip_cos
        } else {
            c.action.speed
        };
        let cost = da / dir_step
            + (ground - speed).abs() / speed_step
            + if is_chip != chip { 3.0 } else { 0.0 };
        if best.is_none_or(|(_, b)| cost < b) {
            best = Some((i, cost));
        }
    }
    best.map(|(i, _)| i)
}

/// Counts of what the pass found.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct OfflineStats {
    pub logs: usize,
    pub messages: u64,
    pub bad_messages: u64,
    /// Logs whose reading stopped early (truncated or corrupt tail).
    pub truncated_logs: usize,
    pub frames: usize,
    /// Every kick the tracker detected.
    pub kicks: usize,
    /// Kicks without a robot near the ball.
    pub kicks_no_kicker: usize,
    /// Kicks by a team not learnt from.
    pub kicks_other_team: usize,
    /// Too slow, or while play was stopped.
    pub kicks_not_decisions: usize,
    /// The kicker touched the ball first again (dribbling).
    pub kicks_dribbles: usize,
    /// Kicks whose outcome was not found within the horizon.
    pub kicks_unresolved: usize,
    /// Decisions: kicks by a learnt team in play, with an outcome, swept.
    pub decisions: usize,
    /// Decisions aimed at the opponent goal (shots: no CACOP aims there).
    pub shots: usize,
    /// Shots among the decisions not matched to a CACOP.
    pub unmatched_shots: usize,
    /// Decisions whose feasible set was empty.
    pub empty_feasible_sets: usize,
    /// Decisions matched to a CACOP.
    pub matched: usize,
    /// Outcomes of the matched decisions.
    pub received: usize,
    pub lost_to_opponent: usize,
    pub out: usize,
    pub stopped: usize,
    pub goals: usize,
    pub own_goals: usize,
    pub defense_area_entries: usize,
    pub transitions: usize,
    /// Transitions with a next decision (not terminal).
    pub chained: usize,
    pub mean_reward: f32,
    /// Mean size of the feasible sets swept.
    pub mean_feasible_set: f32,
}

impl OfflineStats {
    /// Adds another log's counts (the mean reward weighted by transitions).
    pub fn add(&mut self, o: &OfflineStats) {
        let (n0, n1) = (self.transitions as f32, o.transitions as f32);
        let (d0, d1) = (self.decisions as f32, o.decisions as f32);
        let mean_reward = if n0 + n1 > 0.0 {
            (self.mean_reward * n0 + o.mean_reward * n1) / (n0 + n1)
        } else {
            0.0
        };
        let mean_set = if d0 + d1 > 0.0 {
            (self.mean_feasible_set * d0 + o.mean_feasible_set * d1) / (d0 + d1)
        } else {
            0.0
        };
        self.logs += o.logs;
        self.messages += o.messages;
        self.bad_messages += o.bad_messages;
        self.truncated_logs += o.truncated_logs;
        self.frames += o.frames;
        self.kicks += o.kicks;
        self.kicks_no_kicker += o.kicks_no_kicker;
        self.kicks_other_team += o.kicks_other_team;
        self.kicks_not_decisions += o.kicks_not_decisions;
        self.kicks_dribbles += o.kicks_dribbles;
        self.kicks_unresolved += o.kicks_unresolved;
        self.decisions += o.decisions;
        self.shots += o.shots;
        self.unmatched_shots += o.unmatched_shots;
        self.empty_feasible_sets += o.empty_feasible_sets;
        self.matched += o.matched;
        self.received += o.received;
        self.lost_to_opponent += o.lost_to_opponent;
        self.out += o.out;
        self.stopped += o.stopped;
        self.goals += o.goals;
        self.own_goals += o.own_goals;
        self.defense_area_entries += o.defense_area_entries;
        self.transitions += o.transitions;
        self.chained += o.chained;
        self.mean_reward = mean_reward;
        self.mean_feasible_set = mean_set;
    }
}

/// One decision: a kick by a learnt team, swept.
#[derive(Clone, Debug)]
struct Decision {
    kick: usize,
    color: TeamColor,
    /// Aimed between the opponent's posts (no CACOP can match it).
    shot: bool,
    resolution: Resolution,
    candidates: Vec<FeatureVec>,
    matched: Option<usize>,
}

/// The transitions of one replayed log, and what was found on the way.
pub fn transitions_of(
    replay: &Replay,
    config: &Config,
    params: &OfflineParams,
) -> (Vec<Transition>, OfflineStats) {
    let mut st = OfflineStats {
        logs: 1,
        messages: replay.messages,
        bad_messages: replay.bad_messages,
        truncated_logs: usize::from(replay.stopped.is_some()),
        frames: replay.snapshots.len(),
        kicks: replay.kicks.len(),
        ..Default::default()
    };
    let snaps = &replay.snapshots;
    let kicks = &replay.kicks;
    if snaps.is_empty() {
        return (Vec::new(), st);
    }
    // Which kicks are decisions, and where their ball went.
    struct Candidate {
        kick: usize,
        color: TeamColor,
        kicker: u32,
        resolution: Resolution,
    }
    let mut cands: Vec<Candidate> = Vec::new();
    // Per kick: whose it was (dribbles are still "ours" for chaining).
    let mut owner: Vec<Option<TeamColor>> = vec![None; kicks.len()];
    for (i, k) in kicks.iter().enumerate() {
        let Some(key) = k.kicker else {
            st.kicks_no_kicker += 1;
            continue;
        };
        owner[i] = Some(key.color);
        if !params.teams.includes(key.color) {
            st.kicks_other_team += 1;
            continue;
        }
        let facts = snaps[snapshot_at(snaps, k.time)].referee;
        if k.speed < params.min_kick_speed || !facts.playable() {
            st.kicks_not_decisions += 1;
            continue;
        }
        let next = kicks[i + 1..]
            .iter()
            .find(|n| n.time > k.time + 1e-3)
            .map(|n| (n.time, n.kicker.map(|r| (r.color, r.id)), n.pos));
        let r = resolve(snaps, k, key.color, key.id, next, params);
        match r.end {
            End::Unresolved => {
                st.kicks_unresolved += 1;
                continue;
            }
            End::Touch(c, id, _, _) if c == key.color && id == key.id => {
                st.kicks_dribbles += 1;
                continue;
            }
            _ => {}
        }
        cands.push(Candidate {
            kick: i,
            color: key.color,
            kicker: key.id,
            resolution: r,
        });
    }
    // Sweep every decision (parallel over the cores, one sweeper per thread).
    let decisions: Vec<Decision> = cands
        .par_iter()
        .map_init(
            || Sweeper::with_backend(config, SweepBackend::Cpu),
            |sweeper, c| {
                let k = &kicks[c.kick];
                let s = &snaps[snapshot_at(snaps, k.time)];
                let frame = s.referee.frame(c.color);
                let mut w = normalize(&s.world, &frame);
                w.ball = Some(Ball::at_rest(frame.pos_in(k.pos)));
                let cacops = sweeper
                    .sweep_with_goalie(&w, c.kicker, s.referee.keeper(c.color))
                    .map(|r| r.cacops)
                    .unwrap_or_default();
                let receiver = match c.resolution.end {
                    End::Touch(col, id, _, _) if col == c.color => Some(id),
                    _ => None,
                };
                let kf = k.in_frame(&frame);
                let matched = match_cacop(
                    &cacops,
                    config,
                    kf.direction,
                    kf.speed,
                    kf.chip,
                    receiver,
                    params.max_direction_error,
                );
                if tracing::enabled!(tracing::Level::DEBUG) {
                    let best_any = cacops
                        .iter()
                        .map(|c| wrap_angle(c.action.angle - kf.direction).abs())
                        .fold(f32::INFINITY, f32::min);
                    let best_rx = cacops
                        .iter()
                        .filter(|c| Some(c.receiver) == receiver)
                        .map(|c| wrap_angle(c.action.angle - kf.direction).abs())
                        .fold(f32::INFINITY, f32::min);
                    let rxs: std::collections::BTreeSet<u32> =
                        cacops.iter().map(|c| c.receiver).collect();
                    tracing::debug!(
                        "kick t={:.2} {:?} {} speed {:.2} dir {:.1}° chip {} end {:?} receiver {:?}: {} CACOPs, nearest direction {:.1}° (to the receiver {:.1}°), receivers {:?}, matched {:?}, at {:?}",
                        k.time, c.color, c.kicker, kf.speed, kf.direction.to_degrees(), kf.chip,
                        c.resolution.end, receiver, cacops.len(), best_any.to_degrees(),
                        best_rx.to_degrees(), rxs, matched, kf.pos
                    );
                }
                let field = &w.field;
                let shot = kf.vel.x > 1e-3 && {
                    let y = kf.pos.y + kf.vel.y / kf.vel.x * (field.half_length - kf.pos.x);
                    y.abs() <= field.goal_width / 2.0 + 0.1
                };
                Decision {
                    kick: c.kick,
                    color: c.color,
                    shot,
                    resolution: c.resolution,
                    candidates: cacops.iter().map(|c| c.features.to_array()).collect(),
                    matched,
                }
            },
        )
        .collect();
    st.decisions = decisions.len();
    st.empty_feasible_sets = decisions.iter().filter(|d| d.candidates.is_empty()).count();
    st.shots = decisions.iter().filter(|d| d.shot).count();
    st.unmatched_shots = decisions
        .iter()
        .filter(|d| d.shot && d.matched.is_none())
        .count();
    st.mean_feasible_set = if decisions.is_empty() {
        0.0
    } else {
        decisions.iter().map(|d| d.candidates.len()).sum::<usize>() as f32 / decisions.len() as f32
    };
    let by_kick: std::collections::HashMap<usize, usize> = decisions
        .iter()
        .enumerate()
        .map(|(i, d)| (d.kick, i))
        .collect();
    let field = snaps[0].world.field;
    let mut out = Vec::new();
    for d in &decisions {
        let Some(m) = d.matched else { continue };
        st.matched += 1;
        let r = d.resolution;
        if r.defense_area.is_some() {
            st.defense_area_entries += 1;
        }
        let da_reward = r
            .defense_area
            .map(|p| reward::reward(&field, p, Outcome::Received));
        let (rew, next) = match r.end {
            End::Touch(c, _, p, t) if c == d.color => {
                st.received += 1;
                let mut rew = reward::reward(&field, p, Outcome::Received);
                if r.defense_area.is_some() && !field.in_their_defense_area(p, 0.0) {
                    rew += reward::DEFENSE_AREA_BONUS;
                }
                // The team's next decision: the next kick after the reception, by the same team,
                // with no opponent touch in between (its own dribbles skipped).
                let mut next = None;
                for (j, k) in kicks.iter().enumerate().skip(d.kick + 1) {
                    if k.time <= t {
                        continue;
                    }
                    if owner[j] != Some(d.color) {
                        break;
                    }
                    if let Some(&di) = by_kick.get(&j) {
                        if kept(snaps, d.color, t, k.time, params) {
                            next = Some(di);
                        }
                        break;
                    }
                }
                (rew, next)
            }
            End::Touch(..) => {
                st.lost_to_opponent += 1;
                (da_reward.unwrap_or(0.0), None)
            }
            End::Goal(p) => {
                st.goals += 1;
                (reward::reward(&field, p, Outcome::Goal), None)
            }
            End::OwnGoal(_) => {
                st.own_goals += 1;
                (0.0, None)
            }
            End::Out(_) => {
                st.out += 1;
                (da_reward.unwrap_or(0.0), None)
            }
            End::Stopped(_) => {
                st.stopped += 1;
                (da_reward.unwrap_or(0.0), None)
            }
            End::Unresolved => continue,
        };
        if next.is_some() {
            st.chained += 1;
        }
        out.push(Transition {
            state: d.candidates[m],
            reward: rew,
            next_candidates: next
                .map(|i| {
                    let n = &decisions[i];
                    match (params.bootstrap, n.matched) {
                        (Bootstrap::Max, _) => n.candidates.clone(),
                        (Bootstrap::Taken, Some(m)) => vec![n.candidates[m]],
                        (Bootstrap::Taken, None) => Vec::new(),
                    }
                })
                .unwrap_or_default(),
            done: next.is_none(),
        });
    }
    st.transitions = out.len();
    st.mean_reward = if out.is_empty() {
        0.0
    } else {
        out.iter().map(|t| t.reward).sum::<f32>() / out.len() as f32
    };
    (out, st)
}

/// Every log's transitions. A log that cannot be read at all is an error naming it.
pub fn collect(
    paths: &[PathBuf],
    config: &Config,
    params: &OfflineParams,
) -> anyhow::Result<(Vec<Transition>, OfflineStats)> {
    let mut all = Vec::new();
    let mut st = OfflineStats::default();
    for p in paths {
        let replay = replay_log(p, config)?;
        if let Some(why) = &replay.stopped {
            tracing::warn!(
                "{}: reading stopped early ({why}); using the {} messages before",
                p.display(),
                replay.messages
            );
        }
        let (t, s) = transitions_of(&replay, config, params);
        all.extend(t);
        st.add(&s);
    }
    Ok((all, st))
}

/// The result of offline training.
pub struct Trained {
    pub dqn: Dqn,
    pub stats: OfflineStats,
    pub losses: Vec<f32>,
    /// After the fit, over every transition: mean Q(s, a) of the online network, and mean
    /// target r + γ·max Q(s', ·) with the online network in the max.
    pub mean_q: f32,
    pub mean_target: f32,
}

/// Collects the transitions of `paths` and fits Q on them for `fit_steps` steps (weights from
/// `[score] seed`, or continued from `init`).
pub fn train(
    paths: &[PathBuf],
    config: &Config,
    params: &OfflineParams,
    fit_steps: usize,
    init: Option<&mlp::FastMlp>,
) -> anyhow::Result<Trained> {
    let (transitions, stats) = collect(paths, config, params)?;
    anyhow::ensure!(
        !transitions.is_empty(),
        "no transitions in {} log(s): {} kicks found, {} decisions, {} matched to a CACOP",
        stats.logs,
        stats.kicks,
        stats.decisions,
        stats.matched
    );
    let c = &config.score;
    let mut buffer = ReplayBuffer::new(c.replay_capacity.max(transitions.len()));
    buffer.extend(transitions);
    let p = DqnParams::from_config(c);
    let mut dqn = match init {
        Some(w) => Dqn::from_weights(w, p),
        None => Dqn::new(p),
    };
    let losses = dqn.fit(&buffer, fit_steps);
    let net = dqn.online();
    let all: Vec<&Transition> = buffer.iter().collect();
    let states: Vec<FeatureVec> = all.iter().map(|t| t.state).collect();
    let q = net.forward(&states);
    let gamma = dqn.params().gamma;
    let targets: Vec<f32> = all
        .iter()
        .map(|t| {
            if t.done || t.next_candidates.is_empty() {
                t.reward
            } else {
                let best = net
                    .forward(&t.next_candidates)
                    .into_iter()
                    .fold(f32::NEG_INFINITY, f32::max);
                t.reward + gamma * best
            }
        })
        .collect();
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len().max(1) as f32;
    Ok(Trained {
        mean_q: mean(&q),
        mean_target: mean(&targets),
        dqn,
        stats,
        losses,
    })
}

/// Mean loss per block of `block` steps, as CSV `step,mean_loss` (step = last of the block).
pub fn loss_csv(losses: &[f32], block: usize) -> String {
    let block = block.max(1);
    let mut s = String::from("step,mean_loss\n");
    for (i, chunk) in losses.chunks(block).enumerate() {
        let m = chunk.iter().sum::<f32>() / chunk.len() as f32;
        s += &format!("{},{:.6}\n", i * block + chunk.len(), m);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Field;

    #[test]
    fn normalize_turns_the_field_and_swaps_teams() {
        let mut w = World::empty(Field::default());
        w.ours.push(Robot::at_rest(1, Vec2::new(1.0, 2.0), 0.0));
        w.theirs.push(Robot::at_rest(4, Vec2::new(-3.0, 0.5), 0.0));
        w.ball = Some(Ball::at_rest(Vec2::new(0.5, -0.5)));
        let y = normalize(&w, &Frame::new(TeamColor::Yellow, true));
        assert_eq!(y.ours[0].id, 4);
        assert_eq!(y.ours[0].pos, Vec2::new(3.0, -0.5));
        assert_eq!(y.theirs[0].pos, Vec2::new(-1.0, -2.0));
        assert_eq!(y.ball.unwrap().pos, Vec2::new(-0.5, 0.5));
        let b = normalize(&w, &Frame::new(TeamColor::Blue, false));
        assert_eq!(b, w);
    }

    #[test]
    fn referee_facts_give_each_team_its_side() {
        let f = RefereeFacts {
            seen: true,
            state: GameState::Running,
            blue_positive: true,
            keepers: [0, 1],
            scores: [0, 0],
        };
        assert!(f.frame(TeamColor::Blue).flip);
        assert!(!f.frame(TeamColor::Yellow).flip);
        assert_eq!(f.keeper(TeamColor::Yellow), Some(1));
        assert!(f.playable());
        assert!(
            !RefereeFacts {
                state: GameState::Stop,
                ..f
            }
            .playable()
        );
    }

    #[test]
    fn loss_csv_averages_blocks() {
        let s = loss_csv(&[1.0, 3.0, 5.0], 2);
        assert_eq!(s, "step,mean_loss\n2,2.000000\n3,5.000000\n");
    }
}
