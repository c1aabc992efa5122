//! # gnathos-geodesic
//!
//! Distances along a triangle-mesh surface between [`SurfacePoint`]s.
//!
//! | method | module | what it is |
//! |---|---|---|
//! | [`Method::Exact`] | [`exact`] | exact polyhedral geodesics by window propagation |
//! | [`Method::Heat`] | [`heat`] | heat method (Crane et al. 2013), approximate, fast repeated solves |
//! | [`Method::Graph`] | [`graph`] | Dijkstra on mesh edges: an *approximate upper bound* baseline |
//!
//! The one-call entry point is [`distance_matrix`]; solvers that precompute per mesh are
//! in their modules.

pub mod error;
pub mod exact;
pub mod graph;
pub mod heat;
pub mod path;

pub use error::GeodesicError;
pub use gnathos_mesh::SurfacePoint;

use gnathos_mesh::TriMesh;

/// Which distance to compute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Exact polyhedral geodesic distance.
    Exact,
    /// Heat-method approximation.
    Heat,
    /// Shortest path along mesh edges (never shorter than the exact distance).
    Graph,
}

impl Method {
    /// Lower-case name as used on the command line and in JSON (`exact`, `heat`, `graph`).
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Exact => "exact",
            Method::Heat => "heat",
            Method::Graph => "graph",
        }
    }
}

/// Symmetric matrix of surface distances between every pair of `points`, sources in
/// parallel. `result[i][j]` is the distance from `points[i]` to `points[j]`.
///
/// Errors if two points lie on different connected components.
pub fn distance_matrix(
    mesh: &TriMesh,
    points: &[SurfacePoint],
    method: Method,
) -> Result<Vec<Vec<f64>>, GeodesicError> {
    match method {
        Method::Graph => graph::distance_matrix(mesh, points),
        Method::Exact => exact::distance_matrix(mesh, points),
        Method::Heat => heat::distance_matrix(mesh, points),
    }
}
