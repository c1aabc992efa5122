//! Isotropic remeshing of a closed manifold triangle mesh onto an implicit surface
//! (Botsch & Kobbelt 2004, "A remeshing approach to multiresolution modeling"):
//! split edges longer than 4/3 L, collapse edges shorter than 4/5 L (link condition, no
//! normal flips, no new long edges), flip edges towards valence 6 and larger minimum
//! angles, tangential relaxation, and projection onto the zero set of the field.
//! Every operation keeps the mesh a closed oriented 2-manifold of the same genus.
//!
//! Half-edge convention: half-edge `h` points to `head[h]`; its face is the triangle
//! `h → next[h] → next[next[h]]`, counter-clockwise seen from outside.

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

const NONE: u32 = u32::MAX;

pub(crate) struct HalfEdgeMesh {
    pub pos: Vec<Point3<f64>>,
    v_he: Vec<u32>,
    head: Vec<u32>,
    next: Vec<u32>,
    twin: Vec<u32>,
    face: Vec<u32>,
    f_he: Vec<u32>,
}

impl HalfEdgeMesh {
    /// Builds from a closed manifold, consistently wound triangle list; `None` otherwise.
    pub fn new(pos: Vec<Point3<f64>>, faces: &[[u32; 3]]) -> Option<Self> {
        let nh = faces.len() * 3;
        let mut m = Self {
            v_he: vec![NONE; pos.len()],
            pos,
            head: vec![NONE; nh],
            next: vec![NONE; nh],
            twin: vec![NONE; nh],
            face: vec![NONE; nh],
            f_he: vec![NONE; faces.len()],
        };
        let mut map = std::collections::HashMap::with_capacity(nh);
        for (f, t) in faces.iter().enumerate() {
            for k in 0..3 {
                let h = 3 * f + k;
                let from = t[k];
                let to = t[(k + 1) % 3];
                m.head[h] = to;
                m.next[h] = (3 * f + (k + 1) % 3) as u32;
                m.face[h] = f as u32;
                if m.v_he[from as usize] == NONE {
                    m.v_he[from as usize] = h as u32;
                }
                if map.insert((from, to), h as u32).is_some() {
                    return None;
                }
            }
            m.f_he[f] = (3 * f) as u32;
        }
        for (f, t) in faces.iter().enumerate() {
            for k in 0..3 {
                let from = t[k];
                let to = t[(k + 1) % 3];
                m.twin[3 * f + k] = *map.get(&(to, from))?;
            }
        }
        if m.v_he.contains(&NONE) {
            return None;
        }
        Some(m)
    }

    fn tail(&self, h: u32) -> u32 {
        self.head[self.twin[h as usize] as usize]
    }

    fn nxt(&self, h: u32) -> u32 {
        self.next[h as usize]
    }

    fn prev(&self, h: u32) -> u32 {
        self.nxt(self.nxt(h))
    }

    fn alive_he(&self, h: usize) -> bool {
        self.head[h] != NONE
    }

    /// Outgoing half-edges of `v`, in order around it.
    fn outgoing(&self, v: u32, out: &mut Vec<u32>) {
        out.clear();
        let start = self.v_he[v as usize];
        let mut h = start;
        loop {
            out.push(h);
            h = self.nxt(self.twin[h as usize]);
            if h == start || out.len() > 1000 {
                break;
            }
        }
    }

    fn valence(&self, v: u32) -> usize {
        let start = self.v_he[v as usize];
        let mut h = start;
        let mut n = 0;
        loop {
            n += 1;
            h = self.nxt(self.twin[h as usize]);
            if h == start || n > 1000 {
                break;
            }
        }
        n
    }

    fn len(&self, h: u32) -> f64 {
        (self.pos[self.head[h as usize] as usize] - self.pos[self.tail(h) as usize]).norm()
    }

    fn tri_normal(&self, a: u32, b: u32, c: u32) -> Vector3<f64> {
        let (pa, pb, pc) = (
            self.pos[a as usize],
            self.pos[b as usize],
            self.pos[c as usize],
        );
        (pb - pa).cross(&(pc - pa))
    }

    fn split(&mut self, h: u32) {
        let t = self.twin[h as usize];
        let h1 = self.nxt(h);
        let h2 = self.nxt(h1);
        let t1 = self.nxt(t);
        let t2 = self.nxt(t1);
        let a = self.tail(h);
        let b = self.head[h as usize];
        let c = self.head[h1 as usize];
        let d = self.head[t1 as usize];
        let f0 = self.face[h as usize];
        let f1 = self.face[t as usize];
        let m = self.pos.len() as u32;
        self.pos.push(Point3::from(
            (self.pos[a as usize].coords + self.pos[b as usize].coords) * 0.5,
        ));
        self.v_he.push(NONE);
        let base = self.head.len() as u32;
        let (e0, e0t, e1, e2, e2t, e3) = (base, base + 1, base + 2, base + 3, base + 4, base + 5);
        for _ in 0..6 {
            self.head.push(NONE);
            self.next.push(NONE);
            self.twin.push(NONE);
            self.face.push(NONE);
        }
        let f2 = self.f_he.len() as u32;
        let f3 = f2 + 1;
        self.f_he.push(NONE);
        self.f_he.push(NONE);
        let set = |s: &mut Self, e: u32, hd: u32, nx: u32, tw: u32, f: u32| {
            s.head[e as usize] = hd;
            s.next[e as usize] = nx;
            s.twin[e as usize] = tw;
            s.face[e as usize] = f;
        };
        // f0 = (a, m, c): h, e0, h2
        set(self, h, m, e0, e3, f0);
        set(self, e0, c, h2, e0t, f0);
        self.next[h2 as usize] = h;
        // f2 = (m, b, c): e1, h1, e0t
        set(self, e1, b, h1, t, f2);
        self.next[h1 as usize] = e0t;
        self.face[h1 as usize] = f2;
        set(self, e0t, m, e1, e0, f2);
        // f1 = (b, m, d): t, e2, t2
        set(self, t, m, e2, e1, f1);
        set(self, e2, d, t2, e2t, f1);
        self.next[t2 as usize] = t;
        // f3 = (m, a, d): e3, t1, e2t
        set(self, e3, a, t1, h, f3);
        self.next[t1 as usize] = e2t;
        self.face[t1 as usize] = f3;
        set(self, e2t, m, e3, e2, f3);
        self.f_he[f0 as usize] = h;
        self.f_he[f1 as usize] = t;
        self.f_he[f2 as usize] = e1;
        self.f_he[f3 as usize] = e3;
        self.v_he[m as usize] = e0;
        let _ = d;
    }

    /// Collapses the edge of `h` (a → b) into its midpoint if that keeps the mesh a
    /// manifold, creates no edge longer than `max_len` and flips no face normal.
    fn try_collapse(
        &mut self,
        h: u32,
        max_len: f64,
        ring_a: &mut Vec<u32>,
        ring_b: &mut Vec<u32>,
    ) -> bool {
        let t = self.twin[h as usize];
        let h1 = self.nxt(h);
        let h2 = self.nxt(h1);
        let t1 = self.nxt(t);
        let t2 = self.nxt(t1);
        let a = self.tail(h);
        let b = self.head[h as usize];
        let c = self.head[h1 as usize];
        let d = self.head[t1 as usize];
        if c == d || self.valence(c) <= 3 || self.valence(d) <= 3 {
            return false;
        }
        if self.valence(a) + self.valence(b) < 8 + 2 {
            // Would create a vertex of valence < 4 (or a tetrahedron-like pinch).
            return false;
        }
        self.outgoing(a, ring_a);
        self.outgoing(b, ring_b);
        // Link condition: common neighbours are exactly c and d.
        let mut common = 0;
        for &ea in ring_a.iter() {
            let x = self.head[ea as usize];
            if ring_b.iter().any(|&eb| self.head[eb as usize] == x) {
                if x != c && x != d {
                    return false;
                }
                common += 1;
            }
        }
        if common != 2 {
            return false;
        }
        let mid = Point3::from((self.pos[a as usize].coords + self.pos[b as usize].coords) * 0.5);
        // Geometric checks on every face around a or b except the two removed ones.
        for (v, ring) in [(a, &*ring_a), (b, &*ring_b)] {
            for &e in ring.iter() {
                let x = self.head[e as usize];
                if x != a && x != b && (self.pos[x as usize] - mid).norm() > max_len {
                    return false;
                }
                let f = self.face[e as usize];
                if f == self.face[h as usize] || f == self.face[t as usize] {
                    continue;
                }
                let e1 = self.nxt(e);
                let p = self.head[e as usize];
                let q = self.head[e1 as usize];
                let before = self.tri_normal(v, p, q);
                let pm = |u: u32, s: &Self| {
                    if u == a || u == b {
                        mid
                    } else {
                        s.pos[u as usize]
                    }
                };
                let (pv, pp, pq) = (mid, pm(p, self), pm(q, self));
                let after = (pp - pv).cross(&(pq - pv));
                let (lb, la) = (before.norm(), after.norm());
                if la < 1e-12 || before.dot(&after) < 0.5 * lb * la {
                    return false;
                }
            }
        }
        // Surgery.
        let o1 = self.twin[h1 as usize];
        let o2 = self.twin[h2 as usize];
        let ot1 = self.twin[t1 as usize];
        let ot2 = self.twin[t2 as usize];
        for &e in ring_a.iter() {
            let tw = self.twin[e as usize];
            self.head[tw as usize] = b;
        }
        self.twin[o1 as usize] = o2;
        self.twin[o2 as usize] = o1;
        self.twin[ot1 as usize] = ot2;
        self.twin[ot2 as usize] = ot1;
        self.v_he[b as usize] = ot2;
        self.v_he[c as usize] = o1;
        self.v_he[d as usize] = ot1;
        self.v_he[a as usize] = NONE;
        self.pos[b as usize] = mid;
        let f0 = self.face[h as usize];
        let f1 = self.face[t as usize];
        for e in [h, h1, h2, t, t1, t2] {
            self.head[e as usize] = NONE;
            self.next[e as usize] = NONE;
            self.twin[e as usize] = NONE;
            self.face[e as usize] = NONE;
        }
        self.f_he[f0 as usize] = NONE;
        self.f_he[f1 as usize] = NONE;
        true
    }

    /// Flips the edge of `h` (a → b, opposite c and d) to c–d.
    fn flip(&mut self, h: u32) {
        let t = self.twin[h as usize];
        let h1 = self.nxt(h);
        let h2 = self.nxt(h1);
        let t1 = self.nxt(t);
        let t2 = self.nxt(t1);
        let a = self.tail(h);
        let b = self.head[h as usize];
        let c = self.head[h1 as usize];
        let d = self.head[t1 as usize];
        let f0 = self.face[h as usize];
        let f1 = self.face[t as usize];
        // f0 = (c, a, d): h2, t1, h(d→c)
        self.head[h as usize] = c;
        self.next[h2 as usize] = t1;
        self.next[t1 as usize] = h;
        self.next[h as usize] = h2;
        self.face[t1 as usize] = f0;
        // f1 = (d, b, c): t2, h1, t(c→d)
        self.head[t as usize] = d;
        self.next[t2 as usize] = h1;
        self.next[h1 as usize] = t;
        self.next[t as usize] = t2;
        self.face[h1 as usize] = f1;
        self.f_he[f0 as usize] = h;
        self.f_he[f1 as usize] = t;
        self.v_he[a as usize] = t1;
        self.v_he[b as usize] = h1;
    }

    fn is_edge(&self, u: u32, v: u32, ring: &mut Vec<u32>) -> bool {
        self.outgoing(u, ring);
        ring.iter().any(|&e| self.head[e as usize] == v)
    }

    /// Cosine of the smallest angle of a triangle, negated (larger is better).
    fn min_angle(pa: &[f64; 3], pb: &[f64; 3], pc: &[f64; 3]) -> f64 {
        let ang = |p: &[f64; 3], q: &[f64; 3], r: &[f64; 3]| {
            let u = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
            let v = [r[0] - p[0], r[1] - p[1], r[2] - p[2]];
            let uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
            let vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
            let c = (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / (uu * vv).sqrt().max(1e-300);
            c.clamp(-1.0, 1.0)
        };
        -ang(pa, pb, pc).max(ang(pb, pc, pa)).max(ang(pc, pa, pb))
    }

    fn p3(&self, v: u32) -> [f64; 3] {
        let p = &self.pos[v as usize];
        [p.x, p.y, p.z]
    }

    /// Min-angle scores (before, after) of flipping `h`, without any validity check.
    fn flip_scores(&self, h: u32) -> (f64, f64) {
        let t = self.twin[h as usize];
        let a = self.p3(self.tail(h));
        let b = self.p3(self.head[h as usize]);
        let c = self.p3(self.head[self.nxt(h) as usize]);
        let d = self.p3(self.head[self.nxt(t) as usize]);
        let before = Self::min_angle(&a, &b, &c).min(Self::min_angle(&b, &a, &d));
        let after = Self::min_angle(&c, &a, &d).min(Self::min_angle(&d, &b, &c));
        (before, after)
    }

    /// Whether flipping `h` keeps the mesh manifold and the two new faces facing outwards.
    fn flip_valid(&self, h: u32, ring: &mut Vec<u32>) -> bool {
        let t = self.twin[h as usize];
        let h1 = self.nxt(h);
        let t1 = self.nxt(t);
        let a = self.tail(h);
        let b = self.head[h as usize];
        let c = self.head[h1 as usize];
        let d = self.head[t1 as usize];
        if c == d || self.valence(a) <= 3 || self.valence(b) <= 3 || self.is_edge(c, d, ring) {
            return false;
        }
        let n0 = self.tri_normal(a, b, c);
        let n1 = self.tri_normal(b, a, d);
        let m0 = self.tri_normal(c, a, d);
        let m1 = self.tri_normal(d, b, c);
        let (l0, l1) = (n0.norm(), n1.norm());
        if l0 == 0.0 || l1 == 0.0 {
            return false;
        }
        let avg = n0 / l0 + n1 / l1;
        !(m0.dot(&avg) <= 0.0 || m1.dot(&avg) <= 0.0 || m0.dot(&m1) < 0.5 * m0.norm() * m1.norm())
    }

    pub fn split_long(&mut self, high: f64) -> usize {
        let mut count = 0;
        for _ in 0..6 {
            let n = self.head.len();
            let mut any = false;
            for h in 0..n {
                if !self.alive_he(h) || (self.twin[h] as usize) < h {
                    continue;
                }
                if self.len(h as u32) > high {
                    self.split(h as u32);
                    count += 1;
                    any = true;
                }
            }
            if !any {
                break;
            }
        }
        count
    }

    pub fn collapse_short(&mut self, low: f64, high: f64) -> usize {
        let mut ra = Vec::new();
        let mut rb = Vec::new();
        let mut count = 0;
        for _ in 0..4 {
            let mut any = false;
            for h in 0..self.head.len() {
                if !self.alive_he(h) || (self.twin[h] as usize) < h {
                    continue;
                }
                if self.len(h as u32) < low && self.try_collapse(h as u32, high, &mut ra, &mut rb) {
                    count += 1;
                    any = true;
                }
            }
            if !any {
                break;
            }
        }
        count
    }

    pub fn equalize_valence(&mut self) -> usize {
        let mut ring = Vec::new();
        let mut count = 0;
        for h in 0..self.head.len() {
            if !self.alive_he(h) || (self.twin[h] as usize) < h {
                continue;
            }
            let h = h as u32;
            let t = self.twin[h as usize];
            let a = self.tail(h);
            let b = self.head[h as usize];
            let c = self.head[self.nxt(h) as usize];
            let d = self.head[self.nxt(t) as usize];
            let dev = |v: [i64; 4]| v.iter().map(|x| (x - 6) * (x - 6)).sum::<i64>();
            let va = [a, b, c, d].map(|v| self.valence(v) as i64);
            let before = dev(va);
            let after = dev([va[0] - 1, va[1] - 1, va[2] + 1, va[3] + 1]);
            if after < before {
                let (ang_before, ang_after) = self.flip_scores(h);
                // Do not let valence flips ruin triangle shapes.
                if ang_after >= ang_before - 0.05 && self.flip_valid(h, &mut ring) {
                    self.flip(h);
                    count += 1;
                }
            }
        }
        count
    }

    pub fn improve_angles(&mut self) -> usize {
        let mut ring = Vec::new();
        let mut count = 0;
        for h in 0..self.head.len() {
            if !self.alive_he(h) || (self.twin[h] as usize) < h {
                continue;
            }
            let (before, after) = self.flip_scores(h as u32);
            if after > before + 1e-3 && self.flip_valid(h as u32, &mut ring) {
                self.flip(h as u32);
                count += 1;
            }
        }
        count
    }

    /// Jacobi tangential relaxation towards the area-weighted neighbour centroid, then
    /// `project` on every vertex.
    pub fn relax_and_project(
        &mut self,
        project: &(dyn Fn(&Point3<f64>) -> Point3<f64> + Sync),
        relax: bool,
    ) {
        let nv = self.pos.len();
        let new: Vec<Point3<f64>> = (0..nv)
            .into_par_iter()
            .map(|v| {
                let p = self.pos[v];
                if self.v_he[v] == NONE {
                    return p;
                }
                if !relax {
                    return project(&p);
                }
                let mut ring = Vec::new();
                self.outgoing(v as u32, &mut ring);
                let mut nrm = Vector3::zeros();
                let mut cen = Vector3::zeros();
                let mut wsum = 0.0;
                for &e in &ring {
                    let x = self.head[e as usize];
                    let y = self.head[self.nxt(e) as usize];
                    let n = self.tri_normal(v as u32, x, y);
                    let area = n.norm();
                    nrm += n;
                    let centroid =
                        (p.coords + self.pos[x as usize].coords + self.pos[y as usize].coords)
                            / 3.0;
                    cen += centroid * area;
                    wsum += area;
                }
                if wsum <= 0.0 || nrm.norm() == 0.0 {
                    return project(&p);
                }
                let nrm = nrm.normalize();
                let d = cen / wsum - p.coords;
                let q = p + (d - nrm * nrm.dot(&d));
                project(&q)
            })
            .collect();
        self.pos = new;
    }

    pub fn vertex_count(&self) -> usize {
        self.v_he.iter().filter(|&&h| h != NONE).count()
    }

    /// Compacted positions and faces.
    pub fn to_arrays(&self) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
        let mut remap = vec![NONE; self.pos.len()];
        let mut pos = Vec::new();
        for (v, &h) in self.v_he.iter().enumerate() {
            if h != NONE {
                remap[v] = pos.len() as u32;
                pos.push(self.pos[v]);
            }
        }
        let mut faces = Vec::new();
        for &h in &self.f_he {
            if h == NONE {
                continue;
            }
            let h1 = self.nxt(h);
            let h2 = self.prev(h);
            faces.push([
                remap[self.head[h2 as usize] as usize],
                remap[self.head[h as usize] as usize],
                remap[self.head[h1 as usize] as usize],
            ]);
        }
        (pos, faces)
    }
}

/// Remeshes towards edge length `target` with `iterations` passes.
pub(crate) fn remesh(
    mesh: &mut HalfEdgeMesh,
    target: f64,
    iterations: usize,
    project: &(dyn Fn(&Point3<f64>) -> Point3<f64> + Sync),
) {
    let low = 0.8 * target;
    let high = 4.0 / 3.0 * target;
    for _ in 0..iterations {
        mesh.split_long(high);
        mesh.collapse_short(low, high);
        mesh.equalize_valence();
        mesh.improve_angles();
        mesh.relax_and_project(project, true);
    }
}
