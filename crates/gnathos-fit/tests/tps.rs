//! Thin-plate spline: landmark-exact (1e-9 mm), identity for identical landmarks, exact for an
//! affine target everywhere, JSON round trip, singular configurations refused.
mod common;
use common::*;
use gnathos_fit::{correspondences, Tps, TpsError};
use gnathos_mesh::nalgebra::{Matrix3, Point3, Vector3};

fn pts() -> (Vec<Point3<f64>>, Vec<Point3<f64>>) {
    let s = mandible_landmarks();
    let t = map_landmarks(&s, |p| {
        Point3::new(
            p.x * 1.05 + 0.01 * p.y * p.z * 0.1,
            p.y + 2.0 * (p.x * 0.1).sin(),
            p.z * 0.95 + 0.002 * p.x * p.x,
        )
    });
    let c = correspondences(&s, &t, None, 4).unwrap();
    (c.source, c.target)
}

#[test]
fn reproduces_target_landmarks_exactly() {
    let (s, t) = pts();
    let tps = Tps::fit(&s, &t, 0.0).unwrap();
    for (a, b) in s.iter().zip(&t) {
        assert!(
            (tps.apply_point(a) - b).norm() < 1e-9,
            "{}",
            (tps.apply_point(a) - b).norm()
        );
    }
}

#[test]
fn identity_for_identical_landmarks() {
    let (s, _) = pts();
    let tps = Tps::fit(&s, &s, 0.0).unwrap();
    let m = bumpy(40.0, 2);
    let w = tps.apply_to_mesh(&m).unwrap();
    for (p, q) in m.positions().iter().zip(w.positions()) {
        assert!((p - q).norm() < 1e-9);
    }
    assert!(tps.weights.iter().flatten().all(|w| w.abs() < 1e-9));
}

#[test]
fn exact_for_an_affine_target_everywhere() {
    let (s, _) = pts();
    let a = Matrix3::new(1.1, 0.1, 0.0, -0.05, 0.9, 0.2, 0.0, 0.1, 1.3);
    let b = Vector3::new(3.0, -4.0, 10.0);
    let t: Vec<_> = s.iter().map(|p| Point3::from(a * p.coords + b)).collect();
    let tps = Tps::fit(&s, &t, 0.0).unwrap();
    for p in bumpy(45.0, 1).positions() {
        let want = Point3::from(a * p.coords + b);
        assert!((tps.apply_point(p) - want).norm() < 1e-9);
    }
}

#[test]
fn regularisation_smooths_and_json_round_trips() {
    let (s, t) = pts();
    let exact = Tps::fit(&s, &t, 0.0).unwrap();
    let smooth = Tps::fit(&s, &t, 50.0).unwrap();
    let resid = |f: &Tps| {
        s.iter()
            .zip(&t)
            .map(|(a, b)| (f.apply_point(a) - b).norm())
            .fold(0.0, f64::max)
    };
    assert!(resid(&smooth) > 1e-3 && resid(&exact) < 1e-9);
    let text = exact.to_json_string();
    let back = Tps::from_json_str(&text, "w.json").unwrap();
    let p = Point3::new(3.0, 4.0, 5.0);
    assert!((back.apply_point(&p) - exact.apply_point(&p)).norm() < 1e-9);
    let err = Tps::from_json_str("{\"lambda\": 0}", "w.json").unwrap_err();
    assert!(err.to_string().contains("w.json"), "{err}");
}

#[test]
fn coplanar_landmarks_are_refused() {
    let s: Vec<_> = (0..6)
        .map(|i| Point3::new(i as f64, (i * i) as f64, 0.0))
        .collect();
    assert!(matches!(
        Tps::fit(&s, &s, 0.0),
        Err(TpsError::Singular { .. })
    ));
    assert!(matches!(
        Tps::fit(&s, &s, -1.0),
        Err(TpsError::BadLambda(_))
    ));
}
