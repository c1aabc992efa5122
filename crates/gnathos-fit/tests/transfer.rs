//! Template landmark transfer against known similarity moves (independent truth: the move
//! itself). Tolerances in mm.

use std::collections::HashMap;

use gnathos_fit::{transfer_landmarks, TransferOptions, Transform, TransformKind};
use gnathos_mesh::nalgebra::{Point3, Rotation3, Vector3};
use gnathos_mesh::{LandmarkSet, TriMesh};

/// A subdivided icosahedron, deformed into an asymmetric blob (no symmetry, distinct axes),
/// about 80 × 50 × 30 mm.
fn blob(subdivisions: usize) -> TriMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<Vector3<f64>> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|p| Vector3::new(p[0], p[1], p[2]).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut next = Vec::with_capacity(f.len() * 4);
        for tri in &f {
            let mut m = [0u32; 3];
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                let key = (a.min(b), a.max(b));
                m[k] = *mid.entry(key).or_insert_with(|| {
                    v.push(((v[a as usize] + v[b as usize]) / 2.0).normalize());
                    (v.len() - 1) as u32
                });
            }
            next.push([tri[0], m[0], m[2]]);
            next.push([tri[1], m[1], m[0]]);
            next.push([tri[2], m[2], m[1]]);
            next.push([m[0], m[1], m[2]]);
        }
        f = next;
    }
    let positions: Vec<Point3<f64>> = v
        .iter()
        .map(|p| {
            let (x, y, z) = (p.x, p.y, p.z);
            Point3::new(
                40.0 * x + 6.0 * y * y + 3.0 * z,
                25.0 * y + 5.0 * x * z + 4.0 * x * x * x,
                15.0 * z + 4.0 * x * y + 3.0 * (2.0 * x).sin(),
            )
        })
        .collect();
    TriMesh::new(positions, f).expect("a valid test mesh")
}

fn landmarks(mesh: &TriMesh) -> LandmarkSet {
    let mut set = LandmarkSet::new();
    for (k, v) in [0u32, 5, 17, 40, 123, 300].iter().enumerate() {
        set.push(format!("{}", k + 1), Some(mesh.position(*v)));
    }
    // One inside a face (barycentric 0.2/0.3/0.5).
    let [a, b, c] = mesh.triangle(77);
    set.push(
        "face",
        Some(Point3::from(
            0.2 * a.coords + 0.3 * b.coords + 0.5 * c.coords,
        )),
    );
    set.push("missing", None);
    set
}

fn similarity(scale: f64, axis: Vector3<f64>, angle: f64, t: Vector3<f64>) -> Transform {
    let r = Rotation3::from_axis_angle(&gnathos_mesh::nalgebra::Unit::new_normalize(axis), angle);
    let mut out = Transform::from_parts(TransformKind::Similarity, &(r.matrix() * scale), &t);
    out.scale = Some(scale);
    out
}

fn check_recovers(truth: &Transform, options: &TransferOptions, tolerance_mm: f64) {
    let template = blob(3);
    let set = landmarks(&template);
    let target = truth.apply_to_mesh(&template).expect("moved mesh");
    let result = transfer_landmarks(&template, &set, &target, options).expect("transfer");
    assert_eq!(result.landmarks.len(), set.len());
    assert_eq!(result.landmarks.position("missing"), None);
    for l in &set.landmarks {
        let Some(p) = l.position else { continue };
        let expected = truth.apply_point(&p);
        let got = result.landmarks.position(&l.id).expect("placed");
        let err = (got - expected).norm();
        assert!(
            err < tolerance_mm,
            "landmark {}: {err:e} mm from the truth (tolerance {tolerance_mm} mm)",
            l.id
        );
    }
    assert!(result.residual_max() < tolerance_mm);
    assert!(result.final_rms < tolerance_mm);
    let recovered_scale = result.similarity.scale.expect("similarity has a scale");
    assert!(
        (recovered_scale - truth.scale.unwrap_or(1.0)).abs() < 1e-8,
        "scale {recovered_scale}"
    );
    // The winning start is clearly better than every other.
    assert!(
        result.runner_up_ratio() > 10.0,
        "{}",
        result.runner_up_ratio()
    );
    assert_eq!(result.hypotheses.len(), 24);
}

#[test]
fn recovers_landmarks_after_a_similarity_move_to_1e6_mm() {
    let truth = similarity(
        1.3,
        Vector3::new(0.3, -0.8, 0.5),
        2.1,
        Vector3::new(120.0, -35.0, 60.0),
    );
    check_recovers(&truth, &TransferOptions::default(), 1e-6);
}

#[test]
fn recovers_a_shrink_and_half_turn_without_affine_stage() {
    let truth = similarity(
        0.7,
        Vector3::new(0.0, 0.0, 1.0),
        std::f64::consts::PI,
        Vector3::new(-10.0, 5.0, 0.0),
    );
    let options = TransferOptions {
        affine_iterations: 0,
        ..TransferOptions::default()
    };
    check_recovers(&truth, &options, 1e-6);
}

#[test]
fn rejects_bad_options_and_empty_sets() {
    let mesh = blob(1);
    let set = landmarks(&blob(3));
    let bad = TransferOptions {
        trim_fraction: 0.0,
        ..TransferOptions::default()
    };
    assert!(transfer_landmarks(&mesh, &set, &mesh, &bad).is_err());
    let mut empty = LandmarkSet::new();
    empty.push("1", None);
    assert!(transfer_landmarks(&mesh, &empty, &mesh, &TransferOptions::default()).is_err());
}
