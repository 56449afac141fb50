//! grSim's legacy command packet (`grSim_Packet` to UDP 20011).

use super::{KickLatch, to_local};
use crate::command::Commands;
use crate::config::{KickMode, TeamColor};
use crate::proto::{GrSimCommands, GrSimPacket, GrSimRobotCommand};
use prost::Message;

/// Builds grSim packets from our commands, one per frame.
pub struct GrSimEncoder {
    color: TeamColor,
    chip_angle: f32,
    latch: KickLatch,
}

impl GrSimEncoder {
    /// `chip_angle_deg` splits a chip's speed into grSim's kickspeedx (horizontal) and
    /// kickspeedz (vertical).
    /// `kick_rearm`: see `KickLatch`.
    pub fn new(color: TeamColor, chip_angle_deg: f32, kick_rearm: f64) -> Self {
        Self {
            color,
            chip_angle: chip_angle_deg.to_radians(),
            latch: KickLatch::new(kick_rearm),
        }
    }

    /// The packet for this frame. `orientation(id)` gives each robot's heading in the same
    /// normalized frame as the commands (robots we have not seen get 0).
    pub fn packet(
        &mut self,
        commands: &Commands,
        now: f64,
        orientation: impl Fn(u32) -> Option<f32>,
    ) -> GrSimPacket {
        let robot_commands = commands
            .robots
            .iter()
            .map(|cmd| {
                let local = to_local(cmd, orientation(cmd.id).unwrap_or(0.0));
                let (kickspeedx, kickspeedz) = match self.latch.filter(cmd.id, cmd.kick, now) {
                    None => (0.0, 0.0),
                    Some(k) => match k.mode {
                        KickMode::Flat => (k.speed, 0.0),
                        KickMode::Chip => (
                            k.speed * self.chip_angle.cos(),
                            k.speed * self.chip_angle.sin(),
                        ),
                    },
                };
                GrSimRobotCommand {
                    id: cmd.id,
                    kickspeedx,
                    kickspeedz,
                    veltangent: local.forward,
                    velnormal: local.left,
                    velangular: local.angular,
                    spinner: cmd.dribbler > 0.0,
                    wheelsspeed: false,
                    ..Default::default()
                }
            })
            .collect();
        GrSimPacket {
            commands: Some(GrSimCommands {
                timestamp: now,
                isteamyellow: self.color == TeamColor::Yellow,
                robot_commands,
            }),
            replacement: None,
        }
    }

    pub fn encode(
        &mut self,
        commands: &Commands,
        now: f64,
        orientation: impl Fn(u32) -> Option<f32>,
    ) -> Vec<u8> {
        self.packet(commands, now, orientation).encode_to_vec()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::command::{Kick, RobotCommand};
    use crate::geometry::Vec2;

    #[test]
    fn velocities_go_out_in_the_robot_frame_and_chips_are_split() {
        let mut enc = GrSimEncoder::new(TeamColor::Yellow, 45.0, 0.25);
        let mut cmd = RobotCommand::stop(3);
        cmd.vel = Vec2::new(0.0, 1.0);
        cmd.angular = 2.0;
        cmd.kick = Some(Kick {
            mode: KickMode::Chip,
            speed: 2.0,
        });
        let cmds = Commands { robots: vec![cmd] };
        let p = enc.packet(&cmds, 1.5, |_| Some(std::f32::consts::FRAC_PI_2));
        let c = p.commands.unwrap();
        assert!(c.isteamyellow);
        let r = &c.robot_commands[0];
        assert_eq!(r.id, 3);
        assert!((r.veltangent - 1.0).abs() < 1e-6 && r.velnormal.abs() < 1e-6);
        assert_eq!(r.velangular, 2.0);
        assert!((r.kickspeedx - 2.0f32.sqrt()).abs() < 1e-5);
        assert!((r.kickspeedz - 2.0f32.sqrt()).abs() < 1e-5);
        // Same request next frame: the kick is not repeated.
        let p = enc.packet(&cmds, 1.5 + 1.0 / 60.0, |_| Some(0.0));
        assert_eq!(p.commands.unwrap().robot_commands[0].kickspeedx, 0.0);
    }
}
