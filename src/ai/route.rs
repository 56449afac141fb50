//! The shortest way round several obstacles at once: a visibility graph over the points round
//! every obstacle near the way, searched with A*.
//!
//! [`super::motion`] steers round the first obstacle in the way by one of its waypoints and
//! looks no further. Where that waypoint's way on to the goal is blocked too (a robot of ours
//! at the corner of their defense area with an opponent beside it), its choice flipped from
//! frame to frame and the robot swung to and fro: a free-kick taker stood 6 s at the edge of
//! their area before it reached the ball. A route that is shortest over all obstacles keeps
//! its side, as walking along it makes it shorter still.

use super::motion::Obstacle;
use crate::geometry::{Field, Vec2};

/// Points round a disc or a capsule end, every 60°.
const AROUND: usize = 6;
/// Obstacles further than this (m) from the straight way are left out of the graph.
const CORRIDOR: f32 = 1.0;

/// The first waypoint of the shortest way from `pos` to `goal` that keeps `clearance` off every
/// obstacle, and the length of the way after it (m); `None` when no way is found or the
/// straight one is clear.
pub fn first_waypoint(
    pos: Vec2,
    goal: Vec2,
    obstacles: &[Obstacle],
    field: &Field,
    clearance: f32,
) -> Option<(Vec2, f32)> {
    let near: Vec<&Obstacle> = obstacles
        .iter()
        .filter(|o| distance_to_segment(o, pos, goal) < CORRIDOR)
        .collect();
    let margin = clearance * 0.9;
    let clear = |a: Vec2, b: Vec2| !near.iter().any(|o| blocked(o, a, b, margin));
    if clear(pos, goal) {
        return None;
    }
    let mut points = vec![pos, goal];
    for o in &near {
        points.extend(
            corners(o, clearance)
                .into_iter()
                .filter(|p| field.contains(*p, field.boundary_width * 0.5))
                .filter(|p| !near.iter().any(|x| x.contains(*p, margin))),
        );
    }
    let mm = |a: Vec2, b: Vec2| ((a - b).norm() * 1000.0).round() as u32;
    // Each pair is tested once (A* looks at an edge from both of its ends).
    let n = points.len();
    let seen = std::cell::RefCell::new(vec![None::<bool>; n * n]);
    let (path, _) = pathfinding::prelude::astar(
        &0usize,
        |&i| {
            let from = points[i];
            let mut seen = seen.borrow_mut();
            (0..n)
                .filter(|&j| {
                    j != i
                        && match seen[i * n + j] {
                            Some(c) => c,
                            None => {
                                let c = clear(from, points[j]);
                                seen[i * n + j] = Some(c);
                                seen[j * n + i] = Some(c);
                                c
                            }
                        }
                })
                .map(|j| (j, mm(from, points[j])))
                .collect::<Vec<_>>()
        },
        |&j| mm(points[j], goal),
        |&j| j == 1,
    )?;
    let first = points[*path.get(1)?];
    let rest: f32 = path
        .windows(2)
        .skip(1)
        .map(|w| (points[w[1]] - points[w[0]]).norm())
        .sum();
    Some((first, rest))
}

/// The graph's points round `o`: a ring round discs, round both ends of capsules, the
/// corners of rectangles (a little outside the clearance, as the detour's own waypoints).
fn corners(o: &Obstacle, clearance: f32) -> Vec<Vec2> {
    let ring = |c: Vec2, r: f32| {
        (0..AROUND).map(move |k| {
            let a = k as f32 * std::f32::consts::TAU / AROUND as f32;
            c + Vec2::new(a.cos(), a.sin()) * r
        })
    };
    match *o {
        Obstacle::Circle { center, radius } => ring(center, (radius + clearance) * 1.15).collect(),
        Obstacle::Capsule { a, b, radius } => {
            let r = (radius + clearance) * 1.15;
            ring(a, r).chain(ring(b, r)).collect()
        }
        // A box's waypoints do not depend on where the robot comes from.
        Obstacle::Rect { .. } => o.waypoints(Vec2::zeros(), clearance),
    }
}

/// Whether the segment `a`–`b` comes within `margin` of `o`: [`Obstacle::blocks`], with an
/// exact test for rectangles (its 2 cm sampling is too slow for a graph's many segments). A
/// segment that starts inside a disc and leads out of it is not blocked by it.
fn blocked(o: &Obstacle, a: Vec2, b: Vec2, margin: f32) -> bool {
    match *o {
        Obstacle::Rect { min, max } => {
            segment_hits_box(a, b, min - Vec2::repeat(margin), max + Vec2::repeat(margin))
        }
        _ => o.blocks(a, b, margin),
    }
}

/// Liang–Barsky: whether the segment `a`–`b` meets the box `lo`–`hi`.
fn segment_hits_box(a: Vec2, b: Vec2, lo: Vec2, hi: Vec2) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for k in 0..2 {
        if d[k].abs() < 1e-9 {
            if a[k] < lo[k] || a[k] > hi[k] {
                return false;
            }
        } else {
            let (mut u, mut v) = ((lo[k] - a[k]) / d[k], (hi[k] - a[k]) / d[k]);
            if u > v {
                std::mem::swap(&mut u, &mut v);
            }
            t0 = t0.max(u);
            t1 = t1.min(v);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// How far `o` lies from the segment `a`–`b` (m; 0 when it touches it), roughly for
/// rectangles (from their centre, less half their diagonal).
fn distance_to_segment(o: &Obstacle, a: Vec2, b: Vec2) -> f32 {
    use super::motion::{dist_point_segment, dist_segment_segment};
    match *o {
        Obstacle::Circle { center, radius } => (dist_point_segment(center, a, b) - radius).max(0.0),
        Obstacle::Capsule { a: c, b: d, radius } => {
            (dist_segment_segment(a, b, c, d) - radius).max(0.0)
        }
        Obstacle::Rect { min, max } => {
            if segment_hits_box(a, b, min, max) {
                0.0
            } else {
                let centre = (min + max) / 2.0;
                (dist_point_segment(centre, a, b) - (max - min).norm() / 2.0).max(0.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc(x: f32, y: f32) -> Obstacle {
        Obstacle::Circle {
            center: Vec2::new(x, y),
            radius: 0.18,
        }
    }

    #[test]
    fn the_straight_way_needs_no_route() {
        let f = Field::default();
        let obs = [disc(0.0, 1.0)];
        assert!(
            first_waypoint(Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0), &obs, &f, 0.12).is_none()
        );
    }

    #[test]
    fn a_wall_of_robots_is_passed_by_its_gap() {
        // Five robots in a row across the way, the third straight ahead, a gap between it and
        // the fourth: the route goes through the gap, not round the ends of the row.
        let f = Field::default();
        let obs: Vec<Obstacle> = [-1.2, -0.6, 0.0, 1.2, 1.8]
            .iter()
            .map(|&y| disc(0.0, y))
            .collect();
        let (w, rest) =
            first_waypoint(Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0), &obs, &f, 0.12).unwrap();
        let total = (w - Vec2::new(-1.0, 0.0)).norm() + rest;
        assert!(
            total < 2.4,
            "the way through the gap is about 2 m, not {total}"
        );
        for o in &obs {
            assert!(
                !o.contains(w, 0.1),
                "the waypoint {w:?} lies in an obstacle"
            );
        }
    }

    #[test]
    fn a_box_with_a_robot_at_its_corner_is_passed_round_the_robot() {
        // Their defense area with one robot at its corner and another just off it (the
        // free-kick taker's way from the seed-277 match): a way is found and it keeps out of
        // both robots and the box.
        let f = Field::default();
        let area = Obstacle::Rect {
            min: Vec2::new(3.9, -2.1),
            max: Vec2::new(6.3, 2.1),
        };
        let obs = [area, disc(3.8, 1.9), disc(4.2, 2.7), disc(3.95, 0.9)];
        let start = Vec2::new(3.6, 1.4);
        let goal = Vec2::new(5.16, 2.57);
        let (w, rest) = first_waypoint(start, goal, &obs, &f, 0.12).unwrap();
        assert!(rest < 3.0, "the way is {rest} m after its first point");
        for o in &obs {
            assert!(
                !blocked(o, start, w, 0.1),
                "the first leg {start:?}–{w:?} crosses {o:?}"
            );
        }
    }

    #[test]
    fn segments_meet_boxes_exactly() {
        let (lo, hi) = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0));
        assert!(segment_hits_box(
            Vec2::new(-1.0, 0.5),
            Vec2::new(2.0, 0.5),
            lo,
            hi
        ));
        assert!(!segment_hits_box(
            Vec2::new(-1.0, 1.2),
            Vec2::new(2.0, 1.2),
            lo,
            hi
        ));
        assert!(!segment_hits_box(
            Vec2::new(-1.0, 0.0),
            Vec2::new(0.0, 2.0),
            lo,
            hi
        ));
        assert!(segment_hits_box(
            Vec2::new(0.5, 0.5),
            Vec2::new(0.6, 0.6),
            lo,
            hi
        ));
        assert!(!segment_hits_box(
            Vec2::new(1.5, -1.0),
            Vec2::new(2.5, 3.0),
            lo,
            hi
        ));
    }
}
