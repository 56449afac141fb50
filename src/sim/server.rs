//! The simulator as a network server that speaks grSim's protocols, so any team AI that runs
//! against grSim runs against this: vision multicast out, grSim commands in (robot status
//! back), the simulation protocol (robot control per team, simulator control), and optionally
//! our own game controller's referee messages.
//!
//! One thread, non-blocking std sockets: each tick drains every input socket, applies what
//! came, steps the physics and sends the frame. Bad datagrams are counted and skipped.

use super::referee::{GameController, RefAction};
use super::shapes::rotate;
use super::vision::VisionSim;
use super::world::{RobotInput, SimWorld, WorldEvent, robots_per_team};
use crate::command::Kick;
use crate::config::{Config, KickMode, TeamColor};
use crate::geometry::Vec2;
use crate::io::decode::{decode_grsim_packet, decode_robot_control, decode_simulator_command};
use crate::io::multicast::{Endpoint, sender_std};
use crate::proto::{
    GrSimPacket, RobotCommand as SimRobotCommand, RobotControlResponse, RobotFeedback, RobotStatus,
    RobotsStatus, SimulatorCommand, SimulatorResponse, robot_move_command,
};
use anyhow::Context as _;
use prost::Message;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// A command older than this is dropped (the robot stops), like grSim's per-frame reset but
/// tolerant of a client's timing jitter.
const COMMAND_TIMEOUT: f64 = 0.1;

/// Where the server listens and sends.
#[derive(Clone, Debug, PartialEq)]
pub struct ServerOptions {
    pub vision: Endpoint,
    /// Referee multicast, when our game controller runs.
    pub referee: Option<Endpoint>,
    /// Address the command sockets bind to: `network.interface` (loopback by default), so only
    /// this machine can move robots unless the user opens it deliberately.
    pub bind: Ipv4Addr,
    pub grsim_command_port: u16,
    pub status_port_blue: u16,
    pub status_port_yellow: u16,
    pub control_port: u16,
    pub blue_port: u16,
    pub yellow_port: u16,
    /// Stop after this much simulated time (None: until `stop` is set).
    pub seconds: Option<f64>,
    /// Serve the web viewer (`[view]`): the simulator's truth and its referee's state.
    pub view: bool,
}

impl ServerOptions {
    /// grSim's addresses: vision on 224.5.23.2:10020, the rest from `[network]`.
    pub fn from_config(config: &Config) -> Self {
        let n = &config.network;
        Self {
            vision: Endpoint::GRSIM_VISION.on(n.interface),
            referee: config
                .sim
                .referee
                .send_referee
                .then(|| Endpoint::new(n.referee_group, n.referee_port).on(n.interface)),
            bind: n.interface,
            grsim_command_port: n.grsim_command_port,
            status_port_blue: n.grsim_status_port_blue,
            status_port_yellow: n.grsim_status_port_yellow,
            control_port: n.simulation_control_port,
            blue_port: n.simulation_blue_port,
            yellow_port: n.simulation_yellow_port,
            seconds: None,
            view: config.view.enabled,
        }
    }
}

/// What the server did, for its caller and tests.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct ServerStats {
    pub frames: u64,
    pub vision_packets: u64,
    pub grsim_packets: u64,
    pub robot_control_packets: u64,
    pub simulator_commands: u64,
    pub bad_packets: u64,
    pub kicks: u64,
}

struct Inputs {
    input: RobotInput,
    since: f64,
}

fn bind(addr: Ipv4Addr, port: u16) -> anyhow::Result<UdpSocket> {
    let s = UdpSocket::bind(SocketAddrV4::new(addr, port))
        .with_context(|| format!("cannot bind UDP {addr}:{port}"))?;
    s.set_nonblocking(true)
        .with_context(|| format!("cannot make UDP {addr}:{port} non-blocking"))?;
    Ok(s)
}

/// Runs the network simulator until `stop` is set or `opts.seconds` of simulated time passed.
pub fn serve(
    config: &Config,
    opts: &ServerOptions,
    stop: Arc<AtomicBool>,
) -> anyhow::Result<ServerStats> {
    let seed = config.sim.seed;
    let mut world = SimWorld::new(config, seed);
    let mut vision = VisionSim::new(&config.sim.vision, &world.field, &world.ball_params, seed);
    let n = robots_per_team(config.sim.division) as usize;
    let mut gc = opts.referee.map(|_| {
        GameController::new(
            &config.sim.referee,
            world.field,
            n,
            config.sim.ball_radius,
            world.body.radius,
        )
    });
    let vision_out =
        sender_std(&opts.vision, 1).with_context(|| format!("vision sender {}", opts.vision))?;
    let referee_out = match &opts.referee {
        Some(ep) => Some(sender_std(ep, 1).with_context(|| format!("referee sender {ep}"))?),
        None => None,
    };
    let grsim_in = bind(opts.bind, opts.grsim_command_port)?;
    let control_in = bind(opts.bind, opts.control_port)?;
    let blue_in = bind(opts.bind, opts.blue_port)?;
    let yellow_in = bind(opts.bind, opts.yellow_port)?;
    let status_out = UdpSocket::bind(SocketAddrV4::new(opts.bind, 0)).context("status sender")?;
    let mut inputs: Vec<Option<Inputs>> = (0..world.robots.len()).map(|_| None).collect();
    let mut stats = ServerStats::default();
    let tick = 1.0 / config.sim.tick_hz as f64;
    let steps = config.sim.step_hz / config.sim.tick_hz;
    let mut speed = 1.0f64;
    let start = Instant::now();
    let mut wall_sim = 0.0f64;
    let mut buf = vec![0u8; 65536];
    // grSim sends robot status to the address commands came from.
    let mut status_to: [Option<Ipv4Addr>; 2] = [None, None];
    let mut viewer = if opts.view {
        crate::view::Viewer::start(&config.view, "sim")
    } else {
        None
    };
    while !stop.load(Ordering::Relaxed) && opts.seconds.is_none_or(|s| world.time < s) {
        // grSim legacy commands and replacements.
        while let Ok((len, from)) = grsim_in.recv_from(&mut buf) {
            match decode_grsim_packet(&buf[..len]) {
                Ok(p) => {
                    stats.grsim_packets += 1;
                    if let Some(team) = apply_grsim(&mut world, &mut inputs, &p) {
                        if let SocketAddr::V4(a) = from {
                            status_to[usize::from(team == TeamColor::Yellow)] = Some(*a.ip());
                        }
                    }
                }
                Err(_) => stats.bad_packets += 1,
            }
        }
        for (socket, team) in [(&blue_in, TeamColor::Blue), (&yellow_in, TeamColor::Yellow)] {
            while let Ok((len, from)) = socket.recv_from(&mut buf) {
                match decode_robot_control(&buf[..len]) {
                    Ok(rc) => {
                        stats.robot_control_packets += 1;
                        for c in &rc.robot_commands {
                            apply_robot_command(&mut world, &mut inputs, team, c);
                        }
                        let reply = robot_feedback(&world, team);
                        let _ = socket.send_to(&reply.encode_to_vec(), from);
                    }
                    Err(_) => stats.bad_packets += 1,
                }
            }
        }
        while let Ok((len, from)) = control_in.recv_from(&mut buf) {
            match decode_simulator_command(&buf[..len]) {
                Ok(c) => {
                    stats.simulator_commands += 1;
                    if let Some(s) = apply_simulator_command(&mut world, &c) {
                        speed = s;
                    }
                    let _ = control_in.send_to(&SimulatorResponse::default().encode_to_vec(), from);
                }
                Err(_) => stats.bad_packets += 1,
            }
        }
        // Expired commands stop their robots.
        for (i, slot) in inputs.iter_mut().enumerate() {
            match slot {
                Some(s) if world.time - s.since <= COMMAND_TIMEOUT => {
                    world.robots[i].input = s.input
                }
                _ => {
                    *slot = None;
                    world.robots[i].input = RobotInput::default();
                }
            }
        }
        let mut events = Vec::new();
        for _ in 0..steps {
            world.step();
            events.extend(world.take_events());
        }
        // A command's kick is tried in the first step after it arrived only (as in grSim):
        // clear it from the stored command, which keeps driving the robot until the next one.
        for s in inputs.iter_mut().flatten() {
            s.input.kick = None;
        }
        stats.kicks += events
            .iter()
            .filter(|e| matches!(e, WorldEvent::Kick { .. }))
            .count() as u64;
        if let (Some(gc), Some(out)) = (gc.as_mut(), referee_out.as_ref()) {
            for a in gc.update(&world, &events) {
                match a {
                    RefAction::PlaceBall(p) => world.teleport_ball(p, Vec2::zeros()),
                    // Over the network the teams move their own robots, as with grSim.
                    RefAction::SwapSides => {}
                }
            }
            let _ = out.send(&gc.message().encode_to_vec());
        }
        for p in vision.capture(&world) {
            if vision_out.send(&p.packet.encode_to_vec()).is_ok() {
                stats.vision_packets += 1;
            }
        }
        for (k, team) in [TeamColor::Blue, TeamColor::Yellow].into_iter().enumerate() {
            if let Some(ip) = status_to[k] {
                let port = if team == TeamColor::Blue {
                    opts.status_port_blue
                } else {
                    opts.status_port_yellow
                };
                let _ = status_out.send_to(
                    &robot_status(&world, team).encode_to_vec(),
                    SocketAddrV4::new(ip, port),
                );
            }
        }
        stats.frames += 1;
        crate::view::Viewer::offer(&mut viewer, || {
            let truth = crate::sim::team::team_view(&world, TeamColor::Blue, false);
            let mut f = crate::view::ViewFrame::from_vision_world(
                "sim",
                &truth,
                TeamColor::Blue,
                &world.ball_params,
            );
            f.referee = gc
                .as_ref()
                .map(|g| crate::view::frame::RefereeView::from_packet(&g.message()));
            f.stat("speed", format!("×{speed:.2}"));
            f.stat("vision packets", stats.vision_packets);
            f.stat("grSim packets", stats.grsim_packets);
            f.stat("robot control packets", stats.robot_control_packets);
            f.stat("bad packets", stats.bad_packets);
            f
        });
        // Keep to (simulation speed ×) real time.
        wall_sim += tick / speed.max(1e-3);
        let ahead = wall_sim - start.elapsed().as_secs_f64();
        if ahead > 0.0 {
            std::thread::sleep(Duration::from_secs_f64(ahead));
        }
    }
    Ok(stats)
}

fn stamp(
    inputs: &mut [Option<Inputs>],
    world: &SimWorld,
    team: TeamColor,
    id: u32,
    mut input: RobotInput,
) {
    if let Some(i) = world.robot_index(team, id) {
        // grSim fires a kick as the packet arrives; here the newest packet of a step wins,
        // so a kick in an earlier packet of the same step is kept, not overwritten by a
        // later one without it (two packets can land in one step on a busy machine).
        if input.kick.is_none()
            && let Some(earlier) = &inputs[i]
            && earlier.since == world.time
        {
            input.kick = earlier.input.kick;
        }
        inputs[i] = Some(Inputs {
            input,
            since: world.time,
        });
    }
}

/// Applies a grSim packet; returns the team its commands were for.
fn apply_grsim(
    world: &mut SimWorld,
    inputs: &mut [Option<Inputs>],
    p: &GrSimPacket,
) -> Option<TeamColor> {
    if let Some(r) = &p.replacement {
        if let Some(b) = &r.ball {
            let pos = Vec2::new(
                b.x.unwrap_or(world.ball.pos.x as f64) as f32,
                b.y.unwrap_or(world.ball.pos.y as f64) as f32,
            );
            let vel = Vec2::new(b.vx.unwrap_or(0.0) as f32, b.vy.unwrap_or(0.0) as f32);
            world.teleport_ball(pos, vel);
        }
        for rr in &r.robots {
            let team = if rr.yellowteam {
                TeamColor::Yellow
            } else {
                TeamColor::Blue
            };
            world.teleport_robot(
                team,
                rr.id,
                Vec2::new(rr.x as f32, rr.y as f32),
                (rr.dir as f32).to_radians(),
            );
            if rr.turnon == Some(false) {
                if let Some(i) = world.robot_index(team, rr.id) {
                    world.robots[i].present = false;
                }
            }
        }
    }
    let c = p.commands.as_ref()?;
    let team = if c.isteamyellow {
        TeamColor::Yellow
    } else {
        TeamColor::Blue
    };
    for rc in &c.robot_commands {
        let Some(i) = world.robot_index(team, rc.id) else {
            continue;
        };
        let local = Vec2::new(rc.veltangent, rc.velnormal);
        let kick = if rc.kickspeedz > 0.0 {
            Some(Kick {
                mode: KickMode::Chip,
                speed: rc.kickspeedx.hypot(rc.kickspeedz),
            })
        } else if rc.kickspeedx > 0.0 {
            Some(Kick {
                mode: KickMode::Flat,
                speed: rc.kickspeedx,
            })
        } else {
            None
        };
        let input = RobotInput {
            vel: rotate(local, world.robots[i].orientation),
            angular: rc.velangular,
            kick,
            dribbler: if rc.spinner { 1.0 } else { 0.0 },
        };
        stamp(inputs, world, team, rc.id, input);
    }
    Some(team)
}

fn apply_robot_command(
    world: &mut SimWorld,
    inputs: &mut [Option<Inputs>],
    team: TeamColor,
    c: &SimRobotCommand,
) {
    let Some(i) = world.robot_index(team, c.id) else {
        return;
    };
    let orientation = world.robots[i].orientation;
    let (vel, angular) = match c.move_command.as_ref().and_then(|m| m.command.as_ref()) {
        Some(robot_move_command::Command::LocalVelocity(l)) => {
            (rotate(Vec2::new(l.forward, l.left), orientation), l.angular)
        }
        Some(robot_move_command::Command::GlobalVelocity(g)) => (Vec2::new(g.x, g.y), g.angular),
        // Wheel speeds need a wheel model this simulator does not have: stand still.
        Some(robot_move_command::Command::WheelVelocity(_)) | None => (Vec2::zeros(), 0.0),
    };
    let speed = c.kick_speed.unwrap_or(0.0).min(10.0);
    let kick = (speed > 0.0).then(|| {
        let angle = c.kick_angle.unwrap_or(0.0);
        let mode = if angle > 0.0 {
            KickMode::Chip
        } else {
            KickMode::Flat
        };
        Kick { mode, speed }
    });
    let dribbler = if c.dribbler_speed.unwrap_or(0.0) > 0.0 {
        1.0
    } else {
        0.0
    };
    stamp(
        inputs,
        world,
        team,
        c.id,
        RobotInput {
            vel,
            angular,
            kick,
            dribbler,
        },
    );
}

/// Teleports; returns a new simulation speed when the command sets one.
fn apply_simulator_command(world: &mut SimWorld, c: &SimulatorCommand) -> Option<f64> {
    let control = c.control.as_ref()?;
    if let Some(b) = &control.teleport_ball {
        let pos = Vec2::new(
            b.x.unwrap_or(world.ball.pos.x),
            b.y.unwrap_or(world.ball.pos.y),
        );
        let vel = Vec2::new(b.vx.unwrap_or(0.0), b.vy.unwrap_or(0.0));
        world.teleport_ball(pos, vel);
        let z = b.z.unwrap_or(0.0).max(0.0);
        world.ball.z = z;
        world.ball.vz = b.vz.unwrap_or(0.0);
    }
    for t in &control.teleport_robot {
        let team = match t.id.team {
            Some(1) => TeamColor::Yellow,
            _ => TeamColor::Blue,
        };
        let Some(id) = t.id.id else { continue };
        let Some(i) = world.robot_index(team, id) else {
            continue;
        };
        let r = world.robots[i];
        let pos = Vec2::new(t.x.unwrap_or(r.pos.x), t.y.unwrap_or(r.pos.y));
        world.teleport_robot(team, id, pos, t.orientation.unwrap_or(r.orientation));
        let r = &mut world.robots[i];
        r.vel = Vec2::new(t.v_x.unwrap_or(0.0), t.v_y.unwrap_or(0.0));
        r.angular_vel = t.v_angular.unwrap_or(0.0);
        if let Some(p) = t.present {
            r.present = p;
        }
    }
    control
        .simulation_speed
        .filter(|s| s.is_finite() && *s > 0.0)
        .map(f64::from)
}

fn robot_status(world: &SimWorld, team: TeamColor) -> RobotsStatus {
    let robots_status = (0..world.robots.len())
        .filter(|&i| world.robots[i].team == team && world.robots[i].present)
        .map(|i| RobotStatus {
            robot_id: world.robots[i].id as i32,
            infrared: world.ball_at_kicker(i),
            flat_kick: false,
            chip_kick: false,
        })
        .collect();
    RobotsStatus { robots_status }
}

fn robot_feedback(world: &SimWorld, team: TeamColor) -> RobotControlResponse {
    let feedback = (0..world.robots.len())
        .filter(|&i| world.robots[i].team == team && world.robots[i].present)
        .map(|i| RobotFeedback {
            id: world.robots[i].id,
            dribbler_ball_contact: Some(world.ball_at_kicker(i)),
            custom: None,
        })
        .collect();
    RobotControlResponse {
        errors: Vec::new(),
        feedback,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::proto::{GrSimCommands, GrSimRobotCommand};

    fn command(kick: f32) -> GrSimPacket {
        GrSimPacket {
            commands: Some(GrSimCommands {
                timestamp: 0.0,
                isteamyellow: false,
                robot_commands: vec![GrSimRobotCommand {
                    id: 0,
                    kickspeedx: kick,
                    kickspeedz: 0.0,
                    veltangent: 0.5,
                    velnormal: 0.0,
                    velangular: 0.0,
                    spinner: false,
                    wheelsspeed: false,
                    ..Default::default()
                }],
            }),
            replacement: None,
        }
    }

    #[test]
    fn a_kick_survives_a_later_packet_of_the_same_step_but_not_the_next_step() {
        let config = Config::default();
        let mut world = SimWorld::new(&config, 1);
        let mut inputs: Vec<Option<Inputs>> = world.robots.iter().map(|_| None).collect();
        let i = world.robot_index(TeamColor::Blue, 0).expect("blue 0");
        apply_grsim(&mut world, &mut inputs, &command(3.0));
        apply_grsim(&mut world, &mut inputs, &command(0.0));
        let kept = inputs[i].as_ref().expect("an input").input.kick;
        assert!(kept.is_some_and(|k| k.speed == 3.0), "{kept:?}");
        world.time += 1.0 / 60.0;
        apply_grsim(&mut world, &mut inputs, &command(0.0));
        assert!(inputs[i].as_ref().expect("an input").input.kick.is_none());
    }
}
