//! The Python exceptions: one class per [`gnathos_pipeline::ErrorKind`], all subclasses of
//! `GnathosError`, carrying the Rust message and the machine-readable parts.
//!
//! ```text
//! GnathosError(Exception)          .kind .file .place .message
//! ├── IoError(GnathosError, OSError)                     kind "io"
//! ├── MeshFormatError(GnathosError, ValueError)          kind "mesh_format"
//! ├── LandmarkFormatError(GnathosError, ValueError)      kind "landmark_format"
//! ├── TransformFormatError(GnathosError, ValueError)     kind "transform_format"
//! ├── ManifestError(GnathosError, ValueError)            kind "manifest"
//! ├── JsonFormatError(GnathosError, ValueError)          kind "json_format"
//! ├── SchemeError(GnathosError, ValueError)              kind "scheme"
//! ├── FrameOrUnitsError(GnathosError, ValueError)        kind "frame_or_units"
//! ├── InputError(GnathosError, ValueError)               kind "input" (also bad arrays)
//! ├── GeometryError(GnathosError, ValueError)            kind "geometry"
//! └── RenderError(GnathosError, RuntimeError)            kind "render"
//! ```
//!
//! The classes are made at import time with `type(name, bases, namespace)`, because an
//! exception that is both a `GnathosError` and a `ValueError` (so `except ValueError` keeps
//! working) needs two bases.

use gnathos_pipeline::PipelineError;
use pyo3::exceptions::{PyException, PyOSError, PyRuntimeError, PyValueError, PyWarning};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

/// `(class name, error kind, docstring)`; the base besides `GnathosError` is chosen by kind.
const CLASSES: [(&str, &str, &str); 11] = [
    (
        "IoError",
        "io",
        "A file could not be read or written (also an OSError).",
    ),
    (
        "MeshFormatError",
        "mesh_format",
        "A mesh file is malformed or of an unknown type.",
    ),
    (
        "LandmarkFormatError",
        "landmark_format",
        "A landmark file is malformed or of an unknown type.",
    ),
    (
        "TransformFormatError",
        "transform_format",
        "A transform file (4x4 JSON or TPS coefficients) is malformed.",
    ),
    (
        "ManifestError",
        "manifest",
        "A study manifest is malformed or inconsistent.",
    ),
    (
        "JsonFormatError",
        "json_format",
        "A JSON input (e.g. a saved results.json) is malformed.",
    ),
    (
        "SchemeError",
        "scheme",
        "A landmark scheme is malformed, or a landmark set does not match it.",
    ),
    (
        "FrameOrUnitsError",
        "frame_or_units",
        "Frames (RAS/LPS) or units (mm/cm/m) of two inputs disagree.",
    ),
    (
        "InputError",
        "input",
        "The request is impossible: a bad option or array (shape, dtype, NaN, index range).",
    ),
    (
        "GeometryError",
        "geometry",
        "The geometry defeats the computation: landmarks off the surface, disconnected pieces, degenerate fits.",
    ),
    (
        "RenderError",
        "render",
        "A picture, plot or report could not be drawn.",
    ),
];

/// The exception classes, made once per interpreter.
struct Classes {
    base: Py<PyType>,
    warning: Py<PyType>,
    by_kind: Vec<(&'static str, Py<PyType>)>,
}

static CLASSES_CELL: PyOnceLock<Classes> = PyOnceLock::new();

fn make_class<'py>(
    py: Python<'py>,
    name: &str,
    bases: Bound<'py, PyTuple>,
    doc: &str,
) -> PyResult<Bound<'py, PyType>> {
    let namespace = PyDict::new(py);
    namespace.set_item("__doc__", doc)?;
    namespace.set_item("__module__", "gnathos")?;
    let builtins = py.import("builtins")?;
    let class = builtins.getattr("type")?.call1((name, bases, namespace))?;
    Ok(class.cast_into::<PyType>()?)
}

fn classes(py: Python<'_>) -> PyResult<&Classes> {
    CLASSES_CELL.get_or_try_init(py, || {
        let base = make_class(
            py,
            "GnathosError",
            PyTuple::new(py, [py.get_type::<PyException>()])?,
            "Base of every gnathos error. Attributes: kind (stable snake_case name), \
             message (the full text), file (path or None), place (line/byte/JSON path or None).",
        )?;
        let warning = make_class(
            py,
            "GnathosWarning",
            PyTuple::new(py, [py.get_type::<PyWarning>()])?,
            "Warnings of gnathos (landmarks snapped far, several sets in one file, figures not drawn).",
        )?;
        let mut by_kind = Vec::new();
        for (name, kind, doc) in CLASSES {
            let second = match kind {
                "io" => py.get_type::<PyOSError>(),
                "render" => py.get_type::<PyRuntimeError>(),
                _ => py.get_type::<PyValueError>(),
            };
            let class = make_class(py, name, PyTuple::new(py, [base.clone(), second])?, doc)?;
            by_kind.push((kind, class.unbind()));
        }
        Ok::<_, PyErr>(Classes {
            base: base.unbind(),
            warning: warning.unbind(),
            by_kind,
        })
    })
}

/// Adds `GnathosError`, `GnathosWarning` and every subclass to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let c = classes(py)?;
    m.add("GnathosError", c.base.bind(py))?;
    m.add("GnathosWarning", c.warning.bind(py))?;
    for ((name, _, _), (_, class)) in CLASSES.iter().zip(&c.by_kind) {
        m.add(*name, class.bind(py))?;
    }
    Ok(())
}

/// The exception for a pipeline error kind with its attributes set.
fn raise(
    py: Python<'_>,
    kind: &str,
    message: &str,
    file: Option<String>,
    place: Option<String>,
) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let c = classes(py)?;
        let class = c
            .by_kind
            .iter()
            .find(|(k, _)| *k == kind)
            .map(|(_, class)| class.bind(py).clone())
            .unwrap_or_else(|| c.base.bind(py).clone());
        let exc = class.call1((message,))?;
        exc.setattr("kind", kind)?;
        exc.setattr("message", message)?;
        exc.setattr("file", file)?;
        exc.setattr("place", place)?;
        Ok(PyErr::from_value(exc))
    };
    build().unwrap_or_else(|e| e)
}

/// A pipeline error as its Python exception.
pub fn to_py(py: Python<'_>, e: &PipelineError) -> PyErr {
    raise(
        py,
        e.kind(),
        e.message(),
        e.file().map(|p| p.display().to_string()),
        e.place(),
    )
}

/// An `InputError` (bad argument: shape, dtype, NaN, index range, unknown name).
pub fn input(py: Python<'_>, message: impl Into<String>) -> PyErr {
    raise(py, "input", &message.into(), None, None)
}

/// Issues each note as a `GnathosWarning` (pipeline notes are lines meant for the user).
pub fn warn_notes(py: Python<'_>, notes: &[String]) -> PyResult<()> {
    if notes.is_empty() {
        return Ok(());
    }
    let c = classes(py)?;
    let category = c.warning.bind(py).clone().into_any();
    for n in notes {
        let text = n
            .strip_prefix("warning: ")
            .or_else(|| n.strip_prefix("note: "))
            .unwrap_or(n);
        let message = std::ffi::CString::new(text.replace('\0', " "))
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        PyErr::warn(py, &category, &message, 2)?;
    }
    Ok(())
}

/// `Result<T, PipelineError>` → `PyResult<T>`.
pub trait IntoPy<T> {
    /// Converts the error into its Python exception.
    fn py_err(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> IntoPy<T> for Result<T, PipelineError> {
    fn py_err(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| to_py(py, &e))
    }
}
