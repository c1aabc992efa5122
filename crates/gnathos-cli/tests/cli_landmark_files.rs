//! Issue 11 item 3 on every command that reads landmark files: a multi-specimen file without
//! ids (TPS) needs `--specimen NAME|INDEX` and `--ids-in-scheme-order` (study manifests: the
//! `specimen` and `ids_in_scheme_order` keys); without them each command exits 1 saying how;
//! with them it gives exactly what it gives on the same landmarks in gnathos JSON (which
//! stores ids), so the TPS landmarks were named and chosen right.
//!
//! Independent truth: the JSON files the synthetic class was written with; the TPS file is
//! made from them here, in the scheme's order, by `landmarks convert`.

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

fn read_json(p: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// A two-specimen synthetic class: (dir, meshes, observer landmark files in JSON, a TPS file
/// holding both observer sets in scheme order as specimens `S1`, `S2`).
struct Class {
    dir: PathBuf,
    meshes: [PathBuf; 2],
    json: [PathBuf; 2],
    tps: PathBuf,
}

fn class(dir: &Path) -> Class {
    let st = gnathos()
        .arg("synth")
        .arg("--out")
        .arg(dir)
        .args([
            "--specimens",
            "2",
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
    let json = [
        dir.join("landmarks/S1.O1.s1.json"),
        dir.join("landmarks/S2.O1.s1.json"),
    ];
    let check = ok_json(&run(&[&"landmarks", &"check", &json[0], &"--json"]));
    let order: Vec<String> = check["scheme_ids"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    let mut text = String::new();
    for (k, src) in json.iter().enumerate() {
        let mut j = read_json(src);
        let list = j["landmarks"].as_array().unwrap().clone();
        assert_eq!(list.len(), order.len());
        j["landmarks"] = order
            .iter()
            .map(|id| {
                list.iter()
                    .find(|l| l["id"] == id.as_str())
                    .unwrap()
                    .clone()
            })
            .collect();
        let ordered = dir.join(format!("S{}.ordered.json", k + 1));
        std::fs::write(&ordered, serde_json::to_string(&j).unwrap()).unwrap();
        let one = dir.join(format!("S{}.tps", k + 1));
        let out = run(&[&"landmarks", &"convert", &ordered, &one]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        text += &std::fs::read_to_string(&one).unwrap();
    }
    let tps = dir.join("both.tps");
    std::fs::write(&tps, text).unwrap();
    Class {
        dir: dir.to_path_buf(),
        meshes: [dir.join("meshes/S1.ply"), dir.join("meshes/S2.ply")],
        json,
        tps,
    }
}

fn assert_close(a: &Value, b: &Value, what: &str) {
    let (x, y) = (a.as_f64().unwrap(), b.as_f64().unwrap());
    assert!(
        (x - y).abs() <= 1e-9 * x.abs().max(1.0),
        "{what}: {x} vs {y}"
    );
}

#[test]
fn geodesic_file_points_need_specimen_and_ids_in_scheme_order() {
    let dir = tempfile::tempdir().unwrap();
    let c = class(dir.path());
    let from = format!("{}#1", c.tps.display());
    let to = format!("{}#7L", c.tps.display());
    let geodesic = |extra: &[&str]| {
        gnathos()
            .arg("geodesic")
            .arg(&c.meshes[1])
            .args(["--from", &from, "--to", &to, "--json"])
            .args(extra)
            .output()
            .unwrap()
    };
    let err = failed(&geodesic(&[]));
    assert!(
        err.contains("2 specimens") && err.contains("--specimen"),
        "{err}"
    );
    let err = failed(&geodesic(&["--specimen", "2"]));
    assert!(err.contains("--ids-in-scheme-order"), "{err}");
    assert!(err.contains("both.tps"), "{err}");
    let tps = ok_json(&geodesic(&["--specimen", "S2", "--ids-in-scheme-order"]));
    let by_index = ok_json(&geodesic(&["--specimen", "2", "--ids-in-scheme-order"]));
    let json = ok_json(
        &gnathos()
            .arg("geodesic")
            .arg(&c.meshes[1])
            .arg("--from")
            .arg(format!("{}#1", c.json[1].display()))
            .arg("--to")
            .arg(format!("{}#7L", c.json[1].display()))
            .arg("--json")
            .output()
            .unwrap(),
    );
    assert_close(&tps["distance"], &json["distance"], "distance");
    assert_close(
        &by_index["distance"],
        &json["distance"],
        "distance by index",
    );
    // The first specimen's 7L is elsewhere: the choice matters.
    let first = ok_json(&geodesic(&["--specimen", "1", "--ids-in-scheme-order"]));
    assert!(
        (first["distance"].as_f64().unwrap() - json["distance"].as_f64().unwrap()).abs() > 1e-3
    );
}

#[test]
fn register_and_scale_read_each_file_s_specimen() {
    let dir = tempfile::tempdir().unwrap();
    let c = class(dir.path());
    let out_mesh = c.dir.join("out.ply");
    let register = |source: &Path, target: &Path, extra: &[&str]| {
        gnathos()
            .arg("register")
            .arg(&c.meshes[0])
            .arg("--source-landmarks")
            .arg(source)
            .arg("--target-landmarks")
            .arg(target)
            .args(["--method", "kabsch", "--json", "-o"])
            .arg(&out_mesh)
            .args(extra)
            .output()
            .unwrap()
    };
    let err = failed(&register(&c.tps, &c.tps, &["--specimen", "1"]));
    assert!(err.contains("--ids-in-scheme-order"), "{err}");
    assert!(err.contains("--source-landmarks"), "{err}");
    let tps = ok_json(&register(
        &c.tps,
        &c.tps,
        &[
            "--specimen",
            "1",
            "--target-specimen",
            "S2",
            "--ids-in-scheme-order",
        ],
    ));
    let json = ok_json(&register(&c.json[0], &c.json[1], &[]));
    assert_close(&tps["fre"]["rms"], &json["fre"]["rms"], "register FRE");
    assert_eq!(
        tps["fre"]["ids"].as_array().unwrap().len(),
        json["fre"]["ids"].as_array().unwrap().len()
    );
    // The same specimen on both sides registers onto itself.
    let itself = ok_json(&register(
        &c.tps,
        &c.tps,
        &["--specimen", "1", "--ids-in-scheme-order"],
    ));
    assert!(itself["fre"]["rms"].as_f64().unwrap() < 1e-6, "{itself}");

    let scale = |source: &Path, target: &Path, extra: &[&str]| {
        gnathos()
            .arg("scale")
            .arg(&c.meshes[0])
            .arg("--source-landmarks")
            .arg(source)
            .arg("--target-landmarks")
            .arg(target)
            .arg("--target-mesh")
            .arg(&c.meshes[1])
            .args(["--method", "uniform", "--json", "-o"])
            .arg(&out_mesh)
            .args(extra)
            .output()
            .unwrap()
    };
    let err = failed(&scale(&c.tps, &c.tps, &["--ids-in-scheme-order"]));
    assert!(err.contains("--specimen"), "{err}");
    let tps = ok_json(&scale(
        &c.tps,
        &c.tps,
        &[
            "--specimen",
            "S1",
            "--target-specimen",
            "2",
            "--ids-in-scheme-order",
        ],
    ));
    let json = ok_json(&scale(&c.json[0], &c.json[1], &[]));
    for key in ["scale", "source_reference", "target_reference"] {
        assert_close(&tps[key], &json[key], key);
    }
}

#[test]
fn transfer_landmarks_names_a_positional_template() {
    let dir = tempfile::tempdir().unwrap();
    let c = class(dir.path());
    let transfer = |template: &Path, out: &Path, extra: &[&str]| {
        gnathos()
            .arg("transfer-landmarks")
            .arg("--template-mesh")
            .arg(&c.meshes[0])
            .arg("--template-landmarks")
            .arg(template)
            .arg("--mesh")
            .arg(&c.meshes[1])
            .args(["--samples", "500", "--json", "-o"])
            .arg(out)
            .args(extra)
            .output()
            .unwrap()
    };
    let (a, b) = (c.dir.join("from_tps.json"), c.dir.join("from_json.json"));
    let err = failed(&transfer(&c.tps, &a, &["--specimen", "1"]));
    assert!(err.contains("--ids-in-scheme-order"), "{err}");
    assert!(!a.exists(), "nothing written on error");
    ok_json(&transfer(
        &c.tps,
        &a,
        &["--specimen", "1", "--ids-in-scheme-order"],
    ));
    ok_json(&transfer(&c.json[0], &b, &[]));
    // The same landmarks at the same places (the TPS file keeps the scheme's order).
    let by_id = |p: &Path| {
        let mut v: Vec<(String, Value)> = read_json(p)["landmarks"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| (l["id"].as_str().unwrap().to_string(), l["position"].clone()))
            .collect();
        v.sort_by(|x, y| x.0.cmp(&y.0));
        v
    };
    let (la, lb) = (by_id(&a), by_id(&b));
    assert_eq!(la.len(), 31);
    assert_eq!(la, lb);
}

#[test]
fn study_manifest_keys_choose_the_specimen_and_name_positional_files() {
    let dir = tempfile::tempdir().unwrap();
    let c = class(dir.path());
    let manifest = c.dir.join("study.toml");
    let text = std::fs::read_to_string(&manifest).unwrap();
    let positional = text
        .replace(
            "landmarks = \"landmarks/S1.O1.s1.json\"",
            "landmarks = \"both.tps\"\n  specimen = \"S1\"",
        )
        .replace(
            "landmarks = \"landmarks/S2.O1.s1.json\"",
            "landmarks = \"both.tps\"\n  specimen = \"2\"",
        );
    assert_ne!(positional, text);
    let tps_manifest = c.dir.join("tps.toml");
    std::fs::write(&tps_manifest, &positional).unwrap();
    let study = |m: &Path, out: &str| {
        gnathos()
            .arg("study")
            .arg(m)
            .arg("-o")
            .arg(c.dir.join(out))
            .args(["--method", "euclidean", "--no-geodesic-edma", "--json"])
            .output()
            .unwrap()
    };
    let err = failed(&study(&tps_manifest, "out_refused"));
    assert!(err.contains("ids_in_scheme_order = true"), "{err}");
    assert!(err.contains("specimen S1"), "{err}");
    // Study-wide key.
    let wide = positional.replacen(
        "frame = \"RAS\"",
        "frame = \"RAS\"\nids_in_scheme_order = true",
        1,
    );
    assert_ne!(wide, positional);
    std::fs::write(&tps_manifest, &wide).unwrap();
    ok_json(&study(&tps_manifest, "out_tps"));
    ok_json(&study(&manifest, "out_json"));
    let results = |out: &str| std::fs::read(c.dir.join(out).join("results.json")).unwrap();
    assert_eq!(results("out_tps"), results("out_json"));
    // Per-observation key.
    let per_observation = positional
        .replace(
            "specimen = \"S1\"",
            "specimen = \"S1\"\n  ids_in_scheme_order = true",
        )
        .replace(
            "specimen = \"2\"",
            "specimen = \"2\"\n  ids_in_scheme_order = true",
        );
    std::fs::write(&tps_manifest, &per_observation).unwrap();
    ok_json(&study(&tps_manifest, "out_tps2"));
    assert_eq!(results("out_tps2"), results("out_json"));
}

#[test]
fn consensus_refuses_then_names_positional_observations() {
    let dir = tempfile::tempdir().unwrap();
    let c = class(dir.path());
    let consensus = |files: &[&Path], out: &Path, extra: &[&str]| {
        let mut cmd = gnathos();
        cmd.arg("consensus");
        for f in files {
            cmd.arg(f);
        }
        cmd.arg("--mesh")
            .arg(&c.meshes[1])
            .arg("-o")
            .arg(out)
            .arg("--json")
            .args(extra)
            .output()
            .unwrap()
    };
    let (a, b) = (c.dir.join("c_tps.json"), c.dir.join("c_json.json"));
    let err = failed(&consensus(&[&c.tps], &a, &["--specimen", "S2"]));
    assert!(err.contains("--ids-in-scheme-order"), "{err}");
    ok_json(&consensus(
        &[&c.tps, &c.tps],
        &a,
        &["--specimen", "S2", "--ids-in-scheme-order"],
    ));
    ok_json(&consensus(&[&c.json[1], &c.json[1]], &b, &[]));
    let by_id = |p: &Path| {
        let mut v: Vec<(String, Value)> = read_json(p)["landmarks"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| (l["id"].as_str().unwrap().to_string(), l["position"].clone()))
            .collect();
        v.sort_by(|x, y| x.0.cmp(&y.0));
        v
    };
    let (la, lb) = (by_id(&a), by_id(&b));
    assert_eq!(la.len(), 31);
    assert_eq!(la, lb);
}

/// `src` without the landmarks `ids`, written to `out`.
fn without(src: &Path, ids: &[&str], out: &Path) {
    let mut j = read_json(src);
    j["landmarks"]
        .as_array_mut()
        .unwrap()
        .retain(|l| !ids.contains(&l["id"].as_str().unwrap()));
    std::fs::write(out, serde_json::to_string(&j).unwrap()).unwrap();
}

#[test]
fn scale_allow_missing_lists_what_it_left_out_and_uses_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    let c = class(dir.path());
    let out_mesh = c.dir.join("scaled.ply");
    let scale = |source: &Path, target: &Path, method: &str, extra: &[&str]| {
        gnathos()
            .arg("scale")
            .arg(&c.meshes[0])
            .arg("--source-landmarks")
            .arg(source)
            .arg("--target-landmarks")
            .arg(target)
            .arg("--target-mesh")
            .arg(&c.meshes[1])
            .args(["--method", method, "--json", "-o"])
            .arg(&out_mesh)
            .args(extra)
            .output()
            .unwrap()
    };
    // Similarity with 13R absent from the target: refused, naming it; with --allow-missing
    // the fit is exactly the one on the 30 landmarks both sets have.
    let target_short = c.dir.join("target_short.json");
    without(&c.json[1], &["13R"], &target_short);
    let err = failed(&scale(&c.json[0], &target_short, "similarity", &[]));
    assert!(
        err.contains("landmark 13R") && err.contains("--allow-missing"),
        "{err}"
    );
    let partial = ok_json(&scale(
        &c.json[0],
        &target_short,
        "similarity",
        &["--allow-missing"],
    ));
    let left: Vec<String> = partial["left_out"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["what"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(left, ["landmark 13R"]);
    assert!(partial["left_out"][0]["reason"]
        .as_str()
        .unwrap()
        .contains("target"));
    let source_short = c.dir.join("source_short.json");
    without(&c.json[0], &["13R"], &source_short);
    let both_short = ok_json(&scale(&source_short, &target_short, "similarity", &[]));
    assert_eq!(both_short["left_out"].as_array().unwrap().len(), 0);
    assert_eq!(partial["transform"], both_short["transform"]);
    assert_close(&partial["scale"], &both_short["scale"], "similarity scale");

    // Uniform with 7R absent from the source: the reference length is the 1–7L geodesic
    // alone, as `gnathos geodesic` measures it.
    let no_7r = c.dir.join("no_7r.json");
    without(&c.json[0], &["7R"], &no_7r);
    let err = failed(&scale(&no_7r, &c.json[1], "uniform", &[]));
    assert!(err.contains("reference pair (1, 7R)"), "{err}");
    // Growth lists the width it cannot measure too (the third factor falls back to s).
    let err = failed(&scale(&no_7r, &c.json[1], "growth", &[]));
    assert!(err.contains("bigonial width 7L–7R"), "{err}");
    let j = ok_json(&scale(&no_7r, &c.json[1], "uniform", &["--allow-missing"]));
    assert_eq!(j["left_out"][0]["what"], "reference pair (1, 7R)");
    let g = ok_json(
        &gnathos()
            .arg("geodesic")
            .arg(&c.meshes[0])
            .arg("--from")
            .arg(format!("{}#1", c.json[0].display()))
            .arg("--to")
            .arg(format!("{}#7L", c.json[0].display()))
            .arg("--json")
            .output()
            .unwrap(),
    );
    let (r, d) = (
        j["source_reference"].as_f64().unwrap(),
        g["distance"].as_f64().unwrap(),
    );
    // Both snap to the closest surface point (the truth lies on the surface).
    assert!((r - d).abs() < 1e-6, "reference {r} vs geodesic 1-7L {d}");
    // Growth: the source's right masseter side is left out, the left one used.
    let no_13r = c.dir.join("no_13r.json");
    without(&c.json[0], &["13R"], &no_13r);
    let err = failed(&scale(&no_13r, &c.json[1], "growth", &[]));
    assert!(err.contains("masseter side 7R→13R"), "{err}");
    let j = ok_json(&scale(&no_13r, &c.json[1], "growth", &["--allow-missing"]));
    let left: Vec<&str> = j["left_out"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["what"].as_str().unwrap())
        .collect();
    assert_eq!(left, ["masseter side 7R→13R"]);
    assert!(j["growth"]["factors"].is_array(), "{j}");
}
