//! Parsing surface points given on the command line: `x,y,z`, `v:INDEX`, `FILE#ID`.

use std::path::Path;

use anyhow::{bail, Context};
use gnathos_mesh::nalgebra::Point3;
use gnathos_mesh::{SurfacePoint, TriMesh};
use serde::Serialize;

/// A point resolved onto the surface, with what the user typed and how far it moved.
#[derive(Debug, Clone, Serialize)]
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
pub fn resolve(mesh: &TriMesh, spec: &str, max_offset: f64) -> anyhow::Result<ResolvedPoint> {
    let spec_t = spec.trim();
    let (query, what) = if let Some(idx) = spec_t.strip_prefix("v:") {
        let v: u32 = idx
            .trim()
            .parse()
            .with_context(|| format!("'{spec}': expected v:INDEX with a whole vertex number"))?;
        if v as usize >= mesh.vertex_count() {
            bail!(
                "'{spec}': vertex {v} does not exist (the mesh has {} vertices, 0..{})",
                mesh.vertex_count(),
                mesh.vertex_count().saturating_sub(1)
            );
        }
        let sp = SurfacePoint::at_vertex(mesh, v)
            .with_context(|| format!("'{spec}': vertex {v} belongs to no triangle"))?;
        let p = mesh.position(v);
        return Ok(ResolvedPoint {
            input: spec.to_string(),
            surface_point: sp,
            position: [p.x, p.y, p.z],
            offset: 0.0,
        });
    } else if let Some((file, id)) = spec_t.rsplit_once('#') {
        let sets = gnathos_io::landmarks::read_landmarks(Path::new(file))?;
        let mut found = None;
        for s in &sets {
            if let Some(l) = s.set.get(id) {
                found = Some((l.position, s.set.frame, s.set.units));
                break;
            }
        }
        let (pos, frame, units) = found.with_context(|| {
            let ids: Vec<&str> = sets
                .iter()
                .flat_map(|s| s.set.landmarks.iter().map(|l| l.id.as_str()))
                .collect();
            format!(
                "{file}: no landmark with id '{id}' (ids in the file: {})",
                ids.join(", ")
            )
        })?;
        let p = pos.with_context(|| format!("{file}: landmark '{id}' is marked missing"))?;
        if let (Some(a), Some(b)) = (frame, mesh.frame()) {
            if a != b {
                bail!("{file}: landmarks are in {a} but the mesh is in {b}; convert one of them first");
            }
        }
        if let (Some(a), Some(b)) = (units, mesh.units()) {
            if a != b {
                bail!("{file}: landmarks are in {a} but the mesh is in {b}");
            }
        }
        (p, format!("landmark '{id}' of {file}"))
    } else {
        let parts: Vec<&str> = spec_t.split(',').collect();
        let nums: Result<Vec<f64>, _> = parts.iter().map(|s| s.trim().parse::<f64>()).collect();
        match nums {
            Ok(n) if n.len() == 3 && n.iter().all(|x| x.is_finite()) => {
                (Point3::new(n[0], n[1], n[2]), format!("point {spec_t}"))
            }
            _ => bail!(
                "'{spec}': expected a point as x,y,z (three numbers in mm), v:INDEX (a vertex), or LANDMARKS_FILE#ID"
            ),
        }
    };
    let hit = mesh
        .bvh()
        .closest_point(&query)
        .context("the mesh has no triangles")?;
    if hit.distance > max_offset {
        bail!(
            "{what} is {:.3} mm from the surface (more than --max-offset {max_offset} mm): is it on this mesh, in the same frame and units?",
            hit.distance
        );
    }
    Ok(ResolvedPoint {
        input: spec.to_string(),
        surface_point: hit.surface_point,
        position: [hit.position.x, hit.position.y, hit.position.z],
        offset: hit.distance,
    })
}
