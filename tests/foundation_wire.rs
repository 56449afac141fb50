//! Every message family survives encode → decode through the project's decoders, and two of
//! them produce bytes computed by hand from the protobuf wire format, so the schemas in
//! `proto/` are held to the league's field numbers and types.

use prost::Message;
use tikitaka::io::decode::*;
use tikitaka::proto::*;

fn team(name: &str, goalkeeper: u32) -> referee::TeamInfo {
    referee::TeamInfo {
        name: name.into(),
        score: 0,
        red_cards: 0,
        yellow_card_times: vec![],
        yellow_cards: 0,
        timeouts: 4,
        timeout_time: 300,
        goalkeeper,
        ..Default::default()
    }
}

fn referee_sample() -> Referee {
    Referee {
        packet_timestamp: 1,
        stage: referee::Stage::NormalFirstHalf as i32,
        stage_time_left: Some(-1),
        command: referee::Command::Stop as i32,
        command_counter: 2,
        command_timestamp: 3,
        yellow: team("Y", 1),
        blue: team("B", 0),
        designated_position: Some(referee::Point {
            x: 1000.0,
            y: -500.0,
        }),
        ..Default::default()
    }
}

fn robot_command() -> GrSimRobotCommand {
    GrSimRobotCommand {
        id: 3,
        kickspeedx: 0.0,
        kickspeedz: 0.0,
        veltangent: 1.0,
        velnormal: -0.5,
        velangular: 2.0,
        spinner: false,
        wheelsspeed: false,
        wheel1: None,
        wheel2: None,
        wheel3: None,
        wheel4: None,
    }
}

fn grsim_sample() -> GrSimPacket {
    GrSimPacket {
        commands: Some(GrSimCommands {
            timestamp: 0.5,
            isteamyellow: true,
            robot_commands: vec![robot_command()],
        }),
        replacement: None,
    }
}

#[test]
fn grsim_command_matches_hand_computed_bytes() {
    // key byte = field number << 3 | wire type (0 varint, 1 fixed64, 2 length-delimited,
    // 5 fixed32); floats and doubles are IEEE-754 little-endian; proto2 `required` fields are
    // written even when they hold their default value.
    #[rustfmt::skip]
    let expected: &[u8] = &[
        0x0a, 0x2c,             // grSim_Packet.commands (1, LEN), 44 bytes
          0x09,                 //   grSim_Commands.timestamp (1, I64)
            0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xe0, 0x3f, // 0.5 = 0x3fe0000000000000
          0x10, 0x01,           //   isteamyellow (2, VARINT) = true
          0x1a, 0x1f,           //   robot_commands (3, LEN), 31 bytes
            0x08, 0x03,         //     id (1, VARINT) = 3
            0x15, 0x00, 0x00, 0x00, 0x00, // kickspeedx (2, I32) = 0.0
            0x1d, 0x00, 0x00, 0x00, 0x00, // kickspeedz (3, I32) = 0.0
            0x25, 0x00, 0x00, 0x80, 0x3f, // veltangent (4, I32) = 1.0 = 0x3f800000
            0x2d, 0x00, 0x00, 0x00, 0xbf, // velnormal (5, I32) = -0.5 = 0xbf000000
            0x35, 0x00, 0x00, 0x00, 0x40, // velangular (6, I32) = 2.0 = 0x40000000
            0x38, 0x00,         //     spinner (7, VARINT) = false
            0x40, 0x00,         //     wheelsspeed (8, VARINT) = false
    ];
    assert_eq!(grsim_sample().encode_to_vec(), expected);
    assert_eq!(decode_grsim_packet(expected).unwrap(), grsim_sample());
}

#[test]
fn referee_matches_hand_computed_bytes() {
    #[rustfmt::skip]
    let team_y: &[u8] = &[
        0x0a, 0x01, b'Y',       // name (1, LEN) = "Y"
        0x10, 0x00,             // score (2, VARINT) = 0
        0x18, 0x00,             // red_cards (3, VARINT) = 0
                                // yellow_card_times (4, packed) empty: not written
        0x28, 0x00,             // yellow_cards (5, VARINT) = 0
        0x30, 0x04,             // timeouts (6, VARINT) = 4
        0x38, 0xac, 0x02,       // timeout_time (7, VARINT) = 300 = 0b10_0101100 → ac 02
        0x40, 0x01,             // goalkeeper (8, VARINT) = 1
    ];
    #[rustfmt::skip]
    let team_b: &[u8] = &[
        0x0a, 0x01, b'B', 0x10, 0x00, 0x18, 0x00, 0x28, 0x00, 0x30, 0x04, 0x38, 0xac, 0x02,
        0x40, 0x00,             // goalkeeper = 0
    ];
    let mut expected: Vec<u8> = vec![
        0x08, 0x01, // packet_timestamp (1, VARINT) = 1
        0x10, 0x01, // stage (2, VARINT) = NORMAL_FIRST_HALF = 1
        0x18, 0x01, // stage_time_left (3, VARINT, sint64 zigzag) = -1 → 1
        0x20, 0x01, // command (4, VARINT) = STOP = 1
        0x28, 0x02, // command_counter (5, VARINT) = 2
        0x30, 0x03, // command_timestamp (6, VARINT) = 3
        0x3a, 0x10, // yellow (7, LEN), 16 bytes
    ];
    expected.extend_from_slice(team_y);
    expected.extend_from_slice(&[0x42, 0x10]); // blue (8, LEN), 16 bytes
    expected.extend_from_slice(team_b);
    #[rustfmt::skip]
    expected.extend_from_slice(&[
        0x4a, 0x0a,                         // designated_position (9, LEN), 10 bytes
          0x0d, 0x00, 0x00, 0x7a, 0x44,     //   x (1, I32) = 1000.0 = 0x447a0000
          0x15, 0x00, 0x00, 0xfa, 0xc3,     //   y (2, I32) = -500.0 = 0xc3fa0000
    ]);
    assert_eq!(referee_sample().encode_to_vec(), expected);
    let back = decode_referee(&expected).unwrap();
    assert_eq!(back, referee_sample());
    assert_eq!(back.command(), referee::Command::Stop);
}

/// Encodes `m`, decodes it with `decoder` and checks nothing changed.
fn round_trip<M: Message + PartialEq + std::fmt::Debug>(
    m: M,
    decoder: fn(&[u8]) -> Result<M, DecodeError>,
) {
    let bytes = m.encode_to_vec();
    assert_eq!(decoder(&bytes).expect("decodes"), m);
}

#[test]
fn every_message_family_round_trips() {
    round_trip(
        SslWrapperPacket {
            detection: Some(SslDetectionFrame {
                frame_number: 7,
                t_capture: 1.25,
                t_sent: 1.26,
                t_capture_camera: Some(1.24),
                camera_id: 2,
                balls: vec![SslDetectionBall {
                    confidence: 0.9,
                    area: Some(40),
                    x: -1620.0,
                    y: -1530.0,
                    z: None,
                    pixel_x: 10.0,
                    pixel_y: 20.0,
                }],
                robots_yellow: vec![SslDetectionRobot {
                    confidence: 1.0,
                    robot_id: Some(4),
                    x: 100.0,
                    y: 200.0,
                    orientation: Some(3.1),
                    pixel_x: 1.0,
                    pixel_y: 2.0,
                    height: Some(150.0),
                }],
                robots_blue: vec![],
            }),
            geometry: Some(SslGeometryData {
                field: SslGeometryFieldSize {
                    field_length: 12000,
                    field_width: 9000,
                    goal_width: 1800,
                    goal_depth: 180,
                    boundary_width: 300,
                    ..Default::default()
                },
                calib: vec![],
                models: Some(SslGeometryModels {
                    straight_two_phase: Some(SslBallModelStraightTwoPhase {
                        acc_slide: -14.0,
                        acc_roll: -0.7,
                        k_switch: 0.7,
                    }),
                    chip_fixed_loss: None,
                }),
            }),
            source: Some(SslSource::Grsim as i32),
        },
        decode_vision,
    );
    round_trip(
        TrackerWrapperPacket {
            uuid: "abc".into(),
            source_name: Some("tracker".into()),
            tracked_frame: Some(TrackedFrame {
                frame_number: 9,
                timestamp: 1.5,
                balls: vec![TrackedBall {
                    pos: Vector3 {
                        x: 1.0,
                        y: 2.0,
                        z: 0.0,
                    },
                    vel: None,
                    visibility: Some(1.0),
                }],
                robots: vec![TrackedRobot {
                    robot_id: RobotId {
                        id: Some(3),
                        team: Some(Team::Blue as i32),
                    },
                    pos: Vector2 { x: 0.5, y: -0.5 },
                    orientation: 0.1,
                    vel: None,
                    vel_angular: None,
                    visibility: None,
                }],
                kicked_ball: None,
                capabilities: vec![Capability::DetectFlyingBalls as i32],
            }),
        },
        decode_tracker,
    );
    round_trip(referee_sample(), decode_referee);
    let mut g = grsim_sample();
    g.replacement = Some(GrSimReplacement {
        ball: Some(GrSimBallReplacement {
            x: Some(-5.0),
            y: Some(-2.2),
            vx: Some(3.0),
            vy: Some(0.6),
        }),
        robots: vec![GrSimRobotReplacement {
            x: 1.0,
            y: 2.5,
            dir: 0.0,
            id: 2,
            yellowteam: false,
            turnon: Some(true),
        }],
    });
    round_trip(g, decode_grsim_packet);
    round_trip(
        RobotsStatus {
            robots_status: vec![RobotStatus {
                robot_id: 2,
                infrared: true,
                flat_kick: false,
                chip_kick: false,
            }],
        },
        decode_robots_status,
    );
    round_trip(
        RobotControl {
            robot_commands: vec![RobotCommand {
                id: 1,
                move_command: Some(RobotMoveCommand {
                    command: Some(robot_move_command::Command::LocalVelocity(
                        MoveLocalVelocity {
                            forward: 1.0,
                            left: 0.0,
                            angular: 1.0,
                        },
                    )),
                }),
                kick_speed: Some(3.0),
                kick_angle: Some(0.0),
                dribbler_speed: None,
            }],
        },
        decode_robot_control,
    );
    round_trip(RobotControl::default(), decode_robot_control); // the keep-alive
    round_trip(
        RobotControlResponse {
            errors: vec![SimulatorError {
                code: Some("E1".into()),
                message: Some("bad".into()),
            }],
            feedback: vec![RobotFeedback {
                id: 2,
                dribbler_ball_contact: Some(true),
                custom: None,
            }],
        },
        decode_robot_control_response,
    );
    round_trip(
        SimulatorCommand {
            control: Some(SimulatorControl {
                teleport_ball: Some(TeleportBall {
                    x: Some(2.0),
                    y: Some(2.5),
                    ..Default::default()
                }),
                teleport_robot: vec![TeleportRobot {
                    id: RobotId {
                        id: Some(0),
                        team: Some(Team::Yellow as i32),
                    },
                    x: Some(1.0),
                    y: Some(0.0),
                    orientation: Some(1.5),
                    present: Some(true),
                    ..Default::default()
                }],
                simulation_speed: Some(1.0),
            }),
            config: Some(SimulatorConfig {
                vision_port: Some(10020),
                ..Default::default()
            }),
        },
        decode_simulator_command,
    );
    round_trip(
        SimulatorResponse {
            errors: vec![SimulatorError {
                code: None,
                message: Some("ok".into()),
            }],
        },
        decode_simulator_response,
    );
}

#[test]
fn decoders_reject_garbage_with_a_named_error() {
    let e = decode_referee(&[0x0a, 0x05, 0x01]).unwrap_err();
    assert!(e.to_string().contains("Referee"), "{e}");
    assert!(matches!(e, DecodeError::Malformed { len: 3, .. }));
    assert!(matches!(
        decode_referee(&[]),
        Err(DecodeError::Empty { .. })
    ));
    let big = vec![0u8; MAX_DATAGRAM + 1];
    assert!(matches!(
        decode_vision(&big),
        Err(DecodeError::TooLarge { .. })
    ));
    // Wire type 7 does not exist.
    assert!(decode_grsim_packet(&[0x0f]).is_err());
    assert!(
        decode_robot_control(&[0x0a, 0x80]).is_err(),
        "truncated length varint"
    );
}
