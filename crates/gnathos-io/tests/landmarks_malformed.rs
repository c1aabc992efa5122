//! Malformed landmark files are refused with errors naming the file, the place and what was expected.

use std::path::Path;

use gnathos_io::landmarks::{
    format_landmarks, parse_landmarks, LandmarkFormat, LandmarkReadError, Place, WriteProblem,
};
use gnathos_mesh::LandmarkSet;

fn err(format: LandmarkFormat, text: &str) -> LandmarkReadError {
    match parse_landmarks(text, format, Path::new("bad.file")) {
        Ok(v) => panic!("accepted malformed {format}: {v:?}"),
        Err(e) => {
            assert!(
                e.to_string().contains("bad.file"),
                "message names the file: {e}"
            );
            e
        }
    }
}

fn place(e: &LandmarkReadError) -> Place {
    match e {
        LandmarkReadError::Syntax { place, .. }
        | LandmarkReadError::CountMismatch { place, .. } => place.clone(),
        other => panic!("unexpected {other}"),
    }
}

#[test]
fn json_errors_give_json_paths() {
    let e = err(
        LandmarkFormat::GnathosJson,
        r#"{"format":"gnathos-landmarks","landmarks":[{"id":"1","position":[1,2]}]}"#,
    );
    assert_eq!(place(&e), Place::JsonPath("$.landmarks[0].position".into()));
    let e = err(
        LandmarkFormat::GnathosJson,
        r#"{"format":"other","landmarks":[]}"#,
    );
    assert_eq!(place(&e), Place::JsonPath("$.format".into()));
    let e = err(
        LandmarkFormat::GnathosJson,
        r#"{"format":"gnathos-landmarks","frame":"XYZ","landmarks":[]}"#,
    );
    assert!(e.to_string().contains("LPS"), "{e}");
    let e = err(LandmarkFormat::GnathosJson, "{\n  \"format\": ,\n}");
    assert!(matches!(place(&e), Place::LineColumn(2, _)), "{e}");
}

#[test]
fn slicer_errors() {
    let e = err(
        LandmarkFormat::SlicerMarkupsJson,
        r#"{"markups":[{"type":"Fiducial","coordinateSystem":"IJK","controlPoints":[]}]}"#,
    );
    assert_eq!(
        place(&e),
        Place::JsonPath("$.markups[0].coordinateSystem".into())
    );
    let e = err(
        LandmarkFormat::SlicerMarkupsJson,
        r#"{"markups":[{"type":"Fiducial","controlPoints":[{"label":"1","position":[1,"a",3]}]}]}"#,
    );
    assert_eq!(
        place(&e),
        Place::JsonPath("$.markups[0].controlPoints[0].position[1]".into())
    );
    let e = err(
        LandmarkFormat::SlicerMarkupsJson,
        r#"{"markups":[{"type":"Line","controlPoints":[]}]}"#,
    );
    assert!(matches!(e, LandmarkReadError::Empty { .. }));
}

#[test]
fn fcsv_errors() {
    let e = err(
        LandmarkFormat::Fcsv,
        "# Markups fiducial file version = 4.11\n# CoordinateSystem = 2\n",
    );
    assert_eq!(place(&e), Place::Line(2));
    let e = err(
        LandmarkFormat::Fcsv,
        "# Markups fiducial file version = 4.11\n# columns = id,label\na,1\n",
    );
    assert_eq!(place(&e), Place::Line(3));
    let e = err(
        LandmarkFormat::Fcsv,
        "# Markups fiducial file version = 4.11\nvtk,1,2,x,0,0,0,1,1,1,0,1,,\n",
    );
    assert_eq!(place(&e), Place::Line(2));
    err(LandmarkFormat::Fcsv, "id,x,y,z\n1,2,3,4\n");
}

#[test]
fn pts_count_mismatch_and_bad_lines() {
    let e = err(LandmarkFormat::Pts, "Version 1.0\n3\nS0 1 2 3\n");
    assert!(
        matches!(
            e,
            LandmarkReadError::CountMismatch {
                declared: 3,
                found: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = err(LandmarkFormat::Pts, "Version 1.0\n1\nS0 1 2\n");
    assert_eq!(place(&e), Place::Line(3));
    let e = err(LandmarkFormat::Pts, "1\nS0 1 2 3\n");
    assert_eq!(place(&e), Place::Line(1));
}

#[test]
fn tps_errors() {
    let e = err(LandmarkFormat::Tps, "LM=2\n1 2\n3 4\n");
    assert!(e.to_string().contains("LM3"), "{e}");
    let e = err(LandmarkFormat::Tps, "LM3=2\n1 2 3\nID=a\n");
    assert!(
        matches!(
            e,
            LandmarkReadError::CountMismatch {
                declared: 2,
                found: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = err(LandmarkFormat::Tps, "LM3=1\n1 2 3\nSCALE=-1\n");
    assert_eq!(place(&e), Place::Line(3));
    let e = err(LandmarkFormat::Tps, "LM3=1\n1 2 3 4\n");
    assert_eq!(place(&e), Place::Line(2));
}

#[test]
fn morphologika_errors() {
    let e = err(
        LandmarkFormat::Morphologika,
        "[individuals]\n1\n[landmarks]\n2\n[rawpoints]\n1 2 3\n",
    );
    assert!(
        matches!(
            e,
            LandmarkReadError::CountMismatch {
                declared: 2,
                found: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = err(
        LandmarkFormat::Morphologika,
        "[individuals]\n1\n[landmarks]\n1\n[dimensions]\n2\n[rawpoints]\n1 2\n",
    );
    assert!(e.to_string().contains("dimensions"), "{e}");
    err(
        LandmarkFormat::Morphologika,
        "[landmarks]\n1\n[rawpoints]\n1 2 3\n",
    );
}

#[test]
fn csv_errors() {
    let e = err(LandmarkFormat::CsvLong, "name,a,b\n1,2,3\n");
    assert_eq!(place(&e), Place::Line(1));
    let e = err(LandmarkFormat::CsvLong, "id,x,y,z\n1,2,,4\n");
    assert_eq!(place(&e), Place::Line(2));
    let e = err(LandmarkFormat::CsvWide, "specimen,1_X,1_Y\nS,1,2\n");
    assert_eq!(place(&e), Place::Line(1));
    let e = err(LandmarkFormat::CsvWide, "specimen,1_X,1_Y,1_Z\nS,1,2\n");
    assert!(matches!(e, LandmarkReadError::CountMismatch { .. }));
}

#[test]
fn writers_refuse_what_they_cannot_hold() {
    let mut s = LandmarkSet::new();
    s.push("a b", None);
    let one = vec![gnathos_io::landmarks::NamedLandmarkSet::new(None, s)];
    assert!(matches!(
        format_landmarks(&one, LandmarkFormat::SlicerMarkupsJson),
        Err(WriteProblem::FrameRequired { .. })
    ));
    assert!(matches!(
        format_landmarks(&one, LandmarkFormat::Pts),
        Err(WriteProblem::BadName { .. })
    ));
    let two = vec![one[0].clone(), one[0].clone()];
    assert!(matches!(
        format_landmarks(&two, LandmarkFormat::GnathosJson),
        Err(WriteProblem::SingleSetOnly { count: 2, .. })
    ));
    assert!(matches!(
        format_landmarks(&[], LandmarkFormat::Tps),
        Err(WriteProblem::NoSets)
    ));
}
