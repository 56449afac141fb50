//! `tikitaka train selfplay`: deep Q-learning of the pass scorer in the embedded 4 v 4 world.
//! `tikitaka train offline LOG…`: the same learner fitted on the decisions found in SSL logs.
//! `tikitaka train ladder`: the same, on our own matches against the sparring ladder.

use crate::config::Config;
use crate::score::offline::{self, Bootstrap, OfflineParams, Teams};
use crate::score::{ladder, mlp, selfplay};
use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

#[derive(Debug, clap::Subcommand)]
pub enum TrainCommand {
    /// Alternate ε-greedy self-play episodes (parallel over the cores) with Q fitting; write
    /// the model and the learning curve (CSV and PNG).
    Selfplay(SelfplayArgs),
    /// Replay SSL log files (plain or .gz; `match --record` writes them) through the tracker,
    /// find each kick, who got the ball and the CACOP that matches it, and fit Q on the
    /// transitions; write the model.
    Offline(OfflineArgs),
    /// Whole matches against the sparring ladder with the network as our scorer, recorded and
    /// read back as in `offline`, Q fitted on our kicks after each round; write the model and
    /// the learning curve (CSV and PNG: each round's results against each opponent).
    Ladder(LadderTrainArgs),
}

#[derive(Debug, Clone, clap::Args)]
pub struct LadderTrainArgs {
    /// Rounds of play + fit (one more round plays the final network, for the curve).
    #[arg(long, default_value_t = 4)]
    pub rounds: usize,
    /// Matches against each opponent per round.
    #[arg(long, default_value_t = 16)]
    pub matches: u64,
    /// Playing time of each match (simulated seconds, two halves).
    #[arg(long, default_value_t = 300.0)]
    pub seconds: f64,
    /// The sparring teams, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "baseline,press,zone")]
    pub opponents: Vec<String>,
    /// Seed of the first match (round r plays seeds seed + r·matches …).
    #[arg(long, default_value_t = 1001)]
    pub seed: u64,
    /// Gradient steps per round.
    #[arg(long, default_value_t = 1000)]
    pub fit_steps: usize,
    /// The next state's value (see `train offline --help`).
    #[arg(long, value_enum, default_value = "taken")]
    pub bootstrap: Bootstrap,
    /// Start from this model file [default: score.model, the shipped network].
    #[arg(long)]
    pub init: Option<PathBuf>,
    /// Model file to write [default: score.model].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Learning curve CSV; a PNG with the same stem is written next to it.
    #[arg(long, default_value = "ladder_curve.csv")]
    pub curve: PathBuf,
    /// Directory for the rounds' match logs.
    #[arg(long, default_value = "ladder-logs")]
    pub logs: PathBuf,
    /// Keep the match logs (by default each round's are deleted once read).
    #[arg(long)]
    pub keep_logs: bool,
}

#[derive(Debug, Clone, clap::Args)]
pub struct OfflineArgs {
    /// SSL log files (official format, plain or gzip).
    #[arg(required = true, value_name = "LOG")]
    pub logs: Vec<PathBuf>,
    /// Model file to write [default: score.model].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Seed of the network's initial weights and of the replay sampling (overrides score.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Gradient steps.
    #[arg(long, default_value_t = 2000)]
    pub fit_steps: usize,
    /// Loss curve CSV (`step,mean_loss`, one row per 50 steps).
    #[arg(long)]
    pub curve: Option<PathBuf>,
    /// Whose kicks are learnt from (each team in its own frame: the field is turned for the team
    /// defending +x).
    #[arg(long, value_enum, default_value = "both")]
    pub team: Teams,
    /// The next state's value: `max` over the next decision's feasible set (Q-learning), or
    /// `taken`: only the CACOP the team played next (evaluation of the logged play; no max over
    /// candidates the logs never tried, so no overestimation on little data).
    #[arg(long, value_enum, default_value = "max")]
    pub bootstrap: Bootstrap,
    /// Continue from this model file instead of fresh weights (score.hidden architecture).
    #[arg(long)]
    pub init: Option<PathBuf>,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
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
        TrainCommand::Offline(a) => offline_cmd(a, config),
        TrainCommand::Ladder(a) => ladder_cmd(a, config),
    }
}

pub fn ladder_cmd(a: LadderTrainArgs, config: &Config) -> anyhow::Result<()> {
    let init_path = a
        .init
        .clone()
        .unwrap_or_else(|| config.score.resolved_model_path());
    let init = mlp::load(&init_path, &config.score.hidden)?.export();
    let out = a.out.clone().unwrap_or_else(|| config.score.model.clone());
    let params = ladder::LadderParams {
        rounds: a.rounds,
        matches: a.matches,
        seconds: a.seconds,
        opponents: a.opponents.clone(),
        seed: a.seed,
        fit_steps: a.fit_steps,
        bootstrap: a.bootstrap,
        logs: a.logs.clone(),
        keep_logs: a.keep_logs,
    };
    let bar = rounds_bar(a.rounds as u64 + 1);
    let (dqn, curve) = ladder::train(config, &params, &init, |p| {
        let all = ladder::total(&p.results);
        bar.set_message(format!(
            "round {}: won {} drew {} lost {}, buffer {}",
            p.round, all.won, all.drawn, all.lost, p.transitions
        ));
        bar.inc(1);
    })?;
    bar.finish();
    mlp::save(dqn.model(), &out)?;
    std::fs::write(&a.curve, ladder::curve_csv(&curve))
        .with_context(|| format!("cannot write {}", a.curve.display()))?;
    let png = a.curve.with_extension("png");
    ladder::curve_png(&curve, &png)?;
    println!(
        "model {} (from {}; hidden {:?})",
        out.display(),
        init_path.display(),
        config.score.hidden
    );
    println!("curve {} and {}", a.curve.display(), png.display());
    for p in &curve {
        let per: Vec<String> = p
            .results
            .iter()
            .map(|r| {
                format!(
                    "{} {}/{}/{} {}:{}",
                    r.opponent, r.won, r.drawn, r.lost, r.goals_for, r.goals_against
                )
            })
            .collect();
        let fit = p.mean_loss.map_or("play only".to_string(), |l| {
            format!("{} transitions, loss {l:.4}", p.transitions)
        });
        println!(
            "round {:>2}  {}  ({} decisions, {} matched; {fit})",
            p.round,
            per.join(", "),
            p.stats.decisions,
            p.stats.matched
        );
    }
    Ok(())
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
    let bar = rounds_bar(a.rounds as u64);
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

pub fn offline_cmd(a: OfflineArgs, config: &Config) -> anyhow::Result<()> {
    let mut config = config.clone();
    if let Some(s) = a.seed {
        config.score.seed = s;
    }
    let out = a.out.clone().unwrap_or_else(|| config.score.model.clone());
    let init = match &a.init {
        Some(p) => Some(mlp::load(p, &config.score.hidden)?.export()),
        None => None,
    };
    let params = OfflineParams {
        bootstrap: a.bootstrap,
        ..OfflineParams::new(&config, a.team)
    };
    let t0 = std::time::Instant::now();
    let trained = offline::train(&a.logs, &config, &params, a.fit_steps, init.as_ref())?;
    let seconds = t0.elapsed().as_secs_f64();
    mlp::save(trained.dqn.model(), &out)?;
    if let Some(curve) = &a.curve {
        std::fs::write(curve, offline::loss_csv(&trained.losses, 50))
            .with_context(|| format!("cannot write {}", curve.display()))?;
    }
    let s = &trained.stats;
    let mean_loss = mean(&trained.losses);
    let tail = &trained.losses[trained.losses.len().saturating_sub(100)..];
    if a.json {
        let mut v = serde_json::to_value(s)?;
        v["mean_loss"] = serde_json::json!(mean_loss);
        v["final_loss"] = serde_json::json!(mean(tail));
        v["fit_steps"] = serde_json::json!(trained.losses.len());
        v["mean_q"] = serde_json::json!(trained.mean_q);
        v["mean_target"] = serde_json::json!(trained.mean_target);
        v["seconds"] = serde_json::json!(seconds);
        v["model"] = serde_json::json!(out.display().to_string());
        println!("{v}");
        return Ok(());
    }
    println!(
        "logs {}  messages {} ({} undecodable, {} truncated logs)  frames {}",
        s.logs, s.messages, s.bad_messages, s.truncated_logs, s.frames
    );
    println!(
        "kicks {}  (no kicker {}, other team {}, not in play or slow {}, dribbles {}, unresolved {})",
        s.kicks,
        s.kicks_no_kicker,
        s.kicks_other_team,
        s.kicks_not_decisions,
        s.kicks_dribbles,
        s.kicks_unresolved
    );
    println!(
        "decisions {}  matched to a CACOP {}  (shots {}, {} of them unmatched; empty feasible sets {}; mean feasible set {:.0})",
        s.decisions,
        s.matched,
        s.shots,
        s.unmatched_shots,
        s.empty_feasible_sets,
        s.mean_feasible_set
    );
    println!(
        "outcomes: received {}, lost to opponent {}, out {}, stopped {}, goals {}, own goals {}; defense-area entries {}",
        s.received,
        s.lost_to_opponent,
        s.out,
        s.stopped,
        s.goals,
        s.own_goals,
        s.defense_area_entries
    );
    println!(
        "transitions {}  (chained {}, mean reward {:.3})",
        s.transitions, s.chained, s.mean_reward
    );
    println!(
        "fit {} steps: mean loss {:.4}, last 100 {:.4}; after the fit mean Q {:.3}, mean target {:.3}  ({:.1} s in all)",
        trained.losses.len(),
        mean_loss,
        mean(tail),
        trained.mean_q,
        trained.mean_target,
        seconds
    );
    println!(
        "model {}  (hidden {:?}, seed {})",
        out.display(),
        config.score.hidden,
        config.score.seed
    );
    Ok(())
}

/// The progress bar of a training that runs `rounds` rounds.
fn rounds_bar(rounds: u64) -> ProgressBar {
    let bar = ProgressBar::new(rounds);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} rounds {elapsed} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

fn mean(v: &[f32]) -> f32 {
    if v.is_empty() {
        0.0
    } else {
        v.iter().sum::<f32>() / v.len() as f32
    }
}
