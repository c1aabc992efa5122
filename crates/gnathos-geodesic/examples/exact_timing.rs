//! One-run timings of the exact solver (release): `cargo run --release -p gnathos-geodesic
//! --example exact_timing -- MESH [SOURCE_VERTEX]` (MESH: .off, .ply or .stl).

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use gnathos_geodesic::exact::ExactSolver;
use gnathos_mesh::SurfacePoint;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let path = std::path::Path::new(&args[1]);
    let src: u32 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(0);
    let t0 = Instant::now();
    let mesh = match path.extension().and_then(|e| e.to_str()) {
        Some("off") => common::read_off(path),
        Some("stl") => common::read_stl(path),
        _ => common::read_ply(path),
    };
    let t_read = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let solver = ExactSolver::new(&mesh);
    let t_setup = t1.elapsed().as_secs_f64();
    let s = SurfacePoint::at_vertex(&mesh, src).unwrap();
    let mut best = f64::INFINITY;
    let mut stats = None;
    for _ in 0..3 {
        let t = Instant::now();
        let (d, st) = solver.distances_with_stats(&[s]).unwrap();
        best = best.min(t.elapsed().as_secs_f64());
        stats = Some((st, d.iter().filter(|x| x.is_finite()).count()));
    }
    println!(
        "V {} F {} read {:.3}s setup {:.4}s single-source {:.4}s pseudo {} stats {:?}",
        mesh.vertex_count(),
        mesh.face_count(),
        t_read,
        t_setup,
        best,
        solver.pseudo_source_count(),
        stats
    );
}
