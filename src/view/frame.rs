//! What the viewer draws, one frame at a time: the field, robots, ball, referee state, our
//! AI's layers and counters. Everything is in the vision frame (metres, as the cameras see
//! it), so a page needs no knowledge of which side a team defends; `our_goal_x` lets it turn
//! the picture so that the team whose AI it shows defends the left.
//!
//! The same structs travel over the WebSocket (JSON) and into recorded SSL logs (the AI layers,
//! see `view::record`), so their field names are short and stable.

use crate::config::TeamColor;
use crate::geometry::{Field, Vec2};
use crate::physics::{BallParams, StraightBall};
use crate::proto::Referee;
use crate::world::{Frame, World};
use serde::{Deserialize, Serialize};

/// A point as `[x, y]` (m).
pub type P2 = [f32; 2];

fn p2(v: Vec2) -> P2 {
    [round_mm(v.x), round_mm(v.y)]
}

/// Millimetre resolution is all a page can show; it keeps the JSON short.
fn round_mm(v: f32) -> f32 {
    (v * 1000.0).round() / 1000.0
}

/// One picture of the game.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ViewFrame {
    /// Time of the state (s, the source's clock; log time in the player).
    pub t: f64,
    /// Who produced it: "run", "sim", "match", "referee", "log".
    pub source: String,
    pub field: FieldView,
    pub ball: Option<BallView>,
    pub robots: Vec<RobotView>,
    /// Sign of the x coordinate of the goal that the team in `ai` defends (−1 or +1).
    pub our_goal_x: f32,
    pub referee: Option<RefereeView>,
    pub ai: Option<AiView>,
    /// Counters for the status panel, as (name, value) in display order.
    pub stats: Vec<(String, String)>,
}

/// Field geometry (m), from the geometry packet where one came.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldView {
    pub length: f32,
    pub width: f32,
    pub goal_width: f32,
    pub goal_depth: f32,
    pub defense_depth: f32,
    pub defense_width: f32,
    pub boundary: f32,
    pub center_radius: f32,
    /// The markings to draw (computed from the above by `style::FieldMarks`).
    pub marks: super::style::FieldMarks,
}

impl Default for FieldView {
    fn default() -> Self {
        Self::from(&Field::default())
    }
}

impl From<&Field> for FieldView {
    fn from(f: &Field) -> Self {
        let mut view = Self {
            length: 2.0 * f.half_length,
            width: 2.0 * f.half_width,
            goal_width: f.goal_width,
            goal_depth: f.goal_depth,
            defense_depth: f.defense_depth,
            defense_width: f.defense_width,
            boundary: f.boundary_width,
            center_radius: f.center_circle_radius,
            marks: Default::default(),
        };
        view.marks = super::style::FieldMarks::of(&view);
        view
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BallView {
    pub pos: P2,
    pub z: f32,
    pub vel: P2,
    /// Where the ball will roll if nothing touches it (two-phase model), every 0.1 s to rest.
    pub path: Vec<P2>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotView {
    pub team: TeamColor,
    pub id: u32,
    pub pos: P2,
    /// Heading (rad, 0 = +x).
    pub dir: f32,
    pub vel: P2,
}

/// The referee packet's state as a person reads it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RefereeView {
    pub command: String,
    pub stage: String,
    /// Time left in the stage (s), when the referee says.
    pub stage_time_left: Option<f32>,
    pub blue: String,
    pub yellow: String,
    pub blue_score: u32,
    pub yellow_score: u32,
    /// Where the ball is to be placed (m), while one is announced.
    pub designated: Option<P2>,
    pub blue_keeper: u32,
    pub yellow_keeper: u32,
    pub next_command: Option<String>,
}

impl RefereeView {
    pub fn from_packet(r: &Referee) -> Self {
        use crate::proto::referee::{Command, Stage};
        let name = |s: &str, fallback: &str| {
            if s.is_empty() {
                fallback.to_string()
            } else {
                s.to_string()
            }
        };
        Self {
            command: Command::try_from(r.command).map_or_else(
                |_| format!("command {}", r.command),
                |c| c.as_str_name().into(),
            ),
            stage: Stage::try_from(r.stage)
                .map_or_else(|_| format!("stage {}", r.stage), |s| s.as_str_name().into()),
            stage_time_left: r.stage_time_left.map(|us| us as f32 / 1e6),
            blue: name(&r.blue.name, "blue"),
            yellow: name(&r.yellow.name, "yellow"),
            blue_score: r.blue.score,
            yellow_score: r.yellow.score,
            designated: r
                .designated_position
                .as_ref()
                .map(|p| [p.x / 1000.0, p.y / 1000.0]),
            blue_keeper: r.blue.goalkeeper,
            yellow_keeper: r.yellow.goalkeeper,
            next_command: r
                .next_command
                .and_then(|c| Command::try_from(c).ok())
                .map(|c| c.as_str_name().to_string()),
        }
    }
}

/// Our AI's view of the game: who plays the ball, what it does with it, which passes were
/// feasible, what every robot of ours is doing. In the vision frame like everything else.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AiView {
    pub team: Option<TeamColor>,
    /// The referee situation as the AI understood it ("Running", "FreeKick { ours: true }", …).
    pub situation: String,
    pub leader: Option<u32>,
    pub decision: Option<DecisionView>,
    /// Best-scored members of the feasible set from the leader's last pass search.
    pub feasible: Vec<FeasibleView>,
    pub robots: Vec<RoleView>,
}

/// The leader's choice this tick.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DecisionView {
    /// "shoot", "pass", "clear" or "hold".
    pub kind: String,
    pub from: P2,
    pub to: P2,
    pub receiver: Option<u32>,
    pub chip: bool,
    /// Kick speed (m/s).
    pub speed: f32,
    /// The kicked ball's predicted path: rolling points for a flat kick, take-off and landings
    /// (then the roll) for a chip.
    pub path: Vec<P2>,
}

/// One ⟨action, receiver⟩ of the feasible set: where the receiver meets the ball.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeasibleView {
    pub pos: P2,
    pub chip: bool,
    pub receiver: u32,
    /// The scorer's value rescaled to 0..1 over this set (1 = best).
    pub score: f32,
}

/// What one robot of ours does.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RoleView {
    pub id: u32,
    pub role: String,
    pub target: P2,
    /// Planned path: the time-optimal way from the robot's state to its target (round an
    /// obstacle the motion planner detours, starting along `cmd_vel`).
    pub path: Vec<P2>,
    /// The commanded velocity (m/s).
    pub cmd_vel: P2,
}

impl ViewFrame {
    /// A frame of a world in the vision frame (the simulator's truth, a tracker with no flip),
    /// whose `ours` are the robots of colour `ours`.
    pub fn from_vision_world(
        source: &str,
        world: &World,
        ours: TeamColor,
        params: &BallParams,
    ) -> Self {
        Self::from_world(source, world, Frame::new(ours, false), params)
    }

    /// A frame of a world in a team's normalized frame, turned back to the vision frame.
    pub fn from_world(source: &str, world: &World, frame: Frame, params: &BallParams) -> Self {
        let theirs = frame.color.other();
        let robot = |team, r: &crate::world::Robot| RobotView {
            team,
            id: r.id,
            pos: p2(frame.pos_out(r.pos)),
            dir: round_mrad(frame.angle_out(r.orientation)),
            vel: p2(frame.vel_out(r.vel)),
        };
        let mut robots: Vec<RobotView> = world.ours.iter().map(|r| robot(frame.color, r)).collect();
        robots.extend(world.theirs.iter().map(|r| robot(theirs, r)));
        let ball = world.ball.map(|b| {
            let pos = frame.pos_out(b.pos);
            let vel = frame.vel_out(b.vel);
            BallView {
                pos: p2(pos),
                z: round_mm(b.z),
                vel: p2(vel),
                // A ball in the air (a chip) does not roll yet: no roll to predict.
                path: if b.z > 0.05 {
                    Vec::new()
                } else {
                    roll_path(params, pos, vel, b.sliding)
                },
            }
        });
        Self {
            t: world.time,
            source: source.to_string(),
            field: FieldView::from(&world.field),
            ball,
            robots,
            our_goal_x: if frame.flip { 1.0 } else { -1.0 },
            referee: None,
            ai: None,
            stats: Vec::new(),
        }
    }

    /// Adds a counter to the status panel.
    pub fn stat(&mut self, name: &str, value: impl std::fmt::Display) {
        self.stats.push((name.to_string(), value.to_string()));
    }
}

fn round_mrad(a: f32) -> f32 {
    (a * 1000.0).round() / 1000.0
}

/// Points every 0.1 s (at most 60) along a ball's roll to rest; only the start for a ball at rest.
pub fn roll_path(params: &BallParams, pos: Vec2, vel: Vec2, sliding: bool) -> Vec<P2> {
    let speed = vel.norm();
    if !speed.is_finite() || speed < 0.05 {
        return Vec::new();
    }
    sample_roll(&StraightBall::tracked(params, pos, vel, sliding))
}

fn sample_roll(model: &StraightBall) -> Vec<P2> {
    let stop = model.stop_time().min(6.0);
    let mut out = Vec::new();
    let mut t = 0.0;
    while t < stop && out.len() < 60 {
        out.push(p2(model.pos(t)));
        t += 0.1;
    }
    out.push(p2(model.stop_pos()));
    out
}

/// The path of a kick from `from` along `dir` at `speed` (m/s): the roll of a flat kick, the
/// take-off, landings and roll of a chip.
pub fn kick_path(params: &BallParams, from: Vec2, dir: Vec2, speed: f32, chip: bool) -> Vec<P2> {
    let n = dir.norm();
    if n < 1e-6 || !speed.is_finite() || speed <= 0.0 {
        return Vec::new();
    }
    let dir = dir / n;
    if chip {
        let ball = crate::physics::ChipBall::kicked(params, from, dir, speed);
        let mut out = vec![p2(from)];
        out.extend(ball.hops().iter().take(ball.n_hops()).map(|h| p2(h.point)));
        out.extend(sample_roll(ball.roll()).into_iter().skip(1));
        out
    } else {
        sample_roll(&StraightBall::kicked(params, from, dir * speed))
    }
}
