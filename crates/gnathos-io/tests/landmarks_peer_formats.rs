//! Files as 3D Slicer, R Morpho and R geomorph write them, each fixture written by hand from
//! the writer's published source (named above each fixture), read by gnathos, written back by
//! gnathos and read again. What the writers do, in short:
//!
//! - Slicer `vtkMRMLMarkupsJsonStorageNode::WriteControlPoints`: `"position": ""` and the
//!   status string for every point that is not defined; orientation identity in RAS, first two
//!   rows negated in LPS.
//! - Slicer `vtkMRMLMarkupsFiducialStorageNode` (≥ 5.2): three `#` header lines, 14 named
//!   columns and two unnamed trailing fields, position status number then 0 (file written by
//!   Slicer 5.11: `slicerio/data/F_1.fcsv`).
//! - Morpho `write.fcsv(x, slicer4.11 = TRUE)`: version 4.11, `CoordinateSystem = LPS`,
//!   `vtkMRMLMarkupsFiducialNode_<i>` ids, `0,0,0,1,1,1,0`, the row name as label,
//!   `vtkMRMLVectorVolumeNode12`; R writes a missing value as `NA`.
//! - Morpho `write.slicerjson`: jsonlite, `pretty = TRUE, auto_unbox = TRUE, digits = NA,
//!   always_decimal = TRUE`; schema v1.0.0; every point `"positionStatus": "defined"`; a
//!   missing row becomes `["NA", "NA", "NA"]`; orientation identity for RAS.
//! - Morpho `write.pts`: `Version 1.0`, the count, `S0000 x y z` rows via `write.table`.
//! - geomorph `writeland.tps`: `LM3=p`, `write.table` rows, `IMAGE=`, `ID=`, a blank line.
//! - geomorph `two.d.array` + `write.csv`: columns `"1.X","1.Y","1.Z",…`, row names first.

use std::path::Path;

use gnathos_io::landmarks::{
    format_landmarks, parse_landmarks, select_specimen, LandmarkFormat, NamedLandmarkSet,
    SpecimenError,
};
use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, SourcePlace, Units};
use serde_json::Value;

fn read(text: &str, format: LandmarkFormat, name: &str) -> Vec<NamedLandmarkSet> {
    parse_landmarks(text, format, Path::new(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// gnathos writes what it read in the same format; reading that gives the same sets.
fn rewrites_identically(sets: &[NamedLandmarkSet], format: LandmarkFormat) -> String {
    let text = format_landmarks(sets, format).unwrap();
    let back = read(&text, format, "back");
    assert_eq!(back, sets, "{text}");
    text
}

const SLICER_RAS: &str = r#"{
    "@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#",
    "markups": [
        {
            "type": "Fiducial",
            "coordinateSystem": "RAS",
            "coordinateUnits": "mm",
            "locked": false,
            "fixedNumberOfControlPoints": false,
            "labelFormat": "%N-%d",
            "lastUsedControlPointNumber": 4,
            "controlPoints": [
                { "id": "1", "label": "1", "description": "", "associatedNodeID": "vtkMRMLModelNode4",
                  "position": [1.25, 60.5, -20.0], "orientation": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                  "selected": true, "locked": false, "visibility": true, "positionStatus": "defined" },
                { "id": "2", "label": "4L", "description": "", "associatedNodeID": "",
                  "position": "", "orientation": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                  "selected": true, "locked": false, "visibility": true, "positionStatus": "missing" },
                { "id": "3", "label": "4R", "description": "", "associatedNodeID": "",
                  "position": "", "orientation": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                  "selected": true, "locked": false, "visibility": true, "positionStatus": "undefined" },
                { "id": "4", "label": "7L", "description": "", "associatedNodeID": "",
                  "position": [45.0, 10.0, 15.0], "orientation": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
                  "selected": true, "locked": false, "visibility": true, "positionStatus": "preview" }
            ],
            "measurements": [],
            "display": { "visibility": true, "opacity": 1.0, "color": [0.4, 1.0, 1.0] }
        }
    ]
}"#;

#[test]
fn slicer5_mrk_json_every_position_status_and_empty_position() {
    let sets = read(SLICER_RAS, LandmarkFormat::SlicerMarkupsJson, "s.mrk.json");
    let s = &sets[0].set;
    assert_eq!((s.frame, s.units), (Some(Frame::Ras), Some(Units::Mm)));
    assert_eq!(s.position("1"), Some(Point3::new(1.25, 60.5, -20.0)));
    for id in ["4L", "4R", "7L"] {
        assert_eq!(
            s.get(id).unwrap().position,
            None,
            "{id} is not a placed point"
        );
    }
    assert_eq!(
        s.get("4L").unwrap().place,
        Some(SourcePlace::JsonPath(
            "$.markups[0].controlPoints[1]".into()
        ))
    );
    let text = rewrites_identically(&sets, LandmarkFormat::SlicerMarkupsJson);
    // Written as Slicer writes it: identity orientation in RAS, "" + "missing" for skipped.
    let v: Value = serde_json::from_str(&text).unwrap();
    let cps = v["markups"][0]["controlPoints"].as_array().unwrap();
    for cp in cps {
        assert_eq!(
            cp["orientation"],
            serde_json::json!([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0])
        );
    }
    assert_eq!(cps[1]["position"], Value::String(String::new()));
    assert_eq!(cps[1]["positionStatus"], "missing");
    assert_eq!(cps[0]["positionStatus"], "defined");
}

#[test]
fn lps_markups_get_slicers_lps_orientation() {
    let mut sets = read(SLICER_RAS, LandmarkFormat::SlicerMarkupsJson, "s.mrk.json");
    sets[0].set.frame = Some(Frame::Lps);
    let text = format_landmarks(&sets, LandmarkFormat::SlicerMarkupsJson).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["markups"][0]["coordinateSystem"], "LPS");
    assert_eq!(
        v["markups"][0]["controlPoints"][0]["orientation"],
        serde_json::json!([-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0])
    );
}

#[test]
fn markups_coded_entry_units_and_micrometres() {
    let t = SLICER_RAS.replace(
        "\"coordinateUnits\": \"mm\"",
        "\"coordinateUnits\": [\"um\", \"UCUM\", \"micrometer\"]",
    );
    let sets = read(&t, LandmarkFormat::SlicerMarkupsJson, "um.mrk.json");
    assert_eq!(sets[0].set.units, Some(Units::Um));
    // Written back in mm, Slicer's scene unit.
    let text = format_landmarks(&sets, LandmarkFormat::SlicerMarkupsJson).unwrap();
    let back = read(&text, LandmarkFormat::SlicerMarkupsJson, "b");
    assert_eq!(back[0].set.units, Some(Units::Mm));
    let p = back[0].set.position("1").unwrap();
    assert!((p - Point3::new(0.00125, 0.0605, -0.02)).norm() < 1e-15);
}

/// Slicer 5.11's own output (rows as in slicerio's F_1.fcsv), with a skipped point (status 3)
/// and an unplaced one (status 0) whose stored coordinates are 0,0,0 — neither may become a
/// point at the origin.
const SLICER5_FCSV: &str = "# Markups fiducial file version = 5.11
# CoordinateSystem = LPS
# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID
1,-6.282824184397157,-51.06216973995272,-10.2143,0,0,0,1,1,1,0,1,,vtkMRMLScalarVolumeNode1,2,0
2,-34.42466815602836,-55.90377730496455,-10.2143,0,0,0,1,0,1,0,4L,Some description,vtkMRMLScalarVolumeNode1,2,0
3,0,0,0,0,0,0,1,1,1,0,4R,,,3,0
4,0,0,0,0,0,0,1,1,1,0,7L,,,0,0
5,40.317648628841624,24.28534799054374,-10.2143,0,0,0,1,1,1,1,\"gonion, left\",,vtkMRMLScalarVolumeNode1,2,0
";

#[test]
fn slicer5_fcsv_sixteen_fields_status_and_quoted_label() {
    let sets = read(SLICER5_FCSV, LandmarkFormat::Fcsv, "s.fcsv");
    let s = &sets[0].set;
    assert_eq!(s.frame, Some(Frame::Lps));
    assert_eq!(
        s.position("1"),
        Some(Point3::new(
            -6.282824184397157,
            -51.06216973995272,
            -10.2143
        ))
    );
    assert_eq!(s.get("4R").unwrap().position, None, "status 3 (missing)");
    assert_eq!(s.get("7L").unwrap().position, None, "status 0 (undefined)");
    assert_eq!(s.get("4R").unwrap().place, Some(SourcePlace::Line(6)));
    assert!(s.get("gonion, left").is_some(), "CsvCodec quoting");
    let text = rewrites_identically(&sets, LandmarkFormat::Fcsv);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "# Markups fiducial file version = 5.11");
    assert_eq!(lines[1], "# CoordinateSystem = LPS");
    assert_eq!(
        lines[2],
        "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID"
    );
    // 16 fields per row (the label with a comma is quoted, so count outside quotes).
    assert_eq!(lines[5], "3,nan,nan,nan,0,0,0,1,1,1,0,4R,,,3,0");
    assert_eq!(lines[3].split(',').count(), 16);
    assert!(lines[7].contains(",\"gonion, left\",,,2,0"), "{}", lines[7]);
}

/// Morpho `write.fcsv(x, slicer4.11 = TRUE)` with a missing landmark (R writes NA), and the
/// default `slicer4.11 = FALSE` header (version 4.4, `CoordinateSystem = 0`).
#[test]
fn morpho_write_fcsv_both_headers() {
    let morpho = "# Markups fiducial file version = 4.11
# CoordinateSystem = LPS
# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID
vtkMRMLMarkupsFiducialNode_1,1.5,-2,30.25,0,0,0,1,1,1,0,1,,vtkMRMLVectorVolumeNode12
vtkMRMLMarkupsFiducialNode_2,NA,NA,NA,0,0,0,1,1,1,0,4L,,vtkMRMLVectorVolumeNode12
vtkMRMLMarkupsFiducialNode_3,-0.000123,100,7,0,0,0,1,1,1,0,4R,,vtkMRMLVectorVolumeNode12
";
    let sets = read(morpho, LandmarkFormat::Fcsv, "m.fcsv");
    let s = &sets[0].set;
    assert_eq!(s.frame, Some(Frame::Lps));
    assert_eq!(s.position("1"), Some(Point3::new(1.5, -2.0, 30.25)));
    assert_eq!(s.get("4L").unwrap().position, None);
    rewrites_identically(&sets, LandmarkFormat::Fcsv);
    let old = morpho
        .replace("version = 4.11", "version = 4.4")
        .replace("CoordinateSystem = LPS", "CoordinateSystem = 0");
    assert_eq!(
        read(&old, LandmarkFormat::Fcsv, "m.fcsv")[0].set.frame,
        Some(Frame::Ras)
    );
}

/// Morpho `write.slicerjson(x, coordinateSystem = "RAS", labels = …)` as jsonlite prints it,
/// with a missing row (`NA` in R → `"NA"` strings).
#[test]
fn morpho_write_slicerjson_with_na_row() {
    let morpho = r#"{
  "@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.0.json#",
  "markups": [
    {
      "type": "Fiducial",
      "coordinateSystem": "RAS",
      "locked": true,
      "labelFormat": "%N-%d",
      "controlPoints": [
        {
          "id": "1",
          "label": "1",
          "description": "",
          "associatedNodeID": "",
          "position": [1.5, 60.0, -20.0],
          "orientation": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
          "selected": true,
          "locked": false,
          "visibility": true,
          "positionStatus": "defined"
        },
        {
          "id": "2",
          "label": "4L",
          "description": "",
          "associatedNodeID": "",
          "position": ["NA", "NA", "NA"],
          "orientation": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
          "selected": true,
          "locked": false,
          "visibility": true,
          "positionStatus": "defined"
        }
      ],
      "display": {
        "visibility": true,
        "opacity": 1.0,
        "color": [0.0, 4.0, 1.0, 1.0],
        "selectedColor": [1.0, 0.5000076, 0.5000076],
        "propertiesLabelVisibility": true,
        "glyphType": "Sphere3D",
        "snapMode": "toVisibleSurface"
      }
    }
  ]
}"#;
    let sets = read(morpho, LandmarkFormat::SlicerMarkupsJson, "m.mrk.json");
    let s = &sets[0].set;
    assert_eq!((s.frame, s.units), (Some(Frame::Ras), Some(Units::Mm)));
    assert_eq!(s.position("1"), Some(Point3::new(1.5, 60.0, -20.0)));
    assert_eq!(s.get("4L").unwrap().position, None);
    rewrites_identically(&sets, LandmarkFormat::SlicerMarkupsJson);
    // Half a point missing is refused where it is.
    let half = morpho.replace(r#"["NA", "NA", "NA"]"#, r#"[1.0, "NA", 3.0]"#);
    let e = parse_landmarks(&half, LandmarkFormat::SlicerMarkupsJson, Path::new("m"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("$.markups[0].controlPoints[1].position"), "{e}");
}

/// Morpho `write.pts(x)`: `S0000…` names are placeholders → positional; NA rows missing.
#[test]
fn morpho_write_pts_placeholder_names_are_positional() {
    let morpho = "Version 1.0\n3\nS0000 1.5 2.5 3.5\nS0001 -4 -5 -6\nS0002 NA NA NA\n";
    let sets = read(morpho, LandmarkFormat::Pts, "m.pts");
    let s = &sets[0].set;
    assert!(s.positional);
    assert_eq!(s.position("S0001"), Some(Point3::new(-4.0, -5.0, -6.0)));
    assert_eq!(s.get("S0002").unwrap().position, None);
    assert_eq!(s.get("S0002").unwrap().place, Some(SourcePlace::Line(5)));
    // write.pts(x, rownames = …) keeps real names: not positional.
    let named = morpho
        .replace("S0000", "1")
        .replace("S0001", "4L")
        .replace("S0002", "4R");
    let named = read(&named, LandmarkFormat::Pts, "n.pts");
    assert!(!named[0].set.positional);
    // gnathos writes missing as 9999 (Landmark Editor's code), which reads back as missing.
    let text = format_landmarks(&named, LandmarkFormat::Pts).unwrap();
    assert!(text.contains("4R 9999 9999 9999"));
    assert_eq!(read(&text, LandmarkFormat::Pts, "b"), named);
}

/// geomorph `writeland.tps(A, file)` for a 3 × 3 × 2 array with dimnames (current geomorph:
/// `IMAGE=` then `ID=` then a blank line); R's `write.table` prints 15 significant digits.
const GEOMORPH_TPS: &str = "LM3=3
1.5 2 3
0.333333333333333 -4 5
10 20 30
IMAGE=spec1
ID=spec1

LM3=3
1 1 1
NA NA NA
-2.5 -3 -4
IMAGE=spec2
ID=spec2

";

#[test]
fn geomorph_writeland_tps_multi_specimen_names_kept() {
    let sets = read(GEOMORPH_TPS, LandmarkFormat::Tps, "g.tps");
    assert_eq!(sets.len(), 2);
    assert_eq!(sets[0].name.as_deref(), Some("spec1"));
    assert_eq!(sets[1].name.as_deref(), Some("spec2"));
    assert!(sets.iter().all(|s| s.set.positional));
    assert_eq!(
        sets[0].set.position("2"),
        Some(Point3::new(0.333333333333333, -4.0, 5.0))
    );
    assert_eq!(sets[1].set.get("2").unwrap().position, None);
    assert_eq!(
        sets[1].set.get("3").unwrap().place,
        Some(SourcePlace::Line(11))
    );
    rewrites_identically(&sets, LandmarkFormat::Tps);
    // Choosing a specimen: by name, by 1-based index; none chosen → an error listing them.
    let by_name = select_specimen(sets.clone(), Some("spec2"), Path::new("g.tps")).unwrap();
    assert_eq!((by_name.index, by_name.count), (1, 2));
    assert_eq!(
        by_name.note(Path::new("g.tps")).as_deref(),
        Some("g.tps holds 2 specimens: using 2 ('spec2')")
    );
    let by_index = select_specimen(sets.clone(), Some("1"), Path::new("g.tps")).unwrap();
    assert_eq!(by_index.specimen.name.as_deref(), Some("spec1"));
    let e = select_specimen(sets.clone(), None, Path::new("g.tps")).unwrap_err();
    assert!(matches!(e, SpecimenError::Ambiguous { count: 2, .. }));
    assert!(e.to_string().contains("1 'spec1', 2 'spec2'"), "{e}");
    let e = select_specimen(sets, Some("3"), Path::new("g.tps")).unwrap_err();
    assert!(matches!(e, SpecimenError::NotFound { .. }), "{e}");
}

/// Older geomorph `writeland.tps` (no `IMAGE=`; `ID=` only with dimnames) and tpsDig's
/// `IMAGE=` without `ID=`: the image names the specimen.
#[test]
fn tps_image_names_a_specimen_without_id() {
    let t = "LM3=1\n1 2 3\nIMAGE=jaw_07.jpg\n";
    let sets = read(t, LandmarkFormat::Tps, "t.tps");
    assert_eq!(sets[0].name.as_deref(), Some("jaw_07.jpg"));
}

/// `write.csv(two.d.array(A))` of a geomorph array: `.X/.Y/.Z` columns, row names first.
#[test]
fn geomorph_two_d_array_csv_reads_as_positional_wide_csv() {
    let csv = "\"\",\"1.X\",\"1.Y\",\"1.Z\",\"2.X\",\"2.Y\",\"2.Z\"
\"spec1\",1.5,2,3,0.333333333333333,-4,5
\"spec2\",1,1,1,NA,NA,NA
";
    let sets = read(csv, LandmarkFormat::CsvWide, "g.csv");
    assert_eq!(sets.len(), 2);
    assert_eq!(sets[1].name.as_deref(), Some("spec2"));
    assert!(sets[0].set.positional);
    assert_eq!(sets[0].set.position("1"), Some(Point3::new(1.5, 2.0, 3.0)));
    assert_eq!(sets[1].set.get("2").unwrap().position, None);
    assert_eq!(
        sets[1].set.get("2").unwrap().place,
        Some(SourcePlace::LineColumn(3, 5))
    );
}

/// Morphologika with `[names]` (its specimen labels) and no gnathos comments: positional.
#[test]
fn morphologika_names_kept_and_positional() {
    let t = "[individuals]\n2\n[landmarks]\n2\n[dimensions]\n3\n[names]\nJaw A\nJaw B\n[rawpoints]\n'#1\n1 2 3\n4 5 6\n'#2\n7 8 9\nNA NA NA\n";
    let sets = read(t, LandmarkFormat::Morphologika, "m.txt");
    assert_eq!(sets[0].name.as_deref(), Some("Jaw A"));
    assert!(sets[1].set.positional);
    assert_eq!(sets[1].set.get("2").unwrap().position, None);
    assert_eq!(
        sets[1].set.get("2").unwrap().place,
        Some(SourcePlace::Line(16))
    );
}
