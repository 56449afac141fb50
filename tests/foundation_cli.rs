//! The `log`/`capture` command handlers on the shared grSim capture and on an SSL log made
//! from it: `info` prints what the README says is in the file, `dump` prints JSON lines.

use std::path::{Path, PathBuf};

use tikitaka::cli::log::{DumpType, dump, info};
use tikitaka::io::capture::CaptureReader;
use tikitaka::io::logfile::{LogWriter, MessageType};

fn vision_capture() -> PathBuf {
    Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/grsim/vision_10s.bin"
    ))
    .into()
}

fn run_info(path: &Path, json: bool) -> (String, anyhow::Result<()>) {
    let mut out = Vec::new();
    let r = info(path, json, &mut out);
    (String::from_utf8(out).unwrap(), r)
}

#[test]
fn capture_info_prints_the_capture_facts() {
    let (text, r) = run_info(&vision_capture(), false);
    r.unwrap();
    for needle in [
        "raw capture",
        "2356 datagrams (2356 good, 0 bad)",
        "frames:      589, frame numbers 26806..27394",
        "ids 0–3",
        "geometry:    80 packets",
        "12000 × 9000 mm, goal 1800 × 180 mm",
        "acc_slide -14 m/s², acc_roll -0.7 m/s², k_switch 0.7",
        "duration:    9.992 s",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
}

#[test]
fn capture_info_json_has_the_same_numbers() {
    let (text, r) = run_info(&vision_capture(), true);
    r.unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["format"], "raw_capture");
    assert_eq!(v["records"], 2356);
    assert_eq!(v["vision"]["frames"], 589);
    assert_eq!(v["vision"]["first_frame"], 26806);
    assert_eq!(v["vision"]["last_frame"], 27394);
    assert_eq!(v["vision"]["geometry_packets"], 80);
    assert_eq!(v["vision"]["per_camera"]["3"], 589);
    assert_eq!(v["vision"]["field"]["length"], 12000);
    assert_eq!(v["vision"]["ball_model"]["acc_slide"], -14.0);
    assert!(v["error"].is_null());
}

/// The capture converted to an indexed, gzip SSL log with one referee message added.
fn log_from_capture() -> PathBuf {
    let path = std::env::temp_dir().join(format!("tikitaka-cli-{}.log.gz", std::process::id()));
    let mut w = LogWriter::create(&path, true).unwrap();
    let mut first = None;
    for r in CaptureReader::open(&vision_capture()).unwrap() {
        let r = r.unwrap();
        first.get_or_insert(r.t_ns);
        w.write(r.t_ns as i64, MessageType::Vision, &r.payload)
            .unwrap();
    }
    use prost::Message;
    let referee = tikitaka::proto::Referee {
        command: tikitaka::proto::referee::Command::ForceStart as i32,
        command_counter: 4,
        ..Default::default()
    };
    w.write(
        first.unwrap() as i64 + 1,
        MessageType::Referee,
        &referee.encode_to_vec(),
    )
    .unwrap();
    w.close().unwrap();
    path
}

#[test]
fn log_info_and_dump_read_an_ssl_log() {
    let log = log_from_capture();
    let (text, r) = run_info(&log, false);
    r.unwrap();
    for needle in [
        "SSL log",
        "records:     2357",
        "types:       referee 1, vision 2356",
        "vision 2356",
        "FORCE_START (1)",
        "index:       2357 entries",
        "frame numbers 26806..27394",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }

    let mut out = Vec::new();
    dump(&log, Some(DumpType::Referee), None, &mut out).unwrap();
    let lines: Vec<&str> = std::str::from_utf8(&out).unwrap().lines().collect();
    assert_eq!(lines.len(), 1);
    let v: serde_json::Value = serde_json::from_str(lines[0]).unwrap();
    assert_eq!(v["type"], "referee");
    assert_eq!(v["command"], 3);
    assert_eq!(v["command_counter"], 4);

    let mut out = Vec::new();
    dump(&log, Some(DumpType::Vision), Some(3), &mut out).unwrap();
    let lines: Vec<serde_json::Value> = std::str::from_utf8(&out)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 3);
    assert_eq!(lines[0]["detection"]["frame_number"], 26806);
    assert!(lines[0]["t_ns"].as_i64().unwrap() > 1_600_000_000_000_000_000);
    let _ = std::fs::remove_file(log);
}

#[test]
fn info_on_a_truncated_log_prints_stats_then_fails() {
    let log = std::env::temp_dir().join(format!("tikitaka-cut-{}.log", std::process::id()));
    let mut w = LogWriter::create(&log, false).unwrap();
    let recs: Vec<_> = CaptureReader::open(&vision_capture())
        .unwrap()
        .take(10)
        .map(|r| r.unwrap())
        .collect();
    for r in &recs {
        w.write(r.t_ns as i64, MessageType::Vision, &r.payload)
            .unwrap();
    }
    w.close().unwrap();
    let bytes = std::fs::read(&log).unwrap();
    std::fs::write(&log, &bytes[..bytes.len() - 5]).unwrap();
    let (text, r) = run_info(&log, false);
    let err = format!("{:#}", r.unwrap_err());
    assert!(err.contains("truncated at byte"), "{err}");
    assert!(text.contains("9 datagrams"), "{text}");
    let _ = std::fs::remove_file(log);
}
