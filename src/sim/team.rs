//! The interface between a team AI and the simulator, and the registry of team AIs.
//!
//! A team sees the world in its own normalized frame (its goal at −x, its robots in `ours`)
//! and the referee message as any team gets it from the game controller; it answers with
//! `Commands` whose velocities are in that same normalized frame. The match runner converts
//! frames both ways, so a team cannot tell which colour or half it plays.

use super::baseline::BaselineAi;
use super::world::{RobotInput, SimRobot, SimWorld};
use crate::command::Commands;
use crate::config::{Config, TeamColor};
use crate::proto::Referee;
use crate::world::{Ball, Robot, World};

/// A team AI the simulator can play (and `run`, over the network: hence `Send`).
pub trait TeamAi: Send {
    /// One decision per vision frame.
    fn tick(&mut self, world: &World, referee: &Referee) -> Commands;

    /// Whether the team places the ball itself on BALL_PLACEMENT (else the simulator does).
    fn can_place_ball(&self) -> bool {
        false
    }

    fn name(&self) -> &str;

    /// The AI's layers for the viewer (`view::`), in the vision frame of `frame` (the frame
    /// its worlds come in). Only our own AI has them.
    fn view_layers(
        &self,
        frame: &crate::world::Frame,
        max_feasible: usize,
    ) -> Option<crate::view::frame::AiView> {
        let _ = (frame, max_feasible);
        None
    }
}

/// Builds a team AI by name: "baseline", or "ai" (the project's AI where it is registered;
/// until then the baseline stands in, with a note on stderr).
pub fn create(name: &str, color: TeamColor, config: &Config) -> Result<Box<dyn TeamAi>, String> {
    match name {
        "baseline" => Ok(Box::new(BaselineAi::new(color, config))),
        "press" => Ok(Box::new(super::opponents::press::PressAi::new(
            color, config,
        ))),
        "zone" => Ok(Box::new(super::opponents::zone::ZoneAi::new(color, config))),
        "idle" => Ok(Box::new(super::opponents::idle::IdleAi)),
        "ai" => Ok(ai_team(color, config)),
        other => Err(format!(
            "unknown team AI `{other}` (known: ai, baseline, press, zone, idle)"
        )),
    }
}

/// The project's AI (`ai::Team` with the referee state machine).
fn ai_team(color: TeamColor, config: &Config) -> Box<dyn TeamAi> {
    Box::new(crate::ai::sim_team::SimTeam::new(color, config))
}

/// Global → team frame: a half turn when the team defends the +x half.
pub fn flip(positive_half: bool) -> f32 {
    if positive_half { -1.0 } else { 1.0 }
}

fn robot_view(r: &SimRobot, s: f32) -> Robot {
    let orientation = if s < 0.0 {
        super::world::wrap_angle(r.orientation + std::f32::consts::PI)
    } else {
        r.orientation
    };
    Robot {
        id: r.id,
        pos: r.pos * s,
        vel: r.vel * s,
        orientation,
        angular_vel: r.angular_vel,
    }
}

/// The ground truth as `team` sees it (normalized frame).
pub fn team_view(sim: &SimWorld, team: TeamColor, positive_half: bool) -> World {
    let s = flip(positive_half);
    let b = &sim.ball;
    let ball = Ball {
        pos: b.pos * s,
        vel: b.vel * s,
        z: b.z,
        sliding: b.is_sliding(),
    };
    let mut world = World::empty(sim.field);
    world.time = sim.time;
    world.ball = Some(ball);
    for r in sim.robots.iter().filter(|r| r.present) {
        if r.team == team {
            world.ours.push(robot_view(r, s));
        } else {
            world.theirs.push(robot_view(r, s));
        }
    }
    world
}

/// Applies a team's commands (normalized frame) to its robots; robots without a command stop,
/// as in grSim.
pub fn apply_commands(
    sim: &mut SimWorld,
    team: TeamColor,
    positive_half: bool,
    commands: &Commands,
) {
    let s = flip(positive_half);
    for r in sim.robots.iter_mut().filter(|r| r.team == team) {
        r.input = RobotInput::default();
    }
    for c in &commands.robots {
        let input = RobotInput {
            vel: c.vel * s,
            angular: c.angular,
            kick: c.kick,
            dribbler: c.dribbler.clamp(0.0, 1.0),
        };
        sim.set_input(team, c.id, input);
    }
}
