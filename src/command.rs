//! What the AI asks of each robot: the one type between `ai::tick` and every radio backend
//! (grSim, simulation protocol, serial bridge, embedded simulator).

use crate::config::KickMode;
use crate::geometry::Vec2;

/// A kick to fire when the ball is at the kicker. Backends send it once and then clear it
/// (grSim kicks again, weaker, when a kick is repeated while the robot touches the ball).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Kick {
    pub mode: KickMode,
    /// Ball speed wanted (m/s); for a chip, along the chip angle.
    pub speed: f32,
}

/// One robot's command for this frame.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct RobotCommand {
    pub id: u32,
    /// Wanted velocity in our normalized field frame (m/s); backends turn it into the robot's
    /// own frame with its orientation.
    pub vel: Vec2,
    /// Wanted angular velocity (rad/s, counter-clockwise).
    pub angular: f32,
    pub kick: Option<Kick>,
    /// Dribbler power in [0, 1].
    pub dribbler: f32,
}

impl RobotCommand {
    /// Stand still, kicker and dribbler off.
    pub fn stop(id: u32) -> Self {
        Self {
            id,
            vel: Vec2::zeros(),
            angular: 0.0,
            kick: None,
            dribbler: 0.0,
        }
    }
}

/// All commands of one frame, for our team.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Commands {
    pub robots: Vec<RobotCommand>,
}

impl Commands {
    /// The commands as a kicker takes them: each kick's wanted ball speed divided by the
    /// kicker's efficiency (`kick.efficiency`, the fraction of the commanded speed the ball
    /// leaves with). The AI and the models speak ball speeds; the radio and the simulated
    /// robots get this.
    pub fn with_kicker_speeds(&self, efficiency: f32) -> Self {
        let mut out = self.clone();
        for r in &mut out.robots {
            if let Some(k) = &mut r.kick {
                k.speed /= efficiency;
            }
        }
        out
    }

    /// Every robot stopped: HALT, or vision lost.
    pub fn stop_all(ids: impl IntoIterator<Item = u32>) -> Self {
        Self {
            robots: ids.into_iter().map(RobotCommand::stop).collect(),
        }
    }
}
