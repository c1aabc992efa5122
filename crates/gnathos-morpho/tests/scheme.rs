//! Schemes: paper31 contents, TOML schemes, validation listing every problem.

use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::LandmarkSet;
use gnathos_morpho::scheme::{Scheme, SchemeError, Side};

#[test]
fn paper31_has_31_ids_and_11_pairs_per_side() {
    let s = Scheme::paper31();
    let ids = s.ids();
    assert_eq!(ids.len(), 31);
    assert_eq!(&ids[..5], ["1", "2", "3", "4L", "4R"]);
    assert_eq!(s.pairs.len(), 11);
    assert_eq!(s.reference_pair, ["1".to_string(), "7".to_string()]);
    assert_eq!(
        s.pair_ids(&["3".into(), "7".into()], Side::Left).unwrap(),
        ["3".to_string(), "7L".to_string()]
    );
    assert_eq!(
        s.pair_ids(&["4".into(), "17".into()], Side::Right).unwrap(),
        ["4R".to_string(), "17R".to_string()]
    );
    assert_eq!(
        s.classify("12R").map(|(d, side)| (d.id.as_str(), side)),
        Some(("12", Side::Right))
    );
    assert_eq!(s.classify("2").map(|(_, side)| side), Some(Side::Midline));
    assert!(s.classify("2L").is_none());
    assert!(
        s.def("1").unwrap().palpable
            && s.def("7").unwrap().palpable
            && !s.def("9").unwrap().palpable
    );
    s.check().unwrap();
}

#[test]
fn validation_lists_missing_duplicate_and_unknown_at_once() {
    let s = Scheme::paper31();
    let mut set = LandmarkSet::new();
    for id in s.ids() {
        if id != "5L" && id != "9R" {
            set.push(id, Some(Point3::origin()));
        }
    }
    set.push("3", None);
    set.push("18L", None);
    set.push("x", None);
    let e = s.validate(&set, "obs.json").unwrap_err();
    match &e {
        SchemeError::Mismatch {
            missing,
            duplicated,
            unknown,
            ..
        } => {
            assert_eq!(missing, &["5L", "9R"]);
            assert_eq!(duplicated, &["3"]);
            assert_eq!(unknown, &["18L", "x"]);
        }
        other => panic!("{other}"),
    }
    let msg = e.to_string();
    assert!(
        msg.contains("obs.json")
            && msg.contains("5L")
            && msg.contains("18L")
            && msg.contains("duplicated [3]"),
        "{msg}"
    );
    // A complete set with unplaced landmarks is valid: missing positions are not missing ids.
    let mut ok = LandmarkSet::new();
    for id in s.ids() {
        ok.push(id, None);
    }
    s.validate(&ok, "ok").unwrap();
}

#[test]
fn toml_scheme_round_trip_and_errors() {
    let text = r#"
name = "mini"
reference_pair = ["a", "b"]
pairs = [["a", "b"], ["a", "c"]]
[[landmarks]]
id = "a"
palpable = true
name = "pogonion"
[[landmarks]]
id = "b"
bilateral = true
palpable = true
[[landmarks]]
id = "c"
bilateral = true
definition = "the deepest point"
"#;
    let s = Scheme::from_toml_str(text, Path::new("mini.toml")).unwrap();
    assert_eq!(s.ids(), ["a", "bL", "bR", "cL", "cR"]);
    assert_eq!(s.def("a").unwrap().name.as_deref(), Some("pogonion"));
    let back = Scheme::from_toml_str(&toml_string(&s), Path::new("x")).unwrap();
    assert_eq!(back, s);

    let bad = r#"
name = "bad"
reference_pair = ["a", "z"]
pairs = [["a", "a"], ["q", "a"]]
[[landmarks]]
id = "a"
[[landmarks]]
id = "a"
"#;
    match Scheme::from_toml_str(bad, Path::new("bad.toml")).unwrap_err() {
        SchemeError::Invalid { problems, .. } => {
            assert!(problems.len() >= 4, "{problems:?}");
        }
        other => panic!("{other}"),
    }
    let e = Scheme::from_toml_str("name = 3", Path::new("syntax.toml")).unwrap_err();
    assert!(e.to_string().contains("syntax.toml"), "{e}");
}

fn toml_string(s: &Scheme) -> String {
    // Minimal serializer for the test (the crate reads TOML, it does not need to write it).
    let mut out = format!(
        "name = {:?}\nreference_pair = [{:?}, {:?}]\npairs = [",
        s.name, s.reference_pair[0], s.reference_pair[1]
    );
    out += &s
        .pairs
        .iter()
        .map(|p| format!("[{:?}, {:?}]", p[0], p[1]))
        .collect::<Vec<_>>()
        .join(", ");
    out += "]\n";
    for l in &s.landmarks {
        out += &format!(
            "[[landmarks]]\nid = {:?}\nbilateral = {}\npalpable = {}\n",
            l.id, l.bilateral, l.palpable
        );
        if let Some(n) = &l.name {
            out += &format!("name = {n:?}\n");
        }
        if let Some(d) = &l.definition {
            out += &format!("definition = {d:?}\n");
        }
    }
    out
}
