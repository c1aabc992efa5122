//! `gnathos scale SOURCE_MESH --source-landmarks L --method M …`: make one mandible the size
//! of another (paper §4.3): uniform, growth, similarity, affine or thin-plate spline.

use std::path::PathBuf;

use clap::ValueEnum;
use gnathos_pipeline::scale::ThirdDirection;
use gnathos_pipeline::scale::{parse_pair, scale, ScaleMethod, ScaleOptions};

use crate::cmd::file_choice::FileChoiceArgs;
use crate::output::outln;
use crate::output::{print_json, print_notes};

/// A scaling method on the command line.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum MethodArg {
    /// No scaling: the mesh is written unchanged (a baseline).
    Unscaled,
    /// s = R_target / R_source (geodesic reference lengths) about the landmark centroid.
    Uniform,
    /// The paper's: s = R_target / R_source along both growth directions (vertical chin,
    /// masseter corner), the bigonial width ratio across them (s without target landmarks).
    Growth,
    /// Two factors: length ratios of 3-1 and 7-13 along their directions (--growth-third).
    GrowthTwoFactor,
    /// Umeyama similarity (scale + rotation + translation) over all common landmarks.
    Similarity,
    /// Least-squares affine map over all common landmarks.
    Affine,
    /// Thin-plate spline: landmark-exact warp of the whole mesh.
    Tps,
}

impl MethodArg {
    /// The library's method.
    pub fn to_pipeline(self) -> ScaleMethod {
        match self {
            MethodArg::Unscaled => ScaleMethod::Unscaled,
            MethodArg::Uniform => ScaleMethod::Uniform,
            MethodArg::Growth => ScaleMethod::Growth,
            MethodArg::GrowthTwoFactor => ScaleMethod::GrowthTwoFactor,
            MethodArg::Similarity => ScaleMethod::Similarity,
            MethodArg::Affine => ScaleMethod::Affine,
            MethodArg::Tps => ScaleMethod::Tps,
        }
    }
}

/// Rule for the third growth direction.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum ThirdArg {
    /// s3 = sqrt(s1 * s2).
    GeometricMean,
    /// s3 = 1 (no change across the mandible).
    One,
}

/// Arguments of `gnathos scale`.
#[derive(clap::Args)]
#[command(
    after_help = "Targets: another mesh with landmarks (--target-landmarks + --target-mesh), landmark coordinates alone\n\
(--target-landmarks, e.g. points palpated with a tracker), or a reference length (--reference-length MM).\n\n\
Methods and what they need:\n  uniform     geodesic reference length on the source mesh (pair --reference-pair, default 1,7: menton to\n              gonion, averaged over L/R) and on the target: --target-mesh with --target-landmarks, or\n              --reference-length. Scales about the source landmark centroid; the pose is kept.\n  growth      the paper's (§4.3): the reference lengths as for uniform give one factor s = R_target/R_source,\n              applied along the vertical chin (3->1) and masseter (7->13) directions (s*I on that plane,\n              whatever their angle, which is reported); across the plane the bigonial width ratio 7L-7R\n              measured on --target-landmarks, else s. Pose kept.\n  growth-two-factor  --target-landmarks. Straight-line ratios of 3-1 and 7-13 along their directions,\n              the third by --growth-third. Pose kept.\n  unscaled    nothing: the mesh is written unchanged (a baseline).\n  similarity  --target-landmarks (>= 3). Umeyama; the result lies on the target.\n  affine      --target-landmarks (>= 4, not coplanar). Least squares; lies on the target.\n  tps         --target-landmarks (>= 4). Thin-plate spline, landmarks land exactly (--tps-lambda > 0 smooths).\n\
Source landmarks are snapped onto the source mesh first (refused beyond 5 mm), target landmarks onto\n\
--target-mesh when it is given. The transform JSON is a 4x4 target_from_source matrix (row-major, mm);\n\
for tps it holds the spline coefficients. Either can be applied to other meshes with `gnathos apply`.\n\
Partial sets: a landmark placed in one set only, a reference-pair side or masseter side a set lacks is an\n\
error listing every gap; --allow-missing scales with the rest and lists each one (`left_out` in --json).\n\
Files without ids (TPS) need --ids-in-scheme-order; multi-specimen files --specimen / --target-specimen.\n\n\
Examples:\n  gnathos scale S1.ply --source-landmarks S1.json --method uniform --target-mesh S2.ply --target-landmarks S2.json -o S1_to_S2.ply\n  gnathos scale S1.ply --source-landmarks S1.json --method uniform --reference-length 92.5 -o S1_scaled.ply --transform t.json\n  gnathos scale S1.ply --source-landmarks S1.json --method tps --target-landmarks palpated.fcsv --allow-missing -o warped.ply --json"
)]
pub struct Args {
    /// Source mesh.
    pub source_mesh: PathBuf,
    /// Landmarks of the source mesh (any landmark format gnathos reads).
    #[arg(long, value_name = "L")]
    pub source_landmarks: PathBuf,
    /// Scaling method.
    #[arg(long, value_enum)]
    pub method: MethodArg,
    /// Target landmarks.
    #[arg(long, value_name = "L2")]
    pub target_landmarks: Option<PathBuf>,
    /// Target mesh (for geodesic target reference lengths and snapping the target landmarks).
    #[arg(long, value_name = "M2")]
    pub target_mesh: Option<PathBuf>,
    /// Target reference length, mm (uniform; overrides the one measured on --target-mesh).
    #[arg(long, value_name = "MM")]
    pub reference_length: Option<f64>,
    /// Output mesh (format from the extension).
    #[arg(
        short = 'o',
        long = "out",
        visible_alias = "output",
        value_name = "OUT_MESH"
    )]
    pub output: PathBuf,
    /// Write the transform (4x4 JSON; TPS coefficients for tps).
    #[arg(long, value_name = "OUT.json")]
    pub transform: Option<PathBuf>,
    /// Write the scaled source landmarks (gnathos landmark JSON).
    #[arg(
        long = "out-landmarks",
        visible_alias = "output-landmarks",
        value_name = "OUT.json"
    )]
    pub output_landmarks: Option<PathBuf>,
    /// Reference pair for uniform scaling: two landmark ids; bilateral ids (7 -> 7L, 7R) are
    /// measured on both sides and averaged.
    #[arg(long, value_name = "A,B", default_value = "1,7")]
    pub reference_pair: String,
    /// Third growth direction rule (growth-two-factor; `growth` uses the width ratio).
    #[arg(long, value_enum, default_value_t = ThirdArg::GeometricMean)]
    pub growth_third: ThirdArg,
    /// TPS regularisation (0 = interpolating).
    #[arg(long, value_name = "LAMBDA", default_value_t = 0.0)]
    pub tps_lambda: f64,
    /// `--specimen` (both landmark files, unless --target-specimen), `--ids-in-scheme-order`.
    #[command(flatten)]
    pub landmark_files: FileChoiceArgs,
    /// Scale with partial landmark sets: landmarks placed in one set only, reference-pair
    /// sides and masseter sides a set lacks are left out and listed (`left_out` in --json).
    /// Without it any such gap is an error listing every one.
    #[arg(long)]
    pub allow_missing: bool,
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

/// Runs `scale`.
pub fn run(args: Args) -> anyhow::Result<()> {
    crate::output::streams(
        &[
            ("SOURCE_MESH", Some(&args.source_mesh)),
            ("--source-landmarks", Some(&args.source_landmarks)),
            ("--target-mesh", args.target_mesh.as_deref()),
            ("--target-landmarks", args.target_landmarks.as_deref()),
        ],
        &[
            ("--out", Some(&args.output)),
            ("--transform", args.transform.as_deref()),
            ("--out-landmarks", args.output_landmarks.as_deref()),
        ],
        args.input_format.as_deref(),
        args.format.as_deref(),
    )?;
    let reference_pair = parse_pair(&args.reference_pair)?;
    let transform_file = args.transform.clone();
    let options = ScaleOptions {
        source_mesh: args.source_mesh,
        source_landmarks: args.source_landmarks,
        method: args.method.to_pipeline(),
        target_landmarks: args.target_landmarks,
        target_mesh: args.target_mesh,
        reference_length: args.reference_length,
        output: args.output,
        transform: args.transform,
        output_landmarks: args.output_landmarks,
        reference_pair,
        growth_third: match args.growth_third {
            ThirdArg::GeometricMean => ThirdDirection::GeometricMean,
            ThirdArg::One => ThirdDirection::One,
        },
        tps_lambda: args.tps_lambda,
        source_choice: args.landmark_files.choice(None),
        target_choice: args.landmark_files.choice(args.target_specimen.as_ref()),
        allow_missing: args.allow_missing,
    };
    let spinner = crate::output::Spinner::start("scaling", args.json);
    let report = scale(&options)?;
    drop(spinner);
    print_notes(&report.notes);
    if args.json {
        return print_json(&report);
    }
    outln!("{} scaling -> {}", report.method, report.output);
    if let (Some(r0), Some(r1), Some(pair)) = (
        report.source_reference,
        report.target_reference,
        &report.reference_pair,
    ) {
        outln!(
            "reference {}-{}: source {r0:.3} mm, target {r1:.3} mm",
            pair[0],
            pair[1]
        );
    }
    if let Some(s) = report.scale {
        outln!("scale factor {s:.6}");
    }
    if let Some(g) = &report.growth {
        outln!(
            "growth factors vertical {:.6}, masseter {:.6}, third {:.6}; angle between the growth directions {:.1} deg",
            g.factors[0], g.factors[1], g.factors[2], g.angle_deg
        );
    }
    if let Some(r) = report.landmark_rms {
        outln!("landmark RMS to target {r:.4} mm");
    }
    if let Some(t) = &transform_file {
        outln!("transform written to {}", t.display());
    }
    Ok(())
}
