//! The statistics `log info` and `capture info` print: one pass over a recording, decoding
//! every vision and referee message, so the same numbers describe an SSL log and a raw
//! capture alike.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use serde::Serialize;

use super::FileFormat;
use super::capture::CaptureReader;
use super::decode::{self, Counters};
use super::logfile::{LogReader, MessageType};
use crate::proto::{SslWrapperPacket, referee};

/// Field size from the last geometry packet (mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FieldSize {
    pub length: i32,
    pub width: i32,
    pub goal_width: i32,
    pub goal_depth: i32,
    pub boundary_width: i32,
}

/// The two-phase straight ball model the vision source advertises (m/s², ratio).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BallModel {
    pub acc_slide: f64,
    pub acc_roll: f64,
    pub k_switch: f64,
}

/// Everything learnt from the vision messages.
#[derive(Debug, Clone, Default, Serialize)]
pub struct VisionStats {
    /// Decode outcome of every vision datagram.
    pub decode: Counters,
    /// Distinct frame numbers. grSim numbers frames globally (all cameras share a number);
    /// SSL-Vision counts per camera, so there `per_camera` is the better measure.
    pub frames: usize,
    /// Smallest and largest frame number seen.
    pub first_frame: Option<u32>,
    pub last_frame: Option<u32>,
    /// Detection datagrams per camera id.
    pub per_camera: BTreeMap<u32, u64>,
    /// Datagrams that carried geometry.
    pub geometry_packets: u64,
    /// Field size from the last geometry.
    pub field: Option<FieldSize>,
    /// Ball model from the last geometry that had one.
    pub ball_model: Option<BallModel>,
    /// First and last `t_capture` (the sender's clock, s).
    pub first_t_capture: Option<f64>,
    pub last_t_capture: Option<f64>,
    #[serde(skip)]
    frame_numbers: BTreeSet<u32>,
}

/// One referee command and how many messages carried it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CommandCount {
    pub command: String,
    pub messages: u64,
}

/// Everything learnt from the referee messages.
#[derive(Debug, Clone, Default, Serialize)]
pub struct RefereeStats {
    /// Decode outcome of every referee message.
    pub decode: Counters,
    /// Commands in the order they first appeared, with message counts.
    pub commands: Vec<CommandCount>,
    /// Stages in the order they first appeared.
    pub stages: Vec<String>,
    /// Distinct `command_counter` values: how many commands the game controller issued.
    pub command_changes: usize,
    #[serde(skip)]
    counters: BTreeSet<u32>,
}

/// The statistics of one recording.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// SSL log or raw capture.
    pub format: FileFormat,
    /// Records read (the index excluded).
    pub records: u64,
    /// Payload bytes read.
    pub payload_bytes: u64,
    /// First and last receive times, ns since the Unix epoch.
    pub first_t_ns: Option<i64>,
    pub last_t_ns: Option<i64>,
    /// `last - first` in seconds.
    pub duration_s: f64,
    /// Records per message type name.
    pub types: BTreeMap<String, u64>,
    pub vision: VisionStats,
    pub referee: RefereeStats,
    /// Tracker messages: decode outcome.
    pub tracker: Counters,
    /// Number of entries in the file's index, if it has one.
    pub index_entries: Option<usize>,
    /// The error that stopped reading early (a truncated or corrupt file), if any; the
    /// statistics above cover the records before it.
    pub error: Option<String>,
}

impl Summary {
    /// An empty summary for a file of `format`.
    pub fn new(format: FileFormat) -> Self {
        Self {
            format,
            records: 0,
            payload_bytes: 0,
            first_t_ns: None,
            last_t_ns: None,
            duration_s: 0.0,
            types: BTreeMap::new(),
            vision: VisionStats::default(),
            referee: RefereeStats::default(),
            tracker: Counters::default(),
            index_entries: None,
            error: None,
        }
    }

    /// Adds one message.
    pub fn add(&mut self, t_ns: i64, kind: MessageType, payload: &[u8]) {
        self.records += 1;
        self.payload_bytes += payload.len() as u64;
        self.first_t_ns = Some(self.first_t_ns.map_or(t_ns, |f| f.min(t_ns)));
        self.last_t_ns = Some(self.last_t_ns.map_or(t_ns, |l| l.max(t_ns)));
        if let (Some(f), Some(l)) = (self.first_t_ns, self.last_t_ns) {
            self.duration_s = (l.saturating_sub(f)) as f64 * 1e-9;
        }
        *self.types.entry(kind.name()).or_default() += 1;
        match kind {
            MessageType::Vision => {
                if let Some(p) = self.vision.decode.decode(payload, decode::decode_vision) {
                    self.vision.add(&p);
                }
            }
            MessageType::Referee => {
                if let Some(r) = self.referee.decode.decode(payload, decode::decode_referee) {
                    self.referee.add(&r);
                }
            }
            MessageType::Tracker => {
                self.tracker.decode(payload, decode::decode_tracker);
            }
            _ => {}
        }
    }

    /// Reads a whole file (SSL log or raw capture, plain or gzip, sniffed by content). Only
    /// a file that cannot be opened is an `Err`; a read error part-way is kept in
    /// [`Summary::error`] next to the statistics of the good part.
    pub fn of_file(path: &Path) -> std::io::Result<Self> {
        let format = super::sniff_format(path)?;
        let mut s = Self::new(format);
        match format {
            FileFormat::SslLog => {
                let mut reader = match LogReader::open(path) {
                    Ok(r) => r,
                    Err(e) => {
                        s.error = Some(e.to_string());
                        return Ok(s);
                    }
                };
                for rec in reader.by_ref() {
                    match rec {
                        Ok(r) => s.add(r.t_ns, r.kind, &r.payload),
                        Err(e) => s.error = Some(e.to_string()),
                    }
                }
                s.index_entries = reader.index().map(<[i64]>::len);
            }
            FileFormat::RawCapture => match CaptureReader::open(path) {
                // A raw capture has no type field; the project's captures are vision streams.
                Ok(reader) => {
                    for rec in reader {
                        match rec {
                            Ok(r) => s.add(
                                i64::try_from(r.t_ns).unwrap_or(i64::MAX),
                                MessageType::Vision,
                                &r.payload,
                            ),
                            Err(e) => s.error = Some(e.to_string()),
                        }
                    }
                }
                Err(e) => s.error = Some(e.to_string()),
            },
        }
        Ok(s)
    }
}

impl VisionStats {
    fn add(&mut self, p: &SslWrapperPacket) {
        if let Some(d) = &p.detection {
            self.frame_numbers.insert(d.frame_number);
            self.frames = self.frame_numbers.len();
            self.first_frame = self.frame_numbers.first().copied();
            self.last_frame = self.frame_numbers.last().copied();
            *self.per_camera.entry(d.camera_id).or_default() += 1;
            self.first_t_capture = Some(
                self.first_t_capture
                    .map_or(d.t_capture, |t| t.min(d.t_capture)),
            );
            self.last_t_capture = Some(
                self.last_t_capture
                    .map_or(d.t_capture, |t| t.max(d.t_capture)),
            );
        }
        if let Some(g) = &p.geometry {
            self.geometry_packets += 1;
            let f = &g.field;
            self.field = Some(FieldSize {
                length: f.field_length,
                width: f.field_width,
                goal_width: f.goal_width,
                goal_depth: f.goal_depth,
                boundary_width: f.boundary_width,
            });
            if let Some(m) = g
                .models
                .as_ref()
                .and_then(|m| m.straight_two_phase.as_ref())
            {
                self.ball_model = Some(BallModel {
                    acc_slide: m.acc_slide,
                    acc_roll: m.acc_roll,
                    k_switch: m.k_switch,
                });
            }
        }
    }
}

/// The protobuf name of a referee command (`HALT`, `STOP`, ...), or the number if unknown.
pub fn command_name(command: i32) -> String {
    referee::Command::try_from(command)
        .map(|c| c.as_str_name().to_string())
        .unwrap_or_else(|_| format!("UNKNOWN_COMMAND({command})"))
}

/// The protobuf name of a referee stage, or the number if unknown.
pub fn stage_name(stage: i32) -> String {
    referee::Stage::try_from(stage)
        .map(|s| s.as_str_name().to_string())
        .unwrap_or_else(|_| format!("UNKNOWN_STAGE({stage})"))
}

impl RefereeStats {
    fn add(&mut self, r: &crate::proto::Referee) {
        let name = command_name(r.command);
        match self.commands.iter_mut().find(|c| c.command == name) {
            Some(c) => c.messages += 1,
            None => self.commands.push(CommandCount {
                command: name,
                messages: 1,
            }),
        }
        let stage = stage_name(r.stage);
        if !self.stages.contains(&stage) {
            self.stages.push(stage);
        }
        self.counters.insert(r.command_counter);
        self.command_changes = self.counters.len();
    }
}

/// Formats ns since the Unix epoch as UTC `YYYY-MM-DD hh:mm:ss.mmm` (no time-zone crate
/// needed for one line of output).
pub fn format_utc(t_ns: i64) -> String {
    let secs = t_ns.div_euclid(1_000_000_000);
    let ms = t_ns.rem_euclid(1_000_000_000) / 1_000_000;
    let days = secs.div_euclid(86_400);
    let sod = secs.rem_euclid(86_400);
    // Howard Hinnant's civil-from-days.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02}.{ms:03} UTC",
        sod / 3600,
        sod % 3600 / 60,
        sod % 60
    )
}

impl std::fmt::Display for Summary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let format = match self.format {
            FileFormat::SslLog => "SSL log",
            FileFormat::RawCapture => "raw capture",
        };
        writeln!(f, "format:      {format}")?;
        writeln!(
            f,
            "records:     {} ({} payload bytes)",
            self.records, self.payload_bytes
        )?;
        if let (Some(a), Some(b)) = (self.first_t_ns, self.last_t_ns) {
            writeln!(f, "first:       {} ({a} ns)", format_utc(a))?;
            writeln!(f, "last:        {} ({b} ns)", format_utc(b))?;
        }
        writeln!(f, "duration:    {:.3} s", self.duration_s)?;
        let types: Vec<String> = self.types.iter().map(|(k, v)| format!("{k} {v}")).collect();
        writeln!(f, "types:       {}", types.join(", "))?;
        if let Some(n) = self.index_entries {
            writeln!(f, "index:       {n} entries")?;
        }
        let v = &self.vision;
        if v.decode.total() > 0 {
            writeln!(
                f,
                "vision:      {} datagrams ({})",
                v.decode.total(),
                v.decode
            )?;
            write!(f, "frames:      {}", v.frames)?;
            if let (Some(a), Some(b)) = (v.first_frame, v.last_frame) {
                write!(f, ", frame numbers {a}..{b}")?;
            }
            if let (Some(a), Some(b)) = (v.first_t_capture, v.last_t_capture) {
                write!(f, ", t_capture {a:.3}..{b:.3} s")?;
            }
            writeln!(f)?;
            if let (Some(lo), Some(hi)) = (v.per_camera.keys().next(), v.per_camera.keys().last()) {
                let per: Vec<String> = v
                    .per_camera
                    .iter()
                    .map(|(c, n)| format!("{c}: {n}"))
                    .collect();
                writeln!(
                    f,
                    "cameras:     {} (ids {lo}–{hi}); datagrams per camera {}",
                    v.per_camera.len(),
                    per.join(", ")
                )?;
            }
            writeln!(f, "geometry:    {} packets", v.geometry_packets)?;
            if let Some(s) = &v.field {
                writeln!(
                    f,
                    "field:       {} × {} mm, goal {} × {} mm, boundary {} mm",
                    s.length, s.width, s.goal_width, s.goal_depth, s.boundary_width
                )?;
            }
            if let Some(m) = &v.ball_model {
                writeln!(
                    f,
                    "ball model:  acc_slide {} m/s², acc_roll {} m/s², k_switch {}",
                    m.acc_slide, m.acc_roll, m.k_switch
                )?;
            }
        }
        let r = &self.referee;
        if r.decode.total() > 0 {
            writeln!(
                f,
                "referee:     {} messages ({})",
                r.decode.total(),
                r.decode
            )?;
            let cmds: Vec<String> = r
                .commands
                .iter()
                .map(|c| format!("{} ({})", c.command, c.messages))
                .collect();
            writeln!(f, "commands:    {}", cmds.join(", "))?;
            writeln!(f, "             {} command changes", r.command_changes)?;
            writeln!(f, "stages:      {}", r.stages.join(", "))?;
        }
        if self.tracker.total() > 0 {
            writeln!(
                f,
                "tracker:     {} messages ({})",
                self.tracker.total(),
                self.tracker
            )?;
        }
        if let Some(e) = &self.error {
            writeln!(f, "error:       {e}")?;
        }
        Ok(())
    }
}
