//! Least-squares affine: a mesh moved by a known affine map is recovered to 1e-9 mm.
mod common;
use common::*;
use gnathos_fit::{fit_affine, FitError, Transform, TransformKind};
use gnathos_mesh::nalgebra::{Matrix3, Point3, Vector3};

#[test]
fn recovers_known_affine_map_of_a_mesh() {
    let m = bumpy(40.0, 2);
    let a = Matrix3::new(1.1, 0.2, -0.05, 0.0, 0.93, 0.1, 0.07, -0.12, 1.2);
    let truth = Transform::from_parts(TransformKind::Affine, &a, &Vector3::new(4.0, 5.0, -6.0));
    let moved = truth.apply_to_mesh(&m).unwrap();
    let fit = fit_affine(m.positions(), moved.positions()).unwrap();
    assert!(
        max_abs_diff(&fit.matrix, &truth.matrix) < 1e-9,
        "{}",
        fit.matrix
    );
    assert!(!fit.is_mirror());
}

#[test]
fn mirror_fit_is_reported_and_coplanar_refused() {
    let src = [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(10.0, 0.0, 0.0),
        Point3::new(0.0, 20.0, 0.0),
        Point3::new(0.0, 0.0, 30.0),
        Point3::new(5.0, 5.0, 5.0),
    ];
    let dst: Vec<_> = src.iter().map(|p| Point3::new(-p.x, p.y, p.z)).collect();
    let fit = fit_affine(&src, &dst).unwrap();
    assert!(fit.is_mirror());
    let flat: Vec<_> = src.iter().map(|p| Point3::new(p.x, p.y, 0.0)).collect();
    assert!(matches!(
        fit_affine(&flat, &dst),
        Err(FitError::Degenerate {
            what: "coplanar",
            ..
        })
    ));
}
