//! The vendored font (DejaVu Sans, licence in `assets/fonts/DejaVuSans-LICENSE.txt`) and text
//! rasterisation with `ab_glyph`. No system fonts are read.

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use thiserror::Error;

use crate::image::Canvas;

/// The bytes of DejaVu Sans (Bitstream Vera licence, see `assets/fonts/`).
pub const DEJAVU_SANS: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// The family name under which the font is registered with plotters.
pub const PLOT_FONT_FAMILY: &str = "sans-serif";

/// The vendored font could not be parsed (a broken build, not a user error).
#[derive(Debug, Clone, Error)]
#[error(
    "the vendored font assets/fonts/DejaVuSans.ttf ({bytes} bytes) could not be parsed as TrueType"
)]
pub struct FontError {
    /// Size of the embedded font data.
    pub bytes: usize,
}

/// The parsed vendored font.
pub(crate) fn font() -> Result<FontRef<'static>, FontError> {
    FontRef::try_from_slice(DEJAVU_SANS).map_err(|_| FontError {
        bytes: DEJAVU_SANS.len(),
    })
}

/// Registers the vendored font with plotters under [`PLOT_FONT_FAMILY`] (once per process;
/// later calls are free).
pub fn register_plot_font() -> Result<(), FontError> {
    use std::sync::OnceLock;
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(
            PLOT_FONT_FAMILY,
            plotters::style::FontStyle::Normal,
            DEJAVU_SANS,
        )
        .is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(FontError {
            bytes: DEJAVU_SANS.len(),
        })
    }
}

/// Horizontal metrics of a laid-out line of text, in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TextMetrics {
    /// Advance width of the whole line.
    pub width: f32,
    /// Distance from the baseline up to the font's ascender.
    pub ascent: f32,
    /// Distance from the baseline down to the font's descender (positive).
    pub descent: f32,
}

/// The ab_glyph scale whose em square is `size_px` pixels (CSS `font-size` semantics;
/// ab_glyph's `PxScale` is the ascent-to-descent height instead).
fn em_scale(f: &FontRef<'_>, size_px: f32) -> PxScale {
    let ratio = match f.units_per_em() {
        Some(upm) if upm > 0.0 => f.height_unscaled() / upm,
        _ => 1.0,
    };
    PxScale::from(size_px * ratio)
}

/// Measures one line of text at `size_px` (the font's em size in pixels, like CSS).
pub(crate) fn measure(size_px: f32, text: &str) -> Result<TextMetrics, FontError> {
    let f = font()?;
    let s = f.as_scaled(em_scale(&f, size_px));
    let mut width = 0.0;
    let mut prev = None;
    for c in text.chars() {
        let id = s.glyph_id(c);
        if let Some(p) = prev {
            width += s.kern(p, id);
        }
        width += s.h_advance(id);
        prev = Some(id);
    }
    Ok(TextMetrics {
        width,
        ascent: s.ascent(),
        descent: -s.descent(),
    })
}

/// Calls `plot(x, y, coverage)` for every pixel a line of text covers, with the baseline's
/// left end at (`x`, `baseline_y`).
pub(crate) fn rasterize(
    size_px: f32,
    text: &str,
    x: f32,
    baseline_y: f32,
    mut plot: impl FnMut(i64, i64, f32),
) -> Result<(), FontError> {
    let f = font()?;
    let scale = em_scale(&f, size_px);
    let s = f.as_scaled(scale);
    let mut caret = x;
    let mut prev = None;
    for c in text.chars() {
        let id = s.glyph_id(c);
        if let Some(p) = prev {
            caret += s.kern(p, id);
        }
        let glyph = id.with_scale_and_position(scale, point(caret, baseline_y));
        if let Some(outlined) = f.outline_glyph(glyph) {
            let b = outlined.px_bounds();
            outlined.draw(|gx, gy, cov| {
                plot(b.min.x as i64 + gx as i64, b.min.y as i64 + gy as i64, cov);
            });
        }
        caret += s.h_advance(id);
        prev = Some(id);
    }
    Ok(())
}

/// Where a text's anchor point sits relative to the text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Anchor {
    /// Anchor at the left end, vertically centred.
    LeftMiddle,
}

/// Draws a line of text onto a canvas, optionally with a halo (outline) for legibility.
pub(crate) fn draw_text(
    canvas: &mut Canvas,
    size_px: f32,
    text: &str,
    anchor_xy: (f32, f32),
    anchor: Anchor,
    color: [f32; 3],
    halo: Option<[f32; 3]>,
) -> Result<(), FontError> {
    let m = measure(size_px, text)?;
    let (ax, ay) = anchor_xy;
    let (x, baseline) = match anchor {
        Anchor::LeftMiddle => (ax, ay + (m.ascent - m.descent) * 0.5 - size_px * 0.08),
    };
    if let Some(h) = halo {
        let r = (size_px / 10.0).max(1.0).round() as i64;
        let mut hits = Vec::new();
        rasterize(size_px, text, x, baseline, |px, py, cov| {
            hits.push((px, py, cov))
        })?;
        if let (Some(x0), Some(y0)) = (
            hits.iter().map(|h| h.0).min(),
            hits.iter().map(|h| h.1).min(),
        ) {
            let x1 = hits.iter().map(|h| h.0).max().unwrap_or(x0);
            let y1 = hits.iter().map(|h| h.1).max().unwrap_or(y0);
            let (ox, oy) = (x0 - r, y0 - r);
            let mw = (x1 - x0 + 2 * r + 1) as usize;
            let mh = (y1 - y0 + 2 * r + 1) as usize;
            let mut mask = vec![0.0f32; mw * mh];
            for &(px, py, cov) in &hits {
                for dy in -r..=r {
                    for dx in -r..=r {
                        let i = (py + dy - oy) as usize * mw + (px + dx - ox) as usize;
                        mask[i] = mask[i].max(cov);
                    }
                }
            }
            for (i, &cov) in mask.iter().enumerate() {
                if cov > 0.0 {
                    canvas.blend(ox + (i % mw) as i64, oy + (i / mw) as i64, h, cov);
                }
            }
        }
    }
    rasterize(size_px, text, x, baseline, |px, py, cov| {
        canvas.blend(px, py, color, cov)
    })
}
