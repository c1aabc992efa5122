//! Linear (4×4 homogeneous) transforms: rigid, similarity, affine and growth maps.
//!
//! A [`Transform`] maps source coordinates to target coordinates (`target_from_source`):
//! `x_target = M · [x_source, 1]ᵀ` with `M` the row-major 4×4 [`Transform::matrix`], whose last
//! row is `0 0 0 1`. JSON form (keys fixed; `matrix` is a list of four rows):
//!
//! ```json
//! {"kind": "similarity",
//!  "matrix": [[s·r00, s·r01, s·r02, tx], [..], [..], [0, 0, 0, 1]],
//!  "scale": 1.04, "determinant": 1.12, "mirror": false,
//!  "source_landmarks": ["1", "2", "3"]}
//! ```
//!
//! `scale`, `source_landmarks` and `growth` are optional; `determinant` and `mirror` are written
//! for the reader's information and recomputed (not trusted) when read. A negative determinant
//! is a mirror: [`Transform::is_mirror`] reports it and [`Transform::apply_to_mesh`] reverses
//! the face winding so that the mapped mesh keeps outward normals.

use gnathos_mesh::nalgebra::{Matrix3, Matrix4, Point3, Vector3};
use gnathos_mesh::{MeshError, TriMesh};
use serde::{Deserialize, Serialize};

/// What family a transform belongs to (informational; the matrix is what is applied).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TransformKind {
    /// Rotation + translation.
    Rigid,
    /// Uniform scale + rotation + translation.
    Similarity,
    /// General affine map (12 parameters).
    Affine,
    /// The paper's growth scaling: `B·diag(s)·B⁻¹` about the landmark centroid.
    Growth,
}

impl TransformKind {
    /// The JSON spelling (`rigid`, `similarity`, `affine`, `growth`).
    pub fn as_str(self) -> &'static str {
        match self {
            TransformKind::Rigid => "rigid",
            TransformKind::Similarity => "similarity",
            TransformKind::Affine => "affine",
            TransformKind::Growth => "growth",
        }
    }
}

/// Description of a growth map stored alongside its matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GrowthInfo {
    /// Unit growth directions (vertical chin, masseter, third) in source coordinates.
    pub directions: [[f64; 3]; 3],
    /// Scale factor along each direction.
    pub factors: [f64; 3],
    /// Angle between the first two directions, degrees.
    pub angle_deg: f64,
    /// Fixed point of the map (the source landmark centroid).
    pub centre: [f64; 3],
    /// How the third factor was obtained (e.g. the measured bigonial width ratio, or the
    /// fallback when the width could not be measured). Absent in files written before it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub third_rule: Option<String>,
}

/// A 4×4 homogeneous transform `target_from_source` (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Transform {
    /// Family of the transform.
    pub kind: TransformKind,
    /// Homogeneous matrix; last row `0 0 0 1`.
    pub matrix: Matrix4<f64>,
    /// Uniform scale factor, when the map has one (similarity, uniform scaling).
    pub scale: Option<f64>,
    /// Landmark ids the transform was fitted on, if any.
    pub source_landmarks: Option<Vec<String>>,
    /// Growth-map description, for [`TransformKind::Growth`].
    pub growth: Option<GrowthInfo>,
}

/// Why a transform could not be read, built or applied.
#[derive(Debug, thiserror::Error)]
pub enum TransformError {
    /// The JSON text is malformed or has the wrong shape.
    #[error("{origin}: line {line}, column {column}: {message} (expected an object {{\"kind\": \"rigid|similarity|affine|growth\", \"matrix\": [[4 numbers] x 4 rows], ...}})")]
    Json {
        /// File name or other description of where the text came from.
        origin: String,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// What serde_json found wrong.
        message: String,
    },
    /// The matrix is not a valid affine matrix.
    #[error("{origin}: transform matrix {problem}")]
    InvalidMatrix {
        /// File name or other description of where the matrix came from.
        origin: String,
        /// What is wrong with it.
        problem: String,
    },
    /// Applying the transform produced an invalid mesh (non-finite coordinates).
    #[error("applying the transform to the mesh failed: {0}")]
    Mesh(#[from] MeshError),
}

#[derive(Serialize, Deserialize)]
struct TransformJson {
    kind: TransformKind,
    matrix: Vec<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    scale: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    determinant: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mirror: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    source_landmarks: Option<Vec<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    growth: Option<GrowthInfo>,
}

impl Transform {
    /// The identity, labelled rigid.
    pub fn identity() -> Self {
        Self::from_matrix(TransformKind::Rigid, Matrix4::identity())
    }

    /// Wraps a matrix (no checks; see [`Transform::validate`]).
    pub fn from_matrix(kind: TransformKind, matrix: Matrix4<f64>) -> Self {
        Self {
            kind,
            matrix,
            scale: None,
            source_landmarks: None,
            growth: None,
        }
    }

    /// Builds `x ↦ linear·x + translation`.
    pub fn from_parts(
        kind: TransformKind,
        linear: &Matrix3<f64>,
        translation: &Vector3<f64>,
    ) -> Self {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(linear);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(translation);
        Self::from_matrix(kind, m)
    }

    /// A pure translation.
    pub fn translation(t: &Vector3<f64>) -> Self {
        Self::from_parts(TransformKind::Rigid, &Matrix3::identity(), t)
    }

    /// Rotation by `angle` radians about the line through `point` with direction `axis`
    /// (right-hand rule). `axis` need not be unit; a zero axis gives the identity.
    pub fn rotation_about_axis(point: &Point3<f64>, axis: &Vector3<f64>, angle: f64) -> Self {
        let n = axis.norm();
        if n == 0.0 || !n.is_finite() {
            return Self::identity();
        }
        let r = rotation_matrix(&(axis / n), angle);
        let t = point.coords - r * point.coords;
        Self::from_parts(TransformKind::Rigid, &r, &t)
    }

    /// The upper-left 3×3 block.
    pub fn linear(&self) -> Matrix3<f64> {
        self.matrix.fixed_view::<3, 3>(0, 0).into_owned()
    }

    /// The translation column.
    pub fn translation_part(&self) -> Vector3<f64> {
        self.matrix.fixed_view::<3, 1>(0, 3).into_owned()
    }

    /// Determinant of the linear part (volume ratio; negative for a mirror).
    pub fn determinant(&self) -> f64 {
        self.linear().determinant()
    }

    /// Whether the map reverses orientation (negative determinant).
    pub fn is_mirror(&self) -> bool {
        self.determinant() < 0.0
    }

    /// Checks the matrix is finite, affine (last row `0 0 0 1`) and invertible.
    pub fn validate(&self, origin: &str) -> Result<(), TransformError> {
        let bad = |problem: String| TransformError::InvalidMatrix {
            origin: origin.to_string(),
            problem,
        };
        if let Some((i, v)) = self.matrix.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            // nalgebra stores column-major.
            return Err(bad(format!(
                "entry [row {}][column {}] is {v}; every entry must be a finite number",
                i % 4,
                i / 4
            )));
        }
        let last = self.matrix.row(3);
        if (last[0], last[1], last[2], last[3]) != (0.0, 0.0, 0.0, 1.0) {
            return Err(bad(format!(
                "last row is [{}, {}, {}, {}]; an affine transform needs [0, 0, 0, 1]",
                last[0], last[1], last[2], last[3]
            )));
        }
        let det = self.determinant();
        let size = self.linear().norm().max(f64::MIN_POSITIVE);
        if det.abs() <= 1e-12 * size * size * size {
            return Err(bad(format!(
                "is singular (determinant {det:e}); it would flatten the mesh"
            )));
        }
        Ok(())
    }

    /// Maps a point.
    pub fn apply_point(&self, p: &Point3<f64>) -> Point3<f64> {
        self.matrix.transform_point(p)
    }

    /// Maps a direction (no translation).
    pub fn apply_vector(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.linear() * v
    }

    /// Maps every present landmark of a set (missing ones stay missing; frame and units kept).
    pub fn apply_landmarks(&self, set: &gnathos_mesh::LandmarkSet) -> gnathos_mesh::LandmarkSet {
        let mut out = set.clone();
        for l in &mut out.landmarks {
            l.position = l.position.map(|p| self.apply_point(&p));
        }
        out
    }

    /// Returns the mapped mesh (colours, scalars, frame and units kept). For a mirror the
    /// face winding is reversed so outward normals stay outward.
    pub fn apply_to_mesh(&self, mesh: &TriMesh) -> Result<TriMesh, TransformError> {
        let mut out = mesh.clone();
        out.map_positions(|p| self.apply_point(&p))?;
        if self.is_mirror() {
            out = reverse_winding(&out)?;
        }
        Ok(out)
    }

    /// `self ∘ first`: apply `first`, then `self`. The kind is the more general of the two.
    pub fn compose(&self, first: &Transform) -> Transform {
        let kind = self.kind.max_with(first.kind);
        let mut t = Transform::from_matrix(kind, self.matrix * first.matrix);
        t.scale = match (self.scale, first.scale) {
            (Some(a), Some(b)) => Some(a * b),
            (Some(a), None) if first.kind == TransformKind::Rigid => Some(a),
            (None, Some(b)) if self.kind == TransformKind::Rigid => Some(b),
            _ => None,
        };
        t
    }

    /// The inverse map, or `None` if the matrix is singular.
    pub fn inverse(&self) -> Option<Transform> {
        let inv = self.matrix.try_inverse()?;
        let mut t = Transform::from_matrix(self.kind, inv);
        t.scale = self.scale.map(|s| 1.0 / s);
        Some(t)
    }

    /// Serialises to the JSON object described in the module docs.
    pub fn to_json_value(&self) -> serde_json::Value {
        let j = TransformJson {
            kind: self.kind,
            matrix: (0..4)
                .map(|r| (0..4).map(|c| self.matrix[(r, c)]).collect())
                .collect(),
            scale: self.scale,
            determinant: Some(self.determinant()),
            mirror: Some(self.is_mirror()),
            source_landmarks: self.source_landmarks.clone(),
            growth: self.growth.clone(),
        };
        serde_json::to_value(j).unwrap_or(serde_json::Value::Null)
    }

    /// Pretty JSON text.
    pub fn to_json_string(&self) -> String {
        serde_json::to_string_pretty(&self.to_json_value()).unwrap_or_default()
    }

    /// Parses the JSON form; `origin` (e.g. the file name) is used in error messages.
    /// The matrix is validated with [`Transform::validate`].
    pub fn from_json_str(text: &str, origin: &str) -> Result<Transform, TransformError> {
        let j: TransformJson = serde_json::from_str(text).map_err(|e| TransformError::Json {
            origin: origin.to_string(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        if j.matrix.len() != 4 || j.matrix.iter().any(|r| r.len() != 4) {
            return Err(TransformError::InvalidMatrix {
                origin: origin.to_string(),
                problem: format!(
                    "has shape {} rows of lengths {:?}; expected 4 rows of 4 numbers (row-major)",
                    j.matrix.len(),
                    j.matrix.iter().map(Vec::len).collect::<Vec<_>>()
                ),
            });
        }
        let m = Matrix4::from_fn(|r, c| j.matrix[r][c]);
        let t = Transform {
            kind: j.kind,
            matrix: m,
            scale: j.scale,
            source_landmarks: j.source_landmarks,
            growth: j.growth,
        };
        t.validate(origin)?;
        Ok(t)
    }
}

impl TransformKind {
    fn rank(self) -> u8 {
        match self {
            TransformKind::Rigid => 0,
            TransformKind::Similarity => 1,
            TransformKind::Growth => 2,
            TransformKind::Affine => 3,
        }
    }
    fn max_with(self, o: TransformKind) -> TransformKind {
        if self == o {
            self
        } else if self.rank().max(o.rank()) <= 1 {
            if self.rank() > o.rank() {
                self
            } else {
                o
            }
        } else {
            TransformKind::Affine
        }
    }
}

impl Serialize for Transform {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_json_value().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Transform {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = serde_json::Value::deserialize(d)?;
        Transform::from_json_str(&v.to_string(), "transform").map_err(serde::de::Error::custom)
    }
}

/// Rodrigues rotation matrix for a unit axis.
pub(crate) fn rotation_matrix(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    let k = Matrix3::new(
        0.0, -axis.z, axis.y, axis.z, 0.0, -axis.x, -axis.y, axis.x, 0.0,
    );
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

/// A copy of `mesh` with every face's winding reversed (attributes kept).
pub fn reverse_winding(mesh: &TriMesh) -> Result<TriMesh, MeshError> {
    let faces = mesh.faces().iter().map(|&[a, b, c]| [a, c, b]).collect();
    let mut out = TriMesh::new(mesh.positions().to_vec(), faces)?;
    out.set_colors(mesh.colors().map(<[_]>::to_vec))?;
    for s in mesh.scalars() {
        out.set_scalar(&s.name, s.values.clone())?;
    }
    out.set_frame(mesh.frame());
    out.set_units(mesh.units());
    Ok(out)
}
