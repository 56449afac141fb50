//! What the team shows the viewer (`view::`): the leader and its decision, the feasible set of
//! its last pass search, every robot's role, target and command. Gathered during the tick at
//! the cost of a few copies; turned into the vision frame only when a page asks.

use super::Team;
use super::attack::Decision;
use super::skills::unit;
use crate::command::RobotCommand;
use crate::config::KickMode;
use crate::geometry::Vec2;
use crate::physics::Traj2d;
use crate::view::frame::{AiView, DecisionView, FeasibleView, RoleView, kick_path};
use crate::world::{Frame, World};

/// One member of the feasible set as the pass planner ranked it (normalized frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeasiblePoint {
    pub point: Vec2,
    pub chip: bool,
    pub receiver: u32,
    /// Rescaled to 0..1 over its set (1 = the best).
    pub score: f32,
}

/// The feasible set of the leader's last pass search, best first.
#[derive(Clone, Debug, Default)]
pub struct ShownFeasible {
    /// World time of the search's answer (s).
    pub time: f64,
    pub points: Vec<FeasiblePoint>,
}

/// How long (s) a pass search's feasible set stays on screen after it was used.
const FEASIBLE_SHOWN_FOR: f64 = 1.0;

/// What the last tick did, for the viewer.
#[derive(Clone, Debug, Default)]
pub(super) struct Shown {
    pub situation: String,
    pub time: f64,
    /// (leader, ball position, decision) when a leader decided this tick.
    pub decision: Option<(u32, Vec2, Decision)>,
    /// (id, position, velocity, commanded velocity) of every robot of ours commanded.
    pub commands: Vec<(u32, Vec2, Vec2, Vec2)>,
}

impl Shown {
    pub fn record_commands(&mut self, world: &World, commands: &[RobotCommand]) {
        self.time = world.time;
        self.commands.clear();
        self.commands.extend(
            commands
                .iter()
                .filter_map(|c| world.our_robot(c.id).map(|r| (c.id, r.pos, r.vel, c.vel))),
        );
    }
}

impl Team {
    /// The last tick's layers in the vision frame of `frame` (the frame the world came in),
    /// with at most `max_feasible` members of the feasible set.
    pub fn view_layers(&self, frame: &Frame, max_feasible: usize) -> AiView {
        let out = |p: Vec2| {
            let v = frame.pos_out(p);
            [v.x, v.y]
        };
        let shown = &self.shown;
        let params = self.config.ball_params();
        let decision = shown.decision.as_ref().map(|(_, ball, d)| {
            let (kind, to, receiver, chip, speed, dir) = match *d {
                Decision::Shoot { point, speed } => {
                    ("shoot", point, None, false, speed, point - *ball)
                }
                Decision::Pass {
                    receiver,
                    point,
                    kick,
                } => (
                    "pass",
                    point,
                    Some(receiver),
                    kick.kick.mode == KickMode::Chip,
                    kick.kick.speed,
                    kick.dir,
                ),
                Decision::Clear { dir, speed } => {
                    ("clear", *ball + unit(dir) * 2.0, None, true, speed, dir)
                }
                Decision::Hold { dir } => ("hold", *ball + unit(dir) * 0.5, None, false, 0.0, dir),
            };
            let path = if speed > 0.0 {
                kick_path(
                    &params,
                    frame.pos_out(*ball),
                    frame.vel_out(dir),
                    speed,
                    chip,
                )
            } else {
                Vec::new()
            };
            DecisionView {
                kind: kind.into(),
                from: out(*ball),
                to: out(to),
                receiver,
                chip,
                speed,
                path,
            }
        });
        let feasible = self
            .planner
            .feasible()
            .filter(|f| (shown.time - f.time).abs() <= FEASIBLE_SHOWN_FOR)
            .map(|f| {
                f.points
                    .iter()
                    .take(max_feasible)
                    .map(|p| FeasibleView {
                        pos: out(p.point),
                        chip: p.chip,
                        receiver: p.receiver,
                        score: (p.score * 1000.0).round() / 1000.0,
                    })
                    .collect()
            })
            .unwrap_or_default();
        let (vmax, amax) = (self.config.robot.vel_max, self.config.robot.acc_max);
        let robots = shown
            .commands
            .iter()
            .map(|(id, pos, vel, cmd_vel)| {
                let (role, target) = self
                    .roles
                    .iter()
                    .find(|r| r.0 == *id)
                    .map_or(("—".to_string(), *pos), |r| (r.1.clone(), r.2));
                let v = frame.vel_out(*cmd_vel);
                RoleView {
                    id: *id,
                    role,
                    target: out(target),
                    path: planned_path(*pos, *vel, target, vmax, amax)
                        .into_iter()
                        .map(out)
                        .collect(),
                    cmd_vel: [v.x, v.y],
                }
            })
            .collect();
        AiView {
            team: Some(frame.color),
            situation: shown.situation.clone(),
            leader: shown
                .decision
                .as_ref()
                .map(|d| d.0)
                .or_else(|| self.roles.iter().find(|r| r.1 == "leader").map(|r| r.0)),
            decision,
            feasible,
            robots,
        }
    }
}

/// Points along the time-optimal (bang-bang) way from the robot's state to its target, as the
/// motion planner starts it when nothing is in the way (round obstacles it detours).
fn planned_path(pos: Vec2, vel: Vec2, target: Vec2, vmax: f32, amax: f32) -> Vec<Vec2> {
    const POINTS: usize = 12;
    if (target - pos).norm() < 0.02 {
        return Vec::new();
    }
    let traj = Traj2d::plan(pos, vel, target, vmax, amax);
    let d = traj.duration();
    if !d.is_finite() {
        return vec![pos, target];
    }
    (0..=POINTS)
        .map(|i| traj.pos(d * i as f32 / POINTS as f32))
        .collect()
}
