//! `gnathos transfer-landmarks --template-mesh M --template-landmarks L --mesh TARGET -o OUT`:
//! place landmarks on a mesh automatically by registering a template mandible onto it
//! (PCA starts, symmetric trimmed similarity ICP, affine refinement) and snapping each mapped
//! template landmark to the closest target point. Reports residuals and a left/right check.

use std::path::PathBuf;

use anyhow::Context;
use gnathos_fit::{transfer_landmarks, TransferOptions};
use gnathos_io::landmarks::{write_landmarks, LandmarkFormat, NamedLandmarkSet};
use gnathos_mesh::nalgebra::Vector3;
use gnathos_mesh::Frame;
use gnathos_morpho::scheme::Scheme;
use gnathos_morpho::sides::{check_sides, SideCheckOptions};
use serde::Serialize;

use crate::cmd::compare::read;
use crate::cmd::scale::read_set;
use crate::output::print_json;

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
    /// Output landmark file; the format follows the extension unless --format is given.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: PathBuf,
    /// Output format name (json, csv-long, csv-wide, mrk-json, fcsv, pts, morphologika, tps).
    #[arg(long, value_name = "FMT")]
    pub format: Option<String>,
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
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct LandmarkReport {
    id: String,
    position: [f64; 3],
    residual: f64,
}

#[derive(Serialize)]
struct Report {
    template_mesh: String,
    mesh: String,
    output: String,
    similarity_scale: Option<f64>,
    similarity_rms: f64,
    final_rms: f64,
    chosen_hypothesis: usize,
    runner_up_ratio: f64,
    residual_rms: f64,
    residual_max: f64,
    superior_in_target: [f64; 3],
    side_check: Option<gnathos_morpho::sides::SideCheck>,
    target_from_template: serde_json::Value,
    landmarks: Vec<LandmarkReport>,
}

/// Runs `transfer-landmarks`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let template = read(&args.template_mesh, "--template-mesh")?;
    let set = read_set(&args.template_landmarks, "--template-landmarks")?;
    let target = read(&args.mesh, "--mesh")?;
    let format = match &args.format {
        Some(name) => LandmarkFormat::from_name(name)
            .with_context(|| format!("--format {name}: unknown landmark format"))?,
        None => LandmarkFormat::from_path(&args.output).with_context(|| {
            format!(
                "{}: cannot tell the landmark format from the extension; give --format",
                args.output.display()
            )
        })?,
    };
    let options = TransferOptions {
        max_samples: args.samples,
        affine_iterations: if args.no_affine {
            0
        } else {
            TransferOptions::default().affine_iterations
        },
        ..TransferOptions::default()
    };
    let result = transfer_landmarks(&template, &set, &target, &options).with_context(|| {
        format!(
            "transferring {} onto {}",
            args.template_landmarks.display(),
            args.mesh.display()
        )
    })?;
    let up = result.map_direction(&Vector3::z());
    let side_check = check_sides(
        &result.landmarks,
        &Scheme::paper31(),
        Some(&target),
        &SideCheckOptions {
            up: Some(up),
            ..SideCheckOptions::default()
        },
        &args.mesh.display().to_string(),
    )
    .ok();
    let mut landmarks = result.landmarks.clone();
    if let Some(f) = &args.declare_frame {
        landmarks.frame = Some(
            f.parse::<Frame>()
                .map_err(|e| anyhow::anyhow!("--declare-frame {f}: {e}"))?,
        );
    }
    let name = args.name.clone().or_else(|| {
        args.mesh
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
    });
    write_landmarks(
        &args.output,
        &[NamedLandmarkSet::new(name, landmarks)],
        format,
    )
    .with_context(|| format!("writing {}", args.output.display()))?;
    let report = Report {
        template_mesh: args.template_mesh.display().to_string(),
        mesh: args.mesh.display().to_string(),
        output: args.output.display().to_string(),
        similarity_scale: result.similarity.scale,
        similarity_rms: result.similarity_rms,
        final_rms: result.final_rms,
        chosen_hypothesis: result.chosen,
        runner_up_ratio: result.runner_up_ratio(),
        residual_rms: result.residual_rms(),
        residual_max: result.residual_max(),
        superior_in_target: [up.x, up.y, up.z],
        side_check,
        target_from_template: result.target_from_template.to_json_value(),
        landmarks: result
            .transferred
            .iter()
            .map(|t| LandmarkReport {
                id: t.id.clone(),
                position: [t.position.x, t.position.y, t.position.z],
                residual: t.residual,
            })
            .collect(),
    };
    if args.json {
        return print_json(&report);
    }
    println!(
        "{} -> {}: scale {:.4}, symmetric RMS {:.3} mm (similarity) / {:.3} mm (final), start {} (runner-up RMS x{:.2})",
        report.template_mesh,
        report.mesh,
        report.similarity_scale.unwrap_or(f64::NAN),
        report.similarity_rms,
        report.final_rms,
        report.chosen_hypothesis,
        report.runner_up_ratio
    );
    println!(
        "landmark residuals: RMS {:.3} mm, max {:.3} mm ({} landmarks) -> {}",
        report.residual_rms,
        report.residual_max,
        report.landmarks.len(),
        report.output
    );
    match &report.side_check {
        Some(s) => println!("side check: {}", s.message),
        None => println!("side check: not possible (too few landmarks)"),
    }
    Ok(())
}
