//! `train offline`: a simulated match recorded with `match --record`'s code is replayed through
//! the tracker; kicks are found, matched to CACOPs and turned into transitions; the fitted
//! model loads with the MLP loader. Broken files give errors or are skipped, never a panic.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use tikitaka::cli::match_::{MatchArgs, play};
use tikitaka::config::Config;
use tikitaka::score::offline::{self, OfflineParams, Teams};
use tikitaka::score::{N, mlp};

fn config() -> Config {
    let mut c = Config::builtin().unwrap();
    c.sim.referee.half_time_seconds = 2.0;
    c
}

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("tikitaka_offline_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A 60 s match (our AI vs the baseline), recorded once for all tests.
fn recorded() -> &'static Path {
    static LOG: OnceLock<PathBuf> = OnceLock::new();
    LOG.get_or_init(|| {
        let path = dir().join("match.log.gz");
        let args = MatchArgs {
            seconds: 60.0,
            seed: Some(3),
            realtime: false,
            blue: "ai".into(),
            yellow: "baseline".into(),
            record: Some(path.clone()),
            png: None,
            json: false,
            simulator: tikitaka::cli::netmatch::Simulator::Embedded,
        };
        play(&args, &config()).unwrap();
        path
    })
}

#[test]
fn a_recorded_match_gives_matched_decisions_and_transitions() {
    let c = config();
    let params = OfflineParams::new(&c, Teams::Both);
    let (ts, st) = offline::collect(&[recorded().to_path_buf()], &c, &params).unwrap();
    eprintln!("{st:?}");
    assert_eq!(st.logs, 1);
    assert_eq!(st.bad_messages, 0);
    assert_eq!(st.truncated_logs, 0);
    assert!(st.frames > 60 * 50, "{} frames", st.frames);
    assert!(st.kicks >= 10, "{} kicks", st.kicks);
    assert!(st.decisions >= 5, "{} decisions", st.decisions);
    assert!(st.matched >= 3, "{} matched", st.matched);
    assert!(st.transitions > 0 && st.transitions == ts.len());
    for t in &ts {
        assert!(t.state.iter().all(|x| x.is_finite()), "{t:?}");
        assert!(t.reward.is_finite() && t.reward >= 0.0, "{t:?}");
        assert!(t.next_candidates.iter().flatten().all(|x| x.is_finite()));
        assert!(!t.done || t.next_candidates.is_empty(), "{t:?}");
    }
    // Each side learnt from: blue alone plus yellow alone is both.
    let (tb, _) = offline::collect(
        &[recorded().to_path_buf()],
        &c,
        &OfflineParams::new(&c, Teams::Blue),
    )
    .unwrap();
    let (ty, _) = offline::collect(
        &[recorded().to_path_buf()],
        &c,
        &OfflineParams::new(&c, Teams::Yellow),
    )
    .unwrap();
    assert_eq!(tb.len() + ty.len(), ts.len());
    // Bootstrapping on the CACOP really played next: the same steps, one next candidate at most.
    let taken = OfflineParams {
        bootstrap: offline::Bootstrap::Taken,
        ..params
    };
    let (tt, _) = offline::collect(&[recorded().to_path_buf()], &c, &taken).unwrap();
    assert_eq!(tt.len(), ts.len());
    assert!(tt.iter().all(|t| t.next_candidates.len() <= 1));
    assert!(
        tt.iter()
            .zip(&ts)
            .all(|(a, b)| a.state == b.state && a.reward == b.reward)
    );
}

#[test]
fn the_fitted_model_loads_and_scores() {
    let mut c = config();
    c.score.seed = 11;
    let params = OfflineParams::new(&c, Teams::Both);
    let trained = offline::train(&[recorded().to_path_buf()], &c, &params, 60, None).unwrap();
    assert_eq!(trained.losses.len(), 60);
    assert!(trained.losses.iter().all(|l| l.is_finite()));
    let out = dir().join("offline.bpk");
    mlp::save(trained.dqn.model(), &out).unwrap();
    let mut s = mlp::MlpScorer::load(&out, &c.score.hidden).unwrap();
    use tikitaka::score::Scorer;
    let v = s.score_batch(&[[0.2; N], [0.8; N], [0.5; N]]);
    assert_eq!(v.len(), 3);
    assert!(v.iter().all(|x| x.is_finite()));
}

#[test]
fn truncated_and_garbage_logs_are_errors_or_skipped_never_panics() {
    let c = config();
    let params = OfflineParams::new(&c, Teams::Both);
    let d = dir();
    // Not a log at all, and a missing file: errors that name the file.
    let garbage = d.join("garbage.log");
    std::fs::write(&garbage, b"this is not an SSL log file at all").unwrap();
    for p in [garbage.clone(), d.join("missing.log")] {
        let e = offline::collect(&[p.clone()], &c, &params).unwrap_err();
        let msg = format!("{e:#}");
        assert!(msg.contains(&p.display().to_string()), "{msg}");
    }
    // A plain copy of the match cut in the middle of a record: the part before is used.
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(
        &mut tikitaka::io::open_maybe_gz(recorded()).unwrap(),
        &mut bytes,
    )
    .unwrap();
    let cut = d.join("cut.log");
    std::fs::write(&cut, &bytes[..bytes.len() / 3 + 7]).unwrap();
    let (_, st) = offline::collect(&[cut], &c, &params).unwrap();
    assert_eq!(st.truncated_logs, 1);
    assert!(st.frames > 0);
    // Valid records with garbage payloads are counted and skipped.
    let mut w = tikitaka::io::logfile::LogWriter::new(Vec::new(), false).unwrap();
    for i in 0..50 {
        let kind = if i % 2 == 0 {
            tikitaka::io::logfile::MessageType::Vision
        } else {
            tikitaka::io::logfile::MessageType::Referee
        };
        w.write(i, kind, &[0xff, 0xff, 0xff, 0x07, i as u8])
            .unwrap();
    }
    let junk = d.join("junk.log");
    std::fs::write(&junk, w.finish().unwrap()).unwrap();
    let (ts, st) = offline::collect(&[junk.clone()], &c, &params).unwrap();
    assert!(ts.is_empty());
    assert_eq!(st.messages, 50);
    assert_eq!(st.bad_messages, 50);
    // Training on nothing is a clear error, not a panic.
    let e = offline::train(&[junk], &c, &params, 10, None)
        .err()
        .unwrap();
    assert!(format!("{e:#}").contains("no transitions"), "{e:#}");
}
