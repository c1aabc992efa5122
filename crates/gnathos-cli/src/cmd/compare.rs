//! `gnathos compare A B`: signed closest-point distances between two surfaces, both ways,
//! with statistics, the Hausdorff distance, a colour distance map and per-vertex CSV.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context};
use gnathos_fit::{compare_meshes, CompareOptions, Comparison, DistanceStats};
use gnathos_mesh::TriMesh;
use gnathos_report::{colors_for, ColorBar, ColorMap};

use crate::output::print_json;

/// Arguments of `gnathos compare`.
#[derive(clap::Args)]
#[command(
    after_help = "For every vertex of A the closest point on B's surface is found (and the other way round).\n\
Distances are signed by B's outward normal: positive when A's vertex lies outside B, negative inside\n\
(the metrology convention; exact on closed, outward-wound meshes). Statistics (mean, SD, RMS, max,\n\
percentiles) are over |d|; within_tolerance is the percentage of vertices with |d| <= --tolerance.\n\
The Hausdorff distance is the larger of the two maxima.\n\n\
Examples:\n  gnathos compare scaled.ply target.ply\n  gnathos compare scaled.ply target.ply --json | jq .a_to_b.rms\n  gnathos compare scaled.ply target.ply --unsigned --colored map.ply      (green 0 -> red max, map.colorbar.svg)\n  gnathos compare scaled.ply target.ply --colored map.glb --csv dist.csv --tolerance 2"
)]
pub struct Args {
    /// First mesh (A; the coloured map and the CSV are on its vertices).
    pub a: PathBuf,
    /// Second mesh (B).
    pub b: PathBuf,
    /// Print the result as JSON (`a_to_b`, `b_to_a`, `hausdorff`, ...).
    #[arg(long)]
    pub json: bool,
    /// Write A coloured by its distance to B: .ply (colours + `distance` scalar) or .glb; a
    /// colour bar is written next to it as <stem>.colorbar.svg.
    #[arg(long, value_name = "OUT")]
    pub colored: Option<PathBuf>,
    /// Tolerance for the percentage of vertices within it, mm.
    #[arg(long, value_name = "MM", default_value_t = 3.0)]
    pub tolerance: f64,
    /// Unsigned distances (no inside/outside sign; faster on open meshes, sequential colours).
    #[arg(long)]
    pub unsigned: bool,
    /// Write the per-vertex distances of A to B as CSV: vertex,x,y,z,distance.
    #[arg(long, value_name = "OUT.csv")]
    pub csv: Option<PathBuf>,
}

/// Reads a mesh, naming the command-line role in errors.
pub(crate) fn read(path: &Path, role: &str) -> anyhow::Result<TriMesh> {
    Ok(gnathos_io::read_mesh(path)
        .with_context(|| format!("reading {role}"))?
        .mesh)
}

/// The colour bar path for a coloured mesh `out`: `<dir>/<stem>.colorbar.svg`.
pub(crate) fn colorbar_path(out: &Path) -> PathBuf {
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "distance".into());
    out.with_file_name(format!("{stem}.colorbar.svg"))
}

/// Writes `mesh` coloured by `values` (one per vertex) plus its colour bar; returns the bar path.
pub(crate) fn write_colored(
    out: &Path,
    mesh: &TriMesh,
    values: &[f64],
    signed: bool,
) -> anyhow::Result<PathBuf> {
    let ext = out
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if ext != "ply" && ext != "glb" {
        bail!(
            "--colored {}: use a .ply (colours and the distance scalar) or .glb (colours) file name",
            out.display()
        );
    }
    let finite = values.iter().copied().filter(|v| v.is_finite());
    let (map, range) = if signed {
        let (lo, hi) = finite.fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
        (ColorMap::Diverging, (lo, hi))
    } else {
        let hi = finite.fold(0.0f64, |m, v| m.max(v.abs()));
        (ColorMap::Sequential, (0.0, hi))
    };
    let shown: Vec<f64> = if signed {
        values.to_vec()
    } else {
        values.iter().map(|v| v.abs()).collect()
    };
    let mut m = mesh.clone();
    m.clear_scalars();
    m.set_colors(Some(colors_for(&shown, map, range)))?;
    m.set_scalar("distance", values.to_vec())?;
    gnathos_io::write_mesh(out, &m, &gnathos_io::WriteOptions::default())?;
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
pub(crate) fn write_csv(out: &Path, mesh: &TriMesh, values: &[f64]) -> anyhow::Result<()> {
    let mut s = String::from("vertex,x,y,z,distance\n");
    for (i, (p, d)) in mesh.positions().iter().zip(values).enumerate() {
        let _ = writeln!(s, "{i},{},{},{},{d}", p.x, p.y, p.z);
    }
    gnathos_io::write_atomic(out, s.as_bytes())?;
    Ok(())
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
pub(crate) fn print_text(c: &Comparison, signed: bool) {
    println!("{}", stats_lines("A -> B", &c.a_to_b.stats, signed));
    println!("{}", stats_lines("B -> A", &c.b_to_a.stats, signed));
    println!("Hausdorff distance: {:.4} mm", c.hausdorff);
}

/// Runs `compare`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if !(args.tolerance.is_finite() && args.tolerance >= 0.0) {
        bail!(
            "--tolerance {}: expected a distance >= 0 in mm",
            args.tolerance
        );
    }
    let a = read(&args.a, "A")?;
    let b = read(&args.b, "B")?;
    if let (Some(fa), Some(fb)) = (a.frame(), b.frame()) {
        if fa != fb {
            bail!(
                "{} is in {fa} but {} is in {fb}; convert one of them first",
                args.a.display(),
                args.b.display()
            );
        }
    }
    let signed = !args.unsigned;
    let start = Instant::now();
    let c = compare_meshes(
        &a,
        &b,
        &CompareOptions {
            tolerance: args.tolerance,
            signed,
        },
    );
    let seconds = start.elapsed().as_secs_f64();
    let mut bar = None;
    if let Some(out) = &args.colored {
        bar = Some(write_colored(out, &a, &c.a_to_b.values, signed)?);
    }
    if let Some(out) = &args.csv {
        write_csv(out, &a, &c.a_to_b.values)?;
    }
    if args.json {
        let mut v = serde_json::to_value(&c)?;
        if let Some(o) = v.as_object_mut() {
            o.insert("a".into(), args.a.display().to_string().into());
            o.insert("b".into(), args.b.display().to_string().into());
            o.insert("signed".into(), signed.into());
            o.insert("tolerance".into(), args.tolerance.into());
            o.insert(
                "colored".into(),
                args.colored
                    .as_ref()
                    .map(|p| p.display().to_string())
                    .into(),
            );
            o.insert(
                "colorbar".into(),
                bar.as_ref().map(|p| p.display().to_string()).into(),
            );
            o.insert(
                "csv".into(),
                args.csv.as_ref().map(|p| p.display().to_string()).into(),
            );
            o.insert("seconds".into(), seconds.into());
        }
        print_json(&v)?;
    } else {
        print_text(&c, signed);
        if let (Some(out), Some(bar)) = (&args.colored, &bar) {
            println!("wrote {} (colour bar {})", out.display(), bar.display());
        }
        if let Some(out) = &args.csv {
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}
