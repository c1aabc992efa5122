//! Our GLB output checked by an independent implementation, the `gltf` crate (which
//! validates the document against the glTF 2.0 schema rules on import), plus the
//! container rules we must follow ourselves (4-byte aligned chunks, accessor bounds).

use gnathos_io::{encode_glb_scene, encode_mesh, MeshFormat, WriteOptions};
use gnathos_mesh::TriMesh;

fn tet(offset: f64, colors: bool) -> TriMesh {
    let p = [
        [0.0, 0.0, 0.0],
        [10.0, 0.0, 0.0],
        [0.0, 20.0, 0.0],
        [0.0, 0.0, 30.0],
    ]
    .map(|v| [v[0] + offset, v[1] - offset, v[2]]);
    let mut m = TriMesh::from_arrays(&p, &[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]).unwrap();
    if colors {
        m.set_colors(Some(vec![[255, 0, 0], [0, 255, 0], [0, 0, 255], [9, 9, 9]]))
            .unwrap();
    }
    m
}

fn check_container(bytes: &[u8]) {
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(
        u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize,
        bytes.len()
    );
    let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    assert_eq!(json_len % 4, 0);
    assert_eq!(&bytes[16..20], b"JSON");
    let bin_at = 20 + json_len;
    let bin_len = u32::from_le_bytes(bytes[bin_at..bin_at + 4].try_into().unwrap()) as usize;
    assert_eq!(bin_len % 4, 0);
    assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
    assert_eq!(bin_at + 8 + bin_len, bytes.len());
}

#[test]
fn single_mesh_glb_imports_in_gltf_crate_with_bounds() {
    for float_colors in [false, true] {
        let mesh = tet(5.0, true);
        let opts = WriteOptions {
            glb_float_colors: float_colors,
            ..WriteOptions::default()
        };
        let bytes = encode_mesh(&mesh, MeshFormat::Glb, &opts).unwrap();
        check_container(&bytes);
        let gltf = gltf::Gltf::from_slice(&bytes).expect("gltf validates our GLB");
        let blob = gltf.blob.clone().expect("BIN chunk");
        let doc = gltf.document;
        assert_eq!(doc.as_json().asset.generator.as_deref(), Some("gnathos"));
        let prim = doc.meshes().next().unwrap().primitives().next().unwrap();
        assert_eq!(prim.mode(), gltf::mesh::Mode::Triangles);
        let bb = prim.bounding_box();
        assert_eq!(bb.min, [5.0, -5.0, 0.0]);
        assert_eq!(bb.max, [15.0, 15.0, 30.0]);
        let reader = prim.reader(|b| (b.index() == 0).then_some(blob.as_slice()));
        let pos: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
        assert_eq!(pos[2], [5.0, 15.0, 0.0]);
        let idx: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
        assert_eq!(
            idx,
            mesh.faces().iter().flatten().copied().collect::<Vec<_>>()
        );
        let colors: Vec<[u8; 4]> = reader.read_colors(0).unwrap().into_rgba_u8().collect();
        assert_eq!(colors[1], [0, 255, 0, 255]);
        assert_eq!(colors[3], [9, 9, 9, 255]);
    }
}

#[test]
fn scene_glb_has_named_nodes_each_with_mesh_and_material() {
    let a = tet(0.0, false);
    let b = tet(100.0, true);
    let bytes = encode_glb_scene(&[("mandible", &a), ("guide", &b)]).unwrap();
    check_container(&bytes);
    let doc = gltf::Gltf::from_slice(&bytes)
        .expect("valid scene")
        .document;
    let names: Vec<_> = doc.nodes().map(|n| n.name().unwrap().to_string()).collect();
    assert_eq!(names, ["mandible", "guide"]);
    assert_eq!(doc.meshes().count(), 2);
    assert_eq!(doc.materials().count(), 2);
    let scene = doc.default_scene().unwrap();
    assert_eq!(scene.nodes().count(), 2);
    for (i, n) in doc.nodes().enumerate() {
        let m = n.mesh().unwrap();
        assert_eq!(m.index(), i);
        assert_eq!(m.primitives().next().unwrap().material().index(), Some(i));
    }
    // Our reader reads both parts back, in order.
    let back = gnathos_io::read_mesh_bytes(&bytes, MeshFormat::Glb, "s.glb".as_ref()).unwrap();
    assert_eq!(back.mesh.face_count(), 8);
    assert_eq!(back.mesh.position(4).x, 100.0);
    // Colours only on one part: not kept for the merged mesh.
    assert!(back.mesh.colors().is_none());
}

#[test]
fn reader_applies_node_transforms() {
    // Rewrite our own GLB's node with a translation + uniform scale: positions must follow.
    let bytes = encode_mesh(&tet(0.0, false), MeshFormat::Glb, &WriteOptions::default()).unwrap();
    let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let mut doc: serde_json::Value = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    doc["nodes"][0]["translation"] = serde_json::json!([1.0, 2.0, 3.0]);
    doc["nodes"][0]["scale"] = serde_json::json!([2.0, 2.0, 2.0]);
    let mut js = serde_json::to_vec(&doc).unwrap();
    while js.len() % 4 != 0 {
        js.push(b' ');
    }
    let bin = &bytes[20 + json_len..];
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&((12 + 8 + js.len() + bin.len()) as u32).to_le_bytes());
    out.extend_from_slice(&(js.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&js);
    out.extend_from_slice(bin);
    let back = gnathos_io::read_mesh_bytes(&out, MeshFormat::Glb, "t.glb".as_ref()).unwrap();
    // (10, 0, 0) scaled by 2 then moved by (1, 2, 3).
    let p = back.mesh.position(1);
    assert!((p.x - 21.0).abs() < 1e-12 && (p.y - 2.0).abs() < 1e-12 && (p.z - 3.0).abs() < 1e-12);
}
