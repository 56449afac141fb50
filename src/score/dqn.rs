//! Deep Q-learning over CACOPs (the paper's learning rule
//! Q(s,a) ← Q(s,a) + α (R + γ max_a' Q(s',a') − Q(s,a))).
//!
//! A state-action is the chosen CACOP's feature vector, so Q is a function of one feature
//! vector; max_a' runs over the next leader's feasible set (`Transition::next_candidates`),
//! which the sweep guarantees to be safe, so exploration never leaves it. The online network
//! is trained with burn (autodiff + Adam, MSE to the targets); the targets come from a
//! periodically synced copy ([`FastMlp`], no gradients needed). Everything random is drawn
//! from one seeded ChaCha RNG: the same seed and data give the same weights.

use super::FeatureVec;
use super::mlp::{FastMlp, QNet};
use super::replay::{ReplayBuffer, Transition};
use crate::config::ScoreConfig;
use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor, TensorData};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The learning knobs (from `[score]`).
#[derive(Clone, Debug, PartialEq)]
pub struct DqnParams {
    pub hidden: Vec<usize>,
    pub gamma: f32,
    pub lr: f64,
    pub batch: usize,
    /// Training steps between copies of the online network into the target network.
    pub target_sync: usize,
    pub seed: u64,
}

impl DqnParams {
    pub fn from_config(c: &ScoreConfig) -> Self {
        Self {
            hidden: c.hidden.clone(),
            gamma: c.gamma,
            lr: c.lr,
            batch: c.batch,
            target_sync: c.target_sync,
            seed: c.seed,
        }
    }
}

/// The learner: online network, target network, optimizer, RNG.
pub struct Dqn {
    net: Option<QNet>,
    target: FastMlp,
    optim: ModuleOptimizer,
    rng: ChaCha8Rng,
    steps: usize,
    params: DqnParams,
    device: Device,
}

impl Dqn {
    /// A fresh network initialized from `params.seed`.
    pub fn new(params: DqnParams) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
        let device = super::mlp::cpu().autodiff();
        let net = QNet::init(&params.hidden, &mut rng, &device);
        Self::with_net(net, params, rng, device)
    }

    /// Continues from existing weights (e.g. a model file).
    pub fn from_weights(weights: &FastMlp, params: DqnParams) -> Self {
        let rng = ChaCha8Rng::seed_from_u64(params.seed);
        let device = super::mlp::cpu().autodiff();
        let net = QNet::from_fast(weights, &device);
        Self::with_net(net, params, rng, device)
    }

    fn with_net(net: QNet, params: DqnParams, rng: ChaCha8Rng, device: Device) -> Self {
        let target = net.export();
        let optim = AdamConfig::new()
            .with_grad_clipping(Some(burn::grad_clipping::GradientClippingConfig::Norm(
                10.0,
            )))
            .init();
        Self {
            net: Some(net),
            target,
            optim,
            rng,
            steps: 0,
            params,
            device,
        }
    }

    pub fn params(&self) -> &DqnParams {
        &self.params
    }

    /// Training steps taken so far.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The RNG (for ε-greedy choices that should follow the same seed).
    pub fn rng(&mut self) -> &mut ChaCha8Rng {
        &mut self.rng
    }

    fn net(&self) -> &QNet {
        self.net
            .as_ref()
            .expect("the network is only taken during a step")
    }

    /// The online network's weights (for acting and for saving).
    pub fn online(&self) -> FastMlp {
        self.net().export()
    }

    /// The online network as a burn module (for [`super::mlp::save`]).
    pub fn model(&self) -> &QNet {
        self.net()
    }

    /// y = r for a terminal step, else r + γ max over the next feasible set of the target
    /// network's values (r alone when the next set is empty).
    pub fn targets(&self, batch: &[&Transition]) -> Vec<f32> {
        batch
            .iter()
            .map(|t| {
                if t.done || t.next_candidates.is_empty() {
                    t.reward
                } else {
                    let q = self.target.forward(&t.next_candidates);
                    let best = q.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                    t.reward + self.params.gamma * best
                }
            })
            .collect()
    }

    /// One gradient step on a sampled mini-batch; the batch's mean squared TD error before the
    /// step, `None` while the buffer is empty.
    pub fn train_step(&mut self, buffer: &ReplayBuffer) -> Option<f32> {
        if buffer.is_empty() {
            return None;
        }
        let batch: Vec<&Transition> = buffer.sample(self.params.batch, &mut self.rng);
        let y = self.targets(&batch);
        let states: Vec<FeatureVec> = batch.iter().map(|t| t.state).collect();
        let loss = self.step_on(&states, &y);
        self.steps += 1;
        if self.steps % self.params.target_sync.max(1) == 0 {
            self.sync_target();
        }
        Some(loss)
    }

    /// Regression step of the online network towards `y` on `states`.
    fn step_on(&mut self, states: &[FeatureVec], y: &[f32]) -> f32 {
        let n = states.len();
        let flat: Vec<f32> = states.iter().flatten().copied().collect();
        let x = Tensor::<2>::from_data(TensorData::new(flat, [n, super::N]), &self.device);
        let y = Tensor::<2>::from_data(TensorData::new(y.to_vec(), [n, 1]), &self.device);
        let net = self.net.take().expect("network present");
        let q = net.forward(x);
        let loss = q.sub(y).square().mean();
        let value = loss
            .to_data()
            .try_into_vec::<f32>()
            .ok()
            .and_then(|v| v.first().copied())
            .unwrap_or(f32::NAN);
        let grads = GradientsParams::from_grads(loss.backward(), &net);
        self.net = Some(self.optim.step(self.params.lr, net, grads));
        value
    }

    /// Copies the online weights into the target network.
    pub fn sync_target(&mut self) {
        self.target = self.online();
    }

    /// `steps` training steps; the loss of each.
    pub fn fit(&mut self, buffer: &ReplayBuffer, steps: usize) -> Vec<f32> {
        (0..steps).filter_map(|_| self.train_step(buffer)).collect()
    }
}

/// ε-greedy over a feasible set's values: with probability ε a uniformly random member, else
/// the best; never anything outside the set (`None` when it is empty).
pub fn epsilon_greedy(values: &[f32], epsilon: f32, rng: &mut impl Rng) -> Option<usize> {
    if values.is_empty() {
        return None;
    }
    if rng.random::<f32>() < epsilon {
        Some(rng.random_range(0..values.len()))
    } else {
        super::argmax(values).map(|(i, _)| i).or(Some(0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pass::features::idx;
    use crate::score::N;

    fn params(seed: u64) -> DqnParams {
        DqnParams {
            hidden: vec![32, 16],
            gamma: 0.9,
            lr: 3e-3,
            batch: 64,
            target_sync: 50,
            seed,
        }
    }

    /// A one-step task with a known value: r = 2·open_fraction − goal_distance.
    fn bandit(n: usize, seed: u64) -> (ReplayBuffer, Vec<FeatureVec>, Vec<f32>) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let value = |x: &FeatureVec| 2.0 * x[idx::OPEN_FRACTION] - x[idx::GOAL_DISTANCE];
        let mut buf = ReplayBuffer::new(n);
        let mut xs = Vec::new();
        for _ in 0..n {
            let x: FeatureVec = std::array::from_fn(|_| rng.random_range(0.0..1.0));
            buf.push(Transition {
                state: x,
                reward: value(&x),
                next_candidates: vec![],
                done: true,
            });
            xs.push(x);
        }
        let vs = xs.iter().map(value).collect();
        (buf, xs, vs)
    }

    #[test]
    fn learns_the_ordering_of_a_one_step_task() {
        let (buf, _, _) = bandit(2000, 1);
        let mut dqn = Dqn::new(params(3));
        let losses = dqn.fit(&buf, 600);
        let (_, test_x, test_v) = bandit(300, 2);
        let q = dqn.online().forward(&test_x);
        // Pairwise ordering agreement on held-out rows.
        let (mut agree, mut total) = (0, 0);
        for i in 0..test_x.len() {
            for j in (i + 1)..test_x.len() {
                if (test_v[i] - test_v[j]).abs() > 0.1 {
                    total += 1;
                    if (q[i] > q[j]) == (test_v[i] > test_v[j]) {
                        agree += 1;
                    }
                }
            }
        }
        let rate = agree as f64 / total as f64;
        assert!(rate > 0.95, "ordering agreement {rate}");
        let early: f32 = losses[..20].iter().sum::<f32>() / 20.0;
        let late: f32 = losses[losses.len() - 20..].iter().sum::<f32>() / 20.0;
        assert!(late < 0.1 * early, "loss {early} → {late}");
    }

    #[test]
    fn backs_up_the_next_decisions_value_by_gamma() {
        // A (reward 0) leads to a decision between B (worth 1) and C (worth 0); B and C end.
        let a = [0.2; N];
        let mut b = [0.0; N];
        b[0] = 1.0;
        let mut c = [0.0; N];
        c[1] = 1.0;
        let mut buf = ReplayBuffer::new(10);
        let t = |state, reward, next: Vec<FeatureVec>| Transition {
            state,
            reward,
            done: next.is_empty(),
            next_candidates: next,
        };
        buf.push(t(a, 0.0, vec![b, c]));
        buf.push(t(b, 1.0, vec![]));
        buf.push(t(c, 0.0, vec![]));
        let mut p = params(5);
        p.batch = 16;
        p.target_sync = 20;
        let mut dqn = Dqn::new(p);
        dqn.fit(&buf, 1500);
        let q = dqn.online().forward(&[a, b, c]);
        assert!((q[1] - 1.0).abs() < 0.05, "{q:?}");
        assert!(q[2].abs() < 0.05, "{q:?}");
        assert!(
            (q[0] - 0.9).abs() < 0.08,
            "Q(A) should be γ·max(Q(B), Q(C)) = 0.9: {q:?}"
        );
    }

    #[test]
    fn training_is_reproducible_from_the_seed() {
        let (buf, xs, _) = bandit(300, 7);
        let run = |seed| {
            let mut d = Dqn::new(params(seed));
            d.fit(&buf, 40);
            d.online().forward(&xs[..10])
        };
        assert_eq!(run(11), run(11));
        assert_ne!(run(11), run(12));
    }

    #[test]
    fn epsilon_greedy_stays_in_the_set() {
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        assert_eq!(epsilon_greedy(&[], 0.5, &mut rng), None);
        assert_eq!(epsilon_greedy(&[0.1, 0.9, 0.3], 0.0, &mut rng), Some(1));
        let picks: std::collections::BTreeSet<usize> = (0..200)
            .filter_map(|_| epsilon_greedy(&[0.1, 0.9, 0.3], 1.0, &mut rng))
            .collect();
        assert_eq!(picks.into_iter().collect::<Vec<_>>(), vec![0, 1, 2]);
    }
}
