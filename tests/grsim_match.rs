//! Our team in grSim, the league's simulator: `tikitaka match --simulator grsim` against a team
//! that sends nothing (`--yellow idle`), refereed by `tikitaka referee`, 60 s of playing time.
//! It must score and commit no foul (a second try is allowed: grSim runs in real time with
//! physics noise; both tries are printed).
//!
//! grSim is not part of this repository. The test finds its start script through
//! `TIKITAKA_GRSIM` (the path of `grsim.sh`); without one it says that it skipped, unless
//! `TIKITAKA_REQUIRE_GRSIM=1` (CI), where it fails. grSim binds fixed ports (one per machine): a grSim already running is not touched
//! (the test then skips, or fails where grSim is required: stop it first).

mod common;

use common::GrSim;
use std::path::PathBuf;
use std::process::Command;

#[test]
fn our_team_scores_against_idle_robots_in_grsim_without_a_foul() {
    let Some(_grsim) = GrSim::start("match") else {
        return;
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
