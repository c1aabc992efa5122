//! Kabsch: a mesh moved by a known rigid map is recovered to 1e-9 mm; reflection guard.
mod common;
use common::*;
use gnathos_fit::{kabsch, FitError, Transform, TransformKind};
use gnathos_mesh::nalgebra::{Point3, Vector3};

#[test]
fn recovers_known_rigid_motion_of_a_mesh() {
    let m = bumpy(40.0, 2);
    let r = rot([0.2, -1.0, 0.4], 2.3);
    let truth = Transform::from_parts(TransformKind::Rigid, &r, &Vector3::new(12.0, -30.0, 7.5));
    let moved = truth.apply_to_mesh(&m).unwrap();
    let fit = kabsch(m.positions(), moved.positions()).unwrap();
    assert!(
        max_abs_diff(&fit.matrix, &truth.matrix) < 1e-9,
        "{}",
        fit.matrix
    );
    for (p, q) in m.positions().iter().zip(moved.positions()) {
        assert!((fit.apply_point(p) - q).norm() < 1e-9);
    }
}

#[test]
fn reflection_guard_returns_a_proper_rotation() {
    let src: Vec<Point3<f64>> = vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(10.0, 0.0, 0.0),
        Point3::new(0.0, 20.0, 0.0),
        Point3::new(0.0, 0.0, 30.0),
    ];
    let mirrored: Vec<Point3<f64>> = src.iter().map(|p| Point3::new(-p.x, p.y, p.z)).collect();
    let fit = kabsch(&src, &mirrored).unwrap();
    assert!(
        (fit.determinant() - 1.0).abs() < 1e-12,
        "det {}",
        fit.determinant()
    );
    assert!(!fit.is_mirror());
}

#[test]
fn planar_points_are_fine_and_collinear_points_refused() {
    // Three points (a plane) fully determine a rigid motion.
    let src = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(10.0, 0.0, 0.0),
        Point3::new(0.0, 5.0, 0.0),
    ];
    let truth = Transform::rotation_about_axis(
        &Point3::new(1.0, 1.0, 1.0),
        &Vector3::new(1.0, 1.0, 0.0),
        0.9,
    );
    let dst: Vec<_> = src.iter().map(|p| truth.apply_point(p)).collect();
    let fit = kabsch(&src, &dst).unwrap();
    assert!(max_abs_diff(&fit.matrix, &truth.matrix) < 1e-9);
    let line = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(3.0, 0.0, 0.0),
    ];
    assert!(matches!(
        kabsch(&line, &line),
        Err(FitError::Degenerate {
            what: "collinear",
            ..
        })
    ));
    assert!(matches!(
        kabsch(&line[..2], &line[..2]),
        Err(FitError::TooFewPoints { .. })
    ));
    assert!(matches!(
        kabsch(&line, &line[..2]),
        Err(FitError::LengthMismatch { .. })
    ));
    let nan = [
        Point3::new(f64::NAN, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(3.0, 1.0, 0.0),
    ];
    assert!(matches!(
        kabsch(&nan, &line),
        Err(FitError::NonFinite { index: 0, .. })
    ));
}
