//! Shared test fixtures: flat grid meshes and a paper31 marking on them.
#![allow(dead_code)]

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, LandmarkSet, TriMesh, Units};

/// A square grid in the z = 0 plane, `n × n` cells of `spacing` mm centred at the origin,
/// scaled by `scale`, triangles counter-clockwise seen from +z (outward normal +z).
pub fn grid(n: usize, spacing: f64, scale: f64) -> TriMesh {
    let half = n as f64 * spacing / 2.0;
    let mut pos = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            pos.push([
                (i as f64 * spacing - half) * scale,
                (j as f64 * spacing - half) * scale,
                0.0,
            ]);
        }
    }
    let w = (n + 1) as u32;
    let mut faces = Vec::new();
    for j in 0..n as u32 {
        for i in 0..n as u32 {
            let a = j * w + i;
            faces.push([a, a + 1, a + w + 1]);
            faces.push([a, a + w + 1, a + w]);
        }
    }
    let mut m = TriMesh::from_arrays(&pos, &faces).expect("grid");
    m.set_frame(Some(Frame::Ras));
    m.set_units(Some(Units::Mm));
    m
}

/// Positions (mm, RAS, on the 2 mm grid before scaling) of a paper31 marking: midline at
/// x = 0 in front (+y), left side at −x (RAS), right mirrored.
pub fn paper31_positions() -> Vec<(String, [f64; 3])> {
    let mut v = vec![
        ("1".to_string(), [0.0, 60.0, 0.0]),
        ("2".to_string(), [0.0, 56.0, 0.0]),
        ("3".to_string(), [0.0, 52.0, 0.0]),
    ];
    for k in 4..=17 {
        let x = 10.0 + 4.0 * k as f64;
        let y = 40.0 - 2.0 * (k as f64) * if k % 2 == 0 { 1.0 } else { 2.0 };
        v.push((format!("{k}L"), [-x, y, 0.0]));
        v.push((format!("{k}R"), [x, y, 0.0]));
    }
    v
}

/// The marking as a set, scaled, in RAS mm.
pub fn paper31_set(scale: f64) -> LandmarkSet {
    let mut s = LandmarkSet::new();
    s.frame = Some(Frame::Ras);
    s.units = Some(Units::Mm);
    for (id, p) in paper31_positions() {
        s.push(
            id,
            Some(Point3::new(p[0] * scale, p[1] * scale, p[2] * scale)),
        );
    }
    s
}
