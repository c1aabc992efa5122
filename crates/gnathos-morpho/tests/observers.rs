//! Observers: SD, TEM, ICC and consensus on hand-built markings with known offsets (mm).

mod common;

use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_mesh::LandmarkSet;
use gnathos_morpho::observers::{consensus, precision, Observation, SpecimenObservations};
use gnathos_morpho::scheme::Scheme;
use gnathos_morpho::snap::SnapOptions;

/// The paper31 marking with `delta(id)` added to every landmark.
fn marking(observer: &str, session: u32, delta: impl Fn(&str) -> Vector3<f64>) -> Observation {
    let mut set = common::paper31_set(1.0);
    for l in &mut set.landmarks {
        l.position = l.position.map(|p| p + delta(&l.id));
    }
    Observation {
        observer: observer.into(),
        session,
        set,
    }
}

#[test]
fn sd_tem_by_hand_and_reference_pair_choice() {
    // One specimen, O1 s1/s2 and O2 s1/s2. Landmark 1 varies only in x: +a, -a (O1), +b, -b (O2).
    // Every other landmark varies by c along y the same way; 7L/7R are exact.
    let (a, b, c) = (0.3, 0.5, 1.0);
    let d = |o: usize, s: u32| {
        move |id: &str| {
            let sign = if s == 1 { 1.0 } else { -1.0 };
            match id {
                "1" => Vector3::x() * sign * if o == 1 { a } else { b },
                "7L" | "7R" => Vector3::zeros(),
                _ => Vector3::y() * sign * c,
            }
        }
    };
    let spec = SpecimenObservations {
        specimen: "S1".into(),
        observations: vec![
            marking("O1", 1, d(1, 1)),
            marking("O1", 2, d(1, 2)),
            marking("O2", 1, d(2, 1)),
            marking("O2", 2, d(2, 2)),
        ],
    };
    let scheme = Scheme::paper31();
    let r = precision(&scheme, std::slice::from_ref(&spec), None);
    let l1 = r.landmarks.iter().find(|l| l.id == "1").unwrap();
    // Values +a, -a, +b, -b: mean 0, SD = sqrt((2a² + 2b²) / 3).
    let sd = ((2.0 * a * a + 2.0 * b * b) / 3.0f64).sqrt();
    assert!((l1.sd_axis[0].unwrap() - sd).abs() < 1e-12);
    assert!(l1.sd_axis[1].unwrap().abs() < 1e-12);
    assert!((l1.radial_sd.unwrap() - sd).abs() < 1e-12);
    // Intra TEM of O1: two sessions 2a apart: sqrt((2a)² / 2) = a·sqrt 2.
    assert!((l1.intra_tem["O1"].unwrap() - a * 2f64.sqrt()).abs() < 1e-12);
    assert!((l1.intra_tem["O2"].unwrap() - b * 2f64.sqrt()).abs() < 1e-12);
    // Pooled intra: sqrt((2a² + 2b²) / 2).
    assert!((l1.intra_tem_pooled.unwrap() - (a * a + b * b).sqrt()).abs() < 1e-12);
    // Observer means coincide → inter TEM 0.
    assert!(l1.inter_tem.unwrap().abs() < 1e-12);
    // Ranking: 7L, 7R (exact) first, then 1, then the rest.
    assert_eq!(&r.ranking[..3], ["7L", "7R", "1"]);
    // Reference pair: among the palpable scheme pairs (2,8) (5,16) (7,13) (8,12) (1,7), only
    // (1,7) joins the precise landmark 1 to the exact 7.
    let reference = r.reference.unwrap();
    assert_eq!(reference.pair, ["1".to_string(), "7".to_string()]);
    assert!(!reference.fixed_by_user);
    assert!((reference.combined_sd.unwrap() - sd).abs() < 1e-12);
    let fixed = precision(&scheme, &[spec], Some(&["3".to_string(), "7".to_string()]));
    assert!(fixed.reference.unwrap().fixed_by_user);
}

#[test]
fn icc_reflects_observer_bias() {
    // Three specimens (shifted copies); O2 is offset by a constant 2 mm in x on landmark 1:
    // coordinates differ between observers, so ICC(2,1) (absolute agreement) < 1, while
    // a landmark both mark identically has ICC 1.
    let scheme = Scheme::paper31();
    let mut specs = Vec::new();
    for (k, shift) in [0.0, 7.0, -4.0].into_iter().enumerate() {
        let shifted = move |o: &str, id: &str| {
            Vector3::new(
                shift + if o == "O2" && id == "1" { 2.0 } else { 0.0 },
                shift * 0.5,
                0.0,
            )
        };
        specs.push(SpecimenObservations {
            specimen: format!("S{k}"),
            observations: vec![
                marking("O1", 1, move |id| shifted("O1", id)),
                marking("O2", 1, move |id| shifted("O2", id)),
            ],
        });
    }
    let r = precision(&scheme, &specs, None);
    let get = |id: &str| r.landmarks.iter().find(|l| l.id == id).unwrap();
    assert!((get("2").icc_inter.unwrap() - 1.0).abs() < 1e-12);
    let icc1 = get("1").icc_inter.unwrap();
    assert!(icc1 < 1.0 - 1e-6 && icc1 > 0.0, "{icc1}");
    // Inter TEM of landmark 1: two observers 2 mm apart on every specimen: 2 / sqrt 2.
    assert!((get("1").inter_tem.unwrap() - 2f64.sqrt()).abs() < 1e-12);
}

#[test]
fn consensus_is_the_mean_then_snapped() {
    let mesh = common::grid(100, 2.0, 1.0);
    let up = |h: f64| move |_: &str| Vector3::new(0.0, 0.0, h);
    let obs = vec![
        marking("O1", 1, up(0.4)),
        marking("O1", 2, up(0.2)),
        marking("O2", 1, up(-0.3)),
    ];
    let (raw, none) = consensus(&obs, None, &SnapOptions::default(), "c").unwrap();
    assert!(none.is_none());
    assert!((raw.position("5L").unwrap().z - 0.1).abs() < 1e-12);
    let (snapped, report) = consensus(&obs, Some(&mesh), &SnapOptions::default(), "c").unwrap();
    assert!(snapped.position("5L").unwrap().z.abs() < 1e-12);
    assert!((report.unwrap().max_offset_mm - 0.1).abs() < 1e-9);
    // A landmark nobody placed stays missing; one placed by some is averaged over those.
    let mut partial = obs.clone();
    for o in &mut partial {
        o.set
            .landmarks
            .iter_mut()
            .filter(|l| l.id == "9R")
            .for_each(|l| l.position = None);
    }
    partial[0]
        .set
        .landmarks
        .iter_mut()
        .filter(|l| l.id == "1")
        .for_each(|l| l.position = None);
    let (p, _) = consensus(&partial, None, &SnapOptions::default(), "c").unwrap();
    assert_eq!(p.position("9R"), None);
    assert!((p.position("1").unwrap().z - (-0.05)).abs() < 1e-12);
    let _ = LandmarkSet::new();
    let _ = Point3::<f64>::origin();
}
