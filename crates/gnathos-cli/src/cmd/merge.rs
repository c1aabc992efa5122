//! `gnathos merge PARTS… -o DIR`: combine the part files of a sharded `study` or `validate`.

use std::path::PathBuf;

use gnathos_pipeline::shard::{merge, MergeReport};

use crate::output::{print_json, print_notes, CliProgress};

/// Arguments of `gnathos merge`.
#[derive(clap::Args)]
#[command(
    after_help = "PARTS are the files written by `gnathos study|validate STUDY.toml --shard K/N --out DIR`\n\
(DIR/study.part-K-of-N.cbor, DIR/validate.part-K-of-N.cbor), or folders holding them. They must be\n\
exactly shards 1..N of one run: a missing shard, a shard given twice, or parts of another command,\n\
manifest, option set or gnathos version is an error naming the files (exit 1).\n\n\
Writes into DIR exactly the files the unsharded command writes, byte for byte: for study parts\n\
results.json, the CSV tables and the figures (the study-wide statistics — global ratios over every\n\
specimen pair, summaries, EDMA mean forms — are computed here from the per-specimen parts); for\n\
validation parts validation.csv/.json and summary.csv/.json. --json prints what the unsharded\n\
command prints with --json.\n\n\
Example (docs/cluster.md runs this through Snakemake, locally or on Slurm):\n  \
for k in 1 2 3; do gnathos validate class/study.toml --shard $k/3 --out parts; done\n  \
gnathos merge parts -o class/validation"
)]
pub struct Args {
    /// Part files, or folders of part files.
    #[arg(required = true, value_name = "PARTS")]
    pub parts: Vec<PathBuf>,
    /// Output folder (created if missing).
    #[arg(short = 'o', long = "out", value_name = "DIR")]
    pub out: PathBuf,
    /// Print the merged report as JSON (the keys of `gnathos study|validate --json`).
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `merge`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let report = merge(
        &args.parts,
        &args.out,
        &CliProgress::new(args.quiet || args.json),
    )?;
    if args.json {
        if let MergeReport::Study(r) = &report {
            print_notes(&r.notes);
        }
        return print_json(&report);
    }
    match &report {
        MergeReport::Study(r) => {
            print_notes(&r.notes);
            crate::cmd::study::print_report(r, &args.out)
        }
        MergeReport::Validate(r) => crate::cmd::validate::print_report(r, &args.out),
    }
}
