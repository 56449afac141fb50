//! The viewer's web server in-process: what it serves and refuses, the live stream to several
//! pages, a malformed message that closes only its own page, and a slow page that gets the
//! newest frame instead of a backlog.

use futures_util::{SinkExt, StreamExt};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;
use tikitaka::config::ViewConfig;
use tikitaka::view::{ViewFrame, Viewer};
use tokio_tungstenite::tungstenite::Message;
use tokio_tungstenite::tungstenite::client::IntoClientRequest;

fn start() -> Viewer {
    let config = ViewConfig {
        addr: "127.0.0.1:0".parse().unwrap(),
        rate_hz: 1000.0,
        ..ViewConfig::default()
    };
    Viewer::start(&config, "test").expect("the viewer starts on a free port")
}

/// A raw HTTP/1.1 request; returns the status code and the body.
fn http(addr: SocketAddr, method: &str, path: &str) -> (u16, String) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    write!(
        s,
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n"
    )
    .unwrap();
    let mut out = String::new();
    let _ = s.read_to_string(&mut out);
    let status = out
        .split_whitespace()
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    (status, out)
}

#[test]
fn serves_the_page_and_refuses_the_rest() {
    let viewer = start();
    let addr = viewer.addr();
    let (code, page) = http(addr, "GET", "/");
    assert_eq!(code, 200, "{page}");
    assert!(page.contains("text/html") && page.contains("<canvas id=\"field\""));
    let (code, js) = http(addr, "GET", "/viewer.js");
    assert_eq!(code, 200);
    assert!(js.contains("text/javascript") && js.contains("new WebSocket"));
    let (code, css) = http(addr, "GET", "/viewer.css");
    assert_eq!(code, 200);
    assert!(css.contains("text/css"));
    assert_eq!(http(addr, "GET", "/etc/passwd").0, 404);
    assert_eq!(http(addr, "GET", "/../Cargo.toml").0, 404);
    assert_eq!(http(addr, "POST", "/").0, 405);
    assert_eq!(http(addr, "DELETE", "/viewer.js").0, 405);
    // The stream only as a WebSocket.
    let (code, _) = http(addr, "GET", "/ws");
    assert!((400..500).contains(&code), "plain GET /ws: {code}");
}

fn frame(t: f64) -> ViewFrame {
    ViewFrame {
        t,
        source: "test".into(),
        ..ViewFrame::default()
    }
}

/// The `t` of a frame message (None for other messages).
fn frame_time(m: &Message) -> Option<f64> {
    let Message::Text(text) = m else { return None };
    let v: serde_json::Value = serde_json::from_str(text.as_str()).ok()?;
    (v["type"] == "frame").then(|| v["frame"]["t"].as_f64())?
}

/// Waits until the server counts a page as watching (`due` turns true).
async fn wait_watching(viewer: &Viewer) {
    for _ in 0..500 {
        if viewer.due() {
            return;
        }
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    panic!("no page counted as watching");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_malformed_message_closes_only_its_page() {
    let mut viewer = start();
    assert!(!viewer.due(), "no page: no frame is worth building");
    let url = format!("ws://{}/ws", viewer.addr());
    let (mut bad, _) = tokio_tungstenite::connect_async(&url).await.unwrap();
    let (mut good, _) = tokio_tungstenite::connect_async(&url).await.unwrap();
    wait_watching(&viewer).await;
    for ws in [&mut bad, &mut good] {
        let hello = ws.next().await.unwrap().unwrap();
        assert!(
            hello.to_text().unwrap().contains(r#""mode":"live""#),
            "{hello:?}"
        );
    }
    viewer.publish(frame(1.0));
    for ws in [&mut bad, &mut good] {
        let m = ws.next().await.unwrap().unwrap();
        assert_eq!(frame_time(&m), Some(1.0), "{m:?}");
    }
    bad.send(Message::Text("{\"cmd\": \"rm -rf\"".into()))
        .await
        .unwrap();
    let closed = tokio::time::timeout(Duration::from_secs(5), async {
        loop {
            match bad.next().await {
                Some(Ok(Message::Close(frame))) => return frame,
                Some(Ok(_)) => continue,
                _ => return None,
            }
        }
    })
    .await
    .expect("the server closes the page that sent garbage");
    assert!(closed.is_some_and(|f| u16::from(f.code) == 1008));
    viewer.publish(frame(2.0));
    let m = tokio::time::timeout(Duration::from_secs(5), good.next())
        .await
        .expect("the other page still gets frames")
        .unwrap()
        .unwrap();
    assert_eq!(frame_time(&m), Some(2.0));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_slow_page_gets_the_newest_frame_not_a_backlog() {
    let mut viewer = start();
    let url = format!("ws://{}/ws", viewer.addr());
    let (mut ws, _) = tokio_tungstenite::connect_async(&url).await.unwrap();
    wait_watching(&viewer).await;
    let _hello = ws.next().await.unwrap().unwrap();
    // The page reads nothing while the program publishes a thousand frames.
    for i in 0..1000 {
        viewer.publish(frame(i as f64));
    }
    tokio::time::sleep(Duration::from_millis(200)).await;
    let mut seen = Vec::new();
    while let Ok(Some(Ok(m))) = tokio::time::timeout(Duration::from_millis(300), ws.next()).await {
        if let Some(t) = frame_time(&m) {
            seen.push(t);
        }
    }
    assert_eq!(
        seen.last(),
        Some(&999.0),
        "the newest frame arrives: {seen:?}"
    );
    assert!(
        seen.windows(2).all(|w| w[0] < w[1]),
        "frames arrive newest-first, never an older one again: {seen:?}"
    );
    // The publisher outran the socket: frames it could not send yet were replaced, not queued
    // (how many got through depends on the machine; a queue would deliver all 1000).
    assert!(
        seen.len() < 500,
        "a backlog was sent: {} frames",
        seen.len()
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_page_of_another_site_may_not_read_the_stream() {
    let viewer = start();
    let mut request = format!("ws://{}/ws", viewer.addr())
        .into_client_request()
        .unwrap();
    request
        .headers_mut()
        .insert("Origin", "http://evil.example".parse().unwrap());
    let err = tokio_tungstenite::connect_async(request)
        .await
        .expect_err("a cross-origin WebSocket is refused");
    let text = err.to_string();
    assert!(text.contains("403"), "{text}");
    // Its own page's origin is fine.
    let mut own = format!("ws://{}/ws", viewer.addr())
        .into_client_request()
        .unwrap();
    own.headers_mut().insert(
        "Origin",
        format!("http://{}", viewer.addr()).parse().unwrap(),
    );
    assert!(tokio_tungstenite::connect_async(own).await.is_ok());
}
