//! The viewer's web server: the page (embedded in the binary), and one WebSocket per page
//! that streams frames, live or from a loaded log.
//!
//! It runs on its own thread with its own small tokio runtime, so a program without tokio
//! (`sim`, `match --realtime`) can serve it and a busy team loop never waits for it: the loop
//! only replaces the newest frame in a `watch` channel; each client sends the newest frame
//! whenever its socket is ready (the first to send it serializes it, here, not in the loop), so
//! a slow page gets fewer frames and nobody else notices.

use super::player::{Playback, Recording};
use axum::Router;
use axum::extract::State;
use axum::extract::ws::{CloseFrame, Message, WebSocket, WebSocketUpgrade, close_code};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use serde::Deserialize;
use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;
use tokio::sync::watch;

/// The page's files, built into the binary (no build step, no CDN).
const INDEX_HTML: &str = include_str!("assets/index.html");
const VIEWER_JS: &str = include_str!("assets/viewer.js");
const VIEWER_CSS: &str = include_str!("assets/viewer.css");

/// Where a page's frames come from.
#[derive(Clone)]
pub enum Source {
    /// The newest frame of a running program.
    Live {
        frames: watch::Receiver<Arc<super::Published>>,
        /// Pages connected now: the program builds frames only while one watches.
        watchers: Arc<AtomicUsize>,
    },
    /// A loaded log; every page plays it on its own.
    Log {
        recording: Arc<Recording>,
        rate_hz: f32,
    },
}

/// What a page may send: only the log player's controls. Anything else closes that page's
/// socket (and only that one).
#[derive(Debug, Deserialize, PartialEq)]
#[serde(tag = "cmd", rename_all = "lowercase", deny_unknown_fields)]
pub enum ClientMessage {
    Play,
    Pause,
    /// Seek to `t` seconds since the log's start.
    Seek {
        t: f64,
    },
    /// Playback speed, ×0.25 … ×8.
    Speed {
        value: f64,
    },
    /// Keep-alive; answered by nothing.
    Ping,
}

impl ClientMessage {
    /// Parses and range-checks one message from a page.
    pub fn parse(text: &str) -> Result<Self, String> {
        let m: ClientMessage = serde_json::from_str(text).map_err(|e| e.to_string())?;
        match m {
            ClientMessage::Seek { t } if !t.is_finite() => Err("seek time must be finite".into()),
            ClientMessage::Speed { value } if !(0.25..=8.0).contains(&value) => {
                Err(format!("speed must be 0.25..8, is {value}"))
            }
            m => Ok(m),
        }
    }
}

/// Binds `addr` now (so a port in use is reported to the caller), then serves on a thread of
/// its own. Returns the bound address (port 0 picks a free one).
pub fn spawn(addr: SocketAddr, source: Source) -> std::io::Result<SocketAddr> {
    let listener = std::net::TcpListener::bind(addr)?;
    listener.set_nonblocking(true)?;
    let local = listener.local_addr()?;
    std::thread::Builder::new()
        .name("viewer".into())
        .spawn(move || {
            let runtime = match tokio::runtime::Builder::new_current_thread()
                .enable_all()
                .build()
            {
                Ok(r) => r,
                Err(e) => {
                    tracing::warn!("viewer: cannot start its runtime: {e}");
                    return;
                }
            };
            runtime.block_on(async move {
                let listener = match tokio::net::TcpListener::from_std(listener) {
                    Ok(l) => l,
                    Err(e) => {
                        tracing::warn!("viewer: {e}");
                        return;
                    }
                };
                if let Err(e) = axum::serve(listener, router(source)).await {
                    tracing::warn!("viewer stopped: {e}");
                }
            });
        })?;
    Ok(local)
}

/// The routes: the page, its script and style, the stream. Everything else is 404, other
/// methods 405 (axum's method router).
pub fn router(source: Source) -> Router {
    Router::new()
        .route(
            "/",
            get(|| async { asset("text/html; charset=utf-8", INDEX_HTML) }),
        )
        .route(
            "/viewer.js",
            get(|| async { asset("text/javascript; charset=utf-8", VIEWER_JS) }),
        )
        .route(
            "/viewer.css",
            get(|| async { asset("text/css; charset=utf-8", VIEWER_CSS) }),
        )
        .route("/ws", get(stream))
        .fallback(|| async { (StatusCode::NOT_FOUND, "not found\n") })
        .with_state(Arc::new(source))
}

fn asset(content_type: &'static str, body: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, content_type),
            (header::CACHE_CONTROL, "no-store"),
            (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        ],
        body,
    )
        .into_response()
}

/// A WebSocket from a page of this server only: a page of another site that the same browser
/// shows may not read the stream (its Origin names another host).
async fn stream(
    ws: WebSocketUpgrade,
    headers: HeaderMap,
    State(source): State<Arc<Source>>,
) -> Response {
    if !same_origin(&headers) {
        return (StatusCode::FORBIDDEN, "cross-origin WebSocket refused\n").into_response();
    }
    let source = (*source).clone();
    ws.on_upgrade(move |socket| async move {
        match source {
            Source::Live { frames, watchers } => live_client(socket, frames, watchers).await,
            Source::Log { recording, rate_hz } => log_client(socket, recording, rate_hz).await,
        }
    })
}

/// No Origin (not a browser) or one whose host:port is the Host the request was sent to.
fn same_origin(headers: &HeaderMap) -> bool {
    let Some(origin) = headers.get(header::ORIGIN).and_then(|o| o.to_str().ok()) else {
        return true;
    };
    let host = headers
        .get(header::HOST)
        .and_then(|h| h.to_str().ok())
        .unwrap_or("");
    let origin_host = origin
        .strip_prefix("http://")
        .or_else(|| origin.strip_prefix("https://"))
        .unwrap_or(origin);
    !host.is_empty() && origin_host == host
}

/// Counts a page as watching while it is connected.
struct Watching(Arc<AtomicUsize>);

impl Watching {
    fn new(w: Arc<AtomicUsize>) -> Self {
        w.fetch_add(1, Ordering::Relaxed);
        Self(w)
    }
}

impl Drop for Watching {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::Relaxed);
    }
}

async fn close(mut socket: WebSocket, reason: String) {
    tracing::debug!("viewer: closing a page's socket: {reason}");
    let reason: String = reason.chars().take(120).collect();
    let _ = socket
        .send(Message::Close(Some(CloseFrame {
            code: close_code::POLICY,
            reason: reason.into(),
        })))
        .await;
}

/// What a page sent: `Ok(None)` when the socket ended, `Err` for a message it may not send.
fn read(msg: Option<Result<Message, axum::Error>>) -> Result<Option<ClientMessage>, String> {
    match msg {
        None | Some(Err(_)) | Some(Ok(Message::Close(_))) => Ok(None),
        Some(Ok(Message::Text(t))) => ClientMessage::parse(t.as_str()).map(Some),
        Some(Ok(Message::Binary(_))) => Err("binary messages are not accepted".into()),
        Some(Ok(_)) => Ok(Some(ClientMessage::Ping)),
    }
}

async fn live_client(
    mut socket: WebSocket,
    mut frames: watch::Receiver<Arc<super::Published>>,
    watchers: Arc<AtomicUsize>,
) {
    let _watching = Watching::new(watchers);
    let hello = serde_json::json!({
        "type": "hello",
        "mode": "live",
        "style": super::style::page_style(),
    })
    .to_string();
    if socket.send(Message::Text(hello.into())).await.is_err() {
        return;
    }
    frames.mark_changed();
    loop {
        tokio::select! {
            changed = frames.changed() => {
                if changed.is_err() {
                    return;
                }
                let published = frames.borrow_and_update().clone();
                let Some(message) = published.message() else {
                    continue;
                };
                if socket.send(Message::Text(message.as_ref().into())).await.is_err() {
                    return;
                }
            }
            msg = socket.recv() => match read(msg) {
                Ok(None) => return,
                Ok(Some(_)) => {}
                Err(e) => return close(socket, e).await,
            },
        }
    }
}

async fn log_client(mut socket: WebSocket, recording: Arc<Recording>, rate_hz: f32) {
    if socket
        .send(Message::Text(recording.hello().into()))
        .await
        .is_err()
    {
        return;
    }
    let period = Duration::from_secs_f64(1.0 / rate_hz.clamp(1.0, 120.0) as f64);
    let mut ticker = tokio::time::interval(period);
    ticker.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let mut playback = Playback::new(recording.duration());
    let mut last = tokio::time::Instant::now();
    let mut sent: Option<usize> = None;
    loop {
        tokio::select! {
            _ = ticker.tick() => {
                let now = tokio::time::Instant::now();
                playback.advance((now - last).as_secs_f64());
                last = now;
                let index = recording.index_at(playback.position);
                // A paused page gets a frame only when something changed.
                if sent == Some(index) && !playback.playing {
                    continue;
                }
                sent = Some(index);
                let message = recording.frame_message(index, &playback);
                if socket.send(Message::Text(message.into())).await.is_err() {
                    return;
                }
            }
            msg = socket.recv() => match read(msg) {
                Ok(None) => return,
                Ok(Some(m)) => {
                    playback.apply(&m);
                    sent = None;
                }
                Err(e) => return close(socket, e).await,
            },
        }
    }
}
