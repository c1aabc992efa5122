//! # gnathos-synth
//!
//! Parametric synthetic human mandibles with exact ground-truth landmarks, a seeded class
//! sampler and simulated observers — demo data and ground truth for the gnathos pipeline.
//!
//! - [`MandibleParams`]: the shape (breadths, heights, gonial angle, chin, condyles,
//!   asymmetry, perturbation, global size); [`ClassSpec::adult_male_16_24`] samples a class.
//! - [`generate`]: meshes the implicit mandible (see the `shape` module docs) by marching
//!   tetrahedra, projects onto the surface and remeshes isotropically; places the `paper31`
//!   landmarks by [`paper31_definitions`].
//! - [`simulate_observers`]: K observers × S sessions of markings with bias and noise.
//!
//! Frame RAS (+x subject's right, +y anterior, +z superior), millimetres. Deterministic:
//! the same parameters, options and seeds give bit-identical output on any machine
//! (no platform libm, no hash-order iteration, no parallel reductions).

pub mod check;
pub mod dmath;
mod error;
mod generate;
pub mod landmarks;
mod marching;
pub mod observers;
mod params;
mod remesh;
pub mod rng;
mod shape;

pub use error::SynthError;
pub use generate::{generate, Specimen};
pub use landmarks::{paper31_definitions, DefinitionQuality, LandmarkDefinition, PAPER31_PAIRS};
pub use observers::{simulate_observers, Observation, ObserverSpec};
pub use params::{ClassSpec, GenerateOptions, MandibleParams, Normal};
