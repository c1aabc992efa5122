//! Exact polyhedral geodesic distances by window propagation.
//!
//! The algorithm is the continuous-Dijkstra window propagation of Mitchell, Mount and
//! Papadimitriou as made practical by Surazhsky, Kirsanov, Gortler, Hoppe and Mitchell
//! ("Fast exact and approximate geodesics on meshes", SIGGRAPH 2005): intervals of edges
//! ("windows") carry the unfolded position of a source, are propagated across faces in
//! order of their smallest distance, and saddle and boundary vertices become
//! pseudo-sources. Windows are pruned with the vertex filter of Xin and Wang (ICH,
//! "Improving Chen and Han's algorithm on the discrete geodesic problem", 2009): the part
//! of a window that a path through one of its edge's end vertices already beats is cut
//! off (in closed form; see [`engine`](self) docs in the source). A saddle vertex emits
//! windows only into the cone of directions a shortest path through it may leave in
//! (angles of at least π on both sides of the path that reached it; Mitchell, Mount and
//! Papadimitriou 1987) — on scanned bone most vertices are barely saddles, so the cone is
//! a few degrees wide. Windows are queued in a radix heap. No pruning rule relies on
//! the propagation order, so — unlike VTP's triangle-oriented pruning — no vertex is left
//! unreached on smooth spheres or tori.
//!
//! ## Goal-directed pruning (targeted queries)
//!
//! A propagation with targets (distances to targets, [`pair_distances`], paths) knows an
//! upper bound `B(t)` of each pending target's distance: its current value, and from the
//! start the edge-graph distance (a real surface path, so never below the exact one).
//! A window whose interval `I` is reached at distance at least `lb` (its smallest
//! distance) stands only for paths that reach `t` no shorter than `lb + min_{x∈I}|x − t|`,
//! since the rest of such a path, from `x` to `t`, is at least the straight 3D distance.
//! When that exceeds `B(t)` (with 1e-9 relative slack) for every pending target, the
//! window is dropped — when queued, and again when popped, as bounds only fall; a
//! pseudo-source event at vertex `v` and distance `d` likewise when `d + |v − t| > B(t)`
//! for all `t`. The test uses the interval's centre and half-length (`|x − t| ≥ |c − t| − h`).
//!
//! Why the results stay exact: let `γ` be a shortest path to a pending target `t`,
//! length `d*(t) ≤ B(t)`. Every point `x` of `γ` has `d(x) + |x − t| ≤ d(x) + d(x, t) =
//! d*(t)`, so no window or pseudo-source event that carries `γ` is ever dropped. Dropping
//! the others only removes real path lengths: the vertex filter and the window-vs-window
//! trimming then cut *less* (a part carrying `γ` is exact, so no real path length is
//! below it, and such parts were never cut), and vertex distances away from the targets
//! may stay above their exact values — still lengths of real paths, which is all the
//! vertex filter and the saddle cones need (a vertex on `γ` is reached by `γ`'s carriers
//! and gets its exact distance before its exact event is popped; an earlier emission
//! from an overestimate only adds real paths). In the plain order (keys are the windows'
//! smallest distances) the early exit settles a target exactly when the unpruned
//! propagation would: `γ`'s carriers all have keys at most `d*(t)`. So the targets'
//! values, and the windows they are traced back through (paths), are those of the
//! unpruned propagation; only vertex distances far from the targets differ, and
//! nothing of a targeted propagation exposes them (the distance queries return target
//! values, the recorded fields behind [`crate::path::path`] and
//! [`crate::path::paths_from`] are read only along the traced paths).
//! [`ExactSolver::with_goal_pruning`] turns it off (tests compare both to 1e-12).
//!
//! The goal order (A*, [`ExactSolver::with_goal_order`], on by default) queues a window
//! at `max(k_parent, lb + min_t max(0, |c − t| − h))` instead of `lb`. The straight
//! distance is 1-Lipschitz, so `F(W) = min_t min_{x∈I}(D_W(x) + |x − t|)` never falls
//! from a window to its children, and by induction every key is at most its window's
//! `F` and at least its parent's key: pushes stay monotone (the radix heap) and a target
//! whose value is at most the popped key is final (whatever is still to come reaches it
//! no shorter than its own key). Vertices may now be emitted before their distance is
//! final; a later, lower distance re-emits them (the emitted check), and the early
//! emission only added real paths. Targets get their values, and the goal test its tight
//! bounds, sooner. The processing order differs, so results agree with the plain order
//! to rounding (tests: 1e-12 relative; the demo study's 15 783 numbers to 1.2e-13).
//!
//! Conventions: distances in mesh units (mm), `f64::INFINITY` where unreachable (another
//! connected component). Sources and targets are [`SurfacePoint`]s (a vertex, or a point
//! inside or on the border of a face); distances at points inside faces are evaluated
//! exactly from the windows crossing that face, not interpolated from its corners.
//!
//! ```
//! use gnathos_geodesic::exact::ExactSolver;
//! use gnathos_mesh::{SurfacePoint, TriMesh};
//! // A unit square of two triangles: corner to corner is the diagonal, √2.
//! let mesh = TriMesh::from_arrays(
//!     &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
//!     &[[0, 1, 2], [0, 2, 3]],
//! ).unwrap();
//! let solver = ExactSolver::new(&mesh);
//! let a = SurfacePoint::at_vertex(&mesh, 1).unwrap();
//! let b = SurfacePoint::at_vertex(&mesh, 3).unwrap();
//! assert!((solver.distance(&a, &b).unwrap() - 2f64.sqrt()).abs() < 1e-12);
//! ```

pub(crate) mod engine;
mod queue;

use std::borrow::Cow;
use std::cell::RefCell;

use gnathos_mesh::{SurfacePoint, TriMesh};
use rayon::prelude::*;

use crate::error::{check_point, check_same_component, GeodesicError};
use engine::{Geometry, Origin, Source, Target, Workspace};

thread_local! {
    static WORKSPACE: RefCell<Workspace> = RefCell::new(Workspace::default());
}

/// Exact geodesic solver for one mesh: precomputes side lengths, unfolded corner
/// positions, adjacency and pseudo-source (saddle / boundary) flags once; every query
/// reuses them. Queries are `&self` and may run in parallel.
#[derive(Debug)]
pub struct ExactSolver<'m> {
    mesh: Cow<'m, TriMesh>,
    geo: Geometry,
    /// Goal-directed pruning of targeted propagations (see [`ExactSolver::with_goal_pruning`]).
    goal_pruning: bool,
    /// Goal-directed (A*) order of targeted propagations (see [`ExactSolver::with_goal_order`]).
    goal_order: bool,
}

/// Counters of one propagation (for profiling and tests).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PropagationStats {
    /// Windows that survived trimming and were queued.
    pub windows_created: usize,
    /// Windows propagated across a face.
    pub windows_propagated: usize,
    /// Windows and pseudo-source events dropped by the goal test (targeted queries only).
    pub windows_pruned: usize,
}

impl PropagationStats {
    fn add(&mut self, o: &Self) {
        self.windows_created += o.windows_created;
        self.windows_propagated += o.windows_propagated;
        self.windows_pruned += o.windows_pruned;
    }
}

impl<'m> ExactSolver<'m> {
    /// Precomputes the per-mesh data.
    pub fn new(mesh: &'m TriMesh) -> Self {
        Self {
            geo: Geometry::new(mesh),
            mesh: Cow::Borrowed(mesh),
            goal_pruning: true,
            goal_order: true,
        }
    }

    /// Turns the goal-directed pruning of targeted queries on (the default) or off.
    /// Off, a propagation with targets (distances to targets, pair distances, paths) is
    /// the plain early-exit one; on, it also drops every window that cannot lead to a
    /// target shorter than that target's known upper bound (see the module docs). Both
    /// give the same distances and paths; off exists for tests and measurements.
    pub fn with_goal_pruning(mut self, on: bool) -> Self {
        self.goal_pruning = on;
        self
    }

    /// Turns the goal-directed (A*) queue order of targeted queries on (the default) or
    /// off (it acts only with [`ExactSolver::with_goal_pruning`] on): windows are processed
    /// in order of their smallest distance plus a lower bound of the straight distance to
    /// the nearest pending target, so targets get their first values, and the goal test
    /// its tight bounds, sooner. Same distances and paths either way.
    pub fn with_goal_order(mut self, on: bool) -> Self {
        self.goal_order = on;
        self
    }

    /// The mesh this solver works on.
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }
}

impl ExactSolver<'static> {
    /// A solver that owns its mesh (for holders that cannot keep a borrow alive, such as a
    /// Python object); otherwise the same as [`ExactSolver::new`].
    pub fn owning(mesh: TriMesh) -> Self {
        Self {
            geo: Geometry::new(&mesh),
            mesh: Cow::Owned(mesh),
            goal_pruning: true,
            goal_order: true,
        }
    }
}

impl<'m> ExactSolver<'m> {
    /// Number of pseudo-source vertices (saddles, boundary and non-manifold vertices).
    pub fn pseudo_source_count(&self) -> usize {
        self.geo.pseudo.iter().filter(|&&p| p).count()
    }

    fn sources(&self, sources: &[SurfacePoint]) -> Result<Vec<Source>, GeodesicError> {
        if self.mesh.is_empty() {
            return Err(GeodesicError::EmptyMesh);
        }
        if sources.is_empty() {
            return Err(GeodesicError::NoSources);
        }
        sources
            .iter()
            .map(|s| {
                check_point(&self.mesh, s)?;
                Ok(Source {
                    face: s.face,
                    bary: normalized(s.bary),
                    vertex: s.as_vertex(&self.mesh, 1e-12),
                })
            })
            .collect()
    }

    /// Exact distance from the nearest of `sources` to every vertex (`f64::INFINITY` on
    /// components without a source).
    pub fn distances(&self, sources: &[SurfacePoint]) -> Result<Vec<f64>, GeodesicError> {
        Ok(self.distances_with_stats(sources)?.0)
    }

    /// Like [`ExactSolver::distances`], also returning propagation counters.
    pub fn distances_with_stats(
        &self,
        sources: &[SurfacePoint],
    ) -> Result<(Vec<f64>, PropagationStats), GeodesicError> {
        let src = self.sources(sources)?;
        Ok(WORKSPACE.with(|ws| {
            let mut ws = ws.borrow_mut();
            ws.set_targets(&self.geo, Vec::new());
            ws.run(
                &self.geo,
                &self.mesh,
                &src,
                false,
                false,
                f64::INFINITY,
                false,
                false,
            );
            let stats = PropagationStats {
                windows_created: ws.created,
                windows_propagated: ws.propagated,
                windows_pruned: 0,
            };
            (ws.dist.clone(), stats)
        }))
    }

    /// The targets of a propagation, with known upper bounds of their distances
    /// (`uppers`, lengths of real surface paths; infinite: none known).
    fn targets(&self, targets: &[SurfacePoint], comp_ok: &[bool], uppers: &[f64]) -> Vec<Target> {
        targets
            .iter()
            .zip(comp_ok)
            .zip(uppers)
            .map(|((t, &ok), &upper)| {
                let p = t.position(&self.mesh);
                Workspace::new_target(
                    t.face,
                    normalized(t.bary),
                    t.as_vertex(&self.mesh, 1e-12),
                    !ok,
                    [p.x, p.y, p.z],
                    upper,
                )
            })
            .collect()
    }

    /// Upper bounds of the distances from the nearest of `sources` to each of `targets`
    /// for the goal test: edge-graph distance to a corner of the target's face, then
    /// straight to the target (a real surface path). Infinite when pruning is off.
    fn upper_bounds(&self, sources: &[SurfacePoint], targets: &[SurfacePoint]) -> Vec<f64> {
        let none = || vec![f64::INFINITY; targets.len()];
        if !self.goal_pruning || targets.is_empty() {
            return none();
        }
        let Ok(g) = crate::graph::distances(&self.mesh, sources) else {
            return none();
        };
        let pos = self.mesh.positions();
        targets
            .iter()
            .map(|q| graph_to_point(&self.mesh, &g, q, pos))
            .collect()
    }

    /// Exact distances from `from` to each of `targets`, stopping the propagation once
    /// every target is settled. Targets on another connected component get
    /// `f64::INFINITY`.
    pub fn distances_to(
        &self,
        from: &SurfacePoint,
        targets: &[SurfacePoint],
    ) -> Result<Vec<f64>, GeodesicError> {
        self.multi_distances_to(std::slice::from_ref(from), targets)
    }

    /// Distances from the nearest of `sources` to each of `targets` (early exit).
    pub fn multi_distances_to(
        &self,
        sources: &[SurfacePoint],
        targets: &[SurfacePoint],
    ) -> Result<Vec<f64>, GeodesicError> {
        for p in sources.iter().chain(targets) {
            check_point(&self.mesh, p)?;
        }
        let uppers = self.upper_bounds(sources, targets);
        Ok(self
            .multi_distances_within(sources, targets, f64::INFINITY, &uppers)?
            .0)
    }

    /// Like [`ExactSolver::multi_distances_to`], given an upper bound `limit` of every
    /// target's distance (a length of real surface paths, e.g. the edge-graph distance):
    /// nothing farther is propagated. A `limit` below a target's true distance leaves
    /// that target with an upper bound only (or `f64::INFINITY`). `uppers`: a known upper
    /// bound of each target's distance, for the goal test (infinite: none).
    fn multi_distances_within(
        &self,
        sources: &[SurfacePoint],
        targets: &[SurfacePoint],
        limit: f64,
        uppers: &[f64],
    ) -> Result<(Vec<f64>, PropagationStats), GeodesicError> {
        let src = self.sources(sources)?;
        for t in targets {
            check_point(&self.mesh, t)?;
        }
        let comp = self.mesh.topology().face_component();
        let ok: Vec<bool> = targets
            .iter()
            .map(|t| {
                src.iter()
                    .any(|s| comp[s.face as usize] == comp[t.face as usize])
            })
            .collect();
        let tg = self.targets(targets, &ok, uppers);
        Ok(WORKSPACE.with(|ws| {
            let mut ws = ws.borrow_mut();
            ws.set_targets(&self.geo, tg);
            ws.run(
                &self.geo,
                &self.mesh,
                &src,
                true,
                false,
                limit,
                self.goal_pruning,
                self.goal_order,
            );
            let d = (0..targets.len())
                .map(|i| ws.target_value(&self.geo, &self.mesh, i).0)
                .collect();
            let stats = PropagationStats {
                windows_created: ws.created,
                windows_propagated: ws.propagated,
                windows_pruned: ws.pruned,
            };
            (d, stats)
        }))
    }

    /// Exact distance between two surface points (early exit). Errors when they lie on
    /// different connected components.
    pub fn distance(&self, from: &SurfacePoint, to: &SurfacePoint) -> Result<f64, GeodesicError> {
        check_point(&self.mesh, from)?;
        check_point(&self.mesh, to)?;
        check_same_component(&self.mesh, &[*from, *to])?;
        Ok(self.distances_to(from, std::slice::from_ref(to))?[0])
    }

    /// Runs a full propagation and keeps every window, so that distances at arbitrary
    /// surface points ([`ExactField::distance_at`]) and shortest paths
    /// ([`ExactField::path_to`]) can be read afterwards.
    pub fn field(&self, sources: &[SurfacePoint]) -> Result<ExactField<'_, 'm>, GeodesicError> {
        let src = self.sources(sources)?;
        let mut ws = Workspace::default();
        ws.run(
            &self.geo,
            &self.mesh,
            &src,
            false,
            true,
            f64::INFINITY,
            false,
            false,
        );
        Ok(ExactField::new(self, src, ws))
    }

    /// Propagation with window recording, stopped once `to` is settled; for paths.
    pub(crate) fn field_until(
        &self,
        from: &SurfacePoint,
        to: &SurfacePoint,
    ) -> Result<ExactField<'_, 'm>, GeodesicError> {
        self.field_until_all(from, std::slice::from_ref(to))
    }

    /// Propagation with window recording, stopped once every one of `to` is settled (each
    /// on `from`'s component); for several paths from one source.
    pub(crate) fn field_until_all(
        &self,
        from: &SurfacePoint,
        to: &[SurfacePoint],
    ) -> Result<ExactField<'_, 'm>, GeodesicError> {
        let src = self.sources(std::slice::from_ref(from))?;
        for t in to {
            check_point(&self.mesh, t)?;
            check_same_component(&self.mesh, &[*from, *t])?;
        }
        let mut ws = Workspace::default();
        let uppers = self.upper_bounds(std::slice::from_ref(from), to);
        let tg = self.targets(to, &vec![true; to.len()], &uppers);
        ws.set_targets(&self.geo, tg);
        ws.run(
            &self.geo,
            &self.mesh,
            &src,
            true,
            true,
            f64::INFINITY,
            self.goal_pruning,
            self.goal_order,
        );
        Ok(ExactField::new(self, src, ws))
    }
}

/// Edge-graph distance `g` (per vertex) continued straight from a corner of `q`'s face to
/// `q`: the length of a real surface path.
fn graph_to_point(
    mesh: &TriMesh,
    g: &[f64],
    q: &SurfacePoint,
    pos: &[nalgebra::Point3<f64>],
) -> f64 {
    let x = q.position(mesh);
    mesh.faces()[q.face as usize]
        .iter()
        .map(|&c| g[c as usize] + (pos[c as usize] - x).norm())
        .fold(f64::INFINITY, f64::min)
}

fn normalized(b: [f64; 3]) -> [f64; 3] {
    let b = [b[0].max(0.0), b[1].max(0.0), b[2].max(0.0)];
    let s = b[0] + b[1] + b[2];
    if s > 0.0 {
        [b[0] / s, b[1] / s, b[2] / s]
    } else {
        [1.0 / 3.0; 3]
    }
}

/// A propagated distance field with its windows: exact distances at any surface point
/// and shortest paths back to the sources.
#[derive(Debug)]
pub struct ExactField<'s, 'm> {
    solver: &'s ExactSolver<'m>,
    pub(crate) sources: Vec<Source>,
    pub(crate) ws: Workspace,
    /// Popped windows grouped by face (CSR).
    face_start: Vec<u32>,
    face_windows: Vec<u32>,
}

impl<'s, 'm> ExactField<'s, 'm> {
    fn new(solver: &'s ExactSolver<'m>, sources: Vec<Source>, ws: Workspace) -> Self {
        let nf = solver.geo.faces.len();
        let mut face_start = vec![0u32; nf + 1];
        for &w in &ws.popped {
            face_start[ws.windows[w as usize].face as usize + 1] += 1;
        }
        for f in 0..nf {
            face_start[f + 1] += face_start[f];
        }
        let mut fill = face_start.clone();
        let mut face_windows = vec![0u32; ws.popped.len()];
        for &w in &ws.popped {
            let f = ws.windows[w as usize].face as usize;
            face_windows[fill[f] as usize] = w;
            fill[f] += 1;
        }
        Self {
            solver,
            sources,
            ws,
            face_start,
            face_windows,
        }
    }

    /// The solver that produced this field.
    pub fn solver(&self) -> &'s ExactSolver<'m> {
        self.solver
    }

    /// Distance at every vertex.
    pub fn vertex_distances(&self) -> &[f64] {
        &self.ws.dist
    }

    /// Exact distance at a surface point, with where it came from.
    pub(crate) fn evaluate(&self, p: &SurfacePoint) -> (f64, Origin, [f64; 3]) {
        let mesh: &TriMesh = &self.solver.mesh;
        let bary = normalized(p.bary);
        if let Some(v) = p.as_vertex(mesh, 1e-12) {
            return (self.ws.dist[v as usize], Origin::Vertex(v), bary);
        }
        let geo = &self.solver.geo;
        let f = p.face as usize;
        let fv = geo.faces[f];
        let pos = mesh.positions();
        let q = p.position(mesh);
        let mut best = (f64::INFINITY, Origin::None);
        for &c in &fv {
            let d = self.ws.dist[c as usize] + (pos[c as usize] - q).norm();
            if d < best.0 {
                best = (d, Origin::Vertex(c));
            }
        }
        for (si, s) in self.sources.iter().enumerate() {
            if s.face == p.face {
                let d = (SurfacePoint {
                    face: s.face,
                    bary: s.bary,
                }
                .position(mesh)
                    - q)
                    .norm();
                if d < best.0 {
                    best = (d, Origin::Source(si as u32));
                }
            }
        }
        let frames = [
            geo.bary_to_frame(p.face, 0, &bary),
            geo.bary_to_frame(p.face, 1, &bary),
            geo.bary_to_frame(p.face, 2, &bary),
        ];
        for &wi in &self.face_windows[self.face_start[f] as usize..self.face_start[f + 1] as usize]
        {
            let w = &self.ws.windows[wi as usize];
            let (d, _) = w.eval(frames[w.side as usize]);
            if d < best.0 {
                best = (d, Origin::Window(wi));
            }
        }
        (best.0, best.1, bary)
    }

    /// Exact distance at any surface point (inside a face: from the windows crossing it).
    pub fn distance_at(&self, p: &SurfacePoint) -> Result<f64, GeodesicError> {
        check_point(&self.solver.mesh, p)?;
        Ok(self.evaluate(p).0)
    }

    /// The shortest path from the nearest source to `p`.
    pub fn path_to(&self, p: &SurfacePoint) -> Result<crate::path::GeodesicPath, GeodesicError> {
        check_point(&self.solver.mesh, p)?;
        crate::path::trace(self, p)
    }

    pub(crate) fn geo(&self) -> &Geometry {
        &self.solver.geo
    }
}

/// Matrix of exact geodesic distances between every pair of `points` (see
/// [`pair_distances`] for how the pairs are assigned to propagations).
pub fn distance_matrix(
    mesh: &TriMesh,
    points: &[SurfacePoint],
) -> Result<Vec<Vec<f64>>, GeodesicError> {
    for p in points {
        check_point(mesh, p)?;
    }
    check_same_component(mesh, points)?;
    let n = points.len();
    let mut pairs = Vec::with_capacity(n * n.saturating_sub(1) / 2);
    for i in 0..n {
        for j in i + 1..n {
            pairs.push((i, j));
        }
    }
    let d = pair_distances(&ExactSolver::new(mesh), points, &pairs)?;
    let mut m = vec![vec![0.0; n]; n];
    for (&(i, j), &x) in pairs.iter().zip(&d) {
        m[i][j] = x;
        m[j][i] = x;
    }
    Ok(m)
}

/// Exact distances of selected pairs of `points` (indices into `points`; every pair's
/// points on one connected component — callers check).
///
/// Each pair needs one propagation from either end, stopped once its targets are
/// settled (early exit), so pairs are assigned to rows to keep the rows few and small:
/// edge-graph distances (Dijkstra, upper bounds of the exact ones) are computed first,
/// and a row's cost is estimated as the number of vertices within its radius. Pairs are
/// visited from the longest down and given to the end whose cost grows least; then rows
/// hand their farthest pairs to the other ends while that lowers the total. Each row
/// propagates only up to its largest graph distance (windows beyond are never queued).
/// Rows run in parallel (rayon), the largest first.
pub fn pair_distances(
    solver: &ExactSolver<'_>,
    points: &[SurfacePoint],
    pairs: &[(usize, usize)],
) -> Result<Vec<f64>, GeodesicError> {
    Ok(pair_distances_with_stats(solver, points, pairs)?.0)
}

/// Like [`pair_distances`], also returning the propagation counters summed over rows.
pub fn pair_distances_with_stats(
    solver: &ExactSolver<'_>,
    points: &[SurfacePoint],
    pairs: &[(usize, usize)],
) -> Result<(Vec<f64>, PropagationStats), GeodesicError> {
    let mesh: &TriMesh = &solver.mesh;
    let n = points.len();
    let mut out = vec![0.0; pairs.len()];
    let mut stats = PropagationStats::default();
    if pairs.iter().all(|&(a, b)| a == b) {
        return Ok((out, stats));
    }
    // Upper bounds from the edge graph: graph distance to a face corner, then straight.
    // Per point in any pair: graph distances to the other points, and to every vertex
    // (sorted: the number of vertices within a radius estimates a propagation's cost).
    let pos = mesh.positions();
    let mut used = vec![false; n];
    for &(a, b) in pairs {
        if a != b {
            used[a] = true;
            used[b] = true;
        }
    }
    type GraphRow = (Vec<f64>, Vec<f64>);
    let graph_rows: Result<Vec<Option<GraphRow>>, GeodesicError> = (0..n)
        .into_par_iter()
        .map(|i| {
            if !used[i] {
                return Ok(None);
            }
            let g = crate::graph::distances(mesh, std::slice::from_ref(&points[i]))?;
            let to_points = points
                .iter()
                .map(|q| graph_to_point(mesh, &g, q, pos))
                .collect();
            let mut sorted: Vec<f64> = g.into_iter().filter(|d| d.is_finite()).collect();
            sorted.sort_by(f64::total_cmp);
            Ok(Some((to_points, sorted)))
        })
        .collect();
    let graph_rows = graph_rows?;
    let row = |i: usize| graph_rows[i].as_ref().expect("used points have graph rows");
    let cost = |i: usize, r: f64| row(i).1.partition_point(|&d| d <= r) as f64;
    let bound = |i: usize, j: usize| row(i).0[j].min(row(j).0[i]);
    // Distinct pairs (unordered), longest first.
    let mut order: Vec<usize> = (0..pairs.len())
        .filter(|&k| pairs[k].0 != pairs[k].1)
        .collect();
    let pair_bound: Vec<f64> = pairs
        .iter()
        .map(|&(a, b)| if a == b { 0.0 } else { bound(a, b) })
        .collect();
    order.sort_by(|&x, &y| pair_bound[y].total_cmp(&pair_bound[x]).then(x.cmp(&y)));
    let key = |k: usize| (pairs[k].0.min(pairs[k].1), pairs[k].0.max(pairs[k].1));
    let mut first_of = std::collections::HashMap::new();
    let mut distinct = Vec::new();
    for &k in &order {
        // The first of equal pairs computes; the others copy it (`insert` would keep the last).
        if let std::collections::hash_map::Entry::Vacant(e) = first_of.entry(key(k)) {
            e.insert(k);
            distinct.push(k);
        }
    }
    // owner[k]: the end whose row computes distinct pair k.
    let mut owner = vec![usize::MAX; pairs.len()];
    let mut radius = vec![0.0f64; n];
    for &k in &distinct {
        let (i, j) = pairs[k];
        let d = pair_bound[k];
        // The end whose propagation grows least (in vertices) takes the pair.
        let grow_i = cost(i, d.max(radius[i])) - cost(i, radius[i]);
        let grow_j = cost(j, d.max(radius[j])) - cost(j, radius[j]);
        let r = if grow_i <= grow_j { i } else { j };
        radius[r] = radius[r].max(d);
        owner[k] = r;
    }
    let other = |k: usize, r: usize| {
        if pairs[k].0 == r {
            pairs[k].1
        } else {
            pairs[k].0
        }
    };
    // Local improvement: hand a row's farthest pairs to their other ends while that
    // lowers the total estimated cost.
    for _ in 0..4 {
        let mut improved = false;
        for i in 0..n {
            let mine: Vec<usize> = distinct
                .iter()
                .copied()
                .filter(|&k| owner[k] == i)
                .collect();
            // `distinct` is sorted longest first, so `mine` is too.
            for cut in 1..=mine.len() {
                let new_r = mine.get(cut).map_or(0.0, |&k| pair_bound[k]);
                let mut delta = cost(i, new_r) - cost(i, radius[i]);
                let mut grown: Vec<(usize, f64)> = Vec::new();
                for &k in &mine[..cut] {
                    let (d, j) = (pair_bound[k], other(k, i));
                    let cur = grown
                        .iter()
                        .rev()
                        .find(|g| g.0 == j)
                        .map_or(radius[j], |g| g.1);
                    if d > cur {
                        delta += cost(j, d) - cost(j, cur);
                        grown.push((j, d));
                    }
                }
                if delta < 0.0 {
                    for &k in &mine[..cut] {
                        owner[k] = other(k, i);
                    }
                    for (j, d) in grown {
                        radius[j] = radius[j].max(d);
                    }
                    radius[i] = new_r;
                    improved = true;
                    break;
                }
            }
        }
        if !improved {
            break;
        }
    }
    let mut row_pairs: Vec<Vec<usize>> = vec![Vec::new(); n];
    for &k in &distinct {
        row_pairs[owner[k]].push(k);
    }
    for (i, ks) in row_pairs.iter().enumerate() {
        radius[i] = ks.iter().map(|&k| pair_bound[k]).fold(0.0, f64::max);
    }
    let mut rows: Vec<usize> = (0..n).filter(|&i| !row_pairs[i].is_empty()).collect();
    rows.sort_by(|&a, &b| radius[b].total_cmp(&radius[a]));
    // Longest rows first, each worker taking the next row (longest-processing-time).
    let next = std::sync::atomic::AtomicUsize::new(0);
    let workers = rayon::current_num_threads().clamp(1, rows.len().max(1));
    type Rows = Vec<(usize, Vec<f64>, PropagationStats)>;
    let results: Result<Vec<Rows>, GeodesicError> = (0..workers)
        .into_par_iter()
        .with_max_len(1)
        .map(|_| {
            let mut done = Vec::new();
            loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(&i) = rows.get(k) else {
                    return Ok(done);
                };
                let targets: Vec<SurfacePoint> =
                    row_pairs[i].iter().map(|&p| points[other(p, i)]).collect();
                // Slack: the bound is a sum of rounded lengths.
                let slack = |b: f64| b * (1.0 + 1e-9) + 1e-9;
                let limit = slack(radius[i]);
                // Each target's own graph bound, for the goal test.
                let uppers: Vec<f64> = row_pairs[i]
                    .iter()
                    .map(|&p| {
                        if solver.goal_pruning {
                            slack(pair_bound[p])
                        } else {
                            f64::INFINITY
                        }
                    })
                    .collect();
                let (d, st) = solver.multi_distances_within(
                    std::slice::from_ref(&points[i]),
                    &targets,
                    limit,
                    &uppers,
                )?;
                done.push((i, d, st));
            }
        })
        .collect();
    for (i, d, st) in results?.into_iter().flatten() {
        for (&k, &x) in row_pairs[i].iter().zip(&d) {
            out[k] = x;
        }
        stats.add(&st);
    }
    for k in 0..pairs.len() {
        if pairs[k].0 != pairs[k].1 {
            out[k] = out[first_of[&key(k)]];
        }
    }
    Ok((out, stats))
}
