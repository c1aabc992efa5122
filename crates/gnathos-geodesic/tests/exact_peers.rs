//! Exact distances against Kirsanov's MMP (pygeodesic) on a sphere and the real
//! mandibles: fixtures in `tests/fixtures/exact_peers.json`, made by
//! `tools/make_peer_fixtures.py`. Tolerance: 1e-6 relative (plus 1e-9 mm absolute).

mod common;

use gnathos_geodesic::exact::ExactSolver;
use gnathos_mesh::{SurfacePoint, TriMesh};

fn check(mesh: &TriMesh, fixture: &serde_json::Value) {
    let name = fixture["mesh"].as_str().unwrap();
    assert_eq!(
        mesh.vertex_count() as u64,
        fixture["vertices"].as_u64().unwrap(),
        "{name}"
    );
    let solver = ExactSolver::new(mesh);
    let targets: Vec<SurfacePoint> = fixture["targets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| SurfacePoint::at_vertex(mesh, t.as_u64().unwrap() as u32).unwrap())
        .collect();
    let mut worst: f64 = 0.0;
    for (s, row) in fixture["sources"]
        .as_array()
        .unwrap()
        .iter()
        .zip(fixture["distances_mm"].as_array().unwrap())
    {
        let src = SurfacePoint::at_vertex(mesh, s.as_u64().unwrap() as u32).unwrap();
        let ours = solver.distances_to(&src, &targets).unwrap();
        let field = solver.distances(&[src]).unwrap();
        for (i, (d, peer)) in ours.iter().zip(row.as_array().unwrap()).enumerate() {
            let peer = peer.as_f64().unwrap();
            let err = (d - peer).abs();
            worst = worst.max(err / peer.max(1e-9));
            assert!(
                err <= 1e-6 * peer + 1e-9,
                "{name}: source {s} target {i}: ours {d} vs pygeodesic {peer}"
            );
            // The full field agrees with the early-exit query.
            let v = targets[i].as_vertex(mesh, 1e-12).unwrap() as usize;
            assert!((field[v] - d).abs() <= 1e-12 * d.max(1.0));
        }
    }
    eprintln!("{name}: worst relative difference to pygeodesic {worst:.2e}");
}

fn fixtures() -> serde_json::Value {
    let text = include_str!("fixtures/exact_peers.json");
    serde_json::from_str(text).unwrap()
}

fn fixture(name: &str) -> serde_json::Value {
    fixtures()["meshes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["mesh"] == name)
        .unwrap()
        .clone()
}

#[test]
fn sphere_matches_pygeodesic() {
    check(&common::icosphere(4, 50.0), &fixture("icosphere4_r50"));
}

#[test]
fn real_off_matches_pygeodesic() {
    let Some(dir) = common::real_dir() else {
        return;
    };
    check(
        &common::read_off(&dir.join("PROJ2020_jaws/Sapien.off")),
        &fixture("Sapien"),
    );
}

#[test]
fn real_stl_matches_pygeodesic() {
    let Some(dir) = common::real_dir() else {
        return;
    };
    check(
        &common::read_stl(&dir.join("csg-mandible-test/Bone_A.stl")),
        &fixture("Bone_A"),
    );
}

#[test]
fn real_ply_with_slivers_matches_pygeodesic() {
    let Some(dir) = common::real_dir() else {
        return;
    };
    check(
        &common::read_ply(&dir.join("OpenMandible/CorticalBone.1.boundary.ply")),
        &fixture("CorticalBone"),
    );
}
