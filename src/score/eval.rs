//! The paper's passing experiment: 4 attackers that only pass against 4 defenders that only
//! defend; the completed-pass rate and the mean threat of the passes, per scorer, on the same
//! seeded starts (so two scorers are compared on identical situations).

use super::episode::{self, Defenders, EpisodeParams, Loss, Step};
use super::reward::Outcome;
use super::{Scorer, argmax};
use crate::config::{Config, SweepBackend};
use crate::pass::Sweeper;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Figures of one run (`--json` prints exactly these keys).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct EvalReport {
    pub scorer: String,
    pub defenders: Defenders,
    pub episodes: usize,
    pub attempted: usize,
    pub completed: usize,
    pub completed_rate: f64,
    /// Mean reward per attempted pass: e^(−x/4.33) (+ bonuses) at the catch point of a
    /// completed pass, 0 for a lost one.
    pub mean_threat: f64,
    /// Mean e^(−x/4.33) at the planned point of every attempted pass (how ambitious).
    pub mean_planned_threat: f64,
    /// Lost passes by cause.
    pub lost_intercepted: usize,
    pub lost_out: usize,
    pub lost_defense_area: usize,
    pub lost_timeout: usize,
}

/// Sums up played episodes.
pub fn report(
    scorer: &str,
    defenders: Defenders,
    episodes: &[Vec<Step>],
    field: &crate::geometry::Field,
) -> EvalReport {
    let steps: Vec<&Step> = episodes.iter().flatten().collect();
    let attempted = steps.len();
    let completed = steps
        .iter()
        .filter(|s| s.outcome == Outcome::Received)
        .count();
    let div = |x: f64| {
        if attempted == 0 {
            0.0
        } else {
            x / attempted as f64
        }
    };
    let lost = |l: Loss| steps.iter().filter(|s| s.loss == Some(l)).count();
    EvalReport {
        lost_intercepted: lost(Loss::Intercepted),
        lost_out: lost(Loss::Out),
        lost_defense_area: lost(Loss::DefenseArea),
        lost_timeout: lost(Loss::Timeout),
        scorer: scorer.to_string(),
        defenders,
        episodes: episodes.len(),
        attempted,
        completed,
        completed_rate: div(completed as f64),
        mean_threat: div(steps.iter().map(|s| s.reward as f64).sum()),
        mean_planned_threat: div(steps
            .iter()
            .map(|s| super::reward::threat(field, s.planned) as f64)
            .sum()),
    }
}

/// Seed of episode `i` of a run seeded `seed` (start and noise).
pub fn episode_seed(seed: u64, i: usize) -> u64 {
    seed.wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(i as u64)
}

/// Plays `episodes` greedy episodes with clones of `scorer`, in parallel over the cores.
pub fn run<S: Scorer + Clone + Sync>(
    config: &Config,
    scorer: &S,
    params: &EpisodeParams,
    episodes: usize,
    seed: u64,
) -> Vec<Vec<Step>> {
    (0..episodes)
        .into_par_iter()
        .map_init(
            || {
                (
                    Sweeper::with_backend(config, SweepBackend::Cpu),
                    scorer.clone(),
                )
            },
            |(sweeper, scorer), i| {
                let s = episode_seed(seed, i);
                let world =
                    episode::random_4v4(s, &crate::geometry::Field::from_config(&config.field));
                let mut rng = ChaCha8Rng::seed_from_u64(s ^ 0xA5A5);
                episode::play(
                    config,
                    sweeper,
                    world,
                    0,
                    params,
                    &mut rng,
                    &mut |_, f, _| argmax(&scorer.score_batch(f)).map_or(0, |b| b.0),
                )
            },
        )
        .collect()
}

/// [`run`] and [`report`] in one, with explicit episode knobs.
pub fn evaluate_with<S: Scorer + Clone + Sync>(
    config: &Config,
    scorer: &S,
    params: &EpisodeParams,
    episodes: usize,
    seed: u64,
) -> EvalReport {
    let played = run(config, scorer, params, episodes, seed);
    let field = crate::geometry::Field::from_config(&config.field);
    report(scorer.name(), params.defenders, &played, &field)
}

/// [`run`] and [`report`] in one, default episode knobs.
pub fn evaluate<S: Scorer + Clone + Sync>(
    config: &Config,
    scorer: &S,
    defenders: Defenders,
    episodes: usize,
    seed: u64,
) -> EvalReport {
    let params = EpisodeParams::new(defenders);
    let played = run(config, scorer, &params, episodes, seed);
    report(
        scorer.name(),
        defenders,
        &played,
        &crate::geometry::Field::from_config(&config.field),
    )
}
