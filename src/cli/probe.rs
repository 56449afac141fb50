//! `tikitaka probe`: measures a grSim-compatible simulator over the network, the way
//! protocols.md's grSim table was measured, so that grSim and our own `tikitaka sim` can be held
//! against each other with one tool.
//!
//! It speaks only what every such simulator speaks: SSL-Vision on `network.vision_*` (tracked
//! by our own tracker) and grSim's legacy packets on `network.simulator_host:grsim_command_port`
//! (replacement to put the ball and robots down, robot commands). It parks every robot by the
//! touch lines, then:
//! - puts the ball down moving at 1, 2, 4 and 6 m/s along the field's diagonal and reports
//!   where and when it stops, the roll deceleration fitted to the end of the roll and the slide
//!   (deceleration, switch speed) that make up the rest of that distance and time;
//! - drives blue robot 0 forward at 1 and 6 m/s: its plateau speed and acceleration;
//! - kicks flat at 2 to 6 m/s (commanded, as sent to the simulator): the ball's speed 0.1 s
//!   after it leaves and how far it is 0.5 and 1 s after, on the simulator's clock;
//! - chips 3 m/s along, 3 m/s up: where and when the ball comes to rest;
//! - pivots blue robot 0 half a turn round a ball held on its dribbler at 2, 3.5 and 5 rad/s
//!   (the centre moving round the ball, as `skills::pivot_with_ball` commands it): how far it
//!   turned and whether the ball stayed at the dribbler.
//!
//! A probe takes about a minute of wall time. Nothing else may play meanwhile.

use super::simlink::{VisionIn, grsim_command_socket};
use crate::config::Config;
use crate::geometry::Vec2;
use crate::proto::{
    GrSimBallReplacement, GrSimCommands, GrSimPacket, GrSimReplacement, GrSimRobotCommand,
    GrSimRobotReplacement,
};
use crate::world::World;
use anyhow::Context;
use prost::Message;
use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

#[derive(Debug, Clone, clap::Args)]
pub struct ProbeArgs {
    /// Print the result as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// grSim's ball table (protocols.md, "How grSim behaves": a ball put down moving with grSim's
/// legacy replacement, noise off): start speed (m/s), stops after (m), stops after (s).
pub const GRSIM_BALL: [(f32, f32, f32); 4] = [
    (1.0, 0.372, 0.98),
    (2.0, 1.471, 2.00),
    (4.0, 5.873, 4.03),
    (6.0, 13.213, 6.07),
];

/// A ball put down moving.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BallProbe {
    pub speed: f32,
    pub stop_distance: f32,
    pub stop_time: f32,
    /// Fitted to the last part of the roll (m/s²).
    pub roll_deceleration: f32,
    /// The two-phase slide that, with that roll, gives the stop distance and time.
    pub slide_deceleration: f32,
    pub switch_fraction: f32,
    /// Stop distance against grSim's table (%).
    pub distance_vs_grsim_percent: f32,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct RobotProbe {
    pub command: f32,
    pub plateau: f32,
    pub acceleration: f32,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct KickProbe {
    pub command: f32,
    pub speed_after_0_1_s: f32,
    pub distance_after_0_5_s: f32,
    pub distance_after_1_s: f32,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct ChipProbe {
    pub command_along: f32,
    pub command_up: f32,
    pub rest_distance: f32,
    pub rest_time: f32,
}

/// Half a turn round the ball on the dribbler.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PivotProbe {
    /// Commanded turn rate (rad/s).
    pub turn_rate: f32,
    /// How far the robot turned (degrees; 180 commanded).
    pub turned_degrees: f32,
    /// The ball's distance (m) from the dribbler's centre at the end.
    pub ball_off_dribbler: f32,
    /// ... and the most it was off while the robot turned.
    pub most_off_while_turning: f32,
    /// Whether the ball was still at the dribbler (within 3 cm) at the end.
    pub kept: bool,
}

#[derive(Debug, Clone, serde::Serialize)]
pub struct ProbeReport {
    pub ball: Vec<BallProbe>,
    pub robot: Vec<RobotProbe>,
    pub kick: Vec<KickProbe>,
    pub chip: Option<ChipProbe>,
    pub pivot: Vec<PivotProbe>,
    pub vision_frames: u64,
    pub bad_datagrams: u64,
}

/// Without a vision frame for this long the probe gives up.
const NO_VISION: Duration = Duration::from_secs(10);

/// Vision in, legacy packets out, and our tracker in between.
struct Link {
    vision: VisionIn,
    out: UdpSocket,
    sim: SocketAddr,
    started: Instant,
    /// Every ball detection (the most confident one of each camera frame): the camera's
    /// capture time (s) and the position (m). Raw, so the fits see the ball and not our filter.
    raw_ball: Vec<(f64, Vec2)>,
    /// Every detection of blue robot 0: capture time (s, the simulator's clock) and position
    /// (m). The robot's speed is measured from these, on the simulator's clock, so that a
    /// loaded machine (late datagrams, a simulator a little slower than real time) does not
    /// bend the slope.
    raw_robot: Vec<(f64, Vec2)>,
}

impl Link {
    fn open(config: &Config) -> anyhow::Result<Self> {
        let (out, sim) = grsim_command_socket(config)?;
        Ok(Self {
            vision: VisionIn::open(config)?,
            out,
            sim,
            started: Instant::now(),
            raw_ball: Vec::new(),
            raw_robot: Vec::new(),
        })
    }

    /// Reads everything vision has sent; true when a new detection frame came.
    fn pump(&mut self) -> anyhow::Result<bool> {
        let raw = &mut self.raw_ball;
        let raw_robot = &mut self.raw_robot;
        let fresh = self.vision.pump(|d| {
            if let Some(r) = d.robots_blue.iter().find(|r| r.robot_id == Some(0)) {
                raw_robot.push((d.t_capture, Vec2::new(r.x, r.y) / 1000.0));
            }
            if let Some(b) = d
                .balls
                .iter()
                .max_by(|a, b| a.confidence.total_cmp(&b.confidence))
            {
                raw.push((d.t_capture, Vec2::new(b.x, b.y) / 1000.0));
            }
        })?;
        let since = self.vision.last_frame.unwrap_or(self.started).elapsed();
        anyhow::ensure!(
            since < NO_VISION,
            "no vision on {} for {} s: is the simulator running (grSim: grsim.sh start; ours: \
             tikitaka sim --no-referee)?",
            self.vision.endpoint,
            NO_VISION.as_secs()
        );
        Ok(fresh)
    }

    fn send(&self, packet: &GrSimPacket) {
        if let Err(e) = self.out.send_to(&packet.encode_to_vec(), self.sim) {
            tracing::warn!("packet to {} failed: {e}", self.sim);
        }
    }

    /// Runs for `seconds`, sending `command(t)` for blue robot 0 twice a frame (t from the
    /// start), and calls `each(t, world)` on every new vision frame. Twice, because grSim
    /// zeroes the wheels of a robot without a command in a physics step: at one packet a
    /// frame, a late one on a busy machine would show up as a slower robot.
    fn run(
        &mut self,
        seconds: f64,
        mut command: impl FnMut(f64) -> Option<GrSimRobotCommand>,
        mut each: impl FnMut(f64, &World),
    ) -> anyhow::Result<()> {
        let start = Instant::now();
        let period = Duration::from_secs_f64(1.0 / 120.0);
        let mut next = start;
        while start.elapsed().as_secs_f64() < seconds {
            if self.pump()? {
                let w = self.vision.world();
                each(start.elapsed().as_secs_f64(), &w);
            }
            if Instant::now() >= next {
                next += period;
                if let Some(c) = command(start.elapsed().as_secs_f64()) {
                    self.send(&GrSimPacket {
                        commands: Some(GrSimCommands {
                            timestamp: crate::live::unix_now(),
                            isteamyellow: false,
                            robot_commands: vec![c],
                        }),
                        replacement: None,
                    });
                }
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        Ok(())
    }

    /// Parks every robot by the touch lines, out of the ball's way, and blue 0 at `spot`
    /// facing +x; the ball at `ball` with `vel`.
    fn place(&self, config: &Config, spot: Vec2, ball: Vec2, vel: Vec2) {
        let hl = config.field.length / 2.0;
        let hw = config.field.width / 2.0;
        let n = crate::sim::world::robots_per_team(config.field.division);
        let mut robots = Vec::new();
        for (team, yellow) in [(0.0f32, false), (1.0, true)] {
            for id in 0..n {
                let (x, y) = if !yellow && id == 0 {
                    (spot.x, spot.y)
                } else {
                    // Blue along the upper touch line's left half, yellow the right half.
                    let k = id as f32 + team * n as f32;
                    let x = -hl + 0.5 + k * (2.0 * hl - 1.0) / (2.0 * n as f32);
                    (x, if x < 0.0 { hw - 0.3 } else { -(hw - 0.3) })
                };
                robots.push(GrSimRobotReplacement {
                    x: x as f64,
                    y: y as f64,
                    dir: 0.0,
                    id,
                    yellowteam: yellow,
                    turnon: None,
                });
            }
        }
        self.send(&GrSimPacket {
            commands: None,
            replacement: Some(GrSimReplacement {
                ball: Some(GrSimBallReplacement {
                    x: Some(ball.x as f64),
                    y: Some(ball.y as f64),
                    vx: Some(vel.x as f64),
                    vy: Some(vel.y as f64),
                }),
                robots,
            }),
        });
    }
}

/// Blue robot 0's command: forward speed in its own frame, kick speeds.
fn drive(forward: f32, kick_x: f32, kick_z: f32) -> GrSimRobotCommand {
    GrSimRobotCommand {
        id: 0,
        kickspeedx: kick_x,
        kickspeedz: kick_z,
        veltangent: forward,
        velnormal: 0.0,
        velangular: 0.0,
        spinner: false,
        wheelsspeed: false,
        ..Default::default()
    }
}

/// The ball's track from a start: (t, distance from `start`) per frame.
fn ball_track(track: &[(f64, Vec2)], start: Vec2) -> Vec<(f64, f32)> {
    track
        .iter()
        .map(|&(t, p)| (t, (p - start).norm()))
        .collect()
}

/// Where and when a ball that started at t0 came to rest: (distance, time since t0).
fn rest(track: &[(f64, f32)], t0: f64) -> Option<(f32, f64)> {
    let &(_, last) = track.last()?;
    let t_rest = track.iter().find(|&&(_, d)| d >= last - 0.002)?.0;
    Some((last, t_rest - t0))
}

/// Fits the two phases to a ball put down at `v0` that came to rest after `distance` m: the
/// roll as a parabola through the end of the track (least squares over the frames with 1 cm to
/// 30 % of the distance left), which gives the roll deceleration and the stop time, then the
/// slide that makes up the rest of the distance and time. Returns (roll, slide, switch
/// fraction, stop time since `t0`).
pub fn fit_two_phase(
    track: &[(f64, f32)],
    t0: f64,
    v0: f32,
    distance: f32,
) -> Option<(f32, f32, f32, f64)> {
    let pts: Vec<(f64, f64)> = track
        .iter()
        .filter(|&&(_, d)| {
            let left = distance - d;
            left > 0.01 && left < 0.3 * distance
        })
        .map(|&(t, d)| (t - t0, d as f64))
        .collect();
    if pts.len() < 5 {
        return None;
    }
    // d(t) = c0 + c1 t + c2 t²: the normal equations.
    let mut m = [[0.0f64; 4]; 3];
    for &(t, d) in &pts {
        let row = [1.0, t, t * t];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += row[i] * row[j];
            }
            m[i][3] += row[i] * d;
        }
    }
    for col in 0..3 {
        let pivot = (col..3).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))?;
        m.swap(col, pivot);
        if m[col][col].abs() < 1e-12 {
            return None;
        }
        for r in 0..3 {
            if r != col {
                let f = m[r][col] / m[col][col];
                for k in col..4 {
                    m[r][k] -= f * m[col][k];
                }
            }
        }
    }
    let (c1, c2) = (m[1][3] / m[1][1], m[2][3] / m[2][2]);
    if c2 >= 0.0 {
        return None;
    }
    let roll = (-2.0 * c2) as f32;
    let time = -c1 / (2.0 * c2);
    let t = time as f32;
    // D = [v0·T + vs·(T − v0/a_r)] / 2 (slide and roll summed, the slide eliminated with T).
    let vs = ((2.0 * distance - v0 * t) / (t - v0 / roll)).clamp(0.0, v0);
    let slide = (v0 - vs) / (t - vs / roll).max(1e-3);
    Some((roll, slide, vs / v0, time))
}

/// Runs the whole probe.
pub fn probe(config: &Config) -> anyhow::Result<ProbeReport> {
    let mut link = Link::open(config)?;
    // Wait for a picture.
    link.run(1.0, |_| None, |_, _| {})?;
    anyhow::ensure!(
        link.vision.frames > 0,
        "no vision frame on {} in 1 s",
        link.vision.endpoint
    );
    let hl = config.field.length / 2.0;
    let hw = config.field.width / 2.0;
    // Blue 0's own slot in the parking row (see `Link::place`).
    let park = Vec2::new(-hl + 0.5, hw - 0.3);

    let mut ball = Vec::new();
    let start = Vec2::new(-hl + 0.2, -hw + 0.2);
    let dir = (Vec2::new(hl - 0.2, hw - 0.2) - start).normalize();
    for (v0, grsim_distance, _) in GRSIM_BALL {
        // First at rest on the start, so the tracker has it there when it starts moving.
        link.place(config, park, start, Vec2::zeros());
        link.run(0.5, |_| Some(drive(0.0, 0.0, 0.0)), |_, _| {})?;
        let mark = link.raw_ball.len();
        link.place(config, park, start, dir * v0);
        link.run(
            v0 as f64 * 1.1 + 2.0,
            |_| Some(drive(0.0, 0.0, 0.0)),
            |_, _| {},
        )?;
        let mut d = ball_track(&link.raw_ball[mark..], start);
        d.sort_by(|a, b| a.0.total_cmp(&b.0));
        // The put-down: back from the first frame that shows the ball moving, at its speed.
        let &(t1, d1) = d
            .iter()
            .find(|&&(_, x)| x > 0.002 && x < 0.3)
            .context("the ball was not seen leaving where it was put")?;
        let t0 = t1 - (d1 / v0) as f64;
        let (stop_distance, _) = rest(&d, t0).context("no ball track")?;
        let (roll, slide, switch, stop_time) = fit_two_phase(&d, t0, v0, stop_distance)
            .context("too few frames of the ball's roll to fit it")?;
        ball.push(BallProbe {
            speed: v0,
            stop_distance,
            stop_time: stop_time as f32,
            roll_deceleration: roll,
            slide_deceleration: slide,
            switch_fraction: switch,
            distance_vs_grsim_percent: 100.0 * (stop_distance / grsim_distance - 1.0),
        });
    }

    let mut robot = Vec::new();
    let robot_start = Vec2::new(-hl + 1.0, -1.5);
    for v in [1.0f32, 6.0] {
        link.place(config, robot_start, Vec2::new(0.0, 2.0), Vec2::zeros());
        link.run(0.5, |_| Some(drive(0.0, 0.0, 0.0)), |_, _| {})?;
        let on = 2.0;
        link.raw_robot.clear();
        link.run(on, |_| Some(drive(v, 0.0, 0.0)), |_, _| {})?;
        let speeds = speeds_from_track(&std::mem::take(&mut link.raw_robot));
        link.run(1.5, |_| Some(drive(0.0, 0.0, 0.0)), |_, _| {})?;
        let (plateau, acceleration) = plateau_and_slope(&speeds);
        robot.push(RobotProbe {
            command: v,
            plateau,
            acceleration,
        });
    }

    // The ball at blue 0's kicker plate (grSim: 0.0805 m out; ours senses it there too).
    let kicker = Vec2::new(-hl + 1.5, -1.5);
    let at_plate = kicker + Vec2::new(0.0805 + 0.0215 + 0.002, 0.0);
    let mut kick = Vec::new();
    for k in [2.0f32, 3.0, 4.0, 5.0, 6.0] {
        // Recorded 1.6 s, not just past the 1 s sample: the ball's first move can come a few
        // frames after the kick is sent, and with 1.3 s one grSim run had no frame 1 s after
        // it (the distance then read 0).
        let (_, raw) = kick_track(&mut link, config, kicker, at_plate, k, 0.0, 1.6)?;
        // On the simulator's clock, from the first frame that shows the ball moving.
        let t0 = raw
            .iter()
            .find(|&&(_, p)| (p - at_plate).norm() > 0.005)
            .map(|&(t, _)| t);
        let at = |dt: f64| t0.and_then(|t0| raw.iter().find(|&&(t, _)| t >= t0 + dt).copied());
        let speed = at(0.1).and_then(|a| {
            let b = raw.iter().find(|&&(t, _)| t >= a.0 + 0.05)?;
            Some((b.1 - a.1).norm() / (b.0 - a.0) as f32)
        });
        let far = |dt: f64| at(dt).map_or(0.0, |(_, p)| (p - at_plate).norm());
        kick.push(KickProbe {
            command: k,
            speed_after_0_1_s: speed.unwrap_or(0.0),
            distance_after_0_5_s: far(0.5),
            distance_after_1_s: far(1.0),
        });
    }

    let (track, _) = kick_track(&mut link, config, kicker, at_plate, 3.0, 3.0, 5.0)?;
    let d = ball_track(&track, at_plate);
    let chip = d
        .iter()
        .find(|&&(_, x)| x > 0.005)
        .map(|&(t, _)| t)
        .and_then(|t0| rest(&d, t0))
        .map(|(rest_distance, t)| ChipProbe {
            command_along: 3.0,
            command_up: 3.0,
            rest_distance,
            rest_time: t as f32,
        });
    let mut pivot = Vec::new();
    for rate in [2.0f32, 3.5, 5.0] {
        // Not part of the tables the tests hold simulators to: a pivot not seen is left out.
        match pivot_probe(&mut link, config, kicker, at_plate, rate) {
            Ok(p) => pivot.push(p),
            Err(e) => tracing::warn!("pivot at {rate} rad/s: {e}"),
        }
    }
    Ok(ProbeReport {
        ball,
        robot,
        kick,
        chip,
        pivot,
        vision_frames: link.vision.frames,
        bad_datagrams: link.vision.counters.bad,
    })
}

/// Detections of one object sorted by capture time, the cameras' views of one instant averaged.
fn merge_cameras(track: &[(f64, Vec2)]) -> Vec<(f64, Vec2)> {
    let mut sorted = track.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut merged: Vec<(f64, Vec2, u32)> = Vec::new();
    for (t, p) in sorted {
        match merged.last_mut() {
            Some((tl, sum, n)) if (t - *tl).abs() < 1e-4 => {
                *sum += p;
                *n += 1;
            }
            _ => merged.push((t, p, 1)),
        }
    }
    merged
        .into_iter()
        .map(|(t, sum, n)| (t, sum / n as f32))
        .collect()
}

/// Speeds along a track of (capture time, position): central differences over about 0.1 s,
/// so that a linear ramp keeps its timing.
fn speeds_from_track(track: &[(f64, Vec2)]) -> Vec<(f64, f32)> {
    let points = merge_cameras(track);
    const HALF: usize = 3;
    (HALF..points.len().saturating_sub(HALF))
        .filter_map(|i| {
            let (a, b) = (points[i - HALF], points[i + HALF]);
            let dt = b.0 - a.0;
            (dt > 1e-3).then(|| (0.5 * (a.0 + b.0), (b.1 - a.1).norm() / dt as f32))
        })
        .collect()
}

/// The plateau (median speed of the last 0.4 s) and the slope between 20 and 80 % of it.
fn plateau_and_slope(speeds: &[(f64, f32)]) -> (f32, f32) {
    let Some(&(end, _)) = speeds.last() else {
        return (0.0, f32::NAN);
    };
    let mut tail: Vec<f32> = speeds
        .iter()
        .filter(|&&(t, _)| t > end - 0.4)
        .map(|&(_, s)| s)
        .collect();
    tail.sort_by(f32::total_cmp);
    let plateau = tail.get(tail.len() / 2).copied().unwrap_or(0.0);
    // The first crossing of `f` × plateau, interpolated between the frames around it.
    let at = |f: f32| {
        let level = f * plateau;
        let i = speeds.iter().position(|&(_, s)| s >= level)?;
        let (t1, s1) = speeds[i];
        Some(match i.checked_sub(1).map(|j| speeds[j]) {
            Some((t0, s0)) if s1 > s0 => t0 + (t1 - t0) * f64::from((level - s0) / (s1 - s0)),
            _ => t1,
        })
    };
    let slope = match (at(0.2), at(0.8)) {
        (Some(a), Some(b)) if b > a => 0.6 * plateau / (b - a) as f32,
        _ => f32::NAN,
    };
    (plateau, slope)
}

/// Puts blue 0 at `robot` with the ball at `ball`, kicks once and tracks the ball: as our
/// tracker saw it (arrival time, position) and as the cameras did (capture time, position,
/// cameras merged).
fn kick_track(
    link: &mut Link,
    config: &Config,
    robot: Vec2,
    ball: Vec2,
    along: f32,
    up: f32,
    seconds: f64,
) -> anyhow::Result<(Vec<(f64, Vec2)>, Vec<(f64, Vec2)>)> {
    link.place(config, robot, ball, Vec2::zeros());
    link.run(0.6, |_| Some(drive(0.0, 0.0, 0.0)), |_, _| {})?;
    let mut sent = false;
    let mut track = Vec::new();
    let mark = link.raw_ball.len();
    link.run(
        seconds,
        |_| {
            let first = !sent;
            sent = true;
            Some(if first {
                drive(0.0, along, up)
            } else {
                drive(0.0, 0.0, 0.0)
            })
        },
        |t, w| {
            if let Some(b) = w.ball {
                track.push((t, b.pos));
            }
        },
    )?;
    Ok((track, merge_cameras(&link.raw_ball[mark..])))
}

/// Blue 0 at `robot` facing +x with the ball at its plate (`ball`): the dribbler on for 0.6 s,
/// then half a turn at `rate` round the ball (the centre moving at `rate` × the ball's
/// distance, sideways), then 0.3 s still with the dribbler on.
fn pivot_probe(
    link: &mut Link,
    config: &Config,
    robot: Vec2,
    ball: Vec2,
    rate: f32,
) -> anyhow::Result<PivotProbe> {
    let hold = |left: f32, angular: f32| GrSimRobotCommand {
        velnormal: left,
        velangular: angular,
        spinner: true,
        ..drive(0.0, 0.0, 0.0)
    };
    link.place(config, robot, ball, Vec2::zeros());
    link.run(0.6, |_| Some(hold(0.0, 0.0)), |_, _| {})?;
    let reach = (ball - robot).norm();
    let mut start_heading = None;
    // The ball's distance from the dribbler's centre on each frame, and the robot's heading.
    let mut seen: Vec<(f32, f32)> = Vec::new();
    let look = |seen: &mut Vec<(f32, f32)>, w: &World| {
        if let (Some(r), Some(b)) = (w.ours.iter().find(|r| r.id == 0), w.ball) {
            let plate = r.pos + Vec2::new(r.orientation.cos(), r.orientation.sin()) * reach;
            seen.push(((b.pos - plate).norm(), r.orientation));
        }
    };
    link.run(
        std::f64::consts::PI / rate as f64,
        // Round the ball in front: the centre moves to the robot's right as it turns left.
        |_| Some(hold(-rate * reach, rate)),
        |_, w| {
            if start_heading.is_none() {
                start_heading = w.ours.iter().find(|r| r.id == 0).map(|r| r.orientation);
            }
            look(&mut seen, w);
        },
    )?;
    let turning = seen.len();
    link.run(0.3, |_| Some(hold(0.0, 0.0)), |_, w| look(&mut seen, w))?;
    let &(off, heading) = seen
        .last()
        .context("blue 0 and the ball were not seen together during the pivot")?;
    let turned = crate::world::frame::wrap_angle(heading - start_heading.unwrap_or(0.0));
    Ok(PivotProbe {
        turn_rate: rate,
        turned_degrees: turned.to_degrees().abs(),
        ball_off_dribbler: off,
        most_off_while_turning: seen[..turning].iter().map(|s| s.0).fold(0.0, f32::max),
        kept: off < 0.03,
    })
}

pub fn run(args: &ProbeArgs, config: &Config) -> anyhow::Result<()> {
    let r = probe(config)?;
    if args.json {
        println!("{}", serde_json::to_string(&r)?);
        return Ok(());
    }
    println!("ball put down moving (grSim's table beside):");
    for (b, (_, d, t)) in r.ball.iter().zip(GRSIM_BALL) {
        println!(
            "  {:.0} m/s: stops after {:.3} m ({d} m, {:+.1} %) and {:.2} s ({t} s); roll {:.2} m/s², slide {:.1} m/s² to {:.2} of the start speed",
            b.speed,
            b.stop_distance,
            b.distance_vs_grsim_percent,
            b.stop_time,
            b.roll_deceleration,
            b.slide_deceleration,
            b.switch_fraction
        );
    }
    for p in &r.robot {
        println!(
            "robot commanded {:.0} m/s: plateau {:.2} m/s, acceleration {:.2} m/s²",
            p.command, p.plateau, p.acceleration
        );
    }
    for k in &r.kick {
        println!(
            "flat kick commanded {:.0} m/s: ball at {:.2} m/s 0.1 s after, {:.2} m out after 0.5 s, {:.2} m after 1 s",
            k.command, k.speed_after_0_1_s, k.distance_after_0_5_s, k.distance_after_1_s
        );
    }
    if let Some(c) = &r.chip {
        println!(
            "chip {:.0} along / {:.0} up: rests after {:.2} m and {:.2} s",
            c.command_along, c.command_up, c.rest_distance, c.rest_time
        );
    }
    for p in &r.pivot {
        println!(
            "pivot half a turn at {:.1} rad/s round the ball on the dribbler: turned {:.0}°, ball {:.3} m off the dribbler ({}; at most {:.3} m while turning)",
            p.turn_rate,
            p.turned_degrees,
            p.ball_off_dribbler,
            if p.kept { "kept" } else { "lost" },
            p.most_off_while_turning
        );
    }
    println!(
        "{} vision frames, {} bad datagrams",
        r.vision_frames, r.bad_datagrams
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ramp_seen_by_two_cameras_gives_its_slope_and_plateau() {
        // 4 m/s² from rest to 5 m/s, then 5 m/s; 60 frames a second, each seen twice (two
        // cameras, a millimetre apart), arriving in any order.
        let position = |t: f64| -> f64 {
            let ramp = 5.0 / 4.0;
            if t < ramp {
                2.0 * t * t
            } else {
                2.0 * ramp * ramp + 5.0 * (t - ramp)
            }
        };
        let mut track = Vec::new();
        for k in (0..120).rev() {
            let t = 0.013 + k as f64 / 60.0;
            let x = position(t) as f32;
            track.push((t, Vec2::new(x, 0.0)));
            track.push((t, Vec2::new(x, 0.001)));
        }
        let (plateau, slope) = plateau_and_slope(&speeds_from_track(&track));
        assert!((plateau - 5.0).abs() < 0.01, "plateau {plateau}");
        assert!((slope - 4.0).abs() < 0.04, "slope {slope}");
    }
}
