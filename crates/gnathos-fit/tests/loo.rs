//! Leave-one-landmark-out TRE against a closed form, and the chin collinearity angle.
//! Tolerance 1e-9 mm.
use gnathos_fit::{
    chin_collinearity_deg, fit_warp, leave_one_out, ChinAxisOptions, LooPose, ScalingMethod,
    ScalingTarget,
};
use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_mesh::LandmarkSet;

/// Affine warp, own pose, on a unit tetrahedron plus p = (¼, ¼, ¼), with the target equal to
/// the source except p moved by e. By hand: leaving p out, the four vertices fix the
/// identity, error |e|. Leaving a vertex out, the affine map through the three others and p
/// is x ↦ x + λ(x)·4e, with λ the barycentric coordinate of the left-out vertex (λ(p) = ¼,
/// λ(vertex) = 1), so that vertex is predicted 4|e| off. LOO-TRE = |e|·√((4·16 + 1)/5) =
/// |e|·√13.
#[test]
fn loo_tre_of_an_affine_fit_matches_the_closed_form() {
    let e = Vector3::new(0.3, -0.4, 1.2); // |e| = 1.3
    let pts = [
        ("a", Point3::new(0.0, 0.0, 0.0)),
        ("b", Point3::new(1.0, 0.0, 0.0)),
        ("c", Point3::new(0.0, 1.0, 0.0)),
        ("d", Point3::new(0.0, 0.0, 1.0)),
        ("p", Point3::new(0.25, 0.25, 0.25)),
    ];
    let (mut source, mut target) = (LandmarkSet::new(), LandmarkSet::new());
    for (id, q) in pts {
        source.push(id, Some(q));
        target.push(id, Some(if id == "p" { q + e } else { q }));
    }
    let fit = |s: &LandmarkSet, t: &LandmarkSet| {
        fit_warp(
            s,
            &ScalingTarget {
                landmarks: Some(t),
                reference_length: None,
            },
            &ScalingMethod::Affine,
        )
    };
    let (errors, failed) = leave_one_out(&source, &target, &[], &fit, &LooPose::Own, None);
    assert!(failed.is_empty(), "{failed:?}");
    assert_eq!(errors.ids, ["a", "b", "c", "d", "p"]);
    let want = [5.2, 5.2, 5.2, 5.2, 1.3];
    for (d, w) in errors.distances.iter().zip(want) {
        assert!((d - w).abs() < 1e-9, "{:?}", errors.distances);
    }
    assert!((errors.rms - 1.3 * 13f64.sqrt()).abs() < 1e-9);
    // A kept landmark is never left out; FRE of the full fit would be 0 here only for TPS.
    let (kept, _) = leave_one_out(&source, &target, &["p".into()], &fit, &LooPose::Own, None);
    assert_eq!(kept.ids, ["a", "b", "c", "d"]);
}

#[test]
fn chin_collinearity_is_180_minus_the_largest_angle() {
    let o = ChinAxisOptions::default();
    let mut s = LandmarkSet::new();
    s.push("1", Some(Point3::new(0.0, 0.0, 0.0)));
    s.push("2", Some(Point3::new(1.0, 0.0, 0.0)));
    s.push("3", Some(Point3::new(2.0, 0.0, 0.0)));
    assert!(chin_collinearity_deg(&s, &o).unwrap().abs() < 1e-9);
    // Middle point raised by tan(5°): the angle at 2 is 180° − 2·5°.
    s.landmarks[1].position = Some(Point3::new(1.0, 5f64.to_radians().tan(), 0.0));
    assert!((chin_collinearity_deg(&s, &o).unwrap() - 10.0).abs() < 1e-9);
    // Right isosceles triangle: largest angle 90°.
    s.landmarks[2].position = Some(Point3::new(1.0, 1.0 + 5f64.to_radians().tan(), 0.0));
    s.landmarks[0].position = Some(Point3::new(0.0, 5f64.to_radians().tan(), 0.0));
    assert!((chin_collinearity_deg(&s, &o).unwrap() - 90.0).abs() < 1e-9);
    s.landmarks[0].position = None;
    assert!(chin_collinearity_deg(&s, &o).is_none());
}
