//! The viewer in a real browser (headless Chromium, driven over its DevTools WebSocket): what a
//! person would see. `tikitaka sim` with its viewer shows the field and 22 robots in their
//! colours where vision says they are; `tikitaka run` against it shows our AI's layers (roles
//! and, once the team has the ball, the feasible set in the score's colours); the log player
//! seeks to a goal of a recorded match and shows the score. Screenshots are kept in
//! `target/viewer-*.png` (printed by the test).
//!
//! Needs Chromium (`chromium` on PATH, or `TIKITAKA_CHROMIUM`); without it the test says so in
//! one line and passes, unless `TIKITAKA_REQUIRE_BROWSER=1` (CI installs it and sets that).
//! Needs multicast on loopback like the other network tests.

mod common;

use base64::Engine as _;
use futures_util::{SinkExt, StreamExt};
use serde_json::{Value, json};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use tikitaka::io::decode::decode_vision;
use tikitaka::io::multicast::{Endpoint, receiver_std};
use tokio_tungstenite::tungstenite::Message;

const EXE: &str = env!("CARGO_BIN_EXE_tikitaka");

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("TIKITAKA_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    ["chromium", "chromium-browser", "google-chrome", "chrome"]
        .iter()
        .flat_map(|name| std::env::split_paths(&path).map(move |d| d.join(name)))
        .find(|p| p.is_file())
}

/// Chromium, or `None` after saying why the test skips (a failure where it is required).
fn chromium_or_skip() -> Option<PathBuf> {
    let found = chromium();
    if found.is_none() {
        let required = std::env::var("TIKITAKA_REQUIRE_BROWSER").is_ok_and(|v| v == "1");
        assert!(
            !required,
            "TIKITAKA_REQUIRE_BROWSER=1 but no chromium on PATH (apt install chromium)"
        );
        eprintln!("skipped: no chromium on PATH (apt install chromium, or set TIKITAKA_CHROMIUM)");
    }
    found
}

/// Kills a child process when the test ends, however it ends.
struct Process(Child);

impl Drop for Process {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

type Socket =
    tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

/// One headless Chromium with one page, driven over the DevTools protocol.
struct Browser {
    _process: Process,
    _profile: tempfile::TempDir,
    ws: Socket,
    session: String,
    next_id: u64,
}

impl Browser {
    async fn open(exe: &Path, url: &str) -> Self {
        let profile = tempfile::tempdir().unwrap();
        let mut child = Command::new(exe)
            .args([
                "--headless=new",
                "--no-sandbox",
                "--disable-gpu",
                "--disable-dev-shm-usage",
                "--no-first-run",
                "--remote-debugging-port=0",
                "--window-size=1400,900",
            ])
            .arg(format!("--user-data-dir={}", profile.path().display()))
            .arg("about:blank")
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start chromium");
        let stderr = child.stderr.take().unwrap();
        let process = Process(child);
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                if let Some(at) = line.find("ws://") {
                    let _ = tx.send(line[at..].trim().to_string());
                }
            }
        });
        let endpoint = rx
            .recv_timeout(Duration::from_secs(60))
            .expect("chromium prints its DevTools address");
        let (ws, _) = tokio_tungstenite::connect_async(&endpoint)
            .await
            .expect("connect to chromium's DevTools");
        let mut browser = Self {
            _process: process,
            _profile: profile,
            ws,
            session: String::new(),
            next_id: 1,
        };
        let target = browser
            .call("Target.createTarget", json!({ "url": url }))
            .await;
        let target = target["targetId"].as_str().unwrap().to_string();
        let attached = browser
            .call(
                "Target.attachToTarget",
                json!({ "targetId": target, "flatten": true }),
            )
            .await;
        browser.session = attached["sessionId"].as_str().unwrap().to_string();
        browser
    }

    /// Sends one DevTools command (to the page once attached) and returns its result.
    async fn call(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        let mut msg = json!({ "id": id, "method": method, "params": params });
        if !self.session.is_empty() {
            msg["sessionId"] = json!(self.session);
        }
        self.ws
            .send(Message::Text(msg.to_string().into()))
            .await
            .unwrap();
        loop {
            let m = tokio::time::timeout(Duration::from_secs(30), self.ws.next())
                .await
                .unwrap_or_else(|_| panic!("no answer to {method}"))
                .expect("DevTools socket open")
                .unwrap();
            let Message::Text(text) = m else { continue };
            let v: Value = serde_json::from_str(text.as_str()).unwrap();
            if v["id"] == json!(id) {
                assert!(v.get("error").is_none(), "{method}: {v}");
                return v["result"].clone();
            }
        }
    }

    /// Evaluates JavaScript in the page and returns its value (JSON).
    async fn eval(&mut self, expression: &str) -> Value {
        let r = self
            .call(
                "Runtime.evaluate",
                json!({ "expression": expression, "returnByValue": true, "awaitPromise": true }),
            )
            .await;
        assert!(r.get("exceptionDetails").is_none(), "{expression}: {r}");
        r["result"]["value"].clone()
    }

    /// Polls `expression` until it is truthy; returns its value.
    async fn wait_for(&mut self, expression: &str, timeout: Duration) -> Value {
        let end = Instant::now() + timeout;
        loop {
            let v = self.eval(expression).await;
            if !(v.is_null() || v == json!(false) || v == json!(0)) {
                return v;
            }
            assert!(
                Instant::now() < end,
                "the page never showed `{expression}` within {timeout:?}"
            );
            tokio::time::sleep(Duration::from_millis(200)).await;
        }
    }

    /// Saves a screenshot of the page beside the build (`target/NAME`) and prints where.
    async fn screenshot(&mut self, name: &str) {
        let r = self
            .call("Page.captureScreenshot", json!({ "format": "png" }))
            .await;
        let png = base64::engine::general_purpose::STANDARD
            .decode(r["data"].as_str().unwrap())
            .unwrap();
        assert!(png.starts_with(b"\x89PNG"), "a PNG screenshot");
        let path = artifact_dir().join(name);
        std::fs::write(&path, png).unwrap();
        eprintln!("screenshot: {}", path.display());
    }
}

/// `target/` (or CARGO_TARGET_DIR), which outlives CI's temporary clone.
fn artifact_dir() -> PathBuf {
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The colours the page drew inside each robot's disc (a grid of pixels within 0.6 of its
/// radius: the id label covers some), with the robot's team and position as
/// the frame gave them.
const ROBOT_PIXELS: &str = r#"(() => {
  const t = window.tikitaka, f = t.state.frame;
  if (!f || t.state.drawn.robots.length === 0) return null;
  const g = document.getElementById('field').getContext('2d');
  const dpr = window.devicePixelRatio || 1;
  return t.state.drawn.robots.map((d) => {
    const r = f.robots.find((r) => r.team === d.team && r.id === d.id);
    const rgb = [];
    for (let i = -2; i <= 2; i++) for (let j = -2; j <= 2; j++) {
      if (i * i + j * j > 4) continue;
      const x = d.x + i * d.radius * 0.3, y = d.y + j * d.radius * 0.3;
      const p = g.getImageData(Math.round(x * dpr), Math.round(y * dpr), 1, 1).data;
      rgb.push([p[0], p[1], p[2]]);
    }
    return { team: d.team, id: d.id, pos: r.pos, rgb };
  });
})()"#;

fn is_blue(p: &[u64]) -> bool {
    p[2] > p[0] + 80
}

fn is_yellow(p: &[u64]) -> bool {
    p[0] > p[2] + 80 && p[1] > p[2] + 60
}

/// The id label (white or black) and its anti-aliased edge.
fn is_label(p: &[u64]) -> bool {
    p.iter().all(|&c| c > 170) || p.iter().all(|&c| c < 70)
}

/// The chosen pass / shot layer's magenta (#ff3df2) and its blends with a blue or a yellow
/// disc: the decision's arrow is drawn over the robots, and in CI it once crossed one as the
/// page was sampled.
fn is_decision_overlay(p: &[u64]) -> bool {
    p[0] > 150 && p[1] < 150 && p[2] > 100
}

/// Each robot's disc is mostly its team's colour where the label (and the decision's arrow
/// across it) leaves it (edges blend), and nowhere the other team's.
fn check_robot_colours(robots: &Value) {
    for r in robots.as_array().unwrap() {
        let samples: Vec<Vec<u64>> = r["rgb"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| {
                p.as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_u64().unwrap())
                    .collect()
            })
            .collect();
        let (own, other): (fn(&[u64]) -> bool, fn(&[u64]) -> bool) =
            match r["team"].as_str().unwrap() {
                "blue" => (is_blue, is_yellow),
                _ => (is_yellow, is_blue),
            };
        let coloured: Vec<&Vec<u64>> = samples
            .iter()
            .filter(|p| !is_label(p) && !is_decision_overlay(p))
            .collect();
        let mine = coloured.iter().filter(|p| own(p)).count();
        assert!(
            mine >= 5 && 3 * mine >= 2 * coloured.len() && !samples.iter().any(|p| other(p)),
            "robot drawn in the wrong colour ({mine} of {} pixels its team's): {r}",
            coloured.len()
        );
    }
}

/// Positions of every robot in one vision packet per camera (merged), by (team, id).
fn vision_positions(port: u16) -> Vec<(String, u32, [f32; 2])> {
    let ep = Endpoint::new("224.5.23.2".parse().unwrap(), port).on("127.0.0.1".parse().unwrap());
    let socket = receiver_std(&ep).expect("join the vision group on loopback");
    socket.set_nonblocking(false).unwrap();
    socket
        .set_read_timeout(Some(Duration::from_millis(200)))
        .unwrap();
    let mut buf = vec![0u8; 65536];
    let mut seen: Vec<(String, u32, [f32; 2])> = Vec::new();
    let end = Instant::now() + Duration::from_secs(10);
    while Instant::now() < end && seen.len() < 22 {
        let Ok(n) = socket.recv(&mut buf) else {
            continue;
        };
        let Some(d) = decode_vision(&buf[..n]).ok().and_then(|p| p.detection) else {
            continue;
        };
        for (team, robots) in [("blue", &d.robots_blue), ("yellow", &d.robots_yellow)] {
            for r in robots {
                let id = r.robot_id.unwrap_or(99);
                if !seen.iter().any(|s| s.0 == team && s.1 == id) {
                    seen.push((team.into(), id, [r.x / 1000.0, r.y / 1000.0]));
                }
            }
        }
    }
    seen
}

/// Ports of the test's own (`common::ports_config`), and our team's commands to the simulator.
fn configs(dir: &Path, base: u16) -> [PathBuf; 2] {
    let radio = dir.join("radio.toml");
    std::fs::write(&radio, "[radio]\nbackend = \"grsim\"\n").unwrap();
    [common::ports_config("viewer", base), radio]
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_page_shows_the_simulator_and_our_team() {
    let Some(chrome) = chromium_or_skip() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let [ports, radio] = configs(dir.path(), 44600);
    let (ports, radio) = (ports.to_str().unwrap(), radio.to_str().unwrap());
    let _sim = Process(
        Command::new(EXE)
            .args(["--config", ports, "--view", "127.0.0.1:44690", "sim"])
            .args([
                "--no-referee",
                "--vision",
                "224.5.23.2:44600",
                "--seconds",
                "90",
            ])
            .env("RUST_LOG", "warn")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start tikitaka sim"),
    );
    // Nobody commands the robots yet: they stand where vision says.
    let vision = vision_positions(44600);
    assert_eq!(vision.len(), 22, "vision shows 11 v 11: {vision:?}");
    let mut page = Browser::open(&chrome, "http://127.0.0.1:44690/").await;
    page.wait_for(
        "window.tikitaka && window.tikitaka.state.drawn.robots.length === 22 && window.tikitaka.state.drawn.field",
        Duration::from_secs(30),
    )
    .await;
    let robots = page.eval(ROBOT_PIXELS).await;
    check_robot_colours(&robots);
    for (team, id, pos) in &vision {
        let drawn = robots
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["team"] == json!(team) && r["id"] == json!(id))
            .unwrap_or_else(|| panic!("{team} {id} is not drawn: {robots}"));
        let x = drawn["pos"][0].as_f64().unwrap() as f32;
        let y = drawn["pos"][1].as_f64().unwrap() as f32;
        assert!(
            (x - pos[0]).hypot(y - pos[1]) < 0.05,
            "{team} {id} drawn at ({x}, {y}), vision says {pos:?}"
        );
    }
    // Field lines: the centre of the field is the centre line's white.
    let centre = page
        .eval(
            "(() => { const [x, y] = window.tikitaka.toCanvas(0, 1.5); const d = window.devicePixelRatio || 1; \
             const p = document.getElementById('field').getContext('2d').getImageData(Math.round(x * d), Math.round(y * d), 1, 1).data; return [p[0], p[1], p[2]]; })()",
        )
        .await;
    assert!(
        centre
            .as_array()
            .unwrap()
            .iter()
            .all(|v| v.as_u64().unwrap() > 180),
        "the centre line is drawn: {centre}"
    );
    page.screenshot("viewer-sim.png").await;

    // Our team against it: the page of `run` shows the AI's layers.
    let _run = Process(
        Command::new(EXE)
            .args(["--config", ports, "--config", radio])
            .args(["--view", "127.0.0.1:44691", "run"])
            .args(["--color", "blue", "--seconds", "80"])
            .env("RUST_LOG", "warn")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start tikitaka run"),
    );
    let mut team = Browser::open(&chrome, "http://127.0.0.1:44691/").await;
    let roles = team
        .wait_for(
            "(() => { const f = window.tikitaka && window.tikitaka.state.frame; \
             return f && f.ai && f.ai.robots.length === 11 && f.ai.robots.map((r) => r.role); })()",
            Duration::from_secs(30),
        )
        .await;
    assert!(
        roles.as_array().unwrap().iter().any(|r| r == "keeper"),
        "{roles}"
    );
    // Once a leader has searched its passes, the feasible set is drawn in the score's colours.
    let feasible = team
        .wait_for(
            "(() => { const t = window.tikitaka; const f = t.state.frame; \
             if (!f || !f.ai || f.ai.feasible.length === 0 || t.state.drawn.feasible === 0) return null; \
             const d = window.devicePixelRatio || 1, g = document.getElementById('field').getContext('2d'); \
             const best = f.ai.feasible[0]; const [x, y] = t.toCanvas(best.pos[0], best.pos[1]); \
             const p = g.getImageData(Math.round(x * d), Math.round(y * d), 1, 1).data; \
             return { n: f.ai.feasible.length, drawn: t.state.drawn.feasible, score: best.score, \
                      want: t.scoreColor(best.score), rgb: [p[0], p[1], p[2]] }; })()",
            Duration::from_secs(60),
        )
        .await;
    let want = feasible["want"].as_str().unwrap().to_string();
    let rgb = format!(
        "rgb({},{},{})",
        feasible["rgb"][0], feasible["rgb"][1], feasible["rgb"][2]
    );
    assert_eq!(
        feasible["n"], feasible["drawn"],
        "every member sent is drawn: {feasible}"
    );
    // The best member may lie under a robot or a label; its colour is the scale's at its score.
    assert!(
        rgb == want || feasible["score"].as_f64().unwrap() > 0.99,
        "feasible point colour {rgb}, want {want}: {feasible}"
    );
    check_robot_colours(&team.eval(ROBOT_PIXELS).await);
    team.screenshot("viewer-run.png").await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_log_player_seeks_to_a_goal_and_shows_the_score() {
    let Some(chrome) = chromium_or_skip() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("match.log.gz");
    // Against robots that stand still our team scores within the first half.
    let out = Command::new(EXE)
        .args([
            "--no-view",
            "match",
            "--seconds",
            "40",
            "--yellow",
            "idle",
            "--seed",
            "1",
        ])
        .arg("--record")
        .arg(&log)
        .arg("--json")
        .env("RUST_LOG", "warn")
        .output()
        .expect("play a match");
    assert!(out.status.success());
    let report: Value =
        serde_json::from_str(String::from_utf8_lossy(&out.stdout).lines().last().unwrap()).unwrap();
    let goals = report["goals"].as_array().unwrap().len();
    assert!(goals >= 1, "a goal to seek to: {report}");
    let _player = Process(
        Command::new(EXE)
            .args(["--view", "127.0.0.1:44692", "view"])
            .arg(&log)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start tikitaka view"),
    );
    // The server loads the log before it listens.
    let mut page = None;
    for _ in 0..100 {
        if std::net::TcpStream::connect("127.0.0.1:44692").is_ok() {
            page = Some(Browser::open(&chrome, "http://127.0.0.1:44692/").await);
            break;
        }
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    let mut page = page.expect("the log player listens");
    let events = page
        .wait_for(
            "window.tikitaka && window.tikitaka.state.hello && window.tikitaka.state.hello.events",
            Duration::from_secs(30),
        )
        .await;
    let goal = events
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["kind"] == "goal")
        .unwrap_or_else(|| panic!("the timeline marks the goal: {events}"))
        .clone();
    assert!(goal["label"].as_str().unwrap().contains("1 : 0"), "{goal}");
    // The player's goal button is there, and a seek a second past the goal shows the score.
    let buttons = page
        .eval("[...document.querySelectorAll('#events button.goal')].length")
        .await;
    assert!(buttons.as_u64().unwrap() >= 1, "{buttons}");
    let t = goal["t"].as_f64().unwrap() + 1.0;
    page.eval(&format!(
        "window.tikitaka.pause(); window.tikitaka.seek({t}); true"
    ))
    .await;
    let shown = page
        .wait_for(
            &format!(
                "(() => {{ const p = window.tikitaka.state.playback; \
                 return p && !p.playing && Math.abs(p.t - {t}) < 0.05 && \
                 [document.getElementById('blue-score').textContent, document.getElementById('yellow-score').textContent]; }})()"
            ),
            Duration::from_secs(30),
        )
        .await;
    assert_eq!(shown, json!(["1", "0"]), "the score after the first goal");
    // The ball is drawn, and the frame has our AI's layers from the log.
    let ai = page
        .eval("(() => { const f = window.tikitaka.state.frame; return f.ball !== null && f.ai !== null && f.ai.robots.length; })()")
        .await;
    assert!(
        ai.as_u64().unwrap() >= 6,
        "AI layers in the recorded log: {ai}"
    );
    page.screenshot("viewer-log.png").await;
}
