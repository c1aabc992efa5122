//! Signed surface comparison: known offsets around a closed cube and icosphere (1e-12 mm),
//! statistics against brute-force closest points (`closest_point_linear`) and an independent
//! inside/outside test (winding number), percentiles by hand, JSON key names.
mod common;
use common::*;
use gnathos_fit::{
    compare_meshes, percentile, CompareOptions, DistanceStats, SignedDistanceField, SurfaceFeature,
};
use gnathos_mesh::nalgebra::{Point3, Vector3};

#[test]
fn cube_offsets_have_right_sign_magnitude_and_feature() {
    let c = cube(10.0);
    let f = SignedDistanceField::new(&c);
    // (point, expected signed distance)
    let cases = [
        (Point3::new(15.0, 1.0, 2.0), 5.0),   // outside a face
        (Point3::new(3.0, 2.0, 1.0), -7.0),   // inside, nearest face x = +10
        (Point3::new(0.0, 0.0, 0.0), -10.0),  // centre
        (Point3::new(13.0, 14.0, 0.5), 5.0),  // outside an edge: √(3² + 4²)
        (Point3::new(11.0, 12.0, 12.0), 3.0), // outside a corner: √(1 + 4 + 4)
        (Point3::new(-9.5, 0.0, 9.0), -0.5),  // inside, near an edge
        (Point3::new(5.0, -5.0, 5.0), -5.0),  // inside, equidistant from three faces
        (Point3::new(5.0, 5.0, 10.0), 0.0),   // on the surface
    ];
    for (p, want) in cases {
        let q = f.query(&p).unwrap();
        assert!(
            (q.signed_distance - want).abs() < 1e-12,
            "{p}: {} vs {want}",
            q.signed_distance
        );
    }
    assert!(matches!(
        f.query(&Point3::new(11.0, 12.0, 12.0)).unwrap().feature,
        SurfaceFeature::Vertex(_)
    ));
    assert!(matches!(
        f.query(&Point3::new(13.0, 14.0, 0.5)).unwrap().feature,
        SurfaceFeature::Edge(_)
    ));
    assert!(matches!(
        f.query(&Point3::new(15.0, 1.0, 2.0)).unwrap().feature,
        SurfaceFeature::Face(_)
    ));
}

#[test]
fn icosphere_offsets_along_face_normals() {
    let s = icosphere(20.0, 2);
    let f = SignedDistanceField::new(&s);
    let normals = s.face_normals();
    for face in (0..s.face_count()).step_by(7) {
        let [a, b, c] = s.triangle(face);
        let centre = Point3::from((a.coords + b.coords + c.coords) / 3.0);
        let n = normals[face];
        for off in [-0.5, -0.1, 0.2, 1.0, 3.0] {
            let p = centre + n * off;
            let q = f.query(&p).unwrap();
            assert!(
                (q.signed_distance - off).abs() < 1e-12,
                "face {face} offset {off}: {}",
                q.signed_distance
            );
        }
    }
    // Outside along a vertex direction: closest is that vertex, distance r − R.
    for v in (0..s.vertex_count() as u32).step_by(11) {
        let p = Point3::from(s.position(v).coords * 1.1);
        let q = f.query(&p).unwrap();
        assert!((q.signed_distance - 2.0).abs() < 1e-12);
    }
}

fn brute_signed(target: &gnathos_mesh::TriMesh, p: &Point3<f64>) -> f64 {
    let c = target.bvh().closest_point_linear(p, f64::INFINITY).unwrap();
    let inside = winding_number(target, p) > 0.5;
    if inside {
        -c.distance
    } else {
        c.distance
    }
}

#[test]
fn stats_match_brute_force_on_small_meshes() {
    let a = bumpy(20.0, 2);
    let b = {
        // A differently tessellated, shifted and scaled sphere intersecting A.
        let s = icosphere(21.0, 3);
        let t = gnathos_fit::Transform::translation(&Vector3::new(1.5, -0.7, 0.4));
        t.apply_to_mesh(&s).unwrap()
    };
    let opts = CompareOptions {
        tolerance: 1.5,
        signed: true,
    };
    let cmp = compare_meshes(&a, &b, &opts);
    let brute_ab: Vec<f64> = a.positions().iter().map(|p| brute_signed(&b, p)).collect();
    let brute_ba: Vec<f64> = b.positions().iter().map(|p| brute_signed(&a, p)).collect();
    assert!(brute_ab.iter().any(|d| *d < 0.0) && brute_ab.iter().any(|d| *d > 0.0));
    for (got, want) in cmp.a_to_b.values.iter().zip(&brute_ab) {
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    }
    for (got, want) in cmp.b_to_a.values.iter().zip(&brute_ba) {
        assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    }
    // Statistics recomputed here from the brute-force values.
    let n = brute_ab.len() as f64;
    let abs: Vec<f64> = brute_ab.iter().map(|d| d.abs()).collect();
    let mean = abs.iter().sum::<f64>() / n;
    let sd = (abs.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n).sqrt();
    let rms = (brute_ab.iter().map(|d| d * d).sum::<f64>() / n).sqrt();
    let max = abs.iter().cloned().fold(0.0, f64::max);
    let within = 100.0 * abs.iter().filter(|d| **d <= 1.5).count() as f64 / n;
    let st = &cmp.a_to_b.stats;
    assert!((st.mean - mean).abs() < 1e-9);
    assert!((st.sd - sd).abs() < 1e-9);
    assert!((st.rms - rms).abs() < 1e-9);
    assert!((st.max - max).abs() < 1e-9);
    assert!((st.signed_mean - brute_ab.iter().sum::<f64>() / n).abs() < 1e-9);
    assert!((st.within_tolerance - within).abs() < 1e-9);
    let hmax = brute_ba.iter().map(|d| d.abs()).fold(max, f64::max);
    assert!((cmp.hausdorff - hmax).abs() < 1e-9);
    // Area-weighted mean: vertex area = one third of incident faces, recomputed here.
    let mut va = vec![0.0; a.vertex_count()];
    for (f, tri) in a.faces().iter().enumerate() {
        let [p, q, r] = a.triangle(f);
        let area = (q - p).cross(&(r - p)).norm() / 2.0;
        for &v in tri {
            va[v as usize] += area / 3.0;
        }
    }
    let awm = abs.iter().zip(&va).map(|(d, w)| d * w).sum::<f64>() / va.iter().sum::<f64>();
    assert!((st.area_weighted_mean - awm).abs() < 1e-9);
    // Unsigned mode gives the absolute values.
    let un = compare_meshes(
        &a,
        &b,
        &CompareOptions {
            tolerance: 1.5,
            signed: false,
        },
    );
    for (u, s) in un.a_to_b.values.iter().zip(&cmp.a_to_b.values) {
        assert!((u - s.abs()).abs() < 1e-12);
    }
}

#[test]
fn percentiles_by_hand() {
    // Sorted: 1 2 3 4 10; rank h = (n − 1)p/100 = 4p/100.
    let v = [1.0, 2.0, 3.0, 4.0, 10.0];
    assert_eq!(percentile(&v, 50.0), Some(3.0)); // h = 2
    assert!((percentile(&v, 90.0).unwrap() - 7.6).abs() < 1e-12); // h = 3.6: 4 + 0.6·6
    assert!((percentile(&v, 95.0).unwrap() - 8.8).abs() < 1e-12); // h = 3.8: 4 + 0.8·6
    assert_eq!(percentile(&v, 0.0), Some(1.0));
    assert_eq!(percentile(&v, 100.0), Some(10.0));
    assert_eq!(percentile(&[], 50.0), None);
    assert_eq!(percentile(&[7.0], 95.0), Some(7.0));
    // Stats sort |d| themselves: signed input −10, 4, −1, 3, 2.
    let s = DistanceStats::from_values(&[-10.0, 4.0, -1.0, 3.0, 2.0], None, 3.0);
    assert_eq!(s.p50, 3.0);
    assert!((s.p90 - 7.6).abs() < 1e-12 && (s.p95 - 8.8).abs() < 1e-12);
    assert_eq!(s.max, 10.0);
    assert_eq!(s.within_tolerance, 60.0); // 1, 2, 3 are ≤ 3
    assert_eq!(s.signed_min, -10.0);
    assert!((s.signed_mean - (-0.4)).abs() < 1e-12);
}

#[test]
fn json_has_the_agreed_keys() {
    let a = icosphere(10.0, 1);
    let b = icosphere(11.0, 2);
    let cmp = compare_meshes(&a, &b, &CompareOptions::default());
    let v = serde_json::to_value(&cmp).unwrap();
    for dir in ["a_to_b", "b_to_a"] {
        for key in [
            "mean",
            "sd",
            "rms",
            "max",
            "p50",
            "p90",
            "p95",
            "within_tolerance",
        ] {
            assert!(v[dir][key].is_number(), "{dir}.{key} missing in {v}");
        }
        assert!(v[dir].get("values").is_none());
    }
    assert!(v["hausdorff"].is_number());
    // A (radius 10) lies inside B (radius 11): every a→b distance is negative.
    assert!(cmp.a_to_b.values.iter().all(|d| *d < 0.0));
    assert!(cmp.b_to_a.values.iter().all(|d| *d > 0.0));
}
