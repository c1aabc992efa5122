//! `gnathos validate STUDY.toml --out DIR`: the paper's Table 2 for every ordered pair of
//! specimens and every scaling method — scale the source to the target, register (chin-axis
//! protocol, optionally ICP), compare the surfaces — with a summary per method.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use clap::ValueEnum;
use gnathos_fit::{compare_meshes, CompareOptions, IcpOptions, ThirdDirection, Warp};
use gnathos_mesh::{LandmarkSet, TriMesh};
use gnathos_morpho::observers::consensus;
use gnathos_morpho::study::{convert_set, load_study, Manifest};
use gnathos_morpho::SnapOptions;
use serde::Serialize;

use crate::cmd::compare::read;
use crate::cmd::register::register_chin_axis;
use crate::cmd::scale::{
    read_set, reference_length, scale_with, snap, MethodArg, ScaleJob, Snapped,
};
use crate::output::{print_json, progress};

/// Which landmarks stand for each specimen.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum LandmarkSource {
    /// The mean of every observation (observers × sessions), snapped to the mesh.
    Consensus,
    /// The manifest's `truth` file (synthetic classes), snapped to the mesh.
    Truth,
}

/// Arguments of `gnathos validate`.
#[derive(clap::Args)]
#[command(
    after_help = "For every ordered pair (source, target) of specimens and every method: the source is scaled to the\n\
target (uniform uses exact geodesic reference lengths of the manifest's reference pair, default 1-7,\n\
averaged over L/R), registered by the paper's chin-axis protocol (landmarks 1, 2, 3 in coincidence, then\n\
the rotation about the chin axis minimising the 7L/7R distances; with --icp refined by trimmed ICP), and\n\
compared with the target surface (every vertex of the scaled source to the target surface, signed).\n\n\
Writes DIR/validation.csv and .json (one row per pair x method: source, target, method, polygons,\n\
vertices, max, mean, sd, rms, within_tolerance (%), fre, tre, ...) and DIR/summary.csv and .json (mean\n\
over pairs per method). When the manifest lists `parameters` files (synthetic classes from\n\
`gnathos synth`), the recovered uniform scale factor is checked against the true size ratio\n\
size_target / size_source (column scale_error_pct). The best method (lowest mean RMS) is marked.\n\n\
Examples:\n  gnathos synth --out class1 && gnathos validate class1/study.toml --out class1/validation\n  gnathos validate study.toml --out val --methods uniform,tps --tolerance 2 --icp --json"
)]
pub struct Args {
    /// Study manifest (TOML; see docs/study-manifest.md).
    pub study: PathBuf,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Scaling methods, comma-separated.
    #[arg(
        long,
        value_name = "LIST",
        default_value = "uniform,growth,similarity,affine,tps"
    )]
    pub methods: String,
    /// Tolerance for the percentage of vertices within it, mm.
    #[arg(long, value_name = "MM", default_value_t = 3.0)]
    pub tolerance: f64,
    /// Refine the registration by ICP onto the target surface.
    #[arg(long)]
    pub icp: bool,
    /// Landmarks of each specimen.
    #[arg(long, value_enum, default_value_t = LandmarkSource::Consensus)]
    pub landmarks: LandmarkSource,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Print the rows and the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

/// A specimen ready for validation: mesh, snapped landmarks, reference length, true size.
pub(crate) struct Specimen {
    pub(crate) id: String,
    pub(crate) mesh: TriMesh,
    pub(crate) landmarks: Snapped,
    pub(crate) reference: Option<f64>,
    pub(crate) size: Option<f64>,
}

/// One pair × method.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub(crate) source: String,
    pub(crate) target: String,
    pub(crate) method: &'static str,
    pub(crate) polygons: usize,
    pub(crate) vertices: usize,
    pub(crate) max: f64,
    pub(crate) mean: f64,
    pub(crate) sd: f64,
    pub(crate) rms: f64,
    pub(crate) within_tolerance: f64,
    pub(crate) fre: f64,
    pub(crate) tre: f64,
    pub(crate) hausdorff: f64,
    pub(crate) signed_mean: f64,
    pub(crate) scale: Option<f64>,
    pub(crate) true_scale: Option<f64>,
    pub(crate) scale_error_pct: Option<f64>,
    pub(crate) error: Option<String>,
}

/// Mean over pairs of one method.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub(crate) method: &'static str,
    pub(crate) pairs: usize,
    pub(crate) failed: usize,
    pub(crate) max: f64,
    pub(crate) mean: f64,
    pub(crate) sd: f64,
    pub(crate) rms: f64,
    pub(crate) within_tolerance: f64,
    pub(crate) fre: f64,
    pub(crate) tre: f64,
    pub(crate) hausdorff: f64,
    pub(crate) mean_abs_scale_error_pct: Option<f64>,
    pub(crate) best: bool,
}

fn size_of(path: &Path) -> anyhow::Result<Option<f64>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading parameters {}", path.display()))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        anyhow::anyhow!(
            "{}: line {} column {}: {e}; expected the parameter JSON of gnathos synth",
            path.display(),
            e.line(),
            e.column()
        )
    })?;
    Ok(v.get("size").and_then(serde_json::Value::as_f64))
}

fn parse_methods(text: &str) -> anyhow::Result<Vec<MethodArg>> {
    let mut out = Vec::new();
    for name in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let Some(m) = MethodArg::from_name(name) else {
            bail!("--methods: unknown method '{name}'; choose from uniform, growth, similarity, affine, tps");
        };
        if !out.contains(&m) {
            out.push(m);
        }
    }
    if out.is_empty() {
        bail!("--methods is empty; give e.g. uniform,tps");
    }
    Ok(out)
}

fn one(
    source: &Specimen,
    target: &Specimen,
    method: MethodArg,
    args: &Args,
) -> anyhow::Result<Row> {
    one_full(source, target, method, args).map(|(row, _, _)| row)
}

/// Scales, registers and compares one pair; also returns the moved source and the comparison.
pub(crate) fn one_full(
    source: &Specimen,
    target: &Specimen,
    method: MethodArg,
    args: &Args,
) -> anyhow::Result<(Row, TriMesh, gnathos_fit::Comparison)> {
    let job = ScaleJob {
        mesh: &source.mesh,
        source: &source.landmarks,
        target: Some(&target.landmarks.set),
        source_reference: source.reference,
        target_reference: target.reference,
        third: ThirdDirection::GeometricMean,
        tps_lambda: 0.0,
    };
    let scaled = scale_with(&job, method)?;
    let icp_options = IcpOptions::default();
    let reg = register_chin_axis(
        &scaled.mesh,
        &scaled.landmarks,
        &target.landmarks.set,
        args.icp.then_some((&target.mesh, &icp_options)),
    )?;
    let moved = reg.transform.apply_to_mesh(&scaled.mesh)?;
    let c = compare_meshes(
        &moved,
        &target.mesh,
        &CompareOptions {
            tolerance: args.tolerance,
            signed: true,
        },
    );
    let s = c.a_to_b.stats;
    let scale = match (&scaled.warp, method) {
        (Warp::Linear(t), MethodArg::Uniform | MethodArg::Similarity) => t.scale,
        _ => None,
    };
    let true_scale = match (source.size, target.size) {
        (Some(a), Some(b)) if a > 0.0 => Some(b / a),
        _ => None,
    };
    let scale_error_pct = match (scale, true_scale) {
        (Some(s), Some(t)) if t > 0.0 => Some(100.0 * (s / t - 1.0)),
        _ => None,
    };
    let row = Row {
        source: source.id.clone(),
        target: target.id.clone(),
        method: method.name(),
        polygons: moved.face_count(),
        vertices: moved.vertex_count(),
        max: s.max,
        mean: s.mean,
        sd: s.sd,
        rms: s.rms,
        within_tolerance: s.within_tolerance,
        fre: reg.fre.rms,
        tre: reg.tre.rms,
        hausdorff: c.hausdorff,
        signed_mean: s.signed_mean,
        scale,
        true_scale,
        scale_error_pct,
        error: None,
    };
    Ok((row, moved, c))
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x}")).unwrap_or_default()
}

fn rows_csv(rows: &[Row]) -> String {
    let mut s = String::from("source,target,method,polygons,vertices,max,mean,sd,rms,within_tolerance,fre,tre,hausdorff,signed_mean,scale,true_scale,scale_error_pct,error\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.source,
            r.target,
            r.method,
            r.polygons,
            r.vertices,
            r.max,
            r.mean,
            r.sd,
            r.rms,
            r.within_tolerance,
            r.fre,
            r.tre,
            r.hausdorff,
            r.signed_mean,
            opt(r.scale),
            opt(r.true_scale),
            opt(r.scale_error_pct),
            r.error
                .as_deref()
                .map(|e| format!("\"{}\"", e.replace('"', "'").replace('\n', " ")))
                .unwrap_or_default()
        );
    }
    s
}

fn summary_csv(sum: &[Summary]) -> String {
    let mut s = String::from("method,pairs,failed,max,mean,sd,rms,within_tolerance,fre,tre,hausdorff,mean_abs_scale_error_pct,best\n");
    for m in sum {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            m.method,
            m.pairs,
            m.failed,
            m.max,
            m.mean,
            m.sd,
            m.rms,
            m.within_tolerance,
            m.fre,
            m.tre,
            m.hausdorff,
            opt(m.mean_abs_scale_error_pct),
            m.best
        );
    }
    s
}

fn summarise(rows: &[Row], methods: &[MethodArg]) -> Vec<Summary> {
    let mut out: Vec<Summary> = methods
        .iter()
        .map(|m| {
            let all: Vec<&Row> = rows.iter().filter(|r| r.method == m.name()).collect();
            let ok: Vec<&Row> = all.iter().copied().filter(|r| r.error.is_none()).collect();
            let n = ok.len().max(1) as f64;
            let mean = |f: fn(&Row) -> f64| {
                if ok.is_empty() {
                    f64::NAN
                } else {
                    ok.iter().map(|r| f(r)).sum::<f64>() / n
                }
            };
            let errs: Vec<f64> = ok.iter().filter_map(|r| r.scale_error_pct).collect();
            Summary {
                method: m.name(),
                pairs: ok.len(),
                failed: all.len() - ok.len(),
                max: mean(|r| r.max),
                mean: mean(|r| r.mean),
                sd: mean(|r| r.sd),
                rms: mean(|r| r.rms),
                within_tolerance: mean(|r| r.within_tolerance),
                fre: mean(|r| r.fre),
                tre: mean(|r| r.tre),
                hausdorff: mean(|r| r.hausdorff),
                mean_abs_scale_error_pct: (!errs.is_empty())
                    .then(|| errs.iter().map(|e| e.abs()).sum::<f64>() / errs.len() as f64),
                best: false,
            }
        })
        .collect();
    let best = out
        .iter()
        .enumerate()
        .filter(|(_, s)| s.rms.is_finite())
        .min_by(|a, b| a.1.rms.total_cmp(&b.1.rms))
        .map(|(i, _)| i);
    if let Some(i) = best {
        out[i].best = true;
    }
    out
}

pub(crate) fn load_specimens(args: &Args) -> anyhow::Result<(Vec<Specimen>, [String; 2])> {
    let checked = Manifest::from_file(&args.study)?;
    let pair = checked
        .manifest
        .reference_pair
        .clone()
        .unwrap_or_else(|| checked.scheme.reference_pair.clone());
    let entries = checked.manifest.specimens.clone();
    let (frame, units) = (checked.frame, checked.units);
    let study = load_study(checked)?;
    let mut out = Vec::new();
    for (entry, obs) in entries.iter().zip(&study.specimens) {
        let mesh = read(&entry.mesh, &format!("the mesh of specimen {}", entry.id))?;
        let context = format!("specimen {}", entry.id);
        let set: LandmarkSet = match args.landmarks {
            LandmarkSource::Truth => {
                let Some(t) = &entry.truth else {
                    bail!(
                        "{context} has no `truth` file in {}; use --landmarks consensus",
                        args.study.display()
                    );
                };
                convert_set(&read_set(t, "truth landmarks")?, frame, units)
            }
            LandmarkSource::Consensus => {
                if obs.observations.is_empty() {
                    bail!(
                        "{context} has no observations in {}; use --landmarks truth",
                        args.study.display()
                    );
                }
                consensus(&obs.observations, None, &SnapOptions::default(), &context)?.0
            }
        };
        let landmarks = snap(&mesh, &set, &context, false)?;
        let reference = reference_length(&mesh, &landmarks, &pair, &context).ok();
        let size = match &entry.parameters {
            Some(p) => size_of(p)?,
            None => None,
        };
        out.push(Specimen {
            id: entry.id.clone(),
            mesh,
            landmarks,
            reference,
            size,
        });
    }
    if out.len() < 2 {
        bail!(
            "{}: validation needs at least two specimens (it has {})",
            args.study.display(),
            out.len()
        );
    }
    Ok((out, pair))
}

#[derive(Serialize)]
struct Report<'a> {
    study: String,
    reference_pair: [String; 2],
    tolerance: f64,
    icp: bool,
    landmarks: &'static str,
    rows: &'a [Row],
    summary: &'a [Summary],
    best: Option<&'static str>,
}

/// Every ordered pair × method: the rows, the per-method summary and the reference pair.
pub(crate) fn compute(
    args: &Args,
    methods: &[MethodArg],
) -> anyhow::Result<(Vec<Row>, Vec<Summary>, [String; 2])> {
    let (specimens, pair) = load_specimens(args)?;
    let n = specimens.len();
    let total = (n * (n - 1) * methods.len()) as u64;
    let bar = progress(args.quiet || args.json, total, "scale, register, compare");
    let mut rows = Vec::new();
    for (i, s) in specimens.iter().enumerate() {
        for (j, t) in specimens.iter().enumerate() {
            if i == j {
                continue;
            }
            for &m in methods {
                let row = one(s, t, m, args).unwrap_or_else(|e| Row {
                    source: s.id.clone(),
                    target: t.id.clone(),
                    method: m.name(),
                    polygons: s.mesh.face_count(),
                    vertices: s.mesh.vertex_count(),
                    max: f64::NAN,
                    mean: f64::NAN,
                    sd: f64::NAN,
                    rms: f64::NAN,
                    within_tolerance: f64::NAN,
                    fre: f64::NAN,
                    tre: f64::NAN,
                    hausdorff: f64::NAN,
                    signed_mean: f64::NAN,
                    scale: None,
                    true_scale: None,
                    scale_error_pct: None,
                    error: Some(format!("{e:#}")),
                });
                rows.push(row);
                bar.inc(1);
            }
        }
    }
    bar.finish_and_clear();
    let summary = summarise(&rows, methods);
    Ok((rows, summary, pair))
}

/// Runs `validate`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let methods = parse_methods(&args.methods)?;
    if !(args.tolerance.is_finite() && args.tolerance >= 0.0) {
        bail!(
            "--tolerance {}: expected a distance >= 0 in mm",
            args.tolerance
        );
    }
    let (rows, summary, pair) = compute(&args, &methods)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let best = summary.iter().find(|s| s.best).map(|s| s.method);
    let report = Report {
        study: args.study.display().to_string(),
        reference_pair: pair,
        tolerance: args.tolerance,
        icp: args.icp,
        landmarks: match args.landmarks {
            LandmarkSource::Consensus => "consensus",
            LandmarkSource::Truth => "truth",
        },
        rows: &rows,
        summary: &summary,
        best,
    };
    let json_rows = serde_json::to_string_pretty(&rows)?;
    let json_summary = serde_json::to_string_pretty(&summary)?;
    gnathos_io::write_atomic(&args.out.join("validation.csv"), rows_csv(&rows).as_bytes())?;
    gnathos_io::write_atomic(&args.out.join("validation.json"), json_rows.as_bytes())?;
    gnathos_io::write_atomic(
        &args.out.join("summary.csv"),
        summary_csv(&summary).as_bytes(),
    )?;
    gnathos_io::write_atomic(&args.out.join("summary.json"), json_summary.as_bytes())?;
    if args.json {
        print_json(&report)?;
        return Ok(());
    }
    for r in rows.iter().filter(|r| r.error.is_some()) {
        eprintln!(
            "warning: {} -> {} {}: {}",
            r.source,
            r.target,
            r.method,
            r.error.as_deref().unwrap_or("")
        );
    }
    println!(
        "{} ordered pairs, tolerance {} mm, registration chin-axis{}",
        rows.len() / methods.len().max(1),
        args.tolerance,
        if args.icp { " + ICP" } else { "" }
    );
    println!(
        "  {:<11} {:>5} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>8} {:>10}",
        "method", "pairs", "max", "mean", "sd", "rms", "within%", "fre", "tre", "scale err%"
    );
    for s in &summary {
        println!(
            "{} {:<11} {:>5} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>9.2} {:>8.3} {:>8.3} {:>10}",
            if s.best { "*" } else { " " },
            s.method,
            s.pairs,
            s.max,
            s.mean,
            s.sd,
            s.rms,
            s.within_tolerance,
            s.fre,
            s.tre,
            s.mean_abs_scale_error_pct
                .map(|e| format!("{e:.3}"))
                .unwrap_or_else(|| "-".into())
        );
    }
    println!(
        "* best (lowest mean RMS, mm); distances in mm; tables in {}",
        args.out.display()
    );
    Ok(())
}
