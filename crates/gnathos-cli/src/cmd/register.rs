//! `gnathos register SOURCE_MESH --source-landmarks L --target-landmarks L2 --method M`: put a
//! mandible in coincidence with another: Kabsch, the paper's chin-axis protocol, or that
//! followed by ICP on the surfaces. Reports FRE and TRE.

use std::path::PathBuf;

use clap::ValueEnum;
use gnathos_pipeline::register::{register, RegisterMethod, RegisterOptions};

use crate::cmd::file_choice::FileChoiceArgs;
use crate::output::outln;
use crate::output::{print_json, print_notes};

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
    fn to_pipeline(self) -> RegisterMethod {
        match self {
            MethodArg::Kabsch => RegisterMethod::Kabsch,
            MethodArg::ChinAxis => RegisterMethod::ChinAxis,
            MethodArg::Icp => RegisterMethod::Icp,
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
    #[arg(
        short = 'o',
        long = "out",
        visible_alias = "output",
        value_name = "OUT_MESH"
    )]
    pub output: PathBuf,
    /// Write the rigid transform (4x4 JSON, target_from_source).
    #[arg(long, value_name = "OUT.json")]
    pub transform: Option<PathBuf>,
    /// Write the registered source landmarks.
    #[arg(
        long = "out-landmarks",
        visible_alias = "output-landmarks",
        value_name = "OUT.json"
    )]
    pub output_landmarks: Option<PathBuf>,
    /// ICP: fraction of the closest pairs kept each iteration.
    #[arg(long, value_name = "F", default_value_t = 0.9)]
    pub icp_trim: f64,
    /// ICP: iteration cap.
    #[arg(long, value_name = "N", default_value_t = 50)]
    pub icp_iterations: usize,
    /// `--specimen` (both landmark files, unless --target-specimen), `--ids-in-scheme-order`.
    #[command(flatten)]
    pub landmark_files: FileChoiceArgs,
    /// Which specimen of a multi-specimen target landmark file (name or 1-based index).
    #[arg(long, value_name = "NAME|INDEX")]
    pub target_specimen: Option<String>,
    /// Format of an output given as `-` (standard output; the printed results then go to
    /// stderr): a mesh format (stl, ply, obj, off, glb) for the mesh, a landmark format
    /// (json, mrk-json, fcsv, ...) for --out-landmarks.
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// Format of the input given as `-` (standard input): a mesh or landmark format.
    #[arg(long, value_name = "FORMAT")]
    pub input_format: Option<String>,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `register`.
pub fn run(args: Args) -> anyhow::Result<()> {
    crate::output::streams(
        &[
            ("SOURCE_MESH", Some(&args.source_mesh)),
            ("--source-landmarks", Some(&args.source_landmarks)),
            ("--target-mesh", args.target_mesh.as_deref()),
            ("--target-landmarks", Some(&args.target_landmarks)),
        ],
        &[
            ("--out", Some(&args.output)),
            ("--transform", args.transform.as_deref()),
            ("--out-landmarks", args.output_landmarks.as_deref()),
        ],
        args.input_format.as_deref(),
        args.format.as_deref(),
    )?;
    let spinner = crate::output::Spinner::start("registering", args.json);
    let report = register(&RegisterOptions {
        source_mesh: args.source_mesh,
        source_landmarks: args.source_landmarks,
        target_landmarks: args.target_landmarks,
        target_mesh: args.target_mesh,
        method: args.method.to_pipeline(),
        landmarks: args.landmarks.as_ref().map(|s| {
            s.split(',')
                .map(|x| x.trim().to_string())
                .filter(|x| !x.is_empty())
                .collect()
        }),
        output: args.output,
        transform: args.transform,
        output_landmarks: args.output_landmarks,
        icp_trim: args.icp_trim,
        icp_iterations: args.icp_iterations,
        source_choice: args.landmark_files.choice(None),
        target_choice: args.landmark_files.choice(args.target_specimen.as_ref()),
    })?;
    drop(spinner);
    print_notes(&report.notes);
    let result = &report.result;
    if args.json {
        print_json(&report)?;
    } else {
        outln!("{} registration -> {}", report.method, report.output);
        outln!(
            "FRE {:.4} mm over {} landmarks ({})",
            result.fre.rms,
            result.fre.ids.len(),
            result.fre.ids.join(", ")
        );
        outln!(
            "TRE {:.4} mm over {} other landmarks",
            result.tre.rms,
            result.tre.ids.len()
        );
        if let Some(a) = result.chin_axis_angle_deg {
            outln!("rotation about the chin axis {a:.3} deg");
        }
        if let (Some(n), Some(c), Some(r)) =
            (result.icp_iterations, result.icp_converged, result.icp_rms)
        {
            outln!(
                "ICP: {n} iterations, {}, point-to-point RMS {r:.4} mm",
                if c { "converged" } else { "not converged" }
            );
        }
    }
    Ok(())
}
