//! Automatic landmarks (`gnathos_fit::landmark`) against independent truth: a known similarity
//! recovered from a random pose (no initial alignment, no principal axes), a known smooth
//! deformation recovered, FPFH invariance to rotation, geometric-median robustness.

use gnathos_fit::landmark::cloud::SurfaceCloud;
use gnathos_fit::landmark::features::fpfh;
use gnathos_fit::landmark::multi::geometric_median;
use gnathos_fit::landmark::{place_landmarks, LandmarkOptions, Template};
use gnathos_fit::Transform;
use gnathos_mesh::nalgebra::{Matrix3, Point3, Rotation3, Vector3};
use gnathos_mesh::TriMesh;
use gnathos_synth::{generate, ClassSpec, GenerateOptions};

fn specimen(seed: u64, index: usize, vertices: usize) -> gnathos_synth::Specimen {
    let p = ClassSpec::adult_male_16_24().sample(index + 1, seed)[index].clone();
    generate(
        &p,
        &GenerateOptions {
            target_vertices: vertices,
            ..GenerateOptions::default()
        },
    )
    .expect("synthetic mandible")
}

fn moved(mesh: &TriMesh, t: &Transform) -> TriMesh {
    t.apply_to_mesh(mesh).expect("transform mesh")
}

fn random_similarity() -> Transform {
    let r = Rotation3::from_axis_angle(
        &gnathos_mesh::nalgebra::Unit::new_normalize(Vector3::new(0.3, -0.8, 0.5)),
        2.4,
    );
    let s = 1.12;
    let linear: Matrix3<f64> = r.matrix() * s;
    let mut t = Transform::from_parts(
        gnathos_fit::TransformKind::Similarity,
        &linear,
        &Vector3::new(140.0, -35.0, 260.0),
    );
    t.scale = Some(s);
    t
}

#[test]
fn known_similarity_is_recovered_from_a_random_pose() {
    let s = specimen(3, 0, 6000);
    let truth_map = random_similarity();
    let target = moved(&s.mesh, &truth_map);
    // The rigid stages alone: the normal-matching refinement is a soft minimum that moves
    // points on smooth stretches by up to ~1 mm even on a perfect match, so it is left out here.
    let options = LandmarkOptions {
        cpd: None,
        refine: None,
        ..LandmarkOptions::default()
    };
    let template = Template::new("self", s.mesh.clone(), s.truth.clone(), &options).expect("tpl");
    let r = place_landmarks(&[&template], &target, &options).expect("landmarks");
    let fit = &r.fits[0];
    assert!(
        (fit.scale - 1.12).abs() < 0.01,
        "scale {} (truth 1.12)",
        fit.scale
    );
    let mut worst: f64 = 0.0;
    for l in &s.truth.landmarks {
        let Some(p) = l.position else { continue };
        let want = truth_map.apply_point(&p);
        let got = r.landmarks.position(&l.id).expect("placed");
        worst = worst.max((got - want).norm());
    }
    assert!(
        worst < 1.0,
        "largest landmark error {worst:.3} mm after recovering a known similarity"
    );
}

#[test]
fn deterministic_and_recovered_with_the_default_deformation() {
    let s = specimen(3, 0, 6000);
    let truth_map = random_similarity();
    let target = moved(&s.mesh, &truth_map);
    let options = LandmarkOptions::default();
    let template = Template::new("self", s.mesh.clone(), s.truth.clone(), &options).expect("tpl");
    let a = place_landmarks(&[&template], &target, &options).expect("landmarks");
    let b = place_landmarks(&[&template], &target, &options).expect("landmarks");
    assert_eq!(a.landmarks, b.landmarks, "same inputs, same output");
    let note = a.provenance(&options);
    assert_eq!(note["templates"][0], "self");
    assert_eq!(
        note["landmarks"].as_array().map(|v| v.len()),
        Some(
            s.truth
                .landmarks
                .iter()
                .filter(|l| l.position.is_some())
                .count()
        )
    );
    let mut sum = 0.0;
    let mut n = 0.0;
    for l in &s.truth.landmarks {
        let Some(p) = l.position else { continue };
        let got = a.landmarks.position(&l.id).expect("placed");
        sum += (got - truth_map.apply_point(&p)).norm();
        n += 1.0;
    }
    // The deformation must not slide a template that already fits (1.12 × ~1 mm edges).
    assert!(
        sum / n < 1.0,
        "mean error {:.3} mm on an exact copy",
        sum / n
    );
}

/// A smooth bump of known shape: `d(p) = a · exp(−‖p − c‖² / 2s²) · u`.
fn bump(p: &Point3<f64>, c: &Point3<f64>, a: f64, s: f64, u: &Vector3<f64>) -> Point3<f64> {
    p + u * (a * (-(p - c).norm_squared() / (2.0 * s * s)).exp())
}

#[test]
fn known_smooth_deformation_is_recovered() {
    let s = specimen(5, 0, 8000);
    // Raise the right coronoid and condyle region by up to 5 mm (a smooth field over ~20 mm),
    // then move the whole jaw: landmarks moved by the same field are the truth.
    let c = s.truth.position("9R").expect("coronion");
    let up = Vector3::z();
    let warp = |p: &Point3<f64>| bump(p, &c, 5.0, 18.0, &up);
    let pose = random_similarity();
    let warped = TriMesh::new(
        s.mesh
            .positions()
            .iter()
            .map(|p| pose.apply_point(&warp(p)))
            .collect(),
        s.mesh.faces().to_vec(),
    )
    .expect("warped mesh");
    let truth: Vec<(String, Point3<f64>)> = s
        .truth
        .landmarks
        .iter()
        .filter_map(|l| {
            l.position
                .map(|p| (l.id.clone(), pose.apply_point(&warp(&p))))
        })
        .collect();
    let error = |options: &LandmarkOptions| {
        let t = Template::new("tpl", s.mesh.clone(), s.truth.clone(), options).expect("tpl");
        let r = place_landmarks(&[&t], &warped, options).expect("landmarks");
        let e: Vec<(String, f64)> = truth
            .iter()
            .map(|(id, p)| {
                (
                    id.clone(),
                    (r.landmarks.position(id).expect("placed") - p).norm(),
                )
            })
            .collect();
        e
    };
    let rigid = error(&LandmarkOptions {
        cpd: None,
        ..LandmarkOptions::default()
    });
    let deformed = error(&LandmarkOptions::default());
    let worst = |e: &[(String, f64)]| e.iter().map(|x| x.1).fold(0.0, f64::max);
    let mean = |e: &[(String, f64)]| e.iter().map(|x| x.1).sum::<f64>() / e.len() as f64;
    let e9 = |e: &[(String, f64)]| {
        e.iter()
            .find(|x| x.0 == "9R")
            .map(|x| x.1)
            .unwrap_or(f64::NAN)
    };
    assert!(
        e9(&deformed) < 1.5 && e9(&deformed) < 0.5 * e9(&rigid),
        "coronion: {:.2} mm deformed vs {:.2} mm similarity only (bump of 5 mm × 1.12)",
        e9(&deformed),
        e9(&rigid)
    );
    assert!(
        mean(&deformed) < 1.0 && worst(&deformed) < 3.0,
        "deformed: mean {:.2} mm, max {:.2} mm",
        mean(&deformed),
        worst(&deformed)
    );
}

fn cloud_of(points: &[Point3<f64>], normals: &[Vector3<f64>]) -> SurfaceCloud {
    SurfaceCloud::from_points(points.to_vec(), normals.to_vec(), "test").expect("cloud")
}

#[test]
fn fpfh_is_invariant_to_rotation_and_scale() {
    let mesh = common_bumpy();
    let base = SurfaceCloud::from_mesh(&mesh, 1500, "bumpy").expect("cloud");
    let radius = 5.0 * base.voxel;
    let reference = fpfh(&base, radius);
    let r = Rotation3::from_euler_angles(0.7, -1.9, 2.6);
    let s = 2.5;
    let pts: Vec<Point3<f64>> = base
        .points
        .iter()
        .map(|p| Point3::from(r * p.coords * s) + Vector3::new(-40.0, 7.0, 13.0))
        .collect();
    let nrm: Vec<Vector3<f64>> = base.normals.iter().map(|n| r * n).collect();
    let moved = fpfh(&cloud_of(&pts, &nrm), radius * s);
    let mut differing = 0;
    for (a, b) in reference.iter().zip(&moved) {
        let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum();
        if d > 1e-6 {
            differing += 1;
        }
    }
    // Only a pair feature landing exactly on a bin edge may flip bins under rounding.
    assert!(
        differing * 100 <= reference.len(),
        "{differing} of {} descriptors changed under a similarity",
        reference.len()
    );
    // And the descriptor is informative: not all the same.
    let spread: f64 = reference
        .iter()
        .map(|h| {
            h.iter()
                .zip(&reference[0])
                .map(|(x, y)| (x - y).abs())
                .sum::<f64>()
        })
        .fold(0.0, f64::max);
    assert!(spread > 10.0, "descriptors barely differ ({spread})");
}

fn common_bumpy() -> TriMesh {
    let s = gnathos_mesh::shapes::icosphere(1.0, Point3::origin(), 4).expect("icosphere");
    let pos: Vec<Point3<f64>> = s
        .positions()
        .iter()
        .map(|p| {
            let k = 1.0
                + 0.25 * (-((p.x - 0.8).powi(2) + (p.y - 0.3).powi(2) + p.z * p.z) * 6.0).exp()
                + 0.1 * (3.0 * p.x + 1.0).sin() * (2.0 * p.z).cos();
            Point3::from(p.coords * (30.0 * k))
        })
        .collect();
    TriMesh::new(pos, s.faces().to_vec()).expect("bumpy")
}

#[test]
fn geometric_median_known_cases() {
    // Collinear: the 1-D median.
    let m = geometric_median(&[
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(1.0, 0.0, 0.0),
        Point3::new(10.0, 0.0, 0.0),
    ])
    .expect("median");
    assert!((m - Point3::new(1.0, 0.0, 0.0)).norm() < 1e-8, "{m}");
    // A regular simplex plus its centre: the centre is a data point where the unit pulls of the
    // others cancel, so it is the median (the Vardi–Zhang case).
    let c = Point3::new(3.0, -2.0, 5.0);
    let mut pts = vec![c];
    for v in [
        [1.0, 1.0, 1.0],
        [1.0, -1.0, -1.0],
        [-1.0, 1.0, -1.0],
        [-1.0, -1.0, 1.0],
    ] {
        pts.push(c + Vector3::from(v) * 4.0);
    }
    let m = geometric_median(&pts).expect("median");
    assert!((m - c).norm() < 1e-8, "{m} vs {c}");
    // Robust: one of five predictions 1 m away moves the median by little (the mean by 200 mm).
    let mut noisy = pts.clone();
    noisy[1] = c + Vector3::new(1000.0, 0.0, 0.0);
    let m = geometric_median(&noisy).expect("median");
    assert!(
        (m - c).norm() < 4.0,
        "median moved {:.2} mm",
        (m - c).norm()
    );
}

#[test]
fn an_outlier_template_is_outvoted_and_flagged() {
    use gnathos_fit::landmark::{combine, Prediction, TemplateFit};
    let mesh = common_bumpy();
    let on = |p: Point3<f64>| mesh.bvh().closest_point(&p).expect("closest").position;
    let truth = on(Point3::new(40.0, 0.0, 0.0));
    let fit = |name: &str, p: Point3<f64>, rms: f64| TemplateFit {
        template: name.into(),
        similarity: Transform::identity(),
        scale: 1.0,
        chosen_hypothesis: 0,
        ransac_fitness: 1.0,
        matches: 0,
        similarity_rms: rms,
        runner_up_ratio: f64::INFINITY,
        deformed_rms: rms,
        cpd_sigma: 0.0,
        cpd_iterations: 0,
        cpd_rms_displacement: 0.0,
        rejected: false,
        predictions: vec![Prediction {
            id: "a".into(),
            rigid: [p.x, p.y, p.z],
            mapped: [p.x, p.y, p.z],
            deformed: [p.x, p.y, p.z],
            position: [p.x, p.y, p.z],
            residual: 0.0,
        }],
    };
    let near = |dy: f64, dz: f64| on(truth + Vector3::new(0.0, dy, dz));
    let fits = vec![
        fit("a", near(0.5, 0.0), 0.5),
        fit("b", near(-0.5, 0.3), 0.6),
        fit("c", near(0.0, -0.5), 0.5),
        fit("outlier", near(0.0, 25.0), 0.55),
    ];
    let r = combine(fits, &mesh, None, &LandmarkOptions::default()).expect("combine");
    let p = r.landmarks.position("a").expect("placed");
    assert!(
        (p - truth).norm() < 1.0,
        "combined {:.2} mm from the truth",
        (p - truth).norm()
    );
    let c = &r.combined[0];
    assert_eq!(c.templates, 4);
    assert!(c.max_deviation > 20.0 && c.spread < 1.5, "{c:?}");
    // A template whose registration failed (surface RMS far above the others) is left out.
    let fits = vec![
        fit("a", near(0.5, 0.0), 0.5),
        fit("b", near(-0.5, 0.3), 0.6),
        fit("c", near(0.0, -0.5), 0.5),
        fit("failed", near(0.0, 25.0), 6.0),
    ];
    let r = combine(fits, &mesh, None, &LandmarkOptions::default()).expect("combine");
    assert!(
        r.fits[3].rejected && r.combined[0].templates == 3,
        "{:?}",
        r.warnings
    );
    // Disagreement beyond the threshold is flagged.
    let fits = vec![
        fit("a", near(6.0, 0.0), 0.5),
        fit("b", near(-6.0, 0.0), 0.5),
    ];
    let r = combine(fits, &mesh, None, &LandmarkOptions::default()).expect("combine");
    assert!(r.combined[0].warning && !r.warnings.is_empty());
}

#[test]
fn a_mirrored_template_is_outward_with_sides_swapped() {
    use gnathos_fit::landmark::swap_side_suffix;
    let s = specimen(3, 0, 3000);
    let options = LandmarkOptions::default();
    let t = Template::new("t", s.mesh.clone(), s.truth.clone(), &options).expect("tpl");
    let m = t.mirrored("m", swap_side_suffix, &options).expect("mirror");
    assert!(
        m.mesh.signed_volume() > 0.0,
        "faces must stay outward after the reflection"
    );
    // 4L of the mirror is the reflection of 4R of the original.
    let a = t.landmarks.position("4R").expect("4R");
    let b = m.landmarks.position("4L").expect("4L");
    assert!((b - Point3::new(-a.x, a.y, a.z)).norm() < 1e-12);
    assert_eq!(swap_side_suffix("12L"), "12R");
    assert_eq!(swap_side_suffix("2"), "2");
}
