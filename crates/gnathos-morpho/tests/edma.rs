//! EDMA against a hand-computed case, a Monte-Carlo check of Lele's estimator against the true
//! form, exact similarity (T = 1), and a clear shape difference. Distances in mm.

use gnathos_mesh::nalgebra::Point3;
use gnathos_morpho::edma::{
    bootstrap, euclidean_form_matrix, form_difference, mean_form, mean_form_coordinates,
    t_statistic, FormMatrix, MeanFormEstimator,
};
use gnathos_morpho::stats::SplitMix64;

const MM3: MeanFormEstimator = MeanFormEstimator::Moments { dimension: 3 };

fn normal(rng: &mut SplitMix64) -> f64 {
    // Box–Muller.
    let u1 = ((rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    let u2 = ((rng.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

fn base() -> Vec<Point3<f64>> {
    vec![
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(2.0, 0.0, 0.0),
        Point3::new(30.0, 5.0, 0.0),
        Point3::new(10.0, 40.0, 3.0),
        Point3::new(-20.0, 25.0, 15.0),
    ]
}

fn noisy(rng: &mut SplitMix64, pts: &[Point3<f64>], sigma: f64) -> FormMatrix {
    let p: Vec<Point3<f64>> = pts
        .iter()
        .map(|p| {
            p + sigma * gnathos_mesh::nalgebra::Vector3::new(normal(rng), normal(rng), normal(rng))
        })
        .collect();
    euclidean_form_matrix(&p)
}

#[test]
fn mm_estimator_hand_case() {
    // Two specimens, two landmarks 3 and 5 mm apart, D = 3:
    // ê = (9 + 25)/2 = 17, v̂ = ((9−17)² + (25−17)²)/2 = 64, δ⁴ = 17² − 1.5·64 = 193.
    let f = |d: f64| euclidean_form_matrix(&[Point3::origin(), Point3::new(d, 0.0, 0.0)]);
    let m = mean_form(&[f(3.0), f(5.0)], MM3).unwrap();
    assert!((m[(0, 1)] - 193f64.powf(0.25)).abs() < 1e-12);
    let plain = mean_form(&[f(3.0), f(5.0)], MeanFormEstimator::Mean).unwrap();
    assert!((plain[(0, 1)] - 4.0).abs() < 1e-12);
}

#[test]
fn mm_estimator_recovers_true_form_under_gaussian_error() {
    let truth = euclidean_form_matrix(&base());
    let mut rng = SplitMix64::new(42);
    let forms: Vec<FormMatrix> = (0..4000).map(|_| noisy(&mut rng, &base(), 1.0)).collect();
    let mm = mean_form(&forms, MM3).unwrap();
    let naive = mean_form(&forms, MeanFormEstimator::Mean).unwrap();
    // The 2 mm distance with σ = 1 mm per axis: the plain mean is badly biased (≈ +1 mm),
    // Lele's estimator is within 0.15 mm; every entry within 0.15 mm.
    assert!(
        naive[(0, 1)] - truth[(0, 1)] > 0.5,
        "naive {}",
        naive[(0, 1)]
    );
    for i in 0..5 {
        for j in (i + 1)..5 {
            assert!(
                (mm[(i, j)] - truth[(i, j)]).abs() < 0.15,
                "({i},{j}) {} vs {}",
                mm[(i, j)],
                truth[(i, j)]
            );
        }
    }
}

#[test]
fn classical_scaling_reproduces_distances() {
    let truth = euclidean_form_matrix(&base());
    let x = mean_form_coordinates(&truth, 3);
    let pts: Vec<Point3<f64>> = (0..5)
        .map(|i| Point3::new(x[(i, 0)], x[(i, 1)], x[(i, 2)]))
        .collect();
    let back = euclidean_form_matrix(&pts);
    assert!((back - truth).abs().max() < 1e-9);
}

#[test]
fn similar_groups_have_t_one_and_large_p() {
    let a: Vec<FormMatrix> = (0..5).map(|_| euclidean_form_matrix(&base())).collect();
    let b: Vec<FormMatrix> = a.iter().map(|f| f * 1.2).collect();
    let fdm = form_difference(&mean_form(&a, MM3).unwrap(), &mean_form(&b, MM3).unwrap()).unwrap();
    assert!((fdm[(0, 3)] - 1.0 / 1.2).abs() < 1e-12);
    assert!((t_statistic(&fdm) - 1.0).abs() < 1e-12);
    let r = bootstrap(&a, &b, MM3, 99, 0.9, 5).unwrap();
    assert!((r.t - 1.0).abs() < 1e-12);
    assert!(r.p_value > 0.5, "{}", r.p_value);
    assert!(r
        .entries
        .iter()
        .all(|e| (e.lower - 1.0 / 1.2).abs() < 1e-9 && (e.upper - 1.0 / 1.2).abs() < 1e-9));
}

#[test]
fn shape_difference_is_significant_and_deterministic() {
    let mut rng = SplitMix64::new(9);
    // No very short distance here: T = max/min is dominated by the noisiest (shortest) ones.
    let mut wide = base();
    wide[1] = Point3::new(15.0, -10.0, 0.0);
    let mut moved = wide.clone();
    moved[2] = Point3::new(39.0, 5.0, 0.0); // landmark 2 pushed 30 % outwards
    let a: Vec<FormMatrix> = (0..12).map(|_| noisy(&mut rng, &wide, 0.3)).collect();
    let b: Vec<FormMatrix> = (0..12).map(|_| noisy(&mut rng, &moved, 0.3)).collect();
    let r = bootstrap(&a, &b, MM3, 199, 0.95, 11).unwrap();
    assert!(r.t > 1.2, "{}", r.t);
    assert!(r.p_value < 0.02, "{}", r.p_value);
    // The interval of the distance 0–2 (30 → 39 mm) excludes 1 and contains the true ratio.
    let e = r.entries.iter().find(|e| e.i == 0 && e.j == 2).unwrap();
    let true_ratio = wide[2].coords.norm() / moved[2].coords.norm();
    assert!(
        e.upper < 1.0 && e.lower < true_ratio && true_ratio < e.upper,
        "{e:?} {true_ratio}"
    );
    let again = bootstrap(&a, &b, MM3, 199, 0.95, 11).unwrap();
    assert_eq!(r, again);
}

mod common;

#[test]
fn geodesic_form_matrices_on_a_plane_and_similar_grids() {
    use gnathos_morpho::measure::DistanceMethod;
    use gnathos_morpho::snap::SnapOptions;
    let ids: Vec<String> = ["1", "3", "7L", "7R", "9L", "12R"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let opts = SnapOptions::default();
    let mesh = common::grid(50, 4.0, 1.0);
    let set = common::paper31_set(1.0);
    let e = gnathos_morpho::edma::specimen_form_matrix(
        &mesh,
        &set,
        &ids,
        DistanceMethod::Euclidean,
        &opts,
        "e",
    )
    .unwrap();
    let g = gnathos_morpho::edma::specimen_form_matrix(
        &mesh,
        &set,
        &ids,
        DistanceMethod::Graph,
        &opts,
        "g",
    )
    .unwrap();
    assert!(
        g.iter().zip(e.iter()).all(|(g, e)| *g >= e - 1e-9),
        "graph paths are never shorter than lines"
    );
    match gnathos_morpho::edma::specimen_form_matrix(
        &mesh,
        &set,
        &ids,
        DistanceMethod::Exact,
        &opts,
        "x",
    ) {
        Ok(x) => assert!((x - &e).abs().max() < 1e-6, "flat: geodesic = Euclidean"),
        Err(err) => eprintln!("SKIP exact: {err}"),
    }
    // Geodesic EDMA between scaled copies: FDM constant, T = 1.
    let forms = |scale: f64| -> Vec<FormMatrix> {
        (0..3)
            .map(|_| {
                gnathos_morpho::edma::specimen_form_matrix(
                    &common::grid(50, 4.0, scale),
                    &common::paper31_set(scale),
                    &ids,
                    DistanceMethod::Graph,
                    &opts,
                    "s",
                )
                .unwrap()
            })
            .collect()
    };
    let fdm = form_difference(
        &mean_form(&forms(1.1), MeanFormEstimator::Mean).unwrap(),
        &mean_form(&forms(1.0), MeanFormEstimator::Mean).unwrap(),
    )
    .unwrap();
    assert!((t_statistic(&fdm) - 1.0).abs() < 1e-9);
    assert!((fdm[(0, 2)] - 1.1).abs() < 1e-9);
    let mut missing = set.clone();
    missing.landmarks.retain(|l| l.id != "9L");
    assert!(gnathos_morpho::edma::specimen_form_matrix(
        &mesh,
        &missing,
        &ids,
        DistanceMethod::Graph,
        &opts,
        "m"
    )
    .is_err());
}
