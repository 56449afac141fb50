//! `idle`: a team that sends no commands, as a team AI that is not running (grSim and our
//! simulator stop a robot without commands). The opponent of the "scores against a still team"
//! checks, in the embedded simulator and over the network.

use crate::command::Commands;
use crate::proto::Referee;
use crate::sim::team::TeamAi;
use crate::world::World;

pub struct IdleAi;

impl TeamAi for IdleAi {
    fn tick(&mut self, _world: &World, _referee: &Referee) -> Commands {
        Commands::default()
    }

    fn name(&self) -> &str {
        "idle"
    }
}
