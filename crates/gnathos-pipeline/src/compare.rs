//! Signed closest-point distances between two surfaces, both ways (`gnathos compare`), and the
//! writers of distance maps (coloured PLY/GLB with a colour bar) and per-vertex CSV.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use gnathos_fit::compare_meshes;
pub use gnathos_fit::{Comparison, DistanceStats};
use gnathos_mesh::TriMesh;
use gnathos_report::{colors_for, ColorBar, ColorMap};
use serde::Serialize;

use crate::error::{PipelineError, Result};
use crate::inputs::{load_mesh, shown, shown_opt};

/// What to compare.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareOptions {
    /// First mesh (A; the coloured map and the CSV are on its vertices).
    pub a: PathBuf,
    /// Second mesh (B).
    pub b: PathBuf,
    /// Write A coloured by its distance to B (.ply, .glb or .gltf) plus `<stem>.colorbar.svg`.
    pub colored: Option<PathBuf>,
    /// Tolerance for the percentage of vertices within it, mm.
    pub tolerance: f64,
    /// Signed by B's outward normal (false: unsigned).
    pub signed: bool,
    /// Write the per-vertex distances of A to B as CSV.
    pub csv: Option<PathBuf>,
}

/// What `gnathos compare --json` prints: the comparison plus the request and the files.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CompareReport {
    /// Both directions and the Hausdorff distance.
    #[serde(flatten)]
    pub comparison: Comparison,
    /// Mesh A.
    pub a: String,
    /// Mesh B.
    pub b: String,
    /// Signed distances.
    pub signed: bool,
    /// Tolerance, mm.
    pub tolerance: f64,
    /// The coloured mesh written.
    pub colored: Option<String>,
    /// Its colour bar.
    pub colorbar: Option<String>,
    /// The CSV written.
    pub csv: Option<String>,
    /// Time of the comparison, s.
    pub seconds: f64,
}

/// Checks a tolerance given in mm.
pub(crate) fn check_tolerance(tolerance: f64) -> Result<()> {
    if tolerance.is_finite() && tolerance >= 0.0 {
        Ok(())
    } else {
        Err(PipelineError::input(format!(
            "--tolerance {tolerance}: expected a distance >= 0 in mm"
        )))
    }
}

/// Reads both meshes, compares them, writes the requested files.
pub fn compare(options: &CompareOptions) -> Result<CompareReport> {
    check_tolerance(options.tolerance)?;
    // Outputs before reading the meshes (seconds for millions of faces) and comparing them.
    crate::outputs::check_output_files(&[
        ("--colored", options.colored.as_deref()),
        (
            "--colored (its colour bar)",
            options.colored.as_deref().map(colorbar_path).as_deref(),
        ),
        ("--csv", options.csv.as_deref()),
    ])?;
    // Both files at once (each reader is mostly sequential; big meshes take seconds).
    let (a, b) = rayon::join(|| load_mesh(&options.a, "A"), || load_mesh(&options.b, "B"));
    let (a, b) = (a?, b?);
    let (c, seconds) = compare_loaded(
        &a,
        &b,
        [
            &options.a.display().to_string(),
            &options.b.display().to_string(),
        ],
        options.tolerance,
        options.signed,
    )?;
    let mut bar = None;
    if let Some(out) = &options.colored {
        bar = Some(write_colored(out, &a, &c.a_to_b.values, options.signed)?);
    }
    if let Some(out) = &options.csv {
        write_csv(out, &a, &c.a_to_b.values)?;
    }
    Ok(CompareReport {
        comparison: c,
        a: shown(&options.a),
        b: shown(&options.b),
        signed: options.signed,
        tolerance: options.tolerance,
        colored: shown_opt(options.colored.as_ref()),
        colorbar: shown_opt(bar.as_ref()),
        csv: shown_opt(options.csv.as_ref()),
        seconds,
    })
}

/// Compares two meshes already in memory, both ways (the Python package's `compare`;
/// [`compare`] reads the files and calls this): checks the tolerance and that declared
/// frames agree (`names` are A's and B's names in that message), then returns the
/// comparison (per-vertex values in `a_to_b.values` and `b_to_a.values`) and its time in s.
pub fn compare_loaded(
    a: &TriMesh,
    b: &TriMesh,
    names: [&str; 2],
    tolerance: f64,
    signed: bool,
) -> Result<(Comparison, f64)> {
    check_tolerance(tolerance)?;
    if let (Some(fa), Some(fb)) = (a.frame(), b.frame()) {
        if fa != fb {
            return Err(PipelineError::new(
                crate::ErrorKind::FrameOrUnits,
                format!(
                    "{} is in {fa} but {} is in {fb}; convert one of them first",
                    names[0], names[1]
                ),
            ));
        }
    }
    let start = Instant::now();
    let c = compare_meshes(a, b, &gnathos_fit::CompareOptions { tolerance, signed });
    Ok((c, start.elapsed().as_secs_f64()))
}

/// The colour bar path for a coloured mesh `out`: `<dir>/<stem>.colorbar.svg`.
pub fn colorbar_path(out: &Path) -> PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "distance".into());
    out.with_file_name(format!("{stem}.colorbar.svg"))
}

/// Writes `mesh` coloured by `values` (one per vertex) plus its colour bar; returns the bar path.
pub fn write_colored(out: &Path, mesh: &TriMesh, values: &[f64], signed: bool) -> Result<PathBuf> {
    let ext = out
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let gltf = ext == "glb" || ext == "gltf";
    if ext != "ply" && !gltf {
        return Err(PipelineError::input(format!(
            "--colored {}: use a .ply, .glb or .gltf file name (colours and the distance scalar)",
            out.display()
        )));
    }
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let (map, range) = if signed {
        let (lo, hi) = finite.fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
        (ColorMap::Diverging, (lo, hi))
    } else {
        let hi = finite.fold(0.0f64, |m, v| m.max(v.abs()));
        (ColorMap::Sequential, (0.0, hi))
    };
    let shown_values: Vec<f64> = if signed {
        values.to_vec()
    } else {
        values.iter().map(|v| v.abs()).collect()
    };
    let mut m = mesh.clone();
    m.clear_scalars();
    m.set_colors(Some(colors_for(&shown_values, map, range)))?;
    m.set_scalar("distance", values.to_vec())?;
    // glTF: unlit, so viewers show each vertex in exactly its colour-bar colour.
    let opts = gnathos_io::WriteOptions {
        unlit: gltf,
        ..gnathos_io::WriteOptions::default()
    };
    gnathos_io::write_mesh(out, &m, &opts)?;
    let title = if signed {
        "Signed distance"
    } else {
        "Distance"
    };
    let svg = ColorBar::new(map, range, title).to_svg()?;
    let bar = colorbar_path(out);
    gnathos_io::write_atomic(&bar, svg.as_bytes())?;
    Ok(bar)
}

/// Writes `vertex,x,y,z,distance` rows.
pub fn write_csv(out: &Path, mesh: &TriMesh, values: &[f64]) -> Result<()> {
    let mut s = String::from("vertex,x,y,z,distance\n");
    for (i, (p, d)) in mesh.positions().iter().zip(values).enumerate() {
        let _ = writeln!(s, "{i},{},{},{},{d}", p.x, p.y, p.z);
    }
    crate::stdio::write_bytes(out, s.as_bytes())?;
    Ok(())
}
