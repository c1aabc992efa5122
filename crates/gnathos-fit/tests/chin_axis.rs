//! The paper's chin-axis protocol returns a known rotation about the chin axis (1e-9 mm).
mod common;
use common::*;
use gnathos_fit::{
    chin_axis_registration, rotation_angle_about_axis, ChinAxisOptions, Transform, TransformKind,
};
use gnathos_mesh::nalgebra::{Point3, Vector3};

#[test]
fn closed_form_angle_is_the_least_squares_one() {
    let o = Point3::new(1.0, 2.0, 3.0);
    let a = Vector3::new(0.2, 0.1, 1.0);
    let moving = vec![
        Point3::new(40.0, -20.0, -10.0),
        Point3::new(-38.0, -22.0, -8.0),
        Point3::new(5.0, 5.0, 30.0),
    ];
    for theta in [0.0, 0.05, -0.3, 1.2, 3.0] {
        let r = Transform::rotation_about_axis(&o, &a, theta);
        let fixed: Vec<_> = moving.iter().map(|p| r.apply_point(p)).collect();
        let got = rotation_angle_about_axis(&o, &a, &moving, &fixed);
        assert!((got - theta).abs() < 1e-12, "{got} vs {theta}");
    }
    // With noise, the closed form beats its neighbours (brute-force check of the minimum).
    let fixed = vec![
        Point3::new(41.0, -18.0, -10.5),
        Point3::new(-37.0, -25.0, -7.0),
        Point3::new(4.0, 6.5, 29.0),
    ];
    let best = rotation_angle_about_axis(&o, &a, &moving, &fixed);
    let cost = |th: f64| {
        let r = Transform::rotation_about_axis(&o, &a, th);
        moving
            .iter()
            .zip(&fixed)
            .map(|(m, f)| (r.apply_point(m) - f).norm_squared())
            .sum::<f64>()
    };
    for k in -1000..=1000 {
        let th = k as f64 * 0.00314;
        assert!(cost(best) <= cost(th) + 1e-9);
    }
}

#[test]
fn protocol_recovers_a_rotation_about_the_chin_axis() {
    let src = mandible_landmarks();
    // Global pose of the target.
    let pose = Transform::from_parts(
        TransformKind::Rigid,
        &rot([0.3, 1.0, -0.2], 0.6),
        &Vector3::new(10.0, -5.0, 2.0),
    );
    // The target's non-chin landmarks are additionally turned about the source chin axis 1→3.
    let (p1, p3) = (src.position("1").unwrap(), src.position("3").unwrap());
    let theta = 0.12;
    let turn = Transform::rotation_about_axis(&p1, &(p3 - p1), theta);
    let mut dst = src.clone();
    for l in &mut dst.landmarks {
        let p = l.position.unwrap();
        let q = if ["1", "2", "3"].contains(&l.id.as_str()) {
            p
        } else {
            turn.apply_point(&p)
        };
        l.position = Some(pose.apply_point(&q));
    }
    let reg = chin_axis_registration(&src, &dst, &ChinAxisOptions::default()).unwrap();
    // Step 1 is exactly `pose` (chin landmarks are rigidly placed).
    assert!(max_abs_diff(&reg.chin_fit.matrix, &pose.matrix) < 1e-9);
    assert!((reg.angle - theta).abs() < 1e-9, "angle {}", reg.angle);
    // 7L/7R and every other non-chin landmark land exactly: TRE ≈ 0 on them.
    for (id, d) in reg.fre.ids.iter().zip(&reg.fre.distances) {
        if id.starts_with('7') {
            assert!(*d < 1e-9, "{id}: {d}");
        }
    }
    assert!(reg.tre.rms < 1e-9, "TRE {}", reg.tre.rms);
    // The chin landmark 2 moved by the turn (it is off the axis): FRE shows it.
    assert!(reg.fre.rms > 1e-3);
    assert_eq!(reg.fre.ids.len(), 5);
}

#[test]
fn missing_gonion_is_reported() {
    let src = mandible_landmarks();
    let mut dst = src.clone();
    dst.landmarks.retain(|l| l.id != "7R");
    let err = chin_axis_registration(&src, &dst, &ChinAxisOptions::default()).unwrap_err();
    assert!(err.to_string().contains("7R"), "{err}");
}
