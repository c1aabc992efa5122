//! Distance along the surface between two points, the shortest path, or a distance field
//! (`gnathos geodesic`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use gnathos_geodesic::exact::ExactSolver;
use gnathos_geodesic::graph;
use gnathos_geodesic::heat::{HeatOptions, HeatSolver};
use gnathos_geodesic::path::{self, GeodesicPath};
use gnathos_mesh::TriMesh;
use serde::Serialize;

use crate::error::{Context, PipelineError, Result};
use crate::inputs::FileChoice;
use crate::points::{resolve_with, ResolvedPoint};

/// Which distance to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GeodesicMethod {
    /// Exact polyhedral geodesic (window propagation).
    Exact,
    /// Heat method.
    Heat,
    /// Shortest path along mesh edges.
    Graph,
}

impl GeodesicMethod {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            GeodesicMethod::Exact => "exact",
            GeodesicMethod::Heat => "heat",
            GeodesicMethod::Graph => "graph",
        }
    }
}

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct GeodesicOptions {
    /// Mesh file.
    pub mesh: PathBuf,
    /// Source point (`x,y,z`, `v:INDEX` or `FILE#ID`).
    pub from: String,
    /// Target point.
    pub to: Option<String>,
    /// Distance method.
    pub method: GeodesicMethod,
    /// Write the shortest path (.csv, .json or .obj; exact method).
    pub path: Option<PathBuf>,
    /// Write the distance at every vertex to a PLY.
    pub field: Option<PathBuf>,
    /// Refuse points farther than this from the surface (mm).
    pub max_offset: f64,
    /// `--specimen` and `--ids-in-scheme-order` for `FILE#ID` points.
    pub landmarks: FileChoice,
}

/// What `gnathos geodesic --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeodesicReport {
    /// Distance from `from` to `to`, mm.
    pub distance: Option<f64>,
    /// Method name.
    pub method: &'static str,
    /// The source point.
    pub from: ResolvedPoint,
    /// The target point.
    pub to: Option<ResolvedPoint>,
    /// Straight-line distance, mm.
    pub euclidean: Option<f64>,
    /// Number of points of the path written.
    pub path_points: Option<usize>,
    /// Length of the path written, mm.
    pub path_length: Option<f64>,
    /// The field file written.
    pub field: Option<String>,
    /// Time of the computation, s.
    pub seconds: f64,
    /// Lines for the user (points far from the surface).
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// Resolves the points, computes, writes the requested files.
pub fn geodesic(options: &GeodesicOptions) -> Result<GeodesicReport> {
    if options.to.is_none() && options.field.is_none() {
        return Err(PipelineError::input("nothing to compute: give --to P for a distance, or --field OUT.ply for the distance at every vertex"));
    }
    if options.path.is_some() && options.method != GeodesicMethod::Exact {
        return Err(PipelineError::input(
            "--path needs --method exact (paths are traced through the exact solution)",
        ));
    }
    crate::outputs::check_output_files(&[
        ("--path", options.path.as_deref()),
        ("--field", options.field.as_deref()),
    ])?;
    let mesh = crate::inputs::load_mesh_plain(&options.mesh)?;
    let from = resolve_with(&mesh, &options.from, options.max_offset, &options.landmarks)
        .context("--from")?;
    let to = match &options.to {
        Some(t) => {
            Some(resolve_with(&mesh, t, options.max_offset, &options.landmarks).context("--to")?)
        }
        None => None,
    };
    let mut notes = Vec::new();
    for p in std::iter::once(&from).chain(to.iter()) {
        if p.offset > 1.0 {
            notes.push(format!(
                "warning: {} is {:.3} mm from the surface; measured from its closest surface point",
                p.input, p.offset
            ));
        }
    }
    let start = Instant::now();
    let mut distance = None;
    let mut geo_path: Option<GeodesicPath> = None;
    let mut field_values: Option<Vec<f64>> = None;
    match options.method {
        GeodesicMethod::Exact => {
            let solver = ExactSolver::new(&mesh);
            if let Some(t) = &to {
                if options.path.is_some() {
                    let p = path::path(&solver, &from.surface_point, &t.surface_point)?;
                    distance = Some(solver.distance(&from.surface_point, &t.surface_point)?);
                    geo_path = Some(p);
                } else {
                    distance = Some(solver.distance(&from.surface_point, &t.surface_point)?);
                }
            }
            if options.field.is_some() {
                field_values = Some(solver.distances(&[from.surface_point])?);
            }
        }
        GeodesicMethod::Heat => {
            let solver = HeatSolver::new(&mesh, HeatOptions::default())?;
            let values = solver.distances(&[from.surface_point])?;
            if let Some(t) = &to {
                distance = Some(solver.evaluate(&values, &from.surface_point, &t.surface_point));
            }
            field_values = Some(values);
        }
        GeodesicMethod::Graph => {
            if let Some(t) = &to {
                distance = Some(graph::distance(
                    &mesh,
                    &from.surface_point,
                    &t.surface_point,
                )?);
            }
            if options.field.is_some() {
                field_values = Some(graph::distances(&mesh, &[from.surface_point])?);
            }
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    if let (Some(out), Some(p)) = (&options.path, &geo_path) {
        write_path(out, p)?;
    }
    if let (Some(out), Some(values)) = (&options.field, field_values) {
        write_field(out, &mesh, values)?;
    }
    let euclidean = to.as_ref().map(|t| {
        let (a, b) = (from.position, t.position);
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    });
    Ok(GeodesicReport {
        distance,
        method: options.method.name(),
        from,
        to,
        euclidean,
        path_points: geo_path.as_ref().map(|p| p.points.len()),
        path_length: geo_path.as_ref().map(|p| p.length),
        field: options.field.as_ref().map(|p| p.display().to_string()),
        seconds,
        notes,
    })
}

/// Writes a geodesic path as `.csv` (x,y,z rows), `.json` or `.obj` (a polyline).
pub fn write_path(out: &Path, p: &GeodesicPath) -> Result<()> {
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    let text = match ext.as_deref() {
        Some("csv") => {
            let mut s = String::from("x,y,z\n");
            for q in &p.points {
                s.push_str(&format!("{},{},{}\n", q.x, q.y, q.z));
            }
            s
        }
        Some("json") => {
            let pts: Vec<[f64; 3]> = p.points.iter().map(|q| [q.x, q.y, q.z]).collect();
            serde_json::to_string_pretty(&serde_json::json!({"length": p.length, "points": pts}))?
        }
        Some("obj") => {
            let mut s = format!("# gnathos geodesic path, length {} mm\n", p.length);
            for q in &p.points {
                s.push_str(&format!("v {} {} {}\n", q.x, q.y, q.z));
            }
            s.push('l');
            for i in 1..=p.points.len() {
                s.push_str(&format!(" {i}"));
            }
            s.push('\n');
            s
        }
        _ => {
            return Err(PipelineError::input(format!(
                "cannot tell the path format from '{}': use .csv, .json or .obj",
                out.display()
            )))
        }
    };
    gnathos_io::write_atomic(out, text.as_bytes())?;
    Ok(())
}

/// Writes the distance at every vertex: PLY scalar `geodesic_distance` (-1 where unreachable)
/// and a green→red colour map.
pub fn write_field(out: &Path, mesh: &TriMesh, values: Vec<f64>) -> Result<()> {
    let mut m = mesh.clone();
    let finite_max = values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    // Green (0) to red (the farthest reached vertex); unreachable vertices get the map's grey.
    let colors = gnathos_report::colors_for(
        &values,
        gnathos_report::ColorMap::Sequential,
        (0.0, finite_max),
    );
    m.set_colors(Some(colors))?;
    // Unreachable vertices (another component) are stored as -1 in the scalar field.
    let stored: Vec<f64> = values
        .iter()
        .map(|&v| if v.is_finite() { v } else { -1.0 })
        .collect();
    m.set_scalar("geodesic_distance", stored)?;
    gnathos_io::write_mesh(out, &m, &gnathos_io::WriteOptions::default())?;
    Ok(())
}
