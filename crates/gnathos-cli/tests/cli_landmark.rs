//! End-to-end test of `gnathos landmark`: templates are a synthetic class of one seed, the target
//! a mandible of another seed moved by a known rigid motion; the placed landmarks are compared
//! with the generator's exact truth moved by the same motion (independent of the engine).
//! Tolerances in mm next to each check.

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

fn synth(dir: &Path, seed: &str, specimens: &str, vertices: &str) {
    let (ok, _, err) = gnathos(&[
        "synth",
        "--out",
        s(dir),
        "--seed",
        seed,
        "--specimens",
        specimens,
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

#[test]
fn landmark_places_paper31_on_a_moved_synthetic_mandible_near_its_truth() {
    let dir = tempfile::tempdir().expect("tempdir");
    let templates = dir.path().join("templates");
    let target = dir.path().join("target");
    synth(&templates, "1", "3", "6000");
    synth(&target, "2", "1", "12000");

    // Move the target far from the templates' pose: rotation by 1.9 rad and a shift.
    let motion = |p: Point3<f64>| {
        Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::new(0.2, 0.9, -0.4)), 1.9) * p
            + Vector3::new(-80.0, 35.0, 150.0)
    };
    let mut mesh = gnathos_io::read_mesh(&target.join("meshes/S1.ply"))
        .expect("read target")
        .mesh;
    mesh.map_positions(motion).expect("move");
    let moved = dir.path().join("moved.stl");
    gnathos_io::write_mesh(&moved, &mesh, &gnathos_io::WriteOptions::default()).expect("write");
    let truth = read_landmarks(&target.join("landmarks/S1.truth.json")).expect("truth");
    let truth = &truth[0].set;

    let out = dir.path().join("moved.fcsv");
    let (ok, stdout, err) = gnathos(&[
        "landmark",
        s(&moved),
        "--templates",
        s(&templates),
        "-o",
        s(&out),
        "--scheme",
        "paper31",
        "--declare-frame",
        "RAS",
        "--json",
    ]);
    assert!(ok, "landmark failed:\n{err}");
    let report: Value = serde_json::from_str(&stdout).expect("JSON summary");
    assert_eq!(report["templates"].as_array().expect("templates").len(), 3);
    assert_eq!(report["landmarks"].as_array().expect("landmarks").len(), 31);

    // The written file, against the moved truth.
    let placed = read_landmarks(&out).expect("read output");
    let placed = &placed[0].set;
    let mut errors = Vec::new();
    for l in &truth.landmarks {
        let want = motion(l.position.expect("truth placed"));
        let got = placed.position(&l.id).expect("every paper31 id placed");
        errors.push((l.id.clone(), (got - want).norm()));
    }
    let mean = errors.iter().map(|e| e.1).sum::<f64>() / errors.len() as f64;
    let worst = errors.iter().map(|e| e.1).fold(0.0, f64::max);
    // Measured 1.2 mm mean / 8.6 mm max on 20k-vertex targets with 4 templates (docs/landmarks.md);
    // smaller meshes and 3 templates here: mean within 2.5 mm, every landmark within 12 mm.
    assert!(mean < 2.5, "mean error {mean:.2} mm: {errors:?}");
    assert!(worst < 12.0, "worst error {worst:.2} mm: {errors:?}");
    // Sides: the rigid motion is proper, so left stays left.
    let l = placed.position("8L").expect("8L");
    let r = placed.position("8R").expect("8R");
    assert!(
        (l - motion(truth.position("8L").expect("8L"))).norm()
            < (r - motion(truth.position("8L").expect("8L"))).norm(),
        "8L placed nearer the right condyle"
    );

    // The provenance sidecar: method, the three templates, spread per landmark.
    let side: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("moved.fcsv.provenance.json")).expect("sidecar"),
    )
    .expect("sidecar JSON");
    assert!(side["method"].as_str().expect("method").contains("CPD"));
    assert_eq!(side["templates"].as_array().expect("templates").len(), 3);
    let marks = side["landmarks"].as_array().expect("landmarks");
    assert_eq!(marks.len(), 31);
    assert!(marks.iter().all(|m| m["spread"]
        .as_f64()
        .is_some_and(|v| v.is_finite() && v >= 0.0)));
}

#[test]
fn landmark_refuses_a_folder_without_templates() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("notes.txt"), "nothing here").expect("write");
    let (ok, _, err) = gnathos(&[
        "landmark",
        "missing.ply",
        "--templates",
        s(dir.path()),
        "-o",
        s(&dir.path().join("out.json")),
    ]);
    assert!(!ok);
    assert!(err.contains("no template meshes"), "{err}");
    assert!(!dir.path().join("out.json").exists());
}
