//! `gnathos geodesic MESH --from P [--to P]`: distance along the surface.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context};
use clap::ValueEnum;
use gnathos_geodesic::exact::ExactSolver;
use gnathos_geodesic::graph;
use gnathos_geodesic::heat::{HeatOptions, HeatSolver};
use gnathos_geodesic::path::{self, GeodesicPath};
use gnathos_mesh::TriMesh;
use serde::Serialize;

use crate::output::print_json;
use crate::points::{resolve, ResolvedPoint};

/// Which distance to compute.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum MethodArg {
    /// Exact polyhedral geodesic (window propagation): the default and the reference.
    Exact,
    /// Heat method: fast repeated solves, approximate (about 1 % here, more on poor meshes).
    Heat,
    /// Shortest path along mesh edges: approximate, always too long (a baseline).
    Graph,
}

impl MethodArg {
    fn name(self) -> &'static str {
        match self {
            MethodArg::Exact => "exact",
            MethodArg::Heat => "heat",
            MethodArg::Graph => "graph",
        }
    }
}

/// Arguments of `gnathos geodesic`.
#[derive(clap::Args)]
#[command(
    after_help = "Points (P) are given as:\n  x,y,z               a 3D point in mm, projected onto the closest surface point\n  v:INDEX             a mesh vertex (0-based)\n  LANDMARKS_FILE#ID   a landmark from any landmark file gnathos reads (e.g. jaw.mrk.json#7L)\n\nExamples:\n  gnathos geodesic jaw.ply --from v:10 --to v:2000 --json\n  gnathos geodesic jaw.ply --from marks.mrk.json#1 --to marks.mrk.json#7L --path path.csv\n  gnathos geodesic jaw.ply --from v:0 --field distance.ply      (distance at every vertex, colour-mapped)"
)]
pub struct Args {
    /// Mesh file.
    pub mesh: PathBuf,
    /// Source point.
    #[arg(long, value_name = "P")]
    pub from: String,
    /// Target point (required unless --field is given).
    #[arg(long, value_name = "P")]
    pub to: Option<String>,
    /// Distance method.
    #[arg(long, value_enum, default_value_t = MethodArg::Exact)]
    pub method: MethodArg,
    /// Write the shortest path (exact method) as a polyline: .csv (x,y,z rows), .json or .obj.
    #[arg(long, value_name = "OUT")]
    pub path: Option<PathBuf>,
    /// Write the distance from --from at every vertex to a PLY (scalar `geodesic_distance` + colours).
    #[arg(long, value_name = "OUT.ply")]
    pub field: Option<PathBuf>,
    /// Refuse x,y,z or landmark points farther than this from the surface (mm).
    #[arg(long, value_name = "MM", default_value_t = 5.0)]
    pub max_offset: f64,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Report {
    distance: Option<f64>,
    method: &'static str,
    from: ResolvedPoint,
    to: Option<ResolvedPoint>,
    euclidean: Option<f64>,
    path_points: Option<usize>,
    path_length: Option<f64>,
    field: Option<String>,
    seconds: f64,
}

/// Runs `geodesic`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args.to.is_none() && args.field.is_none() {
        bail!("nothing to compute: give --to P for a distance, or --field OUT.ply for the distance at every vertex");
    }
    if args.path.is_some() && args.method != MethodArg::Exact {
        bail!("--path needs --method exact (paths are traced through the exact solution)");
    }
    let file = gnathos_io::read_mesh(&args.mesh)?;
    let mesh = file.mesh;
    let from = resolve(&mesh, &args.from, args.max_offset).context("--from")?;
    let to = match &args.to {
        Some(t) => Some(resolve(&mesh, t, args.max_offset).context("--to")?),
        None => None,
    };
    for p in std::iter::once(&from).chain(to.iter()) {
        if p.offset > 1.0 {
            eprintln!(
                "warning: {} is {:.3} mm from the surface; measured from its closest surface point",
                p.input, p.offset
            );
        }
    }
    let start = Instant::now();
    let mut distance = None;
    let mut geo_path: Option<GeodesicPath> = None;
    let mut field_values: Option<Vec<f64>> = None;
    match args.method {
        MethodArg::Exact => {
            let solver = ExactSolver::new(&mesh);
            if let Some(t) = &to {
                if args.path.is_some() {
                    let p = path::path(&solver, &from.surface_point, &t.surface_point)?;
                    distance = Some(solver.distance(&from.surface_point, &t.surface_point)?);
                    geo_path = Some(p);
                } else {
                    distance = Some(solver.distance(&from.surface_point, &t.surface_point)?);
                }
            }
            if args.field.is_some() {
                field_values = Some(solver.distances(&[from.surface_point])?);
            }
        }
        MethodArg::Heat => {
            let solver = HeatSolver::new(&mesh, HeatOptions::default())?;
            let values = solver.distances(&[from.surface_point])?;
            if let Some(t) = &to {
                distance = Some(solver.evaluate(&values, &from.surface_point, &t.surface_point));
            }
            field_values = Some(values);
        }
        MethodArg::Graph => {
            if let Some(t) = &to {
                distance = Some(graph::distance(
                    &mesh,
                    &from.surface_point,
                    &t.surface_point,
                )?);
            }
            if args.field.is_some() {
                field_values = Some(graph::distances(&mesh, &[from.surface_point])?);
            }
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    if let (Some(out), Some(p)) = (&args.path, &geo_path) {
        write_path(out, p)?;
    }
    if let (Some(out), Some(values)) = (&args.field, field_values) {
        write_field(out, &mesh, values)?;
    }
    let euclidean = to.as_ref().map(|t| {
        let (a, b) = (from.position, t.position);
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    });
    let report = Report {
        distance,
        method: args.method.name(),
        from,
        to,
        euclidean,
        path_points: geo_path.as_ref().map(|p| p.points.len()),
        path_length: geo_path.as_ref().map(|p| p.length),
        field: args.field.as_ref().map(|p| p.display().to_string()),
        seconds,
    };
    if args.json {
        return print_json(&report);
    }
    if let Some(d) = report.distance {
        println!(
            "{d:.4} mm ({} geodesic; straight line {:.4} mm)",
            report.method,
            report.euclidean.unwrap_or(f64::NAN)
        );
    }
    if let Some(p) = &args.path {
        println!(
            "path: {} points, length {:.4} mm -> {}",
            report.path_points.unwrap_or(0),
            report.path_length.unwrap_or(f64::NAN),
            p.display()
        );
    }
    if let Some(f) = &report.field {
        println!("distance field -> {f}");
    }
    Ok(())
}

fn write_path(out: &Path, p: &GeodesicPath) -> anyhow::Result<()> {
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
        _ => bail!(
            "cannot tell the path format from '{}': use .csv, .json or .obj",
            out.display()
        ),
    };
    gnathos_io::write_atomic(out, text.as_bytes())?;
    Ok(())
}

fn write_field(out: &Path, mesh: &TriMesh, values: Vec<f64>) -> anyhow::Result<()> {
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
