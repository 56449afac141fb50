//! Radio backends: turn our `Commands` into what a simulator or real robots understand.
//!
//! The encoders here are pure (bytes in, bytes out) so they are tested without sockets; the
//! live loop owns the sockets and the serial port. Velocities arrive in our normalized field
//! frame together with each robot's normalized orientation; the robot-frame velocity that every
//! backend sends is invariant under the side flip, so no backend needs to know our side.

pub mod grsim;
pub mod serial;
pub mod simproto;

use crate::command::{Kick, RobotCommand};
use crate::geometry::Vec2;

/// A robot's wanted velocity in its own frame: forward (x), left (y), angular.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalVelocity {
    pub forward: f32,
    pub left: f32,
    pub angular: f32,
}

/// Rotates a field-frame velocity into the frame of a robot facing `orientation`.
pub fn to_local(cmd: &RobotCommand, orientation: f32) -> LocalVelocity {
    let (s, c) = orientation.sin_cos();
    let v: Vec2 = cmd.vel;
    LocalVelocity {
        forward: c * v.x + s * v.y,
        left: -s * v.x + c * v.y,
        angular: cmd.angular,
    }
}

/// Default of `radio.kick_rearm` (s): three frames at 60 Hz.
pub const KICK_REARM: f64 = 0.05;

/// Sends each kick request once, then holds it off: grSim (and real kickers) fire again, weaker,
/// when a kick stays set while the ball still touches the robot. A request re-arms after a frame
/// without one, or after `rearm_after` seconds of continuous requests: grSim kicks only if the
/// ball touches the kicker in the step the command arrives, so a request sent a frame before the
/// ball got there is lost, and a long hold-off (0.25 s once) let the robot push the ball off its
/// kicker before the retry.
#[derive(Clone, Debug)]
pub struct KickLatch {
    rearm_after: f64,
    /// Per robot id: when the last kick was let through while the request stayed set.
    fired_at: [Option<f64>; 32],
}

impl KickLatch {
    pub fn new(rearm_after: f64) -> Self {
        Self {
            rearm_after,
            fired_at: [None; 32],
        }
    }

    /// The kick to send now for robot `id`, given what the AI asks at time `now` (s).
    pub fn filter(&mut self, id: u32, requested: Option<Kick>, now: f64) -> Option<Kick> {
        let Some(slot) = self.fired_at.get_mut(id as usize) else {
            return None;
        };
        match requested {
            None => {
                *slot = None;
                None
            }
            Some(kick) => match *slot {
                Some(t) if now - t < self.rearm_after => None,
                _ => {
                    *slot = Some(now);
                    Some(kick)
                }
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::KickMode;

    #[test]
    fn local_velocity_is_rotated_into_the_robot_frame() {
        let mut cmd = RobotCommand::stop(1);
        cmd.vel = Vec2::new(1.0, 0.0);
        let l = to_local(&cmd, std::f32::consts::FRAC_PI_2);
        assert!(
            (l.forward - 0.0).abs() < 1e-6 && (l.left + 1.0).abs() < 1e-6,
            "{l:?}"
        );
        // Invariant under the side flip: both the velocity and the heading turn by pi.
        cmd.vel = Vec2::new(0.3, -0.7);
        let a = to_local(&cmd, 0.4);
        cmd.vel = -cmd.vel;
        let b = to_local(&cmd, 0.4 + std::f32::consts::PI);
        assert!((a.forward - b.forward).abs() < 1e-5 && (a.left - b.left).abs() < 1e-5);
    }

    #[test]
    fn a_kick_is_sent_once_then_rearmed() {
        let kick = Some(Kick {
            mode: KickMode::Flat,
            speed: 3.0,
        });
        let mut latch = KickLatch::new(0.25);
        assert_eq!(latch.filter(2, kick, 0.0), kick);
        assert_eq!(latch.filter(2, kick, 1.0 / 60.0), None);
        assert_eq!(latch.filter(2, kick, 0.1), None);
        assert_eq!(latch.filter(2, kick, 0.3), kick, "re-armed after 0.25 s");
        assert_eq!(latch.filter(2, None, 0.32), None);
        assert_eq!(
            latch.filter(2, kick, 0.34),
            kick,
            "re-armed by a frame without a request"
        );
        assert_eq!(
            latch.filter(99, kick, 0.0),
            None,
            "ids beyond the table are refused"
        );
    }
}
