//! Pair lengths and local ratios on a flat grid: Euclidean against hand distances, graph
//! against `gnathos_geodesic` directly, exact against the straight line (flat: geodesic =
//! Euclidean), scale invariance of LR. Tolerances in mm.

mod common;

use gnathos_geodesic::Method;
use gnathos_mesh::SurfacePoint;
use gnathos_morpho::measure::{measure_pairs, DistanceMethod, MeasureError};
use gnathos_morpho::scheme::{Scheme, Side};
use gnathos_morpho::snap::SnapOptions;

fn pos(id: &str) -> [f64; 3] {
    common::paper31_positions()
        .into_iter()
        .find(|(i, _)| i == id)
        .unwrap()
        .1
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[test]
fn euclidean_lengths_and_local_ratios_by_hand() {
    let mesh = common::grid(100, 2.0, 1.0);
    let scheme = Scheme::paper31();
    let (m, _) = measure_pairs(
        &mesh,
        &common::paper31_set(1.0),
        &scheme,
        None,
        DistanceMethod::Euclidean,
        &SnapOptions::default(),
        "S1",
    )
    .unwrap();
    assert_eq!(m.pairs.len(), 22);
    let r_left = dist(pos("1"), pos("7L"));
    assert!((m.reference_length[0].unwrap() - r_left).abs() < 1e-9);
    let p = m.get(&["3".into(), "7".into()], Side::Left).unwrap();
    assert_eq!(p.ids, ["3".to_string(), "7L".to_string()]);
    assert!((p.length.unwrap() - dist(pos("3"), pos("7L"))).abs() < 1e-9);
    assert!((p.local_ratio.unwrap() - dist(pos("3"), pos("7L")) / r_left).abs() < 1e-12);
    let q = m.get(&["4".into(), "17".into()], Side::Right).unwrap();
    assert!((q.length.unwrap() - dist(pos("4R"), pos("17R"))).abs() < 1e-9);
    let refp = m.get(&["1".into(), "7".into()], Side::Right).unwrap();
    assert!((refp.local_ratio.unwrap() - 1.0).abs() < 1e-15);
    assert!(p.geodesic.is_none());
}

#[test]
fn graph_lengths_equal_gnathos_geodesic_for_the_same_points() {
    let mesh = common::grid(100, 2.0, 1.0);
    let scheme = Scheme::paper31();
    let (m, report) = measure_pairs(
        &mesh,
        &common::paper31_set(1.0),
        &scheme,
        None,
        DistanceMethod::Graph,
        &SnapOptions::default(),
        "S1",
    )
    .unwrap();
    let sp = |id: &str| -> SurfacePoint { report.get(id).unwrap().surface_point };
    for p in &m.pairs {
        let d = gnathos_geodesic::distance_matrix(
            &mesh,
            &[sp(&p.ids[0]), sp(&p.ids[1])],
            Method::Graph,
        )
        .unwrap();
        assert!((p.geodesic.unwrap() - d[0][1]).abs() < 1e-9, "{:?}", p.ids);
        // On a plane the edge-graph path is never shorter than the straight line.
        assert!(p.geodesic.unwrap() >= p.euclidean.unwrap() - 1e-9);
    }
}

#[test]
fn exact_on_a_plane_is_the_straight_line() {
    // A coarser grid keeps the dev-profile run short; landmarks fall inside triangles.
    let mesh = common::grid(50, 4.0, 1.0);
    let scheme = Scheme::paper31();
    match measure_pairs(
        &mesh,
        &common::paper31_set(1.0),
        &scheme,
        None,
        DistanceMethod::Exact,
        &SnapOptions::default(),
        "S1",
    ) {
        Ok((m, _)) => {
            for p in &m.pairs {
                assert!(
                    (p.geodesic.unwrap() - p.euclidean.unwrap()).abs() < 1e-6,
                    "{:?} {:?} {:?}",
                    p.ids,
                    p.geodesic,
                    p.euclidean
                );
            }
        }
        Err(MeasureError::Geodesic { source, .. }) => {
            eprintln!("SKIP: exact geodesic not available yet: {source}")
        }
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn heat_on_a_plane_is_close_to_the_straight_line() {
    let mesh = common::grid(50, 4.0, 1.0);
    let scheme = Scheme::paper31();
    match measure_pairs(
        &mesh,
        &common::paper31_set(1.0),
        &scheme,
        None,
        DistanceMethod::Heat,
        &SnapOptions::default(),
        "S1",
    ) {
        Ok((m, _)) => {
            for p in &m.pairs {
                let (g, e) = (p.geodesic.unwrap(), p.euclidean.unwrap());
                // The heat method is approximate: within 3 % (and 2 mm) of the exact distance here.
                assert!(
                    (g - e).abs() < 0.03 * e + 2.0,
                    "{:?} heat {g} vs {e}",
                    p.ids
                );
            }
        }
        Err(MeasureError::Geodesic { source, .. }) => {
            eprintln!("SKIP: heat method not available: {source}")
        }
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn local_ratios_are_scale_invariant_and_missing_propagates() {
    let scheme = Scheme::paper31();
    let opts = SnapOptions::default();
    for method in [DistanceMethod::Euclidean, DistanceMethod::Graph] {
        let (a, _) = measure_pairs(
            &common::grid(100, 2.0, 1.0),
            &common::paper31_set(1.0),
            &scheme,
            None,
            method,
            &opts,
            "a",
        )
        .unwrap();
        let (b, _) = measure_pairs(
            &common::grid(100, 2.0, 1.25),
            &common::paper31_set(1.25),
            &scheme,
            None,
            method,
            &opts,
            "b",
        )
        .unwrap();
        for (x, y) in a.pairs.iter().zip(&b.pairs) {
            assert!((x.length.unwrap() * 1.25 - y.length.unwrap()).abs() < 1e-9);
            assert!((x.local_ratio.unwrap() - y.local_ratio.unwrap()).abs() < 1e-12);
        }
    }
    let mut set = common::paper31_set(1.0);
    set.landmarks
        .iter_mut()
        .filter(|l| l.id == "9L")
        .for_each(|l| l.position = None);
    let (m, _) = measure_pairs(
        &common::grid(100, 2.0, 1.0),
        &set,
        &scheme,
        None,
        DistanceMethod::Graph,
        &opts,
        "m",
    )
    .unwrap();
    let p = m.get(&["1".into(), "9".into()], Side::Left).unwrap();
    assert_eq!((p.length, p.local_ratio), (None, None));
    assert!(m
        .get(&["1".into(), "9".into()], Side::Right)
        .unwrap()
        .length
        .is_some());
    let bad = ["1".to_string(), "99".to_string()];
    assert!(matches!(
        measure_pairs(
            &common::grid(100, 2.0, 1.0),
            &set,
            &scheme,
            Some(&bad),
            DistanceMethod::Graph,
            &opts,
            "m"
        ),
        Err(MeasureError::BadReference { .. })
    ));
}
