//! The paper's Fig. 5: the field with both teams, every feasible interception point (flat kicks
//! light blue, chips orange) and the best flat and best chip ball paths.
//!
//! Ours are blue discs, theirs yellow, the leader has a white ring, the ball is an orange dot
//! with a black rim; a title and a legend (bitmap font, no font library) say so on the picture.

use crate::config::{Config, KickMode};
use crate::geometry::Vec2;
use crate::pass::{Frame, Scene, SweepResult, provisional_score};
use crate::physics::BallSample;
use crate::viz::text;
use anyhow::Context;
use plotters::prelude::*;
use std::path::Path;

const PX_PER_M: f64 = 90.0;

/// Writes the picture of `result` (a sweep of `scene`) to `out` (PNG).
pub fn draw(
    scene: &Scene,
    result: &SweepResult,
    config: &Config,
    out: &Path,
) -> anyhow::Result<()> {
    let f = scene.world.field;
    let margin = f.boundary_width.max(0.2) as f64;
    let (hl, hw) = (f.half_length as f64, f.half_width as f64);
    let w = ((2.0 * (hl + margin)) * PX_PER_M) as u32;
    let h = ((2.0 * (hw + margin)) * PX_PER_M) as u32;
    let root = BitMapBackend::new(out, (w, h)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| anyhow::anyhow!("drawing {}: {e}", out.display());
    root.fill(&RGBColor(30, 110, 50)).map_err(|e| err(&e))?;
    // Metres to pixels (y up).
    let px = |p: Vec2| -> (i32, i32) {
        (
            ((p.x as f64 + hl + margin) * PX_PER_M) as i32,
            ((hw + margin - p.y as f64) * PX_PER_M) as i32,
        )
    };
    let white = ShapeStyle::from(&WHITE).stroke_width(2);
    let rect = |a: Vec2, b: Vec2| Rectangle::new([px(a), px(b)], white);
    let v = Vec2::new;
    let (hlf, hwf) = (f.half_length, f.half_width);
    let mut shapes = vec![
        rect(v(-hlf, -hwf), v(hlf, hwf)),
        rect(
            v(-hlf, -f.defense_width / 2.0),
            v(-hlf + f.defense_depth, f.defense_width / 2.0),
        ),
        rect(
            v(hlf - f.defense_depth, -f.defense_width / 2.0),
            v(hlf, f.defense_width / 2.0),
        ),
        rect(
            v(-hlf - f.goal_depth, -f.goal_width / 2.0),
            v(-hlf, f.goal_width / 2.0),
        ),
        rect(
            v(hlf, -f.goal_width / 2.0),
            v(hlf + f.goal_depth, f.goal_width / 2.0),
        ),
    ];
    for s in shapes.drain(..) {
        root.draw(&s).map_err(|e| err(&e))?;
    }
    root.draw(&PathElement::new(
        vec![px(v(0.0, -hwf)), px(v(0.0, hwf))],
        white,
    ))
    .map_err(|e| err(&e))?;
    let r_cc = (f.center_circle_radius as f64 * PX_PER_M) as i32;
    root.draw(&Circle::new(px(v(0.0, 0.0)), r_cc, white))
        .map_err(|e| err(&e))?;

    // Feasible points.
    let light_blue = RGBColor(140, 200, 255);
    let orange = RGBColor(255, 150, 30);
    for c in &result.cacops {
        let color = match c.action.mode {
            KickMode::Flat => light_blue,
            KickMode::Chip => orange,
        };
        root.draw(&Circle::new(
            px(v(c.point[0], c.point[1])),
            3,
            color.filled(),
        ))
        .map_err(|e| err(&e))?;
    }

    // Best flat and best chip: the sampled ball path up to the interception.
    if let Some(frame) = Frame::new(config, &scene.world, scene.leader, scene.goalie) {
        for (mode, color) in [
            (KickMode::Flat, RGBColor(0, 90, 255)),
            (KickMode::Chip, RGBColor(220, 60, 0)),
        ] {
            let best = result
                .cacops
                .iter()
                .filter(|c| c.action.mode == mode)
                .max_by(|a, b| {
                    provisional_score(&a.features).total_cmp(&provisional_score(&b.features))
                });
            let Some(best) = best else { continue };
            let mut samples: Vec<BallSample> = Vec::new();
            frame.sample(&best.action, &mut samples);
            let upto = (best.k as usize + 1).min(samples.len());
            let mut path: Vec<(i32, i32)> = samples[..upto].iter().map(|s| px(s.pos)).collect();
            path.push(px(v(best.point[0], best.point[1])));
            root.draw(&PathElement::new(
                path,
                ShapeStyle::from(&color).stroke_width(4),
            ))
            .map_err(|e| err(&e))?;
            root.draw(&Circle::new(
                px(v(best.point[0], best.point[1])),
                8,
                ShapeStyle::from(&color).stroke_width(3),
            ))
            .map_err(|e| err(&e))?;
        }
    }

    // Robots and ball.
    let r_px = (config.robot.radius as f64 * PX_PER_M).max(3.0) as i32;
    for r in &scene.world.ours {
        root.draw(&Circle::new(
            px(r.pos),
            r_px,
            RGBColor(20, 60, 230).filled(),
        ))
        .map_err(|e| err(&e))?;
        if r.id == scene.leader {
            root.draw(&Circle::new(
                px(r.pos),
                r_px + 3,
                ShapeStyle::from(&WHITE).stroke_width(2),
            ))
            .map_err(|e| err(&e))?;
        }
    }
    for r in &scene.world.theirs {
        root.draw(&Circle::new(
            px(r.pos),
            r_px,
            RGBColor(240, 220, 0).filled(),
        ))
        .map_err(|e| err(&e))?;
    }
    for r in scene.world.ours.iter().chain(&scene.world.theirs) {
        let tip = r.pos + r.vel * 0.3;
        root.draw(&PathElement::new(
            vec![px(r.pos), px(tip)],
            ShapeStyle::from(&BLACK).stroke_width(2),
        ))
        .map_err(|e| err(&e))?;
    }
    if let Some(b) = scene.world.ball {
        root.draw(&Circle::new(px(b.pos), 5, RGBColor(255, 120, 0).filled()))
            .map_err(|e| err(&e))?;
        root.draw(&Circle::new(
            px(b.pos),
            5,
            ShapeStyle::from(&BLACK).stroke_width(1),
        ))
        .map_err(|e| err(&e))?;
    }
    // Title (top margin) and legend (bottom margin).
    let flat = result
        .cacops
        .iter()
        .filter(|c| c.action.mode == KickMode::Flat)
        .count();
    let title = format!(
        "feasible set: {} pass points ({} flat, {} chip), leader: blue {}",
        result.cacops.len(),
        flat,
        result.cacops.len() - flat,
        scene.leader
    );
    text::label(&root, &title, (8, 6), 2, &WHITE).map_err(|e| err(&e))?;
    let legend: [(&str, RGBColor); 6] = [
        ("ours", RGBColor(20, 60, 230)),
        ("theirs", RGBColor(240, 220, 0)),
        ("flat pass point", light_blue),
        ("chip pass point", orange),
        ("best flat pass", RGBColor(0, 90, 255)),
        ("best chip pass", RGBColor(220, 60, 0)),
    ];
    let (mut x, y) = (8, h as i32 - 18);
    for (name, colour) in legend {
        root.draw(&Rectangle::new([(x, y), (x + 12, y + 12)], colour.filled()))
            .map_err(|e| err(&e))?;
        text::label(&root, name, (x + 18, y + 2), 1, &WHITE).map_err(|e| err(&e))?;
        x += 18 + text::width(name, 1) + 24;
    }
    root.present()
        .with_context(|| format!("writing {}", out.display()))?;
    Ok(())
}
