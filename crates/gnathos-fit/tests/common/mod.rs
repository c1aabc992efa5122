//! Shapes and landmark sets built from primitives, shared by the integration tests.
#![allow(dead_code)]

use gnathos_mesh::nalgebra::{Matrix3, Point3, Vector3};
use gnathos_mesh::{LandmarkSet, TriMesh};

/// Icosphere of radius `r` (mm) centred at the origin, `subdiv` loop subdivisions, outward CCW.
pub fn icosphere(r: f64, subdiv: usize) -> TriMesh {
    gnathos_mesh::shapes::icosphere(r, Point3::origin(), subdiv as u32).expect("icosphere")
}

/// An asymmetric "sphere with bumps": icosphere radially displaced by a smooth field.
pub fn bumpy(r: f64, subdiv: usize) -> TriMesh {
    let s = icosphere(1.0, subdiv);
    let pos: Vec<Point3<f64>> = s
        .positions()
        .iter()
        .map(|p| {
            let (x, y, z) = (p.x, p.y, p.z);
            let k = 1.0
                + 0.25 * (-((x - 0.8).powi(2) + (y - 0.3).powi(2) + z * z) * 6.0).exp()
                + 0.15 * (-((x + 0.2).powi(2) + (y + 0.9).powi(2) + (z - 0.4).powi(2)) * 8.0).exp()
                + 0.1 * (3.0 * x + 1.0).sin() * (2.0 * z).cos()
                + 0.3 * z.max(0.0).powi(3);
            Point3::from(p.coords * (r * k))
        })
        .collect();
    TriMesh::new(pos, s.faces().to_vec()).expect("bumpy")
}

/// Axis-aligned cube `[-h, h]³`, 12 triangles, outward CCW.
pub fn cube(h: f64) -> TriMesh {
    let mut p = Vec::new();
    for i in 0..8 {
        p.push([
            if i & 1 == 0 { -h } else { h },
            if i & 2 == 0 { -h } else { h },
            if i & 4 == 0 { -h } else { h },
        ]);
    }
    let quads = [
        [0, 2, 3, 1], // z = -h, normal -z
        [4, 5, 7, 6], // z = +h
        [0, 1, 5, 4], // y = -h
        [2, 6, 7, 3], // y = +h
        [0, 4, 6, 2], // x = -h
        [1, 3, 7, 5], // x = +h
    ];
    let mut f = Vec::new();
    for q in quads {
        f.push([q[0], q[1], q[2]]);
        f.push([q[0], q[2], q[3]]);
    }
    let m = TriMesh::from_arrays(&p, &f).expect("cube");
    assert!(m.signed_volume() > 0.0, "cube must be wound outward");
    m
}

/// Rotation matrix from an axis (any length) and angle.
pub fn rot(axis: [f64; 3], angle: f64) -> Matrix3<f64> {
    let a = Vector3::new(axis[0], axis[1], axis[2]).normalize();
    *gnathos_mesh::nalgebra::Rotation3::from_axis_angle(
        &gnathos_mesh::nalgebra::Unit::new_normalize(a),
        angle,
    )
    .matrix()
}

/// A mandible-like landmark configuration (RAS, mm): chin 1, 2, 3 on the midline, 4..17 per side.
pub fn mandible_landmarks() -> LandmarkSet {
    let mut s = LandmarkSet::new();
    s.push("1", Some(Point3::new(0.0, 40.0, -30.0)));
    s.push("2", Some(Point3::new(0.0, 45.0, -20.0)));
    s.push("3", Some(Point3::new(0.0, 42.0, 0.0)));
    for (side, sx) in [("L", -1.0), ("R", 1.0)] {
        for k in 4..=17 {
            let t = (k - 4) as f64 / 13.0;
            // Along the body to the gonion, then up the ramus; an irregular but fixed pattern.
            let (x, y, z) = if k == 7 {
                (48.0, -20.0, -25.0)
            } else if k == 13 {
                (52.0, -25.0, 20.0)
            } else {
                (
                    20.0 + 35.0 * t + 2.0 * (k as f64).sin(),
                    35.0 - 60.0 * t + 3.0 * (1.3 * k as f64).cos(),
                    -25.0 + 40.0 * t * t + 4.0 * (0.7 * k as f64).sin(),
                )
            };
            s.push(
                format!("{k}{side}"),
                Some(Point3::new(sx * x + if sx > 0.0 { 1.5 } else { 0.0 }, y, z)),
            );
        }
    }
    s
}

/// Applies a point map to every placed landmark.
pub fn map_landmarks(s: &LandmarkSet, f: impl Fn(&Point3<f64>) -> Point3<f64>) -> LandmarkSet {
    let mut o = s.clone();
    for l in &mut o.landmarks {
        l.position = l.position.map(|p| f(&p));
    }
    o
}

/// Largest |difference| between corresponding entries of two 4×4 matrices.
pub fn max_abs_diff(
    a: &gnathos_mesh::nalgebra::Matrix4<f64>,
    b: &gnathos_mesh::nalgebra::Matrix4<f64>,
) -> f64 {
    (a - b).amax()
}

/// Generalised winding number of a closed mesh at `p` (sum of signed solid angles / 4π):
/// ≈ 1 inside, ≈ 0 outside. Van Oosterom & Strackee's formula; independent of any normal.
pub fn winding_number(mesh: &TriMesh, p: &Point3<f64>) -> f64 {
    let mut w = 0.0;
    for f in 0..mesh.face_count() {
        let [a, b, c] = mesh.triangle(f);
        let (a, b, c) = (a - p, b - p, c - p);
        let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
        let num = a.dot(&b.cross(&c));
        let den = la * lb * lc + a.dot(&b) * lc + b.dot(&c) * la + c.dot(&a) * lb;
        w += 2.0 * num.atan2(den);
    }
    w / (4.0 * std::f64::consts::PI)
}
