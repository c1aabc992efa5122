//! `gnathos scale SOURCE_MESH --source-landmarks L --method M …`: make one mandible the size
//! of another (paper §4.3): uniform, growth, similarity, affine or thin-plate spline.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::ValueEnum;
use gnathos_fit::{scale_mesh, GrowthOptions, ScalingMethod, ScalingTarget, ThirdDirection, Warp};
use gnathos_geodesic::exact::ExactSolver;
use gnathos_io::landmarks::{read_landmarks, write_landmarks, LandmarkFormat, NamedLandmarkSet};
use gnathos_mesh::{LandmarkSet, SurfacePoint, TriMesh};
use gnathos_morpho::{snap_to_surface, SnapOptions};
use serde::Serialize;

use crate::cmd::compare::read;
use crate::output::print_json;

/// A scaling method on the command line.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum MethodArg {
    /// s = R_target / R_source (geodesic reference lengths) about the landmark centroid.
    Uniform,
    /// The paper's: separate factors along the vertical chin and masseter-corner directions.
    Growth,
    /// Umeyama similarity (scale + rotation + translation) over all common landmarks.
    Similarity,
    /// Least-squares affine map over all common landmarks.
    Affine,
    /// Thin-plate spline: landmark-exact warp of the whole mesh.
    Tps,
}

impl MethodArg {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            MethodArg::Uniform => "uniform",
            MethodArg::Growth => "growth",
            MethodArg::Similarity => "similarity",
            MethodArg::Affine => "affine",
            MethodArg::Tps => "tps",
        }
    }

    /// Every method, in the order of the paper's Table 2 plus ours.
    pub const ALL: [MethodArg; 5] = [
        MethodArg::Uniform,
        MethodArg::Growth,
        MethodArg::Similarity,
        MethodArg::Affine,
        MethodArg::Tps,
    ];

    /// Parses a name.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == s.trim())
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
Methods and what they need:\n  uniform     geodesic reference length on the source mesh (pair --reference-pair, default 1,7: menton to\n              gonion, averaged over L/R) and on the target: --target-mesh with --target-landmarks, or\n              --reference-length. Scales about the source landmark centroid; the pose is kept.\n  growth      --target-landmarks. Factors along the vertical chin (3->1) and masseter (7->13) directions;\n              the angle between them is reported. Pose kept.\n  similarity  --target-landmarks (>= 3). Umeyama; the result lies on the target.\n  affine      --target-landmarks (>= 4, not coplanar). Least squares; lies on the target.\n  tps         --target-landmarks (>= 4). Thin-plate spline, landmarks land exactly (--tps-lambda > 0 smooths).\n\
Source landmarks are snapped onto the source mesh first (refused beyond 5 mm), target landmarks onto\n\
--target-mesh when it is given. The transform JSON is a 4x4 target_from_source matrix (row-major, mm);\n\
for tps it holds the spline coefficients. Either can be applied to other meshes with `gnathos apply`.\n\n\
Examples:\n  gnathos scale S1.ply --source-landmarks S1.json --method uniform --target-mesh S2.ply --target-landmarks S2.json -o S1_to_S2.ply\n  gnathos scale S1.ply --source-landmarks S1.json --method uniform --reference-length 92.5 -o S1_scaled.ply --transform t.json\n  gnathos scale S1.ply --source-landmarks S1.json --method tps --target-landmarks palpated.fcsv -o warped.ply --json"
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
    #[arg(short = 'o', long = "output", value_name = "OUT_MESH")]
    pub output: PathBuf,
    /// Write the transform (4x4 JSON; TPS coefficients for tps).
    #[arg(long, value_name = "OUT.json")]
    pub transform: Option<PathBuf>,
    /// Write the scaled source landmarks (gnathos landmark JSON).
    #[arg(long, value_name = "OUT.json")]
    pub output_landmarks: Option<PathBuf>,
    /// Reference pair for uniform scaling: two landmark ids; bilateral ids (7 -> 7L, 7R) are
    /// measured on both sides and averaged.
    #[arg(long, value_name = "A,B", default_value = "1,7")]
    pub reference_pair: String,
    /// Third growth direction rule.
    #[arg(long, value_enum, default_value_t = ThirdArg::GeometricMean)]
    pub growth_third: ThirdArg,
    /// TPS regularisation (0 = interpolating).
    #[arg(long, value_name = "LAMBDA", default_value_t = 0.0)]
    pub tps_lambda: f64,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Reads the first landmark set of a file.
pub(crate) fn read_set(path: &Path, role: &str) -> anyhow::Result<LandmarkSet> {
    let sets = read_landmarks(path).with_context(|| format!("reading {role}"))?;
    let n = sets.len();
    let Some(first) = sets.into_iter().next() else {
        bail!("{role} {}: holds no landmark set", path.display());
    };
    if n > 1 {
        eprintln!(
            "warning: {} holds {n} landmark sets; using the first",
            path.display()
        );
    }
    Ok(first.set)
}

/// Landmarks snapped onto a mesh, with their surface points.
pub(crate) struct Snapped {
    /// The snapped set (positions on the surface).
    pub set: LandmarkSet,
    /// Surface point per snapped id.
    pub points: Vec<(String, SurfacePoint)>,
    /// Largest snapping offset, mm.
    pub max_offset: f64,
}

/// Snaps `set` onto `mesh` (refused beyond 5 mm, warnings beyond 1 mm on stderr if `warn`).
pub(crate) fn snap(
    mesh: &TriMesh,
    set: &LandmarkSet,
    context: &str,
    warn: bool,
) -> anyhow::Result<Snapped> {
    let report = snap_to_surface(mesh, set, &SnapOptions::default(), context)?;
    if warn {
        for (id, d) in &report.warnings {
            eprintln!("warning: {context}: landmark {id} is {d:.2} mm from the surface; snapped");
        }
    }
    Ok(Snapped {
        set: report.to_set(set.frame, set.units),
        points: report
            .landmarks
            .iter()
            .map(|l| (l.id.clone(), l.surface_point))
            .collect(),
        max_offset: report.max_offset_mm,
    })
}

/// Parses `A,B`.
pub(crate) fn parse_pair(text: &str) -> anyhow::Result<[String; 2]> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    match parts.as_slice() {
        [a, b] if !a.is_empty() && !b.is_empty() => Ok([a.to_string(), b.to_string()]),
        _ => bail!(
            "--reference-pair '{text}': expected two landmark ids separated by a comma, e.g. 1,7"
        ),
    }
}

/// Geodesic (exact) reference length of `pair` on `mesh`: the pair itself when both ids are
/// snapped, else the mean over the sides L and R of the side-suffixed ids.
pub(crate) fn reference_length(
    mesh: &TriMesh,
    snapped: &Snapped,
    pair: &[String; 2],
    context: &str,
) -> anyhow::Result<f64> {
    let get = |id: &str| {
        snapped
            .points
            .iter()
            .find(|(i, _)| i == id)
            .map(|(_, sp)| *sp)
    };
    let mut pairs = Vec::new();
    if let (Some(a), Some(b)) = (get(&pair[0]), get(&pair[1])) {
        pairs.push((a, b));
    } else {
        for side in ["L", "R"] {
            let ida = |id: &str| get(id).or_else(|| get(&format!("{id}{side}")));
            if let (Some(a), Some(b)) = (ida(&pair[0]), ida(&pair[1])) {
                pairs.push((a, b));
            }
        }
    }
    if pairs.is_empty() {
        bail!(
            "{context}: reference pair {},{} not found among the landmarks (nor with L/R suffixes); choose another with --reference-pair",
            pair[0],
            pair[1]
        );
    }
    let solver = ExactSolver::new(mesh);
    let mut sum = 0.0;
    for (a, b) in &pairs {
        sum += solver
            .distance(a, b)
            .with_context(|| format!("{context}: geodesic reference length"))?;
    }
    Ok(sum / pairs.len() as f64)
}

/// Everything needed to scale one mesh onto a target.
pub(crate) struct ScaleJob<'a> {
    /// Source mesh.
    pub mesh: &'a TriMesh,
    /// Source landmarks (snapped).
    pub source: &'a Snapped,
    /// Target landmarks, if any.
    pub target: Option<&'a LandmarkSet>,
    /// Source reference length (uniform), mm.
    pub source_reference: Option<f64>,
    /// Target reference length (uniform), mm.
    pub target_reference: Option<f64>,
    /// Third growth rule.
    pub third: ThirdDirection,
    /// TPS λ.
    pub tps_lambda: f64,
}

/// Runs one scaling method.
pub(crate) fn scale_with(
    job: &ScaleJob<'_>,
    method: MethodArg,
) -> anyhow::Result<gnathos_fit::Scaled> {
    let m = match method {
        MethodArg::Uniform => ScalingMethod::Uniform {
            source_reference: job
                .source_reference
                .context("uniform scaling needs the source reference length")?,
        },
        MethodArg::Growth => ScalingMethod::Growth(GrowthOptions {
            third: job.third,
            ..GrowthOptions::default()
        }),
        MethodArg::Similarity => ScalingMethod::Similarity,
        MethodArg::Affine => ScalingMethod::Affine,
        MethodArg::Tps => ScalingMethod::Tps {
            lambda: job.tps_lambda,
        },
    };
    let target = ScalingTarget {
        landmarks: job.target,
        reference_length: job.target_reference,
    };
    Ok(scale_mesh(job.mesh, &job.source.set, &target, &m)?)
}

/// Root mean square distance between equally-named placed landmarks of two sets (None if none).
pub(crate) fn landmark_rms(a: &LandmarkSet, b: &LandmarkSet) -> Option<f64> {
    let mut s = 0.0;
    let mut n = 0usize;
    for l in &a.landmarks {
        if let (Some(p), Some(q)) = (l.position, b.position(&l.id)) {
            s += (p - q).norm_squared();
            n += 1;
        }
    }
    (n > 0).then(|| (s / n as f64).sqrt())
}

/// Writes a landmark set as gnathos landmark JSON.
pub(crate) fn write_set(path: &Path, set: &LandmarkSet) -> anyhow::Result<()> {
    write_landmarks(
        path,
        &[NamedLandmarkSet::new(None, set.clone())],
        LandmarkFormat::from_path(path).unwrap_or(LandmarkFormat::GnathosJson),
    )?;
    Ok(())
}

#[derive(Serialize)]
struct Report {
    method: &'static str,
    source_mesh: String,
    output: String,
    transform_file: Option<String>,
    vertices: usize,
    faces: usize,
    /// Uniform scale factor, when the map has one.
    scale: Option<f64>,
    reference_pair: Option<[String; 2]>,
    source_reference: Option<f64>,
    target_reference: Option<f64>,
    growth: Option<gnathos_fit::GrowthReport>,
    /// RMS distance scaled source landmarks → target landmarks, mm (0 for tps with λ = 0).
    landmark_rms: Option<f64>,
    source_snap_max_offset: f64,
    transform: serde_json::Value,
}

/// Runs `scale`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mesh = read(&args.source_mesh, "the source mesh")?;
    let src = read_set(&args.source_landmarks, "--source-landmarks")?;
    let source = snap(&mesh, &src, "--source-landmarks", true)?;
    let target_mesh = match &args.target_mesh {
        Some(p) => Some(read(p, "--target-mesh")?),
        None => None,
    };
    let mut target = match &args.target_landmarks {
        Some(p) => Some(read_set(p, "--target-landmarks")?),
        None => None,
    };
    let mut target_snapped = None;
    if let (Some(tm), Some(t)) = (&target_mesh, &target) {
        let s = snap(tm, t, "--target-landmarks", true)?;
        target = Some(s.set.clone());
        target_snapped = Some(s);
    } else if target_mesh.is_some() {
        bail!("--target-mesh needs --target-landmarks (the landmarks on that mesh)");
    }
    let pair = parse_pair(&args.reference_pair)?;
    let (mut source_reference, mut target_reference) = (None, None);
    if args.method == MethodArg::Uniform {
        source_reference = Some(reference_length(&mesh, &source, &pair, "source mesh")?);
        target_reference = match (args.reference_length, &target_mesh, &target_snapped) {
            (Some(r), _, _) => Some(r),
            (None, Some(tm), Some(ts)) => Some(reference_length(tm, ts, &pair, "target mesh")?),
            _ => bail!(
                "uniform scaling needs a target reference length: give --reference-length MM, or --target-mesh with --target-landmarks to measure it"
            ),
        };
    } else if target.is_none() {
        bail!(
            "{} scaling needs --target-landmarks (use --method uniform with --reference-length for a length alone)",
            args.method.name()
        );
    }
    let job = ScaleJob {
        mesh: &mesh,
        source: &source,
        target: target.as_ref(),
        source_reference,
        target_reference,
        third: match args.growth_third {
            ThirdArg::GeometricMean => ThirdDirection::GeometricMean,
            ThirdArg::One => ThirdDirection::One,
        },
        tps_lambda: args.tps_lambda,
    };
    let scaled = scale_with(&job, args.method)?;
    gnathos_io::write_mesh(
        &args.output,
        &scaled.mesh,
        &gnathos_io::WriteOptions::default(),
    )?;
    let text = scaled.warp.to_json_string();
    if let Some(t) = &args.transform {
        gnathos_io::write_atomic(t, text.as_bytes())?;
    }
    if let Some(p) = &args.output_landmarks {
        write_set(p, &scaled.landmarks)?;
    }
    let (scale, growth) = match &scaled.warp {
        Warp::Linear(t) => (t.scale, t.growth.clone()),
        Warp::Tps(_) => (None, None),
    };
    let landmark_rms = match (args.method, &target) {
        (MethodArg::Similarity | MethodArg::Affine | MethodArg::Tps, Some(t)) => {
            landmark_rms(&scaled.landmarks, t)
        }
        _ => None,
    };
    let report = Report {
        method: args.method.name(),
        source_mesh: args.source_mesh.display().to_string(),
        output: args.output.display().to_string(),
        transform_file: args.transform.as_ref().map(|p| p.display().to_string()),
        vertices: scaled.mesh.vertex_count(),
        faces: scaled.mesh.face_count(),
        scale,
        reference_pair: (args.method == MethodArg::Uniform).then(|| pair.clone()),
        source_reference,
        target_reference,
        growth,
        landmark_rms,
        source_snap_max_offset: source.max_offset,
        transform: serde_json::from_str(&text).unwrap_or(serde_json::Value::Null),
    };
    if args.json {
        print_json(&report)?;
    } else {
        println!("{} scaling -> {}", report.method, report.output);
        if let (Some(r0), Some(r1)) = (source_reference, target_reference) {
            println!(
                "reference {}-{}: source {r0:.3} mm, target {r1:.3} mm",
                pair[0], pair[1]
            );
        }
        if let Some(s) = scale {
            println!("scale factor {s:.6}");
        }
        if let Some(g) = &report.growth {
            println!(
                "growth factors vertical {:.6}, masseter {:.6}, third {:.6}; angle between the growth directions {:.1} deg",
                g.factors[0], g.factors[1], g.factors[2], g.angle_deg
            );
        }
        if let Some(r) = landmark_rms {
            println!("landmark RMS to target {r:.4} mm");
        }
        if let Some(t) = &args.transform {
            println!("transform written to {}", t.display());
        }
    }
    Ok(())
}
