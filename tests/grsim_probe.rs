//! `tikitaka probe` against our own simulator and against grSim: our simulator with the grSim
//! profile (`config/grsim.toml`) must answer it like grSim's measured table (protocols.md, "How
//! grSim behaves") and, where grSim is at hand, like grSim itself: ball stop distances within
//! 3 % at 1, 2, 4 and 6 m/s and stop times within 3 % from 2 m/s, the robot's plateau within
//! 3 % and its acceleration to 6 m/s (capped at 5) within 5 %, how far flat kicks of 2 to 6 m/s
//! have gone after a second within 4 % and a 3 m/s kick's speed 0.1 s later within 5 %.
//!
//! Each probe takes about 50 s of wall time (it runs in real time). grSim is found as in
//! `grsim_match.rs`; our simulator runs on ports of its own.

mod common;

use common::{GrSim, ports_config};
use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::Mutex;
use tikitaka::cli::probe::GRSIM_BALL;

fn grsim_profile() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("config/grsim.toml")
}

/// One probe at a time: each runs in real time, and a second one beside it (its simulator,
/// its tracker) loads the two cores that grSim's physics and our measurements need.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

fn probe(configs: &[&PathBuf]) -> Value {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_tikitaka"));
    for c in configs {
        cmd.args(["--config", c.to_str().unwrap()]);
    }
    let out = cmd
        .args(["probe", "--json"])
        .env("RUST_LOG", "warn")
        .output()
        .expect("run tikitaka probe");
    assert!(
        out.status.success(),
        "probe failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    common::json(&out)
}

/// The probe against `tikitaka sim` with the grSim profile, on ports from `base`.
fn probe_our_simulator(name: &str, base: u16) -> Value {
    let ports = ports_config(name, base);
    let profile = grsim_profile();
    let mut sim = Command::new(env!("CARGO_BIN_EXE_tikitaka"))
        .args(["--config", profile.to_str().unwrap()])
        .args(["--config", ports.to_str().unwrap()])
        .args(["sim", "--no-referee", "--seconds", "120"])
        .args(["--vision", &format!("224.5.23.2:{base}")])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start tikitaka sim");
    std::thread::sleep(std::time::Duration::from_millis(500));
    let r = probe(&[&profile, &ports]);
    let _ = sim.kill();
    let _ = sim.wait();
    r
}

fn close(a: f64, b: f64, tolerance: f64) -> bool {
    (a / b - 1.0).abs() <= tolerance
}

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("no {key} in {v}"))
}

#[test]
fn our_simulator_answers_the_probe_like_grsims_table() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let r = probe_our_simulator("probe-table", 43300);
    eprintln!("our simulator: {r}");
    let ball = r["ball"].as_array().expect("ball probes");
    assert_eq!(ball.len(), GRSIM_BALL.len());
    for (b, (v0, distance, time)) in ball.iter().zip(GRSIM_BALL) {
        let (v0, distance, time) = (v0 as f64, distance as f64, time as f64);
        assert!(
            close(f(b, "stop_distance"), distance, 0.03),
            "{v0} m/s: stops after {} m, grSim {distance} m",
            b["stop_distance"]
        );
        if v0 >= 2.0 {
            assert!(
                close(f(b, "stop_time"), time, 0.03),
                "{v0} m/s: stops after {} s, grSim {time} s",
                b["stop_time"]
            );
        }
    }
    // grSim's robots: 4 m/s² up to the command, capped at 5 m/s (protocols.md).
    let robot = r["robot"].as_array().expect("robot probes");
    for (p, plateau) in robot.iter().zip([1.0, 5.0]) {
        assert!(close(f(p, "plateau"), plateau, 0.03), "robot {p}");
    }
    assert!(
        close(f(&robot[1], "acceleration"), 4.0, 0.05),
        "robot {}",
        robot[1]
    );
}

#[test]
fn grsim_and_our_simulator_answer_the_probe_alike() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let Some(_grsim) = GrSim::start("probe") else {
        return;
    };
    let grsim = probe(&[&grsim_profile()]);
    eprintln!("grSim: {grsim}");
    let ours = probe_our_simulator("probe-alike", 43320);
    eprintln!("our simulator: {ours}");
    let pairs = |key: &str| {
        grsim[key]
            .as_array()
            .unwrap_or_else(|| panic!("no {key} in {grsim}"))
            .iter()
            .zip(
                ours[key]
                    .as_array()
                    .unwrap_or_else(|| panic!("no {key} in {ours}")),
            )
            .map(|(a, b)| (a.clone(), b.clone()))
            .collect::<Vec<_>>()
    };
    for (g, o) in pairs("ball") {
        let v0 = f(&g, "speed");
        assert!(
            close(f(&o, "stop_distance"), f(&g, "stop_distance"), 0.03),
            "{v0} m/s: ours {o}, grSim {g}"
        );
        if v0 >= 2.0 {
            assert!(
                close(f(&o, "stop_time"), f(&g, "stop_time"), 0.03),
                "{v0} m/s: ours {o}, grSim {g}"
            );
        }
    }
    for (g, o) in pairs("robot") {
        assert!(
            close(f(&o, "plateau"), f(&g, "plateau"), 0.03),
            "ours {o}, grSim {g}"
        );
        // The slope comes from the robot's detections on the simulator's clock, between 20 and
        // 80 % of the plateau: the ramp to 1 m/s lasts a quarter second, too few frames
        // (grSim gave 4.14 and 4.38 m/s²); the ramp to 5 m/s gave 4.14–4.16 in grSim's runs.
        if f(&g, "command") > 2.0 {
            assert!(
                close(f(&o, "acceleration"), f(&g, "acceleration"), 0.05),
                "ours {o}, grSim {g}"
            );
        }
    }
    for (g, o) in pairs("kick") {
        // How far a flat kick has gone after a second: the kicker's loss and the slide
        // together. grSim repeats itself to the millimetre; ours is 0–3.5 % short (its one
        // slide fit is harder than grSim's below 6 m/s); with the old kicker (0.97 of the
        // command) it was 2–5.6 % short.
        assert!(
            close(
                f(&o, "distance_after_1_s"),
                f(&g, "distance_after_1_s"),
                0.04
            ),
            "ours {o}, grSim {g}"
        );
        if f(&g, "command") == 3.0 {
            assert!(
                close(f(&o, "speed_after_0_1_s"), f(&g, "speed_after_0_1_s"), 0.05),
                "3 m/s kick: ours {o}, grSim {g}"
            );
        }
    }
}
