//! The scorer's user-facing surface: `tikitaka eval 4v4 --json` keys and figures, the shipped
//! model behind the default config, and clear errors for a missing or mismatched model.

use std::process::Command;
use tikitaka::config::{Config, ScorerKind};
use tikitaka::score::{self, N};

fn tikitaka(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_tikitaka"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run tikitaka")
}

#[test]
fn eval_4v4_json_has_the_documented_keys_and_is_reproducible() {
    let args = [
        "eval",
        "4v4",
        "--defenders",
        "static",
        "--episodes",
        "12",
        "--scorer",
        "linear",
        "--json",
    ];
    let out = tikitaka(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    for key in [
        "completed_rate",
        "attempted",
        "completed",
        "mean_threat",
        "episodes",
        "scorer",
    ] {
        assert!(v.get(key).is_some(), "missing {key} in {v}");
    }
    assert_eq!(v["scorer"], "linear");
    assert_eq!(v["episodes"], 12);
    let (att, done) = (
        v["attempted"].as_u64().unwrap(),
        v["completed"].as_u64().unwrap(),
    );
    assert!(att >= 12 && done <= att, "{v}");
    let rate = v["completed_rate"].as_f64().unwrap();
    assert!((rate - done as f64 / att as f64).abs() < 1e-9);
    // Static defenders and the body check: almost every pass arrives.
    assert!(rate > 0.85, "{v}");
    // Same seed, same figures.
    let again: serde_json::Value = serde_json::from_slice(&tikitaka(&args).stdout).unwrap();
    assert_eq!(v, again);
}

#[test]
fn shipped_model_loads_with_the_default_config() {
    let mut config = Config::builtin().unwrap();
    config.score.kind = ScorerKind::Mlp;
    let mut s = score::from_config(&config).expect("models/score_mlp.bpk matches [score] hidden");
    assert_eq!(s.name(), "mlp");
    let v = s.score_batch(&[[0.2; N], [0.8; N]]);
    assert!(v.iter().all(|x| x.is_finite()), "{v:?}");
}

#[test]
fn missing_or_mismatched_model_is_a_clear_error() {
    let mut config = Config::builtin().unwrap();
    config.score.kind = ScorerKind::Mlp;
    config.score.model = "models/no_such_model.bpk".into();
    let e = score::from_config(&config)
        .err()
        .expect("missing model")
        .to_string();
    assert!(e.contains("no_such_model.bpk not found"), "{e}");
    let mut config = Config::builtin().unwrap();
    config.score.kind = ScorerKind::Mlp;
    config.score.hidden = vec![5, 3];
    let e = score::from_config(&config)
        .err()
        .expect("mismatch")
        .to_string();
    assert!(e.contains("does not match score.hidden = [5, 3]"), "{e}");
    let out = tikitaka(&[
        "eval",
        "4v4",
        "--scorer",
        "mlp",
        "--config",
        "/nonexistent.toml",
    ]);
    assert!(!out.status.success());
}

#[test]
fn shipped_mlp_beats_the_linear_scorer_on_mean_threat() {
    let out = tikitaka(&[
        "eval",
        "4v4",
        "--defenders",
        "active",
        "--episodes",
        "60",
        "--scorer",
        "both",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let (lin, mlp) = (&v[0], &v[1]);
    assert_eq!(
        (lin["scorer"].as_str(), mlp["scorer"].as_str()),
        (Some("linear"), Some("mlp"))
    );
    let threat = |r: &serde_json::Value| r["mean_threat"].as_f64().unwrap();
    assert!(threat(mlp) > threat(lin), "{v}");
    assert!(mlp["completed_rate"].as_f64().unwrap() >= 0.9, "{v}");
}

#[test]
fn train_ladder_plays_records_fits_and_writes_the_curve() {
    let dir = std::env::temp_dir().join(format!("tikitaka-ladder-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (model, curve, logs) = (dir.join("m.bpk"), dir.join("curve.csv"), dir.join("logs"));
    let out = tikitaka(&[
        "--no-view",
        "train",
        "ladder",
        "--rounds",
        "1",
        "--matches",
        "1",
        "--seconds",
        "90",
        "--opponents",
        "baseline",
        "--fit-steps",
        "40",
        "--out",
        model.to_str().unwrap(),
        "--curve",
        curve.to_str().unwrap(),
        "--logs",
        logs.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // Round 0 played and fitted, round 1 played the fitted network only.
    let csv = std::fs::read_to_string(&curve).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 4, "{csv}");
    assert_eq!(
        (rows[0][0], rows[0][1], rows[0][2]),
        ("0", "baseline", "1"),
        "{csv}"
    );
    assert_eq!((rows[3][0], rows[3][1]), ("1", "all"), "{csv}");
    let transitions: usize = rows[0][11].parse().unwrap();
    assert!(transitions > 0, "our kicks became transitions: {csv}");
    assert!(rows[0][12].parse::<f32>().unwrap().is_finite(), "{csv}");
    assert_eq!(rows[3][12], "", "the last round only plays: {csv}");
    assert!(curve.with_extension("png").exists());
    // The logs were read and then removed; the model loads and differs from the shipped one.
    assert!(!logs.exists(), "the logs' directory is left behind");
    let config = Config::builtin().unwrap();
    let fitted = score::mlp::load(&model, &config.score.hidden)
        .unwrap()
        .export();
    let shipped = score::mlp::load(&config.score.resolved_model_path(), &config.score.hidden)
        .unwrap()
        .export();
    assert_ne!(fitted, shipped, "the fit moved the weights");
    let _ = std::fs::remove_dir_all(&dir);
}
