//! Euclidean distance matrix analysis (EDMA; Lele 1993, Lele & Richtsmeier 1991, 2001) on
//! form matrices of Euclidean **or geodesic** inter-landmark distances.
//!
//! - **Form matrix** FM: the K × K matrix of distances between every pair of a specimen's K
//!   landmarks ([`euclidean_form_matrix`], [`geodesic_form_matrix`], and
//!   [`specimen_form_matrix`] which snaps a landmark set first).
//! - **Mean form** ([`mean_form`]): per entry, from the n specimens' squared distances
//!   `e_i = d_i²` with moments `ê = (1/n) Σ e_i` and `v̂ = (1/n) Σ (e_i − ê)²`, Lele's
//!   method-of-moments estimator under isotropic Gaussian landmark error in D dimensions,
//!   `δ̂² = sqrt(ê² − (D/2)·v̂)` (from E[d²] = δ² + Dσ², Var[d²] = 2Dσ⁴ + 4δ²σ², so that
//!   E² − (D/2)V = δ⁴); when `ê² < (D/2)v̂` the entry falls back to `sqrt(ê)`.
//!   [`MeanFormEstimator::Mean`] is the plain mean of distances (for geodesic matrices, where
//!   the Gaussian model does not hold). The mean form's coordinates, up to a rigid motion,
//!   follow from the centred inner product `B = −½ C Δ² C` (C = I − 11ᵀ/K) by its D leading
//!   eigenpairs ([`mean_form_coordinates`]).
//! - **Form difference matrix** ([`form_difference`]): `FDM = FM_A / FM_B` entrywise over the
//!   K(K−1)/2 distances; **T = max FDM / min FDM** (1 for similar shapes of any size).
//! - **Bootstrap** ([`bootstrap`]): seeded, deterministic. Confidence intervals: resample
//!   each group with replacement, percentile interval of every FDM entry. Test of shape
//!   difference: every specimen's form matrix is divided by its size
//!   `sqrt(mean of squared distances)`, both groups are pooled and resampled with replacement
//!   into groups of the original sizes (the null hypothesis: one shape), and
//!   `p = (1 + #{T* ≥ T_obs}) / (B + 1)`.

use gnathos_geodesic::Method;
use gnathos_mesh::{SurfacePoint, TriMesh};
use nalgebra::{DMatrix, Point3};
use serde::Serialize;

use crate::measure::DistanceMethod;
use crate::snap::{snap_to_surface, SnapOptions};
use crate::stats::SplitMix64;

/// A K × K symmetric matrix of inter-landmark distances (mm).
pub type FormMatrix = DMatrix<f64>;

/// How the mean form is estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum MeanFormEstimator {
    /// Lele's method-of-moments estimator for landmarks in `dimension` dimensions (3 for
    /// Euclidean form matrices of 3D landmarks).
    Moments {
        /// D.
        dimension: usize,
    },
    /// Plain mean of distances.
    Mean,
}

/// EDMA errors.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EdmaError {
    /// No specimens.
    #[error("EDMA needs at least one specimen per group")]
    Empty,
    /// Matrices of different sizes or not square.
    #[error("form matrix {index} is {rows}×{cols}, expected {expected}×{expected}: every specimen needs the same landmarks")]
    Shape {
        /// Specimen index.
        index: usize,
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
        /// Expected size.
        expected: usize,
    },
    /// Fewer than two landmarks or non-finite distances.
    #[error("form matrices need at least 2 landmarks and finite, non-negative distances (specimen {index})")]
    BadValues {
        /// Specimen index.
        index: usize,
    },
    /// A zero distance in the denominator of the FDM.
    #[error("group B's mean form has a zero distance between landmarks {0} and {1}: the form difference is undefined")]
    ZeroDistance(usize, usize),
    /// The geodesic solver failed.
    #[error("geodesic form matrix: {0}")]
    Geodesic(String),
    /// A landmark needed for the form matrix is absent or unplaced.
    #[error("{context}: landmark '{id}' is missing; EDMA needs every landmark on every specimen")]
    MissingLandmark {
        /// Which set.
        context: String,
        /// The id.
        id: String,
    },
    /// Snapping refused the set.
    #[error("{0}")]
    Snap(String),
}

/// The form matrix of one specimen: the landmarks `ids` of `set` snapped to `mesh`, distances
/// by `method` (straight lines between the snapped points for [`DistanceMethod::Euclidean`],
/// surface geodesics otherwise).
pub fn specimen_form_matrix(
    mesh: &TriMesh,
    set: &gnathos_mesh::LandmarkSet,
    ids: &[String],
    method: DistanceMethod,
    snap: &SnapOptions,
    context: &str,
) -> Result<FormMatrix, EdmaError> {
    let report =
        snap_to_surface(mesh, set, snap, context).map_err(|e| EdmaError::Snap(e.to_string()))?;
    let mut points = Vec::with_capacity(ids.len());
    let mut positions = Vec::with_capacity(ids.len());
    for id in ids {
        let l = report.get(id).ok_or_else(|| EdmaError::MissingLandmark {
            context: context.into(),
            id: id.clone(),
        })?;
        points.push(l.surface_point);
        positions.push(Point3::from(l.position));
    }
    match method.geodesic() {
        None => Ok(euclidean_form_matrix(&positions)),
        Some(m) => geodesic_form_matrix(mesh, &points, m),
    }
}

/// The Euclidean form matrix of points.
pub fn euclidean_form_matrix(points: &[Point3<f64>]) -> FormMatrix {
    let k = points.len();
    DMatrix::from_fn(k, k, |i, j| (points[i] - points[j]).norm())
}

/// The geodesic form matrix of surface points (symmetrised: `(d_ij + d_ji) / 2`).
pub fn geodesic_form_matrix(
    mesh: &TriMesh,
    points: &[SurfacePoint],
    method: Method,
) -> Result<FormMatrix, EdmaError> {
    let m = gnathos_geodesic::distance_matrix(mesh, points, method)
        .map_err(|e| EdmaError::Geodesic(e.to_string()))?;
    let k = points.len();
    Ok(DMatrix::from_fn(k, k, |i, j| {
        if i == j {
            0.0
        } else {
            0.5 * (m[i][j] + m[j][i])
        }
    }))
}

fn check(forms: &[FormMatrix]) -> Result<usize, EdmaError> {
    let k = forms.first().ok_or(EdmaError::Empty)?.nrows();
    for (index, f) in forms.iter().enumerate() {
        if f.nrows() != k || f.ncols() != k {
            return Err(EdmaError::Shape {
                index,
                rows: f.nrows(),
                cols: f.ncols(),
                expected: k,
            });
        }
        if k < 2 || f.iter().any(|x| !x.is_finite() || *x < 0.0) {
            return Err(EdmaError::BadValues { index });
        }
    }
    Ok(k)
}

/// The mean form matrix (see the module docs).
pub fn mean_form(
    forms: &[FormMatrix],
    estimator: MeanFormEstimator,
) -> Result<FormMatrix, EdmaError> {
    let k = check(forms)?;
    let n = forms.len() as f64;
    let mut out = DMatrix::zeros(k, k);
    for i in 0..k {
        for j in (i + 1)..k {
            let v = match estimator {
                MeanFormEstimator::Mean => {
                    forms
                        .iter()
                        .map(|f| 0.5 * (f[(i, j)] + f[(j, i)]))
                        .sum::<f64>()
                        / n
                }
                MeanFormEstimator::Moments { dimension } => {
                    let e: Vec<f64> = forms
                        .iter()
                        .map(|f| (0.5 * (f[(i, j)] + f[(j, i)])).powi(2))
                        .collect();
                    let em = e.iter().sum::<f64>() / n;
                    let var = e.iter().map(|x| (x - em).powi(2)).sum::<f64>() / n;
                    let q = em * em - 0.5 * dimension as f64 * var;
                    if q > 0.0 {
                        q.sqrt().sqrt()
                    } else {
                        em.sqrt()
                    }
                }
            };
            out[(i, j)] = v;
            out[(j, i)] = v;
        }
    }
    Ok(out)
}

/// Coordinates (K × `dimension`, centred) of a form with the given distances, by the centred
/// inner product `B = −½ C Δ² C` and its leading eigenpairs (classical scaling). Exact, up to
/// a rigid motion, when the distances are Euclidean in that dimension.
pub fn mean_form_coordinates(form: &FormMatrix, dimension: usize) -> DMatrix<f64> {
    let k = form.nrows();
    let c = DMatrix::<f64>::identity(k, k) - DMatrix::from_element(k, k, 1.0 / k as f64);
    let d2 = form.map(|x| x * x);
    let b = &c * d2 * &c * -0.5;
    let eig = nalgebra::SymmetricEigen::new(b);
    let mut idx: Vec<usize> = (0..k).collect();
    idx.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    DMatrix::from_fn(k, dimension, |i, d| {
        idx.get(d).map_or(0.0, |&e| {
            eig.eigenvectors[(i, e)] * eig.eigenvalues[e].max(0.0).sqrt()
        })
    })
}

/// Entrywise `A / B` over i < j (the diagonal is 1).
pub fn form_difference(mean_a: &FormMatrix, mean_b: &FormMatrix) -> Result<FormMatrix, EdmaError> {
    let k = mean_b.nrows();
    if mean_a.shape() != mean_b.shape() {
        return Err(EdmaError::Shape {
            index: 0,
            rows: mean_a.nrows(),
            cols: mean_a.ncols(),
            expected: k,
        });
    }
    let mut out = DMatrix::from_element(k, k, 1.0);
    for i in 0..k {
        for j in (i + 1)..k {
            if mean_b[(i, j)] <= 0.0 {
                return Err(EdmaError::ZeroDistance(i, j));
            }
            out[(i, j)] = mean_a[(i, j)] / mean_b[(i, j)];
            out[(j, i)] = out[(i, j)];
        }
    }
    Ok(out)
}

/// The T statistic: largest over smallest off-diagonal FDM entry.
pub fn t_statistic(fdm: &FormMatrix) -> f64 {
    let k = fdm.nrows();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..k {
        for j in (i + 1)..k {
            lo = lo.min(fdm[(i, j)]);
            hi = hi.max(fdm[(i, j)]);
        }
    }
    hi / lo
}

/// One FDM entry with its bootstrap interval.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FdmEntry {
    /// Landmark index i.
    pub i: usize,
    /// Landmark index j (> i).
    pub j: usize,
    /// FDM value A/B.
    pub ratio: f64,
    /// Lower percentile bound.
    pub lower: f64,
    /// Upper percentile bound.
    pub upper: f64,
}

/// The result of [`bootstrap`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EdmaComparison {
    /// Every i < j entry with its confidence interval.
    pub entries: Vec<FdmEntry>,
    /// Observed T.
    pub t: f64,
    /// Bootstrap p-value of T under the null of equal shape.
    pub p_value: f64,
    /// Replicates.
    pub replicates: usize,
    /// Confidence level of the intervals.
    pub confidence: f64,
    /// Seed used.
    pub seed: u64,
}

fn resample(rng: &mut SplitMix64, pool: &[&FormMatrix], n: usize) -> Vec<FormMatrix> {
    (0..n)
        .map(|_| pool[rng.below(pool.len())].clone())
        .collect()
}

fn size(f: &FormMatrix) -> f64 {
    let k = f.nrows();
    let mut s = 0.0;
    for i in 0..k {
        for j in (i + 1)..k {
            s += f[(i, j)] * f[(i, j)];
        }
    }
    (s / (k * (k - 1) / 2) as f64).sqrt()
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
}

/// Compares two groups: FDM with percentile bootstrap intervals and the T test (module docs).
pub fn bootstrap(
    group_a: &[FormMatrix],
    group_b: &[FormMatrix],
    estimator: MeanFormEstimator,
    replicates: usize,
    confidence: f64,
    seed: u64,
) -> Result<EdmaComparison, EdmaError> {
    let k = check(group_a)?;
    if check(group_b)? != k {
        return Err(EdmaError::Shape {
            index: 0,
            rows: group_b[0].nrows(),
            cols: group_b[0].ncols(),
            expected: k,
        });
    }
    let fdm = form_difference(
        &mean_form(group_a, estimator)?,
        &mean_form(group_b, estimator)?,
    )?;
    let t = t_statistic(&fdm);
    let mut rng = SplitMix64::new(seed);
    let ra: Vec<&FormMatrix> = group_a.iter().collect();
    let rb: Vec<&FormMatrix> = group_b.iter().collect();
    let m = k * (k - 1) / 2;
    let mut samples: Vec<Vec<f64>> = vec![Vec::with_capacity(replicates); m];
    for _ in 0..replicates {
        let a = resample(&mut rng, &ra, ra.len());
        let b = resample(&mut rng, &rb, rb.len());
        let Ok(f) = form_difference(&mean_form(&a, estimator)?, &mean_form(&b, estimator)?) else {
            continue;
        };
        let mut e = 0;
        for i in 0..k {
            for j in (i + 1)..k {
                samples[e].push(f[(i, j)]);
                e += 1;
            }
        }
    }
    let alpha = (1.0 - confidence) / 2.0;
    let mut entries = Vec::with_capacity(m);
    let mut e = 0;
    for i in 0..k {
        for j in (i + 1)..k {
            let s = &mut samples[e];
            s.sort_by(f64::total_cmp);
            entries.push(FdmEntry {
                i,
                j,
                ratio: fdm[(i, j)],
                lower: percentile(s, alpha),
                upper: percentile(s, 1.0 - alpha),
            });
            e += 1;
        }
    }
    // Null distribution of T: pooled, size-normalised forms.
    let pooled: Vec<FormMatrix> = group_a
        .iter()
        .chain(group_b)
        .map(|f| f / size(f).max(f64::MIN_POSITIVE))
        .collect();
    let pool: Vec<&FormMatrix> = pooled.iter().collect();
    let mut exceed = 0usize;
    for _ in 0..replicates {
        let a = resample(&mut rng, &pool, group_a.len());
        let b = resample(&mut rng, &pool, group_b.len());
        let t_star = match form_difference(&mean_form(&a, estimator)?, &mean_form(&b, estimator)?) {
            Ok(f) => t_statistic(&f),
            Err(_) => f64::INFINITY,
        };
        if t_star >= t {
            exceed += 1;
        }
    }
    Ok(EdmaComparison {
        entries,
        t,
        p_value: (1 + exceed) as f64 / (replicates + 1) as f64,
        replicates,
        confidence,
        seed,
    })
}
