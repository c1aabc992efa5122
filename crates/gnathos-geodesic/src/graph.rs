//! Edge-graph distances (Dijkstra on mesh edges): a clearly *approximate* baseline.
//!
//! Every graph path is a real path on the surface (straight segments inside faces and
//! along edges), so the graph distance is never shorter than the exact geodesic; on
//! regular meshes it overestimates by a few percent (the "metrication error").

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use gnathos_mesh::{SurfacePoint, TriMesh};
use rayon::prelude::*;

use crate::error::{check_point, check_same_component, GeodesicError};

#[derive(PartialEq)]
struct Item(f64, u32);
impl Eq for Item {}
impl PartialOrd for Item {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Item {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

/// Graph distance from the nearest of `sources` to every vertex (`f64::INFINITY` where
/// unreachable). A source inside a face reaches its three corners in straight lines.
pub fn distances(mesh: &TriMesh, sources: &[SurfacePoint]) -> Result<Vec<f64>, GeodesicError> {
    if mesh.is_empty() {
        return Err(GeodesicError::EmptyMesh);
    }
    if sources.is_empty() {
        return Err(GeodesicError::NoSources);
    }
    for s in sources {
        check_point(mesh, s)?;
    }
    let topo = mesh.topology();
    let pos = mesh.positions();
    let mut dist = vec![f64::INFINITY; mesh.vertex_count()];
    let mut heap = BinaryHeap::new();
    for s in sources {
        let p = s.position(mesh);
        for &v in &mesh.faces()[s.face as usize] {
            let d = (pos[v as usize] - p).norm();
            if d < dist[v as usize] {
                dist[v as usize] = d;
                heap.push(Item(d, v));
            }
        }
    }
    while let Some(Item(d, v)) = heap.pop() {
        if d > dist[v as usize] {
            continue;
        }
        for &w in topo.vertex_neighbors(v) {
            let nd = d + (pos[w as usize] - pos[v as usize]).norm();
            if nd < dist[w as usize] {
                dist[w as usize] = nd;
                heap.push(Item(nd, w));
            }
        }
    }
    Ok(dist)
}

/// Graph distance between two surface points (through the corners of the target's face,
/// or straight across when both lie on one face).
pub fn distance(
    mesh: &TriMesh,
    from: &SurfacePoint,
    to: &SurfacePoint,
) -> Result<f64, GeodesicError> {
    check_point(mesh, to)?;
    check_same_component(mesh, &[*from, *to])?;
    let field = distances(mesh, std::slice::from_ref(from))?;
    Ok(evaluate_at(mesh, &field, from, to))
}

/// The distance at surface point `to` given a vertex field from `from`.
fn evaluate_at(mesh: &TriMesh, field: &[f64], from: &SurfacePoint, to: &SurfacePoint) -> f64 {
    let p = to.position(mesh);
    let mut best = f64::INFINITY;
    for &v in &mesh.faces()[to.face as usize] {
        best = best.min(field[v as usize] + (mesh.position(v) - p).norm());
    }
    if from.face == to.face {
        best = best.min((from.position(mesh) - p).norm());
    }
    best
}

/// Matrix of graph distances between every pair of `points`, one Dijkstra per point,
/// in parallel; symmetrised by taking the smaller of `d(i,j)` and `d(j,i)`.
pub fn distance_matrix(
    mesh: &TriMesh,
    points: &[SurfacePoint],
) -> Result<Vec<Vec<f64>>, GeodesicError> {
    for p in points {
        check_point(mesh, p)?;
    }
    check_same_component(mesh, points)?;
    let rows: Result<Vec<Vec<f64>>, GeodesicError> = points
        .par_iter()
        .map(|src| {
            let field = distances(mesh, std::slice::from_ref(src))?;
            Ok(points
                .iter()
                .map(|t| evaluate_at(mesh, &field, src, t))
                .collect())
        })
        .collect();
    let mut m = rows?;
    for i in 0..m.len() {
        m[i][i] = 0.0;
        for j in 0..i {
            let d = m[i][j].min(m[j][i]);
            m[i][j] = d;
            m[j][i] = d;
        }
    }
    Ok(m)
}
