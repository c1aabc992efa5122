//! `validate_pair` on an exactly scaled (and moved) copy of a mandible: every method must
//! recover the copy. Truth is analytic: geodesic lengths scale by s under x -> R s x + t, so
//! the uniform and similarity scale factors are s, and once scaled and registered the source
//! lies on the target (every distance 0).

use gnathos_mesh::nalgebra::{Point3, Rotation3, Vector3};
use gnathos_mesh::{LandmarkSet, TriMesh};
use gnathos_pipeline::inputs::snap;
use gnathos_pipeline::scale::{reference_lengths, ScaleMethod};
use gnathos_pipeline::validate::{
    validate_pair, validate_specimens, work_items, Registration, Specimen, ValidateOptions,
};
use gnathos_pipeline::NoProgress;
use gnathos_synth::{generate, ClassSpec, GenerateOptions};

const S: f64 = 1.137;

fn moved(p: Point3<f64>) -> Point3<f64> {
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), 0.35)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), -0.2);
    r * Point3::from(p.coords * S) + Vector3::new(12.0, -40.0, 7.5)
}

/// The reference pair (1, 7): averaged over L/R.
fn pair_17() -> [String; 2] {
    ["1".to_string(), "7".to_string()]
}

fn specimen(id: &str, mesh: TriMesh, truth: &LandmarkSet, size: f64) -> Specimen {
    let landmarks = snap(&mesh, truth, id).expect("landmarks on the surface");
    let pair = ["1".to_string(), "7".to_string()];
    let references = reference_lengths(&mesh, &landmarks, &pair, id).unwrap();
    Specimen {
        id: id.into(),
        mesh,
        landmarks,
        reference: references.combined(),
        references,
        size: Some(size),
    }
}

fn pair() -> (Specimen, Specimen) {
    let params = ClassSpec::adult_male_16_24().sample(1, 5).remove(0);
    let g = generate(
        &params,
        &GenerateOptions {
            target_vertices: 3000,
            ..GenerateOptions::default()
        },
    )
    .expect("synthetic mandible");
    let mut copy = g.mesh.clone();
    copy.map_positions(moved).unwrap();
    let mut truth_copy = LandmarkSet::new();
    truth_copy.frame = g.truth.frame;
    truth_copy.units = g.truth.units;
    for l in &g.truth.landmarks {
        truth_copy.push(l.id.clone(), l.position.map(moved));
    }
    (
        specimen("A", g.mesh, &g.truth, 1.0),
        specimen("B", copy, &truth_copy, S),
    )
}

#[test]
fn every_method_recovers_an_exactly_scaled_copy() {
    let (a, b) = pair();
    let (ra, rb) = (a.reference.unwrap(), b.reference.unwrap());
    assert!((rb / ra - S).abs() < 1e-9, "geodesic ratio {}", rb / ra);
    let options = ValidateOptions {
        tolerance: 0.01,
        ..ValidateOptions::new("unused.toml")
    };
    // The unscaled baseline cannot reach a copy 1.137 times as large.
    let unscaled = validate_pair(&a, &b, ScaleMethod::Unscaled, &pair_17(), &options).unwrap();
    assert!(
        unscaled.rms > 1.0 && unscaled.error.is_none(),
        "{unscaled:?}"
    );
    assert!(unscaled.tre_loo.unwrap() > 1.0);
    let fit = ValidateOptions {
        registration: Registration::Fit,
        ..options.clone()
    };
    for (method, options) in ScaleMethod::ALL[1..]
        .iter()
        .flat_map(|&m| [(m, &options), (m, &fit)])
    {
        let row = validate_pair(&a, &b, method, &pair_17(), options).unwrap();
        assert_eq!((row.source.as_str(), row.target.as_str()), ("A", "B"));
        // An exact copy: every landmark is predicted exactly when left out.
        let loo = row.tre_loo.expect("a leave-one-out TRE");
        assert!(
            loo < 1e-6,
            "{} {}: loo {loo}",
            method.name(),
            row.registration
        );
        assert!(!row.tre_loo_landmarks.is_empty());
        if options.registration == Registration::Fit {
            assert!(
                row.rms < 1e-6 && row.fre < 1e-6,
                "{}: {row:?}",
                method.name()
            );
            assert!(row.tre.is_nan(), "no landmark outside the fit under `fit`");
            continue;
        }
        assert_eq!(row.method, method.name());
        assert!(row.error.is_none());
        // Distances in mm on a ~100 mm mandible: 1e-6 mm is far below anything meaningful.
        assert!(row.rms < 1e-6, "{}: rms {}", method.name(), row.rms);
        assert!(row.max < 1e-5, "{}: max {}", method.name(), row.max);
        assert!(
            row.fre < 1e-6 && row.tre < 1e-6,
            "{}: {row:?}",
            method.name()
        );
        assert_eq!(row.within_tolerance, 100.0);
        assert_eq!(row.true_scale, Some(S));
        match method {
            ScaleMethod::Uniform | ScaleMethod::Similarity | ScaleMethod::Growth => {
                let s = row.scale.expect("a scale factor");
                assert!((s - S).abs() < 1e-9, "{}: scale {s}", method.name());
                assert!(row.scale_error_pct.unwrap().abs() < 1e-6);
            }
            _ => assert_eq!(row.scale, None),
        }
    }
    // The reverse pair recovers 1/s.
    let back = validate_pair(&b, &a, ScaleMethod::Uniform, &pair_17(), &options).unwrap();
    assert!((back.scale.unwrap() - 1.0 / S).abs() < 1e-9);
}

#[test]
fn work_list_is_every_ordered_pair_source_major() {
    let m = [ScaleMethod::Uniform, ScaleMethod::Tps];
    let items = work_items(3, &m);
    let expected: Vec<(usize, usize, ScaleMethod)> =
        [(0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1)]
            .into_iter()
            .flat_map(|(i, j)| m.iter().map(move |&k| (i, j, k)))
            .collect();
    assert_eq!(items, expected);
    assert!(work_items(1, &m).is_empty());
}

#[test]
fn a_failing_pair_becomes_a_row_with_its_error() {
    let (a, mut b) = pair();
    // Without a target reference length uniform scaling cannot run; TPS still can.
    b.reference = None;
    let options = ValidateOptions {
        methods: vec![ScaleMethod::Uniform, ScaleMethod::Tps],
        ..ValidateOptions::new("unused.toml")
    };
    let rows = validate_specimens(&[a, b], &pair_17(), &options, &NoProgress);
    assert_eq!(rows.len(), 4);
    let failed: Vec<_> = rows.iter().filter(|r| r.error.is_some()).collect();
    // A -> B uniform needs B's reference; B -> A uniform needs B's too (as the source).
    assert_eq!(failed.len(), 2, "{rows:?}");
    assert!(failed
        .iter()
        .all(|r| r.method == "uniform" && r.rms.is_nan()));
    assert!(rows
        .iter()
        .filter(|r| r.method == "tps")
        .all(|r| r.rms < 1e-6));
}
