//! `gnathos compare A B`: signed closest-point distances between two surfaces, both ways,
//! with statistics, the Hausdorff distance, a colour distance map and per-vertex CSV.

use std::fmt::Write as _;
use std::path::PathBuf;

use gnathos_pipeline::compare::{compare, CompareOptions};
use gnathos_pipeline::compare::{Comparison, DistanceStats};

use crate::output::outln;
use crate::output::print_json_sorted;

/// Arguments of `gnathos compare`.
#[derive(clap::Args)]
#[command(
    after_help = "For every vertex of A the closest point on B's surface is found (and the other way round).\n\
Distances are signed by B's outward normal: positive when A's vertex lies outside B, negative inside\n\
(the metrology convention; exact on closed, outward-wound meshes). Statistics (mean, SD, RMS, max,\n\
percentiles) are over |d|; within_tolerance is the percentage of vertices with |d| <= --tolerance.\n\
The Hausdorff distance is the larger of the two maxima.\n\n\
Examples:\n  gnathos compare scaled.ply target.ply\n  gnathos compare scaled.ply target.ply --json | jq .a_to_b.rms\n  gnathos compare scaled.ply target.ply --unsigned --colored map.ply      (green 0 -> red max, map.colorbar.svg)\n  gnathos compare scaled.ply target.ply --colored map.glb --csv dist.csv --tolerance 2\n  cat scan.stl | gnathos compare - target.ply --format stl --csv - > dist.csv"
)]
pub struct Args {
    /// First mesh (A; the coloured map and the CSV are on its vertices). Either A or B may
    /// be `-` (standard input, with --format).
    pub a: PathBuf,
    /// Second mesh (B).
    pub b: PathBuf,
    /// Print the result as JSON (`a_to_b`, `b_to_a`, `hausdorff`, ...).
    #[arg(long)]
    pub json: bool,
    /// Write A coloured by its distance to B: .ply (colours + `distance` scalar), or .glb/.gltf (unlit, for AR); a
    /// colour bar is written next to it as <stem>.colorbar.svg.
    #[arg(long, value_name = "OUT")]
    pub colored: Option<PathBuf>,
    /// Tolerance for the percentage of vertices within it, mm.
    #[arg(long, value_name = "MM", default_value_t = 3.0)]
    pub tolerance: f64,
    /// Format of the input given as `-` (standard input): stl, ply, obj, off or glb.
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// Unsigned distances (no inside/outside sign; faster on open meshes, sequential colours).
    #[arg(long)]
    pub unsigned: bool,
    /// Write the per-vertex distances of A to B as CSV: vertex,x,y,z,distance.
    #[arg(long, value_name = "OUT.csv")]
    pub csv: Option<PathBuf>,
}

fn stats_lines(name: &str, s: &DistanceStats, signed: bool) -> String {
    let mut t = format!(
        "{name}: {} vertices  mean {:.4}  sd {:.4}  rms {:.4}  max {:.4}  p50 {:.4}  p90 {:.4}  p95 {:.4} mm\n    area-weighted mean {:.4} mm, {:.2} % within {} mm",
        s.count, s.mean, s.sd, s.rms, s.max, s.p50, s.p90, s.p95, s.area_weighted_mean, s.within_tolerance, s.tolerance
    );
    if signed {
        let _ = write!(
            t,
            "; signed mean {:.4}, min {:.4}, max {:.4} mm",
            s.signed_mean, s.signed_min, s.signed_max
        );
    }
    t
}

/// Prints a comparison in text form.
pub(crate) fn print_text(c: &Comparison, signed: bool) -> anyhow::Result<()> {
    outln!("{}", stats_lines("A -> B", &c.a_to_b.stats, signed));
    outln!("{}", stats_lines("B -> A", &c.b_to_a.stats, signed));
    outln!("Hausdorff distance: {:.4} mm", c.hausdorff);
    Ok(())
}

/// Runs `compare`.
pub fn run(args: Args) -> anyhow::Result<()> {
    crate::output::streams(
        &[("A", Some(&args.a)), ("B", Some(&args.b))],
        &[("--csv", args.csv.as_deref())],
        args.format.as_deref(),
        None,
    )?;
    let signed = !args.unsigned;
    let spinner = crate::output::Spinner::start("comparing both ways", args.json);
    let report = compare(&CompareOptions {
        a: args.a,
        b: args.b,
        colored: args.colored,
        tolerance: args.tolerance,
        signed,
        csv: args.csv,
    })?;
    drop(spinner);
    if args.json {
        return print_json_sorted(&report);
    }
    print_text(&report.comparison, signed)?;
    if let (Some(out), Some(bar)) = (&report.colored, &report.colorbar) {
        outln!("wrote {out} (colour bar {bar})");
    }
    if let Some(out) = &report.csv {
        outln!("wrote {out}");
    }
    Ok(())
}
