//! `tikitaka sim` over loopback UDP: grSim commands move robots, the simulation protocol
//! teleports and kicks, vision comes out as multicast, robot status and responses come back.
//! Needs `ip route replace 224.0.0.0/4 dev lo`; uses non-default ports so it does not collide.

use prost::Message;
use std::net::{Ipv4Addr, SocketAddrV4, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use tikitaka::config::Config;
use tikitaka::geometry::Vec2;
use tikitaka::io::decode::{
    decode_robot_control_response, decode_robots_status, decode_simulator_response, decode_vision,
};
use tikitaka::io::multicast::{Endpoint, receiver_std};
use tikitaka::proto::*;
use tikitaka::sim::server::{ServerOptions, serve};

const LO: Ipv4Addr = Ipv4Addr::LOCALHOST;

fn options() -> ServerOptions {
    let mut o = ServerOptions::from_config(&Config::builtin().unwrap());
    o.vision = Endpoint::new(Ipv4Addr::new(224, 5, 23, 2), 41020).on(LO);
    o.referee = None;
    o.bind = LO;
    o.grsim_command_port = 41011;
    o.status_port_blue = 41111;
    o.status_port_yellow = 41112;
    o.control_port = 41300;
    o.blue_port = 41301;
    o.yellow_port = 41302;
    o
}

/// The latest positions of blue robot `id` and of the ball seen within `wait`.
fn observe(vision: &UdpSocket, id: u32, wait: Duration) -> (Option<Vec2>, Option<Vec2>, usize) {
    let mut buf = vec![0u8; 65536];
    let (mut robot, mut ball, mut n) = (None, None, 0);
    let end = Instant::now() + wait;
    while Instant::now() < end {
        match vision.recv(&mut buf) {
            Ok(len) => {
                let p = decode_vision(&buf[..len]).expect("vision packets decode");
                n += 1;
                if let Some(d) = p.detection {
                    for r in d.robots_blue.iter().filter(|r| r.robot_id == Some(id)) {
                        robot = Some(Vec2::new(r.x, r.y) / 1000.0);
                    }
                    if let Some(b) = d.balls.first() {
                        ball = Some(Vec2::new(b.x, b.y) / 1000.0);
                    }
                }
            }
            Err(_) => std::thread::sleep(Duration::from_millis(2)),
        }
    }
    (robot, ball, n)
}

fn grsim_move(id: u32, forward: f32) -> Vec<u8> {
    let cmd = GrSimRobotCommand {
        id,
        kickspeedx: 0.0,
        kickspeedz: 0.0,
        veltangent: forward,
        velnormal: 0.0,
        velangular: 0.0,
        spinner: false,
        wheelsspeed: false,
        ..Default::default()
    };
    let commands = GrSimCommands {
        timestamp: 0.0,
        isteamyellow: false,
        robot_commands: vec![cmd],
    };
    GrSimPacket {
        commands: Some(commands),
        replacement: None,
    }
    .encode_to_vec()
}

#[test]
fn grsim_and_simulation_protocol_over_loopback() {
    let opts = options();
    let stop = Arc::new(AtomicBool::new(false));
    let server = {
        let (stop, opts) = (stop.clone(), opts.clone());
        std::thread::spawn(move || serve(&Config::builtin().unwrap(), &opts, stop))
    };
    let vision = receiver_std(&opts.vision).expect("join the vision group on lo");
    let status = UdpSocket::bind(SocketAddrV4::new(LO, opts.status_port_blue)).unwrap();
    status
        .set_read_timeout(Some(Duration::from_millis(500)))
        .unwrap();
    let client = UdpSocket::bind(SocketAddrV4::new(LO, 0)).unwrap();
    client
        .set_read_timeout(Some(Duration::from_millis(500)))
        .unwrap();

    let (start, _, n) = observe(&vision, 1, Duration::from_millis(300));
    assert!(n >= 8, "vision arrives ({n} packets in 0.3 s)");
    let start = start.expect("blue 1 is seen");

    // grSim: blue 1 (facing +x) forward at 1 m/s for 1 s.
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(1) {
        client
            .send_to(
                &grsim_move(1, 1.0),
                SocketAddrV4::new(LO, opts.grsim_command_port),
            )
            .unwrap();
        std::thread::sleep(Duration::from_millis(15));
    }
    let mut buf = vec![0u8; 65536];
    let len = status.recv(&mut buf).expect("robot status comes back");
    let st = decode_robots_status(&buf[..len]).unwrap();
    assert!(st.robots_status.iter().any(|r| r.robot_id == 1));
    // Commands time out after 0.1 s, then the robot brakes for 0.25 s.
    std::thread::sleep(Duration::from_millis(500));
    let (moved, _, _) = observe(&vision, 1, Duration::from_millis(200));
    let moved = moved.unwrap();
    let dx = moved.x - start.x;
    assert!(dx > 0.6 && dx < 1.1, "blue 1 moved {dx} m along +x");

    // Simulation protocol: ball to blue 1's kicker, then a 3 m/s kick.
    let kicker = moved + Vec2::new(0.073 + 0.0215, 0.0);
    let teleport = SimulatorCommand {
        control: Some(SimulatorControl {
            teleport_ball: Some(TeleportBall {
                x: Some(kicker.x),
                y: Some(kicker.y),
                ..Default::default()
            }),
            ..Default::default()
        }),
        config: None,
    };
    client
        .send_to(
            &teleport.encode_to_vec(),
            SocketAddrV4::new(LO, opts.control_port),
        )
        .unwrap();
    let len = client.recv(&mut buf).expect("simulator response");
    assert!(
        decode_simulator_response(&buf[..len])
            .unwrap()
            .errors
            .is_empty()
    );
    std::thread::sleep(Duration::from_millis(100));
    let kick = RobotControl {
        robot_commands: vec![RobotCommand {
            id: 1,
            move_command: Some(RobotMoveCommand {
                command: Some(robot_move_command::Command::GlobalVelocity(
                    MoveGlobalVelocity {
                        x: 0.0,
                        y: 0.0,
                        angular: 0.0,
                    },
                )),
            }),
            kick_speed: Some(3.0),
            kick_angle: Some(0.0),
            dribbler_speed: None,
        }],
    };
    client
        .send_to(&kick.encode_to_vec(), SocketAddrV4::new(LO, opts.blue_port))
        .unwrap();
    let len = client.recv(&mut buf).expect("robot control response");
    let resp = decode_robot_control_response(&buf[..len]).unwrap();
    assert!(resp.feedback.iter().any(|f| f.id == 1));
    let (_, ball, _) = observe(&vision, 1, Duration::from_millis(600));
    let ball = ball.expect("ball seen");
    assert!(
        ball.x - kicker.x > 0.8,
        "the kick moved the ball: {ball:?} from {kicker:?}"
    );

    stop.store(true, Ordering::Relaxed);
    let stats = server.join().unwrap().unwrap();
    assert!(
        stats.grsim_packets >= 30
            && stats.robot_control_packets == 1
            && stats.simulator_commands == 1,
        "{stats:?}"
    );
    assert_eq!(stats.kicks, 1);
    assert_eq!(stats.bad_packets, 0);
}
