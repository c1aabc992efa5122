//! Scaling: uniform (exact ratio about the centroid), growth (eigen-structure B·diag(s)·B⁻¹,
//! reported angle, factors from landmarks), similarity / affine / TPS through `scale_mesh`.
//! Tolerances 1e-9 mm (lengths) and 1e-9 (ratios).
mod common;
use common::*;
use gnathos_fit::{
    growth_scaling, scale_mesh, uniform_scaling, GrowthFactors, GrowthOptions, ScalingError,
    ScalingMethod, ScalingTarget, ThirdDirection, Transform, TransformKind, Warp,
};
use gnathos_mesh::nalgebra::{Matrix3, Point3, Vector3};

fn centroid(s: &gnathos_mesh::LandmarkSet) -> Point3<f64> {
    let v: Vec<_> = s.landmarks.iter().filter_map(|l| l.position).collect();
    Point3::from(v.iter().map(|p| p.coords).sum::<Vector3<f64>>() / v.len() as f64)
}

#[test]
fn uniform_scales_every_distance_by_the_ratio_about_the_centroid() {
    let lm = mandible_landmarks();
    let mesh = bumpy(40.0, 2);
    let target = ScalingTarget {
        landmarks: None,
        reference_length: Some(110.0),
    };
    let out = scale_mesh(
        &mesh,
        &lm,
        &target,
        &ScalingMethod::Uniform {
            source_reference: 100.0,
        },
    )
    .unwrap();
    let c = centroid(&lm);
    let Warp::Linear(t) = &out.warp else {
        panic!("uniform is linear")
    };
    assert!((t.apply_point(&c) - c).norm() < 1e-9, "centroid is fixed");
    assert_eq!(t.scale, Some(1.1));
    for (p, q) in mesh.positions().iter().zip(out.mesh.positions()) {
        assert!(((q - c).norm() - 1.1 * (p - c).norm()).abs() < 1e-9);
    }
    let j: serde_json::Value = serde_json::from_str(&out.warp.to_json_string()).unwrap();
    assert_eq!(j["scale"].as_f64(), Some(1.1));
    assert!(matches!(
        scale_mesh(
            &mesh,
            &lm,
            &ScalingTarget::default(),
            &ScalingMethod::Uniform {
                source_reference: 100.0
            }
        ),
        Err(ScalingError::MissingInput { .. })
    ));
    assert!(uniform_scaling(&lm, 0.0, 10.0).is_err());
}

#[test]
fn growth_map_stretches_each_direction_by_its_factor() {
    let lm = mandible_landmarks();
    let opts = GrowthOptions {
        factors: GrowthFactors::Given {
            vertical: 1.2,
            masseter: 0.9,
        },
        ..GrowthOptions::default()
    };
    let t = growth_scaling(&lm, None, &opts).unwrap();
    assert_eq!(t.kind, TransformKind::Growth);
    let g = t.growth.clone().unwrap();
    // Independent directions, computed here from the landmarks.
    let p = |id: &str| lm.position(id).unwrap();
    let d1 = (p("1") - p("3")).normalize();
    let d2 = ((p("13L") - p("7L")).normalize() + (p("13R") - p("7R")).normalize()).normalize();
    let d3 = d1.cross(&d2).normalize();
    let lin = t.linear();
    assert!((lin * d1 - d1 * 1.2).norm() < 1e-9);
    assert!((lin * d2 - d2 * 0.9).norm() < 1e-9);
    assert!((lin * d3 - d3 * (1.2f64 * 0.9).sqrt()).norm() < 1e-9);
    assert!((g.angle_deg - d1.angle(&d2).to_degrees()).abs() < 1e-9);
    // Non-orthogonal basis here (the test configuration is not at 90°).
    assert!((g.angle_deg - 90.0).abs() > 1.0, "angle {}", g.angle_deg);
    let c = centroid(&lm);
    assert!((t.apply_point(&c) - c).norm() < 1e-9);
    // Third-direction rules.
    let one = growth_scaling(
        &lm,
        None,
        &GrowthOptions {
            third: ThirdDirection::One,
            ..opts.clone()
        },
    )
    .unwrap();
    assert!((one.linear() * d3 - d3).norm() < 1e-9);
    let uni = growth_scaling(
        &lm,
        None,
        &GrowthOptions {
            third: ThirdDirection::Uniform(1.05),
            ..opts.clone()
        },
    )
    .unwrap();
    assert!((uni.linear() * d3 - d3 * 1.05).norm() < 1e-9);
    // JSON carries the growth description.
    let j = t.to_json_value();
    assert_eq!(j["kind"], "growth");
    assert!((j["growth"]["angle_deg"].as_f64().unwrap() - g.angle_deg).abs() < 1e-12);
}

#[test]
fn growth_factors_from_landmarks_recover_a_known_growth() {
    // Make the masseter vectors of both sides parallel so both are exact eigenvectors; the
    // target is the source under a known growth map, so the Euclidean ratios are the factors.
    let mut lm = mandible_landmarks();
    let v = Vector3::new(0.0, -5.0, 45.0);
    for side in ["L", "R"] {
        let g = lm.position(&format!("7{side}")).unwrap();
        let i = lm
            .landmarks
            .iter()
            .position(|l| l.id == format!("13{side}"))
            .unwrap();
        lm.landmarks[i].position = Some(g + v);
    }
    let known = growth_scaling(
        &lm,
        None,
        &GrowthOptions {
            factors: GrowthFactors::Given {
                vertical: 1.15,
                masseter: 1.07,
            },
            ..GrowthOptions::default()
        },
    )
    .unwrap();
    let target = known.apply_landmarks(&lm);
    let fitted = growth_scaling(&lm, Some(&target), &GrowthOptions::default()).unwrap();
    let f = fitted.growth.unwrap().factors;
    assert!(
        (f[0] - 1.15).abs() < 1e-9 && (f[1] - 1.07).abs() < 1e-9,
        "{f:?}"
    );
    assert!(max_abs_diff(&fitted.matrix, &known.matrix) < 1e-9);
}

#[test]
fn growth_refuses_parallel_directions_and_missing_landmarks() {
    let lm = mandible_landmarks();
    let opts = GrowthOptions {
        masseter: ("3".into(), "1".into()),
        sides: vec![],
        ..GrowthOptions::default()
    };
    assert!(matches!(
        growth_scaling(&lm, Some(&lm), &opts),
        Err(ScalingError::DegenerateDirections(_))
    ));
    let mut partial = lm.clone();
    partial.landmarks.retain(|l| l.id != "13R");
    let err = growth_scaling(&partial, Some(&lm), &GrowthOptions::default()).unwrap_err();
    assert!(err.to_string().contains("13R"), "{err}");
}

#[test]
fn similarity_affine_and_tps_scaling_reach_the_target_landmarks() {
    let lm = mandible_landmarks();
    let mesh = bumpy(40.0, 1);
    let a = Matrix3::new(1.05, 0.02, 0.0, -0.01, 0.97, 0.03, 0.0, 0.02, 1.1);
    let aff = Transform::from_parts(TransformKind::Affine, &a, &Vector3::new(2.0, 3.0, -1.0));
    let target = aff.apply_landmarks(&lm);
    let t = ScalingTarget {
        landmarks: Some(&target),
        reference_length: None,
    };
    for method in [ScalingMethod::Affine, ScalingMethod::Tps { lambda: 0.0 }] {
        let out = scale_mesh(&mesh, &lm, &t, &method).unwrap();
        for (l, want) in out.landmarks.landmarks.iter().zip(&target.landmarks) {
            assert!(
                (l.position.unwrap() - want.position.unwrap()).norm() < 1e-9,
                "{method:?}"
            );
        }
        // Affine target: both warps are that affine map on the whole mesh.
        for (p, q) in mesh.positions().iter().zip(out.mesh.positions()) {
            assert!((aff.apply_point(p) - q).norm() < 1e-9, "{method:?}");
        }
    }
    // Similarity: exact for a similarity target.
    let sim = Transform::from_parts(
        TransformKind::Similarity,
        &(rot([1.0, 1.0, 0.0], 0.2) * 1.08),
        &Vector3::new(1.0, 2.0, 3.0),
    );
    let target = sim.apply_landmarks(&lm);
    let t = ScalingTarget {
        landmarks: Some(&target),
        reference_length: None,
    };
    let out = scale_mesh(&mesh, &lm, &t, &ScalingMethod::Similarity).unwrap();
    let Warp::Linear(fit) = &out.warp else {
        panic!()
    };
    assert!(max_abs_diff(&fit.matrix, &sim.matrix) < 1e-9);
    assert!((fit.scale.unwrap() - 1.08).abs() < 1e-12);
}

/// The paper's growth map: `s` on the growth plane, the bigonial width ratio across it.
/// A pure growth-direction scaling (s = 1.12 in plane, 0.93 across), followed by a rigid
/// motion, is recovered exactly from the relative factor and the target landmarks; the
/// in-plane map is s·I whatever the angle between the directions.
#[test]
fn paper_growth_recovers_a_pure_growth_direction_scaling_exactly() {
    let lm = mandible_landmarks();
    let (s, s3) = (1.12, 0.93);
    // Independent truth: build the map from the source's own directions by hand.
    let p = |id: &str| lm.position(id).unwrap();
    let d1 = (p("1") - p("3")).normalize();
    let m = (p("13L") - p("7L")).normalize() + (p("13R") - p("7R")).normalize();
    let n = d1.cross(&m).normalize();
    let c = centroid(&lm);
    let a = Matrix3::identity() * s + n * n.transpose() * (s3 - s);
    let r = rot([0.3, -1.0, 0.4], 0.35);
    let truth =
        |q: &Point3<f64>| Point3::from(r * (c.coords + a * (q - c)) + Vector3::new(5.0, -2.0, 7.0));
    let target = map_landmarks(&lm, truth);
    let fitted = growth_scaling(&lm, Some(&target), &GrowthOptions::paper(s)).unwrap();
    let g = fitted.growth.clone().unwrap();
    assert!((g.factors[0] - s).abs() < 1e-12 && (g.factors[1] - s).abs() < 1e-12);
    assert!((g.factors[2] - s3).abs() < 1e-9, "{:?}", g.factors);
    assert!(g
        .third_rule
        .as_deref()
        .unwrap()
        .starts_with("width ratio 7L–7R"));
    // Before the rigid motion, the fitted map is the true one on every point.
    for l in &lm.landmarks {
        let q = l.position.unwrap();
        let want = c.coords + a * (q - c);
        assert!(
            (fitted.apply_point(&q).coords - want).norm() < 1e-9,
            "{}",
            l.id
        );
    }
    // In-plane: any vector in the growth plane is scaled by s exactly (no shear).
    let v = d1 * 0.7 - m.normalize() * 1.3;
    assert!((fitted.apply_vector(&v) - v * s).norm() < 1e-12);
}

#[test]
fn paper_growth_falls_back_to_s_without_a_measurable_width() {
    let lm = mandible_landmarks();
    let no_target = growth_scaling(&lm, None, &GrowthOptions::paper(1.2)).unwrap();
    let g = no_target.growth.clone().unwrap();
    assert_eq!(g.factors, [1.2, 1.2, 1.2]);
    assert!(g.third_rule.unwrap().starts_with("fallback"));
    // Uniform scaling by s about the centroid: every point.
    let c = centroid(&lm);
    for l in &lm.landmarks {
        let q = l.position.unwrap();
        let want = c + (q - c) * 1.2;
        assert!((no_target.apply_point(&q) - want).norm() < 1e-9);
    }
    let mut target = lm.clone();
    target.landmarks.retain(|l| l.id != "7R");
    let fb = growth_scaling(&lm, Some(&target), &GrowthOptions::paper(1.2)).unwrap();
    let rule = fb.growth.unwrap().third_rule.unwrap();
    assert!(rule.contains("target 7R"), "{rule}");
}

#[test]
fn growth_error_lists_every_missing_id() {
    let lm = mandible_landmarks();
    let mut partial = lm.clone();
    partial
        .landmarks
        .retain(|l| !["1", "13R", "7L"].contains(&l.id.as_str()));
    let err = growth_scaling(&partial, Some(&lm), &GrowthOptions::paper(1.0)).unwrap_err();
    let text = err.to_string();
    for id in ["1", "13R", "7L"] {
        assert!(text.contains(id), "{id} not listed: {text}");
    }
    let err = growth_scaling(&lm, Some(&partial), &GrowthOptions::default()).unwrap_err();
    let text = err.to_string();
    for id in ["1", "13R", "7L"] {
        assert!(text.contains(id), "{id} not listed: {text}");
    }
}
