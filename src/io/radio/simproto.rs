//! The league's simulation protocol (`RobotControl` to 10301 blue / 10302 yellow).

use super::{KickLatch, to_local};
use crate::command::Commands;
use crate::config::KickMode;
use crate::proto::{
    MoveLocalVelocity, RobotCommand as SimRobotCommand, RobotControl, RobotMoveCommand,
    robot_move_command,
};
use prost::Message;

/// Builds `RobotControl` messages from our commands.
pub struct SimProtoEncoder {
    chip_angle_deg: f32,
    dribbler_max_rpm: f32,
    latch: KickLatch,
}

impl SimProtoEncoder {
    /// `kick_rearm`: see `KickLatch`.
    pub fn new(chip_angle_deg: f32, dribbler_max_rpm: f32, kick_rearm: f64) -> Self {
        Self {
            chip_angle_deg,
            dribbler_max_rpm,
            latch: KickLatch::new(kick_rearm),
        }
    }

    pub fn control(
        &mut self,
        commands: &Commands,
        now: f64,
        orientation: impl Fn(u32) -> Option<f32>,
    ) -> RobotControl {
        let robot_commands = commands
            .robots
            .iter()
            .map(|cmd| {
                let local = to_local(cmd, orientation(cmd.id).unwrap_or(0.0));
                let kick = self.latch.filter(cmd.id, cmd.kick, now);
                SimRobotCommand {
                    id: cmd.id,
                    move_command: Some(RobotMoveCommand {
                        command: Some(robot_move_command::Command::LocalVelocity(
                            MoveLocalVelocity {
                                forward: local.forward,
                                left: local.left,
                                angular: local.angular,
                            },
                        )),
                    }),
                    kick_speed: Some(kick.map_or(0.0, |k| k.speed)),
                    kick_angle: Some(match kick {
                        Some(k) if k.mode == KickMode::Chip => self.chip_angle_deg,
                        _ => 0.0,
                    }),
                    dribbler_speed: Some(cmd.dribbler.clamp(0.0, 1.0) * self.dribbler_max_rpm),
                }
            })
            .collect();
        RobotControl { robot_commands }
    }

    pub fn encode(
        &mut self,
        commands: &Commands,
        now: f64,
        orientation: impl Fn(u32) -> Option<f32>,
    ) -> Vec<u8> {
        self.control(commands, now, orientation).encode_to_vec()
    }
}

/// The empty `RobotControl` for the other team's port: grSim's keep-alive watchdog has the
/// teams swapped (blue robots are kept alive by traffic to the yellow port).
pub fn keep_alive() -> Vec<u8> {
    RobotControl::default().encode_to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::command::{Kick, RobotCommand};
    use crate::geometry::Vec2;

    #[test]
    fn local_velocity_kick_angle_and_dribbler() {
        let mut enc = SimProtoEncoder::new(45.0, 1000.0, 0.25);
        let mut cmd = RobotCommand::stop(5);
        cmd.vel = Vec2::new(2.0, 0.0);
        cmd.dribbler = 0.5;
        cmd.kick = Some(Kick {
            mode: KickMode::Chip,
            speed: 3.0,
        });
        let rc = enc.control(&Commands { robots: vec![cmd] }, 0.0, |_| Some(0.0));
        let bytes = rc.encode_to_vec();
        let back = RobotControl::decode(bytes.as_slice()).unwrap();
        let c = &back.robot_commands[0];
        assert_eq!(c.kick_speed, Some(3.0));
        assert_eq!(c.kick_angle, Some(45.0));
        assert_eq!(c.dribbler_speed, Some(500.0));
        match c.move_command.as_ref().unwrap().command.as_ref().unwrap() {
            robot_move_command::Command::LocalVelocity(v) => {
                assert_eq!((v.forward, v.left), (2.0, 0.0))
            }
            other => panic!("unexpected {other:?}"),
        }
        assert!(
            keep_alive().is_empty(),
            "an empty message is zero bytes on the wire"
        );
    }
}
