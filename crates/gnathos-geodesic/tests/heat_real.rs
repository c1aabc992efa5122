//! Heat method on the real mandibles of `shared/data/real` against exact distances from
//! pygeodesic (Kirsanov's MMP), committed as fixtures in `tests/heat_data/*.exact.txt` (made
//! by `tests/heat_data/make_exact.py`: 3 sources × ~400 targets per mesh).
//!
//! Relative errors use targets farther than 5 mean edge lengths from the source (as in
//! `shared/bench/PEERS.md`). Set `HEAT_TABLE=1` to print the full table over the time factor
//! m and the Laplacian (plain cotan vs intrinsic Delaunay).

mod common_heat;

use gnathos_geodesic::heat::{HeatLaplacian, HeatOptions, HeatSolver};
use gnathos_geodesic::SurfacePoint;

const MESHES: [(&str, &str); 5] = [
    ("CorticalBone", "OpenMandible/CorticalBone.1.boundary.ply"),
    ("Bone_A", "csg-mandible-test/Bone_A.stl"),
    ("Sapien", "PROJ2020_jaws/Sapien.off"),
    ("Arago13", "PROJ2020_jaws/Arago13.off"),
    ("Mauer", "PROJ2020_jaws/Mauer.off"),
];

struct Fixture {
    vertices: usize,
    rows: Vec<(u32, u32, f64)>,
}

fn fixture(name: &str) -> Fixture {
    let path = format!(
        "{}/tests/heat_data/{name}.exact.txt",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).expect("fixture");
    let mut lines = text.lines();
    let head = lines.next().expect("header");
    let vertices: usize = head
        .split_whitespace()
        .nth(2)
        .and_then(|w| w.parse().ok())
        .expect("vertex count in header");
    let rows = lines
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (
                w[0].parse().unwrap(),
                w[1].parse().unwrap(),
                w[2].parse().unwrap(),
            )
        })
        .collect();
    Fixture { vertices, rows }
}

/// (mean relative error, max absolute error mm, mean absolute error mm, straight-line
/// violations) for one mesh and options.
fn measure(
    mesh: &gnathos_mesh::TriMesh,
    fx: &Fixture,
    opts: HeatOptions,
) -> (f64, f64, f64, usize) {
    let solver = HeatSolver::new(mesh, opts).unwrap();
    let h = solver.mean_edge_length();
    if std::env::var_os("HEAT_TABLE").is_some() {
        eprintln!(
            "  h {h:.3} mm, flips {}, mollification {:.2e} mm, factor nnz {}",
            solver.flip_count(),
            solver.mollification(),
            solver.factor_nonzeros()
        );
    }
    let mut sources: Vec<u32> = fx.rows.iter().map(|r| r.0).collect();
    sources.dedup();
    let pts: Vec<SurfacePoint> = sources
        .iter()
        .map(|&s| SurfacePoint::at_vertex(mesh, s).unwrap())
        .collect();
    let fields = solver.distances_from_each(&pts).unwrap();
    let (mut rel, mut nrel, mut abs_sum, mut max, mut below) = (0.0, 0usize, 0.0, 0.0f64, 0);
    for &(s, t, exact) in &fx.rows {
        let k = sources.iter().position(|&x| x == s).unwrap();
        let d = fields[k][t as usize];
        let err = (d - exact).abs();
        abs_sum += err;
        max = max.max(err);
        if exact > 5.0 * h {
            rel += err / exact;
            nrel += 1;
        }
        let straight = (mesh.position(s) - mesh.position(t)).norm();
        if d < straight - 1e-9 {
            below += 1;
        }
    }
    (
        rel / nrel.max(1) as f64,
        max,
        abs_sum / fx.rows.len() as f64,
        below,
    )
}

#[test]
fn heat_error_against_exact_on_real_mandibles() {
    let Some(dir) = common_heat::real_dir("heat_error_against_exact_on_real_mandibles") else {
        return;
    };
    let table = std::env::var_os("HEAT_TABLE").is_some();
    for (name, rel_path) in MESHES {
        let mesh = common_heat::read_mesh(&dir.join(rel_path));
        let fx = fixture(name);
        assert_eq!(
            mesh.vertex_count(),
            fx.vertices,
            "{name}: vertex order differs"
        );
        let (rel, max, mean, below) = measure(&mesh, &fx, HeatOptions::default());
        eprintln!(
            "{name}: default (iDT, m=1): mean rel {:.2} %, mean {mean:.3} mm, max {max:.2} mm",
            rel * 100.0
        );
        if table {
            for laplacian in [HeatLaplacian::Cotan, HeatLaplacian::IntrinsicDelaunay] {
                for m in [0.25, 0.5, 1.0, 2.0, 4.0] {
                    let opts = HeatOptions {
                        laplacian,
                        time_factor: m,
                        ..HeatOptions::default()
                    };
                    let (rel, max, mean, _) = measure(&mesh, &fx, opts);
                    println!(
                        "| {name} | {laplacian:?} | {m} | {:.2} % | {mean:.3} | {max:.2} |",
                        rel * 100.0
                    );
                }
            }
        }
        assert_eq!(below, 0, "{name}: shorter than the straight line");
        // measured (iDT, m = 1): 1.6–4.0 % mean relative, max 5.0–11.9 mm; bounds leave margin
        assert!(rel < 0.05, "{name}: mean relative error {rel}");
        assert!(max < 14.0, "{name}: max error {max} mm");
    }
}
