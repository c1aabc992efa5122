//! Landmark sets: named 3D points with their frame and units.

use nalgebra::Point3;

use crate::frame::{Frame, Units};

/// One named landmark; `position` is `None` when the landmark is missing.
#[derive(Debug, Clone, PartialEq)]
pub struct Landmark {
    /// Landmark id (e.g. `1`, `7L`).
    pub id: String,
    /// Position, or `None` if the observer could not place it.
    pub position: Option<Point3<f64>>,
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
}

impl LandmarkSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a landmark.
    pub fn push(&mut self, id: impl Into<String>, position: Option<Point3<f64>>) {
        self.landmarks.push(Landmark {
            id: id.into(),
            position,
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

    /// The landmark with this id, if present.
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
}
