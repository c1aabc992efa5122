//! Umeyama: the least-squares similarity (scale, rotation, translation) between points.
//!
//! Umeyama, *Least-squares estimation of transformation parameters between two point
//! patterns*, IEEE TPAMI 13(4), 1991, eqs. (40)–(42): with `H = Σ t̃ᵢ s̃ᵢᵀ = U Σ Vᵀ`,
//! `R = U S Vᵀ` (reflection guard `S`, see [`crate::kabsch`]), scale
//! `c = tr(Σ S) / Σ‖s̃ᵢ‖²` and `t = t̄ − c R s̄`.

use gnathos_mesh::nalgebra::{Matrix3, Point3};

use crate::error::{check_pairs, FitError};
use crate::kabsch::{centroid, check_not_collinear, rotation_from_cross_covariance};
use crate::transform::{Transform, TransformKind};

/// The similarity `target_from_source` minimising `Σ‖c R sᵢ + t − tᵢ‖²`; `scale` is set.
///
/// Needs at least 3 pairs, not all collinear.
pub fn umeyama(source: &[Point3<f64>], target: &[Point3<f64>]) -> Result<Transform, FitError> {
    check_pairs("umeyama", source, target, 3)?;
    let cs = centroid(source);
    let ct = centroid(target);
    let mut h = Matrix3::zeros();
    let mut spread = 0.0;
    for (s, t) in source.iter().zip(target) {
        let ds = s - cs;
        h += (t - ct) * ds.transpose();
        spread += ds.norm_squared();
    }
    check_not_collinear("umeyama", source, &cs, spread)?;
    let (r, trace, _) = rotation_from_cross_covariance(&h);
    let c = trace / spread;
    if !(c > 0.0 && c.is_finite()) {
        return Err(FitError::Degenerate {
            fit: "umeyama",
            what: "mapped to a single point",
        });
    }
    let t = ct.coords - c * r * cs.coords;
    let mut out = Transform::from_parts(TransformKind::Similarity, &(r * c), &t);
    out.scale = Some(c);
    Ok(out)
}
