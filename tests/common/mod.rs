//! Helpers shared by the tests that run the real binary on loopback ports of their own.

use std::io::Write;

/// A config file that moves every port `tikitaka` opens to `base..base + 8` (loopback, CPU
/// sweep), so tests that run at the same time do not meet on the default ports.
#[allow(dead_code)] // not every test binary uses both helpers
pub fn ports_config(name: &str, base: u16) -> std::path::PathBuf {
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

/// The last line of the command's stdout as JSON (panics with both streams when it is not).
pub fn json(out: &std::process::Output) -> serde_json::Value {
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout.lines().last().unwrap_or_default();
    serde_json::from_str(line).unwrap_or_else(|e| {
        panic!(
            "no JSON from the command ({e}); stdout {stdout}; stderr {}",
            String::from_utf8_lossy(&out.stderr)
        )
    })
}
