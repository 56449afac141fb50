//! Scoring the feasible set: every CACOP ⟨action, receiver⟩ of a frame has a normalized feature
//! vector ([`crate::pass::features`]); a [`Scorer`] turns a batch of them into values, and the
//! team passes along the best one.
//!
//! Two scorers share the trait: [`linear::LinearScorer`] (a weighted sum, weights in config,
//! the baseline) and [`mlp::MlpScorer`] (a Q network trained with burn by deep Q-learning
//! ([`dqn`]), evaluated in the live loop by a hand-rolled batched forward pass over the same
//! weights, [`mlp::FastMlp`]). [`reward`] is the paper's reward, [`replay`] the replay buffer.

pub mod dqn;
pub mod episode;
pub mod eval;
pub mod heatmap;
pub mod ladder;
pub mod linear;
pub mod mlp;
pub mod offline;
pub mod replay;
pub mod reward;
pub mod selfplay;
pub mod team;

use crate::config::{Config, ScorerKind};

/// Length of a CACOP feature vector: the sweep's feature module defines it.
pub const N: usize = crate::pass::N_FEATURES;

/// One CACOP's normalized features, indexed by [`crate::pass::features::idx`].
pub type FeatureVec = [f32; N];

/// Values a batch of CACOPs (higher is better), one value per row, in order.
pub trait Scorer: Send {
    fn score_batch(&mut self, features: &[FeatureVec]) -> Vec<f32>;

    /// Short name for reports ("linear", "mlp").
    fn name(&self) -> &'static str;

    /// Index and value of the best row, `None` for an empty batch.
    fn best(&mut self, features: &[FeatureVec]) -> Option<(usize, f32)> {
        argmax(&self.score_batch(features))
    }
}

/// Index and value of the largest entry (the first among equals); NaNs never win.
pub fn argmax(values: &[f32]) -> Option<(usize, f32)> {
    let mut best: Option<(usize, f32)> = None;
    for (i, &v) in values.iter().enumerate() {
        if v.is_nan() {
            continue;
        }
        if best.is_none_or(|(_, b)| v > b) {
            best = Some((i, v));
        }
    }
    best
}

/// Why a scorer could not be built.
#[derive(Debug, thiserror::Error)]
pub enum ScorerError {
    #[error("score.weights has {got} entries, the feature vector has {want} ({names})")]
    WeightCount {
        got: usize,
        want: usize,
        names: String,
    },
    #[error(transparent)]
    Model(#[from] mlp::ModelError),
}

/// The scorer `[score] kind` asks for; the MLP's weights come from `[score] model`.
pub fn from_config(config: &Config) -> Result<Box<dyn Scorer>, ScorerError> {
    Ok(match config.score.kind {
        ScorerKind::Linear => Box::new(linear::LinearScorer::from_config(&config.score)?),
        ScorerKind::Mlp => Box::new(mlp::MlpScorer::load(
            &config.score.resolved_model_path(),
            &config.score.hidden,
        )?),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn argmax_takes_first_of_equals_and_skips_nan() {
        assert_eq!(argmax(&[]), None);
        assert_eq!(argmax(&[f32::NAN, 1.0, 3.0, 3.0, -1.0]), Some((2, 3.0)));
        assert_eq!(argmax(&[f32::NAN]), None);
    }

    #[test]
    fn builtin_config_builds_its_scorer() {
        let config = Config::builtin().unwrap();
        let mut s = from_config(&config).unwrap();
        let v = s.score_batch(&[[0.5; N], [0.1; N]]);
        assert_eq!(v.len(), 2);
        assert!(v.iter().all(|x| x.is_finite()));
    }
}
