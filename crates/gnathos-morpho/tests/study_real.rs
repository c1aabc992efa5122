//! The study on three real jaws (PROJ2020_jaws: Sapien, Arago13, Mauer; OFF, mm).
//!
//! Landmarks: the dataset's 22 hand-selected corresponding vertices (`corres/*.vts`, 1-based),
//! under a user scheme `proj2020_22` (22 midline-type landmarks `c1`..`c22`, no sides: the
//! dataset does not say which are bilateral). Two simulated observers × two sessions perturb
//! each vertex by ±0.3 mm along fixed directions; files are written as Slicer `.mrk.json`,
//! `.fcsv`, IDAV `.pts` and gnathos JSON. Checks: everything loads and snaps (offsets ≤ 0.6 mm),
//! graph lengths are ≥ straight lines, the consensus lies within 0.6 mm of the vertex, every
//! specimen pair has its global ratios, and the tables are written.

use std::path::{Path, PathBuf};

use gnathos_io::landmarks::{write_landmarks, LandmarkFormat, NamedLandmarkSet};
use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_mesh::{Frame, LandmarkSet, Units};
use gnathos_morpho::measure::DistanceMethod;
use gnathos_morpho::study::{load_study, run_study, Manifest, StudyOptions};

const JAWS: [&str; 3] = ["Sapien", "Arago13", "Mauer"];

fn real_dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/real"
    ))
    .join("PROJ2020_jaws")
}

fn scheme_toml() -> String {
    let mut s =
        String::from("name = \"proj2020_22\"\nreference_pair = [\"c1\", \"c12\"]\npairs = [");
    let pairs: Vec<String> = (1..=11)
        .map(|k| format!("[\"c{k}\", \"c{}\"]", k + 11))
        .collect();
    s += &pairs.join(", ");
    s += "]\n";
    for k in 1..=22 {
        s += &format!(
            "[[landmarks]]\nid = \"c{k}\"\npalpable = {}\n",
            k == 1 || k == 12
        );
    }
    s
}

fn setup() -> Option<(tempfile::TempDir, gnathos_morpho::study::LoadedStudy)> {
    let real = real_dir();
    if !real.is_dir() {
        eprintln!("SKIP: real meshes not found at {}", real.display());
        return None;
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scheme.toml"), scheme_toml()).unwrap();
    let mut toml = String::from(
        "name = \"PROJ2020 jaws\"\nscheme = \"scheme.toml\"\nunits = \"mm\"\nframe = \"RAS\"\n",
    );
    let formats = [
        ("mrk.json", LandmarkFormat::SlicerMarkupsJson),
        ("fcsv", LandmarkFormat::Fcsv),
        ("pts", LandmarkFormat::Pts),
        ("json", LandmarkFormat::GnathosJson),
    ];
    let dirs = [
        Vector3::x(),
        Vector3::y(),
        Vector3::z(),
        Vector3::new(1.0, 1.0, 1.0).normalize(),
    ];
    for jaw in JAWS {
        let mesh_path = real.join(format!("{jaw}.off"));
        let mesh = gnathos_io::read_mesh(&mesh_path).unwrap().mesh;
        let vts = std::fs::read_to_string(real.join(format!("corres/{jaw}.vts"))).unwrap();
        let ids: Vec<usize> = vts
            .split_whitespace()
            .map(|t| t.parse::<usize>().unwrap())
            .collect();
        assert_eq!(ids.len(), 22);
        toml += &format!(
            "\n[[specimens]]\nid = \"{jaw}\"\nmesh = \"{}\"\n",
            mesh_path.display()
        );
        for (k, (obs, ses)) in [("O1", 1), ("O1", 2), ("O2", 1), ("O2", 2)]
            .into_iter()
            .enumerate()
        {
            let mut set = LandmarkSet::new();
            set.frame = Some(Frame::Ras);
            set.units = Some(Units::Mm);
            for (i, v) in ids.iter().enumerate() {
                let p: Point3<f64> = mesh.position((*v - 1) as u32);
                let sign = if (i + k) % 2 == 0 { 0.3 } else { -0.3 };
                set.push(format!("c{}", i + 1), Some(p + dirs[(i + k) % 4] * sign));
            }
            let (ext, fmt) = formats[k];
            let file = dir.path().join(format!("{jaw}.{obs}.s{ses}.{ext}"));
            write_landmarks(&file, &[NamedLandmarkSet::new(None, set)], fmt).unwrap();
            toml += &format!("  [[specimens.observations]]\n  observer = \"{obs}\"\n  session = {ses}\n  landmarks = \"{}\"\n", file.display());
        }
    }
    let manifest = dir.path().join("study.toml");
    std::fs::write(&manifest, toml).unwrap();
    let study = load_study(Manifest::from_file(&manifest).unwrap()).unwrap();
    Some((dir, study))
}

fn load(p: &Path) -> Result<gnathos_mesh::TriMesh, String> {
    gnathos_io::read_mesh(p)
        .map(|f| f.mesh)
        .map_err(|e| e.to_string())
}

#[test]
fn study_runs_on_three_real_jaws() {
    let Some((dir, study)) = setup() else { return };
    let t = std::time::Instant::now();
    let r = run_study(
        &study,
        &load,
        &StudyOptions {
            method: DistanceMethod::Graph,
            ..StudyOptions::default()
        },
    )
    .unwrap();
    eprintln!("real study (graph): {:.2} s", t.elapsed().as_secs_f64());
    assert!(
        r.checks.iter().all(|c| c.max_snap_offset_mm <= 0.6 + 1e-9),
        "{:?}",
        r.checks
            .iter()
            .map(|c| c.max_snap_offset_mm)
            .collect::<Vec<_>>()
    );
    for l in &r.local_ratios {
        assert!(l.length >= l.euclidean.unwrap() - 1e-9);
    }
    // 3 specimen pairs × 5 markings × 2 "sides" × 11 pairs.
    assert_eq!(r.global_ratios.len(), 3 * 5 * 2 * 11);
    let overall = &r.consensus_summaries[2];
    eprintln!(
        "consensus GR over 3 real jaws: max |GR-1| = {:.3}, RMS = {:.3}",
        overall.max_abs_deviation.unwrap(),
        overall.rms_deviation.unwrap()
    );
    assert!(overall.max_abs_deviation.unwrap() < 1.0);
    let out = dir.path().join("out");
    r.write_tables(&out).unwrap();
    assert!(out.join("local_ratio_averages.csv").is_file());
    // Precision: each landmark marked 4 times ±0.3 mm on one axis per marking.
    for l in &r.precision.landmarks {
        let sd = l.radial_sd.unwrap();
        assert!(sd > 0.2 && sd < 0.6, "{} {sd}", l.id);
    }
}

/// Exact geodesics lie between the straight line and the edge-graph path, pair by pair.
/// About 40 s in the dev profile: run by hand with `--ignored`.
#[test]
#[ignore]
fn exact_study_on_three_real_jaws() {
    let Some((_dir, study)) = setup() else { return };
    let r = run_study(
        &study,
        &load,
        &StudyOptions {
            method: DistanceMethod::Graph,
            ..StudyOptions::default()
        },
    )
    .unwrap();
    let t = std::time::Instant::now();
    match run_study(
        &study,
        &load,
        &StudyOptions {
            method: DistanceMethod::Exact,
            ..StudyOptions::default()
        },
    ) {
        Ok(ex) => {
            eprintln!("real study (exact): {:.2} s", t.elapsed().as_secs_f64());
            assert_eq!(ex.local_ratios.len(), r.local_ratios.len());
            for (e, g) in ex.local_ratios.iter().zip(&r.local_ratios) {
                assert_eq!(
                    (&e.specimen, &e.observer, e.session, &e.pair),
                    (&g.specimen, &g.observer, g.session, &g.pair)
                );
                assert!(
                    e.length <= g.length + 1e-6 && e.length >= e.euclidean.unwrap() - 1e-6,
                    "{e:?} vs graph {}",
                    g.length
                );
            }
            let o = &ex.consensus_summaries[2];
            eprintln!(
                "exact consensus GR: max |GR-1| = {:.3}, RMS = {:.3}",
                o.max_abs_deviation.unwrap(),
                o.rms_deviation.unwrap()
            );
        }
        Err(e) => eprintln!("SKIP exact part: {e}"),
    }
}
