//! The paper's Table 2 for every ordered pair of specimens and every scaling method
//! (`gnathos validate`): scale the source to the target, register (chin-axis protocol,
//! optionally ICP), compare the surfaces; a summary per method.
//!
//! The unit of work is one ordered pair and one method ([`validate_pair`]); [`validate`] runs
//! [`work_items`] — the ordered pairs (source-major, manifest order) × methods in the given
//! order — so a caller can split that list (shards) and merge the rows in the same order.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use gnathos_fit::{
    chin_collinearity_deg, compare_meshes, fit_warp, landmark_errors, leave_one_out,
    register_landmarks, ChinAxisOptions, CompareOptions, Comparison, IcpOptions, LandmarkFit,
    LooPose, ScalingTarget, ThirdDirection, Transform, Warp,
};
use gnathos_mesh::TriMesh;
use gnathos_morpho::observers::consensus;
use gnathos_morpho::study::{CheckedManifest, Manifest};
use gnathos_morpho::SnapOptions;
use serde::{Deserialize, Deserializer, Serialize};

use crate::compare::check_tolerance;
use crate::error::Context as _;
use crate::error::{PipelineError, Result};
use crate::inputs::{load_landmarks, load_mesh, snap, LoadOptions, Positional, SetChoice, Snapped};
use crate::progress::Progress;
use crate::register::{register_chin_axis_with, Registered};
use crate::scale::{
    left_out, reference_lengths, scale_with, LeftOut, ReferenceLengths, ScaleJob, ScaleMethod,
};
use crate::shard::{PartKind, Shard, ShardReport};

/// Which landmarks stand for each specimen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LandmarkSource {
    /// The mean of every observation (observers × sessions), snapped to the mesh.
    Consensus,
    /// The manifest's `truth` file (synthetic classes), snapped to the mesh.
    Truth,
}

impl LandmarkSource {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            LandmarkSource::Consensus => "consensus",
            LandmarkSource::Truth => "truth",
        }
    }
}

/// How the scaled source is put onto the target before the surfaces are compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Registration {
    /// The paper's chin-axis protocol (1, 2, 3 in coincidence, then the rotation about the
    /// chin axis minimising the 7L/7R distances), for every method.
    #[default]
    Paper,
    /// Each method's own fitted pose: similarity, affine and TPS land on the target already
    /// (kept as they are); unscaled, uniform and growth keep the source pose, so they get the
    /// rigid least-squares (Kabsch) fit on every common landmark.
    Fit,
    /// The paper's protocol, then trimmed point-to-plane ICP onto the target surface.
    Icp,
}

impl Registration {
    /// Name as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Registration::Paper => "paper",
            Registration::Fit => "fit",
            Registration::Icp => "icp",
        }
    }

    /// Parses a name.
    pub fn from_name(s: &str) -> Option<Self> {
        [Registration::Paper, Registration::Fit, Registration::Icp]
            .into_iter()
            .find(|r| r.name() == s.trim())
    }
}

/// Chin points 1, 2, 3 closer to collinear than this (degrees, [`chin_collinearity_deg`])
/// fix the tilt of the chin-axis protocol poorly: a warning is given.
pub const CHIN_COLLINEARITY_WARN_DEG: f64 = 10.0;

/// What to validate.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidateOptions {
    /// Study manifest.
    pub study: PathBuf,
    /// Scaling methods, in output order.
    pub methods: Vec<ScaleMethod>,
    /// Tolerance for the percentage of vertices within it, mm.
    pub tolerance: f64,
    /// Refine the registration by ICP onto the target surface (same as `registration: Icp`;
    /// kept for the `--icp` flag).
    pub icp: bool,
    /// Landmarks of each specimen.
    pub landmarks: LandmarkSource,
    /// Registration before the comparison ([`Registration`]); `icp: true` overrides it.
    pub registration: Registration,
    /// Partial landmark sets (`--allow-missing`): a study file may lack scheme ids, and each
    /// pair × method uses what both specimens have (growth: a masseter side the source lacks
    /// is left out), listing what it left out in [`Row::left_out`]. Without it an absent id
    /// is an error (every one listed, naming the file and specimen).
    pub allow_missing: bool,
}

impl ValidateOptions {
    /// The defaults of `gnathos validate` for `study`.
    pub fn new(study: impl Into<PathBuf>) -> Self {
        Self {
            study: study.into(),
            methods: ScaleMethod::ALL.to_vec(),
            tolerance: 3.0,
            icp: false,
            landmarks: LandmarkSource::Consensus,
            registration: Registration::Paper,
            allow_missing: false,
        }
    }

    /// The registration in effect (`icp: true` means [`Registration::Icp`]).
    pub fn effective_registration(&self) -> Registration {
        if self.icp {
            Registration::Icp
        } else {
            self.registration
        }
    }
}

/// A specimen ready for validation: mesh, snapped landmarks, reference length, true size.
#[derive(Debug, Clone)]
pub struct Specimen {
    /// Specimen id.
    pub id: String,
    /// Its mesh.
    pub mesh: TriMesh,
    /// Its landmarks, snapped.
    pub landmarks: Snapped,
    /// Geodesic reference length (exact), mm, when the reference pair is placed (the mean
    /// over the sides placed: [`ReferenceLengths::combined`] of `references`).
    pub reference: Option<f64>,
    /// The reference pair's geodesic lengths per side: a pair of specimens with different
    /// sides placed is compared over the sides both have ([`ReferenceLengths::side_for_side`]).
    pub references: ReferenceLengths,
    /// True size factor (synthetic classes' `parameters` file).
    pub size: Option<f64>,
}

/// One pair × method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Source specimen.
    pub source: String,
    /// Target specimen.
    pub target: String,
    /// Scaling method.
    #[serde(deserialize_with = "method_name")]
    pub method: MethodName,
    /// Faces of the moved source.
    pub polygons: usize,
    /// Vertices of the moved source.
    pub vertices: usize,
    /// Largest |distance|, mm.
    pub max: f64,
    /// Mean |distance|, mm.
    pub mean: f64,
    /// SD of |distance|, mm.
    pub sd: f64,
    /// RMS distance, mm.
    pub rms: f64,
    /// Percentage of vertices within the tolerance.
    pub within_tolerance: f64,
    /// Fiducial registration error, mm.
    pub fre: f64,
    /// Target registration error, mm.
    pub tre: f64,
    /// Hausdorff distance, mm.
    pub hausdorff: f64,
    /// Mean signed distance, mm.
    pub signed_mean: f64,
    /// Recovered uniform scale (uniform, similarity; growth: its in-plane factor s).
    pub scale: Option<f64>,
    /// True size ratio size_target / size_source.
    pub true_scale: Option<f64>,
    /// 100 (scale / true_scale - 1).
    pub scale_error_pct: Option<f64>,
    /// Why the pair failed.
    pub error: Option<String>,
    /// Registration used: `paper`, `fit` or `icp`.
    #[serde(deserialize_with = "registration_name")]
    pub registration: RegistrationName,
    /// Leave-one-landmark-out TRE, mm (RMS over the left-out landmarks; see docs/validation.md).
    pub tre_loo: Option<f64>,
    /// Landmarks left out one at a time for `tre_loo`.
    pub tre_loo_landmarks: Vec<String>,
    /// Chin points 1, 2, 3: 180° − the largest angle of their triangle, the smaller of source
    /// and target, degrees (0 = collinear).
    pub chin_collinearity_deg: Option<f64>,
    /// Warnings (e.g. chin points too collinear for the chin-axis protocol).
    pub warnings: Vec<String>,
    /// What this pair × method left out because one specimen lacks a landmark: every
    /// landmark placed in one set only (not in the fit, FRE, TRE or LOO-TRE), then what the
    /// method's scaling could not use ([`crate::scale::left_out`]: a reference-pair side, a
    /// masseter side, the bigonial width). Empty for complete sets. (Absent from part files
    /// written before it existed: read as empty.)
    #[serde(default)]
    pub left_out: Vec<LeftOut>,
}

/// Mean over pairs of one method.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Scaling method.
    pub method: &'static str,
    /// Pairs that succeeded.
    pub pairs: usize,
    /// Pairs that failed.
    pub failed: usize,
    /// Mean of the rows' max, mm.
    pub max: f64,
    /// Mean of the rows' mean, mm.
    pub mean: f64,
    /// Mean of the rows' SD, mm.
    pub sd: f64,
    /// Mean of the rows' RMS, mm.
    pub rms: f64,
    /// Mean percentage within the tolerance.
    pub within_tolerance: f64,
    /// Mean FRE, mm.
    pub fre: f64,
    /// Mean TRE, mm.
    pub tre: f64,
    /// Mean leave-one-landmark-out TRE over the pairs that have one, mm.
    pub tre_loo: Option<f64>,
    /// Mean Hausdorff distance, mm.
    pub hausdorff: f64,
    /// Mean |scale error|, %.
    pub mean_abs_scale_error_pct: Option<f64>,
    /// Lowest mean RMS of all methods.
    pub best: bool,
}

/// One pair × method in full: the row, the moved source and the comparison.
#[derive(Debug, Clone)]
pub struct PairOutcome {
    /// The table row.
    pub row: Row,
    /// The scaled, registered source.
    pub moved: TriMesh,
    /// Both-way comparison with the target.
    pub comparison: Comparison,
}

/// The name of a scaling method ([`ScaleMethod::name`]). A type alias, so that serde reads it
/// back through [`method_name`] without borrowing from the input (a literal `&'static str`
/// field would make `Row` deserialisable only from `'static` data).
pub type MethodName = &'static str;

/// Reads a method name back as the `&'static str` of its [`ScaleMethod`].
fn method_name<'de, D: Deserializer<'de>>(d: D) -> std::result::Result<&'static str, D::Error> {
    let name = String::deserialize(d)?;
    ScaleMethod::from_name(&name)
        .map(ScaleMethod::name)
        .ok_or_else(|| serde::de::Error::custom(format!("unknown scaling method '{name}'")))
}

/// The name of a registration ([`Registration::name`]); an alias for the reason given at
/// [`MethodName`].
pub type RegistrationName = &'static str;

/// Reads a registration name back as the `&'static str` of its [`Registration`].
fn registration_name<'de, D: Deserializer<'de>>(
    d: D,
) -> std::result::Result<&'static str, D::Error> {
    let name = String::deserialize(d)?;
    if name.is_empty() {
        // A failed pair's row names no registration.
        return Ok("");
    }
    Registration::from_name(&name)
        .map(Registration::name)
        .ok_or_else(|| serde::de::Error::custom(format!("unknown registration '{name}'")))
}

fn size_of(path: &Path) -> Result<Option<f64>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| PipelineError::io("reading parameters", path, &e))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| PipelineError::json(path, &e, "the parameter JSON of gnathos synth"))?;
    Ok(v.get("size").and_then(serde_json::Value::as_f64))
}

/// The chin-axis protocol's landmarks for a pair: the paper's (1, 2, 3; rotation on 7L, 7R),
/// and with `allow_missing` the rotation on the 7L / 7R both sets place (when one is left;
/// otherwise the protocol's own error names what is missing).
pub fn chin_axis_options(
    source: &gnathos_mesh::LandmarkSet,
    target: &gnathos_mesh::LandmarkSet,
    allow_missing: bool,
) -> ChinAxisOptions {
    let mut o = ChinAxisOptions::default();
    if allow_missing {
        let both: Vec<String> = o
            .rotate_on
            .iter()
            .filter(|id| source.position(id).is_some() && target.position(id).is_some())
            .cloned()
            .collect();
        if !both.is_empty() {
            o.rotate_on = both;
        }
    }
    o
}

/// Scales, registers and compares one ordered pair by one method (`reference_pair`: the
/// study's, for uniform and growth).
pub fn validate_pair(
    source: &Specimen,
    target: &Specimen,
    method: ScaleMethod,
    reference_pair: &[String; 2],
    options: &ValidateOptions,
) -> Result<Row> {
    validate_pair_full(source, target, method, reference_pair, options).map(|o| o.row)
}

/// What one pair × method leaves out ([`Row::left_out`]): every landmark placed in one set
/// only, then what the method's scaling cannot use ([`left_out`]), each once.
pub fn pair_left_out(
    source: &Specimen,
    target: &Specimen,
    method: ScaleMethod,
    reference_pair: &[String; 2],
) -> Vec<LeftOut> {
    let (s, t) = (&source.landmarks.set, &target.landmarks.set);
    // The correspondence fits' list is exactly "every landmark placed in one set only".
    let mut out = left_out(ScaleMethod::Similarity, s, Some(t), reference_pair);
    for l in left_out(method, s, Some(t), reference_pair) {
        if !out.contains(&l) {
            out.push(l);
        }
    }
    out
}

/// [`validate_pair`], also returning the moved source and the comparison.
pub fn validate_pair_full(
    source: &Specimen,
    target: &Specimen,
    method: ScaleMethod,
    reference_pair: &[String; 2],
    options: &ValidateOptions,
) -> Result<PairOutcome> {
    // Like with like: a reference-pair side one specimen lacks is left out of both.
    let (source_reference, target_reference) =
        match source.references.side_for_side(&target.references) {
            Some((a, b)) => (Some(a), Some(b)),
            None => (source.reference, target.reference),
        };
    let job = ScaleJob {
        mesh: &source.mesh,
        source: &source.landmarks,
        target: Some(&target.landmarks.set),
        source_reference,
        target_reference,
        third: ThirdDirection::GeometricMean,
        tps_lambda: 0.0,
        partial: options.allow_missing,
    };
    let left = pair_left_out(source, target, method, reference_pair);
    let scaled = scale_with(&job, method)?;
    let icp_options = IcpOptions::default();
    let registration = options.effective_registration();
    let chin = chin_axis_options(
        &source.landmarks.set,
        &target.landmarks.set,
        options.allow_missing,
    );
    let mut warnings = Vec::new();
    let collinearity = [&source.landmarks.set, &target.landmarks.set]
        .iter()
        .filter_map(|set| chin_collinearity_deg(set, &chin))
        .reduce(f64::min);
    if let (Some(angle), Registration::Paper | Registration::Icp) = (collinearity, registration) {
        if angle < CHIN_COLLINEARITY_WARN_DEG {
            warnings.push(format!(
                "{} -> {}: chin points 1, 2, 3 are {angle:.1}° from collinear (below {CHIN_COLLINEARITY_WARN_DEG}°): the chin-axis protocol fixes the tilt poorly; try --registration fit or icp",
                source.id, target.id
            ));
        }
    }
    let own_pose = matches!(
        method,
        ScaleMethod::Similarity | ScaleMethod::Affine | ScaleMethod::Tps
    );
    let reg = match registration {
        Registration::Paper | Registration::Icp => register_chin_axis_with(
            &scaled.mesh,
            &scaled.landmarks,
            &target.landmarks.set,
            (registration == Registration::Icp).then_some((&target.mesh, &icp_options)),
            &chin,
        )?,
        Registration::Fit => {
            let transform = if own_pose {
                Transform::identity()
            } else {
                register_landmarks(
                    &scaled.landmarks,
                    &target.landmarks.set,
                    None,
                    LandmarkFit::Rigid,
                )
                .context("rigid landmark registration")?
                .transform
            };
            let used: Vec<String> = scaled
                .landmarks
                .landmarks
                .iter()
                .filter(|l| l.position.is_some())
                .map(|l| l.id.clone())
                .collect();
            let (fre, mut tre) =
                landmark_errors(&transform, &scaled.landmarks, &target.landmarks.set, &used);
            // Every landmark was used: there is no "other" landmark to measure TRE on (NaN,
            // written as null / empty; see tre_loo).
            tre.rms = f64::NAN;
            Registered {
                transform,
                fre,
                tre,
                chin_axis_angle_deg: None,
                icp_iterations: None,
                icp_converged: None,
                icp_rms: None,
            }
        }
    };
    let (tre_loo, tre_loo_landmarks) = loo_tre(
        source,
        target,
        method,
        registration,
        &reg,
        &job,
        &chin,
        &mut warnings,
    );
    let moved = reg.transform.apply_to_mesh(&scaled.mesh)?;
    let c = compare_meshes(
        &moved,
        &target.mesh,
        &CompareOptions {
            tolerance: options.tolerance,
            signed: true,
        },
    );
    let s = c.a_to_b.stats;
    let scale = match (&scaled.warp, method) {
        (Warp::Linear(t), ScaleMethod::Uniform | ScaleMethod::Similarity) => t.scale,
        (Warp::Linear(t), ScaleMethod::Growth) => t.growth.as_ref().map(|g| g.factors[0]),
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
        registration: registration.name(),
        tre_loo,
        tre_loo_landmarks,
        chin_collinearity_deg: collinearity,
        warnings,
        left_out: left,
    };
    Ok(PairOutcome {
        row,
        moved,
        comparison: c,
    })
}

/// Leave-one-landmark-out TRE of one pair × method × registration (docs/validation.md):
/// each common landmark not needed by the fit is left out of both sets, the warp and the
/// pose are refitted on the rest, and the left-out landmark is predicted. The reference
/// lengths of uniform / growth stay those measured on the meshes, so their reference pair
/// (1, 7L, 7R) is never left out, nor are the chin-axis protocol's 1, 2, 3, 7L, 7R; under
/// `icp` the landmark-free ICP correction of the full fit is kept.
fn loo_tre(
    source: &Specimen,
    target: &Specimen,
    method: ScaleMethod,
    registration: Registration,
    reg: &Registered,
    job: &ScaleJob<'_>,
    chin: &ChinAxisOptions,
    warnings: &mut Vec<String>,
) -> (Option<f64>, Vec<String>) {
    let mut keep: Vec<String> = Vec::new();
    let (pose, after) = match registration {
        Registration::Fit => (
            if matches!(
                method,
                ScaleMethod::Similarity | ScaleMethod::Affine | ScaleMethod::Tps
            ) {
                LooPose::Own
            } else {
                LooPose::Rigid
            },
            None,
        ),
        Registration::Paper | Registration::Icp => {
            keep.extend(chin.chin.iter().cloned());
            keep.extend(chin.rotate_on.iter().cloned());
            // ICP's correction on top of the chin-axis pose of the full fit.
            let after = if registration == Registration::Icp {
                chin_axis_pose(job, method, target, chin)
                    .and_then(|ca| ca.inverse())
                    .map(|inv| reg.transform.compose(&inv))
            } else {
                None
            };
            (LooPose::ChinAxis(chin.clone()), after)
        }
    };
    if method.needs_reference() {
        for id in ["1", "7L", "7R", "7"] {
            if !keep.iter().any(|k| k == id) {
                keep.push(id.to_string());
            }
        }
    }
    let fit = |s: &gnathos_mesh::LandmarkSet, t: &gnathos_mesh::LandmarkSet| {
        if method == ScaleMethod::Unscaled {
            return Ok(Warp::Linear(Transform::identity()));
        }
        let mut m = crate::scale::scaling_method(job, method).map_err(|_| {
            gnathos_fit::ScalingError::MissingInput {
                method: "leave-one-out",
                what: "the reference lengths",
            }
        })?;
        // Leaving out one side's masseter landmark (13L, 13R) leaves the other side's
        // direction: growth then uses that side alone.
        if let gnathos_fit::ScalingMethod::Growth(o) = &mut m {
            o.partial = true;
        }
        fit_warp(
            s,
            &ScalingTarget {
                landmarks: Some(t),
                reference_length: job.target_reference,
            },
            &m,
        )
    };
    let (errors, failed) = leave_one_out(
        &source.landmarks.set,
        &target.landmarks.set,
        &keep,
        &fit,
        &pose,
        after.as_ref(),
    );
    for (id, why) in failed {
        warnings.push(format!(
            "{} -> {} {}: leave-one-out refit without {id} failed: {why}",
            source.id,
            target.id,
            method.name()
        ));
    }
    if errors.ids.is_empty() {
        (None, errors.ids)
    } else {
        (Some(errors.rms), errors.ids)
    }
}

/// The chin-axis pose of the full fit (for the ICP correction in [`loo_tre`]).
fn chin_axis_pose(
    job: &ScaleJob<'_>,
    method: ScaleMethod,
    target: &Specimen,
    chin: &ChinAxisOptions,
) -> Option<Transform> {
    let warp = if method == ScaleMethod::Unscaled {
        Warp::Linear(Transform::identity())
    } else {
        let m = crate::scale::scaling_method(job, method).ok()?;
        fit_warp(
            &job.source.set,
            &ScalingTarget {
                landmarks: job.target,
                reference_length: job.target_reference,
            },
            &m,
        )
        .ok()?
    };
    let moved = warp.apply_landmarks(&job.source.set);
    gnathos_fit::chin_axis_registration(&moved, &target.landmarks.set, chin)
        .ok()
        .map(|ca| ca.transform)
}

/// The row of a pair that failed: NaN measures and the error message.
pub fn failed_row(
    source: &Specimen,
    target: &Specimen,
    method: ScaleMethod,
    error: &PipelineError,
) -> Row {
    Row {
        source: source.id.clone(),
        target: target.id.clone(),
        method: method.name(),
        polygons: source.mesh.face_count(),
        vertices: source.mesh.vertex_count(),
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
        error: Some(error.to_string()),
        registration: "",
        tre_loo: None,
        tre_loo_landmarks: Vec::new(),
        chin_collinearity_deg: None,
        warnings: Vec::new(),
        left_out: Vec::new(),
    }
}

/// The work list: every ordered pair `(source, target)` of `n` specimens (source-major, `i !=
/// j`) × every method in the given order. Deterministic; [`validate_specimens`] runs it in
/// this order.
pub fn work_items(n: usize, methods: &[ScaleMethod]) -> Vec<(usize, usize, ScaleMethod)> {
    let mut out = Vec::with_capacity(n * n.saturating_sub(1) * methods.len());
    for i in 0..n {
        for j in 0..n {
            if i != j {
                for &m in methods {
                    out.push((i, j, m));
                }
            }
        }
    }
    out
}

/// The number of ordered pairs `(source, target)`, `source != target`, of `n` specimens.
pub fn pair_count(n: usize) -> usize {
    n * n.saturating_sub(1)
}

/// The ordered pair number `index` (in [`work_items`] order: source-major) of `n` specimens.
pub fn ordered_pair(n: usize, index: usize) -> (usize, usize) {
    let per_source = n.saturating_sub(1).max(1);
    let (i, r) = (index / per_source, index % per_source);
    (i, if r < i { r } else { r + 1 })
}

/// The items of the ordered pairs `pairs` (numbered as in [`ordered_pair`]) × every method:
/// exactly the slice of [`work_items`] from item `pairs.start × methods` to `pairs.end ×
/// methods`. A shard of `gnathos validate` runs one such slice.
pub fn pair_items(
    n: usize,
    methods: &[ScaleMethod],
    pairs: std::ops::Range<usize>,
) -> Vec<(usize, usize, ScaleMethod)> {
    let mut out = Vec::with_capacity(pairs.len() * methods.len());
    for p in pairs {
        let (i, j) = ordered_pair(n, p);
        for &m in methods {
            out.push((i, j, m));
        }
    }
    out
}

/// Runs `items` (from [`work_items`]) over `specimens`; a failed pair becomes a row with its
/// error. One progress step per item.
pub fn validate_items(
    specimens: &[Specimen],
    items: &[(usize, usize, ScaleMethod)],
    reference_pair: &[String; 2],
    options: &ValidateOptions,
    progress: &dyn Progress,
) -> Vec<Row> {
    progress.set_len(items.len() as u64);
    let mut rows = Vec::with_capacity(items.len());
    for &(i, j, m) in items {
        let (s, t) = (&specimens[i], &specimens[j]);
        let row = validate_pair(s, t, m, reference_pair, options).unwrap_or_else(|e| {
            let mut row = failed_row(s, t, m, &e);
            row.left_out = pair_left_out(s, t, m, reference_pair);
            row
        });
        rows.push(row);
        progress.inc(1);
    }
    progress.finish();
    rows
}

/// Every ordered pair × method of `specimens`, in [`work_items`] order.
pub fn validate_specimens(
    specimens: &[Specimen],
    reference_pair: &[String; 2],
    options: &ValidateOptions,
    progress: &dyn Progress,
) -> Vec<Row> {
    let items = work_items(specimens.len(), &options.methods);
    validate_items(specimens, &items, reference_pair, options, progress)
}

/// Mean over the successful rows of each method; the lowest finite mean RMS is marked best.
pub fn summarise(rows: &[Row], methods: &[ScaleMethod]) -> Vec<Summary> {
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
                tre_loo: {
                    let v: Vec<f64> = ok.iter().filter_map(|r| r.tre_loo).collect();
                    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
                },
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

/// Loads every specimen of the manifest (mesh, landmarks snapped, reference length, size) and
/// returns them with the reference pair (the manifest's, else the scheme's).
pub fn load_specimens(options: &ValidateOptions) -> Result<(Vec<Specimen>, [String; 2])> {
    let checked = Manifest::from_file(&options.study)?;
    let all: Vec<usize> = (0..checked.manifest.specimens.len()).collect();
    load_specimens_from(checked, &all, options)
}

/// [`load_specimens`] of the specimens `indices` (manifest order numbers, in the order given)
/// of a checked manifest: what a shard of `gnathos validate` needs for its pairs.
pub fn load_specimens_from(
    checked: CheckedManifest,
    indices: &[usize],
    options: &ValidateOptions,
) -> Result<(Vec<Specimen>, [String; 2])> {
    let pair = checked
        .manifest
        .reference_pair
        .clone()
        .unwrap_or_else(|| checked.scheme.reference_pair.clone());
    let entries = checked.manifest.specimens.clone();
    let count = entries.len();
    if count < 2 {
        return Err(PipelineError::input(format!(
            "{}: validation needs at least two specimens (it has {count})",
            options.study.display(),
        )));
    }
    if let Some(&bad) = indices.iter().find(|&&i| i >= count) {
        return Err(PipelineError::input(format!(
            "{}: specimen number {bad} is out of range (the study has {count})",
            options.study.display()
        )));
    }
    let (frame, units) = (checked.frame, checked.units);
    // Truth files are positional only with the manifest's `ids_in_scheme_order`.
    let truth_positional = if checked.manifest.ids_in_scheme_order {
        Positional::NameFrom(checked.scheme.clone())
    } else {
        Positional::Refuse
    };
    let study = crate::study::load_some(checked, &|i| indices.contains(&i), options.allow_missing)?;
    let mut out = Vec::new();
    for &index in indices {
        let (entry, obs) = (&entries[index], &study.specimens[index]);
        let mesh = load_mesh(&entry.mesh, &format!("the mesh of specimen {}", entry.id))?;
        let context = format!("specimen {}", entry.id);
        let set = match options.landmarks {
            LandmarkSource::Truth => {
                let Some(t) = &entry.truth else {
                    return Err(PipelineError::input(format!(
                        "{context} has no `truth` file in {}; use --landmarks consensus",
                        options.study.display()
                    )));
                };
                let loaded = load_landmarks(
                    t,
                    None,
                    None,
                    &LoadOptions {
                        role: Some("truth landmarks".into()),
                        set: SetChoice::Named(entry.id.clone()),
                        convert_to: Some((frame, units)),
                        positional: truth_positional.clone(),
                        ..LoadOptions::default()
                    },
                )?;
                loaded.set
            }
            LandmarkSource::Consensus => {
                if obs.observations.is_empty() {
                    return Err(PipelineError::input(format!(
                        "{context} has no observations in {}; use --landmarks truth",
                        options.study.display()
                    )));
                }
                consensus(&obs.observations, None, &SnapOptions::default(), &context)?.0
            }
        };
        let landmarks = snap(&mesh, &set, &context)?;
        // A failed measurement leaves the lengths unknown: uniform and growth rows then fail
        // saying so, the other methods still run.
        let references = reference_lengths(&mesh, &landmarks, &pair, &context).unwrap_or_default();
        let size = match &entry.parameters {
            Some(p) => size_of(p)?,
            None => None,
        };
        out.push(Specimen {
            id: entry.id.clone(),
            mesh,
            landmarks,
            reference: references.combined(),
            references,
            size,
        });
    }
    Ok((out, pair))
}

/// Rows, per-method summary and reference pair of a whole validation (nothing written).
#[derive(Debug, Clone, PartialEq)]
pub struct Computed {
    /// Every ordered pair × method.
    pub rows: Vec<Row>,
    /// Per method.
    pub summary: Vec<Summary>,
    /// The reference pair used for uniform scaling.
    pub reference_pair: [String; 2],
}

/// Loads the specimens and validates every ordered pair × method (nothing written).
pub fn compute(options: &ValidateOptions, progress: &dyn Progress) -> Result<Computed> {
    let (specimens, reference_pair) = load_specimens(options)?;
    progress.stage(1, 1, "scale, register, compare");
    let rows = validate_specimens(&specimens, &reference_pair, options, progress);
    let summary = summarise(&rows, &options.methods);
    Ok(Computed {
        rows,
        summary,
        reference_pair,
    })
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x}")).unwrap_or_default()
}

/// The CSV cell of a row's `left_out`: `"what: reason; ..."` (quoted), empty when nothing.
fn left_out_cell(left: &[LeftOut]) -> String {
    if left.is_empty() {
        return String::new();
    }
    let text: Vec<String> = left.iter().map(LeftOut::describe).collect();
    format!("\"{}\"", text.join("; ").replace('"', "'"))
}

/// `validation.csv`: one line per row.
pub fn rows_csv(rows: &[Row]) -> String {
    let mut s = String::from("source,target,method,polygons,vertices,max,mean,sd,rms,within_tolerance,fre,tre,hausdorff,signed_mean,scale,true_scale,scale_error_pct,error,registration,tre_loo,chin_collinearity_deg,left_out\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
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
                .unwrap_or_default(),
            r.registration,
            opt(r.tre_loo),
            opt(r.chin_collinearity_deg),
            left_out_cell(&r.left_out)
        );
    }
    s
}

/// `summary.csv`: one line per method.
pub fn summary_csv(sum: &[Summary]) -> String {
    let mut s = String::from("method,pairs,failed,max,mean,sd,rms,within_tolerance,fre,tre,hausdorff,mean_abs_scale_error_pct,best,tre_loo\n");
    for m in sum {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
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
            m.best,
            opt(m.tre_loo)
        );
    }
    s
}

/// Writes `validation.csv`, `validation.json`, `summary.csv` and `summary.json` into `out`
/// (created if missing).
pub fn write_tables(out: &Path, rows: &[Row], summary: &[Summary]) -> Result<()> {
    std::fs::create_dir_all(out).map_err(|e| PipelineError::io("creating", out, &e))?;
    let json_rows = serde_json::to_string_pretty(rows)?;
    let json_summary = serde_json::to_string_pretty(summary)?;
    gnathos_io::write_atomic(&out.join("validation.csv"), rows_csv(rows).as_bytes())?;
    gnathos_io::write_atomic(&out.join("validation.json"), json_rows.as_bytes())?;
    gnathos_io::write_atomic(&out.join("summary.csv"), summary_csv(summary).as_bytes())?;
    gnathos_io::write_atomic(&out.join("summary.json"), json_summary.as_bytes())?;
    Ok(())
}

/// What `gnathos validate --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValidationReport {
    /// The manifest.
    pub study: String,
    /// Reference pair of uniform scaling.
    pub reference_pair: [String; 2],
    /// Tolerance, mm.
    pub tolerance: f64,
    /// ICP refinement used.
    pub icp: bool,
    /// Registration in effect: `paper`, `fit` or `icp`.
    pub registration: &'static str,
    /// Every row's warnings, in row order (also printed on stderr by the CLI).
    pub warnings: Vec<String>,
    /// `consensus` or `truth`.
    pub landmarks: &'static str,
    /// Every ordered pair × method.
    pub rows: Vec<Row>,
    /// Per method.
    pub summary: Vec<Summary>,
    /// The best method.
    pub best: Option<&'static str>,
}

fn check_options(options: &ValidateOptions) -> Result<()> {
    if options.methods.is_empty() {
        return Err(PipelineError::input(
            "--methods is empty; give e.g. uniform,tps",
        ));
    }
    check_tolerance(options.tolerance)
}

/// Validates every ordered pair × method and writes the four tables into `out`, then its
/// `manifest.json` (the folder is checked first: [`crate::outputs::prepare_output_dir`]).
pub fn validate(
    options: &ValidateOptions,
    out: &Path,
    progress: &dyn Progress,
) -> Result<ValidationReport> {
    // Option checks first, then the folder, then the (long) computation.
    check_options(options)?;
    crate::outputs::prepare_output_dir(out)?;
    let Computed {
        rows,
        summary: _,
        reference_pair,
    } = compute(options, progress)?;
    finish(options, rows, reference_pair, out)
}

/// Validates every ordered pair × method and returns what `gnathos validate --json` prints,
/// writing nothing (the Python package's `validate`; [`validate`] also writes the tables).
pub fn validate_report(
    options: &ValidateOptions,
    progress: &dyn Progress,
) -> Result<ValidationReport> {
    check_options(options)?;
    let Computed {
        rows,
        summary: _,
        reference_pair,
    } = compute(options, progress)?;
    Ok(build_report(options, rows, reference_pair))
}

/// Summarises `rows` (every ordered pair × method, in [`work_items`] order), writes the four
/// tables into `out` and builds the report: what [`validate`] does after computing, and what
/// merging a sharded validation does.
pub fn finish(
    options: &ValidateOptions,
    rows: Vec<Row>,
    reference_pair: [String; 2],
    out: &Path,
) -> Result<ValidationReport> {
    let report = build_report(options, rows, reference_pair);
    write_tables(out, &report.rows, &report.summary)?;
    crate::outputs::write_manifest(out, "validate")?;
    Ok(report)
}

/// The report of `rows`: the per-method summary, the best method, every row's warnings.
fn build_report(
    options: &ValidateOptions,
    rows: Vec<Row>,
    reference_pair: [String; 2],
) -> ValidationReport {
    let summary = summarise(&rows, &options.methods);
    let best = summary.iter().find(|s| s.best).map(|s| s.method);
    let warnings = rows
        .iter()
        .flat_map(|r| r.warnings.iter().cloned())
        .collect();
    ValidationReport {
        study: options.study.display().to_string(),
        reference_pair,
        tolerance: options.tolerance,
        icp: options.icp,
        registration: options.effective_registration().name(),
        warnings,
        landmarks: options.landmarks.name(),
        rows,
        summary,
        best,
    }
}

/// The fingerprint text of the options a validation's results depend on (every shard of one
/// run has the same).
pub fn options_fingerprint(options: &ValidateOptions) -> String {
    let methods: Vec<&str> = options.methods.iter().map(|m| m.name()).collect();
    let mut text = format!(
        "methods={} tolerance={:?} icp={} landmarks={}",
        methods.join(","),
        options.tolerance,
        options.icp,
        options.landmarks.name()
    );
    // Only when set, so a run without it has the fingerprint it always had.
    if options.allow_missing {
        text.push_str(" allow_missing=true");
    }
    text
}

/// One shard of a validation (`gnathos validate --shard K/N`): the ordered pairs of the
/// shard's slice ([`Shard::range`] over the [`pair_count`] pairs, each with every method),
/// reading only the specimens those pairs need, written as one part file into `out`
/// ([`crate::shard::part_file_name`]). [`crate::shard::merge`] combines the parts into
/// exactly the files [`validate`] writes.
pub fn run_shard(
    options: &ValidateOptions,
    out: &Path,
    shard: Shard,
    progress: &dyn Progress,
) -> Result<ShardReport> {
    check_options(options)?;
    let manifest_text = crate::shard::read_manifest_bytes(&options.study)?;
    let checked = Manifest::from_file(&options.study)?;
    let n = checked.manifest.specimens.len();
    let pairs = shard.range(pair_count(n));
    let items = pair_items(n, &options.methods, pairs.clone());
    let mut needed: Vec<usize> = items.iter().flat_map(|&(i, j, _)| [i, j]).collect();
    needed.sort_unstable();
    needed.dedup();
    progress.stage(1, 2, "loading specimens");
    let (specimens, reference_pair) = load_specimens_from(checked, &needed, options)?;
    let local: Vec<(usize, usize, ScaleMethod)> = items
        .iter()
        .map(|&(i, j, m)| {
            let at = |k: usize| needed.binary_search(&k).unwrap_or_default();
            (at(i), at(j), m)
        })
        .collect();
    progress.stage(2, 2, "scale, register, compare");
    let rows = validate_items(&specimens, &local, &reference_pair, options, progress);
    let header = crate::shard::PartHeader::new(
        PartKind::Validate,
        shard,
        pair_count(n),
        pairs,
        &options.study,
        &manifest_text,
        options_fingerprint(options),
    );
    crate::shard::write_part(
        out,
        &crate::shard::Part {
            header,
            study: None,
            validate: Some(crate::shard::ValidateBody {
                methods: options
                    .methods
                    .iter()
                    .map(|m| m.name().to_string())
                    .collect(),
                tolerance: options.tolerance,
                icp: options.icp,
                landmarks: options.landmarks.name().to_string(),
                registration: options.registration.name().to_string(),
                allow_missing: options.allow_missing,
                reference_pair,
                rows,
            }),
        },
    )
}

#[cfg(test)]
mod tests {
    /// A validation body as part files held it before `left_out` and `allow_missing`
    /// existed: still read (as complete sets), so `gnathos merge` combines old parts.
    #[test]
    fn part_bodies_without_left_out_still_read() {
        let old = serde_json::json!({
            "methods": ["uniform"], "tolerance": 3.0, "icp": false, "landmarks": "consensus",
            "registration": "paper", "reference_pair": ["1", "7"],
            "rows": [{
                "source": "A", "target": "B", "method": "uniform", "polygons": 1,
                "vertices": 3, "max": 1.0, "mean": 0.5, "sd": 0.1, "rms": 0.6,
                "within_tolerance": 100.0, "fre": 0.2, "tre": 0.3, "hausdorff": 1.0,
                "signed_mean": 0.0, "scale": 1.1, "true_scale": null,
                "scale_error_pct": null, "error": null, "registration": "paper",
                "tre_loo": 0.4, "tre_loo_landmarks": ["4L"], "chin_collinearity_deg": 30.0,
                "warnings": []
            }]
        });
        let mut bytes = Vec::new();
        ciborium::into_writer(&old, &mut bytes).unwrap();
        let body: crate::shard::ValidateBody = ciborium::from_reader(&bytes[..]).unwrap();
        assert!(!body.allow_missing);
        assert_eq!(body.rows.len(), 1);
        assert!(body.rows[0].left_out.is_empty());
        assert_eq!(body.rows[0].mean, 0.5);
    }
}
