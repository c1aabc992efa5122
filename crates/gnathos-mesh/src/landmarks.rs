//! Landmark sets: named 3D points with their frame, units, and where each point was read from.
//!
//! ## Provenance
//!
//! Every [`Landmark`] read from a file carries its [`SourcePlace`] (the line of a text format,
//! the JSON path of a Markups control point) in [`Landmark::place`], so that a later check can
//! say `obs.fcsv line 7: duplicate id 4L (first at line 3)`. The place is provenance, not
//! data: **it takes no part in equality** (two landmarks with the same id and position are
//! equal wherever they were read from), no writer writes it, and sets built in code have none.
//! Reading a written file back therefore compares equal to what was written.
//!
//! ## Positional files
//!
//! Some formats store no landmark ids (TPS, Morphologika, geomorph's p × k × n arrays,
//! Morpho's `.pts` files with `S0000, S0001, …` names). Their readers number the landmarks
//! `1..n` (or keep the placeholder names) and set [`LandmarkSet::positional`]: those ids mean
//! nothing until the set is mapped onto a scheme's ids in order with
//! [`LandmarkSet::with_ids_in_order`].
//!
//! ## Frames and units
//!
//! [`convert_landmarks`] is the one conversion every consumer uses: it brings a set into a
//! target frame (RAS/LPS) and length unit (normally the mesh's) and returns a [`Conversion`]
//! that says what was converted and what was assumed.

use std::fmt;

use nalgebra::Point3;
use serde::Serialize;

use crate::frame::{Frame, Units};

/// Where in a file something is.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum SourcePlace {
    /// A 1-based line number.
    Line(usize),
    /// A 1-based line and column (JSON syntax errors).
    LineColumn(usize, usize),
    /// A JSON path such as `$.markups[0].controlPoints[3]`.
    JsonPath(String),
    /// The file as a whole (e.g. it ended early).
    EndOfFile,
}

impl fmt::Display for SourcePlace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SourcePlace::Line(l) => write!(f, "line {l}"),
            SourcePlace::LineColumn(l, c) => write!(f, "line {l}, column {c}"),
            SourcePlace::JsonPath(p) => write!(f, "at {p}"),
            SourcePlace::EndOfFile => f.write_str("end of file"),
        }
    }
}

impl Serialize for SourcePlace {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            SourcePlace::JsonPath(p) => s.serialize_str(p),
            other => s.serialize_str(&other.to_string()),
        }
    }
}

/// One named landmark; `position` is `None` when the landmark is missing.
///
/// Equality compares `id` and `position` only: `place` is provenance (see the module docs).
#[derive(Debug, Clone)]
pub struct Landmark {
    /// Landmark id (e.g. `1`, `7L`).
    pub id: String,
    /// Position, or `None` if the observer could not place it.
    pub position: Option<Point3<f64>>,
    /// Where in its file the landmark was read from (`None` for landmarks made in code).
    pub place: Option<SourcePlace>,
}

impl PartialEq for Landmark {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id && self.position == other.position
    }
}

/// An ordered set of landmarks with the frame and units their coordinates are in.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LandmarkSet {
    /// Landmarks in file order.
    pub landmarks: Vec<Landmark>,
    /// Coordinate frame, if the source said.
    pub frame: Option<Frame>,
    /// Length units, if the source said.
    pub units: Option<Units>,
    /// True when the source stored no landmark ids and the ids are only the file order
    /// (`1..n`, or placeholder names such as Morpho's `S0000`): map them onto a scheme with
    /// [`LandmarkSet::with_ids_in_order`] before using them as ids.
    pub positional: bool,
}

/// [`LandmarkSet::with_ids_in_order`] was given a different number of ids than the set has
/// landmarks.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the file holds {landmarks} landmarks in order but {ids} ids were given to name them")]
pub struct IdCountMismatch {
    /// Landmarks in the set.
    pub landmarks: usize,
    /// Ids given.
    pub ids: usize,
}

impl LandmarkSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a landmark made in code (no source place).
    pub fn push(&mut self, id: impl Into<String>, position: Option<Point3<f64>>) {
        self.landmarks.push(Landmark {
            id: id.into(),
            position,
            place: None,
        });
    }

    /// Appends a landmark read from `place` of a file.
    pub fn push_at(
        &mut self,
        id: impl Into<String>,
        position: Option<Point3<f64>>,
        place: SourcePlace,
    ) {
        self.landmarks.push(Landmark {
            id: id.into(),
            position,
            place: Some(place),
        });
    }

    /// Number of landmarks (missing ones included).
    pub fn len(&self) -> usize {
        self.landmarks.len()
    }

    /// True when there are no landmarks.
    pub fn is_empty(&self) -> bool {
        self.landmarks.is_empty()
    }

    /// The landmark with this id, if present (the first one if the id is duplicated).
    pub fn get(&self, id: &str) -> Option<&Landmark> {
        self.landmarks.iter().find(|l| l.id == id)
    }

    /// The position of the landmark with this id, if present and not missing.
    pub fn position(&self, id: &str) -> Option<Point3<f64>> {
        self.get(id).and_then(|l| l.position)
    }

    /// Ids that occur more than once, each listed once, in first-occurrence order.
    pub fn duplicate_ids(&self) -> Vec<String> {
        let mut seen = std::collections::HashSet::new();
        let mut dup = Vec::new();
        for l in &self.landmarks {
            if !seen.insert(l.id.as_str()) && !dup.contains(&l.id) {
                dup.push(l.id.clone());
            }
        }
        dup
    }

    /// The source places of every landmark with this id, in file order (`None` for
    /// landmarks made in code).
    pub fn places_of(&self, id: &str) -> Vec<Option<&SourcePlace>> {
        self.landmarks
            .iter()
            .filter(|l| l.id == id)
            .map(|l| l.place.as_ref())
            .collect()
    }

    /// The same landmarks renamed, in order, with `ids` (positions, places, frame and units
    /// kept; the result is no longer positional). Refused when the counts differ.
    pub fn with_ids_in_order(&self, ids: &[String]) -> Result<LandmarkSet, IdCountMismatch> {
        if ids.len() != self.landmarks.len() {
            return Err(IdCountMismatch {
                landmarks: self.landmarks.len(),
                ids: ids.len(),
            });
        }
        Ok(LandmarkSet {
            landmarks: self
                .landmarks
                .iter()
                .zip(ids)
                .map(|(l, id)| Landmark {
                    id: id.clone(),
                    position: l.position,
                    place: l.place.clone(),
                })
                .collect(),
            frame: self.frame,
            units: self.units,
            positional: false,
        })
    }
}

/// The frame and units landmarks should be brought into (normally the mesh's).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ConversionTarget {
    /// Target frame; `None` when the target (mesh) declares none.
    pub frame: Option<Frame>,
    /// Target units; `None` when the target declares none (millimetres are then assumed).
    pub units: Option<Units>,
}

impl ConversionTarget {
    /// A target with this frame and these units.
    pub fn new(frame: Option<Frame>, units: Option<Units>) -> Self {
        Self { frame, units }
    }

    /// The frame and units a mesh declares.
    pub fn of_mesh(mesh: &crate::TriMesh) -> Self {
        Self {
            frame: mesh.frame(),
            units: mesh.units(),
        }
    }
}

/// What [`convert_landmarks`] did to a set: which frame and units it came in, which it went
/// out in, and what had to be assumed because a side declared nothing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Conversion {
    /// The set's declared frame.
    pub from_frame: Option<Frame>,
    /// The frame of the result (`None` when neither side declares one).
    pub to_frame: Option<Frame>,
    /// True when x and y were negated (LPS ↔ RAS).
    pub frame_flipped: bool,
    /// True when the set declared no frame and was taken to be in the target's.
    pub frame_assumed: bool,
    /// The set's declared units.
    pub from_units: Option<Units>,
    /// The units of the result.
    pub to_units: Units,
    /// The factor every coordinate was multiplied by (1 when unchanged).
    pub scale: f64,
    /// True when the set declared no units and was taken to be in the target's.
    pub units_assumed: bool,
    /// True when the target declared no units and millimetres were assumed.
    pub target_units_assumed: bool,
}

impl Conversion {
    /// True when no coordinate changed.
    pub fn is_identity(&self) -> bool {
        !self.frame_flipped && self.scale == 1.0
    }

    /// A one-line note for a person, e.g. `frame LPS → RAS (x and y negated); units cm → mm (×10)`.
    pub fn note(&self) -> String {
        let frame = match (self.from_frame, self.to_frame) {
            (Some(a), Some(b)) if self.frame_flipped => {
                format!("frame {a} → {b} (x and y negated)")
            }
            (Some(a), Some(_)) => format!("frame {a} (unchanged)"),
            (None, Some(b)) => format!("frame not declared: taken as {b}"),
            (Some(a), None) => format!("frame {a} kept (the target declares no frame)"),
            (None, None) => "frame declared by neither side (coordinates used as they are)".into(),
        };
        let units = match self.from_units {
            Some(u) if self.scale != 1.0 => {
                format!("units {u} → {} (×{})", self.to_units, self.scale)
            }
            Some(u) => format!("units {u} (unchanged)"),
            None => format!("units not declared: taken as {}", self.to_units),
        };
        let mut note = format!("{frame}; {units}");
        if self.target_units_assumed {
            note.push_str(" (the target declares no units: mm assumed)");
        }
        note
    }
}

impl fmt::Display for Conversion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.note())
    }
}

/// Brings `set` into `target`'s frame and units — the one conversion every command uses.
///
/// - Frame: declared on both sides and different → x and y negated (RAS ↔ LPS); declared
///   only by the target → the set is taken to be in it (`frame_assumed`); declared only by
///   the set → kept (nothing to convert to); declared by neither → left as it is.
/// - Units: the target's (millimetres when it declares none); a set without units is taken
///   to be in them (`units_assumed`), a set in other units is scaled.
///
/// Places, ids and missing landmarks are kept; the result declares the frame (when known)
/// and units it is in.
pub fn convert_landmarks(set: &LandmarkSet, target: ConversionTarget) -> (LandmarkSet, Conversion) {
    let to_units = target.units.unwrap_or(Units::Mm);
    let scale = set.units.map_or(1.0, |u| {
        if u == to_units {
            1.0
        } else {
            u.to_mm() / to_units.to_mm()
        }
    });
    let (to_frame, flipped, assumed) = match (set.frame, target.frame) {
        (Some(a), Some(b)) => (Some(b), a != b, false),
        (None, Some(b)) => (Some(b), false, true),
        (Some(a), None) => (Some(a), false, false),
        (None, None) => (None, false, false),
    };
    let conversion = Conversion {
        from_frame: set.frame,
        to_frame,
        frame_flipped: flipped,
        frame_assumed: assumed,
        from_units: set.units,
        to_units,
        scale,
        units_assumed: set.units.is_none(),
        target_units_assumed: target.units.is_none(),
    };
    let out = LandmarkSet {
        landmarks: set
            .landmarks
            .iter()
            .map(|l| Landmark {
                id: l.id.clone(),
                position: l.position.map(|p| {
                    let q = Point3::from(p.coords * scale);
                    if flipped {
                        Point3::new(-q.x, -q.y, q.z)
                    } else {
                        q
                    }
                }),
                place: l.place.clone(),
            })
            .collect(),
        frame: to_frame,
        units: Some(to_units),
        positional: set.positional,
    };
    (out, conversion)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(frame: Option<Frame>, units: Option<Units>) -> LandmarkSet {
        let mut s = LandmarkSet::new();
        s.frame = frame;
        s.units = units;
        s.push_at("1", Some(Point3::new(1.0, 2.0, 3.0)), SourcePlace::Line(4));
        s.push("2", None);
        s
    }

    #[test]
    fn place_is_not_part_of_equality() {
        let mut a = LandmarkSet::new();
        a.push("1", Some(Point3::new(1.0, 2.0, 3.0)));
        let mut b = LandmarkSet::new();
        b.push_at("1", Some(Point3::new(1.0, 2.0, 3.0)), SourcePlace::Line(9));
        assert_eq!(a, b);
        b.landmarks[0].position = Some(Point3::new(1.0, 2.0, 3.5));
        assert_ne!(a, b);
    }

    #[test]
    fn lps_cm_to_ras_mm() {
        let (out, c) = convert_landmarks(
            &set(Some(Frame::Lps), Some(Units::Cm)),
            ConversionTarget::new(Some(Frame::Ras), Some(Units::Mm)),
        );
        assert_eq!(out.position("1"), Some(Point3::new(-10.0, -20.0, 30.0)));
        assert_eq!(out.get("2").unwrap().position, None);
        assert_eq!(out.landmarks[0].place, Some(SourcePlace::Line(4)));
        assert_eq!((out.frame, out.units), (Some(Frame::Ras), Some(Units::Mm)));
        assert!(c.frame_flipped && c.scale == 10.0 && !c.is_identity());
        assert_eq!(
            c.note(),
            "frame LPS → RAS (x and y negated); units cm → mm (×10)"
        );
    }

    #[test]
    fn undeclared_sides_are_assumed_and_said() {
        let (out, c) = convert_landmarks(&set(None, None), ConversionTarget::new(None, None));
        assert_eq!(out.position("1"), Some(Point3::new(1.0, 2.0, 3.0)));
        assert!(c.is_identity() && c.units_assumed && c.target_units_assumed);
        assert!(
            c.note().contains("frame declared by neither"),
            "{}",
            c.note()
        );
        let (_, c) = convert_landmarks(
            &set(None, Some(Units::M)),
            ConversionTarget::new(Some(Frame::Lps), None),
        );
        assert!(c.frame_assumed && c.scale == 1000.0);
        assert!(c.note().starts_with("frame not declared: taken as LPS"));
    }

    #[test]
    fn micrometres_scale_down() {
        let (out, c) = convert_landmarks(
            &set(Some(Frame::Ras), Some(Units::Um)),
            ConversionTarget::new(Some(Frame::Ras), Some(Units::Mm)),
        );
        assert_eq!(c.scale, 0.001);
        assert!((out.position("1").unwrap() - Point3::new(0.001, 0.002, 0.003)).norm() < 1e-15);
    }

    #[test]
    fn ids_in_order_keep_places_and_refuse_wrong_counts() {
        let mut s = set(Some(Frame::Ras), None);
        s.positional = true;
        let r = s.with_ids_in_order(&["4L".into(), "4R".into()]).unwrap();
        assert!(!r.positional);
        assert_eq!(r.landmarks[0].id, "4L");
        assert_eq!(r.landmarks[0].place, Some(SourcePlace::Line(4)));
        assert_eq!(
            s.with_ids_in_order(&["1".into()]).unwrap_err(),
            IdCountMismatch {
                landmarks: 2,
                ids: 1
            }
        );
    }
}
