//! Marching tetrahedra on a regular grid (Doi & Koide 1991; Treece et al. 1999).
//!
//! Each grid cube is split into the six tetrahedra of the Freudenthal (Kuhn) triangulation
//! around its main diagonal, which is the same in every cube, so the tetrahedra form a
//! conforming mesh. The zero set of the piecewise-linear interpolant of the field over
//! that mesh is a closed 2-manifold whenever no grid value is exactly zero (values within
//! `1e-9` of zero are moved to `+1e-9`, i.e. the iso-value is chosen off grid values).
//! Every surface vertex lies on a grid or tetrahedron edge whose ends have opposite signs,
//! identified by its two grid indices, so shared vertices are welded exactly. Triangles are
//! oriented so that `(b − a) × (c − a)` points from the negative (inside) corners to the
//! positive ones: outward.

use std::collections::HashMap;

use nalgebra::Point3;
use rayon::prelude::*;

/// A regular grid of field samples.
pub(crate) struct Grid {
    pub origin: [f64; 3],
    pub h: f64,
    pub n: [usize; 3],
    pub values: Vec<f64>,
}

impl Grid {
    fn index(&self, i: usize, j: usize, k: usize) -> usize {
        (k * self.n[1] + j) * self.n[0] + i
    }

    fn point(&self, idx: usize) -> [f64; 3] {
        let i = idx % self.n[0];
        let j = (idx / self.n[0]) % self.n[1];
        let k = idx / (self.n[0] * self.n[1]);
        [
            self.origin[0] + i as f64 * self.h,
            self.origin[1] + j as f64 * self.h,
            self.origin[2] + k as f64 * self.h,
        ]
    }

    /// Samples `field(p, column_data)` where `column(x, y)` is computed once per (x, y) column.
    pub fn sample<C: Sync + Send>(
        lo: [f64; 3],
        hi: [f64; 3],
        h: f64,
        column: impl Fn(f64, f64) -> C + Sync,
        field: impl Fn(&Point3<f64>, &C) -> f64 + Sync,
    ) -> Self {
        let n = [
            ((hi[0] - lo[0]) / h).ceil() as usize + 1,
            ((hi[1] - lo[1]) / h).ceil() as usize + 1,
            ((hi[2] - lo[2]) / h).ceil() as usize + 1,
        ];
        // Parallel over (x, y) columns; each column's values are written in k order, then
        // scattered into the k-major layout. Deterministic: no reductions.
        let columns: Vec<Vec<f64>> = (0..n[0] * n[1])
            .into_par_iter()
            .map(|c| {
                let i = c % n[0];
                let j = c / n[0];
                let x = lo[0] + i as f64 * h;
                let y = lo[1] + j as f64 * h;
                let cd = column(x, y);
                (0..n[2])
                    .map(|k| {
                        let z = lo[2] + k as f64 * h;
                        let mut v = field(&Point3::new(x, y, z), &cd);
                        if !v.is_finite() {
                            v = 1.0;
                        }
                        if v.abs() < 1e-9 {
                            v = 1e-9;
                        }
                        // The outer layer is always outside, so the surface is closed.
                        if i == 0
                            || j == 0
                            || k == 0
                            || i + 1 == n[0]
                            || j + 1 == n[1]
                            || k + 1 == n[2]
                        {
                            v = v.max(1e-3);
                        }
                        v
                    })
                    .collect()
            })
            .collect();
        let mut values = vec![0.0; n[0] * n[1] * n[2]];
        for (c, col) in columns.iter().enumerate() {
            for (k, v) in col.iter().enumerate() {
                values[k * n[0] * n[1] + c] = *v;
            }
        }
        Self {
            origin: lo,
            h,
            n,
            values,
        }
    }

    /// Extracts the zero set: positions and outward-wound triangles.
    pub fn extract(&self) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
        // Cube corner offsets (bit 0 = +x, bit 1 = +y, bit 2 = +z); the six tetrahedra are
        // the monotone paths from corner 0 to corner 7.
        const TETS: [[usize; 4]; 6] = [
            [0, 1, 3, 7],
            [0, 1, 5, 7],
            [0, 2, 3, 7],
            [0, 2, 6, 7],
            [0, 4, 5, 7],
            [0, 4, 6, 7],
        ];
        let mut positions: Vec<Point3<f64>> = Vec::new();
        let mut faces: Vec<[u32; 3]> = Vec::new();
        let mut edge_vertex: HashMap<(usize, usize), u32> = HashMap::new();
        let [nx, ny, nz] = self.n;
        for k in 0..nz - 1 {
            for j in 0..ny - 1 {
                for i in 0..nx - 1 {
                    let mut corner = [0usize; 8];
                    let mut any_in = false;
                    let mut any_out = false;
                    for (c, slot) in corner.iter_mut().enumerate() {
                        let idx = self.index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
                        *slot = idx;
                        if self.values[idx] < 0.0 {
                            any_in = true;
                        } else {
                            any_out = true;
                        }
                    }
                    if !(any_in && any_out) {
                        continue;
                    }
                    for tet in TETS {
                        let v = tet.map(|c| corner[c]);
                        self.polygonise(v, &mut positions, &mut faces, &mut edge_vertex);
                    }
                }
            }
        }
        (positions, faces)
    }

    fn polygonise(
        &self,
        v: [usize; 4],
        positions: &mut Vec<Point3<f64>>,
        faces: &mut Vec<[u32; 3]>,
        edge_vertex: &mut HashMap<(usize, usize), u32>,
    ) {
        let inside: Vec<usize> = v
            .iter()
            .copied()
            .filter(|&x| self.values[x] < 0.0)
            .collect();
        let outside: Vec<usize> = v
            .iter()
            .copied()
            .filter(|&x| self.values[x] >= 0.0)
            .collect();
        if inside.is_empty() || outside.is_empty() {
            return;
        }
        let mut vert = |a: usize, b: usize| -> u32 {
            let key = (a.min(b), a.max(b));
            if let Some(&id) = edge_vertex.get(&key) {
                return id;
            }
            let (fa, fb) = (self.values[key.0], self.values[key.1]);
            let t = fa / (fa - fb);
            let pa = self.point(key.0);
            let pb = self.point(key.1);
            let id = positions.len() as u32;
            positions.push(Point3::new(
                pa[0] + t * (pb[0] - pa[0]),
                pa[1] + t * (pb[1] - pa[1]),
                pa[2] + t * (pb[2] - pa[2]),
            ));
            edge_vertex.insert(key, id);
            id
        };
        // Orientation from the sign of the tetrahedron's determinant on integer grid
        // coordinates (exact): a triangle cut from the edges a→o_i has the orientation of
        // (o0, o1, o2) seen from a, so it faces away from a iff det(o0−a, o1−a, o2−a) > 0.
        let det = |p: usize, q: usize, r: usize, s: usize| -> i64 {
            let g = |x: usize| -> [i64; 3] {
                [
                    (x % self.n[0]) as i64,
                    ((x / self.n[0]) % self.n[1]) as i64,
                    (x / (self.n[0] * self.n[1])) as i64,
                ]
            };
            let (p, q, r, s) = (g(p), g(q), g(r), g(s));
            let u = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
            let v = [r[0] - p[0], r[1] - p[1], r[2] - p[2]];
            let w = [s[0] - p[0], s[1] - p[1], s[2] - p[2]];
            u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
                + u[2] * (v[0] * w[1] - v[1] * w[0])
        };
        match inside.len() {
            1 => {
                let a = inside[0];
                let (o0, o1, o2) = (outside[0], outside[1], outside[2]);
                let mut t = [vert(a, o0), vert(a, o1), vert(a, o2)];
                if det(a, o0, o1, o2) < 0 {
                    t.swap(1, 2);
                }
                faces.push(t);
            }
            3 => {
                let a = outside[0];
                let (i0, i1, i2) = (inside[0], inside[1], inside[2]);
                let mut t = [vert(i0, a), vert(i1, a), vert(i2, a)];
                // Must face towards a.
                if det(a, i0, i1, i2) > 0 {
                    t.swap(1, 2);
                }
                faces.push(t);
            }
            _ => {
                let (a, b) = (inside[0], inside[1]);
                let (c, d) = (outside[0], outside[1]);
                let ac = vert(a, c);
                let ad = vert(a, d);
                let bd = vert(b, d);
                let bc = vert(b, c);
                // For det(b−a, c−a, d−a) > 0 this order faces from {a, b} to {c, d}.
                if det(a, b, c, d) > 0 {
                    faces.push([ac, ad, bd]);
                    faces.push([ac, bd, bc]);
                } else {
                    faces.push([ac, bd, ad]);
                    faces.push([ac, bc, bd]);
                }
            }
        }
    }
}
