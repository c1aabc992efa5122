//! `ExactGeodesic` and `HeatGeodesic`: solvers that keep their per-mesh precomputation.

// Python argument names follow the V/F convention of potpourri3d and pygeodesic
// (`V`, `F`, `target_V`, ...): PyO3 takes them from the Rust parameter names.
#![allow(non_snake_case)]

use gnathos_geodesic::exact::{self, ExactSolver};
use gnathos_geodesic::heat::{self, HeatOptions, HeatSolver};
use gnathos_geodesic::path;
use gnathos_mesh::{SurfacePoint, TriMesh};
use gnathos_pipeline::PipelineError;
use pyo3::prelude::*;

use crate::convert::{self, Located};
use crate::errors::IntoPy;

fn geo<T>(r: Result<T, gnathos_geodesic::GeodesicError>) -> Result<T, PipelineError> {
    r.map_err(PipelineError::from)
}

/// `(face, array([b0, b1, b2]), offset)` of a point.
fn snap_out<'py>(py: Python<'py>, l: Located) -> PyResult<Bound<'py, PyAny>> {
    Ok((
        l.point.face,
        convert::vector_out(py, l.point.bary.to_vec()),
        l.offset,
    )
        .into_pyobject(py)?
        .into_any())
}

/// Exact polyhedral geodesic distances (window propagation, MMP/Surazhsky et al.).
///
/// Build once per mesh (precomputes unfolded triangles and saddle vertices), then query.
/// A point is a vertex index (int), a surface point ``(face, (b0, b1, b2))``, or a 3D
/// point ``(x, y, z)`` snapped to the closest surface point. Distances are in mesh units;
/// ``inf`` on vertices of other connected components.
///
/// >>> import numpy as np, gnathos
/// >>> V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
/// >>> F = np.array([[0, 1, 2], [0, 2, 3]])
/// >>> g = gnathos.ExactGeodesic(V, F)
/// >>> round(g.distance(1, 3), 6)
/// 1.414214
#[pyclass(module = "gnathos._gnathos", frozen)]
pub struct ExactGeodesic {
    solver: ExactSolver<'static>,
}

impl ExactGeodesic {
    fn mesh(&self) -> &TriMesh {
        self.solver.mesh()
    }
}

#[pymethods]
impl ExactGeodesic {
    /// ExactGeodesic(V, F): V (n, 3) float coordinates, F (m, 3) 0-based integer triangles.
    #[new]
    fn new(py: Python<'_>, V: &Bound<'_, PyAny>, F: &Bound<'_, PyAny>) -> PyResult<Self> {
        let mesh = convert::mesh(V, F, ["V", "F"])?;
        let solver = py.detach(move || ExactSolver::owning(mesh));
        Ok(Self { solver })
    }

    /// Number of vertices.
    #[getter]
    fn vertex_count(&self) -> usize {
        self.mesh().vertex_count()
    }

    /// Number of triangles.
    #[getter]
    fn face_count(&self) -> usize {
        self.mesh().face_count()
    }

    /// The surface point of ``point``: ``(face, bary, offset)``, offset being how far a 3D
    /// point moved to reach the surface.
    fn snap<'py>(&self, py: Python<'py>, point: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        snap_out(py, convert::surface_point(self.mesh(), point, "point")?)
    }

    /// Exact distance from ``source`` to every vertex: array (n,).
    fn distances<'py>(
        &self,
        py: Python<'py>,
        source: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let s = convert::surface_point(self.mesh(), source, "source")?.point;
        let d = py.detach(|| geo(self.solver.distances(&[s]))).py_err(py)?;
        Ok(convert::vector_out(py, d))
    }

    /// Exact distance from the nearest of ``sources`` to every vertex: array (n,).
    fn distances_multisource<'py>(
        &self,
        py: Python<'py>,
        sources: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let s = convert::surface_points(self.mesh(), sources, "sources")?;
        let d = py.detach(|| geo(self.solver.distances(&s))).py_err(py)?;
        Ok(convert::vector_out(py, d))
    }

    /// Exact distance between two points (propagation stops once ``b`` is reached).
    fn distance(
        &self,
        py: Python<'_>,
        a: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        let a = convert::surface_point(self.mesh(), a, "a")?.point;
        let b = convert::surface_point(self.mesh(), b, "b")?.point;
        py.detach(|| geo(self.solver.distance(&a, &b))).py_err(py)
    }

    /// The shortest path from ``a`` to ``b`` as a polyline on the surface: array (k, 3),
    /// first row at ``a``, last at ``b``; its length equals ``distance(a, b)``.
    fn path<'py>(
        &self,
        py: Python<'py>,
        a: &Bound<'py, PyAny>,
        b: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let a = convert::surface_point(self.mesh(), a, "a")?.point;
        let b = convert::surface_point(self.mesh(), b, "b")?.point;
        let p = py
            .detach(|| geo(path::path(&self.solver, &a, &b)))
            .py_err(py)?;
        convert::points_out(py, &p.points)
    }

    /// Symmetric matrix (k, k) of exact distances between every pair of ``points`` (an
    /// integer array of vertices, a (k, 3) array of 3D points, or a list of points).
    fn matrix<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let p: Vec<SurfacePoint> = convert::surface_points(self.mesh(), points, "points")?;
        let m = py
            .detach(|| geo(exact::distance_matrix(self.mesh(), &p)))
            .py_err(py)?;
        convert::matrix_out(py, m)
    }

    fn __repr__(&self) -> String {
        format!(
            "ExactGeodesic(vertices={}, faces={})",
            self.mesh().vertex_count(),
            self.mesh().face_count()
        )
    }
}

/// Heat-method geodesic distances (Crane et al. 2013): approximate (about 1-4 % on
/// mandibles), fast repeated solves on one factorisation.
///
/// ``time_factor`` is m in the time step t = m h² (h: mean edge length). Points as for
/// :class:`ExactGeodesic`. Paths are exact-only (use ``ExactGeodesic.path``).
///
/// >>> import numpy as np, gnathos
/// >>> V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
/// >>> F = np.array([[0, 1, 2], [0, 2, 3]])
/// >>> h = gnathos.HeatGeodesic(V, F)
/// >>> h.distances(0).shape
/// (4,)
#[pyclass(module = "gnathos._gnathos", frozen)]
pub struct HeatGeodesic {
    mesh: TriMesh,
    solver: HeatSolver,
}

#[pymethods]
impl HeatGeodesic {
    /// HeatGeodesic(V, F, time_factor=1.0): builds and factors the Laplacian.
    #[new]
    #[pyo3(signature = (V, F, time_factor = 1.0))]
    fn new(
        py: Python<'_>,
        V: &Bound<'_, PyAny>,
        F: &Bound<'_, PyAny>,
        time_factor: f64,
    ) -> PyResult<Self> {
        let mesh = convert::mesh(V, F, ["V", "F"])?;
        let options = HeatOptions {
            time_factor,
            ..HeatOptions::default()
        };
        py.detach(move || {
            let solver = geo(HeatSolver::new(&mesh, options))?;
            // Build the topology and BVH now, not on the first query.
            let _ = mesh.bvh();
            Ok(Self { mesh, solver })
        })
        .py_err(py)
    }

    /// Number of vertices.
    #[getter]
    fn vertex_count(&self) -> usize {
        self.mesh.vertex_count()
    }

    /// Number of triangles.
    #[getter]
    fn face_count(&self) -> usize {
        self.mesh.face_count()
    }

    /// The time step t = m h² used.
    #[getter]
    fn time_step(&self) -> f64 {
        self.solver.time_step()
    }

    /// The surface point of ``point``: ``(face, bary, offset)``.
    fn snap<'py>(&self, py: Python<'py>, point: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        snap_out(py, convert::surface_point(&self.mesh, point, "point")?)
    }

    /// Heat distance from ``source`` to every vertex: array (n,).
    fn distances<'py>(
        &self,
        py: Python<'py>,
        source: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let s = convert::surface_point(&self.mesh, source, "source")?.point;
        let d = py.detach(|| geo(self.solver.distances(&[s]))).py_err(py)?;
        Ok(convert::vector_out(py, d))
    }

    /// Heat distance from the nearest of ``sources`` to every vertex: array (n,).
    fn distances_multisource<'py>(
        &self,
        py: Python<'py>,
        sources: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let s = convert::surface_points(&self.mesh, sources, "sources")?;
        let d = py.detach(|| geo(self.solver.distances(&s))).py_err(py)?;
        Ok(convert::vector_out(py, d))
    }

    /// Heat distance between two points: the field of ``a`` evaluated at ``b`` (as
    /// ``gnathos geodesic --method heat``).
    fn distance(
        &self,
        py: Python<'_>,
        a: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
    ) -> PyResult<f64> {
        let a = convert::surface_point(&self.mesh, a, "a")?.point;
        let b = convert::surface_point(&self.mesh, b, "b")?.point;
        py.detach(|| {
            let field = geo(self.solver.distances(&[a]))?;
            Ok(self.solver.evaluate(&field, &a, &b))
        })
        .py_err(py)
    }

    /// Symmetric matrix (k, k) of heat distances between every pair of ``points``.
    fn matrix<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let p = convert::surface_points(&self.mesh, points, "points")?;
        let m = py
            .detach(|| geo(heat::distance_matrix_with(&self.solver, &self.mesh, &p)))
            .py_err(py)?;
        convert::matrix_out(py, m)
    }

    fn __repr__(&self) -> String {
        format!(
            "HeatGeodesic(vertices={}, faces={}, time_step={:.4e})",
            self.mesh.vertex_count(),
            self.mesh.face_count(),
            self.solver.time_step()
        )
    }
}
