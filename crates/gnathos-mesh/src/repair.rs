//! Repairs: welding coincident vertices, dropping degenerate faces, keeping the largest
//! component, removing unreferenced vertices. Each returns a new mesh and a report.

use std::collections::HashMap;

use serde::Serialize;

use crate::measures::position_key;
use crate::mesh::TriMesh;

/// What a repair changed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct RepairReport {
    /// Vertices removed (merged into another or unreferenced).
    pub vertices_removed: usize,
    /// Faces removed.
    pub faces_removed: usize,
}

impl TriMesh {
    /// Merges vertices closer than `tolerance` (exactly equal ones when `tolerance` is 0).
    ///
    /// Deterministic: vertices are visited in index order and each joins the first earlier
    /// representative within `tolerance`; the representative keeps its position and
    /// attributes. Faces that become degenerate (a repeated index) are kept so that the
    /// caller decides; see [`TriMesh::drop_degenerate_faces`].
    pub fn weld_vertices(&self, tolerance: f64) -> (TriMesh, RepairReport) {
        let n = self.vertex_count();
        let mut rep_of = vec![0u32; n];
        let mut old_of_new: Vec<u32> = Vec::new();
        if tolerance > 0.0 && tolerance.is_finite() {
            let cell = tolerance;
            let key = |p: &nalgebra::Point3<f64>| {
                [
                    (p.x / cell).floor() as i64,
                    (p.y / cell).floor() as i64,
                    (p.z / cell).floor() as i64,
                ]
            };
            let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
            let tol2 = tolerance * tolerance;
            for (v, p) in self.positions().iter().enumerate() {
                let k = key(p);
                let mut found = None;
                for dx in -1..=1 {
                    for dy in -1..=1 {
                        for dz in -1..=1 {
                            if let Some(list) = grid.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) {
                                for &r in list {
                                    let q = self.positions()[old_of_new[r as usize] as usize];
                                    if (q - p).norm_squared() <= tol2
                                        && found.is_none_or(|f: u32| r < f)
                                    {
                                        found = Some(r);
                                    }
                                }
                            }
                        }
                    }
                }
                rep_of[v] = match found {
                    Some(r) => r,
                    None => {
                        let r = old_of_new.len() as u32;
                        old_of_new.push(v as u32);
                        grid.entry(k).or_default().push(r);
                        r
                    }
                };
            }
        } else {
            let mut seen: HashMap<[u64; 3], u32> = HashMap::with_capacity(n);
            for (v, p) in self.positions().iter().enumerate() {
                rep_of[v] = *seen.entry(position_key(p)).or_insert_with(|| {
                    old_of_new.push(v as u32);
                    old_of_new.len() as u32 - 1
                });
            }
        }
        let faces = self
            .faces()
            .iter()
            .map(|t| t.map(|v| rep_of[v as usize]))
            .collect();
        let removed = n - old_of_new.len();
        (
            self.reindexed(&old_of_new, faces),
            RepairReport {
                vertices_removed: removed,
                faces_removed: 0,
            },
        )
    }

    /// Removes degenerate faces (see [`TriMesh::degenerate_faces`]) and then any vertex
    /// left unreferenced.
    pub fn drop_degenerate_faces(&self, rel_eps: f64) -> (TriMesh, RepairReport) {
        let bad: std::collections::HashSet<u32> =
            self.degenerate_faces(rel_eps).into_iter().collect();
        let (m, _) = self.submesh(|f| !bad.contains(&(f as u32)));
        let report = RepairReport {
            vertices_removed: self.vertex_count() - m.vertex_count(),
            faces_removed: bad.len(),
        };
        (m, report)
    }

    /// Keeps the connected component with the most faces (the first such on a tie).
    pub fn largest_component(&self) -> (TriMesh, RepairReport) {
        let topo = self.topology();
        let best = topo
            .components()
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.faces.cmp(&b.1.faces).then(b.0.cmp(&a.0)))
            .map(|(i, _)| i as u32);
        let comp = topo.face_component();
        let (m, _) = self.submesh(|f| Some(comp[f]) == best);
        let report = RepairReport {
            vertices_removed: self.vertex_count() - m.vertex_count(),
            faces_removed: self.face_count() - m.face_count(),
        };
        (m, report)
    }

    /// Removes vertices no face uses.
    pub fn remove_unreferenced_vertices(&self) -> (TriMesh, RepairReport) {
        let (m, _) = self.submesh(|_| true);
        let report = RepairReport {
            vertices_removed: self.vertex_count() - m.vertex_count(),
            faces_removed: 0,
        };
        (m, report)
    }
}
