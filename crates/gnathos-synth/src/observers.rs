//! Simulated observers: K observers × S sessions marking the landmarks of a specimen.
//!
//! Marking of landmark `l` by observer `o` in session `s`:
//! `truth_l + bias_{o,l} + noise_{o,s,l}`, snapped to the closest point of the mesh.
//! `bias_{o,l}` is fixed across sessions (per-axis SD `bias_fraction × sd_l`), the
//! session noise has per-axis SD `sd_l`, where `sd_l` comes from the landmark's
//! [`DefinitionQuality`] (defaults 0.5 / 0.9 / 1.5 mm). Snapping removes most of the
//! component normal to the surface, as a real marking on a mesh does.
//! Random streams depend only on `(seed, observer)` for biases and
//! `(seed, observer, session)` for noise, so adding observers or sessions leaves the
//! existing ones unchanged.

use gnathos_mesh::LandmarkSet;
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

use crate::generate::Specimen;
use crate::landmarks::{paper31_definitions, DefinitionQuality};
use crate::rng::Pcg32;

/// How the observers err.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObserverSpec {
    /// Number of observers K (named `O1` … `OK`).
    pub observers: usize,
    /// Sessions per observer S (numbered from 1).
    pub sessions: u32,
    /// Per-axis session SD, mm, for [`DefinitionQuality::Good`], `Fair`, `Poor` landmarks.
    pub session_sd: [f64; 3],
    /// Observer bias SD as a fraction of the landmark's session SD.
    pub bias_fraction: f64,
}

impl Default for ObserverSpec {
    /// 2 observers × 2 sessions (the paper's protocol), SDs 0.5 / 0.9 / 1.5 mm, bias 0.6 × SD.
    fn default() -> Self {
        Self {
            observers: 2,
            sessions: 2,
            session_sd: [
                DefinitionQuality::Good.default_sd(),
                DefinitionQuality::Fair.default_sd(),
                DefinitionQuality::Poor.default_sd(),
            ],
            bias_fraction: 0.6,
        }
    }
}

impl ObserverSpec {
    fn sd(&self, q: DefinitionQuality) -> f64 {
        let v = match q {
            DefinitionQuality::Good => self.session_sd[0],
            DefinitionQuality::Fair => self.session_sd[1],
            DefinitionQuality::Poor => self.session_sd[2],
        };
        if v.is_finite() {
            v.max(0.0)
        } else {
            0.0
        }
    }
}

/// One observer's marking of a specimen in one session.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Observer name (`O1`, `O2`, …).
    pub observer: String,
    /// Session number, from 1.
    pub session: u32,
    /// The marked landmarks (frame and units of the specimen's truth).
    pub landmarks: LandmarkSet,
}

fn gaussian3(rng: &mut Pcg32, sd: f64) -> Vector3<f64> {
    Vector3::new(rng.normal() * sd, rng.normal() * sd, rng.normal() * sd)
}

/// Simulates `spec.observers × spec.sessions` markings of `specimen`, deterministically
/// from `seed`. Observations are ordered by observer, then session.
pub fn simulate_observers(specimen: &Specimen, spec: &ObserverSpec, seed: u64) -> Vec<Observation> {
    let defs = paper31_definitions();
    let bvh = specimen.mesh.bvh();
    let bias_fraction = if spec.bias_fraction.is_finite() {
        spec.bias_fraction.max(0.0)
    } else {
        0.0
    };
    let mut out = Vec::with_capacity(spec.observers * spec.sessions as usize);
    for o in 0..spec.observers {
        let mut bias_rng = Pcg32::new(seed, 0xB1A5_0000_0000 + o as u64);
        let biases: Vec<Vector3<f64>> = specimen
            .truth
            .landmarks
            .iter()
            .map(|l| {
                let q = defs
                    .iter()
                    .find(|d| d.id == l.id)
                    .map_or(DefinitionQuality::Fair, |d| d.quality);
                gaussian3(&mut bias_rng, bias_fraction * spec.sd(q))
            })
            .collect();
        for session in 1..=spec.sessions {
            let mut rng = Pcg32::new(seed, ((o as u64 + 1) << 32) + session as u64);
            let mut set = LandmarkSet::new();
            set.frame = specimen.truth.frame;
            set.units = specimen.truth.units;
            for (l, bias) in specimen.truth.landmarks.iter().zip(&biases) {
                let q = defs
                    .iter()
                    .find(|d| d.id == l.id)
                    .map_or(DefinitionQuality::Fair, |d| d.quality);
                let noise = gaussian3(&mut rng, spec.sd(q));
                let pos = l.position.map(|p: Point3<f64>| {
                    let raw = p + bias + noise;
                    bvh.closest_point(&raw).map_or(p, |c| c.position)
                });
                set.push(l.id.clone(), pos);
            }
            out.push(Observation {
                observer: format!("O{}", o + 1),
                session,
                landmarks: set,
            });
        }
    }
    out
}
