//! `tikitaka eval ladder`: our team against each sparring team, many matches in parallel on
//! the cores, summed per opponent (results, goals, shots, passes, balls lost by third, balls
//! sent out, time in our half, fouls by kind), as text, JSON or a PNG.

use crate::config::{Config, TeamColor};
use crate::sim::match_runner::{MatchReport, MatchRunner};
use crate::sim::team;
use anyhow::Context;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::PathBuf;

#[derive(Debug, Clone, clap::Args)]
pub struct LadderArgs {
    /// Matches against each opponent; match i plays seed + i.
    #[arg(long, default_value_t = 20)]
    pub matches: u64,
    /// Playing time of each match (simulated seconds, two halves).
    #[arg(long, default_value_t = 300.0)]
    pub seconds: f64,
    /// The opponents, comma-separated (sparring teams: baseline, press, zone; or ai for a mirror).
    #[arg(long, value_delimiter = ',', default_value = "baseline,press,zone")]
    pub opponents: Vec<String>,
    /// Our team (blue).
    #[arg(long, default_value = "ai")]
    pub team: String,
    /// Seed of the first match.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Also draw the per-opponent figures (ours against theirs) into this PNG.
    #[arg(long, value_name = "FILE.png")]
    pub png: Option<PathBuf>,
    /// One JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// One opponent's sums over its matches (ours first, theirs second where there are two).
#[derive(Debug, Default, Clone, serde::Serialize)]
pub struct Rung {
    pub opponent: String,
    pub matches: u64,
    pub won: u64,
    pub drawn: u64,
    pub lost: u64,
    pub goals_for: u64,
    pub goals_against: u64,
    pub shots: [u64; 2],
    /// Shots between the posts, and of all shots those the keeper / a field robot stopped.
    pub shots_on_target: [u64; 2],
    pub shots_saved: [u64; 2],
    pub shots_blocked: [u64; 2],
    pub passes_completed: [u64; 2],
    pub passes_attempted: [u64; 2],
    /// Balls we lost to them in our own, the middle and their third.
    pub balls_lost: [u64; 3],
    /// Balls we / they touched last before they left the field.
    pub balls_out: [u64; 2],
    /// Share of ball-in-play time the ball was in our half.
    pub ball_in_our_half: f64,
    /// Share of ball-in-play time we touched the ball last.
    pub possession: f64,
    pub fouls: [u64; 2],
    pub fouls_by_kind: BTreeMap<String, u64>,
    /// Our / their kickoffs and free kicks taken, the seconds they took in all, the longest,
    /// and those not taken within the referee's limit.
    pub set_pieces: [u64; 2],
    pub set_piece_seconds: [f64; 2],
    pub set_piece_seconds_max: [f64; 2],
    pub set_pieces_timed_out: [u64; 2],
}

impl Rung {
    fn add(&mut self, r: &MatchReport) {
        let (us, them) = (&r.blue, &r.yellow);
        self.matches += 1;
        match us.goals.cmp(&them.goals) {
            std::cmp::Ordering::Greater => self.won += 1,
            std::cmp::Ordering::Equal => self.drawn += 1,
            std::cmp::Ordering::Less => self.lost += 1,
        }
        self.goals_for += us.goals as u64;
        self.goals_against += them.goals as u64;
        for (i, t) in [us, them].into_iter().enumerate() {
            self.shots[i] += t.shots as u64;
            self.shots_on_target[i] += t.shots_on_target as u64;
            self.shots_saved[i] += t.shots_saved as u64;
            self.shots_blocked[i] += t.shots_blocked as u64;
            self.passes_completed[i] += t.passes.completed as u64;
            self.passes_attempted[i] += t.passes.attempted as u64;
            self.balls_out[i] += t.balls_out as u64;
            self.fouls[i] += t.fouls as u64;
            self.set_pieces[i] += t.set_pieces as u64;
            self.set_piece_seconds[i] += t.set_piece_seconds;
            self.set_piece_seconds_max[i] =
                self.set_piece_seconds_max[i].max(t.set_piece_seconds_max);
            self.set_pieces_timed_out[i] += t.set_pieces_timed_out as u64;
        }
        for (i, n) in us.balls_lost.iter().enumerate() {
            self.balls_lost[i] += *n as u64;
        }
        for (k, n) in &us.fouls_by_kind {
            *self.fouls_by_kind.entry(k.to_string()).or_default() += *n as u64;
        }
        let play = (us.possession_seconds + them.possession_seconds).max(1e-9);
        // Running means over the matches so far.
        let n = self.matches as f64;
        self.ball_in_our_half += (us.ball_in_own_half_seconds / play - self.ball_in_our_half) / n;
        self.possession += (us.possession_seconds / play - self.possession) / n;
    }

    fn per_match(&self, v: u64) -> f64 {
        v as f64 / self.matches.max(1) as f64
    }
}

pub fn run(a: &LadderArgs, config: &Config) -> anyhow::Result<()> {
    anyhow::ensure!(a.matches > 0, "--matches must be at least 1");
    super::ensure_positive("seconds", a.seconds)?;
    for name in std::iter::once(&a.team).chain(&a.opponents) {
        team::create(name, TeamColor::Blue, config).map_err(anyhow::Error::msg)?;
    }
    let mut config = config.clone();
    config.sim.referee.half_seconds = (a.seconds / 2.0) as f32;
    let limit = super::match_::match_limit(&config, a.seconds);
    let jobs: Vec<(usize, u64)> = (0..a.opponents.len())
        .flat_map(|o| (0..a.matches).map(move |i| (o, i)))
        .collect();
    let bar = indicatif::ProgressBar::new(jobs.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:30} {pos}/{len} matches {elapsed} (eta {eta})",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let reports: Vec<(usize, MatchReport)> = jobs
        .par_iter()
        .map(|&(o, i)| -> anyhow::Result<(usize, MatchReport)> {
            let seed = a.seed + i;
            let blue =
                team::create(&a.team, TeamColor::Blue, &config).map_err(anyhow::Error::msg)?;
            let yellow = team::create(&a.opponents[o], TeamColor::Yellow, &config)
                .map_err(anyhow::Error::msg)?;
            let mut runner: MatchRunner<std::io::Sink> =
                MatchRunner::new(&config, seed, blue, yellow);
            let report = runner
                .run(limit, false)
                .with_context(|| format!("match {seed} against {}", a.opponents[o]))?;
            tracing::debug!(
                "ladder match seed {seed} vs {}: {}:{}, balls out {}, fouls {}, longest set piece {:.2} s",
                a.opponents[o],
                report.blue.goals,
                report.yellow.goals,
                report.blue.balls_out,
                report.blue.fouls,
                report.blue.set_piece_seconds_max
            );
            bar.inc(1);
            Ok((o, report))
        })
        .collect::<anyhow::Result<_>>()?;
    bar.finish_and_clear();
    let mut rungs: Vec<Rung> = a
        .opponents
        .iter()
        .map(|o| Rung {
            opponent: o.clone(),
            ..Default::default()
        })
        .collect();
    // In seed order, so the running means do not depend on which thread finished first.
    for (o, r) in &reports {
        rungs[*o].add(r);
    }
    if let Some(png) = &a.png {
        draw(a, &rungs, png).with_context(|| format!("cannot write {}", png.display()))?;
    }
    if a.json {
        println!(
            "{}",
            serde_json::json!({ "team": a.team, "seconds": a.seconds, "first_seed": a.seed, "opponents": rungs })
        );
        return Ok(());
    }
    for g in &rungs {
        let pm = |v: u64| g.per_match(v);
        let kinds: Vec<String> = g
            .fouls_by_kind
            .iter()
            .filter(|(_, n)| **n > 0)
            .map(|(k, n)| format!("{k} {n}"))
            .collect();
        println!(
            "{} vs {}: {} matches of {} s: won {}, drew {}, lost {}; goals {} : {} ({:.2} : {:.2} a match)",
            a.team,
            g.opponent,
            g.matches,
            a.seconds,
            g.won,
            g.drawn,
            g.lost,
            g.goals_for,
            g.goals_against,
            pm(g.goals_for),
            pm(g.goals_against)
        );
        println!(
            "  a match: shots {:.1} : {:.1}, passes completed {:.1} of {:.1} : {:.1} of {:.1}, balls sent out {:.1} : {:.1}",
            pm(g.shots[0]),
            pm(g.shots[1]),
            pm(g.passes_completed[0]),
            pm(g.passes_attempted[0]),
            pm(g.passes_completed[1]),
            pm(g.passes_attempted[1]),
            pm(g.balls_out[0]),
            pm(g.balls_out[1])
        );
        println!(
            "  shots on target {:.1} : {:.1}, saved by the keeper {:.1} : {:.1}, blocked by a field robot {:.1} : {:.1}",
            pm(g.shots_on_target[0]),
            pm(g.shots_on_target[1]),
            pm(g.shots_saved[0]),
            pm(g.shots_saved[1]),
            pm(g.shots_blocked[0]),
            pm(g.shots_blocked[1])
        );
        println!(
            "  balls we lost a match: {:.1} in our third, {:.1} in the middle, {:.1} in theirs; ball in our half {:.0} %, possession {:.0} %",
            pm(g.balls_lost[0]),
            pm(g.balls_lost[1]),
            pm(g.balls_lost[2]),
            100.0 * g.ball_in_our_half,
            100.0 * g.possession
        );
        let mean = |i: usize| g.set_piece_seconds[i] / g.set_pieces[i].max(1) as f64;
        println!(
            "  set pieces taken {} : {} in {:.1} : {:.1} s on average (longest {:.1} : {:.1} s), not taken in time {} : {}",
            g.set_pieces[0],
            g.set_pieces[1],
            mean(0),
            mean(1),
            g.set_piece_seconds_max[0],
            g.set_piece_seconds_max[1],
            g.set_pieces_timed_out[0],
            g.set_pieces_timed_out[1]
        );
        println!(
            "  fouls {} : {}{}",
            g.fouls[0],
            g.fouls[1],
            if kinds.is_empty() {
                String::new()
            } else {
                format!(" (ours: {})", kinds.join(", "))
            }
        );
    }
    Ok(())
}

fn draw(a: &LadderArgs, rungs: &[Rung], png: &std::path::Path) -> anyhow::Result<()> {
    let mut rows = Vec::new();
    for g in rungs {
        let pm = |v: u64| (g.per_match(v) * 100.0).round() / 100.0;
        let o = &g.opponent;
        rows.push((format!("{o}: won / lost"), g.won as f64, g.lost as f64));
        rows.push((
            format!("{o}: goals a match"),
            pm(g.goals_for),
            pm(g.goals_against),
        ));
        rows.push((
            format!("{o}: shots a match"),
            pm(g.shots[0]),
            pm(g.shots[1]),
        ));
        rows.push((
            format!("{o}: passes completed"),
            pm(g.passes_completed[0]),
            pm(g.passes_completed[1]),
        ));
        rows.push((
            format!("{o}: balls sent out"),
            pm(g.balls_out[0]),
            pm(g.balls_out[1]),
        ));
        rows.push((format!("{o}: fouls"), g.fouls[0] as f64, g.fouls[1] as f64));
    }
    let title = format!("{} (blue) against the ladder", a.team);
    let sub = format!(
        "{} matches of {} s per opponent from seed {}; blue bars ours, yellow theirs",
        a.matches, a.seconds, a.seed
    );
    crate::viz::summary::draw_pairs(&title, &sub, &rows, png)
}
