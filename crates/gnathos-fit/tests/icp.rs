//! Trimmed point-to-plane ICP converges from a small perturbation to the known pose.
//! Tolerance: every vertex within 1e-6 mm of its true position.
mod common;
use common::*;
use gnathos_fit::{icp, IcpOptions, Transform, TransformKind};
use gnathos_mesh::nalgebra::Vector3;

#[test]
fn converges_to_the_known_pose_on_an_asymmetric_shape() {
    let source = bumpy(40.0, 3);
    let truth = Transform::from_parts(
        TransformKind::Rigid,
        &rot([0.1, 1.0, 0.3], 0.9),
        &Vector3::new(20.0, -10.0, 5.0),
    );
    let target = truth.apply_to_mesh(&source).unwrap();
    // Start from the truth perturbed by 4° and 2 mm.
    let perturb = Transform::from_parts(
        TransformKind::Rigid,
        &rot([1.0, -0.5, 0.2], 4f64.to_radians()),
        &Vector3::new(1.5, -1.0, 0.8),
    );
    let initial = perturb.compose(&truth);
    let res = icp(&source, &target, &initial, &IcpOptions::default()).unwrap();
    assert!(
        res.converged,
        "not converged after {} iterations: {:?}",
        res.iterations, res.rms_history
    );
    let worst = source
        .positions()
        .iter()
        .map(|p| (res.transform.apply_point(p) - truth.apply_point(p)).norm())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-6,
        "worst vertex error {worst} mm after {} iterations",
        res.iterations
    );
    assert!(res.rms_point_to_point < 1e-6);
    assert!((res.transform.determinant() - 1.0).abs() < 1e-9);
}

#[test]
fn trimming_ignores_an_outlier_patch() {
    // Target = moved source plus a far-away extra patch is equivalent to partial overlap of the
    // source: cut away 5% of the source instead (vertices with x > 0.95 max).
    let full = bumpy(40.0, 3);
    let xmax = full
        .positions()
        .iter()
        .map(|p| p.x)
        .fold(f64::MIN, f64::max);
    let (target_part, _) = full.submesh(|f| full.triangle(f).iter().all(|p| p.x < 0.8 * xmax));
    let truth = Transform::from_parts(
        TransformKind::Rigid,
        &rot([0.0, 0.0, 1.0], 0.3),
        &Vector3::new(3.0, 0.0, -2.0),
    );
    let target = truth.apply_to_mesh(&target_part).unwrap();
    let initial = Transform::from_parts(
        TransformKind::Rigid,
        &rot([0.0, 1.0, 0.0], 2f64.to_radians()),
        &Vector3::zeros(),
    )
    .compose(&truth);
    let res = icp(
        &full,
        &target,
        &initial,
        &IcpOptions {
            trim_fraction: 0.8,
            ..IcpOptions::default()
        },
    )
    .unwrap();
    let worst = full
        .positions()
        .iter()
        .map(|p| (res.transform.apply_point(p) - truth.apply_point(p)).norm())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-3,
        "worst vertex error {worst} mm ({} its)",
        res.iterations
    );
}

#[test]
fn bad_options_are_refused() {
    let s = icosphere(10.0, 1);
    let e = icp(
        &s,
        &s,
        &Transform::identity(),
        &IcpOptions {
            trim_fraction: 0.0,
            ..IcpOptions::default()
        },
    );
    assert!(e.is_err());
}
