//! BVH closest point against brute force and analytic distances (tolerance 1e-9 mm).

mod common;
use common::*;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::TriMesh;
use proptest::prelude::*;

#[test]
fn point_above_plane_projects_straight_down() {
    let m = grid(10);
    let hit = m
        .bvh()
        .closest_point(&Point3::new(0.33, 0.71, 2.5))
        .unwrap();
    assert!((hit.distance - 2.5).abs() < 1e-12);
    assert!((hit.position - Point3::new(0.33, 0.71, 0.0)).norm() < 1e-12);
    let back = hit.surface_point.position(&m);
    assert!((back - hit.position).norm() < 1e-12);
    let s: f64 = hit.surface_point.bary.iter().sum();
    assert!((s - 1.0).abs() < 1e-12);
    assert!(hit.surface_point.bary.iter().all(|&w| w >= 0.0));
}

#[test]
fn point_outside_square_goes_to_edge_or_corner() {
    let m = grid(5);
    let hit = m.bvh().closest_point(&Point3::new(2.0, 0.5, 0.0)).unwrap();
    assert!((hit.distance - 1.0).abs() < 1e-12);
    let hit = m
        .bvh()
        .closest_point(&Point3::new(-3.0, -4.0, 0.0))
        .unwrap();
    assert!((hit.distance - 5.0).abs() < 1e-12);
    assert!(hit.position.coords.norm() < 1e-12);
}

#[test]
fn sphere_distances_are_radial() {
    let r = 50.0;
    let m = icosphere_like(r, 5);
    // The inscribed polyhedron lies between 0.998 r (its faces' sagitta at this resolution) and r.
    let inner = r * 0.998;
    for k in 0..200 {
        let t = k as f64 * 0.731;
        let dir = nalgebra::Vector3::new(
            t.sin() * (2.0 * t).cos(),
            t.sin() * (2.0 * t).sin(),
            t.cos(),
        );
        let q = Point3::from(dir * 80.0);
        let d = m.bvh().closest_point(&q).unwrap().distance;
        assert!(d >= 80.0 - r - 1e-9 && d <= 80.0 - inner + 1e-9, "d = {d}");
    }
}

#[test]
fn empty_mesh_has_no_closest_point() {
    let m = TriMesh::from_arrays(&[], &[]).unwrap();
    assert!(m.bvh().closest_point(&Point3::origin()).is_none());
}

#[test]
fn degenerate_triangles_never_give_nan() {
    // A collinear sliver, a zero-length edge, and a point triangle.
    let m = TriMesh::from_arrays(
        &[
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [5.0, 5.0, 5.0],
            [5.0, 5.0, 5.0],
            [6.0, 5.0, 5.0],
        ],
        &[[0, 1, 2], [3, 4, 5], [3, 3, 3]],
    )
    .unwrap();
    for q in [
        [0.5, 1.0, 0.0],
        [5.5, 5.0, 6.0],
        [5.0, 5.0, 4.0],
        [-1.0, 0.0, 0.0],
    ] {
        let hit = m
            .bvh()
            .closest_point(&Point3::new(q[0], q[1], q[2]))
            .unwrap();
        assert!(hit.distance.is_finite());
        assert!(hit.surface_point.bary.iter().all(|w| w.is_finite()));
        let brute = m
            .bvh()
            .closest_point_linear(&Point3::new(q[0], q[1], q[2]), f64::INFINITY)
            .unwrap();
        assert!((hit.distance - brute.distance).abs() < 1e-12);
    }
}

#[test]
fn bounded_query_returns_none_beyond_bound() {
    let m = grid(4);
    assert!(m
        .bvh()
        .closest_point_within(&Point3::new(0.5, 0.5, 3.0), 2.0)
        .is_none());
    assert!(m
        .bvh()
        .closest_point_within(&Point3::new(0.5, 0.5, 1.0), 2.0)
        .is_some());
}

fn random_soup(seed: u64, n: usize) -> TriMesh {
    let mut s = seed.wrapping_mul(0x9E3779B97F4A7C15) | 1;
    let mut r = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 * 20.0 - 10.0
    };
    let pos: Vec<[f64; 3]> = (0..3 * n).map(|_| [r(), r(), r()]).collect();
    let faces: Vec<[u32; 3]> = (0..n as u32)
        .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
        .collect();
    TriMesh::from_arrays(&pos, &faces).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn bvh_equals_brute_force(seed in any::<u64>(), n in 1usize..300, q in prop::array::uniform3(-15.0f64..15.0)) {
        let m = random_soup(seed, n);
        let p = Point3::new(q[0], q[1], q[2]);
        let fast = m.bvh().closest_point(&p).unwrap();
        let slow = m.bvh().closest_point_linear(&p, f64::INFINITY).unwrap();
        prop_assert!((fast.distance - slow.distance).abs() <= 1e-9);
        // The reported surface point reproduces the reported position.
        let back = fast.surface_point.position(&m);
        prop_assert!((back - fast.position).norm() <= 1e-9);
        prop_assert!(((back - p).norm() - fast.distance).abs() <= 1e-9);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    /// Far from the origin, f32 node bounds round; rounding outward must keep results exact.
    #[test]
    fn bvh_equals_brute_force_far_from_origin(seed in any::<u64>(), n in 1usize..200, q in prop::array::uniform3(-15.0f64..15.0)) {
        let soup = random_soup(seed, n);
        let shift = [12_345.678, -3_210.987, 543.21];
        let pos: Vec<[f64; 3]> = soup.positions().iter().map(|p| [p.x + shift[0], p.y + shift[1], p.z + shift[2]]).collect();
        let m = TriMesh::from_arrays(&pos, soup.faces()).unwrap();
        let p = Point3::new(q[0] + shift[0], q[1] + shift[1], q[2] + shift[2]);
        let fast = m.bvh().closest_point(&p).unwrap();
        let slow = m.bvh().closest_point_linear(&p, f64::INFINITY).unwrap();
        prop_assert!((fast.distance - slow.distance).abs() <= 1e-9);
    }
}
