//! Scaling a source mandible to a target: uniform, growth (the paper's §4.3), similarity,
//! affine and thin-plate spline.
//!
//! | method | needs from the target | fixed point / pose |
//! |---|---|---|
//! | `uniform` | reference length (mm) | source landmark centroid; source pose kept |
//! | `growth` | landmarks, or the two factors | source landmark centroid; source pose kept |
//! | `similarity` | ≥ 3 landmarks | maps onto the target (Umeyama) |
//! | `affine` | ≥ 4 non-coplanar landmarks | maps onto the target (least squares) |
//! | `tps` | ≥ 4 non-coplanar landmarks | maps onto the target, landmark-exact |
//!
//! **Growth scaling.** The paper scales "on the directions of growth": one vertical along the
//! chin, one along the anterior masseter corner, 86° apart on its mandibles. Our directions
//! (defaults, all configurable in [`GrowthOptions`]):
//! - `d₁` (vertical chin) = unit(`1` − `3`): from infradentale down to menton;
//! - `d₂` (masseter corner) = unit of the mean of unit(`13X` − `7X`) over the sides X = L, R:
//!   from gonion along the paper's Figure-4 pair (7, 13), i.e. up the ramus along the
//!   anterior border of the masseter — change `masseter` to e.g. `("7", "<coronion id>")` if
//!   your scheme numbers the ramus landmarks differently;
//! - `d₃` = unit(`d₁ × d₂`), normal to both.
//!
//! `B = [d₁ d₂ d₃]` is non-orthogonal (the angle ∠(d₁, d₂) is reported); the linear map is
//! `A = B·diag(s₁, s₂, s₃)·B⁻¹`, applied about the source landmark centroid `c`:
//! `x ↦ c + A(x − c)`. So each `dₖ` is stretched by exactly `sₖ`. The factors are the
//! caller's (e.g. geodesic length ratios target/source) or, from landmarks, the Euclidean
//! length ratios `‖T₁ − T₃‖/‖S₁ − S₃‖` and the mean over sides of `‖T₁₃ − T₇‖/‖S₁₃ − S₇‖`.
//! The third factor follows [`ThirdDirection`].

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
    /// Euclidean length ratios target/source of the direction pairs (needs target landmarks).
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
}

impl Default for GrowthOptions {
    fn default() -> Self {
        Self {
            vertical: ("3".into(), "1".into()),
            masseter: ("7".into(), "13".into()),
            sides: vec!["L".into(), "R".into()],
            factors: GrowthFactors::FromLandmarks,
            third: ThirdDirection::GeometricMean,
        }
    }
}

/// The scaling method and its parameters.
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

fn direction(
    set: &LandmarkSet,
    which: &'static str,
    from: &str,
    to: &str,
) -> Result<Vector3<f64>, ScalingError> {
    let (Some(a), Some(b)) = (set.position(from), set.position(to)) else {
        let ids: Vec<String> = [from, to]
            .iter()
            .filter(|id| set.position(id).is_none())
            .map(|s| s.to_string())
            .collect();
        let (source_ids, target_ids) = if which == "source" {
            (ids, Vec::new())
        } else {
            (Vec::new(), ids)
        };
        return Err(CorrespondenceError::Missing {
            source_ids,
            target_ids,
        }
        .into());
    };
    Ok(b - a)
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

/// The paper's growth scaling (module docs); `target` is needed only for
/// [`GrowthFactors::FromLandmarks`].
pub fn growth_scaling(
    source: &LandmarkSet,
    target: Option<&LandmarkSet>,
    options: &GrowthOptions,
) -> Result<Transform, ScalingError> {
    let (vf, vt) = (&options.vertical.0, &options.vertical.1);
    let v = direction(source, "source", vf, vt)?;
    if v.norm() == 0.0 {
        return Err(ScalingError::DegenerateDirections(format!(
            "source landmarks {vf} and {vt} coincide"
        )));
    }
    let d1 = v.normalize();
    let sides = side_ids(options);
    let mut m = Vector3::zeros();
    let mut source_lengths = Vec::new();
    for (a, b) in &sides {
        let w = direction(source, "source", a, b)?;
        if w.norm() == 0.0 {
            return Err(ScalingError::DegenerateDirections(format!(
                "source landmarks {a} and {b} coincide"
            )));
        }
        source_lengths.push(w.norm());
        m += w.normalize();
    }
    let d3raw = d1.cross(&m);
    if m.norm() < 1e-12 || d3raw.norm() < 1e-9 * m.norm() {
        return Err(ScalingError::DegenerateDirections(
            "the masseter direction is zero or parallel to the vertical chin direction".into(),
        ));
    }
    let d2 = m.normalize();
    let d3 = d3raw.normalize();
    let (s1, s2) = match options.factors {
        GrowthFactors::Given { vertical, masseter } => (
            positive("vertical growth factor", vertical)?,
            positive("masseter growth factor", masseter)?,
        ),
        GrowthFactors::FromLandmarks => {
            let Some(t) = target else {
                return Err(ScalingError::MissingInput {
                    method: "growth",
                    what: "target landmarks (or GrowthFactors::Given)",
                });
            };
            let s1 = direction(t, "target", vf, vt)?.norm() / v.norm();
            let mut s2 = 0.0;
            for ((a, b), ls) in sides.iter().zip(&source_lengths) {
                s2 += direction(t, "target", a, b)?.norm() / ls;
            }
            (
                positive("vertical growth factor", s1)?,
                positive("masseter growth factor", s2 / sides.len() as f64)?,
            )
        }
    };
    let s3 = match options.third {
        ThirdDirection::GeometricMean => (s1 * s2).sqrt(),
        ThirdDirection::Uniform(s) => positive("third-direction factor", s)?,
        ThirdDirection::One => 1.0,
    };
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
    for (x, y) in sides {
        ids.push(x);
        ids.push(y);
    }
    t.source_landmarks = Some(ids);
    t.growth = Some(GrowthInfo {
        directions: [d1.into(), d2.into(), d3.into()],
        factors: [s1, s2, s3],
        angle_deg: d1.dot(&d2).clamp(-1.0, 1.0).acos().to_degrees(),
        centre: c.into(),
    });
    Ok(t)
}

/// Scales `mesh` (with its landmarks `source`) to `target` by `method` (module docs).
pub fn scale_mesh(
    mesh: &TriMesh,
    source: &LandmarkSet,
    target: &ScalingTarget<'_>,
    method: &ScalingMethod,
) -> Result<Scaled, ScalingError> {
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
    Ok(Scaled {
        mesh: warp.apply_to_mesh(mesh)?,
        landmarks: warp.apply_landmarks(source),
        warp,
    })
}
