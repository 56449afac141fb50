//! `tikitaka heatmap intercept`: the paper's interception-time picture as a PNG.

use super::{parse_dt, parse_non_negative};
use crate::physics::{BallParams, FieldBounds, RobotLimits, StraightBall, Vec2};
use crate::viz::heatmap::{draw_intercept_png, intercept_grid};
use anyhow::Result;
use clap::{Args, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct HeatmapArgs {
    #[command(subcommand)]
    pub what: HeatmapCommand,
}

#[derive(Debug, Subcommand)]
pub enum HeatmapCommand {
    /// Interception time of a stationary robot at every 5 cm cell, for a ball rolling to +x.
    Intercept(InterceptHeatmapArgs),
    /// The feasible collaborative behaviour set of a scene (the paper's Fig. 5).
    Feasible(FeasibleHeatmapArgs),
    /// The score of each best interception point over the field (the paper's Fig. 6; same as
    /// `eval passscore`).
    Passscore(crate::cli::eval::PassscoreArgs),
}

#[derive(Debug, Args)]
pub struct FeasibleHeatmapArgs {
    /// Scene file (TOML: ball, leader, robots).
    #[arg(long, conflicts_with = "random", required_unless_present = "random")]
    pub scene: Option<PathBuf>,
    /// A reproducible random 11 v 11 scene.
    #[arg(long)]
    pub random: Option<u64>,
    /// Output PNG.
    #[arg(long, default_value = "feasible.png")]
    pub out: PathBuf,
}

#[derive(Debug, Args)]
pub struct InterceptHeatmapArgs {
    /// Ball speed (m/s). The start defaults to the paper's: (−2, 0) at 1 m/s, (−6, 0) otherwise.
    #[arg(long, value_parser = parse_non_negative)]
    pub ball_speed: f32,
    /// Ball start X (m), overriding the default.
    #[arg(long, allow_negative_numbers = true)]
    pub ball_x: Option<f32>,
    /// Output PNG.
    #[arg(long)]
    pub out: PathBuf,
    /// Sample step (s).
    #[arg(long, default_value = "0.016666668", value_parser = parse_dt)]
    pub dt: f32,
}

/// The paper's start points: 1 m/s from (−2, 0), 4 m/s (and anything else) from (−6, 0).
fn default_start_x(speed: f32) -> f32 {
    if speed <= 2.0 { -2.0 } else { -6.0 }
}

/// Runs `heatmap intercept`.
pub fn run(args: &HeatmapArgs, config: &crate::config::Config) -> Result<()> {
    let a = match &args.what {
        HeatmapCommand::Intercept(a) => a,
        HeatmapCommand::Passscore(p) => return crate::cli::eval::passscore(p.clone(), config),
        HeatmapCommand::Feasible(f) => {
            use crate::cli::sweep::SceneSource;
            let source = match (&f.scene, f.random) {
                (Some(p), _) => SceneSource::File(p.clone()),
                (None, seed) => SceneSource::Random(seed.unwrap_or(0)),
            };
            return crate::cli::sweep::heatmap_feasible(&source, &f.out, config);
        }
    };
    let bounds = FieldBounds::DIVISION_A;
    let x = a.ball_x.unwrap_or_else(|| default_start_x(a.ball_speed));
    anyhow::ensure!(
        x.is_finite() && x.abs() <= bounds.half_length,
        "--ball-x {x} is outside the field"
    );
    let ball = StraightBall::kicked(
        &BallParams::default(),
        Vec2::new(x, 0.0),
        Vec2::new(a.ball_speed, 0.0),
    );
    let grid = intercept_grid(&ball, a.dt, &bounds, &RobotLimits::default(), 0.05);
    draw_intercept_png(&a.out, &grid, &bounds, &ball, None)?;
    let reached = grid.times.iter().filter(|t| t.is_some()).count();
    println!(
        "{}: {} × {} cells, {} with an interception",
        a.out.display(),
        grid.nx,
        grid.ny,
        reached
    );
    Ok(())
}
