//! Readers on hand-written files in each format's own layout (independent of our writers).

use std::path::Path;

use gnathos_io::landmarks::read_landmarks;
use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, Units};

fn data(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/landmarks")
        .join(name)
}

#[test]
fn slicer5_markups_statuses_and_types() {
    let sets = read_landmarks(&data("slicer5_points.mrk.json")).unwrap();
    assert_eq!(sets.len(), 1, "the Line markup is skipped");
    let s = &sets[0].set;
    assert_eq!(s.frame, Some(Frame::Lps));
    assert_eq!(s.units, Some(Units::Mm));
    let ids: Vec<_> = s.landmarks.iter().map(|l| l.id.as_str()).collect();
    assert_eq!(ids, ["1", "4L", "4R", "7L"]);
    assert_eq!(s.position("1"), Some(Point3::new(-1.25, -60.5, -20.0)));
    assert_eq!(s.position("4R"), None, "undefined is missing");
    assert_eq!(s.position("7L"), None, "preview is missing");
}

#[test]
fn legacy_fcsv_numeric_code_zero_is_ras() {
    let s = &read_landmarks(&data("legacy_numeric_ras.fcsv")).unwrap()[0].set;
    assert_eq!(s.frame, Some(Frame::Ras));
    assert_eq!(s.position("1"), Some(Point3::new(1.5, -2.25, 3.0)));
    assert_eq!(s.position("4L"), Some(Point3::new(10.0, 20.0, 30.0)));
}

#[test]
fn fcsv_columns_line_maps_reordered_columns() {
    let s = &read_landmarks(&data("reordered_columns_lps.fcsv")).unwrap()[0].set;
    assert_eq!(s.frame, Some(Frame::Lps));
    assert_eq!(s.position("1"), Some(Point3::new(1.0, 2.0, 3.0)));
    assert_eq!(s.position("2"), Some(Point3::new(-4.0, -5.0, -6.0)));
}

#[test]
fn pts_flag_column_and_9999_missing() {
    let s = &read_landmarks(&data("landmark_editor.pts")).unwrap()[0].set;
    assert_eq!(s.position("S0000"), Some(Point3::new(1.5, 2.5, 3.5)));
    assert_eq!(s.position("S0001"), Some(Point3::new(-4.0, -5.0, -6.0)));
    assert_eq!(s.get("S0002").unwrap().position, None);
}

#[test]
fn tps_scale_applied_and_negative_is_not_missing() {
    let sets = read_landmarks(&data("scaled_negative.tps")).unwrap();
    assert_eq!(sets.len(), 2);
    assert_eq!(sets[0].name.as_deref(), Some("spec A"));
    assert_eq!(
        sets[0].set.position("1"),
        Some(Point3::new(5.0, -10.0, 15.0))
    );
    assert_eq!(
        sets[0].set.position("2"),
        Some(Point3::new(-0.5, -0.5, -0.5))
    );
    assert_eq!(sets[1].set.position("1"), Some(Point3::new(1.0, 2.0, 3.0)));
    assert_eq!(sets[1].set.get("2").unwrap().position, None);
}

#[test]
fn morphologika_without_gnathos_comments() {
    let sets = read_landmarks(&data("geomorph_style.txt")).unwrap();
    assert_eq!(sets.len(), 2);
    assert_eq!(sets[1].name.as_deref(), Some("second"));
    assert_eq!(
        sets[1].set.position("2"),
        Some(Point3::new(10.0, 11.0, 12.0))
    );
    assert_eq!(sets[0].set.frame, None);
}

#[test]
fn csv_long_with_header_order_and_metadata() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("a.csv");
    std::fs::write(
        &p,
        "# frame = LPS\n# units = cm\nz,y,x,id\n3,2,1,\"1\"\n,,,4L\n",
    )
    .unwrap();
    let s = &read_landmarks(&p).unwrap()[0].set;
    assert_eq!((s.frame, s.units), (Some(Frame::Lps), Some(Units::Cm)));
    assert_eq!(s.position("1"), Some(Point3::new(1.0, 2.0, 3.0)));
    assert_eq!(s.get("4L").unwrap().position, None);
}
