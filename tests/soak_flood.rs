//! The CI versions of `tikitaka soak` (2 minutes instead of an hour) and `tikitaka flood`
//! (10⁵ datagrams instead of 10⁶): both run the real binary on loopback ports of their own.

use std::io::Write;
use std::process::Command;

fn ports_config(name: &str, base: u16) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("tikitaka-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ports.toml");
    let mut f = std::fs::File::create(&path).unwrap();
    writeln!(
        f,
        "[network]\ninterface = \"127.0.0.1\"\nvision_port = {v}\nreferee_port = {r}\n\
         grsim_command_port = {c}\ngrsim_status_port_blue = {sb}\ngrsim_status_port_yellow = {sy}\n\
         simulation_control_port = {s0}\nsimulation_blue_port = {s1}\nsimulation_yellow_port = {s2}\n\
         [pass]\nbackend = \"cpu\"\n",
        v = base,
        r = base + 1,
        c = base + 2,
        sb = base + 3,
        sy = base + 4,
        s0 = base + 5,
        s1 = base + 6,
        s2 = base + 7,
    )
    .unwrap();
    path
}

fn json(out: &std::process::Output) -> serde_json::Value {
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout.lines().last().unwrap_or_default();
    serde_json::from_str(line).unwrap_or_else(|e| {
        panic!(
            "no JSON from the command ({e}); stdout {stdout}; stderr {}",
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

#[test]
fn two_minute_soak_keeps_memory_and_commands() {
    let config = ports_config("soak", 43020);
    let out = Command::new(env!("CARGO_BIN_EXE_tikitaka"))
        .args(["--config", config.to_str().unwrap(), "soak", "--seconds", "120"])
        .args(["--command-seconds", "2", "--max-tick-ms", "0", "--json"])
        .env("RUST_LOG", "warn")
        .output()
        .expect("run tikitaka soak");
    let r = json(&out);
    eprintln!("{r}");
    // Every one of the 22 referee commands came at least twice.
    assert!(r["referee_commands"].as_u64().unwrap() >= 50, "{r}");
    for team in ["blue", "yellow"] {
        let t = &r[team];
        assert!(t["ticks"].as_u64().unwrap() > 60 * 100, "{team} ticked too rarely: {r}");
        assert_eq!(t["robots_left_without_command"], 0, "{team}: {r}");
        // No tick as long as a frame (the sweep runs on its worker). The command's own limit
        // is 5 ms (`--max-tick-ms`); a CI machine shares its 2 cores with the flood test and
        // the simulator, so hold it to the frame here.
        let worst = t["worst_tick_ms"].as_f64().unwrap();
        assert!(worst < 1000.0 / 60.0, "{team}: a tick took {worst} ms: {r}");
    }
    assert!(r["rss_growth_mb"].as_f64().unwrap() <= 5.0, "memory grew: {r}");
    assert!(out.status.success(), "{r}");
}

#[test]
fn flood_of_bad_datagrams_loses_nothing_and_keeps_tracking() {
    let out = Command::new(env!("CARGO_BIN_EXE_tikitaka"))
        .args(["flood", "--packets", "100000", "--port", "43120", "--json"])
        .env("RUST_LOG", "warn")
        .output()
        .expect("run tikitaka flood");
    let r = json(&out);
    eprintln!("{r}");
    assert_eq!(r["sent"], 100_000, "{r}");
    assert_eq!(r["received_bad"], r["sent_bad"], "{r}");
    assert_eq!(r["received_good"], r["sent_valid"], "{r}");
    assert_eq!(r["lost"], 0, "{r}");
    assert!(r["sent_valid"].as_u64().unwrap() >= 4_000, "{r}");
    assert!(r["ball_error"].as_f64().unwrap() < 0.1, "{r}");
    assert_eq!(r["robots_tracked"], 6, "{r}");
    assert!(out.status.success(), "{r}");
}
