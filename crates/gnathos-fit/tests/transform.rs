//! Transforms: JSON round trip, validation errors, mirrors, composition. Tolerance 1e-12 mm.
mod common;
use common::*;
use gnathos_fit::{Transform, TransformError, TransformKind};
use gnathos_mesh::nalgebra::{Matrix3, Point3, Vector3};

#[test]
fn json_round_trip_keeps_matrix_and_metadata() {
    let r = rot([1.0, 2.0, -0.5], 0.7);
    let mut t = Transform::from_parts(
        TransformKind::Similarity,
        &(r * 1.3),
        &Vector3::new(1.0, -2.0, 3.5),
    );
    t.scale = Some(1.3);
    t.source_landmarks = Some(vec!["1".into(), "7L".into()]);
    let text = t.to_json_string();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["kind"], "similarity");
    assert_eq!(v["matrix"].as_array().unwrap().len(), 4);
    assert_eq!(v["matrix"][0].as_array().unwrap().len(), 4);
    // Row-major: matrix[0][3] is the x translation.
    assert_eq!(v["matrix"][0][3].as_f64().unwrap(), 1.0);
    assert_eq!(v["mirror"], false);
    // serde_json's default float parser may be off by one ulp (no `float_roundtrip`).
    let back = Transform::from_json_str(&text, "t.json").unwrap();
    assert!(max_abs_diff(&back.matrix, &t.matrix) < 1e-14);
    assert_eq!(
        (back.kind, back.scale, &back.source_landmarks),
        (t.kind, t.scale, &t.source_landmarks)
    );
    // serde path agrees.
    let back2: Transform = serde_json::from_str(&serde_json::to_string(&t).unwrap()).unwrap();
    assert!(max_abs_diff(&back2.matrix, &t.matrix) < 1e-14);
}

#[test]
fn malformed_json_names_origin_and_line() {
    let err = Transform::from_json_str("{\n \"kind\": \"rigid\",\n \"matrix\": [1, 2", "bad.json")
        .unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, TransformError::Json { line: 3, .. }), "{msg}");
    assert!(msg.contains("bad.json"), "{msg}");
    let err = Transform::from_json_str(
        r#"{"kind":"rigid","matrix":[[1,0,0,0],[0,1,0,0],[0,0,1,0]]}"#,
        "x.json",
    )
    .unwrap_err();
    assert!(err.to_string().contains("4 rows"), "{err}");
    let err = Transform::from_json_str(
        r#"{"kind":"rigid","matrix":[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]]}"#,
        "x.json",
    )
    .unwrap_err();
    assert!(err.to_string().contains("last row"), "{err}");
    let err = Transform::from_json_str(
        r#"{"kind":"rigid","matrix":[[1,0,0,0],[0,1,0,0],[0,0,0,0],[0,0,0,1]]}"#,
        "x.json",
    )
    .unwrap_err();
    assert!(err.to_string().contains("singular"), "{err}");
    let err = Transform::from_json_str(
        r#"{"kind":"shear","matrix":[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}"#,
        "x.json",
    )
    .unwrap_err();
    assert!(matches!(err, TransformError::Json { .. }), "{err}");
}

#[test]
fn mirror_is_detected_and_mesh_keeps_outward_winding() {
    let m = icosphere(10.0, 1);
    let mirror = Transform::from_parts(
        TransformKind::Affine,
        &Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, 1.0)),
        &Vector3::zeros(),
    );
    assert!(mirror.is_mirror());
    assert!(mirror.to_json_value()["mirror"].as_bool().unwrap());
    let out = mirror.apply_to_mesh(&m).unwrap();
    assert!(
        out.signed_volume() > 0.0,
        "winding reversed so the volume stays positive"
    );
    assert!((out.signed_volume() - m.signed_volume()).abs() < 1e-9);
    for (p, q) in m.positions().iter().zip(out.positions()) {
        assert_eq!(q.x, -p.x);
    }
    let rigid = Transform::rotation_about_axis(
        &Point3::new(1.0, 2.0, 3.0),
        &Vector3::new(0.0, 0.0, 1.0),
        0.3,
    );
    assert!(!rigid.is_mirror());
    assert!((rigid.determinant() - 1.0).abs() < 1e-12);
}

#[test]
fn rotation_about_axis_fixes_the_axis_and_compose_inverse_round_trip() {
    let o = Point3::new(1.0, -2.0, 0.5);
    let a = Vector3::new(0.3, 1.0, 0.2);
    let t = Transform::rotation_about_axis(&o, &a, 1.1);
    let on_axis = o + a * 2.5;
    assert!((t.apply_point(&on_axis) - on_axis).norm() < 1e-12);
    // A point at distance d from the axis stays at distance d; rotated by the stated angle.
    let p = Point3::new(5.0, 1.0, -3.0);
    let q = t.apply_point(&p);
    let an = a.normalize();
    let perp = |x: &Point3<f64>| {
        let v = x - o;
        v - an * v.dot(&an)
    };
    assert!((perp(&p).norm() - perp(&q).norm()).abs() < 1e-12);
    assert!((perp(&p).angle(&perp(&q)) - 1.1).abs() < 1e-12);
    let inv = t.inverse().unwrap();
    let id = inv.compose(&t);
    assert!(max_abs_diff(&id.matrix, &Transform::identity().matrix) < 1e-12);
}
