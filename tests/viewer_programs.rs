//! Every program that plays serves the viewer's stream: `match --realtime` (the simulator's
//! truth, the referee and our AI's layers) and `referee` beside `sim --no-referee` (the tracked
//! world and the packets it sends). Read over a WebSocket as a page would.

mod common;

use futures_util::StreamExt;
use serde_json::Value;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use tokio_tungstenite::tungstenite::Message;

const EXE: &str = env!("CARGO_BIN_EXE_tikitaka");

struct Process(Child);

impl Drop for Process {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn start(args: &[&str]) -> Process {
    Process(
        Command::new(EXE)
            .args(args)
            .env("RUST_LOG", "warn")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start tikitaka"),
    )
}

/// The first frame on `addr`'s stream for which `wanted` holds (within `timeout`).
async fn frame_where(addr: &str, timeout: Duration, wanted: impl Fn(&Value) -> bool) -> Value {
    let end = Instant::now() + timeout;
    let url = format!("ws://{addr}/ws");
    let mut ws = loop {
        match tokio_tungstenite::connect_async(&url).await {
            Ok((ws, _)) => break ws,
            Err(e) => {
                assert!(Instant::now() < end, "no viewer on {addr}: {e}");
                tokio::time::sleep(Duration::from_millis(200)).await;
            }
        }
    };
    let mut last = Value::Null;
    while Instant::now() < end {
        let Ok(Some(Ok(Message::Text(text)))) =
            tokio::time::timeout(Duration::from_secs(2), ws.next()).await
        else {
            continue;
        };
        let m: Value = serde_json::from_str(text.as_str()).unwrap();
        if m["type"] == "frame" {
            if wanted(&m["frame"]) {
                return m["frame"].clone();
            }
            last = m["frame"].clone();
        }
    }
    panic!("no such frame on {addr} within {timeout:?}; last: {last}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_realtime_match_shows_the_truth_the_referee_and_our_layers() {
    let _m = start(&[
        "--view",
        "127.0.0.1:44693",
        "match",
        "--realtime",
        "--seconds",
        "20",
        "--yellow",
        "idle",
    ]);
    let f = frame_where("127.0.0.1:44693", Duration::from_secs(20), |f| {
        f["ai"]["robots"].as_array().is_some_and(|r| r.len() == 11)
            && f["referee"]["command"].is_string()
    })
    .await;
    assert_eq!(f["source"], "match");
    assert_eq!(f["robots"].as_array().unwrap().len(), 22, "{f}");
    assert_eq!(f["ai"]["team"], "blue");
    assert!(f["ball"]["pos"].is_array(), "{f}");
    assert_eq!(f["field"]["marks"]["lines"].as_array().unwrap().len(), 4);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_referee_shows_what_it_tracks_and_sends() {
    let config = common::ports_config("viewer-referee", 44620);
    let config = config.to_str().unwrap();
    let _sim = start(&[
        "--config",
        config,
        "--no-view",
        "sim",
        "--no-referee",
        "--vision",
        "224.5.23.2:44620",
        "--seconds",
        "40",
    ]);
    let _referee = start(&[
        "--config",
        config,
        "--view",
        "127.0.0.1:44694",
        "referee",
        "--seconds",
        "30",
    ]);
    let f = frame_where("127.0.0.1:44694", Duration::from_secs(25), |f| {
        f["robots"].as_array().is_some_and(|r| r.len() == 22) && f["referee"].is_object()
    })
    .await;
    assert_eq!(f["source"], "referee");
    let command = f["referee"]["command"].as_str().unwrap();
    assert!(!command.is_empty(), "{f}");
    let stats = f["stats"].as_array().unwrap();
    assert!(stats.iter().any(|s| s[0] == "commands sent"), "{f}");
}
