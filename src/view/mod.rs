//! The web viewer: a page served by the binary itself that draws the field, robots, ball,
//! referee state and our AI's layers (feasible set, chosen pass, roles, targets), live from
//! `run`, `sim`, `match --realtime` and `referee`, or from a log file (`tikitaka view FILE`).
//!
//! - `frame`: what one picture holds (JSON over the WebSocket, and the AI layers in our logs).
//! - `server`: the HTTP/WebSocket server on its own thread; the page's files are embedded.
//! - `player`: a log loaded into frames and a timeline (goals, fouls, kicks, commands).
//! - `style`: the field's markings and the score's colour scale, for the page and the PNGs.
//!
//! A program publishes through a [`Viewer`]: building and serializing a frame happens only while
//! a page is connected, at most `view.rate_hz` times a second, and never waits for the page.

pub mod frame;
pub mod player;
pub mod server;
pub mod style;

pub use frame::ViewFrame;

use crate::config::ViewConfig;
use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};
use tokio::sync::watch;

/// SSL log message type of our AI layers (JSON of `frame::AiView`), written beside vision and
/// referee messages. The league's tools skip message types they do not know.
pub const AI_LAYERS_MESSAGE_TYPE: i32 = 1000;

/// A frame handed to the pages, serialized on the viewer's thread by the first page that sends
/// it (the program's tick only builds it).
#[derive(Default)]
pub struct Published {
    frame: Option<ViewFrame>,
    message: std::sync::OnceLock<Arc<str>>,
}

impl Published {
    /// The WebSocket message (`None` before the first frame).
    pub fn message(&self) -> Option<Arc<str>> {
        let frame = self.frame.as_ref()?;
        Some(
            self.message
                .get_or_init(|| match frame_message(frame) {
                    Ok(m) => Arc::from(m),
                    Err(e) => {
                        tracing::debug!("viewer: frame not serialized: {e}");
                        Arc::from("")
                    }
                })
                .clone(),
        )
        .filter(|m| !m.is_empty())
    }
}

/// The live side of the viewer: the program hands it frames, the server's pages get the newest.
pub struct Viewer {
    frames: watch::Sender<Arc<Published>>,
    watchers: Arc<AtomicUsize>,
    addr: SocketAddr,
    min_interval: Duration,
    last: Option<Instant>,
}

impl Viewer {
    /// Starts the server at `view.addr` when `[view]` enables it (`--view`, `--no-view`). A
    /// port that cannot be bound costs one warning and no viewer: the program plays on.
    pub fn start(config: &ViewConfig, program: &str) -> Option<Self> {
        if !config.enabled {
            return None;
        }
        let addr = config.addr;
        let (tx, rx) = watch::channel(Arc::new(Published::default()));
        let watchers = Arc::new(AtomicUsize::new(0));
        let source = server::Source::Live {
            frames: rx,
            watchers: watchers.clone(),
        };
        match server::spawn(addr, source) {
            Ok(bound) => {
                tracing::info!("{program}: viewer on http://{bound}/");
                Some(Self {
                    frames: tx,
                    watchers,
                    addr: bound,
                    min_interval: Duration::from_secs_f64(1.0 / config.rate_hz.max(0.1) as f64),
                    last: None,
                })
            }
            Err(e) => {
                tracing::warn!(
                    "{program}: no viewer: cannot listen on {addr} ({e}); set another with --view ADDR:PORT or [view] addr"
                );
                None
            }
        }
    }

    /// The address the server listens on.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Whether a page is connected and the next frame is due: only then is one worth building.
    pub fn due(&self) -> bool {
        self.watchers.load(Ordering::Relaxed) > 0
            && self.last.is_none_or(|t| t.elapsed() >= self.min_interval)
    }

    /// Builds a frame with `make` and hands it to the pages, when one is due (see [`Self::due`]).
    pub fn offer(viewer: &mut Option<Self>, make: impl FnOnce() -> ViewFrame) {
        if let Some(v) = viewer.as_mut()
            && v.due()
        {
            v.publish(make());
        }
    }

    /// Hands a frame to the pages (replacing one they have not taken yet). It is serialized
    /// later, on the viewer's thread.
    pub fn publish(&mut self, frame: ViewFrame) {
        self.last = Some(Instant::now());
        self.frames.send_replace(Arc::new(Published {
            frame: Some(frame),
            message: std::sync::OnceLock::new(),
        }));
    }
}

/// The WebSocket message of a live frame.
pub fn frame_message(frame: &ViewFrame) -> serde_json::Result<String> {
    let body = serde_json::to_string(frame)?;
    Ok(format!(r#"{{"type":"frame","frame":{body}}}"#))
}
