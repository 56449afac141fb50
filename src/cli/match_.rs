//! `tikitaka match`: a whole match in the embedded simulator, in-process, with its result.

use crate::config::{Config, TeamColor};
use crate::io::FileSink;
use crate::io::logfile::{LogError, LogWriter};
use crate::sim::match_runner::{MatchReport, MatchRunner, Recorder, TeamFigures};
use crate::sim::team;
use anyhow::Context as _;
use std::path::PathBuf;

#[derive(Debug, Clone, clap::Args)]
pub struct MatchArgs {
    /// Playing time of the match (simulated seconds, two halves; stoppages and the half-time
    /// break come on top).
    #[arg(long, default_value_t = 300.0)]
    pub seconds: f64,
    /// Seed of every random draw [config: sim.seed].
    #[arg(long)]
    pub seed: Option<u64>,
    /// Play at wall-clock speed instead of as fast as possible.
    #[arg(long)]
    pub realtime: bool,
    /// Blue team AI: "ai" (ours), "baseline", "press" or "zone" (sparring teams), "idle" (no commands).
    #[arg(long, default_value = "ai")]
    pub blue: String,
    /// Yellow team AI: "ai" (ours), "baseline", "press" or "zone" (sparring teams), "idle" (no commands).
    #[arg(long, default_value = "baseline")]
    pub yellow: String,
    /// Record vision and referee messages into an SSL log file (.gz compresses it).
    #[arg(long, value_name = "FILE.log")]
    pub record: Option<PathBuf>,
    /// Also draw the match summary (score, shots, passes, possession, fouls) into this PNG.
    #[arg(long, value_name = "FILE.png")]
    pub png: Option<PathBuf>,
    /// Print the result as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Where to play: in-process (fast), or over the network in real time against our
    /// simulator (`sim`, started here) or a running grSim (`grsim`, with
    /// `--config config/grsim.toml`), both teams through `run` (any of the AIs; `idle` runs
    /// nothing) and our `referee`.
    #[arg(long, value_enum, default_value = "embedded")]
    pub simulator: crate::cli::netmatch::Simulator,
}

pub use crate::sim::match_runner::match_limit;

/// Plays the match and returns its report.
pub fn play(args: &MatchArgs, config: &Config) -> anyhow::Result<MatchReport> {
    super::ensure_positive("seconds", args.seconds)?;
    let mut config = config.clone();
    config.sim.referee.half_seconds = (args.seconds / 2.0) as f32;
    let seed = args.seed.unwrap_or(config.sim.seed);
    let blue = team::create(&args.blue, TeamColor::Blue, &config).map_err(anyhow::Error::msg)?;
    let yellow =
        team::create(&args.yellow, TeamColor::Yellow, &config).map_err(anyhow::Error::msg)?;
    let mut runner: MatchRunner<FileSink> = MatchRunner::new(&config, seed, blue, yellow);
    if let Some(path) = &args.record {
        let writer = LogWriter::create(path, true)
            .with_context(|| format!("cannot create log file {}", path.display()))?;
        let recorder = Recorder::new(writer).with_layers_rate(config.view.record_hz);
        runner = runner.with_recorder(&config, seed, recorder);
    }
    if args.realtime {
        runner = runner.with_viewer(crate::view::Viewer::start(&config.view, "match"));
    }
    let report = runner
        .run(match_limit(&config, args.seconds), args.realtime)
        .context("while recording the match")?;
    if let Some(rec) = runner.take_recorder() {
        let path = args
            .record
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        rec.finish()
            .and_then(|f| {
                f.close()
                    .map_err(|source| LogError::Io { offset: 0, source })
            })
            .with_context(|| format!("cannot finish log file {path}"))?;
    }
    Ok(report)
}

/// `tikitaka match`: plays and prints the result.
pub fn run(args: &MatchArgs, config: &Config) -> anyhow::Result<()> {
    use crate::cli::netmatch::Simulator;
    if args.simulator != Simulator::Embedded {
        let (report, totals) = crate::cli::netmatch::play(
            args.seconds,
            &args.blue,
            &args.yellow,
            args.simulator,
            config,
        )?;
        if args.json {
            println!(
                "{}",
                serde_json::json!({ "referee": report, "blue_run": totals[0], "yellow_run": totals[1] })
            );
        } else {
            crate::cli::referee::print(&report);
            for (name, t) in [("blue", &totals[0]), ("yellow", &totals[1])] {
                println!(
                    "  {name} run: {} ticks, tick p99 {:.2} ms, worst {:.2} ms, {} late command frames",
                    t.ticks, t.p99_tick_ms, t.worst_tick_ms, t.late_frames
                );
            }
        }
        return Ok(());
    }
    let report = play(args, config)?;
    if let Some(png) = &args.png {
        crate::viz::summary::draw_match(&report, png)
            .with_context(|| format!("cannot write {}", png.display()))?;
    }
    if args.json {
        println!("{}", serde_json::to_string(&json(&report))?);
        return Ok(());
    }
    print!("{}", text(&report));
    if let Some(path) = &args.record {
        println!(
            "match log: {} (watch it: `tikitaka view {}`, then open the address it prints; \
             `tikitaka log info`, `tikitaka track`, `tikitaka train offline` read it too)",
            path.display(),
            path.display()
        );
    }
    if let Some(path) = &args.png {
        println!("summary picture: {}", path.display());
    }
    if args.record.is_none() && args.png.is_none() {
        println!(
            "(--record FILE.log.gz keeps the match as an SSL log that `tikitaka view FILE.log.gz` \
             plays in a browser; --realtime shows it live at http://{}/; --png FILE.png draws \
             this summary)",
            config.view.addr
        );
    }
    Ok(())
}

/// The `--json` object.
pub fn json(r: &MatchReport) -> serde_json::Value {
    let fouls =
        |t: &TeamFigures| serde_json::json!({ "total": t.fouls, "by_kind": t.fouls_by_kind });
    let play_time = r.blue.possession_seconds + r.yellow.possession_seconds;
    let share = |t: &TeamFigures| {
        if play_time > 0.0 {
            t.possession_seconds / play_time
        } else {
            0.0
        }
    };
    serde_json::json!({
        "score": { "blue": r.blue.goals, "yellow": r.yellow.goals },
        "shots": { "blue": r.blue.shots, "yellow": r.yellow.shots },
        "shots_on_target": { "blue": r.blue.shots_on_target, "yellow": r.yellow.shots_on_target },
        "shots_saved": { "blue": r.blue.shots_saved, "yellow": r.yellow.shots_saved },
        "shots_blocked": { "blue": r.blue.shots_blocked, "yellow": r.yellow.shots_blocked },
        "passes": { "blue": r.blue.passes, "yellow": r.yellow.passes },
        "possession": { "blue": share(&r.blue), "yellow": share(&r.yellow) },
        "balls_lost": {
            "blue": { "own_third": r.blue.balls_lost[0], "middle_third": r.blue.balls_lost[1], "their_third": r.blue.balls_lost[2] },
            "yellow": { "own_third": r.yellow.balls_lost[0], "middle_third": r.yellow.balls_lost[1], "their_third": r.yellow.balls_lost[2] },
        },
        "ball_in_own_half": {
            "blue": if play_time > 0.0 { r.blue.ball_in_own_half_seconds / play_time } else { 0.0 },
            "yellow": if play_time > 0.0 { r.yellow.ball_in_own_half_seconds / play_time } else { 0.0 },
        },
        "fouls": { "blue": fouls(&r.blue), "yellow": fouls(&r.yellow) },
        "set_pieces": {
            "blue": set_pieces(&r.blue),
            "yellow": set_pieces(&r.yellow),
        },
        "teams": { "blue": r.blue_ai, "yellow": r.yellow_ai },
        "referee_events": r.referee_events,
        "goals": r.goals,
        "sim_seconds": r.sim_seconds,
        "wall_seconds": r.wall_seconds,
        "speedup": r.speedup,
    })
}

/// A team's kickoffs and free kicks: how many, how long from the command to the ball moving.
fn set_pieces(t: &TeamFigures) -> serde_json::Value {
    serde_json::json!({
        "taken": t.set_pieces,
        "mean_seconds": t.set_piece_seconds_mean(),
        "max_seconds": t.set_piece_seconds_max,
        "timed_out": t.set_pieces_timed_out,
    })
}

fn color_name(c: crate::config::TeamColor) -> &'static str {
    match c {
        crate::config::TeamColor::Blue => "blue",
        crate::config::TeamColor::Yellow => "yellow",
    }
}

/// The winner line: who won, or a draw.
pub fn result_line(r: &MatchReport) -> String {
    use std::cmp::Ordering::*;
    match r.blue.goals.cmp(&r.yellow.goals) {
        Greater => format!(
            "blue ({}) won {} : {}",
            r.blue_ai, r.blue.goals, r.yellow.goals
        ),
        Less => format!(
            "yellow ({}) won {} : {}",
            r.yellow_ai, r.yellow.goals, r.blue.goals
        ),
        Equal => format!("draw {} : {}", r.blue.goals, r.yellow.goals),
    }
}

fn text(r: &MatchReport) -> String {
    let play_time = (r.blue.possession_seconds + r.yellow.possession_seconds).max(1e-9);
    let mut s = format!(
        "blue ({}) {} : {} yellow ({})\n{}\n",
        r.blue_ai,
        r.blue.goals,
        r.yellow.goals,
        r.yellow_ai,
        result_line(r)
    );
    for (name, t) in [("blue", &r.blue), ("yellow", &r.yellow)] {
        let kinds: Vec<String> = t
            .fouls_by_kind
            .iter()
            .filter(|(_, n)| **n > 0)
            .map(|(k, n)| format!("{k} {n}"))
            .collect();
        s += &format!(
            "{name:>6}: shots {} ({} on target, {} saved, {} blocked), passes {} completed / {} intercepted or lost, possession {:.0} %, set pieces {} in {:.1} s on average (longest {:.1} s{}), fouls {}{}\n",
            t.shots,
            t.shots_on_target,
            t.shots_saved,
            t.shots_blocked,
            t.passes.completed,
            t.passes.attempted.saturating_sub(t.passes.completed),
            100.0 * t.possession_seconds / play_time,
            t.set_pieces,
            t.set_piece_seconds_mean(),
            t.set_piece_seconds_max,
            if t.set_pieces_timed_out > 0 {
                format!(", {} not taken in time", t.set_pieces_timed_out)
            } else {
                String::new()
            },
            t.fouls,
            if kinds.is_empty() {
                String::new()
            } else {
                format!(" ({})", kinds.join(", "))
            }
        );
    }
    for g in &r.goals {
        let touches: Vec<String> = g
            .touches
            .iter()
            .rev()
            .map(|t| {
                format!(
                    "{} {} at ({:.1}, {:.1}) {:.1} s before",
                    color_name(t.team),
                    t.robot,
                    t.ball[0],
                    t.ball[1],
                    g.time - t.time
                )
            })
            .collect();
        s += &format!(
            "  goal {:>5.1} s by {}; last touches: {}\n",
            g.time,
            color_name(g.by),
            if touches.is_empty() {
                "none".into()
            } else {
                touches.join(", ")
            }
        );
    }
    s += "        (shots: kicks from the attacking half aimed at the goal, up to 0.1 m wide of a post; on target: between the posts; possession: share of \
          ball-in-play time each team touched the ball last)\n";
    s += &format!(
        "{:.0} s simulated (playing time plus stoppages and the half-time break) in {:.2} s: {:.0}x real time\n",
        r.sim_seconds, r.wall_seconds, r.speedup
    );
    s
}
