//! End-to-end tests of `inspect`, `convert`, `geodesic` and `synth`, run through the built binary.

use std::path::{Path, PathBuf};
use std::process::Command;

fn gnathos() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gnathos"))
}

fn real(rel: &str) -> Option<PathBuf> {
    let p = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/real"
    ))
    .join(rel);
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "SKIP: {} not found (../shared/data/real is absent)",
            p.display()
        );
        None
    }
}

fn json_of(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "command failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON on stdout")
}

/// A closed octahedron of "radius" `r` as an OFF file.
fn write_octahedron(path: &Path, r: f64) {
    let text = format!(
        "OFF\n6 8 0\n{r} 0 0\n-{r} 0 0\n0 {r} 0\n0 -{r} 0\n0 0 {r}\n0 0 -{r}\n\
         3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n"
    );
    std::fs::write(path, text).unwrap();
}

#[test]
fn inspect_real_meshes_report_header_counts_and_topology() {
    // (file, vertices, faces, genus) from the data set's README.
    let cases = [
        ("PROJ2020_jaws/Sapien.off", 5000, 9996, 0),
        ("csg-mandible-test/Bone_A.stl", 18113, 36226, 1),
        ("OpenMandible/CorticalBone.1.boundary.ply", 21472, 42992, 13),
    ];
    for (rel, v, f, genus) in cases {
        let Some(p) = real(rel) else { return };
        let j = json_of(
            &gnathos()
                .arg("inspect")
                .arg(&p)
                .arg("--json")
                .output()
                .unwrap(),
        );
        assert_eq!(j["vertices"], v, "{rel}");
        assert_eq!(j["faces"], f, "{rel}");
        assert_eq!(j["closed"], true, "{rel}");
        assert_eq!(j["components"].as_array().unwrap().len(), 1, "{rel}");
        assert_eq!(j["components"][0]["genus"], genus, "{rel}");
        assert_eq!(j["boundary_loops"], 0, "{rel}");
        assert_eq!(j["units_guess"], "millimetres", "{rel}");
        assert!(j["volume"].as_f64().unwrap() > 0.0, "{rel}");
    }
}

#[test]
fn inspect_flags_a_mesh_in_metres() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("tiny.off");
    write_octahedron(&p, 0.05); // 10 cm across: a mandible stored in metres
    let j = json_of(
        &gnathos()
            .arg("inspect")
            .arg(&p)
            .arg("--json")
            .output()
            .unwrap(),
    );
    assert_eq!(j["units_guess"], "probably_metres");
    assert!(j["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w.as_str().unwrap().contains("metres")));
    // Octahedron: V - E + F = 6 - 12 + 8 = 2, volume (4/3) r^3.
    assert_eq!(j["edges"], 12);
    let vol = j["volume"].as_f64().unwrap();
    assert!((vol - 4.0 / 3.0 * 0.05f64.powi(3)).abs() < 1e-12);
}

#[test]
fn inspect_missing_file_and_malformed_file_fail_with_exit_code_1() {
    let dir = tempfile::tempdir().unwrap();
    let out = gnathos()
        .arg("inspect")
        .arg(dir.path().join("nope.stl"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let bad = dir.path().join("bad.off");
    std::fs::write(&bad, "OFF\n3 1 0\n0 0 0\n1 0 0\n").unwrap();
    let out = gnathos().arg("inspect").arg(&bad).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.off"), "error names the file: {err}");
    assert!(err.contains("line"), "error names the line: {err}");
    // A usage error is exit code 2.
    let out = gnathos()
        .arg("inspect")
        .arg("--no-such-flag")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn convert_round_trips_through_every_format_and_is_atomic() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("o.off");
    write_octahedron(&src, 40.0);
    for ext in ["ply", "stl", "obj", "glb", "off"] {
        let out = dir.path().join(format!("o2.{ext}"));
        let j = json_of(
            &gnathos()
                .args(["convert"])
                .arg(&src)
                .arg(&out)
                .arg("--json")
                .output()
                .unwrap(),
        );
        assert_eq!(j["faces_out"], 8);
        let back = json_of(
            &gnathos()
                .arg("inspect")
                .arg(&out)
                .arg("--json")
                .output()
                .unwrap(),
        );
        assert_eq!(back["vertices"], 6, "{ext}");
        assert_eq!(back["faces"], 8, "{ext}");
        assert_eq!(back["closed"], true, "{ext}");
        let vol = back["volume"].as_f64().unwrap();
        assert!(
            (vol - 4.0 / 3.0 * 40f64.powi(3)).abs() < 1e-6 * vol,
            "{ext}: {vol}"
        );
    }
    // A failed conversion leaves an existing output untouched.
    let keep = dir.path().join("keep.ply");
    std::fs::write(&keep, b"precious").unwrap();
    let bad = dir.path().join("bad.off");
    std::fs::write(&bad, "OFF\n1 1 0\n0 0 0\n3 0 1 2\n").unwrap();
    let out = gnathos()
        .arg("convert")
        .arg(&bad)
        .arg(&keep)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(std::fs::read(&keep).unwrap(), b"precious");
}

#[test]
fn convert_largest_component_and_weld() {
    let dir = tempfile::tempdir().unwrap();
    // Two octahedra far apart, the second one smaller; plus a duplicated vertex to weld.
    let text = "OFF\n13 16 0\n2 0 0\n-2 0 0\n0 2 0\n0 -2 0\n0 0 2\n0 0 -2\n\
        11 0 0\n9 0 0\n10 1 0\n10 -1 0\n10 0 1\n10 0 -1\n2 0 0\n\
        3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 12 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n\
        3 6 8 10\n3 8 7 10\n3 7 9 10\n3 9 6 10\n3 8 6 11\n3 7 8 11\n3 9 7 11\n3 6 9 11\n";
    let src = dir.path().join("two.off");
    std::fs::write(&src, text).unwrap();
    let before = json_of(
        &gnathos()
            .arg("inspect")
            .arg(&src)
            .arg("--json")
            .output()
            .unwrap(),
    );
    assert_eq!(before["components"].as_array().unwrap().len(), 2);
    assert_eq!(before["duplicate_vertices"], 1);
    let out = dir.path().join("one.ply");
    let j = json_of(
        &gnathos()
            .arg("convert")
            .arg(&src)
            .arg(&out)
            .args(["--weld-tol", "0", "--largest-component", "--json"])
            .output()
            .unwrap(),
    );
    assert_eq!(j["welded_vertices"], 1);
    assert_eq!(j["faces_out"], 8);
    let after = json_of(
        &gnathos()
            .arg("inspect")
            .arg(&out)
            .arg("--json")
            .output()
            .unwrap(),
    );
    assert_eq!(after["components"].as_array().unwrap().len(), 1);
    assert_eq!(after["closed"], true);
    let vol = after["volume"].as_f64().unwrap();
    assert!(
        (vol - 4.0 / 3.0 * 8.0).abs() < 1e-9,
        "the larger octahedron is kept: {vol}"
    );
}

#[test]
fn geodesic_on_a_flat_grid_equals_the_straight_line() {
    // A flat 10×10 mm grid: the exact geodesic between two points is their Euclidean distance.
    let dir = tempfile::tempdir().unwrap();
    let n = 10;
    let mut text = format!("OFF\n{} {} 0\n", (n + 1) * (n + 1), 2 * n * n);
    for j in 0..=n {
        for i in 0..=n {
            text.push_str(&format!("{i} {j} 0\n"));
        }
    }
    let id = |i: usize, j: usize| j * (n + 1) + i;
    for j in 0..n {
        for i in 0..n {
            text.push_str(&format!(
                "3 {} {} {}\n",
                id(i, j),
                id(i + 1, j),
                id(i + 1, j + 1)
            ));
            text.push_str(&format!(
                "3 {} {} {}\n",
                id(i, j),
                id(i + 1, j + 1),
                id(i, j + 1)
            ));
        }
    }
    let mesh = dir.path().join("grid.off");
    std::fs::write(&mesh, text).unwrap();
    let path_csv = dir.path().join("p.csv");
    let j = json_of(
        &gnathos()
            .arg("geodesic")
            .arg(&mesh)
            .args(["--from", "1.3,2.2,0.5", "--to", "v:120", "--json", "--path"])
            .arg(&path_csv)
            .output()
            .unwrap(),
    );
    // v:120 = (10, 10, 0); the source projects to (1.3, 2.2, 0), 0.5 mm away.
    let expect = ((10.0f64 - 1.3).powi(2) + (10.0f64 - 2.2).powi(2)).sqrt();
    assert!((j["distance"].as_f64().unwrap() - expect).abs() < 1e-9);
    assert_eq!(j["method"], "exact");
    assert!((j["from"]["offset"].as_f64().unwrap() - 0.5).abs() < 1e-12);
    assert!(std::fs::read_to_string(&path_csv).unwrap().lines().count() >= 3);
    // Graph distance is longer, heat is close.
    let g = json_of(
        &gnathos()
            .arg("geodesic")
            .arg(&mesh)
            .args([
                "--from",
                "1.3,2.2,0",
                "--to",
                "v:120",
                "--method",
                "graph",
                "--json",
            ])
            .output()
            .unwrap(),
    );
    assert!(g["distance"].as_f64().unwrap() >= expect - 1e-12);
    let h = json_of(
        &gnathos()
            .arg("geodesic")
            .arg(&mesh)
            .args([
                "--from",
                "1.3,2.2,0",
                "--to",
                "v:120",
                "--method",
                "heat",
                "--json",
            ])
            .output()
            .unwrap(),
    );
    assert!((h["distance"].as_f64().unwrap() - expect).abs() < 0.1 * expect);
    // A point 8 mm off the surface is refused, naming the distance.
    let out = gnathos()
        .arg("geodesic")
        .arg(&mesh)
        .args(["--from", "5,5,8", "--to", "v:0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("8.000 mm"));
    // The distance field is written as a PLY with a scalar.
    let field = dir.path().join("f.ply");
    let out = gnathos()
        .arg("geodesic")
        .arg(&mesh)
        .args(["--from", "v:0", "--field"])
        .arg(&field)
        .output()
        .unwrap();
    assert!(out.status.success());
    let bytes = std::fs::read(&field).unwrap();
    let header = String::from_utf8_lossy(&bytes[..bytes.len().min(600)]).to_string();
    assert!(header.contains("geodesic_distance"), "{header}");
    assert!(header.contains("red"), "{header}");
}

#[test]
fn synth_is_deterministic_and_closed() {
    let dir = tempfile::tempdir().unwrap();
    let run = |sub: &str| {
        let out = dir.path().join(sub);
        let st = gnathos()
            .arg("synth")
            .arg("--out")
            .arg(&out)
            .args([
                "--specimens",
                "2",
                "--vertices",
                "3000",
                "--seed",
                "5",
                "--quiet",
            ])
            .status()
            .unwrap();
        assert!(st.success());
        out
    };
    let a = run("a");
    let b = run("b");
    for rel in [
        "meshes/S1.ply",
        "meshes/S2.ply",
        "landmarks/S2.O2.s2.json",
        "params/S1.json",
    ] {
        assert_eq!(
            std::fs::read(a.join(rel)).unwrap(),
            std::fs::read(b.join(rel)).unwrap(),
            "{rel} differs between two runs with the same seed"
        );
    }
    let j = json_of(
        &gnathos()
            .arg("inspect")
            .arg(a.join("meshes/S1.ply"))
            .arg("--json")
            .output()
            .unwrap(),
    );
    assert_eq!(j["closed"], true);
    assert_eq!(j["manifold"], true);
    assert_eq!(j["components"][0]["genus"], 0);
    let manifest = std::fs::read_to_string(a.join("study.toml")).unwrap();
    assert_eq!(manifest.matches("[[specimens]]").count(), 2);
    assert_eq!(manifest.matches("[[specimens.observations]]").count(), 8);
}
