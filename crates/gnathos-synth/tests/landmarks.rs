//! Ground-truth landmarks: all 31 placed, exactly on the surface, on the correct side,
//! documented in docs/landmarks.md.

use gnathos_synth::{
    generate, paper31_definitions, GenerateOptions, MandibleParams, PAPER31_PAIRS,
};

fn specimen() -> gnathos_synth::Specimen {
    let opts = GenerateOptions {
        target_vertices: 8000,
        ..GenerateOptions::default()
    };
    generate(&MandibleParams::default(), &opts).expect("generates")
}

#[test]
fn truth_landmarks_lie_on_the_surface_on_their_side() {
    let sp = specimen();
    let defs = paper31_definitions();
    assert_eq!(defs.len(), 31);
    assert_eq!(sp.truth.len(), 31);
    assert!(sp.truth.duplicate_ids().is_empty());
    assert_eq!(sp.truth.frame, Some(gnathos_mesh::Frame::Ras));
    assert_eq!(sp.truth.units, Some(gnathos_mesh::Units::Mm));
    let bvh = sp.mesh.bvh();
    for (l, d) in sp.truth.landmarks.iter().zip(defs) {
        assert_eq!(l.id, d.id, "scheme order");
        let p = l.position.expect("every truth landmark is placed");
        let dist = bvh.closest_point(&p).expect("non-empty mesh").distance;
        assert!(dist < 1e-9, "{} is {dist} mm off the surface", l.id);
        if l.id.ends_with('L') {
            assert!(p.x < -5.0, "{} at x = {}", l.id, p.x);
        } else if l.id.ends_with('R') {
            assert!(p.x > 5.0, "{} at x = {}", l.id, p.x);
        } else {
            // Midline: the perturbation and snapping may move it slightly.
            assert!(p.x.abs() < 1.0, "{} at x = {}", l.id, p.x);
        }
    }
    // The stored surface points give the same positions.
    for ((id, sp_point), l) in sp.truth_surface_points.iter().zip(&sp.truth.landmarks) {
        assert_eq!(id, &l.id);
        assert_eq!(Some(sp_point.position(&sp.mesh)), l.position);
    }
}

#[test]
fn anatomy_is_where_it_should_be() {
    let sp = specimen();
    let p = |id: &str| sp.truth.position(id).expect("placed");
    // Menton is the lowest midline point, infradentale the highest, pogonion the most anterior.
    assert!(p("1").z < p("2").z && p("2").z < p("3").z);
    assert!(p("2").y > p("1").y && p("2").y > p("3").y - 1.0);
    for side in ["L", "R"] {
        let id = |n: u32| format!("{n}{side}");
        // Condylion and coronion high, gonion low and posterior, condyles posterior to gonion.
        assert!(
            p(&id(8)).z > p(&id(10)).z + 5.0,
            "condylion above the notch"
        );
        assert!(p(&id(9)).z > p(&id(10)).z + 5.0, "coronion above the notch");
        assert!(p(&id(7)).z < 10.0, "gonion near the lower border");
        assert!(p(&id(8)).y < p(&id(9)).y, "condyle behind the coronoid");
        assert!(
            p(&id(7)).y < p(&id(4)).y,
            "gonion behind the mental foramen"
        );
        // The lateral pole is lateral of condylion; the lingula medial to the ramus' outer face.
        assert!(p(&id(16)).x.abs() > p(&id(8)).x.abs());
        assert!(p(&id(15)).x.abs() < p(&id(16)).x.abs());
    }
    // Ramus height (condylion–gonion) near the parameter (60 mm): 3D offsets of a few mm.
    let co_go = (p("8R") - p("7R")).norm();
    assert!((co_go - 60.0).abs() < 6.0, "Co-Go {co_go}");
    // Bicondylar breadth between the lateral poles near the parameter (120 mm).
    let bic = (p("16R") - p("16L")).norm();
    assert!((bic - 120.0).abs() < 3.0, "bicondylar {bic}");
}

#[test]
fn pairs_and_docs_are_consistent() {
    assert_eq!(PAPER31_PAIRS.len(), 11);
    assert_eq!(PAPER31_PAIRS[10], (1, 7));
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/landmarks.md"
    ))
    .expect("docs/landmarks.md exists");
    for d in paper31_definitions() {
        let base = d.id.trim_end_matches(['L', 'R']);
        assert!(
            doc.contains(&format!("| {base} |")),
            "docs/landmarks.md lacks a row for {base}"
        );
        assert!(
            doc.contains(d.name),
            "docs/landmarks.md lacks the name {}",
            d.name
        );
    }
}

/// Regression: the anterior ramus point (11) was taken from every outline point in an s/z
/// window below the coronoid, which also holds the notch's own edge (coronion → notch); the
/// most posterior point there is next to the sigmoid notch, so 11 landed 2–15 mm from 10 and
/// 26–35 mm from the coronion instead of on the anterior border. It must lie on the anterior
/// border: in front of the notch, below the coronion, no further back than the coronion.
#[test]
fn anterior_ramus_point_is_on_the_anterior_border() {
    let class = gnathos_synth::ClassSpec::adult_male_16_24();
    let opts = GenerateOptions {
        target_vertices: 4000,
        ..GenerateOptions::default()
    };
    for seed in [1, 2] {
        for params in class.sample(3, seed) {
            let sp = generate(&params, &opts).expect("generates");
            let p = |id: &str| sp.truth.position(id).expect("placed");
            for side in ["L", "R"] {
                let (a, notch, cor) = (
                    p(&format!("11{side}")),
                    p(&format!("10{side}")),
                    p(&format!("9{side}")),
                );
                assert!(
                    a.y > notch.y + 15.0,
                    "seed {seed} 11{side} {a} vs notch {notch}"
                );
                assert!(
                    a.z < cor.z - 5.0,
                    "seed {seed} 11{side} {a} vs coronion {cor}"
                );
                assert!(
                    a.y > cor.y - 3.0,
                    "seed {seed} 11{side} {a} vs coronion {cor}"
                );
            }
        }
    }
}
