//! `gnathos._gnathos`: the Python extension behind the `gnathos` package (PyO3, abi3 for
//! every CPython >= 3.9).
//!
//! A thin skin, like the CLI: arguments are converted (numpy arrays, landmark dicts, paths),
//! one `gnathos-pipeline` (or solver) function does the work with the GIL released, and its
//! report comes back as Python objects with the keys of the command's `--json` output.
//! Pipeline errors become `GnathosError` subclasses carrying the Rust message, kind, file
//! and place; pipeline notes become `GnathosWarning`s.
//!
//! Conventions (potpourri3d, pygeodesic): `V` (n, 3) float64, `F` (m, 3) integer, 0-based.
//!
//! No `unsafe` is written here; PyO3's and numpy's macros and calls hold their own.

mod convert;
mod errors;
mod geodesic;
mod io;
mod jobs;
mod progress;

use pyo3::prelude::*;

/// gnathos: landmark-based 3D morphometrics of mandibles (exact geodesics, the paper's
/// ratios, scaling, registration, surface comparison, studies and validation).
#[pymodule]
fn _gnathos(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_class::<geodesic::ExactGeodesic>()?;
    m.add_class::<geodesic::HeatGeodesic>()?;
    m.add_function(wrap_pyfunction!(io::read_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(io::write_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(io::read_landmarks, m)?)?;
    m.add_function(wrap_pyfunction!(io::read_landmarks_array, m)?)?;
    m.add_function(wrap_pyfunction!(io::write_landmarks, m)?)?;
    m.add_function(wrap_pyfunction!(jobs::measure, m)?)?;
    m.add_function(wrap_pyfunction!(jobs::compare, m)?)?;
    m.add_function(wrap_pyfunction!(jobs::scale, m)?)?;
    m.add_function(wrap_pyfunction!(jobs::register, m)?)?;
    m.add_function(wrap_pyfunction!(jobs::transfer_landmarks, m)?)?;
    m.add_function(wrap_pyfunction!(jobs::study, m)?)?;
    m.add_function(wrap_pyfunction!(jobs::validate, m)?)?;
    m.add_function(wrap_pyfunction!(jobs::synth, m)?)?;
    m.add_function(wrap_pyfunction!(jobs::scheme_ids, m)?)?;
    Ok(())
}
