//! Intrinsic triangulations: a triangulation described only by its edge lengths, with
//! intrinsic edge flips to the **intrinsic Delaunay triangulation** (iDT).
//!
//! References: Bobenko & Springborn, "A discrete Laplace–Beltrami operator for simplicial
//! surfaces" (2007); Fisher, Springborn, Schröder, Bobenko, "An algorithm for the
//! construction of intrinsic Delaunay triangulations with applications to digital geometry
//! processing" (2006); Sharp, Soliman, Crane, "Navigating intrinsic triangulations" (2019);
//! Sharp & Crane, "A Laplacian for nonmanifold triangle meshes" (2020, §4.5 for the
//! *mollification* of degenerate triangles used here).
//!
//! The surface (its metric) never changes: a flip replaces the diagonal of the flat
//! quadrilateral formed by two triangles by the other diagonal, *measured within that flat
//! quadrilateral*, so the new edge runs across the surface, not through space. Vertices are
//! the mesh's vertices; faces and edges are identified by index, not by vertex pairs, so the
//! multi-edges and self-edges that flips can create are handled.
//!
//! ```text
//!        c                      c
//!       / \                    /|\
//!      / f0\                  / | \
//!     a-----b      flip      a f0|f1 b      f0 = (c, a, d), f1 = (d, b, c)
//!      \ f1/      ----->      \ | /
//!       \ /                    \|/
//!        d                      d
//! ```
//!
//! Conventions: faces are counter-clockwise; side `i` of a face joins corner `i` to corner
//! `(i + 1) % 3` (as in [`gnathos_mesh::Topology`]).

use gnathos_mesh::TriMesh;

const NONE: u32 = u32::MAX;

/// A triangulation of a mesh's vertices given by edge lengths, which intrinsic edge flips
/// can turn into the intrinsic Delaunay triangulation of the same surface.
#[derive(Debug, Clone)]
pub struct IntrinsicTriangulation {
    vertex_count: usize,
    faces: Vec<[u32; 3]>,
    face_edges: Vec<[u32; 3]>,
    edge_lengths: Vec<f64>,
    /// The (face * 3 + side) slots of each edge; `NONE` when absent.
    edge_sides: Vec<[u32; 2]>,
    flippable: Vec<bool>,
    mollification: f64,
    flips: usize,
}

/// Area of a triangle with side lengths `a`, `b`, `c`, by the numerically stable form of
/// Heron's formula (Kahan); 0 when the lengths violate the triangle inequality.
pub fn triangle_area(a: f64, b: f64, c: f64) -> f64 {
    let mut s = [a, b, c];
    s.sort_by(|x, y| y.total_cmp(x));
    let [a, b, c] = s;
    let q = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    if q > 0.0 {
        0.25 * q.sqrt()
    } else {
        0.0
    }
}

/// Cotangent of the angle opposite side `a` in a triangle with sides `a`, `b`, `c` and
/// area `area` (> 0).
#[inline]
pub fn cot_opposite(a: f64, b: f64, c: f64, area: f64) -> f64 {
    (b * b + c * c - a * a) / (4.0 * area)
}

impl IntrinsicTriangulation {
    /// The mesh's own triangulation with its Euclidean edge lengths, every length increased
    /// by the same small `δ` so that each triangle satisfies the triangle inequality with
    /// margin at least `mollify_factor × mean edge length` (Sharp & Crane 2020, §4.5).
    /// `δ = 0` when every triangle already does; degenerate (zero-area) triangles get a
    /// tiny positive area instead of infinite cotangents.
    ///
    /// An edge is flippable when exactly two distinct faces share it, traversing it in
    /// opposite directions; non-manifold, boundary and inconsistently wound edges stay.
    pub fn from_mesh(mesh: &TriMesh, mollify_factor: f64) -> Self {
        let topo = mesh.topology();
        let pos = mesh.positions();
        let faces: Vec<[u32; 3]> = mesh.faces().to_vec();
        let face_edges: Vec<[u32; 3]> = topo.face_edges().to_vec();
        let edges = topo.edges();
        let mut edge_lengths: Vec<f64> = edges
            .iter()
            .map(|&[a, b]| (pos[a as usize] - pos[b as usize]).norm())
            .collect();
        let mut edge_sides = vec![[NONE, NONE]; edges.len()];
        let mut side_count = vec![0u32; edges.len()];
        for (f, fe) in face_edges.iter().enumerate() {
            for (i, &e) in fe.iter().enumerate() {
                let k = side_count[e as usize];
                if k < 2 {
                    edge_sides[e as usize][k as usize] = (f * 3 + i) as u32;
                }
                side_count[e as usize] = k.saturating_add(1);
            }
        }
        let mut flippable = vec![false; edges.len()];
        for e in 0..edges.len() {
            if side_count[e] != 2 {
                continue;
            }
            let [s0, s1] = edge_sides[e];
            let (f0, i0) = ((s0 / 3) as usize, (s0 % 3) as usize);
            let (f1, i1) = ((s1 / 3) as usize, (s1 % 3) as usize);
            if f0 == f1 || has_repeated_vertex(&faces[f0]) || has_repeated_vertex(&faces[f1]) {
                continue;
            }
            let (a0, b0) = (faces[f0][i0], faces[f0][(i0 + 1) % 3]);
            let (a1, b1) = (faces[f1][i1], faces[f1][(i1 + 1) % 3]);
            flippable[e] = a0 == b1 && b0 == a1;
        }
        // Mollification.
        let mean = if edge_lengths.is_empty() {
            0.0
        } else {
            edge_lengths.iter().sum::<f64>() / edge_lengths.len() as f64
        };
        let eps = mollify_factor.max(0.0) * mean;
        let mut delta: f64 = 0.0;
        for fe in &face_edges {
            let l = fe.map(|e| edge_lengths[e as usize]);
            for k in 0..3 {
                let slack = l[(k + 1) % 3] + l[(k + 2) % 3] - l[k];
                delta = delta.max(eps - slack);
            }
        }
        if delta > 0.0 {
            for l in &mut edge_lengths {
                *l += delta;
            }
        }
        Self {
            vertex_count: mesh.vertex_count(),
            faces,
            face_edges,
            edge_lengths,
            edge_sides,
            flippable,
            mollification: delta.max(0.0),
            flips: 0,
        }
    }

    /// Number of vertices (the mesh's).
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    /// Faces (vertex triples, counter-clockwise); after flips these are intrinsic triangles.
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }

    /// Edge index of each face side (side `i` joins corner `i` and `(i + 1) % 3`).
    pub fn face_edges(&self) -> &[[u32; 3]] {
        &self.face_edges
    }

    /// Intrinsic length of every edge (mm).
    pub fn edge_lengths(&self) -> &[f64] {
        &self.edge_lengths
    }

    /// The length `δ` added to every edge by mollification (0 when none was needed).
    pub fn mollification(&self) -> f64 {
        self.mollification
    }

    /// Number of flips performed so far.
    pub fn flip_count(&self) -> usize {
        self.flips
    }

    /// The three side lengths of face `f`, side `i` first at index `i`.
    pub fn face_lengths(&self, f: usize) -> [f64; 3] {
        self.face_edges[f].map(|e| self.edge_lengths[e as usize])
    }

    /// Intrinsic area of face `f`.
    pub fn face_area(&self, f: usize) -> f64 {
        let [a, b, c] = self.face_lengths(f);
        triangle_area(a, b, c)
    }

    /// Cotangent weight `½ (cot α + cot β)` of every edge, where α, β are the angles
    /// opposite it (one angle on a boundary edge). Zero-area faces contribute nothing.
    pub fn cotan_weights(&self) -> Vec<f64> {
        let mut w = vec![0.0; self.edge_lengths.len()];
        for f in 0..self.faces.len() {
            let l = self.face_lengths(f);
            let area = triangle_area(l[0], l[1], l[2]);
            if area <= 0.0 {
                continue;
            }
            for i in 0..3 {
                let cot = cot_opposite(l[i], l[(i + 1) % 3], l[(i + 2) % 3], area);
                w[self.face_edges[f][i] as usize] += 0.5 * cot;
            }
        }
        w
    }

    /// Sum of the cotangents of the angles opposite edge `e` (≥ 0 means locally Delaunay).
    fn cot_sum(&self, e: usize) -> f64 {
        let mut s = 0.0;
        for &slot in &self.edge_sides[e] {
            if slot == NONE {
                continue;
            }
            let (f, i) = ((slot / 3) as usize, (slot % 3) as usize);
            let l = self.face_lengths(f);
            let area = triangle_area(l[0], l[1], l[2]);
            if area <= 0.0 {
                return f64::INFINITY; // never flip around a degenerate face
            }
            s += cot_opposite(l[i], l[(i + 1) % 3], l[(i + 2) % 3], area);
        }
        s
    }

    /// True when every flippable edge is locally Delaunay (cotangent sum ≥ `-tolerance`).
    pub fn is_delaunay(&self, tolerance: f64) -> bool {
        (0..self.edge_lengths.len()).all(|e| !self.flippable[e] || self.cot_sum(e) >= -tolerance)
    }

    /// Flips edges until every flippable edge is locally Delaunay (opposite angles sum to at
    /// most π), or `max_flips` flips were made. Returns the number of flips made by this call.
    ///
    /// Terminates in exact arithmetic (Bobenko & Springborn 2007); `max_flips` guards
    /// against floating-point cycling.
    pub fn flip_to_delaunay(&mut self, max_flips: usize) -> usize {
        const TOLERANCE: f64 = 1e-10;
        let ne = self.edge_lengths.len();
        let mut stack: Vec<u32> = (0..ne as u32)
            .filter(|&e| self.flippable[e as usize])
            .collect();
        let mut queued = self.flippable.clone();
        let mut made = 0usize;
        while let Some(e) = stack.pop() {
            let e = e as usize;
            queued[e] = false;
            if self.cot_sum(e) >= -TOLERANCE {
                continue;
            }
            if made >= max_flips {
                break;
            }
            let Some(neighbours) = self.flip(e) else {
                continue;
            };
            made += 1;
            for n in neighbours {
                let n = n as usize;
                if self.flippable[n] && !queued[n] {
                    queued[n] = true;
                    stack.push(n as u32);
                }
            }
        }
        self.flips += made;
        made
    }

    /// Flips edge `e` (see the module figure); returns the four edges around the quad, or
    /// `None` if the flip is not possible here.
    fn flip(&mut self, e: usize) -> Option<[u32; 4]> {
        let [s0, s1] = self.edge_sides[e];
        if s0 == NONE || s1 == NONE {
            return None;
        }
        let (f0, i0) = ((s0 / 3) as usize, (s0 % 3) as usize);
        let (f1, i1) = ((s1 / 3) as usize, (s1 % 3) as usize);
        if f0 == f1 {
            return None;
        }
        let (fa, fb) = (self.faces[f0], self.faces[f1]);
        let (a, b, c) = (fa[i0], fa[(i0 + 1) % 3], fa[(i0 + 2) % 3]);
        let d = fb[(i1 + 2) % 3];
        if fb[i1] != b || fb[(i1 + 1) % 3] != a {
            return None;
        }
        let (ea, eb) = (self.face_edges[f0], self.face_edges[f1]);
        let (e_bc, e_ca) = (ea[(i0 + 1) % 3], ea[(i0 + 2) % 3]);
        let (e_ad, e_db) = (eb[(i1 + 1) % 3], eb[(i1 + 2) % 3]);
        let l = |x: u32| self.edge_lengths[x as usize];
        let (l_ab, l_bc, l_ca, l_ad, l_db) = (l(e as u32), l(e_bc), l(e_ca), l(e_ad), l(e_db));
        if l_ab <= 0.0 {
            return None;
        }
        // Lay the quad out flat: a = (0, 0), b = (l_ab, 0), c above, d below.
        let cx = (l_ab * l_ab + l_ca * l_ca - l_bc * l_bc) / (2.0 * l_ab);
        let cy = (l_ca * l_ca - cx * cx).max(0.0).sqrt();
        let dx = (l_ab * l_ab + l_ad * l_ad - l_db * l_db) / (2.0 * l_ab);
        let dy = -(l_ad * l_ad - dx * dx).max(0.0).sqrt();
        let l_cd = (cx - dx).hypot(cy - dy);
        // Both new triangles must have positive area (true when α + β > π).
        if l_cd.is_nan()
            || l_cd <= 0.0
            || triangle_area(l_ca, l_ad, l_cd) <= 0.0
            || triangle_area(l_db, l_bc, l_cd) <= 0.0
        {
            return None;
        }
        let slot = |f: usize, i: usize| (f * 3 + i) as u32;
        let moves = [
            (e_ca, slot(f0, (i0 + 2) % 3), slot(f0, 0)),
            (e_ad, slot(f1, (i1 + 1) % 3), slot(f0, 1)),
            (e_db, slot(f1, (i1 + 2) % 3), slot(f1, 0)),
            (e_bc, slot(f0, (i0 + 1) % 3), slot(f1, 1)),
        ];
        for &(edge, old, new) in &moves {
            for s in &mut self.edge_sides[edge as usize] {
                if *s == old {
                    *s = new;
                    break;
                }
            }
        }
        self.faces[f0] = [c, a, d];
        self.face_edges[f0] = [e_ca, e_ad, e as u32];
        self.faces[f1] = [d, b, c];
        self.face_edges[f1] = [e_db, e_bc, e as u32];
        self.edge_sides[e] = [slot(f0, 2), slot(f1, 2)];
        self.edge_lengths[e] = l_cd;
        Some([e_ca, e_ad, e_db, e_bc])
    }

    /// Lumped (barycentric) mass: one third of the intrinsic area of each incident face.
    pub fn vertex_areas(&self) -> Vec<f64> {
        let mut m = vec![0.0; self.vertex_count];
        for (f, tri) in self.faces.iter().enumerate() {
            let a = self.face_area(f) / 3.0;
            for &v in tri {
                m[v as usize] += a;
            }
        }
        m
    }
}

fn has_repeated_vertex(f: &[u32; 3]) -> bool {
    f[0] == f[1] || f[1] == f[2] || f[0] == f[2]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heron_right_triangle() {
        assert!((triangle_area(3.0, 4.0, 5.0) - 6.0).abs() < 1e-12);
        assert_eq!(triangle_area(1.0, 1.0, 3.0), 0.0);
    }

    #[test]
    fn flip_of_a_thin_rhombus_gives_the_short_diagonal() {
        // Rhombus with the long diagonal a-b = 2 and short diagonal c-d = 0.2, split along a-b.
        let mesh = TriMesh::from_arrays(
            &[
                [-1.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 0.1, 0.0],
                [0.0, -0.1, 0.0],
            ],
            &[[0, 1, 2], [1, 0, 3]],
        )
        .unwrap();
        let mut t = IntrinsicTriangulation::from_mesh(&mesh, 0.0);
        assert!(!t.is_delaunay(0.0));
        assert_eq!(t.flip_to_delaunay(100), 1);
        assert!(t.is_delaunay(1e-12));
        let total: f64 = (0..2).map(|f| t.face_area(f)).sum();
        assert!((total - 0.2).abs() < 1e-12);
        assert!(t.edge_lengths().iter().any(|&l| (l - 0.2).abs() < 1e-12));
    }
}
