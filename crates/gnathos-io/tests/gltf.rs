//! Our glTF output checked by an independent implementation, the `gltf` crate (schema rules
//! on import, its own accessor reader and node transforms), against closed forms: the sRGB
//! transfer function, the RAS/LPS → glTF axis maps, mm → m. Plus the reader on files made by
//! hand (quantized, sparse, `.gltf` + `.bin`, data URIs, required extensions).

use gnathos_io::gltf::{GltfScene, SceneLandmark, ScenePart, ScenePath};
use gnathos_io::{
    encode_glb_scene, encode_mesh, read_mesh, read_mesh_bytes, MeshFormat, ReadErrorKind,
    WriteOptions,
};
use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{Frame, LandmarkSet, TriMesh, Units};
use serde_json::{json, Value};

/// A closed tetrahedron, outward wound, offset along x and -y.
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
        m.set_colors(Some(vec![
            [255, 0, 0],
            [0, 255, 0],
            [128, 128, 128],
            [9, 9, 9],
        ]))
        .unwrap();
    }
    m.set_frame(Some(Frame::Ras));
    m.set_units(Some(Units::Mm));
    m
}

/// Keeps a written file for the Khronos validator when `GNATHOS_GLTF_OUT` names a folder
/// (`.ci/run` sets it and validates everything kept there).
fn keep(name: &str, bytes: &[u8]) {
    if let Some(dir) = std::env::var_os("GNATHOS_GLTF_OUT") {
        let dir = std::path::PathBuf::from(dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(name), bytes).unwrap();
    }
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

fn json_of(glb: &[u8]) -> Value {
    let n = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    serde_json::from_slice(&glb[20..20 + n]).unwrap()
}

/// A GLB from a JSON document and a BIN chunk (both padded).
fn glb(doc: &Value, bin: &[u8]) -> Vec<u8> {
    let mut js = serde_json::to_vec(doc).unwrap();
    while !js.len().is_multiple_of(4) {
        js.push(b' ');
    }
    let mut bin = bin.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&((28 + js.len() + bin.len()) as u32).to_le_bytes());
    out.extend_from_slice(&(js.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&js);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

/// The sRGB transfer function, written out from IEC 61966-2-1 (independent of the crate's).
fn srgb_to_linear(c: u8) -> f64 {
    let s = c as f64 / 255.0;
    if s <= 0.04045 {
        s / 12.92
    } else {
        ((s + 0.055) / 1.055).powf(2.4)
    }
}

/// World matrix (column-major f32) of node `i` through the gltf crate's own transforms.
fn world_point(doc: &gltf::Document, node: usize, p: [f32; 3]) -> [f64; 3] {
    let m = doc.nodes().nth(node).unwrap().transform().matrix();
    let mut out = [0.0f64; 3];
    for (r, o) in out.iter_mut().enumerate() {
        *o = (m[0][r] * p[0] + m[1][r] * p[1] + m[2][r] * p[2] + m[3][r]) as f64;
    }
    out
}

#[test]
fn single_mesh_in_the_gltf_crate_metres_y_up_normals_linear_colours() {
    for float_colors in [false, true] {
        let mesh = tet(5.0, true);
        let opts = WriteOptions {
            glb_float_colors: float_colors,
            ..WriteOptions::default()
        };
        let bytes = encode_mesh(&mesh, MeshFormat::Glb, &opts).unwrap();
        keep(&format!("tet_float_colors_{float_colors}.glb"), &bytes);
        check_container(&bytes);
        let gltf = gltf::Gltf::from_slice(&bytes).expect("gltf validates our GLB");
        let blob = gltf.blob.clone().expect("BIN chunk");
        let doc = gltf.document;
        assert_eq!(doc.as_json().asset.generator.as_deref(), Some("gnathos"));
        let prim = doc.meshes().next().unwrap().primitives().next().unwrap();
        assert_eq!(prim.mode(), gltf::mesh::Mode::Triangles);
        // The mesh data keeps millimetres and RAS.
        let bb = prim.bounding_box();
        assert_eq!(bb.min, [5.0, -5.0, 0.0]);
        assert_eq!(bb.max, [15.0, 15.0, 30.0]);
        let reader = prim.reader(|b| (b.index() == 0).then_some(blob.as_slice()));
        let pos: Vec<[f32; 3]> = reader.read_positions().unwrap().collect();
        assert_eq!(pos[2], [5.0, 15.0, 0.0]);
        // The node takes RAS mm to glTF metres, Y up: (x, y, z) -> 0.001 (-x, z, y).
        // (The gltf crate composes the matrix in f32: 0.1 µm tolerance.)
        let w = world_point(&doc, 0, pos[3]);
        let want = [-0.005, 0.030, -0.005];
        for k in 0..3 {
            assert!((w[k] - want[k]).abs() < 1e-7, "{w:?} vs {want:?}");
        }
        let idx: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
        assert_eq!(
            idx,
            mesh.faces().iter().flatten().copied().collect::<Vec<_>>()
        );
        // Smooth normals: unit length; at the corner (0,0,0)+offset of the tetrahedron the
        // three axis faces meet at right angles, so the angle-weighted normal is -(1,1,1)/√3.
        let normals: Vec<[f32; 3]> = reader.read_normals().unwrap().collect();
        for n in &normals {
            let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            assert!((l - 1.0).abs() < 1e-6);
        }
        let s = -1.0 / 3f32.sqrt();
        for k in 0..3 {
            assert!((normals[0][k] - s).abs() < 1e-6, "{:?}", normals[0]);
        }
        // Colours are linear: sRGB 128 -> 0.2158605, 9 -> 9/255/12.92.
        let colors: Vec<[f32; 4]> = reader.read_colors(0).unwrap().into_rgba_f32().collect();
        let tol = if float_colors { 1e-7 } else { 1.0 / 65535.0 };
        assert_eq!(colors[1], [0.0, 1.0, 0.0, 1.0]);
        for (i, c) in [(2, 128u8), (3, 9)] {
            let want = srgb_to_linear(c);
            assert!(
                (colors[i][0] as f64 - want).abs() <= tol,
                "{c}: {:?}",
                colors[i]
            );
        }
        assert!((srgb_to_linear(128) - 0.215_860_5).abs() < 1e-6);
        // A closed mesh is single-sided; lit by default.
        let mat = prim.material();
        assert!(!mat.double_sided());
        assert!(!mat.unlit());
    }
}

#[test]
fn lps_meshes_turn_to_y_up_and_centimetres_scale_by_a_hundredth() {
    let mut mesh = tet(0.0, false);
    mesh.set_frame(Some(Frame::Lps));
    mesh.set_units(Some(Units::Cm));
    let bytes = encode_mesh(&mesh, MeshFormat::Glb, &WriteOptions::default()).unwrap();
    keep("tet_lps_cm.glb", &bytes);
    let doc = gltf::Gltf::from_slice(&bytes).unwrap().document;
    // LPS (x, y, z) -> (x, z, -y); cm -> m is 0.01. Vertex 2 is (0, 20, 0).
    let w = world_point(&doc, 0, [0.0, 20.0, 0.0]);
    let want = [0.0, 0.0, -0.2];
    for k in 0..3 {
        assert!((w[k] - want[k]).abs() < 1e-7, "{w:?}");
    }
    // Superior stays up: (0, 0, 30) -> y = 0.3.
    let w = world_point(&doc, 0, [0.0, 0.0, 30.0]);
    assert!((w[1] - 0.3).abs() < 1e-7, "{w:?}");
}

#[test]
fn colours_round_trip_exactly_at_every_level() {
    let levels: Vec<[u8; 3]> = (0..=255u8).map(|c| [c, 255 - c, c / 2]).collect();
    let n = levels.len();
    let positions: Vec<[f64; 3]> = (0..n)
        .map(|i| [i as f64, (i * i % 7) as f64, 0.0])
        .collect();
    let faces: Vec<[u32; 3]> = (0..n as u32 - 2).map(|i| [i, i + 1, i + 2]).collect();
    let mut mesh = TriMesh::from_arrays(&positions, &faces).unwrap();
    mesh.set_colors(Some(levels.clone())).unwrap();
    for float_colors in [false, true] {
        let opts = WriteOptions {
            glb_float_colors: float_colors,
            ..WriteOptions::default()
        };
        for format in [MeshFormat::Glb, MeshFormat::Gltf] {
            let bytes = encode_mesh(&mesh, format, &opts).unwrap();
            keep(&format!("levels_{float_colors}.{format}"), &bytes);
            let back = read_mesh_bytes(&bytes, format, "levels".as_ref()).unwrap();
            assert_eq!(back.mesh.colors().unwrap(), levels.as_slice());
        }
    }
}

#[test]
fn open_meshes_are_double_sided_and_unlit_is_marked() {
    let mut tri = TriMesh::from_arrays(
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        &[[0, 1, 2]],
    )
    .unwrap();
    tri.set_colors(Some(vec![[10, 20, 30]; 3])).unwrap();
    let opts = WriteOptions {
        unlit: true,
        ..WriteOptions::default()
    };
    let bytes = encode_mesh(&tri, MeshFormat::Glb, &opts).unwrap();
    keep("open_unlit.glb", &bytes);
    let doc = gltf::Gltf::from_slice(&bytes).unwrap().document;
    let mat = doc.materials().next().unwrap();
    assert!(mat.double_sided());
    let js = json_of(&bytes);
    assert!(js["materials"][0]["extensions"]["KHR_materials_unlit"].is_object());
    assert_eq!(js["extensionsUsed"], json!(["KHR_materials_unlit"]));
    // Units unknown: taken as mm and said so.
    let extras = &js["nodes"][0]["extras"]["gnathos"];
    assert_eq!(extras["metres_per_unit"], json!(0.001));
    assert_eq!(extras["units_assumed"], json!("mm"));
    assert_eq!(extras["units"], Value::Null);
}

#[test]
fn scene_parts_landmarks_and_paths_as_named_nodes() {
    let a = tet(0.0, false);
    let b = tet(100.0, true);
    let mut set = LandmarkSet::new();
    set.push("pogonion", Some(Point3::new(1.0, 2.0, 3.0)));
    set.push("missing", None);
    set.units = Some(Units::Cm); // converted to the mesh's mm
    set.frame = Some(Frame::Lps); // converted to the mesh's RAS: (-x, -y, z)
    let path = ScenePath {
        name: "path 1-2".into(),
        points: vec![Point3::new(0.0, 0.0, 0.0), Point3::new(5.0, 0.0, 0.0)],
        color: [0, 0, 0],
    };
    let scene = GltfScene::new().with(ScenePart::new("target", &a)).with(
        ScenePart::new("source", &b)
            .unlit()
            .with_color([255, 255, 255, 128])
            .with_landmarks(&set)
            .with_path(path),
    );
    let bytes = scene.to_glb().unwrap();
    keep("scene_landmarks_paths.glb", &bytes);
    let (js, bin) = scene.to_gltf(Some("scene_landmarks_paths.bin")).unwrap();
    keep("scene_landmarks_paths.gltf", &js);
    keep("scene_landmarks_paths.bin", &bin.unwrap());
    check_container(&bytes);
    let gltf = gltf::Gltf::from_slice(&bytes).expect("valid scene");
    let doc = &gltf.document;
    let scene0 = doc.default_scene().unwrap();
    let roots: Vec<_> = scene0
        .nodes()
        .map(|n| n.name().unwrap().to_string())
        .collect();
    assert_eq!(roots, ["target", "source"]);
    let source = scene0.nodes().nth(1).unwrap();
    let children: Vec<_> = source.children().collect();
    assert_eq!(children.len(), 2);
    assert_eq!(children[0].name(), Some("pogonion"));
    let (t, _, _) = children[0].transform().decomposed();
    assert_eq!(t, [-10.0, -20.0, 30.0]);
    let sphere = children[0].mesh().unwrap();
    assert_eq!(
        sphere.primitives().next().unwrap().mode(),
        gltf::mesh::Mode::Triangles
    );
    assert_eq!(children[1].name(), Some("path 1-2"));
    let line = children[1].mesh().unwrap().primitives().next().unwrap();
    assert_eq!(line.mode(), gltf::mesh::Mode::LineStrip);
    let mat = source
        .mesh()
        .unwrap()
        .primitives()
        .next()
        .unwrap()
        .material();
    assert!(mat.unlit());
    assert_eq!(mat.alpha_mode(), gltf::material::AlphaMode::Blend);
    // Our reader gives back both parts' surfaces only, in mm (overlays skipped).
    let back = read_mesh_bytes(&bytes, MeshFormat::Glb, "s.glb".as_ref()).unwrap();
    assert_eq!(back.mesh.face_count(), 8);
    assert_eq!(back.mesh.position(4).x, 100.0);
    assert_eq!(back.mesh.units(), Some(Units::Mm));
    assert_eq!(back.mesh.frame(), Some(Frame::Ras));
    assert!(back.mesh.colors().is_none());
    // The former entry point still writes named nodes.
    let old = encode_glb_scene(&[("mandible", &a), ("guide", &b)]).unwrap();
    keep("scene_two_parts.glb", &old);
    let doc = gltf::Gltf::from_slice(&old).unwrap().document;
    let names: Vec<_> = doc.nodes().map(|n| n.name().unwrap().to_string()).collect();
    assert_eq!(names, ["mandible", "guide"]);
}

#[test]
fn landmark_ids_and_radius() {
    let a = tet(0.0, false);
    let mut part = ScenePart::new("m", &a);
    part.landmarks.push(SceneLandmark {
        id: "7L".into(),
        position: Point3::new(0.0, 0.0, 30.0),
    });
    part.landmark_radius = Some(0.5);
    let bytes = GltfScene::new().with(part).to_glb().unwrap();
    keep("landmark_radius.glb", &bytes);
    let gltf = gltf::Gltf::from_slice(&bytes).unwrap();
    let blob = gltf.blob.clone().unwrap();
    let node = gltf
        .document
        .nodes()
        .find(|n| n.name() == Some("7L"))
        .unwrap();
    let prim = node.mesh().unwrap().primitives().next().unwrap();
    let r = prim.reader(|_| Some(blob.as_slice()));
    for p in r.read_positions().unwrap() {
        let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        assert!((l - 0.5).abs() < 1e-6);
    }
}

#[test]
fn foreign_node_transforms_are_applied() {
    // Our file with the gnathos extras removed stands for another tool's export.
    let bytes = encode_mesh(&tet(0.0, false), MeshFormat::Glb, &WriteOptions::default()).unwrap();
    let mut doc = json_of(&bytes);
    let n = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let bin = bytes[28 + n..].to_vec();
    doc["nodes"][0] = json!({"mesh": 0, "translation": [1.0, 2.0, 3.0], "scale": [2.0, 2.0, 2.0]});
    doc["asset"] = json!({"version": "2.0"});
    let back = read_mesh_bytes(&glb(&doc, &bin), MeshFormat::Glb, "t.glb".as_ref()).unwrap();
    // (10, 0, 0) scaled by 2 then moved by (1, 2, 3).
    let p = back.mesh.position(1);
    assert!((p.x - 21.0).abs() < 1e-12 && (p.y - 2.0).abs() < 1e-12 && (p.z - 3.0).abs() < 1e-12);
    assert_eq!(back.mesh.units(), None);
    // A mirroring node keeps the surface outward: the winding is reversed.
    doc["nodes"][0] = json!({"mesh": 0, "scale": [-1.0, 1.0, 1.0]});
    let back = read_mesh_bytes(&glb(&doc, &bin), MeshFormat::Glb, "m.glb".as_ref()).unwrap();
    assert!(back.mesh.signed_volume() > 0.0);
    assert_eq!(back.mesh.faces()[0], [0, 1, 2]);
}

#[test]
fn gltf_with_bin_beside_it_and_with_data_uri() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = tet(3.0, true);
    let path = dir.path().join("jaw model.gltf");
    gnathos_io::write_mesh(&path, &mesh, &WriteOptions::default()).unwrap();
    let js: Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    assert_eq!(js["buffers"][0]["uri"], json!("jaw%20model.bin"));
    assert!(dir.path().join("jaw model.bin").exists());
    let back = read_mesh(&path).unwrap();
    assert_eq!(back.format, MeshFormat::Gltf);
    assert_eq!(back.mesh.faces(), mesh.faces());
    assert_eq!(back.mesh.positions()[1].x, 13.0);
    assert_eq!(back.mesh.colors(), mesh.colors());
    assert_eq!(back.mesh.units(), Some(Units::Mm));
    // The gltf crate imports it too.
    assert!(gltf::Gltf::from_slice(&std::fs::read(&path).unwrap()).is_ok());
    // Self-contained JSON: one data URI.
    keep("jaw model.gltf", &std::fs::read(&path).unwrap());
    keep(
        "jaw model.bin",
        &std::fs::read(dir.path().join("jaw model.bin")).unwrap(),
    );
    let bytes = encode_mesh(&mesh, MeshFormat::Gltf, &WriteOptions::default()).unwrap();
    keep("tet_data_uri.gltf", &bytes);
    let js: Value = serde_json::from_slice(&bytes).unwrap();
    assert!(js["buffers"][0]["uri"]
        .as_str()
        .unwrap()
        .starts_with("data:application/octet-stream;base64,"));
    let back = read_mesh_bytes(&bytes, MeshFormat::Gltf, "x.gltf".as_ref()).unwrap();
    assert_eq!(back.mesh.faces(), mesh.faces());
    // A missing .bin names it.
    std::fs::remove_file(dir.path().join("jaw model.bin")).unwrap();
    let err = read_mesh(&path).unwrap_err();
    assert!(err.to_string().contains("jaw model.bin"), "{err}");
}

/// A unit right triangle stored as u16 positions (KHR_mesh_quantization): 1000 steps = 1 m.
fn quantized_doc(normalized: bool) -> (Value, Vec<u8>) {
    let q: [[u16; 3]; 3] = [[0, 0, 0], [1000, 0, 0], [0, 2000, 0]];
    let mut bin = Vec::new();
    for p in q {
        for c in p {
            bin.extend_from_slice(&c.to_le_bytes());
        }
        bin.extend_from_slice(&[0, 0]); // 8-byte stride, as the extension requires
    }
    for i in [0u16, 1, 2] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    let scale = if normalized { 65.535 } else { 0.001 };
    let doc = json!({
        "asset": {"version": "2.0"},
        "extensionsUsed": ["KHR_mesh_quantization"],
        "extensionsRequired": ["KHR_mesh_quantization"],
        "buffers": [{"byteLength": 30}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 24, "byteStride": 8},
            {"buffer": 0, "byteOffset": 24, "byteLength": 6}
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5123, "normalized": normalized, "count": 3, "type": "VEC3",
             "min": [0, 0, 0], "max": [1000, 2000, 0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "nodes": [{"mesh": 0, "scale": [scale, scale, scale]}],
        "scenes": [{"nodes": [0]}],
        "scene": 0
    });
    (doc, bin)
}

#[test]
fn khr_mesh_quantization_is_dequantized() {
    for normalized in [false, true] {
        let (doc, bin) = quantized_doc(normalized);
        let back = read_mesh_bytes(&glb(&doc, &bin), MeshFormat::Glb, "q.glb".as_ref())
            .unwrap_or_else(|e| panic!("{e}"));
        // u16 1000 -> 1.0 m (×0.001), or normalized 1000/65535 × 65.535 = 1.0.
        let p = back.mesh.positions();
        assert!((p[1].x - 1.0).abs() < 1e-6, "{:?}", p[1]);
        assert!((p[2].y - 2.0).abs() < 1e-6, "{:?}", p[2]);
    }
}

#[test]
fn required_extensions_we_cannot_decode_are_named() {
    for ext in [
        "EXT_meshopt_compression",
        "KHR_draco_mesh_compression",
        "EXT_mesh_gpu_instancing",
    ] {
        let (mut doc, bin) = quantized_doc(false);
        doc["extensionsRequired"] = json!(["KHR_mesh_quantization", ext]);
        let err = read_mesh_bytes(&glb(&doc, &bin), MeshFormat::Glb, "c.glb".as_ref()).unwrap_err();
        match &err.kind {
            ReadErrorKind::UnsupportedExtension { name, .. } => assert_eq!(name, ext),
            other => panic!("{ext}: {other:?}"),
        }
        let shown = err.to_string();
        assert!(shown.starts_with("c.glb:byte 20: "), "{shown}");
        assert!(shown.contains(ext) && shown.contains("expected"), "{shown}");
    }
}

#[test]
fn sparse_accessors_substitute_values() {
    // Base positions all zero (no bufferView); sparse entries set vertices 1 and 2.
    let mut bin = Vec::new();
    for i in [1u8, 2] {
        bin.push(i);
    }
    bin.extend_from_slice(&[0, 0]);
    for v in [[4.0f32, 0.0, 0.0], [0.0, 5.0, 0.0]] {
        for c in v {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let doc = json!({
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": 28}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 2},
            {"buffer": 0, "byteOffset": 4, "byteLength": 24}
        ],
        "accessors": [{
            "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [4, 5, 0],
            "sparse": {"count": 2, "indices": {"bufferView": 0, "componentType": 5121},
                       "values": {"bufferView": 1}}
        }],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}]
    });
    let back = read_mesh_bytes(&glb(&doc, &bin), MeshFormat::Glb, "sp.glb".as_ref())
        .unwrap_or_else(|e| panic!("{e}"));
    let p = back.mesh.positions();
    assert_eq!(p[0], Point3::new(0.0, 0.0, 0.0));
    assert_eq!(p[1], Point3::new(4.0, 0.0, 0.0));
    assert_eq!(p[2], Point3::new(0.0, 5.0, 0.0));
}

#[test]
fn invalid_documents_name_the_json_path() {
    let (mut doc, bin) = quantized_doc(false);
    doc["meshes"][0]["primitives"][0]["indices"] = json!(9);
    let err = read_mesh_bytes(&glb(&doc, &bin), MeshFormat::Glb, "i.glb".as_ref()).unwrap_err();
    match &err.kind {
        ReadErrorKind::InvalidGltf { problem } => {
            assert!(
                problem.contains("meshes[0].primitives[0].indices"),
                "{problem}"
            )
        }
        other => panic!("{other:?}"),
    }
    // A syntax error in .gltf text names its line.
    let text = b"{\n \"asset\": {\"version\": \"2.0\"},\n \"nodes\": [,]\n}";
    let err = read_mesh_bytes(text, MeshFormat::Gltf, "bad.gltf".as_ref()).unwrap_err();
    assert_eq!(err.location, gnathos_io::Location::Line(3), "{err}");
}
