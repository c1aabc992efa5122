//! Place landmarks on a mesh from one template (`gnathos transfer-landmarks`), with the engine
//! of `gnathos landmark` ([`gnathos_fit::landmark`]): FPFH + RANSAC similarity (no initial
//! pose), symmetric scaled point-to-plane ICP, two-stage non-rigid CPD, projection onto the
//! surface, normal-matching refinement; residuals, a left/right check and a provenance sidecar.
//!
//! The old flags keep working: `--samples` is the number of registration samples per surface
//! (it was the ICP sample count), `--no-affine` keeps the similarity only (no deformation, no
//! refinement: the mapped template landmarks are snapped to the surface; it used to skip the
//! affine ICP stage of the previous engine, which had no deformation).

use std::path::PathBuf;

use gnathos_fit::landmark::{place_landmarks, AutoLandmarks, LandmarkOptions, Template, METHOD};
use gnathos_mesh::nalgebra::Vector3;
use gnathos_mesh::{LandmarkSet, TriMesh};
use gnathos_morpho::scheme::Scheme;
use gnathos_morpho::sides::{check_sides, SideCheck, SideCheckOptions};
use serde::Serialize;

use crate::error::{Context, PipelineError, Result};
use crate::inputs::{load_chosen, load_mesh, shown, FileChoice};
use crate::landmark::LandmarkOutput;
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
    /// Output file, format, set name, declared frame.
    pub out: LandmarkOutput,
    /// Similarity only: no deformation, no refinement (the old "skip the affine stage").
    pub no_affine: bool,
    /// Registration samples per surface (features, RANSAC, ICP, CPD).
    pub samples: usize,
    /// Seed of the RANSAC draws (None: the engine's default; same seed, same output).
    pub seed: Option<u64>,
    /// Which set of the template landmark file, and how a file without ids is named.
    pub template_choice: FileChoice,
}

/// Registration samples per surface when none are asked for (the engine's default).
pub const DEFAULT_SAMPLES: usize = 1500;

/// One transferred landmark.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LandmarkReport {
    /// Id.
    pub id: String,
    /// Position on the target, mm.
    pub position: [f64; 3],
    /// Distance from the mapped (and deformed) template landmark to the target surface, mm.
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
    /// Provenance sidecar (`OUT.provenance.json`).
    pub provenance: String,
    /// The registration and its landmarks.
    #[serde(flatten)]
    pub outcome: TransferOutcome,
    /// Lines for the user (reader notes).
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// The result of [`transfer_loaded`]: the landmarks placed on the target and the figures of
/// [`TransferReport`] (same keys, without the file names).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferOutcome {
    /// The method (one line).
    pub method: String,
    /// Whether the template was deformed (false with `no_affine`: similarity only).
    pub deformed: bool,
    /// Scale of the similarity stage (target / template).
    pub similarity_scale: Option<f64>,
    /// Symmetric trimmed RMS after the similarity ICP, mm.
    pub similarity_rms: f64,
    /// Trimmed (90 %) RMS of the final (deformed) template samples to the target surface, mm.
    pub final_rms: f64,
    /// Index of the chosen RANSAC hypothesis.
    pub chosen_hypothesis: usize,
    /// RMS of the runner-up (distinct) hypothesis over the chosen one's (≫ 1: unambiguous).
    pub runner_up_ratio: f64,
    /// RMS displacement of the template samples by the deformation, mm.
    pub deformation_rms: f64,
    /// RMS of the landmark residuals, mm.
    pub residual_rms: f64,
    /// Largest landmark residual, mm.
    pub residual_max: f64,
    /// The template's superior direction (+z) in the target frame.
    pub superior_in_target: [f64; 3],
    /// Left/right check, when possible.
    pub side_check: Option<SideCheck>,
    /// The similarity part of the map as JSON (the deformation is not a matrix).
    pub target_from_template: serde_json::Value,
    /// Every transferred landmark.
    pub landmarks: Vec<LandmarkReport>,
    /// Warnings of the engine.
    pub warnings: Vec<String>,
    /// The transferred set (on the target surface; the template's ids in its order, missing
    /// ones kept missing; frame unset).
    #[serde(skip)]
    pub set: LandmarkSet,
    /// The provenance record (method, template, options, registration).
    #[serde(skip)]
    pub provenance: serde_json::Value,
}

/// The engine's settings for a transfer: `samples` registration points per surface,
/// `no_affine`: the similarity only.
pub fn transfer_options(no_affine: bool, samples: usize, seed: Option<u64>) -> LandmarkOptions {
    let mut o = LandmarkOptions {
        registration_points: samples,
        ..LandmarkOptions::default()
    };
    if no_affine {
        o.cpd = None;
        o.cpd_refine = None;
        o.refine = None;
    }
    if let Some(seed) = seed {
        o.ransac.seed = seed;
    }
    o
}

/// Registers `template` (with its landmarks `set`) onto `target` and places the landmarks
/// there (the Python package's `transfer_landmarks`; [`transfer`] reads and writes the files
/// around it). `target_name` names the target in messages; `no_affine` keeps the similarity
/// only; `samples` is the number of registration samples per surface.
pub fn transfer_loaded(
    template: &TriMesh,
    set: &LandmarkSet,
    target: &TriMesh,
    target_name: &str,
    no_affine: bool,
    samples: usize,
    progress: &dyn Progress,
) -> Result<TransferOutcome> {
    transfer_loaded_with(
        template,
        set,
        target,
        target_name,
        &transfer_options(no_affine, samples, None),
        progress,
    )
}

/// [`transfer_loaded`] with the engine's options given.
pub fn transfer_loaded_with(
    template: &TriMesh,
    set: &LandmarkSet,
    target: &TriMesh,
    target_name: &str,
    options: &LandmarkOptions,
    progress: &dyn Progress,
) -> Result<TransferOutcome> {
    progress.stage(1, 2, "preparing the template");
    let prepared = Template::new("template", template.clone(), set.clone(), options)?;
    progress.stage(2, 2, "registering the template");
    let result = place_landmarks(&[&prepared], target, options)?;
    progress.finish();
    outcome(&result, set, target, target_name, options)
}

fn outcome(
    result: &AutoLandmarks,
    template_set: &LandmarkSet,
    target: &TriMesh,
    target_name: &str,
    options: &LandmarkOptions,
) -> Result<TransferOutcome> {
    let fit = result
        .fits
        .first()
        .ok_or_else(|| PipelineError::input("no template registration".to_string()))?;
    let mut placed = LandmarkSet {
        landmarks: Vec::with_capacity(template_set.len()),
        frame: None,
        units: template_set.units,
        positional: false,
    };
    for l in &template_set.landmarks {
        let p = result
            .combined
            .iter()
            .find(|c| c.id == l.id)
            .map(|c| c.position.into());
        placed.push(l.id.clone(), p);
    }
    let up = fit.similarity.apply_vector(&Vector3::z()).normalize();
    let side_check = check_sides(
        &placed,
        &Scheme::paper31(),
        Some(target),
        &SideCheckOptions {
            up: Some(up),
            ..SideCheckOptions::default()
        },
        target_name,
    )
    .ok();
    // In the template file's order.
    let landmarks: Vec<LandmarkReport> = template_set
        .landmarks
        .iter()
        .filter_map(|l| fit.predictions.iter().find(|p| p.id == l.id))
        .map(|p| LandmarkReport {
            id: p.id.clone(),
            position: result
                .combined
                .iter()
                .find(|c| c.id == p.id)
                .map_or(p.position, |c| c.position),
            residual: p.residual,
        })
        .collect();
    let n = landmarks.len().max(1) as f64;
    let residual_rms = (landmarks.iter().map(|l| l.residual.powi(2)).sum::<f64>() / n).sqrt();
    let residual_max = landmarks.iter().map(|l| l.residual).fold(0.0, f64::max);
    let deformed = options.cpd.is_some();
    Ok(TransferOutcome {
        method: if deformed {
            METHOD.to_string()
        } else {
            "gnathos automatic landmarks, similarity only: FPFH + RANSAC similarity, symmetric scaled point-to-plane ICP, projection onto the surface".to_string()
        },
        deformed,
        similarity_scale: Some(fit.scale),
        similarity_rms: fit.similarity_rms,
        final_rms: fit.deformed_rms,
        chosen_hypothesis: fit.chosen_hypothesis,
        runner_up_ratio: fit.runner_up_ratio,
        deformation_rms: fit.cpd_rms_displacement,
        residual_rms,
        residual_max,
        superior_in_target: [up.x, up.y, up.z],
        side_check,
        target_from_template: fit.similarity.to_json_value(),
        landmarks,
        warnings: result.warnings.clone(),
        set: placed,
        provenance: result.provenance(options),
    })
}

/// Reads the inputs, transfers, writes the landmark file and its provenance sidecar.
pub fn transfer(
    options: &TransferLandmarksOptions,
    progress: &dyn Progress,
) -> Result<TransferReport> {
    options.out.check("--out")?;
    let format = options.out.landmark_format()?;
    let declared = options.out.declared_frame()?;
    let template = load_mesh(&options.template_mesh, "--template-mesh")?;
    let loaded = load_chosen(
        &options.template_landmarks,
        Some(&template),
        Some("--template-landmarks"),
        &options.template_choice,
        None,
    )?;
    let notes = loaded.notes;
    let target = load_mesh(&options.mesh, "--mesh")?;
    let fit_options = transfer_options(options.no_affine, options.samples, options.seed);
    let mut outcome = transfer_loaded_with(
        &template,
        &loaded.set,
        &target,
        &options.mesh.display().to_string(),
        &fit_options,
        progress,
    )
    .with_context(|| {
        format!(
            "transferring {} onto {}",
            options.template_landmarks.display(),
            options.mesh.display()
        )
    })?;
    let mut set = std::mem::take(&mut outcome.set);
    set.frame = declared;
    if let Some(obj) = outcome.provenance.as_object_mut() {
        obj.insert("command".into(), "transfer-landmarks".into());
        obj.insert("mesh".into(), shown(&options.mesh).into());
        obj.insert("output".into(), shown(&options.out.output).into());
        obj.insert("template_mesh".into(), shown(&options.template_mesh).into());
        obj.insert(
            "template_landmarks".into(),
            shown(&options.template_landmarks).into(),
        );
        obj.insert("seed".into(), fit_options.ransac.seed.into());
        obj.insert("similarity_only".into(), options.no_affine.into());
    }
    let sidecar = options
        .out
        .write(&options.mesh, set.clone(), format, &outcome.provenance)?;
    outcome.set = set;
    Ok(TransferReport {
        template_mesh: options.template_mesh.display().to_string(),
        mesh: options.mesh.display().to_string(),
        output: options.out.output.display().to_string(),
        provenance: shown(&sidecar),
        outcome,
        notes,
    })
}
