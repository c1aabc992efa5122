//! Errors of geodesic computations.

use gnathos_mesh::SurfacePoint;

/// Why a geodesic distance could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeodesicError {
    /// The two points lie on different connected components: no surface path joins them.
    #[error("no surface path: the source lies on component {source_component} and the target on component {target_component}; geodesics cannot cross between disconnected pieces (run `gnathos convert --largest-component`, or place both points on one piece)")]
    DifferentComponents {
        /// Component of the source.
        source_component: u32,
        /// Component of the target.
        target_component: u32,
    },
    /// A surface point names a face that does not exist or has invalid weights.
    #[error("invalid surface point {point:?}: {reason}")]
    InvalidSurfacePoint {
        /// The offending point.
        point: SurfacePoint,
        /// What is wrong with it.
        reason: String,
    },
    /// The mesh has no faces.
    #[error("the mesh has no triangles")]
    EmptyMesh,
    /// No source points were given.
    #[error("no source points given")]
    NoSources,
    /// The method is not available (e.g. a solver failed to factor).
    #[error("{0}")]
    Solver(String),
}

/// Checks a surface point against `mesh`.
pub(crate) fn check_point(
    mesh: &gnathos_mesh::TriMesh,
    p: &SurfacePoint,
) -> Result<(), GeodesicError> {
    if p.face as usize >= mesh.face_count() {
        return Err(GeodesicError::InvalidSurfacePoint {
            point: *p,
            reason: format!(
                "face {} does not exist (the mesh has {} faces)",
                p.face,
                mesh.face_count()
            ),
        });
    }
    let s: f64 = p.bary.iter().sum();
    if p.bary.iter().any(|w| !w.is_finite() || *w < -1e-9) || (s - 1.0).abs() > 1e-6 {
        return Err(GeodesicError::InvalidSurfacePoint {
            point: *p,
            reason: "barycentric weights must be non-negative and sum to 1".into(),
        });
    }
    Ok(())
}

/// Errors unless every point is on the component of the first.
pub(crate) fn check_same_component(
    mesh: &gnathos_mesh::TriMesh,
    points: &[SurfacePoint],
) -> Result<(), GeodesicError> {
    let comp = mesh.topology().face_component();
    if let Some(first) = points.first() {
        let c0 = comp[first.face as usize];
        for p in points {
            let c = comp[p.face as usize];
            if c != c0 {
                return Err(GeodesicError::DifferentComponents {
                    source_component: c0,
                    target_component: c,
                });
            }
        }
    }
    Ok(())
}
