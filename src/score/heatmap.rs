//! The paper's Fig. 6: the score of each best interception point over the field. Every CACOP
//! of the sweep puts its score on the cell of its interception point (a cell keeps its best),
//! coloured on the web viewer's score scale (`view::style`) with the field's markings and a
//! legend; our robots blue, opponents yellow, the ball orange.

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

/// Draws the heatmap of `scorer` over the sweep's `cacops` in `world` into `out` (PNG): the
/// field with its markings, each cell in the score scale the web viewer uses (rescaled over
/// this set: 0 = its worst, 1 = its best), the robots and the ball, a title and the scale.
pub fn draw(
    world: &World,
    cacops: &[Cacop],
    scorer: &mut dyn Scorer,
    out: &Path,
) -> anyhow::Result<()> {
    use crate::view::style::{BALL, BLUE, YELLOW, score_rgb};
    use crate::viz::field::{FieldPixels, draw_marks, draw_score_scale, rgb};
    use crate::viz::text;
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
    let cell = 8i32;
    let margin = 36i32;
    let legend = 56i32;
    let (fw, fh) = (cols as i32 * cell, rows as i32 * cell);
    let (w, h) = (fw + 2 * margin, fh + 2 * margin + legend);
    let root = BitMapBackend::new(out, (w as u32, h as u32)).into_drawing_area();
    let err = |e: String| anyhow::anyhow!("cannot draw {}: {e}", out.display());
    root.fill(&RGBColor(27, 31, 36))
        .map_err(|e| err(e.to_string()))?;
    root.draw(&Rectangle::new(
        [
            (margin / 2, margin / 2),
            (w - margin / 2, margin + fh + margin / 2),
        ],
        RGBColor(46, 107, 52).filled(),
    ))
    .map_err(|e| err(e.to_string()))?;
    for j in 0..rows {
        for i in 0..cols {
            if let Some(v) = cells[j * cols + i] {
                let t = if hi > lo { (v - lo) / (hi - lo) } else { 1.0 };
                // Row 0 is −y: draw it at the bottom.
                let (x0, y0) = (
                    margin + i as i32 * cell,
                    margin + (rows - 1 - j) as i32 * cell,
                );
                root.draw(&Rectangle::new(
                    [(x0, y0), (x0 + cell, y0 + cell)],
                    rgb(score_rgb(t)).filled(),
                ))
                .map_err(|e| err(e.to_string()))?;
            }
        }
    }
    let to = FieldPixels {
        px_per_m: fw as f64 / (2.0 * f.half_length as f64),
        centre: (margin + fw / 2, margin + fh / 2),
    };
    draw_marks(&root, f, &to).map_err(|e| err(e.to_string()))?;
    let px = |p: crate::geometry::Vec2| to.px(p);
    let r = (0.09 * to.px_per_m).max(3.0) as i32;
    for (robots, colour) in [(&world.ours, BLUE), (&world.theirs, YELLOW)] {
        for robot in robots.iter() {
            root.draw(&Circle::new(px(robot.pos), r, rgb(colour).filled()))
                .map_err(|e| err(e.to_string()))?;
            root.draw(&Circle::new(px(robot.pos), r, BLACK.stroke_width(1)))
                .map_err(|e| err(e.to_string()))?;
        }
    }
    if let Some(b) = world.ball {
        root.draw(&Circle::new(px(b.pos), (r / 2).max(3), rgb(BALL).filled()))
            .map_err(|e| err(e.to_string()))?;
    }
    let title = format!(
        "pass score of the best interception point per cell ({}, {} CACOPs); blue: ours, yellow: theirs",
        scorer.name(),
        cacops.len()
    );
    text::label(&root, &title, (margin, 6), 1, &WHITE).map_err(|e| err(e.to_string()))?;
    let y = margin + fh + margin / 2 + 14;
    draw_score_scale(
        &root,
        (margin, y),
        fw.min(480),
        "score of the cell's best pass",
    )
    .map_err(|e| err(e.to_string()))?;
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
