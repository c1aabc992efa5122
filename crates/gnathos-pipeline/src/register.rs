//! Put a mandible in coincidence with another (`gnathos register`): Kabsch, the paper's
//! chin-axis protocol, or that followed by ICP on the surfaces. FRE and TRE.

use std::path::PathBuf;

use gnathos_fit::{
    chin_axis_registration, icp, landmark_errors, register_landmarks, ChinAxisOptions, IcpOptions,
    LandmarkErrors, LandmarkFit, Transform,
};
use gnathos_mesh::{LandmarkSet, TriMesh};
use serde::Serialize;

use crate::error::{Context, PipelineError, Result};
use crate::inputs::{
    load_chosen, read_source_inputs, snap, write_landmark_set, FileChoice, SourceInputs,
};

/// A registration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RegisterMethod {
    /// Rigid least-squares fit (Kabsch) on chosen (default: all common) landmarks.
    Kabsch,
    /// The paper's protocol: chin landmarks 1, 2, 3 in coincidence, then the rotation about
    /// the chin axis (1 -> 3) that minimises the 7L/7R distances.
    ChinAxis,
    /// chin-axis, then trimmed point-to-plane ICP onto the target mesh.
    Icp,
}

impl RegisterMethod {
    /// Name as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            RegisterMethod::Kabsch => "kabsch",
            RegisterMethod::ChinAxis => "chin-axis",
            RegisterMethod::Icp => "icp",
        }
    }
}

/// The outcome of one registration.
#[derive(Debug, Clone, Serialize)]
pub struct Registered {
    /// `target_from_source`.
    #[serde(skip)]
    pub transform: Transform,
    /// FRE.
    pub fre: LandmarkErrors,
    /// TRE.
    pub tre: LandmarkErrors,
    /// Chin-axis rotation angle, degrees.
    pub chin_axis_angle_deg: Option<f64>,
    /// ICP iterations.
    pub icp_iterations: Option<usize>,
    /// ICP converged.
    pub icp_converged: Option<bool>,
    /// ICP final point-to-point RMS of the kept pairs, mm.
    pub icp_rms: Option<f64>,
}

/// Runs the paper's protocol, then (when `icp_target` is given) ICP.
pub fn register_chin_axis(
    mesh: &TriMesh,
    source: &LandmarkSet,
    target: &LandmarkSet,
    icp_target: Option<(&TriMesh, &IcpOptions)>,
) -> Result<Registered> {
    register_chin_axis_with(
        mesh,
        source,
        target,
        icp_target,
        &ChinAxisOptions::default(),
    )
}

/// [`register_chin_axis`] with the protocol's landmarks given (e.g. only the rotation
/// landmarks both sets have, for partial sets).
pub fn register_chin_axis_with(
    mesh: &TriMesh,
    source: &LandmarkSet,
    target: &LandmarkSet,
    icp_target: Option<(&TriMesh, &IcpOptions)>,
    chin: &ChinAxisOptions,
) -> Result<Registered> {
    let ca = chin_axis_registration(source, target, chin).context("chin-axis registration")?;
    let mut out = Registered {
        transform: ca.transform.clone(),
        fre: ca.fre,
        tre: ca.tre,
        chin_axis_angle_deg: Some(ca.angle.to_degrees()),
        icp_iterations: None,
        icp_converged: None,
        icp_rms: None,
    };
    if let Some((tm, options)) = icp_target {
        let r = icp(mesh, tm, &ca.transform, options).context("ICP refinement")?;
        let used = ca.transform.source_landmarks.clone().unwrap_or_default();
        let (fre, tre) = landmark_errors(&r.transform, source, target, &used);
        out.transform = r.transform;
        out.transform.source_landmarks = Some(used);
        out.fre = fre;
        out.tre = tre;
        out.icp_iterations = Some(r.iterations);
        out.icp_converged = Some(r.converged);
        out.icp_rms = Some(r.rms_point_to_point);
    }
    Ok(out)
}

/// What `gnathos register` does.
#[derive(Debug, Clone, PartialEq)]
pub struct RegisterOptions {
    /// Source mesh (the one that moves).
    pub source_mesh: PathBuf,
    /// Landmarks of the source mesh.
    pub source_landmarks: PathBuf,
    /// Landmarks of the target (fixed) mandible.
    pub target_landmarks: PathBuf,
    /// Target mesh (required for icp; its landmarks are snapped onto it when given).
    pub target_mesh: Option<PathBuf>,
    /// Registration method.
    pub method: RegisterMethod,
    /// Landmark ids for kabsch (None: every common landmark).
    pub landmarks: Option<Vec<String>>,
    /// Output mesh (the registered source).
    pub output: PathBuf,
    /// Write the rigid transform here.
    pub transform: Option<PathBuf>,
    /// Write the registered source landmarks here.
    pub output_landmarks: Option<PathBuf>,
    /// ICP: fraction of the closest pairs kept each iteration.
    pub icp_trim: f64,
    /// ICP: iteration cap.
    pub icp_iterations: usize,
    /// Which set of the source landmark file, and how a file without ids is named.
    pub source_choice: FileChoice,
    /// The same for the target landmark file.
    pub target_choice: FileChoice,
}

/// What `gnathos register --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct RegisterReport {
    /// Method name.
    pub method: &'static str,
    /// Output mesh.
    pub output: String,
    /// Transform file written.
    pub transform_file: Option<String>,
    /// FRE, TRE and the method's details.
    #[serde(flatten)]
    pub result: Registered,
    /// The transform as JSON.
    pub transform: serde_json::Value,
    /// Lines for the user (warnings).
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// A registration whose inputs are already in memory (the Python package's `register`;
/// [`register`] reads the files and calls [`register_loaded`]).
#[derive(Debug, Clone, Copy)]
pub struct RegisterInputs<'a> {
    /// Source mesh (the one that moves).
    pub mesh: &'a TriMesh,
    /// Source landmarks (snapped onto `mesh` here).
    pub source_landmarks: &'a LandmarkSet,
    /// Target landmarks.
    pub target_landmarks: &'a LandmarkSet,
    /// Target mesh (required for icp; the target landmarks are snapped onto it when given).
    pub target_mesh: Option<&'a TriMesh>,
    /// Registration method.
    pub method: RegisterMethod,
    /// Landmark ids for kabsch (None: every common landmark).
    pub landmarks: Option<&'a [String]>,
    /// ICP: fraction of the closest pairs kept each iteration.
    pub icp_trim: f64,
    /// ICP: iteration cap.
    pub icp_iterations: usize,
}

/// The result of [`register_loaded`]: the moved mesh and landmarks and the figures of
/// [`RegisterReport`] (same keys, without the file names).
#[derive(Debug, Clone, Serialize)]
pub struct RegisterOutcome {
    /// Method name.
    pub method: &'static str,
    /// FRE, TRE and the method's details.
    #[serde(flatten)]
    pub result: Registered,
    /// The transform as JSON.
    pub transform: serde_json::Value,
    /// The registered source mesh.
    #[serde(skip)]
    pub moved: TriMesh,
    /// The registered source landmarks (snapped, then moved).
    #[serde(skip)]
    pub moved_landmarks: LandmarkSet,
    /// Lines for the user (warnings).
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// Snaps the landmarks, registers the source onto the target and moves it.
pub fn register_loaded(inputs: &RegisterInputs<'_>) -> Result<RegisterOutcome> {
    let mut notes = Vec::new();
    let mesh = inputs.mesh;
    let snapped = snap(mesh, inputs.source_landmarks, "--source-landmarks")?;
    notes.extend(snapped.warning_notes("--source-landmarks"));
    let source = snapped.set;
    let mut target = inputs.target_landmarks.clone();
    if let Some(tm) = inputs.target_mesh {
        let s = snap(tm, &target, "--target-landmarks")?;
        notes.extend(s.warning_notes("--target-landmarks"));
        target = s.set;
    }
    if inputs.landmarks.is_some() && inputs.method != RegisterMethod::Kabsch {
        return Err(PipelineError::input("--landmarks chooses the fiducials of --method kabsch; chin-axis and icp use 1, 2, 3, 7L, 7R"));
    }
    let icp_options = IcpOptions {
        max_iterations: inputs.icp_iterations,
        trim_fraction: inputs.icp_trim,
        ..IcpOptions::default()
    };
    let result = match inputs.method {
        RegisterMethod::Kabsch => {
            let refs: Option<Vec<&str>> = inputs
                .landmarks
                .map(|v| v.iter().map(String::as_str).collect());
            let r = register_landmarks(&source, &target, refs.as_deref(), LandmarkFit::Rigid)
                .context("Kabsch registration")?;
            Registered {
                transform: r.transform,
                fre: r.fre,
                tre: r.tre,
                chin_axis_angle_deg: None,
                icp_iterations: None,
                icp_converged: None,
                icp_rms: None,
            }
        }
        RegisterMethod::ChinAxis => register_chin_axis(mesh, &source, &target, None)?,
        RegisterMethod::Icp => {
            let Some(tm) = inputs.target_mesh else {
                return Err(PipelineError::input(
                    "--method icp needs --target-mesh (the surface ICP refines onto)",
                ));
            };
            register_chin_axis(mesh, &source, &target, Some((tm, &icp_options)))?
        }
    };
    let moved = result.transform.apply_to_mesh(mesh)?;
    let moved_landmarks = result.transform.apply_landmarks(&source);
    let transform = result.transform.to_json_value();
    Ok(RegisterOutcome {
        method: inputs.method.name(),
        result,
        transform,
        moved,
        moved_landmarks,
        notes,
    })
}

/// Reads the inputs, registers, writes the outputs.
pub fn register(options: &RegisterOptions) -> Result<RegisterReport> {
    let mut notes = Vec::new();
    let SourceInputs {
        mesh,
        source: src,
        target_mesh,
    } = read_source_inputs(
        [
            ("--out", Some(&options.output)),
            ("--transform", options.transform.as_deref()),
            ("--out-landmarks", options.output_landmarks.as_deref()),
        ],
        &options.source_mesh,
        &options.source_landmarks,
        &options.source_choice,
        options.target_mesh.as_deref(),
    )?;
    notes.extend(src.notes);
    let tgt = load_chosen(
        &options.target_landmarks,
        target_mesh.as_ref(),
        Some("--target-landmarks"),
        &options.target_choice,
        None,
    )?;
    notes.extend(tgt.notes);
    let outcome = register_loaded(&RegisterInputs {
        mesh: &mesh,
        source_landmarks: &src.set,
        target_landmarks: &tgt.set,
        target_mesh: target_mesh.as_ref(),
        method: options.method,
        landmarks: options.landmarks.as_deref(),
        icp_trim: options.icp_trim,
        icp_iterations: options.icp_iterations,
    })?;
    notes.extend(outcome.notes);
    crate::stdio::write_mesh(
        &options.output,
        &outcome.moved,
        &gnathos_io::WriteOptions::default(),
    )?;
    if let Some(t) = &options.transform {
        let text = outcome.result.transform.to_json_string();
        crate::stdio::write_bytes(t, text.as_bytes())?;
    }
    if let Some(p) = &options.output_landmarks {
        write_landmark_set(p, &outcome.moved_landmarks)?;
    }
    Ok(RegisterReport {
        method: outcome.method,
        output: options.output.display().to_string(),
        transform_file: options.transform.as_ref().map(|p| p.display().to_string()),
        result: outcome.result,
        transform: outcome.transform,
        notes,
    })
}
