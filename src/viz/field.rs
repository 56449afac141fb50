//! The field and the score scale on bitmap figures, from the same markings and colours the web
//! viewer's page draws (`view::style`).

use crate::geometry::{Field, Vec2};
use crate::view::frame::FieldView;
use crate::view::style::{FieldMarks, score_rgb};
use crate::viz::text;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Metres of the vision frame to pixels of a figure (y up on the field, down in the image).
#[derive(Clone, Copy, Debug)]
pub struct FieldPixels {
    pub px_per_m: f64,
    /// Pixel of the field's centre.
    pub centre: (i32, i32),
}

impl FieldPixels {
    pub fn px(&self, p: Vec2) -> (i32, i32) {
        (
            self.centre.0 + (p.x as f64 * self.px_per_m).round() as i32,
            self.centre.1 - (p.y as f64 * self.px_per_m).round() as i32,
        )
    }
}

pub fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// The white lines, the centre circle and the goals (dark) of `field`.
pub fn draw_marks<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    field: &Field,
    to: &FieldPixels,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let marks = FieldMarks::of(&FieldView::from(field));
    let path = |points: &[[f32; 2]]| -> Vec<(i32, i32)> {
        points
            .iter()
            .map(|p| to.px(Vec2::new(p[0], p[1])))
            .collect()
    };
    for l in &marks.lines {
        area.draw(&PathElement::new(path(l), WHITE.stroke_width(2)))?;
    }
    for g in &marks.goals {
        area.draw(&PathElement::new(
            path(g),
            RGBColor(16, 16, 16).stroke_width(3),
        ))?;
    }
    let r = (marks.center_radius as f64 * to.px_per_m).round() as i32;
    area.draw(&Circle::new(to.px(Vec2::zeros()), r, WHITE.stroke_width(2)))?;
    Ok(())
}

/// A horizontal colour bar of the score scale at `(x, y)`, `w` × 14 pixels, with its meaning
/// written under it ("worst", `what`, "best").
pub fn draw_score_scale<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    w: i32,
    what: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for i in 0..w {
        let c = rgb(score_rgb(i as f32 / (w - 1).max(1) as f32));
        area.draw(&Rectangle::new(
            [(x + i, y), (x + i + 1, y + 14)],
            c.filled(),
        ))?;
    }
    let grey = RGBColor(220, 220, 220);
    text::draw(area, "worst", (x, y + 20), 1, &grey)?;
    text::draw(
        area,
        what,
        (x + (w - text::width(what, 1)) / 2, y + 20),
        1,
        &grey,
    )?;
    text::draw(
        area,
        "best",
        (x + w - text::width("best", 1), y + 20),
        1,
        &grey,
    )?;
    Ok(())
}
