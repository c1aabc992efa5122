//! Every landmark format round-trips through its writer (coordinates exact to 1e-12 mm: the
//! writers print shortest round-trip decimals), and the formats interoperate.

use std::path::Path;

use gnathos_io::landmarks::{
    format_landmarks, parse_landmarks, read_landmarks, write_landmarks, LandmarkFormat,
    NamedLandmarkSet,
};
use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, LandmarkSet, Units};

const TOL_MM: f64 = 1e-12;

fn sample(name: &str, shift: f64, with_missing: bool) -> NamedLandmarkSet {
    let mut s = LandmarkSet::new();
    s.frame = Some(Frame::Ras);
    s.units = Some(Units::Mm);
    s.push("1", Some(Point3::new(1.5 + shift, 60.2, -20.0)));
    s.push("2", Some(Point3::new(-0.1, 58.0 + shift, -35.75)));
    s.push("4L", Some(Point3::new(1.0 / 3.0, -1e-7, 123456.789)));
    s.push(
        "4R",
        if with_missing {
            None
        } else {
            Some(Point3::new(-45.0, 0.0, 2.0 + shift))
        },
    );
    NamedLandmarkSet::new(Some(name.to_string()), s)
}

fn assert_same_points(a: &LandmarkSet, b: &LandmarkSet, compare_ids: bool) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.landmarks.iter().zip(&b.landmarks) {
        if compare_ids {
            assert_eq!(x.id, y.id);
        }
        match (x.position, y.position) {
            (Some(p), Some(q)) => assert!((p - q).norm() < TOL_MM, "{} {p} vs {q}", x.id),
            (None, None) => {}
            other => panic!("missing-ness differs for {}: {other:?}", x.id),
        }
    }
}

fn roundtrip(format: LandmarkFormat, sets: &[NamedLandmarkSet]) -> Vec<NamedLandmarkSet> {
    let text = format_landmarks(sets, format).expect("format");
    parse_landmarks(&text, format, Path::new("mem")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

#[test]
fn gnathos_json_round_trip_keeps_everything() {
    let s = vec![sample("S1", 0.0, true)];
    let back = roundtrip(LandmarkFormat::GnathosJson, &s);
    assert_eq!(back, s);
}

#[test]
fn csv_long_and_wide_round_trip_several_sets() {
    let s = vec![sample("S1", 0.0, true), sample("S2", 1.0, false)];
    for f in [LandmarkFormat::CsvLong, LandmarkFormat::CsvWide] {
        let back = roundtrip(f, &s);
        assert_eq!(back.len(), 2, "{f}");
        for (a, b) in s.iter().zip(&back) {
            assert_eq!(a.name, b.name);
            assert_eq!(b.set.frame, Some(Frame::Ras));
            assert_eq!(b.set.units, Some(Units::Mm));
            assert_same_points(&a.set, &b.set, true);
        }
    }
}

#[test]
fn slicer_markups_round_trip_and_missing() {
    let s = vec![sample("S1", 0.0, true), sample("S2", 2.0, false)];
    let text = format_landmarks(&s, LandmarkFormat::SlicerMarkupsJson).unwrap();
    assert!(text.contains("markups-schema-v1.0.3.json#"));
    // A skipped landmark is written as Slicer's WriteControlPoints writes a point that is not
    // defined: an empty position and (Slicer 5's PositionMissing) status "missing".
    assert!(text.contains("\"positionStatus\": \"missing\""));
    assert!(text.contains("\"position\": \"\""));
    assert!(!text.contains("\"undefined\""));
    let back = roundtrip(LandmarkFormat::SlicerMarkupsJson, &s);
    assert_eq!(back, s);
}

#[test]
fn slicer_writer_converts_centimetres_to_mm() {
    let mut s = sample("S1", 0.0, false);
    s.set.units = Some(Units::Cm);
    let back = roundtrip(LandmarkFormat::SlicerMarkupsJson, std::slice::from_ref(&s));
    assert_eq!(back[0].set.units, Some(Units::Mm));
    let p = s.set.position("1").unwrap() * 10.0;
    assert!((back[0].set.position("1").unwrap() - p).norm() < 1e-9);
}

#[test]
fn fcsv_pts_round_trip() {
    let s = vec![sample("S1", 0.0, true)];
    for f in [LandmarkFormat::Fcsv, LandmarkFormat::Pts] {
        let back = roundtrip(f, &s);
        assert_same_points(&s[0].set, &back[0].set, true);
    }
    let back = roundtrip(LandmarkFormat::Fcsv, &s);
    assert_eq!(back[0].set.frame, Some(Frame::Ras));
}

#[test]
fn morphologika_round_trip_keeps_ids_frame_units() {
    let s = vec![sample("S1", 0.0, true), sample("S2", 1.0, false)];
    let back = roundtrip(LandmarkFormat::Morphologika, &s);
    assert_eq!(back, s);
}

#[test]
fn tps_round_trip_positions_in_order() {
    let s = vec![sample("S1", 0.0, true), sample("S2", 1.0, false)];
    let back = roundtrip(LandmarkFormat::Tps, &s);
    for (a, b) in s.iter().zip(&back) {
        assert_eq!(a.name, b.name);
        assert_same_points(&a.set, &b.set, false);
        let ids: Vec<_> = b.set.landmarks.iter().map(|l| l.id.as_str()).collect();
        assert_eq!(ids, ["1", "2", "3", "4"]);
    }
}

#[test]
fn slicer_file_in_morphologika_out_same_coordinates() {
    let dir = tempfile::tempdir().unwrap();
    let data = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/landmarks/slicer5_points.mrk.json"
    );
    let sets = read_landmarks(Path::new(data)).unwrap();
    let out = dir.path().join("out.txt");
    write_landmarks(&out, &sets, LandmarkFormat::Morphologika).unwrap();
    let back = read_landmarks(&out).unwrap();
    assert_eq!(back.len(), 1);
    assert_eq!(back[0].set.frame, Some(Frame::Lps));
    assert_same_points(&sets[0].set, &back[0].set, true);
    // And to gnathos JSON and back via the extension-based reader.
    let j = dir.path().join("out.json");
    write_landmarks(&j, &back, LandmarkFormat::GnathosJson).unwrap();
    let again = read_landmarks(&j).unwrap();
    assert_same_points(&sets[0].set, &again[0].set, true);
    // No temporary file left behind.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn read_dispatch_by_extension_and_content() {
    let dir = tempfile::tempdir().unwrap();
    let s = vec![sample("S1", 0.0, false)];
    // A Slicer document saved under plain `.json` is still read as Slicer markups.
    let p = dir.path().join("slicer.json");
    write_landmarks(&p, &s, LandmarkFormat::SlicerMarkupsJson).unwrap();
    assert_eq!(read_landmarks(&p).unwrap(), s);
    let w = dir.path().join("wide.csv");
    write_landmarks(&w, &s, LandmarkFormat::CsvWide).unwrap();
    assert_eq!(
        read_landmarks(&w).unwrap()[0].set.position("4L"),
        s[0].set.position("4L")
    );
}
