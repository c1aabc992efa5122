//! The whole study on three similar specimens (flat grids scaled 1, 1.1, 0.9) marked by two
//! observers × two sessions in six landmark formats, one file in LPS and one in cm.
//! Observer noise is perpendicular to the surface only, so snapping removes it: every
//! global ratio must be exactly 1 (to 1e-9) and the asymmetry 0, while the precision analysis
//! still sees the noise and picks (1, 7) as the reference pair.

mod common;

use std::path::Path;

use gnathos_io::landmarks::{write_landmarks, LandmarkFormat, NamedLandmarkSet};
use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, LandmarkSet, TriMesh, Units};
use gnathos_morpho::measure::DistanceMethod;
use gnathos_morpho::study::{load_study, run_study, Manifest, StudyError, StudyOptions, CONSENSUS};

const SCALES: [f64; 3] = [1.0, 1.1, 0.9];

/// Surface-normal noise: small for 1 and 7L/7R, larger elsewhere, varying by marking.
fn marking(scale: f64, k: usize) -> LandmarkSet {
    let mut s = common::paper31_set(scale);
    for (i, l) in s.landmarks.iter_mut().enumerate() {
        let amp = match l.id.as_str() {
            "1" | "7L" | "7R" => 0.02,
            _ => 0.2 + 0.01 * i as f64,
        };
        let sign = if (k + i).is_multiple_of(2) { 1.0 } else { -1.0 };
        l.position = l
            .position
            .map(|p| p + gnathos_mesh::nalgebra::Vector3::z() * amp * sign);
    }
    s
}

fn to_frame_units(s: &LandmarkSet, frame: Frame, units: Units) -> LandmarkSet {
    let mut out = LandmarkSet::new();
    out.frame = Some(frame);
    out.units = Some(units);
    for l in &s.landmarks {
        out.push(
            l.id.clone(),
            l.position
                .map(|p| Frame::Ras.convert(frame, Point3::from(p.coords / units.to_mm()))),
        );
    }
    out
}

fn write_study(dir: &Path) -> std::path::PathBuf {
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::create_dir_all(dir.join("lm")).unwrap();
    let formats: [[(&str, LandmarkFormat); 4]; 3] = [
        [
            ("json", LandmarkFormat::GnathosJson),
            ("mrk.json", LandmarkFormat::SlicerMarkupsJson),
            ("fcsv", LandmarkFormat::Fcsv),
            ("csv", LandmarkFormat::CsvLong),
        ],
        [
            ("pts", LandmarkFormat::Pts),
            ("txt", LandmarkFormat::Morphologika),
            ("csv", LandmarkFormat::CsvWide),
            ("json", LandmarkFormat::GnathosJson),
        ],
        [
            ("mrk.json", LandmarkFormat::SlicerMarkupsJson),
            ("json", LandmarkFormat::GnathosJson),
            ("fcsv", LandmarkFormat::Fcsv),
            ("txt", LandmarkFormat::Morphologika),
        ],
    ];
    let mut toml = String::from(
        "name = \"three scaled grids\"\nscheme = \"paper31\"\nunits = \"mm\"\nframe = \"RAS\"\n",
    );
    for (s, scale) in SCALES.iter().enumerate() {
        let id = format!("S{}", s + 1);
        std::fs::write(dir.join(format!("meshes/{id}.grid")), format!("{scale}")).unwrap();
        toml += &format!("\n[[specimens]]\nid = \"{id}\"\nmesh = \"meshes/{id}.grid\"\n");
        for (k, (obs, ses)) in [("O1", 1), ("O1", 2), ("O2", 1), ("O2", 2)]
            .into_iter()
            .enumerate()
        {
            let (ext, fmt) = formats[s][k];
            let mut set = marking(*scale, k);
            if s == 2 && k == 0 {
                set = to_frame_units(&set, Frame::Lps, Units::Mm); // Slicer file in LPS
            }
            if s == 2 && k == 1 {
                set = to_frame_units(&set, Frame::Ras, Units::Cm); // gnathos JSON in cm
            }
            if fmt == LandmarkFormat::Pts {
                set.frame = None; // pts declares nothing: the manifest's frame applies
                set.units = None;
            }
            let file = format!("lm/{id}.{obs}.s{ses}.{ext}");
            write_landmarks(
                &dir.join(&file),
                &[NamedLandmarkSet::new(Some(id.clone()), set)],
                fmt,
            )
            .unwrap();
            toml += &format!("  [[specimens.observations]]\n  observer = \"{obs}\"\n  session = {ses}\n  landmarks = \"{file}\"\n");
        }
    }
    let p = dir.join("study.toml");
    std::fs::write(&p, toml).unwrap();
    p
}

fn load_grid(path: &Path) -> Result<TriMesh, String> {
    let s: f64 = std::fs::read_to_string(path)
        .map_err(|e| e.to_string())?
        .trim()
        .parse()
        .map_err(|_| "bad scale".to_string())?;
    Ok(common::grid(90, 2.0, s))
}

#[test]
fn scaled_specimens_give_global_ratios_of_one() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = write_study(dir.path());
    let study = load_study(Manifest::from_file(&manifest).unwrap()).unwrap();
    for method in [DistanceMethod::Euclidean, DistanceMethod::Graph] {
        let opts = StudyOptions {
            method,
            ..StudyOptions::default()
        };
        let r = run_study(&study, &load_grid, &opts).unwrap();
        assert_eq!(r.reference_pair, ["1".to_string(), "7".to_string()]);
        assert!(!r.precision.reference.as_ref().unwrap().fixed_by_user);
        // 3 specimen pairs × (4 markings + consensus) × 2 sides × 11 pairs.
        assert_eq!(r.global_ratios.len(), 3 * 5 * 2 * 11);
        for g in &r.global_ratios {
            assert!((g.global_ratio - 1.0).abs() < 1e-9, "{g:?}");
        }
        for s in r.summaries.iter().chain(&r.consensus_summaries) {
            assert!(s.max_abs_deviation.unwrap() < 1e-9 && s.rms_deviation.unwrap() < 1e-9);
        }
        assert_eq!(r.summaries[2].count, 3 * 4 * 2 * 10);
        // The marking is mirror-symmetric; the grid's diagonals are not, so edge-graph
        // lengths differ between sides (e.g. 46·√2 + 10 vs 46 + 56 mm) while straight lines agree.
        if method == DistanceMethod::Euclidean {
            for a in &r.asymmetry {
                assert!(a.asymmetry.abs() < 1e-9, "{a:?}");
            }
        }
        assert_eq!(r.local_ratio_averages.len(), 4 * 2 * 11);
        assert!(r
            .local_ratio_averages
            .iter()
            .all(|a| a.count == 3 && a.sd.unwrap() < 1e-9));
        for c in &r.checks {
            assert!(c.max_snap_offset_mm < 0.6, "{c:?}");
            assert_eq!(
                c.sides.as_ref().unwrap().verdict,
                gnathos_morpho::sides::SideVerdict::Consistent
            );
        }
        assert!(r.local_ratios.iter().any(|l| l.observer == CONSENSUS));
        // The precision analysis sees the normal noise: 1 and 7L/7R are the most precise.
        let top: Vec<&str> = r.precision.ranking[..3]
            .iter()
            .map(String::as_str)
            .collect();
        assert!(
            top.contains(&"1") && top.contains(&"7L") && top.contains(&"7R"),
            "{top:?}"
        );
        // EDMA mean forms of the consensus over the three scaled copies (scales s = 1, 1.1, 0.9):
        // each distance is d·s, so e = d²s²; Lele's estimator gives δ⁴ = ê² − 1.5 v̂ by hand.
        let edma = r.edma.as_ref().unwrap();
        assert_eq!(edma.ids.len(), 31);
        let (i, j) = (
            edma.ids.iter().position(|x| x == "1").unwrap(),
            edma.ids.iter().position(|x| x == "9R").unwrap(),
        );
        let d = common::paper31_set(1.0).position("1").unwrap()
            - common::paper31_set(1.0).position("9R").unwrap();
        let d = d.xy().norm(); // snapped to z = 0
        let e: Vec<f64> = SCALES.iter().map(|s| (d * s).powi(2)).collect();
        let em = e.iter().sum::<f64>() / 3.0;
        let v = e.iter().map(|x| (x - em).powi(2)).sum::<f64>() / 3.0;
        assert!((edma.euclidean_mean_form[i][j] - (em * em - 1.5 * v).sqrt().sqrt()).abs() < 1e-9);
        match method {
            DistanceMethod::Graph => {
                let g = edma.geodesic_mean_form.as_ref().unwrap()[i][j];
                let s1 = r
                    .local_ratios
                    .iter()
                    .find(|l| {
                        l.observer == CONSENSUS
                            && l.specimen == "S1"
                            && l.pair == ["1".to_string(), "9".to_string()]
                            && l.side == gnathos_morpho::scheme::Side::Right
                    })
                    .unwrap()
                    .length;
                assert!(
                    (g - s1 * (1.0 + 1.1 + 0.9) / 3.0).abs() < 1e-9,
                    "{g} vs {s1}"
                );
            }
            _ => assert!(edma.geodesic_mean_form.is_none()),
        }
        let out = dir.path().join(format!("out-{}", method.as_str()));
        let files = r.write_tables(&out).unwrap();
        assert_eq!(files.len(), 7);
        let gr_csv = std::fs::read_to_string(out.join("global_ratios.csv")).unwrap();
        assert_eq!(gr_csv.lines().count(), 1 + r.global_ratios.len());
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap())
                .unwrap();
        assert_eq!(json["reference_pair"][1], "7");
        // results.json reads back to the same results, and drives prediction.
        let back = gnathos_morpho::study::StudyResults::read(&out).unwrap();
        assert_eq!(back, r);
        let s1 = |pair: &[String; 2], side| {
            r.local_ratios
                .iter()
                .find(|l| {
                    l.observer == CONSENSUS
                        && l.specimen == "S1"
                        && &l.pair == pair
                        && l.side == side
                })
                .unwrap()
                .length
        };
        let measured = 57.0;
        let pred = back.predict(measured, 0.95).unwrap();
        assert_eq!(pred.len(), 22);
        for p in &pred {
            // Similar specimens: q = L(p) / L(1,7) is the same on every specimen (per side), so
            // the prediction is exact and the interval has zero width.
            let truth = s1(&p.pair, p.side) / s1(&r.reference_pair, p.side) * measured;
            assert!((p.length - truth).abs() < 1e-6, "{p:?} vs {truth}");
            assert!(p.upper.unwrap() - p.lower.unwrap() < 1e-6);
            assert_eq!(p.n, 3);
        }
    }
}

#[test]
fn manifest_problems_are_listed_together() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.grid"), "1").unwrap();
    std::fs::write(dir.path().join("a.json"), "{}").unwrap();
    let text = r#"
name = "bad"
scheme = "paper31"
units = "inch"
frame = "RAS"
reference_pair = ["1", "77"]
[[specimens]]
id = "S1"
mesh = "a.grid"
  [[specimens.observations]]
  observer = "O1"
  session = 1
  landmarks = "a.json"
[[specimens]]
id = "S1"
mesh = "missing.ply"
  [[specimens.observations]]
  observer = "O2"
  session = 0
  landmarks = "nope.json"
"#;
    let p = dir.path().join("study.toml");
    match Manifest::from_str_at(text, &p).unwrap_err() {
        StudyError::Invalid { problems, .. } => {
            let all = problems.join("\n");
            for needle in [
                "inch",
                "77",
                "used twice",
                "missing.ply",
                "nope.json",
                "session 0",
                "same (observer, session)",
            ] {
                assert!(all.contains(needle), "no '{needle}' in:\n{all}");
            }
        }
        e => panic!("{e}"),
    }
    let e = Manifest::from_str_at("name = 1", &p).unwrap_err();
    assert!(matches!(e, StudyError::Toml { .. }), "{e}");
}

#[test]
fn landmark_files_not_matching_the_scheme_are_all_reported() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = write_study(dir.path());
    // Break two files: drop 5L from one, add an unknown id to another.
    let mut a = common::paper31_set(1.0);
    a.landmarks.retain(|l| l.id != "5L");
    write_landmarks(
        &dir.path().join("lm/S1.O1.s1.json"),
        &[NamedLandmarkSet::new(None, a)],
        LandmarkFormat::GnathosJson,
    )
    .unwrap();
    let mut b = common::paper31_set(1.1);
    b.push("99L", None);
    write_landmarks(
        &dir.path().join("lm/S2.O2.s2.json"),
        &[NamedLandmarkSet::new(None, b)],
        LandmarkFormat::GnathosJson,
    )
    .unwrap();
    match load_study(Manifest::from_file(&manifest).unwrap()).unwrap_err() {
        StudyError::Invalid { problems, .. } => {
            assert_eq!(problems.len(), 2, "{problems:?}");
            assert!(problems[0].contains("S1.O1.s1.json") && problems[0].contains("5L"));
            assert!(problems[1].contains("S2.O2.s2.json") && problems[1].contains("99L"));
        }
        e => panic!("{e}"),
    }
}

/// The grid of `load_grid` with smooth bumps (z = 2.5 sin(x/9) cos(y/13) mm), so geodesics
/// bend and the observers' z-noise snaps to different surface points on every marking.
fn load_bumpy(path: &Path) -> Result<TriMesh, String> {
    let g = load_grid(path)?;
    let pos: Vec<[f64; 3]> = g
        .positions()
        .iter()
        .map(|p| [p.x, p.y, 2.5 * (p.x / 9.0).sin() * (p.y / 13.0).cos()])
        .collect();
    let faces: Vec<[u32; 3]> = g.faces().to_vec();
    let mut m = TriMesh::from_arrays(&pos, &faces).map_err(|e| e.to_string())?;
    m.set_frame(Some(Frame::Ras));
    m.set_units(Some(Units::Mm));
    Ok(m)
}

/// `measure_specimen` computes every marking's pair lengths and the geodesic EDMA form in one
/// exact `pair_distances` call per specimen; the old path (one `measure_pairs` per marking,
/// one `specimen_form_matrix` for the form) must give the same numbers to 1e-12 relative.
#[test]
fn batched_specimen_matches_one_marking_at_a_time() {
    use gnathos_morpho::edma::specimen_form_matrix;
    use gnathos_morpho::measure::measure_pairs;
    use gnathos_morpho::observers::consensus;
    use gnathos_morpho::study::{measure_specimen, plan_study};
    let dir = tempfile::tempdir().unwrap();
    let manifest = write_study(dir.path());
    let study = load_study(Manifest::from_file(&manifest).unwrap()).unwrap();
    let opts = StudyOptions::default(); // exact, geodesic EDMA on
    assert_eq!(opts.method, DistanceMethod::Exact);
    assert!(opts.geodesic_edma);
    let plan = plan_study(&study, &opts);
    let index = 1; // scale 1.1
    let new = measure_specimen(&study, &plan, index, &load_bumpy, &opts).unwrap();
    // The old path, by hand.
    let mesh = load_bumpy(&study.checked.manifest.specimens[index].mesh).unwrap();
    let obs = &study.specimens[index].observations;
    let (cons, _) = consensus(obs, Some(&mesh), &opts.snap, "c").unwrap();
    let scheme = &study.checked.scheme;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0);
    let mut records = new.local_ratios.iter();
    let mut distinct_points = std::collections::BTreeSet::new();
    for (observer, session, set) in obs
        .iter()
        .map(|o| (o.observer.as_str(), o.session, &o.set))
        .chain(std::iter::once((CONSENSUS, 0, &cons)))
    {
        let (m, report) = measure_pairs(
            &mesh,
            set,
            scheme,
            Some(&plan.reference_pair),
            DistanceMethod::Exact,
            &opts.snap,
            "old",
        )
        .unwrap();
        for l in &report.landmarks {
            distinct_points.insert((l.surface_point.face, l.surface_point.bary.map(f64::to_bits)));
        }
        for p in &m.pairs {
            let r = records.next().unwrap();
            assert_eq!((r.observer.as_str(), r.session), (observer, session));
            assert_eq!((&r.pair, r.side), (&p.pair, p.side));
            assert!(close(r.length, p.length.unwrap()), "{r:?} vs {p:?}");
            assert!(
                close(r.local_ratio, p.local_ratio.unwrap()),
                "{r:?} vs {p:?}"
            );
            assert!(r.length > r.euclidean.unwrap() - 1e-9, "{r:?}");
        }
    }
    assert!(records.next().is_none());
    // The markings really differ (else the batch would share everything trivially): the
    // noise has two sign patterns (sessions 1 and 2 repeat them), plus the consensus.
    assert_eq!(distinct_points.len(), 3 * 31);
    let old_form = specimen_form_matrix(
        &mesh,
        &cons,
        &plan.edma_ids,
        DistanceMethod::Exact,
        &opts.snap,
        "c",
    )
    .unwrap();
    let form = new.geodesic_form.as_ref().unwrap();
    assert_eq!(form.len(), 31);
    let mut bent = 0;
    for (i, row) in form.iter().enumerate() {
        for (j, &x) in row.iter().enumerate() {
            assert!(
                close(x, old_form[(i, j)]),
                "({i}, {j}): {x} vs {}",
                old_form[(i, j)]
            );
            let e = new.euclidean_form.as_ref().unwrap()[i][j];
            assert!(x >= e - 1e-9);
            if x > e * (1.0 + 1e-4) {
                bent += 1;
            }
        }
    }
    assert!(bent > 100, "geodesics should bend over the bumps: {bent}");
}
