//! `tikitaka train selfplay`: deep Q-learning of the pass scorer in the embedded 4 v 4 world.

use crate::config::Config;
use crate::score::{mlp, selfplay};
use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

#[derive(Debug, clap::Subcommand)]
pub enum TrainCommand {
    /// Alternate ε-greedy self-play episodes (parallel over the cores) with Q fitting; write
    /// the model and the learning curve (CSV and PNG).
    Selfplay(SelfplayArgs),
}

#[derive(Debug, Clone, clap::Args)]
pub struct SelfplayArgs {
    /// Self-play episodes (4 v 4 passing matches) per round.
    #[arg(long, visible_alias = "episodes", default_value_t = 96)]
    pub matches: usize,
    /// Rounds of play + fit.
    #[arg(long, default_value_t = 8)]
    pub rounds: usize,
    /// Gradient steps per round.
    #[arg(long, default_value_t = 400)]
    pub fit_steps: usize,
    /// Held-out episodes evaluated after each round.
    #[arg(long, default_value_t = 48)]
    pub eval_episodes: usize,
    /// Seed (overrides score.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Model file to write [default: score.model].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Learning curve CSV; a PNG with the same stem is written next to it.
    #[arg(long, default_value = "learning_curve.csv")]
    pub curve: PathBuf,
}

pub fn run(cmd: TrainCommand, config: &Config) -> anyhow::Result<()> {
    match cmd {
        TrainCommand::Selfplay(a) => selfplay_cmd(a, config),
    }
}

pub fn selfplay_cmd(a: SelfplayArgs, config: &Config) -> anyhow::Result<()> {
    let mut config = config.clone();
    if let Some(s) = a.seed {
        config.score.seed = s;
    }
    let out = a.out.clone().unwrap_or_else(|| config.score.model.clone());
    let sp = selfplay::SelfPlayParams {
        rounds: a.rounds,
        episodes: a.matches,
        fit_steps: a.fit_steps,
        eval_episodes: a.eval_episodes,
    };
    let bar = ProgressBar::new(a.rounds as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} rounds {elapsed} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let (dqn, curve) = selfplay::train(&config, &sp, |p| {
        bar.set_message(format!(
            "buffer {} loss {:.3} completed {:.3} threat {:.3}",
            p.transitions, p.mean_loss, p.completed_rate, p.mean_threat
        ));
        bar.inc(1);
    })?;
    bar.finish();
    mlp::save(dqn.model(), &out)?;
    std::fs::write(&a.curve, selfplay::curve_csv(&curve))
        .with_context(|| format!("cannot write {}", a.curve.display()))?;
    let png = a.curve.with_extension("png");
    selfplay::curve_png(&curve, &png)?;
    println!(
        "model {}  (hidden {:?}, seed {})",
        out.display(),
        config.score.hidden,
        config.score.seed
    );
    println!("curve {} and {}", a.curve.display(), png.display());
    for p in &curve {
        println!(
            "round {:>2}  transitions {:>6}  loss {:>8.4}  completed {:.3}  threat {:.4}",
            p.round, p.transitions, p.mean_loss, p.completed_rate, p.mean_threat
        );
    }
    Ok(())
}
