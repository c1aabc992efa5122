//! Errors shared by the landmark fits.

/// Why two landmark sets could not be paired.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CorrespondenceError {
    /// The two sets declare different coordinate frames.
    #[error("source landmarks are in {source_frame} but target landmarks in {target_frame}; convert one set (gnathos_mesh::Frame::convert) before fitting")]
    FrameMismatch {
        /// Source frame.
        source_frame: String,
        /// Target frame.
        target_frame: String,
    },
    /// The two sets declare different units.
    #[error("source landmarks are in {source_units} but target landmarks in {target_units}; convert to the same units before fitting")]
    UnitsMismatch {
        /// Source units.
        source_units: String,
        /// Target units.
        target_units: String,
    },
    /// Requested ids are missing (or have no position) in one or both sets.
    #[error("requested landmark(s) missing or unplaced: source [{}], target [{}]", source_ids.join(", "), target_ids.join(", "))]
    Missing {
        /// Ids missing from the source set.
        source_ids: Vec<String>,
        /// Ids missing from the target set.
        target_ids: Vec<String>,
    },
    /// Fewer common landmarks than the fit needs.
    #[error("only {found} landmark(s) are placed in both sets ({}); this fit needs at least {needed}", ids.join(", "))]
    TooFew {
        /// Common ids found.
        ids: Vec<String>,
        /// How many were found.
        found: usize,
        /// How many are needed.
        needed: usize,
    },
}

/// Why a closed-form point fit failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Source and target point lists differ in length.
    #[error("{source_count} source points but {target_count} target points; the fit needs corresponding pairs")]
    LengthMismatch {
        /// Number of source points.
        source_count: usize,
        /// Number of target points.
        target_count: usize,
    },
    /// Not enough points.
    #[error("{fit} needs at least {needed} point pairs, got {got}")]
    TooFewPoints {
        /// Name of the fit.
        fit: &'static str,
        /// Required number.
        needed: usize,
        /// Supplied number.
        got: usize,
    },
    /// The configuration does not determine the transform.
    #[error("{fit}: the source points are {what}, so the transform is not determined; use more, better spread landmarks")]
    Degenerate {
        /// Name of the fit.
        fit: &'static str,
        /// What is degenerate (e.g. `collinear`).
        what: &'static str,
    },
    /// A coordinate is NaN or infinite.
    #[error("{fit}: point pair {index} has a non-finite coordinate")]
    NonFinite {
        /// Name of the fit.
        fit: &'static str,
        /// Index of the pair.
        index: usize,
    },
    /// Landmark pairing failed.
    #[error(transparent)]
    Correspondence(#[from] CorrespondenceError),
}

pub(crate) fn check_pairs(
    fit: &'static str,
    source: &[gnathos_mesh::nalgebra::Point3<f64>],
    target: &[gnathos_mesh::nalgebra::Point3<f64>],
    needed: usize,
) -> Result<(), FitError> {
    if source.len() != target.len() {
        return Err(FitError::LengthMismatch {
            source_count: source.len(),
            target_count: target.len(),
        });
    }
    if source.len() < needed {
        return Err(FitError::TooFewPoints {
            fit,
            needed,
            got: source.len(),
        });
    }
    let finite = |p: &gnathos_mesh::nalgebra::Point3<f64>| p.iter().all(|v| v.is_finite());
    if let Some(index) = (0..source.len()).find(|&i| !finite(&source[i]) || !finite(&target[i])) {
        return Err(FitError::NonFinite { fit, index });
    }
    Ok(())
}
