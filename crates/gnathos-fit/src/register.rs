//! Landmark registration with error reports: fit on chosen landmarks, FRE on them, TRE on the rest.

use gnathos_mesh::LandmarkSet;

use crate::affine::fit_affine;
use crate::correspondence::{correspondences, landmark_errors, LandmarkErrors};
use crate::error::FitError;
use crate::kabsch::kabsch;
use crate::transform::Transform;
use crate::umeyama::umeyama;

/// Which closed-form fit to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LandmarkFit {
    /// Kabsch (rotation + translation).
    Rigid,
    /// Umeyama (scale + rotation + translation).
    Similarity,
    /// Least-squares affine.
    Affine,
}

/// A fitted transform with its fiducial and target registration errors.
#[derive(Debug, Clone, PartialEq)]
pub struct LandmarkRegistration {
    /// `target_from_source`; `source_landmarks` lists the fiducials.
    pub transform: Transform,
    /// Fiducial registration error: on the landmarks used by the fit.
    pub fre: LandmarkErrors,
    /// Target registration error: on every other landmark placed in both sets.
    pub tre: LandmarkErrors,
}

/// Fits `fit` on the landmarks `subset` (or all common ones) and reports FRE / TRE.
pub fn register_landmarks(
    source: &LandmarkSet,
    target: &LandmarkSet,
    subset: Option<&[&str]>,
    fit: LandmarkFit,
) -> Result<LandmarkRegistration, FitError> {
    let needed = if fit == LandmarkFit::Affine { 4 } else { 3 };
    let c = correspondences(source, target, subset, needed)?;
    let mut transform = match fit {
        LandmarkFit::Rigid => kabsch(&c.source, &c.target)?,
        LandmarkFit::Similarity => umeyama(&c.source, &c.target)?,
        LandmarkFit::Affine => fit_affine(&c.source, &c.target)?,
    };
    let (fre, tre) = landmark_errors(&transform, source, target, &c.ids);
    transform.source_landmarks = Some(c.ids);
    Ok(LandmarkRegistration {
        transform,
        fre,
        tre,
    })
}
