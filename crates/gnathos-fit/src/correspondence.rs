//! Pairing landmark sets by id, and landmark error summaries (FRE, TRE).

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::LandmarkSet;
use serde::Serialize;

use crate::error::CorrespondenceError;
use crate::transform::Transform;

/// Landmarks present in both sets, in source order.
#[derive(Debug, Clone, PartialEq)]
pub struct Correspondence {
    /// Landmark ids.
    pub ids: Vec<String>,
    /// Source positions.
    pub source: Vec<Point3<f64>>,
    /// Target positions.
    pub target: Vec<Point3<f64>>,
}

/// Pairs `source` and `target` by id: the ids in `subset` (all must be placed in both), or,
/// with `subset = None`, every id placed in both (source order). Frames and units, when both
/// sets declare them, must agree. `needed` is the minimum number of pairs.
pub fn correspondences(
    source: &LandmarkSet,
    target: &LandmarkSet,
    subset: Option<&[&str]>,
    needed: usize,
) -> Result<Correspondence, CorrespondenceError> {
    if let (Some(a), Some(b)) = (source.frame, target.frame) {
        if a != b {
            return Err(CorrespondenceError::FrameMismatch {
                source_frame: a.to_string(),
                target_frame: b.to_string(),
            });
        }
    }
    if let (Some(a), Some(b)) = (source.units, target.units) {
        if a != b {
            return Err(CorrespondenceError::UnitsMismatch {
                source_units: a.to_string(),
                target_units: b.to_string(),
            });
        }
    }
    let ids: Vec<String> = match subset {
        Some(list) => {
            let missing = |set: &LandmarkSet| -> Vec<String> {
                list.iter()
                    .filter(|id| set.position(id).is_none())
                    .map(|id| id.to_string())
                    .collect()
            };
            let (source_ids, target_ids) = (missing(source), missing(target));
            if !source_ids.is_empty() || !target_ids.is_empty() {
                return Err(CorrespondenceError::Missing {
                    source_ids,
                    target_ids,
                });
            }
            list.iter().map(|s| s.to_string()).collect()
        }
        None => {
            let mut seen = std::collections::HashSet::new();
            source
                .landmarks
                .iter()
                .filter(|l| l.position.is_some() && target.position(&l.id).is_some())
                .filter(|l| seen.insert(l.id.clone()))
                .map(|l| l.id.clone())
                .collect()
        }
    };
    if ids.len() < needed {
        return Err(CorrespondenceError::TooFew {
            found: ids.len(),
            ids,
            needed,
        });
    }
    let mut c = Correspondence {
        source: Vec::with_capacity(ids.len()),
        target: Vec::with_capacity(ids.len()),
        ids: Vec::with_capacity(ids.len()),
    };
    for id in ids {
        if let (Some(s), Some(t)) = (source.position(&id), target.position(&id)) {
            c.source.push(s);
            c.target.push(t);
            c.ids.push(id);
        }
    }
    Ok(c)
}

/// Per-landmark distances after a transform, and their RMS.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LandmarkErrors {
    /// Landmark ids.
    pub ids: Vec<String>,
    /// ‖T(source) − target‖ per landmark, mm.
    pub distances: Vec<f64>,
    /// Root mean square of `distances` (0 when empty), mm.
    pub rms: f64,
}

impl LandmarkErrors {
    /// Builds from ids and distances.
    pub fn new(ids: Vec<String>, distances: Vec<f64>) -> Self {
        let rms = if distances.is_empty() {
            0.0
        } else {
            (distances.iter().map(|d| d * d).sum::<f64>() / distances.len() as f64).sqrt()
        };
        Self {
            ids,
            distances,
            rms,
        }
    }
}

/// Errors of `transform` on the landmarks placed in both sets, split into the fiducials
/// (`used`, the fit's landmarks: FRE) and all the others (TRE). Returns `(fre, tre)`.
pub fn landmark_errors(
    transform: &Transform,
    source: &LandmarkSet,
    target: &LandmarkSet,
    used: &[String],
) -> (LandmarkErrors, LandmarkErrors) {
    let mut fre = (Vec::new(), Vec::new());
    let mut tre = (Vec::new(), Vec::new());
    let mut seen = std::collections::HashSet::new();
    for l in &source.landmarks {
        let (Some(s), Some(t)) = (l.position, target.position(&l.id)) else {
            continue;
        };
        if !seen.insert(l.id.as_str()) {
            continue;
        }
        let d = (transform.apply_point(&s) - t).norm();
        let bucket = if used.iter().any(|u| u == &l.id) {
            &mut fre
        } else {
            &mut tre
        };
        bucket.0.push(l.id.clone());
        bucket.1.push(d);
    }
    (
        LandmarkErrors::new(fre.0, fre.1),
        LandmarkErrors::new(tre.0, tre.1),
    )
}
