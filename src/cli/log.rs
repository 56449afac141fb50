//! `tikitaka log …` and `tikitaka capture …`: inspect, record, replay and dump recordings.
//!
//! `info` and `dump` accept both SSL logs and raw captures (sniffed by content), so one tool
//! answers "what is in this file" whatever recorded it.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use anyhow::{Context, bail};
use clap::{Args, Subcommand, ValueEnum};

use super::EndpointArgs;
use crate::config::Config;
use crate::io::capture::CaptureReader;
use crate::io::decode::{self, Counters};
use crate::io::logfile::{LogReader, LogWriter, MessageType};
use crate::io::multicast::{self, Endpoint};
use crate::io::summary::Summary;
use crate::io::{FileFormat, sniff_format};

/// `tikitaka log …`
#[derive(Debug, Clone, Subcommand)]
pub enum LogCommand {
    /// Statistics of an SSL log (or a raw capture): duration, messages per type, frames per
    /// camera, geometry, referee commands.
    Info(InfoArgs),
    /// Record vision and referee multicast into an SSL log (gzip if FILE ends in .gz).
    Record(RecordArgs),
    /// Send the vision and referee messages of an SSL log to the multicast groups, at the
    /// recorded pace.
    Replay(ReplayArgs),
    /// Print one JSON line per message.
    Dump(DumpArgs),
}

/// `tikitaka capture …`
#[derive(Debug, Clone, Subcommand)]
pub enum CaptureCommand {
    /// Statistics of a raw capture (u64 LE ns, u32 LE length, payload).
    Info(InfoArgs),
}

/// Arguments of `log info` and `capture info`.
#[derive(Debug, Clone, Args)]
pub struct InfoArgs {
    /// The recording (SSL log or raw capture, plain or .gz).
    pub file: PathBuf,
    /// Print the statistics as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `log record`.
#[derive(Debug, Clone, Args)]
pub struct RecordArgs {
    /// Output SSL log (gzip-compressed if the name ends in .gz).
    pub file: PathBuf,
    /// Stop after this many seconds (default: until Ctrl-C).
    #[arg(long, value_name = "N")]
    pub seconds: Option<f64>,
    /// Do not append the index record at the end.
    #[arg(long)]
    pub no_index: bool,
    #[command(flatten)]
    pub endpoints: EndpointArgs,
}

/// Arguments of `log replay`.
#[derive(Debug, Clone, Args)]
pub struct ReplayArgs {
    /// The SSL log (or raw vision capture) to send.
    pub file: PathBuf,
    /// Playback speed: 2 sends twice as fast as recorded.
    #[arg(long, value_name = "X", default_value_t = 1.0)]
    pub speed: f64,
    /// Multicast TTL of the sent datagrams (1: this network only).
    #[arg(long, default_value_t = 1)]
    pub ttl: u32,
    #[command(flatten)]
    pub endpoints: EndpointArgs,
}

/// Which messages `log dump` prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DumpType {
    Vision,
    Referee,
    Tracker,
}

/// Arguments of `log dump`.
#[derive(Debug, Clone, Args)]
pub struct DumpArgs {
    /// The recording (SSL log or raw capture).
    pub file: PathBuf,
    /// Only messages of this type.
    #[arg(long = "type", value_name = "TYPE")]
    pub kind: Option<DumpType>,
    /// Stop after N messages.
    #[arg(long, value_name = "N")]
    pub limit: Option<u64>,
}

/// Runs a `log` subcommand, printing to stdout; endpoints not given as flags come from
/// `config.network`. Builds a tokio runtime for `record` and
/// `replay`; an async caller should call [`record`] and [`replay`] directly instead.
pub fn run(cmd: LogCommand, config: &Config) -> anyhow::Result<()> {
    let net = &config.network;
    let stdout = std::io::stdout();
    let result = match cmd {
        LogCommand::Info(a) => info(&a.file, a.json, &mut stdout.lock()),
        LogCommand::Dump(a) => dump(&a.file, a.kind, a.limit, &mut stdout.lock()),
        LogCommand::Record(a) => {
            let (v, r) = (a.endpoints.vision(net), a.endpoints.referee(net));
            let seconds = a.seconds.map(positive_duration).transpose()?;
            runtime()?.block_on(record(&a.file, seconds, v, r, !a.no_index))
        }
        LogCommand::Replay(a) => {
            let (v, r) = (a.endpoints.vision(net), a.endpoints.referee(net));
            runtime()?.block_on(replay(&a.file, a.speed, v, r, a.ttl))
        }
    };
    broken_pipe_is_success(result)
}

/// Runs a `capture` subcommand, printing to stdout.
pub fn run_capture(cmd: CaptureCommand) -> anyhow::Result<()> {
    broken_pipe_is_success(match cmd {
        CaptureCommand::Info(a) => info(&a.file, a.json, &mut std::io::stdout().lock()),
    })
}

/// `tikitaka log dump … | head` closes stdout early: that ends the command, it is no error.
fn broken_pipe_is_success(result: anyhow::Result<()>) -> anyhow::Result<()> {
    use std::io::ErrorKind::BrokenPipe;
    match result {
        Err(e)
            if e.chain().any(|c| {
                c.downcast_ref::<std::io::Error>()
                    .is_some_and(|io| io.kind() == BrokenPipe)
                    || c.downcast_ref::<serde_json::Error>()
                        .is_some_and(|j| j.io_error_kind() == Some(BrokenPipe))
            }) =>
        {
            Ok(())
        }
        r => r,
    }
}

fn runtime() -> anyhow::Result<tokio::runtime::Runtime> {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .context("starting the tokio runtime")
}

fn positive_duration(s: f64) -> anyhow::Result<Duration> {
    if !(s.is_finite() && s > 0.0) {
        bail!("--seconds must be a positive number, got {s}");
    }
    Duration::try_from_secs_f64(s).with_context(|| format!("--seconds {s} is out of range"))
}

/// `info`: prints the [`Summary`] of `file` as text or JSON. The statistics of the readable
/// part are printed even when the file is truncated; the error then makes the command fail.
pub fn info(file: &Path, json: bool, out: &mut impl Write) -> anyhow::Result<()> {
    let summary = Summary::of_file(file).with_context(|| format!("reading {}", file.display()))?;
    if json {
        serde_json::to_writer_pretty(&mut *out, &summary)?;
        writeln!(out)?;
    } else {
        writeln!(out, "file:        {}", file.display())?;
        write!(out, "{summary}")?;
    }
    if let Some(e) = &summary.error {
        bail!("{}: {e}", file.display());
    }
    Ok(())
}

/// `(receive time ns, type, payload)` items of a recording, whatever its format.
pub type Messages = Box<dyn Iterator<Item = anyhow::Result<(i64, MessageType, Vec<u8>)>>>;

/// A recording opened for reading, whatever its format, as `(t_ns, type, payload)` items.
pub fn open_messages(file: &Path) -> anyhow::Result<Messages> {
    let format = sniff_format(file).with_context(|| format!("opening {}", file.display()))?;
    let name = file.display().to_string();
    Ok(match format {
        FileFormat::SslLog => {
            let reader = LogReader::open(file).with_context(|| format!("opening {name}"))?;
            Box::new(reader.map(move |r| {
                r.map(|r| (r.t_ns, r.kind, r.payload))
                    .with_context(|| format!("reading {name}"))
            }))
        }
        FileFormat::RawCapture => {
            let reader = CaptureReader::open(file).with_context(|| format!("opening {name}"))?;
            Box::new(reader.map(move |r| {
                r.map(|r| {
                    (
                        i64::try_from(r.t_ns).unwrap_or(i64::MAX),
                        MessageType::Vision,
                        r.payload,
                    )
                })
                .with_context(|| format!("reading {name}"))
            }))
        }
    })
}

/// The JSON text of one decoded message, or `"error": ...` if it does not decode.
fn message_json(kind: MessageType, payload: &[u8]) -> Option<Result<String, String>> {
    fn ser<T: serde::Serialize>(
        r: Result<T, decode::DecodeError>,
    ) -> Option<Result<String, String>> {
        Some(match r {
            Ok(m) => serde_json::to_string(&m).map_err(|e| e.to_string()),
            Err(e) => Err(e.to_string()),
        })
    }
    match kind {
        MessageType::Vision => ser(decode::decode_vision(payload)),
        MessageType::Referee => ser(decode::decode_referee(payload)),
        MessageType::Tracker => ser(decode::decode_tracker(payload)),
        _ => None,
    }
}

/// `dump`: one JSON object per line, `{"t_ns":…,"type":"vision",…the message's fields}`.
/// A message that does not decode prints `{"t_ns":…,"type":…,"error":"…"}` and the dump goes
/// on; types without a decoder (blank, legacy vision) are skipped.
pub fn dump(
    file: &Path,
    kind: Option<DumpType>,
    limit: Option<u64>,
    out: &mut impl Write,
) -> anyhow::Result<()> {
    let wanted = kind.map(|k| match k {
        DumpType::Vision => MessageType::Vision,
        DumpType::Referee => MessageType::Referee,
        DumpType::Tracker => MessageType::Tracker,
    });
    let mut printed = 0u64;
    for item in open_messages(file)? {
        if limit.is_some_and(|l| printed >= l) {
            break;
        }
        let (t_ns, k, payload) = item?;
        if wanted.is_some_and(|w| w != k) {
            continue;
        }
        let Some(body) = message_json(k, &payload) else {
            continue;
        };
        let head = format!("{{\"t_ns\":{t_ns},\"type\":\"{}\"", k.name());
        let line = match body {
            // Splice the message's own fields after t_ns and type: `{"a":1}` → `,"a":1}`.
            Ok(json) if json.len() > 2 => format!("{head},{}", &json[1..]),
            Ok(_) => format!("{head}}}"),
            Err(e) => format!("{head},\"error\":{}}}", serde_json::Value::String(e)),
        };
        match writeln!(out, "{line}") {
            // `dump … | head` closes the pipe early: that is success, not an error.
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => return Ok(()),
            r => r?,
        }
        printed += 1;
    }
    Ok(())
}

fn now_ns() -> i64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| i64::try_from(d.as_nanos()).unwrap_or(i64::MAX))
        .unwrap_or(0)
}

/// `record`: writes every datagram from the vision and referee groups into an SSL log with
/// its receive time, until `seconds` have passed or Ctrl-C. Datagrams are stored as received
/// (so a recording is faithful) and also decoded, only to report good/bad counts at the end.
pub async fn record(
    file: &Path,
    seconds: Option<Duration>,
    vision: Endpoint,
    referee: Endpoint,
    index: bool,
) -> anyhow::Result<()> {
    let vision_sock = multicast::receiver(&vision).context("opening the vision receiver")?;
    let referee_sock = multicast::receiver(&referee).context("opening the referee receiver")?;
    let mut writer =
        LogWriter::create(file, index).with_context(|| format!("creating {}", file.display()))?;
    eprintln!(
        "recording vision from {vision} and referee from {referee} into {}",
        file.display()
    );
    let deadline = seconds.map(|s| tokio::time::Instant::now() + s);
    let sleep = async {
        match deadline {
            Some(d) => tokio::time::sleep_until(d).await,
            None => std::future::pending().await,
        }
    };
    tokio::pin!(sleep);
    let ctrl_c = tokio::signal::ctrl_c();
    tokio::pin!(ctrl_c);
    let (mut vbuf, mut rbuf) = (vec![0u8; 65_536], vec![0u8; 65_536]);
    let (mut vc, mut rc) = (Counters::default(), Counters::default());
    loop {
        tokio::select! {
            _ = &mut sleep => break,
            _ = &mut ctrl_c => break,
            r = vision_sock.recv_from(&mut vbuf) => {
                let (n, _) = r.context("receiving vision")?;
                let t = now_ns();
                vc.decode(&vbuf[..n], decode::decode_vision);
                writer.write(t, MessageType::Vision, &vbuf[..n])?;
            }
            r = referee_sock.recv_from(&mut rbuf) => {
                let (n, _) = r.context("receiving referee")?;
                let t = now_ns();
                rc.decode(&rbuf[..n], decode::decode_referee);
                writer.write(t, MessageType::Referee, &rbuf[..n])?;
            }
        }
    }
    writer
        .close()
        .with_context(|| format!("closing {}", file.display()))?;
    eprintln!("recorded vision: {vc}; referee: {rc}");
    Ok(())
}

/// `replay`: sends the vision and referee messages of `file` to their groups, keeping the
/// recorded gaps divided by `speed`. Other message types are skipped. Sleeping until an
/// absolute deadline (not for each gap) keeps the pace from drifting over a long log.
pub async fn replay(
    file: &Path,
    speed: f64,
    vision: Endpoint,
    referee: Endpoint,
    ttl: u32,
) -> anyhow::Result<()> {
    if !(speed.is_finite() && speed > 0.0) {
        bail!("--speed must be a positive number, got {speed}");
    }
    let vision_sock = multicast::sender(&vision, ttl).context("opening the vision sender")?;
    let referee_sock = multicast::sender(&referee, ttl).context("opening the referee sender")?;
    let start = tokio::time::Instant::now();
    let mut first: Option<i64> = None;
    let (mut nv, mut nr) = (0u64, 0u64);
    for item in open_messages(file)? {
        let (t_ns, kind, payload) = item?;
        let sock = match kind {
            MessageType::Vision => &vision_sock,
            MessageType::Referee => &referee_sock,
            _ => continue,
        };
        let t0 = *first.get_or_insert(t_ns);
        let offset_s = (t_ns.saturating_sub(t0)).max(0) as f64 * 1e-9 / speed;
        if let Ok(d) = Duration::try_from_secs_f64(offset_s) {
            tokio::time::sleep_until(start + d).await;
        }
        sock.send(&payload)
            .await
            .with_context(|| format!("sending a {} message", kind.name()))?;
        match kind {
            MessageType::Vision => nv += 1,
            _ => nr += 1,
        }
    }
    eprintln!("replayed {nv} vision and {nr} referee messages to {vision} and {referee}");
    Ok(())
}
