//! End-to-end test of `gnathos transfer-landmarks` (the engine of `gnathos landmark` with one
//! template): the template is a synthetic mandible of one seed, the target a mandible of another
//! seed moved by a known rigid motion; the placed landmarks are compared with the generator's
//! exact truth moved by the same motion (independent of the engine). The old flags (`--out`,
//! `--samples`, `--no-affine`) and JSON keys keep working. Tolerances in mm next to each check.

use std::path::Path;
use std::process::Command;

use gnathos_io::landmarks::read_landmarks;
use gnathos_mesh::nalgebra::{Point3, Rotation3, Unit, Vector3};
use serde_json::Value;

fn gnathos(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gnathos"))
        .args(args)
        .output()
        .expect("run gnathos");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn synth(dir: &Path, seed: &str, vertices: &str) {
    let (ok, _, err) = gnathos(&[
        "synth",
        "--out",
        s(dir),
        "--seed",
        seed,
        "--specimens",
        "1",
        "--observers",
        "1",
        "--sessions",
        "1",
        "--vertices",
        vertices,
        "--quiet",
    ]);
    assert!(ok, "synth failed: {err}");
}

/// Mean and largest distance of the placed landmarks in `out` from the moved truth.
fn errors(
    out: &Path,
    truth: &gnathos_mesh::LandmarkSet,
    motion: impl Fn(Point3<f64>) -> Point3<f64>,
) -> (f64, f64) {
    let placed = read_landmarks(out).expect("read output");
    let placed = &placed[0].set;
    let mut e = Vec::new();
    for l in &truth.landmarks {
        let want = motion(l.position.expect("truth placed"));
        let got = placed.position(&l.id).expect("every template id placed");
        e.push((got - want).norm());
    }
    (
        e.iter().sum::<f64>() / e.len() as f64,
        e.iter().copied().fold(0.0, f64::max),
    )
}

#[test]
fn transfer_places_the_template_landmarks_on_a_moved_mandible_of_another_seed() {
    let dir = tempfile::tempdir().expect("tempdir");
    let template = dir.path().join("template");
    let target = dir.path().join("target");
    synth(&template, "1", "6000");
    synth(&target, "2", "12000");

    // The target far from the template's pose: the old engine needed PCA starts for this.
    let motion = |p: Point3<f64>| {
        Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(0.3, -0.8, 0.5)), 2.4) * p
            + Vector3::new(60.0, -20.0, 90.0)
    };
    let mut mesh = gnathos_io::read_mesh(&target.join("meshes/S1.ply"))
        .expect("read target")
        .mesh;
    mesh.map_positions(motion).expect("move");
    let moved = dir.path().join("moved.off");
    gnathos_io::write_mesh(&moved, &mesh, &gnathos_io::WriteOptions::default()).expect("write");
    let truth = read_landmarks(&target.join("landmarks/S1.truth.json")).expect("truth");
    let truth = &truth[0].set;
    let tm = template.join("meshes/S1.ply");
    let tl = template.join("landmarks/S1.truth.json");

    let out = dir.path().join("moved.mrk.json");
    let (ok, stdout, err) = gnathos(&[
        "transfer-landmarks",
        "--template-mesh",
        s(&tm),
        "--template-landmarks",
        s(&tl),
        "--mesh",
        s(&moved),
        "--out",
        s(&out),
        "--name",
        "moved",
        "--declare-frame",
        "RAS",
        "--json",
    ]);
    assert!(ok, "transfer-landmarks failed:\n{err}");
    let report: Value = serde_json::from_str(&stdout).expect("JSON report");
    // Every key the previous engine printed is still there.
    for key in [
        "template_mesh",
        "mesh",
        "output",
        "similarity_scale",
        "similarity_rms",
        "final_rms",
        "chosen_hypothesis",
        "runner_up_ratio",
        "residual_rms",
        "residual_max",
        "superior_in_target",
        "side_check",
        "target_from_template",
        "landmarks",
    ] {
        assert!(
            report.get(key).is_some(),
            "JSON key {key} missing: {report}"
        );
    }
    assert_eq!(report["landmarks"].as_array().expect("landmarks").len(), 31);
    assert_eq!(report["side_check"]["verdict"], "consistent");
    // Same-size class: the similarity's scale is near 1 (the generator's size varies a few %).
    let scale = report["similarity_scale"].as_f64().expect("scale");
    assert!((scale - 1.0).abs() < 0.15, "scale {scale}");
    // The template's +z (superior) mapped into the target is the motion's image of +z.
    let up: Vec<f64> = report["superior_in_target"]
        .as_array()
        .expect("up")
        .iter()
        .map(|v| v.as_f64().expect("number"))
        .collect();
    let want_up = motion(Point3::new(0.0, 0.0, 1.0)) - motion(Point3::origin());
    let cos = (up[0] * want_up.x + up[1] * want_up.y + up[2] * want_up.z) / want_up.norm();
    assert!(cos > 0.99, "superior axis off by acos({cos})");

    // Against the generator's truth: measured 1.3 mm mean / 4.7 mm max (6k-vertex template,
    // 12k target, one template); tolerances 2 mm mean, 8 mm max.
    let (mean, worst) = errors(&out, truth, motion);
    assert!(mean < 2.0, "mean error {mean:.2} mm");
    assert!(worst < 8.0, "worst error {worst:.2} mm");
    let side: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("moved.mrk.json.provenance.json"))
            .expect("provenance sidecar"),
    )
    .expect("sidecar JSON");
    assert!(side["method"].as_str().expect("method").contains("CPD"));
    assert_eq!(side["command"], "transfer-landmarks");

    // The old flags: --no-affine (similarity only now) and --samples still parse and run; the
    // similarity alone is measurably worse than with the deformation (measured 3.0 vs 1.3 mm).
    let rigid = dir.path().join("rigid.json");
    let (ok, stdout, err) = gnathos(&[
        "transfer-landmarks",
        "--template-mesh",
        s(&tm),
        "--template-landmarks",
        s(&tl),
        "--mesh",
        s(&moved),
        "-o",
        s(&rigid),
        "--no-affine",
        "--samples",
        "2000",
        "--json",
    ]);
    assert!(ok, "--no-affine failed:\n{err}");
    let r: Value = serde_json::from_str(&stdout).expect("JSON");
    assert_eq!(r["deformed"], false);
    let (rigid_mean, _) = errors(&rigid, truth, motion);
    assert!(rigid_mean < 5.0, "similarity-only mean {rigid_mean:.2} mm");
    assert!(
        mean < rigid_mean,
        "deformation did not help: {mean:.2} vs {rigid_mean:.2} mm"
    );
}

#[test]
fn transfer_onto_a_rigidly_moved_copy_of_the_template_recovers_its_landmarks() {
    let dir = tempfile::tempdir().expect("tempdir");
    let template = dir.path().join("template");
    synth(&template, "3", "6000");
    let motion = |p: Point3<f64>| {
        Rotation3::from_axis_angle(&Vector3::z_axis(), 0.3) * p + Vector3::new(2.0, 1.0, -4.0)
    };
    let tm = template.join("meshes/S1.ply");
    let mut mesh = gnathos_io::read_mesh(&tm).expect("read").mesh;
    mesh.map_positions(motion).expect("move");
    let moved = dir.path().join("moved.ply");
    gnathos_io::write_mesh(&moved, &mesh, &gnathos_io::WriteOptions::default()).expect("write");
    let truth = read_landmarks(&template.join("landmarks/S1.truth.json")).expect("truth");
    let out = dir.path().join("moved.json");
    let (ok, _, err) = gnathos(&[
        "transfer-landmarks",
        "--template-mesh",
        s(&tm),
        "--template-landmarks",
        s(&template.join("landmarks/S1.truth.json")),
        "--mesh",
        s(&moved),
        "-o",
        s(&out),
    ]);
    assert!(ok, "{err}");
    // Template = target up to a rigid motion: each landmark lands within a millimetre (the
    // surfaces coincide after the similarity, so the engine does not deform: measured 0.01 mm;
    // with CPD between the two samplings it was 0.55 mean / 1.42 mm max).
    let (mean, worst) = errors(&out, &truth[0].set, motion);
    assert!(worst < 1.0, "worst {worst:.2} mm (mean {mean:.2})");
}
