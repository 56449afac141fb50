//! The rule guard: a last check on every velocity command against the zones the rules forbid.
//!
//! The planners keep away from the ball in STOP, from the defense areas and so on with
//! obstacles and margins, but a plan can still carry a robot in too fast: a target that moves
//! towards the ball at full speed, a role swap, the way out of a robot obstacle that leads into a
//! defense area. The guard does not plan; it only limits the speed *towards* each forbidden zone
//! so that the robot can always brake before it (bang-bang with a braking rate below what the
//! robots really have), and never lets a robot go deeper into a zone it is already in.

use crate::command::RobotCommand;
use crate::geometry::{Field, Vec2};
use crate::world::Robot;

/// Braking rate the guard assumes (m/s²); the simulator's robots brake at 4. Well below that:
/// the tracked velocity lags the robot's, and at 3 robots still slid into our defense area
/// round its corners (3 of the 4 fouls over 20 seeds).
pub const BRAKE: f32 = 2.5;
/// A robot faster towards a defense area than the braking curve allows by more than this (m/s;
/// it lags its commands, robots push) gets every bit of its acceleration for braking.
const OVER_CURVE: f32 = 0.0;
/// Speed (m/s) at which a robot inside a defense area's margin is sent back out: opponents
/// crowding it towards their area would otherwise squeeze it in while it only holds still.
const RETREAT: f32 = 0.5;

/// A forbidden zone (for the robot's centre).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Zone {
    /// A disc that may move (the ball).
    Circle {
        center: Vec2,
        radius: f32,
        vel: Vec2,
    },
    /// Points within `radius` of the segment a–b (ball to placement target).
    Capsule { a: Vec2, b: Vec2, radius: f32 },
    /// An axis-aligned rectangle (defense areas, grown by the margin wanted).
    Rect { min: Vec2, max: Vec2 },
}

impl Zone {
    /// Signed distance of `p` to the zone (negative inside) and the outward normal there.
    pub fn distance(&self, p: Vec2) -> (f32, Vec2) {
        let from_point = |q: Vec2, r: f32| {
            let d = p - q;
            let n = d.norm();
            let dir = if n > 1e-6 { d / n } else { Vec2::new(1.0, 0.0) };
            (n - r, dir)
        };
        match *self {
            Zone::Circle { center, radius, .. } => from_point(center, radius),
            Zone::Capsule { a, b, radius } => {
                let ab = b - a;
                let l2 = ab.norm_squared();
                let t = if l2 < 1e-12 {
                    0.0
                } else {
                    ((p - a).dot(&ab) / l2).clamp(0.0, 1.0)
                };
                from_point(a + ab * t, radius)
            }
            Zone::Rect { min, max } => {
                let inside = p.x > min.x && p.x < max.x && p.y > min.y && p.y < max.y;
                if inside {
                    let sides = [
                        (p.x - min.x, Vec2::new(-1.0, 0.0)),
                        (max.x - p.x, Vec2::new(1.0, 0.0)),
                        (p.y - min.y, Vec2::new(0.0, -1.0)),
                        (max.y - p.y, Vec2::new(0.0, 1.0)),
                    ];
                    let (d, n) = sides
                        .into_iter()
                        .min_by(|a, b| a.0.total_cmp(&b.0))
                        .unwrap_or((0.0, Vec2::new(1.0, 0.0)));
                    (-d, n)
                } else {
                    let q = Vec2::new(p.x.clamp(min.x, max.x), p.y.clamp(min.y, max.y));
                    from_point(q, 0.0)
                }
            }
        }
    }

    fn vel(&self) -> Vec2 {
        match *self {
            Zone::Circle { vel, .. } => vel,
            _ => Vec2::zeros(),
        }
    }
}

/// A defense area as a zone, grown by `margin`. It reaches far behind the goal line, so the
/// way out is always towards the field (never "out" through the back of the goal).
pub fn defense_zone(field: &Field, ours: bool, margin: f32) -> Zone {
    let hw = field.defense_width / 2.0 + margin;
    let back = field.half_length + 10.0;
    if ours {
        Zone::Rect {
            min: Vec2::new(-back, -hw),
            max: Vec2::new(-field.half_length + field.defense_depth + margin, hw),
        }
    } else {
        Zone::Rect {
            min: Vec2::new(field.half_length - field.defense_depth - margin, -hw),
            max: Vec2::new(back, hw),
        }
    }
}

/// The velocity command `v` of `robot`, limited so that it never heads into `zones` faster
/// than it can brake (at `BRAKE`, one `period` of delay), and never deeper into a zone it is in
/// (out of a defense area's margin at [`RETREAT`]); a robot already over that braking curve towards a defense area keeps only its sideways
/// speed (all its acceleration brakes); then capped at `vel_max` when the guard changed it.
pub fn limit(robot: &Robot, v: Vec2, zones: &[Zone], period: f32, vel_max: f32) -> Vec2 {
    let mut v = v;
    let mut changed = false;
    for z in zones {
        let (d, n) = z.distance(robot.pos);
        let zv = z.vel();
        // Speeds into the zone (positive = approaching), commanded and actual.
        let v_in = -(v - zv).dot(&n);
        let now_in = (-(robot.vel - zv).dot(&n)).max(0.0);
        let over = now_in - (2.0 * BRAKE * d.max(0.0)).sqrt();
        if matches!(z, Zone::Rect { .. }) && d > 0.0 && over > OVER_CURVE {
            // Pushed, or sliding in faster than the braking curve (the robot still turning
            // its velocity shares the acceleration): no approach at all, and the sideways
            // speed kept as it is, so the whole acceleration brakes.
            v = robot.vel - n * robot.vel.dot(&n);
            changed = true;
            continue;
        }
        let room = d - now_in * period;
        let allowed = if d <= 0.0 {
            if matches!(z, Zone::Rect { .. }) {
                -RETREAT
            } else {
                0.0
            }
        } else if room > 0.0 {
            (2.0 * BRAKE * room).sqrt()
        } else {
            0.0
        };
        if v_in > allowed {
            v += n * (v_in - allowed);
            changed = true;
        }
    }
    let s = v.norm();
    if changed && s > vel_max && s > 0.0 {
        v *= vel_max / s;
    }
    v
}

/// Applies `limit` to every command whose robot is in `world` with the zones `zones_for` gives.
pub fn apply(
    commands: &mut [RobotCommand],
    robots: &[Robot],
    period: f32,
    vel_max: f32,
    mut zones_for: impl FnMut(u32) -> Vec<Zone>,
) {
    for c in commands {
        let Some(r) = robots.iter().find(|r| r.id == c.id) else {
            continue;
        };
        let zones = zones_for(r.id);
        if zones.is_empty() {
            continue;
        }
        c.vel = limit(r, c.vel, &zones, period, vel_max);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates the guarded command like the simulator (acceleration limited at 4 m/s²).
    fn drive(start: Vec2, target_vel: Vec2, zones: &[Zone], steps: usize) -> f32 {
        drive_from(start, Vec2::zeros(), target_vel, zones, steps)
    }

    fn drive_from(start: Vec2, vel: Vec2, target_vel: Vec2, zones: &[Zone], steps: usize) -> f32 {
        let period = 1.0 / 60.0;
        let mut r = Robot::at_rest(1, start, 0.0);
        r.vel = vel;
        let mut closest = f32::INFINITY;
        for _ in 0..steps {
            let cmd = limit(&r, target_vel, zones, period, 3.0);
            let dv = cmd - r.vel;
            let max_dv = 4.0 * period;
            r.vel += if dv.norm() > max_dv {
                dv.normalize() * max_dv
            } else {
                dv
            };
            r.pos += r.vel * period;
            for z in zones {
                closest = closest.min(z.distance(r.pos).0);
            }
        }
        closest
    }

    #[test]
    fn a_robot_driven_at_the_ball_stops_outside_the_circle() {
        let zones = [Zone::Circle {
            center: Vec2::zeros(),
            radius: 0.6,
            vel: Vec2::zeros(),
        }];
        let closest = drive(Vec2::new(-4.0, 0.1), Vec2::new(3.0, 0.0), &zones, 200);
        assert!(closest > -0.01, "entered the circle by {closest}");
    }

    #[test]
    fn a_robot_driven_at_a_defense_area_stops_outside_and_may_slide_along() {
        let field = Field::default();
        let zones = [defense_zone(&field, true, 0.1)];
        let closest = drive(Vec2::new(-3.0, 2.5), Vec2::new(-2.0, -2.0), &zones, 300);
        assert!(closest > -0.01, "entered the area by {closest}");
        let (d, n) = zones[0].distance(Vec2::new(-5.0, 0.0));
        assert!(d < 0.0 && n.x > 0.0, "{d} {n:?}");
    }

    #[test]
    fn a_robot_over_its_braking_curve_brakes_with_all_it_has() {
        // Sliding at 2.6 m/s towards our area 1.05 m away (the 2.5 m/s² curve allows 2.3)
        // while the plan turns it sideways: shared between braking and turning, the
        // acceleration would not stop it in time.
        let field = Field::default();
        let zones = [defense_zone(&field, true, 0.1)];
        let edge = -field.half_length + field.defense_depth + 0.1;
        let start = Vec2::new(edge + 1.05, 0.0);
        let closest = drive_from(
            start,
            Vec2::new(-2.6, 0.0),
            Vec2::new(-1.0, 3.0),
            &zones,
            120,
        );
        assert!(closest > -0.01, "entered the area by {closest}");
    }

    #[test]
    fn a_robot_pushed_into_a_defense_area_margin_drives_back_out() {
        // Inside the margin (d < 0), commanded to hold still or to creep further in.
        let field = Field::default();
        let zones = [defense_zone(&field, false, 0.12)];
        let edge = field.half_length - field.defense_depth - 0.12;
        let r = Robot::at_rest(1, Vec2::new(edge + 0.03, 0.0), 0.0);
        for cmd in [Vec2::zeros(), Vec2::new(0.3, 0.5)] {
            let v = limit(&r, cmd, &zones, 1.0 / 60.0, 3.0);
            assert!(v.x <= -RETREAT + 1e-6, "{cmd:?} -> {v:?}");
            assert!((v.y - cmd.y).abs() < 1e-6, "sideways kept: {v:?}");
        }
    }
}
