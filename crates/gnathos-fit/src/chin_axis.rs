//! The paper's registration protocol (§5, step 4).
//!
//! 1. Put the chin landmarks in coincidence: the rigid (Kabsch) fit of the source's
//!    `1, 2, 3` onto the target's.
//! 2. Rotate about the **vertical chin axis** by the angle that minimises the summed squared
//!    distances of `7L` and `7R` (gonion) to their targets.
//!
//! *Chin axis* (our definition): the line through the **target's** landmark `1` (menton) and
//! landmark `3` (infradentale), directed from 1 to 3 — the vertical line of the symphysis on
//! the fixed mandible, about which the moving one is turned, as in Geomagic.
//!
//! ```text
//!        3  infradentale        rotation about the line 1→3:
//!        |                       θ* = atan2(Σ (a × uᵢ)·vᵢ, Σ uᵢ·vᵢ)
//!    2 ( |   pogonion            uᵢ, vᵢ = moving / target gonion, relative to the axis
//!        |                       and projected onto the plane normal to it
//!        1  menton
//! ```
//!
//! Closed form: rotating `u` by θ about unit `a` gives `cosθ u⊥ + sinθ a×u⊥ + (u·a)a`; the
//! summed squared distance is `const − 2(A cosθ + B sinθ)` with `A = Σ u⊥·v⊥`,
//! `B = Σ (a×u⊥)·v⊥`, minimised at `θ = atan2(B, A)`.

use gnathos_mesh::nalgebra::{Point3, Vector3};
use gnathos_mesh::LandmarkSet;

use crate::correspondence::{correspondences, landmark_errors, LandmarkErrors};
use crate::error::FitError;
use crate::kabsch::kabsch;
use crate::transform::Transform;

/// Landmark ids used by the protocol.
#[derive(Debug, Clone, PartialEq)]
pub struct ChinAxisOptions {
    /// Landmarks put in coincidence first (default `1, 2, 3`).
    pub chin: Vec<String>,
    /// Axis from this landmark … (default `1`, menton).
    pub axis_from: String,
    /// … to this one (default `3`, infradentale).
    pub axis_to: String,
    /// Landmarks whose distances the rotation minimises (default `7L, 7R`).
    pub rotate_on: Vec<String>,
}

impl Default for ChinAxisOptions {
    fn default() -> Self {
        Self {
            chin: vec!["1".into(), "2".into(), "3".into()],
            axis_from: "1".into(),
            axis_to: "3".into(),
            rotate_on: vec!["7L".into(), "7R".into()],
        }
    }
}

/// Result of [`chin_axis_registration`].
#[derive(Debug, Clone, PartialEq)]
pub struct ChinAxisRegistration {
    /// The full rigid transform `target_from_source` (step 2 ∘ step 1).
    pub transform: Transform,
    /// Step 1 alone (chin landmarks in coincidence).
    pub chin_fit: Transform,
    /// The step-2 rotation angle about the chin axis, radians (right-hand about 1→3).
    pub angle: f64,
    /// Errors on the landmarks used (chin + rotation landmarks): FRE.
    pub fre: LandmarkErrors,
    /// Errors on every other common landmark: TRE.
    pub tre: LandmarkErrors,
}

/// The angle θ (radians) of the rotation about the line through `point` with direction
/// `axis` that best maps `moving` onto `fixed` in least squares (closed form, module docs).
/// Returns 0 when the projections carry no angular information.
pub fn rotation_angle_about_axis(
    point: &Point3<f64>,
    axis: &Vector3<f64>,
    moving: &[Point3<f64>],
    fixed: &[Point3<f64>],
) -> f64 {
    let n = axis.norm();
    if n == 0.0 || !n.is_finite() {
        return 0.0;
    }
    let a = axis / n;
    let (mut sa, mut sb) = (0.0, 0.0);
    for (m, f) in moving.iter().zip(fixed) {
        let u = m - point;
        let v = f - point;
        let u_perp = u - a * u.dot(&a);
        let v_perp = v - a * v.dot(&a);
        sa += u_perp.dot(&v_perp);
        sb += a.cross(&u_perp).dot(&v_perp);
    }
    if sa == 0.0 && sb == 0.0 {
        0.0
    } else {
        sb.atan2(sa)
    }
}

/// How far the chin landmarks (`options.chin`, three of them) are from collinear: 180° minus
/// the largest interior angle of their triangle, degrees (0 = on one line; an equilateral
/// triangle gives 120). Step 1 fixes the tilt about the line through them only through the
/// middle point's offset from it, so a small angle means the jaw's tilt is poorly fixed.
/// None when fewer than three are placed or two coincide.
pub fn chin_collinearity_deg(set: &LandmarkSet, options: &ChinAxisOptions) -> Option<f64> {
    let p: Vec<Point3<f64>> = options
        .chin
        .iter()
        .take(3)
        .map(|id| set.position(id))
        .collect::<Option<Vec<_>>>()?;
    if p.len() < 3 {
        return None;
    }
    let angle = |a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>| {
        let (u, v) = (b - a, c - a);
        let n = u.norm() * v.norm();
        (n > 0.0).then(|| (u.dot(&v) / n).clamp(-1.0, 1.0).acos().to_degrees())
    };
    let a = angle(&p[0], &p[1], &p[2])?;
    let b = angle(&p[1], &p[2], &p[0])?;
    let c = angle(&p[2], &p[0], &p[1])?;
    Some(180.0 - a.max(b).max(c))
}

/// Runs the paper's protocol (module docs) on two landmark sets.
pub fn chin_axis_registration(
    source: &LandmarkSet,
    target: &LandmarkSet,
    options: &ChinAxisOptions,
) -> Result<ChinAxisRegistration, FitError> {
    let chin: Vec<&str> = options.chin.iter().map(String::as_str).collect();
    let c = correspondences(source, target, Some(&chin), 3)?;
    let chin_fit = kabsch(&c.source, &c.target)?;
    let axis_ids = [options.axis_from.as_str(), options.axis_to.as_str()];
    let axis = correspondences(source, target, Some(&axis_ids), 2)?;
    let (o, e) = (axis.target[0], axis.target[1]);
    let dir = e - o;
    if dir.norm() == 0.0 {
        return Err(FitError::Degenerate {
            fit: "chin axis",
            what: "coincident at the two axis landmarks",
        });
    }
    let rot_ids: Vec<&str> = options.rotate_on.iter().map(String::as_str).collect();
    let r = correspondences(source, target, Some(&rot_ids), 1)?;
    let moving: Vec<Point3<f64>> = r.source.iter().map(|p| chin_fit.apply_point(p)).collect();
    let angle = rotation_angle_about_axis(&o, &dir, &moving, &r.target);
    let rotation = Transform::rotation_about_axis(&o, &dir, angle);
    let mut transform = rotation.compose(&chin_fit);
    let mut used: Vec<String> = options.chin.clone();
    for id in &options.rotate_on {
        if !used.contains(id) {
            used.push(id.clone());
        }
    }
    transform.source_landmarks = Some(used.clone());
    let (fre, tre) = landmark_errors(&transform, source, target, &used);
    Ok(ChinAxisRegistration {
        transform,
        chin_fit,
        angle,
        fre,
        tre,
    })
}
