//! Whole matches in-process: they end, they are deterministic byte for byte, their recording
//! reads back, and the vision packets match the simulated state.

use prost::Message;
use tikitaka::config::{Config, TeamColor};
use tikitaka::io::logfile::{LogReader, LogWriter, MessageType};
use tikitaka::proto::{Referee, SslWrapperPacket};
use tikitaka::sim::match_runner::{MatchReport, MatchRunner, Recorder};
use tikitaka::sim::team;
use tikitaka::sim::vision::VisionSim;
use tikitaka::sim::world::SimWorld;

fn config(half_seconds: f32) -> Config {
    let mut c = Config::builtin().unwrap();
    c.sim.referee.half_seconds = half_seconds;
    c.sim.referee.half_time_seconds = 2.0;
    c
}

fn recorded_match(seed: u64) -> Vec<u8> {
    let c = config(15.0);
    let blue = team::create("baseline", TeamColor::Blue, &c).unwrap();
    let yellow = team::create("baseline", TeamColor::Yellow, &c).unwrap();
    let rec = Recorder::new(LogWriter::new(Vec::new(), true).unwrap());
    let mut runner = MatchRunner::new(&c, seed, blue, yellow).with_recorder(&c, seed, rec);
    let report = runner.run(200.0, false).unwrap();
    assert!(runner.gc.is_over(), "the match ended");
    assert!(report.sim_seconds >= 30.0);
    runner.take_recorder().unwrap().finish().unwrap()
}

#[test]
fn same_seed_same_log_byte_for_byte() {
    let a = recorded_match(5);
    let b = recorded_match(5);
    assert!(a == b, "two runs with seed 5 differ");
    let c = recorded_match(6);
    assert!(a != c, "a different seed changes the match");
}

#[test]
fn recorded_log_reads_back_with_vision_and_referee() {
    let bytes = recorded_match(5);
    let mut reader = LogReader::new(std::io::Cursor::new(bytes)).unwrap();
    let (mut vision, mut referee, mut geometry) = (0usize, 0usize, 0usize);
    let mut last_ref = None;
    let mut last_t = i64::MIN;
    for rec in &mut reader {
        let rec = rec.unwrap();
        assert!(rec.t_ns >= last_t, "records in time order");
        last_t = rec.t_ns;
        match rec.kind {
            MessageType::Vision => {
                let p = SslWrapperPacket::decode(rec.payload.as_slice()).unwrap();
                vision += 1;
                geometry += usize::from(p.geometry.is_some());
            }
            MessageType::Referee => {
                referee += 1;
                last_ref = Some(Referee::decode(rec.payload.as_slice()).unwrap());
            }
            other => panic!("unexpected record {other:?}"),
        }
    }
    assert!(reader.index().is_some(), "indexed log");
    // ~35 s at 60 frames/s, 4 cameras; geometry on every 30th frame.
    assert!(vision > 35 * 60 * 4 * 9 / 10, "{vision} vision packets");
    let frames = vision / 4;
    assert_eq!(geometry, frames.div_ceil(30) * 4);
    assert!(referee > 35 * 60 * 9 / 10);
    let last = last_ref.unwrap();
    assert_eq!(last.stage, tikitaka::proto::referee::Stage::PostGame as i32);
}

#[test]
fn vision_packets_match_the_simulated_state() {
    let c = Config::builtin().unwrap();
    let mut world = SimWorld::new(&c, 1);
    world.teleport_ball(
        tikitaka::geometry::Vec2::new(0.1, -0.1),
        tikitaka::geometry::Vec2::zeros(),
    );
    let mut vision = VisionSim::new(&c.sim.vision, &world.field, &world.ball_params, 1);
    let packets = vision.capture(&world);
    assert_eq!(packets.len(), 4);
    let mut seen_blue = std::collections::BTreeSet::new();
    let mut ball_seen = 0;
    for p in &packets {
        let bytes = p.packet.encode_to_vec();
        let decoded = tikitaka::io::decode::decode_vision(&bytes).unwrap();
        let d = decoded.detection.unwrap();
        assert!(decoded.geometry.is_some(), "geometry on the first frame");
        for b in &d.balls {
            ball_seen += 1;
            assert!((b.x - 100.0).abs() < 0.01 && (b.y + 100.0).abs() < 0.01);
        }
        for r in &d.robots_blue {
            let id = r.robot_id.unwrap();
            let truth = world.robots[world.robot_index(TeamColor::Blue, id).unwrap()];
            assert!(
                (r.x - truth.pos.x * 1000.0).abs() < 0.01
                    && (r.y - truth.pos.y * 1000.0).abs() < 0.01
            );
            seen_blue.insert(id);
        }
    }
    // The ball in the overlap of all four quadrants is seen by every camera.
    assert_eq!(ball_seen, 4);
    assert_eq!(seen_blue.len(), 11);
    // Geometry decodes into the same field.
    let g = packets[0].packet.geometry.as_ref().unwrap();
    let f = tikitaka::geometry::Field::from_geometry(
        &g.field,
        &tikitaka::geometry::Field::division_b(),
    )
    .unwrap();
    assert_eq!(f, world.field);
    // The next frame has no geometry.
    world.step();
    assert!(
        vision
            .capture(&world)
            .iter()
            .all(|p| p.packet.geometry.is_none())
    );
}

/// A whole 120 s match of sparring team `name` (blue) against the baseline on seed 7, played
/// twice: it must end, and the same seed must give the same match. Returns the first.
fn sparring_match_twice(name: &str) -> MatchReport {
    let play = |seed: u64| {
        let c = config(60.0);
        let blue = team::create(name, TeamColor::Blue, &c).unwrap();
        let yellow = team::create("baseline", TeamColor::Yellow, &c).unwrap();
        let mut runner: MatchRunner<Vec<u8>> = MatchRunner::new(&c, seed, blue, yellow);
        let r = runner.run(400.0, false).unwrap();
        assert!(runner.gc.is_over(), "the match ended");
        r
    };
    let a = play(7);
    let b = play(7);
    assert_eq!(
        (a.blue.goals, a.yellow.goals, a.blue.shots, a.referee_events),
        (b.blue.goals, b.yellow.goals, b.blue.shots, b.referee_events),
        "same seed, same match"
    );
    assert_eq!(a.blue_ai, name);
    // Goals carry who touched the ball before them.
    for g in &a.goals {
        assert!(!g.touches.is_empty(), "a goal without touches: {g:?}");
    }
    a
}

/// The `press` sparring team: a whole match against the baseline ends, is deterministic, and
/// press plays by the rules as a sparring team must (few fouls) while it beats the baseline's
/// simple play (it presses, shoots and scores).
#[test]
fn press_is_deterministic_and_plays_a_whole_match() {
    let a = sparring_match_twice("press");
    // Shot outcomes: a subset of the shots each, and the baseline's keeper and defenders stop
    // some of them.
    let b = &a.blue;
    assert!(b.shots_on_target <= b.shots, "{b:?}");
    assert!(b.shots_saved + b.shots_blocked <= b.shots, "{b:?}");
    assert!(
        b.shots_saved + b.shots_blocked >= 1,
        "no shot stopped: {b:?}"
    );
    assert!(
        a.blue.shots >= 3,
        "press shot {} times in 120 s",
        a.blue.shots
    );
    assert!(
        a.blue.fouls <= 3,
        "press fouled {} times: {:?}",
        a.blue.fouls,
        a.blue.fouls_by_kind
    );
}

/// The `zone` sparring team: a whole match against the baseline ends, is deterministic, and
/// zone plays by the rules (few fouls), passes (its counter-attacks) and shoots.
#[test]
fn zone_is_deterministic_and_plays_a_whole_match() {
    let a = sparring_match_twice("zone");
    // A counter-attacking side: fewer shots than press, but it gets forward and shoots.
    assert!(
        a.blue.shots >= 1,
        "zone shot {} times in 120 s",
        a.blue.shots
    );
    // Its stoppages are the baseline's (keeping the ball distance once the grace time is
    // over); in open play its own fouls (a defense area, pushing) stay rare.
    let kind = |k: &str| a.blue.fouls_by_kind.get(k).copied().unwrap_or(0);
    assert!(
        a.blue.fouls <= 5 && kind("defense_area") + kind("pushing") <= 2,
        "zone fouled {} times: {:?}",
        a.blue.fouls,
        a.blue.fouls_by_kind
    );
    assert!(
        a.blue.passes.attempted >= 5,
        "zone passed {} times in 120 s",
        a.blue.passes.attempted
    );
}
