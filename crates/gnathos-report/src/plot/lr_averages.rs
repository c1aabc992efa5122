//! Figure 7 style: left/right (LR) averages per landmark pair, one series per observer ×
//! session, with a dashed line at 1.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    category_label, render_png, render_svg, value_range, Categories, PlotError, FONT, PALETTE,
};

/// One observer × session: `values[i]` is the LR average of `pairs[i]`; non-finite values are
/// left out.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LrSeries {
    /// Legend label, e.g. "A, session 1".
    pub label: String,
    /// Landmark pair labels (every series must list the same pairs in the same order).
    pub pairs: Vec<String>,
    /// LR average per pair.
    pub values: Vec<f64>,
}

/// The Figure 7 plot.
#[derive(Debug, Clone, PartialEq)]
pub struct LrAveragePlot {
    /// Series, one per observer × session.
    pub series: Vec<LrSeries>,
    /// Title.
    pub title: String,
    /// Y axis label.
    pub y_label: String,
    /// Picture size in pixels.
    pub size: (u32, u32),
}

const PLOT: &str = "LR average plot";

impl LrAveragePlot {
    /// A 900×420 plot of `series`.
    pub fn new(series: Vec<LrSeries>) -> Self {
        LrAveragePlot {
            series,
            title: "LR averages per observer and session".into(),
            y_label: "LR average".into(),
            size: (900, 420),
        }
    }

    fn validate(&self) -> Result<(), PlotError> {
        let first = self.series.first().ok_or_else(|| PlotError::Empty {
            plot: PLOT,
            what: "no series".into(),
        })?;
        if first.pairs.is_empty() {
            return Err(PlotError::Empty {
                plot: PLOT,
                what: format!("series '{}' has no pairs", first.label),
            });
        }
        for s in &self.series {
            if s.pairs != first.pairs {
                return Err(PlotError::PairsMismatch {
                    plot: PLOT,
                    series: s.label.clone(),
                    expected: first.pairs.clone(),
                    found: s.pairs.clone(),
                });
            }
            if s.values.len() != s.pairs.len() {
                return Err(PlotError::LengthMismatch {
                    plot: PLOT,
                    series: s.label.clone(),
                    field: "values",
                    expected: s.pairs.len(),
                    found: s.values.len(),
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
        let pairs = &self.series[0].pairs;
        let n = pairs.len();
        let x_end = n as f64 - 0.5;
        let all = self.series.iter().flat_map(|s| s.values.iter().copied());
        let (y0, y1) = value_range(all, &[1.0], 0.1).unwrap_or((0.8, 1.2));
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, 18))
            .margin(10)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(Categories { n }, y0..y1)?;
        let labels = pairs.clone();
        let fmt = move |x: &f64| category_label(&labels, *x);
        chart
            .configure_mesh()
            .x_labels(n)
            .x_label_formatter(&fmt)
            .y_labels(8)
            .y_label_formatter(&|y| format!("{y:.3}"))
            .x_desc("landmark pair")
            .y_desc(&self.y_label)
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .max_light_lines(1)
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        chart.draw_series(DashedLineSeries::new(
            vec![(-0.5, 1.0), (x_end, 1.0)],
            8,
            5,
            BLACK.stroke_width(1),
        ))?;
        let k = self.series.len().max(1) as f64;
        for (si, s) in self.series.iter().enumerate() {
            let color = PALETTE[si % PALETTE.len()];
            // Spread the series a little along x so overlapping values stay visible.
            let dx = if k > 1.0 {
                (si as f64 / (k - 1.0) - 0.5) * 0.3
            } else {
                0.0
            };
            let pts: Vec<(f64, f64)> = s
                .values
                .iter()
                .enumerate()
                .filter(|(_, v)| v.is_finite())
                .map(|(i, &v)| (i as f64 + dx, v))
                .collect();
            chart.draw_series(LineSeries::new(pts.clone(), color.mix(0.5).stroke_width(1)))?;
            let shape = si % 4;
            let style = color.filled();
            let label = s.label.clone();
            match shape {
                0 => {
                    chart
                        .draw_series(pts.iter().map(|&p| Circle::new(p, 4, style)))?
                        .label(label)
                        .legend(move |p| Circle::new(p, 4, style));
                }
                1 => {
                    chart
                        .draw_series(pts.iter().map(|&p| TriangleMarker::new(p, 5, style)))?
                        .label(label)
                        .legend(move |p| TriangleMarker::new(p, 5, style));
                }
                2 => {
                    chart
                        .draw_series(pts.iter().map(|&p| {
                            EmptyElement::at(p) + Rectangle::new([(-4, -4), (4, 4)], style)
                        }))?
                        .label(label)
                        .legend(move |(x, y)| {
                            Rectangle::new([(x - 4, y - 4), (x + 4, y + 4)], style)
                        });
                }
                _ => {
                    let cross = style.stroke_width(2);
                    chart
                        .draw_series(pts.iter().map(|&p| Cross::new(p, 4, cross)))?
                        .label(label)
                        .legend(move |p| Cross::new(p, 4, cross));
                }
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FONT, 12))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .draw()?;
        Ok(())
    }
}
