//! The action grid A = {⟨c, θ, v⟩}: kick mode × direction × speed, from `[pass]` and `[kick]`.
//!
//! Actions are numbered mode-major, then direction, then speed, so that the 16 speeds of one
//! direction are neighbours (the fast path reuses the previous speed's interceptors as its first
//! guess) and the GPU's per-action buffers are laid out the same way.

use crate::config::{Config, KickMode};
use crate::geometry::Vec2;

/// One kick: mode, unit direction and speed (flat: ball speed; chip: speed along the chip angle).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Action {
    pub mode: KickMode,
    /// Index into the directions (θ = 2π · index / directions).
    pub dir_index: u32,
    /// Index into the speeds.
    pub speed_index: u32,
    /// Direction angle (rad, in [0, 2π)).
    pub angle: f32,
    /// Unit vector of the direction.
    #[serde(skip)]
    pub dir: Vec2,
    /// Kick speed (m/s).
    pub speed: f32,
}

/// All actions of a sweep, in the fixed order described in the module doc.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionGrid {
    pub modes: Vec<KickMode>,
    pub directions: u32,
    pub speeds: u32,
    actions: Vec<Action>,
}

/// `n` speeds evenly from `min` to `max` (both included; one speed is `max`).
pub fn speeds_between(min: f32, max: f32, n: u32) -> Vec<f32> {
    if n <= 1 {
        return vec![max];
    }
    (0..n)
        .map(|j| min + (max - min) * j as f32 / (n - 1) as f32)
        .collect()
}

impl ActionGrid {
    pub fn from_config(config: &Config) -> Self {
        let p = &config.pass;
        Self::new(
            &p.modes,
            p.directions,
            p.speeds,
            config.kick.min_speed,
            config.kick.flat_max_speed,
            config.kick.chip_max_speed,
        )
    }

    /// The grid with explicit sizes and speed limits.
    pub fn new(
        modes: &[KickMode],
        directions: u32,
        speeds: u32,
        min_speed: f32,
        flat_max: f32,
        chip_max: f32,
    ) -> Self {
        let mut actions = Vec::with_capacity(modes.len() * (directions * speeds) as usize);
        for &mode in modes {
            let max = match mode {
                KickMode::Flat => flat_max,
                KickMode::Chip => chip_max,
            };
            let vs = speeds_between(min_speed, max, speeds);
            for d in 0..directions {
                let angle = std::f32::consts::TAU * d as f32 / directions as f32;
                let dir = Vec2::new(angle.cos(), angle.sin());
                for (s, &speed) in vs.iter().enumerate() {
                    actions.push(Action {
                        mode,
                        dir_index: d,
                        speed_index: s as u32,
                        angle,
                        dir,
                        speed,
                    });
                }
            }
        }
        Self {
            modes: modes.to_vec(),
            directions,
            speeds,
            actions,
        }
    }

    pub fn actions(&self) -> &[Action] {
        &self.actions
    }

    pub fn len(&self) -> usize {
        self.actions.len()
    }

    pub fn is_empty(&self) -> bool {
        self.actions.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_grid_is_2_x_128_x_16_with_the_kick_limits() {
        let g = ActionGrid::from_config(&Config::default());
        assert_eq!(g.len(), 2 * 128 * 16);
        let a = g.actions();
        assert_eq!(a[0].mode, KickMode::Flat);
        assert_eq!(a[0].speed, 0.5);
        assert!((a[15].speed - 6.5).abs() < 1e-6);
        assert_eq!(a[16].dir_index, 1);
        assert!((a[16].angle - std::f32::consts::TAU / 128.0).abs() < 1e-6);
        let chip = &a[128 * 16..];
        assert!(chip.iter().all(|x| x.mode == KickMode::Chip));
        assert!((chip[15].speed - 5.0).abs() < 1e-6);
        assert!(a.iter().all(|x| (x.dir.norm() - 1.0).abs() < 1e-6));
    }
}
