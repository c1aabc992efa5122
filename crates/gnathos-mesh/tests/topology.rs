//! Topology on shapes whose counts are known in closed form.

mod common;
use common::*;

use gnathos_mesh::TriMesh;

#[test]
fn cube_is_closed_genus_zero() {
    let m = cube(2.0);
    let t = m.topology();
    assert_eq!(t.edges().len(), 18); // 12 cube edges + 6 face diagonals
    assert!(t.is_closed_manifold());
    assert_eq!(t.components().len(), 1);
    assert_eq!(t.components()[0].euler_characteristic, 2);
    assert_eq!(t.components()[0].genus(), Some(0));
    assert!(t.boundary_loops().is_empty());
    for v in 0..8 {
        assert!(t.vertex_faces(v).len() >= 3);
    }
}

#[test]
fn torus_has_genus_one() {
    let m = torus(10.0, 3.0, 24, 12);
    let t = m.topology();
    assert!(t.is_closed_manifold());
    assert_eq!(t.components()[0].euler_characteristic, 0);
    assert_eq!(t.components()[0].genus(), Some(1));
    assert_eq!(t.edges().len(), 3 * 24 * 12);
}

#[test]
fn grid_boundary_is_one_loop_of_4n_edges() {
    let n = 7;
    let m = grid(n);
    let t = m.topology();
    assert_eq!(t.boundary_loops().len(), 1);
    assert_eq!(t.boundary_loops()[0].len(), 4 * n);
    assert_eq!(t.boundary_edge_count(), 4 * n);
    assert!(t.is_manifold());
    assert!(!t.is_closed_manifold());
    assert_eq!(t.components()[0].euler_characteristic, 1); // a disc
    assert_eq!(t.components()[0].genus(), None);
    // Interior vertex of a regular grid split this way has 6 neighbours.
    let centre = (n / 2 * (n + 1) + n / 2) as u32;
    assert_eq!(t.vertex_neighbors(centre).len(), 6);
}

#[test]
fn two_separate_cubes_are_two_components() {
    let a = cube(1.0);
    let mut pos: Vec<[f64; 3]> = a.positions().iter().map(|p| [p.x, p.y, p.z]).collect();
    let mut faces = a.faces().to_vec();
    for p in a.positions() {
        pos.push([p.x + 5.0, p.y, p.z]);
    }
    for f in a.faces() {
        faces.push(f.map(|v| v + 8));
    }
    let m = TriMesh::from_arrays(&pos, &faces).unwrap();
    let t = m.topology();
    assert_eq!(t.components().len(), 2);
    assert!(t.face_component()[..12].iter().all(|&c| c == 0));
    assert!(t.face_component()[12..].iter().all(|&c| c == 1));
    let (largest, rep) = m.largest_component();
    assert_eq!(largest.face_count(), 12);
    assert_eq!(rep.faces_removed, 12);
    assert_eq!(rep.vertices_removed, 8);
}

#[test]
fn edge_shared_by_three_faces_is_non_manifold() {
    // Three triangles hinged on edge (0,1).
    let m = TriMesh::from_arrays(
        &[
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 1.0, 0.0],
            [0.5, -1.0, 0.0],
            [0.5, 0.0, 1.0],
        ],
        &[[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    )
    .unwrap();
    let t = m.topology();
    assert_eq!(t.non_manifold_edges().len(), 1);
    let e = t.non_manifold_edges()[0];
    assert_eq!(t.edges()[e as usize], [0, 1]);
    assert!(!t.is_manifold());
}

#[test]
fn bowtie_vertex_is_non_manifold() {
    // Two triangles touching only at vertex 0.
    let m = TriMesh::from_arrays(
        &[
            [0.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [1.0, -1.0, 0.0],
            [-1.0, 1.0, 0.0],
            [-1.0, -1.0, 0.0],
        ],
        &[[0, 2, 1], [0, 3, 4]],
    )
    .unwrap();
    let t = m.topology();
    assert_eq!(t.non_manifold_vertices(), &[0]);
    assert!(t.non_manifold_edges().is_empty());
    assert_eq!(t.components().len(), 1); // connected through the shared vertex
}

#[test]
fn flipped_face_is_reported_as_inconsistent() {
    let m = cube(1.0);
    let mut faces = m.faces().to_vec();
    faces[0] = [faces[0][0], faces[0][2], faces[0][1]];
    let m2 = TriMesh::new(m.positions().to_vec(), faces).unwrap();
    assert_eq!(m2.topology().inconsistent_edges().len(), 3);
    assert!(!m2.topology().is_closed_manifold());
}

#[test]
fn out_of_range_index_and_nan_are_rejected() {
    let e = TriMesh::from_arrays(&[[0.0; 3], [1.0, 0.0, 0.0]], &[[0, 1, 2]]).unwrap_err();
    assert!(matches!(
        e,
        gnathos_mesh::MeshError::IndexOutOfRange {
            face: 0,
            index: 2,
            vertex_count: 2
        }
    ));
    let e = TriMesh::from_arrays(&[[0.0, f64::NAN, 0.0]], &[]).unwrap_err();
    assert!(matches!(
        e,
        gnathos_mesh::MeshError::NonFinite { vertex: 0, .. }
    ));
}

#[test]
fn unreferenced_vertex_counted_and_removed() {
    let m = TriMesh::from_arrays(
        &[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [9.0, 9.0, 9.0]],
        &[[0, 1, 2]],
    )
    .unwrap();
    assert_eq!(m.topology().unreferenced_vertices(), 1);
    let (m2, rep) = m.remove_unreferenced_vertices();
    assert_eq!(m2.vertex_count(), 3);
    assert_eq!(rep.vertices_removed, 1);
}
