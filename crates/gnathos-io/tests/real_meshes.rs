//! The real mandibles in `shared/data/real/`: counts must equal the file headers and the
//! folder README (independent of our reader). Skipped with a visible line when absent.

use std::path::{Path, PathBuf};

use gnathos_io::{read_mesh, Encoding, MeshFormat};
use gnathos_mesh::Units;

fn real() -> Option<PathBuf> {
    let p = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/real"
    ));
    if p.is_dir() {
        Some(p)
    } else {
        eprintln!("SKIP: real mesh folder {} not found", p.display());
        None
    }
}

/// Closed, single-component, manifold: every edge has exactly two faces.
fn assert_closed_manifold(path: &Path, mesh: &gnathos_mesh::TriMesh) {
    let topo = mesh.topology();
    assert!(
        topo.boundary_loops().is_empty(),
        "{}: boundary loops",
        path.display()
    );
    assert_eq!(topo.components().len(), 1, "{}", path.display());
}

#[test]
fn proj2020_off_jaws_have_5000_vertices_9996_faces() {
    let Some(dir) = real() else { return };
    for name in ["Sapien.off", "Arago13.off", "Mauer.off"] {
        let path = dir.join("PROJ2020_jaws").join(name);
        let f = read_mesh(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(f.format, MeshFormat::Off);
        assert_eq!(f.mesh.vertex_count(), 5000, "{name}");
        assert_eq!(f.mesh.face_count(), 9996, "{name}");
        assert_eq!(f.info.polygons_triangulated, 0);
        assert_closed_manifold(&path, &f.mesh);
        // Genus 0 (README): V - E + F = 2.
        assert_eq!(f.mesh.topology().components()[0].euler_characteristic, 2);
    }
}

#[test]
fn bone_a_stl_welds_to_18113_vertices_36226_faces() {
    let Some(dir) = real() else { return };
    let path = dir.join("csg-mandible-test/Bone_A.stl");
    let f = read_mesh(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(f.info.encoding, Encoding::BinaryLittleEndian);
    assert_eq!(f.mesh.face_count(), 36226);
    assert_eq!(f.mesh.vertex_count(), 18113);
    assert_eq!(f.info.raw_vertex_count, 3 * 36226);
    assert_eq!(f.info.welded_vertices, 3 * 36226 - 18113);
    // Header "... UNITS=MM".
    assert_eq!(f.info.units, Some(Units::Mm));
    assert_eq!(f.mesh.units(), Some(Units::Mm));
    assert_closed_manifold(&path, &f.mesh);
    // Genus 1 (README): V - E + F = 0.
    assert_eq!(f.mesh.topology().components()[0].euler_characteristic, 0);
}

#[test]
fn cortical_bone_ply_has_21472_vertices_42992_faces() {
    let Some(dir) = real() else { return };
    let path = dir.join("OpenMandible/CorticalBone.1.boundary.ply");
    let f = read_mesh(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(f.info.encoding, Encoding::BinaryLittleEndian);
    assert_eq!(f.mesh.vertex_count(), 21472);
    assert_eq!(f.mesh.face_count(), 42992);
    assert!(f.info.comments.iter().any(|c| c.contains("trimesh")));
    assert_closed_manifold(&path, &f.mesh);
    // Genus 13 (README): V - E + F = 2 - 2·13.
    assert_eq!(f.mesh.topology().components()[0].euler_characteristic, -24);
}

#[test]
fn real_meshes_survive_every_writer() {
    let Some(dir) = real() else { return };
    let f = read_mesh(&dir.join("PROJ2020_jaws/Sapien.off")).unwrap_or_else(|e| panic!("{e}"));
    for format in MeshFormat::ALL {
        let bytes = gnathos_io::encode_mesh(&f.mesh, format, &Default::default()).unwrap();
        let back = gnathos_io::read_mesh_bytes(&bytes, format, "sapien".as_ref())
            .unwrap_or_else(|e| panic!("{format}: {e}"));
        assert_eq!(back.mesh.face_count(), 9996, "{format}");
        // No two Sapien vertices coincide in f32, so even STL keeps all 5000.
        assert_eq!(back.mesh.vertex_count(), 5000, "{format}");
    }
}
