//! `generate`: parameters → closed manifold mesh + ground-truth landmarks.

use gnathos_mesh::{Frame, LandmarkSet, TriMesh, Units};
use nalgebra::Point3;

use crate::error::SynthError;
use crate::landmarks;
use crate::marching::Grid;
use crate::params::{GenerateOptions, MandibleParams};
use crate::remesh::{remesh, HalfEdgeMesh};
use crate::shape::Shape;

/// Bounds of the marching-tetrahedra grid spacing, mm (the coronoid is ~4 mm thick).
const MIN_GRID_SPACING: f64 = 0.5;
const MAX_GRID_SPACING: f64 = 1.5;

/// One synthetic mandible: mesh, true landmarks and the parameters that made it.
#[derive(Debug, Clone)]
pub struct Specimen {
    /// Closed manifold surface, frame RAS, units mm.
    pub mesh: TriMesh,
    /// The `paper31` landmarks as exact surface points of `mesh` (frame RAS, units mm), in
    /// the order of [`crate::paper31_definitions`].
    pub truth: LandmarkSet,
    /// The same landmarks as surface points (face + barycentric) of `mesh`.
    pub truth_surface_points: Vec<(String, gnathos_mesh::SurfacePoint)>,
    /// The parameters.
    pub params: MandibleParams,
}

/// Generates one specimen.
///
/// Steps: the implicit model (see the crate docs) is sampled on a grid of spacing
/// 1.5 × the expected edge length (0.5–1.5 mm) and meshed
/// by marching tetrahedra (a closed manifold by construction); the edge length that gives
/// `opts.target_vertices` on the measured area is computed, the mesh is remeshed
/// isotropically onto the implicit surface (twice re-targeted on the measured count), the
/// landmarks are placed by their definitions and snapped to the mesh with the BVH, and
/// finally every position is multiplied by `params.size` (exact scaling).
pub fn generate(params: &MandibleParams, opts: &GenerateOptions) -> Result<Specimen, SynthError> {
    params.validate()?;
    opts.validate()?;
    let shape = Shape::new(params);
    let (lo, hi) = shape.bounds;
    // Grid spacing from the expected edge length: both faces of the profile plus rims
    // (about 2.3 × the profile's area), equilateral triangles, F = 2V.
    let area_estimate = 2.3 * shape.profile_area();
    let edge_estimate =
        (4.0 * area_estimate / (3f64.sqrt() * 2.0 * opts.target_vertices as f64)).sqrt();
    let spacing = (1.5 * edge_estimate).clamp(MIN_GRID_SPACING, MAX_GRID_SPACING);
    let grid = Grid::sample(
        lo,
        hi,
        spacing,
        |x, y| shape.plan_map_fast(x, y),
        |p, &(s, w)| shape.field_with_plan(p, s, w),
    );
    let (positions, faces) = grid.extract();
    if faces.is_empty() {
        return Err(SynthError::Meshing("the implicit surface is empty".into()));
    }
    // Keep the largest component (stray specks of the perturbation field, if any).
    let mt = TriMesh::new(positions, faces).map_err(|e| SynthError::Meshing(e.to_string()))?;
    let (mt, _) = mt.largest_component();
    let (mt, _) = mt.remove_unreferenced_vertices();
    let area = mt.surface_area();
    let mut he = HalfEdgeMesh::new(mt.positions().to_vec(), mt.faces()).ok_or_else(|| {
        SynthError::Meshing("marching tetrahedra produced a non-manifold mesh".into())
    })?;
    let project = |p: &Point3<f64>| shape.project(p);
    // Equilateral triangles of side L: area sqrt(3)/4 L^2, F = 2V.
    let target_v = opts.target_vertices as f64;
    let mut target = (4.0 * area / (3f64.sqrt() * 2.0 * target_v)).sqrt();
    let iters = opts.remesh_iterations;
    let first = (iters / 2).max(1);
    remesh(&mut he, target, first, &project);
    for _ in 0..2 {
        let v = he.vertex_count() as f64;
        target *= (v / target_v).sqrt();
        remesh(&mut he, target, ((iters - first) / 2).max(1), &project);
    }
    he.improve_angles();
    he.relax_and_project(&project, true);
    he.improve_angles();
    let (pos, faces) = he.to_arrays();
    let unscaled = TriMesh::new(pos, faces).map_err(|e| SynthError::Meshing(e.to_string()))?;
    if !unscaled.topology().is_closed_manifold() {
        return Err(SynthError::Meshing("remeshing broke the manifold".into()));
    }
    let placed = landmarks::place(&shape, &unscaled);
    // Exact final scaling.
    let s = params.size;
    let scaled: Vec<Point3<f64>> = unscaled
        .positions()
        .iter()
        .map(|p| Point3::from(p.coords * s))
        .collect();
    let mut mesh = TriMesh::new(scaled, unscaled.faces().to_vec())
        .map_err(|e| SynthError::Meshing(e.to_string()))?;
    mesh.set_frame(Some(Frame::Ras));
    mesh.set_units(Some(Units::Mm));
    let mut truth = LandmarkSet::new();
    truth.frame = Some(Frame::Ras);
    truth.units = Some(Units::Mm);
    for (id, sp) in &placed {
        truth.push(id.clone(), Some(sp.position(&mesh)));
    }
    Ok(Specimen {
        mesh,
        truth,
        truth_surface_points: placed,
        params: params.clone(),
    })
}
