//! `tikitaka eval 4v4`: the paper's passing experiment for one or both scorers.

use crate::config::Config;
use crate::score::episode::Defenders;
use crate::score::episode::EpisodeParams;
use crate::score::eval::{EvalReport, evaluate_with};
use crate::score::linear::LinearScorer;
use crate::score::mlp::MlpScorer;

#[derive(Debug, clap::Subcommand)]
pub enum EvalCommand {
    /// 4 attackers that only pass vs 4 defenders that only defend: completed-pass rate and
    /// mean threat of the passes.
    #[command(name = "4v4")]
    FourVsFour(FourArgs),
    /// The paper's Fig. 6: the score of each best interception point over the field.
    Passscore(PassscoreArgs),
    /// Whole matches in the embedded simulator: the team with the MLP scorer against the same
    /// team with the linear scorer; win rate of the MLP side (draws count half).
    Match(MatchSeriesArgs),
    /// Our team against each sparring team (baseline, press, …), many matches in parallel:
    /// results, goals, shots, passes, balls lost by third, balls sent out, fouls by kind.
    Ladder(super::ladder::LadderArgs),
}

#[derive(Debug, Clone, clap::Args)]
pub struct MatchSeriesArgs {
    /// Matches (colours alternate; match i plays seed + i).
    #[arg(long, default_value_t = 40)]
    pub matches: usize,
    /// Playing time of each match (simulated seconds, two halves).
    #[arg(long, default_value_t = 300.0)]
    pub seconds: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long)]
    pub json: bool,
}

pub fn match_series(a: MatchSeriesArgs, config: &Config) -> anyhow::Result<()> {
    let c = config.score.clone();
    let mlp = move || -> anyhow::Result<Box<dyn crate::score::Scorer>> {
        Ok(Box::new(MlpScorer::load(
            &c.resolved_model_path(),
            &c.hidden,
        )?))
    };
    let c2 = config.score.clone();
    let linear = move || -> anyhow::Result<Box<dyn crate::score::Scorer>> {
        Ok(Box::new(LinearScorer::from_config(&c2)?))
    };
    let r = crate::score::team::series(config, &mlp, &linear, a.matches, a.seconds, a.seed)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        println!(
            "{} vs {}: {} matches of {} s: {} won, {} drawn, {} lost, win rate {:.2}, goals {}:{}",
            r.first,
            r.second,
            r.matches,
            r.seconds_per_match,
            r.wins,
            r.draws,
            r.losses,
            r.win_rate,
            r.goals_for,
            r.goals_against
        );
    }
    Ok(())
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ScorerChoice {
    /// The one `[score] kind` names.
    Config,
    Linear,
    Mlp,
    /// Linear and MLP on the same starts.
    Both,
}

#[derive(Debug, Clone, clap::Args)]
pub struct FourArgs {
    #[arg(long, value_enum, default_value = "active")]
    pub defenders: Defenders,
    #[arg(long, default_value_t = 200)]
    pub episodes: usize,
    #[arg(long, value_enum, default_value = "config")]
    pub scorer: ScorerChoice,
    /// Seed of the starts and the kick noise.
    #[arg(long, default_value_t = 2019)]
    pub seed: u64,
    /// Kick direction noise, standard deviation (degrees).
    #[arg(long, default_value_t = 1.0)]
    pub dir_noise_deg: f32,
    /// Kick speed noise, relative standard deviation.
    #[arg(long, default_value_t = 0.03)]
    pub speed_noise: f32,
    /// Keep CACOPs whose ball passes within an opponent's reach (no body check).
    #[arg(long)]
    pub no_body_check: bool,
    /// Play the feasible set without `[pass] robust_directions` (on here by default: the
    /// experiment only passes, so it plays the passes that survive a crooked kick).
    #[arg(long)]
    pub no_robust_directions: bool,
    /// Print JSON (one object, or an array for `--scorer both`).
    #[arg(long)]
    pub json: bool,
}

pub fn run(cmd: EvalCommand, config: &Config) -> anyhow::Result<()> {
    match cmd {
        EvalCommand::FourVsFour(a) => four(a, config),
        EvalCommand::Passscore(a) => passscore(a, config),
        EvalCommand::Match(a) => match_series(a, config),
        EvalCommand::Ladder(a) => super::ladder::run(&a, config),
    }
}

pub fn four(a: FourArgs, config: &Config) -> anyhow::Result<()> {
    let mut config = config.clone();
    config.pass.robust_directions = !a.no_robust_directions;
    let config = &config;
    let c = &config.score;
    let mut params = EpisodeParams::new(a.defenders);
    params.dir_noise = a.dir_noise_deg.to_radians();
    params.speed_noise = a.speed_noise;
    params.body_check = !a.no_body_check;
    let linear = || -> anyhow::Result<EvalReport> {
        let s = LinearScorer::from_config(c)?;
        Ok(evaluate_with(config, &s, &params, a.episodes, a.seed))
    };
    let mlp = || -> anyhow::Result<EvalReport> {
        let s = MlpScorer::load(&c.resolved_model_path(), &c.hidden)?;
        Ok(evaluate_with(config, &s, &params, a.episodes, a.seed))
    };
    let reports = match a.scorer {
        ScorerChoice::Linear => vec![linear()?],
        ScorerChoice::Mlp => vec![mlp()?],
        ScorerChoice::Both => vec![linear()?, mlp()?],
        ScorerChoice::Config => match c.kind {
            crate::config::ScorerKind::Linear => vec![linear()?],
            crate::config::ScorerKind::Mlp => vec![mlp()?],
        },
    };
    if a.json {
        let text = if reports.len() == 1 {
            serde_json::to_string_pretty(&reports[0])?
        } else {
            serde_json::to_string_pretty(&reports)?
        };
        println!("{text}");
    } else {
        for r in &reports {
            println!(
                "{:<6} vs {:?} defenders: {} episodes, {}/{} passes completed ({:.1} %), mean threat {:.4} (planned {:.4}); lost: {} intercepted, {} out, {} defense area, {} timeout",
                r.scorer,
                r.defenders,
                r.episodes,
                r.completed,
                r.attempted,
                100.0 * r.completed_rate,
                r.mean_threat,
                r.mean_planned_threat,
                r.lost_intercepted,
                r.lost_out,
                r.lost_defense_area,
                r.lost_timeout
            );
        }
    }
    Ok(())
}

#[derive(Debug, Clone, clap::Args)]
pub struct PassscoreArgs {
    /// Scene file (TOML, see `pass::scene`); a random 4 v 4 start when absent.
    #[arg(long)]
    pub scene: Option<std::path::PathBuf>,
    /// Seed of the random start when no scene is given.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, value_enum, default_value = "config")]
    pub scorer: ScorerChoice,
    #[arg(long, default_value = "passscore.png")]
    pub out: std::path::PathBuf,
}

/// `passscore` (meant to sit under `tikitaka heatmap` next to `intercept` and `feasible`).
pub fn passscore(a: PassscoreArgs, config: &Config) -> anyhow::Result<()> {
    let field = crate::geometry::Field::from_config(&config.field);
    let (world, leader) = match &a.scene {
        Some(p) => {
            let s = crate::pass::Scene::load(p, field)?;
            (s.world, s.leader)
        }
        None => (crate::score::episode::random_4v4(a.seed, &field), 0),
    };
    let mut sweeper = crate::pass::Sweeper::with_backend(config, crate::config::SweepBackend::Cpu);
    let cacops = sweeper.sweep(&world, leader)?.cacops;
    let mut scorer: Box<dyn crate::score::Scorer> = match a.scorer {
        ScorerChoice::Linear => Box::new(LinearScorer::from_config(&config.score)?),
        ScorerChoice::Mlp => Box::new(MlpScorer::load(
            &config.score.resolved_model_path(),
            &config.score.hidden,
        )?),
        ScorerChoice::Config | ScorerChoice::Both => crate::score::from_config(config)?,
    };
    crate::score::heatmap::draw(&world, &cacops, scorer.as_mut(), &a.out)?;
    println!(
        "{}: {} CACOPs scored by {}",
        a.out.display(),
        cacops.len(),
        scorer.name()
    );
    Ok(())
}
