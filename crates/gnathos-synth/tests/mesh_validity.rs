//! The default specimen is a closed, outward-wound, genus-0 manifold without
//! self-intersections, with well-shaped triangles and the requested vertex count.

use gnathos_synth::check::{min_angle_deg, self_intersections};
use gnathos_synth::{generate, GenerateOptions, MandibleParams};

#[test]
fn default_specimen_is_a_clean_closed_manifold() {
    let t = std::time::Instant::now();
    let opts = GenerateOptions::default();
    let sp = generate(&MandibleParams::default(), &opts).expect("default parameters generate");
    let elapsed = t.elapsed();
    let mesh = &sp.mesh;
    eprintln!(
        "default specimen: {} vertices, {} faces, area {:.0} mm², volume {:.0} mm³, generated in {:.2?} (dev profile)",
        mesh.vertex_count(),
        mesh.face_count(),
        mesh.surface_area(),
        mesh.signed_volume(),
        elapsed
    );
    let topo = mesh.topology();
    assert!(
        topo.is_closed_manifold(),
        "closed, manifold, consistently wound"
    );
    assert_eq!(topo.components().len(), 1, "one component");
    assert_eq!(
        topo.components()[0].genus(),
        Some(0),
        "genus 0 (Euler characteristic 2)"
    );
    assert!(
        mesh.signed_volume() > 0.0,
        "outward winding gives positive volume"
    );
    // Vertex count within 10 % of the target.
    let v = mesh.vertex_count() as f64;
    let target = opts.target_vertices as f64;
    assert!(
        (v - target).abs() <= 0.1 * target,
        "{v} vertices for a target of {target}"
    );
    // Triangle quality: no angle below 10 degrees.
    let min_angle = min_angle_deg(mesh);
    eprintln!("minimum triangle angle {min_angle:.2}°");
    assert!(min_angle > 10.0, "min angle {min_angle}°");
    // No two non-adjacent faces intersect.
    let hits = self_intersections(mesh);
    assert!(
        hits.is_empty(),
        "{} self-intersecting face pairs, first {:?}",
        hits.len(),
        hits.first()
    );
    // Plausible adult size: about 120 mm wide, 100 mm deep, 60-70 mm high.
    let bb = mesh.bounding_box().expect("non-empty");
    let ext = bb.extent();
    eprintln!("extent x {:.1} y {:.1} z {:.1} mm", ext[0], ext[1], ext[2]);
    assert!((105.0..140.0).contains(&ext[0]), "width {}", ext[0]);
    assert!((80.0..120.0).contains(&ext[1]), "depth {}", ext[1]);
    assert!((50.0..80.0).contains(&ext[2]), "height {}", ext[2]);
    assert_eq!(mesh.frame(), Some(gnathos_mesh::Frame::Ras));
    assert_eq!(mesh.units(), Some(gnathos_mesh::Units::Mm));
}

#[test]
fn small_target_vertex_count_is_met() {
    let opts = GenerateOptions {
        target_vertices: 6000,
        ..GenerateOptions::default()
    };
    let sp = generate(&MandibleParams::default(), &opts).expect("generates");
    let v = sp.mesh.vertex_count() as f64;
    assert!((v - 6000.0).abs() <= 600.0, "{v}");
    assert!(sp.mesh.topology().is_closed_manifold());
    assert_eq!(sp.mesh.topology().components()[0].genus(), Some(0));
}

#[test]
fn out_of_range_parameters_are_errors_not_panics() {
    let p = MandibleParams {
        gonial_angle_deg: 200.0,
        ..MandibleParams::default()
    };
    let err = generate(&p, &GenerateOptions::default()).unwrap_err();
    assert!(err.to_string().contains("gonial_angle_deg"), "{err}");
    let p = MandibleParams {
        size: f64::NAN,
        ..MandibleParams::default()
    };
    assert!(generate(&p, &GenerateOptions::default()).is_err());
    let o = GenerateOptions {
        target_vertices: 10,
        ..GenerateOptions::default()
    };
    assert!(generate(&MandibleParams::default(), &o).is_err());
}

#[test]
fn sampled_class_members_and_extremes_are_clean() {
    let class = gnathos_synth::ClassSpec::adult_male_16_24();
    let mut all = class.sample(2, 2024);
    // Extremes of the adult ranges.
    all.push(MandibleParams {
        gonial_angle_deg: 112.0,
        ramus_height: 70.0,
        bigonial_breadth: 90.0,
        bicondylar_breadth: 110.0,
        chin_prominence: 5.0,
        asymmetry: 0.05,
        ..MandibleParams::default()
    });
    all.push(MandibleParams {
        gonial_angle_deg: 132.0,
        ramus_height: 52.0,
        ramus_breadth: 27.0,
        bigonial_breadth: 106.0,
        bicondylar_breadth: 130.0,
        coronoid_rise: 4.0,
        notch_depth: 17.0,
        perturbation_amplitude: 1.0,
        ..MandibleParams::default()
    });
    let opts = GenerateOptions {
        target_vertices: 4000,
        ..GenerateOptions::default()
    };
    for (i, p) in all.iter().enumerate() {
        let sp = generate(p, &opts).expect("class members generate");
        let topo = sp.mesh.topology();
        assert!(topo.is_closed_manifold(), "specimen {i}");
        assert_eq!(topo.components().len(), 1, "specimen {i}");
        assert_eq!(topo.components()[0].genus(), Some(0), "specimen {i}");
        assert!(sp.mesh.signed_volume() > 0.0, "specimen {i}");
        let hits = self_intersections(&sp.mesh);
        assert!(
            hits.is_empty(),
            "specimen {i}: {} intersecting pairs",
            hits.len()
        );
        let a = min_angle_deg(&sp.mesh);
        assert!(a > 10.0, "specimen {i}: min angle {a}");
    }
}
