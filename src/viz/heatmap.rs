//! Interception-time heatmap over the field (the paper's Fig.: who gets a pass first).
//!
//! Every 5 cm cell holds a stationary robot; its colour is its first interception time of one
//! ball (dark = early, light = late), a flat red where it gets no interception inside the field.

use crate::physics::{
    BallSample, FieldBounds, RobotLimits, StraightBall, Vec2, intercept, sample_straight,
};
use crate::viz::text;
use plotters::prelude::*;
use std::path::Path;

/// The grid of interception times: row-major from (−half_length, −half_width), `None` = none.
pub struct InterceptGrid {
    pub cell: f32,
    pub nx: usize,
    pub ny: usize,
    pub times: Vec<Option<f32>>,
}

/// Interception times of a stationary robot at the centre of every `cell` over `bounds`.
pub fn intercept_grid(
    ball: &StraightBall,
    dt: f32,
    bounds: &FieldBounds,
    limits: &RobotLimits,
    cell: f32,
) -> InterceptGrid {
    let mut samples: Vec<BallSample> = Vec::new();
    sample_straight(ball, dt, bounds, &mut samples);
    let nx = ((2.0 * bounds.half_length / cell).round() as usize).max(1);
    let ny = ((2.0 * bounds.half_width / cell).round() as usize).max(1);
    let mut times = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let p = Vec2::new(
                -bounds.half_length + (i as f32 + 0.5) * cell,
                -bounds.half_width + (j as f32 + 0.5) * cell,
            );
            let hit = intercept(
                &samples,
                dt,
                p,
                Vec2::zeros(),
                limits.vel_max,
                limits.acc_max,
            );
            times.push(hit.map(|h| h.time));
        }
    }
    InterceptGrid {
        cell,
        nx,
        ny,
        times,
    }
}

/// Dark blue → teal → light yellow (a viridis-like ramp), for u in [0, 1].
fn ramp(u: f32) -> RGBColor {
    const STOPS: [(f32, f32, f32); 5] = [
        (0.05, 0.03, 0.20),
        (0.23, 0.32, 0.55),
        (0.13, 0.57, 0.55),
        (0.47, 0.82, 0.32),
        (0.99, 0.95, 0.70),
    ];
    let x = u.clamp(0.0, 1.0) * (STOPS.len() - 1) as f32;
    let i = (x as usize).min(STOPS.len() - 2);
    let f = x - i as f32;
    let mix = |a: f32, b: f32| ((a + (b - a) * f) * 255.0).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Colour of "no interception inside the field".
const NONE_COLOUR: RGBColor = RGBColor(170, 40, 40);
/// Pixels per cell and margin (the boundary strip around the lines), in pixels.
const PX: i32 = 4;
const MARGIN: i32 = 24;
/// Height of the colour scale strip under the field, in pixels.
const LEGEND: i32 = 44;

/// A plotters error as an error that names the file.
fn drawing_error<E: std::fmt::Display>(path: &str, e: E) -> anyhow::Error {
    anyhow::anyhow!("drawing {path}: {e}")
}

/// Draws `grid` with the field lines (Division A markings), the ball's start and path, into a PNG.
///
/// `t_max` fixes the colour scale (s); `None` = the largest time in the grid.
pub fn draw_intercept_png(
    path: &Path,
    grid: &InterceptGrid,
    bounds: &FieldBounds,
    ball: &StraightBall,
    t_max: Option<f32>,
) -> anyhow::Result<()> {
    let w = grid.nx as i32 * PX + 2 * MARGIN;
    let h = grid.ny as i32 * PX + 2 * MARGIN + LEGEND;
    let mut img = BitMapBackend::new(path, (w as u32, h as u32));
    let shown = path.display().to_string();
    let err = |e| drawing_error(&shown, e);
    img.draw_rect((0, 0), (w, h), &RGBColor(20, 90, 40), true)
        .map_err(err)?;
    let t_max = t_max
        .or_else(|| grid.times.iter().flatten().copied().reduce(f32::max))
        .unwrap_or(1.0)
        .max(1e-3);
    for j in 0..grid.ny {
        for i in 0..grid.nx {
            let colour = match grid.times[j * grid.nx + i] {
                Some(t) => ramp(t / t_max),
                None => NONE_COLOUR,
            };
            // Image rows grow downwards; field y grows upwards.
            let x0 = MARGIN + i as i32 * PX;
            let y0 = MARGIN + (grid.ny - 1 - j) as i32 * PX;
            img.draw_rect((x0, y0), (x0 + PX, y0 + PX), &colour, true)
                .map_err(err)?;
        }
    }
    let scale = PX as f32 / grid.cell;
    let to_px = |p: Vec2| {
        (
            MARGIN + ((p.x + bounds.half_length) * scale).round() as i32,
            MARGIN + ((bounds.half_width - p.y) * scale).round() as i32,
        )
    };
    let line = |img: &mut BitMapBackend, a: (f32, f32), b: (f32, f32)| {
        img.draw_line(
            to_px(Vec2::new(a.0, a.1)),
            to_px(Vec2::new(b.0, b.1)),
            &WHITE,
        )
    };
    let (hl, hw) = (bounds.half_length, bounds.half_width);
    // Outer lines, halfway line, defense areas (Division A: 3.6 × 1.8 m), goals (1.8 m wide).
    let mut segs = vec![
        ((-hl, -hw), (hl, -hw)),
        ((hl, -hw), (hl, hw)),
        ((hl, hw), (-hl, hw)),
        ((-hl, hw), (-hl, -hw)),
        ((0.0, -hw), (0.0, hw)),
    ];
    for s in [-1.0f32, 1.0] {
        let (x_line, x_in) = (s * hl, s * (hl - 1.8));
        segs.push(((x_line, -1.8), (x_in, -1.8)));
        segs.push(((x_in, -1.8), (x_in, 1.8)));
        segs.push(((x_in, 1.8), (x_line, 1.8)));
        let x_back = s * (hl + 0.18);
        segs.push(((x_line, -0.9), (x_back, -0.9)));
        segs.push(((x_back, -0.9), (x_back, 0.9)));
        segs.push(((x_back, 0.9), (x_line, 0.9)));
    }
    for (a, b) in segs {
        line(&mut img, a, b).map_err(err)?;
    }
    let centre = to_px(Vec2::zeros());
    img.draw_circle(centre, (0.5 * scale) as u32, &WHITE, false)
        .map_err(err)?;
    // The ball: start (filled), path to where it stops or leaves (orange).
    let orange = RGBColor(255, 150, 0);
    let (start, stop) = (ball.start_pos(), ball.stop_pos());
    img.draw_line(to_px(start), to_px(stop), &orange)
        .map_err(err)?;
    img.draw_circle(to_px(start), 4, &orange, true)
        .map_err(err)?;
    img.draw_circle(to_px(stop), 4, &orange, false)
        .map_err(err)?;
    // Title and colour scale.
    let root = img.into_drawing_area();
    let area_err = |e| drawing_error(&shown, e);
    let title = format!(
        "first interception time of a robot at rest, ball at {:.1} m/s",
        ball.speed(0.0)
    );
    text::label(&root, &title, (MARGIN, 6), 1, &WHITE).map_err(area_err)?;
    let (y0, x0, bar_w) = (h - LEGEND + 8, MARGIN + 40, (w - 2 * MARGIN - 300).max(100));
    for i in 0..bar_w {
        let c = ramp(i as f32 / bar_w as f32);
        root.draw(&Rectangle::new(
            [(x0 + i, y0), (x0 + i + 1, y0 + 14)],
            c.filled(),
        ))
        .map_err(area_err)?;
    }
    text::draw(&root, "0 s", (MARGIN, y0 + 3), 1, &WHITE).map_err(area_err)?;
    text::draw(
        &root,
        &format!("{t_max:.1} s"),
        (x0 + bar_w + 6, y0 + 3),
        1,
        &WHITE,
    )
    .map_err(area_err)?;
    let none_x = x0 + bar_w + 80;
    root.draw(&Rectangle::new(
        [(none_x, y0), (none_x + 14, y0 + 14)],
        NONE_COLOUR.filled(),
    ))
    .map_err(area_err)?;
    text::draw(&root, "no interception", (none_x + 20, y0 + 3), 1, &WHITE).map_err(area_err)?;
    text::draw(
        &root,
        "orange: ball start (disc) and where it stops or leaves (ring)",
        (MARGIN, y0 + 22),
        1,
        &RGBColor(220, 220, 220),
    )
    .map_err(area_err)?;
    root.present().map_err(area_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::BallParams;

    /// The paper's finding at 4 m/s: robots ahead along the path catch it early, robots far
    /// behind the start only late (near where it stops) or never.
    #[test]
    fn fast_pass_grid_has_a_sharp_boundary() {
        let p = BallParams::default();
        let ball = StraightBall::kicked(&p, Vec2::new(-6.0, 0.0), Vec2::new(4.0, 0.0));
        let b = FieldBounds::DIVISION_A;
        let g = intercept_grid(&ball, 1.0 / 60.0, &b, &RobotLimits::default(), 0.5);
        let at = |x: f32, y: f32| {
            let i = ((x + b.half_length) / g.cell) as usize;
            let j = ((y + b.half_width) / g.cell) as usize;
            g.times[j * g.nx + i]
        };
        let near_path = at(-3.0, 0.3).unwrap();
        let far_side = at(-3.0, 4.2).unwrap();
        assert!(near_path < 1.0, "{near_path}");
        assert!(far_side > near_path + 1.0, "{far_side}");
    }
}
