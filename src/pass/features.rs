//! The feature vector x_k of one CACOP (action, receiver), normalized to [0, 1].
//!
//! Computed on the CPU from the interception (step, point) for every backend, so that the fast
//! path and the GPU path give the reference's features whenever they give its interceptions.
//! The scorer consumes [`Features::to_array`]; indices are the `idx::*` constants.
//!
//! | index | name | raw quantity | normalized by |
//! |---|---|---|---|
//! | 0 | receive_time | receiver's interception time k·Δt | 5 s (clamped to 1) |
//! | 1 | open_angle | goal angle seen from the point, minus what opponents cover | π |
//! | 2 | open_fraction | open_angle / whole goal angle | — |
//! | 3 | goal_distance | point → centre of the opponent goal | field diagonal |
//! | 4 | redirect_angle | between the ball's incoming direction and point → goal | π |
//! | 5 | time_margin | fastest opponent's interception time − receiver's | 2 s (clamped; 1 when no opponent gets the ball) |
//! | 6 | ball_speed | ball speed when received | kick.flat_max_speed |
//! | 7 | pass_distance | kick point → interception point | field diagonal |
//! | 8 | chip | 1 for a chip kick, 0 for flat | — |
//!
//! Opponents block the goal as discs of radius robot radius + ball radius at their current
//! positions, and only when they stand between the point and the goal line.

use crate::geometry::{Field, Vec2};
use std::f32::consts::PI;

/// Ball radius (m), added to the robot radius for blocking.
pub const BALL_RADIUS: f32 = 0.0215;
/// Receive times are divided by this (s).
pub const TIME_SCALE: f32 = 5.0;
/// Time margins are divided by this (s).
pub const MARGIN_SCALE: f32 = 2.0;

/// Number of features.
pub const N_FEATURES: usize = 9;

/// Named indices into the feature array.
pub mod idx {
    pub const RECEIVE_TIME: usize = 0;
    pub const OPEN_ANGLE: usize = 1;
    pub const OPEN_FRACTION: usize = 2;
    pub const GOAL_DISTANCE: usize = 3;
    pub const REDIRECT_ANGLE: usize = 4;
    pub const TIME_MARGIN: usize = 5;
    pub const BALL_SPEED: usize = 6;
    pub const PASS_DISTANCE: usize = 7;
    pub const CHIP: usize = 8;
}

/// Names in index order (for JSON and plots).
pub const NAMES: [&str; N_FEATURES] = [
    "receive_time",
    "open_angle",
    "open_fraction",
    "goal_distance",
    "redirect_angle",
    "time_margin",
    "ball_speed",
    "pass_distance",
    "chip",
];

/// The plain struct view of the feature array (all normalized).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Features {
    pub receive_time: f32,
    pub open_angle: f32,
    pub open_fraction: f32,
    pub goal_distance: f32,
    pub redirect_angle: f32,
    pub time_margin: f32,
    pub ball_speed: f32,
    pub pass_distance: f32,
    pub chip: f32,
}

impl Features {
    pub fn to_array(&self) -> [f32; N_FEATURES] {
        [
            self.receive_time,
            self.open_angle,
            self.open_fraction,
            self.goal_distance,
            self.redirect_angle,
            self.time_margin,
            self.ball_speed,
            self.pass_distance,
            self.chip,
        ]
    }

    pub fn from_array(a: [f32; N_FEATURES]) -> Self {
        Self {
            receive_time: a[idx::RECEIVE_TIME],
            open_angle: a[idx::OPEN_ANGLE],
            open_fraction: a[idx::OPEN_FRACTION],
            goal_distance: a[idx::GOAL_DISTANCE],
            redirect_angle: a[idx::REDIRECT_ANGLE],
            time_margin: a[idx::TIME_MARGIN],
            ball_speed: a[idx::BALL_SPEED],
            pass_distance: a[idx::PASS_DISTANCE],
            chip: a[idx::CHIP],
        }
    }
}

/// What the features of one CACOP are computed from.
#[derive(Clone, Copy, Debug)]
pub struct FeatureInput {
    /// Where the ball was kicked from.
    pub origin: Vec2,
    /// Where the receiver meets the ball.
    pub point: Vec2,
    /// Unit direction the ball travels in.
    pub ball_dir: Vec2,
    /// Ball speed at the interception (m/s).
    pub ball_speed: f32,
    /// Receiver's interception time (s).
    pub receive_time: f32,
    /// Fastest opponent's interception time (s), `None` when no opponent gets the ball.
    pub opponent_time: Option<f32>,
    pub chip: bool,
}

/// Fixed context of one sweep: geometry and the opponents that block the goal.
#[derive(Clone, Debug)]
pub struct FeatureContext {
    pub field: Field,
    pub opponents: Vec<Vec2>,
    /// Blocking radius (robot radius + ball radius).
    pub block_radius: f32,
    /// Ball speeds are divided by this (kick.flat_max_speed).
    pub speed_scale: f32,
}

impl FeatureContext {
    pub fn compute(&self, f: &FeatureInput) -> Features {
        let goal = self.field.their_goal();
        let diag = 2.0 * self.field.half_length.hypot(self.field.half_width);
        let (open, total) = open_goal_angle(
            f.point,
            self.field.their_posts(),
            &self.opponents,
            self.block_radius,
        );
        let margin = match f.opponent_time {
            Some(t) => ((t - f.receive_time).max(0.0) / MARGIN_SCALE).min(1.0),
            None => 1.0,
        };
        Features {
            receive_time: (f.receive_time / TIME_SCALE).min(1.0),
            open_angle: open / PI,
            open_fraction: if total > 0.0 { open / total } else { 0.0 },
            goal_distance: (goal - f.point).norm() / diag,
            redirect_angle: angle_between(f.ball_dir, goal - f.point) / PI,
            time_margin: margin,
            ball_speed: (f.ball_speed / self.speed_scale).clamp(0.0, 1.0),
            pass_distance: (f.point - f.origin).norm() / diag,
            chip: if f.chip { 1.0 } else { 0.0 },
        }
    }
}

/// Unsigned angle between two vectors (rad, in [0, π]); 0 when either is zero.
pub fn angle_between(a: Vec2, b: Vec2) -> f32 {
    if a.norm_squared() == 0.0 || b.norm_squared() == 0.0 {
        return 0.0;
    }
    upper_atan2((a.x * b.y - a.y * b.x).abs(), a.dot(&b))
}

/// atan2(y, x) for y ≥ 0 (not both 0), in [0, π], within 5e-7 rad (2 ulp of π): the
/// octant's ratio in [0, 1], Cephes' `atanf` on it (reduced by π/4 above tan π/8, a degree-9
/// odd polynomial), then the octant's symmetries. A few dozen instructions where libm's
/// `atan2f` took ≈ 130 here: the features call it a few times per CACOP, thousands of times
/// per sweep.
#[inline]
fn upper_atan2(y: f32, x: f32) -> f32 {
    use std::f32::consts::{FRAC_PI_2, FRAC_PI_4};
    let ax = x.abs();
    let steep = y > ax;
    let (num, den) = if steep { (ax, y) } else { (y, ax) };
    let r = num / den;
    // tan(π/8): above it, atan(r) = π/4 + atan((r − 1) / (r + 1)).
    let reduce = r > 0.414_213_57;
    let z = if reduce { (r - 1.0) / (r + 1.0) } else { r };
    let z2 = z * z;
    let poly = (((8.053_744_5e-2 * z2 - 1.387_768_5e-1) * z2 + 1.997_771_1e-1) * z2 - 3.333_295e-1)
        * z2
        * z
        + z;
    let t = if reduce { FRAC_PI_4 + poly } else { poly };
    let t = if steep { FRAC_PI_2 - t } else { t };
    if x < 0.0 { PI - t } else { t }
}

/// (open, total): the angle (rad) under which the goal between `posts` is seen from `p`, and how
/// much of it is not covered by discs of radius `radius` around `blockers` that stand between
/// `p` and the goal line.
///
/// Without trigonometry per blocker: a disc's shadow is the pair of its tangent directions,
/// clipped to the goal's cone by cross products, sorted by a pseudo-angle of their start and
/// merged by cross products (every direction involved lies inside the cone, which spans less
/// than π). Only the merged shadows' angles need an `atan2` each, and most points have none.
pub fn open_goal_angle(p: Vec2, posts: [Vec2; 2], blockers: &[Vec2], radius: f32) -> (f32, f32) {
    let cross = |a: Vec2, b: Vec2| a.x * b.y - a.y * b.x;
    // The cone's edges, counter-clockwise from `e0` to `e1`.
    let (r0, r1) = (posts[0] - p, posts[1] - p);
    let (e0, e1) = if cross(r0, r1) >= 0.0 {
        (r0, r1)
    } else {
        (r1, r0)
    };
    let total = angle_between(e0, e1);
    // On the goal line itself (a cone of π) the cross products would not order directions.
    if !(total > 0.0 && cross(e0, e1) > 0.0) {
        return (0.0, 0.0);
    }
    let axis = 0.5 * (posts[0] + posts[1]) - p;
    // The goal line's normal, pointing away from p.
    let line = posts[1] - posts[0];
    let normal = Vec2::new(-line.y, line.x).normalize();
    let beyond = if normal.dot(&(posts[0] - p)) >= 0.0 {
        normal
    } else {
        -normal
    };
    // A disc that lies wholly outside one of the cone's edges covers nothing. Kept a little
    // loose, so that a disc it skips would have covered nothing anyway.
    let (out0, out1) = (
        -radius * e0.norm() * (1.0 + 1e-3),
        -radius * e1.norm() * (1.0 + 1e-3),
    );
    // A key that grows with the angle from e0 over [0, π] (for directions counter-clockwise
    // of it): a total order to sort by, where comparing directions by cross products would
    // only be one up to rounding.
    let pseudo_angle = |v: Vec2| {
        let (x, y) = (e0.dot(&v), cross(e0, v).max(0.0));
        let r = y / (x.abs() + y).max(f32::MIN_POSITIVE);
        if x >= 0.0 { r } else { 2.0 - r }
    };
    // The shadows (sort key, start and end direction), on the stack for a team's worth of
    // blockers.
    let mut stack = [(0.0, Vec2::zeros(), Vec2::zeros()); 16];
    let mut heap = Vec::new();
    let mut n = 0;
    for &o in blockers {
        let d = o - p;
        // Behind the point (seen from the goal) or beyond the goal line: no block.
        if d.dot(&axis) <= 0.0 || (o - posts[0]).dot(&beyond) > radius {
            continue;
        }
        let dist2 = d.norm_squared();
        if dist2 <= radius * radius {
            return (0.0, total);
        }
        if cross(e0, d) < out0 || cross(d, e1) < out1 {
            continue;
        }
        // The tangent directions: d turned by ∓ the half angle asin(radius / |d|).
        let sin = radius / dist2.sqrt();
        let cos = (1.0 - sin * sin).max(0.0).sqrt();
        let mut start = Vec2::new(d.x * cos + d.y * sin, d.y * cos - d.x * sin);
        let mut end = Vec2::new(d.x * cos - d.y * sin, d.y * cos + d.x * sin);
        if cross(e0, start) < 0.0 {
            start = e0;
        }
        if cross(end, e1) < 0.0 {
            end = e1;
        }
        if cross(start, end) > 0.0 {
            if n < stack.len() {
                stack[n] = (pseudo_angle(start), start, end);
            } else {
                heap.push((pseudo_angle(start), start, end));
            }
            n += 1;
        }
    }
    let shadows = if n <= stack.len() {
        &mut stack[..n]
    } else {
        heap.extend_from_slice(&stack);
        &mut heap[..]
    };
    // By start direction: `a` before `b` when b lies counter-clockwise of a.
    shadows.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let mut blocked = 0.0;
    let mut cur: Option<(Vec2, Vec2)> = None;
    for &(_, s, e) in shadows.iter() {
        cur = match cur {
            // Starts before the current shadow ends: extend it to the later end.
            Some((cs, ce)) if cross(s, ce) >= 0.0 => {
                Some((cs, if cross(ce, e) > 0.0 { e } else { ce }))
            }
            Some((cs, ce)) => {
                blocked += angle_between(cs, ce);
                Some((s, e))
            }
            None => Some((s, e)),
        };
    }
    if let Some((cs, ce)) = cur {
        blocked += angle_between(cs, ce);
    }
    ((total - blocked).max(0.0), total)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx(opponents: Vec<Vec2>) -> FeatureContext {
        FeatureContext {
            field: Field::default(),
            opponents,
            block_radius: 0.09 + BALL_RADIUS,
            speed_scale: 6.5,
        }
    }

    fn input(point: Vec2, dir: Vec2) -> FeatureInput {
        FeatureInput {
            origin: Vec2::new(0.0, 0.0),
            point,
            ball_dir: dir,
            ball_speed: 2.0,
            receive_time: 1.0,
            opponent_time: Some(1.5),
            chip: false,
        }
    }

    #[test]
    fn open_goal_from_two_metres() {
        // Goal 1.8 m wide at x = 6: seen from (4, 0) under 2 atan(0.9 / 2).
        let f = ctx(vec![]).compute(&input(Vec2::new(4.0, 0.0), Vec2::new(1.0, 0.0)));
        let want = 2.0 * (0.9f32 / 2.0).atan();
        assert!(
            (f.open_angle * PI - want).abs() < 1e-5,
            "{}",
            f.open_angle * PI
        );
        assert!((f.open_fraction - 1.0).abs() < 1e-6);
        assert!((f.goal_distance - 2.0 / 15.0).abs() < 1e-6);
        assert!((f.receive_time - 0.2).abs() < 1e-6);
        assert!((f.time_margin - 0.25).abs() < 1e-6);
        assert!((f.pass_distance - 4.0 / 15.0).abs() < 1e-6);
        assert!((f.ball_speed - 2.0 / 6.5).abs() < 1e-6);
    }

    #[test]
    fn opponent_in_front_blocks_its_disc_and_one_behind_blocks_nothing() {
        let r = 0.09 + BALL_RADIUS;
        let p = Vec2::new(4.0, 0.0);
        let total = 2.0 * (0.9f32 / 2.0).atan();
        let f = ctx(vec![Vec2::new(5.0, 0.0)]).compute(&input(p, Vec2::new(1.0, 0.0)));
        let want = total - 2.0 * (r / 1.0).asin();
        assert!(
            (f.open_angle * PI - want).abs() < 1e-5,
            "{} vs {want}",
            f.open_angle * PI
        );
        let f = ctx(vec![Vec2::new(3.0, 0.0)]).compute(&input(p, Vec2::new(1.0, 0.0)));
        assert!((f.open_angle * PI - total).abs() < 1e-5);
        // Close in front: the disc covers the whole goal.
        let f = ctx(vec![Vec2::new(4.2, 0.0)]).compute(&input(p, Vec2::new(1.0, 0.0)));
        assert_eq!(f.open_angle, 0.0);
        assert_eq!(f.open_fraction, 0.0);
        // Two overlapping discs count once.
        let f = ctx(vec![Vec2::new(5.0, 0.0), Vec2::new(5.0, 0.01)])
            .compute(&input(p, Vec2::new(1.0, 0.0)));
        let want2 = total - ((r / 1.0).asin() + (0.01f32.atan() + (r / 1.00005f32).asin()));
        assert!(
            (f.open_angle * PI - want2).abs() < 1e-4,
            "{} vs {want2}",
            f.open_angle * PI
        );
    }

    /// The open angle equals a count of unblocked rays towards the goal, for points and
    /// blockers all over the half field (most blockers outside the goal's cone, some on its
    /// edges): the cone-edge shortcut skips only discs that cover nothing. (Blockers are kept
    /// a radius off the goal line, where a disc across it counts with its whole angle, and
    /// off the point itself.)
    #[test]
    fn open_angle_matches_rays() {
        let mut seed = 99u32;
        let mut rnd = |lo: f32, hi: f32| {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            lo + (hi - lo) * (seed >> 8) as f32 / (1u32 << 24) as f32
        };
        let posts = [Vec2::new(6.0, -0.9), Vec2::new(6.0, 0.9)];
        let r = 0.09 + BALL_RADIUS;
        for _ in 0..300 {
            let p = Vec2::new(rnd(0.0, 5.5), rnd(-4.5, 4.5));
            let blockers: Vec<Vec2> = (0..11)
                .map(|_| Vec2::new(rnd(p.x, 6.0 - r), rnd(-4.5, 4.5)))
                .filter(|o| (o - p).norm() > r)
                .collect();
            let (open, total) = open_goal_angle(p, posts, &blockers, r);
            let rays = 4000;
            let (a0, a1) = (
                (posts[0] - p).y.atan2((posts[0] - p).x),
                (posts[1] - p).y.atan2((posts[1] - p).x),
            );
            let free = (0..rays)
                .filter(|&i| {
                    let a = a0 + (a1 - a0) * (i as f32 + 0.5) / rays as f32;
                    let u = Vec2::new(a.cos(), a.sin());
                    let reach = (6.0 - p.x) / u.x;
                    blockers.iter().all(|&o| {
                        let d = o - p;
                        // The disc meets the segment from p to the goal line.
                        let along = d.dot(&u).clamp(0.0, reach);
                        (d - u * along).norm() >= r
                    })
                })
                .count();
            let want = total * free as f32 / rays as f32;
            assert!(
                (open - want).abs() < 2e-3 * total + 1e-4,
                "p {p:?} open {open} rays {want}"
            );
        }
    }

    /// The polynomial atan2 is within 5e-7 rad (2 ulp of π) of libm's over the whole upper
    /// half plane, its axes and octant boundaries included.
    #[test]
    fn upper_atan2_matches_libm() {
        let mut worst = 0.0f32;
        for i in 0..=200_000 {
            let a = PI * i as f32 / 200_000.0;
            for r in [1e-3f32, 0.7, 1.0, 25.0] {
                let (y, x) = ((r * a.sin()).max(0.0), r * a.cos());
                worst = worst.max((upper_atan2(y, x) - y.atan2(x)).abs());
            }
        }
        assert!(worst <= 5e-7, "worst {worst}");
        assert_eq!(upper_atan2(0.0, 1.0), 0.0);
        assert_eq!(upper_atan2(0.0, -1.0), PI);
        assert!((upper_atan2(1.0, 0.0) - PI / 2.0).abs() <= 1e-7);
    }

    #[test]
    fn redirect_angle_of_straight_and_square_passes() {
        // Ball rolling straight at the goal: nothing to redirect.
        let f = ctx(vec![]).compute(&input(Vec2::new(3.0, 0.0), Vec2::new(1.0, 0.0)));
        assert!(f.redirect_angle.abs() < 1e-6);
        // Square pass along +y to a receiver in front of the goal: a right angle.
        let f = ctx(vec![]).compute(&input(Vec2::new(3.0, 0.0), Vec2::new(0.0, 1.0)));
        assert!((f.redirect_angle - 0.5).abs() < 1e-6);
        // Ball coming back from the goal: a full turn.
        let f = ctx(vec![]).compute(&input(Vec2::new(3.0, 0.0), Vec2::new(-1.0, 0.0)));
        assert!((f.redirect_angle - 1.0).abs() < 1e-6);
        // No opponent gets the ball: full margin.
        let mut i = input(Vec2::new(3.0, 0.0), Vec2::new(1.0, 0.0));
        i.opponent_time = None;
        assert_eq!(ctx(vec![]).compute(&i).time_margin, 1.0);
    }

    #[test]
    fn array_and_struct_views_agree() {
        let f = ctx(vec![]).compute(&input(Vec2::new(1.0, 2.0), Vec2::new(0.6, 0.8)));
        assert_eq!(Features::from_array(f.to_array()), f);
        assert_eq!(f.to_array()[idx::REDIRECT_ANGLE], f.redirect_angle);
    }
}
