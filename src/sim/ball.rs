//! The ball's free motion between contacts: the two-phase straight model on the ground (slide,
//! then roll, then rest) and ballistic hops with fixed losses after a chip.
//!
//! Each step is advanced in closed form with the physics models (the phase switch found
//! exactly), so the simulated ball follows the same curve the predictions use, whatever the
//! step length; only contacts (robots, walls) interrupt it.

use crate::geometry::Vec2;
use crate::physics::{BallParams, StraightBall};

/// The ball's full state in the simulator (global frame, SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimBall {
    pub pos: Vec2,
    pub vel: Vec2,
    /// Height of the ball's lowest point above the ground.
    pub z: f32,
    pub vz: f32,
    /// Ground speed at which sliding turns into rolling (at least the speed once rolling).
    pub switch_speed: f32,
    /// Landings since the last chip (the first one loses more horizontal speed).
    pub hops: u32,
}

impl SimBall {
    pub fn at_rest(pos: Vec2) -> Self {
        Self {
            pos,
            vel: Vec2::zeros(),
            z: 0.0,
            vz: 0.0,
            switch_speed: 0.0,
            hops: 0,
        }
    }

    /// Kicked flat (or bounced): slides until `k_switch` of this speed, then rolls.
    pub fn set_sliding(&mut self, vel: Vec2, params: &BallParams) {
        self.vel = vel;
        self.switch_speed = params.k_switch * vel.norm();
    }

    /// Put on the ground already rolling (teleports, the end of a chip).
    pub fn set_rolling(&mut self, vel: Vec2) {
        self.vel = vel;
        self.switch_speed = vel.norm();
    }

    pub fn is_sliding(&self) -> bool {
        !self.in_air() && self.vel.norm() > self.switch_speed
    }

    pub fn in_air(&self) -> bool {
        self.z > 0.0 || self.vz > 0.0
    }

    /// Advances the free motion by `dt`.
    pub fn advance(&mut self, dt: f32, params: &BallParams) {
        if self.in_air() {
            self.advance_air(dt, params);
        } else {
            self.advance_ground(dt, params);
        }
    }

    /// On the ground: the shared two-phase model (`physics::StraightBall`), restarted from the
    /// current state, so the simulated ball is exactly what the predictions assume.
    fn advance_ground(&mut self, dt: f32, params: &BallParams) {
        if self.vel.norm() <= params.stop_speed {
            self.vel = Vec2::zeros();
            return;
        }
        let seg = StraightBall::with_switch_speed(params, self.pos, self.vel, self.switch_speed);
        self.pos = seg.pos(dt);
        self.vel = seg.vel(dt);
    }

    fn advance_air(&mut self, dt: f32, params: &BallParams) {
        let g = params.chip.gravity;
        let t_land = (self.vz + (self.vz * self.vz + 2.0 * g * self.z.max(0.0)).sqrt()) / g;
        if t_land > dt {
            self.pos += self.vel * dt;
            self.z += self.vz * dt - 0.5 * g * dt * dt;
            self.vz -= g * dt;
            return;
        }
        // Lands inside this step: hop with fixed losses, then go on for the rest of the step.
        self.pos += self.vel * t_land;
        let vz_land = self.vz - g * t_land;
        let c = &params.chip;
        let damping_xy = if self.hops == 0 {
            c.damping_xy_first_hop
        } else {
            c.damping_xy_other_hops
        };
        self.hops += 1;
        self.vel *= damping_xy;
        self.vz = -vz_land * c.damping_z;
        self.z = 0.0;
        if self.vz * self.vz / (2.0 * g) < c.min_hop_height {
            self.vz = 0.0;
            let v = self.vel;
            self.set_rolling(v);
        }
        self.advance(dt - t_land, params);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_until_rest(ball: &mut SimBall, dt: f32, params: &BallParams) -> f32 {
        let mut t = 0.0;
        while ball.vel.norm() > 0.0 || ball.in_air() {
            ball.advance(dt, params);
            t += dt;
            assert!(t < 60.0, "ball never stops");
        }
        t
    }

    #[test]
    fn two_phase_roll_matches_the_closed_form() {
        let p = BallParams::default();
        let v0 = 4.0f32;
        let mut b = SimBall::at_rest(Vec2::zeros());
        b.set_sliding(Vec2::new(v0, 0.0), &p);
        let t = run_until_rest(&mut b, 1.0 / 120.0, &p);
        let vs = p.k_switch * v0;
        let d = (v0 * v0 - vs * vs) / (2.0 * p.acc_slide) + vs * vs / (2.0 * p.acc_roll);
        let t_ref = (v0 - vs) / p.acc_slide + vs / p.acc_roll;
        assert!((b.pos.x - d).abs() < 2e-3, "{} vs {d}", b.pos.x);
        assert!((t - t_ref).abs() < 1.0 / 60.0, "{t} vs {t_ref}");
        assert_eq!(b.pos.y, 0.0);
    }

    #[test]
    fn step_length_does_not_change_the_path() {
        let p = BallParams::default();
        let mut a = SimBall::at_rest(Vec2::zeros());
        a.set_sliding(Vec2::new(2.0, 1.0), &p);
        let mut b = a;
        for _ in 0..60 {
            a.advance(1.0 / 60.0, &p);
        }
        for _ in 0..600 {
            b.advance(1.0 / 600.0, &p);
        }
        assert!((a.pos - b.pos).norm() < 1e-3, "{:?} vs {:?}", a.pos, b.pos);
    }

    #[test]
    fn chip_hops_lose_height_and_end_rolling() {
        let p = BallParams::default();
        let mut b = SimBall::at_rest(Vec2::zeros());
        let a = p.chip.angle_deg.to_radians();
        b.vel = Vec2::new(3.0 * a.cos(), 0.0);
        b.vz = 3.0 * a.sin();
        b.advance(1e-4, &p);
        let mut max_z = 0.0f32;
        let mut first_landing = None;
        let mut t = 0.0;
        while b.in_air() {
            b.advance(1.0 / 240.0, &p);
            t += 1.0 / 240.0;
            max_z = max_z.max(b.z);
            if b.hops == 1 && first_landing.is_none() {
                first_landing = Some((t, b.pos.x));
            }
        }
        let g = p.chip.gravity;
        let vz0 = 3.0 * a.sin();
        assert!((max_z - vz0 * vz0 / (2.0 * g)).abs() < 0.01, "{max_z}");
        let (t1, x1) = first_landing.unwrap();
        assert!((t1 - 2.0 * vz0 / g).abs() < 0.01, "{t1}");
        assert!((x1 - 3.0 * a.cos() * 2.0 * vz0 / g).abs() < 0.03, "{x1}");
        assert!(b.hops >= 2);
        assert!(!b.is_sliding());
    }
}
