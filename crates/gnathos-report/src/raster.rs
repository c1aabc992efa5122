//! A small software rasterizer: orthographic views of meshes, no GPU and no display.
//!
//! Conventions (a mandible in RAS: +x subject's right, +y anterior, +z superior):
//!
//! ```text
//!   view        camera looks along   image up   image right
//!   Frontal     −y (from the front)  +z         −x (subject's right on the image's left)
//!   Lateral     −x (from the right)  +z         +y (anterior on the right)
//!   Inferior    +z (from below)      +y         −x
//!   Superior    −z (from above)      +y         +x
//! ```
//!
//! Right = forward × up, so every view is a proper rotation (never mirrored).
//!
//! Pipeline: project all layers at `supersample`× the output size; rasterise triangles with
//! edge functions (pixel centres, both windings, no culling) into a z-buffer that keeps the
//! face and barycentric weights of the nearest fragment (one shared buffer for all opaque
//! layers, one per translucent layer); shade each pixel once with a headlight (Lambert +
//! Blinn-Phong, two-sided, interpolated angle-weighted vertex normals) and per-vertex or flat
//! colours; composite the front surface of each translucent layer that lies in front of the
//! opaque surface, back to front, with its opacity; draw landmark discs and labels; box-
//! downsample. Deterministic: the same input gives the same bytes.

use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_mesh::TriMesh;
use thiserror::Error;

use crate::font::{self, Anchor, FontError};
use crate::image::{to_f32, Canvas, Image, PngError};

/// A named orthographic view direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum View {
    /// From the front, looking along −y; image up +z.
    Frontal,
    /// From the subject's right side, looking along −x; image up +z.
    Lateral,
    /// From below, looking along +z; image up +y (anterior).
    Inferior,
    /// From above, looking along −z; image up +y (anterior).
    Superior,
    /// Any direction: the camera looks along `forward`; `up` (made orthogonal to it) points up
    /// in the image.
    Custom {
        /// Viewing direction (from the camera into the scene).
        forward: Vector3<f64>,
        /// Approximate image-up direction.
        up: Vector3<f64>,
    },
}

/// An orthonormal camera frame: image right, image up and the viewing direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraBasis {
    /// World direction that points right in the image.
    pub right: Vector3<f64>,
    /// World direction that points up in the image.
    pub up: Vector3<f64>,
    /// World direction the camera looks along (depth increases along it).
    pub forward: Vector3<f64>,
}

impl View {
    /// The camera frame of this view, or `None` for a custom view whose `forward` is zero or
    /// parallel to `up`.
    pub fn basis(&self) -> Option<CameraBasis> {
        let (forward, up) = match *self {
            View::Frontal => (-Vector3::y(), Vector3::z()),
            View::Lateral => (-Vector3::x(), Vector3::z()),
            View::Inferior => (Vector3::z(), Vector3::y()),
            View::Superior => (-Vector3::z(), Vector3::y()),
            View::Custom { forward, up } => (forward, up),
        };
        let f = forward.try_normalize(1e-12)?;
        let u = (up - f * f.dot(&up)).try_normalize(1e-9)?;
        let r = f.cross(&u);
        Some(CameraBasis {
            right: r,
            up: u,
            forward: f,
        })
    }

    /// A short lowercase name ("frontal", …, "custom").
    pub fn name(&self) -> &'static str {
        match self {
            View::Frontal => "frontal",
            View::Lateral => "lateral",
            View::Inferior => "inferior",
            View::Superior => "superior",
            View::Custom { .. } => "custom",
        }
    }
}

/// How a mesh layer is coloured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Coloring<'a> {
    /// One colour for the whole mesh.
    Flat([u8; 3]),
    /// One colour per vertex (e.g. from [`crate::colormap::colors_for`]), interpolated.
    PerVertex(&'a [[u8; 3]]),
    /// The mesh's own vertex colours ([`TriMesh::colors`]); an error if it has none.
    MeshColors,
}

/// One mesh in a picture.
#[derive(Debug, Clone, Copy)]
pub struct MeshLayer<'a> {
    /// The mesh (positions in mm).
    pub mesh: &'a TriMesh,
    /// Its colours.
    pub coloring: Coloring<'a>,
    /// 1 = opaque; below 1 the layer's front surface is blended over what lies behind it.
    pub opacity: f32,
}

impl<'a> MeshLayer<'a> {
    /// An opaque layer in one colour.
    pub fn flat(mesh: &'a TriMesh, color: [u8; 3]) -> Self {
        MeshLayer {
            mesh,
            coloring: Coloring::Flat(color),
            opacity: 1.0,
        }
    }

    /// An opaque layer with per-vertex colours.
    pub fn per_vertex(mesh: &'a TriMesh, colors: &'a [[u8; 3]]) -> Self {
        MeshLayer {
            mesh,
            coloring: Coloring::PerVertex(colors),
            opacity: 1.0,
        }
    }

    /// The same layer with another opacity.
    pub fn with_opacity(mut self, opacity: f32) -> Self {
        self.opacity = opacity;
        self
    }
}

/// A landmark marker: a small disc with an optional text label.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Position in mm (same frame as the meshes).
    pub position: Point3<f64>,
    /// Text drawn to the right of the disc (empty for none).
    pub label: String,
    /// Disc colour.
    pub color: [u8; 3],
}

impl Marker {
    /// A marker at `position` labelled `label`, in the default red.
    pub fn new(position: Point3<f64>, label: impl Into<String>) -> Self {
        Marker {
            position,
            label: label.into(),
            color: [220, 30, 30],
        }
    }
}

/// How the view is fitted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Framing {
    /// Fit the projected extent of all vertices and markers, leaving `margin` (a fraction of
    /// the width and height, e.g. 0.05) free on each side.
    Auto {
        /// Free fraction on each side, in `0..0.5`.
        margin: f64,
    },
    /// `center` projects to the image centre at `pixels_per_mm` output pixels per mm.
    Fixed {
        /// World point at the image centre.
        center: Point3<f64>,
        /// Output pixels per mm.
        pixels_per_mm: f64,
    },
}

/// Headlight shading: `colour × (ambient + diffuse |n·l|) + specular |n·h|^shininess` (white
/// highlight), with `l = h` = towards the camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lighting {
    /// Ambient term (0..=1).
    pub ambient: f32,
    /// Diffuse (Lambert) term.
    pub diffuse: f32,
    /// Specular (Blinn-Phong) term.
    pub specular: f32,
    /// Specular exponent.
    pub shininess: f32,
}

impl Lighting {
    /// Default headlight: ambient 0.3, diffuse 0.7, specular 0.12, shininess 24.
    pub const HEADLIGHT: Lighting = Lighting {
        ambient: 0.3,
        diffuse: 0.7,
        specular: 0.12,
        shininess: 24.0,
    };
    /// No shading: every pixel shows its colour exactly (for checks and flat diagrams).
    pub const UNLIT: Lighting = Lighting {
        ambient: 1.0,
        diffuse: 0.0,
        specular: 0.0,
        shininess: 1.0,
    };
}

impl Default for Lighting {
    fn default() -> Self {
        Lighting::HEADLIGHT
    }
}

/// Rendering options.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderOptions {
    /// Output width in pixels.
    pub width: u32,
    /// Output height in pixels.
    pub height: u32,
    /// View direction.
    pub view: View,
    /// Anti-aliasing factor: render at this many times the size and box-downsample (1..=4).
    pub supersample: u32,
    /// How the view is fitted.
    pub framing: Framing,
    /// Background colour (straight RGBA; alpha 0 for a transparent background).
    pub background: [u8; 4],
    /// Shading.
    pub lighting: Lighting,
    /// Marker disc radius in output pixels.
    pub marker_radius_px: f32,
    /// Label text size (em height) in output pixels.
    pub label_size_px: f32,
    /// Hide markers lying more than this many mm behind the nearest opaque surface; `None`
    /// draws every marker on top.
    pub marker_occlusion_mm: Option<f64>,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            width: 800,
            height: 600,
            view: View::Frontal,
            supersample: 2,
            framing: Framing::Auto { margin: 0.05 },
            background: [255, 255, 255, 255],
            lighting: Lighting::HEADLIGHT,
            marker_radius_px: 5.0,
            label_size_px: 14.0,
            marker_occlusion_mm: Some(1.5),
        }
    }
}

impl RenderOptions {
    /// Default options (800×600, 2× supersampling, white background) for `view`.
    pub fn new(view: View) -> Self {
        RenderOptions {
            view,
            ..RenderOptions::default()
        }
    }
}

/// A rendered picture and the projection that made it.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// The picture.
    pub image: Image,
    /// Camera frame used.
    pub basis: CameraBasis,
    /// World point at the image centre.
    pub center: Point3<f64>,
    /// Output pixels per mm.
    pub pixels_per_mm: f64,
}

impl Rendered {
    /// Output pixel coordinates (x right, y down, continuous; pixel (i, j) spans
    /// `[i, i+1) × [j, j+1)`) of a world point.
    pub fn project(&self, p: &Point3<f64>) -> (f64, f64) {
        let d = p - self.center;
        (
            self.image.width as f64 * 0.5 + d.dot(&self.basis.right) * self.pixels_per_mm,
            self.image.height as f64 * 0.5 - d.dot(&self.basis.up) * self.pixels_per_mm,
        )
    }

    /// PNG bytes of the picture.
    pub fn to_png(&self) -> Result<Vec<u8>, PngError> {
        self.image.to_png()
    }
}

/// Largest accepted output side, in pixels.
pub const MAX_SIDE: u32 = 8192;

/// Rendering failed.
#[derive(Debug, Error)]
pub enum RenderError {
    /// Zero or too large output size.
    #[error("image size {width}x{height} is not allowed; each side must be 1..={max} pixels")]
    InvalidSize {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
        /// Largest side allowed.
        max: u32,
    },
    /// Supersampling factor outside 1..=4.
    #[error("supersample factor {0} is not allowed; use 1 (none) to 4")]
    InvalidSupersample(u32),
    /// The custom view's direction is zero or parallel to its up vector.
    #[error("custom view direction {forward:?} with up {up:?} does not define a camera; give a non-zero direction not parallel to up")]
    InvalidView {
        /// Direction given.
        forward: [f64; 3],
        /// Up given.
        up: [f64; 3],
    },
    /// Framing parameters are not usable.
    #[error("framing is not usable: {0}")]
    InvalidFraming(String),
    /// Nothing to fit the view to.
    #[error("nothing to render: no mesh vertices and no markers (give a mesh, or Framing::Fixed)")]
    EmptyScene,
    /// A per-vertex colour slice does not match the mesh.
    #[error("layer {layer}: {found} per-vertex colours for a mesh of {expected} vertices")]
    ColorCount {
        /// Index of the layer.
        layer: usize,
        /// Vertices in the mesh.
        expected: usize,
        /// Colours given.
        found: usize,
    },
    /// `Coloring::MeshColors` on a mesh without colours.
    #[error("layer {layer}: Coloring::MeshColors but the mesh has no vertex colours")]
    NoMeshColors {
        /// Index of the layer.
        layer: usize,
    },
    /// Opacity not in 0..=1.
    #[error("layer {layer}: opacity {opacity} is not in 0..=1")]
    InvalidOpacity {
        /// Index of the layer.
        layer: usize,
        /// Opacity given.
        opacity: f32,
    },
    /// A marker position is not finite.
    #[error("marker {index} ('{label}') has a non-finite position")]
    NonFiniteMarker {
        /// Index of the marker.
        index: usize,
        /// Its label.
        label: String,
    },
    /// The vendored font failed to load.
    #[error(transparent)]
    Font(#[from] FontError),
}

/// Nearest fragment per pixel: depth, layer, face and two barycentric weights.
struct GBuffer {
    depth: Vec<f32>,
    layer: Vec<u16>,
    face: Vec<u32>,
    bary: Vec<[f32; 2]>,
}

impl GBuffer {
    fn new(n: usize) -> Self {
        GBuffer {
            depth: vec![f32::INFINITY; n],
            layer: vec![0; n],
            face: vec![0; n],
            bary: vec![[0.0; 2]; n],
        }
    }
}

/// Per-layer data prepared for shading.
struct Prepared<'a> {
    layer: &'a MeshLayer<'a>,
    colors: Option<&'a [[u8; 3]]>,
    normals: Vec<Vector3<f64>>,
    face_normals: Vec<Vector3<f64>>,
}

/// Projection from world to supersampled screen space.
#[derive(Clone, Copy)]
struct Projection {
    basis: CameraBasis,
    center: Point3<f64>,
    scale: f64,
    half_w: f64,
    half_h: f64,
}

impl Projection {
    #[inline]
    fn apply(&self, p: &Point3<f64>) -> [f64; 3] {
        let d = p - self.center;
        [
            self.half_w + d.dot(&self.basis.right) * self.scale,
            self.half_h - d.dot(&self.basis.up) * self.scale,
            d.dot(&self.basis.forward),
        ]
    }
}

/// Renders meshes and markers into an RGBA image.
///
/// Layers with opacity 1 are opaque; a layer with opacity below 1 shows its front surface
/// blended over whatever is behind it (opaque layers and farther translucent layers).
pub fn render(
    layers: &[MeshLayer<'_>],
    markers: &[Marker],
    options: &RenderOptions,
) -> Result<Rendered, RenderError> {
    let (w, h) = (options.width, options.height);
    if w == 0 || h == 0 || w > MAX_SIDE || h > MAX_SIDE {
        return Err(RenderError::InvalidSize {
            width: w,
            height: h,
            max: MAX_SIDE,
        });
    }
    let ss = options.supersample;
    if !(1..=4).contains(&ss) {
        return Err(RenderError::InvalidSupersample(ss));
    }
    let basis = options.view.basis().ok_or_else(|| {
        let (f, u) = match options.view {
            View::Custom { forward, up } => (forward, up),
            _ => (Vector3::zeros(), Vector3::zeros()),
        };
        RenderError::InvalidView {
            forward: [f.x, f.y, f.z],
            up: [u.x, u.y, u.z],
        }
    })?;
    for (index, m) in markers.iter().enumerate() {
        let p = m.position;
        if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
            return Err(RenderError::NonFiniteMarker {
                index,
                label: m.label.clone(),
            });
        }
    }
    let mut prepared = Vec::with_capacity(layers.len());
    for (i, layer) in layers.iter().enumerate() {
        if !(0.0..=1.0).contains(&layer.opacity) {
            return Err(RenderError::InvalidOpacity {
                layer: i,
                opacity: layer.opacity,
            });
        }
        let n = layer.mesh.vertex_count();
        let colors = match layer.coloring {
            Coloring::Flat(_) => None,
            Coloring::PerVertex(c) => Some(c),
            Coloring::MeshColors => Some(
                layer
                    .mesh
                    .colors()
                    .ok_or(RenderError::NoMeshColors { layer: i })?,
            ),
        };
        if let Some(c) = colors {
            if c.len() != n {
                return Err(RenderError::ColorCount {
                    layer: i,
                    expected: n,
                    found: c.len(),
                });
            }
        }
        prepared.push(Prepared {
            layer,
            colors,
            normals: layer.mesh.vertex_normals(),
            face_normals: layer.mesh.face_normals(),
        });
    }

    let (center, pixels_per_mm) = fit(layers, markers, &basis, options)?;
    let (sw, sh) = ((w * ss) as usize, (h * ss) as usize);
    let proj = Projection {
        basis,
        center,
        scale: pixels_per_mm * ss as f64,
        half_w: sw as f64 * 0.5,
        half_h: sh as f64 * 0.5,
    };

    // Opaque layers share one buffer; each translucent layer has its own.
    let mut opaque = GBuffer::new(sw * sh);
    let mut translucent: Vec<(usize, GBuffer)> = Vec::new();
    let mut screen = Vec::new();
    for (i, p) in prepared.iter().enumerate() {
        project_all(p.layer.mesh, &proj, &mut screen);
        if p.layer.opacity >= 1.0 {
            rasterize_mesh(p.layer.mesh, &screen, i as u16, sw, sh, &mut opaque);
        } else if p.layer.opacity > 0.0 {
            let mut g = GBuffer::new(sw * sh);
            rasterize_mesh(p.layer.mesh, &screen, i as u16, sw, sh, &mut g);
            translucent.push((i, g));
        }
    }

    let mut canvas = Canvas::filled(sw, sh, options.background);
    let light = -basis.forward;
    let mut frags: Vec<(f32, [f32; 3], f32)> = Vec::with_capacity(translucent.len());
    for i in 0..sw * sh {
        let od = opaque.depth[i];
        if od.is_finite() {
            let p = &prepared[opaque.layer[i] as usize];
            let c = shade(p, opaque.face[i], opaque.bary[i], &light, &options.lighting);
            let px = &mut canvas.px[i];
            *px = [c[0], c[1], c[2], 1.0];
        }
        if translucent.is_empty() {
            continue;
        }
        frags.clear();
        for (li, g) in &translucent {
            let d = g.depth[i];
            if d.is_finite() && d < od {
                let p = &prepared[*li];
                let c = shade(p, g.face[i], g.bary[i], &light, &options.lighting);
                frags.push((d, c, p.layer.opacity));
            }
        }
        // Back to front: farthest first. Ties keep layer order (stable sort).
        frags.sort_by(|a, b| b.0.total_cmp(&a.0));
        for &(_, c, a) in &frags {
            canvas.blend((i % sw) as i64, (i / sw) as i64, c, a);
        }
    }

    draw_markers(&mut canvas, markers, &proj, &opaque, options, ss)?;

    Ok(Rendered {
        image: canvas.downsample(ss as usize).to_image(),
        basis,
        center,
        pixels_per_mm,
    })
}

/// The world centre and output pixels per mm for the options' framing.
fn fit(
    layers: &[MeshLayer<'_>],
    markers: &[Marker],
    basis: &CameraBasis,
    options: &RenderOptions,
) -> Result<(Point3<f64>, f64), RenderError> {
    match options.framing {
        Framing::Fixed {
            center,
            pixels_per_mm,
        } => {
            if !(pixels_per_mm.is_finite() && pixels_per_mm > 0.0) {
                return Err(RenderError::InvalidFraming(format!(
                    "pixels_per_mm {pixels_per_mm} must be a positive number"
                )));
            }
            if !(center.x.is_finite() && center.y.is_finite() && center.z.is_finite()) {
                return Err(RenderError::InvalidFraming(
                    "the centre must be a finite point".into(),
                ));
            }
            Ok((center, pixels_per_mm))
        }
        Framing::Auto { margin } => {
            if !(0.0..0.5).contains(&margin) {
                return Err(RenderError::InvalidFraming(format!(
                    "margin {margin} must be in 0..0.5 (a fraction of each side)"
                )));
            }
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            let points = layers
                .iter()
                .flat_map(|l| l.mesh.positions().iter())
                .chain(markers.iter().map(|m| &m.position));
            for p in points {
                let v = p.coords;
                let q = [v.dot(&basis.right), v.dot(&basis.up), v.dot(&basis.forward)];
                for k in 0..3 {
                    lo[k] = lo[k].min(q[k]);
                    hi[k] = hi[k].max(q[k]);
                }
            }
            if lo[0] > hi[0] {
                return Err(RenderError::EmptyScene);
            }
            let c = [
                (lo[0] + hi[0]) * 0.5,
                (lo[1] + hi[1]) * 0.5,
                (lo[2] + hi[2]) * 0.5,
            ];
            let center = Point3::from(basis.right * c[0] + basis.up * c[1] + basis.forward * c[2]);
            let usable = 1.0 - 2.0 * margin;
            let (ex, ey) = (hi[0] - lo[0], hi[1] - lo[1]);
            let sx = if ex > 0.0 {
                options.width as f64 * usable / ex
            } else {
                f64::INFINITY
            };
            let sy = if ey > 0.0 {
                options.height as f64 * usable / ey
            } else {
                f64::INFINITY
            };
            let s = sx.min(sy);
            Ok((center, if s.is_finite() { s } else { 1.0 }))
        }
    }
}

fn project_all(mesh: &TriMesh, proj: &Projection, out: &mut Vec<[f64; 3]>) {
    out.clear();
    out.extend(mesh.positions().iter().map(|p| proj.apply(p)));
}

/// Rasterises every triangle into `g` (nearest fragment wins). Pixel centres at +0.5; a
/// centre exactly on a shared edge is covered by both triangles (no cracks).
fn rasterize_mesh(
    mesh: &TriMesh,
    screen: &[[f64; 3]],
    layer: u16,
    sw: usize,
    sh: usize,
    g: &mut GBuffer,
) {
    let (wmax, hmax) = (sw as f64, sh as f64);
    for (f, tri) in mesh.faces().iter().enumerate() {
        let a = screen[tri[0] as usize];
        let b = screen[tri[1] as usize];
        let c = screen[tri[2] as usize];
        let area = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
        if area == 0.0 || !area.is_finite() {
            continue;
        }
        let min_x = a[0].min(b[0]).min(c[0]);
        let max_x = a[0].max(b[0]).max(c[0]);
        let min_y = a[1].min(b[1]).min(c[1]);
        let max_y = a[1].max(b[1]).max(c[1]);
        if max_x < 0.0 || max_y < 0.0 || min_x >= wmax || min_y >= hmax {
            continue;
        }
        let x0 = (min_x - 0.5).ceil().max(0.0) as usize;
        let x1 = ((max_x - 0.5).floor()).min(wmax - 1.0);
        let y0 = (min_y - 0.5).ceil().max(0.0) as usize;
        let y1 = ((max_y - 0.5).floor()).min(hmax - 1.0);
        if x1 < 0.0 || y1 < 0.0 {
            continue;
        }
        let (x1, y1) = (x1 as usize, y1 as usize);
        let inv = 1.0 / area;
        // Barycentric weights as affine functions of (x, y): w_a for vertex a, w_b for b.
        let dwa_dx = (b[1] - c[1]) * inv;
        let dwb_dx = (c[1] - a[1]) * inv;
        for py in y0..=y1 {
            let y = py as f64 + 0.5;
            let x = x0 as f64 + 0.5;
            let mut wa = ((b[0] - x) * (c[1] - y) - (c[0] - x) * (b[1] - y)) * inv;
            let mut wb = ((c[0] - x) * (a[1] - y) - (a[0] - x) * (c[1] - y)) * inv;
            let row = py * sw;
            for px in x0..=x1 {
                let wc = 1.0 - wa - wb;
                if wa >= 0.0 && wb >= 0.0 && wc >= 0.0 {
                    let z = (wa * a[2] + wb * b[2] + wc * c[2]) as f32;
                    let i = row + px;
                    if z < g.depth[i] {
                        g.depth[i] = z;
                        g.layer[i] = layer;
                        g.face[i] = f as u32;
                        g.bary[i] = [wa as f32, wb as f32];
                    }
                }
                wa += dwa_dx;
                wb += dwb_dx;
            }
        }
    }
}

/// Shaded straight-alpha RGB (0..=1) of a fragment.
#[inline]
fn shade(
    p: &Prepared<'_>,
    face: u32,
    bary: [f32; 2],
    light: &Vector3<f64>,
    lighting: &Lighting,
) -> [f32; 3] {
    let tri = p.layer.mesh.faces()[face as usize];
    let (wa, wb) = (bary[0] as f64, bary[1] as f64);
    let wc = 1.0 - wa - wb;
    let [ia, ib, ic] = tri.map(|v| v as usize);
    let base = match (p.colors, p.layer.coloring) {
        (Some(c), _) => {
            let (ca, cb, cc) = (to_f32(c[ia]), to_f32(c[ib]), to_f32(c[ic]));
            let (wa, wb, wc) = (wa as f32, wb as f32, wc as f32);
            [
                ca[0] * wa + cb[0] * wb + cc[0] * wc,
                ca[1] * wa + cb[1] * wb + cc[1] * wc,
                ca[2] * wa + cb[2] * wb + cc[2] * wc,
            ]
        }
        (None, Coloring::Flat(c)) => to_f32(c),
        (None, _) => [0.5, 0.5, 0.5],
    };
    if lighting.diffuse == 0.0 && lighting.specular == 0.0 {
        return base.map(|v| (v * lighting.ambient).clamp(0.0, 1.0));
    }
    let n = p.normals[ia] * wa + p.normals[ib] * wb + p.normals[ic] * wc;
    let n = n
        .try_normalize(1e-12)
        .unwrap_or(p.face_normals[face as usize]);
    let ndl = n.dot(light).abs() as f32;
    let k = lighting.ambient + lighting.diffuse * ndl;
    let s = lighting.specular * ndl.powf(lighting.shininess);
    base.map(|v| (v * k + s).clamp(0.0, 1.0))
}

fn draw_markers(
    canvas: &mut Canvas,
    markers: &[Marker],
    proj: &Projection,
    opaque: &GBuffer,
    options: &RenderOptions,
    ss: u32,
) -> Result<(), RenderError> {
    let ssf = ss as f64;
    let r = (options.marker_radius_px as f64 * ssf).max(1.0);
    let ring = ssf * 1.2;
    let dark = [0.1, 0.1, 0.1];
    for m in markers {
        let [x, y, z] = proj.apply(&m.position);
        if let Some(tol) = options.marker_occlusion_mm {
            let (ix, iy) = (x.floor(), y.floor());
            if ix >= 0.0 && iy >= 0.0 && ix < canvas.width as f64 && iy < canvas.height as f64 {
                let d = opaque.depth[iy as usize * canvas.width + ix as usize] as f64;
                if d.is_finite() && z > d + tol {
                    continue;
                }
            }
        }
        let col = to_f32(m.color);
        let outer = r + ring;
        let (y0, y1) = ((y - outer).floor() as i64, (y + outer).ceil() as i64);
        let (x0, x1) = ((x - outer).floor() as i64, (x + outer).ceil() as i64);
        for py in y0..=y1 {
            for px in x0..=x1 {
                let dx = px as f64 + 0.5 - x;
                let dy = py as f64 + 0.5 - y;
                let d = (dx * dx + dy * dy).sqrt();
                if d <= r {
                    canvas.blend(px, py, col, 1.0);
                } else if d <= outer {
                    canvas.blend(px, py, dark, 1.0);
                }
            }
        }
        if !m.label.is_empty() {
            font::draw_text(
                canvas,
                options.label_size_px * ss as f32,
                &m.label,
                ((x + outer + 2.0 * ssf) as f32, y as f32),
                Anchor::LeftMiddle,
                dark,
                Some([1.0, 1.0, 1.0]),
            )?;
        }
    }
    Ok(())
}
