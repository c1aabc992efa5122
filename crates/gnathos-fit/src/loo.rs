//! Leave-one-landmark-out target registration error (LOO-TRE).
//!
//! FRE (fiducial registration error) is measured on the landmarks a fit was made on; a
//! landmark-exact warp (TPS) has FRE = 0 by construction, so FRE says nothing about how well
//! the warp predicts a point it was not told about. LOO-TRE does: for each landmark `k`
//! placed in both sets (and not in `keep`), the scaling warp and the registration are fitted
//! on the other `n − 1` landmarks, and `k`'s source position is mapped through them and
//! compared with its target position:
//!
//! ```text
//! e_k = ‖ pose₋ₖ( warp₋ₖ( S_k ) ) − T_k ‖,     LOO-TRE = √( Σ e_k² / m )   (mm)
//! ```
//!
//! `keep` lists the landmarks a fit cannot do without (the chin-axis protocol's 1, 2, 3,
//! 7L, 7R; the reference pair a scale factor was measured on): they are never left out, so
//! they get no `e_k`.

use gnathos_mesh::LandmarkSet;

use crate::chin_axis::{chin_axis_registration, ChinAxisOptions};
use crate::correspondence::{correspondences, LandmarkErrors};
use crate::kabsch::kabsch;
use crate::scaling::{ScalingError, Warp};
use crate::transform::Transform;

/// How the warped source is put onto the target after each refit.
#[derive(Debug, Clone, PartialEq)]
pub enum LooPose {
    /// The paper's chin-axis protocol on the remaining landmarks.
    ChinAxis(ChinAxisOptions),
    /// A rigid least-squares (Kabsch) fit on the remaining landmarks.
    Rigid,
    /// None: the warp already lands on the target (similarity, affine, TPS).
    Own,
}

/// `set` without landmark `id` (its slot kept, unplaced).
pub fn without(set: &LandmarkSet, id: &str) -> LandmarkSet {
    let mut out = set.clone();
    for l in &mut out.landmarks {
        if l.id == id {
            l.position = None;
        }
    }
    out
}

/// LOO-TRE (module docs). `fit` refits the warp from (source, target) landmark sets;
/// `after` is applied after the pose (e.g. a landmark-free ICP correction), identity if None.
/// A refit that fails leaves its landmark out of the result and into the returned list of
/// `(id, why)`.
pub fn leave_one_out(
    source: &LandmarkSet,
    target: &LandmarkSet,
    keep: &[String],
    fit: &dyn Fn(&LandmarkSet, &LandmarkSet) -> Result<Warp, ScalingError>,
    pose: &LooPose,
    after: Option<&Transform>,
) -> (LandmarkErrors, Vec<(String, String)>) {
    let mut ids = Vec::new();
    let mut distances = Vec::new();
    let mut failed = Vec::new();
    for l in &source.landmarks {
        let (Some(s), Some(t)) = (l.position, target.position(&l.id)) else {
            continue;
        };
        if keep.contains(&l.id) || ids.contains(&l.id) {
            continue;
        }
        let (src, tgt) = (without(source, &l.id), without(target, &l.id));
        let predicted = fit(&src, &tgt).and_then(|warp| {
            let moved = warp.apply_landmarks(&src);
            let pose = match pose {
                LooPose::Own => Transform::identity(),
                LooPose::Rigid => {
                    let c = correspondences(&moved, &tgt, None, 3)?;
                    kabsch(&c.source, &c.target)?
                }
                LooPose::ChinAxis(o) => chin_axis_registration(&moved, &tgt, o)?.transform,
            };
            let p = pose.apply_point(&warp.apply_point(&s));
            Ok(after.map_or(p, |a| a.apply_point(&p)))
        });
        match predicted {
            Ok(p) => {
                ids.push(l.id.clone());
                distances.push((p - t).norm());
            }
            Err(e) => failed.push((l.id.clone(), e.to_string())),
        }
    }
    (LandmarkErrors::new(ids, distances), failed)
}
