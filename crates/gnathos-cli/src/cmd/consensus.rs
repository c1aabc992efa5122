//! `gnathos consensus FILES… --mesh M -o OUT`: the mean marking of several observations, snapped.

use std::path::PathBuf;

use gnathos_pipeline::consensus::{run as consensus, ConsensusOptions};

use crate::cmd::file_choice::FileChoiceArgs;
use crate::output::outln;
use crate::output::{print_json_sorted, print_notes};

/// Arguments of `gnathos consensus`.
#[derive(clap::Args)]
#[command(
    after_help = "Each file is one observation (observer x session) of the same specimen; the consensus is\n\
the per-landmark mean, snapped to the surface. Every file is first converted to the mesh's\n\
frame and units (to the first file's frame when the mesh declares none); a duplicated id is\n\
an error; files without ids (TPS) need --ids-in-scheme-order, multi-specimen files\n\
--specimen. The output format follows OUT's extension\n\
(.json gnathos, .mrk.json Slicer, .fcsv, .csv, .pts, .tps, .txt Morphologika).\n\n\
Example:\n  gnathos consensus S1.O1.s1.json S1.O1.s2.json S1.O2.s1.json --mesh S1.ply -o S1.consensus.mrk.json"
)]
pub struct Args {
    /// Observation files (landmark files of one specimen).
    #[arg(required = true)]
    pub observations: Vec<PathBuf>,
    /// The specimen's mesh (for snapping).
    #[arg(long)]
    pub mesh: PathBuf,
    /// Output landmark file.
    #[arg(short = 'o', long = "out", visible_alias = "output")]
    pub out: PathBuf,
    /// Refuse a consensus landmark farther than this from the surface (mm).
    #[arg(long, default_value_t = 5.0)]
    pub max_offset: f64,
    /// `--specimen` (of every observation file), `--ids-in-scheme-order`.
    #[command(flatten)]
    pub files: FileChoiceArgs,
    /// Format of OUT given as `-` (standard output; the printed results then go to stderr).
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// Format of the input given as `-` (standard input): a mesh format (stl, ply, obj, off,
    /// glb) or a landmark format (json, mrk-json, fcsv, csv, csv-wide, pts, morphologika, tps).
    #[arg(long, value_name = "FORMAT")]
    pub input_format: Option<String>,
    /// Print what was done as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `consensus`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mut inputs: Vec<(&str, Option<&std::path::Path>)> = args
        .observations
        .iter()
        .map(|p| ("an observation file", Some(p.as_path())))
        .collect();
    inputs.push(("--mesh", Some(&args.mesh)));
    crate::output::streams(
        &inputs,
        &[("--out", Some(&args.out))],
        args.input_format.as_deref(),
        args.format.as_deref(),
    )?;
    let report = consensus(&ConsensusOptions {
        observations: args.observations,
        mesh: args.mesh,
        out: args.out,
        max_offset: args.max_offset,
        specimen: args.files.specimen,
        ids_in_scheme_order: args.files.ids_in_scheme_order,
        scheme: args.files.scheme,
    })?;
    print_notes(&report.notes);
    if args.json {
        return print_json_sorted(&report);
    }
    outln!(
        "consensus of {} observations: {} landmarks (largest snap {:.3} mm) -> {}",
        report.observations,
        report.landmarks,
        report.max_snap_offset_mm,
        report.out
    );
    Ok(())
}
