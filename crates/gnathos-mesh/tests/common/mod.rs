//! Analytic test shapes shared by the mesh-core tests (included with `mod`).
#![allow(dead_code)]

use gnathos_mesh::TriMesh;

/// Axis-aligned cube [0,s]^3 as 12 outward-wound triangles over 8 vertices.
pub fn cube(s: f64) -> TriMesh {
    let p = [
        [0.0, 0.0, 0.0],
        [s, 0.0, 0.0],
        [s, s, 0.0],
        [0.0, s, 0.0],
        [0.0, 0.0, s],
        [s, 0.0, s],
        [s, s, s],
        [0.0, s, s],
    ];
    let f = [
        [0, 2, 1],
        [0, 3, 2], // bottom z=0, normal -z
        [4, 5, 6],
        [4, 6, 7], // top
        [0, 1, 5],
        [0, 5, 4], // y=0
        [2, 3, 7],
        [2, 7, 6], // y=s
        [1, 2, 6],
        [1, 6, 5], // x=s
        [3, 0, 4],
        [3, 4, 7], // x=0
    ];
    TriMesh::from_arrays(&p, &f).unwrap()
}

/// Regular n×n grid of the unit square split into 2n² triangles (an open disc).
pub fn grid(n: usize) -> TriMesh {
    let mut p = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            p.push([i as f64 / n as f64, j as f64 / n as f64, 0.0]);
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut f = Vec::new();
    for j in 0..n {
        for i in 0..n {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::from_arrays(&p, &f).unwrap()
}

/// Torus with major radius `r_major`, minor `r_minor`, `n`×`m` quads split in two.
pub fn torus(r_major: f64, r_minor: f64, n: usize, m: usize) -> TriMesh {
    use std::f64::consts::TAU;
    let mut p = Vec::new();
    for i in 0..n {
        let u = TAU * i as f64 / n as f64;
        for j in 0..m {
            let v = TAU * j as f64 / m as f64;
            p.push([
                (r_major + r_minor * v.cos()) * u.cos(),
                (r_major + r_minor * v.cos()) * u.sin(),
                r_minor * v.sin(),
            ]);
        }
    }
    let id = |i: usize, j: usize| ((i % n) * m + (j % m)) as u32;
    let mut f = Vec::new();
    for i in 0..n {
        for j in 0..m {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::from_arrays(&p, &f).unwrap()
}

/// Octahedron subdivided `levels` times and projected onto a sphere of radius `r`.
pub fn icosphere_like(r: f64, levels: usize) -> TriMesh {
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
        let mut nf = Vec::new();
        let mut midpoint = |a: u32, b: u32, p: &mut Vec<[f64; 3]>| {
            let key = (a.min(b), a.max(b));
            *mid.entry(key).or_insert_with(|| {
                let (pa, pb) = (p[a as usize], p[b as usize]);
                p.push([
                    (pa[0] + pb[0]) / 2.0,
                    (pa[1] + pb[1]) / 2.0,
                    (pa[2] + pb[2]) / 2.0,
                ]);
                p.len() as u32 - 1
            })
        };
        for t in &f {
            let ab = midpoint(t[0], t[1], &mut p);
            let bc = midpoint(t[1], t[2], &mut p);
            let ca = midpoint(t[2], t[0], &mut p);
            nf.push([t[0], ab, ca]);
            nf.push([ab, t[1], bc]);
            nf.push([ca, bc, t[2]]);
            nf.push([ab, bc, ca]);
        }
        f = nf;
    }
    for q in &mut p {
        let l = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2]).sqrt();
        for c in q.iter_mut() {
            *c *= r / l;
        }
    }
    TriMesh::from_arrays(&p, &f).unwrap()
}
