//! Times the rasterizer: a 47 040-triangle torus (and the OpenMandible surface when
//! `../shared/data/real` exists) at 800×600 with 2× supersampling, colour-mapped, headlight.
//! Run in release: `cargo run --release -p gnathos-report --example bench_render`.

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use gnathos_report::colormap::{auto_range, colors_for, ColorMap};
use gnathos_report::raster::{render, MeshLayer, RenderOptions, View};

fn time(name: &str, mesh: &gnathos_mesh::TriMesh) -> Result<(), Box<dyn std::error::Error>> {
    let c = mesh.bounding_box().ok_or("empty mesh")?;
    let cx = (c.min[0] + c.max[0]) / 2.0;
    let v: Vec<f64> = mesh.positions().iter().map(|p| (p.x - cx).abs()).collect();
    let colors = colors_for(
        &v,
        ColorMap::Sequential,
        auto_range(&v, ColorMap::Sequential),
    );
    let opts = RenderOptions::new(View::Frontal);
    let mut times = Vec::new();
    for _ in 0..7 {
        let t = Instant::now();
        let r = render(&[MeshLayer::per_vertex(mesh, &colors)], &[], &opts)?;
        times.push(t.elapsed().as_secs_f64());
        std::hint::black_box(r);
    }
    times.sort_by(f64::total_cmp);
    let t = Instant::now();
    let r = render(&[MeshLayer::per_vertex(mesh, &colors)], &[], &opts)?;
    let png = r.to_png()?;
    let with_png = t.elapsed().as_secs_f64();
    println!(
        "{name}: {} triangles, 800x600 ss2: median {:.1} ms (min {:.1}, max {:.1}); with PNG encode {:.1} ms ({} bytes)",
        mesh.face_count(),
        times[3] * 1e3,
        times[0] * 1e3,
        times[6] * 1e3,
        with_png * 1e3,
        png.len()
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let torus = common::torus(40.0, 15.0, 168, 140);
    time("torus", &torus)?;
    let real = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/real/OpenMandible/CorticalBone.1.boundary.ply"
    ));
    if real.exists() {
        let m = gnathos_io::read_mesh(real)?;
        time("OpenMandible", &m.mesh)?;
    } else {
        eprintln!("SKIP: {} not found", real.display());
    }
    Ok(())
}
