//! Renders a mesh with the landmarks of a `gnathos transfer-landmarks --json` report, from the
//! front, the right side and above, using the template's anatomical axes mapped into the
//! mesh's frame (so arbitrary-frame meshes are seen the anatomical way).
//!
//! `cargo run --example render_transfer -- MESH REPORT.json OUT_PREFIX`

use anyhow::{bail, Context};
use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_report::raster::{render, Marker, MeshLayer, RenderOptions, View};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [mesh, report, prefix] = args.as_slice() else {
        bail!("usage: render_transfer MESH REPORT.json OUT_PREFIX");
    };
    let mesh = gnathos_io::read_mesh(std::path::Path::new(mesh))?.mesh;
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(report)?)?;
    let m = &report["target_from_template"]["matrix"];
    let get = |i: usize, j: usize| m[i][j].as_f64().context("matrix entry");
    let column = |j: usize| -> anyhow::Result<Vector3<f64>> {
        Ok(Vector3::new(get(0, j)?, get(1, j)?, get(2, j)?).normalize())
    };
    // Template RAS: +x right, +y anterior, +z superior.
    let (right, anterior, superior) = (column(0)?, column(1)?, column(2)?);
    let mut markers = Vec::new();
    for l in report["landmarks"].as_array().context("landmarks")? {
        let p = l["position"].as_array().context("position")?;
        let xyz: Vec<f64> = p.iter().filter_map(|v| v.as_f64()).collect();
        let id = l["id"].as_str().unwrap_or("?");
        let mut marker = Marker::new(Point3::new(xyz[0], xyz[1], xyz[2]), id);
        if id.ends_with('L') {
            marker.color = [40, 90, 220];
        } else if !id.ends_with('R') {
            marker.color = [20, 160, 60];
        }
        markers.push(marker);
    }
    for (name, forward, up) in [
        ("frontal", -anterior, superior),
        ("right", -right, superior),
        ("superior", -superior, anterior),
    ] {
        let mut options = RenderOptions::new(View::Custom { forward, up });
        options.width = 900;
        options.height = 700;
        let r = render(
            &[MeshLayer::flat(&mesh, [200, 200, 200])],
            &markers,
            &options,
        )?;
        std::fs::write(format!("{prefix}_{name}.png"), r.to_png()?)?;
    }
    Ok(())
}
