//! Points on a mesh surface.

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::mesh::TriMesh;

/// A point on the surface: a face and barycentric weights of its three corners.
///
/// `bary[i]` weights vertex `faces[face][i]`; the weights are non-negative and sum to 1.
/// A mesh vertex is the surface point with weight 1 at that corner of any incident face.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SurfacePoint {
    /// Face index.
    pub face: u32,
    /// Barycentric weights of the face's corners `[w0, w1, w2]`.
    pub bary: [f64; 3],
}

impl SurfacePoint {
    /// The surface point at vertex `v`, on the first face incident to it, or `None` if no face uses `v`.
    pub fn at_vertex(mesh: &TriMesh, v: u32) -> Option<Self> {
        let topo = mesh.topology();
        let face = *topo.vertex_faces(v).first()?;
        let f = mesh.faces()[face as usize];
        let mut bary = [0.0; 3];
        let corner = f.iter().position(|&x| x == v)?;
        bary[corner] = 1.0;
        Some(Self { face, bary })
    }

    /// The 3D position of this point on `mesh`.
    pub fn position(&self, mesh: &TriMesh) -> Point3<f64> {
        let [a, b, c] = mesh.triangle(self.face as usize);
        Point3::from(a.coords * self.bary[0] + b.coords * self.bary[1] + c.coords * self.bary[2])
    }

    /// The mesh vertex this point coincides with (a weight within `eps` of 1), if any.
    pub fn as_vertex(&self, mesh: &TriMesh, eps: f64) -> Option<u32> {
        let f = mesh.faces()[self.face as usize];
        (0..3).find(|&i| self.bary[i] >= 1.0 - eps).map(|i| f[i])
    }
}
