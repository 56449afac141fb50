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
#[allow(dead_code)] // not every test binary uses every helper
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

/// grSim's start script: `TIKITAKA_GRSIM` (the path of `grsim.sh`). grSim is an external
/// program, not part of the repository; `.ci/run` sets the variable where the project's
/// build of grSim sits beside the checkout.
#[allow(dead_code)]
pub fn grsim_script() -> Option<std::path::PathBuf> {
    std::env::var_os("TIKITAKA_GRSIM").map(std::path::PathBuf::from)
}

/// Skips (with one line saying why), or fails where grSim is required
/// (`TIKITAKA_REQUIRE_GRSIM=1`, CI).
#[allow(dead_code)]
pub fn skip_without_grsim(why: &str) {
    if std::env::var("TIKITAKA_REQUIRE_GRSIM").is_ok_and(|v| v == "1") {
        panic!("TIKITAKA_REQUIRE_GRSIM=1 but {why}");
    }
    eprintln!("skipped: {why} (set TIKITAKA_GRSIM to the path of grsim.sh to run this test)");
}

/// A grSim this test started; stopped when dropped, also when an assertion fails.
#[allow(dead_code)]
pub struct GrSim {
    script: std::path::PathBuf,
    home: std::path::PathBuf,
}

#[allow(dead_code)]
impl GrSim {
    /// Starts grSim, or says why not (see [`skip_without_grsim`]) and returns `None`. grSim
    /// binds fixed ports (one per machine): one already running makes the start fail.
    pub fn start(name: &str) -> Option<Self> {
        let Some(script) = grsim_script() else {
            skip_without_grsim("no grSim found (TIKITAKA_GRSIM unset)");
            return None;
        };
        let home =
            std::env::temp_dir().join(format!("tikitaka-grsim-{name}-{}", std::process::id()));
        let start = std::process::Command::new(&script)
            .arg("start")
            .env("GRSIM_HOME", &home)
            .output()
            .expect("run grsim.sh start");
        if !start.status.success() {
            skip_without_grsim(&format!(
                "grsim.sh start failed: {}",
                String::from_utf8_lossy(&start.stderr).trim()
            ));
            return None;
        }
        Some(Self { script, home })
    }
}

impl Drop for GrSim {
    fn drop(&mut self) {
        let _ = std::process::Command::new(&self.script)
            .arg("stop")
            .env("GRSIM_HOME", &self.home)
            .output();
    }
}
