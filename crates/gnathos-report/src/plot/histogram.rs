//! Histogram of distances (mm) with the tolerance line (default 3 mm, the application's
//! requirement) and the share of values within it.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{render_png, render_svg, PlotError, FONT, PALETTE};

/// One histogram bin `[start, end)` (the last bin also holds values equal to its end).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HistogramBin {
    /// Lower edge (mm).
    pub start: f64,
    /// Upper edge (mm).
    pub end: f64,
    /// Number of values in the bin.
    pub count: usize,
}

/// Bins of width `bin_width` aligned to multiples of it, covering the finite values; empty
/// when there is none or `bin_width` is not a positive number. At most 10 000 bins (wider
/// bins are used beyond).
pub fn histogram_bins(values: &[f64], bin_width: f64) -> Vec<HistogramBin> {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if finite.is_empty() || !(bin_width.is_finite() && bin_width > 0.0) {
        return Vec::new();
    }
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut w = bin_width;
    while (hi - lo) / w > 10_000.0 {
        w *= 10.0;
    }
    let first = (lo / w).floor();
    let mut count = ((hi / w).floor() - first) as usize + 1;
    // A value exactly on the top edge of the last bin goes into that bin, not a new one.
    if count > 1 && (first + (count - 1) as f64) * w >= hi && hi > lo {
        count -= 1;
    }
    let mut bins: Vec<HistogramBin> = (0..count)
        .map(|k| HistogramBin {
            start: (first + k as f64) * w,
            end: (first + k as f64 + 1.0) * w,
            count: 0,
        })
        .collect();
    for v in finite {
        let k = (((v / w).floor() - first) as usize).min(count - 1);
        bins[k].count += 1;
    }
    bins
}

/// A histogram of distances.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceHistogram {
    /// The distances (mm); non-finite values are left out.
    pub values: Vec<f64>,
    /// Bin width (mm); `None` picks about 30 bins at a "nice" width.
    pub bin_width_mm: Option<f64>,
    /// Tolerance (mm) drawn as a dashed line (at ±tolerance when values are signed); `None`
    /// for no line.
    pub tolerance_mm: Option<f64>,
    /// Title.
    pub title: String,
    /// X axis label.
    pub x_label: String,
    /// Picture size in pixels.
    pub size: (u32, u32),
}

const PLOT: &str = "distance histogram";

impl DistanceHistogram {
    /// A 800×400 histogram of `values` with the 3 mm tolerance line.
    pub fn new(values: Vec<f64>) -> Self {
        DistanceHistogram {
            values,
            bin_width_mm: None,
            tolerance_mm: Some(3.0),
            title: "Distances".into(),
            x_label: "distance (mm)".into(),
            size: (800, 400),
        }
    }

    /// The bins this plot draws.
    pub fn bins(&self) -> Vec<HistogramBin> {
        let w = self.bin_width_mm.unwrap_or_else(|| {
            let finite = self.values.iter().copied().filter(|v| v.is_finite());
            let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
            let span = if hi > lo { hi - lo } else { 1.0 };
            let raw = span / 30.0;
            let mag = 10f64.powf(raw.log10().floor());
            [1.0, 2.0, 2.5, 5.0, 10.0]
                .iter()
                .map(|m| m * mag)
                .find(|s| *s >= raw)
                .unwrap_or(10.0 * mag)
        });
        histogram_bins(&self.values, w)
    }

    /// Share (0..=1) of the finite values with |v| ≤ tolerance, or `None` without tolerance
    /// or values.
    pub fn within_tolerance(&self) -> Option<f64> {
        let tol = self.tolerance_mm?;
        let finite: Vec<f64> = self
            .values
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .collect();
        if finite.is_empty() {
            return None;
        }
        Some(finite.iter().filter(|v| v.abs() <= tol).count() as f64 / finite.len() as f64)
    }

    fn validate(&self) -> Result<(), PlotError> {
        if !self.values.iter().any(|v| v.is_finite()) {
            return Err(PlotError::Empty {
                plot: PLOT,
                what: format!("none of the {} values is finite", self.values.len()),
            });
        }
        if let Some(w) = self.bin_width_mm {
            if !(w.is_finite() && w > 0.0) {
                return Err(PlotError::InvalidParameter {
                    plot: PLOT,
                    message: format!("bin width {w} mm must be a positive number"),
                });
            }
        }
        if let Some(t) = self.tolerance_mm {
            if !(t.is_finite() && t >= 0.0) {
                return Err(PlotError::InvalidParameter {
                    plot: PLOT,
                    message: format!("tolerance {t} mm must be a non-negative number"),
                });
            }
        }
        Ok(())
    }

    /// The plot as an SVG document.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        self.validate()?;
        render_svg(self.size, |root| self.draw(root))
    }

    /// The plot as PNG bytes.
    pub fn to_png(&self) -> Result<Vec<u8>, PlotError> {
        self.validate()?;
        render_png(self.size, |root| self.draw(root))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let bins = self.bins();
        let (Some(first), Some(last)) = (bins.first(), bins.last()) else {
            return Err(PlotError::Empty {
                plot: PLOT,
                what: "no bins".into(),
            });
        };
        let mut x0 = first.start;
        let mut x1 = last.end;
        if let Some(t) = self.tolerance_mm {
            x1 = x1.max(t * 1.05);
            if x0 < 0.0 {
                x0 = x0.min(-t * 1.05);
            }
        }
        let ymax = bins.iter().map(|b| b.count).max().unwrap_or(1).max(1) as f64 * 1.1;
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, 18))
            .margin(10)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, 0.0..ymax)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc("count")
            .y_label_formatter(&|y| format!("{y:.0}"))
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .max_light_lines(1)
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        let bar = PALETTE[0].mix(0.75).filled();
        chart.draw_series(
            bins.iter()
                .filter(|b| b.count > 0)
                .map(|b| Rectangle::new([(b.start, 0.0), (b.end, b.count as f64)], bar)),
        )?;
        if let Some(t) = self.tolerance_mm {
            let red = RGBColor(200, 30, 30);
            let label = match self.within_tolerance() {
                Some(f) => format!("tolerance {t} mm ({:.1} % within)", f * 100.0),
                None => format!("tolerance {t} mm"),
            };
            let mut lines = vec![t];
            if x0 < 0.0 {
                lines.push(-t);
            }
            for (i, x) in lines.into_iter().enumerate() {
                let s = chart.draw_series(DashedLineSeries::new(
                    vec![(x, 0.0), (x, ymax)],
                    8,
                    5,
                    red.stroke_width(2),
                ))?;
                if i == 0 {
                    s.label(label.clone()).legend(move |(x, y)| {
                        PathElement::new(vec![(x - 8, y), (x + 8, y)], red.stroke_width(2))
                    });
                }
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font((FONT, 12))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .draw()?;
        }
        Ok(())
    }
}
