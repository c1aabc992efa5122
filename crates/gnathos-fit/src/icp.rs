//! Trimmed point-to-plane ICP (rigid) of a source surface onto a target surface.
//!
//! Chen & Medioni (1992) point-to-plane with the small-angle linearisation (Low 2004), trimmed
//! as in Chetverikov et al. (2002): each iteration
//! 1. maps every source vertex `xᵢ = T pᵢ`, finds its closest point `cᵢ` on the target (the
//!    target's BVH) and the target normal `nᵢ` there (barycentric blend of the target's
//!    angle-weighted vertex normals, normalised);
//! 2. keeps the `trim_fraction` of pairs with the smallest `‖xᵢ − cᵢ‖` (and within
//!    `max_distance`, if set);
//! 3. solves `min Σ ((xᵢ − cᵢ)·nᵢ + ω·((xᵢ − g) × nᵢ) + τ·nᵢ)²` for `(ω, τ)` (6×6 normal
//!    equations solved by SVD, so directions the surface does not constrain — e.g. spinning a
//!    sphere — get a zero step instead of a blow-up), about the centroid `g` of the kept points;
//! 4. applies the exact rotation `exp([ω]×)` about `g` and the translation `τ`.
//!
//! Stops when the step moves no kept point by more than `tolerance` mm (converged) or after
//! `max_iterations`.

use gnathos_mesh::nalgebra::{Matrix6, Point3, Vector3, Vector6};
use gnathos_mesh::TriMesh;
use rayon::prelude::*;

use crate::transform::{rotation_matrix, Transform, TransformKind};

/// ICP settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IcpOptions {
    /// Iteration cap (default 50).
    pub max_iterations: usize,
    /// Fraction of correspondences kept, the closest ones (default 0.9).
    pub trim_fraction: f64,
    /// Convergence: largest displacement of a kept point in one step, mm (default 1e-6).
    pub tolerance: f64,
    /// Ignore pairs farther apart than this, mm (default: no limit).
    pub max_distance: Option<f64>,
}

impl Default for IcpOptions {
    fn default() -> Self {
        Self {
            max_iterations: 50,
            trim_fraction: 0.9,
            tolerance: 1e-6,
            max_distance: None,
        }
    }
}

/// Why ICP could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IcpError {
    /// A mesh has no vertices / faces.
    #[error("ICP needs a source with vertices and a target with faces ({which} is empty)")]
    Empty {
        /// `source` or `target`.
        which: &'static str,
    },
    /// Option out of range.
    #[error("ICP option {name} = {value} is out of range ({expected})")]
    BadOption {
        /// Option name.
        name: &'static str,
        /// Given value.
        value: f64,
        /// What is accepted.
        expected: &'static str,
    },
    /// Too few correspondences survived the trimming.
    #[error("only {kept} correspondences within max_distance; ICP needs at least 6 (raise max_distance or improve the initial alignment)")]
    TooFewPairs {
        /// Number kept.
        kept: usize,
    },
}

/// ICP outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct IcpResult {
    /// Final `target_from_source` (refinement ∘ initial).
    pub transform: Transform,
    /// Iterations run.
    pub iterations: usize,
    /// Whether the convergence criterion was met.
    pub converged: bool,
    /// Point-to-plane RMS of the kept pairs at each iteration (before its step), mm.
    pub rms_history: Vec<f64>,
    /// Point-to-point RMS of the kept pairs at the final pose, mm.
    pub rms_point_to_point: f64,
    /// Point-to-plane RMS of the kept pairs at the final pose, mm.
    pub rms_point_to_plane: f64,
}

struct Pair {
    x: Point3<f64>,
    n: Vector3<f64>,
    d: f64,
    r: f64,
}

fn pairs(
    source: &[Point3<f64>],
    target: &TriMesh,
    normals: &[Vector3<f64>],
    t: &Transform,
) -> Vec<Pair> {
    let bvh = target.bvh();
    source
        .par_iter()
        .filter_map(|p| {
            let x = t.apply_point(p);
            let c = bvh.closest_point(&x)?;
            let corners = target.faces()[c.surface_point.face as usize];
            let b = c.surface_point.bary;
            let mut n: Vector3<f64> = (0..3).map(|k| normals[corners[k] as usize] * b[k]).sum();
            let l = n.norm();
            if l > 0.0 {
                n /= l;
            } else {
                let fc = target.face_cross(c.surface_point.face as usize);
                let lf = fc.norm();
                if lf == 0.0 {
                    return None;
                }
                n = fc / lf;
            }
            Some(Pair {
                x,
                n,
                d: c.distance,
                r: (x - c.position).dot(&n),
            })
        })
        .collect()
}

fn keep(mut all: Vec<Pair>, options: &IcpOptions) -> Vec<Pair> {
    if let Some(m) = options.max_distance {
        all.retain(|p| p.d <= m);
    }
    let k = ((all.len() as f64 * options.trim_fraction).ceil() as usize).min(all.len());
    if k > 0 && k < all.len() {
        all.select_nth_unstable_by(k - 1, |a, b| a.d.total_cmp(&b.d));
        all.truncate(k);
    }
    all
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for x in v {
        s += x * x;
        n += 1;
    }
    if n == 0 {
        0.0
    } else {
        (s / n as f64).sqrt()
    }
}

/// Refines `initial` (`target_from_source`) by trimmed point-to-plane ICP of `source`'s
/// vertices onto `target`'s surface (module docs).
pub fn icp(
    source: &TriMesh,
    target: &TriMesh,
    initial: &Transform,
    options: &IcpOptions,
) -> Result<IcpResult, IcpError> {
    if source.vertex_count() == 0 {
        return Err(IcpError::Empty { which: "source" });
    }
    if target.face_count() == 0 {
        return Err(IcpError::Empty { which: "target" });
    }
    if !(options.trim_fraction > 0.0 && options.trim_fraction <= 1.0) {
        return Err(IcpError::BadOption {
            name: "trim_fraction",
            value: options.trim_fraction,
            expected: "0 < trim_fraction ≤ 1",
        });
    }
    if options.tolerance.is_nan() || options.tolerance < 0.0 {
        return Err(IcpError::BadOption {
            name: "tolerance",
            value: options.tolerance,
            expected: "≥ 0 mm",
        });
    }
    let normals = target.vertex_normals();
    let pts = source.positions();
    let mut t = initial.clone();
    let mut history = Vec::new();
    let mut converged = false;
    let mut iterations = 0;
    while iterations < options.max_iterations {
        let kept = keep(pairs(pts, target, &normals, &t), options);
        if kept.len() < 6 {
            return Err(IcpError::TooFewPairs { kept: kept.len() });
        }
        history.push(rms(kept.iter().map(|p| p.r)));
        let g =
            Point3::from(kept.iter().map(|p| p.x.coords).sum::<Vector3<f64>>() / kept.len() as f64);
        let mut ata = Matrix6::zeros();
        let mut atb = Vector6::zeros();
        for p in &kept {
            let c = (p.x - g).cross(&p.n);
            let j = Vector6::new(c.x, c.y, c.z, p.n.x, p.n.y, p.n.z);
            ata += j * j.transpose();
            atb -= j * p.r;
        }
        let scale = ata.amax().max(f64::MIN_POSITIVE);
        let Ok(step) = ata.svd(true, true).solve(&atb, 1e-10 * scale) else {
            break;
        };
        let omega = Vector3::new(step[0], step[1], step[2]);
        let tau = Vector3::new(step[3], step[4], step[5]);
        let angle = omega.norm();
        let r = if angle > 0.0 {
            rotation_matrix(&(omega / angle), angle)
        } else {
            gnathos_mesh::nalgebra::Matrix3::identity()
        };
        let trans = g.coords + tau - r * g.coords;
        let delta = Transform::from_parts(TransformKind::Rigid, &r, &trans);
        let moved = kept
            .iter()
            .map(|p| (delta.apply_point(&p.x) - p.x).norm())
            .fold(0.0, f64::max);
        let kind = t.kind;
        t = delta.compose(&t);
        t.kind = kind;
        iterations += 1;
        if moved <= options.tolerance {
            converged = true;
            break;
        }
    }
    let kept = keep(pairs(pts, target, &normals, &t), options);
    Ok(IcpResult {
        transform: t,
        iterations,
        converged,
        rms_history: history,
        rms_point_to_point: rms(kept.iter().map(|p| p.d)),
        rms_point_to_plane: rms(kept.iter().map(|p| p.r)),
    })
}
