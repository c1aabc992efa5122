//! Snapping landmarks to the mesh surface.
//!
//! Every placed landmark is projected to its closest surface point (`mesh.bvh()`); the offset
//! (Euclidean distance moved, mm) is reported. Offsets above [`SnapOptions::warn_mm`] (1 mm)
//! are listed as warnings, above [`SnapOptions::refuse_mm`] (5 mm) the set is refused.
//!
//! Before snapping, frame and units are checked: when both the mesh and the landmarks declare
//! a frame (or units) they must match; and the landmarks' spread is compared with the mesh's
//! size, which catches a metre-vs-millimetre mix-up even when nothing is declared.

use gnathos_mesh::{Frame, LandmarkSet, SurfacePoint, TriMesh, Units};
use nalgebra::Point3;
use serde::Serialize;

/// Thresholds of [`snap_to_surface`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SnapOptions {
    /// Offsets above this (mm) are reported as warnings.
    pub warn_mm: f64,
    /// Offsets above this (mm) refuse the set.
    pub refuse_mm: f64,
    /// Compare the landmarks' spread with the mesh size to catch unit mix-ups.
    pub check_scale: bool,
}

impl Default for SnapOptions {
    fn default() -> Self {
        Self {
            warn_mm: 1.0,
            refuse_mm: 5.0,
            check_scale: true,
        }
    }
}

/// One snapped landmark.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SnappedLandmark {
    /// Landmark id.
    pub id: String,
    /// Position as marked.
    pub marked: [f64; 3],
    /// Closest surface point.
    #[serde(skip)]
    pub surface_point: SurfacePoint,
    /// Its position.
    pub position: [f64; 3],
    /// Distance moved, mm.
    pub offset_mm: f64,
}

/// The result of snapping a set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SnapReport {
    /// Placed landmarks, snapped, in set order.
    pub landmarks: Vec<SnappedLandmark>,
    /// Ids of landmarks without a position.
    pub missing: Vec<String>,
    /// Ids whose offset exceeds the warning threshold, with the offset.
    pub warnings: Vec<(String, f64)>,
    /// Largest offset, mm.
    pub max_offset_mm: f64,
}

impl SnapReport {
    /// The snapped landmark with this id.
    pub fn get(&self, id: &str) -> Option<&SnappedLandmark> {
        self.landmarks.iter().find(|l| l.id == id)
    }

    /// The snapped positions as a landmark set (frame and units of the mesh).
    pub fn to_set(&self, frame: Option<Frame>, units: Option<Units>) -> LandmarkSet {
        let mut s = LandmarkSet::new();
        s.frame = frame;
        s.units = units;
        for l in &self.landmarks {
            s.push(l.id.clone(), Some(Point3::from(l.position)));
        }
        for m in &self.missing {
            s.push(m.clone(), None);
        }
        s
    }
}

/// Why a set could not be snapped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SnapError {
    /// Declared frames differ.
    #[error("{context}: the landmarks are in {landmarks} but the mesh is in {mesh}: convert one (x and y change sign) or fix the declaration")]
    FrameMismatch {
        /// Which set.
        context: String,
        /// Landmarks' frame.
        landmarks: Frame,
        /// Mesh's frame.
        mesh: Frame,
    },
    /// Declared units differ.
    #[error("{context}: the landmarks are in {landmarks} but the mesh is in {mesh}: convert one or fix the declaration")]
    UnitsMismatch {
        /// Which set.
        context: String,
        /// Landmarks' units.
        landmarks: Units,
        /// Mesh's units.
        mesh: Units,
    },
    /// Landmarks and mesh differ in size by a unit-like factor.
    #[error("{context}: the landmarks span {landmark_extent:.4} but the mesh {mesh_extent:.4} (ratio {ratio:.3e}): the two are probably in different units (about ×{factor:e}); declare units or convert")]
    ScaleMismatch {
        /// Which set.
        context: String,
        /// Bounding-box diagonal of the placed landmarks.
        landmark_extent: f64,
        /// Bounding-box diagonal of the mesh.
        mesh_extent: f64,
        /// landmark / mesh.
        ratio: f64,
        /// Nearest power of ten.
        factor: f64,
    },
    /// Landmarks too far from the surface.
    #[error("{context}: {} landmark(s) lie more than {limit_mm} mm from the surface: {}; check the mesh, frame and units, or raise the limit", far.len(), far.iter().map(|(i, d)| format!("{i} ({d:.2} mm)")).collect::<Vec<_>>().join(", "))]
    TooFar {
        /// Which set.
        context: String,
        /// Limit used.
        limit_mm: f64,
        /// Offenders with their offsets.
        far: Vec<(String, f64)>,
    },
    /// The mesh has no triangles.
    #[error("{context}: the mesh has no triangles to snap to")]
    EmptyMesh {
        /// Which set.
        context: String,
    },
}

/// Checks declared frame/units and the landmarks' scale against the mesh.
pub fn check_compatible(
    mesh: &TriMesh,
    set: &LandmarkSet,
    check_scale: bool,
    context: &str,
) -> Result<(), SnapError> {
    if let (Some(a), Some(b)) = (set.frame, mesh.frame()) {
        if a != b {
            return Err(SnapError::FrameMismatch {
                context: context.into(),
                landmarks: a,
                mesh: b,
            });
        }
    }
    if let (Some(a), Some(b)) = (set.units, mesh.units()) {
        if a != b {
            return Err(SnapError::UnitsMismatch {
                context: context.into(),
                landmarks: a,
                mesh: b,
            });
        }
    }
    if check_scale {
        let placed: Vec<Point3<f64>> = set.landmarks.iter().filter_map(|l| l.position).collect();
        if placed.len() >= 3 {
            if let (Some(lb), Some(mb)) = (
                gnathos_mesh::Aabb::of_points(placed.iter()),
                mesh.bounding_box(),
            ) {
                let (le, me) = (lb.diagonal(), mb.diagonal());
                if me > 0.0 && le > 0.0 {
                    let ratio = le / me;
                    // Landmarks of a mandible span a good part of it: 0.05..3 is plausible.
                    if !(0.05..=3.0).contains(&ratio) {
                        return Err(SnapError::ScaleMismatch {
                            context: context.into(),
                            landmark_extent: le,
                            mesh_extent: me,
                            ratio,
                            factor: 10f64.powf(ratio.log10().round()),
                        });
                    }
                }
            }
        }
    }
    Ok(())
}

/// Projects every placed landmark to the closest surface point (see the module docs).
pub fn snap_to_surface(
    mesh: &TriMesh,
    set: &LandmarkSet,
    options: &SnapOptions,
    context: &str,
) -> Result<SnapReport, SnapError> {
    if mesh.face_count() == 0 {
        return Err(SnapError::EmptyMesh {
            context: context.into(),
        });
    }
    check_compatible(mesh, set, options.check_scale, context)?;
    let bvh = mesh.bvh();
    let mut report = SnapReport {
        landmarks: Vec::new(),
        missing: Vec::new(),
        warnings: Vec::new(),
        max_offset_mm: 0.0,
    };
    let mut far = Vec::new();
    for l in &set.landmarks {
        let Some(p) = l.position else {
            report.missing.push(l.id.clone());
            continue;
        };
        let Some(hit) = bvh.closest_point(&p) else {
            return Err(SnapError::EmptyMesh {
                context: context.into(),
            });
        };
        let d = hit.distance;
        report.max_offset_mm = report.max_offset_mm.max(d);
        if d > options.refuse_mm {
            far.push((l.id.clone(), d));
        } else if d > options.warn_mm {
            report.warnings.push((l.id.clone(), d));
        }
        report.landmarks.push(SnappedLandmark {
            id: l.id.clone(),
            marked: [p.x, p.y, p.z],
            surface_point: hit.surface_point,
            position: [hit.position.x, hit.position.y, hit.position.z],
            offset_mm: d,
        });
    }
    if !far.is_empty() {
        return Err(SnapError::TooFar {
            context: context.into(),
            limit_mm: options.refuse_mm,
            far,
        });
    }
    Ok(report)
}
