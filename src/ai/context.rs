//! From the referee state machine's `Game` to the AI's `Context`.

use super::{Context, Situation};
use crate::config::Config;
use crate::world::game::{Game, GameState, Owner};

impl Context {
    /// What the plays need from the referee state.
    pub fn from_game(game: &Game) -> Self {
        let ours = |o: Owner| o == Owner::Ours;
        let situation = match game.state {
            GameState::Halt => Situation::Halt,
            GameState::Stop => Situation::Stop,
            GameState::Timeout(_) => Situation::Timeout,
            GameState::KickoffPrepare(o) => Situation::KickoffPrepare { ours: ours(o) },
            GameState::Kickoff(o) => Situation::Kickoff { ours: ours(o) },
            GameState::PenaltyPrepare(o) => Situation::PenaltyPrepare { ours: ours(o) },
            GameState::Penalty(o) => Situation::Penalty { ours: ours(o) },
            GameState::FreeKick(o) => Situation::FreeKick { ours: ours(o) },
            GameState::BallPlacement(o) => match game.designated_position {
                Some(target) => Situation::Placement {
                    ours: ours(o),
                    target,
                },
                // A placement without a target cannot be done: behave as in STOP.
                None => Situation::Stop,
            },
            GameState::Running => Situation::Running,
        };
        Context {
            situation,
            goalie: game.our_keeper,
            max_robots: game.max_allowed_bots as usize,
        }
    }

    /// No referee: free play (tests, the field without a game controller).
    pub fn free_play(config: &Config) -> Self {
        Context {
            situation: Situation::Running,
            goalie: 0,
            max_robots: config.field.max_robots as usize,
        }
    }
}
