//! `Scheme::check_set`: duplicated, unknown and absent ids are errors naming the file, the id
//! and its line or JSON path; positional files need `ids_in_scheme_order`; `allow_missing`
//! lists what is absent. Files are parsed with gnathos-io so the places are real.

mod common;

use std::path::Path;

use gnathos_io::landmarks::{parse_landmarks, LandmarkFormat};
use gnathos_mesh::{LandmarkSet, SourcePlace};
use gnathos_morpho::measure::{measure_pairs, DistanceMethod, PairStatus};
use gnathos_morpho::scheme::{CheckOptions, Scheme, SchemeError, SetProblem};
use gnathos_morpho::snap::SnapOptions;

fn fcsv(rows: &[(&str, [f64; 3])]) -> String {
    let mut t = String::from("# Markups fiducial file version = 5.11\n# CoordinateSystem = RAS\n# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n");
    for (k, (id, p)) in rows.iter().enumerate() {
        t += &format!(
            "{},{},{},{},0,0,0,1,1,1,0,{id},,,2,0\n",
            k + 1,
            p[0],
            p[1],
            p[2]
        );
    }
    t
}

fn read(text: &str, format: LandmarkFormat, name: &str) -> LandmarkSet {
    parse_landmarks(text, format, Path::new(name))
        .unwrap()
        .remove(0)
        .set
}

fn problems(e: SchemeError) -> Vec<SetProblem> {
    match e {
        SchemeError::SetProblems { problems, .. } => problems,
        other => panic!("{other}"),
    }
}

fn full_marking() -> Vec<(String, [f64; 3])> {
    common::paper31_positions()
}

#[test]
fn duplicate_id_names_both_lines() {
    let mut rows = full_marking();
    // Line numbers: 3 header lines, then one row per landmark; 4L is row 4 (line 7).
    rows.push(("4L".into(), [1.0, 2.0, 3.0])); // line 35
    let rows: Vec<(&str, [f64; 3])> = rows.iter().map(|(i, p)| (i.as_str(), *p)).collect();
    let set = read(&fcsv(&rows), LandmarkFormat::Fcsv, "obs.fcsv");
    let e = Scheme::paper31()
        .check_set(&set, "obs.fcsv", &CheckOptions::default())
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("obs.fcsv line 35: duplicate id 4L (first line 7)"),
        "{msg}"
    );
    assert_eq!(
        problems(e),
        vec![SetProblem::Duplicate {
            id: "4L".into(),
            places: vec![Some(SourcePlace::Line(7)), Some(SourcePlace::Line(35))]
        }]
    );
}

#[test]
fn unknown_and_absent_ids_are_listed_at_once_with_places() {
    let rows: Vec<(String, [f64; 3])> = full_marking()
        .into_iter()
        .filter(|(id, _)| id != "9R")
        .map(|(id, p)| (if id == "5L" { "5l".to_string() } else { id }, p))
        .chain([("99L".to_string(), [0.0, 0.0, 0.0])])
        .collect();
    let rows: Vec<(&str, [f64; 3])> = rows.iter().map(|(i, p)| (i.as_str(), *p)).collect();
    let set = read(&fcsv(&rows), LandmarkFormat::Fcsv, "obs.fcsv");
    let e = Scheme::paper31()
        .check_set(&set, "obs.fcsv", &CheckOptions::default())
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("obs.fcsv line 9: unknown id 5l (did you mean 5L?)"),
        "{msg}"
    );
    assert!(msg.contains("obs.fcsv line 34: unknown id 99L"), "{msg}");
    assert!(msg.contains("obs.fcsv: id 5L is absent"), "{msg}");
    assert!(msg.contains("obs.fcsv: id 9R is absent"), "{msg}");
    assert_eq!(problems(e).len(), 4);
}

#[test]
fn allow_missing_lists_absent_ids_but_never_excuses_unknown_ones() {
    let rows: Vec<(String, [f64; 3])> = full_marking()
        .into_iter()
        .filter(|(id, _)| id != "7R")
        .collect();
    let rows: Vec<(&str, [f64; 3])> = rows.iter().map(|(i, p)| (i.as_str(), *p)).collect();
    let text = fcsv(&rows);
    let set = read(&text, LandmarkFormat::Fcsv, "obs.fcsv");
    let opts = CheckOptions {
        allow_missing: true,
        ..Default::default()
    };
    let checked = Scheme::paper31()
        .check_set(&set, "obs.fcsv", &opts)
        .unwrap();
    assert_eq!(checked.absent, ["7R"]);
    assert_eq!(
        checked.why_missing("7R").as_deref(),
        Some("landmark 7R is absent from the file")
    );
    assert!(checked.why_missing("7L").is_none());
    // An unknown id stays an error with allow_missing.
    let bad = text.replace(",4L,", ",44L,");
    let set = read(&bad, LandmarkFormat::Fcsv, "obs.fcsv");
    let e = Scheme::paper31()
        .check_set(&set, "obs.fcsv", &opts)
        .unwrap_err();
    assert!(e.to_string().contains("unknown id 44L"), "{e}");
}

fn tps(n: usize) -> String {
    let mut t = format!("LM3={n}\n");
    for (_, p) in full_marking().iter().take(n) {
        t += &format!("{} {} {}\n", p[0], p[1], p[2]);
    }
    t + "ID=spec1\n"
}

#[test]
fn tps_needs_ids_in_scheme_order_and_the_right_count() {
    let set = read(&tps(31), LandmarkFormat::Tps, "obs.tps");
    assert!(set.positional);
    let e = Scheme::paper31()
        .check_set(&set, "obs.tps", &CheckOptions::default())
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("obs.tps: the file stores no landmark ids"),
        "{msg}"
    );
    assert!(msg.contains("--ids-in-scheme-order"), "{msg}");
    let opts = CheckOptions {
        ids_in_scheme_order: true,
        ..Default::default()
    };
    let checked = Scheme::paper31().check_set(&set, "obs.tps", &opts).unwrap();
    assert!(checked.mapped_in_order && !checked.set.positional);
    // Landmark 4 of the file (line 5) became 4L, at the position the file gives.
    let l = checked.set.get("4L").unwrap();
    assert_eq!(l.place, Some(SourcePlace::Line(5)));
    let want = full_marking()[3].1;
    assert_eq!(l.position.unwrap().coords.as_slice(), &want);
    let short = read(&tps(29), LandmarkFormat::Tps, "short.tps");
    let e = Scheme::paper31()
        .check_set(&short, "short.tps", &opts)
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("29 landmarks in file order but the scheme has 31 ids"),
        "{e}"
    );
}

#[test]
fn marked_missing_landmark_gives_a_reason_not_a_silent_null() {
    let rows: Vec<(String, [f64; 3])> = full_marking();
    let rows: Vec<(&str, [f64; 3])> = rows.iter().map(|(i, p)| (i.as_str(), *p)).collect();
    // 7L (row 10 → line 13) marked missing as Slicer 5 writes it: status 3.
    let text = fcsv(&rows)
        .lines()
        .map(|l| {
            if l.contains(",7L,") {
                l.replace(",2,0", ",3,0")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let set = read(&text, LandmarkFormat::Fcsv, "obs.fcsv");
    let checked = Scheme::paper31()
        .check_set(&set, "obs.fcsv", &CheckOptions::default())
        .unwrap();
    assert_eq!(
        checked.marked_missing,
        vec![("7L".to_string(), Some(SourcePlace::Line(13)))]
    );
    let mesh = common::grid(100, 2.0, 1.0);
    let (m, _) = measure_pairs(
        &mesh,
        &checked.set,
        &Scheme::paper31(),
        None,
        DistanceMethod::Euclidean,
        &SnapOptions::default(),
        "obs.fcsv",
    )
    .unwrap();
    let p = m
        .get(&["3".into(), "7".into()], gnathos_morpho::Side::Left)
        .unwrap();
    assert_eq!(p.status, PairStatus::NotMeasured);
    assert_eq!(p.length, None);
    assert_eq!(
        p.reason.as_deref(),
        Some("landmark 7L is marked missing (line 13)")
    );
    // The left reference pair (1, 7L) is gone too: measured left pairs say why LR is absent.
    let q = m
        .get(&["2".into(), "8".into()], gnathos_morpho::Side::Left)
        .unwrap();
    assert_eq!(q.status, PairStatus::Measured);
    assert!(q.length.is_some() && q.local_ratio.is_none());
    assert!(
        q.reason
            .as_deref()
            .unwrap()
            .contains("reference pair (1, 7L) not measured"),
        "{:?}",
        q.reason
    );
    let r = m
        .get(&["2".into(), "8".into()], gnathos_morpho::Side::Right)
        .unwrap();
    assert!(r.reason.is_none() && r.local_ratio.is_some());
    let json = serde_json::to_string(p).unwrap();
    assert!(json.contains("\"status\":\"not_measured\""), "{json}");
}
