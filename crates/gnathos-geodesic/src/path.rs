//! Shortest geodesic paths as polylines on the surface.
//!
//! The path is traced backwards through the windows of an exact propagation
//! ([`crate::exact`]): from the target, the straight line towards the window's unfolded
//! source crosses the window's edge; from that crossing the parent window continues, until
//! a pseudo-source vertex (then that vertex's own window chain) or the source is reached.
//! Consecutive points share a face, so every segment lies on the surface and the polyline
//! length equals the geodesic distance (up to rounding).

use gnathos_mesh::{SurfacePoint, TriMesh};
use nalgebra::Point3;

use crate::error::GeodesicError;
use crate::exact::engine::Origin;
use crate::exact::{ExactField, ExactSolver};

/// Where a path point lies on the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathLocation {
    /// At a mesh vertex.
    Vertex(u32),
    /// On the edge between `vertices[0]` and `vertices[1]`, at fraction `t` from the first.
    Edge {
        /// The edge's end vertices.
        vertices: [u32; 2],
        /// Fraction along the edge from `vertices[0]`, in `[0, 1]`.
        t: f64,
    },
    /// Inside a face (the source or the target).
    Face(SurfacePoint),
}

/// A shortest path on the surface, from source to target.
#[derive(Debug, Clone, PartialEq)]
pub struct GeodesicPath {
    /// The polyline's points in 3D, from the source to the target.
    pub points: Vec<Point3<f64>>,
    /// Where each point lies (same length as `points`).
    pub locations: Vec<PathLocation>,
    /// Length of the polyline (mesh units).
    pub length: f64,
}

/// The exact shortest path from `from` to `to` (propagation stopped once `to` is settled).
///
/// Errors when the points are invalid or lie on different connected components.
pub fn path(
    solver: &ExactSolver<'_>,
    from: &SurfacePoint,
    to: &SurfacePoint,
) -> Result<GeodesicPath, GeodesicError> {
    let field = solver.field_until(from, to)?;
    field.path_to(to)
}

/// The exact shortest paths from `from` to each of `to`, from **one** propagation stopped
/// once every valid target is settled (cheaper than one [`path`] per target when the
/// targets share the source). Each entry is that target's path, or why there is none (an
/// invalid point, another connected component); the same paths as [`path`] up to rounding.
pub fn paths_from(
    solver: &ExactSolver<'_>,
    from: &SurfacePoint,
    to: &[SurfacePoint],
) -> Vec<Result<GeodesicPath, GeodesicError>> {
    let mesh = solver.mesh();
    let check = |t: &SurfacePoint| -> Result<(), GeodesicError> {
        crate::error::check_point(mesh, from)?;
        crate::error::check_point(mesh, t)?;
        crate::error::check_same_component(mesh, &[*from, *t])
    };
    let checks: Vec<Result<(), GeodesicError>> = to.iter().map(check).collect();
    let valid: Vec<SurfacePoint> = to
        .iter()
        .zip(&checks)
        .filter(|(_, c)| c.is_ok())
        .map(|(t, _)| *t)
        .collect();
    let field = if valid.is_empty() {
        None
    } else {
        Some(solver.field_until_all(from, &valid))
    };
    to.iter()
        .zip(checks)
        .map(|(t, c)| {
            c?;
            match &field {
                Some(Ok(f)) => f.path_to(t),
                Some(Err(e)) => Err(e.clone()),
                None => unreachable!("a valid target makes a field"),
            }
        })
        .collect()
}

/// Convenience: builds a solver for `mesh` and returns the path.
pub fn path_on(
    mesh: &TriMesh,
    from: &SurfacePoint,
    to: &SurfacePoint,
) -> Result<GeodesicPath, GeodesicError> {
    path(&ExactSolver::new(mesh), from, to)
}

/// A point as vertex weights (up to three vertices).
#[derive(Debug, Clone, Copy)]
struct Weights {
    v: [u32; 3],
    w: [f64; 3],
    n: usize,
}

impl Weights {
    fn in_face(&self, fv: &[u32; 3]) -> [f64; 3] {
        let mut b = [0.0; 3];
        for c in 0..3 {
            for i in 0..self.n {
                if self.v[i] == fv[c] {
                    b[c] += self.w[i];
                }
            }
        }
        b
    }
}

pub(crate) fn trace(
    field: &ExactField<'_, '_>,
    to: &SurfacePoint,
) -> Result<GeodesicPath, GeodesicError> {
    let mesh = field.solver().mesh();
    let geo = field.geo();
    let pos = mesh.positions();
    let (d, mut origin, bary) = field.evaluate(to);
    if !d.is_finite() {
        return Err(GeodesicError::Solver(format!(
            "no surface path reaches the target {to:?} from the source"
        )));
    }
    let fv = geo.faces[to.face as usize];
    let mut points = vec![to.position(mesh)];
    let mut locations = vec![match to.as_vertex(mesh, 1e-12) {
        Some(v) => PathLocation::Vertex(v),
        None => PathLocation::Face(SurfacePoint {
            face: to.face,
            bary,
        }),
    }];
    let mut cur = Weights {
        v: fv,
        w: bary,
        n: 3,
    };
    let limit = 4 * (field.ws.windows.len() + mesh.vertex_count()) + 16;
    for _ in 0..limit {
        match origin {
            Origin::None => {
                return Err(GeodesicError::Solver(
                    "path backtrace lost its way (no origin recorded)".into(),
                ))
            }
            Origin::Source(i) => {
                let s = field.sources[i as usize];
                let sp = SurfacePoint {
                    face: s.face,
                    bary: s.bary,
                };
                points.push(sp.position(mesh));
                locations.push(match s.vertex {
                    Some(v) => PathLocation::Vertex(v),
                    None => PathLocation::Face(sp),
                });
                return Ok(finish(points, locations));
            }
            Origin::Vertex(v) => {
                points.push(pos[v as usize]);
                locations.push(PathLocation::Vertex(v));
                cur = Weights {
                    v: [v, v, v],
                    w: [1.0, 0.0, 0.0],
                    n: 1,
                };
                let next = field.ws.pred[v as usize];
                if next == Origin::Vertex(v) {
                    return Err(GeodesicError::Solver("path backtrace loops".into()));
                }
                origin = next;
            }
            Origin::Window(wi) => {
                let w = &field.ws.windows[wi as usize];
                let f = w.face;
                let side = w.side as usize;
                let fvw = geo.faces[f as usize];
                let b = cur.in_face(&fvw);
                let p2 = geo.bary_to_frame(f, side, &b);
                let (_, t) = w.eval(p2);
                let l = geo.side_len[3 * f as usize + side];
                let s = if l > 0.0 {
                    (t / l).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let (a, c) = (fvw[side], fvw[(side + 1) % 3]);
                let p =
                    Point3::from(pos[a as usize].coords * (1.0 - s) + pos[c as usize].coords * s);
                points.push(p);
                locations.push(PathLocation::Edge {
                    vertices: [a, c],
                    t: s,
                });
                cur = Weights {
                    v: [a, c, c],
                    w: [1.0 - s, s, 0.0],
                    n: 2,
                };
                origin = w.parent;
            }
        }
    }
    Err(GeodesicError::Solver(
        "path backtrace did not reach the source".into(),
    ))
}

fn finish(mut points: Vec<Point3<f64>>, mut locations: Vec<PathLocation>) -> GeodesicPath {
    points.reverse();
    locations.reverse();
    // Drop consecutive duplicates (a vertex source is also the first pseudo-source).
    let mut p2 = Vec::with_capacity(points.len());
    let mut l2 = Vec::with_capacity(points.len());
    for (p, l) in points.into_iter().zip(locations) {
        if p2
            .last()
            .is_some_and(|q: &Point3<f64>| (q - p).norm() == 0.0)
        {
            continue;
        }
        p2.push(p);
        l2.push(l);
    }
    let length = p2.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    GeodesicPath {
        points: p2,
        locations: l2,
        length,
    }
}
