//! The log player: an SSL log (plain or .gz, or one of the project's raw vision captures) read once into frames at the vision rate and a
//! timeline of what happened (referee commands, goals, fouls, kicks), then played to each page
//! on its own (play, pause, seek, ×0.25 … ×8).
//!
//! Vision goes through the same tracker as `run` (so a league log shows merged robots and a
//! ball with its predicted roll); referee messages give the score and state; our own logs
//! also carry the AI's layers (`AI_LAYERS_MESSAGE_TYPE`), which are shown from the moment they
//! were recorded until the next.

use super::AI_LAYERS_MESSAGE_TYPE;
use super::frame::{AiView, RefereeView, ViewFrame};
use super::server::ClientMessage;
use crate::config::{Config, TeamColor};
use crate::io::capture::CaptureReader;
use crate::io::decode::{decode_referee, decode_vision};
use crate::io::logfile::{LogReader, MessageType};
use crate::io::{FileFormat, sniff_format};
use crate::world::{Frame, Tracker};
use anyhow::Context as _;
use serde::Serialize;
use std::path::Path;
use std::sync::Arc;

/// Frames closer than this (s) are merged into one.
const FRAME_STEP: f64 = 1.0 / 60.0;

/// Something a timeline marks.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimelineEvent {
    /// Seconds since the log's start.
    pub t: f64,
    /// "goal", "foul", "kick" or "command".
    pub kind: &'static str,
    pub label: String,
}

/// One stored frame: the picture, and the AI layers in force (an index into `layers`).
struct Stored {
    frame: ViewFrame,
    layers: Option<usize>,
}

/// A whole log, ready to play.
pub struct Recording {
    name: String,
    start: f64,
    frames: Vec<Stored>,
    layers: Vec<Arc<AiView>>,
    pub events: Vec<TimelineEvent>,
    /// Messages that did not decode (skipped).
    pub bad_messages: u64,
}

/// What counts in the timeline from one referee message to the next.
#[derive(Default)]
struct RefereeMemory {
    command: Option<String>,
    score: (u32, u32),
    fouls: (u32, u32),
}

/// Builds a recording message by message.
struct Loader {
    tracker: Tracker,
    params: crate::physics::BallParams,
    frames: Vec<Stored>,
    layers: Vec<Arc<AiView>>,
    events: Vec<TimelineEvent>,
    memory: RefereeMemory,
    referee: Option<RefereeView>,
    blue_positive: Option<bool>,
    /// Record time of the first message (s).
    start: Option<f64>,
    /// The newest vision instant not yet turned into a frame: (capture time, record time).
    pending: Option<(f64, f64)>,
    bad: u64,
}

/// The tracker's frame in the player: the vision frame, blue as "ours" (colours stay right).
const VISION_FRAME: Frame = Frame {
    color: TeamColor::Blue,
    flip: false,
};

impl Loader {
    fn new(config: &Config) -> Self {
        Self {
            tracker: Tracker::new(config),
            params: config.ball_params(),
            frames: Vec::new(),
            layers: Vec::new(),
            events: Vec::new(),
            memory: RefereeMemory::default(),
            referee: None,
            blue_positive: None,
            start: None,
            pending: None,
            bad: 0,
        }
    }

    fn message(&mut self, kind: MessageType, payload: &[u8], t: f64) {
        let start = *self.start.get_or_insert(t);
        match kind {
            MessageType::Vision => {
                let Ok(p) = decode_vision(payload) else {
                    self.bad += 1;
                    return;
                };
                if let Some(g) = &p.geometry {
                    self.tracker.push_geometry(g);
                }
                let Some(d) = &p.detection else { return };
                // All cameras of one instant first, then the frame.
                if let Some((capture, _)) = self.pending
                    && d.t_capture > capture + 1e-4
                {
                    self.emit();
                }
                self.tracker.push_detection(d, t);
                if self.pending.is_none_or(|(c, _)| d.t_capture > c + 1e-4) {
                    self.pending = Some((d.t_capture, t));
                }
            }
            MessageType::Referee => {
                let Ok(r) = decode_referee(payload) else {
                    self.bad += 1;
                    return;
                };
                let view = RefereeView::from_packet(&r);
                self.memory.note(&view, &r, t - start, &mut self.events);
                self.blue_positive = r.blue_team_on_positive_half.or(self.blue_positive);
                self.referee = Some(view);
            }
            MessageType::Other(AI_LAYERS_MESSAGE_TYPE) => {
                match serde_json::from_slice::<AiView>(payload) {
                    Ok(a) => self.layers.push(Arc::new(a)),
                    Err(_) => self.bad += 1,
                }
            }
            _ => {}
        }
    }

    /// Turns the pending vision instant into a frame (at most one per `FRAME_STEP`), and its
    /// kicks into timeline events.
    fn emit(&mut self) {
        let (Some((capture, t)), Some(start)) = (self.pending, self.start) else {
            return;
        };
        for k in self.tracker.take_kicks() {
            let by = k.kicker.map_or("kick".to_string(), |r| {
                format!("kick by {:?} {}", r.color, r.id)
            });
            self.events.push(TimelineEvent {
                t: t - start,
                kind: "kick",
                label: format!(
                    "{} {:.1} m/s{}",
                    by.to_lowercase(),
                    k.speed,
                    if k.chip { " (chip)" } else { "" }
                ),
            });
        }
        if self
            .frames
            .last()
            .is_some_and(|f| t - f.frame.t < FRAME_STEP - 1e-4)
        {
            return;
        }
        let world = self.tracker.world_at(capture, &VISION_FRAME);
        let mut frame = ViewFrame::from_world("log", &world, VISION_FRAME, &self.params);
        frame.t = t;
        frame.referee = self.referee.clone();
        let layers = self.layers.len().checked_sub(1);
        let team = layers
            .and_then(|i| self.layers[i].team)
            .unwrap_or(TeamColor::Blue);
        let positive = self
            .blue_positive
            .is_some_and(|b| b == (team == TeamColor::Blue));
        frame.our_goal_x = if positive { 1.0 } else { -1.0 };
        self.frames.push(Stored { frame, layers });
    }
}

impl Recording {
    /// Reads the log at `path` (plain or .gz). `config` gives the tracker's settings and the
    /// ball model. Messages that do not decode are counted and skipped.
    pub fn load(path: &Path, config: &Config) -> anyhow::Result<Self> {
        let mut loader = Loader::new(config);
        let format =
            sniff_format(path).with_context(|| format!("cannot read {}", path.display()))?;
        match format {
            FileFormat::SslLog => {
                let reader = LogReader::open(path)
                    .with_context(|| format!("cannot open log {}", path.display()))?;
                for rec in reader {
                    let rec = rec.with_context(|| format!("in log {}", path.display()))?;
                    loader.message(rec.kind, &rec.payload, rec.t_ns as f64 * 1e-9);
                }
            }
            // The project's raw vision captures (`tikitaka capture`): vision only.
            FileFormat::RawCapture => {
                let reader = CaptureReader::open(path)
                    .with_context(|| format!("cannot open capture {}", path.display()))?;
                for rec in reader {
                    let rec = rec.with_context(|| format!("in capture {}", path.display()))?;
                    loader.message(MessageType::Vision, &rec.payload, rec.t_ns as f64 * 1e-9);
                }
            }
        }
        loader.emit();
        if loader.frames.is_empty() {
            anyhow::bail!("{}: no vision frames to show", path.display());
        }
        loader.events.sort_by(|a, b| a.t.total_cmp(&b.t));
        Ok(Self {
            name: path
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
            start: loader.start.unwrap_or(0.0),
            frames: loader.frames,
            layers: loader.layers,
            events: loader.events,
            bad_messages: loader.bad,
        })
    }

    /// Seconds from the log's start to its last frame.
    pub fn duration(&self) -> f64 {
        self.frames
            .last()
            .map_or(0.0, |f| (f.frame.t - self.start).max(0.0))
    }

    pub fn len(&self) -> usize {
        self.frames.len()
    }

    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    /// The frame shown at `position` seconds since the start: the last one not after it.
    pub fn index_at(&self, position: f64) -> usize {
        let t = self.start + position;
        self.frames
            .partition_point(|f| f.frame.t <= t + 1e-9)
            .saturating_sub(1)
    }

    /// The frame at `index` with its AI layers.
    pub fn frame(&self, index: usize) -> ViewFrame {
        let Some(stored) = self
            .frames
            .get(index.min(self.frames.len().saturating_sub(1)))
        else {
            return ViewFrame::default();
        };
        let mut frame = stored.frame.clone();
        frame.ai = stored.layers.map(|i| (*self.layers[i]).clone());
        frame.stat("log", &self.name);
        frame.stat("frame", format!("{} / {}", index + 1, self.frames.len()));
        frame
    }

    /// The first message a page gets: what the log is and its timeline.
    pub fn hello(&self) -> String {
        serde_json::json!({
            "type": "hello",
            "mode": "log",
            "name": self.name,
            "duration": self.duration(),
            "events": self.events,
            "style": super::style::page_style(),
        })
        .to_string()
    }

    /// The WebSocket message of frame `index` at this playback state.
    pub fn frame_message(&self, index: usize, playback: &Playback) -> String {
        let frame = serde_json::to_string(&self.frame(index)).unwrap_or_else(|_| "null".into());
        let playback = serde_json::to_string(playback).unwrap_or_else(|_| "null".into());
        format!(r#"{{"type":"frame","playback":{playback},"frame":{frame}}}"#)
    }
}

impl RefereeMemory {
    /// Adds to the timeline what changed since the last referee message.
    fn note(
        &mut self,
        view: &RefereeView,
        r: &crate::proto::Referee,
        t: f64,
        events: &mut Vec<TimelineEvent>,
    ) {
        if self.command.as_deref() != Some(view.command.as_str()) {
            events.push(TimelineEvent {
                t,
                kind: "command",
                label: view.command.clone(),
            });
            self.command = Some(view.command.clone());
        }
        let score = (view.blue_score, view.yellow_score);
        if score.0 > self.score.0 || score.1 > self.score.1 {
            let by = if score.0 > self.score.0 {
                &view.blue
            } else {
                &view.yellow
            };
            events.push(TimelineEvent {
                t,
                kind: "goal",
                label: format!("goal {by}: {} : {}", score.0, score.1),
            });
        }
        self.score = score;
        let fouls = (
            r.blue.foul_counter.unwrap_or(0),
            r.yellow.foul_counter.unwrap_or(0),
        );
        for (now, before, team) in [
            (fouls.0, self.fouls.0, &view.blue),
            (fouls.1, self.fouls.1, &view.yellow),
        ] {
            if now > before {
                events.push(TimelineEvent {
                    t,
                    kind: "foul",
                    label: format!("foul by {team} ({now})"),
                });
            }
        }
        self.fouls = fouls;
    }
}

/// One page's place in the log.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Playback {
    /// Seconds since the log's start.
    #[serde(rename = "t")]
    pub position: f64,
    pub playing: bool,
    pub speed: f64,
    pub duration: f64,
}

impl Playback {
    pub fn new(duration: f64) -> Self {
        Self {
            position: 0.0,
            playing: true,
            speed: 1.0,
            duration,
        }
    }

    /// Moves on by `dt` wall-clock seconds while playing; stops at the end.
    pub fn advance(&mut self, dt: f64) {
        if !self.playing {
            return;
        }
        self.position = (self.position + dt * self.speed).min(self.duration);
        if self.position >= self.duration {
            self.playing = false;
        }
    }

    pub fn apply(&mut self, m: &ClientMessage) {
        match *m {
            ClientMessage::Play => {
                if self.position >= self.duration {
                    self.position = 0.0;
                }
                self.playing = true;
            }
            ClientMessage::Pause => self.playing = false,
            ClientMessage::Seek { t } => self.position = t.clamp(0.0, self.duration),
            ClientMessage::Speed { value } => self.speed = value,
            ClientMessage::Ping => {}
        }
    }
}

/// `tikitaka view FILE`: loads the log and serves the player until Ctrl-C.
pub fn serve(path: &Path, config: &Config) -> anyhow::Result<()> {
    let recording = Arc::new(Recording::load(path, config)?);
    eprintln!(
        "{}: {} frames, {:.1} s, {} timeline events ({} goals), {} messages skipped",
        path.display(),
        recording.len(),
        recording.duration(),
        recording.events.len(),
        recording.events.iter().filter(|e| e.kind == "goal").count(),
        recording.bad_messages
    );
    let addr = config.view.addr;
    let source = super::server::Source::Log {
        recording,
        rate_hz: config.view.rate_hz,
    };
    let bound = super::server::spawn(addr, source).with_context(|| {
        format!("cannot listen on {addr} (choose another with --view ADDR:PORT)")
    })?;
    eprintln!("log player on http://{bound}/ (Ctrl-C ends it)");
    loop {
        std::thread::park();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::logfile::LogWriter;
    use crate::sim::match_runner::{MatchRunner, Recorder};

    #[test]
    fn a_page_may_send_only_the_players_controls() {
        assert_eq!(
            ClientMessage::parse(r#"{"cmd":"play"}"#),
            Ok(ClientMessage::Play)
        );
        assert_eq!(
            ClientMessage::parse(r#"{"cmd":"seek","t":12.5}"#),
            Ok(ClientMessage::Seek { t: 12.5 })
        );
        assert_eq!(
            ClientMessage::parse(r#"{"cmd":"speed","value":8}"#),
            Ok(ClientMessage::Speed { value: 8.0 })
        );
        for bad in [
            r#"{"cmd":"speed","value":9}"#,
            r#"{"cmd":"speed","value":0.1}"#,
            r#"{"cmd":"seek"}"#,
            r#"{"cmd":"seek","t":"soon"}"#,
            r#"{"cmd":"quit"}"#,
            r#"{"cmd":"seek","t":1,"at":2}"#,
            "not json",
            "",
        ] {
            assert!(ClientMessage::parse(bad).is_err(), "{bad} was accepted");
        }
    }

    #[test]
    fn playback_moves_at_its_speed_and_stops_at_the_end() {
        let mut p = Playback::new(10.0);
        p.advance(1.0);
        assert_eq!(p.position, 1.0);
        p.apply(&ClientMessage::Speed { value: 4.0 });
        p.advance(1.0);
        assert_eq!(p.position, 5.0);
        p.apply(&ClientMessage::Pause);
        p.advance(1.0);
        assert_eq!(p.position, 5.0);
        p.apply(&ClientMessage::Seek { t: 99.0 });
        assert_eq!(p.position, 10.0, "a seek stays inside the log");
        p.apply(&ClientMessage::Play);
        assert_eq!(p.position, 0.0, "play at the end starts again");
        p.advance(5.0);
        assert!(!p.playing && p.position == 10.0, "{p:?}");
        p.apply(&ClientMessage::Seek { t: -3.0 });
        assert_eq!(p.position, 0.0);
    }

    /// A match against idle robots, recorded with our AI's layers, read back by the player.
    #[test]
    fn a_recorded_match_plays_back_with_goals_and_ai_layers() {
        let mut config = Config::builtin().unwrap();
        config.pass.backend = crate::config::SweepBackend::Cpu;
        config.sim.referee.half_seconds = 20.0;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.log");
        let blue = crate::sim::team::create("ai", TeamColor::Blue, &config).unwrap();
        let yellow = crate::sim::team::create("idle", TeamColor::Yellow, &config).unwrap();
        let writer = LogWriter::create(&path, true).unwrap();
        let mut runner = MatchRunner::new(&config, 1, blue, yellow).with_recorder(
            &config,
            1,
            Recorder::new(writer).with_layers_rate(10.0),
        );
        let report = runner.run(60.0, false).unwrap();
        runner
            .take_recorder()
            .unwrap()
            .finish()
            .unwrap()
            .close()
            .unwrap();
        assert!(report.blue.goals >= 1, "a goal to find: {:?}", report.blue);

        let rec = Recording::load(&path, &config).unwrap();
        assert_eq!(rec.bad_messages, 0);
        assert!((rec.duration() - report.sim_seconds).abs() < 0.5);
        // About one frame per vision frame (60 Hz).
        assert!(
            rec.len() as f64 > 50.0 * rec.duration(),
            "{} frames",
            rec.len()
        );
        let goals: Vec<_> = rec.events.iter().filter(|e| e.kind == "goal").collect();
        assert_eq!(goals.len(), report.blue.goals as usize, "{goals:?}");
        assert!(rec.events.iter().any(|e| e.kind == "kick"));
        assert!(
            rec.events
                .iter()
                .any(|e| e.kind == "command" && e.label == "NORMAL_START")
        );
        // A second after the first goal: the score has changed and our layers are shown.
        let after = rec.frame(rec.index_at(goals[0].t + 1.0));
        let referee = after.referee.expect("the referee's state");
        assert_eq!((referee.blue_score, referee.yellow_score), (1, 0));
        let ai = after.ai.expect("the AI's layers");
        assert_eq!(ai.team, Some(TeamColor::Blue));
        assert_eq!(
            ai.robots.len(),
            after
                .robots
                .iter()
                .filter(|r| r.team == TeamColor::Blue)
                .count()
        );
        // Before the goal the score was 0 : 0.
        let before = rec.frame(rec.index_at(goals[0].t - 1.0));
        assert_eq!(before.referee.map(|r| r.blue_score), Some(0));
    }

    /// A capture of grSim that no one in this project wrote: 11 v 11, geometry, 10 s.
    #[test]
    fn a_grsim_capture_plays_with_what_it_has() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/grsim/vision_10s.bin");
        let rec = Recording::load(&path, &Config::builtin().unwrap()).unwrap();
        assert_eq!(rec.bad_messages, 0);
        assert!((rec.duration() - 10.0).abs() < 0.5, "{}", rec.duration());
        let f = rec.frame(rec.len() / 2);
        assert_eq!(f.robots.len(), 22);
        assert!(f.ai.is_none() && f.referee.is_none());
        assert_eq!(f.field.length, 12.0);
        // Parked blue robots stand at y = 4.1 m.
        assert!(
            f.robots
                .iter()
                .filter(|r| r.team == TeamColor::Blue && r.id >= 3)
                .all(|r| (r.pos[1] - 4.1).abs() < 0.02)
        );
    }

    #[test]
    fn a_broken_layers_message_is_counted_and_skipped() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("broken.log");
        let mut w = LogWriter::create(&path, false).unwrap();
        let packet = crate::proto::SslWrapperPacket {
            detection: Some(crate::proto::SslDetectionFrame {
                t_capture: 1.0,
                balls: vec![crate::proto::SslDetectionBall {
                    confidence: 1.0,
                    x: 100.0,
                    y: 200.0,
                    ..Default::default()
                }],
                ..Default::default()
            }),
            ..Default::default()
        };
        use prost::Message as _;
        w.write(1_000_000_000, MessageType::Vision, &packet.encode_to_vec())
            .unwrap();
        w.write(
            1_010_000_000,
            MessageType::Other(AI_LAYERS_MESSAGE_TYPE),
            b"{not json",
        )
        .unwrap();
        w.write(1_020_000_000, MessageType::Vision, b"\xff\xff garbage")
            .unwrap();
        w.finish().unwrap().close().unwrap();
        let rec = Recording::load(&path, &Config::builtin().unwrap()).unwrap();
        assert_eq!(rec.bad_messages, 2);
        assert_eq!(rec.len(), 1);
        let f = rec.frame(0);
        assert!(f.ai.is_none());
        let ball = f.ball.expect("the ball");
        assert!((ball.pos[0] - 0.1).abs() < 1e-3 && (ball.pos[1] - 0.2).abs() < 1e-3);
    }
}
