//! `gnathos validate STUDY.toml --out DIR`: the paper's Table 2 for every ordered pair of
//! specimens and every scaling method — scale the source to the target, register (chin-axis
//! protocol, optionally ICP), compare the surfaces — with a summary per method.

use std::path::PathBuf;

use anyhow::bail;
use clap::ValueEnum;
use gnathos_pipeline::scale::ScaleMethod;
use gnathos_pipeline::validate::{self as pipeline, ValidateOptions};

use crate::output::outln;
use crate::output::{print_json, CliProgress};

/// Which landmarks stand for each specimen.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum LandmarkSource {
    /// The mean of every observation (observers × sessions), snapped to the mesh.
    Consensus,
    /// The manifest's `truth` file (synthetic classes), snapped to the mesh.
    Truth,
}

impl LandmarkSource {
    fn to_pipeline(self) -> pipeline::LandmarkSource {
        match self {
            LandmarkSource::Consensus => pipeline::LandmarkSource::Consensus,
            LandmarkSource::Truth => pipeline::LandmarkSource::Truth,
        }
    }
}

/// Registration before the comparison.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum RegistrationArg {
    /// The paper's chin-axis protocol.
    Paper,
    /// Each method's own fitted pose (rigid landmark fit for unscaled/uniform/growth).
    Fit,
    /// The chin-axis protocol, then ICP onto the target surface.
    Icp,
}

/// Arguments of `gnathos validate`.
#[derive(clap::Args)]
#[command(
    after_help = "For every ordered pair (source, target) of specimens and every method: the source is scaled to the\n\
target (uniform uses exact geodesic reference lengths of the manifest's reference pair, default 1-7,\n\
averaged over L/R), registered by the paper's chin-axis protocol (landmarks 1, 2, 3 in coincidence, then\n\
the rotation about the chin axis minimising the 7L/7R distances; with --icp refined by trimmed ICP), and\n\
compared with the target surface (every vertex of the scaled source to the target surface, signed).\n\n\
Writes DIR/validation.csv and .json (one row per pair x method: source, target, method, polygons,\n\
vertices, max, mean, sd, rms, within_tolerance (%), fre, tre, ...) and DIR/summary.csv and .json (mean\n\
over pairs per method). When the manifest lists `parameters` files (synthetic classes from\n\
`gnathos synth`), the recovered uniform scale factor is checked against the true size ratio\n\
size_target / size_source (column scale_error_pct). The best method (lowest mean RMS) is marked.\n\n\
Partial landmark sets: a study file lacking a scheme id is refused (every one listed, naming the file\n\
and specimen); with --allow-missing each pair x method uses what both specimens have and lists what it\n\
left out (row key left_out: what, reason; CSV column left_out); a pair a method cannot do at all\n\
(e.g. a chin landmark absent) is a row with its error, not a failed run (docs/validation.md).\n\n\
With --shard K/N only the K-th of N slices of the ordered pairs (source-major, each with every\n\
method) is computed, reading only the specimens those pairs need, and DIR/validate.part-K-of-N.cbor is\n\
written; `gnathos merge DIR -o OUT` combines the N parts into exactly the files an unsharded run writes\n\
(docs/cluster.md).\n\n\
Examples:\n  gnathos synth --out class1 && gnathos validate class1/study.toml --out class1/validation\n  gnathos validate study.toml --out val --methods uniform,tps --tolerance 2 --icp --json\n  gnathos validate partial/study.toml --out val --allow-missing --json"
)]
pub struct Args {
    /// Study manifest (TOML; see docs/study-manifest.md).
    pub study: PathBuf,
    /// Output folder (created if missing).
    #[arg(short = 'o', long, visible_alias = "output", value_name = "DIR")]
    pub out: PathBuf,
    /// Scaling methods, comma-separated: unscaled (registration only, the baseline), uniform,
    /// growth (the paper's), growth-two-factor, similarity, affine, tps.
    #[arg(
        long,
        value_name = "LIST",
        default_value = "unscaled,uniform,growth,similarity,affine,tps"
    )]
    pub methods: String,
    /// Tolerance for the percentage of vertices within it, mm.
    #[arg(long, value_name = "MM", default_value_t = 3.0)]
    pub tolerance: f64,
    /// Refine the registration by ICP onto the target surface (= --registration icp).
    #[arg(long)]
    pub icp: bool,
    /// Registration before the comparison: paper (the chin-axis protocol: 1, 2, 3 in
    /// coincidence, then the rotation about the chin axis), fit (each method's own pose:
    /// similarity/affine/tps as fitted, the others by a rigid fit on every landmark), icp
    /// (paper, then ICP onto the target surface).
    #[arg(long, value_enum, default_value_t = RegistrationArg::Paper)]
    pub registration: RegistrationArg,
    /// Landmarks of each specimen.
    #[arg(long, value_enum, default_value_t = LandmarkSource::Consensus)]
    pub landmarks: LandmarkSource,
    /// Partial landmark sets: the study's files may lack scheme ids (without it every absent
    /// id is an error naming its file and specimen). Each pair x method then uses what both
    /// specimens have — fits, FRE, TRE and LOO-TRE over the common landmarks; a reference-pair
    /// side one lacks is left out of both (1-7L vs 1-7L); growth uses the source's other
    /// masseter side — and lists what it left out (`left_out` in the rows: what, reason).
    #[arg(long)]
    pub allow_missing: bool,
    /// Compute only shard K of N (a contiguous slice of the ordered pairs) and write
    /// DIR/validate.part-K-of-N.cbor for `gnathos merge`.
    #[arg(long, value_name = "K/N", value_parser = crate::cmd::study::parse_shard)]
    pub shard: Option<gnathos_pipeline::shard::Shard>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Print the rows and the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

fn parse_methods(text: &str) -> anyhow::Result<Vec<ScaleMethod>> {
    let mut out = Vec::new();
    for name in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let Some(m) = ScaleMethod::from_name(name) else {
            bail!("--methods: unknown method '{name}'; choose from unscaled, uniform, growth, growth-two-factor, similarity, affine, tps");
        };
        if !out.contains(&m) {
            out.push(m);
        }
    }
    if out.is_empty() {
        bail!("--methods is empty; give e.g. uniform,tps");
    }
    Ok(out)
}

/// Runs `validate`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let methods = parse_methods(&args.methods)?;
    if args.icp && args.registration == RegistrationArg::Fit {
        bail!("--icp and --registration fit contradict each other; give one (--icp = --registration icp)");
    }
    let registration = match args.registration {
        RegistrationArg::Paper => pipeline::Registration::Paper,
        RegistrationArg::Fit => pipeline::Registration::Fit,
        RegistrationArg::Icp => pipeline::Registration::Icp,
    };
    let options = ValidateOptions {
        study: args.study.clone(),
        methods: methods.clone(),
        tolerance: args.tolerance,
        icp: args.icp,
        landmarks: args.landmarks.to_pipeline(),
        registration,
        allow_missing: args.allow_missing,
    };
    let progress = CliProgress::new(args.quiet || args.json);
    if let Some(shard) = args.shard {
        let report = pipeline::run_shard(&options, &args.out, shard, &progress)?;
        return crate::cmd::study::print_shard(&report, args.json);
    }
    let report = pipeline::validate(&options, &args.out, &progress)?;
    for w in &report.warnings {
        crate::output::print_notes(&[format!("warning: {w}")]);
    }
    let left = left_out_summary(&report.rows);
    if !left.is_empty() {
        crate::output::print_notes(&[format!(
            "note: left out of some pairs (a specimen lacks a landmark; per row: left_out in validation.json/.csv): {}",
            left.join(", ")
        )]);
    }
    if args.json {
        print_json(&report)?;
        return Ok(());
    }
    print_report(&report, &args.out)
}

/// Every distinct `what` of the rows' `left_out`, in first-seen order.
fn left_out_summary(rows: &[pipeline::Row]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for l in rows.iter().flat_map(|r| &r.left_out) {
        if !out.contains(&l.what) {
            out.push(l.what.clone());
        }
    }
    out
}

/// Prints a validation report as tables (warnings for failed pairs on stderr).
pub fn print_report(
    report: &pipeline::ValidationReport,
    out: &std::path::Path,
) -> anyhow::Result<()> {
    let methods = report.summary.len();
    for r in report.rows.iter().filter(|r| r.error.is_some()) {
        crate::output::print_notes(&[format!(
            "warning: {} -> {} {}: {}",
            r.source,
            r.target,
            r.method,
            r.error.as_deref().unwrap_or("")
        )]);
    }
    outln!(
        "{} ordered pairs, tolerance {} mm, registration {}",
        report.rows.len() / methods.max(1),
        report.tolerance,
        match report.registration {
            "paper" => "paper (chin-axis)",
            "icp" => "chin-axis + ICP",
            other => other,
        }
    );
    outln!(
        "  {:<17} {:>5} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>8} {:>8} {:>10}",
        "method",
        "pairs",
        "max",
        "mean",
        "sd",
        "rms",
        "within%",
        "fre",
        "tre",
        "loo-tre",
        "scale err%"
    );
    // No statistic where it cannot be computed (every pair failed, no landmark to measure).
    let num = |v: f64, width: usize, digits: usize| {
        if v.is_finite() {
            format!("{v:>width$.digits$}")
        } else {
            format!("{:>width$}", "-")
        }
    };
    for s in &report.summary {
        outln!(
            "{} {:<17} {:>5} {} {} {} {} {} {} {} {:>8} {:>10}",
            if s.best { "*" } else { " " },
            s.method,
            s.pairs,
            num(s.max, 9, 3),
            num(s.mean, 9, 3),
            num(s.sd, 9, 3),
            num(s.rms, 9, 3),
            num(s.within_tolerance, 9, 2),
            num(s.fre, 8, 3),
            num(s.tre, 8, 3),
            s.tre_loo
                .map(|e| format!("{e:.3}"))
                .unwrap_or_else(|| "-".into()),
            s.mean_abs_scale_error_pct
                .map(|e| format!("{e:.3}"))
                .unwrap_or_else(|| "-".into())
        );
    }
    outln!(
        "* best (lowest mean RMS, mm); distances in mm; fre/tre on the registration's landmarks / the others,\n  loo-tre leave-one-landmark-out (docs/validation.md); tables in {}",
        out.display()
    );
    Ok(())
}
