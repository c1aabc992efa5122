//! The exact landmark matrix (pairs assigned to rows, rows bounded by edge-graph
//! distances) against full, unbounded single-source fields computed independently.
//! Tolerance: 1e-9 relative (plus 1e-9 mm).

mod common;

use common::*;
use gnathos_geodesic::exact::{distance_matrix, ExactSolver};
use gnathos_mesh::{SurfacePoint, TriMesh};

/// Full field from `points[i]` (no early exit, no bound), read at every point.
fn brute_force(mesh: &TriMesh, points: &[SurfacePoint]) -> Vec<Vec<f64>> {
    let solver = ExactSolver::new(mesh);
    points
        .iter()
        .map(|p| {
            let field = solver.field(std::slice::from_ref(p)).unwrap();
            points
                .iter()
                .map(|q| field.distance_at(q).unwrap())
                .collect()
        })
        .collect()
}

fn check(mesh: &TriMesh, points: &[SurfacePoint]) {
    let m = distance_matrix(mesh, points).unwrap();
    let truth = brute_force(mesh, points);
    for i in 0..points.len() {
        assert_eq!(m[i][i], 0.0);
        for j in 0..points.len() {
            if i == j {
                continue;
            }
            let (t, back) = (truth[i][j], truth[j][i]);
            assert!(t.is_finite() && t > 0.0, "pair ({i}, {j}): full field {t}");
            // Each pair is propagated from one of its ends: it must equal that field.
            let close = |x: f64| (m[i][j] - x).abs() <= 1e-9 * x + 1e-9;
            assert!(
                close(t) || close(back),
                "pair ({i}, {j}): matrix {} vs full fields {t} / {back}",
                m[i][j]
            );
            // One shortest path, one length: both directions agree (issue 13; they
            // differed by up to 2e-6 relative before the window-crossing fix).
            assert!((t - back).abs() <= 1e-8 * t, "asymmetry {t} vs {back}");
            assert_eq!(m[i][j], m[j][i]);
        }
    }
}

#[test]
fn matrix_matches_full_fields_on_torus_with_interior_points() {
    let mesh = torus(40, 20, 30.0, 10.0);
    let mut rng = Rng(11);
    let mut pts: Vec<SurfacePoint> = (0..9).map(|_| random_point(&mesh, &mut rng)).collect();
    for v in [0u32, 123, 555] {
        pts.push(SurfacePoint::at_vertex(&mesh, v).unwrap());
    }
    check(&mesh, &pts);
}

#[test]
fn matrix_matches_full_fields_on_sphere() {
    let mesh = icosphere(3, 40.0);
    let mut rng = Rng(5);
    let pts: Vec<SurfacePoint> = (0..10).map(|_| random_point(&mesh, &mut rng)).collect();
    check(&mesh, &pts);
}

#[test]
fn matrix_matches_full_fields_on_a_real_mandible() {
    let Some(dir) = real_dir() else {
        return; // real_dir printed the SKIP line
    };
    let mesh = read_off(&dir.join("PROJ2020_jaws/Sapien.off"));
    let mut rng = Rng(7);
    let pts: Vec<SurfacePoint> = (0..6).map(|_| random_point(&mesh, &mut rng)).collect();
    check(&mesh, &pts);
}

#[test]
fn matrix_of_one_point_and_of_none() {
    let mesh = icosphere(2, 10.0);
    let p = SurfacePoint::at_vertex(&mesh, 3).unwrap();
    assert_eq!(distance_matrix(&mesh, &[p]).unwrap(), vec![vec![0.0]]);
    assert!(distance_matrix(&mesh, &[]).unwrap().is_empty());
}

/// Regression: a pair listed twice (in either order) was computed once but copied from the
/// never-computed duplicate, so every copy read 0 (found when the study batched a marking's
/// pairs with the EDMA matrix that contains them).
#[test]
fn repeated_pairs_all_get_the_distance() {
    let mesh = torus(40, 20, 30.0, 10.0);
    let mut rng = Rng(5);
    let pts: Vec<SurfacePoint> = (0..5).map(|_| random_point(&mesh, &mut rng)).collect();
    let pairs = [(0, 1), (2, 3), (1, 0), (0, 1), (3, 4), (3, 2), (4, 4)];
    let d =
        gnathos_geodesic::exact::pair_distances(&ExactSolver::new(&mesh), &pts, &pairs).unwrap();
    let truth = brute_force(&mesh, &pts);
    for (&(a, b), &x) in pairs.iter().zip(&d) {
        let t = truth[a][b];
        assert!(
            (x - t).abs() <= 1e-9 * t + 1e-9,
            "pair ({a}, {b}): {x} vs {t}"
        );
    }
    assert_eq!(d[0], d[2]);
    assert_eq!(d[0], d[3]);
    assert_eq!(d[1], d[5]);
    assert_eq!(d[6], 0.0);
}
