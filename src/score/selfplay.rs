//! Self-play training: rounds of (play ε-greedy episodes in the embedded 4 v 4 world, in
//! parallel over the cores) then (fit Q on the replay buffer), as the paper alternates playing
//! and offline fitting. Round 0 plays with the linear baseline, the way a first model is fitted
//! from an existing team's logs; later rounds play with the network being trained. Each round
//! evaluates the greedy network on fixed held-out starts: the learning curve.

use super::dqn::{Dqn, DqnParams, epsilon_greedy};
use super::episode::{self, Defenders, EpisodeParams};
use super::eval::{self, EvalReport, episode_seed};
use super::linear::LinearScorer;
use super::mlp::MlpScorer;
use super::replay::ReplayBuffer;
use super::{FeatureVec, Scorer};
use crate::config::{Config, SweepBackend};
use crate::geometry::Field;
use crate::pass::Sweeper;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// How long to train.
#[derive(Clone, Debug, PartialEq)]
pub struct SelfPlayParams {
    pub rounds: usize,
    /// Episodes played per round.
    pub episodes: usize,
    /// Gradient steps per round.
    pub fit_steps: usize,
    /// Held-out episodes evaluated after each round (active defenders).
    pub eval_episodes: usize,
}

/// One point of the learning curve.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CurvePoint {
    pub round: usize,
    pub transitions: usize,
    pub mean_loss: f32,
    pub completed_rate: f64,
    pub mean_threat: f64,
}

/// The behaviour policy of a round.
#[derive(Clone)]
enum Behaviour {
    Linear(LinearScorer),
    Mlp(MlpScorer),
}

impl Behaviour {
    fn values(&mut self, f: &[FeatureVec]) -> Vec<f32> {
        match self {
            Behaviour::Linear(s) => s.score_batch(f),
            Behaviour::Mlp(s) => s.score_batch(f),
        }
    }
}

/// Trains from scratch (weights from `[score] seed`); `progress` is called after each round.
pub fn train(
    config: &Config,
    sp: &SelfPlayParams,
    mut progress: impl FnMut(&CurvePoint),
) -> anyhow::Result<(Dqn, Vec<CurvePoint>)> {
    let c = &config.score;
    let mut dqn = Dqn::new(DqnParams::from_config(c));
    let mut buffer = ReplayBuffer::new(c.replay_capacity);
    let linear = LinearScorer::from_config(c)?;
    let field = Field::from_config(&config.field);
    let mut curve = Vec::new();
    for round in 0..sp.rounds {
        let behaviour = if round == 0 {
            Behaviour::Linear(linear.clone())
        } else {
            Behaviour::Mlp(MlpScorer::new(dqn.online()))
        };
        let epsilon = c.epsilon;
        let base = c.seed.wrapping_add(1_000_003 * (round as u64 + 1));
        let played: Vec<_> = (0..sp.episodes)
            .into_par_iter()
            .map_init(
                || {
                    (
                        Sweeper::with_backend(config, SweepBackend::Cpu),
                        behaviour.clone(),
                    )
                },
                |(sweeper, policy), i| {
                    let s = episode_seed(base, i);
                    let defenders = if i % 3 == 0 {
                        Defenders::Static
                    } else {
                        Defenders::Active
                    };
                    let params = EpisodeParams::new(defenders);
                    let world = episode::random_4v4(s, &field);
                    let mut rng = ChaCha8Rng::seed_from_u64(s ^ 0x5EED);
                    let steps = episode::play(
                        config,
                        sweeper,
                        world,
                        0,
                        &params,
                        &mut rng,
                        &mut |_, f, rng| {
                            epsilon_greedy(&policy.values(f), epsilon, rng).unwrap_or(0)
                        },
                    );
                    episode::transitions(&steps)
                },
            )
            .collect();
        for t in played {
            buffer.extend(t);
        }
        let losses = dqn.fit(&buffer, sp.fit_steps);
        let mean_loss = if losses.is_empty() {
            0.0
        } else {
            losses.iter().sum::<f32>() / losses.len() as f32
        };
        let r: EvalReport = eval::evaluate(
            config,
            &MlpScorer::new(dqn.online()),
            Defenders::Active,
            sp.eval_episodes,
            held_out_seed(c.seed),
        );
        let point = CurvePoint {
            round,
            transitions: buffer.len(),
            mean_loss,
            completed_rate: r.completed_rate,
            mean_threat: r.mean_threat,
        };
        progress(&point);
        curve.push(point);
    }
    Ok((dqn, curve))
}

/// Seed of the held-out evaluation starts (never used for training episodes).
pub fn held_out_seed(seed: u64) -> u64 {
    seed ^ 0xE7A1_0000_0000_0001
}

/// The curve as CSV (header + one row per round).
pub fn curve_csv(curve: &[CurvePoint]) -> String {
    let mut s = String::from("round,transitions,mean_loss,completed_rate,mean_threat\n");
    for p in curve {
        s += &format!(
            "{},{},{:.6},{:.6},{:.6}\n",
            p.round, p.transitions, p.mean_loss, p.completed_rate, p.mean_threat
        );
    }
    s
}

/// The curve as a PNG: completed rate (green) and mean threat scaled to the plot (red) per
/// round, on a frame with a tick per round. No text: the bitmap backend has no font without
/// system font libraries; the CSV has the numbers.
pub fn curve_png(curve: &[CurvePoint], path: &std::path::Path) -> anyhow::Result<()> {
    use plotters::prelude::*;
    let root = BitMapBackend::new(path, (800, 480)).into_drawing_area();
    let err = |e: String| anyhow::anyhow!("cannot draw {}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let n = curve.len().max(2) - 1;
    let max_threat = curve.iter().map(|p| p.mean_threat).fold(1e-6, f64::max);
    let (w, h, m) = (800i32, 480i32, 30i32);
    let px = |i: usize| m + ((w - 2 * m) as f64 * i as f64 / n as f64) as i32;
    let py = |v: f64| h - m - ((h - 2 * m) as f64 * v.clamp(0.0, 1.0)) as i32;
    let frame = [(m, m), (m, h - m), (w - m, h - m)];
    root.draw(&PathElement::new(frame.to_vec(), BLACK.stroke_width(2)))
        .map_err(|e| err(e.to_string()))?;
    for i in 0..=n {
        root.draw(&PathElement::new(
            vec![(px(i), h - m), (px(i), h - m + 6)],
            BLACK,
        ))
        .map_err(|e| err(e.to_string()))?;
    }
    for v in [0.25, 0.5, 0.75, 1.0] {
        root.draw(&PathElement::new(
            vec![(m, py(v)), (w - m, py(v))],
            RGBColor(220, 220, 220),
        ))
        .map_err(|e| err(e.to_string()))?;
    }
    let series = |f: &dyn Fn(&CurvePoint) -> f64| -> Vec<(i32, i32)> {
        curve
            .iter()
            .enumerate()
            .map(|(i, p)| (px(i), py(f(p))))
            .collect()
    };
    let rate = series(&|p| p.completed_rate);
    let threat = series(&|p| p.mean_threat / max_threat);
    for (pts, color) in [(rate, RGBColor(0, 150, 0)), (threat, RGBColor(200, 0, 0))] {
        root.draw(&PathElement::new(pts.clone(), color.stroke_width(3)))
            .map_err(|e| err(e.to_string()))?;
        for p in pts {
            root.draw(&Circle::new(p, 4, color.filled()))
                .map_err(|e| err(e.to_string()))?;
        }
    }
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}
