//! Issue 11's reported reader/writer failures, one test each, named after what broke.

use std::path::Path;

use gnathos_io::landmarks::{
    format_landmarks, parse_landmarks, LandmarkFormat, LandmarkReadError, NamedLandmarkSet, Place,
};
use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, LandmarkSet, Units};

fn err(text: &str, format: LandmarkFormat) -> LandmarkReadError {
    parse_landmarks(text, format, Path::new("bad")).unwrap_err()
}

#[test]
fn slicer_empty_string_position_for_a_skipped_point_is_read_not_refused() {
    let t = r#"{"@schema": "x markups-schema-v1.0.3.json#", "markups": [{"type": "Fiducial",
      "coordinateSystem": "LPS", "controlPoints": [
        {"id": "1", "label": "1", "position": [1.0, 2.0, 3.0], "positionStatus": "defined"},
        {"id": "2", "label": "2", "position": "", "positionStatus": "undefined"}]}]}"#;
    let s = parse_landmarks(t, LandmarkFormat::SlicerMarkupsJson, Path::new("s"))
        .unwrap()
        .remove(0)
        .set;
    assert_eq!(s.position("1"), Some(Point3::new(1.0, 2.0, 3.0)));
    assert_eq!(s.get("2").unwrap().position, None);
    // An unknown status is still refused, at its JSON path.
    let e = err(
        &t.replace("\"undefined\"", "\"skipped\""),
        LandmarkFormat::SlicerMarkupsJson,
    );
    assert!(
        e.to_string()
            .contains("$.markups[0].controlPoints[1].positionStatus"),
        "{e}"
    );
}

fn one_missing(frame: Frame) -> Vec<NamedLandmarkSet> {
    let mut s = LandmarkSet::new();
    s.frame = Some(frame);
    s.units = Some(Units::Mm);
    s.push("1", Some(Point3::new(1.0, 2.0, 3.0)));
    s.push("2", None);
    vec![NamedLandmarkSet::new(None, s)]
}

#[test]
fn missing_landmark_is_not_written_as_undefined_at_the_origin() {
    let text =
        format_landmarks(&one_missing(Frame::Ras), LandmarkFormat::SlicerMarkupsJson).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cp = &v["markups"][0]["controlPoints"][1];
    assert_eq!(cp["positionStatus"], "missing");
    assert_eq!(cp["position"], "");
    assert!(!text.contains("[0.0, 0.0, 0.0]") && !text.contains("\"undefined\""));
}

#[test]
fn ras_markups_are_written_with_identity_orientation_not_lps() {
    let text =
        format_landmarks(&one_missing(Frame::Ras), LandmarkFormat::SlicerMarkupsJson).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        v["markups"][0]["controlPoints"][0]["orientation"],
        serde_json::json!([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0])
    );
}

#[test]
fn fcsv_missing_row_has_sixteen_fields_with_position_status() {
    let text = format_landmarks(&one_missing(Frame::Lps), LandmarkFormat::Fcsv).unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows[0], "1,1,2,3,0,0,0,1,1,1,0,1,,,2,0");
    assert_eq!(rows[1], "2,nan,nan,nan,0,0,0,1,1,1,0,2,,,3,0");
    assert!(rows.iter().all(|r| r.split(',').count() == 16));
}

#[test]
fn morphologika_individuals_times_landmarks_overflow_is_an_error_not_a_panic() {
    // 2^33 × 2^33 overflows u64; the product is computed in u128 and refused.
    let t = "[individuals]\n8589934592\n[landmarks]\n3\n[dimensions]\n3\n[rawpoints]\n1 2 3\n";
    let e = err(t, LandmarkFormat::Morphologika);
    assert!(matches!(e, LandmarkReadError::CountTooLarge { .. }), "{e}");
    let t =
        "[individuals]\n8589934592\n[landmarks]\n8589934592\n[dimensions]\n3\n[rawpoints]\n1 2 3\n";
    let e = err(t, LandmarkFormat::Morphologika);
    assert!(matches!(e, LandmarkReadError::CountTooLarge { .. }), "{e}");
    assert!(e.to_string().contains("line"), "{e}");
    // 2^62 × 4 wraps to 0 in 64-bit arithmetic, which matched an empty [rawpoints] and then
    // indexed out of bounds: now refused.
    let t = "[individuals]\n4611686018427387904\n[landmarks]\n4\n[dimensions]\n3\n[rawpoints]\n";
    let e = err(t, LandmarkFormat::Morphologika);
    assert!(matches!(e, LandmarkReadError::CountTooLarge { .. }), "{e}");
}

#[test]
fn morphologika_huge_landmark_count_is_refused_before_allocating() {
    // One individual, 13 billion landmarks: the old reader allocated ids for all (≈100 GB).
    let t = "[individuals]\n1\n[landmarks]\n13000000000\n[rawpoints]\n1 2 3\n";
    match err(t, LandmarkFormat::Morphologika) {
        LandmarkReadError::CountTooLarge {
            place, declared, ..
        } => {
            assert_eq!(place, Place::Line(4));
            assert_eq!(declared, 13_000_000_000);
        }
        other => panic!("{other}"),
    }
    // Zero individuals with a huge landmark count is refused too.
    let t = "[individuals]\n0\n[landmarks]\n13000000000\n[rawpoints]\n";
    assert!(matches!(
        err(t, LandmarkFormat::Morphologika),
        LandmarkReadError::Empty { .. } | LandmarkReadError::CountTooLarge { .. }
    ));
}

#[test]
fn coordinate_1e300_is_refused_at_its_line_in_every_text_format() {
    let cases = [
        (LandmarkFormat::Tps, "LM3=2\n1 2 3\n1e300 0 0\n", 3),
        (LandmarkFormat::Pts, "Version 1.0\n2\nA 1 2 3\nB 0 1e300 0\n", 4),
        (LandmarkFormat::CsvLong, "id,x,y,z\n1,1,2,3\n2,0,0,1e300\n", 3),
        (
            LandmarkFormat::Morphologika,
            "[individuals]\n1\n[landmarks]\n2\n[rawpoints]\n1 2 3\n1e300 1 1\n",
            7,
        ),
        (
            LandmarkFormat::Fcsv,
            "# Markups fiducial file version = 5.11\n# CoordinateSystem = RAS\n1,1e300,0,0,0,0,0,1,1,1,0,1,,,2,0\n",
            3,
        ),
    ];
    for (format, text, line) in cases {
        let e = err(text, format);
        let msg = e.to_string();
        assert!(msg.contains(&format!("line {line}")), "{format}: {msg}");
        assert!(msg.contains("1e9"), "{format}: {msg}");
    }
    let j =
        r#"{"format": "gnathos-landmarks", "landmarks": [{"id": "1", "position": [1e300, 0, 0]}]}"#;
    let e = err(j, LandmarkFormat::GnathosJson);
    assert!(e.to_string().contains("$.landmarks[0].position[0]"), "{e}");
}

#[test]
fn tps_reader_marks_sets_positional_so_ids_are_never_taken_for_scheme_ids() {
    let s = parse_landmarks("LM3=1\n1 2 3\n", LandmarkFormat::Tps, Path::new("t"))
        .unwrap()
        .remove(0);
    assert!(s.set.positional);
}
