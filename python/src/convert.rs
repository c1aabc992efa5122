//! Python values in and out: `V` (n, 3) and `F` (m, 3) arrays, landmark dictionaries,
//! surface points, and serde values as Python objects.
//!
//! Inputs are copied into Rust-owned data while the GIL is held (so the work itself can run
//! with the GIL released). Any real-valued array-like is accepted for coordinates (float64
//! is read in place, other real dtypes and non-contiguous arrays are read through numpy's
//! own conversion); face indices must have an integer dtype. Everything else — wrong
//! shapes, complex/str/object/bool dtypes, NaN or infinite coordinates, indices out of
//! range — raises `InputError` naming the argument, the row and what was expected.

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{LandmarkSet, SurfacePoint, TriMesh};
use numpy::{
    PyArray1, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PySequence, PyString, PyTuple};

use crate::errors::{input, IntoPy};

/// `numpy.asarray(obj)` unless `obj` already is an array.
fn as_array<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyUntypedArray>> {
    if let Ok(a) = obj.cast::<PyUntypedArray>() {
        return Ok(a.clone());
    }
    let py = obj.py();
    let np = py.import("numpy")?;
    let converted = np.getattr("asarray")?.call1((obj,)).map_err(|e| {
        input(
            py,
            format!(
                "{name}: expected an array-like of numbers, and numpy could not convert it: {e}"
            ),
        )
    })?;
    converted
        .cast_into::<PyUntypedArray>()
        .map_err(|_| input(py, format!("{name}: expected an array-like of numbers")))
}

/// Dtype kind letter and name of an array.
fn dtype_of(a: &Bound<'_, PyUntypedArray>) -> (u8, String) {
    let d = a.dtype();
    let name = d
        .str()
        .map(|s| s.to_string())
        .unwrap_or_else(|_| "unknown".into());
    (d.kind(), name)
}

/// The array as float64 (a copy when it has another real dtype).
fn as_f64<'py>(a: &Bound<'py, PyUntypedArray>, name: &str) -> PyResult<Bound<'py, PyUntypedArray>> {
    let py = a.py();
    let (kind, dtype) = dtype_of(a);
    if !matches!(kind, b'f' | b'i' | b'u') {
        return Err(input(
            py,
            format!("{name}: dtype {dtype} is not a real number type; expected float64 coordinates (any float or integer dtype is converted)"),
        ));
    }
    if a.cast::<PyArray1<f64>>().is_ok() || a.cast::<PyArray2<f64>>().is_ok() {
        return Ok(a.clone());
    }
    Ok(a.call_method1("astype", ("float64",))?
        .cast_into::<PyUntypedArray>()?)
}

/// Reads an (n, 3) real array into rows.
pub fn rows3(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<[f64; 3]>> {
    let py = obj.py();
    let a = as_array(obj, name)?;
    let shape = a.shape().to_vec();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(input(
            py,
            format!("{name}: shape {shape:?}; expected (n, 3): one x, y, z row per point"),
        ));
    }
    let a = as_f64(&a, name)?;
    let a = a.cast::<PyArray2<f64>>()?.readonly();
    let view = a.as_array();
    let mut out = Vec::with_capacity(shape[0]);
    for (i, r) in view.outer_iter().enumerate() {
        let p = [r[0], r[1], r[2]];
        if !p.iter().all(|x| x.is_finite()) {
            return Err(input(
                py,
                format!("{name}[{i}] = ({}, {}, {}) is not finite; every coordinate must be a finite number", p[0], p[1], p[2]),
            ));
        }
        out.push(p);
    }
    Ok(out)
}

/// Reads a 1-D real array of length `len` (None: any length).
pub fn vector(obj: &Bound<'_, PyAny>, name: &str, len: Option<usize>) -> PyResult<Vec<f64>> {
    let py = obj.py();
    let a = as_array(obj, name)?;
    let shape = a.shape().to_vec();
    if shape.len() != 1 || len.is_some_and(|n| shape[0] != n) {
        let want = match len {
            Some(n) => format!("({n},)"),
            None => "(n,)".into(),
        };
        return Err(input(
            py,
            format!("{name}: shape {shape:?}; expected {want}"),
        ));
    }
    let a = as_f64(&a, name)?;
    let a = a.cast::<PyArray1<f64>>()?.readonly();
    Ok(a.as_array().iter().copied().collect())
}

/// Reads (m, 3) integer face indices, checked against `vertex_count`.
pub fn faces(obj: &Bound<'_, PyAny>, name: &str, vertex_count: usize) -> PyResult<Vec<[u32; 3]>> {
    let py = obj.py();
    let a = as_array(obj, name)?;
    let shape = a.shape().to_vec();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(input(
            py,
            format!("{name}: shape {shape:?}; expected (m, 3): three 0-based vertex indices per triangle"),
        ));
    }
    let (kind, dtype) = dtype_of(&a);
    if !matches!(kind, b'i' | b'u') {
        return Err(input(
            py,
            format!("{name}: dtype {dtype}; expected integer vertex indices (e.g. {name}.astype(numpy.int64))"),
        ));
    }
    let a = if a.cast::<PyArray2<i64>>().is_ok() {
        a
    } else {
        a.call_method1("astype", ("int64",))?
            .cast_into::<PyUntypedArray>()?
    };
    let a = a.cast::<PyArray2<i64>>()?.readonly();
    let view = a.as_array();
    let mut out = Vec::with_capacity(shape[0]);
    for (i, r) in view.outer_iter().enumerate() {
        let mut f = [0u32; 3];
        for k in 0..3 {
            let v = r[k];
            if v < 0 || v as u64 >= vertex_count as u64 {
                return Err(input(
                    py,
                    format!(
                        "{name}[{i}, {k}] = {v} is not a vertex index: the mesh has {vertex_count} vertices (valid 0..{})",
                        vertex_count.saturating_sub(1)
                    ),
                ));
            }
            f[k] = v as u32;
        }
        out.push(f);
    }
    Ok(out)
}

/// Builds a mesh from `V` and `F` (names used in messages).
pub fn mesh(v: &Bound<'_, PyAny>, f: &Bound<'_, PyAny>, names: [&str; 2]) -> PyResult<TriMesh> {
    let py = v.py();
    let positions = rows3(v, names[0])?;
    let faces = faces(f, names[1], positions.len())?;
    TriMesh::from_arrays(&positions, &faces)
        .map_err(|e| input(py, format!("{}, {}: {e}", names[0], names[1])))
}

/// `V` as an (n, 3) float64 array.
pub fn vertices_out<'py>(py: Python<'py>, mesh: &TriMesh) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = mesh
        .positions()
        .iter()
        .flat_map(|p| [p.x, p.y, p.z])
        .collect();
    Ok(PyArray1::from_vec(py, flat)
        .reshape([mesh.vertex_count(), 3])?
        .into_any())
}

/// `F` as an (m, 3) int64 array.
pub fn faces_out<'py>(py: Python<'py>, mesh: &TriMesh) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<i64> = mesh.faces().iter().flat_map(|f| f.map(i64::from)).collect();
    Ok(PyArray1::from_vec(py, flat)
        .reshape([mesh.face_count(), 3])?
        .into_any())
}

/// Points as a (k, 3) float64 array.
pub fn points_out<'py>(py: Python<'py>, points: &[Point3<f64>]) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    Ok(PyArray1::from_vec(py, flat)
        .reshape([points.len(), 3])?
        .into_any())
}

/// A vector as a 1-D float64 array.
pub fn vector_out<'py>(py: Python<'py>, values: Vec<f64>) -> Bound<'py, PyAny> {
    PyArray1::from_vec(py, values).into_any()
}

/// A square matrix as a (k, k) float64 array.
pub fn matrix_out<'py>(py: Python<'py>, rows: Vec<Vec<f64>>) -> PyResult<Bound<'py, PyAny>> {
    let k = rows.len();
    let flat: Vec<f64> = rows.into_iter().flatten().collect();
    Ok(PyArray1::from_vec(py, flat).reshape([k, k])?.into_any())
}

/// A landmark set as `{id: array([x, y, z])}` in set order (NaN for missing landmarks).
pub fn landmarks_out<'py>(py: Python<'py>, set: &LandmarkSet) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for l in &set.landmarks {
        let p = l.position.map(|p| [p.x, p.y, p.z]).unwrap_or([f64::NAN; 3]);
        d.set_item(&l.id, PyArray1::from_vec(py, p.to_vec()))?;
    }
    Ok(d)
}

/// Is `obj` a path (str or os.PathLike)?
pub fn as_path(obj: &Bound<'_, PyAny>) -> PyResult<Option<std::path::PathBuf>> {
    if obj.is_instance_of::<PyString>() || obj.hasattr("__fspath__")? {
        return Ok(Some(obj.extract::<std::path::PathBuf>()?));
    }
    Ok(None)
}

/// Landmarks given as a file path, a `{id: (3,)}` mapping (NaN rows are missing landmarks),
/// or an `(ids, X)` pair with X of shape (k, 3). Files go through the pipeline's single
/// landmark-loading path; the returned notes are its warnings.
pub fn landmarks_in(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(LandmarkSet, Vec<String>)> {
    let py = obj.py();
    if let Some(path) = as_path(obj)? {
        let loaded = gnathos_pipeline::inputs::load_landmarks(
            &path,
            None,
            None,
            &gnathos_pipeline::inputs::LoadOptions::default(),
        )
        .py_err(py)?;
        return Ok((loaded.set, loaded.notes));
    }
    let mut set = LandmarkSet::new();
    let mut push = |id: String, p: Vec<f64>| {
        let pos = if p.iter().all(|x| x.is_nan()) {
            None
        } else if p.iter().all(|x| x.is_finite()) {
            Some(Point3::new(p[0], p[1], p[2]))
        } else {
            return Err(input(
                py,
                format!("{name}['{id}']: ({}, {}, {}) mixes finite and non-finite coordinates; give three numbers, or all NaN for a missing landmark", p[0], p[1], p[2]),
            ));
        };
        set.push(id, pos);
        Ok(())
    };
    if let Ok(d) = obj.cast::<PyDict>() {
        for (k, v) in d.iter() {
            let id: String = k
                .str()
                .map_err(|_| input(py, format!("{name}: landmark ids must be strings")))?
                .to_string();
            let p = vector(&v, &format!("{name}['{id}']"), Some(3))?;
            push(id, p)?;
        }
    } else if let Ok(t) = obj.cast::<PyTuple>() {
        if t.len() != 2 {
            return Err(input(py, format!("{name}: expected a dict {{id: (x, y, z)}}, an (ids, X) pair, or a landmark file path")));
        }
        let ids: Vec<String> = t.get_item(0)?.extract().map_err(|_| {
            input(
                py,
                format!("{name}: the first item of (ids, X) must be a list of strings"),
            )
        })?;
        let rows = rows3_allow_nan(&t.get_item(1)?, &format!("{name} X"))?;
        if rows.len() != ids.len() {
            return Err(input(
                py,
                format!("{name}: {} ids but X has {} rows", ids.len(), rows.len()),
            ));
        }
        for (id, r) in ids.into_iter().zip(rows) {
            push(id, r.to_vec())?;
        }
    } else {
        return Err(input(
            py,
            format!("{name}: expected a dict {{id: (x, y, z)}}, an (ids, X) pair, or a landmark file path; got {}", obj.get_type().name()?),
        ));
    }
    let dup = set.duplicate_ids();
    if !dup.is_empty() {
        return Err(input(
            py,
            format!("{name}: duplicate ids {}", dup.join(", ")),
        ));
    }
    Ok((set, Vec::new()))
}

/// Like [`rows3`] but NaN rows (missing landmarks) are kept.
fn rows3_allow_nan(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<[f64; 3]>> {
    let py = obj.py();
    let a = as_array(obj, name)?;
    let shape = a.shape().to_vec();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(input(
            py,
            format!("{name}: shape {shape:?}; expected (k, 3)"),
        ));
    }
    let a = as_f64(&a, name)?;
    let a = a.cast::<PyArray2<f64>>()?.readonly();
    Ok(a.as_array()
        .outer_iter()
        .map(|r| [r[0], r[1], r[2]])
        .collect())
}

/// Where a surface point came from (for the `.snap` report).
#[derive(Debug, Clone, Copy)]
pub struct Located {
    /// The point on the surface.
    pub point: SurfacePoint,
    /// Distance the given 3D point moved to reach the surface (0 for vertices and (face, bary)).
    pub offset: f64,
}

/// A surface point given as a vertex index (int), a `(face, (b0, b1, b2))` pair, or a 3D
/// point (three numbers) snapped to the closest surface point.
pub fn surface_point(mesh: &TriMesh, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Located> {
    let py = obj.py();
    let is_int = !obj.is_instance_of::<pyo3::types::PyBool>()
        && !obj.is_instance_of::<pyo3::types::PyFloat>()
        && obj.hasattr("__index__")?
        && obj.cast::<PyUntypedArray>().is_err();
    if is_int {
        let v: i64 = obj.call_method0("__index__")?.extract()?;
        return vertex_point(py, mesh, v, name);
    }
    if let Ok(arr) = obj.cast::<PyUntypedArray>() {
        if arr.ndim() == 0 {
            let (kind, _) = dtype_of(arr);
            if matches!(kind, b'i' | b'u') {
                let v: i64 = obj.call_method0("item")?.extract()?;
                return vertex_point(py, mesh, v, name);
            }
        }
    }
    let is_pair =
        (obj.is_instance_of::<PyTuple>() || obj.is_instance_of::<PyList>()) && obj.len()? == 2 && {
            let second = obj.get_item(1)?;
            !second.is_instance_of::<PyString>() && second.cast::<PySequence>().is_ok()
                || second.cast::<PyUntypedArray>().is_ok()
        };
    if is_pair {
        let face: i64 = obj.get_item(0)?.extract().map_err(|_| {
            input(
                py,
                format!("{name}: a surface point is (face index, (b0, b1, b2))"),
            )
        })?;
        let bary = vector(
            &obj.get_item(1)?,
            &format!("{name} barycentric weights"),
            Some(3),
        )?;
        if face < 0 || face as u64 >= mesh.face_count() as u64 {
            return Err(input(
                py,
                format!(
                    "{name}: face {face} does not exist (the mesh has {} faces)",
                    mesh.face_count()
                ),
            ));
        }
        let sum: f64 = bary.iter().sum();
        if bary.iter().any(|w| !w.is_finite() || *w < -1e-9) || (sum - 1.0).abs() > 1e-6 {
            return Err(input(
                py,
                format!(
                    "{name}: barycentric weights ({}, {}, {}) must be non-negative and sum to 1",
                    bary[0], bary[1], bary[2]
                ),
            ));
        }
        return Ok(Located {
            point: SurfacePoint {
                face: face as u32,
                bary: [bary[0], bary[1], bary[2]],
            },
            offset: 0.0,
        });
    }
    let p = vector(obj, name, Some(3)).map_err(|_| {
        input(
            py,
            format!("{name}: expected a vertex index (int), a surface point (face, (b0, b1, b2)) or a 3D point (x, y, z)"),
        )
    })?;
    if !p.iter().all(|x| x.is_finite()) {
        return Err(input(
            py,
            format!("{name}: point ({}, {}, {}) is not finite", p[0], p[1], p[2]),
        ));
    }
    let hit = mesh
        .bvh()
        .closest_point(&Point3::new(p[0], p[1], p[2]))
        .ok_or_else(|| input(py, format!("{name}: the mesh has no triangles")))?;
    Ok(Located {
        point: hit.surface_point,
        offset: hit.distance,
    })
}

fn vertex_point(py: Python<'_>, mesh: &TriMesh, v: i64, name: &str) -> PyResult<Located> {
    if v < 0 || v as u64 >= mesh.vertex_count() as u64 {
        return Err(input(
            py,
            format!(
                "{name}: vertex {v} does not exist (the mesh has {} vertices, 0..{})",
                mesh.vertex_count(),
                mesh.vertex_count().saturating_sub(1)
            ),
        ));
    }
    let point = SurfacePoint::at_vertex(mesh, v as u32)
        .ok_or_else(|| input(py, format!("{name}: vertex {v} belongs to no triangle")))?;
    Ok(Located { point, offset: 0.0 })
}

/// Several surface points: an integer array (k,) of vertices, a real array (k, 3) of 3D
/// points, or a sequence of single points (any form [`surface_point`] takes).
pub fn surface_points(
    mesh: &TriMesh,
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<Vec<SurfacePoint>> {
    let py = obj.py();
    if let Ok(arr) = obj.cast::<PyUntypedArray>() {
        let (kind, dtype) = dtype_of(arr);
        let shape = arr.shape().to_vec();
        match (kind, shape.as_slice()) {
            (b'i' | b'u', [_]) => {
                let list = arr.call_method0("tolist")?;
                let list = list.cast::<PyList>()?;
                return list
                    .iter()
                    .enumerate()
                    .map(|(i, v)| {
                        let v: i64 = v.extract()?;
                        Ok(vertex_point(py, mesh, v, &format!("{name}[{i}]"))?.point)
                    })
                    .collect();
            }
            (b'f' | b'i' | b'u', [_, 3]) => {
                let rows = rows3(obj, name)?;
                return rows
                    .iter()
                    .enumerate()
                    .map(|(i, p)| {
                        mesh.bvh()
                            .closest_point(&Point3::new(p[0], p[1], p[2]))
                            .map(|h| h.surface_point)
                            .ok_or_else(|| input(py, format!("{name}[{i}]: the mesh has no triangles")))
                    })
                    .collect();
            }
            _ => {
                return Err(input(
                    py,
                    format!("{name}: array of shape {shape:?} and dtype {dtype}; expected vertex indices (k,) or 3D points (k, 3)"),
                ))
            }
        }
    }
    let seq = obj
        .cast::<PySequence>()
        .map_err(|_| input(py, format!("{name}: expected a sequence of surface points")))?;
    let n = seq.len()?;
    (0..n)
        .map(|i| Ok(surface_point(mesh, &seq.get_item(i)?, &format!("{name}[{i}]"))?.point))
        .collect()
}

/// A serde value as the Python objects `json.loads` would make of the CLI's `--json` output:
/// dicts, lists (also for Rust tuples and arrays, which pythonize would make tuples), floats,
/// and `None` where the JSON has `null` (NaN included, as serde_json writes it). Going through
/// [`serde_json::Value`] keeps the keys and shapes identical to the command's output.
pub fn to_python<'py, T: serde::Serialize>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let json = serde_json::to_value(value)
        .map_err(|e| PyRuntimeError::new_err(format!("internal: result not serialisable: {e}")))?;
    pythonize::pythonize(py, &json).map_err(PyErr::from)
}

/// [`to_python`] for a command's result document: a dict with `"schema":
/// "gnathos/<command>/1"` as `gnathos <command> --json` prints it (and results.json holds).
pub fn to_python_doc<'py, T: serde::Serialize>(
    py: Python<'py>,
    value: &T,
    command: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let mut json = serde_json::to_value(value)
        .map_err(|e| PyRuntimeError::new_err(format!("internal: result not serialisable: {e}")))?;
    if let serde_json::Value::Object(map) = &mut json {
        map.insert(
            "schema".into(),
            serde_json::Value::String(format!("gnathos/{command}/1")),
        );
    }
    pythonize::pythonize(py, &json).map_err(PyErr::from)
}
