//! Detecting swapped left/right labels.
//!
//! **Rule.** With M̄ the mean of the placed midline landmarks, L̄ of the left and R̄ of the
//! right ones (only bases placed on *both* sides count, so both means describe the same
//! landmarks), and **up** the superior direction,
//!
//! ```text
//! chirality = ((L̄ − M̄) × (R̄ − M̄)) · up  /  (|L̄ − M̄| |R̄ − M̄|)
//! ```
//!
//! Seen from above, a mandible runs chin (midline, front) → patient's left → patient's right
//! counter-clockwise, so the cross product points up and `chirality > 0` for a correct
//! labelling; swapping every L with R flips the sign. The value is the same in RAS and LPS
//! (they differ by a half turn about the superior axis). `up` is +z of the declared frame
//! (Superior in both RAS and LPS) unless the caller gives one (meshes in arbitrary frames).
//! |chirality| below `min_abs` (default 0.05) is reported as undecided.
//!
//! The mesh's outward normals add two checks: the outward normal at the snapped midline mean
//! must point away from the bilateral centroid (`chin_facing > 0`: the midline landmarks are at
//! the front), and a closed mesh must have positive signed volume — negative means the mesh
//! is inside out, as after mirroring its coordinates without re-winding, which also mirrors
//! anatomy.

use gnathos_mesh::{LandmarkSet, TriMesh};
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::scheme::Scheme;

/// Options of [`check_sides`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideCheckOptions {
    /// The superior direction; `None` uses +z, valid when the landmarks declare RAS or LPS.
    pub up: Option<Vector3<f64>>,
    /// |chirality| below this is undecided.
    pub min_abs: f64,
}

impl Default for SideCheckOptions {
    fn default() -> Self {
        Self {
            up: None,
            min_abs: 0.05,
        }
    }
}

/// The verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SideVerdict {
    /// Left and right as labelled.
    Consistent,
    /// Left and right labels appear swapped.
    Swapped,
    /// The geometry does not decide (landmarks nearly collinear with up).
    Undecided,
}

/// The outcome of [`check_sides`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SideCheck {
    /// Normalised chirality (see the module docs).
    pub chirality: f64,
    /// Verdict from the chirality.
    pub verdict: SideVerdict,
    /// Outward normal at the chin · direction from the bilateral centroid to the chin (> 0 expected).
    pub chin_facing: Option<f64>,
    /// The mesh's signed volume is negative (inside out or mirrored).
    pub mesh_inside_out: Option<bool>,
    /// Bases used (placed on both sides).
    pub bases_used: Vec<String>,
    /// A sentence for a person.
    pub message: String,
}

/// Why the check could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SideCheckError {
    /// Too few landmarks.
    #[error("{context}: side check needs at least one placed midline landmark and one bilateral landmark placed on both sides")]
    TooFewLandmarks {
        /// Which set.
        context: String,
    },
    /// No up direction known.
    #[error("{context}: side check needs the superior direction: declare the frame (RAS or LPS) or give an up vector")]
    NoUpDirection {
        /// Which set.
        context: String,
    },
}

/// Checks the left/right labelling of a set (see the module docs); `mesh` adds the normal checks.
pub fn check_sides(
    set: &LandmarkSet,
    scheme: &Scheme,
    mesh: Option<&TriMesh>,
    options: &SideCheckOptions,
    context: &str,
) -> Result<SideCheck, SideCheckError> {
    let up = match (options.up, set.frame) {
        (Some(u), _) if u.norm() > 0.0 => u.normalize(),
        (_, Some(_)) => Vector3::z(),
        _ => {
            return Err(SideCheckError::NoUpDirection {
                context: context.into(),
            })
        }
    };
    let mut mid = Vec::new();
    let (mut left, mut right) = (Vec::new(), Vec::new());
    let mut bases_used = Vec::new();
    for d in &scheme.landmarks {
        if d.bilateral {
            let l = set.position(&format!("{}L", d.id));
            let r = set.position(&format!("{}R", d.id));
            if let (Some(l), Some(r)) = (l, r) {
                left.push(l.coords);
                right.push(r.coords);
                bases_used.push(d.id.clone());
            }
        } else if let Some(p) = set.position(&d.id) {
            mid.push(p.coords);
        }
    }
    if mid.is_empty() || left.is_empty() {
        return Err(SideCheckError::TooFewLandmarks {
            context: context.into(),
        });
    }
    let avg = |v: &[Vector3<f64>]| v.iter().sum::<Vector3<f64>>() / v.len() as f64;
    let (m, l, r) = (avg(&mid), avg(&left), avg(&right));
    let (a, b) = (l - m, r - m);
    let denom = a.norm() * b.norm();
    let chirality = if denom > 0.0 {
        a.cross(&b).dot(&up) / denom
    } else {
        0.0
    };
    let verdict = if chirality.abs() < options.min_abs {
        SideVerdict::Undecided
    } else if chirality > 0.0 {
        SideVerdict::Consistent
    } else {
        SideVerdict::Swapped
    };
    let mut chin_facing = None;
    let mut mesh_inside_out = None;
    if let Some(mesh) = mesh {
        if let Some(hit) = mesh.bvh().closest_point(&Point3::from(m)) {
            let n = mesh.face_cross(hit.surface_point.face as usize);
            let back = m - (l + r) / 2.0;
            if n.norm() > 0.0 && back.norm() > 0.0 {
                chin_facing = Some(n.normalize().dot(&back.normalize()));
            }
        }
        if mesh.topology().is_closed_manifold() {
            mesh_inside_out = Some(mesh.signed_volume() < 0.0);
        }
    }
    let message = match verdict {
        SideVerdict::Consistent => format!("{context}: left/right labels consistent (chirality {chirality:+.3})"),
        SideVerdict::Swapped => format!("{context}: left and right labels appear SWAPPED (chirality {chirality:+.3}): every L landmark lies where the right side should be; relabel L<->R, or check the frame / a mirrored mesh"),
        SideVerdict::Undecided => format!("{context}: left/right labelling undecided (chirality {chirality:+.3}); give the up direction explicitly"),
    };
    Ok(SideCheck {
        chirality,
        verdict,
        chin_facing,
        mesh_inside_out,
        bases_used,
        message,
    })
}
