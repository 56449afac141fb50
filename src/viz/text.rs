//! Text on bitmap figures without a font library: the public-domain 8×8 glyphs of `font8x8`,
//! scaled by whole pixels. Enough for titles, legends and scale labels.

use font8x8::UnicodeFonts;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Glyph cell size in pixels at scale 1.
pub const GLYPH: i32 = 8;

/// Width in pixels of `text` drawn at `scale`.
pub fn width(text: &str, scale: i32) -> i32 {
    text.chars().count() as i32 * GLYPH * scale
}

/// Draws `text` with its top-left corner at `(x, y)`, each font pixel a `scale`×`scale` square.
/// Characters the font lacks are drawn as `?`.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    (x, y): (i32, i32),
    scale: i32,
    color: &RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let scale = scale.max(1);
    for (i, c) in text.chars().enumerate() {
        let glyph = font8x8::BASIC_FONTS
            .get(c)
            .or_else(|| font8x8::LATIN_FONTS.get(c))
            .or_else(|| font8x8::BASIC_FONTS.get('?'))
            .unwrap_or([0; 8]);
        let x0 = x + i as i32 * GLYPH * scale;
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits & (1 << col) != 0 {
                    let px = x0 + col * scale;
                    let py = y + row as i32 * scale;
                    area.draw(&Rectangle::new(
                        [(px, py), (px + scale, py + scale)],
                        color.filled(),
                    ))?;
                }
            }
        }
    }
    Ok(())
}

/// Draws `text` on a dark box so it stays readable over any background.
pub fn label<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    (x, y): (i32, i32),
    scale: i32,
    color: &RGBColor,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let pad = scale.max(1) * 2;
    area.draw(&Rectangle::new(
        [
            (x - pad, y - pad),
            (x + width(text, scale) + pad, y + GLYPH * scale + pad),
        ],
        RGBColor(0, 0, 0).mix(0.6).filled(),
    ))?;
    draw(area, text, (x, y), scale, color)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_sets_pixels_in_its_box_only() {
        let (w, h) = (64u32, 16u32);
        let mut buf = vec![0u8; (w * h * 3) as usize];
        {
            let area = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            draw(&area, "Hi", (0, 0), 1, &WHITE).unwrap();
        }
        let lit = |x: u32, y: u32| buf[((y * w + x) * 3) as usize] == 255;
        let inside = (0..8).flat_map(|y| (0..16).map(move |x| (x, y)));
        assert!(
            inside.clone().any(|(x, y)| lit(x, y)),
            "no glyph pixel drawn"
        );
        let outside = (0..h).flat_map(|y| (16..w).map(move |x| (x, y)));
        assert!(
            !outside.clone().any(|(x, y)| lit(x, y)),
            "pixels outside the text box"
        );
        assert_eq!(width("Hi", 2), 32);
    }
}
