//! The baseline scorer: a weighted sum of the normalized features plus a bias, weights in
//! `[score] weights` (feature index order, see [`crate::pass::features::NAMES`]).

use super::{FeatureVec, N, Scorer, ScorerError};
use crate::config::ScoreConfig;

#[derive(Clone, Debug, PartialEq)]
pub struct LinearScorer {
    pub weights: FeatureVec,
    pub bias: f32,
}

impl LinearScorer {
    pub fn new(weights: FeatureVec, bias: f32) -> Self {
        Self { weights, bias }
    }

    /// From `[score] weights` and `bias`; the weight count must equal the feature count.
    pub fn from_config(c: &ScoreConfig) -> Result<Self, ScorerError> {
        let weights: FeatureVec =
            c.weights
                .as_slice()
                .try_into()
                .map_err(|_| ScorerError::WeightCount {
                    got: c.weights.len(),
                    want: N,
                    names: crate::pass::features::NAMES.join(", "),
                })?;
        Ok(Self::new(weights, c.bias))
    }

    pub fn score(&self, x: &FeatureVec) -> f32 {
        self.weights
            .iter()
            .zip(x)
            .fold(self.bias, |acc, (w, v)| acc + w * v)
    }
}

impl Scorer for LinearScorer {
    fn score_batch(&mut self, features: &[FeatureVec]) -> Vec<f32> {
        features.iter().map(|x| self.score(x)).collect()
    }

    fn name(&self) -> &'static str {
        "linear"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pass::features::idx;

    #[test]
    fn weighted_sum_by_hand() {
        let mut w = [0.0; N];
        w[idx::OPEN_FRACTION] = 2.0;
        w[idx::GOAL_DISTANCE] = -1.0;
        let mut s = LinearScorer::new(w, 0.5);
        let mut a = [0.0; N];
        a[idx::OPEN_FRACTION] = 0.25;
        a[idx::GOAL_DISTANCE] = 0.1;
        let v = s.score_batch(&[a, [0.0; N]]);
        assert!((v[0] - (0.5 + 0.5 - 0.1)).abs() < 1e-6);
        assert!((v[1] - 0.5).abs() < 1e-6);
        assert_eq!(s.best(&[a, [0.0; N]]).map(|b| b.0), Some(0));
    }

    #[test]
    fn wrong_weight_count_is_a_clear_error() {
        let c = ScoreConfig {
            weights: vec![1.0, 2.0],
            ..ScoreConfig::default()
        };
        let e = LinearScorer::from_config(&c).unwrap_err().to_string();
        assert!(e.contains("score.weights has 2 entries"), "{e}");
        assert!(e.contains("receive_time"), "{e}");
    }

    #[test]
    fn default_weights_prefer_an_open_close_safe_point() {
        let mut s = LinearScorer::from_config(&ScoreConfig::default()).unwrap();
        let mut good = [0.0; N];
        good[idx::OPEN_FRACTION] = 0.9;
        good[idx::OPEN_ANGLE] = 0.1;
        good[idx::GOAL_DISTANCE] = 0.15;
        good[idx::TIME_MARGIN] = 0.8;
        good[idx::RECEIVE_TIME] = 0.2;
        let mut bad = good;
        bad[idx::OPEN_FRACTION] = 0.0;
        bad[idx::OPEN_ANGLE] = 0.0;
        bad[idx::GOAL_DISTANCE] = 0.7;
        bad[idx::TIME_MARGIN] = 0.05;
        let v = s.score_batch(&[bad, good]);
        assert!(v[1] > v[0], "{v:?}");
    }
}
