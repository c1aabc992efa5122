//! Pair lengths and local ratios on one mandible (`gnathos measure`).

use std::path::{Path, PathBuf};

use gnathos_mesh::{LandmarkSet, TriMesh};
use gnathos_morpho::measure::{measure_pairs, PairStatus, SpecimenMeasurements};
use gnathos_morpho::scheme::Scheme;
use gnathos_morpho::snap::SnapOptions;

pub use gnathos_morpho::measure::DistanceMethod;
pub use gnathos_morpho::scheme::CheckOptions;

use crate::error::Result;
use crate::inputs::{load_landmarks, load_mesh_plain, LoadOptions, SetChoice};

/// What to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasureOptions {
    /// Mandible mesh.
    pub mesh: PathBuf,
    /// Landmark file (read through [`load_landmarks`]: converted to the mesh's frame and
    /// units, checked against the scheme).
    pub landmarks: PathBuf,
    /// Which specimen of a multi-specimen file (name or 1-based index); `None`: the file's
    /// only one (several without a choice is an error listing them).
    pub specimen: Option<String>,
    /// `allow_missing` (absent scheme ids are measured around and listed) and
    /// `ids_in_scheme_order` (files without ids: TPS, Morphologika, `S0000` names).
    pub check: CheckOptions,
    /// Landmark scheme: `paper31` or a scheme TOML file.
    pub scheme: String,
    /// How lengths are measured.
    pub method: DistanceMethod,
    /// Warn when a landmark is farther than this from the surface (mm).
    pub warn_offset: f64,
    /// Refuse landmarks farther than this from the surface (mm).
    pub max_offset: f64,
}

/// The measurements and the lines for the user.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// Every pair on both sides (what `--json` prints).
    pub measurements: SpecimenMeasurements,
    /// `warning: ...` / `note: ...` lines: conversions, landmarks snapped farther than the
    /// warning offset, every pair that could not be measured and why.
    pub notes: Vec<String>,
}

/// Measures every scheme pair on one mandible.
pub fn measure(options: &MeasureOptions) -> Result<Measured> {
    let scheme = Scheme::resolve(&options.scheme, Path::new("."))?;
    let mesh = load_mesh_plain(&options.mesh)?;
    let loaded = load_landmarks(
        &options.landmarks,
        Some(&mesh),
        Some(&scheme),
        &LoadOptions {
            set: SetChoice::Specimen(options.specimen.clone()),
            check: options.check,
            ..LoadOptions::default()
        },
    )?;
    let context = options.landmarks.display().to_string();
    let mut measured = measure_set(
        &mesh,
        &loaded.set,
        &scheme,
        options.method,
        options.warn_offset,
        options.max_offset,
        &context,
    )?;
    let mut notes = loaded.notes;
    notes.append(&mut measured.notes);
    measured.notes = notes;
    Ok(measured)
}

/// Measures every pair of `scheme` on `mesh` from landmarks already in memory (the Python
/// package's `measure(V, F, landmarks)`; [`measure`] reads the files and calls this).
///
/// Landmarks are snapped first: a note beyond `warn_offset` mm, an error beyond
/// `max_offset` mm; `context` names the landmarks in messages (e.g. the file name). Pairs
/// that cannot be measured (a landmark absent) are listed in the notes.
pub fn measure_set(
    mesh: &TriMesh,
    set: &LandmarkSet,
    scheme: &Scheme,
    method: DistanceMethod,
    warn_offset: f64,
    max_offset: f64,
    context: &str,
) -> Result<Measured> {
    let snap = SnapOptions {
        warn_mm: warn_offset,
        refuse_mm: max_offset,
        ..SnapOptions::default()
    };
    let (measurements, report) = measure_pairs(mesh, set, scheme, None, method, &snap, context)?;
    let mut notes = Vec::new();
    for (id, d) in &report.warnings {
        notes.push(format!(
            "warning: landmark {id} is {d:.2} mm from the surface (snapped)"
        ));
    }
    for p in &measurements.pairs {
        if p.status == PairStatus::NotMeasured {
            notes.push(format!(
                "warning: pair ({}, {}) not measured: {}",
                p.ids[0],
                p.ids[1],
                p.reason.as_deref().unwrap_or("a landmark is missing")
            ));
        }
    }
    Ok(Measured {
        measurements,
        notes,
    })
}
