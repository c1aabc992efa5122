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
