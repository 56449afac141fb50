//! `tikitaka model ball|intercept`: the physics models' answers for one situation.
//!
//! JSON keys (snake_case, SI units) are listed in docs/physics.md and kept stable.

use super::{Floats, parse_dt, parse_floats, parse_non_negative};
use crate::physics::{
    BallParams, BallSample, ChipBall, FieldBounds, RobotLimits, StraightBall, Vec2, intercept,
    sample_chip, sample_straight,
};
use anyhow::{Result, bail};
use clap::{Args, Subcommand};
use serde_json::json;

/// Robot height used for chip reachability (m): grSim robots are 0.147 m tall.
pub const ROBOT_HEIGHT: f32 = 0.15;

#[derive(Debug, Args)]
pub struct ModelArgs {
    #[command(subcommand)]
    pub what: ModelCommand,
}

#[derive(Debug, Subcommand)]
pub enum ModelCommand {
    /// Switch, stop and chip-hop figures of a ball kicked at a given speed.
    Ball(BallArgs),
    /// First interception of a ball by a robot (12 × 9 m Division A field).
    Intercept(InterceptArgs),
}

#[derive(Debug, Args)]
pub struct BallArgs {
    /// Kick speed (m/s).
    #[arg(long, value_parser = parse_non_negative)]
    pub speed: f32,
    /// Chip angle (degrees, default 45).
    #[arg(long, value_parser = parse_non_negative)]
    pub chip_angle: Option<f32>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Args)]
pub struct InterceptArgs {
    /// Robot position and optional velocity: X,Y[,VX,VY] (m, m/s).
    #[arg(long, value_parser = parse_floats, allow_hyphen_values = true)]
    pub robot: Floats,
    /// Ball position and velocity: X,Y,VX,VY (m, m/s).
    #[arg(long, value_parser = parse_floats, allow_hyphen_values = true)]
    pub ball: Floats,
    /// Chip the ball at this angle (degrees) instead of a flat kick.
    #[arg(long, value_parser = parse_non_negative)]
    pub chip_angle: Option<f32>,
    /// Sample step (s).
    #[arg(long, default_value = "0.016666668", value_parser = parse_dt)]
    pub dt: f32,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `model ball` or `model intercept`, printing to stdout.
pub fn run(args: &ModelArgs) -> Result<()> {
    let text = match &args.what {
        ModelCommand::Ball(a) => ball(a)?,
        ModelCommand::Intercept(a) => intercept_cmd(a)?,
    };
    println!("{text}");
    Ok(())
}

/// Default ball parameters with an optional chip angle, validated.
fn params_with_chip(chip_angle: Option<f32>) -> Result<BallParams> {
    let mut p = BallParams::default();
    if let Some(a) = chip_angle {
        p.chip.angle_deg = a;
    }
    p.validate()
        .map_err(|e| anyhow::anyhow!("--chip-angle: {e}"))?;
    Ok(p)
}

fn pair(v: Vec2) -> [f32; 2] {
    [v.x, v.y]
}

/// `model ball`: the text (or JSON) report.
pub fn ball(a: &BallArgs) -> Result<String> {
    let p = params_with_chip(a.chip_angle)?;
    let flat = StraightBall::kicked(&p, Vec2::zeros(), Vec2::new(a.speed, 0.0));
    let chip = ChipBall::kicked(&p, Vec2::zeros(), Vec2::new(1.0, 0.0), a.speed);
    let hops = chip.hops();
    let report = json!({
        "speed": a.speed,
        "switch_time": flat.switch_time(),
        "switch_speed": flat.switch_speed(),
        "stop_time": flat.stop_time(),
        "stop_distance": flat.stop_distance(),
        "chip": {
            "angle_deg": p.chip.angle_deg,
            "hops": hops.iter().map(|h| json!({
                "time": h.time, "distance": h.point.x, "point": pair(h.point)
            })).collect::<Vec<_>>(),
            "roll_start_time": chip.roll_start_time(),
            "stop_time": chip.stop_time(),
            "stop_distance": chip.stop_pos().x,
        },
    });
    if a.json {
        return Ok(serde_json::to_string_pretty(&report)?);
    }
    let mut s = format!(
        "flat kick at {:.3} m/s: slides to {:.3} m/s by {:.3} s, stops after {:.3} s at {:.3} m\n",
        a.speed,
        flat.switch_speed(),
        flat.switch_time(),
        flat.stop_time(),
        flat.stop_distance()
    );
    s += &format!("chip at {:.1}°:", p.chip.angle_deg);
    for (i, h) in hops.iter().enumerate() {
        s += &format!(" landing {} at {:.3} s, {:.3} m;", i + 1, h.time, h.point.x);
    }
    s += &format!(
        " rolls from {:.3} s, stops after {:.3} s at {:.3} m",
        chip.roll_start_time(),
        chip.stop_time(),
        chip.stop_pos().x
    );
    Ok(s)
}

/// `model intercept`: the text (or JSON) report.
pub fn intercept_cmd(a: &InterceptArgs) -> Result<String> {
    let robot = match *a.robot.0.as_slice() {
        [x, y] => (Vec2::new(x, y), Vec2::zeros()),
        [x, y, vx, vy] => (Vec2::new(x, y), Vec2::new(vx, vy)),
        _ => bail!("--robot wants X,Y or X,Y,VX,VY"),
    };
    let &[bx, by, bvx, bvy] = a.ball.0.as_slice() else {
        bail!("--ball wants X,Y,VX,VY");
    };
    let (bp, bv) = (Vec2::new(bx, by), Vec2::new(bvx, bvy));
    let p = params_with_chip(a.chip_angle)?;
    let bounds = FieldBounds::DIVISION_A;
    let limits = RobotLimits::default();
    let mut samples: Vec<BallSample> = Vec::new();
    let kind = if a.chip_angle.is_some() {
        let speed = bv.norm();
        let dir = if speed > 0.0 {
            bv / speed
        } else {
            Vec2::new(1.0, 0.0)
        };
        let ball = ChipBall::kicked(&p, bp, dir, speed);
        sample_chip(&ball, a.dt, &bounds, ROBOT_HEIGHT, &mut samples);
        "chip"
    } else {
        let ball = StraightBall::kicked(&p, bp, bv);
        sample_straight(&ball, a.dt, &bounds, &mut samples);
        "straight"
    };
    let hit = intercept(
        &samples,
        a.dt,
        robot.0,
        robot.1,
        limits.vel_max,
        limits.acc_max,
    );
    if a.json {
        let hit = hit.map(|h| json!({ "k": h.k, "time": h.time, "point": pair(h.point) }));
        let report = json!({ "ball_kind": kind, "dt": a.dt, "interception": hit });
        return Ok(serde_json::to_string_pretty(&report)?);
    }
    Ok(match hit {
        Some(h) => format!(
            "interception at step k = {} (t = {:.3} s) at ({:.3}, {:.3}) m",
            h.k, h.time, h.point.x, h.point.y
        ),
        None => "no interception inside the field".to_string(),
    })
}
