//! Analytic test shapes shared by the tests and examples.
#![allow(dead_code)]

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::TriMesh;

/// Icosphere of `radius` about `center`, `subdivisions` loop subdivisions (20·4^s faces),
/// counter-clockwise seen from outside.
pub fn icosphere(center: [f64; 3], radius: f64, subdivisions: u32) -> TriMesh {
    gnathos_mesh::shapes::icosphere(
        radius,
        Point3::new(center[0], center[1], center[2]),
        subdivisions,
    )
    .expect("valid icosphere")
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
