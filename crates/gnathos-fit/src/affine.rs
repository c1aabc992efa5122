//! Least-squares affine fit between corresponding points.
//!
//! Minimises `Σ‖A sᵢ + t − tᵢ‖²` in closed form on centred points:
//! `A = (Σ t̃ᵢ s̃ᵢᵀ)(Σ s̃ᵢ s̃ᵢᵀ)⁻¹`, `t = t̄ − A s̄`. Needs ≥ 4 non-coplanar source points.
//! The result may be a mirror; check [`Transform::is_mirror`].

use gnathos_mesh::nalgebra::{Matrix3, Point3};

use crate::error::{check_pairs, FitError};
use crate::kabsch::centroid;
use crate::transform::{Transform, TransformKind};

/// The affine transform `target_from_source` in the least-squares sense.
pub fn fit_affine(source: &[Point3<f64>], target: &[Point3<f64>]) -> Result<Transform, FitError> {
    check_pairs("affine", source, target, 4)?;
    let cs = centroid(source);
    let ct = centroid(target);
    let mut h = Matrix3::zeros();
    let mut cov = Matrix3::zeros();
    for (s, t) in source.iter().zip(target) {
        let ds = s - cs;
        h += (t - ct) * ds.transpose();
        cov += ds * ds.transpose();
    }
    let ev = cov.symmetric_eigenvalues();
    let (lo, hi) = ev.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &e| {
        (lo.min(e), hi.max(e))
    });
    if hi.is_nan() || hi <= 0.0 || lo <= 1e-12 * hi {
        return Err(FitError::Degenerate {
            fit: "affine",
            what: "coplanar",
        });
    }
    let Some(inv) = cov.try_inverse() else {
        return Err(FitError::Degenerate {
            fit: "affine",
            what: "coplanar",
        });
    };
    let a = h * inv;
    let t = ct.coords - a * cs.coords;
    Ok(Transform::from_parts(TransformKind::Affine, &a, &t))
}
