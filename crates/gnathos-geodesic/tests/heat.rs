//! Heat method against independent truth: great circles on spheres, straight lines on
//! flat squares, the straight-line lower bound, and intrinsic Delaunay on slivers.
//! Tolerances are in mm (the meshes are in mm).

mod common_heat;

use common_heat::{flat_square, great_circle, icosphere, sliver_square};
use gnathos_geodesic::heat::intrinsic::IntrinsicTriangulation;
use gnathos_geodesic::heat::{
    distance_matrix, HeatBoundary, HeatLaplacian, HeatOptions, HeatSolver,
};
use gnathos_geodesic::{GeodesicError, SurfacePoint};
use gnathos_mesh::TriMesh;

fn vertex(mesh: &TriMesh, v: u32) -> SurfacePoint {
    SurfacePoint::at_vertex(mesh, v).unwrap()
}

fn arr(p: gnathos_mesh::nalgebra::Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

/// (mean, max) absolute error of a field against a truth function over all vertices.
fn errors(mesh: &TriMesh, d: &[f64], truth: impl Fn([f64; 3]) -> f64) -> (f64, f64) {
    let mut sum = 0.0;
    let mut max: f64 = 0.0;
    for (v, p) in mesh.positions().iter().enumerate() {
        let e = (d[v] - truth(arr(*p))).abs();
        sum += e;
        max = max.max(e);
    }
    (sum / d.len() as f64, max)
}

#[test]
fn sphere_error_shrinks_with_resolution() {
    let r = 50.0;
    let mut results = Vec::new();
    for n in [8, 16, 32] {
        let mesh = icosphere(n, r);
        let solver = HeatSolver::new(&mesh, HeatOptions::default()).unwrap();
        let s = arr(mesh.position(0));
        let d = solver.distances(&[vertex(&mesh, 0)]).unwrap();
        let (mean, max) = errors(&mesh, &d, |p| great_circle(s, p, r));
        eprintln!(
            "sphere R=50 V={}: mean {mean:.4} mm, max {max:.4} mm",
            mesh.vertex_count()
        );
        results.push((mean, max));
    }
    // Half the circumference is 157 mm; h ≈ 5.6 / 2.8 / 1.4 mm.
    assert!(results[0].0 > results[1].0 && results[1].0 > results[2].0);
    assert!(
        results[2].0 < 0.5,
        "mean error at V=10242: {} mm",
        results[2].0
    );
    assert!(
        results[2].1 < 1.5,
        "max error at V=10242: {} mm",
        results[2].1
    );
}

#[test]
fn flat_square_is_close_to_euclidean() {
    let mesh = flat_square(40, 100.0, 0.6, 7);
    let mut errs = Vec::new();
    for boundary in [
        HeatBoundary::Mixed,
        HeatBoundary::Neumann,
        HeatBoundary::Dirichlet,
    ] {
        // unclamped: on a flat domain the straight-line bound *is* the answer
        let opts = HeatOptions {
            boundary,
            clamp_to_euclidean: false,
            ..HeatOptions::default()
        };
        let solver = HeatSolver::new(&mesh, opts).unwrap();
        // source in the middle of a face near the centre
        let hit = mesh
            .bvh()
            .closest_point(&gnathos_mesh::nalgebra::Point3::new(50.3, 49.7, 0.0))
            .unwrap();
        let src = hit.surface_point;
        let s = arr(src.position(&mesh));
        let d = solver.distances(&[src]).unwrap();
        let (mean, max) = errors(&mesh, &d, |p| {
            ((p[0] - s[0]).powi(2) + (p[1] - s[1]).powi(2)).sqrt()
        });
        eprintln!("flat 100 mm square, {boundary:?}: mean {mean:.4} mm, max {max:.4} mm");
        errs.push((mean, max));
    }
    // distances reach 70 mm, h = 2.5 mm; Dirichlet alone is only reported (it pulls the
    // distance down along the boundary, up to 6 mm here)
    for (mean, max) in &errs[..2] {
        assert!(*mean < 1.5 && *max < 3.0, "mean {mean} mm, max {max} mm");
    }
}

#[test]
fn never_shorter_than_straight_line_and_zero_at_source() {
    let mesh = icosphere(12, 30.0);
    let raw = HeatSolver::new(
        &mesh,
        HeatOptions {
            clamp_to_euclidean: false,
            ..HeatOptions::default()
        },
    )
    .unwrap();
    let clamped = HeatSolver::new(&mesh, HeatOptions::default()).unwrap();
    let src = SurfacePoint {
        face: 17,
        bary: [0.2, 0.3, 0.5],
    };
    let s = src.position(&mesh);
    let d_raw = raw.distances(&[src]).unwrap();
    let d = clamped.distances(&[src]).unwrap();
    let mut worst_raw: f64 = 0.0;
    for (v, p) in mesh.positions().iter().enumerate() {
        let straight = (p - s).norm();
        worst_raw = worst_raw.max(straight - d_raw[v]);
        assert!(
            d[v] >= straight - 1e-12,
            "vertex {v}: {} < {}",
            d[v],
            straight
        );
        assert!(d[v].is_finite());
    }
    eprintln!("raw heat method undershoots the straight line by up to {worst_raw:.4} mm");
    // the raw violation is of the order of the mesh spacing: below one mean edge length
    assert!(
        worst_raw < raw.mean_edge_length(),
        "h = {}",
        raw.mean_edge_length()
    );
    // the source's corners are at their exact straight-line distance
    for (i, &v) in mesh.faces()[17].iter().enumerate() {
        let exact = (mesh.position(v) - s).norm();
        assert!((d[v as usize] - exact).abs() < 1e-12, "corner {i}");
    }
}

#[test]
fn solver_reuse_gives_identical_results_and_matrix_is_symmetric() {
    let mesh = icosphere(10, 40.0);
    let solver = HeatSolver::new(&mesh, HeatOptions::default()).unwrap();
    let a = vertex(&mesh, 3);
    let b = vertex(&mesh, 500);
    let d1 = solver.distances(&[a]).unwrap();
    let _ = solver.distances(&[b]).unwrap();
    let d2 = solver.distances(&[a]).unwrap();
    assert_eq!(d1, d2);
    // batched solve equals single solves (to rounding)
    let each = solver.distances_from_each(&[a, b]).unwrap();
    let db = solver.distances(&[b]).unwrap();
    for v in 0..mesh.vertex_count() {
        assert!((each[0][v] - d1[v]).abs() < 1e-9);
        assert!((each[1][v] - db[v]).abs() < 1e-9);
    }
    // multi-source field approximates the distance to the nearer source (great circles)
    let both = solver.distances(&[a, b]).unwrap();
    let (pa, pb) = (arr(a.position(&mesh)), arr(b.position(&mesh)));
    let (mean2, max2) = errors(&mesh, &both, |p| {
        great_circle(pa, p, 40.0).min(great_circle(pb, p, 40.0))
    });
    let (mean1, max1) = errors(&mesh, &d1, |p| great_circle(pa, p, 40.0));
    eprintln!(
        "R=40 V={}: one source mean {mean1:.3} / max {max1:.3} mm; two sources mean {mean2:.3} / max {max2:.3} mm",
        mesh.vertex_count()
    );
    // h ≈ 4.3 mm here; the heat method rounds off the ridge between the two sources
    assert!(mean1 < 0.8 && max1 < 2.0);
    assert!(mean2 < 1.0 && max2 < 5.0);
    // distance matrix: symmetric, zero diagonal, close to great circles
    let pts: Vec<SurfacePoint> = [0u32, 100, 200, 300, 400, 700]
        .iter()
        .map(|&v| vertex(&mesh, v))
        .collect();
    let m = distance_matrix(&mesh, &pts).unwrap();
    for i in 0..pts.len() {
        assert_eq!(m[i][i], 0.0);
        for j in 0..pts.len() {
            assert_eq!(m[i][j], m[j][i]);
            let gc = great_circle(
                arr(pts[i].position(&mesh)),
                arr(pts[j].position(&mesh)),
                40.0,
            );
            assert!((m[i][j] - gc).abs() < 1.5, "{i},{j}: {} vs {gc}", m[i][j]);
        }
    }
}

#[test]
fn intrinsic_delaunay_fixes_slivers_where_plain_cotan_fails() {
    let mesh = sliver_square(20, 100.0, 1e-4);
    // the flips make every cotan weight non-negative
    let mut tri = IntrinsicTriangulation::from_mesh(&mesh, 1e-6);
    let before = tri
        .cotan_weights()
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    let area_before: f64 = (0..tri.faces().len()).map(|f| tri.face_area(f)).sum();
    // mollification (δ added to every length) inflates only the near-degenerate caps
    assert!(
        (area_before - 100.0 * 100.0).abs() < 10.0,
        "area {area_before}"
    );
    let flips = tri.flip_to_delaunay(1_000_000);
    let after = tri
        .cotan_weights()
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    eprintln!("slivers: min cotan weight {before:.1} -> {after:.2e} after {flips} flips");
    assert!(before < -100.0);
    // boundary edges cannot flip; their opposite angles here are only just obtuse
    assert!(after >= -1e-3);
    assert!(tri.is_delaunay(1e-9));
    let area: f64 = (0..tri.faces().len()).map(|f| tri.face_area(f)).sum();
    // flips preserve the intrinsic area exactly (up to rounding)
    assert!(
        (area - area_before).abs() < 1e-8,
        "area {area} vs {area_before}"
    );

    let src = vertex(&mesh, 0);
    let s = arr(mesh.position(0));
    let truth = |p: [f64; 3]| ((p[0] - s[0]).powi(2) + (p[1] - s[1]).powi(2)).sqrt();
    let mut errs = Vec::new();
    for laplacian in [HeatLaplacian::IntrinsicDelaunay, HeatLaplacian::Cotan] {
        let solver = HeatSolver::new(
            &mesh,
            HeatOptions {
                laplacian,
                clamp_to_euclidean: false,
                ..HeatOptions::default()
            },
        )
        .unwrap();
        let d = solver.distances(&[src]).unwrap();
        let (mean, max) = errors(&mesh, &d, truth);
        eprintln!(
            "slivers, {laplacian:?}: mean {mean:.3} mm, max {max:.3} mm, finite: {}",
            d.iter().all(|x| x.is_finite())
        );
        errs.push((mean, max, d.iter().all(|x| x.is_finite())));
    }
    assert!(errs[0].2);
    assert!(errs[0].0 < 1.0 && errs[0].1 < 4.0, "iDT {:?}", errs[0]);
    assert!(
        !errs[1].2 || errs[1].0 > 3.0 * errs[0].0,
        "plain {:?}",
        errs[1]
    );
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let mesh = icosphere(2, 1.0);
    let solver = HeatSolver::new(&mesh, HeatOptions::default()).unwrap();
    assert_eq!(solver.distances(&[]), Err(GeodesicError::NoSources));
    assert!(matches!(
        solver.distances(&[SurfacePoint {
            face: 10_000,
            bary: [1.0, 0.0, 0.0]
        }]),
        Err(GeodesicError::InvalidSurfacePoint { .. })
    ));
    assert!(matches!(
        solver.distances(&[SurfacePoint {
            face: 0,
            bary: [f64::NAN, 0.0, 1.0]
        }]),
        Err(GeodesicError::InvalidSurfacePoint { .. })
    ));
    for m in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let opts = HeatOptions {
            time_factor: m,
            ..HeatOptions::default()
        };
        assert!(matches!(
            HeatSolver::new(&mesh, opts),
            Err(GeodesicError::Solver(_))
        ));
    }
    let empty = TriMesh::from_arrays(&[[0.0; 3]], &[]).unwrap();
    assert!(matches!(
        HeatSolver::new(&empty, HeatOptions::default()),
        Err(GeodesicError::EmptyMesh)
    ));
}

#[test]
fn degenerate_triangles_and_unreferenced_vertices_stay_finite() {
    // a flat square with a zero-area triangle (three collinear points), a repeated
    // vertex face, and an unused vertex
    let mesh = TriMesh::from_arrays(
        &[
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [2.0, 2.0, 0.0],
            [0.0, 2.0, 0.0],
            [1.0, 0.0, 0.0], // on edge 0-1
            [9.0, 9.0, 9.0], // unused
        ],
        &[[0, 4, 2], [4, 1, 2], [0, 2, 3], [0, 1, 4], [2, 2, 3]],
    )
    .unwrap();
    let solver = HeatSolver::new(&mesh, HeatOptions::default()).unwrap();
    let d = solver.distances(&[vertex(&mesh, 3)]).unwrap();
    for v in 0..5 {
        assert!(d[v].is_finite(), "vertex {v}: {}", d[v]);
    }
    assert!(d[5].is_infinite());
    assert!((d[1] - 8f64.sqrt()).abs() < 0.5, "{}", d[1]);
}

#[test]
fn several_components_are_independent() {
    let a = icosphere(4, 10.0);
    let mut p: Vec<[f64; 3]> = a.positions().iter().map(|q| arr(*q)).collect();
    let mut f: Vec<[u32; 3]> = a.faces().to_vec();
    let off = p.len() as u32;
    p.extend(a.positions().iter().map(|q| [q.x + 100.0, q.y, q.z]));
    f.extend(a.faces().iter().map(|t| t.map(|v| v + off)));
    let two = TriMesh::from_arrays(&p, &f).unwrap();
    let solver = HeatSolver::new(&two, HeatOptions::default()).unwrap();
    let d = solver.distances(&[vertex(&two, 0)]).unwrap();
    let single = HeatSolver::new(&a, HeatOptions::default())
        .unwrap()
        .distances(&[vertex(&a, 0)])
        .unwrap();
    for v in 0..a.vertex_count() {
        assert!((d[v] - single[v]).abs() < 1e-9);
        assert!(d[v + off as usize].is_infinite());
    }
    // sources on both components: each component gets its own field, 0 at its source
    let d2 = solver
        .distances(&[vertex(&two, 0), vertex(&two, off)])
        .unwrap();
    assert_eq!(d2[0], 0.0);
    assert_eq!(d2[off as usize], 0.0);
    assert!(matches!(
        distance_matrix(&two, &[vertex(&two, 0), vertex(&two, off)]),
        Err(GeodesicError::DifferentComponents { .. })
    ));
}
