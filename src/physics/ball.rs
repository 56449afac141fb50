//! Ball models: the two-phase straight ball and the chip ball with fixed-loss hops.
//!
//! Conventions: time `t` is seconds since the kick (negative `t` is treated as 0), positions are
//! the ball centre on the ground plane, accelerations are stored as positive magnitudes.

use super::Vec2;
use serde::{Deserialize, Serialize};

/// Upper bound on the number of hops a [`ChipBall`] models before it is forced to roll.
///
/// With grSim's damping (z 0.42) a 10 m/s chip makes about 4 hops above 1 cm; the cap only
/// matters for absurd parameters and keeps [`ChipBall`] `Copy` and allocation-free.
pub const MAX_HOPS: usize = 8;

/// Ball model parameters. `Default` = values fitted to grSim (see `shared/protocols.md`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallParams {
    /// Deceleration magnitude while the ball slides (m/s²).
    pub acc_slide: f32,
    /// Deceleration magnitude while the ball rolls (m/s²).
    pub acc_roll: f32,
    /// The ball switches from sliding to rolling at `k_switch` × its kick speed.
    pub k_switch: f32,
    /// grSim stops the ball dead below this speed (m/s).
    pub stop_speed: f32,
    /// Chip kick parameters.
    pub chip: ChipParams,
}

/// Chip kick parameters (fixed-loss hop model, as in SSL_GeometryModels' `chip_fixed_loss`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChipParams {
    /// Elevation of the kick (degrees above the ground).
    pub angle_deg: f32,
    /// Vertical speed kept at each landing.
    pub damping_z: f32,
    /// Horizontal speed kept at the first landing.
    pub damping_xy_first_hop: f32,
    /// Horizontal speed kept at every later landing.
    pub damping_xy_other_hops: f32,
    /// A hop whose apex would be lower than this (m) is not modelled: the ball just rolls.
    pub min_hop_height: f32,
    /// Gravity (m/s²).
    pub gravity: f32,
}

impl ChipParams {
    /// (cos, sin) of the chip angle: a kick's horizontal and vertical share of its speed.
    pub fn launch(&self) -> (f32, f32) {
        let angle = self.angle_deg.to_radians();
        (angle.cos(), angle.sin())
    }
}

impl Default for BallParams {
    fn default() -> Self {
        Self {
            acc_slide: 10.3,
            acc_roll: 0.70,
            k_switch: 5.0 / 7.0,
            stop_speed: 0.01,
            chip: ChipParams::default(),
        }
    }
}

impl Default for ChipParams {
    fn default() -> Self {
        // grSim advertises chip_fixed_loss = 0.6 / 0.96 / 0.42 (first / other / z).
        Self {
            angle_deg: 45.0,
            damping_z: 0.42,
            damping_xy_first_hop: 0.6,
            damping_xy_other_hops: 0.96,
            min_hop_height: 0.01,
            gravity: 9.81,
        }
    }
}

/// Checks `value` against `ok`, naming the field when it fails.
fn check(name: &str, value: f32, ok: bool, want: &str) -> Result<(), String> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(format!("{name} = {value}: must be {want}"))
    }
}

impl BallParams {
    /// Checks every field; the error names the first bad field (e.g. `ball.acc_roll = -1: ...`).
    ///
    /// The models divide by the accelerations and loop over hops, so they assume valid parameters:
    /// whatever comes from a file or the command line must pass through here first.
    pub fn validate(&self) -> Result<(), String> {
        check("acc_slide", self.acc_slide, self.acc_slide > 0.0, "> 0")?;
        check("acc_roll", self.acc_roll, self.acc_roll > 0.0, "> 0")?;
        let k = self.k_switch;
        check("k_switch", k, (0.0..=1.0).contains(&k), "in [0, 1]")?;
        let s = self.stop_speed;
        check("stop_speed", s, s >= 0.0, ">= 0")?;
        self.chip.validate().map_err(|e| format!("chip.{e}"))
    }

    /// Applies SSL_GeometryModels' `straight_two_phase` values.
    ///
    /// The league sends signed accelerations (m/s², negative: e.g. −14 / −0.7 / 0.7); only their
    /// magnitude is kept. Whether to use them at all is the configuration's decision.
    pub fn with_straight_two_phase(mut self, acc_slide: f32, acc_roll: f32, k_switch: f32) -> Self {
        self.acc_slide = acc_slide.abs();
        self.acc_roll = acc_roll.abs();
        self.k_switch = k_switch;
        self
    }

    /// Applies SSL_GeometryModels' `chip_fixed_loss` values (first hop, other hops, z).
    pub fn with_chip_fixed_loss(
        mut self,
        damping_xy_first_hop: f32,
        damping_xy_other_hops: f32,
        damping_z: f32,
    ) -> Self {
        self.chip.damping_xy_first_hop = damping_xy_first_hop;
        self.chip.damping_xy_other_hops = damping_xy_other_hops;
        self.chip.damping_z = damping_z;
        self
    }

    /// Applies both optional parts of SSL_GeometryModels, then validates the result.
    ///
    /// `straight` = (acc_slide, acc_roll, k_switch), `chip` = (first hop, other hops, z).
    pub fn with_geometry_models(
        self,
        straight: Option<(f32, f32, f32)>,
        chip: Option<(f32, f32, f32)>,
    ) -> Result<Self, String> {
        let mut p = self;
        if let Some((s, r, k)) = straight {
            p = p.with_straight_two_phase(s, r, k);
        }
        if let Some((f, o, z)) = chip {
            p = p.with_chip_fixed_loss(f, o, z);
        }
        p.validate().map(|()| p)
    }
}

impl ChipParams {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), String> {
        let a = self.angle_deg;
        check("angle_deg", a, a > 0.0 && a < 90.0, "in (0, 90)")?;
        let z = self.damping_z;
        check("damping_z", z, (0.0..1.0).contains(&z), "in [0, 1)")?;
        let f = self.damping_xy_first_hop;
        check(
            "damping_xy_first_hop",
            f,
            (0.0..=1.0).contains(&f),
            "in [0, 1]",
        )?;
        let o = self.damping_xy_other_hops;
        check(
            "damping_xy_other_hops",
            o,
            (0.0..=1.0).contains(&o),
            "in [0, 1]",
        )?;
        let h = self.min_hop_height;
        check("min_hop_height", h, h > 0.0, "> 0")?;
        check("gravity", self.gravity, self.gravity > 0.0, "> 0")
    }
}

/// A ball on the ground: slides at `acc_slide` down to its switch speed, then rolls at `acc_roll`
/// until it falls below `stop_speed`, where it stops dead (as grSim does).
///
/// Everything is precomputed at construction so that `pos`/`vel` are a handful of clamps and
/// multiply-adds with no branches on the phase (the shader evaluates the same expressions).
#[derive(Clone, Copy, Debug)]
pub struct StraightBall {
    p0: Vec2,
    /// Unit direction of motion (x axis for a ball at rest).
    dir: Vec2,
    /// Start speed.
    v0: f32,
    /// Speed at the slide → roll switch, in [stop speed, v0].
    vs: f32,
    acc_slide: f32,
    acc_roll: f32,
    /// Duration of the slide phase.
    t_slide: f32,
    /// Duration of the roll phase.
    t_roll: f32,
    d_slide: f32,
    d_roll: f32,
}

impl StraightBall {
    /// A freshly kicked ball: slides until `k_switch` × |v0|, then rolls.
    pub fn kicked(params: &BallParams, p0: Vec2, v0: Vec2) -> Self {
        Self::with_switch_speed(params, p0, v0, params.k_switch * v0.norm())
    }

    /// The model of a ball the tracker sees at `p0` with `v0`: still sliding (just kicked) it
    /// slides on, else it already rolls.
    pub fn tracked(params: &BallParams, p0: Vec2, v0: Vec2, sliding: bool) -> Self {
        if sliding {
            Self::kicked(params, p0, v0)
        } else {
            Self::with_switch_speed(params, p0, v0, v0.norm())
        }
    }

    /// A ball that switches to rolling at `switch_speed` (clamped to [0, |v0|]).
    ///
    /// The tracker uses this for a ball seen already rolling: `switch_speed = |v0|`.
    pub fn with_switch_speed(params: &BallParams, p0: Vec2, v0: Vec2, switch_speed: f32) -> Self {
        let speed = v0.norm();
        let dir = if speed > 0.0 {
            v0 / speed
        } else {
            Vec2::new(1.0, 0.0)
        };
        Self::along(params, p0, dir, speed, switch_speed)
    }

    /// A ball moving along the unit vector `dir` at `speed` that switches to rolling at
    /// `switch_speed`: [`Self::with_switch_speed`] given direction and speed rather than
    /// their product. Kicks are built this way, so that the distance travelled depends on the
    /// kick speed alone, not on the rounding of |dir · speed| (the sweep shares one distance
    /// table among all directions of a speed).
    pub fn along(params: &BallParams, p0: Vec2, dir: Vec2, speed: f32, switch_speed: f32) -> Self {
        let stop = params.stop_speed;
        // A ball slower than the stop speed is at rest: both phases collapse to zero length.
        let v0s = if speed > stop { speed } else { stop };
        let vs = switch_speed.clamp(stop, v0s);
        let (a_s, a_r) = (params.acc_slide, params.acc_roll);
        Self {
            p0,
            dir,
            v0: v0s,
            vs,
            acc_slide: a_s,
            acc_roll: a_r,
            t_slide: (v0s - vs) / a_s,
            t_roll: (vs - stop) / a_r,
            d_slide: (v0s * v0s - vs * vs) / (2.0 * a_s),
            d_roll: (vs * vs - stop * stop) / (2.0 * a_r),
        }
    }

    /// Times spent in the slide and roll phases by time `t`.
    #[inline]
    fn phase_times(&self, t: f32) -> (f32, f32) {
        let t1 = t.clamp(0.0, self.t_slide);
        let t2 = (t - self.t_slide).clamp(0.0, self.t_roll);
        (t1, t2)
    }

    /// Distance travelled by time `t` (m).
    #[inline]
    pub fn distance(&self, t: f32) -> f32 {
        let (t1, t2) = self.phase_times(t);
        t1 * (self.v0 - 0.5 * self.acc_slide * t1) + t2 * (self.vs - 0.5 * self.acc_roll * t2)
    }

    /// Speed at time `t` (0 once stopped).
    #[inline]
    pub fn speed(&self, t: f32) -> f32 {
        if t >= self.stop_time() {
            return 0.0;
        }
        let (t1, t2) = self.phase_times(t);
        self.v0 - self.acc_slide * t1 - self.acc_roll * t2
    }

    /// Position at time `t`.
    #[inline]
    pub fn pos(&self, t: f32) -> Vec2 {
        self.p0 + self.dir * self.distance(t)
    }

    /// Velocity at time `t`.
    #[inline]
    pub fn vel(&self, t: f32) -> Vec2 {
        self.dir * self.speed(t)
    }

    /// Start position.
    pub fn start_pos(&self) -> Vec2 {
        self.p0
    }

    /// Unit direction of motion (+x for a ball at rest).
    pub fn dir(&self) -> Vec2 {
        self.dir
    }

    /// Speed at the slide → roll switch.
    pub fn switch_speed(&self) -> f32 {
        self.vs
    }

    /// Time of the slide → roll switch.
    pub fn switch_time(&self) -> f32 {
        self.t_slide
    }

    /// Time at which the ball stops (0 for a ball at rest).
    pub fn stop_time(&self) -> f32 {
        self.t_slide + self.t_roll
    }

    /// Total distance travelled.
    pub fn stop_distance(&self) -> f32 {
        self.d_slide + self.d_roll
    }

    /// Where the ball stops.
    pub fn stop_pos(&self) -> Vec2 {
        self.p0 + self.dir * self.stop_distance()
    }

    /// When the ball has travelled `d` metres; `None` if it stops before (d ≤ 0 gives 0).
    pub fn time_to_distance(&self, d: f32) -> Option<f32> {
        if d <= 0.0 {
            return Some(0.0);
        }
        if d > self.stop_distance() {
            return None;
        }
        // Roots written as 2d / (v + sqrt(v² − 2ad)): no cancellation, no division by a.
        if d <= self.d_slide {
            let disc = (self.v0 * self.v0 - 2.0 * self.acc_slide * d).max(0.0);
            return Some(2.0 * d / (self.v0 + disc.sqrt()));
        }
        let dd = d - self.d_slide;
        let disc = (self.vs * self.vs - 2.0 * self.acc_roll * dd).max(0.0);
        let denom = (self.vs + disc.sqrt()).max(f32::MIN_POSITIVE);
        Some((self.t_slide + 2.0 * dd / denom).min(self.stop_time()))
    }
}

/// A landing of a chip ball.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hop {
    /// Time of the landing since the kick (s).
    pub time: f32,
    /// Where the ball lands.
    pub point: Vec2,
}

/// A chipped ball: parabolic hops that lose a fixed fraction of their speed at each landing, then
/// a rolling [`StraightBall`] once a hop would stay below `min_hop_height`.
///
/// Air drag and spin are ignored (as grSim's advertised model does).
#[derive(Clone, Copy, Debug)]
pub struct ChipBall {
    dir: Vec2,
    gravity: f32,
    n_hops: usize,
    /// Per hop: start time, start point, horizontal speed, vertical speed at take-off.
    hop_t: [f32; MAX_HOPS],
    hop_p: [Vec2; MAX_HOPS],
    hop_vxy: [f32; MAX_HOPS],
    hop_vz: [f32; MAX_HOPS],
    roll_t: f32,
    roll: StraightBall,
}

impl ChipBall {
    /// A ball chipped from `p0` along the unit vector `dir` with `speed` along the chip angle.
    pub fn kicked(params: &BallParams, p0: Vec2, dir: Vec2, speed: f32) -> Self {
        Self::kicked_with(params, p0, dir, speed, params.chip.launch())
    }

    /// [`Self::kicked`] with the chip angle's (cos, sin) given ([`ChipParams::launch`]): the
    /// same ball, bit for bit, without the trigonometry, for callers that kick many balls.
    pub fn kicked_with(
        params: &BallParams,
        p0: Vec2,
        dir: Vec2,
        speed: f32,
        (cos, sin): (f32, f32),
    ) -> Self {
        let c = &params.chip;
        let g = c.gravity;
        let (mut vxy, mut vz) = (speed * cos, speed * sin);
        let mut ball = Self {
            dir,
            gravity: g,
            n_hops: 0,
            hop_t: [0.0; MAX_HOPS],
            hop_p: [p0; MAX_HOPS],
            hop_vxy: [0.0; MAX_HOPS],
            hop_vz: [0.0; MAX_HOPS],
            roll_t: 0.0,
            roll: StraightBall::with_switch_speed(params, p0, Vec2::zeros(), 0.0),
        };
        let (mut t, mut p) = (0.0, p0);
        while ball.n_hops < MAX_HOPS && vz * vz / (2.0 * g) >= c.min_hop_height {
            let i = ball.n_hops;
            let flight = 2.0 * vz / g;
            ball.hop_t[i] = t;
            ball.hop_p[i] = p;
            ball.hop_vxy[i] = vxy;
            ball.hop_vz[i] = vz;
            t += flight;
            p += dir * (vxy * flight);
            vz *= c.damping_z;
            vxy *= if i == 0 {
                c.damping_xy_first_hop
            } else {
                c.damping_xy_other_hops
            };
            ball.n_hops += 1;
        }
        ball.roll_t = t;
        // Once on the ground the ball is already rolling: switch speed = its speed.
        ball.roll = StraightBall::along(params, p, dir, vxy, vxy);
        ball
    }

    /// The hop in flight at time `t`, if any.
    #[inline]
    fn hop_at(&self, t: f32) -> Option<usize> {
        if t >= self.roll_t {
            return None;
        }
        (0..self.n_hops).rev().find(|&i| t >= self.hop_t[i])
    }

    /// Ground position and height at time `t`.
    pub fn pos3(&self, t: f32) -> (Vec2, f32) {
        let t = t.max(0.0);
        match self.hop_at(t) {
            Some(i) => {
                let tau = t - self.hop_t[i];
                let z = tau * (self.hop_vz[i] - 0.5 * self.gravity * tau);
                (
                    self.hop_p[i] + self.dir * (self.hop_vxy[i] * tau),
                    z.max(0.0),
                )
            }
            None => (self.roll.pos(t - self.roll_t), 0.0),
        }
    }

    /// Horizontal velocity at time `t`.
    pub fn vel(&self, t: f32) -> Vec2 {
        match self.hop_at(t.max(0.0)) {
            Some(i) => self.dir * self.hop_vxy[i],
            None => self.roll.vel(t - self.roll_t),
        }
    }

    /// Number of modelled hops (0 when the chip is too flat: the ball just rolls).
    pub fn n_hops(&self) -> usize {
        self.n_hops
    }

    /// Landing `i` (0-based); a landing that does not exist is the roll start.
    fn landing(&self, i: usize) -> Hop {
        if i + 1 < self.n_hops {
            Hop {
                time: self.hop_t[i + 1],
                point: self.hop_p[i + 1],
            }
        } else {
            Hop {
                time: self.roll_t,
                point: self.roll.start_pos(),
            }
        }
    }

    /// The first two landings. Where the ball makes fewer than two hops, the missing landings
    /// are the point and time where it starts to roll.
    pub fn hops(&self) -> [Hop; 2] {
        [self.landing(0), self.landing(1)]
    }

    /// Whether the ball is at or below `height` at time `t` (a robot of that height, e.g. 0.15 m,
    /// can touch it).
    pub fn is_below(&self, t: f32, height: f32) -> bool {
        self.pos3(t).1 <= height
    }

    /// When the ball stops hopping and starts to roll.
    pub fn roll_start_time(&self) -> f32 {
        self.roll_t
    }

    /// When the ball comes to rest.
    pub fn stop_time(&self) -> f32 {
        self.roll_t + self.roll.stop_time()
    }

    /// Where the ball comes to rest.
    pub fn stop_pos(&self) -> Vec2 {
        self.roll.stop_pos()
    }

    /// The rolling phase after the last hop (its time 0 is [`Self::roll_start_time`]).
    pub fn roll(&self) -> &StraightBall {
        &self.roll
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fitted model's closed form: d = (v0² − vs²)/(2 a_s) + vs²/(2 a_r); the time ends
    /// where grSim stops the ball dead (at `stop_speed`, 14 ms early at 0.7 m/s²: 1.4 % at 1 m/s).
    fn closed_form(v0: f32) -> (f32, f32) {
        let p = BallParams::default();
        let vs = p.k_switch * v0;
        let d = (v0 * v0 - vs * vs) / (2.0 * p.acc_slide) + vs * vs / (2.0 * p.acc_roll);
        let t = (v0 - vs) / p.acc_slide + (vs - p.stop_speed) / p.acc_roll;
        (d, t)
    }

    #[test]
    fn stop_distance_and_time_match_the_fitted_closed_form() {
        let p = BallParams::default();
        for v0 in [1.0, 2.0, 4.0] {
            let b = StraightBall::kicked(&p, Vec2::zeros(), Vec2::new(v0, 0.0));
            let (d, t) = closed_form(v0);
            assert!(
                (b.stop_distance() / d - 1.0).abs() < 0.01,
                "{v0}: {}",
                b.stop_distance()
            );
            assert!(
                (b.stop_time() / t - 1.0).abs() < 0.01,
                "{v0}: {}",
                b.stop_time()
            );
            assert!((b.pos(b.stop_time() + 1.0).x - b.stop_distance()).abs() < 1e-5);
        }
    }

    #[test]
    fn velocity_is_continuous_at_the_switch() {
        let p = BallParams::default();
        let b = StraightBall::kicked(&p, Vec2::zeros(), Vec2::new(3.0, 1.0));
        let ts = b.switch_time();
        let (before, after) = (b.speed(ts - 1e-4), b.speed(ts + 1e-4));
        assert!((before - after).abs() < 2e-3);
        assert!((b.speed(ts) - p.k_switch * 10f32.sqrt()).abs() < 1e-4);
    }

    #[test]
    fn time_to_distance_inverts_distance() {
        let p = BallParams::default();
        let b = StraightBall::kicked(&p, Vec2::zeros(), Vec2::new(0.0, -4.0));
        for i in 0..=100 {
            let t = b.stop_time() * i as f32 / 100.0;
            let d = b.distance(t);
            let back = b.time_to_distance(d).unwrap();
            assert!((b.distance(back) - d).abs() < 1e-4, "t {t} back {back}");
        }
        assert_eq!(b.time_to_distance(b.stop_distance() + 0.01), None);
    }

    #[test]
    fn ball_at_rest_stays_put() {
        let p = BallParams::default();
        let b = StraightBall::kicked(&p, Vec2::new(1.0, 2.0), Vec2::zeros());
        assert_eq!(b.stop_time(), 0.0);
        assert_eq!(b.pos(3.0), Vec2::new(1.0, 2.0));
        assert_eq!(b.vel(0.0), Vec2::zeros());
    }

    #[test]
    fn chip_hops_match_the_closed_form() {
        let p = BallParams::default();
        let (v, g) = (5.0f32, p.chip.gravity);
        let b = ChipBall::kicked(&p, Vec2::zeros(), Vec2::new(0.0, 1.0), v);
        let (vxy, vz) = (v * 45f32.to_radians().cos(), v * 45f32.to_radians().sin());
        let t1 = 2.0 * vz / g;
        let d1 = vxy * t1;
        let (vxy2, vz2) = (vxy * 0.6, vz * 0.42);
        let t2 = 2.0 * vz2 / g;
        let [h1, h2] = b.hops();
        assert!((h1.time - t1).abs() < 1e-5 && (h1.point.y - d1).abs() < 1e-5);
        assert!((h2.time - (t1 + t2)).abs() < 1e-5);
        assert!((h2.point.y - (d1 + vxy2 * t2)).abs() < 1e-5);
        assert!(h1.point.x.abs() < 1e-6);
        // Apex of the first hop is v_z²/2g, the ball is on the ground at the landings.
        let apex = b.pos3(t1 / 2.0).1;
        assert!((apex - vz * vz / (2.0 * g)).abs() < 1e-4);
        assert!(b.pos3(h1.time).1.abs() < 1e-5);
        assert!(!b.is_below(t1 / 2.0, 0.15) && b.is_below(0.0, 0.15));
        assert!(b.stop_time() > b.roll_start_time());
    }

    #[test]
    fn flat_chip_just_rolls() {
        let mut p = BallParams::default();
        p.chip.angle_deg = 1.0;
        let b = ChipBall::kicked(&p, Vec2::zeros(), Vec2::new(1.0, 0.0), 2.0);
        assert_eq!(b.n_hops(), 0);
        assert_eq!(b.roll_start_time(), 0.0);
        assert_eq!(b.hops()[0].point, Vec2::zeros());
    }

    #[test]
    fn validate_names_the_bad_field() {
        let mut p = BallParams::default();
        assert!(p.validate().is_ok());
        p.acc_roll = -1.0;
        assert!(p.validate().unwrap_err().contains("acc_roll"));
        let mut p = BallParams::default();
        p.chip.damping_z = f32::NAN;
        assert!(p.validate().unwrap_err().contains("chip.damping_z"));
        let q = BallParams::default().with_geometry_models(Some((-14.0, -0.7, 0.7)), None);
        assert_eq!(q.unwrap().acc_slide, 14.0);
    }

    #[test]
    fn params_round_trip_through_toml_and_reject_unknown_keys() {
        let p = BallParams::default();
        let s = toml::to_string(&p).unwrap();
        assert_eq!(toml::from_str::<BallParams>(&s).unwrap(), p);
        assert!(toml::from_str::<BallParams>(&format!("{s}\nbogus = 1\n")).is_err());
    }
}
