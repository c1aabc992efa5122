//! Same seed, same bytes: generation, class sampling and observers are bit-identical.

use gnathos_synth::{generate, simulate_observers, ClassSpec, GenerateOptions, ObserverSpec};

#[test]
fn same_seed_gives_bit_identical_output() {
    let class = ClassSpec::adult_male_16_24();
    let params = class.sample(3, 42);
    assert_eq!(params, class.sample(3, 42));
    assert_ne!(params, class.sample(3, 43));
    // A larger class extends a smaller one.
    assert_eq!(class.sample(5, 42)[..3], params[..]);
    let opts = GenerateOptions {
        target_vertices: 5000,
        ..GenerateOptions::default()
    };
    let a = generate(&params[1], &opts).expect("generates");
    let b = generate(&params[1], &opts).expect("generates");
    assert_eq!(a.mesh.faces(), b.mesh.faces());
    for (p, q) in a.mesh.positions().iter().zip(b.mesh.positions()) {
        for k in 0..3 {
            assert_eq!(p[k].to_bits(), q[k].to_bits());
        }
    }
    for (l, m) in a.truth.landmarks.iter().zip(&b.truth.landmarks) {
        let (p, q) = (l.position.expect("placed"), m.position.expect("placed"));
        assert_eq!(p.map(f64::to_bits), q.map(f64::to_bits));
    }
    let spec = ObserverSpec::default();
    let oa = simulate_observers(&a, &spec, 7);
    let ob = simulate_observers(&b, &spec, 7);
    assert_eq!(oa, ob);
    assert_ne!(oa, simulate_observers(&a, &spec, 8));
    // Serialised parameters round-trip (to 1 ulp: serde_json without its `float_roundtrip`
    // feature may parse the last bit differently).
    let json = serde_json::to_value(&params[1]).expect("serialises");
    let back: gnathos_synth::MandibleParams = serde_json::from_value(json.clone()).expect("parses");
    assert_eq!(back.perturbation_seed, params[1].perturbation_seed);
    assert!((back.ramus_height - params[1].ramus_height).abs() <= 1e-12 * params[1].ramus_height);
    assert!((back.gonial_angle_deg - params[1].gonial_angle_deg).abs() <= 1e-12 * 180.0);
}
