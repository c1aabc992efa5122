//! `gnathos study STUDY.toml --out DIR`: the paper's analysis over a set of specimens.

use std::path::PathBuf;

use clap::ValueEnum;
use gnathos_pipeline::measure::DistanceMethod;
use gnathos_pipeline::shard::Shard;
use gnathos_pipeline::study::{run as run_study, run_shard, RatioSummary, StudyRunOptions};

use crate::output::outln;
use crate::output::{print_json, print_notes, CliProgress};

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
With --shard K/N only the K-th of N slices of the specimens is measured and DIR/study.part-K-of-N.cbor\n\
is written (K zero-padded to N's width); `gnathos merge DIR -o OUT` combines the N parts into exactly the\n\
files an unsharded run writes (docs/cluster.md).\n\n\
Example:\n  gnathos synth --out class && gnathos study class/study.toml --out class/study\n  \
gnathos study class/study.toml --shard 2/3 --out parts && gnathos merge parts -o class/study"
)]
pub struct Args {
    /// Study manifest (TOML).
    pub manifest: PathBuf,
    /// Output folder for tables and figures.
    #[arg(short = 'o', long, visible_alias = "output")]
    pub out: PathBuf,
    /// How pair lengths are measured.
    #[arg(long, value_enum, default_value_t = LengthMethod::Exact)]
    pub method: LengthMethod,
    /// Skip the geodesic EDMA mean form (the full landmark x landmark geodesic matrix per
    /// specimen, the slowest part); the Euclidean EDMA form is always computed.
    #[arg(long)]
    pub no_geodesic_edma: bool,
    /// Measure only shard K of N (a contiguous slice of the specimens, manifest order) and
    /// write DIR/study.part-K-of-N.cbor for `gnathos merge`.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Partial landmark sets: the manifest's files may lack scheme ids (without it every
    /// absent id is an error naming its file and specimen); the pairs needing an absent
    /// landmark are skipped and listed (`skipped_pairs` in --json and results.json), as those
    /// of a landmark marked missing always are.
    #[arg(long)]
    pub allow_missing: bool,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Parses `--shard K/N`.
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    text.parse::<Shard>().map_err(|e| e.to_string())
}

/// Runs `study`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let options = StudyRunOptions {
        manifest: args.manifest,
        out: args.out.clone(),
        method: args.method.to_morpho(),
        geodesic_edma: !args.no_geodesic_edma,
        allow_missing: args.allow_missing,
    };
    let progress = CliProgress::new(args.json);
    if let Some(shard) = args.shard {
        let report = run_shard(&options, shard, &progress)?;
        return print_shard(&report, args.json);
    }
    let report = run_study(&options, &progress)?;
    print_notes(&report.notes);
    if !report.skipped_pairs.is_empty() {
        print_notes(&[format!(
            "note: {} pair(s) of the markings not measured (a landmark missing; skipped_pairs in results.json), e.g. {} {} {}-{} {:?}: {}",
            report.skipped_pairs.len(),
            report.skipped_pairs[0].specimen,
            report.skipped_pairs[0].observer,
            report.skipped_pairs[0].pair[0],
            report.skipped_pairs[0].pair[1],
            report.skipped_pairs[0].side,
            report.skipped_pairs[0].reason
        )]);
    }
    if args.json {
        return print_json(&report);
    }
    print_report(&report, &args.out)
}

/// Prints a study report as text.
pub fn print_report(
    report: &gnathos_pipeline::study::StudyReport,
    out: &std::path::Path,
) -> anyhow::Result<()> {
    outln!("{} ({} lengths)", report.name, report.method);
    outln!(
        "reference pair ({}, {})",
        report.reference_pair[0],
        report.reference_pair[1]
    );
    outln!("global ratios GR = LR(a)/LR(b), observers' markings:");
    print_summaries(&report.summaries)?;
    outln!("consensus markings:");
    print_summaries(&report.consensus_summaries)?;
    match &report.most_precise_landmarks_reason {
        Some(why) => outln!("most precise landmarks: not computed ({why})"),
        None => outln!(
            "most precise landmarks: {}",
            report.most_precise_landmarks.join(", ")
        ),
    }
    outln!("wrote {} files to {}", report.files.len(), out.display());
    Ok(())
}

/// Prints what a shard run wrote (`--json`: the [`gnathos_pipeline::shard::ShardReport`]).
pub fn print_shard(
    report: &gnathos_pipeline::shard::ShardReport,
    json: bool,
) -> anyhow::Result<()> {
    if json {
        return print_json(report);
    }
    outln!(
        "{} shard {}: items [{}, {}) of {}, {} result(s) in {}",
        report.kind,
        report.shard,
        report.range[0],
        report.range[1],
        report.total,
        report.results,
        report.file
    );
    Ok(())
}

/// Prints GR summaries as a table.
pub fn print_summaries(s: &[RatioSummary]) -> anyhow::Result<()> {
    for r in s {
        let pct = |v: Option<f64>| {
            v.map(|x| format!("{:.1} %", 100.0 * x))
                .unwrap_or("-".into())
        };
        outln!(
            "  {:<28} n={:<5} max|GR-1| {:>8}  RMS(GR-1) {:>8}",
            r.scope,
            r.count,
            pct(r.max_abs_deviation),
            pct(r.rms_deviation)
        );
    }
    Ok(())
}
