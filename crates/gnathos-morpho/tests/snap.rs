//! Snapping: offsets against analytic distances to a plane (tolerance 1e-9 mm), thresholds,
//! frame/units checks and the metre-vs-millimetre scale check.

mod common;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, LandmarkSet, Units};
use gnathos_morpho::snap::{snap_to_surface, SnapError, SnapOptions};

fn set(points: &[(&str, [f64; 3])]) -> LandmarkSet {
    let mut s = LandmarkSet::new();
    for (id, p) in points {
        s.push(*id, Some(Point3::new(p[0], p[1], p[2])));
    }
    s
}

#[test]
fn offsets_equal_height_above_plane_and_thresholds_apply() {
    let mesh = common::grid(50, 2.0, 1.0);
    let s = set(&[
        ("a", [1.3, -7.1, 0.2]),
        ("b", [10.0, 10.0, -1.5]),
        ("c", [-30.0, 20.0, 0.0]),
        ("d", [0.0, 40.0, 3.0]),
    ]);
    let mut with_missing = s.clone();
    with_missing.push("m", None);
    let r = snap_to_surface(&mesh, &with_missing, &SnapOptions::default(), "t").unwrap();
    let off: Vec<f64> = r.landmarks.iter().map(|l| l.offset_mm).collect();
    for (o, want) in off.iter().zip([0.2, 1.5, 0.0, 3.0]) {
        assert!((o - want).abs() < 1e-9, "{o} vs {want}");
    }
    assert!(
        (r.get("a").unwrap().position[0] - 1.3).abs() < 1e-9
            && r.get("a").unwrap().position[2].abs() < 1e-12
    );
    assert_eq!(r.missing, ["m"]);
    let warned: Vec<&str> = r.warnings.iter().map(|(i, _)| i.as_str()).collect();
    assert_eq!(warned, ["b", "d"]);
    assert!((r.max_offset_mm - 3.0).abs() < 1e-9);
    let strict = SnapOptions {
        refuse_mm: 2.0,
        ..SnapOptions::default()
    };
    match snap_to_surface(&mesh, &s, &strict, "S1").unwrap_err() {
        SnapError::TooFar { far, .. } => {
            assert_eq!(far.iter().map(|f| f.0.as_str()).collect::<Vec<_>>(), ["d"])
        }
        e => panic!("{e}"),
    }
}

#[test]
fn declared_frame_and_units_must_match() {
    let mesh = common::grid(50, 2.0, 1.0);
    let mut s = common::paper31_set(1.0);
    s.frame = Some(Frame::Lps);
    assert!(matches!(
        snap_to_surface(&mesh, &s, &SnapOptions::default(), "x"),
        Err(SnapError::FrameMismatch { .. })
    ));
    s.frame = Some(Frame::Ras);
    s.units = Some(Units::Cm);
    assert!(matches!(
        snap_to_surface(&mesh, &s, &SnapOptions::default(), "x"),
        Err(SnapError::UnitsMismatch { .. })
    ));
}

#[test]
fn metres_against_millimetres_detected_by_scale() {
    let mesh = common::grid(100, 2.0, 1.0);
    let mut s = common::paper31_set(0.001);
    s.units = None;
    match snap_to_surface(&mesh, &s, &SnapOptions::default(), "S1").unwrap_err() {
        SnapError::ScaleMismatch { factor, .. } => assert_eq!(factor, 1e-3),
        e => panic!("{e}"),
    }
    let no_check = SnapOptions {
        check_scale: false,
        ..SnapOptions::default()
    };
    snap_to_surface(&mesh, &s, &no_check, "S1").unwrap();
}
