//! Per-landmark precision: radial SD (mm) of each landmark over repeated placements, as bars
//! sorted from the least to the most precise, with an optional threshold line.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{category_label, render_png, render_svg, Categories, PlotError, FONT, PALETTE};

/// One landmark's precision.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LandmarkPrecision {
    /// Landmark id, e.g. "7L".
    pub landmark: String,
    /// Radial standard deviation in mm.
    pub radial_sd_mm: f64,
}

/// The precision bar chart.
#[derive(Debug, Clone, PartialEq)]
pub struct PrecisionPlot {
    /// The landmarks (any order; drawn sorted by SD, largest first; non-finite left out).
    pub landmarks: Vec<LandmarkPrecision>,
    /// A dashed reference line (mm), e.g. an acceptance limit; `None` for none.
    pub threshold_mm: Option<f64>,
    /// Title.
    pub title: String,
    /// Picture size in pixels.
    pub size: (u32, u32),
}

const PLOT: &str = "landmark precision plot";

impl PrecisionPlot {
    /// A 900×400 chart of `landmarks` without threshold.
    pub fn new(landmarks: Vec<LandmarkPrecision>) -> Self {
        PrecisionPlot {
            landmarks,
            threshold_mm: None,
            title: "Landmark precision (radial SD)".into(),
            size: (900, 400),
        }
    }

    /// The landmarks in drawing order: finite SDs, largest first (ties by id).
    pub fn sorted(&self) -> Vec<LandmarkPrecision> {
        let mut v: Vec<LandmarkPrecision> = self
            .landmarks
            .iter()
            .filter(|l| l.radial_sd_mm.is_finite())
            .cloned()
            .collect();
        v.sort_by(|a, b| {
            b.radial_sd_mm
                .total_cmp(&a.radial_sd_mm)
                .then_with(|| a.landmark.cmp(&b.landmark))
        });
        v
    }

    fn validate(&self) -> Result<(), PlotError> {
        if self.sorted().is_empty() {
            return Err(PlotError::Empty {
                plot: PLOT,
                what: format!(
                    "none of the {} landmarks has a finite SD",
                    self.landmarks.len()
                ),
            });
        }
        if let Some(t) = self.threshold_mm {
            if !(t.is_finite() && t >= 0.0) {
                return Err(PlotError::InvalidParameter {
                    plot: PLOT,
                    message: format!("threshold {t} mm must be a non-negative number"),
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
        let items = self.sorted();
        let n = items.len();
        let x_end = n as f64 - 0.5;
        let top = items
            .iter()
            .map(|l| l.radial_sd_mm)
            .fold(self.threshold_mm.unwrap_or(0.0), f64::max);
        let ymax = if top > 0.0 { top * 1.12 } else { 1.0 };
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, 18))
            .margin(10)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(Categories { n }, 0.0..ymax)?;
        let labels: Vec<String> = items.iter().map(|l| l.landmark.clone()).collect();
        let fmt = move |x: &f64| category_label(&labels, *x);
        chart
            .configure_mesh()
            .x_labels(n)
            .x_label_formatter(&fmt)
            .disable_x_mesh()
            .x_desc("landmark")
            .y_desc("radial SD (mm)")
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .max_light_lines(1)
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        let bar = PALETTE[2].mix(0.8).filled();
        chart.draw_series(items.iter().enumerate().map(|(i, l)| {
            Rectangle::new(
                [(i as f64 - 0.38, 0.0), (i as f64 + 0.38, l.radial_sd_mm)],
                bar,
            )
        }))?;
        if let Some(t) = self.threshold_mm {
            let red = RGBColor(200, 30, 30);
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(-0.5, t), (x_end, t)],
                    8,
                    5,
                    red.stroke_width(2),
                ))?
                .label(format!("{t} mm"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x - 8, y), (x + 8, y)], red.stroke_width(2))
                });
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
