//! Kalman filters for robots and the ball.
//!
//! Every filter here is a constant-velocity filter per axis with white-noise acceleration as
//! process noise. Because the noise is the same on every axis and the measurements are
//! isotropic, all axes of one object share one 2 × 2 covariance (position, velocity): x and y
//! of a robot cost one covariance update, not a 4 × 4 one, and the result is exactly the
//! 4 × 4 filter's. The ball's mean is predicted by the two-phase ball model (slide, then
//! roll) instead of constant velocity; its covariance uses the constant-velocity Jacobian,
//! which is what an extended Kalman filter does with this model.
//!
//! Time is f64 seconds in the vision source's clock; states are f64 internally so that long
//! runs do not lose precision, and f32 (`Vec2`) outside.

use crate::geometry::Vec2;
use crate::physics::{BallParams, StraightBall};
use nalgebra::{Matrix2, Vector2};

/// Chi-square-like outlier test: `true` when the innovation `e` (squared norm `e2` over `n`
/// axes) with per-axis variance `s` is inside `sigmas` standard deviations or inside `floor` m.
pub fn in_gate(e2: f64, s: f64, sigmas: f64, floor: f64) -> bool {
    e2 <= floor * floor || e2 <= sigmas * sigmas * s
}

/// A constant-velocity Kalman filter over `N` axes that share one covariance.
#[derive(Clone, Copy, Debug)]
pub struct CvFilter<const N: usize> {
    /// Per axis: (position, velocity).
    pub mean: [Vector2<f64>; N],
    /// Covariance of (position, velocity), the same for every axis.
    pub cov: Matrix2<f64>,
    /// Time of the state (s).
    pub time: f64,
}

/// Process noise of a white (piecewise constant) acceleration with standard deviation
/// `sigma_a` (m/s²) over `dt`.
fn process_noise(dt: f64, sigma_a: f64) -> Matrix2<f64> {
    let q = sigma_a * sigma_a;
    let (dt2, dt3, dt4) = (dt * dt, dt * dt * dt, dt * dt * dt * dt);
    Matrix2::new(dt4 / 4.0, dt3 / 2.0, dt3 / 2.0, dt2) * q
}

impl<const N: usize> CvFilter<N> {
    /// Starts at `pos` with unknown velocity (`vel_sigma`) and measured position (`pos_sigma`).
    pub fn new(pos: [f64; N], vel: [f64; N], time: f64, pos_sigma: f64, vel_sigma: f64) -> Self {
        let mut mean = [Vector2::zeros(); N];
        for i in 0..N {
            mean[i] = Vector2::new(pos[i], vel[i]);
        }
        Self {
            mean,
            cov: Matrix2::new(pos_sigma * pos_sigma, 0.0, 0.0, vel_sigma * vel_sigma),
            time,
        }
    }

    /// The covariance after `dt` of constant velocity with white acceleration `sigma_a`.
    pub fn predicted_cov(&self, dt: f64, sigma_a: f64) -> Matrix2<f64> {
        let f = Matrix2::new(1.0, dt, 0.0, 1.0);
        f * self.cov * f.transpose() + process_noise(dt, sigma_a)
    }

    /// Advances to `t` (no-op for `t` ≤ the state's time) with constant velocity.
    pub fn predict(&mut self, t: f64, sigma_a: f64) {
        let dt = t - self.time;
        if dt <= 0.0 {
            return;
        }
        for m in &mut self.mean {
            m[0] += m[1] * dt;
        }
        self.cov = self.predicted_cov(dt, sigma_a);
        self.time = t;
    }

    /// Innovation of a position measurement at the state's time, and its per-axis variance.
    pub fn innovation(&self, z: [f64; N], r: f64) -> ([f64; N], f64) {
        let mut e = [0.0; N];
        for i in 0..N {
            e[i] = z[i] - self.mean[i][0];
        }
        (e, self.cov[(0, 0)] + r)
    }

    /// Measurement update with position `z` (variance `r` per axis) at the state's time.
    pub fn update(&mut self, z: [f64; N], r: f64) {
        self.update_with_h(z, r, 0.0);
    }

    /// A measurement taken `lag` seconds before the state's time (a late camera frame):
    /// z ≈ p − lag·v, i.e. H = [1, −lag]. This is the one-step out-of-sequence update that
    /// folds the late detection into the current state instead of rewinding the filter.
    pub fn update_late(&mut self, z: [f64; N], r: f64, lag: f64) {
        self.update_with_h(z, r, -lag.max(0.0));
    }

    fn update_with_h(&mut self, z: [f64; N], r: f64, h1: f64) {
        let h = nalgebra::RowVector2::new(1.0, h1);
        let ph = self.cov * h.transpose();
        let s = (h * ph)[(0, 0)] + r;
        if !(s.is_finite() && s > 0.0) {
            return;
        }
        let k = ph / s;
        for i in 0..N {
            let pred = self.mean[i][0] + h1 * self.mean[i][1];
            let e = z[i] - pred;
            if e.is_finite() {
                self.mean[i] += k * e;
            }
        }
        // Joseph form keeps the covariance symmetric and positive.
        let ikh = Matrix2::identity() - k * h;
        self.cov = ikh * self.cov * ikh.transpose() + k * k.transpose() * r;
    }

    pub fn pos(&self, i: usize) -> f64 {
        self.mean[i][0]
    }
    pub fn vel(&self, i: usize) -> f64 {
        self.mean[i][1]
    }
}

/// Noise settings of one object's filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise {
    /// Measurement standard deviation (m or rad).
    pub meas: f64,
    /// White acceleration standard deviation (m/s² or rad/s²).
    pub acc: f64,
}

/// A robot: position and orientation, each constant velocity. The orientation is kept
/// unwrapped (continuous across ±π) so its velocity is right; it is wrapped on output.
#[derive(Clone, Copy, Debug)]
pub struct RobotFilter {
    pub pos: CvFilter<2>,
    pub angle: CvFilter<1>,
    /// Whether an orientation was ever measured.
    pub has_angle: bool,
}

/// One robot state read from a filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotEstimate {
    pub pos: Vec2,
    pub vel: Vec2,
    /// Unwrapped heading (rad).
    pub angle: f64,
    pub angular_vel: f32,
}

impl RobotFilter {
    pub fn new(
        pos: Vec2,
        angle: Option<f32>,
        time: f64,
        pos_noise: Noise,
        angle_noise: Noise,
    ) -> Self {
        Self {
            pos: CvFilter::new(
                [pos.x as f64, pos.y as f64],
                [0.0; 2],
                time,
                pos_noise.meas,
                1.0,
            ),
            angle: CvFilter::new(
                [angle.unwrap_or(0.0) as f64],
                [0.0],
                time,
                angle_noise.meas,
                2.0,
            ),
            has_angle: angle.is_some(),
        }
    }

    pub fn time(&self) -> f64 {
        self.pos.time
    }

    pub fn predict(&mut self, t: f64, pos_acc: f64, angle_acc: f64) {
        self.pos.predict(t, pos_acc);
        self.angle.predict(t, angle_acc);
    }

    /// The measured heading unwrapped to the branch nearest the estimate.
    pub fn unwrap(&self, measured: f32) -> f64 {
        let est = self.angle.pos(0);
        let tau = std::f64::consts::TAU;
        let m = measured as f64;
        m + ((est - m) / tau).round() * tau
    }

    /// Updates the heading, or starts it when it was never measured.
    pub fn update_angle(&mut self, measured: f32, r: f64, lag: f64) {
        if !self.has_angle {
            self.angle.mean[0] = Vector2::new(measured as f64, 0.0);
            self.has_angle = true;
            return;
        }
        let z = self.unwrap(measured);
        if lag > 0.0 {
            self.angle.update_late([z], r, lag);
        } else {
            self.angle.update([z], r);
        }
    }

    /// The state now, extrapolated to `t` with constant velocity (the filter is not changed).
    pub fn estimate_at(&self, t: f64) -> RobotEstimate {
        let dt = (t - self.pos.time).max(0.0);
        let dta = (t - self.angle.time).max(0.0);
        RobotEstimate {
            pos: Vec2::new(
                (self.pos.pos(0) + self.pos.vel(0) * dt) as f32,
                (self.pos.pos(1) + self.pos.vel(1) * dt) as f32,
            ),
            vel: Vec2::new(self.pos.vel(0) as f32, self.pos.vel(1) as f32),
            angle: self.angle.pos(0) + self.angle.vel(0) * dta,
            angular_vel: self.angle.vel(0) as f32,
        }
    }
}

/// The ball on the ground, predicted with the two-phase model.
#[derive(Clone, Copy, Debug)]
pub struct BallFilter {
    pub kf: CvFilter<2>,
    /// Still sliding after a kick: it switches to rolling at `switch_speed`.
    pub sliding: bool,
    pub switch_speed: f32,
    /// Last measured height (m), 0 when the source gives none.
    pub z: f32,
}

impl BallFilter {
    pub fn new(pos: Vec2, time: f64, meas_sigma: f64) -> Self {
        Self {
            kf: CvFilter::new(
                [pos.x as f64, pos.y as f64],
                [0.0; 2],
                time,
                meas_sigma,
                1.0,
            ),
            sliding: false,
            switch_speed: 0.0,
            z: 0.0,
        }
    }

    pub fn time(&self) -> f64 {
        self.kf.time
    }

    pub fn pos(&self) -> Vec2 {
        Vec2::new(self.kf.pos(0) as f32, self.kf.pos(1) as f32)
    }

    pub fn vel(&self) -> Vec2 {
        Vec2::new(self.kf.vel(0) as f32, self.kf.vel(1) as f32)
    }

    /// The ball model from the current state: sliding down to `switch_speed`, or rolling.
    pub fn model(&self, params: &BallParams) -> StraightBall {
        let v = self.vel();
        let switch = if self.sliding {
            self.switch_speed
        } else {
            v.norm()
        };
        StraightBall::with_switch_speed(params, self.pos(), v, switch)
    }

    /// Position and velocity at `t` by the ball model (the filter is not changed).
    pub fn predict_state(&self, params: &BallParams, t: f64) -> (Vec2, Vec2, bool) {
        let dt = (t - self.kf.time).max(0.0) as f32;
        let m = self.model(params);
        let sliding = self.sliding && dt < m.switch_time();
        (m.pos(dt), m.vel(dt), sliding)
    }

    /// Advances to `t`: the mean by the ball model, the covariance by constant velocity plus
    /// white acceleration `sigma_a`.
    pub fn predict(&mut self, params: &BallParams, t: f64, sigma_a: f64) {
        let dt = t - self.kf.time;
        if dt <= 0.0 {
            return;
        }
        let (p, v, sliding) = self.predict_state(params, t);
        // Keep the f64 precision of the position: add the model's displacement.
        let p0 = self.pos();
        let d = p - p0;
        self.kf.cov = self.kf.predicted_cov(dt, sigma_a);
        self.kf.mean[0] = Vector2::new(self.kf.mean[0][0] + d.x as f64, v.x as f64);
        self.kf.mean[1] = Vector2::new(self.kf.mean[1][0] + d.y as f64, v.y as f64);
        self.kf.time = t;
        self.sliding = sliding;
    }

    /// Re-starts the motion from a kick: position, velocity, and the slide phase that follows.
    pub fn restart(
        &mut self,
        params: &BallParams,
        pos: Vec2,
        vel: Vec2,
        time: f64,
        sliding: bool,
        kick_speed: f32,
        meas_sigma: f64,
    ) {
        self.kf.mean[0] = Vector2::new(pos.x as f64, vel.x as f64);
        self.kf.mean[1] = Vector2::new(pos.y as f64, vel.y as f64);
        self.kf.time = time;
        // The fit is good to a few mm and a few cm/s.
        self.kf.cov = Matrix2::new(meas_sigma * meas_sigma, 0.0, 0.0, 0.05 * 0.05);
        self.sliding = sliding;
        self.switch_speed = params.k_switch * kick_speed;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cv_filter_converges_on_a_line_and_shared_covariance_matches_4x4() {
        let mut f = CvFilter::<2>::new([0.0, 0.0], [0.0, 0.0], 0.0, 0.003, 1.0);
        for k in 1..=120 {
            let t = k as f64 / 60.0;
            f.predict(t, 5.0);
            f.update([1.0 * t, -0.5 * t], 0.003 * 0.003);
        }
        assert!((f.vel(0) - 1.0).abs() < 1e-3 && (f.vel(1) + 0.5).abs() < 1e-3);
        // The same filter as a full 4x4 one, one step.
        let mut g = CvFilter::<2>::new([0.1, 0.2], [0.3, 0.4], 0.0, 0.01, 0.5);
        let p0 = g.cov;
        g.predict(0.02, 3.0);
        g.update([0.11, 0.21], 1e-4);
        let f4 = nalgebra::Matrix4::new(
            1.0, 0.02, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.02, 0.0, 0.0, 0.0, 1.0,
        );
        let mut p = nalgebra::Matrix4::zeros();
        p.fixed_view_mut::<2, 2>(0, 0).copy_from(&p0);
        p.fixed_view_mut::<2, 2>(2, 2).copy_from(&p0);
        let q = process_noise(0.02, 3.0);
        let mut qq = nalgebra::Matrix4::zeros();
        qq.fixed_view_mut::<2, 2>(0, 0).copy_from(&q);
        qq.fixed_view_mut::<2, 2>(2, 2).copy_from(&q);
        let p = f4 * p * f4.transpose() + qq;
        let h = nalgebra::Matrix2x4::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        let s = h * p * h.transpose() + Matrix2::identity() * 1e-4;
        let k = p * h.transpose() * s.try_inverse().unwrap();
        let x = nalgebra::Vector4::new(0.1 + 0.3 * 0.02, 0.3, 0.2 + 0.4 * 0.02, 0.4);
        let x = x + k * (Vector2::new(0.11, 0.21) - h * x);
        assert!((x[0] - g.pos(0)).abs() < 1e-9 && (x[1] - g.vel(0)).abs() < 1e-9);
        assert!((x[2] - g.pos(1)).abs() < 1e-9 && (x[3] - g.vel(1)).abs() < 1e-9);
    }

    #[test]
    fn late_measurement_moves_state_like_an_in_time_one() {
        // Moving at 1 m/s; a measurement 0.05 s old at the true old position is no surprise.
        let mut f = CvFilter::<1>::new([1.0], [1.0], 1.0, 0.003, 0.01);
        let before = f.mean[0];
        f.update_late([0.95], 1e-6, 0.05);
        assert!((f.mean[0] - before).norm() < 1e-6);
        f.update_late([0.90], 1e-6, 0.05);
        assert!(
            f.pos(0) < 1.0,
            "a late measurement behind the estimate pulls it back"
        );
    }

    #[test]
    fn angles_unwrap_across_pi() {
        let n = Noise {
            meas: 0.01,
            acc: 50.0,
        };
        let mut r = RobotFilter::new(Vec2::zeros(), Some(3.0), 0.0, n, n);
        let mut a = 3.0f32;
        for k in 1..=60 {
            let t = k as f64 / 60.0;
            a += 2.0 / 60.0;
            r.predict(t, 10.0, 50.0);
            r.update_angle(crate::world::frame::wrap_angle(a), 1e-4, 0.0);
        }
        let e = r.estimate_at(1.0);
        assert!((e.angular_vel - 2.0).abs() < 0.05, "{}", e.angular_vel);
        assert!((e.angle - 5.0).abs() < 0.02, "{}", e.angle);
    }

    #[test]
    fn ball_prediction_follows_the_two_phase_model() {
        let params = BallParams::default();
        let mut b = BallFilter::new(Vec2::zeros(), 0.0, 0.003);
        b.restart(
            &params,
            Vec2::zeros(),
            Vec2::new(3.0, 0.0),
            0.0,
            true,
            3.0,
            0.003,
        );
        let truth = StraightBall::kicked(&params, Vec2::zeros(), Vec2::new(3.0, 0.0));
        for k in 1..=120 {
            b.predict(&params, k as f64 / 60.0, 1.0);
        }
        assert!(
            (b.pos() - truth.pos(2.0)).norm() < 1e-3,
            "{:?} {:?}",
            b.pos(),
            truth.pos(2.0)
        );
        assert!((b.vel() - truth.vel(2.0)).norm() < 1e-3);
        assert!(!b.sliding);
    }
}
