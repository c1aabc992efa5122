//! Bounding-volume hierarchy over triangles for exact closest-point queries.
//!
//! **Layout.** A 4-wide tree (each inner node holds the boxes of up to four children in
//! structure-of-arrays `f32`, one 128-byte node per two cache lines) whose leaves are
//! *packets* of up to [`LEAF_SIZE`] triangles (plane and enclosing disc per triangle,
//! `f32` structure-of-arrays, 144 bytes); the exact corners are read from the mesh's own
//! positions, shared with it rather than copied. The `f32`
//! coordinates are relative to the centre of the mesh's bounding box and scaled by a power
//! of two (exact in `f64`), so the culling keeps its precision far from the origin. Boxes
//! are rounded outward, so a box always contains its triangles.
//!
//! **Build.** Linear-BVH style (Lauterbach et al. 2009, Karras 2012): faces sorted by the
//! 63-bit Morton code of their centroid (ties by face index), ranges split where the highest
//! differing code bit changes (at the middle when all codes are equal), two binary splits
//! per 4-wide node. Large ranges are built in parallel (rayon); the tree does not depend on
//! the number of threads. O(n log n) for the sort, O(n) for the rest; cheaper than a
//! surface-area-heuristic build by about 2× here, at ~10 % more work per query (measured on
//! 2M-face spheres, docs/performance.md) — comparisons build two trees for one query each.
//!
//! **Query.** Depth-first, nearest box first, pruning boxes farther than the best hit so
//! far. In a leaf, each triangle gets a cheap `f32` lower bound of its distance: with `h`
//! the query's height above the triangle's plane and `w` its in-plane offset from the centre
//! of the triangle's smallest enclosing circle (radius `r`), no point of the triangle is
//! nearer than `√(h² + max(|w| − r, 0)²)`. A triangle is skipped when that bound exceeds the
//! best exact distance so far by more than a margin of `2⁻¹⁷ · (|query − centre| + mesh
//! radius)` — over a hundred times the `f32` rounding of every step (plane and circle are
//! computed in `f64` and rounded; the radius is rounded up). Every triangle that survives is
//! measured exactly in `f64` from the mesh's own positions with Ericson's region
//! classification (*Real-Time Collision Detection*, §5.1.5, with an edge fallback for
//! zero-area triangles, so degenerate faces never produce NaN). The results are therefore
//! those of a brute-force search over every triangle with the same `f64` test
//! ([`Bvh::closest_point_linear`]): the same distance, bit for bit (on ties between faces
//! at exactly the same distance, the face reported may differ).
//!
//! Queries more than `10⁴` mesh radii from the mesh, and meshes whose coordinates `f32`
//! cannot hold, fall back to the brute-force search.

use std::fmt;
use std::sync::Arc;

use nalgebra::Point3;
use rayon::prelude::*;

use crate::mesh::TriMesh;
use crate::surface_point::SurfacePoint;

/// Maximum triangles per leaf packet.
pub const LEAF_SIZE: usize = 4;
/// Query stack entries kept on the machine stack; deeper traversals spill to the heap.
const INLINE_STACK: usize = 64;
/// Ranges with at least this many faces build their children in parallel.
const PARALLEL_MIN: usize = 1 << 14;
/// Culling margin relative to (|query − centre| + mesh radius); see the module docs.
const MARGIN_REL: f64 = 1.0 / 131072.0;
/// Queries farther than this many (scaled) mesh radii use the brute-force search.
const FAR_QUERY: f64 = 1e4;
const EMPTY: u32 = u32::MAX;
const LEAF_BIT: u32 = 1 << 31;

/// Four child boxes, structure of arrays: `min[axis][child]`.
#[derive(Clone, Copy)]
#[repr(C, align(64))]
struct Node4 {
    min: [[f32; 4]; 3],
    max: [[f32; 4]; 3],
    /// Inner node index, `LEAF_BIT | packet << 2 | (count − 1)`, or `EMPTY`.
    child: [u32; 4],
}

impl Node4 {
    const EMPTY: Node4 = Node4 {
        min: [[0.0; 4]; 3],
        max: [[0.0; 4]; 3],
        child: [EMPTY; 4],
    };
}

/// Up to four triangles, structure of arrays (`n[axis][lane]`): each triangle's unit
/// normal `n` and plane offset `d` (`n·x = d` on the triangle; `n = 0`, `d = 0` when it is
/// degenerate) and a disc in that plane holding it (centre `c`, radius `r`: the smallest
/// enclosing circle, rounded up). Unused lanes repeat the last triangle.
#[derive(Clone, Copy)]
#[repr(C, align(16))]
struct Packet {
    n: [[f32; 4]; 3],
    d: [f32; 4],
    c: [[f32; 4]; 3],
    r: [f32; 4],
    face: [u32; 4],
}

/// The answer to a closest-point query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosestPoint {
    /// Where on the surface (face and barycentric weights).
    pub surface_point: SurfacePoint,
    /// The closest point's coordinates.
    pub position: Point3<f64>,
    /// Euclidean distance from the query point.
    pub distance: f64,
}

/// A BVH over a mesh's triangles (see the module docs).
#[derive(Clone)]
pub struct Bvh {
    nodes: Vec<Node4>,
    packets: Vec<Packet>,
    /// Root reference (a node or a leaf), `EMPTY` without faces.
    root: u32,
    /// False when the mesh's coordinates do not fit the `f32` tree: queries are brute force.
    tree: bool,
    positions: Arc<Vec<Point3<f64>>>,
    faces: Arc<Vec<[u32; 3]>>,
    center: [f64; 3],
    /// Power of two ≥ the mesh radius: `f32` coordinates are `(x − center) / scale`.
    scale: f64,
    /// Largest distance of a vertex from `center`.
    radius: f64,
}

impl fmt::Debug for Bvh {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Bvh")
            .field("faces", &self.faces.len())
            .field("nodes", &self.nodes.len())
            .field("packets", &self.packets.len())
            .field("center", &self.center)
            .field("radius", &self.radius)
            .finish()
    }
}

#[inline]
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Per-face build record: `f32` box (rounded outward) and centroid, in scaled coordinates.
#[derive(Clone, Copy)]
struct Rec {
    lo: [f32; 3],
    hi: [f32; 3],
    centroid: [f32; 3],
    face: u32,
    code: u64,
}

#[derive(Clone, Copy)]
struct Box32 {
    lo: [f32; 3],
    hi: [f32; 3],
}

impl Box32 {
    const EMPTY: Box32 = Box32 {
        lo: [f32::INFINITY; 3],
        hi: [f32::NEG_INFINITY; 3],
    };
    #[inline]
    fn grow(&mut self, lo: &[f32; 3], hi: &[f32; 3]) {
        for k in 0..3 {
            self.lo[k] = self.lo[k].min(lo[k]);
            self.hi[k] = self.hi[k].max(hi[k]);
        }
    }
}

/// Nodes and packets of one (sub)tree under construction.
#[derive(Default)]
struct Built {
    nodes: Vec<Node4>,
    packets: Vec<Packet>,
}

impl Built {
    /// Appends `other`, shifting its references; returns `other_root` shifted.
    fn append(&mut self, other: Built, other_root: u32) -> u32 {
        let (dn, dp) = (self.nodes.len() as u32, self.packets.len() as u32);
        let shift = |r: u32| {
            if r == EMPTY {
                r
            } else if r & LEAF_BIT != 0 {
                r + (dp << 2)
            } else {
                r + dn
            }
        };
        self.nodes.extend(other.nodes.into_iter().map(|mut n| {
            n.child = n.child.map(shift);
            n
        }));
        self.packets.extend(other.packets);
        shift(other_root)
    }
}

/// What the build reads: scaled `f32` corners of every face.
struct Ctx<'a> {
    positions: &'a [Point3<f64>],
    faces: &'a [[u32; 3]],
    center: [f64; 3],
    inv_scale: f64,
}

impl Ctx<'_> {
    fn corner(&self, v: u32) -> [f64; 3] {
        let p = self.positions[v as usize];
        [
            (p.x - self.center[0]) * self.inv_scale,
            (p.y - self.center[1]) * self.inv_scale,
            (p.z - self.center[2]) * self.inv_scale,
        ]
    }

    fn record(&self, f: usize) -> Rec {
        let t = self.faces[f].map(|v| self.corner(v));
        let mut lo = [0f32; 3];
        let mut hi = [0f32; 3];
        let mut centroid = [0f32; 3];
        for k in 0..3 {
            lo[k] = round_down(t[0][k].min(t[1][k]).min(t[2][k]));
            hi[k] = round_up(t[0][k].max(t[1][k]).max(t[2][k]));
            centroid[k] = ((t[0][k] + t[1][k] + t[2][k]) / 3.0) as f32;
        }
        Rec {
            lo,
            hi,
            centroid,
            face: f as u32,
            code: 0,
        }
    }

    fn packet(&self, recs: &[Rec]) -> Packet {
        let mut p = Packet {
            n: [[0.0; 4]; 3],
            d: [0.0; 4],
            c: [[0.0; 4]; 3],
            r: [0.0; 4],
            face: [EMPTY; 4],
        };
        for lane in 0..4 {
            let rec = &recs[lane.min(recs.len() - 1)];
            let t = self.faces[rec.face as usize].map(|v| self.corner(v));
            let (n, d) = unit_plane(&t);
            let center = enclosing_center(&t);
            let c32 = center.map(|x| x as f32);
            // The radius about the rounded centre, rounded up: the disc holds the triangle.
            let c64 = c32.map(|x| x as f64);
            let r = t
                .iter()
                .map(|v| dot(sub(*v, c64), sub(*v, c64)).sqrt())
                .fold(0.0, f64::max);
            for k in 0..3 {
                p.n[k][lane] = n[k] as f32;
                p.c[k][lane] = c32[k];
            }
            p.d[lane] = d as f32;
            p.r[lane] = round_up(r * (1.0 + 1e-6));
            if lane < recs.len() {
                p.face[lane] = rec.face;
            }
        }
        p
    }

    /// Builds the subtree over `recs`; returns its root reference and box.
    fn build(&self, recs: &[Rec], out: &mut Built) -> (u32, Box32) {
        if recs.len() <= LEAF_SIZE {
            let mut bounds = Box32::EMPTY;
            for r in recs.iter() {
                bounds.grow(&r.lo, &r.hi);
            }
            let id = out.packets.len() as u32;
            out.packets.push(self.packet(recs));
            return (LEAF_BIT | id << 2 | (recs.len() as u32 - 1), bounds);
        }
        // Up to four groups by repeatedly splitting the largest group that is too big.
        let mut groups: Vec<(usize, usize)> = vec![(0, recs.len())];
        while groups.len() < 4 {
            let Some((gi, _)) = groups
                .iter()
                .enumerate()
                .filter(|(_, g)| g.1 - g.0 > LEAF_SIZE)
                .max_by_key(|(i, g)| (g.1 - g.0, std::cmp::Reverse(*i)))
            else {
                break;
            };
            let (lo, hi) = groups[gi];
            let mid = lo + split_morton(&recs[lo..hi]);
            groups[gi] = (lo, mid);
            groups.insert(gi + 1, (mid, hi));
        }
        let slot = out.nodes.len();
        out.nodes.push(Node4::EMPTY);
        let mut kids: Vec<(u32, Box32)> = Vec::with_capacity(4);
        if recs.len() >= PARALLEL_MIN {
            let subs: Vec<(Built, u32, Box32)> = groups
                .par_iter()
                .map(|&(lo, hi)| {
                    let mut b = Built::default();
                    let (r, bx) = self.build(&recs[lo..hi], &mut b);
                    (b, r, bx)
                })
                .collect();
            for (b, r, bx) in subs {
                let r = out.append(b, r);
                kids.push((r, bx));
            }
        } else {
            for &(lo, hi) in &groups {
                kids.push(self.build(&recs[lo..hi], out));
            }
        }
        let mut bounds = Box32::EMPTY;
        let node = &mut out.nodes[slot];
        for (i, (r, bx)) in kids.into_iter().enumerate() {
            bounds.grow(&bx.lo, &bx.hi);
            node.child[i] = r;
            for k in 0..3 {
                node.min[k][i] = bx.lo[k];
                node.max[k][i] = bx.hi[k];
            }
        }
        (slot as u32, bounds)
    }
}

impl Bvh {
    /// Builds the hierarchy for `mesh`'s triangles.
    pub fn build(mesh: &TriMesh) -> Self {
        let positions = mesh.shared_positions();
        let faces = mesh.shared_faces();
        let (center, radius) = match mesh.bounding_box() {
            Some(b) => {
                let c = [
                    0.5 * (b.min[0] + b.max[0]),
                    0.5 * (b.min[1] + b.max[1]),
                    0.5 * (b.min[2] + b.max[2]),
                ];
                let r2 = positions
                    .par_iter()
                    .map(|p| {
                        let d = sub([p.x, p.y, p.z], c);
                        dot(d, d)
                    })
                    .reduce(|| 0.0, f64::max);
                (c, r2.sqrt())
            }
            None => ([0.0; 3], 0.0),
        };
        // A power of two: scaling is exact, so f32 rounding is the only error.
        let scale = if radius > 0.0 && radius.is_finite() {
            2f64.powi(radius.log2().ceil() as i32)
        } else {
            1.0
        };
        let tree = radius.is_finite()
            && scale.is_finite()
            && scale > 0.0
            && (1.0 / scale).is_finite()
            && faces.len() < (1 << 29);
        let mut bvh = Bvh {
            nodes: Vec::new(),
            packets: Vec::new(),
            root: EMPTY,
            tree,
            positions: Arc::clone(&positions),
            faces: Arc::clone(&faces),
            center,
            scale,
            radius,
        };
        if faces.is_empty() {
            return bvh;
        }
        bvh.root = 0;
        if !tree {
            return bvh;
        }
        let ctx = Ctx {
            positions: &positions,
            faces: &faces,
            center,
            inv_scale: 1.0 / scale,
        };
        let mut recs: Vec<Rec> = (0..faces.len())
            .into_par_iter()
            .map(|f| ctx.record(f))
            .collect();
        let mut out = Built {
            nodes: Vec::with_capacity(faces.len() / 10 + 1),
            packets: Vec::with_capacity(faces.len() / 3 + 1),
        };
        let cb = recs
            .par_iter()
            .fold(
                || Box32::EMPTY,
                |mut b, r| {
                    b.grow(&r.centroid, &r.centroid);
                    b
                },
            )
            .reduce(
                || Box32::EMPTY,
                |mut a, b| {
                    a.grow(&b.lo, &b.hi);
                    a
                },
            );
        recs.par_iter_mut()
            .for_each(|r| r.code = morton(&cb, r.centroid));
        recs.par_sort_unstable_by_key(|r| (r.code, r.face));
        let (root, _) = ctx.build(&recs, &mut out);
        out.nodes.shrink_to_fit();
        out.packets.shrink_to_fit();
        bvh.nodes = out.nodes;
        bvh.packets = out.packets;
        bvh.root = root;
        bvh
    }

    /// Number of inner nodes (for diagnostics and benchmarks).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bytes held by the tree itself (nodes and packets; the positions and faces are the
    /// mesh's, shared).
    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node4>()
            + self.packets.len() * std::mem::size_of::<Packet>()
    }

    /// The closest point on the surface to `p`, or `None` for a mesh without faces.
    pub fn closest_point(&self, p: &Point3<f64>) -> Option<ClosestPoint> {
        self.closest_point_within(p, f64::INFINITY)
    }

    #[inline]
    fn corners(&self, f: u32) -> [[f64; 3]; 3] {
        self.faces[f as usize].map(|v| {
            let p = self.positions[v as usize];
            [p.x, p.y, p.z]
        })
    }

    /// The closest point no farther than `max_distance` from `p`, if there is one.
    ///
    /// A finite bound prunes the search early; it is the fast path for distance maps
    /// where only near hits matter.
    pub fn closest_point_within(&self, p: &Point3<f64>, max_distance: f64) -> Option<ClosestPoint> {
        self.search(p, max_distance, None)
    }

    /// [`Bvh::closest_point`] started from a guess: the distance to face `hint` (e.g. the
    /// answer of a nearby query) bounds the search from the first node, so far fewer boxes
    /// survive the culling. The distance is the same, bit for bit, whatever the hint (an
    /// out-of-range hint is ignored); on exact ties the face reported may be the hint.
    pub fn closest_point_from(&self, p: &Point3<f64>, hint: Option<u32>) -> Option<ClosestPoint> {
        self.search(p, f64::INFINITY, hint)
    }

    fn search(
        &self,
        p: &Point3<f64>,
        max_distance: f64,
        hint: Option<u32>,
    ) -> Option<ClosestPoint> {
        if self.root == EMPTY {
            return None;
        }
        let q = [p.x, p.y, p.z];
        let rel = sub(q, self.center);
        let rel_norm = dot(rel, rel).sqrt();
        // `is_nan` too: a NaN query searches by brute force (and finds nothing).
        if !self.tree || rel_norm.is_nan() || rel_norm > FAR_QUERY * self.scale {
            return self.closest_point_linear(p, max_distance);
        }
        let inv = 1.0 / self.scale;
        let q32 = rel.map(|x| (x * inv) as f32);
        // Slack of every f32 comparison, in world units, then as a scaled squared threshold.
        let margin = MARGIN_REL * (rel_norm + self.radius);
        let threshold = |best_d2: f64| -> f32 {
            if best_d2.is_finite() {
                let t = (best_d2.sqrt() + margin) * inv;
                round_up(t * t)
            } else {
                f32::INFINITY
            }
        };
        let mut best_d2 = if max_distance.is_finite() {
            max_distance * max_distance
        } else {
            f64::INFINITY
        };
        let mut best: Option<(u32, [f64; 3], [f64; 3])> = None;
        // A hint is one of the triangles the brute force compares, so starting from it
        // only prunes what could not win (same culling argument as a triangle found first).
        if let Some(f) = hint.filter(|&f| (f as usize) < self.faces.len()) {
            let (cp, bary) = closest_on_triangle(q, &self.corners(f));
            let d = sub(cp, q);
            let d2 = dot(d, d);
            if d2 <= best_d2 {
                best_d2 = d2;
                best = Some((f, cp, bary));
            }
        }
        let mut thr = threshold(best_d2);
        let mut stack = Stack::new();
        stack.push((self.root, 0.0));
        while let Some((r, d2)) = stack.pop() {
            if d2 > thr {
                continue;
            }
            if r & LEAF_BIT != 0 {
                let pk = &self.packets[((r & !LEAF_BIT) >> 2) as usize];
                let lower = packet_lower_bounds(pk, q32);
                for lane in 0..=(r & 3) as usize {
                    if lower[lane] > thr {
                        continue;
                    }
                    let f = pk.face[lane];
                    let (cp, bary) = closest_on_triangle(q, &self.corners(f));
                    let d = sub(cp, q);
                    let d2 = dot(d, d);
                    if d2 < best_d2 || (best.is_none() && d2 <= best_d2) {
                        best_d2 = d2;
                        best = Some((f, cp, bary));
                        thr = threshold(best_d2);
                    }
                }
            } else {
                let node = &self.nodes[r as usize];
                let d = box_distances2(node, q32);
                let mut kids = [(0u32, 0f32); 4];
                let mut k = 0;
                for i in 0..4 {
                    if node.child[i] != EMPTY && d[i] <= thr {
                        // Insertion sort, farthest first, so the nearest is popped next.
                        let mut j = k;
                        while j > 0 && kids[j - 1].1 < d[i] {
                            kids[j] = kids[j - 1];
                            j -= 1;
                        }
                        kids[j] = (node.child[i], d[i]);
                        k += 1;
                    }
                }
                for &kid in &kids[..k] {
                    stack.push(kid);
                }
            }
        }
        best.map(|(face, cp, bary)| ClosestPoint {
            surface_point: SurfacePoint { face, bary },
            position: Point3::new(cp[0], cp[1], cp[2]),
            distance: best_d2.sqrt(),
        })
    }

    /// Brute force over every triangle, in face order: the reference the BVH is tested
    /// against (same `f64` test, so the same distances bit for bit).
    pub fn closest_point_linear(&self, p: &Point3<f64>, max_distance: f64) -> Option<ClosestPoint> {
        let q = [p.x, p.y, p.z];
        let limit = max_distance * max_distance;
        let mut best: Option<(f64, u32, [f64; 3], [f64; 3])> = None;
        for f in 0..self.faces.len() as u32 {
            let (cp, bary) = closest_on_triangle(q, &self.corners(f));
            let d = sub(cp, q);
            let d2 = dot(d, d);
            if d2 <= limit && best.is_none_or(|b| d2 < b.0) {
                best = Some((d2, f, cp, bary));
            }
        }
        best.map(|(d2, face, cp, bary)| ClosestPoint {
            surface_point: SurfacePoint { face, bary },
            position: Point3::new(cp[0], cp[1], cp[2]),
            distance: d2.sqrt(),
        })
    }
}

/// Traversal stack: (reference, squared box distance), inline up to [`INLINE_STACK`].
struct Stack {
    inline: [(u32, f32); INLINE_STACK],
    len: usize,
    spill: Vec<(u32, f32)>,
}

impl Stack {
    #[inline]
    fn new() -> Self {
        Stack {
            inline: [(0, 0.0); INLINE_STACK],
            len: 0,
            spill: Vec::new(),
        }
    }
    #[inline]
    fn push(&mut self, x: (u32, f32)) {
        if self.len < INLINE_STACK {
            self.inline[self.len] = x;
        } else {
            self.spill.push(x);
        }
        self.len += 1;
    }
    #[inline]
    fn pop(&mut self) -> Option<(u32, f32)> {
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        if self.len < INLINE_STACK {
            Some(self.inline[self.len])
        } else {
            self.spill.pop()
        }
    }
}

/// The largest `f32` not above `x`.
fn round_down(x: f64) -> f32 {
    let f = x as f32;
    if f as f64 > x {
        f.next_down()
    } else {
        f
    }
}

/// The smallest `f32` not below `x`.
fn round_up(x: f64) -> f32 {
    let f = x as f32;
    if (f as f64) < x {
        f.next_up()
    } else {
        f
    }
}

/// Four `f32` lanes. Written as plain per-lane arithmetic on a 16-byte array, which the
/// compiler turns into single SSE instructions (no `unsafe` intrinsics needed).
#[derive(Clone, Copy)]
#[repr(C, align(16))]
struct F4([f32; 4]);

impl F4 {
    #[inline(always)]
    fn splat(x: f32) -> F4 {
        F4([x; 4])
    }
    #[inline(always)]
    fn map2(self, o: F4, f: impl Fn(f32, f32) -> f32) -> F4 {
        F4([
            f(self.0[0], o.0[0]),
            f(self.0[1], o.0[1]),
            f(self.0[2], o.0[2]),
            f(self.0[3], o.0[3]),
        ])
    }
    #[inline(always)]
    fn add(self, o: F4) -> F4 {
        self.map2(o, |a, b| a + b)
    }
    #[inline(always)]
    fn sub(self, o: F4) -> F4 {
        self.map2(o, |a, b| a - b)
    }
    #[inline(always)]
    fn mul(self, o: F4) -> F4 {
        self.map2(o, |a, b| a * b)
    }
    #[inline(always)]
    fn max(self, o: F4) -> F4 {
        self.map2(o, |a, b| if a > b { a } else { b })
    }
    #[inline(always)]
    fn sqrt(self) -> F4 {
        F4(self.0.map(f32::sqrt))
    }
}

/// Squared distances from `q` to the four child boxes.
#[inline]
fn box_distances2(n: &Node4, q: [f32; 3]) -> [f32; 4] {
    let zero = F4::splat(0.0);
    let mut d2 = zero;
    for k in 0..3 {
        let qk = F4::splat(q[k]);
        let d = F4(n.min[k]).sub(qk).max(qk.sub(F4(n.max[k]))).max(zero);
        d2 = d2.add(d.mul(d));
    }
    d2.0
}

/// Unit normal and plane offset of a triangle (zero for a degenerate one).
fn unit_plane(t: &[[f64; 3]; 3]) -> ([f64; 3], f64) {
    let (ab, ac) = (sub(t[1], t[0]), sub(t[2], t[0]));
    let n = [
        ab[1] * ac[2] - ab[2] * ac[1],
        ab[2] * ac[0] - ab[0] * ac[2],
        ab[0] * ac[1] - ab[1] * ac[0],
    ];
    let len = dot(n, n).sqrt();
    if len > 0.0 && len.is_finite() {
        let n = n.map(|x| x / len);
        (n, dot(n, t[0]))
    } else {
        ([0.0; 3], 0.0)
    }
}

/// Centre of the smallest circle holding a triangle: the midpoint of the longest edge when
/// the triangle is right, obtuse or degenerate, else the circumcentre.
fn enclosing_center(t: &[[f64; 3]; 3]) -> [f64; 3] {
    let [a, b, c] = *t;
    let mid = |p: [f64; 3], q: [f64; 3]| {
        [
            0.5 * (p[0] + q[0]),
            0.5 * (p[1] + q[1]),
            0.5 * (p[2] + q[2]),
        ]
    };
    if dot(sub(b, a), sub(c, a)) <= 0.0 {
        return mid(b, c);
    }
    if dot(sub(a, b), sub(c, b)) <= 0.0 {
        return mid(a, c);
    }
    if dot(sub(a, c), sub(b, c)) <= 0.0 {
        return mid(a, b);
    }
    // Acute: circumcentre a + (|ac|² (n × ab) + |ab|² (ac × n)) / (2 |n|²), n = ab × ac.
    let (ab, ac) = (sub(b, a), sub(c, a));
    let cross = |u: [f64; 3], v: [f64; 3]| {
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    };
    let n = cross(ab, ac);
    let nn = dot(n, n);
    if !(nn > 0.0 && nn.is_finite()) {
        return mid(a, b);
    }
    let (u, v) = (cross(n, ab), cross(ac, n));
    let (lac, lab) = (dot(ac, ac), dot(ab, ab));
    let k = 0.5 / nn;
    [
        a[0] + k * (lac * u[0] + lab * v[0]),
        a[1] + k * (lac * u[1] + lab * v[1]),
        a[2] + k * (lac * u[2] + lab * v[2]),
    ]
}

/// Lane-wise lower bounds of the squared distances from `q` to the packet's triangles.
/// With `h` the height above the triangle's plane and `w` the in-plane offset from the
/// disc centre, every point of the triangle is at least `h² + max(|w| − r, 0)²` away.
/// Valid up to the `f32` rounding the query's margin covers (module docs); branch-free,
/// four lanes at a time.
#[inline]
fn packet_lower_bounds(pk: &Packet, q: [f32; 3]) -> [f32; 4] {
    let zero = F4::splat(0.0);
    let qv = [F4::splat(q[0]), F4::splat(q[1]), F4::splat(q[2])];
    let n = [F4(pk.n[0]), F4(pk.n[1]), F4(pk.n[2])];
    let h = n[0]
        .mul(qv[0])
        .add(n[1].mul(qv[1]))
        .add(n[2].mul(qv[2]))
        .sub(F4(pk.d));
    let mut w2 = zero;
    for k in 0..3 {
        let w = qv[k].sub(F4(pk.c[k])).sub(h.mul(n[k]));
        w2 = w2.add(w.mul(w));
    }
    let rho = w2.sqrt().sub(F4(pk.r)).max(zero);
    h.mul(h).add(rho.mul(rho)).0
}

/// 63-bit Morton code of `c` in the box `cb`.
fn morton(cb: &Box32, c: [f32; 3]) -> u64 {
    let spread = |mut x: u64| {
        x &= 0x1f_ffff;
        x = (x | x << 32) & 0x1f00000000ffff;
        x = (x | x << 16) & 0x1f0000ff0000ff;
        x = (x | x << 8) & 0x100f00f00f00f00f;
        x = (x | x << 4) & 0x10c30c30c30c30c3;
        (x | x << 2) & 0x1249249249249249
    };
    let mut code = 0;
    for k in 0..3 {
        let e = cb.hi[k] - cb.lo[k];
        let t = if e > 0.0 { (c[k] - cb.lo[k]) / e } else { 0.0 };
        let q = (t * 2097151.0).clamp(0.0, 2097151.0) as u64;
        code |= spread(q) << k;
    }
    code
}

/// Split of Morton-sorted records at the highest bit where the codes differ (the median
/// when they are all equal).
fn split_morton(recs: &[Rec]) -> usize {
    let (first, last) = (recs[0].code, recs[recs.len() - 1].code);
    if first == last {
        return recs.len() / 2;
    }
    let bit = 63 - (first ^ last).leading_zeros();
    let mask = 1u64 << bit;
    recs.partition_point(|r| r.code & mask == 0)
        .clamp(1, recs.len() - 1)
}

/// Closest point on segment `a`–`b` to `p`, with its parameter t (0 at a).
fn closest_on_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> ([f64; 3], f64) {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    let t = if l2 > 0.0 {
        (dot(sub(p, a), ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ([a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]], t)
}

/// Closest point on triangle `t` to `p` and its barycentric weights `[wa, wb, wc]`.
pub fn closest_on_triangle(p: [f64; 3], t: &[[f64; 3]; 3]) -> ([f64; 3], [f64; 3]) {
    let [a, b, c] = *t;
    let ab = sub(b, a);
    let ac = sub(c, a);
    let ap = sub(p, a);
    let d1 = dot(ab, ap);
    let d2 = dot(ac, ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, [1.0, 0.0, 0.0]);
    }
    let bp = sub(p, b);
    let d3 = dot(ab, bp);
    let d4 = dot(ac, bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, [0.0, 1.0, 0.0]);
    }
    let vc = d1 * d4 - d3 * d2;
    let ab2 = d1 - d3;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 && ab2 > 0.0 {
        let v = d1 / ab2;
        return (
            [a[0] + v * ab[0], a[1] + v * ab[1], a[2] + v * ab[2]],
            [1.0 - v, v, 0.0],
        );
    }
    let cp = sub(p, c);
    let d5 = dot(ab, cp);
    let d6 = dot(ac, cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, [0.0, 0.0, 1.0]);
    }
    let vb = d5 * d2 - d1 * d6;
    let ac2 = d2 - d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 && ac2 > 0.0 {
        let w = d2 / ac2;
        return (
            [a[0] + w * ac[0], a[1] + w * ac[1], a[2] + w * ac[2]],
            [1.0 - w, 0.0, w],
        );
    }
    let va = d3 * d6 - d5 * d4;
    let bc1 = d4 - d3;
    let bc2 = d5 - d6;
    if va <= 0.0 && bc1 >= 0.0 && bc2 >= 0.0 && bc1 + bc2 > 0.0 {
        let w = bc1 / (bc1 + bc2);
        let bc = sub(c, b);
        return (
            [b[0] + w * bc[0], b[1] + w * bc[1], b[2] + w * bc[2]],
            [0.0, 1.0 - w, w],
        );
    }
    let denom = va + vb + vc;
    if denom > 0.0 && va >= 0.0 && vb >= 0.0 && vc >= 0.0 {
        let v = vb / denom;
        let w = vc / denom;
        let u = 1.0 - v - w;
        return (
            [
                a[0] + ab[0] * v + ac[0] * w,
                a[1] + ab[1] * v + ac[1] * w,
                a[2] + ab[2] * v + ac[2] * w,
            ],
            [u, v, w],
        );
    }
    // Degenerate (zero-area) or numerically ambiguous triangle: best of the three edges.
    let (p_ab, t_ab) = closest_on_segment(p, a, b);
    let (p_bc, t_bc) = closest_on_segment(p, b, c);
    let (p_ca, t_ca) = closest_on_segment(p, c, a);
    let cands = [
        (p_ab, [1.0 - t_ab, t_ab, 0.0]),
        (p_bc, [0.0, 1.0 - t_bc, t_bc]),
        (p_ca, [t_ca, 0.0, 1.0 - t_ca]),
    ];
    let mut best = cands[0];
    let mut bd = f64::INFINITY;
    for cnd in cands {
        let d = sub(cnd.0, p);
        let d2 = dot(d, d);
        if d2 < bd {
            bd = d2;
            best = cnd;
        }
    }
    best
}
