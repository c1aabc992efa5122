//! Heat-method geodesic distances (Crane, Weischedel, Wardetzky, "Geodesics in heat",
//! ACM TOG 32(5), 2013; "The heat method for distance computation", CACM 2017).
//!
//! Three steps, two of them prefactored sparse Cholesky solves:
//!
//! 1. **diffuse** heat from the sources for a short time `t`: `(M + t L) u = δ` (one
//!    backward-Euler step; `M` lumped mass, `L` cotangent Laplacian, positive semi-definite);
//! 2. **normalise** its gradient on every triangle: `X = −∇u / |∇u|`;
//! 3. **integrate**: solve the Poisson equation `L φ = ∇·X`, and shift `φ` so that it is 0
//!    at the sources.
//!
//! ## Choices made here
//! - **Laplacian: intrinsic Delaunay** by default ([`HeatLaplacian::IntrinsicDelaunay`]):
//!   the mesh's edge lengths are mollified (every length `+ δ`, Sharp & Crane 2020 §4.5, so
//!   zero-area triangles cannot produce infinite cotangents) and edges are flipped
//!   *intrinsically* until the triangulation is Delaunay (Fisher et al. 2006, Sharp, Soliman,
//!   Crane 2019) — see [`intrinsic`]. All cotangent weights are then non-negative, so the
//!   heat step obeys a maximum principle even on scans with slivers. Gradient, divergence,
//!   mass and Laplacian all use the intrinsic triangulation. [`HeatLaplacian::Cotan`] keeps
//!   the mesh's own triangles (the plain cotangent Laplacian), for comparison.
//! - **Time step** `t = m h²`, `h` the mean edge length of the mesh, `m` =
//!   [`HeatOptions::time_factor`] (default 1, as the paper recommends).
//! - **Boundary conditions** on open meshes ([`HeatBoundary`]): the paper's suggestion,
//!   the average of the Neumann and Dirichlet heat solutions, is the default
//!   ([`HeatBoundary::Mixed`]); on closed meshes all three coincide and only one
//!   factorization is made.
//! - **Poisson solve**: the Laplacian is singular (constants on each connected component);
//!   one vertex per component is *grounded* by adding its own diagonal value to it. Because
//!   the divergence sums to zero on each component, this gives exactly the solution that is
//!   0 at the grounded vertex, with no regularisation error, and it keeps the matrix on the
//!   same sparsity pattern as the heat step, so one symbolic factorization (AMD ordering)
//!   serves every factor.
//! - **Sources inside faces** spread their unit heat over the face's corners by their
//!   barycentric weights; the result is shifted so the smallest value at a source is 0.
//! - **Bounds** (on by default, [`HeatOptions::clamp_to_euclidean`]): a surface path is
//!   never shorter than the straight segment, so each value is raised to at least the
//!   Euclidean distance to the nearest source; the corners of a source's own face are at
//!   exactly their straight-line distance (the segment lies in the flat face). Both only move
//!   values towards the truth.
//!
//! Distances are in mesh units (mm), `f64::INFINITY` on vertices that no face uses or that
//! lie on components without a source.
//!
//! ## Accuracy (approximate method)
//! Mean relative error against exact MMP distances (pygeodesic) on the real mandibles of
//! `shared/data/real`, 3 sources × ~400 targets each (`tests/heat_real.rs`, `HEAT_TABLE=1`):
//!
//! | mesh (V) | cotan m=0.5 | cotan m=1 | iDT m=0.25 | iDT m=0.5 | **iDT m=1** | iDT m=2 |
//! |---|---|---|---|---|---|---|
//! | CorticalBone (21,472) | 3.8 % | 4.0 % | 3.8 % | 3.8 % | 4.0 % (max 8.8 mm) | 4.6 % |
//! | Bone_A (18,113) | 2.5 % | 1.8 % | 2.4 % | 1.7 % | 1.6 % (max 5.0 mm) | 2.1 % |
//! | Sapien (5,000) | 7.1 % | 1.8 % | 1.7 % | 1.4 % | 2.2 % (max 9.2 mm) | 3.2 % |
//! | Arago13 (5,000) | 4.4 % | 2.8 % | 2.2 % | 2.4 % | 3.3 % (max 11.4 mm) | 4.5 % |
//! | Mauer (5,000) | 2.6 % | 2.5 % | 2.0 % | 2.1 % | 2.8 % (max 11.9 mm) | 3.7 % |
//!
//! Intrinsic Delaunay makes short time steps usable (plain cotan blows up below m = 1:
//! 18 % on Sapien at m = 0.25); with it, m = 0.5 is the best single choice on these meshes.
//! Exact geodesics remain the default elsewhere in gnathos.
//!
//! ```
//! use gnathos_geodesic::heat::{HeatOptions, HeatSolver};
//! use gnathos_geodesic::SurfacePoint;
//! use gnathos_mesh::TriMesh;
//! // A 2 × 1 rectangle of two triangles.
//! let mesh = TriMesh::from_arrays(
//!     &[[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
//!     &[[0, 1, 2], [0, 2, 3]],
//! ).unwrap();
//! let solver = HeatSolver::new(&mesh, HeatOptions::default()).unwrap();
//! let d = solver.distances(&[SurfacePoint { face: 0, bary: [1.0, 0.0, 0.0] }]).unwrap();
//! assert_eq!(d[0], 0.0);
//! assert!((d[1] - 2.0).abs() < 1e-9); // corners of the source's face are exact
//! ```

pub mod intrinsic;
mod linear;

use faer::{Mat, Par};
use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{SurfacePoint, TriMesh, NO_COMPONENT};
use rayon::prelude::*;

use crate::error::{check_point, check_same_component, GeodesicError};
use intrinsic::IntrinsicTriangulation;
use linear::{Pattern, Symbolic};

const NONE: u32 = u32::MAX;

/// Which discrete Laplacian the heat method uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum HeatLaplacian {
    /// Cotangent Laplacian of the intrinsic Delaunay triangulation (robust on slivers).
    #[default]
    IntrinsicDelaunay,
    /// Cotangent Laplacian of the mesh's own triangles (negative weights on obtuse pairs).
    Cotan,
}

/// Boundary condition of the heat step on meshes with a boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum HeatBoundary {
    /// Zero normal derivative (no heat flows out).
    Neumann,
    /// Zero heat on the boundary.
    Dirichlet,
    /// The average of the Neumann and Dirichlet solutions (Crane et al. 2013, §3.2.2).
    #[default]
    Mixed,
}

/// Parameters of the heat method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeatOptions {
    /// `m` in the time step `t = m h²` (`h` = mean edge length). Default 1.
    pub time_factor: f64,
    /// Which Laplacian (default intrinsic Delaunay).
    pub laplacian: HeatLaplacian,
    /// Boundary condition on open meshes (default mixed).
    pub boundary: HeatBoundary,
    /// Minimum triangle-inequality slack, relative to the mean edge length, enforced by
    /// adding one small length to every edge (default 1e-6; 0 disables).
    pub mollify_factor: f64,
    /// Raise each distance to at least the straight-line distance to the nearest source,
    /// and set the corners of a source's face to their exact straight-line distance
    /// (default true).
    pub clamp_to_euclidean: bool,
}

impl Default for HeatOptions {
    fn default() -> Self {
        Self {
            time_factor: 1.0,
            laplacian: HeatLaplacian::IntrinsicDelaunay,
            boundary: HeatBoundary::Mixed,
            mollify_factor: 1e-6,
            clamp_to_euclidean: true,
        }
    }
}

/// Prefactored heat method on one mesh: build once with [`HeatSolver::new`], then call
/// [`HeatSolver::distances`] for as many sources as needed (it takes `&self`, so solves can
/// run in parallel).
#[derive(Debug)]
pub struct HeatSolver {
    options: HeatOptions,
    positions: Vec<Point3<f64>>,
    mesh_faces: Vec<[u32; 3]>,
    vertex_component: Vec<u32>,
    /// Matrix row of each mesh vertex (`NONE` for unreferenced vertices).
    row: Vec<u32>,
    /// Mesh vertex of each matrix row.
    vertex_of_row: Vec<u32>,
    /// Intrinsic faces, as matrix rows.
    faces: Vec<[u32; 3]>,
    /// ½ · (the edge opposite each corner, rotated by +90°) in the face's own flat layout:
    /// the area-weighted gradient of that corner's hat function.
    face_gradients: Vec<[[f64; 2]; 3]>,
    /// Rows on the boundary (zeroed in the Dirichlet step).
    boundary_rows: Vec<u32>,
    symbolic: Symbolic,
    heat_neumann: Option<Vec<f64>>,
    heat_dirichlet: Option<Vec<f64>>,
    poisson: Vec<f64>,
    time_step: f64,
    mean_edge_length: f64,
    flips: usize,
    mollification: f64,
}

impl HeatSolver {
    /// Builds the Laplacian and mass matrix (intrinsic Delaunay by default) and factors the
    /// heat-step and Poisson matrices.
    ///
    /// Errors: [`GeodesicError::EmptyMesh`] for a mesh without triangles;
    /// [`GeodesicError::Solver`] for a non-positive or non-finite time factor, or when a
    /// factorization fails (degenerate mesh with mollification disabled).
    pub fn new(mesh: &TriMesh, options: HeatOptions) -> Result<Self, GeodesicError> {
        if mesh.is_empty() {
            return Err(GeodesicError::EmptyMesh);
        }
        if !(options.time_factor.is_finite() && options.time_factor > 0.0) {
            return Err(GeodesicError::Solver(format!(
                "heat method: time factor m = {} must be a positive finite number (t = m h²; 1 is the usual choice)",
                options.time_factor
            )));
        }
        if !(options.mollify_factor.is_finite() && options.mollify_factor >= 0.0) {
            return Err(GeodesicError::Solver(format!(
                "heat method: mollify factor {} must be a non-negative finite number (1e-6 is the usual choice)",
                options.mollify_factor
            )));
        }
        let topo = mesh.topology();
        let nv = mesh.vertex_count();

        // Mean edge length of the mesh as given: h in t = m h².
        let pos = mesh.positions();
        let edges = topo.edges();
        let mean_edge_length = edges
            .iter()
            .map(|&[a, b]| (pos[a as usize] - pos[b as usize]).norm())
            .sum::<f64>()
            / edges.len().max(1) as f64;
        if mean_edge_length.is_nan() || mean_edge_length <= 0.0 {
            return Err(GeodesicError::Solver(
                "heat method: every edge has zero length; the mesh has no extent".into(),
            ));
        }
        let time_step = options.time_factor * mean_edge_length * mean_edge_length;

        let mut tri = IntrinsicTriangulation::from_mesh(mesh, options.mollify_factor);
        if options.laplacian == HeatLaplacian::IntrinsicDelaunay {
            tri.flip_to_delaunay(50 * edges.len() + 1000);
        }

        // Rows: vertices used by some face.
        let mut row = vec![NONE; nv];
        let mut vertex_of_row = Vec::with_capacity(nv);
        for f in mesh.faces() {
            for &v in f {
                if row[v as usize] == NONE {
                    row[v as usize] = 0;
                }
            }
        }
        for (v, r) in row.iter_mut().enumerate() {
            if *r != NONE {
                *r = vertex_of_row.len() as u32;
                vertex_of_row.push(v as u32);
            }
        }
        let n = vertex_of_row.len();

        // Pattern: intrinsic edges (no self-edges) + diagonal.
        let tri_edges = edge_endpoints(&tri);
        let mut pairs: Vec<(u32, u32)> = tri_edges
            .iter()
            .filter(|&&[a, b]| a != b)
            .map(|&[a, b]| (row[a as usize], row[b as usize]))
            .collect();
        let pattern = Pattern::from_pairs(n, &mut pairs);

        // Stiffness (cotan Laplacian, PSD) and lumped mass, lower triangle.
        let weights = tri.cotan_weights();
        let mut stiffness = vec![0.0f64; pattern.row_idx.len()];
        for (e, &[a, b]) in tri_edges.iter().enumerate() {
            if a == b {
                continue;
            }
            let (ra, rb) = (row[a as usize] as usize, row[b as usize] as usize);
            let w = weights[e];
            if let Some(k) = pattern.position(ra, rb) {
                stiffness[k] -= w;
            }
            stiffness[pattern.diagonal(ra)] += w;
            stiffness[pattern.diagonal(rb)] += w;
        }
        let areas = tri.vertex_areas();
        let mut heat_values = stiffness.clone();
        for h in &mut heat_values {
            *h *= time_step;
        }
        for (r, &v) in vertex_of_row.iter().enumerate() {
            heat_values[pattern.diagonal(r)] += areas[v as usize];
        }

        // Ground one vertex per component for the Poisson matrix.
        let vertex_component = topo.vertex_component().to_vec();
        let mut poisson = stiffness;
        let mean_diag = (0..n).map(|r| poisson[pattern.diagonal(r)]).sum::<f64>() / n as f64;
        let mut grounded = std::collections::HashSet::new();
        for (r, &v) in vertex_of_row.iter().enumerate() {
            let c = vertex_component[v as usize];
            if c != NO_COMPONENT && grounded.insert(c) {
                let d = pattern.diagonal(r);
                let add = if poisson[d] > 0.0 {
                    poisson[d]
                } else {
                    mean_diag.max(1.0)
                };
                poisson[d] += add;
            }
        }

        // Boundary rows (vertices of edges with one face) for the Dirichlet step.
        let mut on_boundary = vec![false; n];
        for (e, &[a, b]) in edges.iter().enumerate() {
            if topo.edge_faces(e as u32).len() == 1 {
                on_boundary[row[a as usize] as usize] = true;
                on_boundary[row[b as usize] as usize] = true;
            }
        }
        let boundary_rows: Vec<u32> = (0..n as u32).filter(|&r| on_boundary[r as usize]).collect();
        let want_neumann = boundary_rows.is_empty() || options.boundary != HeatBoundary::Dirichlet;
        let want_dirichlet = !boundary_rows.is_empty() && options.boundary != HeatBoundary::Neumann;
        let dirichlet_values = want_dirichlet.then(|| {
            let mut v = heat_values.clone();
            for c in 0..n {
                for k in pattern.col_ptr[c]..pattern.col_ptr[c + 1] {
                    let r = pattern.row_idx[k];
                    if on_boundary[r] || on_boundary[c] {
                        v[k] = if r == c { 1.0 } else { 0.0 };
                    }
                }
            }
            v
        });

        let symbolic = Symbolic::new(&pattern)?;
        let heat_neumann = if want_neumann {
            Some(symbolic.factor(&heat_values, "heat-step matrix M + tL")?)
        } else {
            None
        };
        let heat_dirichlet = match dirichlet_values {
            Some(v) => Some(symbolic.factor(&v, "Dirichlet heat-step matrix")?),
            None => None,
        };
        let poisson = symbolic.factor(&poisson, "Poisson matrix L (grounded)")?;

        // Per-face flat layout: area-weighted hat-function gradients.
        let face_gradients = (0..tri.faces().len())
            .map(|f| hat_gradients(tri.face_lengths(f)))
            .collect();
        let faces = tri
            .faces()
            .iter()
            .map(|f| f.map(|v| row[v as usize]))
            .collect();

        Ok(Self {
            options,
            positions: mesh.positions().to_vec(),
            mesh_faces: mesh.faces().to_vec(),
            vertex_component,
            row,
            vertex_of_row,
            faces,
            face_gradients,
            boundary_rows,
            symbolic,
            heat_neumann,
            heat_dirichlet,
            poisson,
            time_step,
            mean_edge_length,
            flips: tri.flip_count(),
            mollification: tri.mollification(),
        })
    }

    /// The options the solver was built with.
    pub fn options(&self) -> &HeatOptions {
        &self.options
    }

    /// The time step `t = m h²` (mm²).
    pub fn time_step(&self) -> f64 {
        self.time_step
    }

    /// The mean edge length `h` of the mesh (mm).
    pub fn mean_edge_length(&self) -> f64 {
        self.mean_edge_length
    }

    /// Number of intrinsic edge flips made to reach the intrinsic Delaunay triangulation.
    pub fn flip_count(&self) -> usize {
        self.flips
    }

    /// The length `δ` added to every edge by mollification (mm; 0 when none was needed).
    pub fn mollification(&self) -> f64 {
        self.mollification
    }

    /// Stored entries of one Cholesky factor (a measure of memory and solve cost).
    pub fn factor_nonzeros(&self) -> usize {
        self.symbolic.factor_len()
    }

    /// Heat-method distance from the nearest of `sources` to every vertex (mm), 0 at the
    /// sources; `f64::INFINITY` on unreferenced vertices and components without a source.
    pub fn distances(&self, sources: &[SurfacePoint]) -> Result<Vec<f64>, GeodesicError> {
        let mut fields = self.solve(&[sources])?;
        Ok(fields.pop().unwrap_or_default())
    }

    /// One distance field per source (`result[i]` is the field of `sources[i]` alone),
    /// solved together: the triangular solves run on all right-hand sides at once.
    pub fn distances_from_each(
        &self,
        sources: &[SurfacePoint],
    ) -> Result<Vec<Vec<f64>>, GeodesicError> {
        let sets: Vec<&[SurfacePoint]> = sources.iter().map(std::slice::from_ref).collect();
        let mut out = Vec::with_capacity(sets.len());
        for chunk in sets.chunks(32) {
            out.extend(self.solve(chunk)?);
        }
        Ok(out)
    }

    /// The heat distance at surface point `to`, given the field of `from`: barycentric
    /// interpolation of the vertex values, a straight line when both share a face, and (when
    /// clamping) never below the straight-line distance.
    pub fn evaluate(&self, field: &[f64], from: &SurfacePoint, to: &SurfacePoint) -> f64 {
        let q = point_on(&self.positions, &self.mesh_faces, to);
        let straight = (q - point_on(&self.positions, &self.mesh_faces, from)).norm();
        if from.face == to.face {
            return straight;
        }
        let f = self.mesh_faces[to.face as usize];
        let d: f64 = (0..3).map(|i| to.bary[i] * field[f[i] as usize]).sum();
        if self.options.clamp_to_euclidean {
            d.max(straight)
        } else {
            d
        }
    }

    fn check_sources(&self, sources: &[SurfacePoint]) -> Result<(), GeodesicError> {
        if sources.is_empty() {
            return Err(GeodesicError::NoSources);
        }
        for p in sources {
            if p.face as usize >= self.mesh_faces.len() {
                return Err(GeodesicError::InvalidSurfacePoint {
                    point: *p,
                    reason: format!(
                        "face {} does not exist (the mesh has {} faces)",
                        p.face,
                        self.mesh_faces.len()
                    ),
                });
            }
            let s: f64 = p.bary.iter().sum();
            if p.bary.iter().any(|w| !w.is_finite() || *w < -1e-9) || (s - 1.0).abs() > 1e-6 {
                return Err(GeodesicError::InvalidSurfacePoint {
                    point: *p,
                    reason: "barycentric weights must be non-negative and sum to 1".into(),
                });
            }
        }
        Ok(())
    }

    /// Solves one field per source set.
    fn solve(&self, sets: &[&[SurfacePoint]]) -> Result<Vec<Vec<f64>>, GeodesicError> {
        for s in sets {
            self.check_sources(s)?;
        }
        let n = self.vertex_of_row.len();
        let k = sets.len();
        if k == 0 {
            return Ok(Vec::new());
        }
        let par = if k > 1 { Par::rayon(0) } else { Par::Seq };

        // 1. Heat step.
        let mut initial = Mat::<f64>::zeros(n, k);
        for (j, set) in sets.iter().enumerate() {
            let col = initial.col_as_slice_mut(j);
            for s in *set {
                let f = self.mesh_faces[s.face as usize];
                for i in 0..3 {
                    col[self.row[f[i] as usize] as usize] += s.bary[i].max(0.0);
                }
            }
        }
        let heat = match (&self.heat_neumann, &self.heat_dirichlet) {
            (Some(neumann), dirichlet) => {
                let mut u = initial.clone();
                self.symbolic.solve_in_place(neumann, u.as_mut(), par);
                if let Some(dirichlet) = dirichlet {
                    let mut w = initial;
                    self.zero_boundary(&mut w);
                    self.symbolic.solve_in_place(dirichlet, w.as_mut(), par);
                    u += &w;
                }
                u
            }
            (None, Some(dirichlet)) => {
                let mut w = initial;
                self.zero_boundary(&mut w);
                self.symbolic.solve_in_place(dirichlet, w.as_mut(), par);
                w
            }
            (None, None) => {
                return Err(GeodesicError::Solver(
                    "heat method: no heat-step factor was built".into(),
                ))
            }
        };

        // 2. Normalised gradient and its divergence, per column.
        let divergence: Vec<Vec<f64>> = (0..k)
            .into_par_iter()
            .map(|j| self.divergence_of_normalised_gradient(heat.col_as_slice(j)))
            .collect();
        let mut phi = Mat::<f64>::zeros(n, k);
        for (j, b) in divergence.iter().enumerate() {
            phi.col_as_slice_mut(j).copy_from_slice(b);
        }

        // 3. Poisson solve and shift.
        self.symbolic
            .solve_in_place(&self.poisson, phi.as_mut(), par);
        Ok((0..k)
            .into_par_iter()
            .map(|j| self.finish(phi.col_as_slice(j), sets[j]))
            .collect())
    }

    fn zero_boundary(&self, m: &mut Mat<f64>) {
        for j in 0..m.ncols() {
            let col = m.col_as_slice_mut(j);
            for &r in &self.boundary_rows {
                col[r as usize] = 0.0;
            }
        }
    }

    /// `b_i = Σ_faces A ∇φ_i · X` with `X = −∇u/|∇u|`.
    fn divergence_of_normalised_gradient(&self, u: &[f64]) -> Vec<f64> {
        let mut b = vec![0.0; u.len()];
        for (f, g) in self.faces.iter().zip(&self.face_gradients) {
            let (u0, u1, u2) = (u[f[0] as usize], u[f[1] as usize], u[f[2] as usize]);
            let gx = u0 * g[0][0] + u1 * g[1][0] + u2 * g[2][0];
            let gy = u0 * g[0][1] + u1 * g[1][1] + u2 * g[2][1];
            let norm = gx.hypot(gy);
            if !(norm > 0.0 && norm.is_finite()) {
                continue;
            }
            let (xx, xy) = (-gx / norm, -gy / norm);
            for i in 0..3 {
                b[f[i] as usize] += g[i][0] * xx + g[i][1] * xy;
            }
        }
        b
    }

    /// Maps a Poisson solution to distances at mesh vertices: shift per component, bounds.
    fn finish(&self, phi: &[f64], sources: &[SurfacePoint]) -> Vec<f64> {
        let nv = self.positions.len();
        // Per component: the smallest φ at a source.
        let mut shift: Vec<(u32, f64)> = Vec::new();
        for s in sources {
            let f = self.mesh_faces[s.face as usize];
            let c = self.vertex_component[f[0] as usize];
            let at: f64 = (0..3)
                .map(|i| s.bary[i] * phi[self.row[f[i] as usize] as usize])
                .sum();
            match shift.iter_mut().find(|(cc, _)| *cc == c) {
                Some((_, v)) => *v = v.min(at),
                None => shift.push((c, at)),
            }
        }
        let source_points: Vec<Point3<f64>> = sources
            .iter()
            .map(|s| point_on(&self.positions, &self.mesh_faces, s))
            .collect();
        let mut d = vec![f64::INFINITY; nv];
        for (v, dv) in d.iter_mut().enumerate() {
            let r = self.row[v];
            if r == NONE {
                continue;
            }
            let c = self.vertex_component[v];
            let Some(&(_, s)) = shift.iter().find(|(cc, _)| *cc == c) else {
                continue;
            };
            let mut x = (phi[r as usize] - s).max(0.0);
            if !x.is_finite() {
                x = f64::INFINITY;
            }
            if self.options.clamp_to_euclidean {
                let p = self.positions[v];
                let straight = source_points
                    .iter()
                    .map(|q| (p - q).norm())
                    .fold(f64::INFINITY, f64::min);
                x = x.max(straight);
            }
            *dv = x;
        }
        if self.options.clamp_to_euclidean {
            for (s, q) in sources.iter().zip(&source_points) {
                for &v in &self.mesh_faces[s.face as usize] {
                    let exact = (self.positions[v as usize] - q).norm();
                    let dv = &mut d[v as usize];
                    *dv = dv.min(exact);
                }
            }
        }
        d
    }
}

/// Area-weighted gradients `½ J e_i` of the three hat functions of a triangle with side
/// lengths `l` (side `i` from corner `i` to `i + 1`), laid out flat with corner 0 at the
/// origin and corner 1 on the +x axis. `J` rotates by +90°, `e_i` is the side opposite corner
/// `i`, oriented counter-clockwise.
fn hat_gradients(l: [f64; 3]) -> [[f64; 2]; 3] {
    let (l01, l12, l20) = (l[0], l[1], l[2]);
    if l01.is_nan() || l01 <= 0.0 {
        return [[0.0; 2]; 3];
    }
    let x = (l01 * l01 + l20 * l20 - l12 * l12) / (2.0 * l01);
    let y = (l20 * l20 - x * x).max(0.0).sqrt();
    let p = [[0.0, 0.0], [l01, 0.0], [x, y]];
    let mut g = [[0.0; 2]; 3];
    for (i, gi) in g.iter_mut().enumerate() {
        let (a, b) = (p[(i + 1) % 3], p[(i + 2) % 3]);
        let e = [b[0] - a[0], b[1] - a[1]];
        *gi = [-0.5 * e[1], 0.5 * e[0]];
    }
    g
}

/// Endpoints of every edge of an intrinsic triangulation (from its faces).
fn edge_endpoints(tri: &IntrinsicTriangulation) -> Vec<[u32; 2]> {
    let mut ends = vec![[0u32; 2]; tri.edge_lengths().len()];
    for (f, fe) in tri.faces().iter().zip(tri.face_edges()) {
        for i in 0..3 {
            ends[fe[i] as usize] = [f[i], f[(i + 1) % 3]];
        }
    }
    ends
}

fn point_on(positions: &[Point3<f64>], faces: &[[u32; 3]], s: &SurfacePoint) -> Point3<f64> {
    let f = faces[s.face as usize];
    Point3::from(
        positions[f[0] as usize].coords * s.bary[0]
            + positions[f[1] as usize].coords * s.bary[1]
            + positions[f[2] as usize].coords * s.bary[2],
    )
}

/// Matrix of heat-method distances between every pair of `points` (default
/// [`HeatOptions`]): one solver, one field per point (solved together), each evaluated at
/// the other points by barycentric interpolation; symmetrised by averaging `d(i, j)` and
/// `d(j, i)`, diagonal 0.
///
/// Errors if a point is invalid or two points lie on different connected components.
pub fn distance_matrix(
    mesh: &TriMesh,
    points: &[SurfacePoint],
) -> Result<Vec<Vec<f64>>, GeodesicError> {
    for p in points {
        check_point(mesh, p)?;
    }
    check_same_component(mesh, points)?;
    if points.is_empty() {
        return Ok(Vec::new());
    }
    let solver = HeatSolver::new(mesh, HeatOptions::default())?;
    distance_matrix_with(&solver, mesh, points)
}

/// [`distance_matrix`] on a solver already built for `mesh` (with its own options), for
/// holders of a long-lived solver.
pub fn distance_matrix_with(
    solver: &HeatSolver,
    mesh: &TriMesh,
    points: &[SurfacePoint],
) -> Result<Vec<Vec<f64>>, GeodesicError> {
    for p in points {
        check_point(mesh, p)?;
    }
    check_same_component(mesh, points)?;
    if points.is_empty() {
        return Ok(Vec::new());
    }
    let fields = solver.distances_from_each(points)?;
    let mut m: Vec<Vec<f64>> = fields
        .iter()
        .zip(points)
        .map(|(field, from)| {
            points
                .iter()
                .map(|to| solver.evaluate(field, from, to))
                .collect()
        })
        .collect();
    for i in 0..m.len() {
        m[i][i] = 0.0;
        for j in 0..i {
            let d = 0.5 * (m[i][j] + m[j][i]);
            m[i][j] = d;
            m[j][i] = d;
        }
    }
    Ok(m)
}
