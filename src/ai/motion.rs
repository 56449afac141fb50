//! Move-to: time-optimal bang-bang motion with obstacle avoidance.
//!
//! The free path is the physics model's 2D bang-bang trajectory, so the robot drives exactly the
//! motion the sweep assumed when it predicted the robot's interception time. When the straight
//! path is blocked (robots, defense areas, the STOP circle), the robot heads for the best
//! tangent waypoint around the first obstacle instead; goals inside an obstacle are moved out
//! first, so a robot never tries to reach an unreachable point (which makes planners oscillate).

use crate::geometry::{Field, Vec2};
use crate::physics::Traj2d;

/// Something to keep out of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Obstacle {
    /// A disc (robots, the ball, the STOP circle).
    Circle { center: Vec2, radius: f32 },
    /// An axis-aligned rectangle (defense areas), already grown by the clearance wanted.
    Rect { min: Vec2, max: Vec2 },
    /// A capsule around a segment (the line between ball and placement target).
    Capsule { a: Vec2, b: Vec2, radius: f32 },
}

impl Obstacle {
    /// Whether `p` is inside, grown by `margin`.
    pub fn contains(&self, p: Vec2, margin: f32) -> bool {
        match *self {
            Obstacle::Circle { center, radius } => (p - center).norm() < radius + margin,
            Obstacle::Rect { min, max } => {
                p.x > min.x - margin
                    && p.x < max.x + margin
                    && p.y > min.y - margin
                    && p.y < max.y + margin
            }
            Obstacle::Capsule { a, b, radius } => dist_point_segment(p, a, b) < radius + margin,
        }
    }

    /// Whether the segment a→b passes through the obstacle (grown by `margin`). A segment that
    /// starts within the grown obstacle blocks only if it goes deeper: a robot standing next to
    /// an opponent may always walk away from it (else every way counted as blocked, and the
    /// robot circled the opponent on the spot: a free kick of ours timed out that way).
    pub fn blocks(&self, a: Vec2, b: Vec2, margin: f32) -> bool {
        const DEEPER: f32 = 1e-4;
        match *self {
            Obstacle::Circle { center, radius } => {
                let nearest = dist_point_segment(center, a, b);
                nearest < radius + margin && nearest < (a - center).norm() - DEEPER
            }
            Obstacle::Capsule { a: c, b: d, radius } => {
                let nearest = dist_segment_segment(a, b, c, d);
                nearest < radius + margin && nearest < dist_point_segment(a, c, d) - DEEPER
            }
            Obstacle::Rect { .. } => {
                // Sample the segment: rectangles are large, a 2 cm step is plenty.
                let len = (b - a).norm();
                let n = ((len / 0.02).ceil() as usize).clamp(1, 1000);
                (0..=n).any(|i| self.contains(a + (b - a) * (i as f32 / n as f32), margin))
            }
        }
    }

    /// The nearest point outside the obstacle (grown by `margin`), for goals that fell inside.
    pub fn push_out(&self, p: Vec2, margin: f32) -> Vec2 {
        match *self {
            Obstacle::Circle { center, radius } => {
                let d = p - center;
                let dir = if d.norm() > 1e-6 {
                    d.normalize()
                } else {
                    Vec2::new(1.0, 0.0)
                };
                center + dir * (radius + margin + 1e-3)
            }
            Obstacle::Capsule { a, b, radius } => {
                let q = closest_on_segment(p, a, b);
                let d = p - q;
                let dir = if d.norm() > 1e-6 {
                    d.normalize()
                } else {
                    let t = b - a;
                    if t.norm() > 1e-6 {
                        Vec2::new(-t.y, t.x).normalize()
                    } else {
                        Vec2::new(0.0, 1.0)
                    }
                };
                q + dir * (radius + margin + 1e-3)
            }
            Obstacle::Rect { min, max } => {
                let candidates = [
                    Vec2::new(min.x - margin - 1e-3, p.y),
                    Vec2::new(max.x + margin + 1e-3, p.y),
                    Vec2::new(p.x, min.y - margin - 1e-3),
                    Vec2::new(p.x, max.y + margin + 1e-3),
                ];
                candidates
                    .into_iter()
                    .min_by(|a, b| (a - p).norm().total_cmp(&(b - p).norm()))
                    .unwrap_or(p)
            }
        }
    }

    /// Points to drive around the obstacle, at `clearance` outside it.
    pub(super) fn waypoints(&self, from: Vec2, clearance: f32) -> Vec<Vec2> {
        match *self {
            Obstacle::Circle { center, radius } => {
                let r = radius + clearance;
                let d = from - center;
                let base = d.y.atan2(d.x);
                // Tangent-ish points at ±(60°..120°) from the robot's side.
                [1.2f32, -1.2, 1.7, -1.7, 2.4, -2.4]
                    .iter()
                    .map(|da| center + Vec2::new((base + da).cos(), (base + da).sin()) * r * 1.15)
                    .collect()
            }
            Obstacle::Capsule { a, b, radius } => {
                let t = b - a;
                let n = if t.norm() > 1e-6 {
                    Vec2::new(-t.y, t.x).normalize()
                } else {
                    Vec2::new(0.0, 1.0)
                };
                let ext = if t.norm() > 1e-6 {
                    t.normalize()
                } else {
                    Vec2::zeros()
                };
                let r = (radius + clearance) * 1.15;
                vec![
                    a - ext * r + n * r,
                    a - ext * r - n * r,
                    b + ext * r + n * r,
                    b + ext * r - n * r,
                ]
            }
            Obstacle::Rect { min, max } => {
                let c = clearance * 1.2;
                vec![
                    Vec2::new(min.x - c, min.y - c),
                    Vec2::new(min.x - c, max.y + c),
                    Vec2::new(max.x + c, min.y - c),
                    Vec2::new(max.x + c, max.y + c),
                ]
            }
        }
    }
}

fn closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let l2 = ab.norm_squared();
    if l2 < 1e-12 {
        return a;
    }
    let t = ((p - a).dot(&ab) / l2).clamp(0.0, 1.0);
    a + ab * t
}

/// Distance from `p` to the segment a–b.
pub fn dist_point_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    (p - closest_on_segment(p, a, b)).norm()
}

/// Shortest distance between the segments a–b and c–d.
pub fn dist_segment_segment(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> f32 {
    let cross = |o: Vec2, p: Vec2, q: Vec2| (p - o).perp(&(q - o));
    let intersect = cross(a, b, c).signum() != cross(a, b, d).signum()
        && cross(c, d, a).signum() != cross(c, d, b).signum();
    if intersect {
        return 0.0;
    }
    dist_point_segment(a, c, d)
        .min(dist_point_segment(b, c, d))
        .min(dist_point_segment(c, a, b))
        .min(dist_point_segment(d, a, b))
}

/// Limits and clearances of one move.
#[derive(Clone, Copy, Debug)]
pub struct MoveLimits {
    pub vel_max: f32,
    pub acc_max: f32,
    /// Clearance kept from obstacles beyond their own size (our radius + a safety margin).
    pub clearance: f32,
    /// Control period (s): the commanded velocity is the trajectory's velocity one period on.
    pub period: f32,
}

/// The velocity to command now to reach `goal` from (`pos`, `vel`) around `obstacles`.
///
/// `field` keeps goals inside the area robots may use (the lines plus part of the run-off).
pub fn move_to(
    pos: Vec2,
    vel: Vec2,
    goal: Vec2,
    obstacles: &[Obstacle],
    field: &Field,
    limits: &MoveLimits,
) -> Vec2 {
    let goal = legal_goal(goal, obstacles, field, limits.clearance);
    // A robot that already stands inside an obstacle (e.g. STOP started next to the ball)
    // first leaves it by the shortest way.
    // Rectangles (defense areas: rules) before circles (robots: soft), and the way out must
    // not lead into another obstacle.
    let inside = obstacles
        .iter()
        .filter(|o| o.contains(pos, limits.clearance * 0.5))
        .min_by_key(|o| !matches!(o, Obstacle::Rect { .. }));
    // Inside a goal the side and back walls are in the way: out through the mouth first.
    if let Some(mouth) = goal_mouth_exit(pos, field)
        && goal_mouth_exit(goal, field).is_none()
    {
        return velocity_along(pos, vel, mouth, limits, 0.0);
    }
    if let Some(o) = inside {
        let out = legal_goal(
            exit_point(o, pos, limits.clearance, field, obstacles),
            obstacles,
            field,
            limits.clearance,
        );
        return keep_out_of_areas(
            pos,
            velocity_along(pos, vel, out, limits, 0.0),
            obstacles,
            limits,
        );
    }
    let v = free_or_around(pos, vel, goal, obstacles, field, limits);
    keep_out_of_areas(pos, v, obstacles, limits)
}

/// Where a robot standing in a goal (its body over the goal line, between the posts)
/// drives to get out: straight through the mouth, into the field.
pub fn goal_mouth_exit(pos: Vec2, field: &Field) -> Option<Vec2> {
    if pos.x.abs() <= field.half_length - 0.05 || pos.y.abs() >= field.goal_width / 2.0 + 0.05 {
        return None;
    }
    let y_max = (field.goal_width / 2.0 - 0.12).max(0.0);
    Some(Vec2::new(
        (field.half_length - 0.3).copysign(pos.x),
        pos.y.clamp(-y_max, y_max),
    ))
}

/// The way out of `o`: the nearest exit that lies in the usable field (a defense area's far
/// side is behind the goal line, where a robot cannot go) and, for discs and capsules (the STOP
/// circle near a wall or a corner), outside the rectangles (defense areas) among `others`.
fn exit_point(o: &Obstacle, pos: Vec2, margin: f32, field: &Field, others: &[Obstacle]) -> Vec2 {
    match *o {
        Obstacle::Circle { .. } | Obstacle::Capsule { .. } => {
            // The nearest point outside it that a robot may use: rings of candidates around
            // the robot (near a wall or a corner the straight way out leaves the field; a
            // capsule's far side may be the only way out).
            let usable = |p: Vec2| {
                !o.contains(p, margin)
                    && clamp_to_field(p, field) == p
                    && !others
                        .iter()
                        .any(|x| matches!(x, Obstacle::Rect { .. }) && x.contains(p, 0.0))
            };
            (1..=30)
                .flat_map(|k| {
                    let r = 0.1 * k as f32;
                    (0..24).map(move |i| {
                        let a = i as f32 * std::f32::consts::TAU / 24.0;
                        pos + Vec2::new(a.cos(), a.sin()) * r
                    })
                })
                .find(|p| usable(*p))
                .unwrap_or_else(|| o.push_out(pos, margin))
        }
        Obstacle::Rect { min, max } => {
            let m = margin + 1e-3;
            [
                Vec2::new(min.x - m, pos.y),
                Vec2::new(max.x + m, pos.y),
                Vec2::new(pos.x, min.y - m),
                Vec2::new(pos.x, max.y + m),
            ]
            .into_iter()
            .filter(|c| field.contains(*c, field.boundary_width * 0.5))
            .min_by(|a, b| (a - pos).norm().total_cmp(&(b - pos).norm()))
            .unwrap_or_else(|| o.push_out(pos, margin))
        }
    }
}

/// Never drive into a rectangle (a defense area): slows the velocity down until the robot's
/// stopping point stays outside, unless the robot is inside already (then it may leave).
pub fn keep_out_of_areas(pos: Vec2, v: Vec2, obstacles: &[Obstacle], limits: &MoveLimits) -> Vec2 {
    let stop_point = |v: Vec2| pos + v * (v.norm() / (2.0 * limits.acc_max) + limits.period);
    let rects: Vec<&Obstacle> = obstacles
        .iter()
        .filter(|o| matches!(o, Obstacle::Rect { .. }) && !o.contains(pos, 0.0))
        .collect();
    let enters = |v: Vec2| rects.iter().any(|o| o.contains(stop_point(v), 0.0));
    if !enters(v) {
        return v;
    }
    let (mut lo, mut hi) = (0.0f32, 1.0f32);
    for _ in 0..10 {
        let mid = 0.5 * (lo + hi);
        if enters(v * mid) { hi = mid } else { lo = mid }
    }
    v * lo
}

/// The move when the robot is outside every obstacle.
fn free_or_around(
    pos: Vec2,
    vel: Vec2,
    goal: Vec2,
    obstacles: &[Obstacle],
    field: &Field,
    limits: &MoveLimits,
) -> Vec2 {
    let blocking = obstacles
        .iter()
        .filter(|o| o.blocks(pos, goal, limits.clearance))
        .min_by(|a, b| first_contact(a, pos).total_cmp(&first_contact(b, pos)));
    match blocking {
        // The bang-bang path curves when the robot already moves: if the curve would cut
        // through an obstacle, drive the straight line instead.
        None if trajectory_is_clear(pos, vel, goal, obstacles, limits) => {
            bang_bang_velocity(pos, vel, goal, limits)
        }
        None => velocity_along(pos, vel, goal, limits, 0.0),
        Some(o) => {
            let best = o
                .waypoints(pos, limits.clearance)
                .into_iter()
                .filter(|w| field.contains(*w, field.boundary_width * 0.5))
                .filter(|w| {
                    !obstacles
                        .iter()
                        .any(|x| x.contains(*w, limits.clearance * 0.9))
                })
                .map(|w| {
                    let clear = !obstacles
                        .iter()
                        .any(|x| x.blocks(pos, w, limits.clearance * 0.9));
                    let cost = (w - pos).norm() + (goal - w).norm() + if clear { 0.0 } else { 5.0 };
                    (w, cost)
                })
                .min_by(|a, b| a.1.total_cmp(&b.1));
            // Where that detour's way on is blocked by another obstacle too, the one-obstacle
            // choice flips from frame to frame: take the shortest way round all of them
            // ([`super::route`]). Blocked on by `o` itself is no flip: the next frame's detour
            // round it goes on. (Calling the route also where the first leg grazed an obstacle
            // sent a leader round a still ball by our area for 2.5 s: the route's rings are
            // coarser than the small circle round the ball.)
            let boxed = best.is_none_or(|(w, _)| {
                obstacles
                    .iter()
                    .any(|x| !std::ptr::eq(x, o) && x.blocks(w, goal, limits.clearance * 0.9))
            });
            if boxed
                && let Some((w, rest)) =
                    super::route::first_waypoint(pos, goal, obstacles, field, limits.clearance)
            {
                return velocity_along(pos, vel, w, limits, rest);
            }
            match best {
                Some((w, _)) => velocity_along(pos, vel, w, limits, (goal - w).norm()),
                // Boxed in: stand still rather than push through.
                None => Vec2::zeros(),
            }
        }
    }
}

/// Whether the bang-bang trajectory from (`pos`, `vel`) to `goal` stays out of every obstacle.
fn trajectory_is_clear(
    pos: Vec2,
    vel: Vec2,
    goal: Vec2,
    obstacles: &[Obstacle],
    limits: &MoveLimits,
) -> bool {
    if obstacles.is_empty() || vel.norm() < 0.2 {
        return true;
    }
    let traj = Traj2d::plan(pos, vel, goal, limits.vel_max, limits.acc_max);
    let n = 12;
    (1..=n).all(|i| {
        let p = traj.pos(traj.duration() * i as f32 / n as f32);
        !obstacles
            .iter()
            .any(|o| o.contains(p, limits.clearance * 0.5))
    })
}

/// How far along the path from `pos` the obstacle starts (to pick the first one met).
fn first_contact(o: &Obstacle, pos: Vec2) -> f32 {
    match *o {
        Obstacle::Circle { center, .. } => (center - pos).norm(),
        Obstacle::Capsule { a, b, .. } => dist_point_segment(pos, a, b),
        Obstacle::Rect { min, max } => {
            let c = Vec2::new(pos.x.clamp(min.x, max.x), pos.y.clamp(min.y, max.y));
            (c - pos).norm()
        }
    }
}

/// Moves `goal` out of every obstacle and into the usable field.
pub fn legal_goal(goal: Vec2, obstacles: &[Obstacle], field: &Field, clearance: f32) -> Vec2 {
    let mut g = clamp_to_field(goal, field);
    for _ in 0..3 {
        let mut moved = false;
        for o in obstacles {
            if o.contains(g, clearance) {
                g = clamp_to_field(o.push_out(g, clearance), field);
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
    g
}

/// Keeps a point within the lines plus half the run-off area.
pub fn clamp_to_field(p: Vec2, field: &Field) -> Vec2 {
    let m = field.boundary_width * 0.5;
    Vec2::new(
        p.x.clamp(-field.half_length - m, field.half_length + m),
        p.y.clamp(-field.half_width - m, field.half_width + m),
    )
}

/// The bang-bang trajectory's velocity one control period ahead (ends at rest at `goal`).
pub fn bang_bang_velocity(pos: Vec2, vel: Vec2, goal: Vec2, limits: &MoveLimits) -> Vec2 {
    if (goal - pos).norm() < 0.005 && vel.norm() < 0.05 {
        return Vec2::zeros();
    }
    let traj = Traj2d::plan(pos, vel, goal, limits.vel_max, limits.acc_max);
    let v = traj.vel(limits.period.min(traj.duration()));
    cap(v, limits.vel_max)
}

/// Heads straight for `waypoint` with the speed that still lets the robot stop at the end of
/// the remaining path (`rest` metres beyond the waypoint), changing velocity at most acc·period.
fn velocity_along(pos: Vec2, vel: Vec2, waypoint: Vec2, limits: &MoveLimits, rest: f32) -> Vec2 {
    let d = waypoint - pos;
    if d.norm() < 1e-4 {
        return Vec2::zeros();
    }
    let remaining = d.norm() + rest;
    let speed = limits
        .vel_max
        .min((2.0 * limits.acc_max * remaining).sqrt());
    let wanted = d.normalize() * speed;
    let dv = wanted - vel;
    let max_dv = limits.acc_max * limits.period;
    let v = if dv.norm() > max_dv {
        vel + dv.normalize() * max_dv
    } else {
        wanted
    };
    cap(v, limits.vel_max)
}

/// Limits the length of `v`.
pub fn cap(v: Vec2, max: f32) -> Vec2 {
    let n = v.norm();
    if n > max && n > 0.0 { v * (max / n) } else { v }
}

/// Angular velocity that turns from `heading` towards `wanted` with the rotation limits.
pub fn turn_to(
    heading: f32,
    angular_vel: f32,
    wanted: f32,
    w_max: f32,
    a_max: f32,
    period: f32,
) -> f32 {
    let tau = std::f32::consts::TAU;
    let mut d = wanted - heading;
    d -= tau * (d / tau).round();
    let traj = crate::physics::Traj1d::plan(0.0, angular_vel, d, w_max, a_max);
    traj.vel(period.min(traj.duration()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> MoveLimits {
        MoveLimits {
            vel_max: 3.0,
            acc_max: 4.5,
            clearance: 0.12,
            period: 1.0 / 60.0,
        }
    }

    /// Integrates the commanded velocity (with the acceleration limit) like a simple robot.
    fn drive(start: Vec2, goal: Vec2, obstacles: &[Obstacle], steps: usize) -> (Vec2, f32) {
        let field = Field::default();
        let l = limits();
        let (mut p, mut v) = (start, Vec2::zeros());
        let mut closest = f32::INFINITY;
        for _ in 0..steps {
            let cmd = move_to(p, v, goal, obstacles, &field, &l);
            let dv = cap(cmd - v, l.acc_max * l.period);
            v += dv;
            p += v * l.period;
            for o in obstacles {
                if let Obstacle::Circle { center, radius } = o {
                    closest = closest.min((p - center).norm() - radius);
                }
            }
        }
        (p, closest)
    }

    /// A robot 0.06 m from an opponent's grown circle (inside the clearance, not inside the
    /// half-clearance that sends it out first) walks straight away; through it stays blocked.
    #[test]
    fn a_robot_next_to_an_obstacle_may_walk_away_from_it() {
        let o = Obstacle::Circle {
            center: Vec2::new(1.8, 2.7),
            radius: 0.18,
        };
        let at = Vec2::new(1.65, 2.89);
        assert!(!o.blocks(at, Vec2::new(0.85, 4.30), 0.12), "away");
        assert!(o.blocks(at, Vec2::new(2.2, 2.2), 0.12), "through");
        assert!(
            o.blocks(Vec2::new(1.0, 2.7), Vec2::new(2.6, 2.7), 0.12),
            "from outside"
        );
        let (p, _) = drive(at, Vec2::new(0.85, 4.30), &[o], 120);
        assert!((p - Vec2::new(0.85, 4.30)).norm() < 0.05, "reached {p:?}");
    }

    #[test]
    fn free_path_reaches_the_goal_at_rest() {
        let (p, _) = drive(Vec2::new(-3.0, -2.0), Vec2::new(2.0, 1.0), &[], 300);
        assert!((p - Vec2::new(2.0, 1.0)).norm() < 0.02, "{p:?}");
    }

    #[test]
    fn goes_around_two_standing_robots_without_contact() {
        let obstacles = [
            Obstacle::Circle {
                center: Vec2::new(0.0, 0.0),
                radius: 0.18,
            },
            Obstacle::Circle {
                center: Vec2::new(1.0, 0.05),
                radius: 0.18,
            },
        ];
        let (p, closest) = drive(Vec2::new(-2.0, 0.0), Vec2::new(3.0, 0.0), &obstacles, 400);
        assert!((p - Vec2::new(3.0, 0.0)).norm() < 0.05, "ended at {p:?}");
        assert!(closest > 0.0, "touched an obstacle: {closest}");
    }

    #[test]
    fn a_goal_inside_an_obstacle_is_moved_out() {
        let field = Field::default();
        let o = [Obstacle::Circle {
            center: Vec2::new(0.0, 0.0),
            radius: 0.5,
        }];
        let g = legal_goal(Vec2::new(0.1, 0.0), &o, &field, 0.1);
        assert!(g.norm() >= 0.6 - 1e-3, "{g:?}");
        let d = [Obstacle::Rect {
            min: Vec2::new(-6.5, -1.8),
            max: Vec2::new(-4.2, 1.8),
        }];
        let g = legal_goal(Vec2::new(-5.0, 0.0), &d, &field, 0.1);
        assert!(!d[0].contains(g, 0.09), "{g:?}");
    }
}
