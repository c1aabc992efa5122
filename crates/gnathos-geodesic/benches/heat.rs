//! Heat-method speed: set-up (Laplacian, intrinsic Delaunay flips, factorizations) and one
//! solve, on geodesic spheres of 20k and 1M vertices and the real mandibles.
//!
//! Run by hand: `cargo bench -p gnathos-geodesic --bench heat` (set `HEAT_BENCH_1M=1` to
//! include the 1M-vertex sphere; its set-up takes seconds and GBs).

#[path = "../tests/common_heat/mod.rs"]
mod common_heat;

use std::sync::OnceLock;

use divan::Bencher;
use gnathos_geodesic::heat::{HeatOptions, HeatSolver};
use gnathos_geodesic::SurfacePoint;
use gnathos_mesh::TriMesh;

fn main() {
    divan::main();
}

fn sphere(n: usize) -> &'static TriMesh {
    static S46: OnceLock<TriMesh> = OnceLock::new();
    static S316: OnceLock<TriMesh> = OnceLock::new();
    let cell = if n == 46 { &S46 } else { &S316 };
    cell.get_or_init(|| {
        let m = common_heat::icosphere(n, 50.0);
        m.topology();
        m
    })
}

fn real(name: &str) -> Option<TriMesh> {
    let dir = std::path::PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/real"
    ));
    let path = match name {
        "CorticalBone" => dir.join("OpenMandible/CorticalBone.1.boundary.ply"),
        _ => dir.join("csg-mandible-test/Bone_A.stl"),
    };
    path.exists().then(|| common_heat::read_mesh(&path))
}

/// V = 10 n² + 2: n = 46 → 21,162 vertices; n = 316 → 998,562.
#[divan::bench(args = [46, 316], sample_count = 5, sample_size = 1)]
fn setup_sphere(b: Bencher, n: usize) {
    if n == 316 && std::env::var_os("HEAT_BENCH_1M").is_none() {
        return;
    }
    let mesh = sphere(n);
    b.bench(|| HeatSolver::new(mesh, HeatOptions::default()).unwrap());
}

#[divan::bench(args = [46, 316], sample_count = 10)]
fn solve_sphere(b: Bencher, n: usize) {
    if n == 316 && std::env::var_os("HEAT_BENCH_1M").is_none() {
        return;
    }
    let mesh = sphere(n);
    let solver = HeatSolver::new(mesh, HeatOptions::default()).unwrap();
    let src = [SurfacePoint::at_vertex(mesh, 0).unwrap()];
    b.bench(|| solver.distances(&src).unwrap());
}

#[divan::bench(args = ["CorticalBone", "Bone_A"], sample_count = 10, sample_size = 1)]
fn setup_real(b: Bencher, name: &str) {
    let Some(mesh) = real(name) else {
        eprintln!("SKIP: real meshes not found");
        return;
    };
    mesh.topology();
    b.bench(|| HeatSolver::new(&mesh, HeatOptions::default()).unwrap());
}

#[divan::bench(args = ["CorticalBone", "Bone_A"], sample_count = 20)]
fn solve_real(b: Bencher, name: &str) {
    let Some(mesh) = real(name) else {
        eprintln!("SKIP: real meshes not found");
        return;
    };
    let solver = HeatSolver::new(&mesh, HeatOptions::default()).unwrap();
    let src = [SurfacePoint::at_vertex(&mesh, 0).unwrap()];
    b.bench(|| solver.distances(&src).unwrap());
}

/// 31 sources → 31 fields (the landmark matrix workload), batched solves.
#[divan::bench(sample_count = 5, sample_size = 1)]
fn solve_31_sources_cortical(b: Bencher) {
    let Some(mesh) = real("CorticalBone") else {
        eprintln!("SKIP: real meshes not found");
        return;
    };
    let solver = HeatSolver::new(&mesh, HeatOptions::default()).unwrap();
    let src: Vec<SurfacePoint> = (0..31u32)
        .map(|i| SurfacePoint::at_vertex(&mesh, i * 677).unwrap())
        .collect();
    b.bench(|| solver.distances_from_each(&src).unwrap());
}
