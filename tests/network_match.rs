//! A whole match over the network, as the league plays it: `tikitaka match --simulator sim`
//! starts our simulator as a network server, both teams through the real `run` path and our
//! game controller (`tikitaka referee`) over UDP on loopback ports of their own. And the
//! referee without a simulator stops with a clear error instead of waiting for ever.

use std::io::Write;
use std::process::Command;

fn ports_config(name: &str, base: u16) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("tikitaka-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ports.toml");
    let mut f = std::fs::File::create(&path).unwrap();
    writeln!(
        f,
        "[network]\ninterface = \"127.0.0.1\"\nvision_port = {}\nreferee_port = {}\n\
         grsim_command_port = {}\ngrsim_status_port_blue = {}\ngrsim_status_port_yellow = {}\n\
         simulation_control_port = {}\nsimulation_blue_port = {}\nsimulation_yellow_port = {}\n\
         [pass]\nbackend = \"cpu\"\n",
        base,
        base + 1,
        base + 2,
        base + 3,
        base + 4,
        base + 5,
        base + 6,
        base + 7
    )
    .unwrap();
    path
}

#[test]
fn a_networked_match_is_refereed_to_the_end() {
    let config = ports_config("netmatch", 43220);
    let out = Command::new(env!("CARGO_BIN_EXE_tikitaka"))
        .args(["--config", config.to_str().unwrap(), "match", "--simulator", "sim"])
        .args(["--seconds", "16", "--yellow", "ai", "--json"])
        .env("RUST_LOG", "warn")
        .output()
        .expect("run tikitaka match --simulator sim");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "failed: {stdout} {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap_or("")).unwrap();
    eprintln!("{r}");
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
        .args(["--config", config.to_str().unwrap(), "referee", "--seconds", "10"])
        .env("RUST_LOG", "warn")
        .output()
        .expect("run tikitaka referee");
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("no vision on"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
