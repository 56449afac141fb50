//! Kick detection: the ball leaves a robot.
//!
//! A kick shows up as a ball velocity that the ball model did not predict. The detector sees
//! one merged ball sample per camera instant. When the velocity between two samples differs
//! from the filter's prediction by more than `kick_dv`, it remembers the last sample before
//! as the origin and collects `kick_fit_samples` samples after it; then it fits the two-phase
//! model (a freshly kicked ball: slide, then roll) to them. A fit that explains the samples
//! within `kick_fit_tolerance` is a kick: its start speed, direction and time come from the
//! fit, and the kicker is the robot nearest to where the ball left. A fit that does not is
//! noise and is forgotten. The tracker restarts its ball filter from a confirmed fit, so the
//! slide phase right after the kick is predicted instead of lagged.

use crate::config::{TeamColor, TrackerConfig};
use crate::geometry::Vec2;
use crate::physics::{BallParams, StraightBall};
use crate::world::frame::Frame;

/// A robot, by colour and id.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct RobotKey {
    pub color: TeamColor,
    pub id: u32,
}

/// One detected kick, in the vision frame (SI) unless turned with `in_frame`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct KickEvent {
    /// When the ball left (s, vision source clock).
    pub time: f64,
    /// The robot nearest to where the ball left, if one was within reach.
    pub kicker: Option<RobotKey>,
    /// Where the ball left (m).
    pub pos: Vec2,
    /// Ball velocity as it left (m/s).
    pub vel: Vec2,
    /// |vel| (m/s).
    pub speed: f32,
    /// Direction of `vel` (rad).
    pub direction: f32,
    /// The ball was seen above `tracker.chip_min_height` after the kick.
    pub chip: bool,
    /// RMS distance between the fitted model and the samples (m).
    pub fit_rms: f32,
}

impl KickEvent {
    /// The same kick in a normalized frame.
    pub fn in_frame(&self, frame: &Frame) -> KickEvent {
        let vel = frame.vel_in(self.vel);
        KickEvent {
            pos: frame.pos_in(self.pos),
            vel,
            direction: vel.y.atan2(vel.x),
            ..*self
        }
    }
}

/// One merged ball observation (all cameras of one instant).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallSample {
    pub time: f64,
    pub pos: Vec2,
    pub z: f32,
}

#[derive(Clone, Debug)]
struct Pending {
    origin: BallSample,
    /// Velocity the filter predicted for the first sample after the origin.
    predicted_vel: Vec2,
    post: Vec<BallSample>,
    kicker: Option<(RobotKey, f32)>,
}

/// A confirmed kick and the model to restart the ball filter from.
#[derive(Clone, Copy, Debug)]
pub struct KickFit {
    pub event: KickEvent,
    /// The fitted ball, from the kick on (t = 0 at `event.time`).
    pub ball: StraightBall,
}

/// The kick detector's state between samples.
#[derive(Clone, Debug)]
pub struct KickDetector {
    kick_dv: f32,
    robot_distance: f32,
    fit_samples: usize,
    fit_tolerance: f32,
    chip_height: f32,
    last: Option<BallSample>,
    pending: Option<Pending>,
}

/// Longest gap between samples over which a velocity is still measured (s).
const MAX_GAP: f64 = 0.1;

impl KickDetector {
    pub fn new(cfg: &TrackerConfig) -> Self {
        Self {
            kick_dv: cfg.kick_dv,
            robot_distance: cfg.kick_robot_distance,
            fit_samples: cfg.kick_fit_samples as usize,
            fit_tolerance: cfg.kick_fit_tolerance,
            chip_height: cfg.chip_min_height,
            last: None,
            pending: None,
        }
    }

    /// Forgets everything (ball lost or re-acquired elsewhere).
    pub fn reset(&mut self) {
        self.last = None;
        self.pending = None;
    }

    /// Whether samples are being collected for a possible kick.
    pub fn is_pending(&self) -> bool {
        self.pending.is_some()
    }

    /// Takes the next merged sample. `predicted_vel`: the filter's velocity predicted for this
    /// sample's time before it saw it. `robots`: where every robot is now (vision frame).
    pub fn push(
        &mut self,
        params: &BallParams,
        sample: BallSample,
        predicted_vel: Vec2,
        robots: impl Fn() -> Vec<(RobotKey, Vec2)>,
    ) -> Option<KickFit> {
        let last = self.last.replace(sample);
        if let Some(p) = self.pending.as_mut() {
            p.post.push(sample);
            if p.post.len() >= self.fit_samples {
                let p = self.pending.take()?;
                return self.confirm(params, &p);
            }
            return None;
        }
        let last = last?;
        let dt = sample.time - last.time;
        if !(dt > 1e-4 && dt <= MAX_GAP) {
            return None;
        }
        let v = (sample.pos - last.pos) / dt as f32;
        if (v - predicted_vel).norm() <= self.kick_dv {
            return None;
        }
        let kicker = robots()
            .into_iter()
            .map(|(k, p)| (k, (p - last.pos).norm()))
            .filter(|(_, d)| *d <= self.robot_distance)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        self.pending = Some(Pending {
            origin: last,
            predicted_vel,
            post: vec![sample],
            kicker,
        });
        None
    }

    fn confirm(&self, params: &BallParams, p: &Pending) -> Option<KickFit> {
        let t1 = p.post[0].time;
        let (a, v) = fit_kicked(params, &p.post, t1)?;
        // Residual of the fitted model.
        let model = StraightBall::kicked(params, a, v);
        let sq: f32 = p
            .post
            .iter()
            .map(|s| (model.pos((s.time - t1) as f32) - s.pos).norm_squared())
            .sum();
        let rms = (sq / p.post.len() as f32).sqrt();
        if !(rms.is_finite() && rms <= self.fit_tolerance) {
            return None;
        }
        if (v - p.predicted_vel).norm() <= self.kick_dv {
            return None;
        }
        // When the ball left: where the path before (origin, moving at the predicted velocity)
        // and the fitted path after meet, between the origin sample and the first one after.
        let t0 = p.origin.time;
        let u = p.predicted_vel;
        let d = (p.origin.pos - u * t0 as f32) - (a - v * t1 as f32);
        let w = u - v;
        let tk = if w.norm_squared() > 1e-9 {
            (-(d.dot(&w)) / w.norm_squared()) as f64
        } else {
            t0
        };
        let tk = tk.clamp(t0, t1);
        let back = (t1 - tk) as f32;
        let speed_at_t1 = v.norm();
        let dir = v / speed_at_t1.max(1e-6);
        // Back along the slide: faster and a little behind the first sample.
        let speed = speed_at_t1 + params.acc_slide * back;
        let pos = a - dir * (speed_at_t1 * back + 0.5 * params.acc_slide * back * back);
        let vel = dir * speed;
        let chip = p.post.iter().any(|s| s.z > self.chip_height);
        let event = KickEvent {
            time: tk,
            kicker: p.kicker.map(|(k, _)| k),
            pos,
            vel,
            speed,
            direction: vel.y.atan2(vel.x),
            chip,
            fit_rms: rms,
        };
        Some(KickFit {
            event,
            ball: StraightBall::kicked(params, pos, vel),
        })
    }
}

/// Fits a freshly kicked two-phase ball to `samples`: position and velocity at time `t1`.
/// The deceleration makes the model nonlinear in the velocity; a few rounds of "subtract the
/// model's deceleration, fit a line" converge because that term depends on the velocity only
/// weakly.
fn fit_kicked(params: &BallParams, samples: &[BallSample], t1: f64) -> Option<(Vec2, Vec2)> {
    if samples.len() < 2 {
        return None;
    }
    let mut correction = vec![Vec2::zeros(); samples.len()];
    let mut a = Vec2::zeros();
    let mut v = Vec2::zeros();
    for _ in 0..4 {
        let n = samples.len() as f32;
        let (mut st, mut stt) = (0.0f32, 0.0f32);
        let (mut sp, mut stp) = (Vec2::zeros(), Vec2::zeros());
        for (s, c) in samples.iter().zip(&correction) {
            let t = (s.time - t1) as f32;
            let y = s.pos - c;
            st += t;
            stt += t * t;
            sp += y;
            stp += y * t;
        }
        let den = n * stt - st * st;
        if den.abs() < 1e-12 {
            return None;
        }
        v = (stp * n - sp * st) / den;
        a = (sp - v * st) / n;
        // The model's departure from the straight line a + v t.
        let model = StraightBall::kicked(params, a, v);
        for (s, c) in samples.iter().zip(correction.iter_mut()) {
            let t = (s.time - t1) as f32;
            *c = model.pos(t) - (a + v * t);
        }
    }
    (a.x.is_finite() && v.x.is_finite() && a.y.is_finite() && v.y.is_finite()).then_some((a, v))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples_of(ball: &StraightBall, t0: f64, n: usize) -> Vec<BallSample> {
        (0..n)
            .map(|k| {
                let t = k as f32 / 60.0;
                BallSample {
                    time: t0 + t as f64,
                    pos: ball.pos(t),
                    z: 0.0,
                }
            })
            .collect()
    }

    #[test]
    fn fit_recovers_a_kick() {
        let params = BallParams::default();
        let truth = StraightBall::kicked(&params, Vec2::new(1.0, 2.0), Vec2::new(2.0, -1.5));
        let s = samples_of(&truth, 10.0, 5);
        let (a, v) = fit_kicked(&params, &s, 10.0).unwrap();
        assert!((a - Vec2::new(1.0, 2.0)).norm() < 1e-4, "{a:?}");
        assert!((v - Vec2::new(2.0, -1.5)).norm() < 1e-3, "{v:?}");
    }

    #[test]
    fn detects_a_kick_from_rest_with_its_kicker() {
        let params = BallParams::default();
        let mut det = KickDetector::new(&TrackerConfig::default());
        let origin = Vec2::new(0.0, 0.0);
        let kicker = RobotKey {
            color: TeamColor::Yellow,
            id: 4,
        };
        let robots = || {
            vec![
                (kicker, Vec2::new(-0.09, 0.0)),
                (
                    RobotKey {
                        color: TeamColor::Blue,
                        id: 1,
                    },
                    Vec2::new(2.0, 0.0),
                ),
            ]
        };
        for k in 0..10 {
            let s = BallSample {
                time: k as f64 / 60.0,
                pos: origin,
                z: 0.0,
            };
            assert!(det.push(&params, s, Vec2::zeros(), robots).is_none());
        }
        // Kicked at t = 9.5/60 with 4 m/s along +x.
        let tk = 9.5 / 60.0;
        let ball = StraightBall::kicked(&params, origin, Vec2::new(4.0, 0.0));
        let mut found = None;
        for k in 10..20 {
            let t = k as f64 / 60.0;
            let s = BallSample {
                time: t,
                pos: ball.pos((t - tk) as f32),
                z: 0.0,
            };
            // What a filter would predict: at rest before the kick is known, the kick after.
            let predicted = if found.is_some() {
                ball.vel((t - tk) as f32)
            } else {
                Vec2::zeros()
            };
            if let Some(f) = det.push(&params, s, predicted, robots) {
                assert!(found.is_none(), "one kick, detected once");
                found = Some(f);
            }
        }
        let f = found.expect("kick detected");
        assert_eq!(f.event.kicker, Some(kicker));
        assert!((f.event.speed - 4.0).abs() < 0.05, "{}", f.event.speed);
        assert!((f.event.time - tk).abs() < 0.005, "{}", f.event.time);
        assert!(f.event.direction.abs() < 0.01);
    }

    #[test]
    fn noise_alone_is_not_a_kick() {
        use rand::{Rng, SeedableRng};
        use rand_distr_free::gauss;
        let params = BallParams::default();
        let mut det = KickDetector::new(&TrackerConfig::default());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut kicks = 0;
        for k in 0..3000 {
            let p = Vec2::new(gauss(&mut rng) * 0.004, gauss(&mut rng) * 0.004);
            let s = BallSample {
                time: k as f64 / 60.0,
                pos: p,
                z: 0.0,
            };
            kicks += det.push(&params, s, Vec2::zeros(), Vec::new).is_some() as u32;
            let _ = rng.random::<u8>();
        }
        assert_eq!(kicks, 0);
    }

    /// Box–Muller without another dependency.
    mod rand_distr_free {
        use rand::Rng;
        pub fn gauss(rng: &mut impl Rng) -> f32 {
            let u1: f32 = rng.random_range(1e-7..1.0);
            let u2: f32 = rng.random();
            (-2.0 * u1.ln()).sqrt() * (std::f32::consts::TAU * u2).cos()
        }
    }
}
