//! The reference sweep: the obvious loops over every action and every robot, each calling the
//! physics definition of the first interception. The oracle the fast path and the GPU path are
//! held to; keep it simple. Actions run in parallel (rayon) only to keep the tests quick: the
//! order of the work changes nothing in the result.

use super::frame::{Frame, Hit, Outcome, earlier};
use super::grid::Action;
use super::scene::Team;
use crate::physics::intercept;
use rayon::prelude::*;

/// The outcome of every action, in grid order.
pub fn outcomes(frame: &Frame, actions: &[Action]) -> Vec<Outcome> {
    actions
        .par_iter()
        .map_init(Vec::new, |samples, action| {
            frame.sample(action, samples);
            let mut out = Outcome::default();
            for r in &frame.robots {
                let Some(i) = intercept(samples, frame.dt, r.pos, r.vel, r.vmax, r.amax) else {
                    continue;
                };
                let hit = Some(Hit {
                    id: r.id,
                    k: i.k,
                    point: i.point,
                });
                match r.team {
                    Team::Ours => out.ours = earlier(out.ours, hit),
                    Team::Theirs => out.theirs = earlier(out.theirs, hit),
                }
            }
            out
        })
        .collect()
}
