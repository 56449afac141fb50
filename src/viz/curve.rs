//! Line charts of values in 0..1 over rounds (learning curves), with a title, a legend and
//! the axis labelled, drawn with the bitmap font of [`super::text`].

use super::text;
use plotters::prelude::*;
use std::path::Path;

/// Colours of the series in order (then repeated).
const COLOURS: [RGBColor; 6] = [
    RGBColor(90, 160, 255),
    RGBColor(255, 120, 80),
    RGBColor(120, 210, 120),
    RGBColor(230, 200, 0),
    RGBColor(200, 120, 230),
    RGBColor(255, 255, 255),
];

/// Draws each `(name, values)` series as a line with dots, x = the index of a value (labelled
/// `x_label`), y from 0 to 1 (values outside are clamped), to `out` (PNG).
pub fn draw_lines(
    title: &str,
    sub: &str,
    x_label: &str,
    series: &[(String, Vec<f64>)],
    out: &Path,
) -> anyhow::Result<()> {
    let (w, h) = (860i32, 520i32);
    let (left, right, top, bottom) = (60i32, 160i32, 70i32, 50i32);
    let root = BitMapBackend::new(out, (w as u32, h as u32)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| anyhow::anyhow!("drawing {}: {e}", out.display());
    root.fill(&RGBColor(25, 30, 40)).map_err(|e| err(&e))?;
    text::draw(&root, title, (16, 14), 2, &WHITE).map_err(|e| err(&e))?;
    text::draw(&root, sub, (16, 42), 1, &RGBColor(190, 190, 190)).map_err(|e| err(&e))?;
    let n = series.iter().map(|(_, v)| v.len()).max().unwrap_or(0);
    let span = (n.max(2) - 1) as f64;
    let (x0, x1, y0, y1) = (left, w - right, top, h - bottom);
    let px = |i: usize| x0 + ((x1 - x0) as f64 * i as f64 / span).round() as i32;
    let py = |v: f64| y1 - ((y1 - y0) as f64 * v.clamp(0.0, 1.0)).round() as i32;
    let grey = RGBColor(90, 95, 110);
    for k in 0..=4 {
        let v = k as f64 / 4.0;
        root.draw(&PathElement::new(vec![(x0, py(v)), (x1, py(v))], grey))
            .map_err(|e| err(&e))?;
        text::draw(&root, &format!("{v:.2}"), (16, py(v) - 4), 1, &WHITE).map_err(|e| err(&e))?;
    }
    for i in 0..n {
        root.draw(&PathElement::new(vec![(px(i), y1), (px(i), y1 + 6)], WHITE))
            .map_err(|e| err(&e))?;
        let label = i.to_string();
        text::draw(
            &root,
            &label,
            (px(i) - text::width(&label, 1) / 2, y1 + 10),
            1,
            &WHITE,
        )
        .map_err(|e| err(&e))?;
    }
    text::draw(
        &root,
        x_label,
        ((x0 + x1) / 2 - text::width(x_label, 1) / 2, y1 + 28),
        1,
        &WHITE,
    )
    .map_err(|e| err(&e))?;
    for (k, (name, values)) in series.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let pts: Vec<(i32, i32)> = values
            .iter()
            .enumerate()
            .map(|(i, v)| (px(i), py(*v)))
            .collect();
        root.draw(&PathElement::new(pts.clone(), colour.stroke_width(3)))
            .map_err(|e| err(&e))?;
        for p in pts {
            root.draw(&Circle::new(p, 4, colour.filled()))
                .map_err(|e| err(&e))?;
        }
        let ly = top + 10 + k as i32 * 20;
        root.draw(&Rectangle::new(
            [(x1 + 20, ly), (x1 + 36, ly + 8)],
            colour.filled(),
        ))
        .map_err(|e| err(&e))?;
        text::draw(&root, name, (x1 + 44, ly), 1, &WHITE).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
