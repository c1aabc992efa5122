//! The window-propagation engine behind [`super::ExactSolver`].
//!
//! ## Conventions
//!
//! Side `k` of face `f` runs from corner `k` to corner `(k + 1) % 3`; its *frame* puts
//! corner `k` at `(0, 0)`, corner `k + 1` at `(L, 0)` and the opposite corner
//! `(k + 2) % 3` at `(cx, cy)` with `cy ≥ 0`.
//!
//! A [`Window`] lives on side `side` of face `face` and is about to enter that face. It
//! carries an interval `[b0, b1] ⊂ [0, L]` of the side, the unfolded (pseudo-)source
//! `S = (sx, sy)` with `sy ≤ 0` (the side the window came from) and the distance `sigma`
//! at the source. Its distance function is `sigma + |S − x|` for every point `x` reached by
//! a straight ray from `S` through the interval.
//!
//! ```text
//!              C (cx, cy)
//!             / \
//!   child on /   \ child on
//!   A→C     /     \ C→B
//!          /       \
//!   A (0,0)---[b0,b1]---B (L,0)
//!               \   /
//!                \ /
//!                 S (sx, sy ≤ 0)
//! ```
//!
//! Every window is trimmed against the two vertices of its side: the part of the
//! interval where a path through an end vertex (`d(X) + |X − x|`, a real path) is no
//! longer is dropped. Along a side, `sigma + |S − x| − (d(X) + |X − x|)` is monotone, so the
//! kept part is one interval whose ends are closed-form roots. This is the Xin–Wang /
//! ICH vertex filter (safe: the dropped part carries no shortest path except through `X`,
//! and `X` then is a saddle or boundary pseudo-source with its own windows). Windows are
//! processed in order of their smallest distance (a Dijkstra-like wavefront), so a
//! pseudo-source's distance is final when it is emitted.
//!
//! A pseudo-source vertex `v` of an interior saddle (angle sum `Θ > 2π`) remembers the
//! angular position `φ` (in its unrolled fan, counter-clockwise) of the direction back
//! along the path that set its distance, and emits windows only for directions in
//! `[φ + π, φ + Θ − π]` (widened by 1e-6 rad): any other continuation makes an angle
//! below π on one side and is not a shortest path. When several shortest paths tie at
//! `v`, the cone of any one of them is enough (a continuation outside it is shortened
//! away, whichever path led to `v`). Boundary and non-manifold vertices emit everywhere.
//!
//! Vertex distances are only ever set to lengths of actual surface paths (when the ray to
//! a vertex misses an interval by rounding, the path bends at the nearest interval end),
//! so they are upper bounds that the propagation drives down to the exact value.

// `!(a > b)` is deliberate throughout: it is also true when a value is NaN, so a
// degenerate window is dropped instead of propagated.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use gnathos_mesh::TriMesh;

use super::queue::Queue;

/// `sqrt(x² + y²)` without libm's overflow-safe (and slow) `hypot`: distances here are
/// mesh-sized, far from overflow.
trait Hyp {
    fn hyp(self, other: f64) -> f64;
}
impl Hyp for f64 {
    #[inline(always)]
    fn hyp(self, other: f64) -> f64 {
        (self * self + other * other).sqrt()
    }
}

/// A window ray that misses the opposite vertex by less than this fraction of the side
/// length is taken to hit it (floating-point ties on symmetric meshes).
const SNAP: f64 = 1e-9;
/// Relative slack of the trimming comparison: keeping slightly more is always safe.
const TRIM_REL: f64 = 1e-12;
/// Relative slack of the goal test's bounds: a window on a shortest path to a target
/// passes the test with this much to spare, whatever the rounding of its lengths.
const GOAL_REL: f64 = 1e-9;

/// Face across a side: the neighbour and which of its sides is the shared edge.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Adj {
    pub face: u32,
    pub side: u8,
}

/// Per-mesh precomputation.
#[derive(Debug)]
pub(crate) struct Geometry {
    pub faces: Vec<[u32; 3]>,
    /// Length of side `3f + k`.
    pub side_len: Vec<f64>,
    /// Opposite corner of side `3f + k` in that side's frame.
    pub side_c: Vec<[f64; 2]>,
    pub adj_start: Vec<u32>,
    pub adj: Vec<Adj>,
    /// Saddle (angle sum > 2π), boundary or non-manifold vertices: geodesics may pass.
    pub pseudo: Vec<bool>,
    pub vertex_count: usize,
    /// Angle at corner `3f + j`.
    pub corner_angle: Vec<f64>,
    /// Angular position, in the fan of corner `3f + j`'s vertex, of the direction to
    /// corner `(j + 1) % 3` (angles grow counter-clockwise around the vertex).
    pub corner_start: Vec<f64>,
    /// Total angle around each vertex.
    pub total_angle: Vec<f64>,
    /// Interior saddle vertices whose fan is a closed, consistently oriented disk: their
    /// pseudo-source windows are restricted to the cone of directions a geodesic may
    /// leave them in (angles ≥ π on both sides of the path; Mitchell, Mount and
    /// Papadimitriou 1987).
    pub cone_ok: Vec<bool>,
    /// Vertex positions (for the goal test of pseudo-source events).
    pub vertex_pos: Vec<[f64; 3]>,
    /// Side `3f + k` in 3D: its start corner `k` and the unit direction to corner `k + 1`
    /// (for the goal test of windows: a window's interval `[b0, b1]` is the segment
    /// `start + [b0, b1]·dir`).
    pub side_line: Vec<[f64; 6]>,
}

impl Geometry {
    pub fn new(mesh: &TriMesh) -> Self {
        let faces: Vec<[u32; 3]> = mesh.faces().to_vec();
        let pos = mesh.positions();
        let nf = faces.len();
        let nv = mesh.vertex_count();
        let mut side_len = vec![0.0; 3 * nf];
        let mut side_c = vec![[0.0; 2]; 3 * nf];
        let mut angle = vec![0.0f64; nv];
        let mut corner_angle = vec![0.0f64; 3 * nf];
        let mut side_line = vec![[0.0; 6]; 3 * nf];
        for (f, fv) in faces.iter().enumerate() {
            for k in 0..3 {
                let a = pos[fv[k] as usize];
                let b = pos[fv[(k + 1) % 3] as usize];
                let c = pos[fv[(k + 2) % 3] as usize];
                let ab = b - a;
                let ac = c - a;
                let l = ab.norm();
                side_len[3 * f + k] = l;
                let u = if l > 0.0 { ab / l } else { ab * 0.0 };
                side_line[3 * f + k] = [a.x, a.y, a.z, u.x, u.y, u.z];
                if l > 0.0 && l.is_finite() {
                    let cx = ac.dot(&ab) / l;
                    let cy = ab.cross(&ac).norm() / l;
                    side_c[3 * f + k] = [cx, cy];
                }
                // Angle at corner k between sides to k+1 and k+2.
                let ang = ab.cross(&ac).norm().atan2(ab.dot(&ac));
                if ang.is_finite() {
                    angle[fv[k] as usize] += ang;
                    corner_angle[3 * f + k] = ang;
                }
            }
        }
        let topo = mesh.topology();
        let mut pseudo: Vec<bool> = angle
            .iter()
            .map(|&a| a > 2.0 * std::f64::consts::PI * (1.0 + 1e-10))
            .collect();
        for (e, ev) in topo.edges().iter().enumerate() {
            let zero_length = (pos[ev[0] as usize] - pos[ev[1] as usize]).norm() == 0.0;
            if topo.edge_faces(e as u32).len() != 2 || zero_length {
                pseudo[ev[0] as usize] = true;
                pseudo[ev[1] as usize] = true;
            }
        }
        for &v in topo.non_manifold_vertices() {
            pseudo[v as usize] = true;
        }
        let fe = topo.face_edges();
        let mut adj_start = Vec::with_capacity(3 * nf + 1);
        let mut adj = Vec::with_capacity(3 * nf);
        adj_start.push(0u32);
        for f in 0..nf {
            for k in 0..3 {
                let e = fe[f][k];
                for &g in topo.edge_faces(e) {
                    if g as usize == f {
                        continue;
                    }
                    if let Some(kg) = (0..3).find(|&j| fe[g as usize][j] == e) {
                        adj.push(Adj {
                            face: g,
                            side: kg as u8,
                        });
                    }
                }
                adj_start.push(adj.len() as u32);
            }
        }
        let mut geo = Self {
            faces,
            side_len,
            side_c,
            adj_start,
            adj,
            pseudo,
            vertex_count: nv,
            corner_start: vec![f64::NAN; 3 * nf],
            corner_angle,
            total_angle: angle,
            cone_ok: vec![false; nv],
            vertex_pos: pos.iter().map(|p| [p.x, p.y, p.z]).collect(),
            side_line,
        };
        geo.build_fans(mesh);
        geo
    }

    /// Walks the fan of every interior saddle vertex counter-clockwise, setting
    /// `corner_start` and `cone_ok`.
    fn build_fans(&mut self, mesh: &TriMesh) {
        let topo = mesh.topology();
        let two_pi = 2.0 * std::f64::consts::PI;
        let boundary = {
            let mut b = vec![false; self.vertex_count];
            for (e, ev) in topo.edges().iter().enumerate() {
                if topo.edge_faces(e as u32).len() != 2 {
                    b[ev[0] as usize] = true;
                    b[ev[1] as usize] = true;
                }
            }
            for &v in topo.non_manifold_vertices() {
                b[v as usize] = true;
            }
            b
        };
        for v in 0..self.vertex_count {
            if !self.pseudo[v] || boundary[v] || !(self.total_angle[v] > two_pi) {
                continue;
            }
            let vf = topo.vertex_faces(v as u32);
            let Some(&f0) = vf.first() else { continue };
            let mut f = f0;
            let mut s = 0.0;
            let mut count = 0;
            let ok = loop {
                let fv = self.faces[f as usize];
                let Some(j) = (0..3).find(|&j| fv[j] as usize == v) else {
                    break false;
                };
                let c = 3 * f as usize + j;
                if !self.corner_start[c].is_nan() {
                    break false;
                }
                self.corner_start[c] = s;
                s += self.corner_angle[c];
                count += 1;
                // Next face counter-clockwise: across the side from corner j + 2 to j.
                let b = fv[(j + 2) % 3];
                let nb = self.neighbours(f, (j + 2) % 3);
                if nb.len() != 1 {
                    break false;
                }
                let g = nb[0].face;
                let gv = self.faces[g as usize];
                let Some(jg) = (0..3).find(|&jg| gv[jg] as usize == v) else {
                    break false;
                };
                if gv[(jg + 1) % 3] != b {
                    break false;
                }
                if g == f0 {
                    break count == vf.len();
                }
                f = g;
            };
            self.cone_ok[v] = ok && (s - self.total_angle[v]).abs() <= 1e-9 * s;
        }
    }

    fn neighbours(&self, f: u32, side: usize) -> &[Adj] {
        let i = 3 * f as usize + side;
        &self.adj[self.adj_start[i] as usize..self.adj_start[i + 1] as usize]
    }

    /// Coordinates of the point with barycentric weights `bary` (face corner order) in the
    /// frame of side `side` of face `f`.
    pub fn bary_to_frame(&self, f: u32, side: usize, bary: &[f64; 3]) -> [f64; 2] {
        let i = 3 * f as usize + side;
        let l = self.side_len[i];
        let [cx, cy] = self.side_c[i];
        let wb = bary[(side + 1) % 3];
        let wc = bary[(side + 2) % 3];
        [wb * l + wc * cx, wc * cy]
    }
}

/// Where a window or vertex distance came from (for path backtracing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Origin {
    /// Not reached.
    None,
    /// Source number `i` (a point inside or on a face, or at a vertex).
    Source(u32),
    /// A window (arena index).
    Window(u32),
    /// A pseudo-source vertex (straight from it).
    Vertex(u32),
}

/// An interval of a side with its unfolded source (see the module docs).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Window {
    pub face: u32,
    pub side: u8,
    pub b0: f64,
    pub b1: f64,
    pub sx: f64,
    pub sy: f64,
    pub sigma: f64,
    pub parent: Origin,
    /// Already propagated (its interval is then frozen).
    pub done: bool,
}

impl Window {
    /// Distance at point `p` of the window's face (frame coordinates), bending at the
    /// nearest interval end when the straight ray misses the interval; and the crossing
    /// parameter on the side.
    pub fn eval(&self, p: [f64; 2]) -> (f64, f64) {
        let den = p[1] - self.sy;
        let t = if den > 0.0 {
            self.sx + (p[0] - self.sx) * (-self.sy) / den
        } else {
            p[0]
        };
        if t >= self.b0 && t <= self.b1 {
            (
                self.sigma + (p[0] - self.sx).hyp(p[1] - self.sy),
                t.clamp(self.b0, self.b1),
            )
        } else {
            let q = t.clamp(self.b0, self.b1);
            (
                self.sigma + (q - self.sx).hyp(self.sy) + (p[0] - q).hyp(p[1]),
                q,
            )
        }
    }

    fn min_distance(&self) -> f64 {
        let dx = if self.sx < self.b0 {
            self.b0 - self.sx
        } else if self.sx > self.b1 {
            self.sx - self.b1
        } else {
            0.0
        };
        self.sigma + dx.hyp(self.sy)
    }
}

/// Queue code of a pseudo-source event: `VERTEX | v` (else a window arena index).
const VERTEX: u32 = 1 << 31;

/// A query point that must be evaluated exactly (inside a face).
#[derive(Debug, Clone)]
pub(crate) struct Target {
    pub face: u32,
    pub bary: [f64; 3],
    /// The point in the frames of the face's three sides.
    pub in_frame: [[f64; 2]; 3],
    /// Vertex it coincides with, if any.
    pub vertex: Option<u32>,
    pub best: f64,
    pub origin: Origin,
    /// Next target in the same face (linked list), `u32::MAX` ends.
    next: u32,
    /// Excluded (other component): infinite and never awaited.
    pub skip: bool,
    /// The point in 3D (for the goal test).
    pub pos: [f64; 3],
    /// A known upper bound of its distance (the length of a real surface path, e.g. along
    /// the edge graph; `f64::INFINITY` when none): only the goal test reads it.
    pub upper: f64,
}

/// A source: face and barycentric weights, or a vertex.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Source {
    pub face: u32,
    pub bary: [f64; 3],
    pub vertex: Option<u32>,
}

/// Reusable per-thread buffers of one propagation.
#[derive(Debug, Default)]
pub(crate) struct Workspace {
    pub dist: Vec<f64>,
    pub pred: Vec<Origin>,
    /// Angular position (see [`Geometry::corner_start`]) of the direction back along the
    /// path that set `dist`, for `cone_ok` vertices; NaN when unknown (emit everywhere).
    back_dir: Vec<f64>,
    emitted: Vec<f64>,
    heap: Queue,
    pub windows: Vec<Window>,
    /// Window indices popped (kept), in record mode.
    pub popped: Vec<u32>,
    face_target: Vec<u32>,
    /// Windows of each half-edge (side `3f + k`): interval as last seen and index.
    side_windows: Vec<Vec<(f64, f64, u32)>>,
    pub targets: Vec<Target>,
    /// Early exit: targets not yet known settled (a target whose value is at most the
    /// current queue key is final, since keys only grow; it is never evaluated again).
    pending: Vec<u32>,
    pub record: bool,
    /// Windows and pseudo-source events whose smallest distance exceeds this are never
    /// queued (a known upper bound of every distance the query needs).
    limit: f64,
    /// Goal-directed pruning on (set per run): windows and pseudo-source events that
    /// cannot lead to a pending target shorter than its bound are dropped.
    goal_on: bool,
    /// Goal-directed order (A*, with `goal_on`): queue keys are raised by a lower bound of
    /// the straight distance to the nearest pending target, and never below the key of the
    /// event that queues them (see [`Workspace::goal_key`]).
    goal_order: bool,
    /// Key of the event being processed (the last popped).
    cur_key: f64,
    /// The pending targets as `[x, y, z, bound]`: bound ≥ the target's final distance.
    goal: Vec<[f64; 4]>,
    /// Statistics: windows and pseudo-source events dropped by the goal test.
    pub pruned: usize,
    /// Statistics: windows created and propagated.
    pub created: usize,
    /// Windows propagated.
    pub propagated: usize,
}

impl Workspace {
    fn reset(&mut self, geo: &Geometry, record: bool, limit: f64) {
        let nv = geo.vertex_count;
        self.dist.clear();
        self.dist.resize(nv, f64::INFINITY);
        self.emitted.clear();
        self.emitted.resize(nv, f64::INFINITY);
        self.back_dir.clear();
        self.back_dir.resize(nv, f64::NAN);
        self.pred.clear();
        if record {
            self.pred.resize(nv, Origin::None);
        }
        self.heap.clear();
        self.windows.clear();
        self.popped.clear();
        if self.side_windows.len() == 3 * geo.faces.len() {
            for l in &mut self.side_windows {
                l.clear();
            }
        } else {
            self.side_windows.clear();
            self.side_windows.resize(3 * geo.faces.len(), Vec::new());
        }
        self.record = record;
        self.limit = limit;
        self.created = 0;
        self.propagated = 0;
        self.pruned = 0;
        self.goal_on = false;
        self.goal_order = false;
        self.cur_key = 0.0;
        self.goal.clear();
    }

    /// Sets the targets (interior points; vertices are read from `dist`).
    pub fn set_targets(&mut self, geo: &Geometry, targets: Vec<Target>) {
        if self.face_target.len() == geo.faces.len() {
            for t in &self.targets {
                if let Some(slot) = self.face_target.get_mut(t.face as usize) {
                    *slot = u32::MAX;
                }
            }
        } else {
            self.face_target.clear();
            self.face_target.resize(geo.faces.len(), u32::MAX);
        }
        self.targets = targets;
        for i in (0..self.targets.len()).rev() {
            let t = &mut self.targets[i];
            t.in_frame = [
                geo.bary_to_frame(t.face, 0, &t.bary),
                geo.bary_to_frame(t.face, 1, &t.bary),
                geo.bary_to_frame(t.face, 2, &t.bary),
            ];
            if t.vertex.is_none() && !t.skip {
                t.next = self.face_target[t.face as usize];
                self.face_target[t.face as usize] = i as u32;
            }
        }
    }

    pub fn new_target(
        face: u32,
        bary: [f64; 3],
        vertex: Option<u32>,
        skip: bool,
        pos: [f64; 3],
        upper: f64,
    ) -> Target {
        Target {
            pos,
            upper,
            face,
            bary,
            in_frame: [[0.0; 2]; 3],
            vertex,
            best: f64::INFINITY,
            origin: Origin::None,
            next: u32::MAX,
            skip,
        }
    }

    /// Lowers the distance of `v` to `d` (a real path length arriving from the angular
    /// position `back` in `v`'s fan, computed only when needed).
    fn relax(
        &mut self,
        geo: &Geometry,
        v: u32,
        d: f64,
        origin: Origin,
        back: impl FnOnce() -> f64,
    ) {
        let slot = &mut self.dist[v as usize];
        if d < *slot {
            if geo.cone_ok[v as usize] {
                self.back_dir[v as usize] = back();
            }
            *slot = d;
            if self.record {
                self.pred[v as usize] = origin;
            }
            if geo.pseudo[v as usize] && d <= self.limit {
                let p = geo.vertex_pos[v as usize];
                if self.goal_on && self.beyond_goal(p, d, 0.0) {
                    self.pruned += 1;
                } else {
                    let key = self.goal_key(p, d, 0.0);
                    self.heap.push(key, VERTEX | v);
                }
            }
        }
    }

    /// Current value of target `i` (windows seen so far and its face's corners).
    pub fn target_value(&self, geo: &Geometry, mesh: &TriMesh, i: usize) -> (f64, Origin) {
        let t = &self.targets[i];
        if t.skip {
            return (f64::INFINITY, Origin::None);
        }
        if let Some(v) = t.vertex {
            return (self.dist[v as usize], Origin::Vertex(v));
        }
        let mut best = (t.best, t.origin);
        let fv = geo.faces[t.face as usize];
        let p = mesh.positions();
        let q = nalgebra::Point3::from(
            p[fv[0] as usize].coords * t.bary[0]
                + p[fv[1] as usize].coords * t.bary[1]
                + p[fv[2] as usize].coords * t.bary[2],
        );
        for &c in &fv {
            let d = self.dist[c as usize] + (p[c as usize] - q).norm();
            if d < best.0 {
                best = (d, Origin::Vertex(c));
            }
        }
        best
    }

    /// The largest value among the pending targets, dropping those settled at `key` (value
    /// at most `key`: no later window or vertex can lower it). `key >= ` the result exactly
    /// when `key >=` the largest value over every target, so the early exit stops where a
    /// maximum over all targets would, evaluating fewer.
    fn max_pending_target(&mut self, geo: &Geometry, mesh: &TriMesh, key: f64) -> f64 {
        let mut m: f64 = f64::NEG_INFINITY;
        let mut k = 0;
        self.goal.clear();
        while k < self.pending.len() {
            let i = self.pending[k] as usize;
            let v = self.target_value(geo, mesh, i).0;
            if v <= key {
                self.pending.swap_remove(k);
            } else {
                m = m.max(v);
                let t = &self.targets[i];
                let bound = v.min(t.upper);
                self.goal
                    .push([t.pos[0], t.pos[1], t.pos[2], bound + GOAL_REL * bound.abs()]);
                k += 1;
            }
        }
        m
    }

    /// The goal test: true when every path through the 3D segment of centre `p` and
    /// half-length `h`, arriving there at distance at least `lb`, is longer than the bound
    /// of every pending target (`lb + |x − t| ≥ lb + |p − t| − h` for the segment's points
    /// `x`, and the rest of such a path, from `x` to `t`, is at least `|x − t|` long).
    #[inline]
    fn beyond_goal(&self, p: [f64; 3], lb: f64, h: f64) -> bool {
        for g in &self.goal {
            // Needs |p − t| > bound − lb + h.
            let r = g[3] - lb + h;
            if !(r < 0.0) {
                let (dx, dy, dz) = (p[0] - g[0], p[1] - g[1], p[2] - g[2]);
                if !(dx * dx + dy * dy + dz * dz > r * r) {
                    return false;
                }
            }
        }
        true
    }

    /// The queue key of an event at the 3D segment of centre `p` and half-length `h`
    /// reached at distance at least `lb`. Plain order: `lb`. Goal order (A*):
    /// `max(k, lb + min_t max(0, |p − t| − h))` with `k` the key of the event queueing it
    /// ("pathmax"). With `F(W) = min_t min_{x∈I} (D_W(x) + |x − t|)` over the pending
    /// targets — which never falls from parent to child (the straight distance is
    /// 1-Lipschitz, and the pending set only shrinks) — every key is at most its event's
    /// `F` and at least its parent's key, so keys are monotone (the radix heap's need) and
    /// a target whose value is at most the key popped is settled: anything still to come
    /// reaches it no shorter than its key.
    #[inline]
    fn goal_key(&self, p: [f64; 3], lb: f64, h: f64) -> f64 {
        if !self.goal_order {
            return lb;
        }
        let mut m = f64::INFINITY;
        for g in &self.goal {
            let (dx, dy, dz) = (p[0] - g[0], p[1] - g[1], p[2] - g[2]);
            m = m.min(dx * dx + dy * dy + dz * dz);
        }
        let ahead = if m.is_finite() {
            (m.sqrt() - h).max(0.0)
        } else {
            0.0
        };
        // Rounding: keep the bound below the true one.
        self.cur_key.max((lb + ahead) * (1.0 - 1e-12))
    }

    /// Centre and half-length of a window's interval in 3D.
    #[inline]
    fn window_sphere(geo: &Geometry, w: &Window) -> ([f64; 3], f64) {
        let s = &geo.side_line[3 * w.face as usize + w.side as usize];
        let mid = 0.5 * (w.b0 + w.b1);
        // Half-length, widened for the rounding of the centre.
        let h = 0.5 * (w.b1 - w.b0) * (1.0 + 1e-12) + 1e-12 * mid.abs();
        ([s[0] + mid * s[3], s[1] + mid * s[4], s[2] + mid * s[5]], h)
    }

    /// The goal test of a window (see [`Workspace::beyond_goal`]).
    #[inline]
    fn window_beyond_goal(&self, geo: &Geometry, w: &Window) -> bool {
        let (p, h) = Self::window_sphere(geo, w);
        self.beyond_goal(p, w.min_distance(), h)
    }

    /// Pushes a window onto side `side` of face `g` after trimming; drops it if nothing
    /// of it survives.
    fn push_window(&mut self, geo: &Geometry, mut w: Window) {
        let i = 3 * w.face as usize + w.side as usize;
        let l = geo.side_len[i];
        if !(l > 0.0) || !w.sigma.is_finite() {
            return;
        }
        w.sy = w.sy.min(0.0);
        w.b0 = w.b0.max(0.0);
        w.b1 = w.b1.min(l);
        if !(w.b1 > w.b0) {
            return;
        }
        if !self.trim(geo, &mut w) {
            return;
        }
        if self.goal_on && self.window_beyond_goal(geo, &w) {
            self.pruned += 1;
            return;
        }
        // Trim against the windows already on this half-edge (MMP-style): each keeps
        // the part where it is not beaten by the other; ends only (conservative). The
        // half-edge's list holds each window's interval as last seen (a superset: windows
        // only shrink), so windows that cannot overlap are skipped without loading them.
        let mut list = std::mem::take(&mut self.side_windows[i]);
        let alive = self.trim_against_list(&mut w, &mut list);
        let key = w.min_distance();
        if alive && key <= self.limit {
            self.created += 1;
            w.done = false;
            self.windows.push(w);
            let idx = (self.windows.len() - 1) as u32;
            list.push((w.b0, w.b1, idx));
            let key = if self.goal_order {
                let (p, h) = Self::window_sphere(geo, &w);
                self.goal_key(p, key, h)
            } else {
                key
            };
            self.heap.push(key, idx);
        }
        self.side_windows[i] = list;
    }

    /// The list walk of [`Workspace::push_window`]; false when nothing of `w` is left.
    fn trim_against_list(&mut self, w: &mut Window, list: &mut Vec<(f64, f64, u32)>) -> bool {
        let mut k = 0;
        while k < list.len() {
            let (c0, c1, cur) = list[k];
            if !(w.b1.min(c1) > w.b0.max(c0)) {
                k += 1;
                continue;
            }
            let e = self.windows[cur as usize];
            if !(e.b1 > e.b0) {
                list.swap_remove(k);
                continue;
            }
            let lo = w.b0.max(e.b0);
            let hi = w.b1.min(e.b1);
            if hi > lo {
                let (w_worse, e_worse) = compare(w, &e, lo, hi);
                cut_ends(&mut w.b0, &mut w.b1, &w_worse);
                if !e.done {
                    let em = &mut self.windows[cur as usize];
                    cut_ends(&mut em.b0, &mut em.b1, &e_worse);
                    list[k] = (em.b0, em.b1, cur);
                }
                if !(w.b1 > w.b0) {
                    return false;
                }
            }
            k += 1;
        }
        true
    }

    /// Trims `w` against the distances of its side's end vertices; false if nothing is left.
    fn trim(&self, geo: &Geometry, w: &mut Window) -> bool {
        let fv = geo.faces[w.face as usize];
        let side = w.side as usize;
        let l = geo.side_len[3 * w.face as usize + side];
        let dx = self.dist[fv[side] as usize];
        let dy = self.dist[fv[(side + 1) % 3] as usize];
        let (sx, sy, sigma) = (w.sx, w.sy, w.sigma);
        let value = |t: f64| sigma + (t - sx).hyp(sy);
        if dx.is_finite() {
            // h(t) = value(t) − (dx + t) is non-increasing: keep t ≥ root.
            let h = |t: f64| value(t) - (dx + t);
            let tol = |t: f64| TRIM_REL * (dx + t).abs();
            if h(w.b1) > tol(w.b1) {
                return false;
            }
            if h(w.b0) > tol(w.b0) {
                let d = dx - sigma;
                let den = 2.0 * (sx + d);
                let mut r = (sx * sx + sy * sy - d * d) / den;
                if !r.is_finite() || r < w.b0 || r > w.b1 {
                    r = bisect(&h, w.b0, w.b1);
                }
                w.b0 = r;
            }
        }
        if dy.is_finite() {
            // In u = l − t the same shape: g(u) = value − (dy + u) non-increasing in u.
            let g = |u: f64| value(l - u) - (dy + u);
            let tol = |u: f64| TRIM_REL * (dy + u).abs();
            let (u0, u1) = (l - w.b1, l - w.b0);
            if g(u1) > tol(u1) {
                return false;
            }
            if g(u0) > tol(u0) {
                let mx = l - sx;
                let d = dy - sigma;
                let den = 2.0 * (mx + d);
                let mut r = (mx * mx + sy * sy - d * d) / den;
                if !r.is_finite() || r < u0 || r > u1 {
                    r = bisect(&g, u0, u1);
                }
                w.b1 = l - r;
            }
        }
        w.b1 > w.b0
    }

    /// Emits a window onto every face across side `side` of face `f`. `(b0, b1)` and
    /// `(sx, sy)` are given in a frame of that side that starts at vertex `start`, with
    /// the source on the negative-y side (the side of `f`).
    fn emit_across(
        &mut self,
        geo: &Geometry,
        f: u32,
        side: usize,
        start: u32,
        mu: (f64, f64),
        s: (f64, f64),
        sigma: f64,
        parent: Origin,
    ) {
        let i = 3 * f as usize + side;
        let (a, b) = (geo.adj_start[i] as usize, geo.adj_start[i + 1] as usize);
        for j in a..b {
            let Adj { face: g, side: kg } = geo.adj[j];
            let lg = geo.side_len[3 * g as usize + kg as usize];
            let w = if geo.faces[g as usize][kg as usize] == start {
                Window {
                    face: g,
                    side: kg,
                    b0: mu.0 * lg,
                    b1: mu.1 * lg,
                    sx: s.0,
                    sy: s.1,
                    sigma,
                    parent,
                    done: false,
                }
            } else {
                Window {
                    face: g,
                    side: kg,
                    b0: lg - mu.1 * lg,
                    b1: lg - mu.0 * lg,
                    sx: lg - s.0,
                    sy: s.1,
                    sigma,
                    parent,
                    done: false,
                }
            };
            self.push_window(geo, w);
        }
    }

    /// Windows from a pseudo-source (or source) vertex `v` at distance `sigma`. Unless
    /// `everywhere`, windows of a `cone_ok` vertex cover only the directions whose angle
    /// to the path that reached `v` is at least π on both sides (slightly widened).
    fn emit_vertex(
        &mut self,
        geo: &Geometry,
        mesh: &TriMesh,
        v: u32,
        sigma: f64,
        origin: Origin,
        everywhere: bool,
    ) {
        use std::f64::consts::PI;
        const WIDEN: f64 = 1e-6;
        let topo = mesh.topology();
        let pos = mesh.positions();
        let total = geo.total_angle[v as usize];
        let back = self.back_dir[v as usize];
        let cone = if !everywhere && geo.cone_ok[v as usize] && back.is_finite() {
            let len = total - 2.0 * PI + 2.0 * WIDEN;
            (len < total).then(|| ((back + PI - WIDEN).rem_euclid(total), len))
        } else {
            None
        };
        for &f in topo.vertex_faces(v) {
            let fv = geo.faces[f as usize];
            let Some(j) = (0..3).find(|&j| fv[j] == v) else {
                continue;
            };
            let side = (j + 1) % 3;
            let (ja, jb) = ((j + 1) % 3, (j + 2) % 3);
            for (ju, at_end) in [(ja, true), (jb, false)] {
                let u = fv[ju];
                let d = sigma + (pos[u as usize] - pos[v as usize]).norm();
                let c = 3 * f as usize + ju;
                let back = || geo.corner_start[c] + if at_end { geo.corner_angle[c] } else { 0.0 };
                self.relax(geo, u, d, origin, back);
            }
            let i = 3 * f as usize + side;
            let [cx, cy] = geo.side_c[i];
            let Some((c0, len)) = cone else {
                self.emit_across(geo, f, side, fv[side], (0.0, 1.0), (cx, -cy), sigma, origin);
                continue;
            };
            let start = geo.corner_start[3 * f as usize + j];
            let alpha = geo.corner_angle[3 * f as usize + j];
            let l = geo.side_len[i];
            for shift in [-total, 0.0, total] {
                let lo = (c0 + shift).max(start);
                let hi = (c0 + shift + len).min(start + alpha);
                if !(hi > lo) {
                    continue;
                }
                let mu0 = if lo <= start {
                    0.0
                } else {
                    ray_to_base(cx, cy, l, lo - start)
                };
                let mu1 = if hi >= start + alpha {
                    1.0
                } else {
                    ray_to_base(cx, cy, l, hi - start)
                };
                if mu1 > mu0 {
                    self.emit_across(geo, f, side, fv[side], (mu0, mu1), (cx, -cy), sigma, origin);
                }
            }
        }
    }

    /// Seeds the propagation from the sources.
    fn seed(&mut self, geo: &Geometry, mesh: &TriMesh, sources: &[Source]) {
        let pos = mesh.positions();
        for (si, s) in sources.iter().enumerate() {
            let origin = Origin::Source(si as u32);
            if let Some(v) = s.vertex {
                self.relax(geo, v, 0.0, origin, || f64::NAN);
                self.emitted[v as usize] = 0.0;
                self.emit_vertex(geo, mesh, v, 0.0, Origin::Vertex(v), true);
                continue;
            }
            // The source face, and the faces across any side the point lies on.
            let mut faces: Vec<(u32, [f64; 3])> = vec![(s.face, s.bary)];
            let fv = geo.faces[s.face as usize];
            for side in 0..3 {
                let scale = geo.side_len[3 * s.face as usize + side]
                    .max(geo.side_c[3 * s.face as usize + side][1]);
                if s.bary[(side + 2) % 3] * scale <= 1e-12 * scale.max(f64::MIN_POSITIVE) {
                    let t = s.bary[(side + 1) % 3] / (s.bary[side] + s.bary[(side + 1) % 3]);
                    for adj in geo.neighbours(s.face, side) {
                        let gv = geo.faces[adj.face as usize];
                        let mut bary = [0.0; 3];
                        for c in 0..3 {
                            if gv[c] == fv[side] {
                                bary[c] = 1.0 - t;
                            } else if gv[c] == fv[(side + 1) % 3] {
                                bary[c] = t;
                            }
                        }
                        faces.push((adj.face, bary));
                    }
                }
            }
            let p = nalgebra::Point3::from(
                pos[fv[0] as usize].coords * s.bary[0]
                    + pos[fv[1] as usize].coords * s.bary[1]
                    + pos[fv[2] as usize].coords * s.bary[2],
            );
            for &(f, bary) in &faces {
                let gv = geo.faces[f as usize];
                for jc in 0..3 {
                    let c = gv[jc];
                    let back = || {
                        let pc = pos[c as usize];
                        let ca = pos[gv[(jc + 1) % 3] as usize] - pc;
                        let cp = p - pc;
                        let beta = ca.cross(&cp).norm().atan2(ca.dot(&cp));
                        geo.corner_start[3 * f as usize + jc] + beta
                    };
                    self.relax(geo, c, (pos[c as usize] - p).norm(), origin, back);
                }
                for side in 0..3 {
                    let [px, py] = geo.bary_to_frame(f, side, &bary);
                    let l = geo.side_len[3 * f as usize + side];
                    if py <= 1e-12 * l {
                        continue; // the point lies on this side
                    }
                    self.emit_across(geo, f, side, gv[side], (0.0, 1.0), (px, -py), 0.0, origin);
                }
            }
        }
    }

    /// Runs the propagation. With `early_exit`, stops once every target is settled.
    /// Nothing farther than `limit` is propagated (`f64::INFINITY`: no limit).
    pub fn run(
        &mut self,
        geo: &Geometry,
        mesh: &TriMesh,
        sources: &[Source],
        early_exit: bool,
        record: bool,
        limit: f64,
        goal_pruning: bool,
        goal_order: bool,
    ) {
        self.reset(geo, record, limit);
        for t in &mut self.targets {
            t.best = f64::INFINITY;
            t.origin = Origin::None;
        }
        // Sources inside a target's face reach it in a straight line.
        let pos = mesh.positions();
        for i in 0..self.targets.len() {
            let (tface, tbary) = (self.targets[i].face, self.targets[i].bary);
            if self.targets[i].skip || self.targets[i].vertex.is_some() {
                continue;
            }
            for (si, s) in sources.iter().enumerate() {
                if s.face == tface {
                    let fv = geo.faces[s.face as usize];
                    let d: nalgebra::Vector3<f64> = (0..3)
                        .map(|c| pos[fv[c] as usize].coords * (s.bary[c] - tbary[c]))
                        .sum();
                    let d = d.norm();
                    let t = &mut self.targets[i];
                    if d < t.best {
                        t.best = d;
                        t.origin = Origin::Source(si as u32);
                    }
                }
            }
        }
        let n_targets = self.targets.iter().filter(|t| !t.skip).count();
        self.pending.clear();
        self.pending
            .extend((0..self.targets.len() as u32).filter(|&i| !self.targets[i as usize].skip));
        if goal_pruning && early_exit && n_targets > 0 {
            // The goal's first bounds: the targets' known upper bounds (nothing settles at
            // a key of −∞).
            self.max_pending_target(geo, mesh, f64::NEG_INFINITY);
            self.goal_on = true;
            self.goal_order = goal_order;
        }
        self.seed(geo, mesh, sources);
        let mut bound = f64::INFINITY;
        let mut pops: usize = 0;
        let check_every = if n_targets <= 32 { 8 } else { 64 };
        while let Some(item) = self.heap.pop() {
            if early_exit && n_targets > 0 {
                if pops.is_multiple_of(check_every) || item.key() >= bound {
                    bound = self.max_pending_target(geo, mesh, item.key());
                }
                if item.key() >= bound {
                    break;
                }
            } else if early_exit && n_targets == 0 {
                break;
            }
            pops += 1;
            self.cur_key = item.key();
            if item.code & VERTEX != 0 {
                let v = item.code & !VERTEX;
                let d = self.dist[v as usize];
                // Plain order: a key above the distance is a stale event (the newer one
                // came first). Goal order: keys exceed distances; the emitted check alone
                // skips repeats.
                let stale = !self.goal_order && d < item.key();
                if stale || d >= self.emitted[v as usize] * (1.0 - 1e-14) {
                    continue;
                }
                if self.goal_on && self.beyond_goal(geo.vertex_pos[v as usize], d, 0.0) {
                    self.pruned += 1;
                    continue;
                }
                self.emitted[v as usize] = d;
                self.emit_vertex(geo, mesh, v, d, Origin::Vertex(v), false);
                continue;
            }
            let idx = item.code;
            let mut w = self.windows[idx as usize];
            if !(w.b1 > w.b0) {
                continue;
            }
            let alive = self.trim(geo, &mut w);
            if !alive {
                self.windows[idx as usize].b1 = self.windows[idx as usize].b0;
                continue;
            }
            if self.goal_on && self.window_beyond_goal(geo, &w) {
                // Bounds fell since it was queued; dead, so no later window is cut by it.
                self.pruned += 1;
                self.windows[idx as usize].b1 = self.windows[idx as usize].b0;
                continue;
            }
            w.done = true;
            self.windows[idx as usize] = w;
            // Targets inside this face.
            let mut ti = self
                .face_target
                .get(w.face as usize)
                .copied()
                .unwrap_or(u32::MAX);
            while ti != u32::MAX {
                let t = &mut self.targets[ti as usize];
                let (d, _) = w.eval(t.in_frame[w.side as usize]);
                if d < t.best {
                    t.best = d;
                    t.origin = Origin::Window(idx);
                }
                ti = t.next;
            }
            if record {
                self.popped.push(idx);
            }
            self.propagate(geo, idx, &w);
        }
    }

    fn propagate(&mut self, geo: &Geometry, idx: u32, w: &Window) {
        self.propagated += 1;
        let f = w.face;
        let k = w.side as usize;
        let i = 3 * f as usize + k;
        let l = geo.side_len[i];
        let [cx, cy] = geo.side_c[i];
        let fv = geo.faces[f as usize];
        let (va, vc) = (fv[k], fv[(k + 2) % 3]);
        let (sx, sy) = (w.sx, w.sy);
        let den = cy - sy;
        let tc = if den > 0.0 {
            sx + (cx - sx) * (-sy) / den
        } else {
            cx
        };
        let eps = SNAP * l;
        let origin = Origin::Window(idx);
        if tc >= w.b0 - eps && tc <= w.b1 + eps {
            let direct = tc >= w.b0 && tc <= w.b1;
            let (d, px, py) = if direct {
                (w.sigma + (cx - sx).hyp(cy - sy), sx, sy)
            } else {
                let q = tc.clamp(w.b0, w.b1);
                (w.sigma + (q - sx).hyp(sy) + (cx - q).hyp(cy), q, 0.0)
            };
            let c = 3 * f as usize + (k + 2) % 3;
            let back = || {
                // Angle at C from C→A to C→P, counter-clockwise.
                let (ax, ay) = (-cx, -cy);
                let (qx, qy) = (px - cx, py - cy);
                let beta = (ax * qy - ay * qx).atan2(ax * qx + ay * qy);
                geo.corner_start[c] + beta.clamp(0.0, geo.corner_angle[c])
            };
            self.relax(geo, vc, d, origin, back);
        }
        let c = [cx, cy];
        // Child on A→C (side k+2 of f, which runs C→A).
        if w.b0 < tc {
            let m0 = if w.b0 <= 0.0 {
                0.0
            } else {
                map_ray(sx, sy, w.b0, [0.0, 0.0], c)
            };
            let m1 = if w.b1 >= tc - eps {
                1.0
            } else {
                map_ray(sx, sy, w.b1, [0.0, 0.0], c)
            };
            if m1 > m0 {
                let len = cx.hyp(cy);
                if len > 0.0 {
                    let (ex, ey) = (cx / len, cy / len);
                    let s = (ex * sx + ey * sy, ex * sy - ey * sx);
                    self.emit_across(geo, f, (k + 2) % 3, va, (m0, m1), s, w.sigma, origin);
                }
            }
        }
        // Child on C→B (side k+1 of f, which runs B→C).
        if w.b1 > tc {
            let b = [l, 0.0];
            let m0 = if w.b0 <= tc + eps {
                0.0
            } else {
                map_ray(sx, sy, w.b0, c, b)
            };
            let m1 = if w.b1 >= l {
                1.0
            } else {
                map_ray(sx, sy, w.b1, c, b)
            };
            if m1 > m0 {
                let (dx, dy) = (l - cx, -cy);
                let len = dx.hyp(dy);
                if len > 0.0 {
                    let (ex, ey) = (dx / len, dy / len);
                    let (rx, ry) = (sx - cx, sy - cy);
                    let s = (ex * rx + ey * ry, ex * ry - ey * rx);
                    self.emit_across(geo, f, (k + 1) % 3, vc, (m0, m1), s, w.sigma, origin);
                }
            }
        }
    }
}

/// Sub-intervals of `[lo, hi]` where one window is worse than the other (unused slots
/// are NaN), in increasing order.
type Pieces = [(f64, f64); 4];

/// Where on `[lo, hi]` (a stretch of the side both windows cover) window `a` is worse
/// than window `b`, and where `b` is worse than `a`; within [`TRIM_REL`] both are kept.
///
/// `g(t) = fa(t) − fb(t)` is the difference of two distance functions
/// `σ + √((t − sx)² + sy²)`. Its derivative is the difference of the cosines of the two
/// rays' angles with the side, `φ((t − a.sx)/|a.sy|) − φ((t − b.sx)/|b.sy|)` with `φ`
/// increasing, which vanishes only where `(t − a.sx)·|b.sy| = (t − b.sx)·|a.sy|`: `g` has
/// at most one critical point, so `[lo, hi]` splits into at most two stretches on which
/// `g` is monotone, each with at most one root. The roots are found on `g` itself
/// (bracketed Newton), never through the squared-twice quadratic: that quadratic is a
/// perfect square whenever the windows share a pseudo-source (`a.σ = b.σ`), so rounding
/// made its discriminant negative about half the time, the crossing was lost and a
/// window was cut where it was the shorter one (issue 13: 68.591919 vs 68.591326 mm).
fn compare(a: &Window, b: &Window, lo: f64, hi: f64) -> (Pieces, Pieces) {
    let g = |t: f64| -> (f64, f64, f64) {
        let (ua, ub) = (t - a.sx, t - b.sx);
        let (ra, rb) = (ua.hyp(a.sy), ub.hyp(b.sy));
        let (va, vb) = (a.sigma + ra, b.sigma + rb);
        let da = if ra > 0.0 { ua / ra } else { 0.0 };
        let db = if rb > 0.0 { ub / rb } else { 0.0 };
        (va - vb, da - db, TRIM_REL * va.abs().max(vb.abs()))
    };
    // +1: a worse, −1: b worse, 0: a tie within the tolerance.
    let class = |(v, _, tol): (f64, f64, f64)| {
        if v > tol {
            1
        } else if v < -tol {
            -1
        } else {
            0
        }
    };
    let (ya, yb) = (a.sy.abs(), b.sy.abs());
    let mut ends = [lo, hi, hi];
    let mut n_ends = 2;
    let den = yb - ya;
    if den != 0.0 {
        let critical = (a.sx * yb - b.sx * ya) / den;
        if critical > lo && critical < hi {
            ends = [lo, critical, hi];
            n_ends = 3;
        }
    }
    // Up to four classified pieces.
    let mut pieces = [(0.0, 0.0, 0i8); 4];
    let mut n = 0;
    let mut g_lo = g(lo);
    for s in 0..n_ends - 1 {
        let (x0, x1) = (ends[s], ends[s + 1]);
        let g_hi = g(x1);
        if !(x1 > x0) {
            g_lo = g_hi;
            continue;
        }
        if (g_lo.0 < 0.0 && g_hi.0 > 0.0) || (g_lo.0 > 0.0 && g_hi.0 < 0.0) {
            let r = monotone_root(&g, x0, x1, g_lo.0, g_hi.0);
            pieces[n] = (x0, r, class(g_lo));
            pieces[n + 1] = (r, x1, class(g_hi));
            n += 2;
        } else {
            // No sign change: the end farther from a tie decides the whole stretch.
            let c = if g_lo.0.abs() >= g_hi.0.abs() {
                class(g_lo)
            } else {
                class(g_hi)
            };
            pieces[n] = (x0, x1, c);
            n += 1;
        }
        g_lo = g_hi;
    }
    let mut a_worse = [(f64::NAN, f64::NAN); 4];
    let mut b_worse = [(f64::NAN, f64::NAN); 4];
    for (j, &(x0, x1, c)) in pieces[..n].iter().enumerate() {
        if !(x1 > x0) {
            continue;
        }
        match c {
            1 => a_worse[j] = (x0, x1),
            -1 => b_worse[j] = (x0, x1),
            _ => {}
        }
    }
    (a_worse, b_worse)
}

/// The root of `g` (value, derivative, _) on `[x0, x1]`, where `g` is monotone and
/// `g(x0) = g0`, `g(x1) = g1` have opposite signs: Newton steps kept inside a shrinking
/// bracket (bisection when a step would leave it).
fn monotone_root(g: &impl Fn(f64) -> (f64, f64, f64), x0: f64, x1: f64, g0: f64, g1: f64) -> f64 {
    let (mut lo, mut hi) = (x0, x1);
    let lo_positive = g0 > 0.0;
    // Secant start.
    let mut t = x0 - g0 * (x1 - x0) / (g1 - g0);
    if !(t > lo && t < hi) {
        t = 0.5 * (lo + hi);
    }
    for _ in 0..64 {
        let (v, d, _) = g(t);
        if v == 0.0 {
            return t;
        }
        if (v > 0.0) == lo_positive {
            lo = t;
        } else {
            hi = t;
        }
        let mut next = t - v / d;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - t).abs() <= 4.0 * f64::EPSILON * t.abs().max(x1.abs()).max(x0.abs())
            || next <= lo
            || next >= hi
        {
            return next.clamp(lo, hi);
        }
        t = next;
    }
    t
}

/// Removes from `[b0, b1]` the listed pieces that touch its ends.
fn cut_ends(b0: &mut f64, b1: &mut f64, pieces: &Pieces) {
    for _ in 0..pieces.len() {
        for &(x0, x1) in pieces {
            if x0.is_nan() {
                continue;
            }
            if x0 <= *b0 && x1 > *b0 {
                *b0 = x1;
            }
            if x1 >= *b1 && x0 < *b1 {
                *b1 = x0;
            }
        }
    }
}

/// Where the ray from the apex `(cx, cy)` of a side `(0,0)–(l,0)`, turned by `beta`
/// counter-clockwise from the direction to `(0, 0)`, meets the side, as a fraction of `l`.
fn ray_to_base(cx: f64, cy: f64, l: f64, beta: f64) -> f64 {
    let n = cx.hyp(cy);
    if !(n > 0.0) || !(l > 0.0) {
        return 0.0;
    }
    let (ux, uy) = (-cx / n, -cy / n);
    let (sb, cb) = beta.sin_cos();
    let (dx, dy) = (ux * cb - uy * sb, ux * sb + uy * cb);
    if !(dy < 0.0) {
        return if beta > 0.0 { 1.0 } else { 0.0 };
    }
    let x = cx + (-cy / dy) * dx;
    let mu = x / l;
    if mu.is_finite() {
        mu.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Where the ray from `S` through `(t, 0)` crosses segment `p0 → p1`, as a fraction in `[0, 1]`.
fn map_ray(sx: f64, sy: f64, t: f64, p0: [f64; 2], p1: [f64; 2]) -> f64 {
    let d = (t - sx, -sy);
    let e = (p1[0] - p0[0], p1[1] - p0[1]);
    let w = (sx - p0[0], sy - p0[1]);
    let cde = d.0 * e.1 - d.1 * e.0;
    let cdw = d.0 * w.1 - d.1 * w.0;
    let ee = e.0 * e.0 + e.1 * e.1;
    let mu = if cde.abs() > 1e-300 && (cdw / cde).is_finite() {
        cdw / cde
    } else if ee > 0.0 {
        ((t - p0[0]) * e.0 + (0.0 - p0[1]) * e.1) / ee
    } else {
        0.0
    };
    if mu.is_finite() {
        mu.clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Root of a non-increasing `h` with `h(lo) > 0 ≥ h(hi)` (approximately), by bisection.
fn bisect(h: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if h(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}
