//! Parameters do what they say: ramus height and the exact global size factor.

use gnathos_synth::{generate, GenerateOptions, MandibleParams};

fn opts() -> GenerateOptions {
    GenerateOptions {
        target_vertices: 6000,
        ..GenerateOptions::default()
    }
}

#[test]
fn ten_percent_more_ramus_height_gives_ten_percent_longer_condylion_gonion() {
    let base = MandibleParams::default();
    let taller = MandibleParams {
        ramus_height: base.ramus_height * 1.1,
        ..base.clone()
    };
    let a = generate(&base, &opts()).expect("base");
    let b = generate(&taller, &opts()).expect("taller");
    for side in ["L", "R"] {
        let d = |sp: &gnathos_synth::Specimen| {
            let co = sp.truth.position(&format!("8{side}")).expect("condylion");
            let go = sp.truth.position(&format!("7{side}")).expect("gonion");
            (co - go).norm()
        };
        let ratio = d(&b) / d(&a);
        eprintln!(
            "side {side}: Co-Go {:.2} -> {:.2} mm, ratio {ratio:.4}",
            d(&a),
            d(&b)
        );
        assert!((ratio - 1.10).abs() < 0.03, "ratio {ratio}");
    }
}

#[test]
fn size_factor_scales_every_distance_exactly() {
    let base = MandibleParams::default();
    let s = 1.17;
    let scaled = MandibleParams {
        size: s,
        ..base.clone()
    };
    let a = generate(&base, &opts()).expect("base");
    let b = generate(&scaled, &opts()).expect("scaled");
    assert_eq!(a.mesh.faces(), b.mesh.faces(), "same connectivity");
    let la = &a.truth.landmarks;
    let lb = &b.truth.landmarks;
    let mut worst = 0.0f64;
    for i in 0..la.len() {
        for j in i + 1..la.len() {
            let (pa, qa) = (
                la[i].position.expect("placed"),
                la[j].position.expect("placed"),
            );
            let (pb, qb) = (
                lb[i].position.expect("placed"),
                lb[j].position.expect("placed"),
            );
            let rel = ((pb - qb).norm() / (pa - qa).norm() - s).abs() / s;
            worst = worst.max(rel);
        }
    }
    assert!(worst < 1e-9, "worst relative error {worst}");
    let area_ratio = b.mesh.surface_area() / a.mesh.surface_area();
    assert!(
        (area_ratio / (s * s) - 1.0).abs() < 1e-9,
        "area ratio {area_ratio}"
    );
}
