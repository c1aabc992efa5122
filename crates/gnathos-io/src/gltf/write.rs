//! The one glTF writer: [`GltfScene`] → GLB, or `.gltf` JSON with a `.bin` or a `data:` URI.

use std::path::Path;

use base64::Engine as _;
use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_mesh::{LandmarkSet, TriMesh};
use serde_json::{json, Map, Value};

use super::{gltf_rotation, metres_per_unit, srgb_to_linear};
use crate::error::WriteError;
use crate::WriteOptions;

pub(crate) const MAGIC: u32 = 0x4654_6C67;
pub(crate) const CHUNK_JSON: u32 = 0x4E4F_534A;
pub(crate) const CHUNK_BIN: u32 = 0x004E_4942;

const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// How viewers shade a part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Shading {
    /// Physically based (metallic 0, roughness 0.8): shape reads from the shading.
    #[default]
    Lit,
    /// `KHR_materials_unlit`: every pixel shows the vertex colour as stored, so a distance
    /// map matches its colour bar exactly (viewers without the extension fall back to lit).
    Unlit,
}

/// A landmark drawn as a small sphere in a child node named by its id.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneLandmark {
    /// Landmark id (the node name).
    pub id: String,
    /// Position in the part's mesh coordinates.
    pub position: Point3<f64>,
}

/// A polyline (e.g. a geodesic path) drawn as a `LINE_STRIP` in a child node.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenePath {
    /// Node name, e.g. `path 2-7L`.
    pub name: String,
    /// At least two points, in the part's mesh coordinates.
    pub points: Vec<Point3<f64>>,
    /// Line colour (sRGB), drawn unlit.
    pub color: [u8; 3],
}

/// One mesh of a scene with what rides on it.
#[derive(Debug, Clone)]
pub struct ScenePart<'a> {
    /// Node, mesh and material name.
    pub name: String,
    /// The mesh, in its own frame and units (the node transform carries them to glTF's).
    pub mesh: &'a TriMesh,
    /// Lit or unlit.
    pub shading: Shading,
    /// Base colour (sRGB) and opacity (255 = opaque; below, the material blends).
    /// Multiplies the vertex colours when there are any.
    pub color: [u8; 4],
    /// Write the mesh's vertex colours (`COLOR_0`) when it has them.
    pub vertex_colors: bool,
    /// Write the mesh's scalar fields as `_<name>` attributes (f32), e.g. `_distance`.
    pub scalars: bool,
    /// Landmarks (child nodes with spheres).
    pub landmarks: Vec<SceneLandmark>,
    /// Sphere radius in mesh units; `None`: 0.8 % of the bounding-box diagonal.
    pub landmark_radius: Option<f64>,
    /// Sphere colour (sRGB).
    pub landmark_color: [u8; 3],
    /// Polylines (child nodes).
    pub paths: Vec<ScenePath>,
    /// More keys for the part node's `extras.gnathos` (e.g. the colour map's range).
    pub extras: Map<String, Value>,
}

impl<'a> ScenePart<'a> {
    /// A lit, white part showing the mesh's vertex colours.
    pub fn new(name: impl Into<String>, mesh: &'a TriMesh) -> Self {
        ScenePart {
            name: name.into(),
            mesh,
            shading: Shading::Lit,
            color: [255, 255, 255, 255],
            vertex_colors: true,
            scalars: true,
            landmarks: Vec::new(),
            landmark_radius: None,
            landmark_color: [255, 170, 0],
            paths: Vec::new(),
            extras: Map::new(),
        }
    }

    /// The same part drawn unlit (distance maps).
    pub fn unlit(mut self) -> Self {
        self.shading = Shading::Unlit;
        self
    }

    /// The same part with a base colour and opacity (sRGB, alpha 255 = opaque).
    pub fn with_color(mut self, rgba: [u8; 4]) -> Self {
        self.color = rgba;
        self
    }

    /// Adds the placed landmarks of `set` (missing ones skipped), converted to the mesh's
    /// frame and units when both sides declare them.
    pub fn with_landmarks(mut self, set: &LandmarkSet) -> Self {
        let scale = match (set.units, self.mesh.units()) {
            (Some(from), Some(to)) => from.to_mm() / to.to_mm(),
            _ => 1.0,
        };
        for l in &set.landmarks {
            let Some(p) = l.position else { continue };
            let p = match (set.frame, self.mesh.frame()) {
                (Some(from), Some(to)) => from.convert(to, p),
                _ => p,
            };
            self.landmarks.push(SceneLandmark {
                id: l.id.clone(),
                position: Point3::from(p.coords * scale),
            });
        }
        self
    }

    /// Adds a polyline.
    pub fn with_path(mut self, path: ScenePath) -> Self {
        self.paths.push(path);
        self
    }

    /// Adds a key to the part node's `extras.gnathos`.
    pub fn with_extra(mut self, key: impl Into<String>, value: Value) -> Self {
        self.extras.insert(key.into(), value);
        self
    }
}

/// A glTF scene: parts with landmarks and paths, written as GLB or `.gltf`.
///
/// ```
/// use gnathos_io::gltf::{GltfScene, ScenePart};
/// use gnathos_mesh::{shapes::icosphere, nalgebra::Point3, Units};
/// let mut ball = icosphere(50.0, Point3::origin(), 1).unwrap();
/// ball.set_units(Some(Units::Mm));
/// let glb = GltfScene::new().with(ScenePart::new("ball", &ball)).to_glb().unwrap();
/// let back = gnathos_io::gltf::read(&glb, "ball.glb".as_ref()).unwrap();
/// assert_eq!(back.mesh.positions()[0].x, ball.positions()[0].x as f32 as f64); // mm kept
/// ```
#[derive(Debug, Clone, Default)]
pub struct GltfScene<'a> {
    /// The parts, one root node each, in order.
    pub parts: Vec<ScenePart<'a>>,
    /// Comments for `asset.extras.gnathos.comments`.
    pub comments: Vec<String>,
    /// `COLOR_0` as float VEC3 instead of normalized u16 VEC4 (both linear).
    pub float_colors: bool,
}

impl<'a> GltfScene<'a> {
    /// An empty scene.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a part.
    pub fn push(&mut self, part: ScenePart<'a>) -> &mut Self {
        self.parts.push(part);
        self
    }

    /// The scene with one more part.
    pub fn with(mut self, part: ScenePart<'a>) -> Self {
        self.parts.push(part);
        self
    }

    /// Encodes the scene as one GLB file.
    pub fn to_glb(&self) -> Result<Vec<u8>, WriteError> {
        let (doc, bin) = self.build()?;
        glb_container(doc, bin)
    }

    /// Encodes the scene as `.gltf` JSON. With `bin_uri`, the buffer is returned separately
    /// to be written under that (relative) name; without, it is embedded as a `data:` URI.
    pub fn to_gltf(&self, bin_uri: Option<&str>) -> Result<(Vec<u8>, Option<Vec<u8>>), WriteError> {
        let (mut doc, bin) = self.build()?;
        let buffer = &mut doc["buffers"][0];
        let sidecar = match bin_uri {
            Some(uri) => {
                buffer["uri"] = json!(percent_encode_uri(uri));
                Some(bin)
            }
            None => {
                buffer["uri"] = json!(format!(
                    "data:application/octet-stream;base64,{}",
                    base64::engine::general_purpose::STANDARD.encode(&bin)
                ));
                None
            }
        };
        let js = serde_json::to_vec(&doc).map_err(|e| WriteError::TooLarge {
            format: "glTF",
            what: e.to_string(),
        })?;
        Ok((js, sidecar))
    }

    /// Writes the scene atomically: `.glb` as one file, `.gltf` as JSON plus `<stem>.bin`
    /// beside it (the `.bin` first, so the JSON never names a missing file).
    pub fn write(&self, path: &Path) -> Result<(), WriteError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "glb" => crate::write_atomic(path, &self.to_glb()?),
            "gltf" => {
                let bin_name = bin_name_for(path)?;
                let (js, bin) = self.to_gltf(Some(&bin_name))?;
                if let Some(bin) = bin {
                    crate::write_atomic(&path.with_file_name(&bin_name), &bin)?;
                }
                crate::write_atomic(path, &js)
            }
            _ => Err(WriteError::UnknownFormat {
                path: path.to_path_buf(),
            }),
        }
    }

    fn build(&self) -> Result<(Value, Vec<u8>), WriteError> {
        if self.parts.is_empty() {
            return Err(WriteError::EmptyMesh {
                name: "(no parts)".into(),
            });
        }
        let mut d = Doc::default();
        let mut roots = Vec::new();
        let mut any_unlit = false;
        for part in &self.parts {
            any_unlit |= part.shading == Shading::Unlit || !part.paths.is_empty();
            roots.push(d.part(part, self.float_colors)?);
        }
        d.bin_pad();
        let first = self.parts[0].mesh;
        let mut gnathos = Map::new();
        if self.parts.iter().all(|p| p.mesh.frame() == first.frame()) {
            if let Some(f) = first.frame() {
                gnathos.insert("space".into(), json!(f.as_str()));
            }
        }
        if self.parts.iter().all(|p| p.mesh.units() == first.units()) {
            if let Some(u) = first.units() {
                gnathos.insert("units".into(), json!(u.as_str()));
            }
        }
        if !self.comments.is_empty() {
            gnathos.insert("comments".into(), json!(self.comments));
        }
        let mut asset = json!({"version": "2.0", "generator": "gnathos"});
        if !gnathos.is_empty() {
            asset["extras"] = json!({ "gnathos": gnathos });
        }
        let mut doc = json!({
            "asset": asset,
            "scene": 0,
            "scenes": [{"nodes": roots}],
            "nodes": d.nodes,
            "meshes": d.meshes,
            "materials": d.materials,
            "accessors": d.accessors,
            "bufferViews": d.views,
            "buffers": [{"byteLength": d.bin.len()}],
        });
        if any_unlit {
            doc["extensionsUsed"] = json!(["KHR_materials_unlit"]);
        }
        Ok((doc, d.bin))
    }
}

/// The JSON arrays and the binary buffer being built.
#[derive(Default)]
struct Doc {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
    meshes: Vec<Value>,
    materials: Vec<Value>,
    nodes: Vec<Value>,
}

fn linear_rgba(c: [u8; 4]) -> [f64; 4] {
    [
        srgb_to_linear(c[0]),
        srgb_to_linear(c[1]),
        srgb_to_linear(c[2]),
        c[3] as f64 / 255.0,
    ]
}

impl Doc {
    fn bin_pad(&mut self) {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
    }

    fn view(&mut self, data: &[u8], target: u32) -> usize {
        self.bin_pad();
        let off = self.bin.len();
        self.bin.extend_from_slice(data);
        self.views.push(
            json!({"buffer": 0, "byteOffset": off, "byteLength": data.len(), "target": target}),
        );
        self.views.len() - 1
    }

    fn accessor(&mut self, a: Value) -> usize {
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    /// A float VEC3 accessor with the `min`/`max` bounds the spec requires for POSITION.
    fn positions(
        &mut self,
        points: impl Iterator<Item = Point3<f64>>,
        what: &str,
    ) -> Result<usize, WriteError> {
        let mut data = Vec::new();
        let mut min = [f32::INFINITY; 3];
        let mut max = [f32::NEG_INFINITY; 3];
        let mut n = 0usize;
        for (vi, p) in points.enumerate() {
            let q = [p.x as f32, p.y as f32, p.z as f32];
            if !q.iter().all(|v| v.is_finite()) {
                return Err(WriteError::NotRepresentable {
                    vertex: vi,
                    format: "glTF",
                });
            }
            for k in 0..3 {
                min[k] = min[k].min(q[k]);
                max[k] = max[k].max(q[k]);
                data.extend_from_slice(&q[k].to_le_bytes());
            }
            n += 1;
        }
        if n == 0 {
            return Err(WriteError::EmptyMesh { name: what.into() });
        }
        let v = self.view(&data, ARRAY_BUFFER);
        Ok(self.accessor(json!({
            "bufferView": v, "componentType": 5126, "count": n, "type": "VEC3",
            "min": min.map(f64::from), "max": max.map(f64::from),
        })))
    }

    fn normals(&mut self, normals: &[Vector3<f64>]) -> usize {
        let mut data = Vec::with_capacity(12 * normals.len());
        for n in normals {
            // Unit length is required; a vertex without a defined normal gets +z.
            let len = n.norm();
            let u = if len > 0.0 && len.is_finite() {
                n / len
            } else {
                Vector3::z()
            };
            for k in 0..3 {
                data.extend_from_slice(&(u[k] as f32).to_le_bytes());
            }
        }
        let v = self.view(&data, ARRAY_BUFFER);
        self.accessor(
            json!({"bufferView": v, "componentType": 5126, "count": normals.len(), "type": "VEC3"}),
        )
    }

    fn colors(&mut self, colors: &[[u8; 3]], float: bool) -> usize {
        let lut: Vec<f64> = (0..=255u8).map(srgb_to_linear).collect();
        if float {
            let mut c = Vec::with_capacity(12 * colors.len());
            for rgb in colors {
                for &x in rgb {
                    c.extend_from_slice(&(lut[x as usize] as f32).to_le_bytes());
                }
            }
            let v = self.view(&c, ARRAY_BUFFER);
            self.accessor(
                json!({"bufferView": v, "componentType": 5126, "count": colors.len(), "type": "VEC3"}),
            )
        } else {
            let q = |x: u8| ((lut[x as usize] * 65535.0).round() as u16).to_le_bytes();
            let mut c = Vec::with_capacity(8 * colors.len());
            for rgb in colors {
                for &x in rgb {
                    c.extend_from_slice(&q(x));
                }
                c.extend_from_slice(&u16::MAX.to_le_bytes());
            }
            let v = self.view(&c, ARRAY_BUFFER);
            self.accessor(json!({
                "bufferView": v, "componentType": 5123, "normalized": true,
                "count": colors.len(), "type": "VEC4",
            }))
        }
    }

    /// Triangle indices as u16 when every index fits below the u16 restart value, else u32.
    fn indices(&mut self, faces: &[[u32; 3]], vertex_count: usize) -> usize {
        let small = vertex_count <= u16::MAX as usize;
        let mut data = Vec::with_capacity(if small { 6 } else { 12 } * faces.len());
        for f in faces {
            for &v in f {
                if small {
                    data.extend_from_slice(&(v as u16).to_le_bytes());
                } else {
                    data.extend_from_slice(&v.to_le_bytes());
                }
            }
        }
        let v = self.view(&data, ELEMENT_ARRAY_BUFFER);
        self.accessor(json!({
            "bufferView": v, "componentType": if small { 5123 } else { 5125 },
            "count": 3 * faces.len(), "type": "SCALAR",
        }))
    }

    fn material(&mut self, name: &str, rgba: [u8; 4], unlit: bool, double_sided: bool) -> usize {
        let mut m = json!({
            "name": name,
            "pbrMetallicRoughness": {
                "baseColorFactor": linear_rgba(rgba),
                "metallicFactor": 0.0,
                "roughnessFactor": if unlit { 1.0 } else { 0.8 },
            },
        });
        if double_sided {
            m["doubleSided"] = json!(true);
        }
        if rgba[3] < 255 {
            m["alphaMode"] = json!("BLEND");
        }
        if unlit {
            m["extensions"] = json!({"KHR_materials_unlit": {}});
        }
        self.materials.push(m);
        self.materials.len() - 1
    }

    fn node(&mut self, node: Value) -> usize {
        self.nodes.push(node);
        self.nodes.len() - 1
    }

    /// Writes one part (mesh, landmarks, paths); returns its root node.
    fn part(&mut self, part: &ScenePart<'_>, float_colors: bool) -> Result<usize, WriteError> {
        let mesh = part.mesh;
        if mesh.face_count() == 0 {
            return Err(WriteError::EmptyMesh {
                name: part.name.clone(),
            });
        }
        let pa = self.positions(mesh.positions().iter().copied(), &part.name)?;
        let na = self.normals(&mesh.vertex_normals());
        let ia = self.indices(mesh.faces(), mesh.vertex_count());
        let mut attributes = json!({"POSITION": pa, "NORMAL": na});
        if let (Some(colors), true) = (mesh.colors(), part.vertex_colors) {
            attributes["COLOR_0"] = json!(self.colors(colors, float_colors));
        }
        // Scalar fields as application-specific attributes `_<name>` (f32; a field with a
        // non-finite value cannot be stored and is left out, listed in the extras).
        let mut left_out = Vec::new();
        if part.scalars {
            for field in mesh.scalars() {
                if !field
                    .values
                    .iter()
                    .all(|v| v.is_finite() && v.abs() <= f32::MAX as f64)
                {
                    left_out.push(field.name.clone());
                    continue;
                }
                let mut data = Vec::with_capacity(4 * field.values.len());
                for v in &field.values {
                    data.extend_from_slice(&(*v as f32).to_le_bytes());
                }
                let v = self.view(&data, ARRAY_BUFFER);
                let a = self.accessor(json!({
                    "bufferView": v, "componentType": 5126, "count": field.values.len(), "type": "SCALAR",
                }));
                attributes[format!("_{}", field.name)] = json!(a);
            }
        }
        let topo = mesh.topology();
        let open = topo.boundary_edge_count() > 0
            || !topo.inconsistent_edges().is_empty()
            || !topo.non_manifold_edges().is_empty();
        let mat = self.material(&part.name, part.color, part.shading == Shading::Unlit, open);
        self.meshes.push(json!({
            "name": part.name,
            "primitives": [{"attributes": attributes, "indices": ia, "mode": 4, "material": mat}],
        }));
        let mesh_index = self.meshes.len() - 1;

        let mut children = Vec::new();
        if !part.landmarks.is_empty() {
            let radius = match part.landmark_radius {
                Some(r) if r.is_finite() && r > 0.0 => r,
                _ => {
                    let diag = mesh
                        .bounding_box()
                        .map(|b| {
                            Vector3::new(
                                b.max[0] - b.min[0],
                                b.max[1] - b.min[1],
                                b.max[2] - b.min[2],
                            )
                            .norm()
                        })
                        .unwrap_or(1.0);
                    (0.008 * diag).max(f64::MIN_POSITIVE)
                }
            };
            let sphere =
                gnathos_mesh::shapes::icosphere(radius, Point3::origin(), 2).map_err(|_| {
                    WriteError::NotRepresentable {
                        vertex: 0,
                        format: "glTF (landmark sphere radius)",
                    }
                })?;
            let sp = self.positions(sphere.positions().iter().copied(), "landmark sphere")?;
            let sn_dirs: Vec<Vector3<f64>> = sphere.positions().iter().map(|p| p.coords).collect();
            let sn = self.normals(&sn_dirs);
            let si = self.indices(sphere.faces(), sphere.vertex_count());
            let lc = part.landmark_color;
            let smat = self.material(
                &format!("{} landmarks", part.name),
                [lc[0], lc[1], lc[2], 255],
                false,
                false,
            );
            self.meshes.push(json!({
                "name": format!("{} landmark", part.name),
                "primitives": [{"attributes": {"POSITION": sp, "NORMAL": sn}, "indices": si, "mode": 4, "material": smat}],
            }));
            let sphere_mesh = self.meshes.len() - 1;
            for l in &part.landmarks {
                let p = l.position;
                if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                    return Err(WriteError::NotRepresentable {
                        vertex: 0,
                        format: "glTF (landmark position)",
                    });
                }
                children.push(self.node(json!({
                    "name": l.id,
                    "mesh": sphere_mesh,
                    "translation": [p.x, p.y, p.z],
                    "extras": {"gnathos": {"role": "landmark", "id": l.id, "radius": radius}},
                })));
            }
        }
        for path in &part.paths {
            if path.points.len() < 2 {
                continue;
            }
            let pa = self.positions(path.points.iter().copied(), &path.name)?;
            let c = path.color;
            let mat = self.material(&path.name, [c[0], c[1], c[2], 255], true, false);
            self.meshes.push(json!({
                "name": path.name,
                "primitives": [{"attributes": {"POSITION": pa}, "mode": 3, "material": mat}],
            }));
            let m = self.meshes.len() - 1;
            children.push(self.node(json!({
                "name": path.name,
                "mesh": m,
                "extras": {"gnathos": {"role": "path"}},
            })));
        }

        let q = gltf_rotation(mesh.frame());
        let s = metres_per_unit(mesh.units());
        let mut extras = Map::new();
        extras.insert("role".into(), json!("part"));
        extras.insert("units".into(), json!(mesh.units().map(|u| u.as_str())));
        extras.insert("frame".into(), json!(mesh.frame().map(|f| f.as_str())));
        extras.insert("metres_per_unit".into(), json!(s));
        if mesh.units().is_none() {
            extras.insert("units_assumed".into(), json!("mm"));
        }
        if !left_out.is_empty() {
            extras.insert("scalars_not_finite".into(), json!(left_out));
        }
        for (k, v) in &part.extras {
            extras.insert(k.clone(), v.clone());
        }
        let mut node = json!({
            "name": part.name,
            "mesh": mesh_index,
            "rotation": [q.i, q.j, q.k, q.w],
            "scale": [s, s, s],
            "extras": {"gnathos": extras},
        });
        if !children.is_empty() {
            node["children"] = json!(children);
        }
        Ok(self.node(node))
    }
}

/// Wraps JSON and BIN into a GLB container (12-byte header, 4-byte aligned chunks).
fn glb_container(doc: Value, mut bin: Vec<u8>) -> Result<Vec<u8>, WriteError> {
    let mut js = serde_json::to_vec(&doc).map_err(|e| WriteError::TooLarge {
        format: "GLB",
        what: e.to_string(),
    })?;
    while js.len() % 4 != 0 {
        js.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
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

/// `<stem>.bin` for `<stem>.gltf`.
fn bin_name_for(path: &Path) -> Result<String, WriteError> {
    path.file_stem()
        .map(|s| format!("{}.bin", s.to_string_lossy()))
        .ok_or_else(|| WriteError::Io {
            path: path.to_path_buf(),
            message: "the path names no file".into(),
        })
}

/// A relative file name as a URI reference (RFC 3986: unreserved characters kept).
fn percent_encode_uri(name: &str) -> String {
    let mut out = String::new();
    for b in name.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// Encodes one mesh (part `mesh`) as GLB, following `opts` (colours, unlit, comments).
pub fn encode(mesh: &TriMesh, opts: &WriteOptions) -> Result<Vec<u8>, WriteError> {
    single(mesh, opts).to_glb()
}

/// Encodes one mesh as self-contained `.gltf` JSON (buffer in a `data:` URI).
pub(crate) fn encode_gltf(mesh: &TriMesh, opts: &WriteOptions) -> Result<Vec<u8>, WriteError> {
    Ok(single(mesh, opts).to_gltf(None)?.0)
}

/// Writes one mesh as `.gltf` + `<stem>.bin`.
pub(crate) fn write_gltf(
    path: &Path,
    mesh: &TriMesh,
    opts: &WriteOptions,
) -> Result<(), WriteError> {
    let bin_name = bin_name_for(path)?;
    let (js, bin) = single(mesh, opts).to_gltf(Some(&bin_name))?;
    if let Some(bin) = bin {
        crate::write_atomic(&path.with_file_name(&bin_name), &bin)?;
    }
    crate::write_atomic(path, &js)
}

fn single<'a>(mesh: &'a TriMesh, opts: &WriteOptions) -> GltfScene<'a> {
    let mut part = ScenePart::new("mesh", mesh);
    part.vertex_colors = !opts.omit_colors;
    part.scalars = !opts.omit_scalars;
    if opts.unlit {
        part.shading = Shading::Unlit;
    }
    GltfScene {
        parts: vec![part],
        comments: opts.comments.clone(),
        float_colors: opts.glb_float_colors,
    }
}

/// Encodes several named meshes as one GLB scene: a node, a mesh and a material per part,
/// in order. Each node carries its mesh's units → metres and frame → Y-up, so the scene
/// opens at true size in AR viewers.
pub fn encode_glb_scene(parts: &[(&str, &TriMesh)]) -> Result<Vec<u8>, WriteError> {
    let mut scene = GltfScene::new();
    for (name, mesh) in parts {
        scene.push(ScenePart::new(*name, mesh));
    }
    scene.to_glb()
}
