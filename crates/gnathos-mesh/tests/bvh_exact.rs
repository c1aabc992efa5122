//! The BVH's `f32` culling must never change an answer: every query returns exactly (bit
//! for bit) the distance of a brute-force search over all triangles with the same `f64`
//! point–triangle test, on the cases that stress the culling margin — queries on or a hair
//! off the surface, slivers and degenerate faces, tiny triangles far from the origin, very
//! small and very large units, fine spheres — and the tree does not depend on the thread
//! count.

use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_mesh::shapes::uv_sphere;
use gnathos_mesh::TriMesh;
use proptest::prelude::*;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// A soup of `n` triangles in a cube of side `size` at `offset`: a third regular, a third
/// slivers (a corner nearly on the opposite edge), some degenerate (repeated corner).
fn soup(seed: u64, n: usize, size: f64, offset: [f64; 3]) -> TriMesh {
    let mut r = Rng(seed.wrapping_mul(0x9E3779B97F4A7C15) | 1);
    let mut pos = Vec::new();
    let mut faces = Vec::new();
    for i in 0..n {
        let a = [r.next(), r.next(), r.next()].map(|x| x * size);
        let span = size * r.range(0.001, 0.2);
        let b = [
            a[0] + span * r.range(-1.0, 1.0),
            a[1] + span * r.range(-1.0, 1.0),
            a[2],
        ];
        let c = match i % 6 {
            0 | 1 => [
                a[0],
                a[1] + span * r.range(-1.0, 1.0),
                a[2] + span * r.range(-1.0, 1.0),
            ],
            2 | 3 => {
                // Sliver: c within 1e-7 of the segment ab.
                let t = r.next();
                let eps = span * 1e-7;
                [
                    a[0] + t * (b[0] - a[0]) + eps,
                    a[1] + t * (b[1] - a[1]),
                    a[2] + eps,
                ]
            }
            4 => b, // repeated corner: zero area
            _ => [a[0] + span, a[1] + span, a[2] + span],
        };
        let base = pos.len() as u32;
        for p in [a, b, c] {
            pos.push([p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]]);
        }
        faces.push([base, base + 1, base + 2]);
    }
    TriMesh::from_arrays(&pos, &faces).unwrap()
}

/// Queries on, and a hair off, random triangles of `m`, plus some anywhere nearby.
fn queries(m: &TriMesh, seed: u64, count: usize) -> Vec<Point3<f64>> {
    let mut r = Rng(seed | 1);
    let bb = m.bounding_box().unwrap();
    let diag = bb.diagonal().max(1e-300);
    (0..count)
        .map(|i| {
            let f = (r.next() * m.face_count() as f64) as usize % m.face_count();
            let [a, b, c] = m.triangle(f);
            let (u, v) = (r.next(), r.next());
            let (u, v) = if u + v > 1.0 {
                (1.0 - u, 1.0 - v)
            } else {
                (u, v)
            };
            let on = a + (b - a) * u + (c - a) * v;
            let n = (b - a).cross(&(c - a));
            let n = if n.norm() > 0.0 {
                n.normalize()
            } else {
                Vector3::z()
            };
            match i % 5 {
                0 => on,
                1 => on + n * (diag * 1e-12),
                2 => on - n * (diag * 1e-7),
                3 => on + n * (diag * 1e-3 * r.next()),
                _ => Point3::new(
                    r.range(bb.min[0], bb.max[0]) + diag * r.range(-0.2, 0.2),
                    r.range(bb.min[1], bb.max[1]),
                    r.range(bb.min[2], bb.max[2]),
                ),
            }
        })
        .collect()
}

fn assert_exact(m: &TriMesh, qs: &[Point3<f64>]) {
    let bvh = m.bvh();
    for q in qs {
        let fast = bvh.closest_point(q).unwrap();
        let slow = bvh.closest_point_linear(q, f64::INFINITY).unwrap();
        assert_eq!(
            fast.distance.to_bits(),
            slow.distance.to_bits(),
            "query {q:?}: BVH {} vs brute force {}",
            fast.distance,
            slow.distance
        );
        // The reported face really is at that distance.
        let again = (fast.surface_point.position(m) - fast.position).norm();
        assert!(
            again <= 1e-9 * (1.0 + q.coords.norm()),
            "surface point off by {again}"
        );
    }
}

#[test]
fn soups_at_every_scale_match_brute_force() {
    for (seed, size, offset) in [
        (1, 1.0, [0.0; 3]),
        (2, 100.0, [0.0; 3]),
        (3, 1e-6, [0.0; 3]),
        (4, 1e6, [0.0; 3]),
        (5, 10.0, [12_345.678, -3_210.987, 543.21]),
        // Tiny triangles very far out: f32 cannot tell them apart in absolute coordinates.
        (6, 1e-3, [1e7, -2e7, 3e6]),
    ] {
        let m = soup(seed, 600, size, offset);
        assert_exact(&m, &queries(&m, seed * 7, 600));
    }
}

#[test]
fn fine_sphere_near_surface_queries_match_brute_force() {
    // 20k faces with slivers at the poles, queried 0.1–1 mm off the surface.
    let m = uv_sphere(50.0, Point3::new(3.0, -2.0, 1.0), 71, 142).unwrap();
    let t = uv_sphere(50.5, Point3::new(3.0, -2.0, 1.0), 57, 131).unwrap();
    let mut qs: Vec<Point3<f64>> = t.positions().iter().step_by(13).copied().collect();
    qs.extend(queries(&m, 99, 300));
    assert_exact(&m, &qs);
}

#[test]
fn bounded_queries_match_brute_force() {
    let m = soup(11, 400, 10.0, [0.0; 3]);
    let bvh = m.bvh();
    for q in queries(&m, 5, 300) {
        for bound in [1e-9, 0.01, 0.5, 3.0] {
            let fast = bvh.closest_point_within(&q, bound);
            let slow = bvh.closest_point_linear(&q, bound);
            assert_eq!(
                fast.map(|c| c.distance.to_bits()),
                slow.map(|c| c.distance.to_bits()),
                "{q:?} within {bound}"
            );
        }
    }
}

#[test]
fn far_queries_match_brute_force() {
    let m = soup(12, 200, 1.0, [0.0; 3]);
    let far = [
        Point3::new(1e5, 0.0, 0.0),
        Point3::new(-3e9, 2e9, 1.0),
        Point3::new(0.5, 0.5, 2e4),
    ];
    assert_exact(&m, &far);
}

#[test]
fn tree_does_not_depend_on_the_thread_count() {
    let m = uv_sphere(50.0, Point3::origin(), 150, 300).unwrap();
    let qs = queries(&m, 3, 2000);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let fresh = TriMesh::new(m.positions().to_vec(), m.faces().to_vec()).unwrap();
            let bvh = gnathos_mesh::Bvh::build(&fresh);
            qs.iter()
                .map(|q| {
                    let c = bvh.closest_point(q).unwrap();
                    (
                        c.surface_point.face,
                        c.distance.to_bits(),
                        c.surface_point.bary.map(f64::to_bits),
                    )
                })
                .collect::<Vec<_>>()
        })
    };
    assert_eq!(run(1), run(3));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn random_soups_match_brute_force(seed in any::<u64>(), n in 1usize..400, scale_exp in -4i32..6) {
        let size = 10f64.powi(scale_exp);
        let m = soup(seed, n, size, [size * 3.0, -size, 0.5 * size]);
        assert_exact(&m, &queries(&m, seed ^ 0xABCD, 50));
    }
}

/// A hint (any face, near or far, or out of range) only starts the search: the distance is
/// still the brute force's, bit for bit.
#[test]
fn hinted_queries_match_brute_force() {
    let sphere = uv_sphere(50.0, Point3::new(3.0, -2.0, 1.0), 71, 142).unwrap();
    let shell = uv_sphere(50.5, Point3::new(3.0, -2.0, 1.0), 57, 131).unwrap();
    let mut cases: Vec<(TriMesh, Vec<Point3<f64>>)> = vec![(
        sphere.clone(),
        shell.positions().iter().step_by(7).copied().collect(),
    )];
    for (seed, size, offset) in [(21, 1.0, [0.0; 3]), (22, 1e-3, [1e7, -2e7, 3e6])] {
        let m = soup(seed, 500, size, offset);
        let qs = queries(&m, seed * 3, 400);
        cases.push((m, qs));
    }
    for (m, qs) in &cases {
        let bvh = m.bvh();
        let faces = m.face_count() as u32;
        let mut previous = None;
        for (i, q) in qs.iter().enumerate() {
            let slow = bvh.closest_point_linear(q, f64::INFINITY).unwrap();
            let hints = [
                previous,
                Some(slow.surface_point.face),
                Some((i as u32 * 7919) % faces),
                Some(faces),
                Some(u32::MAX),
                None,
            ];
            for hint in hints {
                let fast = bvh.closest_point_from(q, hint).unwrap();
                assert_eq!(
                    fast.distance.to_bits(),
                    slow.distance.to_bits(),
                    "query {q:?} hint {hint:?}: BVH {} vs brute force {}",
                    fast.distance,
                    slow.distance
                );
                let again = (fast.surface_point.position(m) - fast.position).norm();
                assert!(again <= 1e-9 * (1.0 + q.coords.norm()));
            }
            previous = Some(bvh.closest_point(q).unwrap().surface_point.face);
        }
    }
}
