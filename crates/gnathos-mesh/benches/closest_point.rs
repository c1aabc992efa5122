//! Closest-point throughput: BVH build and queries on a sphere, the shape of the
//! 20k-vertex peer comparison in `../shared/bench` (`peers.py closest`).

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::TriMesh;

fn main() {
    divan::main();
}

/// Octahedron subdivided `levels` times, projected on a sphere of radius 50 mm: nearly
/// uniform triangles like the peers' geodesic spheres (4^levels · 4 + 2 vertices).
fn sphere(levels: usize) -> TriMesh {
    let mut p: Vec<[f64; 3]> = vec![
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let mut f: Vec<[u32; 3]> = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    for _ in 0..levels {
        let mut mid = std::collections::HashMap::new();
        let mut nf = Vec::with_capacity(f.len() * 4);
        for t in &f {
            let mut m = [0u32; 3];
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                m[k] = *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    let (pa, pb) = (p[a as usize], p[b as usize]);
                    p.push([
                        (pa[0] + pb[0]) / 2.0,
                        (pa[1] + pb[1]) / 2.0,
                        (pa[2] + pb[2]) / 2.0,
                    ]);
                    p.len() as u32 - 1
                });
            }
            nf.push([t[0], m[0], m[2]]);
            nf.push([m[0], t[1], m[1]]);
            nf.push([m[2], m[1], t[2]]);
            nf.push([m[0], m[1], m[2]]);
        }
        f = nf;
    }
    for q in &mut p {
        let l = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
        for c in q.iter_mut() {
            *c *= 50.0 / l;
        }
    }
    TriMesh::from_arrays(&p, &f).expect("valid sphere")
}

fn queries(n: usize) -> Vec<Point3<f64>> {
    // Deterministic pseudo-random numbers (LCG).
    let mut s = 0x2545F4914F6CDD1Du64;
    let mut r = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    // Near-surface points (radius 50 ± 1 mm), like the vertices of a second segmentation
    // of the same bone — the case surface comparison and the peers' `closest` bench measure.
    (0..n)
        .map(|_| {
            let z = 2.0 * r() - 1.0;
            let ph = std::f64::consts::TAU * r();
            let rad = 49.0 + 2.0 * r();
            let s = (1.0 - z * z).sqrt();
            Point3::new(rad * s * ph.cos(), rad * s * ph.sin(), rad * z)
        })
        .collect()
}

/// `levels` 6 → 16k vertices / 33k faces; 9 → 1M vertices / 2.1M faces.
#[divan::bench(args = [6, 9])]
fn build(bencher: divan::Bencher, levels: usize) {
    let mesh = sphere(levels);
    bencher.bench(|| gnathos_mesh::Bvh::build(divan::black_box(&mesh)));
}

#[divan::bench(args = [6, 9])]
fn query_20k_points(bencher: divan::Bencher, levels: usize) {
    let mesh = sphere(levels);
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
