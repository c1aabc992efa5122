//! 3D thin-plate spline warp with kernel `U(r) = r` (the biharmonic Green's function in 3D).
//!
//! Bookstein (1989) extended to 3D: `f(x) = a₀ + A x + Σᵢ wᵢ ‖x − pᵢ‖`, one such function per
//! output coordinate, with the side conditions `Σ wᵢ = 0`, `Σ wᵢ pᵢᵀ = 0`. The coefficients
//! solve the `(n+4)×(n+4)` system
//!
//! ```text
//! ┌ K + λI   P ┐ ┌ W ┐   ┌ Y ┐      K_ij = ‖pᵢ − pⱼ‖,  P_i = [1 xᵢ yᵢ zᵢ]
//! └ Pᵀ       0 ┘ └ a ┘ = └ 0 ┘      Y_i = target landmark i
//! ```
//!
//! by LU with partial pivoting (nalgebra). With `λ = 0` the warp interpolates the landmarks
//! exactly and reproduces any affine map exactly; `λ > 0` (mm) trades exactness for smoothness.
//! Source points are centred before the solve (stored as `centre`) for conditioning.

use gnathos_mesh::nalgebra::{DMatrix, Point3, Vector3};
use gnathos_mesh::{MeshError, TriMesh};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::check_pairs;
use crate::kabsch::centroid;

/// Why a TPS could not be fitted, read or applied.
#[derive(Debug, thiserror::Error)]
pub enum TpsError {
    /// Point lists invalid (length mismatch, too few, non-finite).
    #[error(transparent)]
    Points(#[from] crate::error::FitError),
    /// The landmarks are coplanar or two coincide, so the system is singular.
    #[error("thin-plate spline system is singular: the {n} source landmarks are coplanar or two of them coincide; use at least 4 distinct, non-coplanar landmarks (or λ > 0 for coincident ones)")]
    Singular {
        /// Number of landmarks.
        n: usize,
    },
    /// Negative or non-finite regularisation.
    #[error("regularisation λ = {0} must be a finite number ≥ 0")]
    BadLambda(f64),
    /// JSON text malformed.
    #[error("{origin}: line {line}, column {column}: {message} (expected a TPS object with lambda, centre, source_landmarks, weights, affine)")]
    Json {
        /// Where the text came from.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// serde_json's message.
        message: String,
    },
    /// JSON well-formed but inconsistent.
    #[error("{origin}: {problem}")]
    Invalid {
        /// Where the text came from.
        origin: String,
        /// What is inconsistent.
        problem: String,
    },
    /// The warp produced an invalid mesh.
    #[error("warping the mesh failed: {0}")]
    Mesh(#[from] MeshError),
}

/// Fitted thin-plate spline coefficients (JSON-serialisable).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tps {
    /// Regularisation λ used in the fit.
    pub lambda: f64,
    /// Centre subtracted from every input point before evaluation.
    pub centre: [f64; 3],
    /// Landmark ids, if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ids: Option<Vec<String>>,
    /// Source landmarks (centred), the kernel centres.
    pub source_landmarks: Vec<[f64; 3]>,
    /// Kernel weights `wᵢ`, one 3-vector per landmark.
    pub weights: Vec<[f64; 3]>,
    /// Affine part: row 0 the constant `a₀`, rows 1–3 the coefficients of x, y, z (centred).
    pub affine: [[f64; 3]; 4],
}

impl Tps {
    /// Fits the spline mapping `source[i]` to `target[i]` (see module docs).
    pub fn fit(
        source: &[Point3<f64>],
        target: &[Point3<f64>],
        lambda: f64,
    ) -> Result<Tps, TpsError> {
        check_pairs("thin-plate spline", source, target, 4)?;
        if !(lambda >= 0.0 && lambda.is_finite()) {
            return Err(TpsError::BadLambda(lambda));
        }
        let n = source.len();
        let c = centroid(source);
        let p: Vec<Vector3<f64>> = source.iter().map(|s| s - c).collect();
        let m = n + 4;
        let mut a = DMatrix::<f64>::zeros(m, m);
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] = (p[i] - p[j]).norm();
            }
            a[(i, i)] += lambda;
            let row = [1.0, p[i].x, p[i].y, p[i].z];
            for k in 0..4 {
                a[(i, n + k)] = row[k];
                a[(n + k, i)] = row[k];
            }
        }
        let mut rhs = DMatrix::<f64>::zeros(m, 3);
        for i in 0..n {
            for k in 0..3 {
                rhs[(i, k)] = target[i][k];
            }
        }
        let scale = a.amax().max(1.0);
        let lu = a.clone().lu();
        let sol = lu.solve(&rhs).ok_or(TpsError::Singular { n })?;
        // Reject numerically singular systems: the residual must be small.
        let resid = (&a * &sol - &rhs).amax();
        let tmax = rhs.amax().max(1.0);
        if !sol.iter().all(|v| v.is_finite())
            || resid > 1e-6 * tmax
            || sol.amax() > 1e12 * tmax * scale
        {
            return Err(TpsError::Singular { n });
        }
        let weights = (0..n)
            .map(|i| [sol[(i, 0)], sol[(i, 1)], sol[(i, 2)]])
            .collect();
        let mut affine = [[0.0; 3]; 4];
        for (r, row) in affine.iter_mut().enumerate() {
            for (k, v) in row.iter_mut().enumerate() {
                *v = sol[(n + r, k)];
            }
        }
        Ok(Tps {
            lambda,
            centre: [c.x, c.y, c.z],
            ids: None,
            source_landmarks: p.iter().map(|v| [v.x, v.y, v.z]).collect(),
            weights,
            affine,
        })
    }

    /// Evaluates the warp at `x`.
    pub fn apply_point(&self, x: &Point3<f64>) -> Point3<f64> {
        let q = Vector3::new(
            x.x - self.centre[0],
            x.y - self.centre[1],
            x.z - self.centre[2],
        );
        let a = &self.affine;
        let mut out = Vector3::new(a[0][0], a[0][1], a[0][2]);
        for k in 0..3 {
            out[k] += a[1][k] * q.x + a[2][k] * q.y + a[3][k] * q.z;
        }
        for (p, w) in self.source_landmarks.iter().zip(&self.weights) {
            let r = ((q.x - p[0]).powi(2) + (q.y - p[1]).powi(2) + (q.z - p[2]).powi(2)).sqrt();
            out.x += w[0] * r;
            out.y += w[1] * r;
            out.z += w[2] * r;
        }
        Point3::from(out)
    }

    /// Warps every vertex of `mesh` (in parallel); attributes are kept. The warp is not
    /// guaranteed to be fold-free far from the landmarks.
    pub fn apply_to_mesh(&self, mesh: &TriMesh) -> Result<TriMesh, TpsError> {
        let warped: Vec<Point3<f64>> = mesh
            .positions()
            .par_iter()
            .map(|p| self.apply_point(p))
            .collect();
        let mut out = mesh.clone();
        let mut it = warped.into_iter();
        out.map_positions(|p| it.next().unwrap_or(p))?;
        Ok(out)
    }

    /// Pretty JSON text.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Parses and checks the JSON form; `origin` names the source in errors.
    pub fn from_json_str(text: &str, origin: &str) -> Result<Tps, TpsError> {
        let t: Tps = serde_json::from_str(text).map_err(|e| TpsError::Json {
            origin: origin.to_string(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        let invalid = |problem: String| TpsError::Invalid {
            origin: origin.to_string(),
            problem,
        };
        if t.weights.len() != t.source_landmarks.len() {
            return Err(invalid(format!(
                "{} weights for {} source landmarks; they must match",
                t.weights.len(),
                t.source_landmarks.len()
            )));
        }
        let finite = t.centre.iter().all(|v| v.is_finite())
            && t.lambda.is_finite()
            && t.source_landmarks.iter().flatten().all(|v| v.is_finite())
            && t.weights.iter().flatten().all(|v| v.is_finite())
            && t.affine.iter().flatten().all(|v| v.is_finite());
        if !finite {
            return Err(invalid("a coefficient is not a finite number".to_string()));
        }
        Ok(t)
    }
}
