//! The scorers inside the real team: an adapter to the pass planner's `CacopScorer` hook, a
//! simulator team that plays `ai::Team` with a chosen scorer, and the head-to-head series
//! (`tikitaka eval match`): the same team with the MLP against itself with the linear scorer.

use super::{FeatureVec, Scorer};
use crate::ai::Team;
use crate::ai::sim_team::SimTeam;
use crate::ai::sweep_planner::{CacopScorer, SweepPassPlanner};
use crate::config::{Config, TeamColor};
use crate::io::FileSink;
use crate::pass::Cacop;
use crate::sim::match_runner::{MatchReport, MatchRunner};
use rayon::prelude::*;

/// A [`Scorer`] as the pass planner's CACOP scorer.
pub struct ScorerAdapter(pub Box<dyn Scorer>);

impl CacopScorer for ScorerAdapter {
    fn score(&mut self, cacops: &[Cacop]) -> Vec<f32> {
        let f: Vec<FeatureVec> = cacops.iter().map(|c| c.features.to_array()).collect();
        self.0.score_batch(&f)
    }
}

/// `ai::Team` whose pass planner ranks the feasible set with `scorer`, as a simulator team.
pub struct ScoredTeam;

impl ScoredTeam {
    #[allow(clippy::new_ret_no_self)]
    pub fn new(color: TeamColor, config: &Config, scorer: Box<dyn Scorer>) -> SimTeam {
        let name = format!("ai+{}", scorer.name());
        SimTeam::with_team(color, config, &name, |config| {
            let planner = SweepPassPlanner::new(
                config,
                Some(Box::new(ScorerAdapter(scorer))),
                crate::pass::pipeline::Delivery::NextTick,
            );
            Team::with_planner(config, Box::new(planner))
        })
    }
}

/// Result of a head-to-head series, from the first scorer's side.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SeriesReport {
    pub first: String,
    pub second: String,
    pub matches: usize,
    pub wins: usize,
    pub draws: usize,
    pub losses: usize,
    /// (wins + draws / 2) / matches.
    pub win_rate: f64,
    pub goals_for: u32,
    pub goals_against: u32,
    pub seconds_per_match: f64,
}

/// Plays `matches` matches of `first` against `second` (colours alternate, match i seeded
/// `seed + i`), in parallel over the cores.
pub fn series(
    config: &Config,
    first: &(dyn Fn() -> anyhow::Result<Box<dyn Scorer>> + Sync),
    second: &(dyn Fn() -> anyhow::Result<Box<dyn Scorer>> + Sync),
    matches: usize,
    seconds: f64,
    seed: u64,
) -> anyhow::Result<SeriesReport> {
    anyhow::ensure!(
        seconds.is_finite() && seconds > 0.0,
        "--seconds must be positive, is {seconds}"
    );
    let mut config = config.clone();
    config.sim.referee.half_seconds = (seconds / 2.0) as f32;
    let limit = crate::sim::match_runner::match_limit(&config, seconds);
    let results: Vec<anyhow::Result<(u32, u32)>> = (0..matches)
        .into_par_iter()
        .map(|i| {
            let first_blue = i % 2 == 0;
            let (a, b) = (first()?, second()?);
            let (blue, yellow): (Box<dyn Scorer>, Box<dyn Scorer>) =
                if first_blue { (a, b) } else { (b, a) };
            let blue = Box::new(ScoredTeam::new(TeamColor::Blue, &config, blue));
            let yellow = Box::new(ScoredTeam::new(TeamColor::Yellow, &config, yellow));
            let mut runner: MatchRunner<FileSink> =
                MatchRunner::new(&config, seed + i as u64, blue, yellow);
            let rep: MatchReport = runner.run(limit, false)?;
            let (gb, gy) = (rep.blue.goals, rep.yellow.goals);
            Ok(if first_blue { (gb, gy) } else { (gy, gb) })
        })
        .collect();
    let mut rep = SeriesReport {
        first: first()?.name().to_string(),
        second: second()?.name().to_string(),
        matches,
        wins: 0,
        draws: 0,
        losses: 0,
        win_rate: 0.0,
        goals_for: 0,
        goals_against: 0,
        seconds_per_match: seconds,
    };
    for r in results {
        let (f, a) = r?;
        rep.goals_for += f;
        rep.goals_against += a;
        match f.cmp(&a) {
            std::cmp::Ordering::Greater => rep.wins += 1,
            std::cmp::Ordering::Equal => rep.draws += 1,
            std::cmp::Ordering::Less => rep.losses += 1,
        }
    }
    rep.win_rate = if matches == 0 {
        0.0
    } else {
        (rep.wins as f64 + 0.5 * rep.draws as f64) / matches as f64
    };
    Ok(rep)
}
