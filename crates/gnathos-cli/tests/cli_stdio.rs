//! `-` for standard input and output wherever a mesh or landmark file is read or written
//! (issue 17, item 2): the bytes through a pipe give the same results as the file, only one
//! input may be `-`, and an output on stdout moves the printed results to stderr.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use serde_json::Value;

fn gnathos() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gnathos"))
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Runs `cmd` with `input` on its stdin.
fn piped(mut cmd: Command, input: &[u8]) -> Output {
    let mut child = cmd
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The command may refuse before reading everything (a closed pipe is fine then).
    let _ = child.stdin.take().unwrap().write_all(input);
    let out = child.wait_with_output().unwrap();
    let err = text(&out.stderr);
    assert!(!err.contains("panicked"), "a panic reached the user: {err}");
    out
}

/// A one-specimen synthetic class: (mesh, truth landmarks).
fn synth(dir: &Path) -> (PathBuf, PathBuf) {
    let out = dir.join("class");
    let st = gnathos()
        .args(["synth", "-o"])
        .arg(&out)
        .args(["--specimens", "1", "--vertices", "3000", "--seed", "3"])
        .arg("--quiet")
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(st.success());
    (
        out.join("meshes/S1.ply"),
        out.join("landmarks/S1.truth.json"),
    )
}

/// `measure --json` without its schema-independent noise: the measured pairs.
fn pairs(out: &Output) -> Value {
    assert!(out.status.success(), "{}", text(&out.stderr));
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    j["pairs"].clone()
}

#[test]
fn measure_reads_the_mesh_or_the_landmarks_from_standard_input() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, marks) = synth(dir.path());
    let from_files = gnathos()
        .args(["measure", "--method", "euclidean", "--json", "--mesh"])
        .arg(&mesh)
        .arg("--landmarks")
        .arg(&marks)
        .output()
        .unwrap();
    let truth = pairs(&from_files);
    assert!(truth.as_array().is_some_and(|a| a.len() > 10), "{truth}");

    let mut cmd = gnathos();
    cmd.args(["measure", "--method", "euclidean", "--json"])
        .args(["--mesh", "-", "--format", "ply", "--landmarks"])
        .arg(&marks);
    assert_eq!(
        pairs(&piped(cmd, &std::fs::read(&mesh).unwrap())),
        truth,
        "mesh on stdin"
    );

    // Landmark JSON on stdin is recognised without --format.
    let mut cmd = gnathos();
    cmd.args(["measure", "--method", "euclidean", "--json", "--mesh"])
        .arg(&mesh)
        .args(["--landmarks", "-"]);
    assert_eq!(
        pairs(&piped(cmd, &std::fs::read(&marks).unwrap())),
        truth,
        "landmarks on stdin"
    );

    // A mesh on stdin needs its format, and the message says how to give it.
    let mut cmd = gnathos();
    cmd.args(["measure", "--mesh", "-", "--landmarks"])
        .arg(&marks);
    let out = piped(cmd, &std::fs::read(&mesh).unwrap());
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("--format"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn only_one_input_can_be_standard_input() {
    let mut cmd = gnathos();
    cmd.args(["measure", "--mesh", "-", "--landmarks", "-", "--json"]);
    let out = piped(cmd, b"");
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("only one input") && err.contains("--mesh") && err.contains("--landmarks"),
        "{err}"
    );
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["schema"], "gnathos/error/1");

    let mut cmd = gnathos();
    cmd.args(["compare", "-", "-", "--format", "ply"]);
    let out = piped(cmd, b"");
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stderr).contains("A and B"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn landmarks_convert_streams_both_ways_and_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let (_, marks) = synth(dir.path());
    let original: Value = serde_json::from_slice(&std::fs::read(&marks).unwrap()).unwrap();
    // JSON in, fcsv out: a Slicer fiducial file on stdout, the report on stderr.
    let mut cmd = gnathos();
    cmd.args(["landmarks", "convert", "-", "-", "--format", "fcsv"]);
    let out = piped(cmd, &std::fs::read(&marks).unwrap());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let fcsv = text(&out.stdout);
    assert!(fcsv.starts_with("# Markups fiducial file"), "{fcsv}");
    assert!(
        text(&out.stderr).contains("fcsv"),
        "the report goes to stderr"
    );
    let rows = fcsv.lines().filter(|l| !l.starts_with('#')).count();
    assert_eq!(rows, original["landmarks"].as_array().unwrap().len());
    // fcsv in (named with --input-format), JSON out: the same positions as the original.
    let mut cmd = gnathos();
    cmd.args(["landmarks", "convert", "-", "-", "--input-format", "fcsv"]);
    let out = piped(cmd, fcsv.as_bytes());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let back: Value = serde_json::from_slice(&out.stdout).unwrap();
    let ids_positions = |v: &Value| -> Vec<(String, Vec<f64>)> {
        v["landmarks"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| {
                (
                    l["id"].as_str().unwrap().to_string(),
                    l["position"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|x| x.as_f64().unwrap())
                        .collect(),
                )
            })
            .collect()
    };
    assert_eq!(ids_positions(&back), ids_positions(&original));
    assert_eq!(back["frame"], original["frame"]);
}

#[test]
fn scale_writes_its_mesh_to_standard_output_and_its_report_to_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, marks) = synth(dir.path());
    let file_out = dir.path().join("unscaled.ply");
    let st = gnathos()
        .arg("scale")
        .arg(&mesh)
        .arg("--source-landmarks")
        .arg(&marks)
        .args(["--method", "unscaled", "-o"])
        .arg(&file_out)
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(st.success());
    // Mesh in on stdin, mesh out on stdout: byte-identical to the file run.
    let mut cmd = gnathos();
    cmd.args(["scale", "-", "--input-format", "ply", "--source-landmarks"])
        .arg(&marks)
        .args([
            "--method", "unscaled", "-o", "-", "--format", "ply", "--json",
        ]);
    let out = piped(cmd, &std::fs::read(&mesh).unwrap());
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(out.stdout, std::fs::read(&file_out).unwrap());
    let report: Value = serde_json::from_slice(&out.stderr).unwrap();
    assert_eq!(report["schema"], "gnathos/scale/1");
    // Two outputs on stdout are refused.
    let out = gnathos()
        .arg("scale")
        .arg(&mesh)
        .arg("--source-landmarks")
        .arg(&marks)
        .args(["--method", "unscaled", "-o", "-", "--transform", "-"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("only one output"));
}

#[test]
fn compare_reads_a_from_standard_input_and_writes_the_csv_to_standard_output() {
    let dir = tempfile::tempdir().unwrap();
    let (mesh, _) = synth(dir.path());
    let mut cmd = gnathos();
    cmd.args(["compare", "-"])
        .arg(&mesh)
        .args(["--format", "ply", "--csv", "-"]);
    let out = piped(cmd, &std::fs::read(&mesh).unwrap());
    assert!(out.status.success(), "{}", text(&out.stderr));
    let csv = text(&out.stdout);
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("vertex,x,y,z,distance"));
    let inspect = gnathos()
        .arg("inspect")
        .arg(&mesh)
        .arg("--json")
        .output()
        .unwrap();
    let j: Value = serde_json::from_slice(&inspect.stdout).unwrap();
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len() as u64, j["vertices"].as_u64().unwrap());
    // A mesh against itself: every distance is 0.
    for row in rows {
        let d: f64 = row.rsplit(',').next().unwrap().parse().unwrap();
        assert!(d.abs() < 1e-9, "{row}");
    }
    assert!(text(&out.stderr).contains("Hausdorff"), "results on stderr");
}

// Item 4: outputs (and the cheap inputs) checked before the first expensive step. Each case
// pairs an unwritable output with an input that is broken: the output must be the error
// reported, which shows it was checked before the input was read.

#[test]
fn outputs_are_checked_before_the_inputs_are_read() {
    let dir = tempfile::tempdir().unwrap();
    let broken = dir.path().join("broken.ply");
    std::fs::write(&broken, b"ply\nformat ascii 1.0\nelement vertex 99\n").unwrap();
    let missing = dir.path().join("no-such-folder");
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "compare".into(),
                broken.display().to_string(),
                broken.display().to_string(),
                "--csv".into(),
                missing.join("d.csv").display().to_string(),
            ],
            "--csv",
        ),
        (
            vec![
                "compare".into(),
                broken.display().to_string(),
                broken.display().to_string(),
                "--colored".into(),
                dir.path().display().to_string(),
            ],
            "is a folder",
        ),
        (
            vec![
                "transfer-landmarks".into(),
                "--template-mesh".into(),
                broken.display().to_string(),
                "--template-landmarks".into(),
                broken.display().to_string(),
                "--mesh".into(),
                broken.display().to_string(),
                "-o".into(),
                missing.join("x.json").display().to_string(),
            ],
            "--out",
        ),
        (
            vec![
                "landmark".into(),
                broken.display().to_string(),
                "--templates".into(),
                dir.path().display().to_string(),
                "-o".into(),
                missing.join("x.json").display().to_string(),
            ],
            "--output",
        ),
        (
            vec![
                "geodesic".into(),
                broken.display().to_string(),
                "--from".into(),
                "v:0".into(),
                "--field".into(),
                missing.join("f.ply").display().to_string(),
            ],
            "--field",
        ),
        (
            vec![
                "scale".into(),
                broken.display().to_string(),
                "--source-landmarks".into(),
                broken.display().to_string(),
                "--method".into(),
                "unscaled".into(),
                "-o".into(),
                dir.path().join("ok.ply").display().to_string(),
                "--transform".into(),
                missing.join("t.json").display().to_string(),
            ],
            "--transform",
        ),
        (
            vec![
                "register".into(),
                broken.display().to_string(),
                "--source-landmarks".into(),
                broken.display().to_string(),
                "--target-landmarks".into(),
                broken.display().to_string(),
                "-o".into(),
                missing.join("r.ply").display().to_string(),
            ],
            "--out",
        ),
    ];
    for (args, expected) in cases {
        let out = gnathos().args(&args).output().unwrap();
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains(expected) && !err.contains("element vertex"),
            "{args:?}: expected the output error ({expected}), got: {err}"
        );
    }
}

#[test]
fn landmark_reads_its_mesh_before_preparing_the_templates() {
    let dir = tempfile::tempdir().unwrap();
    // The template and the target mesh are both broken: the target's error must come first.
    let templates = dir.path().join("templates");
    std::fs::create_dir(&templates).unwrap();
    std::fs::write(
        templates.join("T.ply"),
        b"ply\nformat ascii 1.0\nelement vertex 99\n",
    )
    .unwrap();
    std::fs::write(
        templates.join("T.json"),
        br#"{"format": "gnathos-landmarks", "frame": "RAS", "landmarks": [{"id": "1", "position": [0, 0, 0]}]}"#,
    )
    .unwrap();
    let broken = dir.path().join("broken.off");
    std::fs::write(&broken, b"OFF\n3 1 0\n0 0 0\n").unwrap();
    let out = gnathos()
        .arg("landmark")
        .arg(&broken)
        .arg("--templates")
        .arg(&templates)
        .arg("-o")
        .arg(dir.path().join("out.json"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains("broken.off") && !err.contains("T.ply"),
        "{err}"
    );
}
