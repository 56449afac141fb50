//! Where the supporters stand: near the spots of the team's shape, at the point that offers the
//! best pass (the paper's conclusion: off-ball robots choose their positions by the feasible
//! set they would offer). A marked supporter walks out of its marker's shadow.
//!
//! The full sweep is the leader's (one per frame); for the spots a cheap stand-in of the same
//! question is enough: would a pass from the ball to this point get there before any opponent
//! can step into its way, and what is the shot from there worth? Each candidate point is
//! judged by
//! * the lane margin: over points along the straight pass, the least time an opponent needs to
//!   reach the point minus the time the ball needs (time-optimal from rest, at the opponents'
//!   limits; the ball at a typical pass speed), clamped, in seconds;
//! * the open angle at their goal from there (`skills::best_shot`), for the best few only;
//! * the walk from the shape's spot, and room from the other supporters.
//!
//! The last choice of each spot keeps a bonus, so a supporter does not hop between two
//! equally open points every frame.

use super::skills::best_shot;
use crate::geometry::{Field, Vec2};
use crate::world::World;
use std::collections::HashMap;

/// Mean speed (m/s) of a pass over its way (a 4 m pass leaves at ~4.3 m/s and arrives at ~1.5).
const PASS_SPEED: f32 = 3.0;
/// Opponents need this long (s) to see a pass and start.
const REACTION: f32 = 0.1;
/// Distance (m) from an opponent's centre at which it touches the ball (body + ball).
const REACH: f32 = 0.09 + 0.0215;
/// The lane margin counts up to this (s): beyond it a lane is as good as free.
const MARGIN_CAP: f32 = 0.6;
/// Rings (m) around the shape's spot that are tried, each at [`DIRECTIONS`] points.
const RINGS: [f32; 2] = [0.5, 1.0];
const DIRECTIONS: usize = 8;
/// Candidates per spot whose shot is judged too (the best by lane margin).
const SHOT_CHECKED: usize = 4;
/// Value weights: per second of lane margin, per radian of open goal, per metre walked away from
/// the shape's spot, and the bonus of last frame's choice.
const W_MARGIN: f32 = 2.0;
const W_OPEN: f32 = 4.0;
const W_WALK: f32 = 0.4;
const KEEP_BONUS: f32 = 0.15;
/// Two supporters closer than this (m) offer the same pass: the later one pays for it.
const ROOM: f32 = 1.0;
const CROWD_COST: f32 = 0.6;
/// No point this close (m) to the ball: a pass needs length.
const MIN_FROM_BALL: f32 = 1.0;

/// The opponents' acceleration and top speed (m/s², m/s), for their time to a point.
#[derive(Clone, Copy, Debug)]
pub struct OpponentLimits {
    pub acc: f32,
    pub vel: f32,
}

/// Time (s) a robot at rest needs to bring its centre `d` metres, accelerating at `acc` up to
/// `vel` and not stopping there.
fn time_to_cover(d: f32, l: OpponentLimits) -> f32 {
    let d = d.max(0.0);
    let d_acc = l.vel * l.vel / (2.0 * l.acc);
    if d <= d_acc {
        (2.0 * d / l.acc).sqrt()
    } else {
        l.vel / l.acc + (d - d_acc) / l.vel
    }
}

/// The least time (s) by which the ball passed from `ball` to `p` is ahead of every opponent
/// along the way, capped at [`MARGIN_CAP`]; negative when one gets in first.
pub fn lane_margin(world: &World, ball: Vec2, p: Vec2, limits: OpponentLimits) -> f32 {
    const SAMPLES: usize = 8;
    let d = (p - ball).norm();
    let mut margin = MARGIN_CAP;
    for k in 1..=SAMPLES {
        let s = k as f32 / SAMPLES as f32;
        let q = ball + (p - ball) * s;
        let t_ball = d * s / PASS_SPEED;
        for t in &world.theirs {
            let t_opp = REACTION + time_to_cover((t.pos - q).norm() - REACH, limits);
            margin = margin.min(t_opp - t_ball);
        }
    }
    margin
}

/// The points tried for a spot: the spot and its rings, those inside the playable region.
fn candidates(field: &Field, spot: Vec2, keep: impl Fn(Vec2) -> bool) -> Vec<Vec2> {
    let mut out = vec![spot];
    for r in RINGS {
        for k in 0..DIRECTIONS {
            let a = k as f32 * std::f32::consts::TAU / DIRECTIONS as f32;
            let p = spot + Vec2::new(a.cos(), a.sin()) * r;
            let inside = p.x.abs() < field.half_length - 0.3 && p.y.abs() < field.half_width - 0.3;
            if inside && keep(p) {
                out.push(p);
            }
        }
    }
    out
}

/// Picks, in order, each supporter's point near its shape spot (`spots`: slot name and spot),
/// given the ball and last frame's picks (`last`, updated). `keep` says which points are
/// playable (outside the defense areas, inside what the situation allows).
pub fn open_spots(
    world: &World,
    ball: Vec2,
    spots: &[(String, Vec2)],
    limits: OpponentLimits,
    last: &mut HashMap<String, Vec2>,
    keep: impl Fn(Vec2) -> bool,
) -> Vec<Vec2> {
    let field = &world.field;
    let mut chosen: Vec<Vec2> = Vec::with_capacity(spots.len());
    let mut picked: HashMap<String, Vec2> = HashMap::with_capacity(spots.len());
    for (name, spot) in spots {
        let mut cands = candidates(field, *spot, &keep);
        let previous = last
            .get(name)
            .copied()
            .filter(|p| (p - spot).norm() <= RINGS[RINGS.len() - 1] + 0.05 && keep(*p));
        if let Some(p) = previous {
            cands.push(p);
        }
        let base = |p: Vec2| {
            let crowd = chosen.iter().filter(|c| (*c - p).norm() < ROOM).count() as f32;
            let near_ball = if (p - ball).norm() < MIN_FROM_BALL {
                1.0
            } else {
                0.0
            };
            let kept = if previous == Some(p) { KEEP_BONUS } else { 0.0 };
            W_MARGIN * lane_margin(world, ball, p, limits)
                - W_WALK * (p - spot).norm()
                - CROWD_COST * (crowd + near_ball)
                + kept
        };
        let mut valued: Vec<(Vec2, f32)> = cands.into_iter().map(|p| (p, base(p))).collect();
        valued.sort_by(|a, b| b.1.total_cmp(&a.1));
        valued.truncate(SHOT_CHECKED);
        let best = valued
            .into_iter()
            .map(|(p, v)| {
                let open = best_shot(world, p, None).map_or(0.0, |(_, a)| a);
                (p, v + W_OPEN * open)
            })
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(*spot, |(p, _)| p);
        chosen.push(best);
        picked.insert(name.clone(), best);
    }
    *last = picked;
    chosen
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{Ball, Robot};

    const LIMITS: OpponentLimits = OpponentLimits { acc: 4.5, vel: 3.0 };

    fn world(theirs: &[(f32, f32)]) -> World {
        let mut w = World::empty(Field::default());
        w.ball = Some(Ball::at_rest(Vec2::zeros()));
        for (i, (x, y)) in theirs.iter().enumerate() {
            w.theirs
                .push(Robot::at_rest(i as u32, Vec2::new(*x, *y), 0.0));
        }
        w
    }

    #[test]
    fn an_opponent_on_the_lane_makes_the_margin_negative() {
        let w = world(&[(1.5, 0.0)]);
        let blocked = lane_margin(&w, Vec2::zeros(), Vec2::new(3.0, 0.0), LIMITS);
        let free = lane_margin(&w, Vec2::zeros(), Vec2::new(0.0, 3.0), LIMITS);
        assert!(blocked < 0.0, "{blocked}");
        assert!(free > 0.3, "{free}");
    }

    #[test]
    fn a_marked_supporter_steps_out_of_its_markers_shadow() {
        // The shape's spot at (2.5, 1.8); a marker stands between it and the ball.
        let spot = Vec2::new(2.5, 1.8);
        let marker = spot * 0.85;
        let w = world(&[(marker.x, marker.y)]);
        let mut last = HashMap::new();
        let spots = vec![("support0".to_string(), spot)];
        let picked = open_spots(&w, Vec2::zeros(), &spots, LIMITS, &mut last, |_| true);
        let p = picked[0];
        assert!(p != spot, "stayed in the shadow");
        assert!(
            lane_margin(&w, Vec2::zeros(), p, LIMITS)
                > lane_margin(&w, Vec2::zeros(), spot, LIMITS) + 0.2,
            "{p:?}"
        );
        assert!((p - spot).norm() <= 1.0 + 1e-4, "{p:?}");
        assert_eq!(last.get("support0"), Some(&p));
        // Nothing changed: the same pick again (the kept bonus holds it).
        let again = open_spots(&w, Vec2::zeros(), &spots, LIMITS, &mut last, |_| true);
        assert_eq!(again[0], p);
    }

    #[test]
    fn two_supporters_near_one_spot_do_not_crowd() {
        let w = world(&[(-3.0, -2.5)]);
        let mut last = HashMap::new();
        let spots = vec![
            ("support0".to_string(), Vec2::new(2.0, 1.5)),
            ("support1".to_string(), Vec2::new(2.2, 1.6)),
        ];
        let picked = open_spots(&w, Vec2::zeros(), &spots, LIMITS, &mut last, |_| true);
        assert!((picked[0] - spots[0].1).norm() <= 1.0 + 1e-4, "{picked:?}");
        assert!((picked[0] - picked[1]).norm() >= ROOM - 1e-4, "{picked:?}");
    }

    #[test]
    fn points_outside_the_playable_region_are_never_picked() {
        let w = world(&[(1.6, 1.2)]);
        let mut last = HashMap::new();
        let spots = vec![("support0".to_string(), Vec2::new(2.0, 1.5))];
        let keep = |p: Vec2| p.y <= 1.5;
        let picked = open_spots(&w, Vec2::zeros(), &spots, LIMITS, &mut last, keep);
        assert!(picked[0].y <= 1.5, "{picked:?}");
    }
}
