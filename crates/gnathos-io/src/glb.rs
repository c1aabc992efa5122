//! glTF 2.0 binary (`.glb`).
//!
//! Layout: a 12-byte header (`glTF`, version 2, total length), a JSON chunk padded with
//! spaces and a BIN chunk padded with zeros, both 4-byte aligned.
//!
//! Read: every triangle primitive (mode 4, also strips 5 and fans 6) of every mesh reached
//! from the default scene, with node transforms (matrix or TRS) applied; when the file has
//! no scene, every mesh once, untransformed. `POSITION` must be float VEC3; indices u8,
//! u16 or u32 (or none); `COLOR_0` float or normalized u8/u16, VEC3 or VEC4 (kept when
//! every primitive has it). Only the embedded BIN buffer is supported (no external or
//! `data:` URIs, no sparse accessors). `asset.extras.gnathos` (`space`, `units`,
//! `comments`), as our writer stores it, is read back.
//!
//! Write: one node/mesh/material per part; `POSITION` f32 with the `min`/`max` bounds the
//! spec requires, u32 indices, optional `COLOR_0` (normalized u8 VEC4 or f32 VEC3),
//! `asset.generator = "gnathos"`. Positions are written in the mesh's own units (glTF
//! viewers assume metres: scale millimetre meshes by 0.001 before writing for AR).

use std::collections::HashMap;
use std::path::Path;

use gnathos_mesh::nalgebra::{Matrix4, Point3, Quaternion, UnitQuaternion, Vector3};
use gnathos_mesh::TriMesh;
use serde::Deserialize;
use serde_json::{json, Value};

use crate::error::{Location, ReadError, ReadErrorKind, WriteError};
use crate::{finish, Encoding, MeshFile, MeshFormat, ReadInfo, WriteOptions};

const MAGIC: u32 = 0x4654_6C67;
const CHUNK_JSON: u32 = 0x4E4F_534A;
const CHUNK_BIN: u32 = 0x004E_4942;

#[derive(Deserialize)]
struct Gltf {
    #[serde(default)]
    accessors: Vec<Accessor>,
    #[serde(default, rename = "bufferViews")]
    buffer_views: Vec<BufferView>,
    #[serde(default)]
    buffers: Vec<Buffer>,
    #[serde(default)]
    meshes: Vec<Mesh>,
    #[serde(default)]
    nodes: Vec<Node>,
    #[serde(default)]
    scenes: Vec<Scene>,
    scene: Option<usize>,
    asset: Option<Asset>,
}

#[derive(Deserialize)]
struct Accessor {
    #[serde(rename = "bufferView")]
    buffer_view: Option<usize>,
    #[serde(rename = "byteOffset", default)]
    byte_offset: u64,
    #[serde(rename = "componentType")]
    component_type: u32,
    #[serde(default)]
    normalized: bool,
    count: u64,
    #[serde(rename = "type")]
    ty: String,
    sparse: Option<Value>,
}

#[derive(Deserialize)]
struct BufferView {
    buffer: usize,
    #[serde(rename = "byteOffset", default)]
    byte_offset: u64,
    #[serde(rename = "byteLength")]
    byte_length: u64,
    #[serde(rename = "byteStride")]
    byte_stride: Option<u64>,
}

#[derive(Deserialize)]
struct Buffer {
    uri: Option<String>,
}

#[derive(Deserialize)]
struct Mesh {
    #[serde(default)]
    primitives: Vec<Primitive>,
}

#[derive(Deserialize)]
struct Primitive {
    #[serde(default)]
    attributes: HashMap<String, usize>,
    indices: Option<usize>,
    mode: Option<u32>,
}

#[derive(Deserialize)]
struct Node {
    mesh: Option<usize>,
    #[serde(default)]
    children: Vec<usize>,
    matrix: Option<[f64; 16]>,
    translation: Option<[f64; 3]>,
    rotation: Option<[f64; 4]>,
    scale: Option<[f64; 3]>,
}

#[derive(Deserialize)]
struct Scene {
    #[serde(default)]
    nodes: Vec<usize>,
}

#[derive(Deserialize)]
struct Asset {
    extras: Option<Value>,
}

struct Ctx<'a> {
    gltf: Gltf,
    /// Accessor components still allowed (caps node-instancing amplification).
    budget: std::cell::Cell<u64>,
    bin: &'a [u8],
    bin_offset: usize,
    source: &'a Path,
}

fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    b.get(at..at + 4)
        .map(|s| u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
}

fn bad(source: &Path, at: usize, what: &str, expected: &str) -> ReadError {
    ReadError::new(
        source,
        Location::Byte(at as u64),
        ReadErrorKind::Unsupported {
            what: what.to_string(),
            expected: expected.to_string(),
        },
    )
}

/// Reads a GLB file.
pub fn read(bytes: &[u8], source: &Path) -> Result<MeshFile, ReadError> {
    let at = |n: usize, kind| ReadError::new(source, Location::Byte(n as u64), kind);
    if bytes.len() < 12 {
        return Err(at(
            bytes.len(),
            ReadErrorKind::UnexpectedEof {
                expected: "the 12-byte GLB header".into(),
            },
        ));
    }
    if u32_at(bytes, 0) != Some(MAGIC) {
        return Err(at(
            0,
            ReadErrorKind::BadHeader {
                found: String::from_utf8_lossy(&bytes[..4]).into_owned(),
                expected: "the magic 'glTF'".into(),
            },
        ));
    }
    let version = u32_at(bytes, 4).unwrap_or(0);
    if version != 2 {
        return Err(at(
            4,
            ReadErrorKind::BadHeader {
                found: format!("version {version}"),
                expected: "glTF version 2".into(),
            },
        ));
    }
    let total = u32_at(bytes, 8).unwrap_or(0) as usize;
    if total > bytes.len() {
        return Err(at(
            8,
            ReadErrorKind::CountExceedsFile {
                what: "bytes of GLB".into(),
                claimed: total as u64,
                max_possible: bytes.len() as u64,
            },
        ));
    }
    let data = &bytes[..total.max(12)];
    let mut pos = 12;
    let mut json: Option<&[u8]> = None;
    let mut bin: Option<(&[u8], usize)> = None;
    while pos + 8 <= data.len() {
        let len = u32_at(data, pos).unwrap_or(0) as usize;
        let ty = u32_at(data, pos + 4).unwrap_or(0);
        let start = pos + 8;
        if len > data.len() - start {
            return Err(at(
                pos,
                ReadErrorKind::CountExceedsFile {
                    what: "bytes in a GLB chunk".into(),
                    claimed: len as u64,
                    max_possible: (data.len() - start) as u64,
                },
            ));
        }
        let chunk = &data[start..start + len];
        match ty {
            CHUNK_JSON if json.is_none() => json = Some(chunk),
            CHUNK_BIN if bin.is_none() => bin = Some((chunk, start)),
            _ => {}
        }
        pos = start + len;
        pos = pos.saturating_add(3) & !3;
    }
    let Some(json) = json else {
        return Err(at(
            12,
            ReadErrorKind::BadHeader {
                found: "no JSON chunk".into(),
                expected: "a JSON chunk right after the GLB header".into(),
            },
        ));
    };
    let gltf: Gltf = serde_json::from_slice(json).map_err(|e| {
        at(
            20,
            ReadErrorKind::BadJson {
                message: e.to_string(),
            },
        )
    })?;
    let (bin, bin_offset) = bin.unwrap_or((&[], data.len()));
    let ctx = Ctx {
        gltf,
        budget: std::cell::Cell::new(64 * bytes.len() as u64 + 4096),
        bin,
        bin_offset,
        source,
    };
    ctx.build()
}

/// Reads accessor components as f64 (normalized integers scaled to 0..1 when `normalize`).
impl Ctx<'_> {
    fn accessor(
        &self,
        index: usize,
        types: &[&str],
        components: &[u32],
        what: &str,
    ) -> Result<(Vec<f64>, usize), ReadError> {
        let src = self.source;
        let a = self.gltf.accessors.get(index).ok_or_else(|| {
            bad(
                src,
                20,
                &format!("{what} accessor {index} (not defined)"),
                "an existing accessor index",
            )
        })?;
        if a.sparse.is_some() {
            return Err(bad(
                src,
                20,
                &format!("sparse {what} accessor"),
                "dense accessors",
            ));
        }
        let ncomp = match a.ty.as_str() {
            "SCALAR" => 1,
            "VEC2" => 2,
            "VEC3" => 3,
            "VEC4" => 4,
            _ => 0,
        };
        if !types.contains(&a.ty.as_str()) || ncomp == 0 {
            return Err(bad(
                src,
                20,
                &format!("{what} accessor type {}", a.ty),
                &types.join(" or "),
            ));
        }
        if !components.contains(&a.component_type) {
            return Err(bad(
                src,
                20,
                &format!("{what} component type {}", a.component_type),
                "5126 (float) for positions, 5121/5123/5125 for indices, float or normalized u8/u16 for colours",
            ));
        }
        let size = match a.component_type {
            5120 | 5121 => 1,
            5122 | 5123 => 2,
            _ => 4,
        };
        let Some(vi) = a.buffer_view else {
            return Err(bad(
                src,
                20,
                &format!("{what} accessor without bufferView"),
                "a bufferView",
            ));
        };
        let v = self.gltf.buffer_views.get(vi).ok_or_else(|| {
            bad(
                src,
                20,
                &format!("bufferView {vi} (not defined)"),
                "an existing bufferView",
            )
        })?;
        match self.gltf.buffers.get(v.buffer) {
            Some(b) if v.buffer == 0 && b.uri.is_none() => {}
            _ => {
                return Err(bad(
                    src,
                    20,
                    &format!("buffer {} (external or missing)", v.buffer),
                    "buffer 0, the GLB BIN chunk",
                ))
            }
        }
        let elem = (ncomp * size) as u64;
        let stride = v.byte_stride.unwrap_or(elem).max(elem);
        let view_end = v.byte_offset.saturating_add(v.byte_length);
        let start = v.byte_offset.saturating_add(a.byte_offset);
        let need = if a.count == 0 {
            0
        } else {
            (a.count - 1).saturating_mul(stride).saturating_add(elem)
        };
        let file_at = self.bin_offset as u64 + start;
        if view_end > self.bin.len() as u64 || start.saturating_add(need) > view_end {
            return Err(ReadError::new(
                src,
                Location::Byte(file_at),
                ReadErrorKind::CountExceedsFile {
                    what: format!("{what} elements"),
                    claimed: a.count,
                    max_possible: view_end.min(self.bin.len() as u64).saturating_sub(start)
                        / stride.max(1),
                },
            ));
        }
        let cost = a.count.saturating_mul(ncomp as u64);
        if cost > self.budget.get() {
            return Err(bad(
                src,
                file_at as usize,
                "node instancing that expands the file more than 64-fold",
                "a scene that instances each mesh a reasonable number of times",
            ));
        }
        self.budget.set(self.budget.get() - cost);
        let mut out = Vec::with_capacity(a.count as usize * ncomp);
        let b = self.bin;
        for i in 0..a.count as usize {
            let base = start as usize + i * stride as usize;
            for c in 0..ncomp {
                let o = base + c * size;
                let x = match a.component_type {
                    5120 => b[o] as i8 as f64,
                    5121 => b[o] as f64,
                    5122 => i16::from_le_bytes([b[o], b[o + 1]]) as f64,
                    5123 => u16::from_le_bytes([b[o], b[o + 1]]) as f64,
                    5125 => u32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]) as f64,
                    _ => f32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]) as f64,
                };
                let x = if a.normalized {
                    match a.component_type {
                        5121 => x / 255.0,
                        5123 => x / 65535.0,
                        _ => x,
                    }
                } else {
                    x
                };
                out.push(x);
            }
        }
        Ok((out, ncomp))
    }

    fn node_matrix(n: &Node) -> Matrix4<f64> {
        if let Some(m) = n.matrix {
            return Matrix4::from_column_slice(&m);
        }
        let t = n.translation.unwrap_or([0.0; 3]);
        let r = n.rotation.unwrap_or([0.0, 0.0, 0.0, 1.0]);
        let s = n.scale.unwrap_or([1.0; 3]);
        let q = UnitQuaternion::from_quaternion(Quaternion::new(r[3], r[0], r[1], r[2]));
        Matrix4::new_translation(&Vector3::new(t[0], t[1], t[2]))
            * q.to_homogeneous()
            * Matrix4::new_nonuniform_scaling(&Vector3::new(s[0], s[1], s[2]))
    }

    /// (mesh index, transform) instances in scene order.
    fn instances(&self) -> Vec<(usize, Option<Matrix4<f64>>)> {
        let g = &self.gltf;
        let roots: Option<&Vec<usize>> = match g.scene {
            Some(s) => g.scenes.get(s).map(|s| &s.nodes),
            None => g.scenes.first().map(|s| &s.nodes),
        };
        let Some(roots) = roots else {
            return (0..g.meshes.len()).map(|m| (m, None)).collect();
        };
        let mut out = Vec::new();
        let mut stack: Vec<(usize, Matrix4<f64>, usize)> = roots
            .iter()
            .rev()
            .map(|&n| (n, Matrix4::identity(), 0))
            .collect();
        let mut visits = 0usize;
        while let Some((ni, parent, depth)) = stack.pop() {
            visits += 1;
            // Guards against cycles and absurd node graphs in untrusted files.
            if depth > 64 || visits > 1 << 16 {
                break;
            }
            let Some(n) = g.nodes.get(ni) else { continue };
            let m = parent * Self::node_matrix(n);
            if let Some(mi) = n.mesh {
                let identity = m == Matrix4::identity();
                out.push((mi, (!identity).then_some(m)));
            }
            for &c in n.children.iter().rev() {
                stack.push((c, m, depth + 1));
            }
        }
        out
    }

    fn build(self) -> Result<MeshFile, ReadError> {
        let src = self.source;
        let mut info = ReadInfo::new(Encoding::BinaryLittleEndian);
        if let Some(extras) = self.gltf.asset.as_ref().and_then(|a| a.extras.as_ref()) {
            if let Some(g) = extras.get("gnathos") {
                if let Some(s) = g.get("space").and_then(Value::as_str) {
                    info.space = s.parse().ok();
                }
                if let Some(u) = g.get("units").and_then(Value::as_str) {
                    info.units = u.parse().ok();
                }
                if let Some(c) = g.get("comments").and_then(Value::as_array) {
                    info.comments = c
                        .iter()
                        .filter_map(Value::as_str)
                        .map(String::from)
                        .collect();
                }
            }
        }
        let mut positions: Vec<Point3<f64>> = Vec::new();
        let mut faces: Vec<[u32; 3]> = Vec::new();
        let mut colors: Vec<[u8; 3]> = Vec::new();
        let mut all_colored = true;
        for (mi, transform) in self.instances() {
            let Some(mesh) = self.gltf.meshes.get(mi) else {
                return Err(bad(
                    src,
                    20,
                    &format!("mesh {mi} (not defined)"),
                    "an existing mesh index",
                ));
            };
            for prim in &mesh.primitives {
                let mode = prim.mode.unwrap_or(4);
                if !matches!(mode, 4..=6) {
                    info.skipped.push(format!("primitive mode {mode}"));
                    continue;
                }
                let Some(&pa) = prim.attributes.get("POSITION") else {
                    info.skipped.push("primitive without POSITION".into());
                    continue;
                };
                let (p, _) = self.accessor(pa, &["VEC3"], &[5126], "POSITION")?;
                let base = positions.len();
                let nv = p.len() / 3;
                if base + nv > u32::MAX as usize {
                    return Err(ReadError::new(
                        src,
                        Location::Byte(20),
                        ReadErrorKind::TooManyVertices {
                            count: (base + nv) as u64,
                        },
                    ));
                }
                for (k, c) in p.chunks_exact(3).enumerate() {
                    let mut q = Point3::new(c[0], c[1], c[2]);
                    if let Some(m) = transform {
                        q = m.transform_point(&q);
                    }
                    if !(q.x.is_finite() && q.y.is_finite() && q.z.is_finite()) {
                        return Err(ReadError::new(
                            src,
                            Location::Byte(self.bin_offset as u64),
                            ReadErrorKind::NonFiniteCoordinate { vertex: base + k },
                        ));
                    }
                    positions.push(q);
                }
                let idx: Vec<u32> = match prim.indices {
                    Some(ia) => {
                        let (v, _) =
                            self.accessor(ia, &["SCALAR"], &[5121, 5123, 5125], "indices")?;
                        let mut out = Vec::with_capacity(v.len());
                        for x in v {
                            if x as usize >= nv {
                                return Err(ReadError::new(
                                    src,
                                    Location::Byte(self.bin_offset as u64),
                                    ReadErrorKind::IndexOutOfRange {
                                        index: x as i64,
                                        count: nv,
                                        valid: format!("0..{nv}"),
                                    },
                                ));
                            }
                            out.push(x as u32);
                        }
                        out
                    }
                    None => (0..nv as u32).collect(),
                };
                info.raw_vertex_count += nv;
                let b = base as u32;
                let before = faces.len();
                match mode {
                    4 => faces.extend(idx.chunks_exact(3).map(|t| [t[0] + b, t[1] + b, t[2] + b])),
                    5 => faces.extend(idx.windows(3).enumerate().map(|(i, t)| {
                        if i % 2 == 0 {
                            [t[0] + b, t[1] + b, t[2] + b]
                        } else {
                            [t[1] + b, t[0] + b, t[2] + b]
                        }
                    })),
                    _ => {
                        if let Some((&first, rest)) = idx.split_first() {
                            faces.extend(rest.windows(2).map(|t| [first + b, t[0] + b, t[1] + b]));
                        }
                    }
                }
                info.raw_face_count += faces.len() - before;
                match prim.attributes.get("COLOR_0") {
                    Some(&ca) if all_colored => {
                        let (c, n) =
                            self.accessor(ca, &["VEC3", "VEC4"], &[5126, 5121, 5123], "COLOR_0")?;
                        if c.len() / n != nv {
                            all_colored = false;
                        } else {
                            let q = |v: f64| (v * 255.0).round().clamp(0.0, 255.0) as u8;
                            colors.extend(c.chunks_exact(n).map(|x| [q(x[0]), q(x[1]), q(x[2])]));
                        }
                    }
                    _ => all_colored = false,
                }
            }
        }
        let colors = (all_colored && !positions.is_empty()).then_some(colors);
        let end = Location::Byte(self.bin_offset as u64);
        finish(
            positions,
            faces,
            colors,
            Vec::new(),
            MeshFormat::Glb,
            info,
            src,
            end,
        )
    }
}

fn pad4(v: &mut Vec<u8>, byte: u8) {
    while v.len() % 4 != 0 {
        v.push(byte);
    }
}

/// Encodes one mesh as GLB (`COLOR_0` unless `opts.omit_colors`).
pub fn encode(mesh: &TriMesh, opts: &WriteOptions) -> Result<Vec<u8>, WriteError> {
    build(&[("mesh", mesh)], opts)
}

/// Encodes several named meshes as one GLB scene: a node, a mesh and a material per part,
/// in order (for AR export).
pub fn encode_glb_scene(parts: &[(&str, &TriMesh)]) -> Result<Vec<u8>, WriteError> {
    build(parts, &WriteOptions::default())
}

fn build(parts: &[(&str, &TriMesh)], opts: &WriteOptions) -> Result<Vec<u8>, WriteError> {
    if parts.is_empty() {
        return Err(WriteError::EmptyMesh {
            name: "(no parts)".into(),
        });
    }
    let mut bin: Vec<u8> = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut meshes = Vec::new();
    let mut materials = Vec::new();
    let mut nodes = Vec::new();
    let mut view = |bin: &mut Vec<u8>, data: &[u8], target: u32| -> usize {
        pad4(bin, 0);
        let off = bin.len();
        bin.extend_from_slice(data);
        views.push(
            json!({"buffer": 0, "byteOffset": off, "byteLength": data.len(), "target": target}),
        );
        views.len() - 1
    };
    for (pi, (name, mesh)) in parts.iter().enumerate() {
        if mesh.face_count() == 0 {
            return Err(WriteError::EmptyMesh {
                name: (*name).to_string(),
            });
        }
        let mut pos = Vec::with_capacity(12 * mesh.vertex_count());
        let mut min = [f32::INFINITY; 3];
        let mut max = [f32::NEG_INFINITY; 3];
        for (vi, p) in mesh.positions().iter().enumerate() {
            let q = [p.x as f32, p.y as f32, p.z as f32];
            if !q.iter().all(|v| v.is_finite()) {
                return Err(WriteError::NotRepresentable {
                    vertex: vi,
                    format: "GLB",
                });
            }
            for k in 0..3 {
                min[k] = min[k].min(q[k]);
                max[k] = max[k].max(q[k]);
                pos.extend_from_slice(&q[k].to_le_bytes());
            }
        }
        let mut idx = Vec::with_capacity(12 * mesh.face_count());
        for f in mesh.faces() {
            for v in f {
                idx.extend_from_slice(&v.to_le_bytes());
            }
        }
        let pv = view(&mut bin, &pos, 34962);
        let pa = accessors.len();
        accessors.push(json!({
            "bufferView": pv, "componentType": 5126, "count": mesh.vertex_count(), "type": "VEC3",
            "min": min.map(f64::from), "max": max.map(f64::from),
        }));
        let iv = view(&mut bin, &idx, 34963);
        let ia = accessors.len();
        accessors.push(json!({
            "bufferView": iv, "componentType": 5125, "count": 3 * mesh.face_count(), "type": "SCALAR",
        }));
        let mut attributes = json!({"POSITION": pa});
        if let (Some(colors), false) = (mesh.colors(), opts.omit_colors) {
            let ca = accessors.len();
            if opts.glb_float_colors {
                let mut c = Vec::with_capacity(12 * colors.len());
                for rgb in colors {
                    for &x in rgb {
                        c.extend_from_slice(&(x as f32 / 255.0).to_le_bytes());
                    }
                }
                let cv = view(&mut bin, &c, 34962);
                accessors.push(json!({"bufferView": cv, "componentType": 5126, "count": colors.len(), "type": "VEC3"}));
            } else {
                let c: Vec<u8> = colors
                    .iter()
                    .flat_map(|rgb| [rgb[0], rgb[1], rgb[2], 255])
                    .collect();
                let cv = view(&mut bin, &c, 34962);
                accessors.push(json!({"bufferView": cv, "componentType": 5121, "normalized": true, "count": colors.len(), "type": "VEC4"}));
            }
            attributes["COLOR_0"] = json!(ca);
        }
        meshes.push(json!({
            "name": name,
            "primitives": [{"attributes": attributes, "indices": ia, "mode": 4, "material": pi}],
        }));
        materials.push(json!({
            "name": name,
            "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.8},
        }));
        nodes.push(json!({"name": name, "mesh": pi}));
    }
    pad4(&mut bin, 0);
    let first = parts[0].1;
    let mut gnathos = serde_json::Map::new();
    if parts.iter().all(|(_, m)| m.frame() == first.frame()) {
        if let Some(f) = first.frame() {
            gnathos.insert("space".into(), json!(f.as_str()));
        }
    }
    if parts.iter().all(|(_, m)| m.units() == first.units()) {
        if let Some(u) = first.units() {
            gnathos.insert("units".into(), json!(u.as_str()));
        }
    }
    if !opts.comments.is_empty() {
        gnathos.insert("comments".into(), json!(opts.comments));
    }
    let mut asset = json!({"version": "2.0", "generator": "gnathos"});
    if !gnathos.is_empty() {
        asset["extras"] = json!({"gnathos": gnathos});
    }
    let mut doc = json!({
        "asset": asset,
        "scene": 0,
        "scenes": [{"nodes": (0..parts.len()).collect::<Vec<_>>()}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "accessors": accessors,
        "bufferViews": views,
    });
    doc["buffers"] = json!([{"byteLength": bin.len()}]);
    let mut js = serde_json::to_vec(&doc).map_err(|e| WriteError::TooLarge {
        format: "GLB",
        what: e.to_string(),
    })?;
    pad4(&mut js, b' ');
    let total = 12 + 8 + js.len() + 8 + bin.len();
    let total32 = u32::try_from(total).map_err(|_| WriteError::TooLarge {
        format: "GLB",
        what: format!("{total} bytes exceed the 4 GiB GLB limit"),
    })?;
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(&MAGIC.to_le_bytes());
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&total32.to_le_bytes());
    out.extend_from_slice(&(js.len() as u32).to_le_bytes());
    out.extend_from_slice(&CHUNK_JSON.to_le_bytes());
    out.extend_from_slice(&js);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(&CHUNK_BIN.to_le_bytes());
    out.extend_from_slice(&bin);
    Ok(out)
}
