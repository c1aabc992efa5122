//! Place landmarks on a mesh by registering a template onto it (`gnathos transfer-landmarks`):
//! PCA starts, symmetric trimmed similarity ICP, affine refinement, closest-point transfer;
//! residuals and a left/right check.

use std::path::PathBuf;

use gnathos_fit::{transfer_landmarks, TransferOptions};
use gnathos_io::landmarks::{LandmarkFormat, NamedLandmarkSet};

use crate::stdio::write_landmarks;
use gnathos_mesh::nalgebra::Vector3;
use gnathos_mesh::Frame;
use gnathos_morpho::scheme::Scheme;
use gnathos_morpho::sides::{check_sides, SideCheck, SideCheckOptions};
use serde::Serialize;

use crate::error::{Context, OrInput, PipelineError, Result};
use crate::inputs::{load_chosen, load_mesh, FileChoice};
use crate::progress::Progress;

/// What to transfer.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferLandmarksOptions {
    /// Template mesh.
    pub template_mesh: PathBuf,
    /// Landmarks of the template mesh.
    pub template_landmarks: PathBuf,
    /// Target mesh that receives the landmarks.
    pub mesh: PathBuf,
    /// Output landmark file.
    pub output: PathBuf,
    /// Output format name (None: from the extension).
    pub format: Option<String>,
    /// Name of the landmark set in the output (None: the target mesh's file stem).
    pub name: Option<String>,
    /// Label the output with this frame (RAS or LPS) without changing coordinates.
    pub declare_frame: Option<String>,
    /// Skip the affine refinement.
    pub no_affine: bool,
    /// ICP samples per mesh.
    pub samples: usize,
    /// Which set of the template landmark file, and how a file without ids is named.
    pub template_choice: FileChoice,
}

/// One transferred landmark.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LandmarkReport {
    /// Id.
    pub id: String,
    /// Position on the target, mm.
    pub position: [f64; 3],
    /// Distance from the mapped template landmark to the target surface, mm.
    pub residual: f64,
}

/// What `gnathos transfer-landmarks --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferReport {
    /// Template mesh.
    pub template_mesh: String,
    /// Target mesh.
    pub mesh: String,
    /// Output file.
    pub output: String,
    /// Scale of the similarity stage.
    pub similarity_scale: Option<f64>,
    /// Symmetric RMS after the similarity stage, mm.
    pub similarity_rms: f64,
    /// Symmetric RMS at the end, mm.
    pub final_rms: f64,
    /// Index of the chosen start.
    pub chosen_hypothesis: usize,
    /// RMS of the runner-up start over the chosen one's.
    pub runner_up_ratio: f64,
    /// RMS of the landmark residuals, mm.
    pub residual_rms: f64,
    /// Largest landmark residual, mm.
    pub residual_max: f64,
    /// The template's superior direction in the target frame.
    pub superior_in_target: [f64; 3],
    /// Left/right check, when possible.
    pub side_check: Option<SideCheck>,
    /// The final map as JSON.
    pub target_from_template: serde_json::Value,
    /// Every transferred landmark.
    pub landmarks: Vec<LandmarkReport>,
    /// Lines for the user (warnings).
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// The result of [`transfer_loaded`]: the landmarks placed on the target and the figures
/// of [`TransferReport`] (same keys, without the file names).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferOutcome {
    /// Scale of the similarity stage.
    pub similarity_scale: Option<f64>,
    /// Symmetric RMS after the similarity stage, mm.
    pub similarity_rms: f64,
    /// Symmetric RMS at the end, mm.
    pub final_rms: f64,
    /// Index of the chosen start.
    pub chosen_hypothesis: usize,
    /// RMS of the runner-up start over the chosen one's.
    pub runner_up_ratio: f64,
    /// RMS of the landmark residuals, mm.
    pub residual_rms: f64,
    /// Largest landmark residual, mm.
    pub residual_max: f64,
    /// The template's superior direction in the target frame.
    pub superior_in_target: [f64; 3],
    /// Left/right check, when possible.
    pub side_check: Option<SideCheck>,
    /// The final map as JSON.
    pub target_from_template: serde_json::Value,
    /// Every transferred landmark.
    pub landmarks: Vec<LandmarkReport>,
    /// The transferred set (on the target surface).
    #[serde(skip)]
    pub set: gnathos_mesh::LandmarkSet,
}

/// Registers `template` (with its landmarks `set`) onto `target` and places the landmarks
/// there (the Python package's `transfer_landmarks`; [`transfer`] reads and writes the files
/// around it). `target_name` names the target in messages; `no_affine` skips the affine
/// refinement; `samples` is the number of ICP samples per mesh.
pub fn transfer_loaded(
    template: &gnathos_mesh::TriMesh,
    set: &gnathos_mesh::LandmarkSet,
    target: &gnathos_mesh::TriMesh,
    target_name: &str,
    no_affine: bool,
    samples: usize,
    progress: &dyn Progress,
) -> Result<TransferOutcome> {
    let fit_options = TransferOptions {
        max_samples: samples,
        affine_iterations: if no_affine {
            0
        } else {
            TransferOptions::default().affine_iterations
        },
        ..TransferOptions::default()
    };
    progress.stage(1, 1, "registering the template");
    let result = transfer_landmarks(template, set, target, &fit_options)?;
    progress.finish();
    let up = result.map_direction(&Vector3::z());
    let side_check = check_sides(
        &result.landmarks,
        &Scheme::paper31(),
        Some(target),
        &SideCheckOptions {
            up: Some(up),
            ..SideCheckOptions::default()
        },
        target_name,
    )
    .ok();
    Ok(TransferOutcome {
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
        set: result.landmarks,
    })
}

/// Reads the inputs, transfers, writes the landmark file.
pub fn transfer(
    options: &TransferLandmarksOptions,
    progress: &dyn Progress,
) -> Result<TransferReport> {
    crate::outputs::check_output_file(Some(&options.output), "--out")?;
    let template = load_mesh(&options.template_mesh, "--template-mesh")?;
    let loaded = load_chosen(
        &options.template_landmarks,
        Some(&template),
        Some("--template-landmarks"),
        &options.template_choice,
        None,
    )?;
    let notes = loaded.notes;
    let set = loaded.set;
    let target = load_mesh(&options.mesh, "--mesh")?;
    let format = match &options.format {
        Some(name) => LandmarkFormat::from_name(name)
            .or_input(|| format!("--format {name}: unknown landmark format"))?,
        None => LandmarkFormat::from_path(&options.output).or_input(|| {
            format!(
                "{}: cannot tell the landmark format from the extension; give --format",
                options.output.display()
            )
        })?,
    };
    let outcome = transfer_loaded(
        &template,
        &set,
        &target,
        &options.mesh.display().to_string(),
        options.no_affine,
        options.samples,
        progress,
    )
    .with_context(|| {
        format!(
            "transferring {} onto {}",
            options.template_landmarks.display(),
            options.mesh.display()
        )
    })?;
    let mut landmarks = outcome.set;
    if let Some(f) = &options.declare_frame {
        landmarks.frame = Some(
            f.parse::<Frame>()
                .map_err(|e| PipelineError::input(format!("--declare-frame {f}: {e}")))?,
        );
    }
    let name = options.name.clone().or_else(|| {
        options
            .mesh
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
    });
    write_landmarks(
        &options.output,
        &[NamedLandmarkSet::new(name, landmarks)],
        format,
    )
    .with_context(|| format!("writing {}", options.output.display()))?;
    Ok(TransferReport {
        template_mesh: options.template_mesh.display().to_string(),
        mesh: options.mesh.display().to_string(),
        output: options.output.display().to_string(),
        similarity_scale: outcome.similarity_scale,
        similarity_rms: outcome.similarity_rms,
        final_rms: outcome.final_rms,
        chosen_hypothesis: outcome.chosen_hypothesis,
        runner_up_ratio: outcome.runner_up_ratio,
        residual_rms: outcome.residual_rms,
        residual_max: outcome.residual_max,
        superior_in_target: outcome.superior_in_target,
        side_check: outcome.side_check,
        target_from_template: outcome.target_from_template,
        landmarks: outcome.landmarks,
        notes,
    })
}
