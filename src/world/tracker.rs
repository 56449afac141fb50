//! The vision tracker: per-camera detection frames in, one `World` out.
//!
//! * **Camera merge.** Each camera frame is applied as soon as it arrives, as a measurement at
//!   its own `t_capture`: robots are associated by colour and id, the ball by gating against
//!   the prediction. An object that two overlapping cameras report at the same instant with
//!   the same coordinates (grSim) is applied once; independent views are fused by the filter.
//!   Detections below `min_confidence` or outside the field plus boundary plus margin are
//!   ignored; the rest are weighted by their confidence (noise variance / confidence).
//! * **Filters** (`filter.rs`): constant velocity for robots (x, y and unwrapped heading) and
//!   the two-phase ball model for the ball; innovations beyond the gate are rejected, and only
//!   a run of `reinit_after` rejections in a row re-initializes the object where it is seen
//!   (a teleport, a swapped id). Robots not seen for `robot_timeout` are dropped.
//! * **Packets.** Per camera, a frame already seen (same number and time) is a duplicate and is
//!   dropped; a frame older than the filters is folded in as an out-of-sequence measurement
//!   when it is at most `max_measurement_delay` late, else dropped. No packet order resets a
//!   filter; only a source restart (time jumping back by more than a second) does.
//! * **Latency.** `world(now, frame)` predicts to the source time of `now` (receive clock):
//!   the clock offset is measured as the smallest receive − capture difference; our robots
//!   are extrapolated with the commands we sent (`set_commands`), as ER-Force does.
//! * **Kicks** (`kick.rs`) restart the ball filter from the fitted kick and are reported by
//!   `take_kicks`.

use crate::command::Commands;
use crate::config::{Config, RobotConfig, TeamColor, TrackerConfig};
use crate::geometry::{Field, Vec2};
use crate::physics::BallParams;
use crate::proto::{SslDetectionBall, SslDetectionFrame, SslDetectionRobot, SslGeometryData};
use crate::world::filter::{BallFilter, Noise, RobotFilter, in_gate};
use crate::world::frame::{Frame, MM, wrap_angle};
use crate::world::kick::{BallSample, KickDetector, KickEvent, RobotKey};
use crate::world::{Ball, Robot, World};
use std::collections::VecDeque;

/// Robot ids the tracker keeps (the league uses 0..=15).
pub const MAX_ROBOT_ID: u32 = 32;
/// Two detections of one instant closer than this (s) are the same instant.
const SAME_INSTANT: f64 = 1e-4;
/// Two detections of one object closer than this (m) at one instant are one view, not two.
const SAME_VIEW: f64 = 1e-4;
/// Frames remembered per camera to recognise duplicates.
const SEEN_PER_CAMERA: usize = 32;
/// Fastest ball we believe (m/s): widens the ball gate over gaps between detections.
const BALL_MAX_SPEED: f64 = 8.0;

/// What the tracker did with its input, for logs and tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct TrackerStats {
    pub frames: u64,
    pub duplicates: u64,
    pub too_late: u64,
    pub late_applied: u64,
    pub ignored_detections: u64,
    pub outliers: u64,
    /// Objects re-initialized after a run of outliers (teleports, swapped ids).
    pub reinits: u64,
    /// Robots started: first seen, or seen again after their timeout.
    pub robots_started: u64,
    pub balls_started: u64,
    pub kicks: u64,
    /// The source's clock jumped back (restart, log replayed from the start): all dropped.
    pub source_restarts: u64,
}

#[derive(Clone, Copy, Debug)]
struct RobotTrack {
    filter: RobotFilter,
    last_seen: f64,
    outliers: u32,
    /// The last measurement applied (time, position), to recognise the same view twice.
    last_meas: (f64, [f64; 2]),
}

#[derive(Clone, Copy, Debug)]
struct BallTrack {
    filter: BallFilter,
    last_seen: f64,
}

/// Detections that do not fit the ball track, collected in case the ball really is there now.
#[derive(Clone, Copy, Debug)]
struct BallCandidate {
    first: (f64, Vec2),
    last: (f64, Vec2),
    count: u32,
}

#[derive(Clone, Debug, Default)]
struct CameraState {
    seen: VecDeque<(u32, f64)>,
}

/// A command as the tracker uses it: vision frame.
#[derive(Clone, Copy, Debug)]
struct SentCommand {
    time: f64,
    vel: Vec2,
    angular: f32,
}

/// The merged ball sample being built for the current instant.
#[derive(Clone, Copy, Debug)]
struct InstantSample {
    time: f64,
    sum: Vec2,
    weight: f32,
    z: f32,
    predicted_vel: Vec2,
}

/// Clock offset between our receive clock and the source's `t_capture`.
#[derive(Clone, Copy, Debug, Default)]
struct Clock {
    /// Smallest receive − capture of the current and the previous block of packets.
    block_min: f64,
    prev_min: f64,
    block_count: u32,
    last: Option<f64>,
}

impl Clock {
    const BLOCK: u32 = 240;

    fn push(&mut self, d: f64) {
        if self.last.is_none() {
            self.block_min = d;
            self.prev_min = d;
        }
        self.last = Some(d);
        self.block_min = self.block_min.min(d);
        self.block_count += 1;
        if self.block_count >= Self::BLOCK {
            self.prev_min = self.block_min;
            self.block_min = d;
            self.block_count = 0;
        }
    }

    fn offset(&self) -> Option<f64> {
        self.last.map(|_| self.block_min.min(self.prev_min))
    }
}

/// The multi-camera tracker. Holds everything in the vision frame (SI); `world` turns it.
#[derive(Clone, Debug)]
pub struct Tracker {
    cfg: TrackerConfig,
    robot_cfg: RobotConfig,
    field: Field,
    fallback_field: Field,
    use_geometry: bool,
    ball_params: BallParams,
    use_geometry_models: bool,
    robots: [Vec<Option<RobotTrack>>; 2],
    ball: Option<BallTrack>,
    candidate: Option<BallCandidate>,
    instant: Option<InstantSample>,
    kick: KickDetector,
    kicks: Vec<KickEvent>,
    cameras: Vec<(u32, CameraState)>,
    commands: Vec<(RobotKey, VecDeque<SentCommand>)>,
    clock: Clock,
    /// Newest t_capture applied.
    latest: Option<f64>,
    stats: TrackerStats,
}

fn team_of(i: usize) -> TeamColor {
    if i == 0 {
        TeamColor::Blue
    } else {
        TeamColor::Yellow
    }
}

impl Tracker {
    pub fn new(config: &Config) -> Self {
        let field = Field::from_config(&config.field);
        let ball_params = config.ball_params();
        Self {
            cfg: config.tracker.clone(),
            robot_cfg: config.robot.clone(),
            field,
            fallback_field: field,
            use_geometry: config.field.use_geometry,
            ball_params,
            use_geometry_models: config.ball.use_geometry_models,
            robots: [
                vec![None; MAX_ROBOT_ID as usize],
                vec![None; MAX_ROBOT_ID as usize],
            ],
            ball: None,
            candidate: None,
            instant: None,
            kick: KickDetector::new(&config.tracker),
            kicks: Vec::new(),
            cameras: Vec::new(),
            commands: Vec::new(),
            clock: Clock::default(),
            latest: None,
            stats: TrackerStats::default(),
        }
    }

    pub fn stats(&self) -> TrackerStats {
        self.stats
    }

    pub fn field(&self) -> Field {
        self.field
    }

    pub fn ball_params(&self) -> BallParams {
        self.ball_params
    }

    /// Newest capture time applied (s, source clock).
    pub fn latest_time(&self) -> Option<f64> {
        self.latest
    }

    /// Measured vision latency (s): receive − capture of the last packet, when the source's
    /// clock is ours (within `max_clock_skew`); `None` when it is not or nothing arrived.
    pub fn latency(&self) -> Option<f64> {
        let last = self.clock.last?;
        (last.abs() < self.cfg.max_clock_skew).then_some(last)
    }

    /// The source time that corresponds to `now` on the receive clock.
    pub fn source_time(&self, now: f64) -> f64 {
        match self.clock.offset() {
            Some(off) if off.abs() >= self.cfg.max_clock_skew => {
                now - off + self.cfg.vision_latency
            }
            _ => now,
        }
    }

    /// Field size and ball model from a geometry packet, as config allows.
    pub fn push_geometry(&mut self, g: &SslGeometryData) {
        if self.use_geometry {
            if let Some(f) = Field::from_geometry(&g.field, &self.fallback_field) {
                self.field = f;
            }
        }
        if self.use_geometry_models {
            if let Some(m) = &g.models {
                let straight = m
                    .straight_two_phase
                    .map(|s| (s.acc_slide as f32, s.acc_roll as f32, s.k_switch as f32));
                let chip = m.chip_fixed_loss.map(|c| {
                    (
                        c.damping_xy_first_hop as f32,
                        c.damping_xy_other_hops as f32,
                        c.damping_z as f32,
                    )
                });
                if let Ok(p) = self.ball_params.with_geometry_models(straight, chip) {
                    self.ball_params = p;
                }
            }
        }
    }

    /// Commands we sent at `time` (receive clock, s), in the normalized `frame`: our robots'
    /// prediction beyond the last detection follows them.
    pub fn set_commands(&mut self, commands: &Commands, time: f64, frame: &Frame) {
        let t = self.source_time(time);
        for c in &commands.robots {
            let key = RobotKey {
                color: frame.color,
                id: c.id,
            };
            let sent = SentCommand {
                time: t,
                vel: frame.vel_out(c.vel),
                angular: c.angular,
            };
            if !(sent.vel.x.is_finite() && sent.vel.y.is_finite() && sent.angular.is_finite()) {
                continue;
            }
            let list = match self.commands.iter_mut().find(|(k, _)| *k == key) {
                Some((_, l)) => l,
                None => {
                    self.commands.push((key, VecDeque::new()));
                    &mut self.commands.last_mut().expect("just pushed").1
                }
            };
            list.push_back(sent);
            // A second of history is more than any latency.
            while list.front().is_some_and(|f| f.time < t - 1.0) {
                list.pop_front();
            }
        }
    }

    /// One camera's detection frame, received at `receive_time` (s, receive clock).
    pub fn push_detection(&mut self, frame: &SslDetectionFrame, receive_time: f64) {
        let t = frame.t_capture;
        if !t.is_finite() {
            self.stats.ignored_detections += 1;
            return;
        }
        if let Some(latest) = self.latest {
            if t < latest - 1.0 {
                // The source restarted or a log was rewound: start over.
                self.reset_tracks();
                self.stats.source_restarts += 1;
            } else if t < latest - self.cfg.max_measurement_delay {
                self.stats.too_late += 1;
                return;
            }
        }
        // Duplicates, per camera.
        let cam = match self
            .cameras
            .iter_mut()
            .find(|(id, _)| *id == frame.camera_id)
        {
            Some((_, c)) => c,
            None => {
                self.cameras.push((frame.camera_id, CameraState::default()));
                &mut self.cameras.last_mut().expect("just pushed").1
            }
        };
        if cam
            .seen
            .iter()
            .any(|&(n, tc)| n == frame.frame_number && tc == t)
        {
            self.stats.duplicates += 1;
            return;
        }
        cam.seen.push_back((frame.frame_number, t));
        if cam.seen.len() > SEEN_PER_CAMERA {
            cam.seen.pop_front();
        }
        self.stats.frames += 1;
        if receive_time.is_finite() {
            self.clock.push(receive_time - t);
        }
        let late = self.latest.is_some_and(|l| t < l - SAME_INSTANT);
        if late {
            self.stats.late_applied += 1;
        }
        for (i, list) in [(0usize, &frame.robots_blue), (1usize, &frame.robots_yellow)] {
            self.push_robots(i, list, t);
        }
        self.push_balls(&frame.balls, t, late);
        self.latest = Some(self.latest.map_or(t, |l| l.max(t)));
        self.expire(t);
    }

    /// Forgets every object and packet (not the field, the ball model or the statistics).
    fn reset_tracks(&mut self) {
        for list in &mut self.robots {
            list.iter_mut().for_each(|r| *r = None);
        }
        self.ball = None;
        self.candidate = None;
        self.instant = None;
        self.kick.reset();
        self.cameras.clear();
        self.commands.clear();
        self.clock = Clock::default();
        self.latest = None;
    }

    /// Inside the field plus its boundary plus `field_margin` (grSim's 0.6 m behind the goal
    /// lines is covered by the default 0.3 + 0.3).
    fn in_field(&self, x: f32, y: f32) -> bool {
        let m = self.field.boundary_width + self.cfg.field_margin;
        x.is_finite() && y.is_finite() && self.field.contains(Vec2::new(x, y), m)
    }

    fn valid_robot(&self, d: &SslDetectionRobot) -> Option<(u32, Vec2, Option<f32>, f32)> {
        let id = d.robot_id?;
        if id >= MAX_ROBOT_ID || d.confidence < self.cfg.min_confidence {
            return None;
        }
        let (x, y) = (d.x * MM, d.y * MM);
        if !self.in_field(x, y) {
            return None;
        }
        let angle = d.orientation.filter(|a| a.is_finite());
        Some((id, Vec2::new(x, y), angle, d.confidence.clamp(0.05, 1.0)))
    }

    fn push_robots(&mut self, team: usize, list: &[SslDetectionRobot], t: f64) {
        // Several detections with one id in one frame: keep the one nearest the prediction.
        for (k, d) in list.iter().enumerate() {
            let Some((id, pos, angle, conf)) = self.valid_robot(d) else {
                self.stats.ignored_detections += 1;
                continue;
            };
            let others = list[..k].iter().chain(&list[k + 1..]);
            let mut duplicate_better = false;
            for o in others {
                if o.robot_id == Some(id) {
                    if let Some((_, p2, _, _)) = self.valid_robot(o) {
                        let reference = self.robots[team][id as usize]
                            .map(|r| r.filter.estimate_at(t).pos)
                            .unwrap_or(pos);
                        let (d1, d2) = ((pos - reference).norm(), (p2 - reference).norm());
                        if d2 < d1 || (d2 == d1 && o.confidence > d.confidence) {
                            duplicate_better = true;
                        }
                    }
                }
            }
            if duplicate_better {
                self.stats.ignored_detections += 1;
                continue;
            }
            self.update_robot(team, id, pos, angle, conf, t);
        }
    }

    fn pos_noise(&self) -> Noise {
        Noise {
            meas: self.cfg.robot_pos_noise as f64,
            acc: self.cfg.robot_acc_noise as f64,
        }
    }

    fn angle_noise(&self) -> Noise {
        Noise {
            meas: self.cfg.robot_angle_noise as f64,
            acc: self.cfg.robot_angular_acc_noise as f64,
        }
    }

    fn update_robot(
        &mut self,
        team: usize,
        id: u32,
        pos: Vec2,
        angle: Option<f32>,
        conf: f32,
        t: f64,
    ) {
        let (pn, an) = (self.pos_noise(), self.angle_noise());
        let (sigmas, floor, reinit) = (
            self.cfg.gate_sigmas as f64,
            self.cfg.robot_gate_min as f64,
            self.cfg.reinit_after,
        );
        let timeout = self.cfg.robot_timeout;
        let z = [pos.x as f64, pos.y as f64];
        let slot = &mut self.robots[team][id as usize];
        let fresh = |t: f64| RobotTrack {
            filter: RobotFilter::new(pos, angle, t, pn, an),
            last_seen: t,
            outliers: 0,
            last_meas: (t, z),
        };
        let Some(track) = slot.as_mut() else {
            *slot = Some(fresh(t));
            self.stats.robots_started += 1;
            return;
        };
        if t - track.last_seen > timeout {
            *slot = Some(fresh(t));
            self.stats.robots_started += 1;
            return;
        }
        let (lt, lz) = track.last_meas;
        if (t - lt).abs() < SAME_INSTANT
            && (z[0] - lz[0]).abs() < SAME_VIEW
            && (z[1] - lz[1]).abs() < SAME_VIEW
        {
            return; // the same view from an overlapping camera
        }
        let f = &mut track.filter;
        let lag = (f.time() - t).max(0.0);
        let r_pos = pn.meas * pn.meas / conf as f64;
        let r_ang = an.meas * an.meas / conf as f64;
        // Gate against the prediction at the measurement's time.
        let (e2, s) = if lag > 0.0 {
            let est = f.estimate_at(f.time());
            let back = Vec2::new(
                est.pos.x - est.vel.x * lag as f32,
                est.pos.y - est.vel.y * lag as f32,
            );
            (
                (pos - back).norm_squared() as f64,
                f.pos.cov[(0, 0)] + r_pos,
            )
        } else {
            let cov = f.pos.predicted_cov(t - f.time(), pn.acc);
            let est = f.estimate_at(t);
            ((pos - est.pos).norm_squared() as f64, cov[(0, 0)] + r_pos)
        };
        if !in_gate(e2, s, sigmas, floor) {
            track.outliers += 1;
            self.stats.outliers += 1;
            if track.outliers >= reinit && lag == 0.0 {
                *slot = Some(fresh(t));
                self.stats.reinits += 1;
            }
            return;
        }
        if lag > 0.0 {
            f.pos.update_late(z, r_pos, lag);
            if let Some(a) = angle {
                f.update_angle(a, r_ang, lag);
            }
        } else {
            f.predict(t, pn.acc, an.acc);
            f.pos.update(z, r_pos);
            if let Some(a) = angle {
                f.update_angle(a, r_ang, 0.0);
            }
        }
        track.outliers = 0;
        track.last_seen = track.last_seen.max(t);
        track.last_meas = (t, z);
    }

    /// Robot positions now (vision frame), for kick attribution and the ball's process noise.
    fn robot_positions(&self, t: f64) -> Vec<(RobotKey, Vec2)> {
        let mut out = Vec::new();
        for (i, list) in self.robots.iter().enumerate() {
            for (id, r) in list.iter().enumerate() {
                if let Some(r) = r {
                    let key = RobotKey {
                        color: team_of(i),
                        id: id as u32,
                    };
                    out.push((key, r.filter.estimate_at(t).pos));
                }
            }
        }
        out
    }

    fn near_robot(&self, p: Vec2, t: f64) -> bool {
        let reach = (self.robot_cfg.radius + 0.12) as f64;
        self.robots.iter().flatten().flatten().any(|r| {
            let e = r.filter.estimate_at(t).pos;
            ((e - p).norm() as f64) < reach
        })
    }

    fn ball_acc(&self, p: Vec2, t: f64) -> f64 {
        if self.near_robot(p, t) {
            self.cfg.ball_acc_noise_near_robot as f64
        } else {
            self.cfg.ball_acc_noise as f64
        }
    }

    fn push_balls(&mut self, balls: &[SslDetectionBall], t: f64, late: bool) {
        let meas = self.cfg.ball_pos_noise as f64;
        let valid: Vec<(Vec2, f32, f32)> = balls
            .iter()
            .filter(|b| b.confidence >= self.cfg.min_confidence)
            .map(|b| {
                (
                    Vec2::new(b.x * MM, b.y * MM),
                    b.z.unwrap_or(0.0) * MM,
                    b.confidence.clamp(0.05, 1.0),
                )
            })
            .filter(|(p, _, _)| self.in_field(p.x, p.y))
            .collect();
        self.stats.ignored_detections += (balls.len() - valid.len()) as u64;
        if valid.is_empty() {
            return;
        }
        // A new instant: the previous one is complete and goes to the kick detector.
        if !late {
            if let Some(s) = self.instant {
                if t > s.time + SAME_INSTANT {
                    self.flush_instant();
                }
            }
        }
        let lost = self
            .ball
            .is_none_or(|b| t - b.last_seen > self.cfg.ball_timeout);
        if lost {
            // Take the most confident detection.
            let best = valid.iter().max_by(|a, b| a.2.total_cmp(&b.2)).copied();
            if let Some((p, z, _)) = best {
                self.start_ball(p, z, t, meas);
            }
            return;
        }
        let Some(track) = self.ball else { return };
        let f = track.filter;
        let lag = (f.time() - t).max(0.0);
        let (pred, pred_vel, _) = f.predict_state(&self.ball_params, t.max(f.time()));
        let pred = if lag > 0.0 {
            pred - pred_vel * lag as f32
        } else {
            pred
        };
        let acc = self.ball_acc(pred, t);
        let s = f.kf.predicted_cov((t - f.time()).max(0.0), acc)[(0, 0)] + meas * meas;
        let gap = (t - track.last_seen).max(0.0);
        let floor = self.cfg.ball_gate_min as f64 + BALL_MAX_SPEED * gap;
        let nearest = valid
            .iter()
            .map(|&(p, z, c)| (p, z, c, (p - pred).norm_squared() as f64))
            .min_by(|a, b| a.3.total_cmp(&b.3));
        let Some((p, z, conf, e2)) = nearest else {
            return;
        };
        if !in_gate(e2, s, self.cfg.gate_sigmas as f64, floor) {
            self.stats.outliers += 1;
            self.ball_candidate(p, z, t, meas);
            return;
        }
        self.candidate = None;
        let r = meas * meas / conf as f64;
        let zz = [p.x as f64, p.y as f64];
        let Some(track) = self.ball.as_mut() else {
            return;
        };
        if lag > 0.0 {
            track.filter.kf.update_late(zz, r, lag);
            return;
        }
        // Remember the prediction for the kick detector before the first view of an instant.
        if self.instant.is_none_or(|s| t > s.time + SAME_INSTANT) {
            self.instant = Some(InstantSample {
                time: t,
                sum: Vec2::zeros(),
                weight: 0.0,
                z: 0.0,
                predicted_vel: pred_vel,
            });
        }
        let same_view = self
            .instant
            .is_some_and(|s| s.weight > 0.0 && ((s.sum / s.weight) - p).norm() < SAME_VIEW as f32);
        if let Some(s) = self.instant.as_mut() {
            if !same_view {
                s.sum += p * conf;
                s.weight += conf;
            }
            s.z = s.z.max(z);
        }
        let track = self.ball.as_mut().expect("checked above");
        if !same_view {
            track.filter.predict(&self.ball_params, t, acc);
            track.filter.kf.update(zz, r);
        }
        track.filter.z = z;
        track.last_seen = t;
    }

    fn start_ball(&mut self, p: Vec2, z: f32, t: f64, meas: f64) {
        let mut filter = BallFilter::new(p, t, meas);
        filter.z = z;
        self.ball = Some(BallTrack {
            filter,
            last_seen: t,
        });
        self.candidate = None;
        self.kick.reset();
        self.instant = Some(InstantSample {
            time: t,
            sum: p,
            weight: 1.0,
            z,
            predicted_vel: Vec2::zeros(),
        });
        self.stats.balls_started += 1;
    }

    /// A detection that does not fit the track: collect it, and move the track there once
    /// the track itself has gone unseen and the new place has been seen `reinit_after` times.
    fn ball_candidate(&mut self, p: Vec2, z: f32, t: f64, meas: f64) {
        let consistent = |c: &BallCandidate| {
            let dt = (t - c.last.0).max(0.0);
            ((p - c.last.1).norm() as f64) < self.cfg.ball_gate_min as f64 + BALL_MAX_SPEED * dt
        };
        match self.candidate {
            Some(c) if consistent(&c) => {
                if t > c.last.0 + SAME_INSTANT {
                    self.candidate = Some(BallCandidate {
                        last: (t, p),
                        count: c.count + 1,
                        ..c
                    });
                }
            }
            _ => {
                self.candidate = Some(BallCandidate {
                    first: (t, p),
                    last: (t, p),
                    count: 1,
                })
            }
        }
        let Some(c) = self.candidate else { return };
        let track_unseen = self.ball.is_none_or(|b| t - b.last_seen > 0.05);
        if c.count >= self.cfg.reinit_after && track_unseen {
            self.start_ball(p, z, t, meas);
            let dt = (c.last.0 - c.first.0) as f32;
            if dt > 0.0 {
                if let Some(b) = self.ball.as_mut() {
                    let v = (c.last.1 - c.first.1) / dt;
                    b.filter.kf.mean[0][1] = v.x as f64;
                    b.filter.kf.mean[1][1] = v.y as f64;
                }
            }
            self.stats.reinits += 1;
        }
    }

    /// The instant is complete: hand the merged sample to the kick detector.
    fn flush_instant(&mut self) {
        let Some(s) = self.instant.take() else { return };
        if s.weight <= 0.0 {
            return;
        }
        let sample = BallSample {
            time: s.time,
            pos: s.sum / s.weight,
            z: s.z,
        };
        let params = self.ball_params;
        let robots = self.robot_positions(s.time);
        let Some(fit) = self
            .kick
            .push(&params, sample, s.predicted_vel, || robots.clone())
        else {
            return;
        };
        self.stats.kicks += 1;
        let meas = self.cfg.ball_pos_noise as f64;
        if let Some(b) = self.ball.as_mut() {
            // Restart the filter from the fitted kick, at the filter's own time.
            let t = b.filter.time();
            let dt = (t - fit.event.time).max(0.0) as f32;
            let (p, v) = (fit.ball.pos(dt), fit.ball.vel(dt));
            let sliding = dt < fit.ball.switch_time();
            b.filter
                .restart(&params, p, v, t, sliding, fit.event.speed, meas);
        }
        self.kicks.push(fit.event);
    }

    fn expire(&mut self, t: f64) {
        let timeout = self.cfg.robot_timeout;
        for list in &mut self.robots {
            for slot in list.iter_mut() {
                if slot.is_some_and(|r| t - r.last_seen > timeout) {
                    *slot = None;
                }
            }
        }
        if self
            .ball
            .is_some_and(|b| t - b.last_seen > self.cfg.ball_timeout)
        {
            self.ball = None;
            self.kick.reset();
            self.instant = None;
        }
    }

    /// Kicks detected since the last call (vision frame; `KickEvent::in_frame` turns them).
    pub fn take_kicks(&mut self) -> Vec<KickEvent> {
        std::mem::take(&mut self.kicks)
    }

    /// The world at `now` on the receive clock, in `frame` (our colour and side).
    pub fn world(&self, now: f64, frame: &Frame) -> World {
        self.world_at(self.source_time(now), frame)
    }

    /// The world at source time `t` (s, the vision clock): predicted from the last detections,
    /// our robots along the commands we sent. Times before the newest detection give the
    /// filters' current state.
    pub fn world_at(&self, t: f64, frame: &Frame) -> World {
        let mut world = World::empty(self.field);
        world.time = t;
        for (i, list) in self.robots.iter().enumerate() {
            let color = team_of(i);
            let ours = frame.is_ours(color);
            for (id, slot) in list.iter().enumerate() {
                let Some(track) = slot else { continue };
                if t - track.last_seen > self.cfg.robot_timeout {
                    continue;
                }
                let key = RobotKey {
                    color,
                    id: id as u32,
                };
                let (pos, vel, angle, w) = self.extrapolate_robot(key, &track.filter, t);
                let robot = Robot {
                    id: id as u32,
                    pos: frame.pos_in(pos),
                    vel: frame.vel_in(vel),
                    orientation: frame.angle_in(angle),
                    angular_vel: w,
                };
                if ours {
                    world.ours.push(robot)
                } else {
                    world.theirs.push(robot)
                }
            }
        }
        world.ball = self
            .ball
            .filter(|b| t - b.last_seen <= self.cfg.ball_timeout)
            .map(|b| {
                let (p, v, sliding) = b.filter.predict_state(&self.ball_params, t);
                Ball {
                    pos: frame.pos_in(p),
                    vel: frame.vel_in(v),
                    z: b.filter.z,
                    sliding,
                }
            });
        world
    }

    /// A robot's state at `t`: constant velocity, or, for our robots with commands, velocity
    /// moving towards each command in turn at the robot's acceleration limits.
    fn extrapolate_robot(&self, key: RobotKey, f: &RobotFilter, t: f64) -> (Vec2, Vec2, f32, f32) {
        let e = f.estimate_at(t.max(f.time()));
        let base = f.estimate_at(f.time());
        let cmds = self
            .cfg
            .use_commands
            .then(|| self.commands.iter().find(|(k, _)| *k == key))
            .flatten()
            .map(|(_, l)| l);
        let Some(cmds) = cmds.filter(|l| !l.is_empty()) else {
            return (e.pos, e.vel, wrap_angle(e.angle as f32), e.angular_vel);
        };
        let t0 = f.time();
        if t <= t0 {
            return (e.pos, e.vel, wrap_angle(e.angle as f32), e.angular_vel);
        }
        let (amax, wmax) = (self.robot_cfg.acc_max, self.robot_cfg.acc_max_w);
        let (mut p, mut v) = (base.pos, base.vel);
        let (mut a, mut w) = (base.angle as f32, base.angular_vel);
        let mut step = |active: Option<&SentCommand>, dt: f32| match active {
            None => {
                p += v * dt;
                a += w * dt;
            }
            Some(c) => {
                (p, v) = approach(p, v, c.vel, amax, dt);
                (a, w) = approach_1d(a, w, c.angular, wmax, dt);
            }
        };
        // The command active at t0 is the last one sent before it; then each later one in turn.
        let mut active = cmds.iter().rev().find(|c| c.time <= t0);
        let mut now = t0;
        for c in cmds.iter().filter(|c| c.time > t0 && c.time < t) {
            step(active, (c.time - now) as f32);
            active = Some(c);
            now = c.time;
        }
        step(active, (t - now) as f32);
        (p, v, wrap_angle(a), w)
    }
}

/// Velocity moving from `v` to `target` at most `amax`, for `dt`: new position and velocity.
fn approach(p: Vec2, v: Vec2, target: Vec2, amax: f32, dt: f32) -> (Vec2, Vec2) {
    let dv = target - v;
    let n = dv.norm();
    let t_reach = if amax > 0.0 { n / amax } else { f32::INFINITY };
    if n < 1e-9 || t_reach <= 0.0 {
        return (p + v * dt, v);
    }
    let dir = dv / n;
    if dt <= t_reach {
        let v1 = v + dir * amax * dt;
        (p + (v + v1) * 0.5 * dt, v1)
    } else {
        let p1 = p + (v + target) * 0.5 * t_reach;
        (p1 + target * (dt - t_reach), target)
    }
}

fn approach_1d(a: f32, w: f32, target: f32, amax: f32, dt: f32) -> (f32, f32) {
    let (p, v) = approach(
        Vec2::new(a, 0.0),
        Vec2::new(w, 0.0),
        Vec2::new(target, 0.0),
        amax,
        dt,
    );
    (p.x, v.x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::command::RobotCommand;
    use crate::proto::SslDetectionRobot;

    fn robot(id: u32, x_mm: f32, y_mm: f32, o: f32) -> SslDetectionRobot {
        SslDetectionRobot {
            confidence: 0.9,
            robot_id: Some(id),
            x: x_mm,
            y: y_mm,
            orientation: Some(o),
            pixel_x: 0.0,
            pixel_y: 0.0,
            height: None,
        }
    }

    fn frame(n: u32, t: f64, cam: u32, blue: Vec<SslDetectionRobot>) -> SslDetectionFrame {
        SslDetectionFrame {
            frame_number: n,
            t_capture: t,
            t_sent: t,
            camera_id: cam,
            robots_blue: blue,
            ..Default::default()
        }
    }

    #[test]
    fn robot_moving_is_tracked_and_duplicates_are_dropped() {
        let mut tr = Tracker::new(&Config::default());
        for k in 0..120 {
            let t = k as f64 / 60.0;
            let f = frame(k, t, 0, vec![robot(3, 1000.0 * t as f32, 0.0, 0.0)]);
            tr.push_detection(&f, t);
            tr.push_detection(&f, t + 0.001); // a duplicate datagram
        }
        assert_eq!(tr.stats().duplicates, 120);
        let w = tr.world_at(119.0 / 60.0, &Frame::new(TeamColor::Blue, false));
        let r = w.our_robot(3).unwrap();
        assert!((r.vel.x - 1.0).abs() < 0.02, "{:?}", r.vel);
        let flipped = tr.world_at(119.0 / 60.0, &Frame::new(TeamColor::Yellow, true));
        assert!((flipped.their_robot(3).unwrap().vel.x + 1.0).abs() < 0.02);
    }

    #[test]
    fn commands_steer_our_prediction() {
        let mut tr = Tracker::new(&Config::default());
        for k in 0..30 {
            let t = k as f64 / 60.0;
            let mut f = frame(k, t, 0, vec![robot(1, 0.0, 0.0, 0.0)]);
            f.robots_yellow = vec![robot(1, 1000.0, 0.0, 0.0)];
            tr.push_detection(&f, t);
        }
        let t_last = 29.0 / 60.0;
        let frame_ours = Frame::new(TeamColor::Blue, false);
        let plain = tr.world_at(t_last + 0.1, &frame_ours);
        assert!(plain.our_robot(1).unwrap().pos.norm() < 0.01);
        let cmd = Commands {
            robots: vec![RobotCommand {
                vel: Vec2::new(1.0, 0.0),
                ..RobotCommand::stop(1)
            }],
        };
        tr.set_commands(&cmd, t_last, &frame_ours);
        let w = tr.world_at(t_last + 0.1, &frame_ours);
        let r = w.our_robot(1).unwrap();
        // robot.acc_max (4 m/s²) for 0.1 s: 0.4 m/s, 2 cm.
        let a = Config::default().robot.acc_max;
        assert_eq!(a, 4.0);
        assert!((r.vel.x - a * 0.1).abs() < 0.01, "{:?}", r.vel);
        assert!((r.pos.x - 0.5 * a * 0.01).abs() < 0.002, "{:?}", r.pos);
        // Their robot with the same id is not affected.
        assert!(w.their_robot(1).unwrap().vel.norm() < 0.01);
    }

    #[test]
    fn outside_the_field_and_low_confidence_are_ignored() {
        let mut tr = Tracker::new(&Config::default());
        let mut far = robot(2, 9000.0, 0.0, 0.0);
        let mut weak = robot(4, 0.0, 0.0, 0.0);
        weak.confidence = 0.01;
        far.confidence = 1.0;
        tr.push_detection(&frame(1, 0.0, 0, vec![far, weak]), 0.0);
        let w = tr.world_at(0.0, &Frame::new(TeamColor::Blue, false));
        assert!(w.ours.is_empty());
        assert_eq!(tr.stats().ignored_detections, 2);
    }
}
