//! `match --png`: the match summary as a picture, one pair of bars per figure (blue above,
//! yellow below), scaled to the larger of the two, with the values written beside them.

use super::text;
use crate::sim::match_runner::{MatchReport, TeamFigures};
use plotters::prelude::*;
use std::path::Path;

const BLUE: RGBColor = RGBColor(40, 90, 230);
const YELLOW: RGBColor = RGBColor(230, 200, 0);

/// The figures drawn, as (label, blue, yellow).
fn rows(r: &MatchReport) -> Vec<(&'static str, f64, f64)> {
    let play = (r.blue.possession_seconds + r.yellow.possession_seconds).max(1e-9);
    let lost = |t: &TeamFigures| t.passes.attempted.saturating_sub(t.passes.completed) as f64;
    vec![
        ("goals", r.blue.goals as f64, r.yellow.goals as f64),
        ("shots", r.blue.shots as f64, r.yellow.shots as f64),
        (
            "passes completed",
            r.blue.passes.completed as f64,
            r.yellow.passes.completed as f64,
        ),
        ("passes lost", lost(&r.blue), lost(&r.yellow)),
        (
            "possession %",
            (100.0 * r.blue.possession_seconds / play).round(),
            (100.0 * r.yellow.possession_seconds / play).round(),
        ),
        ("fouls", r.blue.fouls as f64, r.yellow.fouls as f64),
    ]
}

/// Writes the summary of `report` to `out` (PNG).
pub fn draw_match(report: &MatchReport, out: &Path) -> anyhow::Result<()> {
    let title = format!(
        "blue ({}) {} : {} yellow ({})",
        report.blue_ai, report.blue.goals, report.yellow.goals, report.yellow_ai
    );
    let sub = format!(
        "{}  -  {:.0} s simulated (stoppages included)",
        crate::cli::match_::result_line(report),
        report.sim_seconds
    );
    let rows: Vec<(String, f64, f64)> = rows(report)
        .into_iter()
        .map(|(l, b, y)| (l.to_string(), b, y))
        .collect();
    draw_pairs(&title, &sub, &rows, out)
}

/// Pairs of bars (blue above, yellow below), one row per figure, each row scaled to the larger
/// of its two values, with the values written beside them; `match --png` and `eval ladder --png`.
pub fn draw_pairs(
    title: &str,
    sub: &str,
    rows: &[(String, f64, f64)],
    out: &Path,
) -> anyhow::Result<()> {
    let (w, row_h, top) = (760i32, 44i32, 70i32);
    let h = top + rows.len() as i32 * row_h + 20;
    let root = BitMapBackend::new(out, (w as u32, h as u32)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| anyhow::anyhow!("drawing {}: {e}", out.display());
    root.fill(&RGBColor(25, 30, 40)).map_err(|e| err(&e))?;
    text::draw(&root, title, (16, 14), 2, &WHITE).map_err(|e| err(&e))?;
    text::draw(&root, sub, (16, 42), 1, &RGBColor(190, 190, 190)).map_err(|e| err(&e))?;
    let (bar_x0, bar_x1) = (250, w - 90);
    for (i, (label, b, y)) in rows.iter().enumerate() {
        let y0 = top + i as i32 * row_h;
        text::draw(&root, label, (16, y0 + 14), 1, &WHITE).map_err(|e| err(&e))?;
        let max = b.max(*y).max(1e-9);
        for (k, (v, colour)) in [(*b, BLUE), (*y, YELLOW)].into_iter().enumerate() {
            let yb = y0 + 4 + k as i32 * 18;
            let len = ((bar_x1 - bar_x0) as f64 * v / max).round() as i32;
            root.draw(&Rectangle::new(
                [(bar_x0, yb), (bar_x0 + len.max(1), yb + 14)],
                colour.filled(),
            ))
            .map_err(|e| err(&e))?;
            let shown = if v.fract() == 0.0 {
                format!("{v}")
            } else {
                format!("{v:.2}")
            };
            text::draw(&root, &shown, (bar_x0 + len + 8, yb + 3), 1, &WHITE)
                .map_err(|e| err(&e))?;
        }
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
