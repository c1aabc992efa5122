//! `gnathos transfer-landmarks --template-mesh M --template-landmarks L --mesh TARGET -o OUT`:
//! place landmarks on a mesh automatically from one template mandible, with the engine of
//! `gnathos landmark` (feature-based global alignment, scaled ICP, non-rigid CPD, projection,
//! normal-matching refinement). Reports residuals and a left/right check.

use std::path::PathBuf;

use gnathos_pipeline::transfer::{transfer, TransferLandmarksOptions, DEFAULT_SAMPLES};

use crate::cmd::file_choice::FileChoiceArgs;
use crate::cmd::landmark::OutputArgs;
use crate::output::outln;
use crate::output::{print_json, print_notes, CliProgress};

/// Arguments of `gnathos transfer-landmarks`.
#[derive(clap::Args)]
#[command(
    after_help = "The engine is `gnathos landmark`'s with one template: FPFH features + RANSAC (the meshes may be in\n\
any pose; no principal axes are used), symmetric scaled point-to-plane ICP, two-stage non-rigid\n\
Coherent Point Drift, projection onto the surface, normal-matching refinement. With several\n\
templates use `gnathos landmark` (per-landmark median and spread).\n\n\
The template's landmarks should be in RAS or LPS (its +z is taken as superior for the side check).\n\
The output landmarks are in the target mesh's own (possibly arbitrary) frame; no frame is declared\n\
unless --declare-frame. OUT.provenance.json beside OUT records the method, template and options.\n\
These are template-transferred positions, not expert markings: check them (e.g. render them).\n\n\
Example:\n  gnathos synth --out tpl --specimens 1 --observers 1 --sessions 1\n  gnathos transfer-landmarks --template-mesh tpl/meshes/S1.ply --template-landmarks tpl/landmarks/S1.truth.json --mesh jaw.off -o jaw.mrk.json --name jaw"
)]
pub struct Args {
    /// Template mesh (e.g. a synthetic mandible from `gnathos synth`).
    #[arg(long, value_name = "M")]
    pub template_mesh: PathBuf,
    /// Landmarks of the template mesh.
    #[arg(long, value_name = "L")]
    pub template_landmarks: PathBuf,
    /// Target mesh that receives the landmarks.
    #[arg(long, value_name = "TARGET")]
    pub mesh: PathBuf,
    #[command(flatten)]
    pub out: OutputArgs,
    /// Format of the input given as `-` (standard input): a mesh format (stl, ply, obj, off,
    /// glb) or a landmark format (json, mrk-json, fcsv, csv, csv-wide, pts, morphologika, tps).
    /// Any one input may be `-`.
    #[arg(long, value_name = "FORMAT")]
    pub input_format: Option<String>,
    /// Similarity only: no deformation and no refinement; the mapped template landmarks are
    /// snapped to the surface (the previous engine's flag that skipped its affine stage).
    #[arg(long)]
    pub no_affine: bool,
    /// Registration samples per surface (features, RANSAC, ICP, deformation).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_SAMPLES)]
    pub samples: usize,
    /// Seed of the random alignment draws (same seed, same output).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// `--specimen`, `--ids-in-scheme-order` for the template landmark file.
    #[command(flatten)]
    pub template: FileChoiceArgs,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `transfer-landmarks`.
pub fn run(args: Args) -> anyhow::Result<()> {
    crate::output::streams(
        &[
            ("--template-mesh", Some(&args.template_mesh)),
            ("--template-landmarks", Some(&args.template_landmarks)),
            ("--mesh", Some(&args.mesh)),
        ],
        &[("--out", Some(&args.out.output))],
        args.input_format.as_deref(),
        args.out.format.as_deref(),
    )?;
    let report = transfer(
        &TransferLandmarksOptions {
            template_mesh: args.template_mesh,
            template_landmarks: args.template_landmarks,
            mesh: args.mesh,
            out: args.out.into(),
            no_affine: args.no_affine,
            samples: args.samples,
            seed: args.seed,
            template_choice: args.template.choice(None),
        },
        &CliProgress::new(args.json),
    )?;
    print_notes(&report.notes);
    if args.json {
        return print_json(&report);
    }
    let o = &report.outcome;
    outln!(
        "{} -> {}: scale {:.4}, surface RMS {:.3} mm (similarity) / {:.3} mm (final{}), hypothesis {} (runner-up RMS x{:.2})",
        report.template_mesh,
        report.mesh,
        o.similarity_scale.unwrap_or(f64::NAN),
        o.similarity_rms,
        o.final_rms,
        if o.deformed { ", deformed" } else { ", similarity only" },
        o.chosen_hypothesis,
        o.runner_up_ratio
    );
    outln!(
        "landmark residuals: RMS {:.3} mm, max {:.3} mm ({} landmarks) -> {} (provenance {})",
        o.residual_rms,
        o.residual_max,
        o.landmarks.len(),
        report.output,
        report.provenance
    );
    match &o.side_check {
        Some(s) => outln!("side check: {}", s.message),
        None => outln!("side check: not possible (too few landmarks)"),
    }
    for w in &o.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
