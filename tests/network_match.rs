//! A whole match over the network, as the league plays it: `tikitaka match --simulator sim`
//! starts our simulator as a network server, both teams through the real `run` path and our
//! game controller (`tikitaka referee`) over UDP on loopback ports of their own. And the
//! referee without a simulator stops with a clear error instead of waiting for ever.

mod common;

use common::{json, ports_config};
use std::process::Command;

#[test]
fn a_networked_match_is_refereed_to_the_end() {
    let config = ports_config("netmatch", 43220);
    let out = Command::new(env!("CARGO_BIN_EXE_tikitaka"))
        .args([
            "--config",
            config.to_str().unwrap(),
            "match",
            "--simulator",
            "sim",
        ])
        .args(["--seconds", "16", "--yellow", "ai", "--json"])
        .env("RUST_LOG", "warn")
        .output()
        .expect("run tikitaka match --simulator sim");
    let r = json(&out);
    eprintln!("{r}");
    assert!(out.status.success(), "{r}");
    let referee = &r["referee"];
    assert_eq!(referee["ended"], true, "the match did not end: {r}");
    // Kickoff preparations, starts, the half-time break, the second half, the end.
    assert!(referee["commands_sent"].as_u64().unwrap() >= 6, "{r}");
    assert!(referee["vision_frames"].as_u64().unwrap() > 2000, "{r}");
    assert_eq!(referee["bad_datagrams"], 0, "{r}");
    // At half time the robots were carried to their new halves (a replacement packet).
    assert!(referee["placements"].as_u64().unwrap() >= 1, "{r}");
    for team in ["blue_run", "yellow_run"] {
        let t = &r[team];
        assert!(t["ticks"].as_u64().unwrap() > 1000, "{team}: {r}");
        assert_eq!(t["robots_left_without_command"], 0, "{team}: {r}");
    }
    let fouls: u64 = ["blue", "yellow"]
        .iter()
        .flat_map(|t| referee["fouls"][t].as_object().unwrap().values())
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert!(fouls <= 4, "fouls in a 16 s mirror match: {r}");
}

#[test]
fn the_referee_without_vision_stops_with_a_clear_error() {
    let config = ports_config("novision", 43240);
    let out = Command::new(env!("CARGO_BIN_EXE_tikitaka"))
        .args([
            "--config",
            config.to_str().unwrap(),
            "referee",
            "--seconds",
            "10",
        ])
        .env("RUST_LOG", "warn")
        .output()
        .expect("run tikitaka referee");
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("no vision on"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
