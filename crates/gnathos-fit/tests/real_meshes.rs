//! Real mandibles (`../shared/data/real`, skipped when absent): signed distances against brute
//! force + winding number, ICP recovering a known pose, and a Sapien → Mauer similarity + ICP
//! comparison (numbers printed for the record, sanity-checked only).
mod common;
use common::*;
use gnathos_fit::{
    compare_meshes, correspondences, icp, landmark_errors, umeyama, CompareOptions, IcpOptions,
    SignedDistanceField, Transform, TransformKind,
};
use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_mesh::{LandmarkSet, TriMesh};
use std::path::{Path, PathBuf};

fn data_dir() -> Option<PathBuf> {
    let d = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/real"
    ))
    .to_path_buf();
    if d.is_dir() {
        Some(d)
    } else {
        eprintln!("SKIP: real mesh folder {} not found", d.display());
        None
    }
}

/// Minimal OFF reader (triangles only) so this crate's tests need no I/O crate.
fn read_off(path: &Path) -> TriMesh {
    let text = std::fs::read_to_string(path).unwrap();
    let mut tok = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .flat_map(|l| l.split_whitespace());
    assert_eq!(tok.next(), Some("OFF"));
    let nv: usize = tok.next().unwrap().parse().unwrap();
    let nf: usize = tok.next().unwrap().parse().unwrap();
    let _ne = tok.next();
    let mut v = Vec::with_capacity(nv);
    for _ in 0..nv {
        let mut c = [0.0; 3];
        for x in &mut c {
            *x = tok.next().unwrap().parse().unwrap();
        }
        v.push(c);
    }
    let mut f = Vec::with_capacity(nf);
    for _ in 0..nf {
        assert_eq!(tok.next(), Some("3"));
        let mut c = [0u32; 3];
        for x in &mut c {
            *x = tok.next().unwrap().parse().unwrap();
        }
        f.push(c);
    }
    TriMesh::from_arrays(&v, &f).unwrap()
}

fn jaw(dir: &Path, name: &str) -> (TriMesh, LandmarkSet) {
    let m = read_off(&dir.join(format!("PROJ2020_jaws/{name}.off")));
    let ids =
        std::fs::read_to_string(dir.join(format!("PROJ2020_jaws/corres/{name}.vts"))).unwrap();
    let mut s = LandmarkSet::new();
    for (k, l) in ids.lines().filter(|l| !l.trim().is_empty()).enumerate() {
        let v: u32 = l.trim().parse().unwrap();
        s.push(format!("c{}", k + 1), Some(m.position(v - 1)));
    }
    (m, s)
}

#[test]
fn signed_distance_on_a_real_jaw_matches_brute_force_and_winding_number() {
    let Some(dir) = data_dir() else { return };
    let (m, _) = jaw(&dir, "Sapien");
    let field = SignedDistanceField::new(&m);
    let normals = m.vertex_normals();
    let mut checked = 0;
    for v in (0..m.vertex_count() as u32).step_by(199) {
        for off in [-0.3, 0.3, 2.0] {
            let p = m.position(v) + normals[v as usize] * off;
            let q = field.query(&p).unwrap();
            let brute = m.bvh().closest_point_linear(&p, f64::INFINITY).unwrap();
            assert!((q.signed_distance.abs() - brute.distance).abs() < 1e-9);
            let w = winding_number(&m, &p);
            if (w - 0.5).abs() > 0.25 && q.closest.distance > 1e-6 {
                assert_eq!(
                    q.signed_distance < 0.0,
                    w > 0.5,
                    "vertex {v} offset {off}: w = {w}, d = {}",
                    q.signed_distance
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 50, "{checked}");
}

#[test]
fn icp_recovers_a_known_pose_of_a_real_jaw() {
    let Some(dir) = data_dir() else { return };
    let (m, _) = jaw(&dir, "Sapien");
    let truth = Transform::from_parts(
        TransformKind::Rigid,
        &rot([0.3, 0.2, 1.0], 0.5),
        &Vector3::new(5.0, -3.0, 8.0),
    );
    let target = truth.apply_to_mesh(&m).unwrap();
    let start = Transform::from_parts(
        TransformKind::Rigid,
        &rot([1.0, 0.0, 0.3], 3f64.to_radians()),
        &Vector3::new(1.0, 1.0, -1.0),
    )
    .compose(&truth);
    let res = icp(&m, &target, &start, &IcpOptions::default()).unwrap();
    let worst = m
        .positions()
        .iter()
        .map(|p| (res.transform.apply_point(p) - truth.apply_point(p)).norm())
        .fold(0.0, f64::max);
    eprintln!(
        "real ICP: {} iterations, converged {}, worst vertex error {worst:.2e} mm",
        res.iterations, res.converged
    );
    assert!(worst < 1e-4, "worst {worst} mm");
}

#[test]
fn sapien_to_mauer_similarity_then_icp() {
    let Some(dir) = data_dir() else { return };
    let (a, la) = jaw(&dir, "Sapien");
    let (b, lb) = jaw(&dir, "Mauer");
    let c = correspondences(&la, &lb, None, 3).unwrap();
    let sim = umeyama(&c.source, &c.target).unwrap();
    let (fre, _) = landmark_errors(&sim, &la, &lb, &c.ids);
    let scaled = sim.apply_to_mesh(&a).unwrap();
    let before = compare_meshes(&scaled, &b, &CompareOptions::default());
    // ICP refines rigidly from the similarity pose (scale kept).
    let res = icp(&scaled, &b, &Transform::identity(), &IcpOptions::default()).unwrap();
    let after_mesh = res.transform.apply_to_mesh(&scaled).unwrap();
    let after = compare_meshes(&after_mesh, &b, &CompareOptions::default());
    let fre_after = landmark_errors(&res.transform.compose(&sim), &la, &lb, &c.ids).0;
    eprintln!(
        "Sapien→Mauer: scale {:.4}, landmark RMS {:.2} mm → {:.2} mm after ICP ({} its); a→b mean {:.2} sd {:.2} rms {:.2} max {:.2} p95 {:.2} within3 {:.1}% → mean {:.2} sd {:.2} rms {:.2} max {:.2} within3 {:.1}%; hausdorff {:.2} → {:.2}",
        sim.scale.unwrap(), fre.rms, fre_after.rms, res.iterations,
        before.a_to_b.stats.mean, before.a_to_b.stats.sd, before.a_to_b.stats.rms, before.a_to_b.stats.max, before.a_to_b.stats.p95, before.a_to_b.stats.within_tolerance,
        after.a_to_b.stats.mean, after.a_to_b.stats.sd, after.a_to_b.stats.rms, after.a_to_b.stats.max, after.a_to_b.stats.within_tolerance,
        before.hausdorff, after.hausdorff
    );
    assert!(after.a_to_b.stats.rms <= before.a_to_b.stats.rms + 1e-9);
    assert!(fre.rms > 0.0 && fre.rms < 20.0);
    // Brute-force check of a subset of the a→b values.
    for v in (0..after_mesh.vertex_count()).step_by(97) {
        let p: Point3<f64> = after_mesh.positions()[v];
        let brute = b.bvh().closest_point_linear(&p, f64::INFINITY).unwrap();
        assert!((after.a_to_b.values[v].abs() - brute.distance).abs() < 1e-9);
    }
}
