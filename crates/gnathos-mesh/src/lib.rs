//! # gnathos-mesh
//!
//! The ground floor of gnathos: the data every stage shares.
//!
//! - [`TriMesh`]: `f64` positions, `u32` triangles (counter-clockwise seen from outside),
//!   optional per-vertex colours and named scalar fields, the coordinate [`Frame`] and
//!   [`Units`]; cached [`Topology`] and [`Bvh`].
//! - [`SurfacePoint`]: a face and barycentric weights.
//! - [`LandmarkSet`]: named points with frame and units.
//! - measures (areas, normals, volume, edge lengths, defects) and repairs (weld, drop
//!   degenerate faces, largest component) as methods on [`TriMesh`].
//!
//! ```
//! use gnathos_mesh::TriMesh;
//! use nalgebra::Point3;
//! // A unit right triangle in the z = 0 plane.
//! let mesh = TriMesh::from_arrays(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], &[[0, 1, 2]]).unwrap();
//! let hit = mesh.bvh().closest_point(&Point3::new(0.25, 0.25, 2.0)).unwrap();
//! assert!((hit.distance - 2.0).abs() < 1e-12);
//! assert_eq!(mesh.topology().boundary_loops().len(), 1);
//! ```

pub mod frame;
pub mod landmarks;
pub mod measures;
mod mesh;
pub mod repair;
pub mod shapes;
pub mod spatial;
pub mod summary;
pub mod surface_point;
pub mod topology;

pub use frame::{Frame, Units, UnitsGuess};
pub use landmarks::{
    convert_landmarks, Conversion, ConversionTarget, IdCountMismatch, Landmark, LandmarkSet,
    SourcePlace,
};
pub use measures::{Aabb, EdgeLengthStats};
pub use mesh::{MeshError, ScalarField, TriMesh};
pub use nalgebra;
pub use repair::RepairReport;
pub use spatial::{Bvh, ClosestPoint};
pub use summary::MeshSummary;
pub use surface_point::SurfacePoint;
pub use topology::{Component, Topology, NO_COMPONENT};
