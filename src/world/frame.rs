//! The one place where coordinates cross the edge of the core: vision millimetres become metres,
//! and the field is turned so that our goal is at −x. Both directions live here, so the radio
//! can turn commands back with the same `Frame` the tracker used.
//!
//! Turning the field is a rotation by π about the centre (x → −x, y → −y, θ → θ + π), not a
//! mirror: handedness is kept, so counter-clockwise stays counter-clockwise and angular
//! velocities need no sign change.

use crate::config::{SideChoice, TeamColor, TeamConfig};
use crate::geometry::Vec2;
use std::f32::consts::PI;

/// Millimetres (vision, referee) to metres.
pub const MM: f32 = 0.001;

/// Converts a vision/referee point in mm to metres in the vision frame (no flip).
pub fn mm_to_m(x_mm: f32, y_mm: f32) -> Vec2 {
    Vec2::new(x_mm * MM, y_mm * MM)
}

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f32) -> f32 {
    if !a.is_finite() {
        return 0.0;
    }
    let mut r = a % (2.0 * PI);
    if r <= -PI {
        r += 2.0 * PI;
    } else if r > PI {
        r -= 2.0 * PI;
    }
    r
}

/// Which team we are and whether the field is turned: everything needed to go between the
/// vision frame (SI, as the cameras see it) and our normalized frame (our goal at −x).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Frame {
    pub color: TeamColor,
    /// True when we defend the +x half in vision coordinates: everything is turned by π.
    pub flip: bool,
}

impl Frame {
    pub fn new(color: TeamColor, flip: bool) -> Self {
        Self { color, flip }
    }

    /// Our side from config, with the referee's `blue_team_on_positive_half` taking over when
    /// `side = "referee"` and the referee has said (else −x).
    pub fn resolve(team: &TeamConfig, blue_team_on_positive_half: Option<bool>) -> Self {
        let flip = match team.side {
            SideChoice::Negative => false,
            SideChoice::Positive => true,
            SideChoice::Referee => match blue_team_on_positive_half {
                Some(blue_positive) => blue_positive == (team.color == TeamColor::Blue),
                None => false,
            },
        };
        Self {
            color: team.color,
            flip,
        }
    }

    fn sign(&self) -> f32 {
        if self.flip { -1.0 } else { 1.0 }
    }

    /// Vision-frame point (m) to normalized.
    pub fn pos_in(&self, p: Vec2) -> Vec2 {
        p * self.sign()
    }
    /// Normalized point to the vision frame (m).
    pub fn pos_out(&self, p: Vec2) -> Vec2 {
        p * self.sign()
    }
    /// Vision-frame velocity to normalized (a rotation by π flips both components).
    pub fn vel_in(&self, v: Vec2) -> Vec2 {
        v * self.sign()
    }
    /// Normalized velocity to the vision frame.
    pub fn vel_out(&self, v: Vec2) -> Vec2 {
        v * self.sign()
    }
    /// Vision-frame heading to normalized, in (−π, π].
    pub fn angle_in(&self, a: f32) -> f32 {
        if self.flip {
            wrap_angle(a + PI)
        } else {
            wrap_angle(a)
        }
    }
    /// Normalized heading to the vision frame, in (−π, π].
    pub fn angle_out(&self, a: f32) -> f32 {
        self.angle_in(a)
    }
    /// A vision/referee point in mm straight to normalized metres.
    pub fn mm_in(&self, x_mm: f32, y_mm: f32) -> Vec2 {
        self.pos_in(mm_to_m(x_mm, y_mm))
    }
    /// A normalized point to vision millimetres (for senders that speak mm).
    pub fn mm_out(&self, p: Vec2) -> (f32, f32) {
        let v = self.pos_out(p);
        (v.x / MM, v.y / MM)
    }
    /// Whether a team colour is ours.
    pub fn is_ours(&self, color: TeamColor) -> bool {
        color == self.color
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flip_round_trips_and_keeps_handedness() {
        let f = Frame::new(TeamColor::Yellow, true);
        let p = Vec2::new(1.5, -0.25);
        assert_eq!(f.pos_in(p), Vec2::new(-1.5, 0.25));
        assert_eq!(f.pos_out(f.pos_in(p)), p);
        assert!((f.angle_in(0.0) - PI).abs() < 1e-6);
        assert!((f.angle_out(f.angle_in(0.3)) - 0.3).abs() < 1e-6);
        // A robot at +x facing −x (towards the centre) is, after the flip, at −x facing +x.
        assert!(f.angle_in(PI).abs() < 1e-6);
        let n = Frame::new(TeamColor::Blue, false);
        assert_eq!(n.mm_in(1000.0, -500.0), Vec2::new(1.0, -0.5));
        let (x, y) = f.mm_out(Vec2::new(1.0, 2.0));
        assert!((x + 1000.0).abs() < 1e-3 && (y + 2000.0).abs() < 1e-3);
    }

    #[test]
    fn side_from_config_or_referee() {
        let mut team = TeamConfig {
            color: TeamColor::Blue,
            side: SideChoice::Referee,
            ..Default::default()
        };
        assert!(!Frame::resolve(&team, None).flip);
        assert!(Frame::resolve(&team, Some(true)).flip);
        assert!(!Frame::resolve(&team, Some(false)).flip);
        team.color = TeamColor::Yellow;
        assert!(!Frame::resolve(&team, Some(true)).flip);
        assert!(Frame::resolve(&team, Some(false)).flip);
        team.side = SideChoice::Positive;
        assert!(Frame::resolve(&team, Some(true)).flip);
        team.side = SideChoice::Negative;
        assert!(!Frame::resolve(&team, Some(false)).flip);
    }

    #[test]
    fn wrap() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-5);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-5);
        assert!((wrap_angle(0.5 + 4.0 * PI) - 0.5).abs() < 1e-5);
        assert_eq!(wrap_angle(f32::NAN), 0.0);
    }
}
