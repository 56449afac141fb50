//! The world model: where everything is and how it moves (`World`), in SI units and in our
//! normalized frame (our goal at −x, we are the team in `Config`).
//!
//! The tracker (`tracker.rs`) builds `World` from vision; the referee state machine
//! (`game.rs`) builds `Game`. The simulator and tests may build `World` directly.

pub mod filter;
pub mod frame;
pub mod game;
pub mod kick;
pub mod tracker;

pub use frame::Frame;
pub use game::{Game, GameState, GameTracker, Owner};
pub use kick::KickEvent;
pub use tracker::Tracker;

use crate::geometry::{Field, Vec2};

/// One robot as the tracker sees it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Robot {
    pub id: u32,
    pub pos: Vec2,
    pub vel: Vec2,
    /// Heading (rad, in (−π, π]), 0 = facing +x.
    pub orientation: f32,
    pub angular_vel: f32,
}

impl Robot {
    pub fn at_rest(id: u32, pos: Vec2, orientation: f32) -> Self {
        Self {
            id,
            pos,
            vel: Vec2::zeros(),
            orientation,
            angular_vel: 0.0,
        }
    }
}

/// The ball as the tracker sees it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Ball {
    pub pos: Vec2,
    pub vel: Vec2,
    /// Height above the ground (m), 0 when the source gives none.
    pub z: f32,
    /// Whether the ball is still sliding (true right after a kick) or already rolling: the
    /// two-phase model needs it to predict from a mid-flight state.
    pub sliding: bool,
}

impl Ball {
    pub fn at_rest(pos: Vec2) -> Self {
        Self {
            pos,
            vel: Vec2::zeros(),
            z: 0.0,
            sliding: false,
        }
    }
}

/// Everything that moves, at one instant.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct World {
    /// Time of this state (s, the vision source's clock).
    pub time: f64,
    pub field: Field,
    /// `None` when the ball has not been seen for longer than the tracker's timeout.
    pub ball: Option<Ball>,
    /// Our robots, sorted by id.
    pub ours: Vec<Robot>,
    /// The opponents, sorted by id.
    pub theirs: Vec<Robot>,
}

impl World {
    pub fn empty(field: Field) -> Self {
        Self {
            time: 0.0,
            field,
            ball: None,
            ours: Vec::new(),
            theirs: Vec::new(),
        }
    }

    pub fn our_robot(&self, id: u32) -> Option<&Robot> {
        self.ours.iter().find(|r| r.id == id)
    }

    pub fn their_robot(&self, id: u32) -> Option<&Robot> {
        self.theirs.iter().find(|r| r.id == id)
    }
}
