//! `gnathos transfer-landmarks --template-mesh M --template-landmarks L --mesh TARGET -o OUT`:
//! place landmarks on a mesh automatically by registering a template mandible onto it
//! (PCA starts, symmetric trimmed similarity ICP, affine refinement) and snapping each mapped
//! template landmark to the closest target point. Reports residuals and a left/right check.

use std::path::PathBuf;

use gnathos_pipeline::transfer::{transfer, TransferLandmarksOptions};

use crate::cmd::file_choice::FileChoiceArgs;
use crate::output::outln;
use crate::output::{print_json, print_notes, CliProgress};

/// Arguments of `gnathos transfer-landmarks`.
#[derive(clap::Args)]
#[command(
    after_help = "The template's landmarks must be in RAS or LPS (its +z is taken as superior for the side check).\n\
The output landmarks are in the target mesh's own (possibly arbitrary) frame; no frame is declared.\n\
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
    /// Output landmark file; the format follows the extension unless --format is given
    /// (`-`: standard output, with --format; the printed results then go to stderr). Any one
    /// input may be `-` (standard input, with --input-format).
    #[arg(
        short = 'o',
        long = "out",
        visible_alias = "output",
        value_name = "OUT"
    )]
    pub output: PathBuf,
    /// Output format name (json, csv-long, csv-wide, mrk-json, fcsv, pts, morphologika, tps).
    #[arg(long, value_name = "FMT")]
    pub format: Option<String>,
    /// Format of the input given as `-` (standard input): a mesh format (stl, ply, obj, off,
    /// glb) or a landmark format (json, mrk-json, fcsv, csv, csv-wide, pts, morphologika, tps).
    #[arg(long, value_name = "FORMAT")]
    pub input_format: Option<String>,
    /// Name of the landmark set in the output (the specimen id for multi-set formats).
    #[arg(long, value_name = "NAME")]
    pub name: Option<String>,
    /// Label the output with this frame (RAS or LPS) without changing coordinates: needed by
    /// formats that must declare one (mrk-json) and by study manifests; the target mesh's own
    /// frame is used as is, so only declare it when you accept that.
    #[arg(long, value_name = "FRAME")]
    pub declare_frame: Option<String>,
    /// Skip the affine refinement (similarity only).
    #[arg(long)]
    pub no_affine: bool,
    /// ICP samples per mesh.
    #[arg(long, value_name = "N", default_value_t = 2000)]
    pub samples: usize,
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
        &[("--out", Some(&args.output))],
        args.input_format.as_deref(),
        args.format.as_deref(),
    )?;
    let report = transfer(
        &TransferLandmarksOptions {
            template_mesh: args.template_mesh,
            template_landmarks: args.template_landmarks,
            mesh: args.mesh,
            output: args.output,
            format: args.format,
            name: args.name,
            declare_frame: args.declare_frame,
            no_affine: args.no_affine,
            samples: args.samples,
            template_choice: args.template.choice(None),
        },
        &CliProgress::new(args.json),
    )?;
    print_notes(&report.notes);
    if args.json {
        return print_json(&report);
    }
    outln!(
        "{} -> {}: scale {:.4}, symmetric RMS {:.3} mm (similarity) / {:.3} mm (final), start {} (runner-up RMS x{:.2})",
        report.template_mesh,
        report.mesh,
        report.similarity_scale.unwrap_or(f64::NAN),
        report.similarity_rms,
        report.final_rms,
        report.chosen_hypothesis,
        report.runner_up_ratio
    );
    outln!(
        "landmark residuals: RMS {:.3} mm, max {:.3} mm ({} landmarks) -> {}",
        report.residual_rms,
        report.residual_max,
        report.landmarks.len(),
        report.output
    );
    match &report.side_check {
        Some(s) => outln!("side check: {}", s.message),
        None => outln!("side check: not possible (too few landmarks)"),
    }
    Ok(())
}
