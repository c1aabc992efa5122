//! Heat-method geodesic distances (in progress).

use gnathos_mesh::{SurfacePoint, TriMesh};

use crate::error::GeodesicError;

/// Matrix of heat-method distances between every pair of `points`.
pub fn distance_matrix(
    _mesh: &TriMesh,
    _points: &[SurfacePoint],
) -> Result<Vec<Vec<f64>>, GeodesicError> {
    Err(GeodesicError::Solver(
        "the heat method is not built yet; use --method graph".into(),
    ))
}
