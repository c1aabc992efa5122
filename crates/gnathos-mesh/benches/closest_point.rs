//! Closest-point throughput: BVH build and queries on a sphere, the shape of the
//! 20k-vertex peer comparison in `../shared/bench` (`peers.py closest`).

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::TriMesh;

fn main() {
    divan::main();
}

/// UV sphere of radius 50 mm with about `n` vertices.
fn sphere(n: usize) -> TriMesh {
    let rings = ((n as f64 / 2.0).sqrt() as usize).max(3);
    let segs = 2 * rings;
    let mut pos = vec![[0.0, 0.0, 50.0]];
    for i in 1..rings {
        let th = std::f64::consts::PI * i as f64 / rings as f64;
        for j in 0..segs {
            let ph = 2.0 * std::f64::consts::PI * j as f64 / segs as f64;
            pos.push([
                50.0 * th.sin() * ph.cos(),
                50.0 * th.sin() * ph.sin(),
                50.0 * th.cos(),
            ]);
        }
    }
    pos.push([0.0, 0.0, -50.0]);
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
    TriMesh::from_arrays(&pos, &faces).expect("valid sphere")
}

fn queries(n: usize) -> Vec<Point3<f64>> {
    // Deterministic points in a shell around the sphere (LCG).
    let mut s = 0x2545F4914F6CDD1Du64;
    let mut r = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| Point3::new(120.0 * r() - 60.0, 120.0 * r() - 60.0, 120.0 * r() - 60.0))
        .collect()
}

#[divan::bench(args = [20_000, 1_000_000])]
fn build(bencher: divan::Bencher, n: usize) {
    let mesh = sphere(n);
    bencher.bench(|| gnathos_mesh::Bvh::build(divan::black_box(&mesh)));
}

#[divan::bench(args = [20_000, 1_000_000])]
fn query_20k_points(bencher: divan::Bencher, n: usize) {
    let mesh = sphere(n);
    let bvh = mesh.bvh();
    let q = queries(20_000);
    bencher.bench(|| {
        let mut s = 0.0;
        for p in &q {
            s += bvh.closest_point(p).map(|c| c.distance).unwrap_or(0.0);
        }
        s
    });
}
