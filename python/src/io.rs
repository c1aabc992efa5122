//! Reading and writing meshes and landmark files.

// Python argument names follow the V/F convention of potpourri3d and pygeodesic
// (`V`, `F`, `target_V`, ...): PyO3 takes them from the Rust parameter names.
#![allow(non_snake_case)]

use std::path::PathBuf;

use gnathos_io::landmarks::{write_landmarks as write_sets, LandmarkFormat, NamedLandmarkSet};
use gnathos_mesh::{Frame, Units};
use gnathos_morpho::scheme::CheckOptions;
use gnathos_morpho::scheme::Scheme;
use gnathos_pipeline::inputs::{load_landmarks, load_mesh_plain, LoadOptions, SetChoice};
use gnathos_pipeline::PipelineError;
use numpy::{PyArray1, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert;
use crate::errors::{input, warn_notes, IntoPy};

/// Reads a mesh file (STL, PLY, OBJ, OFF, glTF/GLB; the format from its content and
/// extension): ``(V, F)`` with V (n, 3) float64 and F (m, 3) int64, 0-based. With
/// ``attributes=True`` also a dict: ``colors`` ((n, 3) uint8 or None), ``scalars``
/// ({name: (n,) float64}), ``frame`` ("RAS", "LPS" or None), ``units`` ("mm", "cm", "m" or
/// None).
///
/// >>> V, F = gnathos.read_mesh("jaw.ply")                      # doctest: +SKIP
#[pyfunction]
#[pyo3(signature = (path, attributes = false))]
pub fn read_mesh<'py>(
    py: Python<'py>,
    path: PathBuf,
    attributes: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = py.detach(|| load_mesh_plain(&path)).py_err(py)?;
    let v = convert::vertices_out(py, &mesh)?;
    let f = convert::faces_out(py, &mesh)?;
    if !attributes {
        return Ok((v, f).into_pyobject(py)?.into_any());
    }
    let attrs = PyDict::new(py);
    match mesh.colors() {
        Some(c) => {
            let flat: Vec<u8> = c.iter().flatten().copied().collect();
            attrs.set_item(
                "colors",
                PyArray1::from_vec(py, flat).reshape([mesh.vertex_count(), 3])?,
            )?;
        }
        None => attrs.set_item("colors", py.None())?,
    }
    let scalars = PyDict::new(py);
    for s in mesh.scalars() {
        scalars.set_item(&s.name, convert::vector_out(py, s.values.clone()))?;
    }
    attrs.set_item("scalars", scalars)?;
    attrs.set_item("frame", mesh.frame().map(|f| f.to_string()))?;
    attrs.set_item("units", mesh.units().map(|u| u.to_string()))?;
    Ok((v, f, attrs).into_pyobject(py)?.into_any())
}

/// Per-vertex colours: (n, 3) integers 0..255, or floats in [0, 1].
fn colors_in(obj: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<[u8; 3]>> {
    let py = obj.py();
    let is_int = obj
        .cast::<PyUntypedArray>()
        .map(|a| matches!(a.dtype().kind(), b'i' | b'u'))
        .unwrap_or(false);
    let rows = convert::rows3(obj, "colors")?;
    if rows.len() != n {
        return Err(input(
            py,
            format!("colors: {} rows but V has {n}", rows.len()),
        ));
    }
    let scale = if is_int { 1.0 } else { 255.0 };
    rows.iter()
        .enumerate()
        .map(|(i, r)| {
            let mut c = [0u8; 3];
            for k in 0..3 {
                let x = r[k] * scale;
                if !(0.0..=255.0).contains(&x) {
                    return Err(input(
                        py,
                        format!("colors[{i}] = ({}, {}, {}): expected integers 0..255 or floats in [0, 1]", r[0], r[1], r[2]),
                    ));
                }
                c[k] = x.round() as u8;
            }
            Ok(c)
        })
        .collect()
}

/// Writes a mesh; the format follows the extension (.stl .ply .obj .off .glb .gltf),
/// atomically (an existing file is replaced whole or not at all). ``colors``: (n, 3)
/// integers 0..255 or floats in [0, 1]; ``scalars``: {name: (n,) floats} (kept by PLY).
///
/// >>> gnathos.write_mesh("out.ply", V, F, scalars={"d": d})     # doctest: +SKIP
#[pyfunction]
#[pyo3(signature = (path, V, F, colors = None, scalars = None, ascii = false))]
pub fn write_mesh(
    py: Python<'_>,
    path: PathBuf,
    V: &Bound<'_, PyAny>,
    F: &Bound<'_, PyAny>,
    colors: Option<&Bound<'_, PyAny>>,
    scalars: Option<&Bound<'_, PyDict>>,
    ascii: bool,
) -> PyResult<()> {
    let mut mesh = convert::mesh(V, F, ["V", "F"])?;
    let n = mesh.vertex_count();
    if let Some(c) = colors {
        let c = colors_in(c, n)?;
        mesh.set_colors(Some(c))
            .map_err(|e| input(py, format!("colors: {e}")))?;
    }
    if let Some(s) = scalars {
        for (k, values) in s.iter() {
            let name: String = k.extract()?;
            let values = convert::vector(&values, &format!("scalars['{name}']"), Some(n))?;
            mesh.set_scalar(&name, values)
                .map_err(|e| input(py, format!("scalars['{name}']: {e}")))?;
        }
    }
    let options = gnathos_io::WriteOptions {
        ascii,
        ..gnathos_io::WriteOptions::default()
    };
    py.detach(|| gnathos_io::write_mesh(&path, &mesh, &options).map_err(PipelineError::from))
        .py_err(py)
}

fn scheme(py: Python<'_>, scheme: Option<&str>) -> PyResult<Option<Scheme>> {
    scheme
        .map(|s| Scheme::resolve(s, std::path::Path::new(".")).map_err(PipelineError::from))
        .transpose()
        .py_err(py)
}

/// Reads one set of a landmark file through the pipeline's one landmark path, with the
/// scheme resolved from its name: `read_landmarks`' keyword arguments are the CLI's
/// `--specimen`, `--allow-missing`, `--ids-in-scheme-order`.
fn read_set(
    py: Python<'_>,
    path: &std::path::Path,
    scheme: Option<&str>,
    specimen: Option<String>,
    allow_missing: bool,
    ids_in_scheme_order: bool,
) -> PyResult<(Option<Scheme>, gnathos_mesh::LandmarkSet)> {
    let scheme = self::scheme(py, scheme)?;
    let options = LoadOptions {
        set: match specimen {
            Some(s) => SetChoice::Specimen(Some(s)),
            None => SetChoice::First,
        },
        check: CheckOptions {
            allow_missing,
            ids_in_scheme_order,
        },
        ..LoadOptions::default()
    };
    let loaded = py
        .detach(|| load_landmarks(path, None, scheme.as_ref(), &options))
        .py_err(py)?;
    warn_notes(py, &loaded.notes)?;
    Ok((scheme, loaded.set))
}

/// Reads a landmark file (gnathos JSON, CSV, 3D Slicer .mrk.json/.fcsv, .pts, Morphologika,
/// TPS): ``{id: array([x, y, z])}`` in file order, NaN for a landmark marked missing. With
/// ``scheme`` ("paper31" or a scheme TOML path) the set is checked against it (every
/// problem in one SchemeError; ``allow_missing=True`` accepts scheme ids the file lacks;
/// ``ids_in_scheme_order=True`` names the points of a positional file — TPS, Morphologika,
/// Morpho's ``S0000`` — with the scheme's ids in order). ``specimen`` (a name, or a 1-based
/// index as a string) picks one set of a multi-specimen file; without it the first set is
/// read (with a warning when the file holds more).
///
/// >>> lm = gnathos.read_landmarks("jaw.mrk.json", scheme="paper31")  # doctest: +SKIP
/// >>> lm["7L"]                                                   # doctest: +SKIP
#[pyfunction]
#[pyo3(signature = (path, scheme = None, *, specimen = None, allow_missing = false, ids_in_scheme_order = false))]
pub fn read_landmarks<'py>(
    py: Python<'py>,
    path: PathBuf,
    scheme: Option<&str>,
    specimen: Option<String>,
    allow_missing: bool,
    ids_in_scheme_order: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (_, set) = read_set(
        py,
        &path,
        scheme,
        specimen,
        allow_missing,
        ids_in_scheme_order,
    )?;
    convert::landmarks_out(py, &set)
}

/// The ordered array form of :func:`read_landmarks`: ``(ids, X)`` with X (k, 3) float64.
/// Without a scheme the rows follow the file; with one they follow the scheme's landmark
/// order (every id of the scheme, NaN rows for those the file marks missing, and for those it
/// lacks when ``allow_missing=True``). Keyword arguments as :func:`read_landmarks`.
#[pyfunction]
#[pyo3(signature = (path, scheme = None, *, specimen = None, allow_missing = false, ids_in_scheme_order = false))]
pub fn read_landmarks_array<'py>(
    py: Python<'py>,
    path: PathBuf,
    scheme: Option<&str>,
    specimen: Option<String>,
    allow_missing: bool,
    ids_in_scheme_order: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let (s, set) = read_set(
        py,
        &path,
        scheme,
        specimen,
        allow_missing,
        ids_in_scheme_order,
    )?;
    let ids: Vec<String> = match &s {
        Some(s) => s.ids(),
        None => set.landmarks.iter().map(|l| l.id.clone()).collect(),
    };
    let points: Vec<gnathos_mesh::nalgebra::Point3<f64>> = ids
        .iter()
        .map(|id| {
            set.position(id).unwrap_or_else(|| {
                gnathos_mesh::nalgebra::Point3::new(f64::NAN, f64::NAN, f64::NAN)
            })
        })
        .collect();
    let x = convert::points_out(py, &points)?;
    Ok((PyList::new(py, ids)?, x).into_pyobject(py)?.into_any())
}

/// Writes landmarks (a dict {id: (3,)}, or an (ids, X) pair; NaN rows are written as
/// missing) atomically. ``format``: json, csv, csv-wide, mrk-json, fcsv, pts,
/// morphologika, tps (None: from the extension). ``frame`` ("RAS"/"LPS") and ``units``
/// ("mm"/"cm"/"m") label the coordinates where the format can say so; ``name`` names the set.
#[pyfunction]
#[pyo3(signature = (path, landmarks, format = None, frame = None, units = None, name = None))]
pub fn write_landmarks(
    py: Python<'_>,
    path: PathBuf,
    landmarks: &Bound<'_, PyAny>,
    format: Option<&str>,
    frame: Option<&str>,
    units: Option<&str>,
    name: Option<String>,
) -> PyResult<()> {
    if convert::as_path(landmarks)?.is_some() {
        return Err(input(
            py,
            "landmarks: expected a dict {id: (x, y, z)} or an (ids, X) pair, not a path",
        ));
    }
    let (mut set, _) = convert::landmarks_in(landmarks, "landmarks")?;
    if let Some(f) = frame {
        set.frame = Some(
            f.parse::<Frame>()
                .map_err(|e| input(py, format!("frame={f:?}: {e}")))?,
        );
    }
    if let Some(u) = units {
        set.units = Some(
            u.parse::<Units>()
                .map_err(|e| input(py, format!("units={u:?}: {e}")))?,
        );
    }
    let fmt = match format {
        Some(f) => LandmarkFormat::from_name(f).ok_or_else(|| {
            input(py, format!("format={f:?}: unknown landmark format; use json, csv, csv-wide, mrk-json, fcsv, pts, morphologika or tps"))
        })?,
        None => LandmarkFormat::from_path(&path).ok_or_else(|| {
            input(py, format!("{}: cannot tell the landmark format from the extension; give format=", path.display()))
        })?,
    };
    py.detach(|| {
        write_sets(&path, &[NamedLandmarkSet::new(name, set)], fmt).map_err(PipelineError::from)
    })
    .py_err(py)
}
