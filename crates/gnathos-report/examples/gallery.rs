//! Renders check pictures to a folder (default /tmp/gnathos-report-gallery) to look at by eye:
//! a colour-mapped sphere and torus from several views, a superimposition, colour bars.
//!
//! `cargo run -p gnathos-report --example gallery -- [DIR]`

#[path = "../tests/common/mod.rs"]
mod common;

use std::path::PathBuf;

use gnathos_mesh::nalgebra::Point3;
use gnathos_report::colormap::{auto_range, colors_for, ColorBar, ColorMap};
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
    println!("wrote {}", dir.display());
    Ok(())
}
