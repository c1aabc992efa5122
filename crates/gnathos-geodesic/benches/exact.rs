//! Exact geodesic benchmarks (run by hand: `cargo bench -p gnathos-geodesic --bench exact`).
//!
//! Meshes: the real mandibles in `shared/data/real` (skipped when absent) and generated
//! spheres. `EXACT_BENCH_QUICK=1` prints one timing per case instead of running divan.

#[path = "../tests/common/mod.rs"]
mod common;

use std::path::Path;
use std::sync::OnceLock;

use gnathos_geodesic::exact::ExactSolver;
use gnathos_mesh::{SurfacePoint, TriMesh};

fn main() {
    divan::main();
}

fn real(name: &str) -> Option<&'static TriMesh> {
    static MESHES: OnceLock<Vec<(String, TriMesh)>> = OnceLock::new();
    let all = MESHES.get_or_init(|| {
        let dir = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/data/real"
        ));
        let mut v = Vec::new();
        if dir.is_dir() {
            v.push((
                "bone_a".into(),
                common::read_stl(&dir.join("csg-mandible-test/Bone_A.stl")),
            ));
            v.push((
                "cortical".into(),
                common::read_ply(&dir.join("OpenMandible/CorticalBone.1.boundary.ply")),
            ));
            v.push((
                "sapien".into(),
                common::read_off(&dir.join("PROJ2020_jaws/Sapien.off")),
            ));
        }
        v
    });
    all.iter().find(|(n, _)| n == name).map(|(_, m)| m)
}

fn sphere(levels: usize) -> &'static TriMesh {
    static S: OnceLock<Vec<TriMesh>> = OnceLock::new();
    &S.get_or_init(|| (0..7).map(|l| common::icosphere(l, 50.0)).collect())[levels]
}

/// Farthest-point sampled vertices (31 "landmarks").
fn landmarks(mesh: &TriMesh, k: usize) -> Vec<SurfacePoint> {
    let p = mesh.positions();
    let mut idx = vec![0usize];
    let mut d: Vec<f64> = p.iter().map(|q| (q - p[0]).norm()).collect();
    while idx.len() < k {
        let (i, _) = d
            .iter()
            .enumerate()
            .fold((0, -1.0), |b, (i, &x)| if x > b.1 { (i, x) } else { b });
        idx.push(i);
        for (j, q) in p.iter().enumerate() {
            d[j] = d[j].min((q - p[i]).norm());
        }
    }
    idx.iter()
        .map(|&i| SurfacePoint::at_vertex(mesh, i as u32).unwrap())
        .collect()
}

#[divan::bench(args = ["bone_a", "cortical", "sapien"], sample_count = 5)]
fn single_source_all_vertices_real(bencher: divan::Bencher, name: &str) {
    let Some(mesh) = real(name) else {
        eprintln!("SKIP: real meshes absent");
        return;
    };
    let solver = ExactSolver::new(mesh);
    let src = SurfacePoint::at_vertex(mesh, 0).unwrap();
    bencher.bench(|| solver.distances(&[src]).unwrap());
}

#[divan::bench(args = [3, 4, 5, 6], sample_count = 3)]
fn single_source_all_vertices_sphere(bencher: divan::Bencher, levels: usize) {
    let mesh = sphere(levels);
    let solver = ExactSolver::new(mesh);
    let src = SurfacePoint::at_vertex(mesh, 0).unwrap();
    bencher.bench(|| solver.distances(&[src]).unwrap());
}

#[divan::bench(args = ["bone_a", "cortical"], sample_count = 3)]
fn landmark_matrix_31(bencher: divan::Bencher, name: &str) {
    let Some(mesh) = real(name) else {
        eprintln!("SKIP: real meshes absent");
        return;
    };
    let pts = landmarks(mesh, 31);
    bencher.bench(|| gnathos_geodesic::exact::distance_matrix(mesh, &pts).unwrap());
}

#[divan::bench(args = ["bone_a", "cortical"], sample_count = 5)]
fn solver_setup(bencher: divan::Bencher, name: &str) {
    let Some(mesh) = real(name) else {
        eprintln!("SKIP: real meshes absent");
        return;
    };
    bencher.bench(|| ExactSolver::new(mesh));
}
