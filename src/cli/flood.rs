//! `tikitaka flood`: a million bad datagrams through the live receive path.
//!
//! A sender thread multicasts, on loopback only, a mix of random bytes, torn (truncated) and
//! bit-flipped vision packets, with valid vision frames of a moving ball and six robots
//! interleaved. The receiving side is the live loop's own: the socket task of `run`, the vision
//! decoder and its counters, the tracker, and the team's tick every 1/60 s. At the end the
//! counts must add up (every bad datagram counted as bad, every good one tracked), the ball
//! must be where the last valid frame put it, and nothing may have panicked.

use crate::ai::{Context, Team};
use crate::config::{Config, TeamColor};
use crate::io::decode::{Counters, decode_vision};
use crate::io::multicast::{Endpoint, sender_std};
use crate::live::{Input, spawn_receiver};
use crate::proto::{SslDetectionBall, SslDetectionFrame, SslDetectionRobot, SslWrapperPacket};
use crate::world::frame::Frame;
use crate::world::tracker::Tracker;
use anyhow::Context as _;
use prost::Message;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::net::Ipv4Addr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tokio::sync::mpsc;

#[derive(Debug, Clone, clap::Args)]
pub struct FloodArgs {
    /// Datagrams to send (bad and valid together).
    #[arg(long, default_value_t = 1_000_000)]
    pub packets: u64,
    /// One valid vision frame every this many datagrams.
    #[arg(long, default_value_t = 20)]
    pub valid_every: u64,
    /// Seed of the corruption.
    #[arg(long, default_value_t = 7)]
    pub seed: u64,
    /// Multicast port on 224.5.23.2, loopback only (not a league port, so nothing else hears it).
    #[arg(long, default_value_t = 47020)]
    pub port: u16,
    /// One JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// What the flood did.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct FloodReport {
    pub sent: u64,
    pub sent_valid: u64,
    /// Datagrams the sender knew the decoder must reject.
    pub sent_bad: u64,
    pub received_good: u64,
    pub received_bad: u64,
    /// Sent but never counted by the receiver (dropped by the socket).
    pub lost: u64,
    pub frames_tracked: u64,
    pub ticks: u64,
    pub seconds: f64,
    pub packets_per_second: f64,
    /// Distance from the tracked ball to the last valid frame's ball (m).
    pub ball_error: f64,
    /// Robots the tracker sees at the end (the valid frames carry 3 + 3).
    pub robots_tracked: usize,
    /// Whether every count adds up and the valid stream was still tracked.
    pub ok: bool,
}

/// The valid frame number `k` captured at `t` (s since the flood began, on the real clock): the
/// ball swings along x (at most 0.6 m/s, smooth), three robots a side stand still.
fn valid_frame(k: u64, t0: f64, t: f64) -> SslWrapperPacket {
    let ball_x = -3.0 + 2.0 * (0.3 * (t - t0)).sin() as f32;
    let robot = |id: u32, x: f32, y: f32| SslDetectionRobot {
        confidence: 0.95,
        robot_id: Some(id),
        x: x * 1000.0,
        y: y * 1000.0,
        orientation: Some(0.0),
        pixel_x: 0.0,
        pixel_y: 0.0,
        height: None,
    };
    SslWrapperPacket {
        detection: Some(SslDetectionFrame {
            frame_number: k as u32,
            t_capture: t,
            t_sent: t,
            camera_id: 0,
            balls: vec![SslDetectionBall {
                confidence: 0.95,
                area: None,
                x: ball_x * 1000.0,
                y: 500.0,
                z: None,
                pixel_x: 0.0,
                pixel_y: 0.0,
            }],
            robots_blue: (0..3).map(|i| robot(i, -2.0, -1.0 + i as f32)).collect(),
            robots_yellow: (0..3).map(|i| robot(i, 2.0, -1.0 + i as f32)).collect(),
            ..Default::default()
        }),
        ..Default::default()
    }
}

/// One corrupt datagram made from `good`: random bytes, torn, or bit-flipped. Only datagrams
/// the decoder rejects are returned (a flipped bit inside a float is still a valid packet, and
/// would not be "bad"); `None` asks for another try.
fn corrupt(rng: &mut ChaCha8Rng, good: &[u8]) -> Option<Vec<u8>> {
    let bytes = match rng.random_range(0..3) {
        0 => {
            let n = rng.random_range(0..300);
            (0..n).map(|_| rng.random()).collect::<Vec<u8>>()
        }
        1 => good[..rng.random_range(0..good.len())].to_vec(),
        _ => {
            let mut b = good.to_vec();
            for _ in 0..rng.random_range(1..8) {
                let i = rng.random_range(0..b.len());
                b[i] ^= 1 << rng.random_range(0..8);
            }
            b
        }
    };
    decode_vision(&bytes).is_err().then_some(bytes)
}

/// Runs the flood and returns its figures.
pub fn flood(args: &FloodArgs, config: &Config) -> anyhow::Result<FloodReport> {
    anyhow::ensure!(args.valid_every >= 1, "--valid-every must be at least 1");
    // Loopback only: a flood must never leave this machine.
    let ep = Endpoint::new(Ipv4Addr::new(224, 5, 23, 2), args.port).on(Ipv4Addr::LOCALHOST);
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    let counters = Arc::new(Mutex::new(Counters::default()));
    let done = Arc::new(AtomicBool::new(false));
    let (tx, mut rx) = mpsc::channel::<Input>(1024);
    {
        let _guard = runtime.enter();
        spawn_receiver(ep, decode_vision, Input::Vision, tx, counters.clone())?;
    }
    let socket = sender_std(&ep, 0).with_context(|| format!("flood sender {ep}"))?;
    socket.set_nonblocking(false)?;

    // The sender: paced so that no more than WINDOW datagrams are in flight, so any loss is a
    // loss of the receive path, not of an overrun socket buffer.
    const WINDOW: u64 = 256;
    let sender = {
        let counters = counters.clone();
        let done = done.clone();
        let args = args.clone();
        std::thread::spawn(
            move || -> anyhow::Result<(u64, u64, u64, SslWrapperPacket)> {
                let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
                let (mut valid, mut bad) = (0u64, 0u64);
                let t0 = crate::live::unix_now();
                let mut last = valid_frame(0, t0, t0);
                for i in 0..args.packets {
                    while i - counters.lock().map(|c| c.total()).unwrap_or(i) > WINDOW {
                        std::thread::yield_now();
                    }
                    let k = valid;
                    let frame = valid_frame(k, t0, crate::live::unix_now());
                    let good = frame.encode_to_vec();
                    if i % args.valid_every == 0 {
                        socket.send(&good)?;
                        valid += 1;
                        last = frame;
                    } else {
                        let bytes = loop {
                            if let Some(b) = corrupt(&mut rng, &good) {
                                break b;
                            }
                        };
                        socket.send(&bytes)?;
                        bad += 1;
                    }
                }
                done.store(true, Ordering::SeqCst);
                Ok((valid + bad, valid, bad, last))
            },
        )
    };

    let started = Instant::now();
    let (frames_tracked, ticks, tracker) = runtime.block_on(async {
        let mut tracker = Tracker::new(config);
        let mut team = Team::new(config);
        let frame = Frame::new(TeamColor::Blue, false);
        let ctx = Context::free_play(config);
        let (mut frames, mut ticks) = (0u64, 0u64);
        let mut last_tick = Instant::now();
        let mut idle_since: Option<Instant> = None;
        loop {
            match tokio::time::timeout(Duration::from_millis(20), rx.recv()).await {
                Ok(Some(Input::Vision(p, t))) => {
                    idle_since = None;
                    if let Some(d) = &p.detection {
                        tracker.push_detection(d, t);
                        frames += 1;
                    }
                }
                Ok(Some(Input::Referee(_))) => {}
                Ok(None) => break,
                Err(_) => {
                    // Quiet: once the sender is done and nothing came for 0.5 s, stop.
                    let since = *idle_since.get_or_insert_with(Instant::now);
                    if done.load(Ordering::SeqCst) && since.elapsed() > Duration::from_millis(500) {
                        break;
                    }
                }
            }
            if last_tick.elapsed() >= Duration::from_micros(16_667) {
                last_tick = Instant::now();
                let world = tracker.world(crate::live::unix_now(), &frame);
                let _ = team.tick(&world, &ctx);
                ticks += 1;
            }
        }
        (frames, ticks, tracker)
    });
    let seconds = started.elapsed().as_secs_f64();
    let (sent, sent_valid, sent_bad, last) = sender
        .join()
        .map_err(|_| anyhow::anyhow!("the flood sender panicked"))??;
    runtime.shutdown_background();
    let c = counters.lock().map(|c| c.clone()).unwrap_or_default();
    let world = tracker.world_at(
        last.detection.as_ref().map_or(0.0, |d| d.t_capture),
        &Frame::new(TeamColor::Blue, false),
    );
    let expected_ball = last
        .detection
        .as_ref()
        .and_then(|d| d.balls.first())
        .map(|b| (b.x as f64 / 1000.0, b.y as f64 / 1000.0));
    let ball_error = match (world.ball, expected_ball) {
        (Some(b), Some((x, y))) => {
            ((b.pos.x as f64 - x).powi(2) + (b.pos.y as f64 - y).powi(2)).sqrt()
        }
        _ => f64::INFINITY,
    };
    let robots_tracked = world.ours.len() + world.theirs.len();
    let received = c.good + c.bad;
    let mut r = FloodReport {
        sent,
        sent_valid,
        sent_bad,
        received_good: c.good,
        received_bad: c.bad,
        lost: sent.saturating_sub(received),
        frames_tracked,
        ticks,
        seconds,
        packets_per_second: received as f64 / seconds.max(1e-9),
        ball_error,
        robots_tracked,
        ok: false,
    };
    r.ok = r.received_bad == r.sent_bad
        && r.received_good == r.sent_valid
        && r.frames_tracked == r.sent_valid
        && r.ball_error < 0.1
        && r.robots_tracked == 6;
    Ok(r)
}

/// `tikitaka flood`: prints the figures; fails when they do not add up.
pub fn run(args: &FloodArgs, config: &Config) -> anyhow::Result<()> {
    let r = flood(args, config)?;
    if args.json {
        println!("{}", serde_json::to_string(&r)?);
    } else {
        println!(
            "flood: {} datagrams ({} valid, {} bad) in {:.1} s: {:.0} packets/s through socket, decoder, tracker and tick",
            r.sent, r.sent_valid, r.sent_bad, r.seconds, r.packets_per_second
        );
        println!(
            "  counted bad {} (sent {}), good {} (sent {}), lost {}; frames tracked {}, ticks {}",
            r.received_bad,
            r.sent_bad,
            r.received_good,
            r.sent_valid,
            r.lost,
            r.frames_tracked,
            r.ticks
        );
        println!(
            "  ball {:.3} m from the last valid frame, {} robots tracked (6 sent): {}",
            r.ball_error,
            r.robots_tracked,
            if r.ok { "ok" } else { "FAILED" }
        );
    }
    anyhow::ensure!(r.ok, "the flood's counts do not add up (see above)");
    Ok(())
}
