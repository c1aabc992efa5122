//! `gnathos study STUDY.toml --out DIR`: the paper's analysis over a set of specimens.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::ValueEnum;
use gnathos_mesh::TriMesh;
use gnathos_morpho::measure::DistanceMethod;
use gnathos_morpho::study::{load_study, run_study, Manifest, StudyOptions, StudyResults};
use serde::Serialize;

use crate::figures;
use crate::output::print_json;

/// Length method for pair measurements.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum LengthMethod {
    /// Exact geodesic along the surface (default, the reference).
    Exact,
    /// Heat-method geodesic (fast, about 1-4 % error).
    Heat,
    /// Shortest path on mesh edges (approximate, too long).
    Graph,
    /// Straight line between the snapped landmarks.
    Euclidean,
}

impl LengthMethod {
    /// The morpho method.
    pub fn to_morpho(self) -> DistanceMethod {
        match self {
            LengthMethod::Exact => DistanceMethod::Exact,
            LengthMethod::Heat => DistanceMethod::Heat,
            LengthMethod::Graph => DistanceMethod::Graph,
            LengthMethod::Euclidean => DistanceMethod::Euclidean,
        }
    }
}

/// Arguments of `gnathos study`.
#[derive(clap::Args)]
#[command(
    after_help = "The manifest format is described in docs/study-manifest.md (`gnathos synth` writes one).\n\n\
Writes DIR/results.json, CSV tables (local_ratios, global_ratios, summaries, asymmetry,\n\
local_ratio_averages, precision) and figures: global_ratios.svg (the paper's Figure 6: squares = left,\n\
triangles = right, one panel per observer), lr_averages.svg (Figure 7), precision.svg.\n\n\
Example:\n  gnathos synth --out class && gnathos study class/study.toml --out class/study"
)]
pub struct Args {
    /// Study manifest (TOML).
    pub manifest: PathBuf,
    /// Output folder for tables and figures.
    #[arg(long)]
    pub out: PathBuf,
    /// How pair lengths are measured.
    #[arg(long, value_enum, default_value_t = LengthMethod::Exact)]
    pub method: LengthMethod,
    /// Skip the geodesic EDMA mean form (the full landmark x landmark geodesic matrix per
    /// specimen, the slowest part); the Euclidean EDMA form is always computed.
    #[arg(long)]
    pub no_geodesic_edma: bool,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Summary<'a> {
    name: &'a str,
    method: &'a str,
    reference_pair: &'a [String; 2],
    reference_choice: Option<&'a gnathos_morpho::observers::ReferenceChoice>,
    summaries: &'a [gnathos_morpho::ratios::RatioSummary],
    consensus_summaries: &'a [gnathos_morpho::ratios::RatioSummary],
    most_precise_landmarks: Vec<&'a str>,
    files: Vec<String>,
}

/// Loads and runs a study.
pub fn compute(
    manifest: &Path,
    method: LengthMethod,
    geodesic_edma: bool,
) -> anyhow::Result<StudyResults> {
    let checked = Manifest::from_file(manifest)?;
    let loaded = load_study(checked)?;
    let load_mesh = |p: &Path| -> Result<TriMesh, String> {
        gnathos_io::read_mesh(p)
            .map(|f| f.mesh)
            .map_err(|e| e.to_string())
    };
    let opts = StudyOptions {
        method: method.to_morpho(),
        geodesic_edma,
        ..StudyOptions::default()
    };
    Ok(run_study(&loaded, &load_mesh, &opts)?)
}

/// Writes the tables and the figures of `results` into `dir`; returns the files written.
pub fn write_outputs(results: &StudyResults, dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut files = results
        .write_tables(dir)
        .with_context(|| format!("cannot write the study tables into {}", dir.display()))?;
    // A figure is left out (with a note on stderr) when the study has no data for it, e.g.
    // the precision plot when every specimen has a single observation.
    let figs: [(&str, Result<String, gnathos_report::plot::PlotError>); 3] = [
        (
            "global_ratios.svg",
            figures::global_ratio_plot(results).to_svg(),
        ),
        (
            "lr_averages.svg",
            figures::lr_average_plot(results).to_svg(),
        ),
        ("precision.svg", figures::precision_plot(results).to_svg()),
    ];
    for (name, svg) in figs {
        match svg {
            Ok(svg) => {
                let p = dir.join(name);
                gnathos_io::write_atomic(&p, svg.as_bytes())?;
                files.push(p);
            }
            Err(e) => eprintln!("note: {name} not drawn: {e}"),
        }
    }
    Ok(files)
}

/// Runs `study`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let results = compute(&args.manifest, args.method, !args.no_geodesic_edma)?;
    let files = write_outputs(&results, &args.out)?;
    let summary = Summary {
        name: &results.name,
        method: results.method.as_str(),
        reference_pair: &results.reference_pair,
        reference_choice: results.precision.reference.as_ref(),
        summaries: &results.summaries,
        consensus_summaries: &results.consensus_summaries,
        most_precise_landmarks: results
            .precision
            .ranking
            .iter()
            .take(5)
            .map(|s| s.as_str())
            .collect(),
        files: files.iter().map(|p| p.display().to_string()).collect(),
    };
    if args.json {
        return print_json(&summary);
    }
    println!("{} ({} lengths)", results.name, results.method.as_str());
    println!(
        "reference pair ({}, {})",
        results.reference_pair[0], results.reference_pair[1]
    );
    println!("global ratios GR = LR(a)/LR(b), observers' markings:");
    print_summaries(&results.summaries);
    println!("consensus markings:");
    print_summaries(&results.consensus_summaries);
    println!(
        "most precise landmarks: {}",
        summary.most_precise_landmarks.join(", ")
    );
    println!("wrote {} files to {}", files.len(), args.out.display());
    Ok(())
}

fn print_summaries(s: &[gnathos_morpho::ratios::RatioSummary]) {
    for r in s {
        let pct = |v: Option<f64>| {
            v.map(|x| format!("{:.1} %", 100.0 * x))
                .unwrap_or("-".into())
        };
        println!(
            "  {:<28} n={:<5} max|GR-1| {:>8}  RMS(GR-1) {:>8}",
            r.scope,
            r.count,
            pct(r.max_abs_deviation),
            pct(r.rms_deviation)
        );
    }
}
