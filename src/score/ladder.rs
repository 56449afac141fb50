//! `tikitaka train ladder`: the pass scorer learnt from whole matches against the sparring
//! ladder, the paper's second stage (after a first fit offline or in the 4 v 4 pass world, the
//! team keeps learning from its own games in simulation).
//!
//! Each round, our team (blue) plays `matches` matches against every opponent with the current
//! network as its CACOP scorer. The matches are recorded as SSL logs and read back by the
//! offline pipeline ([`super::offline`]): our kicks become transitions (state = the features
//! of the CACOP that matches the kick, reward from where the ball went, next state the team's
//! next decision). Q is then fitted on every transition so far, continuing from the current
//! weights. One last round only plays, so the curve ends with the final network's results.
//!
//! The learning curve is the league's measure: per round, what the network of that round won
//! against each opponent, next to the fit's figures.

use super::dqn::{Dqn, DqnParams};
use super::mlp::{FastMlp, MlpScorer};
use super::offline::{self, Bootstrap, OfflineParams, OfflineStats, Teams};
use super::replay::ReplayBuffer;
use super::team::ScoredTeam;
use crate::config::{Config, TeamColor};
use crate::io::FileSink;
use crate::io::logfile::{LogError, LogWriter};
use crate::sim::match_runner::{MatchReport, MatchRunner, Recorder, match_limit};
use crate::sim::team;
use anyhow::Context as _;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// How the ladder training runs.
#[derive(Clone, Debug)]
pub struct LadderParams {
    /// Rounds of play + fit (one more round only plays).
    pub rounds: usize,
    /// Matches against each opponent per round.
    pub matches: u64,
    /// Playing time of a match (s).
    pub seconds: f64,
    /// Sparring teams by name (`sim::team::create`).
    pub opponents: Vec<String>,
    /// Seed of round 0's first match; round r plays seeds `seed + r·matches …`, so no two
    /// rounds play the same matches.
    pub seed: u64,
    /// Gradient steps per round.
    pub fit_steps: usize,
    pub bootstrap: Bootstrap,
    /// Where the round's logs are written.
    pub logs: PathBuf,
    /// Keep the logs (else each round's are deleted once read, and the directory at the end
    /// when nothing else is in it).
    pub keep_logs: bool,
}

/// One opponent's results in one round.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Results {
    pub opponent: String,
    pub matches: u64,
    pub won: u64,
    pub drawn: u64,
    pub lost: u64,
    pub goals_for: u64,
    pub goals_against: u64,
}

impl Results {
    fn add(&mut self, r: &MatchReport) {
        self.matches += 1;
        match r.blue.goals.cmp(&r.yellow.goals) {
            std::cmp::Ordering::Greater => self.won += 1,
            std::cmp::Ordering::Equal => self.drawn += 1,
            std::cmp::Ordering::Less => self.lost += 1,
        }
        self.goals_for += r.blue.goals as u64;
        self.goals_against += r.yellow.goals as u64;
    }

    /// (won + drawn / 2) / matches.
    pub fn points_rate(&self) -> f64 {
        (self.won as f64 + 0.5 * self.drawn as f64) / self.matches.max(1) as f64
    }
}

/// One round of the learning curve.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RoundPoint {
    pub round: usize,
    /// How the network of this round played, per opponent.
    pub results: Vec<Results>,
    /// The logs' counts this round (kicks, decisions, matched, outcomes).
    pub stats: OfflineStats,
    /// Transitions in the buffer after this round's.
    pub transitions: usize,
    /// Mean loss of this round's fit; `None` in the last round, which only plays (and in a
    /// round that found no transitions yet).
    pub mean_loss: Option<f32>,
}

/// Plays and fits `params.rounds` rounds from `init`; returns the trained learner and the curve.
/// `progress` sees each round as it ends.
pub fn train(
    config: &Config,
    params: &LadderParams,
    init: &FastMlp,
    mut progress: impl FnMut(&RoundPoint),
) -> anyhow::Result<(Dqn, Vec<RoundPoint>)> {
    anyhow::ensure!(params.matches > 0, "--matches must be at least 1");
    anyhow::ensure!(!params.opponents.is_empty(), "no opponents given");
    anyhow::ensure!(
        params.seconds.is_finite() && params.seconds > 0.0,
        "--seconds must be positive, is {}",
        params.seconds
    );
    for name in &params.opponents {
        team::create(name, TeamColor::Yellow, config).map_err(anyhow::Error::msg)?;
    }
    std::fs::create_dir_all(&params.logs)
        .with_context(|| format!("cannot create {}", params.logs.display()))?;
    let mut config = config.clone();
    config.sim.referee.half_seconds = (params.seconds / 2.0) as f32;
    let offline_params = OfflineParams {
        bootstrap: params.bootstrap,
        ..OfflineParams::new(&config, Teams::Blue)
    };
    let dqn_params = DqnParams::from_config(&config.score);
    let mut dqn = Dqn::from_weights(init, dqn_params);
    let mut buffer = ReplayBuffer::new(config.score.replay_capacity);
    let mut curve = Vec::new();
    for round in 0..=params.rounds {
        let net = dqn.online();
        let played = play_round(&config, params, round, &net)?;
        let mut results: Vec<Results> = params
            .opponents
            .iter()
            .map(|o| Results {
                opponent: o.clone(),
                ..Default::default()
            })
            .collect();
        for (o, report, _) in &played {
            results[*o].add(report);
        }
        let paths: Vec<PathBuf> = played.into_iter().map(|(_, _, p)| p).collect();
        let (transitions, stats) = read_logs(&paths, &config, &offline_params)?;
        if !params.keep_logs {
            for p in &paths {
                let _ = std::fs::remove_file(p);
            }
        }
        let last = round == params.rounds;
        if !last {
            buffer.extend(transitions);
        }
        let mean_loss = if last {
            None
        } else if buffer.is_empty() {
            tracing::warn!(
                "round {round}: no transitions yet in {} matches ({} kicks, {} decisions, {} matched to a CACOP); no fit",
                paths.len(),
                stats.kicks,
                stats.decisions,
                stats.matched
            );
            None
        } else {
            let losses = dqn.fit(&buffer, params.fit_steps);
            Some(losses.iter().sum::<f32>() / losses.len().max(1) as f32)
        };
        let point = RoundPoint {
            round,
            results,
            stats,
            transitions: buffer.len(),
            mean_loss,
        };
        progress(&point);
        curve.push(point);
    }
    if !params.keep_logs {
        // Only when empty: a directory the user also keeps other files in stays.
        let _ = std::fs::remove_dir(&params.logs);
    }
    Ok((dqn, curve))
}

/// Round `round`'s matches with `net` as our scorer, recorded into `params.logs`: per match the
/// opponent's index, the report and the log's path, in seed order.
fn play_round(
    config: &Config,
    params: &LadderParams,
    round: usize,
    net: &FastMlp,
) -> anyhow::Result<Vec<(usize, MatchReport, PathBuf)>> {
    let limit = match_limit(config, params.seconds);
    let jobs: Vec<(usize, u64)> = (0..params.opponents.len())
        .flat_map(|o| (0..params.matches).map(move |i| (o, i)))
        .collect();
    jobs.par_iter()
        .map(|&(o, i)| -> anyhow::Result<(usize, MatchReport, PathBuf)> {
            let seed = params.seed + round as u64 * params.matches + i;
            let opponent = &params.opponents[o];
            let path = params
                .logs
                .join(format!("round{round:02}_{opponent}_{seed}.log.gz"));
            let blue = Box::new(ScoredTeam::new(
                TeamColor::Blue,
                config,
                Box::new(MlpScorer::new(net.clone())),
            ));
            let yellow =
                team::create(opponent, TeamColor::Yellow, config).map_err(anyhow::Error::msg)?;
            let report = play_recorded(config, seed, blue, yellow, limit, &path)
                .with_context(|| format!("round {round}, match {seed} against {opponent}"))?;
            Ok((o, report, path))
        })
        .collect()
}

/// One match recorded as an SSL log at `path` (gzipped when it ends in .gz).
fn play_recorded(
    config: &Config,
    seed: u64,
    blue: Box<dyn team::TeamAi>,
    yellow: Box<dyn team::TeamAi>,
    limit: f64,
    path: &Path,
) -> anyhow::Result<MatchReport> {
    let writer = LogWriter::create(path, true)
        .with_context(|| format!("cannot create log file {}", path.display()))?;
    let mut runner: MatchRunner<FileSink> = MatchRunner::new(config, seed, blue, yellow)
        .with_recorder(config, seed, Recorder::new(writer));
    let report = runner.run(limit, false)?;
    if let Some(rec) = runner.take_recorder() {
        rec.finish()
            .and_then(|f| {
                f.close()
                    .map_err(|source| LogError::Io { offset: 0, source })
            })
            .with_context(|| format!("cannot finish log file {}", path.display()))?;
    }
    Ok(report)
}

/// The transitions of `paths` (read in parallel, kept in the order of `paths`).
fn read_logs(
    paths: &[PathBuf],
    config: &Config,
    params: &OfflineParams,
) -> anyhow::Result<(Vec<super::replay::Transition>, OfflineStats)> {
    let per_log: Vec<_> = paths
        .par_iter()
        .map(|p| -> anyhow::Result<_> {
            let replay = offline::replay_log(p, config)?;
            Ok(offline::transitions_of(&replay, config, params))
        })
        .collect::<anyhow::Result<_>>()?;
    let mut all = Vec::new();
    let mut stats = OfflineStats::default();
    for (t, s) in per_log {
        all.extend(t);
        stats.add(&s);
    }
    Ok((all, stats))
}

/// The curve as CSV: one row per round and opponent, then the round's sum (`all`).
pub fn curve_csv(curve: &[RoundPoint]) -> String {
    let mut s = String::from(
        "round,opponent,matches,won,drawn,lost,goals_for,goals_against,points_rate,decisions,matched,transitions,mean_loss\n",
    );
    for p in curve {
        let loss = p.mean_loss.map_or(String::new(), |l| format!("{l:.6}"));
        let all = total(&p.results);
        for r in p.results.iter().chain(std::iter::once(&all)) {
            s += &format!(
                "{},{},{},{},{},{},{},{},{:.4},{},{},{},{}\n",
                p.round,
                r.opponent,
                r.matches,
                r.won,
                r.drawn,
                r.lost,
                r.goals_for,
                r.goals_against,
                r.points_rate(),
                p.stats.decisions,
                p.stats.matched,
                p.transitions,
                loss
            );
        }
    }
    s
}

/// The sum over opponents, named `all`.
pub fn total(results: &[Results]) -> Results {
    let mut t = Results {
        opponent: "all".into(),
        ..Default::default()
    };
    for r in results {
        t.matches += r.matches;
        t.won += r.won;
        t.drawn += r.drawn;
        t.lost += r.lost;
        t.goals_for += r.goals_for;
        t.goals_against += r.goals_against;
    }
    t
}

/// The curve as a PNG: per opponent (and all together) the points rate
/// (won + drawn / 2) / matches of each round's network, 0..1.
pub fn curve_png(curve: &[RoundPoint], path: &Path) -> anyhow::Result<()> {
    let Some(first) = curve.first() else {
        anyhow::bail!("no rounds to draw");
    };
    let names: Vec<String> = first
        .results
        .iter()
        .map(|r| r.opponent.clone())
        .chain(std::iter::once("all".to_string()))
        .collect();
    let series: Vec<(String, Vec<f64>)> = names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let values = curve
                .iter()
                .map(|p| {
                    if k < p.results.len() {
                        p.results[k].points_rate()
                    } else {
                        total(&p.results).points_rate()
                    }
                })
                .collect();
            (name.clone(), values)
        })
        .collect();
    let sub = format!(
        "points rate (won + drawn/2) / matches, {} matches per opponent; last round plays only",
        first.results.first().map_or(0, |r| r.matches)
    );
    crate::viz::curve::draw_lines(
        "pass scorer trained against the ladder",
        &sub,
        "round",
        &series,
        path,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn results(opponent: &str, won: u64, drawn: u64, lost: u64) -> Results {
        Results {
            opponent: opponent.into(),
            matches: won + drawn + lost,
            won,
            drawn,
            lost,
            goals_for: 2 * won,
            goals_against: lost,
        }
    }

    #[test]
    fn points_rate_counts_a_draw_as_half() {
        assert_eq!(results("press", 2, 2, 0).points_rate(), 0.75);
        assert_eq!(Results::default().points_rate(), 0.0);
    }

    #[test]
    fn the_curve_is_drawn_with_a_line_per_opponent() {
        let curve: Vec<RoundPoint> = (0..3)
            .map(|round| RoundPoint {
                round,
                results: vec![
                    results("press", round as u64, 1, 1),
                    results("zone", 1, 1, 0),
                ],
                stats: OfflineStats::default(),
                transitions: 10 * round,
                mean_loss: Some(0.5),
            })
            .collect();
        let path = std::env::temp_dir().join(format!("tikitaka-curve-{}.png", std::process::id()));
        curve_png(&curve, &path).unwrap();
        let bytes = std::fs::metadata(&path).unwrap().len();
        let _ = std::fs::remove_file(&path);
        assert!(bytes > 1000, "{bytes} bytes");
        assert!(
            curve_png(&[], &path).is_err(),
            "nothing to draw is an error"
        );
    }

    #[test]
    fn csv_has_a_row_per_opponent_and_the_sum() {
        let curve = vec![RoundPoint {
            round: 0,
            results: vec![results("press", 1, 1, 0), results("zone", 0, 1, 1)],
            stats: OfflineStats::default(),
            transitions: 7,
            mean_loss: Some(0.5),
        }];
        let csv = curve_csv(&curve);
        let rows: Vec<&str> = csv.lines().collect();
        assert_eq!(rows.len(), 4, "{csv}");
        assert!(rows[1].starts_with("0,press,2,1,1,0,2,0,0.7500,"), "{csv}");
        assert!(rows[3].starts_with("0,all,4,1,2,1,2,1,0.5000,"), "{csv}");
        assert!(rows[3].ends_with(",7,0.500000"), "{csv}");
    }
}
