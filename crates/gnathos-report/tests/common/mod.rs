//! Analytic test shapes shared by the tests and examples.
#![allow(dead_code)]

use std::collections::HashMap;

use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_mesh::TriMesh;

/// Icosphere of `radius` about `center`, `subdivisions` loop subdivisions (20·4^s faces),
/// counter-clockwise seen from outside.
pub fn icosphere(center: [f64; 3], radius: f64, subdivisions: u32) -> TriMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<Vector3<f64>> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|p| Vector3::new(p[0], p[1], p[2]).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut nf = Vec::with_capacity(f.len() * 4);
        let mut midpoint = |a: u32, b: u32, v: &mut Vec<Vector3<f64>>| -> u32 {
            let key = (a.min(b), a.max(b));
            *mid.entry(key).or_insert_with(|| {
                v.push(((v[a as usize] + v[b as usize]) * 0.5).normalize());
                (v.len() - 1) as u32
            })
        };
        for &[a, b, c] in &f {
            let ab = midpoint(a, b, &mut v);
            let bc = midpoint(b, c, &mut v);
            let ca = midpoint(c, a, &mut v);
            nf.extend_from_slice(&[[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = nf;
    }
    let c = Vector3::new(center[0], center[1], center[2]);
    let pos = v.iter().map(|p| Point3::from(c + p * radius)).collect();
    TriMesh::new(pos, f).expect("valid icosphere")
}

/// Torus about the z axis: major radius `big_r`, minor `small_r`, `nu` × `nv` quads.
pub fn torus(big_r: f64, small_r: f64, nu: u32, nv: u32) -> TriMesh {
    let mut pos = Vec::new();
    for i in 0..nu {
        let u = i as f64 / nu as f64 * std::f64::consts::TAU;
        for j in 0..nv {
            let w = j as f64 / nv as f64 * std::f64::consts::TAU;
            let r = big_r + small_r * w.cos();
            pos.push(Point3::new(r * u.cos(), r * u.sin(), small_r * w.sin()));
        }
    }
    let id = |i: u32, j: u32| (i % nu) * nv + (j % nv);
    let mut faces = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            faces.push([a, b, c]);
            faces.push([a, c, d]);
        }
    }
    TriMesh::new(pos, faces).expect("valid torus")
}

/// An axis-aligned rectangle in the plane y = `y` (facing ±y), x in [x0, x1], z in [z0, z1].
pub fn quad_y(y: f64, x0: f64, x1: f64, z0: f64, z1: f64) -> TriMesh {
    TriMesh::from_arrays(
        &[[x0, y, z0], [x1, y, z0], [x1, y, z1], [x0, y, z1]],
        &[[0, 1, 2], [0, 2, 3]],
    )
    .expect("valid quad")
}

/// Axis-aligned cube centred at the origin with half side `h`.
pub fn cube(h: f64) -> TriMesh {
    let p = [
        [-h, -h, -h],
        [h, -h, -h],
        [h, h, -h],
        [-h, h, -h],
        [-h, -h, h],
        [h, -h, h],
        [h, h, h],
        [-h, h, h],
    ];
    let f = [
        [0, 2, 1],
        [0, 3, 2],
        [4, 5, 6],
        [4, 6, 7],
        [0, 1, 5],
        [0, 5, 4],
        [2, 3, 7],
        [2, 7, 6],
        [1, 2, 6],
        [1, 6, 5],
        [3, 0, 4],
        [3, 4, 7],
    ];
    TriMesh::from_arrays(&p, &f).expect("valid cube")
}
