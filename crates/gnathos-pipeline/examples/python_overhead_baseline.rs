//! The Rust side of `python/bench/overhead.py`: the same work as the Python calls
//! `gnathos.ExactGeodesic(V, F).distances(0)` and `gnathos.compare(VA, FA, VB, FB)`, done by
//! the library alone — the mesh built from plain arrays (as the binding does), the exact
//! solver built and solved from vertex 0; the comparison both ways — timed in-process.
//!
//! ```text
//! cargo run --release -p gnathos-pipeline --example python_overhead_baseline -- A.ply B.ply REPEATS
//! ```
//! prints one JSON line: `{"geodesic": [s, ...], "compare": [s, ...]}` (seconds per repeat).

use std::time::Instant;

use gnathos_geodesic::exact::ExactSolver;
use gnathos_mesh::{SurfacePoint, TriMesh};

fn arrays(path: &str) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let mesh = gnathos_io::read_mesh(std::path::Path::new(path))
        .unwrap_or_else(|e| panic!("{path}: {e}"))
        .mesh;
    let v = mesh.positions().iter().map(|p| [p.x, p.y, p.z]).collect();
    (v, mesh.faces().to_vec())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: python_overhead_baseline A.ply B.ply [REPEATS]");
        std::process::exit(2);
    }
    let repeats: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(5);
    let (va, fa) = arrays(&args[1]);
    let (vb, fb) = arrays(&args[2]);
    let mut geodesic = Vec::new();
    let mut compare = Vec::new();
    for _ in 0..repeats {
        let t = Instant::now();
        let mesh = TriMesh::from_arrays(&va, &fa).expect("valid mesh");
        let solver = ExactSolver::owning(mesh);
        let source = SurfacePoint::at_vertex(solver.mesh(), 0).expect("vertex 0 on a face");
        let d = solver.distances(&[source]).expect("distances");
        std::hint::black_box(d);
        geodesic.push(t.elapsed().as_secs_f64());

        let t = Instant::now();
        let a = TriMesh::from_arrays(&va, &fa).expect("valid mesh A");
        let b = TriMesh::from_arrays(&vb, &fb).expect("valid mesh B");
        let c = gnathos_pipeline::compare::compare_loaded(&a, &b, ["A", "B"], 3.0, true)
            .expect("comparison");
        std::hint::black_box(c);
        compare.push(t.elapsed().as_secs_f64());
    }
    println!(
        "{}",
        serde_json::json!({"geodesic": geodesic, "compare": compare})
    );
}
