//! Make one mandible the size of another (paper §4.3; `gnathos scale`): uniform, growth,
//! similarity, affine or thin-plate spline, with geodesic reference lengths.

use std::path::PathBuf;

pub use gnathos_fit::ThirdDirection;
use gnathos_fit::{scale_mesh, GrowthOptions, ScalingMethod, ScalingTarget, Transform, Warp};
use gnathos_geodesic::exact::ExactSolver;
use gnathos_mesh::{LandmarkSet, TriMesh};
use serde::Serialize;

use crate::error::{Context, OrInput, PipelineError, Result};
use crate::inputs::{
    load_chosen, read_source_inputs, snap, write_landmark_set, FileChoice, Snapped, SourceInputs,
};

/// A scaling method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ScaleMethod {
    /// No scaling (the identity): registration alone, the baseline the others are measured
    /// against.
    Unscaled,
    /// s = R_target / R_source (geodesic reference lengths) about the landmark centroid.
    Uniform,
    /// The paper's (§4.3): one relative factor s = R_target / R_source (the uniform method's
    /// geodesic reference lengths) along the vertical chin and masseter-corner directions, so
    /// s·I on the growth plane; across it the measured bigonial width ratio (7L–7R along each
    /// specimen's growth-plane normal), falling back to s when it cannot be measured.
    Growth,
    /// The earlier two-factor variant: Euclidean length ratios of the short pairs 3→1 and
    /// 7→13 along their own directions, the third factor by [`ScaleJob::third`].
    GrowthTwoFactor,
    /// Umeyama similarity over all common landmarks.
    Similarity,
    /// Least-squares affine map over all common landmarks.
    Affine,
    /// Thin-plate spline: landmark-exact warp of the whole mesh.
    Tps,
}

impl ScaleMethod {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            ScaleMethod::Unscaled => "unscaled",
            ScaleMethod::Uniform => "uniform",
            ScaleMethod::Growth => "growth",
            ScaleMethod::GrowthTwoFactor => "growth-two-factor",
            ScaleMethod::Similarity => "similarity",
            ScaleMethod::Affine => "affine",
            ScaleMethod::Tps => "tps",
        }
    }

    /// The default methods, in the order of the paper's Table 2 plus ours, after the unscaled
    /// baseline.
    pub const ALL: [ScaleMethod; 6] = [
        ScaleMethod::Unscaled,
        ScaleMethod::Uniform,
        ScaleMethod::Growth,
        ScaleMethod::Similarity,
        ScaleMethod::Affine,
        ScaleMethod::Tps,
    ];

    /// Every method that can be named ([`Self::ALL`] and the two-factor growth variant).
    pub const NAMED: [ScaleMethod; 7] = [
        ScaleMethod::Unscaled,
        ScaleMethod::Uniform,
        ScaleMethod::Growth,
        ScaleMethod::GrowthTwoFactor,
        ScaleMethod::Similarity,
        ScaleMethod::Affine,
        ScaleMethod::Tps,
    ];

    /// Parses a name (`growth_two_factor` is accepted for `growth-two-factor`).
    pub fn from_name(s: &str) -> Option<Self> {
        let s = s.trim().replace('_', "-");
        Self::NAMED.into_iter().find(|m| m.name() == s)
    }

    /// Whether the method needs the geodesic reference lengths of both specimens.
    pub fn needs_reference(self) -> bool {
        matches!(self, ScaleMethod::Uniform | ScaleMethod::Growth)
    }
}

/// Parses `A,B` (a reference pair).
pub fn parse_pair(text: &str) -> Result<[String; 2]> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    match parts.as_slice() {
        [a, b] if !a.is_empty() && !b.is_empty() => Ok([a.to_string(), b.to_string()]),
        _ => Err(PipelineError::input(format!(
            "--reference-pair '{text}': expected two landmark ids separated by a comma, e.g. 1,7"
        ))),
    }
}

/// Geodesic (exact) reference length of `pair` on `mesh`: the pair itself when both ids are
/// snapped, else the mean over the sides L and R of the side-suffixed ids
/// ([`ReferenceLengths::combined`] of [`reference_lengths`]).
pub fn reference_length(
    mesh: &TriMesh,
    snapped: &Snapped,
    pair: &[String; 2],
    context: &str,
) -> Result<f64> {
    reference_lengths(mesh, snapped, pair, context)?
        .combined()
        .or_input(|| {
            format!(
                "{context}: reference pair {},{} not found among the landmarks (nor with L/R suffixes); choose another with --reference-pair",
                pair[0], pair[1]
            )
        })
}

/// The geodesic lengths of a reference pair on one specimen: the pair itself when both ids
/// are placed (`direct`; the sides are then not measured), else each side's (`sides[0]` L,
/// `sides[1]` R; an id without the suffix stands for both sides, e.g. 1 in (1, 7L)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReferenceLengths {
    /// The pair's own length, mm, when both ids are placed.
    pub direct: Option<f64>,
    /// L and R: the side-suffixed pair's length, mm, when both its landmarks are placed.
    pub sides: [Option<f64>; 2],
}

/// The sides of [`ReferenceLengths::sides`], in order.
pub const REFERENCE_SIDES: [&str; 2] = ["L", "R"];

impl ReferenceLengths {
    /// The reference length: `direct`, else the mean of the sides measured (None: nothing).
    pub fn combined(&self) -> Option<f64> {
        self.direct
            .or_else(|| Self::mean(self.sides.iter().flatten()))
    }

    fn mean<'a>(values: impl Iterator<Item = &'a f64>) -> Option<f64> {
        let (mut sum, mut n) = (0.0, 0usize);
        for v in values {
            sum += v;
            n += 1;
        }
        (n > 0).then(|| sum / n as f64)
    }

    /// The reference lengths of a pair of specimens (`self` the source, `other` the target)
    /// side for side, when neither has the pair's own length and they have different sides
    /// measured: each one's mean over the sides **both** have (a side one of them lacks is
    /// left out of both, so a one-sided jaw is compared like with like). None otherwise (no
    /// side in common, or the same sides: each one's [`combined`](Self::combined) length).
    pub fn side_for_side(&self, other: &ReferenceLengths) -> Option<(f64, f64)> {
        if self.direct.is_some() || other.direct.is_some() {
            return None;
        }
        let common: Vec<usize> = (0..2)
            .filter(|&k| self.sides[k].is_some() && other.sides[k].is_some())
            .collect();
        let same_sides = (0..2).all(|k| self.sides[k].is_some() == other.sides[k].is_some());
        if common.is_empty() || same_sides {
            return None;
        }
        let pick =
            |r: &ReferenceLengths| Self::mean(common.iter().filter_map(|&k| r.sides[k].as_ref()));
        pick(self).zip(pick(other))
    }
}

/// The geodesic (exact) [`ReferenceLengths`] of `pair` on `mesh` (nothing measured when
/// neither the pair nor a side of it is snapped: every field None).
pub fn reference_lengths(
    mesh: &TriMesh,
    snapped: &Snapped,
    pair: &[String; 2],
    context: &str,
) -> Result<ReferenceLengths> {
    let get = |id: &str| snapped.surface_point(id);
    let mut wanted = Vec::new();
    if let (Some(a), Some(b)) = (get(&pair[0]), get(&pair[1])) {
        wanted.push((None, a, b));
    } else {
        for (k, side) in REFERENCE_SIDES.iter().enumerate() {
            let ida = |id: &str| get(id).or_else(|| get(&format!("{id}{side}")));
            if let (Some(a), Some(b)) = (ida(&pair[0]), ida(&pair[1])) {
                wanted.push((Some(k), a, b));
            }
        }
    }
    let mut out = ReferenceLengths::default();
    if wanted.is_empty() {
        return Ok(out);
    }
    let solver = ExactSolver::new(mesh);
    for (side, a, b) in &wanted {
        let d = solver
            .distance(a, b)
            .with_context(|| format!("{context}: geodesic reference length"))?;
        match side {
            None => out.direct = Some(d),
            Some(k) => out.sides[*k] = Some(d),
        }
    }
    Ok(out)
}

/// Straight-line length of `pair` in `set`: the pair itself when both ids are placed, else
/// the mean over the sides L and R of the side-suffixed ids (as [`reference_length`]).
pub fn chord_length(set: &LandmarkSet, pair: &[String; 2]) -> Option<f64> {
    if let (Some(a), Some(b)) = (set.position(&pair[0]), set.position(&pair[1])) {
        return Some((a - b).norm());
    }
    let mut lengths = Vec::new();
    for side in ["L", "R"] {
        let get = |id: &str| {
            set.position(id)
                .or_else(|| set.position(&format!("{id}{side}")))
        };
        if let (Some(a), Some(b)) = (get(&pair[0]), get(&pair[1])) {
            lengths.push((a - b).norm());
        }
    }
    (!lengths.is_empty()).then(|| lengths.iter().sum::<f64>() / lengths.len() as f64)
}

/// Everything needed to scale one mesh onto a target.
#[derive(Debug, Clone, Copy)]
pub struct ScaleJob<'a> {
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
    /// Partial landmark sets allowed (growth: a side whose masseter pair is absent is left out).
    pub partial: bool,
}

/// The library's scaling method for `method` with the job's parameters (the growth factor
/// s = R_target / R_source from the job's reference lengths). `Unscaled` has none: an error.
pub fn scaling_method(job: &ScaleJob<'_>, method: ScaleMethod) -> Result<ScalingMethod> {
    Ok(match method {
        ScaleMethod::Unscaled => {
            return Err(PipelineError::input(
                "unscaled is the identity, not a scaling method",
            ))
        }
        ScaleMethod::Uniform => ScalingMethod::Uniform {
            source_reference: job
                .source_reference
                .or_input(|| "uniform scaling needs the source reference length".into())?,
        },
        ScaleMethod::Growth => {
            let r0 = job
                .source_reference
                .or_input(|| "growth scaling needs the source reference length (the reference pair's geodesic length)".into())?;
            let r1 = job.target_reference.or_input(|| {
                "growth scaling needs the target reference length: --reference-length MM, or --target-mesh with --target-landmarks".into()
            })?;
            if !(r0 > 0.0 && r0.is_finite() && r1 > 0.0 && r1.is_finite()) {
                return Err(PipelineError::input(format!(
                    "growth scaling: reference lengths must be finite and > 0 (source {r0} mm, target {r1} mm)"
                )));
            }
            ScalingMethod::Growth(GrowthOptions {
                partial: job.partial,
                ..GrowthOptions::paper(r1 / r0)
            })
        }
        ScaleMethod::GrowthTwoFactor => ScalingMethod::Growth(GrowthOptions {
            third: job.third,
            partial: job.partial,
            ..GrowthOptions::default()
        }),
        ScaleMethod::Similarity => ScalingMethod::Similarity,
        ScaleMethod::Affine => ScalingMethod::Affine,
        ScaleMethod::Tps => ScalingMethod::Tps {
            lambda: job.tps_lambda,
        },
    })
}

/// Runs one scaling method (`Unscaled`: the identity).
pub fn scale_with(job: &ScaleJob<'_>, method: ScaleMethod) -> Result<gnathos_fit::Scaled> {
    if method == ScaleMethod::Unscaled {
        return Ok(gnathos_fit::Scaled {
            mesh: job.mesh.clone(),
            landmarks: job.source.set.clone(),
            warp: Warp::Linear(Transform::identity()),
        });
    }
    let m = scaling_method(job, method)?;
    let target = ScalingTarget {
        landmarks: job.target,
        reference_length: job.target_reference,
    };
    Ok(scale_mesh(job.mesh, &job.source.set, &target, &m)?)
}

/// Root mean square distance between equally-named placed landmarks of two sets (None if none).
pub fn landmark_rms(a: &LandmarkSet, b: &LandmarkSet) -> Option<f64> {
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

/// A landmark, pair or direction a scaling could not use because a set lacks a landmark
/// (listed in `--json` as `left_out`; refused unless `--allow-missing`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct LeftOut {
    /// What was left out: `landmark 7R`, `reference pair (1, 7R)`, `masseter side 7L→13L`.
    pub what: String,
    /// Why: which landmark is not placed in which set.
    pub reason: String,
}

impl LeftOut {
    /// `{what}: {reason}`.
    pub fn describe(&self) -> String {
        format!("{}: {}", self.what, self.reason)
    }
}

/// What `method` leaves out of scaling `source` onto `target` because one set lacks a
/// landmark the other has or the method needs: for the correspondence fits (similarity,
/// affine, tps, growth-two-factor) every landmark placed in one set only; for uniform and
/// growth each side of the reference `pair` whose landmarks are not both placed (the
/// reference length is then the other side's); for growth each masseter side (7→13) not
/// placed in the source (or, two-factor, in the target; the paper's growth lists a target
/// side too, as `target masseter side`, when it measures the width across the target's growth
/// plane), and the bigonial width 7L–7R of the paper's growth when a set lacks it (the third
/// factor then falls back to s). Empty for complete sets.
pub fn left_out(
    method: ScaleMethod,
    source: &LandmarkSet,
    target: Option<&LandmarkSet>,
    pair: &[String; 2],
) -> Vec<LeftOut> {
    let mut out = Vec::new();
    let placed = |set: &LandmarkSet, id: &str| set.position(id).is_some();
    let not_placed = |id: &str, which: &str| format!("{id} is not placed in the {which} landmarks");
    let correspondence = matches!(
        method,
        ScaleMethod::Similarity
            | ScaleMethod::Affine
            | ScaleMethod::Tps
            | ScaleMethod::GrowthTwoFactor
    );
    if let (true, Some(t)) = (correspondence, target) {
        for l in source.landmarks.iter().filter(|l| l.position.is_some()) {
            if !placed(t, &l.id) {
                out.push(LeftOut {
                    what: format!("landmark {}", l.id),
                    reason: not_placed(&l.id, "target"),
                });
            }
        }
        for l in t.landmarks.iter().filter(|l| l.position.is_some()) {
            if !placed(source, &l.id) {
                out.push(LeftOut {
                    what: format!("landmark {}", l.id),
                    reason: not_placed(&l.id, "source"),
                });
            }
        }
    }
    let sets: Vec<(&LandmarkSet, &str)> = std::iter::once((source, "source"))
        .chain(target.map(|t| (t, "target")))
        .collect();
    if method.needs_reference() {
        let direct = sets
            .iter()
            .all(|(s, _)| placed(s, &pair[0]) && placed(s, &pair[1]));
        if !direct {
            for side in ["L", "R"] {
                let id = |base: &str, set: &LandmarkSet| {
                    if placed(set, base) {
                        base.to_string()
                    } else {
                        format!("{base}{side}")
                    }
                };
                for (set, which) in &sets {
                    let (a, b) = (id(&pair[0], set), id(&pair[1], set));
                    let lacking: Vec<&String> =
                        [&a, &b].into_iter().filter(|i| !placed(set, i)).collect();
                    if let Some(first) = lacking.first() {
                        out.push(LeftOut {
                            what: format!("reference pair ({a}, {b})"),
                            reason: not_placed(first, which),
                        });
                    }
                }
            }
        }
    }
    if method == ScaleMethod::Growth && target.is_some() {
        let (a, b) = GrowthOptions::paper(1.0).width;
        for (set, which) in &sets {
            if let Some(id) = [&a, &b].into_iter().find(|i| !placed(set, i)) {
                out.push(LeftOut {
                    what: format!("bigonial width {a}–{b}"),
                    reason: format!(
                        "{} (the factor across the growth plane falls back to s)",
                        not_placed(id, which)
                    ),
                });
            }
        }
    }
    if matches!(method, ScaleMethod::Growth | ScaleMethod::GrowthTwoFactor) {
        let o = GrowthOptions::default();
        let growth_sets = if method == ScaleMethod::Growth {
            &sets[..1]
        } else {
            &sets[..]
        };
        for side in &o.sides {
            let (a, b) = (
                format!("{}{side}", o.masseter.0),
                format!("{}{side}", o.masseter.1),
            );
            for (set, which) in growth_sets {
                if let Some(id) = [&a, &b].into_iter().find(|i| !placed(set, i)) {
                    out.push(LeftOut {
                        what: format!("masseter side {a}→{b}"),
                        reason: not_placed(id, which),
                    });
                }
            }
            // The paper's growth measures the target's bigonial width across the target's
            // own growth plane, which then has only the other side's masseter direction.
            if let (ScaleMethod::Growth, Some(t)) = (method, target) {
                let width = GrowthOptions::paper(1.0).width;
                let width_placed = placed(t, &width.0) && placed(t, &width.1);
                if let Some(id) = [&a, &b].into_iter().find(|i| !placed(t, i)) {
                    if width_placed {
                        out.push(LeftOut {
                            what: format!("target masseter side {a}→{b}"),
                            reason: format!(
                                "{} (the target's growth-plane normal, across which the bigonial width is measured, uses the other side)",
                                not_placed(id, "target")
                            ),
                        });
                    }
                }
            }
        }
    }
    out
}

/// What `gnathos scale` does.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaleOptions {
    /// Source mesh.
    pub source_mesh: PathBuf,
    /// Landmarks of the source mesh.
    pub source_landmarks: PathBuf,
    /// Scaling method.
    pub method: ScaleMethod,
    /// Target landmarks.
    pub target_landmarks: Option<PathBuf>,
    /// Target mesh (geodesic target reference lengths; its landmarks are snapped onto it).
    pub target_mesh: Option<PathBuf>,
    /// Target reference length, mm (uniform, growth; overrides the one measured on the target mesh).
    pub reference_length: Option<f64>,
    /// Output mesh.
    pub output: PathBuf,
    /// Write the transform here.
    pub transform: Option<PathBuf>,
    /// Write the scaled source landmarks here.
    pub output_landmarks: Option<PathBuf>,
    /// Reference pair for uniform and growth scaling.
    pub reference_pair: [String; 2],
    /// Third growth direction rule.
    pub growth_third: ThirdDirection,
    /// TPS regularisation (0 = interpolating).
    pub tps_lambda: f64,
    /// Which set of the source landmark file, and how a file without ids is named.
    pub source_choice: FileChoice,
    /// The same for the target landmark file.
    pub target_choice: FileChoice,
    /// Scale with partial sets (`--allow-missing`): what a set lacks is left out and listed
    /// ([`left_out`]); without it any such gap is an error listing every one.
    pub allow_missing: bool,
}

/// What `gnathos scale --json` prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScaleReport {
    /// Method name.
    pub method: &'static str,
    /// Source mesh.
    pub source_mesh: String,
    /// Output mesh.
    pub output: String,
    /// Transform file written.
    pub transform_file: Option<String>,
    /// Vertices of the output.
    pub vertices: usize,
    /// Faces of the output.
    pub faces: usize,
    /// Uniform scale factor, when the map has one.
    pub scale: Option<f64>,
    /// Reference pair (uniform).
    pub reference_pair: Option<[String; 2]>,
    /// Source reference length, mm.
    pub source_reference: Option<f64>,
    /// Target reference length, mm.
    pub target_reference: Option<f64>,
    /// Growth factors and directions (growth).
    pub growth: Option<gnathos_fit::GrowthReport>,
    /// RMS distance scaled source landmarks → target landmarks, mm (0 for tps with λ = 0).
    pub landmark_rms: Option<f64>,
    /// Largest snapping offset of the source landmarks, mm.
    pub source_snap_max_offset: f64,
    /// Landmarks, reference-pair sides and masseter sides left out because a set lacks a
    /// landmark (only with `--allow-missing`; empty for complete sets).
    pub left_out: Vec<LeftOut>,
    /// The transform (4×4 or TPS coefficients) as JSON.
    pub transform: serde_json::Value,
    /// Lines for the user (warnings).
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// A scaling whose inputs are already in memory (the Python package's `scale`; [`scale`]
/// reads the files and calls [`scale_loaded`]).
#[derive(Debug, Clone, Copy)]
pub struct ScaleInputs<'a> {
    /// Source mesh.
    pub mesh: &'a TriMesh,
    /// Source landmarks (snapped onto `mesh` here).
    pub source_landmarks: &'a LandmarkSet,
    /// Target landmarks (needed by every method but uniform and unscaled).
    pub target_landmarks: Option<&'a LandmarkSet>,
    /// Target mesh: its landmarks are snapped onto it, and uniform/growth scaling measure the
    /// target reference length on it.
    pub target_mesh: Option<&'a TriMesh>,
    /// Scaling method.
    pub method: ScaleMethod,
    /// Target reference length, mm (uniform, growth; overrides the one measured on the target mesh).
    pub reference_length: Option<f64>,
    /// Reference pair for uniform and growth scaling.
    pub reference_pair: &'a [String; 2],
    /// Third growth direction rule.
    pub growth_third: ThirdDirection,
    /// TPS regularisation (0 = interpolating).
    pub tps_lambda: f64,
    /// Scale with what both sets have; what is left out is listed ([`left_out`]). Without it
    /// any such gap is an error listing every one.
    pub allow_missing: bool,
}

/// The result of [`scale_loaded`]: the scaled mesh and landmarks, and the figures of
/// [`ScaleReport`] (same keys, without the file names).
#[derive(Debug, Clone, Serialize)]
pub struct ScaleOutcome {
    /// The scaled mesh, landmarks and warp.
    #[serde(skip)]
    pub scaled: gnathos_fit::Scaled,
    /// Method name.
    pub method: &'static str,
    /// Vertices of the output.
    pub vertices: usize,
    /// Faces of the output.
    pub faces: usize,
    /// Uniform scale factor, when the map has one.
    pub scale: Option<f64>,
    /// Reference pair (uniform).
    pub reference_pair: Option<[String; 2]>,
    /// Source reference length, mm.
    pub source_reference: Option<f64>,
    /// Target reference length, mm.
    pub target_reference: Option<f64>,
    /// Growth factors and directions (growth).
    pub growth: Option<gnathos_fit::GrowthReport>,
    /// RMS distance scaled source landmarks → target landmarks, mm (0 for tps with λ = 0).
    pub landmark_rms: Option<f64>,
    /// Largest snapping offset of the source landmarks, mm.
    pub source_snap_max_offset: f64,
    /// What the method could not use ([`left_out`]; empty unless `allow_missing`).
    pub left_out: Vec<LeftOut>,
    /// The transform (4×4 or TPS coefficients) as JSON.
    pub transform: serde_json::Value,
    /// Lines for the user (warnings).
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// Snaps the landmarks, measures reference lengths (uniform) and scales.
pub fn scale_loaded(inputs: &ScaleInputs<'_>) -> Result<ScaleOutcome> {
    let mut notes = Vec::new();
    let mesh = inputs.mesh;
    let source = snap(mesh, inputs.source_landmarks, "--source-landmarks")?;
    notes.extend(source.warning_notes("--source-landmarks"));
    let mut target = inputs.target_landmarks.cloned();
    let mut target_snapped = None;
    if let (Some(tm), Some(t)) = (inputs.target_mesh, &target) {
        let s = snap(tm, t, "--target-landmarks")?;
        notes.extend(s.warning_notes("--target-landmarks"));
        target = Some(s.set.clone());
        target_snapped = Some(s);
    } else if inputs.target_mesh.is_some() {
        return Err(PipelineError::input(
            "--target-mesh needs --target-landmarks (the landmarks on that mesh)",
        ));
    }
    let pair = inputs.reference_pair;
    let left = left_out(inputs.method, &source.set, target.as_ref(), pair);
    if !left.is_empty() {
        if !inputs.allow_missing {
            let lines: Vec<String> = left.iter().map(LeftOut::describe).collect();
            return Err(PipelineError::input(format!(
                "{} scaling: the landmark sets do not match ({} gap(s)):\n  - {}\npass --allow-missing to scale with what both sets have (everything left out is listed)",
                inputs.method.name(),
                left.len(),
                lines.join("\n  - ")
            )));
        }
        for l in &left {
            notes.push(format!(
                "warning: left out (--allow-missing): {}",
                l.describe()
            ));
        }
    }
    let (mut source_reference, mut target_reference) = (None, None);
    if inputs.method.needs_reference() {
        source_reference = Some(reference_length(mesh, &source, pair, "source mesh")?);
        target_reference = match (inputs.reference_length, inputs.target_mesh, &target_snapped) {
            (Some(r), _, _) => Some(r),
            (None, Some(tm), Some(ts)) => Some(reference_length(tm, ts, pair, "target mesh")?),
            (None, None, _) if inputs.method == ScaleMethod::Growth && target.is_some() => {
                // Landmark coordinates alone (e.g. palpated): no surface to measure a geodesic
                // on, so the relative factor is the ratio of the pair's straight-line lengths.
                let t = target.as_ref().or_input(|| "target landmarks".into())?;
                let (Some(c0), Some(c1)) = (chord_length(&source.set, pair), chord_length(t, pair)) else {
                    return Err(PipelineError::input(format!(
                        "growth scaling: reference pair {},{} is not placed in both landmark sets (nor with L/R suffixes); give --reference-length MM or --target-mesh",
                        pair[0], pair[1]
                    )));
                };
                notes.push(format!(
                    "growth: no --target-mesh, so the relative factor is the ratio of the straight-line lengths of pair {},{} ({c1:.3} / {c0:.3} mm), not of geodesic lengths",
                    pair[0], pair[1]
                ));
                source_reference = Some(c0);
                Some(c1)
            }
            _ => return Err(PipelineError::input(format!(
                "{} scaling needs a target reference length: give --reference-length MM, or --target-mesh with --target-landmarks to measure it",
                inputs.method.name()
            ))),
        };
    } else if target.is_none() && inputs.method != ScaleMethod::Unscaled {
        return Err(PipelineError::input(format!(
            "{} scaling needs --target-landmarks (use --method uniform with --reference-length for a length alone)",
            inputs.method.name()
        )));
    }
    let job = ScaleJob {
        mesh,
        source: &source,
        target: target.as_ref(),
        source_reference,
        target_reference,
        third: inputs.growth_third,
        tps_lambda: inputs.tps_lambda,
        partial: inputs.allow_missing,
    };
    let scaled = scale_with(&job, inputs.method)?;
    let (scale, growth) = match &scaled.warp {
        Warp::Linear(t) => (t.scale, t.growth.clone()),
        Warp::Tps(_) => (None, None),
    };
    let landmark_rms = match (inputs.method, &target) {
        (ScaleMethod::Similarity | ScaleMethod::Affine | ScaleMethod::Tps, Some(t)) => {
            landmark_rms(&scaled.landmarks, t)
        }
        _ => None,
    };
    let transform =
        serde_json::from_str(&scaled.warp.to_json_string()).unwrap_or(serde_json::Value::Null);
    Ok(ScaleOutcome {
        method: inputs.method.name(),
        vertices: scaled.mesh.vertex_count(),
        faces: scaled.mesh.face_count(),
        scale,
        reference_pair: inputs.method.needs_reference().then(|| pair.clone()),
        source_reference,
        target_reference,
        growth,
        landmark_rms,
        source_snap_max_offset: source.max_offset,
        left_out: left,
        transform,
        scaled,
        notes,
    })
}

/// Reads the inputs, scales, writes the outputs.
pub fn scale(options: &ScaleOptions) -> Result<ScaleReport> {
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
    let target = match &options.target_landmarks {
        Some(p) => {
            let t = load_chosen(
                p,
                target_mesh.as_ref(),
                Some("--target-landmarks"),
                &options.target_choice,
                None,
            )?;
            notes.extend(t.notes);
            Some(t.set)
        }
        None => None,
    };
    let outcome = scale_loaded(&ScaleInputs {
        mesh: &mesh,
        source_landmarks: &src.set,
        target_landmarks: target.as_ref(),
        target_mesh: target_mesh.as_ref(),
        method: options.method,
        reference_length: options.reference_length,
        reference_pair: &options.reference_pair,
        growth_third: options.growth_third,
        tps_lambda: options.tps_lambda,
        allow_missing: options.allow_missing,
    })?;
    notes.extend(outcome.notes);
    let scaled = &outcome.scaled;
    crate::stdio::write_mesh(
        &options.output,
        &scaled.mesh,
        &gnathos_io::WriteOptions::default(),
    )?;
    if let Some(t) = &options.transform {
        let text = scaled.warp.to_json_string();
        crate::stdio::write_bytes(t, text.as_bytes())?;
    }
    if let Some(p) = &options.output_landmarks {
        write_landmark_set(p, &scaled.landmarks)?;
    }
    Ok(ScaleReport {
        method: outcome.method,
        source_mesh: options.source_mesh.display().to_string(),
        output: options.output.display().to_string(),
        transform_file: options.transform.as_ref().map(|p| p.display().to_string()),
        vertices: outcome.vertices,
        faces: outcome.faces,
        scale: outcome.scale,
        reference_pair: outcome.reference_pair,
        source_reference: outcome.source_reference,
        target_reference: outcome.target_reference,
        growth: outcome.growth,
        landmark_rms: outcome.landmark_rms,
        source_snap_max_offset: outcome.source_snap_max_offset,
        left_out: outcome.left_out,
        transform: outcome.transform,
        notes,
    })
}
