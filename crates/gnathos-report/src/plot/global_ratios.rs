//! Figure 6 style: global ratios (GR) per landmark pair, squares = left side, triangles =
//! right side, one panel per observer, a dashed line at GR = 1 and a shaded band at ±20 %.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{
    category_label, render_png, render_svg, value_range, Categories, PlotError, FONT, PALETTE,
};

/// One observer's global ratios: `left[i]` and `right[i]` belong to `pairs[i]` (e.g. "1-9").
/// A non-finite value is left out.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GrSeries {
    /// Observer name, the panel title.
    pub observer: String,
    /// Landmark pair labels along the x axis.
    pub pairs: Vec<String>,
    /// GR of the left-side pairs.
    pub left: Vec<f64>,
    /// GR of the right-side pairs.
    pub right: Vec<f64>,
}

/// The Figure 6 plot: one panel per observer, stacked.
#[derive(Debug, Clone, PartialEq)]
pub struct GlobalRatioPlot {
    /// One series per observer.
    pub series: Vec<GrSeries>,
    /// Title above the panels.
    pub title: String,
    /// Half-width of the shaded band around GR = 1 (0.2 = ±20 %).
    pub band: f64,
    /// Width in pixels; the height is `panel_height × panels + 40`.
    pub width: u32,
    /// Height of one panel in pixels.
    pub panel_height: u32,
}

const PLOT: &str = "global ratio plot";

impl GlobalRatioPlot {
    /// A plot of `series` with the ±20 % band, 900 px wide, 300 px per panel.
    pub fn new(series: Vec<GrSeries>) -> Self {
        GlobalRatioPlot {
            series,
            title: "Global ratios (squares: left, triangles: right)".into(),
            band: 0.2,
            width: 900,
            panel_height: 300,
        }
    }

    /// Picture size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (
            self.width,
            self.panel_height
                .saturating_mul(self.series.len() as u32)
                .saturating_add(40),
        )
    }

    fn validate(&self) -> Result<(), PlotError> {
        if self.series.is_empty() {
            return Err(PlotError::Empty {
                plot: PLOT,
                what: "no observer series".into(),
            });
        }
        if !(self.band.is_finite() && self.band >= 0.0) {
            return Err(PlotError::InvalidParameter {
                plot: PLOT,
                message: format!(
                    "band {} must be a non-negative fraction, e.g. 0.2",
                    self.band
                ),
            });
        }
        for s in &self.series {
            for (field, v) in [("left", &s.left), ("right", &s.right)] {
                if v.len() != s.pairs.len() {
                    return Err(PlotError::LengthMismatch {
                        plot: PLOT,
                        series: s.observer.clone(),
                        field,
                        expected: s.pairs.len(),
                        found: v.len(),
                    });
                }
            }
            if s.pairs.is_empty() {
                return Err(PlotError::Empty {
                    plot: PLOT,
                    what: format!("observer '{}' has no pairs", s.observer),
                });
            }
        }
        Ok(())
    }

    /// The plot as an SVG document.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        self.validate()?;
        render_svg(self.size(), |root| self.draw(root))
    }

    /// The plot as PNG bytes.
    pub fn to_png(&self) -> Result<Vec<u8>, PlotError> {
        self.validate()?;
        render_png(self.size(), |root| self.draw(root))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        let root = root.titled(&self.title, (FONT, 20))?;
        let panels = root.split_evenly((self.series.len(), 1));
        // One y range for all panels so observers compare at a glance.
        let all = self
            .series
            .iter()
            .flat_map(|s| s.left.iter().chain(s.right.iter()).copied());
        let (y0, y1) = value_range(all, &[1.0 - self.band, 1.0 + self.band], 0.08)
            .unwrap_or((1.0 - self.band - 0.1, 1.0 + self.band + 0.1));
        for (s, area) in self.series.iter().zip(panels.iter()) {
            draw_panel(area, s, (y0, y1), self.band)?;
        }
        Ok(())
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &GrSeries,
    (y0, y1): (f64, f64),
    band: f64,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let n = s.pairs.len();
    let x_end = n as f64 - 0.5;
    let mut chart = ChartBuilder::on(area)
        .caption(format!("Observer {}", s.observer), (FONT, 16))
        .margin(8)
        .x_label_area_size(44)
        .y_label_area_size(56)
        .build_cartesian_2d(Categories { n }, y0..y1)?;
    let labels = s.pairs.clone();
    let fmt = move |x: &f64| category_label(&labels, *x);
    chart
        .configure_mesh()
        .x_labels(n)
        .x_label_formatter(&fmt)
        .y_labels(8)
        .y_label_formatter(&|y| format!("{y:.2}"))
        .x_desc("landmark pair")
        .y_desc("GR")
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 13))
        .max_light_lines(1)
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()?;
    chart.draw_series(std::iter::once(Rectangle::new(
        [(-0.5, 1.0 - band), (x_end, 1.0 + band)],
        RGBColor(120, 170, 120).mix(0.18).filled(),
    )))?;
    chart.draw_series(DashedLineSeries::new(
        vec![(-0.5, 1.0), (x_end, 1.0)],
        8,
        5,
        BLACK.stroke_width(1),
    ))?;
    let left_style = PALETTE[0].filled();
    let right_style = PALETTE[1].filled();
    let pts = |v: &[f64]| -> Vec<(f64, f64)> {
        v.iter()
            .enumerate()
            .filter(|(_, y)| y.is_finite())
            .map(|(i, &y)| (i as f64, y))
            .collect()
    };
    // Left slightly left of the tick, right slightly right, so coincident values stay visible.
    let left = pts(&s.left);
    chart
        .draw_series(left.iter().map(|&(x, y)| {
            EmptyElement::at((x - 0.12, y)) + Rectangle::new([(-4, -4), (4, 4)], left_style)
        }))?
        .label("left")
        .legend(move |(x, y)| Rectangle::new([(x - 4, y - 4), (x + 4, y + 4)], left_style));
    let right = pts(&s.right);
    chart
        .draw_series(
            right
                .iter()
                .map(|&(x, y)| TriangleMarker::new((x + 0.12, y), 6, right_style)),
        )?
        .label("right")
        .legend(move |(x, y)| TriangleMarker::new((x, y), 6, right_style));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .label_font((FONT, 12))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .draw()?;
    Ok(())
}
