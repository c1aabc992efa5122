//! `gnathos register SOURCE_MESH --source-landmarks L --target-landmarks L2 --method M`: put a
//! mandible in coincidence with another: Kabsch, the paper's chin-axis protocol, or that
//! followed by ICP on the surfaces. Reports FRE and TRE.

use std::path::PathBuf;

use anyhow::{bail, Context};
use clap::ValueEnum;
use gnathos_fit::{
    chin_axis_registration, icp, landmark_errors, register_landmarks, ChinAxisOptions, IcpOptions,
    LandmarkErrors, LandmarkFit, Transform,
};
use gnathos_mesh::{LandmarkSet, TriMesh};
use serde::Serialize;

use crate::cmd::compare::read;
use crate::cmd::scale::{read_set, snap, write_set};
use crate::output::print_json;

/// A registration method on the command line.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum MethodArg {
    /// Rigid least-squares fit (Kabsch) on --landmarks (default: all common landmarks).
    Kabsch,
    /// The paper's protocol: chin landmarks 1, 2, 3 in coincidence, then the rotation about
    /// the chin axis (1 -> 3) that minimises the 7L/7R distances.
    ChinAxis,
    /// chin-axis, then trimmed point-to-plane ICP onto --target-mesh.
    Icp,
}

impl MethodArg {
    fn name(self) -> &'static str {
        match self {
            MethodArg::Kabsch => "kabsch",
            MethodArg::ChinAxis => "chin-axis",
            MethodArg::Icp => "icp",
        }
    }
}

/// Arguments of `gnathos register`.
#[derive(clap::Args)]
#[command(
    after_help = "All methods are rigid (rotation + translation): scale first with `gnathos scale` if the sizes differ.\n\
FRE (fiducial registration error) is the RMS landmark distance after registration over the landmarks the\n\
fit used; TRE (target registration error) over every other landmark placed in both sets.\n\
For icp the fiducials are those of the chin-axis start (1, 2, 3, 7L, 7R).\n\n\
Examples:\n  gnathos register S1_scaled.ply --source-landmarks S1_scaled.json --target-landmarks S2.json --method chin-axis -o S1_reg.ply\n  gnathos register a.ply --source-landmarks a.json --target-landmarks b.json --method kabsch --landmarks 1,2,3,7L,7R -o a_reg.ply --json\n  gnathos register a.ply --source-landmarks a.json --target-landmarks b.json --target-mesh b.ply --method icp -o a_reg.ply --transform t.json"
)]
pub struct Args {
    /// Source mesh (the one that moves).
    pub source_mesh: PathBuf,
    /// Landmarks of the source mesh.
    #[arg(long, value_name = "L")]
    pub source_landmarks: PathBuf,
    /// Landmarks of the target (fixed) mandible.
    #[arg(long, value_name = "L2")]
    pub target_landmarks: PathBuf,
    /// Target mesh (required for icp; its landmarks are snapped onto it when given).
    #[arg(long, value_name = "M2")]
    pub target_mesh: Option<PathBuf>,
    /// Registration method.
    #[arg(long, value_enum, default_value_t = MethodArg::ChinAxis)]
    pub method: MethodArg,
    /// Landmark ids for kabsch, comma-separated (default: every common landmark).
    #[arg(long, value_name = "IDS")]
    pub landmarks: Option<String>,
    /// Output mesh (the registered source).
    #[arg(short = 'o', long = "output", value_name = "OUT_MESH")]
    pub output: PathBuf,
    /// Write the rigid transform (4x4 JSON, target_from_source).
    #[arg(long, value_name = "OUT.json")]
    pub transform: Option<PathBuf>,
    /// Write the registered source landmarks.
    #[arg(long, value_name = "OUT.json")]
    pub output_landmarks: Option<PathBuf>,
    /// ICP: fraction of the closest pairs kept each iteration.
    #[arg(long, value_name = "F", default_value_t = 0.9)]
    pub icp_trim: f64,
    /// ICP: iteration cap.
    #[arg(long, value_name = "N", default_value_t = 50)]
    pub icp_iterations: usize,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

/// The outcome of one registration.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct Registered {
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
pub(crate) fn register_chin_axis(
    mesh: &TriMesh,
    source: &LandmarkSet,
    target: &LandmarkSet,
    icp_target: Option<(&TriMesh, &IcpOptions)>,
) -> anyhow::Result<Registered> {
    let ca = chin_axis_registration(source, target, &ChinAxisOptions::default())
        .context("chin-axis registration")?;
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

#[derive(Serialize)]
struct Report<'a> {
    method: &'static str,
    output: String,
    transform_file: Option<String>,
    #[serde(flatten)]
    result: &'a Registered,
    transform: serde_json::Value,
}

/// Runs `register`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mesh = read(&args.source_mesh, "the source mesh")?;
    let src = read_set(&args.source_landmarks, "--source-landmarks")?;
    let source = snap(&mesh, &src, "--source-landmarks", true)?.set;
    let mut target = read_set(&args.target_landmarks, "--target-landmarks")?;
    let target_mesh = match &args.target_mesh {
        Some(p) => Some(read(p, "--target-mesh")?),
        None => None,
    };
    if let Some(tm) = &target_mesh {
        target = snap(tm, &target, "--target-landmarks", true)?.set;
    }
    if args.landmarks.is_some() && args.method != MethodArg::Kabsch {
        bail!("--landmarks chooses the fiducials of --method kabsch; chin-axis and icp use 1, 2, 3, 7L, 7R");
    }
    let options = IcpOptions {
        max_iterations: args.icp_iterations,
        trim_fraction: args.icp_trim,
        ..IcpOptions::default()
    };
    let result = match args.method {
        MethodArg::Kabsch => {
            let ids: Option<Vec<String>> = args.landmarks.as_ref().map(|s| {
                s.split(',')
                    .map(|x| x.trim().to_string())
                    .filter(|x| !x.is_empty())
                    .collect()
            });
            let refs: Option<Vec<&str>> =
                ids.as_ref().map(|v| v.iter().map(String::as_str).collect());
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
        MethodArg::ChinAxis => register_chin_axis(&mesh, &source, &target, None)?,
        MethodArg::Icp => {
            let Some(tm) = &target_mesh else {
                bail!("--method icp needs --target-mesh (the surface ICP refines onto)");
            };
            register_chin_axis(&mesh, &source, &target, Some((tm, &options)))?
        }
    };
    let moved = result.transform.apply_to_mesh(&mesh)?;
    gnathos_io::write_mesh(&args.output, &moved, &gnathos_io::WriteOptions::default())?;
    let text = result.transform.to_json_string();
    if let Some(t) = &args.transform {
        gnathos_io::write_atomic(t, text.as_bytes())?;
    }
    if let Some(p) = &args.output_landmarks {
        write_set(p, &result.transform.apply_landmarks(&source))?;
    }
    if args.json {
        print_json(&Report {
            method: args.method.name(),
            output: args.output.display().to_string(),
            transform_file: args.transform.as_ref().map(|p| p.display().to_string()),
            result: &result,
            transform: result.transform.to_json_value(),
        })?;
    } else {
        println!(
            "{} registration -> {}",
            args.method.name(),
            args.output.display()
        );
        println!(
            "FRE {:.4} mm over {} landmarks ({})",
            result.fre.rms,
            result.fre.ids.len(),
            result.fre.ids.join(", ")
        );
        println!(
            "TRE {:.4} mm over {} other landmarks",
            result.tre.rms,
            result.tre.ids.len()
        );
        if let Some(a) = result.chin_axis_angle_deg {
            println!("rotation about the chin axis {a:.3} deg");
        }
        if let (Some(n), Some(c), Some(r)) =
            (result.icp_iterations, result.icp_converged, result.icp_rms)
        {
            println!(
                "ICP: {n} iterations, {}, point-to-point RMS {r:.4} mm",
                if c { "converged" } else { "not converged" }
            );
        }
    }
    Ok(())
}
