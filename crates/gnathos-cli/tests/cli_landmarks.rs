//! Issue 11 through the built binary: every command reads landmarks the same way (frame and
//! units converted to the mesh's, ids checked against the scheme, positional and
//! multi-specimen files mapped only when asked), and `gnathos landmarks convert|check`.
//!
//! Independent truth: the synthetic class's truth landmarks (their straight distances are
//! computed here from the file), unit factors (1 cm = 10 mm) and the RAS↔LPS sign flip.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn gnathos() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gnathos"))
}

fn run(args: &[&dyn AsRef<std::ffi::OsStr>]) -> Output {
    let mut c = gnathos();
    for a in args {
        c.arg(a);
    }
    c.output().unwrap()
}

fn ok_json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "command failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON on stdout")
}

fn failed(out: &Output) -> String {
    assert_eq!(
        out.status.code(),
        Some(1),
        "expected exit 1; stdout {} stderr {}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).to_string()
}

/// One synthetic specimen: (dir, mesh, truth landmarks, one observer's landmarks).
fn class(dir: &Path) -> (PathBuf, PathBuf, PathBuf) {
    let st = gnathos()
        .arg("synth")
        .arg("--out")
        .arg(dir)
        .args([
            "--specimens",
            "1",
            "--observers",
            "1",
            "--sessions",
            "1",
            "--vertices",
            "3000",
            "--seed",
            "11",
            "--quiet",
        ])
        .status()
        .unwrap();
    assert!(st.success());
    (
        dir.join("meshes/S1.ply"),
        dir.join("landmarks/S1.truth.json"),
        dir.join("landmarks/S1.O1.s1.json"),
    )
}

fn read_json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// `src` rewritten (gnathos JSON) with its landmarks in the scheme's order, as `landmarks
/// check --json` lists it, then converted to TPS (a file that stores only the order).
fn tps_in_scheme_order(src: &Path, tps: &Path) {
    let check = ok_json(&run(&[&"landmarks", &"check", &src, &"--json"]));
    let order: Vec<String> = check["scheme_ids"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    let mut j = read_json(src);
    let list = j["landmarks"].as_array().unwrap().clone();
    assert_eq!(list.len(), order.len());
    let sorted: Vec<Value> = order
        .iter()
        .map(|id| {
            list.iter()
                .find(|l| l["id"] == id.as_str())
                .unwrap()
                .clone()
        })
        .collect();
    j["landmarks"] = Value::from(sorted);
    let ordered = tps.with_extension("ordered.json");
    std::fs::write(&ordered, serde_json::to_string(&j).unwrap()).unwrap();
    let out = run(&[&"landmarks", &"convert", &ordered, &tps]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn measure(mesh: &Path, landmarks: &Path, extra: &[&str]) -> Output {
    gnathos()
        .arg("measure")
        .arg("--mesh")
        .arg(mesh)
        .arg("--landmarks")
        .arg(landmarks)
        .args(["--method", "euclidean", "--json"])
        .args(extra)
        .output()
        .unwrap()
}

/// `(ids, euclidean)` of every measured pair.
fn lengths(j: &Value) -> Vec<(String, String, f64)> {
    j["pairs"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["status"] == "measured")
        .map(|p| {
            (
                p["ids"][0].as_str().unwrap().to_string(),
                p["ids"][1].as_str().unwrap().to_string(),
                p["euclidean"].as_f64().unwrap(),
            )
        })
        .collect()
}

fn assert_same_lengths(a: &Value, b: &Value, tol: f64) {
    let (la, lb) = (lengths(a), lengths(b));
    assert_eq!(la.len(), lb.len());
    assert!(!la.is_empty());
    for (x, y) in la.iter().zip(&lb) {
        assert_eq!((&x.0, &x.1), (&y.0, &y.1));
        assert!((x.2 - y.2).abs() <= tol, "{x:?} vs {y:?}");
    }
}

fn positions(j: &Value) -> Vec<(String, Option<[f64; 3]>)> {
    j["landmarks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| {
            let p = l["position"].as_array().map(|a| {
                [
                    a[0].as_f64().unwrap(),
                    a[1].as_f64().unwrap(),
                    a[2].as_f64().unwrap(),
                ]
            });
            (l["id"].as_str().unwrap().to_string(), p)
        })
        .collect()
}

#[test]
fn measure_lengths_are_the_straight_distances_of_the_truth_file() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, truth, _) = class(dir.path());
    let j = ok_json(&measure(&mesh, &truth, &[]));
    let pts = positions(&read_json(&truth));
    let at = |id: &str| pts.iter().find(|(i, _)| i == id).unwrap().1.unwrap();
    let measured = lengths(&j);
    assert!(measured.len() > 20, "{}", measured.len());
    for (a, b, e) in measured {
        let (p, q) = (at(&a), at(&b));
        let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
        // Truth landmarks lie on the surface: snapping moves them by < 0.01 mm.
        assert!((d - e).abs() < 0.02, "({a}, {b}): file {d} vs measured {e}");
    }
}

#[test]
fn measure_with_a_tps_file_needs_ids_in_scheme_order_and_then_matches_the_json() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, truth, _) = class(dir.path());
    let tps = dir.path().join("S1.tps");
    tps_in_scheme_order(&truth, &tps);
    let err = failed(&measure(&mesh, &tps, &[]));
    assert!(err.contains("--ids-in-scheme-order"), "{err}");
    assert!(err.contains("S1.tps"), "{err}");
    let from_tps = ok_json(&measure(&mesh, &tps, &["--ids-in-scheme-order"]));
    let from_json = ok_json(&measure(&mesh, &truth, &[]));
    assert_same_lengths(&from_tps, &from_json, 1e-9);
    // No silent nulls: every pair is measured or says why not.
    for p in from_tps["pairs"].as_array().unwrap() {
        assert!(p["status"] == "measured" || p["reason"].is_string(), "{p}");
    }
}

#[test]
fn measure_converts_declared_units_and_frame_to_the_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, truth, _) = class(dir.path());
    let cm = dir.path().join("S1.cm.json");
    let lps = dir.path().join("S1.lps.mrk.json");
    let out = run(&[&"landmarks", &"convert", &truth, &cm, &"--to-units", &"cm"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = run(&[
        &"landmarks",
        &"convert",
        &truth,
        &lps,
        &"--to-frame",
        &"LPS",
        &"--json",
    ]);
    let report = ok_json(&out);
    assert_eq!(report["sets"][0]["conversion"]["frame_flipped"], true);
    // Independent truth: cm = mm / 10; LPS = RAS with x and y negated.
    let mm = positions(&read_json(&truth));
    let in_cm = positions(&read_json(&cm));
    assert_eq!(read_json(&cm)["units"], "cm");
    for ((i, p), (j, q)) in mm.iter().zip(&in_cm) {
        assert_eq!(i, j);
        let (p, q) = (p.unwrap(), q.unwrap());
        for k in 0..3 {
            assert!((p[k] / 10.0 - q[k]).abs() < 1e-12, "{i}: {p:?} {q:?}");
        }
    }
    let markups = read_json(&lps);
    assert_eq!(markups["markups"][0]["coordinateSystem"], "LPS");
    let first = &markups["markups"][0]["controlPoints"][0]["position"];
    let p = mm[0].1.unwrap();
    assert!((first[0].as_f64().unwrap() + p[0]).abs() < 1e-12);
    assert!((first[1].as_f64().unwrap() + p[1]).abs() < 1e-12);
    assert!((first[2].as_f64().unwrap() - p[2]).abs() < 1e-12);

    let base = ok_json(&measure(&mesh, &truth, &[]));
    let out = measure(&mesh, &cm, &[]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("cm → mm"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_same_lengths(&ok_json(&out), &base, 1e-9);
    assert_same_lengths(&ok_json(&measure(&mesh, &lps, &[])), &base, 1e-9);
}

#[test]
fn measure_refuses_duplicate_unknown_and_absent_ids_naming_each() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, truth, _) = class(dir.path());
    let mut j = read_json(&truth);
    let list = j["landmarks"].as_array_mut().unwrap();
    let absent = list[5]["id"].as_str().unwrap().to_string();
    let duplicated = list[2]["id"].as_str().unwrap().to_string();
    let renamed = list[7]["id"].as_str().unwrap().to_string();
    list[7]["id"] = Value::from("99L");
    let copy = list[2].clone();
    list.remove(5);
    list.push(copy);
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, serde_json::to_string_pretty(&j).unwrap()).unwrap();
    let err = failed(&measure(&mesh, &bad, &[]));
    assert!(err.contains("bad.json"), "{err}");
    assert!(err.contains(&format!("duplicate id {duplicated}")), "{err}");
    assert!(err.contains("unknown id 99L"), "{err}");
    assert!(
        err.contains("$.landmarks[6]"),
        "unknown id's JSON path: {err}"
    );
    assert!(err.contains(&format!("id {absent} is absent")), "{err}");
    assert!(err.contains(&format!("id {renamed} is absent")), "{err}");

    // Only an absent id: refused without --allow-missing, measured around with it.
    let mut j = read_json(&truth);
    j["landmarks"].as_array_mut().unwrap().remove(5);
    let short = dir.path().join("short.json");
    std::fs::write(&short, serde_json::to_string_pretty(&j).unwrap()).unwrap();
    let err = failed(&measure(&mesh, &short, &[]));
    assert!(err.contains("--allow-missing"), "{err}");
    let out = measure(&mesh, &short, &["--allow-missing"]);
    let m = ok_json(&out);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let mut not_measured = 0;
    for p in m["pairs"].as_array().unwrap() {
        let uses_absent = p["ids"][0] == absent.as_str() || p["ids"][1] == absent.as_str();
        if uses_absent {
            not_measured += 1;
            assert_eq!(p["status"], "not_measured", "{p}");
            assert!(p["length"].is_null());
            assert!(p["reason"].as_str().unwrap().contains("absent"), "{p}");
        } else {
            assert!(p["status"] == "measured" || p["reason"].is_string(), "{p}");
        }
    }
    assert!(not_measured > 0);
    assert!(stderr.contains("not measured"), "{stderr}");
    assert!(stderr.contains(&absent), "{stderr}");
}

#[test]
fn multi_specimen_files_need_specimen_and_keep_names() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, truth, observer) = class(dir.path());
    let (a, b) = (dir.path().join("a.tps"), dir.path().join("b.tps"));
    tps_in_scheme_order(&truth, &a);
    tps_in_scheme_order(&observer, &b);
    {}
    let both = dir.path().join("both.tps");
    let text = std::fs::read_to_string(&a).unwrap() + &std::fs::read_to_string(&b).unwrap();
    std::fs::write(&both, text).unwrap();
    let err = failed(&measure(&mesh, &both, &["--ids-in-scheme-order"]));
    assert!(err.contains("2 specimens"), "{err}");
    assert!(err.contains("--specimen"), "{err}");
    let second = ok_json(&measure(
        &mesh,
        &both,
        &["--ids-in-scheme-order", "--specimen", "2"],
    ));
    let direct = ok_json(&measure(&mesh, &observer, &[]));
    assert_same_lengths(&second, &direct, 1e-9);
    let err = failed(&measure(
        &mesh,
        &both,
        &["--ids-in-scheme-order", "--specimen", "3"],
    ));
    assert!(err.contains("no specimen '3'"), "{err}");
}

#[test]
fn landmarks_check_reports_problems_with_places_and_exit_1() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, truth, _) = class(dir.path());
    let good = ok_json(&run(&[
        &"landmarks",
        &"check",
        &truth,
        &"--mesh",
        &mesh,
        &"--json",
    ]));
    assert_eq!(good["ok"], true);
    assert_eq!(good["scheme"], "paper31");
    assert_eq!(good["sets"][0]["frame"], "RAS");
    assert!(good["sets"][0]["max_offset_mm"].as_f64().unwrap() < 0.02);
    assert_eq!(
        good["sets"][0]["landmarks"].as_u64().unwrap() as usize,
        positions(&read_json(&truth)).len()
    );

    // A duplicate and a landmark 40 mm off the surface (truth: moved 40 mm along x).
    let mut j = read_json(&truth);
    let list = j["landmarks"].as_array_mut().unwrap();
    let far = list[4]["id"].as_str().unwrap().to_string();
    let copy = list[1].clone();
    list.push(copy);
    let n = list.len();
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, serde_json::to_string_pretty(&j).unwrap()).unwrap();
    let out = run(&[&"landmarks", &"check", &bad, &"--json"]);
    failed(&out);
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["ok"], false);
    let problems = report["sets"][0]["problems"].to_string();
    assert!(problems.contains("duplicate id"), "{problems}");
    assert!(
        problems.contains(&format!("$.landmarks[{}]", n - 1)),
        "{problems}"
    );

    // One landmark moved 30 mm outwards (away from the landmarks' centroid): 5-30 mm off.
    let pts = positions(&read_json(&truth));
    let mut c = [0.0; 3];
    for (_, p) in &pts {
        for k in 0..3 {
            c[k] += p.unwrap()[k] / pts.len() as f64;
        }
    }
    let p = pts[4].1.unwrap();
    let dir3: Vec<f64> = (0..3).map(|k| p[k] - c[k]).collect();
    let norm = dir3.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut j = read_json(&truth);
    for k in 0..3 {
        j["landmarks"][4]["position"][k] = Value::from(p[k] + 30.0 * dir3[k] / norm);
    }
    let off = dir.path().join("off.json");
    std::fs::write(&off, serde_json::to_string_pretty(&j).unwrap()).unwrap();
    let out = run(&[&"landmarks", &"check", &off, &"--mesh", &mesh, &"--json"]);
    failed(&out);
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    let far_list = report["sets"][0]["far_from_surface"].as_array().unwrap();
    assert_eq!(far_list.len(), 1, "{far_list:?}");
    assert_eq!(far_list[0]["id"], far.as_str());
    let d = far_list[0]["offset_mm"].as_f64().unwrap();
    assert!(d > 5.0 && d <= 30.0 + 0.02, "{d}");

    // Positional file: the check says how to map it, and passes once mapped.
    let tps = dir.path().join("S1.tps");
    tps_in_scheme_order(&truth, &tps);
    let out = run(&[&"landmarks", &"check", &tps]);
    let stdout = String::from_utf8_lossy(&out.stdout).to_string();
    failed(&out);
    assert!(stdout.contains("--ids-in-scheme-order"), "{stdout}");
    let mapped = ok_json(&run(&[
        &"landmarks",
        &"check",
        &tps,
        &"--ids-in-scheme-order",
        &"--json",
    ]));
    assert_eq!(mapped["sets"][0]["mapped_in_order"], true);
    assert_eq!(mapped["sets"][0]["positional"], true);
}

#[test]
fn landmarks_convert_refuses_to_assume_a_frame_and_is_atomic() {
    let dir = tempfile::tempdir().unwrap();
    let (_, truth, _) = class(dir.path());
    let tps = dir.path().join("S1.tps");
    assert!(run(&[&"landmarks", &"convert", &truth, &tps])
        .status
        .success());
    let out_path = dir.path().join("out.mrk.json");
    std::fs::write(&out_path, "keep me").unwrap();
    let err = failed(&run(&[
        &"landmarks",
        &"convert",
        &tps,
        &out_path,
        &"--to-frame",
        &"LPS",
    ]));
    assert!(err.contains("--from-frame"), "{err}");
    assert_eq!(std::fs::read_to_string(&out_path).unwrap(), "keep me");
    let j = ok_json(&run(&[
        &"landmarks",
        &"convert",
        &tps,
        &out_path,
        &"--from-frame",
        &"RAS",
        &"--from-units",
        &"mm",
        &"--to-frame",
        &"LPS",
        &"--json",
    ]));
    assert_eq!(j["output_format"], "mrk-json");
    let m = read_json(&out_path);
    assert_eq!(m["markups"][0]["coordinateSystem"], "LPS");
    let mm = positions(&read_json(&truth));
    let p0 = &m["markups"][0]["controlPoints"][0]["position"];
    assert!((p0[0].as_f64().unwrap() + mm[0].1.unwrap()[0]).abs() < 1e-12);
}

#[test]
fn slicer_output_marks_missing_points_missing_with_identity_orientation_in_ras() {
    let dir = tempfile::tempdir().unwrap();
    let (_, truth, _) = class(dir.path());
    let mut j = read_json(&truth);
    j["landmarks"][3]["position"] = Value::Null;
    let id3 = j["landmarks"][3]["id"].as_str().unwrap().to_string();
    let with_missing = dir.path().join("m.json");
    std::fs::write(&with_missing, serde_json::to_string(&j).unwrap()).unwrap();
    let mrk = dir.path().join("m.mrk.json");
    assert!(run(&[&"landmarks", &"convert", &with_missing, &mrk])
        .status
        .success());
    let m = read_json(&mrk);
    assert_eq!(m["markups"][0]["coordinateSystem"], "RAS");
    for cp in m["markups"][0]["controlPoints"].as_array().unwrap() {
        let o: Vec<f64> = cp["orientation"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(o, [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        if cp["label"] == id3.as_str() {
            assert_eq!(cp["positionStatus"], "missing");
            assert_eq!(cp["position"], "");
        } else {
            assert_eq!(cp["positionStatus"], "defined");
        }
    }
    // Read back: still missing (never a point at the origin), and .fcsv keeps it missing.
    let fcsv = dir.path().join("m.fcsv");
    assert!(run(&[&"landmarks", &"convert", &mrk, &fcsv])
        .status
        .success());
    let back = dir.path().join("back.json");
    assert!(run(&[&"landmarks", &"convert", &fcsv, &back])
        .status
        .success());
    let b = positions(&read_json(&back));
    assert_eq!(b.iter().find(|(i, _)| *i == id3).unwrap().1, None);
    assert_eq!(b.iter().filter(|(_, p)| p.is_none()).count(), 1);
}

#[test]
fn consensus_converts_every_observation_to_one_frame_and_unit() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, truth, _) = class(dir.path());
    let lps = dir.path().join("lps.mrk.json");
    let cm = dir.path().join("cm.json");
    assert!(run(&[
        &"landmarks",
        &"convert",
        &truth,
        &lps,
        &"--to-frame",
        &"LPS"
    ])
    .status
    .success());
    assert!(
        run(&[&"landmarks", &"convert", &truth, &cm, &"--to-units", &"cm"])
            .status
            .success()
    );
    let out_path = dir.path().join("consensus.json");
    let out = gnathos()
        .arg("consensus")
        .arg(&truth)
        .arg(&lps)
        .arg(&cm)
        .arg("--mesh")
        .arg(&mesh)
        .arg("-o")
        .arg(&out_path)
        .arg("--json")
        .output()
        .unwrap();
    let j = ok_json(&out);
    assert_eq!(j["observations"], 3);
    // The mean of three copies of one marking is that marking (snapped: < 0.02 mm).
    let c = positions(&read_json(&out_path));
    let t = positions(&read_json(&truth));
    assert_eq!(c.len(), t.len());
    for (id, p) in &t {
        let q = c.iter().find(|(i, _)| i == id).unwrap().1.unwrap();
        let p = p.unwrap();
        let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
        assert!(d < 0.02, "{id}: {d} mm");
    }
    // A duplicated id is refused, naming both places.
    let mut d = read_json(&truth);
    let copy = d["landmarks"][0].clone();
    d["landmarks"].as_array_mut().unwrap().push(copy);
    let dup = dir.path().join("dup.json");
    std::fs::write(&dup, serde_json::to_string_pretty(&d).unwrap()).unwrap();
    let err = failed(
        &gnathos()
            .arg("consensus")
            .arg(&truth)
            .arg(&dup)
            .arg("--mesh")
            .arg(&mesh)
            .arg("-o")
            .arg(dir.path().join("c2.json"))
            .output()
            .unwrap(),
    );
    assert!(err.contains("duplicate id"), "{err}");
    assert!(err.contains("$.landmarks[0]"), "{err}");
}
