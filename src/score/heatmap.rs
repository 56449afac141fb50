//! The paper's Fig. 6: the score of each best interception point over the field. Every CACOP
//! of the sweep puts its score on the cell of its interception point (a cell keeps its best),
//! coloured from blue (low) to red (high); our robots are drawn dark blue, opponents yellow,
//! the ball orange. No text (the bitmap backend has no font without system font libraries).

use super::{FeatureVec, Scorer};
use crate::geometry::Field;
use crate::pass::Cacop;
use crate::world::World;
use std::path::Path;

/// Best score per cell over a `cols` × `rows` grid on the field (`None`: no CACOP there).
pub fn grid(
    field: &Field,
    cacops: &[Cacop],
    scores: &[f32],
    cols: usize,
    rows: usize,
) -> Vec<Option<f32>> {
    let mut cells = vec![None; cols * rows];
    for (c, &s) in cacops.iter().zip(scores) {
        let u = (c.point[0] + field.half_length) / (2.0 * field.half_length);
        let v = (c.point[1] + field.half_width) / (2.0 * field.half_width);
        if !(0.0..=1.0).contains(&u) || !(0.0..=1.0).contains(&v) {
            continue;
        }
        let i = ((u * cols as f32) as usize).min(cols - 1);
        let j = ((v * rows as f32) as usize).min(rows - 1);
        let cell: &mut Option<f32> = &mut cells[j * cols + i];
        *cell = Some(cell.map_or(s, |b: f32| b.max(s)));
    }
    cells
}

/// Blue (t = 0) → red (t = 1) through white-ish purple.
fn colour(t: f32) -> plotters::style::RGBColor {
    let t = t.clamp(0.0, 1.0);
    plotters::style::RGBColor(
        (255.0 * t) as u8,
        (40.0 + 60.0 * (1.0 - (2.0 * t - 1.0).abs())) as u8,
        (255.0 * (1.0 - t)) as u8,
    )
}

/// Draws the heatmap of `scorer` over the sweep's `cacops` in `world` into `out` (PNG).
pub fn draw(
    world: &World,
    cacops: &[Cacop],
    scorer: &mut dyn Scorer,
    out: &Path,
) -> anyhow::Result<()> {
    use plotters::prelude::*;
    let feats: Vec<FeatureVec> = cacops.iter().map(|c| c.features.to_array()).collect();
    let scores = scorer.score_batch(&feats);
    let f = &world.field;
    let (cols, rows) = (120usize, 90usize);
    let cells = grid(f, cacops, &scores, cols, rows);
    let (lo, hi) = cells
        .iter()
        .flatten()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    let scale = 8i32;
    let (w, h) = (cols as i32 * scale, rows as i32 * scale);
    let root = BitMapBackend::new(out, (w as u32, h as u32)).into_drawing_area();
    let err = |e: String| anyhow::anyhow!("cannot draw {}: {e}", out.display());
    root.fill(&RGBColor(30, 110, 30))
        .map_err(|e| err(e.to_string()))?;
    for j in 0..rows {
        for i in 0..cols {
            if let Some(v) = cells[j * cols + i] {
                let t = if hi > lo { (v - lo) / (hi - lo) } else { 1.0 };
                // Row 0 is −y: draw it at the bottom.
                let (x0, y0) = (i as i32 * scale, (rows - 1 - j) as i32 * scale);
                root.draw(&Rectangle::new(
                    [(x0, y0), (x0 + scale, y0 + scale)],
                    colour(t).filled(),
                ))
                .map_err(|e| err(e.to_string()))?;
            }
        }
    }
    let px = |x: f32, y: f32| {
        (
            ((x + f.half_length) / (2.0 * f.half_length) * w as f32) as i32,
            ((f.half_width - y) / (2.0 * f.half_width) * h as f32) as i32,
        )
    };
    let r = (0.09 / (2.0 * f.half_length) * w as f32).max(3.0) as i32;
    let line = |a: (f32, f32), b: (f32, f32)| {
        PathElement::new(vec![px(a.0, a.1), px(b.0, b.1)], WHITE.stroke_width(2))
    };
    let (hl, hw) = (f.half_length, f.half_width);
    for (a, b) in [
        ((-hl, -hw), (hl, -hw)),
        ((hl, -hw), (hl, hw)),
        ((hl, hw), (-hl, hw)),
        ((-hl, hw), (-hl, -hw)),
        ((0.0, -hw), (0.0, hw)),
    ] {
        root.draw(&line(a, b)).map_err(|e| err(e.to_string()))?;
    }
    for robot in &world.ours {
        root.draw(&Circle::new(
            px(robot.pos.x, robot.pos.y),
            r,
            RGBColor(0, 0, 120).filled(),
        ))
        .map_err(|e| err(e.to_string()))?;
    }
    for robot in &world.theirs {
        root.draw(&Circle::new(
            px(robot.pos.x, robot.pos.y),
            r,
            RGBColor(240, 220, 0).filled(),
        ))
        .map_err(|e| err(e.to_string()))?;
    }
    if let Some(b) = world.ball {
        root.draw(&Circle::new(
            px(b.pos.x, b.pos.y),
            (r / 2).max(2),
            RGBColor(255, 140, 0).filled(),
        ))
        .map_err(|e| err(e.to_string()))?;
    }
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{Config, SweepBackend};
    use crate::pass::{Scene, Sweeper};

    #[test]
    fn cells_keep_the_best_score_of_their_points() {
        let config = Config::builtin().unwrap();
        let scene = Scene::random(5, Field::default());
        let mut s = Sweeper::with_backend(&config, SweepBackend::Cpu);
        let cacops = s.sweep(&scene.world, scene.leader).unwrap().cacops;
        assert!(!cacops.is_empty());
        let scores: Vec<f32> = (0..cacops.len()).map(|i| i as f32).collect();
        let cells = grid(&scene.world.field, &cacops, &scores, 12, 9);
        let best = cells
            .iter()
            .flatten()
            .fold(f32::NEG_INFINITY, |a, &b| a.max(b));
        assert_eq!(best, (cacops.len() - 1) as f32);
        assert!(cells.iter().flatten().count() <= cacops.len());
    }
}
