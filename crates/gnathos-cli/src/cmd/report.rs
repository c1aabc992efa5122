//! `gnathos report --study DIR --validation DIR -o report.html`: the cohort report.

use std::path::PathBuf;

use gnathos_pipeline::cohort::{report, ReportOptions};

use crate::output::outln;
use crate::output::{print_json, print_notes, CliProgress};

/// Arguments of `gnathos report`.
#[derive(clap::Args)]
#[command(
    after_help = "Reads DIR/results.json of a study folder (written by `gnathos study` or by `gnathos merge` of study\n\
parts) and validation.json + summary.json of a validation folder (`gnathos validate`, or merged parts),\n\
and writes one self-contained HTML page: GR summaries and the study figures, the per-method validation\n\
table with the best method marked, the distribution of per-pair RMS of the best method, failed pairs,\n\
and links to the tables. The same inputs give the same bytes.\n\n\
Example (the last step of workflow/Snakefile, docs/cluster.md):\n  \
gnathos report --study cohort/study --validation cohort/validation -o cohort/report.html"
)]
pub struct Args {
    /// Study output folder (results.json).
    #[arg(long, value_name = "DIR")]
    pub study: Option<PathBuf>,
    /// Validation output folder (validation.json, summary.json).
    #[arg(long, value_name = "DIR")]
    pub validation: Option<PathBuf>,
    /// The HTML file to write.
    #[arg(short = 'o', long = "out", value_name = "FILE")]
    pub out: PathBuf,
    /// Print a summary as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `report`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let r = report(
        &ReportOptions {
            study: args.study,
            validation: args.validation,
            out: args.out,
        },
        &CliProgress::new(true),
    )?;
    print_notes(&r.notes);
    if args.json {
        return print_json(&r);
    }
    if let Some(n) = r.specimens {
        outln!("study: {n} specimens");
    }
    if let (Some(rows), Some(failed)) = (r.validation_rows, r.failed_rows) {
        outln!(
            "validation: {rows} pair x method rows, {failed} failed, best method {}",
            r.best_method.as_deref().unwrap_or("-")
        );
    }
    outln!("report: {}", r.report);
    Ok(())
}
