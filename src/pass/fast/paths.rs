//! Ball paths of every action from shared tables: the samples of [`Frame::sample`], bit for
//! bit, without sampling each action.
//!
//! A straight ball's position is `p0 + dir · distance(t)`, and `distance` depends only on the
//! ball's scalar state (start and switch speed, stop time), not on its direction. The 128
//! directions of one speed share that state up to the rounding of `|dir · speed|`, so a handful
//! of tables per speed serve every direction: a table holds `distance(i·Δt)` computed by the
//! physics code itself, and a sample's position costs two multiply-adds, computed only where
//! the search looks. A chip uses [`ChipBall::pos3`] while it hops and its rolling ball's table
//! after; whether a sample is reachable (height) is the same for every direction of a speed.
//!
//! Tables are keyed by the exact bits of that state, so positions equal the physics samples.
//! A table also holds each sample's distance along the kick line, exact for the action that
//! made it and within rounding (≪ [`ALONG_PAD`]) for the others; the search's bounds widen it
//! by that pad. Where the path ends (first sample outside the field) is found exactly: samples
//! whose table distance keeps them [`SAFE_MARGIN`] inside the field are inside; the others are
//! tested one by one. Where a table does not reach (it stops once the ball must have left the
//! field) the action falls back to [`Frame::sample`].

use super::super::frame::Frame;
use super::super::grid::Action;
use crate::config::KickMode;
use crate::geometry::Vec2;
use crate::physics::intercept::MAX_SAMPLES;
use crate::physics::{BallSample, ChipBall, StraightBall};
use rayon::prelude::*;
use rustc_hash::FxHashMap;

/// How far (m) a sample may lie from `origin + u · along` (the table's distance on the kick
/// line `u`): rounding of the direction, the hop points and the sums is about 1e-5 m at most.
pub const ALONG_PAD: f32 = 1e-4;
/// Samples whose table point lies this far (m) inside the field are inside.
const SAFE_MARGIN: f64 = 1e-3;

/// The exact state a table is computed from (f32 bits and the mode).
type Key = [u32; 7];

struct Table {
    /// Samples below `first` are a chip still hopping (positions from [`ChipBall::pos3`]).
    first: usize,
    /// Rolling distance `distance(i·Δt − t0)` for i ≥ first.
    dist: Vec<f32>,
    /// Distance along the kick line (see the module doc).
    along: Vec<f32>,
    /// Running maximum of `along`.
    along_max: Vec<f32>,
    reach: Vec<bool>,
    /// Whether the last entry is the step at which the ball is at rest (else the table stops
    /// because the ball must be out of the field by then, or at the sample cap).
    ends_at_rest: bool,
}

/// Every action's table.
pub struct PathTables {
    tables: Vec<Table>,
    /// Per action (grid order): its ball, made once (the keys need it, and so do the paths).
    balls: Vec<Ball>,
    /// Per action (grid order): index into `tables`.
    of_action: Vec<u32>,
    /// False when Δt is unusable: every action is sampled by [`Frame::sample`].
    usable: bool,
}

/// An action's ball: the rolling part, when the roll starts, when the path rests, the chip.
struct Ball {
    roll: StraightBall,
    t0: f32,
    stop: f32,
    chip: Option<ChipBall>,
}

fn ball_of(frame: &Frame, a: &Action) -> Ball {
    match a.mode {
        KickMode::Flat => {
            let b = StraightBall::along(
                &frame.ball,
                frame.origin,
                a.dir,
                a.speed,
                frame.ball.k_switch * a.speed,
            );
            Ball {
                roll: b,
                t0: 0.0,
                stop: b.stop_time(),
                chip: None,
            }
        }
        KickMode::Chip => {
            let c =
                ChipBall::kicked_with(&frame.ball, frame.origin, a.dir, a.speed, frame.chip_launch);
            Ball {
                roll: *c.roll(),
                t0: c.roll_start_time(),
                stop: c.stop_time(),
                chip: Some(c),
            }
        }
    }
}

impl Ball {
    /// The key: with the ball parameters fixed, (start speed, switch speed) determine the
    /// rolling ball's distance function (start speed reads as 0 only when it never moves, and
    /// then every distance is 0); the chip's hops depend on the kick speed alone.
    fn key(&self, a: &Action) -> Key {
        [
            (a.mode == KickMode::Chip) as u32,
            a.speed.to_bits(),
            self.roll.speed(0.0).to_bits(),
            self.roll.switch_speed().to_bits(),
            self.roll.stop_time().to_bits(),
            self.t0.to_bits(),
            self.stop.to_bits(),
        ]
    }

    /// Sample `i` (position, reachable) the physics way; `dist` = the table entry for i ≥ first.
    #[inline]
    fn sample(&self, i: usize, first: usize, dist: &[f32], dt: f32, height: f32) -> (Vec2, bool) {
        if i < first {
            let c = self.chip.as_ref().expect("only chips hop");
            let (p, z) = c.pos3(i as f32 * dt);
            (p, z <= height)
        } else {
            (
                self.roll.start_pos() + self.roll.dir() * dist[i],
                0.0 <= height,
            )
        }
    }
}

/// One action's path: positions on demand, along-line distances and reachability shared.
pub struct Path<'a> {
    /// Number of samples P_0..P_{n−1}.
    pub n: usize,
    pub along: &'a [f32],
    pub reach: &'a [bool],
    /// Whether the last sample is the ball at rest.
    pub last_at_rest: bool,
    source: Source<'a>,
}

enum Source<'a> {
    Table {
        ball: &'a Ball,
        first: usize,
        dist: &'a [f32],
        dt: f32,
        height: f32,
    },
    Samples(&'a [BallSample]),
}

impl Path<'_> {
    /// P_k (k < n), exactly the physics sample.
    #[inline]
    pub fn pos(&self, k: usize) -> Vec2 {
        match &self.source {
            Source::Table {
                ball,
                first,
                dist,
                dt,
                height,
            } => ball.sample(k, *first, dist, *dt, *height).0,
            Source::Samples(s) => s[k].pos,
        }
    }
}

impl Path<'_> {
    /// Where samples k0..k0 + len all roll on a table: (start, direction, distances of those
    /// samples), with P_k = start + direction · distance exactly as [`Path::pos`] computes it.
    #[inline]
    pub fn rolling(&self, k0: usize, len: usize) -> Option<(Vec2, Vec2, &[f32])> {
        match &self.source {
            Source::Table {
                ball, first, dist, ..
            } if k0 >= *first && k0 + len <= dist.len() => {
                Some((ball.roll.start_pos(), ball.roll.dir(), &dist[k0..k0 + len]))
            }
            _ => None,
        }
    }
}

/// Buffers for actions that fall back to [`Frame::sample`].
#[derive(Default)]
pub struct Fallback {
    samples: Vec<BallSample>,
    along: Vec<f32>,
    reach: Vec<bool>,
}

/// The largest s with `o + u·s` at least `m` inside the field (−∞ when `o` is not).
fn safe_reach(frame: &Frame, u: Vec2, m: f64) -> f64 {
    let (o, u) = (frame.origin, u);
    let mut s = f64::INFINITY;
    for (o, u, h) in [
        (o.x as f64, u.x as f64, frame.bounds.half_length as f64 - m),
        (o.y as f64, u.y as f64, frame.bounds.half_width as f64 - m),
    ] {
        if !(o.abs() <= h) {
            return f64::NEG_INFINITY;
        }
        if u > 0.0 {
            s = s.min((h - o) / u);
        } else if u < 0.0 {
            s = s.min((-h - o) / u);
        }
    }
    // The f64 arithmetic's own error is far below the margin; keep a hair more.
    s - 1e-6 * (1.0 + s.abs().min(1e6))
}

impl PathTables {
    pub fn new(frame: &Frame, actions: &[Action]) -> Self {
        let dt = frame.dt;
        let usable = dt > 0.0 && dt.is_finite();
        let mut tables: Vec<Table> = Vec::new();
        let mut of_action = Vec::with_capacity(actions.len());
        if !usable {
            return Self {
                tables,
                balls: Vec::new(),
                of_action,
                usable,
            };
        }
        // Any two points of the field are closer than this: a longer roll has left the field.
        let reach = 2.0 * (frame.bounds.half_length + frame.bounds.half_width) + 1.0;
        // Keys in parallel, tables numbered by first appearance, then built in parallel: each
        // is made by the first action with its key (whose along-line distances it holds
        // exactly), so the tables do not depend on the number of threads.
        let balls: Vec<Ball> = actions.par_iter().map(|a| ball_of(frame, a)).collect();
        let keys: Vec<Key> = balls.iter().zip(actions).map(|(b, a)| b.key(a)).collect();
        // A fast hasher: the keys are our own floats' bits, and this loop is serial.
        let mut number: FxHashMap<Key, u32> = FxHashMap::default();
        let mut makers = Vec::new();
        for (i, key) in keys.iter().enumerate() {
            let idx = *number.entry(*key).or_insert_with(|| {
                makers.push(i);
                (makers.len() - 1) as u32
            });
            of_action.push(idx);
        }
        tables = makers
            .par_iter()
            .map(|&i| Self::table(frame, &actions[i], &balls[i], reach))
            .collect();
        Self {
            tables,
            balls,
            of_action,
            usable,
        }
    }

    fn table(frame: &Frame, a: &Action, ball: &Ball, reach: f32) -> Table {
        let dt = frame.dt;
        // Room for every sample up to rest (tables that stop once the ball must be out of the
        // field are shorter): growing four vectors step by step cost more than filling them.
        let len = ((ball.stop / dt).max(0.0) as usize)
            .saturating_add(2)
            .min(MAX_SAMPLES);
        let mut t = Table {
            first: usize::MAX,
            dist: Vec::with_capacity(len),
            along: Vec::with_capacity(len),
            along_max: Vec::with_capacity(len),
            reach: Vec::with_capacity(len),
            ends_at_rest: false,
        };
        let mut run_max = f32::NEG_INFINITY;
        for i in 0..MAX_SAMPLES {
            let time = i as f32 * dt;
            let d = if time >= ball.t0 {
                t.first = t.first.min(i);
                ball.roll.distance(time - ball.t0)
            } else {
                0.0
            };
            t.dist.push(d);
            let (p, r) = ball.sample(i, t.first.min(i + 1), &t.dist, dt, frame.robot_height);
            let al = (p - frame.origin).dot(&a.dir);
            run_max = run_max.max(al);
            t.along.push(al);
            t.along_max.push(run_max);
            t.reach.push(r);
            if time >= ball.stop {
                t.ends_at_rest = true;
                break;
            }
            if d > reach {
                break;
            }
        }
        t.first = t.first.min(t.dist.len());
        t
    }

    /// The path of action `index` (`a`); `fb` holds it when the tables cannot.
    pub fn path<'a>(
        &'a self,
        frame: &Frame,
        index: usize,
        a: &Action,
        fb: &'a mut Fallback,
    ) -> Path<'a> {
        if self.usable {
            let table = &self.tables[self.of_action[index] as usize];
            let ball = &self.balls[index];
            let len = table.dist.len();
            // Samples up to k0 are surely inside; test the rest one by one.
            let safe = safe_reach(frame, a.dir, SAFE_MARGIN);
            let k0 = table.along_max.partition_point(|&m| (m as f64) <= safe);
            let mut n = k0;
            while n < len {
                let (p, _) = ball.sample(n, table.first, &table.dist, frame.dt, 0.0);
                if !frame.bounds.contains(p) {
                    break;
                }
                n += 1;
            }
            if n < len || table.ends_at_rest || len >= MAX_SAMPLES {
                return Path {
                    n,
                    along: &table.along[..n],
                    reach: &table.reach[..n],
                    last_at_rest: n == len && table.ends_at_rest,
                    source: Source::Table {
                        ball,
                        first: table.first,
                        dist: &table.dist,
                        dt: frame.dt,
                        height: frame.robot_height,
                    },
                };
            }
        }
        // The table stopped early with the ball still inside, or Δt is unusable.
        frame.sample(a, &mut fb.samples);
        fb.along.clear();
        fb.along.extend(
            fb.samples
                .iter()
                .map(|s| (s.pos - frame.origin).dot(&a.dir)),
        );
        fb.reach.clear();
        fb.reach.extend(fb.samples.iter().map(|s| s.reachable));
        Path {
            n: fb.samples.len(),
            along: &fb.along,
            reach: &fb.reach,
            last_at_rest: fb.samples.last().is_some_and(|s| s.at_rest),
            source: Source::Samples(&fb.samples),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::geometry::Field;
    use crate::pass::{ActionGrid, Scene};

    /// Every direction of one (mode, speed) shares its table: kicks are built from direction
    /// and speed apart (`StraightBall::along`), so their distances do not depend on how
    /// |dir · speed| rounds.
    #[test]
    fn one_table_per_mode_and_speed() {
        let config = Config::default();
        let grid = ActionGrid::from_config(&config);
        let scene = Scene::random(5, Field::default());
        let frame = Frame::new(&config, &scene.world, scene.leader, scene.goalie).unwrap();
        let tables = PathTables::new(&frame, grid.actions());
        assert!(tables.usable);
        assert_eq!(tables.tables.len(), 2 * grid.speeds as usize);
    }
}
