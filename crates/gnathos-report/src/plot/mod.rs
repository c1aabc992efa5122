//! The paper's figures as plots: SVG (plotters' SVG backend) and PNG (plotters' bitmap backend,
//! text drawn with the vendored font, encoded with `png`). One file per figure:
//!
//! - [`global_ratios`]: Figure 6 style, global ratios per landmark pair, squares = left side,
//!   triangles = right side, one panel per observer, dashed line at GR = 1, band at ±20 %.
//! - [`lr_averages`]: Figure 7 style, left/right averages per pair, one series per observer ×
//!   session.
//! - [`histogram`]: distances in mm with the tolerance line (default 3 mm).
//! - [`precision`]: per-landmark precision (radial SD in mm), sorted.
//!
//! Non-finite values (a missing landmark, a failed measure) are left out of a plot, never
//! drawn at an arbitrary place.

pub mod global_ratios;
pub mod histogram;
pub mod lr_averages;
pub mod precision;

use plotters::coord::Shift;
use plotters::prelude::*;
use thiserror::Error;

use crate::font::{register_plot_font, FontError, PLOT_FONT_FAMILY};
use crate::image::{encode_png, PngError};

pub use global_ratios::{GlobalRatioPlot, GrSeries};
pub use histogram::{histogram_bins, DistanceHistogram, HistogramBin};
pub use lr_averages::{LrAveragePlot, LrSeries};
pub use precision::{LandmarkPrecision, PrecisionPlot};

/// Making a plot failed.
#[derive(Debug, Error)]
pub enum PlotError {
    /// Nothing to plot.
    #[error("{plot}: no data to plot ({what})")]
    Empty {
        /// Which plot.
        plot: &'static str,
        /// What was empty.
        what: String,
    },
    /// Two lists that must have the same length do not.
    #[error("{plot}: series '{series}' has {found} {field} values but {expected} pair labels; give one value per pair")]
    LengthMismatch {
        /// Which plot.
        plot: &'static str,
        /// Series name.
        series: String,
        /// Which list.
        field: &'static str,
        /// Expected length.
        expected: usize,
        /// Length found.
        found: usize,
    },
    /// Series that must share their pair labels do not.
    #[error("{plot}: series '{series}' has pair labels {found:?}, but the first series has {expected:?}; every series must list the same pairs in the same order")]
    PairsMismatch {
        /// Which plot.
        plot: &'static str,
        /// Series name.
        series: String,
        /// The first series' labels.
        expected: Vec<String>,
        /// This series' labels.
        found: Vec<String>,
    },
    /// A parameter is out of range.
    #[error("{plot}: {message}")]
    InvalidParameter {
        /// Which plot.
        plot: &'static str,
        /// What is wrong and what to give instead.
        message: String,
    },
    /// The picture size is unusable.
    #[error("plot size {width}x{height} px is not allowed; give 200..=8192 on each side")]
    InvalidSize {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
    },
    /// plotters reported a drawing error.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// The vendored font failed to load.
    #[error(transparent)]
    Font(#[from] FontError),
    /// PNG encoding failed.
    #[error(transparent)]
    Png(#[from] PngError),
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Draw(e.to_string())
    }
}

/// The font family name plots use (the vendored DejaVu Sans).
pub(crate) const FONT: &str = PLOT_FONT_FAMILY;

/// Series colours (colour-blind friendly, Okabe–Ito).
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
    RGBColor(240, 228, 66),
];

fn check_size(size: (u32, u32)) -> Result<(), PlotError> {
    let ok = |v: u32| (200..=8192).contains(&v);
    if ok(size.0) && ok(size.1) {
        Ok(())
    } else {
        Err(PlotError::InvalidSize {
            width: size.0,
            height: size.1,
        })
    }
}

/// Runs a drawing function on an SVG backend and returns the document.
pub(crate) fn render_svg(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), PlotError>,
) -> Result<String, PlotError> {
    check_size(size)?;
    register_plot_font()?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    Ok(out)
}

/// Runs a drawing function on a bitmap backend and returns PNG bytes.
pub(crate) fn render_png(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), PlotError>,
) -> Result<Vec<u8>, PlotError> {
    check_size(size)?;
    register_plot_font()?;
    let mut rgb = vec![255u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    Ok(encode_png(size.0, size.1, &rgb, png::ColorType::Rgb)?)
}

/// `(lo, hi)` of the finite values, widened to include `include` and padded by `pad` of
/// the span on each side. `None` when no value is finite.
pub(crate) fn value_range(
    values: impl IntoIterator<Item = f64>,
    include: &[f64],
    pad: f64,
) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return None;
    }
    for &v in include {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
    Some((lo - pad * span, hi + pad * span))
}

/// A categorical x axis: `n` categories at 0, 1, …, n−1 on the continuous range
/// `−0.5 .. n − 0.5`, with a key point (tick, label) at every category (markers may sit
/// between categories, e.g. to separate left from right).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Categories {
    pub n: usize,
}

impl plotters::coord::ranged1d::Ranged for Categories {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let (lo, hi) = (-0.5, self.n as f64 - 0.5);
        let t = (value - lo) / (hi - lo);
        limit.0 + (t * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        // Every category for labels; thinned only if plotters asks for fewer (light lines).
        let max = hint.max_num_points().max(1);
        let step = self.n.div_ceil(max).max(1);
        (0..self.n).step_by(step).map(|i| i as f64).collect()
    }

    fn range(&self) -> std::ops::Range<f64> {
        -0.5..self.n as f64 - 0.5
    }
}

/// Label of category `x` (empty between categories).
pub(crate) fn category_label(labels: &[String], x: f64) -> String {
    let i = x.round();
    if i >= 0.0 && (i as usize) < labels.len() && (x - i).abs() < 1e-6 {
        labels[i as usize].clone()
    } else {
        String::new()
    }
}
