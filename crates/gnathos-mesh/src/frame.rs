//! Anatomical coordinate frames and length units.
//!
//! 3D Slicer and DICOM name frames by the directions the +x, +y, +z axes point to:
//! **RAS** (Right, Anterior, Superior: Slicer's world frame) and **LPS** (Left, Posterior,
//! Superior: DICOM and ITK). Converting between them negates x and y. Mixing frames or units
//! without converting is always an error in gnathos.

use std::fmt;
use std::str::FromStr;

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// An anatomical coordinate frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "UPPERCASE")]
pub enum Frame {
    /// +x Left, +y Posterior, +z Superior (DICOM, ITK).
    Lps,
    /// +x Right, +y Anterior, +z Superior (3D Slicer world).
    Ras,
}

impl Frame {
    /// Converts a point expressed in `self` into `to`.
    pub fn convert(self, to: Frame, p: Point3<f64>) -> Point3<f64> {
        if self == to {
            p
        } else {
            Point3::new(-p.x, -p.y, p.z)
        }
    }

    /// The canonical upper-case name (`LPS` or `RAS`).
    pub fn as_str(self) -> &'static str {
        match self {
            Frame::Lps => "LPS",
            Frame::Ras => "RAS",
        }
    }
}

impl fmt::Display for Frame {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The text was not a frame name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown coordinate frame '{0}': expected LPS or RAS")]
pub struct UnknownFrame(pub String);

impl FromStr for Frame {
    type Err = UnknownFrame;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_uppercase().as_str() {
            "LPS" => Ok(Frame::Lps),
            "RAS" => Ok(Frame::Ras),
            _ => Err(UnknownFrame(s.to_string())),
        }
    }
}

/// A length unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// Micrometres (the other length unit 3D Slicer's markups schema allows).
    Um,
    /// Millimetres (gnathos's working unit).
    Mm,
    /// Centimetres.
    Cm,
    /// Metres.
    M,
}

impl Units {
    /// How many millimetres one of this unit is.
    pub fn to_mm(self) -> f64 {
        match self {
            Units::Um => 0.001,
            Units::Mm => 1.0,
            Units::Cm => 10.0,
            Units::M => 1000.0,
        }
    }

    /// The unit's symbol (`um`, `mm`, `cm`, `m`; `um` as in UCUM, the code Slicer uses).
    pub fn as_str(self) -> &'static str {
        match self {
            Units::Um => "um",
            Units::Mm => "mm",
            Units::Cm => "cm",
            Units::M => "m",
        }
    }
}

impl fmt::Display for Units {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The text was not a unit name.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown length unit '{0}': expected mm, cm, m or um")]
pub struct UnknownUnits(pub String);

impl FromStr for Units {
    type Err = UnknownUnits;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "um" | "µm" | "μm" | "micrometer" | "micrometre" | "micrometers" | "micrometres"
            | "micron" | "microns" => Ok(Units::Um),
            "mm" | "millimeter" | "millimetre" | "millimeters" | "millimetres" => Ok(Units::Mm),
            "cm" | "centimeter" | "centimetre" | "centimeters" | "centimetres" => Ok(Units::Cm),
            "m" | "meter" | "metre" | "meters" | "metres" => Ok(Units::M),
            _ => Err(UnknownUnits(s.to_string())),
        }
    }
}

/// What the size of a mesh suggests about its units, for a human mandible.
///
/// An adult mandible's largest extent (bicondylar breadth or total length) is about
/// 90–130 mm; the guess allows 40–250 mm to cover children, fragments and large specimens.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum UnitsGuess {
    /// Extent consistent with millimetres.
    Millimetres,
    /// Extent 4–25: probably centimetres (multiply by 10).
    ProbablyCentimetres,
    /// Extent 0.04–0.25: probably metres (multiply by 1000).
    ProbablyMetres,
    /// Extent fits no unit for a mandible.
    Unclear,
}

impl UnitsGuess {
    /// Guesses from the largest bounding-box extent.
    pub fn from_extent(largest_extent: f64) -> Self {
        if (40.0..=250.0).contains(&largest_extent) {
            UnitsGuess::Millimetres
        } else if (4.0..=25.0).contains(&largest_extent) {
            UnitsGuess::ProbablyCentimetres
        } else if (0.04..=0.25).contains(&largest_extent) {
            UnitsGuess::ProbablyMetres
        } else {
            UnitsGuess::Unclear
        }
    }

    /// A sentence for a person.
    pub fn advice(self, largest_extent: f64) -> String {
        match self {
            UnitsGuess::Millimetres => format!(
                "largest extent {largest_extent:.1} fits a mandible in millimetres"
            ),
            UnitsGuess::ProbablyCentimetres => format!(
                "largest extent {largest_extent:.3} is 10x too small for a mandible in mm: the mesh is probably in centimetres (scale by 10)"
            ),
            UnitsGuess::ProbablyMetres => format!(
                "largest extent {largest_extent:.4} is 1000x too small for a mandible in mm: the mesh is probably in metres (scale by 1000)"
            ),
            UnitsGuess::Unclear => format!(
                "largest extent {largest_extent:.4} does not fit a human mandible in mm, cm or m; check the units"
            ),
        }
    }
}
