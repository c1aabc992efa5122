//! The single landmark entry point: which set of a multi-set file, conversion to a study's
//! frame and units, scheme checks, frame checks against a mesh, and errors that carry kind,
//! file and place.

use std::path::Path;

use gnathos_io::landmarks::{write_landmarks, LandmarkFormat, NamedLandmarkSet};
use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, LandmarkSet, TriMesh, Units};
use gnathos_morpho::scheme::Scheme;
use gnathos_pipeline::inputs::{load_landmarks, LoadOptions, SetChoice};

fn set(frame: Option<Frame>, units: Option<Units>, points: &[(&str, [f64; 3])]) -> LandmarkSet {
    let mut s = LandmarkSet::new();
    s.frame = frame;
    s.units = units;
    for (id, p) in points {
        s.push(*id, Some(Point3::new(p[0], p[1], p[2])));
    }
    s
}

fn write(path: &Path, sets: &[(&str, LandmarkSet)]) {
    let named: Vec<NamedLandmarkSet> = sets
        .iter()
        .map(|(n, s)| NamedLandmarkSet::new(Some(n.to_string()), s.clone()))
        .collect();
    let format = LandmarkFormat::from_path(path).unwrap();
    write_landmarks(path, &named, format).unwrap();
}

#[test]
fn chooses_the_first_the_named_or_the_holding_set() {
    let dir = tempfile::tempdir().unwrap();
    // Long CSV holds several named sets in one file.
    let p = dir.path().join("two.csv");
    let a = set(Some(Frame::Ras), Some(Units::Mm), &[("1", [1.0, 2.0, 3.0])]);
    let b = set(Some(Frame::Ras), Some(Units::Mm), &[("2", [4.0, 5.0, 6.0])]);
    write(&p, &[("A", a.clone()), ("B", b.clone())]);

    let first = load_landmarks(&p, None, None, &LoadOptions::default()).unwrap();
    assert_eq!(first.set.position("1"), Some(Point3::new(1.0, 2.0, 3.0)));
    assert_eq!(first.name.as_deref(), Some("A"));
    assert_eq!(
        first.notes.len(),
        1,
        "a note says the first of two sets is used"
    );
    assert!(
        first.notes[0].contains("2 landmark sets"),
        "{:?}",
        first.notes
    );

    let named = LoadOptions {
        set: SetChoice::Named("B".into()),
        ..LoadOptions::default()
    };
    let b_loaded = load_landmarks(&p, None, None, &named).unwrap();
    assert_eq!(b_loaded.set.position("2"), Some(Point3::new(4.0, 5.0, 6.0)));
    assert!(b_loaded.notes.is_empty());

    let holding = LoadOptions {
        set: SetChoice::WithLandmark("2".into()),
        ..LoadOptions::default()
    };
    assert_eq!(
        load_landmarks(&p, None, None, &holding)
            .unwrap()
            .name
            .as_deref(),
        Some("B")
    );

    let missing = LoadOptions {
        set: SetChoice::Named("C".into()),
        role: Some("truth landmarks".into()),
        ..LoadOptions::default()
    };
    let e = load_landmarks(&p, None, None, &missing).unwrap_err();
    assert_eq!(e.kind(), "input");
    assert_eq!(e.file(), Some(p.as_path()));
    assert!(
        e.to_string().starts_with("reading truth landmarks: ")
            && e.to_string().contains("none is named 'C'"),
        "{e}"
    );
}

#[test]
fn converts_declared_frame_and_units_to_the_study_s() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("lps_cm.json");
    write(
        &p,
        &[(
            "S1",
            set(
                Some(Frame::Lps),
                Some(Units::Cm),
                &[("1", [1.0, -2.0, 3.5])],
            ),
        )],
    );
    let options = LoadOptions {
        convert_to: Some((Frame::Ras, Units::Mm)),
        ..LoadOptions::default()
    };
    let loaded = load_landmarks(&p, None, None, &options).unwrap();
    // LPS -> RAS negates x and y; cm -> mm multiplies by 10.
    let q = loaded.set.position("1").unwrap();
    assert!((q - Point3::new(-10.0, 20.0, 35.0)).norm() < 1e-12, "{q}");
    assert_eq!(
        (loaded.set.frame, loaded.set.units),
        (Some(Frame::Ras), Some(Units::Mm))
    );
}

#[test]
fn checks_the_scheme_and_the_mesh_frame() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("odd.json");
    write(
        &p,
        &[(
            "S1",
            set(
                Some(Frame::Lps),
                None,
                &[("not-a-landmark", [0.0, 0.0, 0.0])],
            ),
        )],
    );
    let e =
        load_landmarks(&p, None, Some(&Scheme::paper31()), &LoadOptions::default()).unwrap_err();
    assert_eq!(e.kind(), "scheme", "{e}");
    assert!(e.to_string().contains("not-a-landmark"), "{e}");

    let mut mesh = TriMesh::new(
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ],
        vec![[0, 1, 2]],
    )
    .unwrap();
    mesh.set_frame(Some(Frame::Ras));
    // Issue 11: an LPS file on a RAS mesh is converted (x and y negated), with a note.
    let q = dir.path().join("lps.json");
    write(
        &q,
        &[(
            "S1",
            set(Some(Frame::Lps), Some(Units::Cm), &[("1", [1.0, 2.0, 3.0])]),
        )],
    );
    let loaded = load_landmarks(&q, Some(&mesh), None, &LoadOptions::default()).unwrap();
    assert_eq!(loaded.set.frame, Some(Frame::Ras));
    assert_eq!(loaded.set.units, Some(Units::Mm));
    assert_eq!(
        loaded.set.position("1"),
        Some(Point3::new(-10.0, -20.0, 30.0))
    );
    let note = loaded.notes.join("\n");
    assert!(
        note.contains("LPS → RAS") && note.contains("cm → mm"),
        "{note}"
    );
}

#[test]
fn malformed_files_name_kind_file_and_place() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.json");
    // The document ends inside an object: the parser stops at the start of line 2.
    std::fs::write(&p, "{\"bad\": \n").unwrap();
    let e = load_landmarks(&p, None, None, &LoadOptions::default()).unwrap_err();
    assert_eq!(e.kind(), "landmark_format");
    assert_eq!(e.file(), Some(p.as_path()));
    assert_eq!(e.place().as_deref(), Some("line 2, column 0"));

    let gone = dir.path().join("gone.json");
    let e = load_landmarks(&gone, None, None, &LoadOptions::default()).unwrap_err();
    assert_eq!(e.kind(), "io");
    assert_eq!(e.file(), Some(gone.as_path()));
}
