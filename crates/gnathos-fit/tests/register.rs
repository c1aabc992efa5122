//! Landmark registration FRE/TRE, and agreement of Kabsch, the chin-axis protocol and ICP on
//! exact rigid data (1e-9 mm for the closed forms, 1e-6 mm for ICP).
mod common;
use common::*;
use gnathos_fit::{
    chin_axis_registration, icp, register_landmarks, ChinAxisOptions, IcpOptions, LandmarkFit,
    Transform, TransformKind,
};
use gnathos_mesh::nalgebra::{Point3, Vector3};

#[test]
fn fre_and_tre_split_and_values() {
    let src = mandible_landmarks();
    // Target: exact rigid motion, but landmark 10L displaced by a known 2 mm.
    let pose = Transform::from_parts(
        TransformKind::Rigid,
        &rot([0.0, 1.0, 0.0], 0.4),
        &Vector3::new(1.0, 2.0, 3.0),
    );
    let mut dst = map_landmarks(&src, |p| pose.apply_point(p));
    let i = dst.landmarks.iter().position(|l| l.id == "10L").unwrap();
    dst.landmarks[i].position = dst.landmarks[i]
        .position
        .map(|p| p + Vector3::new(0.0, 2.0, 0.0));
    let ids = ["1", "2", "3", "7L", "7R"];
    let reg = register_landmarks(&src, &dst, Some(&ids), LandmarkFit::Rigid).unwrap();
    assert!(reg.fre.rms < 1e-9);
    assert_eq!(reg.fre.ids, ids.map(String::from).to_vec());
    let k = reg.tre.ids.iter().position(|id| id == "10L").unwrap();
    assert!((reg.tre.distances[k] - 2.0).abs() < 1e-9);
    let n = reg.tre.ids.len() as f64;
    assert!((reg.tre.rms - (4.0 / n).sqrt()).abs() < 1e-9);
}

#[test]
fn kabsch_chin_axis_and_icp_agree_on_exact_rigid_data() {
    let mesh = bumpy(40.0, 3);
    // Landmarks on the mesh surface: chosen vertices, named like the paper's.
    let pick = |v: u32| Some(mesh.position(v));
    let mut lm = gnathos_mesh::LandmarkSet::new();
    let n = mesh.vertex_count() as u32;
    for (k, id) in ["1", "2", "3", "7L", "7R", "9L", "9R", "13L", "13R"]
        .iter()
        .enumerate()
    {
        lm.push(*id, pick((k as u32 * 977 + 13) % n));
    }
    let pose = Transform::from_parts(
        TransformKind::Rigid,
        &rot([0.5, -0.2, 1.0], 1.3),
        &Vector3::new(-8.0, 4.0, 30.0),
    );
    let target_mesh = pose.apply_to_mesh(&mesh).unwrap();
    let target_lm = pose.apply_landmarks(&lm);
    let k = register_landmarks(&lm, &target_lm, None, LandmarkFit::Rigid).unwrap();
    let c = chin_axis_registration(&lm, &target_lm, &ChinAxisOptions::default()).unwrap();
    assert!(max_abs_diff(&k.transform.matrix, &pose.matrix) < 1e-9);
    assert!(max_abs_diff(&c.transform.matrix, &pose.matrix) < 1e-9);
    assert!(c.angle.abs() < 1e-9);
    // ICP started from the chin-axis pose stays there.
    let i = icp(&mesh, &target_mesh, &c.transform, &IcpOptions::default()).unwrap();
    let worst = mesh
        .positions()
        .iter()
        .map(|p: &Point3<f64>| (i.transform.apply_point(p) - pose.apply_point(p)).norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "{worst}");
}
