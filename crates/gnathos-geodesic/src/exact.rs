//! Exact polyhedral geodesic distances by window propagation (in progress).

use gnathos_mesh::{SurfacePoint, TriMesh};

use crate::error::GeodesicError;

/// Matrix of exact geodesic distances between every pair of `points`.
pub fn distance_matrix(
    _mesh: &TriMesh,
    _points: &[SurfacePoint],
) -> Result<Vec<Vec<f64>>, GeodesicError> {
    Err(GeodesicError::Solver(
        "the exact solver is not built yet; use --method graph".into(),
    ))
}
