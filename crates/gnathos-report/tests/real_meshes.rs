//! Renders the real mandibles in `../shared/data/real` (skipped when absent): each picture
//! shows the mesh (a sensible share of non-background pixels) and both ends of the colour map.

use std::path::Path;
use std::time::Instant;

use gnathos_report::colormap::{auto_range, colors_for, ColorMap};
use gnathos_report::raster::{render, MeshLayer, RenderOptions, View};

const REAL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/real");

#[test]
fn real_mandibles_render_with_their_colour_map() {
    let root = Path::new(REAL);
    if !root.exists() {
        eprintln!("SKIP: {REAL} does not exist");
        return;
    }
    let files = [
        "PROJ2020_jaws/Sapien.off",
        "csg-mandible-test/Bone_A.stl",
        "OpenMandible/CorticalBone.1.boundary.ply",
    ];
    for f in files {
        let path = root.join(f);
        let mesh = gnathos_io::read_mesh(&path).unwrap().mesh;
        // Colour by distance from the bounding-box centre plane x = c (arbitrary frames).
        let bb = mesh.bounding_box().unwrap();
        let c = (bb.min[0] + bb.max[0]) / 2.0;
        let v: Vec<f64> = mesh.positions().iter().map(|p| (p.x - c).abs()).collect();
        let colors = colors_for(
            &v,
            ColorMap::Sequential,
            auto_range(&v, ColorMap::Sequential),
        );
        for view in [View::Frontal, View::Lateral, View::Inferior] {
            let t = Instant::now();
            let r = render(
                &[MeshLayer::per_vertex(&mesh, &colors)],
                &[],
                &RenderOptions {
                    width: 400,
                    height: 300,
                    ..RenderOptions::new(view)
                },
            )
            .unwrap();
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let n = (r.image.width * r.image.height) as f64;
            let fg = r
                .image
                .pixels()
                .filter(|p| *p != [255, 255, 255, 255])
                .count() as f64
                / n;
            let i = |p: [u8; 4]| p.map(i32::from);
            let greenish = r
                .image
                .pixels()
                .map(i)
                .filter(|p| p[1] > p[0] + 40 && p[1] > p[2] + 40)
                .count();
            let reddish = r
                .image
                .pixels()
                .map(i)
                .filter(|p| p[0] > p[1] + 60 && p[0] > p[2] + 60)
                .count();
            eprintln!(
                "{f} {}: {} faces, {:.1} % covered, {greenish} green / {reddish} red px, {ms:.0} ms (dev profile)",
                view.name(),
                mesh.face_count(),
                fg * 100.0
            );
            assert!(fg > 0.05 && fg < 0.95, "{f} {}: {fg}", view.name());
            assert!(greenish > 50 && reddish > 50, "{f} {}", view.name());
        }
    }
}
