//! Surface comparison throughput (issue 6): every vertex of A to the surface of B, B's BVH
//! prebuilt, 20k → 20k and 1M → 1M vertices, unsigned and signed; BVH build for reference.
//! A is a UV sphere, B a differently tessellated (pole-tilted, bumpy) blob, both ~50 mm.
//! Run: `cargo bench -p gnathos-fit --bench compare`.
//!
//! Measured 2026-12-14 on the shared 2-core machine under load average ≈ 10 (wall times were
//! inflated 3–4×, so single-thread CPU time is the figure to trust): 20k → 20k (44.5k faces)
//! 20.5 ms CPU unsigned, 22.5 ms signed, BVH build 23 ms; 1M → 1M (2.28M faces) 3.0 s CPU
//! unsigned and signed, build 1.8 s. Peers (`../shared/bench/PEERS.md`, wall, 2 cores):
//! Open3D 25.7 ms / 1.32 s, libigl AABB 29.1 ms (+39.7 ms build) / 2.45 s (+2.93 s build).

use gnathos_fit::compare::{unsigned_distances, SignedDistanceField};
use gnathos_mesh::nalgebra::{Point3, Rotation3, Vector3};
use gnathos_mesh::TriMesh;

fn main() {
    divan::main();
}

/// UV sphere with about `n` vertices, radius modulated by `bump`, pole along `pole`.
fn blob(n: usize, bump: f64, tilt: f64) -> TriMesh {
    let rings = ((n as f64 / 2.0).sqrt() as usize).max(3);
    let segs = 2 * rings;
    let rot = Rotation3::from_axis_angle(&Vector3::x_axis(), tilt);
    let r = |th: f64, ph: f64| 50.0 * (1.0 + bump * (3.0 * th).sin() * (2.0 * ph).cos());
    let mut pos = vec![[0.0, 0.0, r(0.0, 0.0)]];
    for i in 1..rings {
        let th = std::f64::consts::PI * i as f64 / rings as f64;
        for j in 0..segs {
            let ph = 2.0 * std::f64::consts::PI * j as f64 / segs as f64;
            let rr = r(th, ph);
            pos.push([
                rr * th.sin() * ph.cos(),
                rr * th.sin() * ph.sin(),
                rr * th.cos(),
            ]);
        }
    }
    pos.push([0.0, 0.0, -r(std::f64::consts::PI, 0.0)]);
    let pos: Vec<[f64; 3]> = pos
        .into_iter()
        .map(|p| {
            let q = rot * Point3::new(p[0], p[1], p[2]);
            [q.x, q.y, q.z]
        })
        .collect();
    let south = pos.len() as u32 - 1;
    let idx = |i: usize, j: usize| (1 + (i - 1) * segs + j % segs) as u32;
    let mut faces = Vec::new();
    for j in 0..segs {
        faces.push([0, idx(1, j), idx(1, j + 1)]);
        faces.push([south, idx(rings - 1, j + 1), idx(rings - 1, j)]);
    }
    for i in 1..rings - 1 {
        for j in 0..segs {
            faces.push([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)]);
            faces.push([idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]);
        }
    }
    TriMesh::from_arrays(&pos, &faces).unwrap_or_else(|e| panic!("bench mesh: {e}"))
}

fn pair(n: usize) -> (TriMesh, TriMesh) {
    (blob(n, 0.0, 0.0), blob(n + n / 7, 0.05, 0.4))
}

#[divan::bench(args = [20_000, 1_000_000], sample_count = 5)]
fn bvh_build(bencher: divan::Bencher, n: usize) {
    let (_, b) = pair(n);
    bencher.bench(|| gnathos_mesh::Bvh::build(divan::black_box(&b)));
}

#[divan::bench(args = [20_000, 1_000_000], sample_count = 5)]
fn unsigned(bencher: divan::Bencher, n: usize) {
    let (a, b) = pair(n);
    let _ = b.bvh();
    bencher.bench(|| unsigned_distances(&b, divan::black_box(a.positions())));
}

#[divan::bench(args = [20_000, 1_000_000], sample_count = 5)]
fn signed(bencher: divan::Bencher, n: usize) {
    let (a, b) = pair(n);
    let field = SignedDistanceField::new(&b);
    bencher.bench(|| field.signed_distances(divan::black_box(a.positions())));
}

/// The naive driver: one unbounded BVH query per vertex, no warm start (for comparison).
#[divan::bench(args = [20_000, 1_000_000], sample_count = 5)]
fn unsigned_naive(bencher: divan::Bencher, n: usize) {
    use rayon::prelude::*;
    let (a, b) = pair(n);
    let bvh = b.bvh();
    bencher.bench(|| {
        a.positions()
            .par_iter()
            .map(|p| bvh.closest_point(p).map_or(f64::NAN, |c| c.distance))
            .collect::<Vec<f64>>()
    });
}
