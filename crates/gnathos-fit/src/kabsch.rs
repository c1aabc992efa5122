//! Kabsch: the least-squares rigid motion between corresponding points.
//!
//! Kabsch (1976), in the form of Umeyama (1991) without scale: with centred points
//! `s̃ᵢ`, `t̃ᵢ` and `H = Σ t̃ᵢ s̃ᵢᵀ = U Σ Vᵀ`, the rotation is `R = U S Vᵀ` where
//! `S = diag(1, 1, det(U)·det(V))` (the sign on the smallest singular value): the
//! *reflection guard*, so the result is always a proper rotation (det +1), never a mirror.

use gnathos_mesh::nalgebra::{Matrix3, Point3, Vector3};

use crate::error::{check_pairs, FitError};
use crate::transform::{Transform, TransformKind};

/// Centroid of a non-empty point list.
pub(crate) fn centroid(points: &[Point3<f64>]) -> Point3<f64> {
    let mut c = Vector3::zeros();
    for p in points {
        c += p.coords;
    }
    Point3::from(c / points.len().max(1) as f64)
}

/// Rotation (with reflection guard) and singular values from the cross-covariance
/// `H = Σ t̃ s̃ᵀ`. Returns `(R, tr(Σ·S), singular values)`.
pub(crate) fn rotation_from_cross_covariance(
    h: &Matrix3<f64>,
) -> (Matrix3<f64>, f64, Vector3<f64>) {
    let svd = h.svd(true, true);
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return (Matrix3::identity(), 0.0, Vector3::zeros());
    };
    let sv = svd.singular_values;
    let mut s = Vector3::new(1.0, 1.0, 1.0);
    if (u * v_t).determinant() < 0.0 {
        let imin = (0..3).min_by(|&a, &b| sv[a].total_cmp(&sv[b])).unwrap_or(2);
        s[imin] = -1.0;
    }
    let r = u * Matrix3::from_diagonal(&s) * v_t;
    let trace = sv.dot(&s);
    (r, trace, sv)
}

/// The rigid transform `target_from_source` minimising `Σ‖R sᵢ + t − tᵢ‖²`.
///
/// Needs at least 3 pairs, not all collinear (the rotation about the line would be free).
pub fn kabsch(source: &[Point3<f64>], target: &[Point3<f64>]) -> Result<Transform, FitError> {
    check_pairs("kabsch", source, target, 3)?;
    let cs = centroid(source);
    let ct = centroid(target);
    let mut h = Matrix3::zeros();
    let mut spread = 0.0;
    for (s, t) in source.iter().zip(target) {
        let ds = s - cs;
        h += (t - ct) * ds.transpose();
        spread += ds.norm_squared();
    }
    check_not_collinear("kabsch", source, &cs, spread)?;
    let (r, _, _) = rotation_from_cross_covariance(&h);
    let t = ct.coords - r * cs.coords;
    Ok(Transform::from_parts(TransformKind::Rigid, &r, &t))
}

/// Errors if the points are (numerically) collinear or coincident.
pub(crate) fn check_not_collinear(
    fit: &'static str,
    points: &[Point3<f64>],
    c: &Point3<f64>,
    spread: f64,
) -> Result<(), FitError> {
    if spread <= 0.0 || !spread.is_finite() {
        return Err(FitError::Degenerate {
            fit,
            what: "all coincident",
        });
    }
    let mut cov = Matrix3::zeros();
    for p in points {
        let d = p - c;
        cov += d * d.transpose();
    }
    let ev = cov.symmetric_eigenvalues();
    let mut e = [ev[0], ev[1], ev[2]];
    e.sort_by(f64::total_cmp);
    if e[1] <= 1e-12 * e[2] {
        return Err(FitError::Degenerate {
            fit,
            what: "collinear",
        });
    }
    Ok(())
}
