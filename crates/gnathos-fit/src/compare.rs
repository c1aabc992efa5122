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

/// A surface prepared for signed distance queries: its BVH and the faces around each vertex,
/// from which the pseudo-normals are computed when a query needs them.
///
/// Memory: 4 bytes per vertex and 12 per face besides the mesh's cached BVH — no per-edge
/// tables and no full [`gnathos_mesh::Topology`] (which a million-vertex comparison would
/// otherwise build twice). The normals are computed with the same operations, in the same
/// order, as [`TriMesh::face_normals`], [`TriMesh::vertex_normals`] and a sum over the
/// edge's faces, so the signs are those of precomputed tables, bit for bit.
#[derive(Debug)]
pub struct SignedDistanceField<'a> {
    mesh: &'a TriMesh,
    /// `vertex_faces[offsets[v]..offsets[v + 1]]`: faces using vertex `v`, ascending, a face
    /// listed once per corner at `v`.
    offsets: Vec<u32>,
    vertex_faces: Vec<u32>,
}

/// Chunk of queries handled by one rayon task.
const CHUNK: usize = 512;

impl<'a> SignedDistanceField<'a> {
    /// Builds the vertex–face table (and the mesh's BVH, if not built yet).
    pub fn new(mesh: &'a TriMesh) -> Self {
        let (bvh_built, (offsets, vertex_faces)) =
            rayon::join(|| mesh.bvh().node_count(), || vertex_face_table(mesh));
        let _ = bvh_built;
        Self {
            mesh,
            offsets,
            vertex_faces,
        }
    }

    /// The surface this field measures against.
    pub fn mesh(&self) -> &TriMesh {
        self.mesh
    }

    fn faces_of(&self, v: u32) -> &[u32] {
        let (lo, hi) = (
            self.offsets[v as usize] as usize,
            self.offsets[v as usize + 1] as usize,
        );
        &self.vertex_faces[lo..hi]
    }

    /// Unit normal of face `f`, zero when degenerate (as [`TriMesh::face_normals`]).
    fn face_normal(&self, f: u32) -> Vector3<f64> {
        let n = self.mesh.face_cross(f as usize);
        let l = n.norm();
        if l > 0.0 {
            n / l
        } else {
            Vector3::zeros()
        }
    }

    /// Distinct faces using vertex `v`, ascending.
    fn distinct_faces_of(&self, v: u32) -> impl Iterator<Item = u32> + '_ {
        let row = self.faces_of(v);
        row.iter()
            .enumerate()
            .filter(move |&(i, f)| i == 0 || row[i - 1] != *f)
            .map(|(_, &f)| f)
    }

    /// Sum of the unit normals of the faces on edge `a`–`b`: every face side joining them
    /// counts once, in face order (the topology's edge–face table, summed).
    fn edge_normal(&self, a: u32, b: u32) -> Vector3<f64> {
        let faces = self.mesh.faces();
        let mut sum = Vector3::zeros();
        for f in self.distinct_faces_of(a) {
            let t = faces[f as usize];
            let sides = (0..3)
                .filter(|&i| {
                    let (p, q) = (t[i], t[(i + 1) % 3]);
                    (p == a && q == b) || (p == b && q == a)
                })
                .count();
            if sides > 0 {
                let n = self.face_normal(f);
                for _ in 0..sides {
                    sum += n;
                }
            }
        }
        sum
    }

    /// Angle-weighted unit normal at vertex `v` (as [`TriMesh::vertex_normals`]).
    fn vertex_normal(&self, v: u32) -> Vector3<f64> {
        let faces = self.mesh.faces();
        let mut acc = Vector3::zeros();
        for f in self.distinct_faces_of(v) {
            let tri = faces[f as usize];
            let p = self.mesh.triangle(f as usize);
            for i in 0..3 {
                if tri[i] != v {
                    continue;
                }
                let u = p[(i + 1) % 3] - p[i];
                let w = p[(i + 2) % 3] - p[i];
                let (lu, lw) = (u.norm(), w.norm());
                if lu == 0.0 || lw == 0.0 {
                    continue;
                }
                let angle = (u.dot(&w) / (lu * lw)).clamp(-1.0, 1.0).acos();
                acc += self.face_normal(f) * angle;
            }
        }
        let l = acc.norm();
        if l > 0.0 {
            acc /= l;
        }
        acc
    }

    /// The pseudo-normal at a closest point (module docs) and, through `feature`, where it
    /// lies: `Some(corner)` for a vertex, `Err((a, b))` for an edge, `None` for the face.
    fn pseudo_normal(&self, c: &ClosestPoint) -> (Vector3<f64>, FeatureAt) {
        let f = c.surface_point.face;
        let b = c.surface_point.bary;
        let corners = self.mesh.faces()[f as usize];
        let zeros = [b[0] == 0.0, b[1] == 0.0, b[2] == 0.0];
        match zeros.iter().filter(|z| **z).count() {
            0 => (self.face_normal(f), FeatureAt::Face(f)),
            1 => {
                let k = zeros.iter().position(|z| *z).unwrap_or(0);
                let (p, q) = (corners[(k + 1) % 3], corners[(k + 2) % 3]);
                (self.edge_normal(p, q), FeatureAt::Edge(p, q))
            }
            _ => {
                let k = (0..3).max_by(|&i, &j| b[i].total_cmp(&b[j])).unwrap_or(0);
                let v = corners[k];
                (self.vertex_normal(v), FeatureAt::Vertex(v))
            }
        }
    }

    /// The feature and pseudo-normal at a closest point. An edge is named by its index in
    /// `topology().edges()` (the topology is built on first use).
    pub fn feature_and_normal(&self, c: &ClosestPoint) -> (SurfaceFeature, Vector3<f64>) {
        let (n, at) = self.pseudo_normal(c);
        let feature = match at {
            FeatureAt::Face(f) => SurfaceFeature::Face(f),
            FeatureAt::Vertex(v) => SurfaceFeature::Vertex(v),
            FeatureAt::Edge(p, q) => {
                let e = self.mesh.topology().find_edge(p, q).unwrap_or(u32::MAX);
                SurfaceFeature::Edge(e)
            }
        };
        (feature, n)
    }

    /// Signed closest point to `p` (`None` only for a mesh without faces).
    pub fn query(&self, p: &Point3<f64>) -> Option<SignedClosest> {
        let c = self.mesh.bvh().closest_point(p)?;
        let (feature, n) = self.feature_and_normal(&c);
        Some(SignedClosest {
            closest: c,
            feature,
            signed_distance: signed(p, &c, &n),
        })
    }

    /// Signed distance of `p` given its closest point `c` (no topology needed).
    fn signed_distance(&self, p: &Point3<f64>, c: &ClosestPoint) -> f64 {
        let (n, _) = self.pseudo_normal(c);
        signed(p, c, &n)
    }

    /// Signed distances of many points, in parallel (NaN for a mesh without faces).
    pub fn signed_distances(&self, points: &[Point3<f64>]) -> Vec<f64> {
        distances_with(self.mesh, points, |p, c| self.signed_distance(p, &c))
    }
}

/// Where a closest point lies, with vertex indices (no edge table needed).
#[derive(Clone, Copy)]
enum FeatureAt {
    Face(u32),
    Edge(u32, u32),
    Vertex(u32),
}

/// `sign((p − c) · n) · |p − c|`, the distance positive when `(p − c) · n ≥ 0`.
fn signed(p: &Point3<f64>, c: &ClosestPoint, n: &Vector3<f64>) -> f64 {
    let s = (p - c.position).dot(n);
    if s < 0.0 {
        -c.distance
    } else {
        c.distance
    }
}

/// Faces around each vertex as compressed rows (`offsets`, `faces`), a face once per corner,
/// ascending.
fn vertex_face_table(mesh: &TriMesh) -> (Vec<u32>, Vec<u32>) {
    let n = mesh.vertex_count();
    let mut offsets = vec![0u32; n + 1];
    for t in mesh.faces() {
        for &v in t {
            offsets[v as usize + 1] += 1;
        }
    }
    for i in 0..n {
        offsets[i + 1] += offsets[i];
    }
    let mut fill: Vec<u32> = offsets[..n].to_vec();
    let mut faces = vec![0u32; offsets[n] as usize];
    for (f, t) in mesh.faces().iter().enumerate() {
        for &v in t {
            let slot = &mut fill[v as usize];
            faces[*slot as usize] = f as u32;
            *slot += 1;
        }
    }
    (offsets, faces)
}

/// Unsigned distances from `points` to `mesh`'s surface, in parallel (NaN for no faces).
pub fn unsigned_distances(mesh: &TriMesh, points: &[Point3<f64>]) -> Vec<f64> {
    distances_with(mesh, points, |_, c| c.distance)
}

/// Parallel closest-point driver. Queries are visited in Morton (Z-curve) order of their
/// positions so consecutive queries touch the same BVH nodes (cache reuse on large meshes)
/// and each can start from its predecessor's face ([`gnathos_mesh::Bvh::closest_point_from`]:
/// same distances bit for bit); results are written back in input order.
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
            // Each query starts from the face its Morton predecessor (in this chunk) landed
            // on: usually at or next to the answer, it bounds the search from the root.
            let mut hint = None;
            for (o, &i) in out.iter_mut().zip(idx) {
                let p = &points[i as usize];
                if let Some(c) = bvh.closest_point_from(p, hint) {
                    hint = Some(c.surface_point.face);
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

/// The percentiles `ps` (ascending, 0–100) of `values`, exactly as [`percentile`] of the
/// sorted values, by selection instead of a full sort (O(n) per percentile). Reorders
/// `values`; 0 for an empty slice.
fn percentiles_unsorted<const N: usize>(values: &mut [f64], ps: &[f64; N]) -> [f64; N] {
    let n = values.len();
    let mut out = [0.0; N];
    if n == 0 {
        return out;
    }
    // The order statistics each percentile needs: ranks ⌊h⌋ and ⌊h⌋ + 1 (clamped).
    let mut ranks: Vec<usize> = Vec::with_capacity(2 * N);
    for &p in ps {
        let h = (n - 1) as f64 * p.clamp(0.0, 100.0) / 100.0;
        let lo = h.floor() as usize;
        ranks.push(lo);
        ranks.push((lo + 1).min(n - 1));
    }
    ranks.sort_unstable();
    ranks.dedup();
    let mut stat = vec![0.0; ranks.len()];
    let mut start = 0;
    for (i, &r) in ranks.iter().enumerate() {
        let (_, x, _) = values[start..].select_nth_unstable_by(r - start, f64::total_cmp);
        stat[i] = *x;
        start = r;
    }
    let at = |r: usize| stat[ranks.binary_search(&r).unwrap_or(0)];
    for (o, &p) in out.iter_mut().zip(ps) {
        let h = (n - 1) as f64 * p.clamp(0.0, 100.0) / 100.0;
        let lo = h.floor() as usize;
        let hi = (lo + 1).min(n - 1);
        *o = at(lo) + (h - lo as f64) * (at(hi) - at(lo));
    }
    out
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
        let max = abs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let pct = percentiles_unsorted(&mut abs, &[50.0, 90.0, 95.0]);
        Self {
            count: n,
            mean,
            sd: var.sqrt(),
            rms: (sum2 / nf).sqrt(),
            max,
            signed_mean: sum_signed / nf,
            signed_min: smin,
            signed_max: smax,
            p50: pct[0],
            p90: pct[1],
            p95: pct[2],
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
