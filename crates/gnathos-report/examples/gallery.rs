//! Renders check pictures to a folder (default /tmp/gnathos-report-gallery) to look at by eye:
//! a colour-mapped sphere and torus from several views, a superimposition, colour bars.
//!
//! `cargo run -p gnathos-report --example gallery -- [DIR]`

#[path = "../tests/common/mod.rs"]
mod common;

use std::path::PathBuf;

use gnathos_mesh::nalgebra::Point3;
use gnathos_report::colormap::{auto_range, colors_for, ColorBar, ColorMap};
use gnathos_report::plot;
use gnathos_report::raster::{render, Marker, MeshLayer, RenderOptions, View};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "/tmp/gnathos-report-gallery".into()),
    );
    std::fs::create_dir_all(&dir)?;

    // Sphere coloured by height (unsigned: distance above the lowest point).
    let sphere = common::icosphere([0.0, 0.0, 0.0], 30.0, 4);
    let heights: Vec<f64> = sphere.positions().iter().map(|p| p.z + 30.0).collect();
    let range = auto_range(&heights, ColorMap::Sequential);
    let colors = colors_for(&heights, ColorMap::Sequential, range);
    let markers = vec![
        Marker::new(Point3::new(0.0, 30.0, 0.0), "Pg"),
        Marker::new(Point3::new(30.0, 0.0, 0.0), "R"),
        Marker::new(Point3::new(0.0, -30.0, 0.0), "back"),
    ];
    for view in [View::Frontal, View::Lateral, View::Inferior, View::Superior] {
        let r = render(
            &[MeshLayer::per_vertex(&sphere, &colors)],
            &markers,
            &RenderOptions::new(view),
        )?;
        std::fs::write(dir.join(format!("sphere_{}.png", view.name())), r.to_png()?)?;
    }

    // Torus with a signed field (diverging map).
    let torus = common::torus(30.0, 10.0, 96, 48);
    let signed: Vec<f64> = torus.positions().iter().map(|p| p.x / 4.0).collect();
    let srange = auto_range(&signed, ColorMap::Diverging);
    let scolors = colors_for(&signed, ColorMap::Diverging, srange);
    let view = View::Custom {
        forward: gnathos_mesh::nalgebra::Vector3::new(0.3, 1.0, -0.8),
        up: gnathos_mesh::nalgebra::Vector3::z(),
    };
    let r = render(
        &[MeshLayer::per_vertex(&torus, &scolors)],
        &[],
        &RenderOptions::new(view),
    )?;
    std::fs::write(dir.join("torus_signed.png"), r.to_png()?)?;

    // Superimposition: a blue translucent sphere over a grey torus.
    let small = common::icosphere([25.0, 0.0, 5.0], 14.0, 3);
    let r = render(
        &[
            MeshLayer::flat(&torus, [190, 190, 190]),
            MeshLayer::flat(&small, [40, 90, 220]).with_opacity(0.5),
        ],
        &[],
        &RenderOptions::new(view),
    )?;
    std::fs::write(dir.join("superimposition.png"), r.to_png()?)?;

    let bar = ColorBar::new(ColorMap::Sequential, range, "Distance");
    std::fs::write(dir.join("colorbar_sequential.png"), bar.to_png()?)?;
    std::fs::write(dir.join("colorbar_sequential.svg"), bar.to_svg()?)?;
    let bar = ColorBar::new(ColorMap::Diverging, srange, "Signed distance");
    std::fs::write(dir.join("colorbar_diverging.png"), bar.to_png()?)?;
    // Plots with made-up but plausible numbers (a deterministic wiggle, not a study result).
    let pairs: Vec<String> = (2..=16).map(|j| format!("1-{j}")).collect();
    let wig = |k: usize, s: f64| 1.0 + 0.12 * ((k as f64 * 1.7 + s).sin());
    let gr = |obs: &str, s: f64| plot::GrSeries {
        observer: obs.into(),
        pairs: pairs.clone(),
        left: (0..pairs.len()).map(|k| wig(k, s)).collect(),
        right: (0..pairs.len()).map(|k| wig(k, s + 0.6) + 0.03).collect(),
    };
    let p = plot::GlobalRatioPlot::new(vec![gr("A", 0.0), gr("B", 1.3)]);
    std::fs::write(dir.join("global_ratios.png"), p.to_png()?)?;
    std::fs::write(dir.join("global_ratios.svg"), p.to_svg()?)?;
    let lr = |label: &str, s: f64| plot::LrSeries {
        label: label.into(),
        pairs: pairs.clone(),
        values: (0..pairs.len())
            .map(|k| 1.0 + 0.02 * (k as f64 + s).cos())
            .collect(),
    };
    let p = plot::LrAveragePlot::new(vec![
        lr("A, session 1", 0.0),
        lr("A, session 2", 0.4),
        lr("B, session 1", 1.5),
        lr("B, session 2", 2.2),
    ]);
    std::fs::write(dir.join("lr_averages.png"), p.to_png()?)?;
    std::fs::write(dir.join("lr_averages.svg"), p.to_svg()?)?;
    let d: Vec<f64> = (0..5000)
        .map(|i| {
            let u = (i as f64 * 0.618_034).fract();
            -1.6 * (1.0 - u).ln()
        })
        .collect();
    let p = plot::DistanceHistogram::new(d);
    std::fs::write(dir.join("histogram.png"), p.to_png()?)?;
    std::fs::write(dir.join("histogram.svg"), p.to_svg()?)?;
    let ids = [
        "1", "2", "3", "4L", "4R", "5L", "5R", "6L", "6R", "7L", "7R", "8L", "8R",
    ];
    let p = plot::PrecisionPlot {
        threshold_mm: Some(1.0),
        ..plot::PrecisionPlot::new(
            ids.iter()
                .enumerate()
                .map(|(k, id)| plot::LandmarkPrecision {
                    landmark: id.to_string(),
                    radial_sd_mm: 0.3 + 0.9 * ((k as f64 * 2.3).sin().abs()),
                })
                .collect(),
        )
    };
    std::fs::write(dir.join("precision.png"), p.to_png()?)?;
    std::fs::write(dir.join("precision.svg"), p.to_svg()?)?;
    let real = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/real/csg-mandible-test/Bone_A.stl"
    ));
    if real.exists() {
        let mesh = gnathos_io::read_mesh(real)?.mesh;
        let bb = mesh.bounding_box().ok_or("empty")?;
        let c = (bb.min[0] + bb.max[0]) / 2.0;
        let v: Vec<f64> = mesh.positions().iter().map(|p| (p.x - c).abs()).collect();
        let colors = colors_for(
            &v,
            ColorMap::Sequential,
            auto_range(&v, ColorMap::Sequential),
        );
        for view in [View::Frontal, View::Lateral, View::Inferior] {
            let r = render(
                &[MeshLayer::per_vertex(&mesh, &colors)],
                &[],
                &RenderOptions::new(view),
            )?;
            std::fs::write(dir.join(format!("bone_a_{}.png", view.name())), r.to_png()?)?;
        }
    }
    println!("wrote {}", dir.display());
    Ok(())
}
