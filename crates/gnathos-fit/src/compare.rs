//! Surface comparison: signed closest-point distances, statistics, Hausdorff distance.
//!
//! For every vertex of A, the closest point on B's surface (B's BVH, `mesh.bvh()`), in
//! parallel. **Sign** (metrology convention): positive when the vertex is *outside* B, negative
//! inside, by the angle-weighted pseudo-normal of Bærentzen & Aanæs (*Signed distance
//! computation using the angle weighted pseudonormal*, IEEE TVCG 11(3), 2005) at the closest
//! feature of B, chosen from the barycentric weights `[wa, wb, wc]` of the closest point:
//!
//! | zeros in `bary` | feature | pseudo-normal |
//! |---|---|---|
//! | none | face interior | face normal |
//! | one (`w_k = 0`) | edge opposite corner k | sum of its (unit) face normals |
//! | two | the vertex with weight 1 | angle-weighted vertex normal |
//!
//! `sign = sign((p − c) · n)`; exact for closed, consistently wound (outward, CCW) meshes. On
//! open meshes the sign near the boundary is only indicative.
//!
//! Statistics ([`DistanceStats`]) are over `|d|` unless named `signed_*`; the SD is the
//! population SD (divide by n); percentiles use linear interpolation between order statistics
//! at rank `h = (n − 1)·p/100` (NumPy's default `linear` method, see [`percentile`]); the
//! area-weighted mean weights each vertex by one third of the area of its incident faces;
//! `within_tolerance` is the **percentage** of vertices with `|d| ≤ tolerance` (default 3 mm).

use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_mesh::{ClosestPoint, TriMesh};
use rayon::prelude::*;
use serde::Serialize;

/// The feature of a mesh a closest point lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SurfaceFeature {
    /// Interior of a face.
    Face(u32),
    /// An edge (index into `topology().edges()`).
    Edge(u32),
    /// A vertex.
    Vertex(u32),
}

/// A closest point with its feature and signed distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignedClosest {
    /// The closest point on the surface.
    pub closest: ClosestPoint,
    /// Which feature it lies on.
    pub feature: SurfaceFeature,
    /// Distance, positive outside, negative inside (mm).
    pub signed_distance: f64,
}

/// Precomputed pseudo-normals and BVH of a surface for signed distance queries.
#[derive(Debug)]
pub struct SignedDistanceField<'a> {
    mesh: &'a TriMesh,
    face_normals: Vec<Vector3<f64>>,
    edge_normals: Vec<Vector3<f64>>,
    vertex_normals: Vec<Vector3<f64>>,
}

/// Chunk of queries handled by one rayon task.
const CHUNK: usize = 512;

impl<'a> SignedDistanceField<'a> {
    /// Builds the pseudo-normals (and the mesh's BVH and topology, if not built yet).
    pub fn new(mesh: &'a TriMesh) -> Self {
        let face_normals = mesh.face_normals();
        let topo = mesh.topology();
        let edge_normals = (0..topo.edges().len() as u32)
            .map(|e| {
                topo.edge_faces(e)
                    .iter()
                    .map(|&f| face_normals[f as usize])
                    .sum()
            })
            .collect();
        let vertex_normals = mesh.vertex_normals();
        let _ = mesh.bvh();
        Self {
            mesh,
            face_normals,
            edge_normals,
            vertex_normals,
        }
    }

    /// The surface this field measures against.
    pub fn mesh(&self) -> &TriMesh {
        self.mesh
    }

    /// The feature and pseudo-normal at a closest point.
    pub fn feature_and_normal(&self, c: &ClosestPoint) -> (SurfaceFeature, Vector3<f64>) {
        let f = c.surface_point.face;
        let b = c.surface_point.bary;
        let corners = self.mesh.faces()[f as usize];
        let zeros = [b[0] == 0.0, b[1] == 0.0, b[2] == 0.0];
        match zeros.iter().filter(|z| **z).count() {
            0 => (SurfaceFeature::Face(f), self.face_normals[f as usize]),
            1 => {
                let k = zeros.iter().position(|z| *z).unwrap_or(0);
                let e = self.mesh.topology().face_edges()[f as usize][(k + 1) % 3];
                (SurfaceFeature::Edge(e), self.edge_normals[e as usize])
            }
            _ => {
                let k = (0..3).max_by(|&i, &j| b[i].total_cmp(&b[j])).unwrap_or(0);
                let v = corners[k];
                (SurfaceFeature::Vertex(v), self.vertex_normals[v as usize])
            }
        }
    }

    /// Signed closest point to `p` (`None` only for a mesh without faces).
    pub fn query(&self, p: &Point3<f64>) -> Option<SignedClosest> {
        let c = self.mesh.bvh().closest_point(p)?;
        Some(self.sign(p, c))
    }

    fn sign(&self, p: &Point3<f64>, c: ClosestPoint) -> SignedClosest {
        let (feature, n) = self.feature_and_normal(&c);
        let s = (p - c.position).dot(&n);
        let signed_distance = if s < 0.0 { -c.distance } else { c.distance };
        SignedClosest {
            closest: c,
            feature,
            signed_distance,
        }
    }

    /// Signed distances of many points, in parallel (NaN for a mesh without faces).
    pub fn signed_distances(&self, points: &[Point3<f64>]) -> Vec<f64> {
        distances_with(self.mesh, points, |p, c| self.sign(p, c).signed_distance)
    }
}

/// Unsigned distances from `points` to `mesh`'s surface, in parallel (NaN for no faces).
pub fn unsigned_distances(mesh: &TriMesh, points: &[Point3<f64>]) -> Vec<f64> {
    distances_with(mesh, points, |_, c| c.distance)
}

/// Parallel closest-point driver. Queries are visited in Morton (Z-curve) order of their
/// positions so consecutive queries touch the same BVH nodes (cache reuse on large meshes);
/// results are written back in input order.
fn distances_with(
    mesh: &TriMesh,
    points: &[Point3<f64>],
    value: impl Fn(&Point3<f64>, ClosestPoint) -> f64 + Sync,
) -> Vec<f64> {
    let bvh = mesh.bvh();
    let order = morton_order(points);
    let mut sorted = vec![f64::NAN; points.len()];
    sorted
        .par_chunks_mut(CHUNK)
        .zip(order.par_chunks(CHUNK))
        .for_each(|(out, idx)| {
            for (o, &i) in out.iter_mut().zip(idx) {
                let p = &points[i as usize];
                if let Some(c) = bvh.closest_point(p) {
                    *o = value(p, c);
                }
            }
        });
    let mut out = vec![f64::NAN; points.len()];
    for (&i, v) in order.iter().zip(sorted) {
        out[i as usize] = v;
    }
    out
}

/// Indices of `points` sorted by their 63-bit Morton code in the points' bounding box.
fn morton_order(points: &[Point3<f64>]) -> Vec<u32> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let scale: Vec<f64> = (0..3)
        .map(|k| {
            let e = hi[k] - lo[k];
            if e > 0.0 && e.is_finite() {
                ((1u64 << 21) - 1) as f64 / e
            } else {
                0.0
            }
        })
        .collect();
    let spread = |mut x: u64| {
        x &= 0x1f_ffff;
        x = (x | x << 32) & 0x1f00000000ffff;
        x = (x | x << 16) & 0x1f0000ff0000ff;
        x = (x | x << 8) & 0x100f00f00f00f00f;
        x = (x | x << 4) & 0x10c30c30c30c30c3;
        (x | x << 2) & 0x1249249249249249
    };
    let mut keyed: Vec<(u64, u32)> = points
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            let q = |k: usize| spread(((p[k] - lo[k]) * scale[k]).clamp(0.0, 2097151.0) as u64);
            (q(0) | q(1) << 1 | q(2) << 2, i as u32)
        })
        .collect();
    keyed.par_sort_unstable_by_key(|k| k.0);
    keyed.into_iter().map(|k| k.1).collect()
}

/// Options of [`compare_meshes`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompareOptions {
    /// Tolerance for `within_tolerance`, mm (default 3).
    pub tolerance: f64,
    /// Sign distances by the other surface's pseudo-normals (default true).
    pub signed: bool,
}

impl Default for CompareOptions {
    fn default() -> Self {
        Self {
            tolerance: 3.0,
            signed: true,
        }
    }
}

/// Summary statistics of one direction (see the module docs for definitions).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DistanceStats {
    /// Number of vertices.
    pub count: usize,
    /// Mean of |d|, mm.
    pub mean: f64,
    /// Population standard deviation of |d|, mm.
    pub sd: f64,
    /// Root mean square of d, mm.
    pub rms: f64,
    /// Maximum |d|, mm.
    pub max: f64,
    /// Mean of the signed d, mm (equals `mean` when unsigned).
    pub signed_mean: f64,
    /// Most negative signed d (deepest inside), mm.
    pub signed_min: f64,
    /// Most positive signed d (farthest outside), mm.
    pub signed_max: f64,
    /// Median of |d|, mm.
    pub p50: f64,
    /// 90th percentile of |d|, mm.
    pub p90: f64,
    /// 95th percentile of |d|, mm.
    pub p95: f64,
    /// Area-weighted mean of |d| (vertex area = ⅓ of incident face areas), mm.
    pub area_weighted_mean: f64,
    /// Percentage (0–100) of vertices with |d| ≤ `tolerance`.
    pub within_tolerance: f64,
    /// The tolerance used, mm.
    pub tolerance: f64,
}

/// The `p`-th percentile (0–100) of an ascending-sorted slice, linear interpolation at rank
/// `h = (n − 1)·p/100`: `x[⌊h⌋] + (h − ⌊h⌋)(x[⌊h⌋+1] − x[⌊h⌋])`. `None` when empty.
pub fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() || !p.is_finite() {
        return None;
    }
    let h = (sorted.len() - 1) as f64 * p.clamp(0.0, 100.0) / 100.0;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

impl DistanceStats {
    /// Statistics of signed values `d` with per-value weights `areas` (for the area-weighted
    /// mean; pass `None` for equal weights). Non-finite values are ignored.
    pub fn from_values(d: &[f64], areas: Option<&[f64]>, tolerance: f64) -> Self {
        let mut abs: Vec<f64> = Vec::with_capacity(d.len());
        let (mut sum, mut sum_signed, mut sum2) = (0.0, 0.0, 0.0);
        let (mut smin, mut smax) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut wsum, mut wtot) = (0.0, 0.0);
        let mut within = 0usize;
        for (i, &v) in d.iter().enumerate() {
            if !v.is_finite() {
                continue;
            }
            let a = v.abs();
            abs.push(a);
            sum += a;
            sum_signed += v;
            sum2 += v * v;
            smin = smin.min(v);
            smax = smax.max(v);
            let w = areas.and_then(|w| w.get(i).copied()).unwrap_or(1.0);
            wsum += w * a;
            wtot += w;
            if a <= tolerance {
                within += 1;
            }
        }
        let n = abs.len();
        if n == 0 {
            return Self {
                count: 0,
                mean: 0.0,
                sd: 0.0,
                rms: 0.0,
                max: 0.0,
                signed_mean: 0.0,
                signed_min: 0.0,
                signed_max: 0.0,
                p50: 0.0,
                p90: 0.0,
                p95: 0.0,
                area_weighted_mean: 0.0,
                within_tolerance: 0.0,
                tolerance,
            };
        }
        let nf = n as f64;
        let mean = sum / nf;
        let var = abs.iter().map(|a| (a - mean) * (a - mean)).sum::<f64>() / nf;
        abs.sort_unstable_by(f64::total_cmp);
        let pct = |p| percentile(&abs, p).unwrap_or(0.0);
        Self {
            count: n,
            mean,
            sd: var.sqrt(),
            rms: (sum2 / nf).sqrt(),
            max: abs[n - 1],
            signed_mean: sum_signed / nf,
            signed_min: smin,
            signed_max: smax,
            p50: pct(50.0),
            p90: pct(90.0),
            p95: pct(95.0),
            area_weighted_mean: if wtot > 0.0 { wsum / wtot } else { mean },
            within_tolerance: 100.0 * within as f64 / nf,
            tolerance,
        }
    }
}

/// Per-vertex values of one direction plus their statistics. Serialises as the statistics only.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DirectionDistances {
    /// One distance per vertex of the *from* mesh (signed if requested), mm.
    #[serde(skip)]
    pub values: Vec<f64>,
    /// Statistics of `values`.
    #[serde(flatten)]
    pub stats: DistanceStats,
}

/// Both directions and the symmetric Hausdorff distance. JSON:
/// `{"a_to_b": {"mean", "sd", "rms", "max", "p50", "p90", "p95", "within_tolerance", …},
///   "b_to_a": {…}, "hausdorff": …}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Every vertex of A to the surface of B.
    pub a_to_b: DirectionDistances,
    /// Every vertex of B to the surface of A.
    pub b_to_a: DirectionDistances,
    /// `max(a_to_b.max, b_to_a.max)` over vertices, mm.
    pub hausdorff: f64,
}

/// Summary-only alias used in JSON reports.
pub type ComparisonSummary = Comparison;

/// Vertex areas: one third of the area of every incident face.
pub fn vertex_areas(mesh: &TriMesh) -> Vec<f64> {
    let mut a = vec![0.0; mesh.vertex_count()];
    for (f, tri) in mesh.faces().iter().enumerate() {
        let third = mesh.face_area(f) / 3.0;
        for &v in tri {
            a[v as usize] += third;
        }
    }
    a
}

/// Distances from every vertex of `from` to the surface of `to`, with statistics.
pub fn one_direction(from: &TriMesh, to: &TriMesh, options: &CompareOptions) -> DirectionDistances {
    let values = if options.signed {
        SignedDistanceField::new(to).signed_distances(from.positions())
    } else {
        unsigned_distances(to, from.positions())
    };
    let areas = vertex_areas(from);
    let stats = DistanceStats::from_values(&values, Some(&areas), options.tolerance);
    DirectionDistances { values, stats }
}

/// Compares two meshes both ways (module docs). Meshes without faces give NaN values and
/// empty statistics.
pub fn compare_meshes(a: &TriMesh, b: &TriMesh, options: &CompareOptions) -> Comparison {
    let (a_to_b, b_to_a) = rayon::join(
        || one_direction(a, b, options),
        || one_direction(b, a, options),
    );
    let hausdorff = a_to_b.stats.max.max(b_to_a.stats.max);
    Comparison {
        a_to_b,
        b_to_a,
        hausdorff,
    }
}
