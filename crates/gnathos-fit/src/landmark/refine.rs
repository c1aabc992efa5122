//! Landmark refinement by the template's local geometry: after the deformation, each predicted
//! landmark moves to the nearby target point whose surface normal matches the template's normal
//! at that landmark, carried into the target frame by the registration's local rotation.
//!
//! Why normals: most mandibular landmarks are *critical points of a height function* `h = d·p`
//! restricted to the surface, for an anatomical direction `d` — maxima (coronion: highest point
//! of the coronoid, `d` superior; condylion; pogonion, `d` anterior), minima (menton) or saddles
//! (sigmoid notch: lowest point of the notch curve, the highest across the ridge; the deepest
//! points of the ramus border concavities). A point is critical for `h` exactly where the
//! surface normal is `±d`. The template's own normal at its landmark therefore carries the
//! landmark's definition, without naming it; on the target the point with the same normal, near
//! the deformed prediction, satisfies the same definition. Where the normal varies quickly (tips,
//! crests, the gonial angle) this localises the point sharply; on flat or uniformly curved
//! stretches (a foramen on the flat ramus, a point along the lower border) the normal term is
//! flat and the distance prior keeps the prediction where the deformation put it.
//!
//! For one prediction `p₀` of the template landmark `l`:
//!
//! ```text
//!   n_l   template normal at l (vertex normals smoothed over `normal_radius`)
//!   R     rotation of the registration near l: Kabsch of the template samples within
//!         `frame_radius` of l onto their similarity + CPD images
//!   d     = R n_l
//!   E(v)  = (1 − n(v)·d) / (1 − cos τ) + ‖v − p₀‖² / ρ²     over target vertices v of the
//!         connected patch within `search_radius` of p₀ (n: smoothed target normals)
//!   p     = Σ a_v e^{−E(v)} v / Σ a_v e^{−E(v)}  (a_v vertex area), projected onto the surface
//! ```
//!
//! The soft minimum (a Gibbs mean at temperature 1) is used instead of the arg-min so that flat
//! cost regions give their centre, not an arbitrary vertex, and the result varies smoothly with
//! the inputs. Lengths are fractions of the target's RMS radius (scale-free; the defaults in mm
//! below are for an adult mandible, RMS radius about 38 mm).

use gnathos_mesh::nalgebra::{Matrix3, Point3, Vector3};
use gnathos_mesh::TriMesh;

use crate::kabsch::rotation_from_cross_covariance;

/// Settings of the normal-matching refinement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefineOptions {
    /// Radius of the searched patch around the prediction, × the target RMS radius (default
    /// 0.2, about 8 mm).
    pub search_radius: f64,
    /// Distance scale ρ of the prior, × the target RMS radius (default 0.12, about 4.5 mm).
    pub distance_scale: f64,
    /// Angle tolerance τ of the normal term, degrees (default 15).
    pub angle_tolerance_deg: f64,
    /// Radius over which vertex normals are averaged, × the RMS radius (default 0.05, about
    /// 2 mm; at least the vertex's one-ring).
    pub normal_radius: f64,
    /// Radius of the template neighbourhood whose motion gives the local rotation, × the
    /// template RMS radius (default 0.3, about 11 mm).
    pub frame_radius: f64,
}

impl Default for RefineOptions {
    fn default() -> Self {
        Self {
            search_radius: 0.2,
            distance_scale: 0.12,
            angle_tolerance_deg: 15.0,
            normal_radius: 0.05,
            frame_radius: 0.3,
        }
    }
}

impl RefineOptions {
    /// Checks the ranges; the message names the bad field.
    pub fn validate(&self) -> Result<(), String> {
        let pos = |v: f64| v > 0.0 && v.is_finite();
        if !pos(self.search_radius) || !pos(self.distance_scale) || !pos(self.normal_radius) {
            return Err(format!(
                "refinement radii must be positive (search {}, distance {}, normal {})",
                self.search_radius, self.distance_scale, self.normal_radius
            ));
        }
        if !pos(self.frame_radius) {
            return Err(format!(
                "refinement frame_radius must be positive, got {}",
                self.frame_radius
            ));
        }
        if !(self.angle_tolerance_deg > 0.0 && self.angle_tolerance_deg < 90.0) {
            return Err(format!(
                "refinement angle_tolerance_deg must be in (0, 90), got {}",
                self.angle_tolerance_deg
            ));
        }
        Ok(())
    }
}

/// Per-vertex areas (a third of each incident face's area).
pub fn vertex_areas(mesh: &TriMesh) -> Vec<f64> {
    let mut a = vec![0.0; mesh.vertex_count()];
    for (f, tri) in mesh.faces().iter().enumerate() {
        let third = mesh.face_area(f) / 3.0;
        for &v in tri {
            a[v as usize] += third;
        }
    }
    a
}

/// Vertex normals averaged (area-weighted) over the vertices reachable through edges within
/// `radius` of each vertex (at least the one-ring), unit length.
pub fn smoothed_vertex_normals(mesh: &TriMesh, areas: &[f64], radius: f64) -> Vec<Vector3<f64>> {
    let raw = mesh.vertex_normals();
    let topo = mesh.topology();
    let pos = mesh.positions();
    let r2 = radius * radius;
    let mut stamp = vec![u32::MAX; mesh.vertex_count()];
    let mut stack = Vec::new();
    (0..mesh.vertex_count())
        .map(|v| {
            let centre = pos[v];
            let mut sum = raw[v] * areas[v];
            stamp[v] = v as u32;
            stack.clear();
            for &u in topo.vertex_neighbors(v as u32) {
                if stamp[u as usize] != v as u32 {
                    stamp[u as usize] = v as u32;
                    stack.push(u);
                }
            }
            while let Some(u) = stack.pop() {
                let u = u as usize;
                sum += raw[u] * areas[u];
                for &w in topo.vertex_neighbors(u as u32) {
                    let wi = w as usize;
                    if stamp[wi] != v as u32 && (pos[wi] - centre).norm_squared() <= r2 {
                        stamp[wi] = v as u32;
                        stack.push(w);
                    }
                }
            }
            let l = sum.norm();
            if l > 0.0 {
                sum / l
            } else {
                raw[v]
            }
        })
        .collect()
}

/// The smoothed normal at a point of the surface: barycentric blend of its face's vertices'
/// smoothed normals (closest point of `p`), unit length.
pub fn normal_at(
    mesh: &TriMesh,
    smoothed: &[Vector3<f64>],
    p: &Point3<f64>,
) -> Option<Vector3<f64>> {
    let c = mesh.bvh().closest_point(p)?;
    let f = mesh.faces()[c.surface_point.face as usize];
    let n: Vector3<f64> = (0..3)
        .map(|i| smoothed[f[i] as usize] * c.surface_point.bary[i])
        .sum();
    let l = n.norm();
    (l > 0.0).then(|| n / l)
}

/// The rotation that best carries `from` onto `to` (Kabsch without translation output), or
/// `None` with fewer than 3 points or a degenerate spread.
pub fn local_rotation(from: &[Point3<f64>], to: &[Point3<f64>]) -> Option<Matrix3<f64>> {
    if from.len() < 3 || from.len() != to.len() {
        return None;
    }
    let n = from.len() as f64;
    let cf: Vector3<f64> = from.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n;
    let ct: Vector3<f64> = to.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n;
    let mut h = Matrix3::zeros();
    for (a, b) in from.iter().zip(to) {
        h += (b.coords - ct) * (a.coords - cf).transpose();
    }
    let (r, _, sv) = rotation_from_cross_covariance(&h);
    // Two non-zero singular values are needed for a unique rotation (points not collinear).
    let mut s = [sv.x, sv.y, sv.z];
    s.sort_by(f64::total_cmp);
    (s[1] > 1e-9 * s[2].max(f64::MIN_POSITIVE)).then_some(r)
}

/// A target prepared for refinement: vertex areas and smoothed normals.
#[derive(Debug, Clone)]
pub struct RefineSurface {
    /// Vertex areas.
    pub areas: Vec<f64>,
    /// Smoothed unit vertex normals.
    pub normals: Vec<Vector3<f64>>,
}

impl RefineSurface {
    /// Precomputes areas and normals smoothed over `normal_radius` mm.
    pub fn new(mesh: &TriMesh, normal_radius: f64) -> Self {
        let areas = vertex_areas(mesh);
        let normals = smoothed_vertex_normals(mesh, &areas, normal_radius);
        Self { areas, normals }
    }
}

/// The refined position of a prediction `start` (on or near the target surface) whose template
/// normal, carried into the target frame, is `direction` (unit). `search` and `rho` are in mm.
/// Returns the new point on the surface, or `None` when the surface is empty.
pub fn refine_point(
    mesh: &TriMesh,
    surface: &RefineSurface,
    start: &Point3<f64>,
    direction: &Vector3<f64>,
    search: f64,
    rho: f64,
    angle_tolerance_deg: f64,
) -> Option<Point3<f64>> {
    let c = mesh.bvh().closest_point(start)?;
    let face = mesh.faces()[c.surface_point.face as usize];
    let pos = mesh.positions();
    let seed = *face
        .iter()
        .min_by(|&&a, &&b| {
            (pos[a as usize] - c.position)
                .norm_squared()
                .total_cmp(&(pos[b as usize] - c.position).norm_squared())
        })
        .unwrap_or(&face[0]);
    let topo = mesh.topology();
    let s2 = search * search;
    let denominator = 1.0 - angle_tolerance_deg.to_radians().cos();
    let inv_rho2 = 1.0 / (rho * rho);
    let mut seen = std::collections::HashSet::new();
    let mut stack = vec![seed];
    seen.insert(seed);
    let mut patch = Vec::new();
    while let Some(v) = stack.pop() {
        patch.push(v);
        for &w in topo.vertex_neighbors(v) {
            if (pos[w as usize] - c.position).norm_squared() <= s2 && seen.insert(w) {
                stack.push(w);
            }
        }
    }
    patch.sort_unstable();
    let energies: Vec<f64> = patch
        .iter()
        .map(|&v| {
            let v = v as usize;
            (1.0 - surface.normals[v].dot(direction)) / denominator
                + (pos[v] - c.position).norm_squared() * inv_rho2
        })
        .collect();
    let e0 = energies.iter().copied().fold(f64::INFINITY, f64::min);
    let mut sum = Vector3::zeros();
    let mut weight = 0.0;
    for (&v, e) in patch.iter().zip(&energies) {
        let w = surface.areas[v as usize] * (e0 - e).exp();
        sum += pos[v as usize].coords * w;
        weight += w;
    }
    if weight.is_nan() || weight <= 0.0 {
        return Some(c.position);
    }
    let mean = Point3::from(sum / weight);
    mesh.bvh().closest_point(&mean).map(|q| q.position)
}
