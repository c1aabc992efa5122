//! Side check: a correct paper31 marking, its mirrored labelling (L<->R swapped), and the
//! same in LPS and under rotations about the superior axis.

mod common;

use gnathos_mesh::nalgebra::{Point3, Rotation3, Vector3};
use gnathos_mesh::{Frame, LandmarkSet};
use gnathos_morpho::scheme::Scheme;
use gnathos_morpho::sides::{check_sides, SideCheckError, SideCheckOptions, SideVerdict};

fn swap_labels(s: &LandmarkSet) -> LandmarkSet {
    let mut out = s.clone();
    for l in &mut out.landmarks {
        if let Some(b) = l.id.strip_suffix('L') {
            l.id = format!("{b}R");
        } else if let Some(b) = l.id.strip_suffix('R') {
            l.id = format!("{b}L");
        }
    }
    out
}

#[test]
fn swapped_labels_are_detected() {
    let scheme = Scheme::paper31();
    let mesh = common::grid(100, 2.0, 1.0);
    let good = common::paper31_set(1.0);
    let r = check_sides(
        &good,
        &scheme,
        Some(&mesh),
        &SideCheckOptions::default(),
        "S1",
    )
    .unwrap();
    assert_eq!(r.verdict, SideVerdict::Consistent, "{}", r.message);
    assert!(r.chirality > 0.1);
    assert_eq!(r.bases_used.len(), 14);
    let bad = swap_labels(&good);
    let r2 = check_sides(
        &bad,
        &scheme,
        Some(&mesh),
        &SideCheckOptions::default(),
        "S1",
    )
    .unwrap();
    assert_eq!(r2.verdict, SideVerdict::Swapped);
    assert!(
        (r2.chirality + r.chirality).abs() < 1e-12,
        "mirror flips the sign exactly"
    );
    assert!(r2.message.contains("SWAPPED"));
}

#[test]
fn rule_is_frame_and_yaw_invariant() {
    let scheme = Scheme::paper31();
    let good = common::paper31_set(1.0);
    // The same anatomy in LPS (x, y negated).
    let mut lps = good.clone();
    lps.frame = Some(Frame::Lps);
    for l in &mut lps.landmarks {
        l.position = l.position.map(|p| Frame::Ras.convert(Frame::Lps, p));
    }
    let a = check_sides(&good, &scheme, None, &SideCheckOptions::default(), "ras").unwrap();
    let b = check_sides(&lps, &scheme, None, &SideCheckOptions::default(), "lps").unwrap();
    assert!((a.chirality - b.chirality).abs() < 1e-12);
    // Arbitrary orientation with an explicit up vector.
    let rot = Rotation3::from_axis_angle(
        &gnathos_mesh::nalgebra::Unit::new_normalize(Vector3::new(1.0, 2.0, 0.5)),
        1.1,
    );
    let mut turned = good.clone();
    turned.frame = None;
    for l in &mut turned.landmarks {
        l.position = l.position.map(|p| Point3::from(rot * p.coords));
    }
    let up = SideCheckOptions {
        up: Some(rot * Vector3::z()),
        ..SideCheckOptions::default()
    };
    let c = check_sides(&turned, &scheme, None, &up, "turned").unwrap();
    assert!((c.chirality - a.chirality).abs() < 1e-9);
    assert_eq!(
        check_sides(&swap_labels(&turned), &scheme, None, &up, "t")
            .unwrap()
            .verdict,
        SideVerdict::Swapped
    );
    assert!(matches!(
        check_sides(&turned, &scheme, None, &SideCheckOptions::default(), "t"),
        Err(SideCheckError::NoUpDirection { .. })
    ));
}

/// A closed cube (±50 mm), outward-wound, or inside out.
fn cube(inside_out: bool) -> gnathos_mesh::TriMesh {
    let v: Vec<[f64; 3]> = (0..8)
        .map(|i| {
            [
                if i & 1 == 0 { -50.0 } else { 50.0 },
                if i & 2 == 0 { -50.0 } else { 50.0 },
                if i & 4 == 0 { -50.0 } else { 50.0 },
            ]
        })
        .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 2, 1],
        [1, 2, 3], // z-
        [4, 5, 6],
        [5, 7, 6], // z+
        [0, 1, 4],
        [1, 5, 4], // y-
        [2, 6, 3],
        [3, 6, 7], // y+
        [0, 4, 2],
        [2, 4, 6], // x-
        [1, 3, 5],
        [3, 7, 5], // x+
    ];
    if inside_out {
        for t in &mut f {
            t.swap(1, 2);
        }
    }
    gnathos_mesh::TriMesh::from_arrays(&v, &f).unwrap()
}

#[test]
fn outward_normals_check_chin_and_inside_out_mesh() {
    let scheme = Scheme::paper31();
    let mut s = LandmarkSet::new();
    s.frame = Some(Frame::Ras);
    for id in ["1", "2", "3"] {
        s.push(id, Some(Point3::new(0.0, 50.0, 0.0)));
    }
    for k in 4..=17 {
        let y = 40.0 - 5.0 * (k - 4) as f64;
        s.push(format!("{k}L"), Some(Point3::new(-50.0, y, 10.0)));
        s.push(format!("{k}R"), Some(Point3::new(50.0, y, 10.0)));
    }
    let good = cube(false);
    assert!(good.signed_volume() > 0.0);
    let r = check_sides(
        &s,
        &scheme,
        Some(&good),
        &SideCheckOptions::default(),
        "cube",
    )
    .unwrap();
    assert_eq!(r.verdict, SideVerdict::Consistent);
    assert_eq!(r.mesh_inside_out, Some(false));
    // Normal +y at the chin; bilateral centroid (0, 7.5, 10): cos = 42.5 / sqrt(42.5² + 10²).
    let want = 42.5 / (42.5f64 * 42.5 + 100.0).sqrt();
    assert!(
        (r.chin_facing.unwrap() - want).abs() < 1e-12,
        "{:?}",
        r.chin_facing
    );
    let r2 = check_sides(
        &s,
        &scheme,
        Some(&cube(true)),
        &SideCheckOptions::default(),
        "cube",
    )
    .unwrap();
    assert_eq!(r2.mesh_inside_out, Some(true));
    assert!((r2.chin_facing.unwrap() + want).abs() < 1e-12);
}
