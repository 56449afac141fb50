//! Our team in grSim, the league's simulator: `tikitaka match --simulator grsim` against a team
//! that sends nothing (`--yellow idle`), refereed by `tikitaka referee`, 60 s of playing time.
//! It must score and commit no foul (a second try is allowed: grSim runs in real time with
//! physics noise; both tries are printed).
//!
//! grSim is not part of this repository. The test finds its start script through
//! `TIKITAKA_GRSIM` (the path of `grsim.sh`), else at `../shared/tools/grsim/grsim.sh` beside the
//! checkout; without one it says that it skipped, unless `TIKITAKA_REQUIRE_GRSIM=1` (CI), where
//! it fails. grSim binds fixed ports (one per machine): a grSim already running is not touched
//! (the test then skips, or fails where grSim is required: stop it first).

mod common;

use std::path::PathBuf;
use std::process::Command;

fn grsim_script() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("TIKITAKA_GRSIM") {
        return Some(PathBuf::from(p));
    }
    let beside = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/tools/grsim/grsim.sh");
    beside.exists().then_some(beside)
}

/// Skips (with one line saying why), or fails where grSim is required.
fn skip(why: &str) {
    if std::env::var("TIKITAKA_REQUIRE_GRSIM").is_ok_and(|v| v == "1") {
        panic!("TIKITAKA_REQUIRE_GRSIM=1 but {why}");
    }
    eprintln!("skipped: {why} (set TIKITAKA_GRSIM to the path of grsim.sh to run this test)");
}

/// Stops the grSim this test started, also when an assertion fails.
struct Running {
    script: PathBuf,
    home: PathBuf,
}

impl Drop for Running {
    fn drop(&mut self) {
        let _ = Command::new(&self.script)
            .arg("stop")
            .env("GRSIM_HOME", &self.home)
            .output();
    }
}

#[test]
fn our_team_scores_against_idle_robots_in_grsim_without_a_foul() {
    let Some(script) = grsim_script() else {
        skip("no grSim found (TIKITAKA_GRSIM unset, no ../shared/tools/grsim)");
        return;
    };
    let home = std::env::temp_dir().join(format!("tikitaka-grsim-test-{}", std::process::id()));
    let start = Command::new(&script)
        .arg("start")
        .env("GRSIM_HOME", &home)
        .output()
        .expect("run grsim.sh start");
    if !start.status.success() {
        skip(&format!(
            "grsim.sh start failed: {}",
            String::from_utf8_lossy(&start.stderr).trim()
        ));
        return;
    }
    let _grsim = Running {
        script: script.clone(),
        home,
    };
    // grSim runs in real time with its own physics noise: a second try is allowed, and both
    // are printed, so a team that fouls or fails to score every time still fails.
    let mut failures = Vec::new();
    for attempt in 1..=2 {
        match play_once() {
            Ok(()) => return,
            Err(why) => {
                eprintln!("attempt {attempt}: {why}");
                failures.push(why);
            }
        }
    }
    panic!("both attempts failed: {failures:#?}");
}

/// One 60 s match; `Err` says what went wrong.
fn play_once() -> Result<(), String> {
    let config = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("config/grsim.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_tikitaka"))
        .args(["--config", config.to_str().unwrap(), "match"])
        .args(["--simulator", "grsim", "--seconds", "60"])
        .args(["--blue", "ai", "--yellow", "idle", "--json"])
        .env("RUST_LOG", "info")
        .output()
        .expect("run tikitaka match --simulator grsim");
    let r = common::json(&out);
    // The referee's event log (goals, outs, fouls with positions) for whoever reads a failure.
    eprintln!("{}", String::from_utf8_lossy(&out.stderr));
    eprintln!("{r}");
    let check = |ok: bool, what: &str| {
        if ok {
            Ok(())
        } else {
            Err(format!("{what}: {r}"))
        }
    };
    check(out.status.success(), "the match command failed")?;
    let referee = &r["referee"];
    check(referee["ended"] == true, "the match did not end")?;
    check(referee["bad_datagrams"] == 0, "bad datagrams")?;
    check(
        referee["vision_frames"].as_u64().unwrap_or(0) > 5000,
        "grSim's vision did not come through",
    )?;
    check(
        referee["score"]["blue"].as_u64().unwrap_or(0) >= 1,
        "no goal against idle robots in 60 s",
    )?;
    check(referee["score"]["yellow"] == 0, "a goal against")?;
    let fouls: Vec<String> = referee["fouls"]["blue"]
        .as_object()
        .map(|o| {
            o.iter()
                .filter(|(_, n)| n.as_u64() != Some(0))
                .map(|(k, n)| format!("{k} {n}"))
                .collect()
        })
        .unwrap_or_default();
    check(fouls.is_empty(), &format!("our fouls {fouls:?}"))?;
    let run = &r["blue_run"];
    check(
        run["robots_left_without_command"] == 0,
        "robots left without a command",
    )?;
    check(run["ticks"].as_u64().unwrap_or(0) > 3000, "too few ticks")
}
