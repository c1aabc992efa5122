//! Scaling a source mandible to a target: uniform, growth (the paper's §4.3), similarity,
//! affine and thin-plate spline.
//!
//! | method | needs from the target | fixed point / pose |
//! |---|---|---|
//! | `uniform` | reference length (mm) | source landmark centroid; source pose kept |
//! | `growth` | the relative factor (or landmarks, two-factor variant) | source landmark centroid; source pose kept |
//! | `similarity` | ≥ 3 landmarks | maps onto the target (Umeyama) |
//! | `affine` | ≥ 4 non-coplanar landmarks | maps onto the target (least squares) |
//! | `tps` | ≥ 4 non-coplanar landmarks | maps onto the target, landmark-exact |
//!
//! **Growth scaling.** The paper (§4.3) computes *one* relative factor `s`, the ratio of the
//! reference pair's surface lengths target/source, and scales "on the directions of growth":
//! one vertical along the chin, one along the anterior masseter corner, 86° apart on its
//! mandibles. Our directions (defaults, all configurable in [`GrowthOptions`]):
//! - `d₁` (vertical chin) = unit(`1` − `3`): from infradentale down to menton;
//! - `d₂` (masseter corner) = unit of the mean of unit(`13X` − `7X`) over the sides X = L, R:
//!   from gonion along the paper's Figure-4 pair (7, 13);
//! - `d₃` = `n` = unit(`d₁ × d₂`), the normal of the growth plane (transverse).
//!
//! `B = [d₁ d₂ d₃]` may be non-orthogonal (the angle ∠(d₁, d₂) is reported); the linear map
//! is `A = B·diag(s₁, s₂, s₃)·B⁻¹`, applied about the source landmark centroid `c`:
//! `x ↦ c + A(x − c)`, so each `dₖ` is stretched by exactly `sₖ`.
//!
//! - The paper's method ([`GrowthOptions::paper`], [`GrowthFactors::Relative`]):
//!   `s₁ = s₂ = s`, so on the growth plane the map is `s·I` whatever the angle between
//!   `d₁` and `d₂` (no shear), and `A = s(I − nnᵀ) + s₃ nnᵀ`. The paper does not say what
//!   happens across the plane; we scale the normal by the measured transverse width ratio
//!   ([`ThirdDirection::Width`]): by default the **bigonial** width `7L`–`7R`, each specimen's
//!   measured along its own growth-plane normal (`|(7L − 7R)·n|`), so that a pure growth map
//!   (followed by any rigid motion) is recovered exactly. Bigonial rather than bicondylar
//!   (`16L`–`16R`, selectable with [`GrowthOptions::width`]): gonion is already needed by the
//!   reference pair (1, 7) and by the chin-axis registration, so no further landmark is asked
//!   for; it is palpable on a living subject (the paper's use, a patient simulator); and it
//!   lies at the masseter corner the second growth direction starts from. When the width
//!   cannot be measured (no target landmarks, a width landmark not placed) `s₃` falls back to
//!   `√(s₁s₂)` = `s`, i.e. uniform scaling; [`GrowthInfo::third_rule`] says which was used.
//! - The two-factor variant ([`GrowthFactors::FromLandmarks`], the default of
//!   [`GrowthOptions::default`], `growth-two-factor` in the pipeline): the Euclidean length
//!   ratios `‖T₁ − T₃‖/‖S₁ − S₃‖` and the mean over sides of `‖T₁₃ − T₇‖/‖S₁₃ − S₇‖`, each
//!   along its own direction, and `s₃` by [`ThirdDirection`]. Marking noise on those short
//!   pairs makes it worse than uniform scaling (docs/validation.md).
//! - [`GrowthFactors::Given`]: any two factors.

use gnathos_mesh::nalgebra::{Matrix3, Point3, Vector3};
use gnathos_mesh::{LandmarkSet, TriMesh};

use crate::affine::fit_affine;
use crate::correspondence::correspondences;
use crate::error::{CorrespondenceError, FitError};
use crate::kabsch::centroid;
use crate::tps::{Tps, TpsError};
use crate::transform::{GrowthInfo, Transform, TransformError, TransformKind};
use crate::umeyama::umeyama;

/// The description of a growth map (directions, factors, angle, centre).
pub type GrowthReport = GrowthInfo;

/// Rule for the scale factor along the third growth direction `d₃ = d₁ × d₂`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ThirdDirection {
    /// The measured transverse width ratio target/source between [`GrowthOptions::width`],
    /// each along its own growth-plane normal; `√(s₁ s₂)` when it cannot be measured.
    Width,
    /// `s₃ = √(s₁ s₂)`.
    GeometricMean,
    /// A given factor, e.g. the uniform reference ratio `R_target / R_source`.
    Uniform(f64),
    /// `s₃ = 1` (no change across the mandible).
    One,
}

/// Where the per-direction factors come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GrowthFactors {
    /// The paper's: one relative factor `s` (e.g. the reference pair's geodesic length ratio
    /// target/source) along both growth directions.
    Relative(f64),
    /// Euclidean length ratios target/source of the direction pairs (needs target landmarks):
    /// the two-factor variant.
    FromLandmarks,
    /// Factors given by the caller (e.g. geodesic length ratios).
    Given {
        /// Factor along the vertical chin direction.
        vertical: f64,
        /// Factor along the masseter-corner direction.
        masseter: f64,
    },
}

/// Settings of the growth scaling (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct GrowthOptions {
    /// Vertical chin direction, from → to (default `3` → `1`).
    pub vertical: (String, String),
    /// Masseter-corner direction, from → to, before side suffixes (default `7` → `13`).
    pub masseter: (String, String),
    /// Side suffixes averaged for the masseter direction (default `L`, `R`; empty: no suffix).
    pub sides: Vec<String>,
    /// Factor source.
    pub factors: GrowthFactors,
    /// Third-direction rule.
    pub third: ThirdDirection,
    /// Transverse width pair for [`ThirdDirection::Width`] (default bigonial `7L`, `7R`;
    /// bicondylar: `16L`, `16R`).
    pub width: (String, String),
    /// Partial landmark sets: a side whose masseter pair is not placed is left out (at least
    /// one side is needed). Default false: every absent id is an error (all listed).
    pub partial: bool,
}

impl Default for GrowthOptions {
    /// The two-factor variant: factors from landmarks, `s₃ = √(s₁s₂)`.
    fn default() -> Self {
        Self {
            vertical: ("3".into(), "1".into()),
            masseter: ("7".into(), "13".into()),
            sides: vec!["L".into(), "R".into()],
            factors: GrowthFactors::FromLandmarks,
            third: ThirdDirection::GeometricMean,
            width: ("7L".into(), "7R".into()),
            partial: false,
        }
    }
}

impl GrowthOptions {
    /// The paper's growth scaling with relative factor `s` (module docs): `s` along both
    /// growth directions, the measured bigonial width ratio across them.
    pub fn paper(s: f64) -> Self {
        Self {
            factors: GrowthFactors::Relative(s),
            third: ThirdDirection::Width,
            ..Self::default()
        }
    }
}

/// The scaling method and its parameters.
// GrowthOptions (ids as Strings) makes `Growth` the largest variant; a method is built once
// per fit, so boxing it would only change the public shape for no measurable gain.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum ScalingMethod {
    /// `s = R_target / R_source` about the source landmark centroid; `source_reference` is
    /// R_source (mm, e.g. a geodesic 1–7 length), R_target comes from the [`ScalingTarget`].
    Uniform {
        /// Source reference length, mm.
        source_reference: f64,
    },
    /// The paper's growth scaling.
    Growth(GrowthOptions),
    /// Umeyama similarity over all common landmarks.
    Similarity,
    /// Least-squares affine over all common landmarks.
    Affine,
    /// Thin-plate spline through all common landmarks.
    Tps {
        /// Regularisation λ ≥ 0 (0 = interpolating).
        lambda: f64,
    },
}

/// What the source is scaled to.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ScalingTarget<'a> {
    /// Target landmarks (another mesh's, or palpated coordinates).
    pub landmarks: Option<&'a LandmarkSet>,
    /// Target reference length, mm (for `uniform`).
    pub reference_length: Option<f64>,
}

/// Why scaling failed.
#[derive(Debug, thiserror::Error)]
pub enum ScalingError {
    /// The method needs something the target does not provide.
    #[error("{method} scaling needs {what}")]
    MissingInput {
        /// Method name.
        method: &'static str,
        /// What is missing.
        what: &'static str,
    },
    /// A length or factor is not a finite positive number.
    #[error("{name} = {value} must be a finite number > 0")]
    BadValue {
        /// Name of the quantity.
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// Two growth directions are parallel or a direction pair has zero length.
    #[error("growth directions are degenerate: {0}")]
    DegenerateDirections(String),
    /// Landmark pairing failed.
    #[error(transparent)]
    Correspondence(#[from] CorrespondenceError),
    /// A landmark fit failed.
    #[error(transparent)]
    Fit(#[from] FitError),
    /// The TPS fit failed.
    #[error(transparent)]
    Tps(#[from] TpsError),
    /// Applying the transform failed.
    #[error(transparent)]
    Transform(#[from] TransformError),
}

/// A fitted warp: linear (4×4) or thin-plate spline.
#[derive(Debug, Clone, PartialEq)]
pub enum Warp {
    /// A 4×4 transform.
    Linear(Transform),
    /// TPS coefficients.
    Tps(Tps),
}

impl Warp {
    /// Maps a point.
    pub fn apply_point(&self, p: &Point3<f64>) -> Point3<f64> {
        match self {
            Warp::Linear(t) => t.apply_point(p),
            Warp::Tps(t) => t.apply_point(p),
        }
    }

    /// Maps a mesh (linear mirrors flip the winding, see [`Transform::apply_to_mesh`]).
    pub fn apply_to_mesh(&self, mesh: &TriMesh) -> Result<TriMesh, ScalingError> {
        Ok(match self {
            Warp::Linear(t) => t.apply_to_mesh(mesh)?,
            Warp::Tps(t) => t.apply_to_mesh(mesh)?,
        })
    }

    /// Maps every placed landmark.
    pub fn apply_landmarks(&self, set: &LandmarkSet) -> LandmarkSet {
        let mut out = set.clone();
        for l in &mut out.landmarks {
            l.position = l.position.map(|p| self.apply_point(&p));
        }
        out
    }

    /// JSON text: the 4×4 object, or the TPS coefficients.
    pub fn to_json_string(&self) -> String {
        match self {
            Warp::Linear(t) => t.to_json_string(),
            Warp::Tps(t) => t.to_json_string(),
        }
    }
}

/// The scaled mesh, its landmarks and the warp that produced them.
#[derive(Debug, Clone)]
pub struct Scaled {
    /// The warped source mesh.
    pub mesh: TriMesh,
    /// The warped source landmarks.
    pub landmarks: LandmarkSet,
    /// The warp (save it with [`Warp::to_json_string`]).
    pub warp: Warp,
}

fn positive(name: &'static str, value: f64) -> Result<f64, ScalingError> {
    if value > 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(ScalingError::BadValue { name, value })
    }
}

fn placed_centroid(set: &LandmarkSet, method: &'static str) -> Result<Point3<f64>, ScalingError> {
    let pts: Vec<Point3<f64>> = set.landmarks.iter().filter_map(|l| l.position).collect();
    if pts.is_empty() {
        return Err(ScalingError::MissingInput {
            method,
            what: "at least one placed source landmark (the scaling centre is their centroid)",
        });
    }
    Ok(centroid(&pts))
}

/// Uniform scaling by `target_reference / source_reference` about the centroid of the placed
/// source landmarks.
pub fn uniform_scaling(
    source: &LandmarkSet,
    source_reference: f64,
    target_reference: f64,
) -> Result<Transform, ScalingError> {
    let s = positive("target reference length", target_reference)?
        / positive("source reference length", source_reference)?;
    let c = placed_centroid(source, "uniform")?;
    let lin = Matrix3::identity() * s;
    let mut t = Transform::from_parts(
        TransformKind::Similarity,
        &lin,
        &(c.coords - lin * c.coords),
    );
    t.scale = Some(s);
    Ok(t)
}

fn side_ids(options: &GrowthOptions) -> Vec<(String, String)> {
    if options.sides.is_empty() {
        vec![options.masseter.clone()]
    } else {
        options
            .sides
            .iter()
            .map(|s| {
                (
                    format!("{}{s}", options.masseter.0),
                    format!("{}{s}", options.masseter.1),
                )
            })
            .collect()
    }
}

/// The growth plane of one landmark set: `d₁`, `d₂` (unit), the normal `n = unit(d₁ × d₂)`,
/// the unscaled vertical vector and the masseter vectors of the sides used.
struct GrowthFrame {
    d1: Vector3<f64>,
    d2: Vector3<f64>,
    normal: Vector3<f64>,
    vertical: Vector3<f64>,
    masseter: Vec<(usize, Vector3<f64>)>,
}

fn growth_frame(
    set: &LandmarkSet,
    options: &GrowthOptions,
    sides: &[(String, String)],
    use_sides: &[usize],
    which: &str,
) -> Result<GrowthFrame, ScalingError> {
    let (vf, vt) = (&options.vertical.0, &options.vertical.1);
    let pos = |id: &str| set.position(id);
    let (Some(a), Some(b)) = (pos(vf), pos(vt)) else {
        return Err(ScalingError::DegenerateDirections(format!(
            "{which} landmarks {vf}, {vt} not placed"
        )));
    };
    let vertical = b - a;
    if vertical.norm() == 0.0 {
        return Err(ScalingError::DegenerateDirections(format!(
            "{which} landmarks {vf} and {vt} coincide"
        )));
    }
    let d1 = vertical.normalize();
    let mut m = Vector3::zeros();
    let mut masseter = Vec::new();
    for &k in use_sides {
        let (x, y) = &sides[k];
        let (Some(p), Some(q)) = (pos(x), pos(y)) else {
            continue;
        };
        let w = q - p;
        if w.norm() == 0.0 {
            return Err(ScalingError::DegenerateDirections(format!(
                "{which} landmarks {x} and {y} coincide"
            )));
        }
        m += w.normalize();
        masseter.push((k, w));
    }
    let raw = d1.cross(&m);
    if masseter.is_empty() || m.norm() < 1e-12 || raw.norm() < 1e-9 * m.norm() {
        return Err(ScalingError::DegenerateDirections(format!(
            "the {which} masseter direction is zero or parallel to the vertical chin direction"
        )));
    }
    Ok(GrowthFrame {
        d1,
        d2: m.normalize(),
        normal: raw.normalize(),
        vertical,
        masseter,
    })
}

/// Every id the growth map needs from one set that the set does not place.
fn missing_ids<'a>(set: &LandmarkSet, ids: impl IntoIterator<Item = &'a String>) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for id in ids {
        if set.position(id).is_none() && !out.contains(id) {
            out.push(id.clone());
        }
    }
    out
}

/// The growth scaling (module docs); `target` is needed for [`GrowthFactors::FromLandmarks`]
/// and for a measured [`ThirdDirection::Width`].
///
/// Every landmark the map needs and a set lacks is listed in one
/// [`CorrespondenceError::Missing`] (source and target ids). With
/// [`GrowthOptions::partial`], a side whose masseter pair is incomplete is left out (at least
/// one side is still needed) and an unmeasurable width falls back as documented.
pub fn growth_scaling(
    source: &LandmarkSet,
    target: Option<&LandmarkSet>,
    options: &GrowthOptions,
) -> Result<Transform, ScalingError> {
    let (vf, vt) = (&options.vertical.0, &options.vertical.1);
    let sides = side_ids(options);
    let needs_target = matches!(options.factors, GrowthFactors::FromLandmarks);
    if needs_target && target.is_none() {
        return Err(ScalingError::MissingInput {
            method: "growth",
            what: "target landmarks (or given factors)",
        });
    }
    // Which sides can be used: complete in the source (and, for factors from landmarks, in
    // the target). Without `partial`, every side is required and every absent id is listed.
    let complete = |set: &LandmarkSet, k: usize| {
        set.position(&sides[k].0).is_some() && set.position(&sides[k].1).is_some()
    };
    let use_sides: Vec<usize> = (0..sides.len())
        .filter(|&k| {
            complete(source, k) && (!needs_target || target.is_some_and(|t| complete(t, k)))
        })
        .collect();
    let mut required: Vec<String> = vec![vf.clone(), vt.clone()];
    if !options.partial || use_sides.is_empty() {
        for (a, b) in &sides {
            required.push(a.clone());
            required.push(b.clone());
        }
    }
    let source_ids = missing_ids(source, &required);
    let target_ids = match (needs_target, target) {
        (true, Some(t)) => missing_ids(t, &required),
        _ => Vec::new(),
    };
    if !source_ids.is_empty() || !target_ids.is_empty() {
        return Err(CorrespondenceError::Missing {
            source_ids,
            target_ids,
        }
        .into());
    }
    let frame = growth_frame(source, options, &sides, &use_sides, "source")?;
    let (s1, s2) = match options.factors {
        GrowthFactors::Given { vertical, masseter } => (
            positive("vertical growth factor", vertical)?,
            positive("masseter growth factor", masseter)?,
        ),
        GrowthFactors::Relative(s) => {
            let s = positive("relative growth factor", s)?;
            (s, s)
        }
        GrowthFactors::FromLandmarks => {
            let t = target.ok_or(ScalingError::MissingInput {
                method: "growth",
                what: "target landmarks",
            })?;
            let tv = t.position(vt).zip(t.position(vf)).map(|(b, a)| b - a);
            let s1 = tv.map(|v| v.norm()).unwrap_or(f64::NAN) / frame.vertical.norm();
            let mut s2 = 0.0;
            for (k, w) in &frame.masseter {
                let (a, b) = &sides[*k];
                let tw = t.position(b).zip(t.position(a)).map(|(q, p)| q - p);
                s2 += tw.map(|v| v.norm()).unwrap_or(f64::NAN) / w.norm();
            }
            (
                positive("vertical growth factor", s1)?,
                positive("masseter growth factor", s2 / frame.masseter.len() as f64)?,
            )
        }
    };
    let (s3, third_rule) = match &options.third {
        ThirdDirection::GeometricMean => ((s1 * s2).sqrt(), "geometric mean √(s₁s₂)".to_string()),
        ThirdDirection::Uniform(s) => (
            positive("third-direction factor", *s)?,
            "given factor".to_string(),
        ),
        ThirdDirection::One => (1.0, "one (no transverse change)".to_string()),
        ThirdDirection::Width => match width_ratio(source, target, options, &sides, &frame) {
            Ok(w) => (
                positive("transverse width ratio", w)?,
                format!(
                    "width ratio {}–{} target/source along the growth-plane normal",
                    options.width.0, options.width.1
                ),
            ),
            Err(why) => (
                (s1 * s2).sqrt(),
                format!("fallback √(s₁s₂): the width cannot be measured ({why})"),
            ),
        },
    };
    let (d1, d2, d3) = (frame.d1, frame.d2, frame.normal);
    let b = Matrix3::from_columns(&[d1, d2, d3]);
    let Some(b_inv) = b.try_inverse() else {
        return Err(ScalingError::DegenerateDirections(
            "basis not invertible".into(),
        ));
    };
    let a = b * Matrix3::from_diagonal(&Vector3::new(s1, s2, s3)) * b_inv;
    let c = placed_centroid(source, "growth")?;
    let mut t = Transform::from_parts(TransformKind::Growth, &a, &(c.coords - a * c.coords));
    let mut ids = vec![vf.clone(), vt.clone()];
    for (k, _) in &frame.masseter {
        ids.push(sides[*k].0.clone());
        ids.push(sides[*k].1.clone());
    }
    if matches!(options.third, ThirdDirection::Width) && !third_rule.starts_with("fallback") {
        for id in [&options.width.0, &options.width.1] {
            if !ids.contains(id) {
                ids.push(id.clone());
            }
        }
    }
    t.source_landmarks = Some(ids);
    t.growth = Some(GrowthInfo {
        directions: [d1.into(), d2.into(), d3.into()],
        factors: [s1, s2, s3],
        angle_deg: d1.dot(&d2).clamp(-1.0, 1.0).acos().to_degrees(),
        centre: c.into(),
        third_rule: Some(third_rule),
    });
    Ok(t)
}

/// Target/source ratio of the transverse width between `options.width`, each measured along
/// its own set's growth-plane normal; `Err(why)` when it cannot be measured.
fn width_ratio(
    source: &LandmarkSet,
    target: Option<&LandmarkSet>,
    options: &GrowthOptions,
    sides: &[(String, String)],
    source_frame: &GrowthFrame,
) -> Result<f64, String> {
    let Some(t) = target else {
        return Err("no target landmarks".into());
    };
    let (a, b) = (&options.width.0, &options.width.1);
    let mut absent = Vec::new();
    for (set, name) in [(source, "source"), (t, "target")] {
        for id in [a, b] {
            if set.position(id).is_none() {
                absent.push(format!("{name} {id}"));
            }
        }
    }
    if !absent.is_empty() {
        return Err(format!("not placed: {}", absent.join(", ")));
    }
    let all: Vec<usize> = (0..sides.len()).collect();
    let target_frame =
        growth_frame(t, options, sides, &all, "target").map_err(|e| e.to_string())?;
    let width = |set: &LandmarkSet, n: &Vector3<f64>| {
        let (p, q) = (set.position(a), set.position(b));
        p.zip(q).map(|(p, q)| (p - q).dot(n).abs()).unwrap_or(0.0)
    };
    let ws = width(source, &source_frame.normal);
    let wt = width(t, &target_frame.normal);
    if ws <= 0.0 || !ws.is_finite() || !wt.is_finite() {
        return Err(format!("the source width {a}–{b} is zero along the normal"));
    }
    Ok(wt / ws)
}

/// Scales `mesh` (with its landmarks `source`) to `target` by `method` (module docs).
pub fn scale_mesh(
    mesh: &TriMesh,
    source: &LandmarkSet,
    target: &ScalingTarget<'_>,
    method: &ScalingMethod,
) -> Result<Scaled, ScalingError> {
    let warp = fit_warp(source, target, method)?;
    Ok(Scaled {
        mesh: warp.apply_to_mesh(mesh)?,
        landmarks: warp.apply_landmarks(source),
        warp,
    })
}

/// The warp of [`scale_mesh`] alone, from the landmarks (no mesh is touched: cheap enough to
/// refit many times, e.g. leaving one landmark out).
pub fn fit_warp(
    source: &LandmarkSet,
    target: &ScalingTarget<'_>,
    method: &ScalingMethod,
) -> Result<Warp, ScalingError> {
    let need_landmarks = |method: &'static str| {
        target.landmarks.ok_or(ScalingError::MissingInput {
            method,
            what: "target landmarks",
        })
    };
    let warp = match method {
        ScalingMethod::Uniform { source_reference } => {
            let r = target.reference_length.ok_or(ScalingError::MissingInput {
                method: "uniform",
                what: "a target reference length (mm)",
            })?;
            Warp::Linear(uniform_scaling(source, *source_reference, r)?)
        }
        ScalingMethod::Growth(options) => {
            Warp::Linear(growth_scaling(source, target.landmarks, options)?)
        }
        ScalingMethod::Similarity => {
            let c = correspondences(source, need_landmarks("similarity")?, None, 3)?;
            let mut t = umeyama(&c.source, &c.target)?;
            t.source_landmarks = Some(c.ids);
            Warp::Linear(t)
        }
        ScalingMethod::Affine => {
            let c = correspondences(source, need_landmarks("affine")?, None, 4)?;
            let mut t = fit_affine(&c.source, &c.target)?;
            t.source_landmarks = Some(c.ids);
            Warp::Linear(t)
        }
        ScalingMethod::Tps { lambda } => {
            let c = correspondences(source, need_landmarks("tps")?, None, 4)?;
            let mut t = Tps::fit(&c.source, &c.target, *lambda)?;
            t.ids = Some(c.ids);
            Warp::Tps(t)
        }
    };
    Ok(warp)
}
