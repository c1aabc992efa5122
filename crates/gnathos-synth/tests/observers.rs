//! Simulated observers: counts, snapping, bias fixed across sessions, error size per
//! definition quality.

use gnathos_synth::{
    generate, paper31_definitions, simulate_observers, DefinitionQuality, GenerateOptions,
    MandibleParams, ObserverSpec,
};

#[test]
fn observers_err_as_specified() {
    let opts = GenerateOptions {
        target_vertices: 6000,
        ..GenerateOptions::default()
    };
    let sp = generate(&MandibleParams::default(), &opts).expect("generates");
    let spec = ObserverSpec {
        observers: 3,
        sessions: 40,
        ..ObserverSpec::default()
    };
    let obs = simulate_observers(&sp, &spec, 11);
    assert_eq!(obs.len(), 3 * 40);
    assert_eq!(obs[0].observer, "O1");
    assert_eq!(obs[0].session, 1);
    assert_eq!(obs[40].observer, "O2");
    let bvh = sp.mesh.bvh();
    let defs = paper31_definitions();
    // Per quality: RMS 3D error over all markings; with per-axis SD sd, snapping leaves
    // about two tangential axes: RMS ≈ sd·sqrt(2)·sqrt(1 + bias_fraction²), within 35 %.
    let mut sum = [0.0f64; 3];
    let mut count = [0usize; 3];
    for o in &obs {
        assert_eq!(o.landmarks.len(), 31);
        for ((l, t), d) in o
            .landmarks
            .landmarks
            .iter()
            .zip(&sp.truth.landmarks)
            .zip(defs)
        {
            let p = l.position.expect("marked");
            assert!(
                bvh.closest_point(&p).expect("mesh").distance < 1e-9,
                "snapped"
            );
            let e = (p - t.position.expect("truth")).norm_squared();
            let k = match d.quality {
                DefinitionQuality::Good => 0,
                DefinitionQuality::Fair => 1,
                DefinitionQuality::Poor => 2,
            };
            sum[k] += e;
            count[k] += 1;
        }
    }
    for k in 0..3 {
        let rms = (sum[k] / count[k] as f64).sqrt();
        let expected = spec.session_sd[k]
            * 2f64.sqrt()
            * (1.0 + spec.bias_fraction * spec.bias_fraction).sqrt();
        eprintln!("quality {k}: RMS error {rms:.3} mm, expected about {expected:.3} mm");
        assert!(
            (rms / expected - 1.0).abs() < 0.35,
            "quality {k}: {rms} vs {expected}"
        );
    }
    // Bias is fixed per observer: the session mean of observer 1 differs from observer 2's
    // by more than the session noise alone would allow, and the same observer's sessions
    // scatter around their own mean.
    let mean = |o: usize, id: usize| {
        let mut m = nalgebra::Vector3::zeros();
        for s in 0..40 {
            m += obs[o * 40 + s].landmarks.landmarks[id]
                .position
                .expect("marked")
                .coords;
        }
        m / 40.0
    };
    let mut spread = 0.0;
    for id in 0..31 {
        spread += (mean(0, id) - mean(1, id)).norm();
    }
    spread /= 31.0;
    // Session-mean noise is sd/sqrt(40) ~ 0.15 mm; biases are 0.6 sd ~ 0.5 mm per axis.
    eprintln!("mean distance between observer means {spread:.3} mm");
    assert!(spread > 0.3, "{spread}");
}
