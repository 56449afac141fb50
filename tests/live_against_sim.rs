//! The whole network path: `tikitaka sim` (vision out, grSim commands in) and `tikitaka run`
//! (vision in, tracker, AI, grSim commands out) as two processes over loopback UDP. The test
//! listens to the vision stream itself and checks that our team moves the ball.
//!
//! Needs multicast on loopback (`ip route replace 224.0.0.0/4 dev lo`, done by .ci/run).

use std::io::Write;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use tikitaka::io::decode::decode_vision;
use tikitaka::io::multicast::{Endpoint, receiver_std};

#[test]
fn run_plays_against_sim_over_loopback() {
    let dir = std::env::temp_dir().join(format!("tikitaka-live-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = dir.join("ports.toml");
    // Ports of our own, so the test does not collide with a real grSim or other tests.
    let mut f = std::fs::File::create(&config).unwrap();
    writeln!(
        f,
        "[network]\ninterface = \"127.0.0.1\"\nvision_port = 42020\nreferee_port = 42003\n\
         grsim_command_port = 42011\ngrsim_status_port_blue = 42111\ngrsim_status_port_yellow = 42112\n\
         simulation_control_port = 42300\nsimulation_blue_port = 42301\nsimulation_yellow_port = 42302\n\
         [radio]\nbackend = \"grsim\"\n[pass]\nbackend = \"cpu\"\n"
    )
    .unwrap();
    let exe = env!("CARGO_BIN_EXE_tikitaka");
    let vision =
        Endpoint::new("224.5.23.2".parse().unwrap(), 42020).on("127.0.0.1".parse().unwrap());
    let socket = receiver_std(&vision).expect("join the vision group on loopback");
    socket.set_nonblocking(false).unwrap();
    socket
        .set_read_timeout(Some(Duration::from_millis(200)))
        .unwrap();

    let mut sim = Command::new(exe)
        .args([
            "--config",
            config.to_str().unwrap(),
            "sim",
            "--no-referee",
            "--vision",
            "224.5.23.2:42020",
            "--seconds",
            "12",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start tikitaka sim");
    std::thread::sleep(Duration::from_millis(500));
    let mut run = Command::new(exe)
        .args([
            "--config",
            config.to_str().unwrap(),
            "run",
            "--color",
            "blue",
            "--seconds",
            "10",
        ])
        .env("RUST_LOG", "warn")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start tikitaka run");

    let mut first_ball = None;
    let mut max_moved = 0.0f32;
    let mut frames = 0;
    let mut buf = vec![0u8; 65536];
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(11) {
        let Ok(n) = socket.recv(&mut buf) else {
            continue;
        };
        let Ok(packet) = decode_vision(&buf[..n]) else {
            continue;
        };
        let Some(d) = packet.detection else { continue };
        frames += 1;
        if let Some(b) = d.balls.first() {
            let p = (b.x / 1000.0, b.y / 1000.0);
            let p0 = *first_ball.get_or_insert(p);
            max_moved = max_moved.max(((p.0 - p0.0).powi(2) + (p.1 - p0.1).powi(2)).sqrt());
        }
    }
    let _ = run.kill();
    let _ = sim.kill();
    let _ = run.wait();
    let _ = sim.wait();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        frames > 100,
        "only {frames} vision packets arrived: is 224.0.0.0/4 routed to lo? (ip route replace 224.0.0.0/4 dev lo)"
    );
    assert!(
        max_moved > 0.5,
        "our team never moved the ball (at most {max_moved:.2} m)"
    );
}
