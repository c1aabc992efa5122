//! `gnathos geodesic MESH --from P [--to P]`: distance along the surface.

use std::path::PathBuf;

use clap::ValueEnum;
use gnathos_pipeline::geodesic::{geodesic, GeodesicMethod, GeodesicOptions};

use crate::cmd::file_choice::FileChoiceArgs;
use crate::output::outln;
use crate::output::{print_json, print_notes};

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
    fn to_pipeline(self) -> GeodesicMethod {
        match self {
            MethodArg::Exact => GeodesicMethod::Exact,
            MethodArg::Heat => GeodesicMethod::Heat,
            MethodArg::Graph => GeodesicMethod::Graph,
        }
    }
}

/// Arguments of `gnathos geodesic`.
#[derive(clap::Args)]
#[command(
    after_help = "Points (P) are given as:\n  x,y,z               a 3D point in mm, projected onto the closest surface point\n  v:INDEX             a mesh vertex (0-based)\n  LANDMARKS_FILE#ID   a landmark from any landmark file gnathos reads (e.g. jaw.mrk.json#7L);\n                      multi-specimen files need --specimen, files without ids (TPS)\n                      --ids-in-scheme-order\n\nExamples:\n  gnathos geodesic jaw.ply --from v:10 --to v:2000 --json\n  gnathos geodesic jaw.ply --from marks.mrk.json#1 --to marks.mrk.json#7L --path path.csv\n  gnathos geodesic jaw.ply --from class.tps#1 --to class.tps#7L --specimen S2 --ids-in-scheme-order\n  gnathos geodesic jaw.ply --from v:0 --field distance.ply      (distance at every vertex, colour-mapped)"
)]
pub struct Args {
    /// Mesh file (`-`: standard input, with --format).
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
    /// Format of the mesh given as `-` (standard input): stl, ply, obj, off or glb.
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// Refuse x,y,z or landmark points farther than this from the surface (mm).
    #[arg(long, value_name = "MM", default_value_t = 5.0)]
    pub max_offset: f64,
    /// `--specimen`, `--ids-in-scheme-order` for `FILE#ID` points.
    #[command(flatten)]
    pub landmarks: FileChoiceArgs,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `geodesic`.
pub fn run(args: Args) -> anyhow::Result<()> {
    crate::output::streams(
        &[("MESH", Some(&args.mesh))],
        &[],
        args.format.as_deref(),
        None,
    )?;
    let path = args.path.clone();
    let report = geodesic(&GeodesicOptions {
        mesh: args.mesh,
        from: args.from,
        to: args.to,
        method: args.method.to_pipeline(),
        path: args.path,
        field: args.field,
        max_offset: args.max_offset,
        landmarks: args.landmarks.choice(None),
    })?;
    print_notes(&report.notes);
    if args.json {
        return print_json(&report);
    }
    if let Some(d) = report.distance {
        outln!(
            "{d:.4} mm ({} geodesic; straight line {:.4} mm)",
            report.method,
            report.euclidean.unwrap_or(f64::NAN)
        );
    }
    if let Some(p) = &path {
        outln!(
            "path: {} points, length {:.4} mm -> {}",
            report.path_points.unwrap_or(0),
            report.path_length.unwrap_or(f64::NAN),
            p.display()
        );
    }
    if let Some(f) = &report.field {
        outln!("distance field -> {f}");
    }
    Ok(())
}
