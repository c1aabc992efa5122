//! Bounding-volume hierarchy over triangles for exact closest-point queries.
//!
//! Built top-down with binned surface-area-heuristic splits (16 bins, Wald 2007), falling
//! back to a median split when SAH cannot separate the centroids; leaves hold up to
//! [`LEAF_SIZE`] triangles, stored contiguously in leaf order. Queries walk the tree
//! depth-first, nearer child first, and prune any box farther than the best hit so far.
//! The point–triangle test is Ericson's region classification (*Real-Time Collision
//! Detection*, §5.1.5) with an edge fallback for zero-area triangles, so degenerate
//! faces never produce NaN.

use nalgebra::Point3;

use crate::mesh::TriMesh;
use crate::surface_point::SurfacePoint;

/// Maximum triangles per leaf.
pub const LEAF_SIZE: usize = 4;
const BINS: usize = 16;
/// Below this depth splits are SAH; deeper ones are median splits, so the depth stays
/// under `SAH_MAX_DEPTH + log2(faces)`, well inside the query stack.
const SAH_MAX_DEPTH: usize = 64;
const QUERY_STACK: usize = 128;

/// 32 bytes: two nodes per cache line. Bounds are stored in `f32`, rounded outward, so a
/// box always contains its triangles and box distances stay valid lower bounds.
#[derive(Debug, Clone, Copy)]
struct Node {
    min: [f32; 3],
    max: [f32; 3],
    /// Leaf: first triangle; inner: index of the left child (right = left + 1).
    start: u32,
    /// Triangles in a leaf; 0 for an inner node.
    count: u32,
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
#[derive(Debug, Clone)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Triangle corners in leaf order.
    tris: Vec<[[f64; 3]; 3]>,
    /// Mesh face index of each entry in `tris`.
    face_of: Vec<u32>,
}

#[inline]
fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
#[inline]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[derive(Clone, Copy)]
struct Bounds {
    min: [f64; 3],
    max: [f64; 3],
}

impl Bounds {
    const EMPTY: Bounds = Bounds {
        min: [f64::INFINITY; 3],
        max: [f64::NEG_INFINITY; 3],
    };
    fn grow(&mut self, p: [f64; 3]) {
        for k in 0..3 {
            self.min[k] = self.min[k].min(p[k]);
            self.max[k] = self.max[k].max(p[k]);
        }
    }
    fn merge(&mut self, o: &Bounds) {
        for k in 0..3 {
            self.min[k] = self.min[k].min(o.min[k]);
            self.max[k] = self.max[k].max(o.max[k]);
        }
    }
    fn half_area(&self) -> f64 {
        let e = sub(self.max, self.min);
        if e[0] < 0.0 {
            return 0.0;
        }
        e[0] * e[1] + e[1] * e[2] + e[2] * e[0]
    }
}

impl Bvh {
    /// Builds the hierarchy for `mesh`'s triangles.
    pub fn build(mesh: &TriMesh) -> Self {
        let n = mesh.face_count();
        let corners: Vec<[[f64; 3]; 3]> = (0..n)
            .map(|f| mesh.triangle(f).map(|p| [p.x, p.y, p.z]))
            .collect();
        let centroids: Vec<[f64; 3]> = corners
            .iter()
            .map(|t| {
                [
                    (t[0][0] + t[1][0] + t[2][0]) / 3.0,
                    (t[0][1] + t[1][1] + t[2][1]) / 3.0,
                    (t[0][2] + t[1][2] + t[2][2]) / 3.0,
                ]
            })
            .collect();
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut nodes = Vec::with_capacity(2 * n / LEAF_SIZE + 1);
        if n > 0 {
            nodes.push(Node {
                min: [0.0; 3],
                max: [0.0; 3],
                start: 0,
                count: 0,
            });
            // Explicit stack: (node index, range start, range end).
            let mut stack = vec![(0usize, 0usize, n, 0usize)];
            while let Some((ni, lo, hi, depth)) = stack.pop() {
                let mut b = Bounds::EMPTY;
                let mut cb = Bounds::EMPTY;
                for &f in &order[lo..hi] {
                    for c in corners[f as usize] {
                        b.grow(c);
                    }
                    cb.grow(centroids[f as usize]);
                }
                nodes[ni].min = b.min.map(round_down);
                nodes[ni].max = b.max.map(round_up);
                let count = hi - lo;
                let split = if count <= LEAF_SIZE {
                    None
                } else {
                    Some(
                        split_range(
                            &mut order[lo..hi],
                            &corners,
                            &centroids,
                            &cb,
                            depth >= SAH_MAX_DEPTH,
                        ) + lo,
                    )
                };
                match split {
                    None => {
                        nodes[ni].start = lo as u32;
                        nodes[ni].count = count as u32;
                    }
                    Some(mid) => {
                        let left = nodes.len();
                        nodes.push(nodes[ni]);
                        nodes.push(nodes[ni]);
                        nodes[ni].start = left as u32;
                        nodes[ni].count = 0;
                        stack.push((left + 1, mid, hi, depth + 1));
                        stack.push((left, lo, mid, depth + 1));
                    }
                }
            }
        }
        let tris = order.iter().map(|&f| corners[f as usize]).collect();
        Self {
            nodes,
            tris,
            face_of: order,
        }
    }

    /// Number of nodes (for diagnostics and benchmarks).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The closest point on the surface to `p`, or `None` for a mesh without faces.
    pub fn closest_point(&self, p: &Point3<f64>) -> Option<ClosestPoint> {
        self.closest_point_within(p, f64::INFINITY)
    }

    /// The closest point no farther than `max_distance` from `p`, if there is one.
    ///
    /// A finite bound prunes the search early; it is the fast path for distance maps
    /// where only near hits matter.
    pub fn closest_point_within(&self, p: &Point3<f64>, max_distance: f64) -> Option<ClosestPoint> {
        if self.nodes.is_empty() {
            return None;
        }
        let q = [p.x, p.y, p.z];
        let mut best_d2 = if max_distance.is_finite() {
            max_distance * max_distance
        } else {
            f64::INFINITY
        };
        let mut best: Option<(usize, [f64; 3], [f64; 3])> = None;
        let mut stack: [u32; QUERY_STACK] = [0; QUERY_STACK];
        let mut sp = 1usize;
        stack[0] = 0;
        while sp > 0 {
            sp -= 1;
            let node = &self.nodes[stack[sp] as usize];
            if box_distance2(node, q) > best_d2 {
                continue;
            }
            if node.count > 0 {
                let s = node.start as usize;
                for i in s..s + node.count as usize {
                    let (cp, bary) = closest_on_triangle(q, &self.tris[i]);
                    let d = sub(cp, q);
                    let d2 = dot(d, d);
                    if d2 < best_d2 || (best.is_none() && d2 <= best_d2) {
                        best_d2 = d2;
                        best = Some((i, cp, bary));
                    }
                }
            } else {
                let l = node.start as usize;
                let (dl, dr) = (
                    box_distance2(&self.nodes[l], q),
                    box_distance2(&self.nodes[l + 1], q),
                );
                let (near, far, dfar) = if dl <= dr {
                    (l, l + 1, dr)
                } else {
                    (l + 1, l, dl)
                };
                // Depth < SAH_MAX_DEPTH + 32 (see `build`), and the stack holds at most one
                // entry per level plus one: this guard can only fire on > 2^32 faces.
                if sp + 2 > stack.len() {
                    return self.closest_point_linear(p, max_distance);
                }
                if dfar <= best_d2 {
                    stack[sp] = far as u32;
                    sp += 1;
                }
                stack[sp] = near as u32;
                sp += 1;
            }
        }
        best.map(|(i, cp, bary)| ClosestPoint {
            surface_point: SurfacePoint {
                face: self.face_of[i],
                bary,
            },
            position: Point3::new(cp[0], cp[1], cp[2]),
            distance: best_d2.sqrt(),
        })
    }

    /// Brute force over every triangle: the reference the BVH is tested against.
    pub fn closest_point_linear(&self, p: &Point3<f64>, max_distance: f64) -> Option<ClosestPoint> {
        let q = [p.x, p.y, p.z];
        let limit = max_distance * max_distance;
        let mut best: Option<(f64, usize, [f64; 3], [f64; 3])> = None;
        for (i, t) in self.tris.iter().enumerate() {
            let (cp, bary) = closest_on_triangle(q, t);
            let d = sub(cp, q);
            let d2 = dot(d, d);
            if d2 <= limit && best.is_none_or(|b| d2 < b.0) {
                best = Some((d2, i, cp, bary));
            }
        }
        best.map(|(d2, i, cp, bary)| ClosestPoint {
            surface_point: SurfacePoint {
                face: self.face_of[i],
                bary,
            },
            position: Point3::new(cp[0], cp[1], cp[2]),
            distance: d2.sqrt(),
        })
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

#[inline]
fn box_distance2(n: &Node, q: [f64; 3]) -> f64 {
    let mut d2 = 0.0;
    for k in 0..3 {
        let d = (n.min[k] as f64 - q[k])
            .max(0.0)
            .max(q[k] - n.max[k] as f64);
        d2 += d * d;
    }
    d2
}

/// Partitions `order` and returns the split position (1..len-1).
fn split_range(
    order: &mut [u32],
    corners: &[[[f64; 3]; 3]],
    centroids: &[[f64; 3]],
    cb: &Bounds,
    median_only: bool,
) -> usize {
    let ext = sub(cb.max, cb.min);
    let axis = if ext[0] >= ext[1] && ext[0] >= ext[2] {
        0
    } else if ext[1] >= ext[2] {
        1
    } else {
        2
    };
    let n = order.len();
    if ext[axis] > 0.0 && !median_only {
        let scale = BINS as f64 / ext[axis];
        let bin_of = |f: u32| {
            (((centroids[f as usize][axis] - cb.min[axis]) * scale) as usize).min(BINS - 1)
        };
        let mut bins = [Bounds::EMPTY; BINS];
        let mut counts = [0usize; BINS];
        for &f in order.iter() {
            let b = bin_of(f);
            counts[b] += 1;
            for c in corners[f as usize] {
                bins[b].grow(c);
            }
        }
        // Sweep: cost of splitting after bin i.
        let mut left_area = [0.0; BINS];
        let mut left_count = [0usize; BINS];
        let mut acc = Bounds::EMPTY;
        let mut cnt = 0;
        for i in 0..BINS {
            acc.merge(&bins[i]);
            cnt += counts[i];
            left_area[i] = acc.half_area();
            left_count[i] = cnt;
        }
        let mut best = (f64::INFINITY, usize::MAX);
        let mut acc = Bounds::EMPTY;
        let mut cnt = 0;
        for i in (1..BINS).rev() {
            acc.merge(&bins[i]);
            cnt += counts[i];
            let lc = left_count[i - 1];
            if lc == 0 || cnt == 0 {
                continue;
            }
            let cost = left_area[i - 1] * lc as f64 + acc.half_area() * cnt as f64;
            if cost < best.0 {
                best = (cost, i);
            }
        }
        if best.1 != usize::MAX {
            let split_bin = best.1;
            let mut i = 0;
            let mut j = n;
            while i < j {
                if bin_of(order[i]) < split_bin {
                    i += 1;
                } else {
                    j -= 1;
                    order.swap(i, j);
                }
            }
            if i > 0 && i < n {
                return i;
            }
        }
    }
    // Median split (also covers coincident centroids).
    let mid = n / 2;
    order.select_nth_unstable_by(mid, |&a, &b| {
        centroids[a as usize][axis].total_cmp(&centroids[b as usize][axis])
    });
    mid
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
