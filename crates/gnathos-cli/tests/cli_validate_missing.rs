//! `gnathos validate --allow-missing` (issue 10): partial landmark sets in a study.
//!
//! Independent truth: runs on other files, not the code's own output. A specimen whose file
//! lacks 13R gives, for every pair involving it, the rows of a run in which *every* file marks
//! 13R missing (the other path into a landmark set: `position: null`), and for the pairs not
//! involving it the rows of the run on the complete files; a specimen lacking 7R has its
//! uniform reference length compared side for side, i.e. the ratio of the 1–7L geodesics
//! that `gnathos geodesic` measures; without the flag the run exits 1 naming the id, file and
//! specimen; a sharded run merges into the same rows.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn gnathos() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gnathos"))
}

fn ok_json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "command failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON on stdout")
}

fn read_json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// A three-specimen synthetic class (one observer, one session) in `dir`.
fn class(dir: &Path) -> PathBuf {
    let st = gnathos()
        .arg("synth")
        .arg("--out")
        .arg(dir)
        .args([
            "--specimens",
            "3",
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
    dir.join("study.toml")
}

fn observation(dir: &Path, specimen: &str) -> PathBuf {
    dir.join(format!("landmarks/{specimen}.O1.s1.json"))
}

/// `src` with the landmarks `ids` removed (`mark_missing`: kept with `position: null`).
fn edited(src: &Path, ids: &[&str], mark_missing: bool, out: &Path) {
    let mut j = read_json(src);
    let list = j["landmarks"].as_array_mut().unwrap();
    if mark_missing {
        for l in list.iter_mut() {
            if ids.contains(&l["id"].as_str().unwrap()) {
                l["position"] = Value::Null;
            }
        }
    } else {
        list.retain(|l| !ids.contains(&l["id"].as_str().unwrap()));
    }
    std::fs::write(out, serde_json::to_string(&j).unwrap()).unwrap();
}

/// A copy of the manifest with observation files replaced (`from` → `to`, paths relative to
/// the manifest's folder), written as `name`.
fn manifest(study: &Path, replace: &[(String, String)], name: &str) -> PathBuf {
    let mut text = std::fs::read_to_string(study).unwrap();
    for (from, to) in replace {
        assert!(text.contains(from.as_str()), "{from} in the manifest");
        text = text.replace(from.as_str(), to);
    }
    let p = study.with_file_name(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A copy of the manifest (`name`) whose `specimen` observation has the landmarks `ids`
/// removed (`mark_missing`: kept with `position: null`); the edited file is written beside
/// the original as `landmarks/{specimen}.{tag}.json`.
fn with_edited(
    study: &Path,
    specimen: &str,
    ids: &[&str],
    mark_missing: bool,
    tag: &str,
    name: &str,
) -> PathBuf {
    let d = study.parent().unwrap();
    let to = format!("landmarks/{specimen}.{tag}.json");
    edited(&observation(d, specimen), ids, mark_missing, &d.join(&to));
    manifest(
        study,
        &[(format!("landmarks/{specimen}.O1.s1.json"), to)],
        name,
    )
}

fn validate(study: &Path, out: &Path, extra: &[&str]) -> Output {
    gnathos()
        .arg("validate")
        .arg(study)
        .arg("--out")
        .arg(out)
        .args(["--json", "--quiet"])
        .args(extra)
        .output()
        .unwrap()
}

/// The rows by (source, target, method).
fn rows(report: &Value) -> BTreeMap<(String, String, String), Value> {
    report["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            let key = |k: &str| r[k].as_str().unwrap().to_string();
            ((key("source"), key("target"), key("method")), r.clone())
        })
        .collect()
}

/// Every statistic of two rows agrees (1e-9 relative); null stays null.
fn assert_same_statistics(a: &Value, b: &Value, what: &str) {
    for k in [
        "max",
        "mean",
        "sd",
        "rms",
        "within_tolerance",
        "fre",
        "tre",
        "tre_loo",
        "hausdorff",
        "signed_mean",
        "scale",
    ] {
        match (a[k].as_f64(), b[k].as_f64()) {
            (Some(x), Some(y)) => assert!(
                (x - y).abs() <= 1e-9 * x.abs().max(1.0),
                "{what} {k}: {x} vs {y}"
            ),
            (None, None) => {}
            _ => panic!("{what} {k}: {} vs {}", a[k], b[k]),
        }
    }
    assert_eq!(a["error"], b["error"], "{what} error");
    assert_eq!(
        a["tre_loo_landmarks"], b["tre_loo_landmarks"],
        "{what} LOO ids"
    );
}

fn whats(row: &Value) -> Vec<String> {
    row["left_out"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["what"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn validate_allow_missing_equals_runs_on_the_reduced_sets() {
    let dir = tempfile::tempdir().unwrap();
    let study = class(dir.path());
    let d = dir.path();
    // S3's file lacks 13R.
    let partial = with_edited(&study, "S3", &["13R"], false, "no13r", "partial.toml");
    // Every file marks 13R missing.
    let mut replace = Vec::new();
    for s in ["S1", "S2", "S3"] {
        edited(
            &observation(d, s),
            &["13R"],
            true,
            &d.join(format!("landmarks/{s}.null13r.json")),
        );
        replace.push((
            format!("landmarks/{s}.O1.s1.json"),
            format!("landmarks/{s}.null13r.json"),
        ));
    }
    let reduced = manifest(&study, &replace, "reduced.toml");

    // Without the flag: exit 1 naming the id, the file and the specimen.
    let out = validate(&partial, &d.join("v_refused"), &[]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("13R") && err.contains("S3.no13r.json") && err.contains("specimen S3"),
        "{err}"
    );
    assert!(err.contains("--allow-missing"), "{err}");

    let full = rows(&ok_json(&validate(&study, &d.join("v_full"), &[])));
    let reduced = rows(&ok_json(&validate(
        &reduced,
        &d.join("v_reduced"),
        &["--allow-missing"],
    )));
    let report = ok_json(&validate(
        &partial,
        &d.join("v_partial"),
        &["--allow-missing"],
    ));
    let partial_rows = rows(&report);
    assert_eq!(partial_rows.len(), 6 * 6);
    for ((source, target, method), row) in &partial_rows {
        let what = format!("{source} -> {target} {method}");
        assert!(row["error"].is_null(), "{what}: {}", row["error"]);
        let key = (source.clone(), target.clone(), method.clone());
        let involves_s3 = source == "S3" || target == "S3";
        let left = whats(row);
        if !involves_s3 {
            assert!(left.is_empty(), "{what}: {left:?}");
            assert_same_statistics(row, &full[&key], &what);
            continue;
        }
        assert_eq!(left[0], "landmark 13R", "{what}");
        // Growth's map uses the source's masseter sides and the target's (its width plane):
        // with 13R in one of the two it is neither the complete nor the all-lacking run's
        // map; its in-plane factor is the reference ratio, which 13R does not touch.
        if method == "growth" {
            let side = if source == "S3" {
                "masseter side 7R→13R"
            } else {
                "target masseter side 7R→13R"
            };
            assert_eq!(left[1..], [side], "{what}");
            let (x, y) = (
                row["scale"].as_f64().unwrap(),
                full[&key]["scale"].as_f64().unwrap(),
            );
            assert!((x - y).abs() < 1e-12, "{what}: {x} vs {y}");
        } else {
            assert_eq!(left.len(), 1, "{what}: {left:?}");
            assert_same_statistics(row, &reduced[&key], &what);
        }
        // TRE / LOO-TRE are over the landmarks both sets have.
        let loo: Vec<&str> = row["tre_loo_landmarks"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert!(!loo.contains(&"13R"), "{what}: {loo:?}");
    }
    // The CSV carries the column too.
    let csv = std::fs::read_to_string(d.join("v_partial/validation.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with(",left_out"));
    assert!(csv.contains("landmark 13R: 13R is not placed in the source landmarks"));

    // Sharded: two parts merge into the same rows, left_out included.
    let parts = d.join("v_parts");
    for k in ["1/2", "2/2"] {
        let out = validate(&partial, &parts, &["--allow-missing", "--shard", k]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let merged = d.join("v_merged");
    let out = gnathos()
        .arg("merge")
        .arg(parts.join("validate.part-1-of-2.cbor"))
        .arg(parts.join("validate.part-2-of-2.cbor"))
        .arg("-o")
        .arg(&merged)
        .arg("--json")
        .output()
        .unwrap();
    let merged_report = ok_json(&out);
    assert_eq!(merged_report["rows"], report["rows"]);
    assert_eq!(
        std::fs::read(merged.join("validation.csv")).unwrap(),
        std::fs::read(d.join("v_partial/validation.csv")).unwrap()
    );
}

#[test]
fn validate_allow_missing_compares_the_reference_pair_side_for_side() {
    let dir = tempfile::tempdir().unwrap();
    let study = class(dir.path());
    let d = dir.path();
    let partial = with_edited(&study, "S2", &["7R"], false, "no7r", "partial.toml");
    let out = validate(&partial, &d.join("refused"), &["--methods", "uniform"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("7R"));
    let report = ok_json(&validate(
        &partial,
        &d.join("v"),
        &["--methods", "uniform", "--allow-missing"],
    ));
    let rows = rows(&report);
    // The 1–7L (1–7R) geodesic on each mesh, as `gnathos geodesic` measures it (one
    // observation per specimen: the consensus is that observation, snapped like here).
    let geodesic = |s: &str, to: &str| {
        let file = observation(d, s);
        let g = ok_json(
            &gnathos()
                .arg("geodesic")
                .arg(d.join(format!("meshes/{s}.ply")))
                .arg("--from")
                .arg(format!("{}#1", file.display()))
                .arg("--to")
                .arg(format!("{}#{to}", file.display()))
                .arg("--json")
                .output()
                .unwrap(),
        );
        g["distance"].as_f64().unwrap()
    };
    let scale_of = |source: &str, target: &str| {
        let key = (
            source.to_string(),
            target.to_string(),
            "uniform".to_string(),
        );
        (rows[&key]["scale"].as_f64().unwrap(), whats(&rows[&key]))
    };
    for (source, target) in [("S1", "S2"), ("S2", "S1"), ("S3", "S2"), ("S2", "S3")] {
        let want = geodesic(target, "7L") / geodesic(source, "7L");
        let (got, left) = scale_of(source, target);
        assert!(
            (got - want).abs() < 1e-6 * want,
            "{source} -> {target}: scale {got} vs 1-7L ratio {want}"
        );
        assert!(left.contains(&"landmark 7R".to_string()), "{left:?}");
        assert!(
            left.contains(&"reference pair (1, 7R)".to_string()),
            "{left:?}"
        );
    }
    // S1 -> S3 has both sides on both: the ratio of the L/R means.
    let (got, left) = scale_of("S1", "S3");
    assert!(left.is_empty(), "{left:?}");
    let both = |s: &str| geodesic(s, "7L") + geodesic(s, "7R");
    let want = both("S3") / both("S1");
    assert!((got - want).abs() < 1e-6 * want, "{got} vs {want}");
}

fn study(manifest: &Path, out: &Path, extra: &[&str]) -> Output {
    gnathos()
        .arg("study")
        .arg(manifest)
        .arg("--out")
        .arg(out)
        .args(["--json", "--no-geodesic-edma"])
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn study_allow_missing_skips_and_lists_the_pairs_of_an_absent_landmark() {
    let dir = tempfile::tempdir().unwrap();
    let manifest_full = class(dir.path());
    let d = dir.path();
    let partial = with_edited(
        &manifest_full,
        "S3",
        &["13R"],
        false,
        "no13r",
        "partial.toml",
    );
    let marked = with_edited(
        &manifest_full,
        "S3",
        &["13R"],
        true,
        "null13r",
        "marked.toml",
    );
    let out = study(&partial, &d.join("refused"), &[]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("13R") && err.contains("specimen S3"), "{err}");

    let report = ok_json(&study(&partial, &d.join("s_partial"), &["--allow-missing"]));
    // Independent: the same specimen with 13R marked missing (accepted without the flag).
    let marked_report = ok_json(&study(&marked, &d.join("s_marked"), &[]));
    let skipped = report["skipped_pairs"].as_array().unwrap();
    assert!(!skipped.is_empty());
    for s in skipped {
        assert_eq!(s["specimen"], "S3", "{s}");
        assert!(
            s["pair"].as_array().unwrap().contains(&Value::from("13")),
            "{s}"
        );
        assert!(s["reason"].as_str().unwrap().contains("13R"), "{s}");
    }
    let key = |v: &Value| {
        v.as_array()
            .unwrap()
            .iter()
            .map(|s| (s["observer"].clone(), s["side"].clone(), s["pair"].clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(
        key(&report["skipped_pairs"]),
        key(&marked_report["skipped_pairs"])
    );
    // Every other pair is the complete run's (13 is not in the reference pair).
    let local = |dir: &str| read_json(&d.join(dir).join("results.json"))["local_ratios"].clone();
    let full = ok_json(&study(&manifest_full, &d.join("s_full"), &[]));
    assert!(full["skipped_pairs"].as_array().unwrap().is_empty());
    let is_skipped = |r: &Value| {
        skipped.iter().any(|s| {
            s["specimen"] == r["specimen"]
                && s["observer"] == r["observer"]
                && s["side"] == r["side"]
                && s["pair"] == r["pair"]
        })
    };
    let kept: Vec<Value> = local("s_full")
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| !is_skipped(r))
        .cloned()
        .collect();
    assert!(kept.len() < local("s_full").as_array().unwrap().len());
    assert_eq!(local("s_partial"), Value::from(kept));
    assert_eq!(local("s_partial"), local("s_marked"));
}
