//! The mean marking of several observations of one specimen, snapped (`gnathos consensus`).

use std::path::{Path, PathBuf};

use gnathos_io::landmarks::NamedLandmarkSet;

use crate::stdio::write_landmarks;
use gnathos_morpho::observers::{consensus, Observation};
use gnathos_morpho::scheme::Scheme;
use gnathos_morpho::snap::SnapOptions;
use serde::Serialize;

use crate::error::{OrInput, Result};
use crate::inputs::{load_landmarks, load_mesh_plain, LoadOptions, Positional, SetChoice};

/// What to average.
#[derive(Debug, Clone, PartialEq)]
pub struct ConsensusOptions {
    /// Observation files (landmark files of one specimen).
    pub observations: Vec<PathBuf>,
    /// The specimen's mesh (for snapping).
    pub mesh: PathBuf,
    /// Output landmark file (format from the extension).
    pub out: PathBuf,
    /// Refuse a consensus landmark farther than this from the surface (mm).
    pub max_offset: f64,
    /// Which specimen of multi-specimen observation files (name or 1-based index); `None`:
    /// each file's only one (several without a choice is an error listing them).
    pub specimen: Option<String>,
    /// Name the landmarks of files without ids (TPS, Morphologika) with the scheme's ids in
    /// file order (`--ids-in-scheme-order`); without it such files are refused.
    pub ids_in_scheme_order: bool,
    /// The scheme whose ids `ids_in_scheme_order` assigns (`None`: paper31).
    pub scheme: Option<String>,
}

/// What `gnathos consensus --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConsensusReport {
    /// Number of observations averaged.
    pub observations: usize,
    /// Number of landmarks in the consensus.
    pub landmarks: usize,
    /// Largest snap offset, mm.
    pub max_snap_offset_mm: f64,
    /// The file written.
    pub out: String,
    /// Lines for the user.
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// Averages the observations, snaps the mean to the mesh and writes it.
pub fn run(options: &ConsensusOptions) -> Result<ConsensusReport> {
    crate::outputs::check_output_file(Some(&options.out), "--out")?;
    let mesh = load_mesh_plain(&options.mesh)?;
    let mut obs = Vec::new();
    let mut notes = Vec::new();
    let mut target = None;
    let positional = if options.ids_in_scheme_order {
        Positional::NameFrom(Scheme::resolve(
            options.scheme.as_deref().unwrap_or("paper31"),
            Path::new("."),
        )?)
    } else {
        Positional::Refuse
    };
    for (i, f) in options.observations.iter().enumerate() {
        // Every observation is brought into the mesh's frame and units (a note says what
        // was converted), so RAS and LPS copies or mm and cm copies average correctly; when
        // the mesh declares no frame, the first observation's is the target. Duplicated ids
        // are refused.
        let loaded = load_landmarks(
            f,
            Some(&mesh),
            None,
            &LoadOptions {
                set: SetChoice::Specimen(options.specimen.clone()),
                convert_to: target,
                positional: positional.clone(),
                ..LoadOptions::default()
            },
        )?;
        if target.is_none() {
            if let (Some(frame), Some(units)) = (loaded.set.frame, loaded.set.units) {
                target = Some((frame, units));
            }
        }
        notes.extend(loaded.notes);
        obs.push(Observation {
            observer: f.display().to_string(),
            session: i as u32 + 1,
            set: loaded.set,
        });
    }
    let snap = SnapOptions {
        refuse_mm: options.max_offset,
        ..SnapOptions::default()
    };
    let (set, report) = consensus(
        &obs,
        Some(&mesh),
        &snap,
        &options.mesh.display().to_string(),
    )?;
    let format = crate::stdio::landmark_output_format(&options.out)?.or_input(|| {
        format!(
            "cannot tell the landmark format from '{}': use .json, .mrk.json, .fcsv, .csv, .pts, .tps or .txt",
            options.out.display()
        )
    })?;
    write_landmarks(
        &options.out,
        &[NamedLandmarkSet::new(None, set.clone())],
        format,
    )?;
    Ok(ConsensusReport {
        observations: options.observations.len(),
        landmarks: set.len(),
        max_snap_offset_mm: report.as_ref().map(|r| r.max_offset_mm).unwrap_or(0.0),
        out: options.out.display().to_string(),
        notes,
    })
}
