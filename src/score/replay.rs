//! The replay buffer of deep Q-learning: a ring of the latest transitions, sampled uniformly
//! with a seeded RNG so training is reproducible.

use super::FeatureVec;
use rand::Rng;

/// One step of the MDP: the chosen CACOP's features (state-action), the reward it earned, the
/// feasible set of the next leader's decision (empty when none), and whether the episode ended.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Transition {
    pub state: FeatureVec,
    pub reward: f32,
    pub next_candidates: Vec<FeatureVec>,
    pub done: bool,
}

/// Fixed-capacity ring buffer; the oldest transition is overwritten first.
#[derive(Clone, Debug)]
pub struct ReplayBuffer {
    items: Vec<Transition>,
    capacity: usize,
    next: usize,
}

impl ReplayBuffer {
    /// A buffer that holds at most `capacity` (≥ 1) transitions.
    pub fn new(capacity: usize) -> Self {
        let capacity = capacity.max(1);
        Self {
            items: Vec::with_capacity(capacity.min(1 << 16)),
            capacity,
            next: 0,
        }
    }

    pub fn len(&self) -> usize {
        self.items.len()
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    pub fn capacity(&self) -> usize {
        self.capacity
    }

    pub fn push(&mut self, t: Transition) {
        if self.items.len() < self.capacity {
            self.items.push(t);
        } else {
            self.items[self.next] = t;
        }
        self.next = (self.next + 1) % self.capacity;
    }

    pub fn extend(&mut self, ts: impl IntoIterator<Item = Transition>) {
        for t in ts {
            self.push(t);
        }
    }

    /// `n` transitions drawn uniformly with replacement (empty when the buffer is).
    pub fn sample<'a>(&'a self, n: usize, rng: &mut impl Rng) -> Vec<&'a Transition> {
        if self.items.is_empty() {
            return Vec::new();
        }
        (0..n)
            .map(|_| &self.items[rng.random_range(0..self.items.len())])
            .collect()
    }

    pub fn iter(&self) -> impl Iterator<Item = &Transition> {
        self.items.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::score::N;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn t(r: f32) -> Transition {
        Transition {
            state: [r; N],
            reward: r,
            next_candidates: vec![],
            done: true,
        }
    }

    #[test]
    fn ring_overwrites_the_oldest() {
        let mut b = ReplayBuffer::new(3);
        b.extend((0..5).map(|i| t(i as f32)));
        assert_eq!(b.len(), 3);
        let mut r: Vec<f32> = b.iter().map(|t| t.reward).collect();
        r.sort_by(f32::total_cmp);
        assert_eq!(r, vec![2.0, 3.0, 4.0]);
    }

    #[test]
    fn sampling_is_reproducible_from_the_seed_and_covers_the_buffer() {
        let mut b = ReplayBuffer::new(100);
        b.extend((0..10).map(|i| t(i as f32)));
        let draw = |seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            b.sample(200, &mut rng)
                .iter()
                .map(|t| t.reward)
                .collect::<Vec<_>>()
        };
        assert_eq!(draw(1), draw(1));
        assert_ne!(draw(1), draw(2));
        let seen: std::collections::BTreeSet<i32> = draw(3).iter().map(|&r| r as i32).collect();
        assert_eq!(seen.len(), 10);
        assert!(
            ReplayBuffer::new(4)
                .sample(3, &mut ChaCha8Rng::seed_from_u64(0))
                .is_empty()
        );
    }
}
