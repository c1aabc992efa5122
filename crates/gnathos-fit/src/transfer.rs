//! Template landmark transfer: register a template mandible (mesh + landmarks) onto a target
//! mesh in an arbitrary frame, then carry each template landmark to the closest target point.
//!
//! Steps (all automatic, deterministic):
//!
//! 1. **Coarse alignment.** Area-weighted moments of both surfaces (triangle centroids weighted
//!    by area, so the result does not depend on mesh density): centroid, principal axes
//!    `E` (columns, descending variance, `det E = +1`) and RMS radius. Every one of the 24
//!    signed axis permutations `P` with `det P = +1` gives a start
//!    `x ↦ s R (x − c_template) + c_target`, `R = E_target P E_templateᵀ`,
//!    `s = rms_target / rms_template`.
//! 2. **Similarity ICP** per start (symmetric, trimmed): template samples → closest target
//!    point and target samples → closest template point (through the inverse map), each
//!    direction trimmed to its `trim_fraction` closest pairs, one Umeyama fit
//!    ([`crate::umeyama`]) over both. Symmetric pairs keep the scale from collapsing onto a part
//!    of the target. The start with the lowest final symmetric trimmed RMS wins; the
//!    runner-up's RMS is reported so an ambiguous choice is visible.
//! 3. **Affine refinement** (optional): the same symmetric iterations with a least-squares
//!    affine fit ([`crate::fit_affine`]), starting from the winning similarity.
//! 4. **Transfer.** Each placed template landmark is mapped and snapped to the closest target
//!    surface point (BVH); the snap distance is its *residual*.
//!
//! ICP after Besl & McKay (1992); Umeyama (1991). Millimetres in, millimetres out.

use gnathos_mesh::nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};
use gnathos_mesh::{LandmarkSet, SurfacePoint, TriMesh};

use crate::affine::fit_affine;
use crate::error::FitError;
use crate::transform::{Transform, TransformKind};
use crate::umeyama::umeyama;

/// Options of [`transfer_landmarks`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransferOptions {
    /// At most this many vertices of each mesh are used as ICP samples (evenly strided).
    pub max_samples: usize,
    /// Similarity ICP iterations for each of the 24 coarse starts.
    pub coarse_iterations: usize,
    /// Further similarity ICP iterations on the winning start.
    pub final_iterations: usize,
    /// Affine refinement iterations after the similarity (0: no affine stage).
    pub affine_iterations: usize,
    /// Fraction of the closest pairs kept in each direction, in (0, 1].
    pub trim_fraction: f64,
    /// Stop an ICP stage when the RMS changes by less than this, mm.
    pub tolerance: f64,
}

impl Default for TransferOptions {
    /// 2000 samples, 12 coarse + 60 final similarity iterations, 20 affine, 80 % trim, 1e-9 mm.
    fn default() -> Self {
        Self {
            max_samples: 2000,
            coarse_iterations: 12,
            final_iterations: 60,
            affine_iterations: 20,
            trim_fraction: 0.8,
            tolerance: 1e-9,
        }
    }
}

/// Why a transfer failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TransferError {
    /// A mesh has no faces or zero area.
    #[error("the {which} mesh has no faces of positive area; landmark transfer needs a surface")]
    EmptyMesh {
        /// `template` or `target`.
        which: &'static str,
    },
    /// The template landmark set has no placed landmark.
    #[error("the template landmark set has no placed landmark to transfer")]
    NoLandmarks,
    /// `trim_fraction` outside (0, 1] or `max_samples` below 4.
    #[error("invalid transfer options: {0}")]
    Options(String),
    /// A closed-form fit inside ICP failed.
    #[error("ICP fit failed during landmark transfer: {0}")]
    Fit(#[from] FitError),
    /// The registration produced a singular or non-finite map.
    #[error("landmark transfer: the registration became degenerate (singular or non-finite map) at the {stage} stage")]
    Degenerate {
        /// Which stage.
        stage: &'static str,
    },
}

/// One coarse start and how it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Hypothesis {
    /// The signed permutation `P` applied between the principal axes (rows).
    pub axes: [[i8; 3]; 3],
    /// Symmetric trimmed RMS after its similarity ICP, mm.
    pub rms: f64,
}

/// One transferred landmark.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferredLandmark {
    /// Landmark id.
    pub id: String,
    /// Mapped template position before snapping, target frame.
    pub mapped: Point3<f64>,
    /// Closest target surface point.
    pub surface_point: SurfacePoint,
    /// Its position.
    pub position: Point3<f64>,
    /// Distance mapped → snapped, mm.
    pub residual: f64,
}

/// The result of [`transfer_landmarks`].
#[derive(Debug, Clone)]
pub struct LandmarkTransfer {
    /// The winning similarity `target_from_template` (scale set).
    pub similarity: Transform,
    /// The final map `target_from_template` (the affine refinement if enabled, else the similarity).
    pub target_from_template: Transform,
    /// Symmetric trimmed RMS of the similarity, mm.
    pub similarity_rms: f64,
    /// Symmetric trimmed RMS of the final map, mm.
    pub final_rms: f64,
    /// All 24 starts, in the order tried.
    pub hypotheses: Vec<Hypothesis>,
    /// Index of the winner in `hypotheses`.
    pub chosen: usize,
    /// The landmarks on the target (template ids; frame none — the target's arbitrary frame;
    /// the template's units); unplaced template landmarks stay unplaced.
    pub landmarks: LandmarkSet,
    /// Per placed landmark details.
    pub transferred: Vec<TransferredLandmark>,
}

impl LandmarkTransfer {
    /// RMS of the landmark residuals, mm.
    pub fn residual_rms(&self) -> f64 {
        let n = self.transferred.len().max(1) as f64;
        (self
            .transferred
            .iter()
            .map(|t| t.residual.powi(2))
            .sum::<f64>()
            / n)
            .sqrt()
    }

    /// Largest landmark residual, mm.
    pub fn residual_max(&self) -> f64 {
        self.transferred
            .iter()
            .map(|t| t.residual)
            .fold(0.0, f64::max)
    }

    /// RMS of the runner-up start divided by the winner's (≫ 1: unambiguous; ≈ 1: ambiguous).
    pub fn runner_up_ratio(&self) -> f64 {
        let best = self.hypotheses[self.chosen].rms;
        let second = self
            .hypotheses
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != self.chosen)
            .map(|(_, h)| h.rms)
            .fold(f64::INFINITY, f64::min);
        if best > 0.0 {
            second / best
        } else {
            f64::INFINITY
        }
    }

    /// A template direction (e.g. superior +z of an RAS template) mapped into the target, unit length.
    pub fn map_direction(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let m = self.target_from_template.apply_vector(v);
        let n = m.norm();
        if n > 0.0 {
            m / n
        } else {
            m
        }
    }
}

/// Area-weighted centroid, principal axes (columns, descending variance, det +1) and RMS radius.
struct Moments {
    centroid: Point3<f64>,
    axes: Matrix3<f64>,
    rms: f64,
}

fn moments(mesh: &TriMesh, which: &'static str) -> Result<Moments, TransferError> {
    let mut area = 0.0;
    let mut first = Vector3::zeros();
    for f in 0..mesh.face_count() {
        let [a, b, c] = mesh.triangle(f);
        let w = mesh.face_area(f);
        area += w;
        first += w * (a.coords + b.coords + c.coords) / 3.0;
    }
    if !(area > 0.0 && area.is_finite()) {
        return Err(TransferError::EmptyMesh { which });
    }
    let centroid = Point3::from(first / area);
    // Exact second moment of a triangle about the centroid:
    // (1/12)(Σ dᵢdᵢᵀ + (Σdᵢ)(Σdᵢ)ᵀ) · area, with dᵢ the corners relative to the centroid.
    let mut cov = Matrix3::zeros();
    for f in 0..mesh.face_count() {
        let [a, b, c] = mesh.triangle(f);
        let w = mesh.face_area(f);
        let d = [a - centroid, b - centroid, c - centroid];
        let s = d[0] + d[1] + d[2];
        let mut m = s * s.transpose();
        for di in &d {
            m += di * di.transpose();
        }
        cov += m * (w / 12.0);
    }
    cov /= area;
    let eig = SymmetricEigen::new(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
    let mut axes = Matrix3::zeros();
    for (k, &i) in order.iter().enumerate() {
        axes.set_column(k, &eig.eigenvectors.column(i));
    }
    if axes.determinant() < 0.0 {
        let c = -axes.column(2);
        axes.set_column(2, &c);
    }
    let rms = cov.trace().sqrt();
    if !(rms > 0.0 && rms.is_finite()) {
        return Err(TransferError::EmptyMesh { which });
    }
    Ok(Moments {
        centroid,
        axes,
        rms,
    })
}

/// The 24 signed permutation matrices with determinant +1.
fn rotations() -> Vec<[[i8; 3]; 3]> {
    let perms = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let mut out = Vec::with_capacity(24);
    for p in perms {
        for signs in 0..8u8 {
            let mut m = [[0i8; 3]; 3];
            for (i, row) in m.iter_mut().enumerate() {
                row[p[i]] = if signs & (1 << i) != 0 { -1 } else { 1 };
            }
            if to_matrix(&m).determinant() > 0.0 {
                out.push(m);
            }
        }
    }
    out
}

fn to_matrix(m: &[[i8; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| f64::from(m[i][j]))
}

fn samples(mesh: &TriMesh, max: usize) -> Vec<Point3<f64>> {
    let n = mesh.vertex_count();
    let stride = n.div_ceil(max.max(1)).max(1);
    mesh.positions().iter().step_by(stride).copied().collect()
}

/// Keeps the `keep` pairs with the smallest distance; returns the sum of their squared distances.
fn trim(pairs: &mut Vec<(Point3<f64>, Point3<f64>, f64)>, fraction: f64) -> f64 {
    pairs.sort_by(|a, b| a.2.total_cmp(&b.2));
    let keep = ((pairs.len() as f64 * fraction).ceil() as usize).clamp(1, pairs.len().max(1));
    pairs.truncate(keep);
    pairs.iter().map(|p| p.2 * p.2).sum()
}

/// Matched (template, target) points and their symmetric trimmed RMS, mm.
type Pairs = (Vec<Point3<f64>>, Vec<Point3<f64>>, f64);

/// A closed-form fit `target_from_source` over paired points.
type PointFit = fn(&[Point3<f64>], &[Point3<f64>]) -> Result<Transform, FitError>;

struct Problem<'a> {
    template: &'a TriMesh,
    target: &'a TriMesh,
    template_samples: Vec<Point3<f64>>,
    target_samples: Vec<Point3<f64>>,
    options: TransferOptions,
}

impl Problem<'_> {
    /// Symmetric trimmed pairs (template point, target point) under `map`, and their RMS.
    fn pairs(&self, map: &Transform) -> Option<Pairs> {
        let inverse = map.inverse()?;
        let mut forward = Vec::with_capacity(self.template_samples.len());
        for p in &self.template_samples {
            let q = map.apply_point(p);
            let c = self.target.bvh().closest_point(&q)?;
            forward.push((*p, c.position, c.distance));
        }
        let mut backward = Vec::with_capacity(self.target_samples.len());
        for q in &self.target_samples {
            let p = inverse.apply_point(q);
            let c = self.template.bvh().closest_point(&p)?;
            // Distance measured in the target frame.
            let d = (map.apply_point(&c.position) - q).norm();
            backward.push((c.position, *q, d));
        }
        let f = self.options.trim_fraction;
        let sum = trim(&mut forward, f) + trim(&mut backward, f);
        let n = (forward.len() + backward.len()) as f64;
        let rms = (sum / n).sqrt();
        let (src, dst): (Vec<_>, Vec<_>) = forward
            .into_iter()
            .chain(backward)
            .map(|(a, b, _)| (a, b))
            .unzip();
        Some((src, dst, rms))
    }

    /// Runs `iterations` ICP steps with `fit`; returns the map and its symmetric RMS.
    fn icp(
        &self,
        start: Transform,
        iterations: usize,
        fit: PointFit,
        stage: &'static str,
    ) -> Result<(Transform, f64), TransferError> {
        let degenerate = TransferError::Degenerate { stage };
        let mut map = start;
        let (mut src, mut dst, mut rms) = self.pairs(&map).ok_or(degenerate.clone())?;
        for _ in 0..iterations {
            let next = fit(&src, &dst)?;
            if !next.matrix.iter().all(|x| x.is_finite()) {
                return Err(degenerate);
            }
            let Some((s, d, r)) = self.pairs(&next) else {
                return Err(degenerate);
            };
            if r > rms + self.options.tolerance {
                // Worse (trimming changed the pair set): keep the previous map.
                break;
            }
            let converged = rms - r <= self.options.tolerance;
            map = next;
            src = s;
            dst = d;
            rms = r;
            if converged {
                break;
            }
        }
        Ok((map, rms))
    }
}

/// Registers `template` onto `target` and transfers `template_landmarks` (see the module docs).
///
/// The returned landmarks are in the target's frame; their `frame` is left unset because the
/// target's frame is arbitrary.
pub fn transfer_landmarks(
    template: &TriMesh,
    template_landmarks: &LandmarkSet,
    target: &TriMesh,
    options: &TransferOptions,
) -> Result<LandmarkTransfer, TransferError> {
    if !(options.trim_fraction > 0.0 && options.trim_fraction <= 1.0) {
        return Err(TransferError::Options(format!(
            "trim_fraction must be in (0, 1], got {}",
            options.trim_fraction
        )));
    }
    if options.max_samples < 4 {
        return Err(TransferError::Options(format!(
            "max_samples must be at least 4, got {}",
            options.max_samples
        )));
    }
    if !template_landmarks
        .landmarks
        .iter()
        .any(|l| l.position.is_some())
    {
        return Err(TransferError::NoLandmarks);
    }
    let mt = moments(template, "template")?;
    let mg = moments(target, "target")?;
    let problem = Problem {
        template,
        target,
        template_samples: samples(template, options.max_samples),
        target_samples: samples(target, options.max_samples),
        options: *options,
    };
    let scale = mg.rms / mt.rms;
    let mut hypotheses = Vec::with_capacity(24);
    let mut best: Option<(usize, Transform, f64)> = None;
    for (index, axes) in rotations().into_iter().enumerate() {
        let r = mg.axes * to_matrix(&axes) * mt.axes.transpose();
        let t = mg.centroid.coords - scale * r * mt.centroid.coords;
        let mut start = Transform::from_parts(TransformKind::Similarity, &(r * scale), &t);
        start.scale = Some(scale);
        let (map, rms) = problem.icp(start, options.coarse_iterations, umeyama, "coarse")?;
        hypotheses.push(Hypothesis { axes, rms });
        if best.as_ref().is_none_or(|b| rms < b.2) {
            best = Some((index, map, rms));
        }
    }
    let Some((chosen, coarse, _)) = best else {
        return Err(TransferError::Degenerate { stage: "coarse" });
    };
    let (similarity, similarity_rms) =
        problem.icp(coarse, options.final_iterations, umeyama, "similarity")?;
    let (final_map, final_rms) = if options.affine_iterations > 0 {
        let (mut a, r) = problem.icp(
            similarity.clone(),
            options.affine_iterations,
            fit_affine,
            "affine",
        )?;
        a.kind = TransformKind::Affine;
        a.scale = None;
        (a, r)
    } else {
        (similarity.clone(), similarity_rms)
    };
    let mut landmarks = LandmarkSet {
        landmarks: Vec::with_capacity(template_landmarks.len()),
        frame: None,
        units: template_landmarks.units,
        positional: false,
    };
    let mut transferred = Vec::new();
    for l in &template_landmarks.landmarks {
        let Some(p) = l.position else {
            landmarks.push(l.id.clone(), None);
            continue;
        };
        let mapped = final_map.apply_point(&p);
        let c = target
            .bvh()
            .closest_point(&mapped)
            .ok_or(TransferError::EmptyMesh { which: "target" })?;
        landmarks.push(l.id.clone(), Some(c.position));
        transferred.push(TransferredLandmark {
            id: l.id.clone(),
            mapped,
            surface_point: c.surface_point,
            position: c.position,
            residual: c.distance,
        });
    }
    Ok(LandmarkTransfer {
        similarity,
        target_from_template: final_map,
        similarity_rms,
        final_rms,
        hypotheses,
        chosen,
        landmarks,
        transferred,
    })
}
