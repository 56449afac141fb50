//! Our AI as a team of the embedded simulator: referee state machine + `Team`.

use super::{Context, Team};
use crate::command::Commands;
use crate::config::{Config, TeamColor};
use crate::proto::Referee;
use crate::sim::team::TeamAi;
use crate::world::World;
use crate::world::game::GameTracker;

/// `ai::Team` behind the simulator's `TeamAi` interface. The world comes in our normalized
/// frame already; the raw referee message goes through the same `GameTracker` as in `run`.
pub struct SimTeam {
    team: Team,
    game: GameTracker,
    name: String,
}

impl SimTeam {
    pub fn new(color: TeamColor, config: &Config) -> Self {
        Self::with_team(color, config, "ai", Team::new)
    }

    /// With the team built by `make` from the config (our colour set), e.g. another scorer.
    pub fn with_team(
        color: TeamColor,
        config: &Config,
        name: &str,
        make: impl FnOnce(&Config) -> Team,
    ) -> Self {
        let mut config = config.clone();
        config.team.color = color;
        Self {
            team: make(&config),
            game: GameTracker::new(&config),
            name: name.into(),
        }
    }
}

impl SimTeam {
    /// See [`Team::wait_for_sweep`].
    pub fn wait_for_sweep(&mut self) {
        self.team.wait_for_sweep();
    }
}

impl TeamAi for SimTeam {
    fn tick(&mut self, world: &World, referee: &Referee) -> Commands {
        self.game.push_referee(referee);
        self.game.push_ball(world.ball.map(|b| b.pos));
        let ctx = Context::from_game(self.game.game());
        self.team
            .set_designated(self.game.game().designated_position);
        self.team.tick(world, &ctx)
    }

    fn can_place_ball(&self) -> bool {
        true
    }

    fn name(&self) -> &str {
        &self.name
    }

    fn view_layers(
        &self,
        frame: &crate::world::Frame,
        max_feasible: usize,
    ) -> Option<crate::view::frame::AiView> {
        Some(self.team.view_layers(frame, max_feasible))
    }
}
