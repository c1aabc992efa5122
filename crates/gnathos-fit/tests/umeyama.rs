//! Umeyama similarity: a mesh moved by a known similarity is recovered to 1e-9 mm.
mod common;
use common::*;
use gnathos_fit::{correspondences, landmark_errors, umeyama, Transform, TransformKind};
use gnathos_mesh::nalgebra::Vector3;

#[test]
fn recovers_known_similarity_of_a_mesh() {
    let m = bumpy(40.0, 2);
    let s = 1.137;
    let r = rot([1.0, 0.3, 0.1], -0.8);
    let truth = Transform::from_parts(
        TransformKind::Similarity,
        &(r * s),
        &Vector3::new(-5.0, 2.0, 100.0),
    );
    let moved = truth.apply_to_mesh(&m).unwrap();
    let fit = umeyama(m.positions(), moved.positions()).unwrap();
    assert!(
        max_abs_diff(&fit.matrix, &truth.matrix) < 1e-9,
        "{}",
        fit.matrix
    );
    assert!((fit.scale.unwrap() - s).abs() < 1e-12);
}

#[test]
fn landmark_sets_pair_by_id_and_report_fre_tre() {
    let src = mandible_landmarks();
    let truth = Transform::from_parts(
        TransformKind::Similarity,
        &(rot([0.0, 0.0, 1.0], 0.4) * 0.9),
        &Vector3::new(3.0, 4.0, 5.0),
    );
    let mut dst = map_landmarks(&src, |p| truth.apply_point(p));
    // Drop one target landmark: it is simply not paired.
    dst.landmarks.retain(|l| l.id != "10R");
    let c = correspondences(&src, &dst, None, 3).unwrap();
    assert_eq!(c.ids.len(), src.len() - 1);
    let ids = ["1", "2", "3", "7L", "7R"];
    let sub = correspondences(&src, &dst, Some(&ids), 3).unwrap();
    let fit = umeyama(&sub.source, &sub.target).unwrap();
    let used: Vec<String> = ids.iter().map(|s| s.to_string()).collect();
    let (fre, tre) = landmark_errors(&fit, &src, &dst, &used);
    assert_eq!(fre.ids.len(), 5);
    assert_eq!(tre.ids.len(), src.len() - 1 - 5);
    assert!(fre.rms < 1e-9 && tre.rms < 1e-9);
    // Missing requested ids are listed.
    let err = correspondences(&src, &dst, Some(&["1", "10R", "99"]), 3).unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.contains("source [99]") && msg.contains("target [10R, 99]"),
        "{msg}"
    );
}

#[test]
fn frame_mismatch_is_refused() {
    let mut a = mandible_landmarks();
    let mut b = a.clone();
    a.frame = Some(gnathos_mesh::Frame::Ras);
    b.frame = Some(gnathos_mesh::Frame::Lps);
    assert!(correspondences(&a, &b, None, 3).is_err());
}
