//! End-to-end tests of `gnathos compare | scale | register | apply | validate`, running the built
//! binary. Truth is analytic (concentric spheres), or a known transform applied in the test
//! (the binary must recover it). Tolerances are stated in mm next to each check.

use std::path::{Path, PathBuf};
use std::process::Command;

use gnathos_mesh::nalgebra::{Matrix3, Point3, Rotation3, Vector3};
use gnathos_mesh::TriMesh;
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

fn ok_json(args: &[&str]) -> Value {
    let (ok, out, err) = gnathos(args);
    assert!(ok, "gnathos {args:?} failed:\n{err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("not JSON ({e}):\n{out}"))
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// Icosphere of radius `r` about `c`, `levels` subdivisions (outward CCW winding).
fn icosphere(r: f64, c: Point3<f64>, levels: u32) -> TriMesh {
    gnathos_mesh::shapes::icosphere(r, c, levels).expect("icosphere")
}

/// A smooth, asymmetric closed surface (a bent ellipsoid) so landmark fits are well posed.
fn blob() -> TriMesh {
    let mut m = icosphere(1.0, Point3::origin(), 3);
    m.map_positions(|p| {
        Point3::new(
            30.0 * p.x + 4.0 * p.z * p.z,
            40.0 * p.y,
            25.0 * p.z + 3.0 * p.x,
        )
    })
    .expect("blob");
    m
}

const IDS: [(&str, [f64; 3]); 9] = [
    ("1", [0.1, -0.2, -1.0]),
    ("2", [0.0, 0.6, -0.8]),
    ("3", [0.2, 1.0, 0.1]),
    ("7L", [1.0, 0.1, 0.2]),
    ("7R", [-1.0, 0.2, -0.1]),
    ("13L", [0.7, 0.2, 0.7]),
    ("13R", [-0.6, -0.3, 0.7]),
    ("4L", [0.3, -0.9, 0.3]),
    ("4R", [-0.4, -0.8, -0.4]),
];

/// Landmark vertex indices on the icosphere-based blob: the vertex nearest each direction.
fn landmark_vertices(levels: u32) -> Vec<(&'static str, u32)> {
    let unit = icosphere(1.0, Point3::origin(), levels);
    IDS.iter()
        .map(|(id, d)| {
            let d = Vector3::new(d[0], d[1], d[2]).normalize();
            let (i, _) = unit
                .positions()
                .iter()
                .enumerate()
                .map(|(i, p)| (i, (p.coords - d).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("vertices");
            (*id, i as u32)
        })
        .collect()
}

fn write_landmarks(path: &Path, mesh: &TriMesh, verts: &[(&str, u32)]) {
    let marks: Vec<Value> = verts
        .iter()
        .map(|(id, v)| {
            let p = mesh.position(*v);
            serde_json::json!({"id": id, "position": [p.x, p.y, p.z]})
        })
        .collect();
    let j = serde_json::json!({"format": "gnathos-landmarks", "frame": "RAS", "units": "mm", "landmarks": marks});
    std::fs::write(path, serde_json::to_string_pretty(&j).expect("json")).expect("write");
}

fn write_mesh(path: &Path, mesh: &TriMesh) {
    gnathos_io::write_mesh(path, mesh, &gnathos_io::WriteOptions::default()).expect("write mesh");
}

fn read_mesh(path: &Path) -> TriMesh {
    gnathos_io::read_mesh(path).expect("read mesh").mesh
}

fn max_vertex_gap(a: &TriMesh, b: &TriMesh) -> f64 {
    assert_eq!(a.vertex_count(), b.vertex_count());
    a.positions()
        .iter()
        .zip(b.positions())
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}

fn moved(mesh: &TriMesh, f: impl Fn(Point3<f64>) -> Point3<f64>) -> TriMesh {
    let mut m = mesh.clone();
    m.map_positions(f).expect("map");
    m
}

fn known_rotation() -> Rotation3<f64> {
    Rotation3::from_axis_angle(
        &gnathos_mesh::nalgebra::Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8)),
        0.7,
    )
}

#[test]
fn compare_of_a_mesh_with_itself_is_all_zeros() {
    let dir = tempfile::tempdir().expect("tmp");
    let a = dir.path().join("a.ply");
    write_mesh(&a, &blob());
    let j = ok_json(&["compare", s(&a), s(&a), "--json"]);
    for side in ["a_to_b", "b_to_a"] {
        for key in [
            "mean",
            "sd",
            "rms",
            "max",
            "p50",
            "p90",
            "p95",
            "area_weighted_mean",
        ] {
            let v = j[side][key].as_f64().expect(key);
            // A vertex is its own closest point: 0 up to rounding (1e-9 mm).
            assert!(v.abs() < 1e-9, "{side}.{key} = {v}");
        }
        assert_eq!(j[side]["within_tolerance"].as_f64(), Some(100.0));
    }
    assert!(j["hausdorff"].as_f64().expect("hausdorff") < 1e-9);
}

#[test]
fn compare_of_concentric_spheres_one_millimetre_apart() {
    let dir = tempfile::tempdir().expect("tmp");
    let c = Point3::new(5.0, -3.0, 2.0);
    let levels = 4;
    let (a, b) = (dir.path().join("r10.ply"), dir.path().join("r11.ply"));
    write_mesh(&a, &icosphere(10.0, c, levels));
    write_mesh(&b, &icosphere(11.0, c, levels));
    let colored = dir.path().join("map.ply");
    let csv = dir.path().join("d.csv");
    let j = ok_json(&[
        "compare",
        s(&a),
        s(&b),
        "--json",
        "--tolerance",
        "1.05",
        "--colored",
        s(&colored),
        "--csv",
        s(&csv),
    ]);
    // Faceting: a flat triangle of a radius-R icosphere lies at most R(1 − cos θ) inside the
    // sphere, θ = angle from a face's vertices to its centre (< 0.045 rad at 4 levels, one
    // edge spans ≈ 1.107/16 rad): 11 · (1 − cos 0.045) ≈ 0.011 mm. Tolerance 0.02 mm.
    let tol = 0.02;
    let ab = &j["a_to_b"];
    let ba = &j["b_to_a"];
    for (name, d) in [("a_to_b", ab), ("b_to_a", ba)] {
        let mean = d["mean"].as_f64().expect("mean");
        assert!((mean - 1.0).abs() < tol, "{name} mean {mean}");
        assert!((d["rms"].as_f64().expect("rms") - 1.0).abs() < tol);
        assert!((d["max"].as_f64().expect("max") - 1.0).abs() < tol);
        assert!(d["sd"].as_f64().expect("sd") < tol);
        assert_eq!(d["within_tolerance"].as_f64(), Some(100.0));
    }
    // Sign: the small sphere is inside the large one (negative), the large outside (positive).
    assert!((ab["signed_mean"].as_f64().expect("s") + 1.0).abs() < tol);
    assert!((ba["signed_mean"].as_f64().expect("s") - 1.0).abs() < tol);
    assert!((j["hausdorff"].as_f64().expect("h") - 1.0).abs() < tol);
    // Outputs: coloured PLY with the distance scalar, colour bar, CSV.
    let m = read_mesh(&colored);
    let dist = m.scalar("distance").expect("distance scalar");
    assert!(dist.iter().all(|d| (d + 1.0).abs() < tol));
    assert!(m.colors().is_some());
    let bar = std::fs::read_to_string(dir.path().join("map.colorbar.svg")).expect("colour bar");
    assert!(bar.contains("<svg"));
    let text = std::fs::read_to_string(&csv).expect("csv");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("vertex,x,y,z,distance"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), m.vertex_count());
    for row in rows.iter().take(50) {
        let f: Vec<f64> = row.split(',').map(|x| x.parse().expect("number")).collect();
        let r = ((f[1] - c.x).powi(2) + (f[2] - c.y).powi(2) + (f[3] - c.z).powi(2)).sqrt();
        assert!(
            (r - 10.0).abs() < 1e-9,
            "CSV vertex not on the radius-10 sphere"
        );
        assert!((f[4] + 1.0).abs() < tol);
    }
    // Unsigned and a .glb map.
    let glb = dir.path().join("map.glb");
    let j = ok_json(&[
        "compare",
        s(&a),
        s(&b),
        "--json",
        "--unsigned",
        "--colored",
        s(&glb),
    ]);
    assert!((j["a_to_b"]["signed_mean"].as_f64().expect("s") - 1.0).abs() < tol);
    assert_eq!(&std::fs::read(&glb).expect("glb")[..4], b"glTF");
}

#[test]
fn scale_recovers_a_known_similarity_and_uniform_factor() {
    let dir = tempfile::tempdir().expect("tmp");
    let src = blob();
    let verts = landmark_vertices(3);
    let (sm, sl) = (dir.path().join("src.ply"), dir.path().join("src.json"));
    write_mesh(&sm, &src);
    write_landmarks(&sl, &src, &verts);
    // Target: the source under a known similarity x -> 1.2 R x + t.
    let r = known_rotation();
    let t = Vector3::new(12.0, -7.0, 30.0);
    let sim = |p: Point3<f64>| Point3::from(r * p.coords * 1.2 + t);
    let tgt = moved(&src, sim);
    let (tm, tl) = (dir.path().join("tgt.ply"), dir.path().join("tgt.json"));
    write_mesh(&tm, &tgt);
    write_landmarks(&tl, &tgt, &verts);
    let out = dir.path().join("out.ply");
    let tf = dir.path().join("t.json");
    for method in ["similarity", "affine", "tps"] {
        let j = ok_json(&[
            "scale",
            s(&sm),
            "--source-landmarks",
            s(&sl),
            "--method",
            method,
            "--target-landmarks",
            s(&tl),
            "-o",
            s(&out),
            "--transform",
            s(&tf),
            "--json",
        ]);
        // Exact landmarks under an exact similarity: every fit is that similarity (TPS: its
        // affine part, zero bending), so every vertex lands on the target's (1e-6 mm).
        let gap = max_vertex_gap(&read_mesh(&out), &tgt);
        assert!(gap < 1e-6, "{method}: vertex gap {gap} mm");
        assert!(j["landmark_rms"].as_f64().expect("rms") < 1e-6);
        if method == "similarity" {
            assert!((j["scale"].as_f64().expect("scale") - 1.2).abs() < 1e-9);
            let m = &j["transform"]["matrix"];
            let rs = r.matrix() * 1.2;
            for i in 0..3 {
                for k in 0..3 {
                    assert!((m[i][k].as_f64().expect("m") - rs[(i, k)]).abs() < 1e-9);
                }
                assert!((m[i][3].as_f64().expect("m") - t[i]).abs() < 1e-7);
            }
        }
    }
    // Uniform with geodesic reference lengths measured on both meshes: geodesics scale with
    // the similarity, so the factor is 1.2 (exact geodesics, 1e-6), applied about the source
    // landmark centroid with the source pose kept.
    let j = ok_json(&[
        "scale",
        s(&sm),
        "--source-landmarks",
        s(&sl),
        "--method",
        "uniform",
        "--target-landmarks",
        s(&tl),
        "--target-mesh",
        s(&tm),
        "-o",
        s(&out),
        "--json",
    ]);
    let f = j["scale"].as_f64().expect("scale");
    assert!((f - 1.2).abs() < 1e-6, "uniform factor {f}");
    let r0 = j["source_reference"].as_f64().expect("r0");
    let r1 = j["target_reference"].as_f64().expect("r1");
    assert!((r1 / r0 - 1.2).abs() < 1e-6);
    let c: Vector3<f64> = verts
        .iter()
        .map(|(_, v)| src.position(*v).coords)
        .sum::<Vector3<f64>>()
        / verts.len() as f64;
    let expect = moved(&src, |p| Point3::from(c + (p.coords - c) * f));
    assert!(max_vertex_gap(&read_mesh(&out), &expect) < 1e-9);
    // Uniform with a given length: factor = L / R_source.
    let j = ok_json(&[
        "scale",
        s(&sm),
        "--source-landmarks",
        s(&sl),
        "--method",
        "uniform",
        "--reference-length",
        &format!("{}", 2.0 * r0),
        "-o",
        s(&out),
        "--json",
    ]);
    assert!((j["scale"].as_f64().expect("scale") - 2.0).abs() < 1e-12);
    // Growth: equal factors along both directions on a similarity target → the map is a
    // uniform 1.2 scaling about the centroid (growth keeps the pose).
    let j = ok_json(&[
        "scale",
        s(&sm),
        "--source-landmarks",
        s(&sl),
        "--method",
        "growth",
        "--target-landmarks",
        s(&tl),
        "-o",
        s(&out),
        "--json",
    ]);
    let g = &j["growth"]["factors"];
    for k in 0..3 {
        assert!((g[k].as_f64().expect("factor") - 1.2).abs() < 1e-9);
    }
    let expect = moved(&src, |p| Point3::from(c + (p.coords - c) * 1.2));
    assert!(max_vertex_gap(&read_mesh(&out), &expect) < 1e-9);
    // Missing input is an error (exit 1) with a message naming what to give.
    let (ok, _, err) = gnathos(&[
        "scale",
        s(&sm),
        "--source-landmarks",
        s(&sl),
        "--method",
        "uniform",
        "-o",
        s(&out),
    ]);
    assert!(!ok && err.contains("--reference-length"), "{err}");
}

#[test]
fn register_recovers_a_known_rigid_motion() {
    let dir = tempfile::tempdir().expect("tmp");
    let src = blob();
    let verts = landmark_vertices(3);
    let (sm, sl) = (dir.path().join("src.ply"), dir.path().join("src.json"));
    write_mesh(&sm, &src);
    write_landmarks(&sl, &src, &verts);
    let r = known_rotation();
    let t = Vector3::new(-20.0, 5.0, 14.0);
    let tgt = moved(&src, |p| Point3::from(r * p.coords + t));
    let (tm, tl) = (dir.path().join("tgt.ply"), dir.path().join("tgt.json"));
    write_mesh(&tm, &tgt);
    write_landmarks(&tl, &tgt, &verts);
    let out = dir.path().join("out.ply");
    for (method, extra) in [
        ("kabsch", vec!["--landmarks", "1,2,3,7L,7R"]),
        ("chin-axis", vec![]),
        ("icp", vec!["--target-mesh", s(&tm)]),
    ] {
        let mut a = vec![
            "register",
            s(&sm),
            "--source-landmarks",
            s(&sl),
            "--target-landmarks",
            s(&tl),
            "--method",
            method,
            "-o",
            s(&out),
            "--json",
        ];
        a.extend(extra);
        let j = ok_json(&a);
        let gap = max_vertex_gap(&read_mesh(&out), &tgt);
        // Exact correspondences: the motion is recovered to rounding (1e-6 mm).
        assert!(gap < 1e-6, "{method}: vertex gap {gap}");
        assert!(j["fre"]["rms"].as_f64().expect("fre") < 1e-6);
        assert!(j["tre"]["rms"].as_f64().expect("tre") < 1e-6);
        let tre_ids = j["tre"]["ids"].as_array().expect("ids").len();
        let fre_ids = j["fre"]["ids"].as_array().expect("ids").len();
        assert_eq!(fre_ids + tre_ids, IDS.len(), "{method}");
        assert_eq!(fre_ids, 5, "{method}");
    }
    let (ok, _, err) = gnathos(&[
        "register",
        s(&sm),
        "--source-landmarks",
        s(&sl),
        "--target-landmarks",
        s(&tl),
        "--method",
        "icp",
        "-o",
        s(&out),
    ]);
    assert!(!ok && err.contains("--target-mesh"), "{err}");
}

fn transform_json(lin: &Matrix3<f64>, t: &Vector3<f64>, kind: &str) -> String {
    let rows: Vec<Vec<f64>> = (0..4)
        .map(|i| {
            if i == 3 {
                vec![0.0, 0.0, 0.0, 1.0]
            } else {
                vec![lin[(i, 0)], lin[(i, 1)], lin[(i, 2)], t[i]]
            }
        })
        .collect();
    serde_json::json!({"kind": kind, "matrix": rows}).to_string()
}

#[test]
fn apply_round_trips_a_transform_and_writes_a_glb_scene() {
    let dir = tempfile::tempdir().expect("tmp");
    let mandible = blob();
    let airway = icosphere(8.0, Point3::new(0.0, 10.0, 40.0), 2);
    let (mp, ap) = (
        dir.path().join("mandible.ply"),
        dir.path().join("airway.ply"),
    );
    write_mesh(&mp, &mandible);
    write_mesh(&ap, &airway);
    let r = *known_rotation().matrix() * 1.1;
    let t = Vector3::new(3.0, -4.0, 5.0);
    let fwd = dir.path().join("fwd.json");
    std::fs::write(&fwd, transform_json(&r, &t, "similarity")).expect("write");
    let inv_lin = r.try_inverse().expect("invertible");
    let inv = dir.path().join("inv.json");
    std::fs::write(
        &inv,
        transform_json(&inv_lin, &(-(inv_lin * t)), "similarity"),
    )
    .expect("write");
    let (d1, d2) = (dir.path().join("d1"), dir.path().join("d2"));
    let glb = dir.path().join("scene.glb");
    let j = ok_json(&[
        "apply",
        s(&fwd),
        s(&mp),
        s(&ap),
        "-o",
        s(&d1),
        "--glb-scene",
        s(&glb),
        "--json",
    ]);
    assert_eq!(j["meshes"].as_array().expect("meshes").len(), 2);
    let m1 = read_mesh(&d1.join("airway.ply"));
    let expect = moved(&airway, |p| Point3::from(r * p.coords + t));
    assert!(max_vertex_gap(&m1, &expect) < 1e-9);
    ok_json(&[
        "apply",
        s(&inv),
        s(&d1.join("mandible.ply")),
        s(&d1.join("airway.ply")),
        "-o",
        s(&d2),
        "--json",
    ]);
    // Forward then inverse: back to the input (1e-9 mm).
    assert!(max_vertex_gap(&read_mesh(&d2.join("mandible.ply")), &mandible) < 1e-9);
    assert!(max_vertex_gap(&read_mesh(&d2.join("airway.ply")), &airway) < 1e-9);
    // GLB scene: named nodes, positions in metres (0.001 × mm; float32 storage, 1e-6 m).
    let bytes = std::fs::read(&glb).expect("glb");
    assert_eq!(&bytes[..4], b"glTF");
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.contains("\"mandible\"") && text.contains("\"airway\""));
    // The reader merges the scene's nodes in order: the mandible's vertices come first.
    let scene = read_mesh(&glb);
    assert_eq!(
        scene.vertex_count(),
        mandible.vertex_count() + airway.vertex_count()
    );
    let expect = moved(&mandible, |p| Point3::from((r * p.coords + t) * 0.001));
    let gap = expect
        .positions()
        .iter()
        .zip(scene.positions())
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max);
    assert!(gap < 1e-6, "GLB gap {gap} m");
}

fn synth_class(dir: &Path) -> PathBuf {
    let (ok, _, err) = gnathos(&[
        "synth",
        "--out",
        s(dir),
        "--specimens",
        "2",
        "--vertices",
        "3000",
        "--quiet",
    ]);
    assert!(ok, "synth failed: {err}");
    dir.join("study.toml")
}

#[test]
fn validate_on_a_tiny_synthetic_class_writes_the_tables() {
    let dir = tempfile::tempdir().expect("tmp");
    let study = synth_class(&dir.path().join("class"));
    let out = dir.path().join("val");
    let j = ok_json(&[
        "validate",
        s(&study),
        "--out",
        s(&out),
        "--landmarks",
        "truth",
        "--json",
    ]);
    let rows = j["rows"].as_array().expect("rows");
    assert_eq!(
        rows.len(),
        2 * 6,
        "2 ordered pairs × 6 methods (unscaled first)"
    );
    assert_eq!(rows[0]["method"], "unscaled");
    assert_eq!(j["registration"], "paper");
    let csv = std::fs::read_to_string(out.join("validation.csv")).expect("validation.csv");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    for col in [
        "source",
        "target",
        "method",
        "polygons",
        "vertices",
        "max",
        "mean",
        "sd",
        "rms",
        "within_tolerance",
        "fre",
        "tre",
        "scale_error_pct",
        "tre_loo",
    ] {
        assert!(header.contains(&col), "validation.csv lacks {col}");
    }
    assert_eq!(csv.lines().count(), 1 + 12);
    for r in rows {
        assert!(r["error"].is_null(), "row failed: {r}");
        let (mean, rms, max) = (
            r["mean"].as_f64().expect("mean"),
            r["rms"].as_f64().expect("rms"),
            r["max"].as_f64().expect("max"),
        );
        // Ordering of the statistics (mean ≤ rms ≤ max) and a plausible fit (RMS < 10 mm).
        assert!(
            mean <= rms + 1e-12 && rms <= max + 1e-12 && rms < 10.0,
            "{r}"
        );
        let w = r["within_tolerance"].as_f64().expect("within");
        assert!((0.0..=100.0).contains(&w));
        if r["method"] == "tps" {
            // TPS is landmark-exact, so the chin-axis FRE after it is ~0 (1e-6 mm).
            assert!(r["fre"].as_f64().expect("fre") < 1e-6, "{r}");
        }
        if r["method"] == "uniform" {
            assert!(
                r["scale_error_pct"].as_f64().is_some(),
                "parameters give a true scale"
            );
        }
    }
    let summary = std::fs::read_to_string(out.join("summary.csv")).expect("summary.csv");
    assert_eq!(summary.lines().count(), 1 + 6);
    let sj: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("json"))
            .expect("json");
    let best: Vec<&Value> = sj
        .as_array()
        .expect("array")
        .iter()
        .filter(|m| m["best"] == true)
        .collect();
    assert_eq!(best.len(), 1);
    let min_rms = sj
        .as_array()
        .expect("array")
        .iter()
        .map(|m| m["rms"].as_f64().expect("rms"))
        .fold(f64::INFINITY, f64::min);
    assert_eq!(best[0]["rms"].as_f64(), Some(min_rms));
    assert!(out.join("validation.json").exists());
}

/// Closest distance from `p` to triangle `abc` (Ericson, *Real-Time Collision Detection* §5.1.5).
fn point_triangle_distance(p: Point3<f64>, a: Point3<f64>, b: Point3<f64>, c: Point3<f64>) -> f64 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (p - a).norm();
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (p - b).norm();
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (p - (a + ab * (d1 / (d1 - d3)))).norm();
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (p - c).norm();
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (p - (a + ac * (d2 / (d2 - d6)))).norm();
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (p - (b + (c - b) * w)).norm();
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    (p - (a + ab * v + ac * w)).norm()
}

#[test]
fn real_jaws_register_by_correspondences_and_compare_against_brute_force() {
    let root = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/real"
    ));
    let jaws = root.join("PROJ2020_jaws");
    if !jaws.exists() {
        eprintln!(
            "SKIP: {} not found (real meshes not available)",
            jaws.display()
        );
        return;
    }
    let dir = tempfile::tempdir().expect("tmp");
    // Landmarks "v1".."v22" at the dataset's hand-picked corresponding vertices (1-based ids).
    let marks = |name: &str| -> (PathBuf, PathBuf, TriMesh) {
        let mesh_path = jaws.join(format!("{name}.off"));
        let mesh = read_mesh(&mesh_path);
        let text =
            std::fs::read_to_string(jaws.join("corres").join(format!("{name}.vts"))).expect("vts");
        let ids: Vec<String> = (1..=22).map(|i| format!("v{i}")).collect();
        let verts: Vec<(&str, u32)> = text
            .split_whitespace()
            .zip(&ids)
            .map(|(v, id)| (id.as_str(), v.parse::<u32>().expect("vertex id") - 1))
            .collect();
        assert_eq!(verts.len(), 22);
        let lp = dir.path().join(format!("{name}.json"));
        write_landmarks(&lp, &mesh, &verts);
        (mesh_path, lp, mesh)
    };
    let (am, al, _) = marks("Arago13");
    let (sm, sl, sapien) = marks("Sapien");
    let out = dir.path().join("arago_on_sapien.ply");
    let j = ok_json(&[
        "register",
        s(&am),
        "--source-landmarks",
        s(&al),
        "--target-landmarks",
        s(&sl),
        "--target-mesh",
        s(&sm),
        "--method",
        "kabsch",
        "-o",
        s(&out),
        "--json",
    ]);
    let fre = j["fre"]["rms"].as_f64().expect("fre");
    // Different individuals: a rigid fit on 22 landmarks leaves a few mm (sanity: 0.5–15 mm).
    assert!(fre > 0.5 && fre < 15.0, "FRE {fre}");
    assert_eq!(j["fre"]["ids"].as_array().expect("ids").len(), 22);
    let csv = dir.path().join("d.csv");
    let c = ok_json(&[
        "compare",
        s(&out),
        s(&sm),
        "--json",
        "--unsigned",
        "--csv",
        s(&csv),
    ]);
    let text = std::fs::read_to_string(&csv).expect("csv");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
        .collect();
    // Brute force over every triangle of Sapien for every 25th vertex: equal to 1e-9 mm.
    let tri: Vec<[Point3<f64>; 3]> = (0..sapien.face_count())
        .map(|f| sapien.triangle(f))
        .collect();
    for r in rows.iter().step_by(25) {
        let p = Point3::new(r[1], r[2], r[3]);
        let brute = tri
            .iter()
            .map(|t| point_triangle_distance(p, t[0], t[1], t[2]))
            .fold(f64::INFINITY, f64::min);
        assert!(
            (brute - r[4]).abs() < 1e-9,
            "vertex {}: BVH {} vs brute force {brute}",
            r[0],
            r[4]
        );
    }
    let all: Vec<f64> = rows.iter().map(|r| r[4]).collect();
    let mean = all.iter().sum::<f64>() / all.len() as f64;
    let max = all.iter().copied().fold(0.0, f64::max);
    assert!((c["a_to_b"]["mean"].as_f64().expect("mean") - mean).abs() < 1e-9);
    assert!((c["a_to_b"]["max"].as_f64().expect("max") - max).abs() < 1e-12);
    // Similarity scaling on the same 22 landmarks contains the rigid fit as a special case
    // (s = 1), so its least-squares landmark RMS can only be lower or equal.
    let scaled = dir.path().join("arago_scaled.ply");
    let sj = ok_json(&[
        "scale",
        s(&am),
        "--source-landmarks",
        s(&al),
        "--method",
        "similarity",
        "--target-landmarks",
        s(&sl),
        "-o",
        s(&scaled),
        "--json",
    ]);
    let sim_rms = sj["landmark_rms"].as_f64().expect("rms");
    assert!(
        sim_rms <= fre + 1e-9,
        "similarity RMS {sim_rms} > rigid FRE {fre}"
    );
    eprintln!(
        "similarity scale {:.4}, landmark RMS {sim_rms:.3} mm",
        sj["scale"].as_f64().unwrap_or(f64::NAN)
    );
    eprintln!("Arago13 -> Sapien (Kabsch on 22 correspondences): FRE {fre:.3} mm, mean {mean:.3} mm, max {max:.3} mm");
}

#[test]
fn validate_recovers_the_true_size_ratio_of_a_scaled_copy() {
    let dir = tempfile::tempdir().expect("tmp");
    let class = dir.path().join("class");
    synth_class(&class);
    // S1 and an exact copy of it scaled by 1.25 about the origin (size 1.25 in its parameters).
    let mesh = read_mesh(&class.join("meshes/S1.ply"));
    let big = moved(&mesh, |p| Point3::from(p.coords * 1.25));
    write_mesh(&class.join("meshes/Big.ply"), &big);
    let truth: Value = serde_json::from_str(
        &std::fs::read_to_string(class.join("landmarks/S1.truth.json")).expect("truth"),
    )
    .expect("json");
    let mut scaled = truth.clone();
    for l in scaled["landmarks"].as_array_mut().expect("landmarks") {
        if let Some(p) = l["position"].as_array_mut() {
            for x in p.iter_mut() {
                *x = (x.as_f64().expect("coordinate") * 1.25).into();
            }
        }
    }
    std::fs::write(class.join("landmarks/Big.truth.json"), scaled.to_string()).expect("write");
    let mut params: Value = serde_json::from_str(
        &std::fs::read_to_string(class.join("params/S1.json")).expect("params"),
    )
    .expect("json");
    let size = params["size"].as_f64().expect("size");
    params["size"] = (size * 1.25).into();
    std::fs::write(class.join("params/Big.json"), params.to_string()).expect("write");
    let spec = |id: &str| {
        format!(
            "[[specimens]]\nid = \"{id}\"\nmesh = \"meshes/{id}.ply\"\ntruth = \"landmarks/{id}.truth.json\"\nparameters = \"params/{id}.json\"\n\n  [[specimens.observations]]\n  observer = \"O1\"\n  session = 1\n  landmarks = \"landmarks/{id}.truth.json\"\n\n"
        )
    };
    let toml = format!(
        "name = \"scaled copy\"\nscheme = \"paper31\"\nunits = \"mm\"\nframe = \"RAS\"\n\n{}{}",
        spec("S1"),
        spec("Big")
    );
    let study = class.join("copy.toml");
    std::fs::write(&study, toml).expect("write");
    let out = dir.path().join("val");
    let j = ok_json(&[
        "validate",
        s(&study),
        "--out",
        s(&out),
        "--methods",
        "uniform,growth,similarity,tps",
        "--json",
    ]);
    let rows = j["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 2 * 4);
    for r in rows {
        assert!(r["error"].is_null(), "{r}");
        // Geodesics and landmarks scale exactly: the recovered factor is 1.25 or 0.8 (1e-6 %),
        // and the scaled, registered copy lies on the target (1e-6 mm). For `growth` that is
        // the true growth map of a size change (the generator's `size`), s·I: s on the growth
        // plane from the reference pair's geodesic ratio and across it from the bigonial
        // width ratio (a wrong factor in any direction would leave the copy off the target).
        if r["method"] != "tps" {
            let e = r["scale_error_pct"].as_f64().expect("scale error");
            assert!(e.abs() < 1e-6, "scale error {e} %: {r}");
            let want = if r["source"] == "S1" { 1.25 } else { 0.8 };
            assert!((r["true_scale"].as_f64().expect("true") - want).abs() < 1e-12);
        }
        assert!(r["rms"].as_f64().expect("rms") < 1e-6, "{r}");
        assert!(r["fre"].as_f64().expect("fre") < 1e-6, "{r}");
        assert_eq!(r["within_tolerance"].as_f64(), Some(100.0));
    }
}
