//! `gnathos consensus FILES… --mesh M -o OUT`: the mean marking of several observations, snapped.

use std::path::PathBuf;

use anyhow::Context;
use gnathos_io::landmarks::{write_landmarks, LandmarkFormat, NamedLandmarkSet};
use gnathos_morpho::observers::{consensus, Observation};
use gnathos_morpho::snap::SnapOptions;

use crate::output::print_json;

/// Arguments of `gnathos consensus`.
#[derive(clap::Args)]
#[command(
    after_help = "Each file is one observation (observer x session) of the same specimen; the consensus is\n\
the per-landmark mean, snapped to the surface. The output format follows OUT's extension\n\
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
    #[arg(short = 'o', long = "out")]
    pub out: PathBuf,
    /// Refuse a consensus landmark farther than this from the surface (mm).
    #[arg(long, default_value_t = 5.0)]
    pub max_offset: f64,
    /// Print what was done as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `consensus`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mesh = gnathos_io::read_mesh(&args.mesh)?.mesh;
    let mut obs = Vec::new();
    for (i, f) in args.observations.iter().enumerate() {
        let sets = gnathos_io::landmarks::read_landmarks(f)?;
        let set = sets
            .into_iter()
            .next()
            .with_context(|| format!("{}: no landmarks in the file", f.display()))?
            .set;
        obs.push(Observation {
            observer: f.display().to_string(),
            session: i as u32 + 1,
            set,
        });
    }
    let snap = SnapOptions {
        refuse_mm: args.max_offset,
        ..SnapOptions::default()
    };
    let (set, report) = consensus(&obs, Some(&mesh), &snap, &args.mesh.display().to_string())?;
    let format = LandmarkFormat::from_path(&args.out).with_context(|| {
        format!(
            "cannot tell the landmark format from '{}': use .json, .mrk.json, .fcsv, .csv, .pts, .tps or .txt",
            args.out.display()
        )
    })?;
    write_landmarks(
        &args.out,
        &[NamedLandmarkSet::new(None, set.clone())],
        format,
    )?;
    let max_offset = report.as_ref().map(|r| r.max_offset_mm).unwrap_or(0.0);
    if args.json {
        return print_json(&serde_json::json!({
            "observations": args.observations.len(),
            "landmarks": set.len(),
            "max_snap_offset_mm": max_offset,
            "out": args.out.display().to_string(),
        }));
    }
    println!(
        "consensus of {} observations: {} landmarks (largest snap {:.3} mm) -> {}",
        args.observations.len(),
        set.len(),
        max_offset,
        args.out.display()
    );
    Ok(())
}
