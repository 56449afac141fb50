//! `tikitaka track FILE [--json] [--normalized]`: runs the tracker over an SSL log file or a raw
//! capture and prints every merged frame (all cameras of one capture instant) and every kick.
//!
//! Coordinates are SI in the vision frame (as the cameras see it) unless `--normalized`, which
//! turns them into our frame (our goal at −x, from `[team]` and the log's referee messages).
//! The JSON keys are listed in docs/world.md and are part of the interface.

use crate::config::{Config, TeamColor};
use crate::io::capture::CaptureReader;
use crate::io::decode::{decode_referee, decode_vision};
use crate::io::logfile::{LogReader, MessageType};
use crate::io::{FileFormat, sniff_format};
use crate::proto::{Referee, SslWrapperPacket};
use crate::world::kick::KickEvent;
use crate::world::{Frame, GameTracker, Tracker, World};
use anyhow::Context;
use std::io::Write;
use std::path::Path;

/// One decoded message from a recording, with its receive time (s since the epoch).
#[derive(Clone, Debug)]
pub enum Input {
    Vision(SslWrapperPacket, f64),
    Referee(Referee, f64),
}

/// Every vision and referee message of an SSL log or raw capture, in file order. Messages that
/// do not decode are counted in the second value and skipped; a broken file is an error that
/// names it.
pub fn read_inputs(path: &Path) -> anyhow::Result<(Vec<Input>, u64)> {
    let format = sniff_format(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut out = Vec::new();
    let mut bad = 0u64;
    match format {
        FileFormat::RawCapture => {
            let reader = CaptureReader::open(path)
                .with_context(|| format!("cannot open capture {}", path.display()))?;
            for rec in reader {
                let rec = rec.with_context(|| format!("in capture {}", path.display()))?;
                match decode_vision(&rec.payload) {
                    Ok(p) => out.push(Input::Vision(p, rec.t_ns as f64 * 1e-9)),
                    Err(_) => bad += 1,
                }
            }
        }
        FileFormat::SslLog => {
            let reader = LogReader::open(path)
                .with_context(|| format!("cannot open log {}", path.display()))?;
            for rec in reader {
                let rec = rec.with_context(|| format!("in log {}", path.display()))?;
                let t = rec.t_ns as f64 * 1e-9;
                match rec.kind {
                    MessageType::Vision => match decode_vision(&rec.payload) {
                        Ok(p) => out.push(Input::Vision(p, t)),
                        Err(_) => bad += 1,
                    },
                    MessageType::Referee => match decode_referee(&rec.payload) {
                        Ok(r) => out.push(Input::Referee(r, t)),
                        Err(_) => bad += 1,
                    },
                    _ => {}
                }
            }
        }
    }
    Ok((out, bad))
}

/// What the tracker run produces, in order.
#[derive(Clone, Debug)]
pub enum TrackOutput {
    /// The world after all cameras of one instant, and the frame it is expressed in.
    Frame(World, Frame),
    Kick(KickEvent, Frame),
}

/// Runs the tracker (and the referee state machine, for the side) over `inputs`.
/// `normalized`: our frame; else the vision frame with `config.team.color` as "ours".
pub fn run_tracker(
    inputs: &[Input],
    config: &Config,
    normalized: bool,
    mut sink: impl FnMut(TrackOutput),
) -> Tracker {
    let mut tracker = Tracker::new(config);
    let mut game = GameTracker::new(config);
    let mut instant: Option<f64> = None;
    let frame_of = |g: &GameTracker| {
        if normalized {
            g.frame()
        } else {
            Frame::new(config.team.color, false)
        }
    };
    for input in inputs {
        match input {
            Input::Referee(r, _) => game.push_referee(r),
            Input::Vision(p, recv) => {
                if let Some(g) = &p.geometry {
                    tracker.push_geometry(g);
                }
                let Some(d) = &p.detection else { continue };
                if let Some(t) = instant {
                    if d.t_capture > t + 1e-4 {
                        let frame = frame_of(&game);
                        let w = tracker.world_at(t, &frame);
                        game.push_ball(w.ball.map(|b| b.pos));
                        sink(TrackOutput::Frame(w, frame));
                        for k in tracker.take_kicks() {
                            sink(TrackOutput::Kick(k, frame));
                        }
                    }
                }
                tracker.push_detection(d, *recv);
                if instant.is_none_or(|t| d.t_capture > t + 1e-4) {
                    instant = Some(d.t_capture);
                }
            }
        }
    }
    if let Some(t) = instant {
        let frame = frame_of(&game);
        sink(TrackOutput::Frame(tracker.world_at(t, &frame), frame));
        for k in tracker.take_kicks() {
            sink(TrackOutput::Kick(k, frame));
        }
    }
    tracker
}

fn team_name(c: TeamColor) -> &'static str {
    match c {
        TeamColor::Blue => "blue",
        TeamColor::Yellow => "yellow",
    }
}

/// JSON of one merged frame (keys documented in docs/world.md).
pub fn frame_json(w: &World, frame: &Frame, t0: f64) -> serde_json::Value {
    use serde_json::json;
    let ball = w.ball.map(|b| {
        json!({"x": b.pos.x, "y": b.pos.y, "z": b.z, "vx": b.vel.x, "vy": b.vel.y,
               "speed": b.vel.norm(), "sliding": b.sliding})
    });
    let (ours, theirs) = (team_name(frame.color), team_name(frame.color.other()));
    let robots: Vec<_> = w
        .ours
        .iter()
        .map(|r| (ours, r))
        .chain(w.theirs.iter().map(|r| (theirs, r)))
        .map(|(team, r)| {
            json!({"team": team, "id": r.id, "x": r.pos.x, "y": r.pos.y, "vx": r.vel.x,
                   "vy": r.vel.y, "theta": r.orientation, "omega": r.angular_vel})
        })
        .collect();
    json!({"type": "frame", "t": w.time, "t_rel": w.time - t0, "ball": ball, "robots": robots})
}

/// JSON of one kick (keys documented in docs/world.md).
pub fn kick_json(k: &KickEvent, t0: f64) -> serde_json::Value {
    use serde_json::json;
    let kicker = k
        .kicker
        .map(|r| json!({"team": team_name(r.color), "id": r.id}));
    json!({"type": "kick", "t": k.time, "t_rel": k.time - t0, "kicker": kicker,
           "x": k.pos.x, "y": k.pos.y, "vx": k.vel.x, "vy": k.vel.y, "speed": k.speed,
           "direction": k.direction, "chip": k.chip})
}

/// The `track` subcommand.
pub fn run(file: &Path, json: bool, normalized: bool, config: &Config) -> anyhow::Result<()> {
    let (inputs, bad) = read_inputs(file)?;
    let t0 = inputs
        .iter()
        .find_map(|i| match i {
            Input::Vision(p, _) => p.detection.as_ref().map(|d| d.t_capture),
            _ => None,
        })
        .unwrap_or(0.0);
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut err: Option<std::io::Error> = None;
    let mut write = |line: String| {
        if err.is_none() {
            if let Err(e) = writeln!(out, "{line}") {
                err = Some(e);
            }
        }
    };
    let tracker = run_tracker(&inputs, config, normalized, |o| match o {
        TrackOutput::Frame(w, f) if json => write(frame_json(&w, &f, t0).to_string()),
        TrackOutput::Kick(k, f) if json => write(kick_json(&k.in_frame(&f), t0).to_string()),
        TrackOutput::Frame(w, f) => write(frame_text(&w, &f, t0)),
        TrackOutput::Kick(k, f) => write(kick_text(&k.in_frame(&f), t0)),
    });
    if let Some(e) = err {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            return Err(e).context("cannot write to stdout");
        }
        return Ok(());
    }
    out.flush().ok();
    let s = tracker.stats();
    eprintln!(
        "track: {} camera frames, {} duplicates, {} too late, {} undecodable, {} outliers, {} re-inits, {} kicks",
        s.frames, s.duplicates, s.too_late, bad, s.outliers, s.reinits, s.kicks
    );
    Ok(())
}

fn frame_text(w: &World, frame: &Frame, t0: f64) -> String {
    use std::fmt::Write as _;
    let mut s = format!("t={:.3}", w.time - t0);
    match w.ball {
        Some(b) => {
            let _ = write!(
                s,
                " ball=({:.3},{:.3}) v=({:.2},{:.2}) z={:.2}{}",
                b.pos.x,
                b.pos.y,
                b.vel.x,
                b.vel.y,
                b.z,
                if b.sliding { " sliding" } else { "" }
            );
        }
        None => s.push_str(" ball=lost"),
    }
    let (ours, theirs) = (team_name(frame.color), team_name(frame.color.other()));
    for (team, r) in w
        .ours
        .iter()
        .map(|r| (ours, r))
        .chain(w.theirs.iter().map(|r| (theirs, r)))
    {
        let _ = write!(
            s,
            " | {} {} ({:.3},{:.3}) v=({:.2},{:.2}) th={:.2} w={:.2}",
            team, r.id, r.pos.x, r.pos.y, r.vel.x, r.vel.y, r.orientation, r.angular_vel
        );
    }
    s
}

fn kick_text(k: &KickEvent, t0: f64) -> String {
    let kicker = k.kicker.map_or("unknown".to_string(), |r| {
        format!("{} {}", team_name(r.color), r.id)
    });
    format!(
        "KICK t={:.3} kicker={} at=({:.3},{:.3}) speed={:.2} direction={:.3}{}",
        k.time - t0,
        kicker,
        k.pos.x,
        k.pos.y,
        k.speed,
        k.direction,
        if k.chip { " chip" } else { "" }
    )
}
