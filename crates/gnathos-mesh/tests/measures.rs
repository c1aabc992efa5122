//! Measures against closed forms.

mod common;
use common::*;

use approx::assert_relative_eq;
use gnathos_mesh::{TriMesh, UnitsGuess};

#[test]
fn cube_area_volume_bbox() {
    let m = cube(3.0);
    assert_relative_eq!(m.surface_area(), 54.0, epsilon = 1e-12);
    assert_relative_eq!(m.signed_volume(), 27.0, epsilon = 1e-12);
    let b = m.bounding_box().unwrap();
    assert_eq!(b.min, [0.0; 3]);
    assert_eq!(b.max, [3.0; 3]);
    assert_relative_eq!(b.diagonal(), 27f64.sqrt(), epsilon = 1e-12);
}

#[test]
fn inverted_cube_has_negative_volume() {
    let m = cube(1.0);
    let faces = m.faces().iter().map(|f| [f[0], f[2], f[1]]).collect();
    let inv = TriMesh::new(m.positions().to_vec(), faces).unwrap();
    assert_relative_eq!(inv.signed_volume(), -1.0, epsilon = 1e-12);
}

#[test]
fn sphere_area_and_volume_converge() {
    let r = 50.0;
    let m = icosphere_like(r, 5);
    let a = 4.0 * std::f64::consts::PI * r * r;
    let v = 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
    // Inscribed polyhedron: slightly smaller than the sphere, within 0.5 %.
    assert!(m.surface_area() < a && m.surface_area() > 0.995 * a);
    assert!(m.signed_volume() < v && m.signed_volume() > 0.99 * v);
}

#[test]
fn sphere_vertex_normals_are_radial() {
    let m = icosphere_like(10.0, 3);
    for (p, n) in m.positions().iter().zip(m.vertex_normals()) {
        let radial = p.coords.normalize();
        assert!(radial.dot(&n) > 0.999, "normal not radial at {p}");
    }
}

#[test]
fn cube_face_normals_are_axis_aligned_and_outward() {
    let m = cube(1.0);
    let centre = nalgebra::Vector3::new(0.5, 0.5, 0.5);
    for (f, n) in m.face_normals().iter().enumerate() {
        assert_relative_eq!(n.norm(), 1.0, epsilon = 1e-12);
        assert_eq!(n.iter().filter(|c| c.abs() > 0.5).count(), 1);
        let [a, _, _] = m.triangle(f);
        assert!(
            (a.coords - centre).dot(n) > 0.0,
            "face {f} normal points inward"
        );
    }
}

#[test]
fn edge_lengths_of_grid() {
    let n = 4;
    let m = grid(n);
    let s = m.edge_length_stats().unwrap();
    let h = 1.0 / n as f64;
    // n(n+1) horizontal + n(n+1) vertical + n² diagonals.
    assert_eq!(s.count, 2 * n * (n + 1) + n * n);
    assert_relative_eq!(s.min, h, epsilon = 1e-12);
    assert_relative_eq!(s.max, h * 2f64.sqrt(), epsilon = 1e-12);
    assert_relative_eq!(s.median, h, epsilon = 1e-12);
}

#[test]
fn degenerate_and_duplicate_faces_found() {
    let m = TriMesh::from_arrays(
        &[
            [0.0; 3],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
        ],
        &[[0, 1, 2], [0, 1, 3], [2, 1, 0], [0, 0, 2]],
    )
    .unwrap();
    // [0,1,3] is collinear (zero area); [0,0,2] repeats an index.
    assert_eq!(m.degenerate_faces(1e-12), vec![1, 3]);
    assert_eq!(m.duplicate_faces(), vec![2]);
    assert_eq!(m.duplicate_vertex_count(), 1); // vertex 4 == vertex 2
}

#[test]
fn weld_merges_coincident_and_near_vertices() {
    // Two triangles sharing an edge, stored as a triangle soup (as STL does).
    let soup = TriMesh::from_arrays(
        &[
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 1e-7],
        ],
        &[[0, 1, 2], [3, 4, 5]],
    )
    .unwrap();
    let (exact, rep) = soup.weld_vertices(0.0);
    assert_eq!(exact.vertex_count(), 5);
    assert_eq!(rep.vertices_removed, 1);
    let (tol, rep) = soup.weld_vertices(1e-6);
    assert_eq!(tol.vertex_count(), 4);
    assert_eq!(rep.vertices_removed, 2);
    assert_eq!(tol.faces(), &[[0, 1, 2], [1, 3, 2]]);
    assert_eq!(tol.topology().boundary_loops()[0].len(), 4);
}

#[test]
fn units_guess_from_extent() {
    assert_eq!(UnitsGuess::from_extent(110.0), UnitsGuess::Millimetres);
    assert_eq!(
        UnitsGuess::from_extent(11.0),
        UnitsGuess::ProbablyCentimetres
    );
    assert_eq!(UnitsGuess::from_extent(0.11), UnitsGuess::ProbablyMetres);
    assert_eq!(UnitsGuess::from_extent(3000.0), UnitsGuess::Unclear);
}

#[test]
fn shapes_icosphere_counts_and_radius() {
    use gnathos_mesh::nalgebra::Point3;
    let c = Point3::new(1.0, -2.0, 3.0);
    let m = gnathos_mesh::shapes::icosphere(7.0, c, 2).unwrap();
    assert_eq!(m.vertex_count(), 10 * 16 + 2);
    assert_eq!(m.face_count(), 20 * 16);
    assert!(m.topology().is_closed_manifold());
    assert!(m.signed_volume() > 0.0, "outward winding");
    for p in m.positions() {
        assert_relative_eq!((p - c).norm(), 7.0, epsilon = 1e-12);
    }
    assert!(gnathos_mesh::shapes::icosphere(f64::NAN, c, 1).is_err());
}
