//! Möller triangle–triangle test against hand-made cases, and the grid-accelerated
//! self-intersection search against brute force.

use gnathos_mesh::TriMesh;
use gnathos_synth::check::{self_intersections, triangles_intersect};

#[test]
fn known_pairs() {
    let a = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]];
    // Piercing a's interior.
    let b = [[1.0, 1.0, -1.0], [1.0, 1.0, 1.0], [2.0, 0.5, 1.0]];
    assert!(triangles_intersect(&a, &b));
    assert!(triangles_intersect(&b, &a));
    // Parallel plane, 1 mm above.
    let c = [[0.0, 0.0, 1.0], [4.0, 0.0, 1.0], [0.0, 4.0, 1.0]];
    assert!(!triangles_intersect(&a, &c));
    // Crossing a's plane but outside a (beyond the hypotenuse x + y = 4).
    let d = [[3.0, 3.0, -1.0], [3.0, 3.0, 1.0], [4.0, 4.0, 0.0]];
    assert!(!triangles_intersect(&a, &d));
    // Coplanar overlapping and coplanar disjoint.
    let e = [[1.0, 1.0, 0.0], [5.0, 1.0, 0.0], [1.0, 5.0, 0.0]];
    assert!(triangles_intersect(&a, &e));
    let f = [[10.0, 10.0, 0.0], [11.0, 10.0, 0.0], [10.0, 11.0, 0.0]];
    assert!(!triangles_intersect(&a, &f));
}

/// Two unit cubes' surfaces (12 triangles each), offset by `shift` along x.
fn two_cubes(shift: f64) -> TriMesh {
    let mut pos = Vec::new();
    let mut faces = Vec::new();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    for c in 0..2 {
        let base = pos.len() as u32;
        for i in 0..8 {
            pos.push([
                (i & 1) as f64 + c as f64 * shift,
                ((i >> 1) & 1) as f64 + 0.1 * c as f64,
                ((i >> 2) & 1) as f64 + 0.2 * c as f64,
            ]);
        }
        for q in quads {
            faces.push([base + q[0], base + q[1], base + q[2]]);
            faces.push([base + q[0], base + q[2], base + q[3]]);
        }
    }
    TriMesh::from_arrays(&pos, &faces).expect("valid")
}

fn brute_force(mesh: &TriMesh) -> Vec<(u32, u32)> {
    let f = mesh.faces();
    let tri = |i: usize| mesh.triangle(i).map(|p| [p.x, p.y, p.z]);
    let mut out = Vec::new();
    for i in 0..f.len() {
        for j in i + 1..f.len() {
            if f[i].iter().any(|v| f[j].contains(v)) {
                continue;
            }
            if triangles_intersect(&tri(i), &tri(j)) {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}

#[test]
fn grid_search_matches_brute_force() {
    for shift in [0.5, 0.97, 1.5, 3.0] {
        let mesh = two_cubes(shift);
        let fast = self_intersections(&mesh);
        let slow = brute_force(&mesh);
        assert_eq!(fast, slow, "shift {shift}");
        assert_eq!(fast.is_empty(), shift > 1.0, "shift {shift}: {fast:?}");
    }
}
