//! The real-mesh study (`data/real-study/`): `gnathos study` and `gnathos validate` run on five
//! real mandibles with template-transferred landmarks, and `gnathos transfer-landmarks` is
//! checked against independent hand-placed points (the PROJ2020 `corres/*.vts` landmarks).
//! Needs `../shared/data/real` beside the repository; prints `SKIP:` and passes without it.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

const REAL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/real");
const STUDY: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../data/real-study/study.toml"
);

fn real_data() -> Option<PathBuf> {
    let p = PathBuf::from(REAL);
    if p.is_dir() {
        Some(p)
    } else {
        eprintln!("SKIP: {REAL} does not exist (the real meshes live beside the repository)");
        None
    }
}

fn gnathos(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_gnathos"))
        .args(args)
        .output()
        .expect("run gnathos");
    assert!(
        out.status.success(),
        "gnathos {args:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// Every numeric cell of a CSV (header skipped) in the given columns; asserts they are finite.
fn finite_columns(path: &Path, columns: &[&str]) -> usize {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let idx: Vec<usize> = columns
        .iter()
        .map(|c| {
            header
                .iter()
                .position(|h| h == c)
                .unwrap_or_else(|| panic!("{}: no column {c}", path.display()))
        })
        .collect();
    let mut rows = 0;
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split(',').collect();
        for &i in &idx {
            let v: f64 = cells[i]
                .parse()
                .unwrap_or_else(|e| panic!("{}: {line}: {e}", path.display()));
            assert!(v.is_finite(), "{}: non-finite in {line}", path.display());
        }
        rows += 1;
    }
    rows
}

#[test]
fn study_and_validate_run_on_the_real_meshes() {
    let Some(_) = real_data() else { return };
    let dir = tempfile::tempdir().expect("temp dir");
    let study = dir.path().join("study");
    let out = gnathos(&["study", STUDY, "--out", s(&study), "--method", "graph"]);
    assert!(out.contains("global ratios"), "{out}");
    for t in [
        "results.json",
        "local_ratios.csv",
        "global_ratios.csv",
        "summaries.csv",
        "precision.csv",
    ] {
        assert!(study.join(t).is_file(), "missing {t}");
    }
    let rows = finite_columns(
        &study.join("summaries.csv"),
        &["count", "max_abs_deviation", "rms_deviation"],
    );
    assert!(rows >= 3, "{rows} summary rows");
    // 5 specimens -> 10 unordered pairs; GR of 10 pairs per side (reference pair left out).
    let results: Value = serde_json::from_str(
        &std::fs::read_to_string(study.join("results.json")).expect("results.json"),
    )
    .expect("JSON");
    assert!(results.is_object());

    let validate = dir.path().join("validate");
    gnathos(&[
        "validate",
        STUDY,
        "--out",
        s(&validate),
        "--methods",
        "similarity,tps",
    ]);
    let rows = finite_columns(
        &validate.join("summary.csv"),
        &[
            "pairs",
            "max",
            "mean",
            "sd",
            "rms",
            "within_tolerance",
            "fre",
        ],
    );
    assert_eq!(rows, 2, "one summary row per method");
    let per_pair = finite_columns(&validate.join("validation.csv"), &["mean", "rms"]);
    assert_eq!(per_pair, 2 * 20, "20 ordered pairs × 2 methods");
}

/// The PROJ2020 authors' hand-placed points (README of PROJ2020_jaws): vts 1 / 7 = lateral part
/// of the right / left condyle top, 5 / 11 = lower border at the right / left gonial angle.
/// Transferred 16R/16L (condylion laterale) and 7R/7L (gonion) must sit near them and on the
/// right side: each is closer to its own side's hand point than to the other side's.
#[test]
fn transfer_lands_near_hand_placed_points_on_sapien() {
    let Some(real) = real_data() else { return };
    let dir = tempfile::tempdir().expect("temp dir");
    let tpl = dir.path().join("tpl");
    gnathos(&[
        "synth",
        "--out",
        s(&tpl),
        "--specimens",
        "1",
        "--observers",
        "1",
        "--sessions",
        "1",
        "--vertices",
        "6000",
        "--quiet",
    ]);
    let mesh = real.join("PROJ2020_jaws/Sapien.off");
    let out = dir.path().join("sapien.json");
    let report: Value = serde_json::from_str(&gnathos(&[
        "transfer-landmarks",
        "--template-mesh",
        s(&tpl.join("meshes/S1.ply")),
        "--template-landmarks",
        s(&tpl.join("landmarks/S1.truth.json")),
        "--mesh",
        s(&mesh),
        "-o",
        s(&out),
        "--json",
    ]))
    .expect("JSON report");
    assert_eq!(report["side_check"]["verdict"], "consistent");
    // Read the mesh vertices and the 1-based vts ids.
    let off = std::fs::read_to_string(&mesh).expect("Sapien.off");
    let mut tok = off.split_whitespace();
    assert_eq!(tok.next(), Some("OFF"));
    let nv: usize = tok.next().and_then(|t| t.parse().ok()).expect("count");
    let _ = (tok.next(), tok.next());
    let nums: Vec<f64> = tok
        .take(3 * nv)
        .map(|t| t.parse().expect("coord"))
        .collect();
    let vts: Vec<usize> = std::fs::read_to_string(real.join("PROJ2020_jaws/corres/Sapien.vts"))
        .expect("vts")
        .split_whitespace()
        .map(|t| t.parse().expect("id"))
        .collect();
    let hand = |k: usize| {
        let v = vts[k - 1] - 1;
        [nums[3 * v], nums[3 * v + 1], nums[3 * v + 2]]
    };
    let placed = |id: &str| {
        let l = report["landmarks"]
            .as_array()
            .expect("landmarks")
            .iter()
            .find(|l| l["id"] == id)
            .unwrap_or_else(|| panic!("no {id}"));
        let p: Vec<f64> = l["position"]
            .as_array()
            .expect("xyz")
            .iter()
            .map(|x| x.as_f64().expect("number"))
            .collect();
        [p[0], p[1], p[2]]
    };
    let dist = |a: [f64; 3], b: [f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    // (our id, own-side vts, other-side vts, tolerance mm)
    for (id, own, other, tol) in [
        ("16R", 1, 7, 10.0),
        ("16L", 7, 1, 10.0),
        ("7R", 5, 11, 12.0),
        ("7L", 11, 5, 12.0),
    ] {
        let p = placed(id);
        let d_own = dist(p, hand(own));
        let d_other = dist(p, hand(other));
        assert!(
            d_own < tol,
            "{id}: {d_own:.1} mm from vts {own} (tolerance {tol} mm)"
        );
        assert!(d_own < d_other, "{id} closer to the other side's point");
    }
}
