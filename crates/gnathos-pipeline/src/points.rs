//! Surface points given as text: `x,y,z`, `v:INDEX`, `LANDMARKS_FILE#ID`.

use std::path::Path;

use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{SurfacePoint, TriMesh};
use serde::Serialize;

use crate::error::{OrInput, PipelineError, Result};
use crate::inputs::{load_chosen, FileChoice};

/// A point resolved onto the surface, with what the user typed and how far it moved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResolvedPoint {
    /// The text given.
    pub input: String,
    /// Where on the surface.
    pub surface_point: SurfacePoint,
    /// Its 3D position on the surface.
    pub position: [f64; 3],
    /// Distance from the given 3D point to the surface (0 for `v:INDEX`).
    pub offset: f64,
}

/// Resolves `spec` onto `mesh`. Points farther than `max_offset` from the surface are refused.
///
/// `FILE#ID` reads the file through [`crate::inputs::load_chosen`] with no specimen choice
/// and no naming (see [`resolve_with`]).
pub fn resolve(mesh: &TriMesh, spec: &str, max_offset: f64) -> Result<ResolvedPoint> {
    resolve_with(mesh, spec, max_offset, &FileChoice::default())
}

/// [`resolve`] with `--specimen` and `--ids-in-scheme-order` for `FILE#ID`: the file is read
/// through [`crate::inputs::load_chosen`] (the set `choice` names — the only one when none is
/// named —, frame and units converted to the mesh's, positional files refused unless named
/// in scheme order).
pub fn resolve_with(
    mesh: &TriMesh,
    spec: &str,
    max_offset: f64,
    choice: &FileChoice,
) -> Result<ResolvedPoint> {
    let spec_t = spec.trim();
    let (query, what) = if let Some(idx) = spec_t.strip_prefix("v:") {
        let v: u32 = idx.trim().parse().map_err(|e| {
            PipelineError::input(format!(
                "'{spec}': expected v:INDEX with a whole vertex number: {e}"
            ))
        })?;
        if v as usize >= mesh.vertex_count() {
            return Err(PipelineError::input(format!(
                "'{spec}': vertex {v} does not exist (the mesh has {} vertices, 0..{})",
                mesh.vertex_count(),
                mesh.vertex_count().saturating_sub(1)
            )));
        }
        let sp = SurfacePoint::at_vertex(mesh, v)
            .or_input(|| format!("'{spec}': vertex {v} belongs to no triangle"))?;
        let p = mesh.position(v);
        return Ok(ResolvedPoint {
            input: spec.to_string(),
            surface_point: sp,
            position: [p.x, p.y, p.z],
            offset: 0.0,
        });
    } else if let Some((file, id)) = spec_t.rsplit_once('#') {
        let loaded = load_chosen(Path::new(file), Some(mesh), None, choice, None)?;
        let Some(landmark) = loaded.set.get(id) else {
            let ids: Vec<&str> = loaded.set.landmarks.iter().map(|l| l.id.as_str()).collect();
            return Err(PipelineError::input(format!(
                "{file}: no landmark with id '{id}' (ids in the file: {})",
                ids.join(", ")
            ))
            .with_file(file));
        };
        let p = landmark.position.ok_or_else(|| {
            PipelineError::input(format!("{file}: landmark '{id}' is marked missing"))
                .with_file(file)
        })?;
        (p, format!("landmark '{id}' of {file}"))
    } else {
        let parts: Vec<&str> = spec_t.split(',').collect();
        let nums: std::result::Result<Vec<f64>, _> =
            parts.iter().map(|s| s.trim().parse::<f64>()).collect();
        match nums {
            Ok(n) if n.len() == 3 && n.iter().all(|x| x.is_finite()) => {
                (Point3::new(n[0], n[1], n[2]), format!("point {spec_t}"))
            }
            _ => return Err(PipelineError::input(format!(
                "'{spec}': expected a point as x,y,z (three numbers in mm), v:INDEX (a vertex), or LANDMARKS_FILE#ID"
            ))),
        }
    };
    let hit = mesh
        .bvh()
        .closest_point(&query)
        .or_input(|| "the mesh has no triangles".into())?;
    if hit.distance > max_offset {
        return Err(PipelineError::geometry(format!(
            "{what} is {:.3} mm from the surface (more than --max-offset {max_offset} mm): is it on this mesh, in the same frame and units?",
            hit.distance
        )));
    }
    Ok(ResolvedPoint {
        input: spec.to_string(),
        surface_point: hit.surface_point,
        position: [hit.position.x, hit.position.y, hit.position.z],
        offset: hit.distance,
    })
}
