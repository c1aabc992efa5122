//! # gnathos-morpho
//!
//! Landmark-based morphometrics of mandibles (the paper's §4.1–4.2, generalised):
//!
//! | module | what |
//! |---|---|
//! | [`scheme`] | landmark schemes (built-in `paper31`, user TOML), validation of a set |
//! | [`snap`] | projection of landmarks to the surface, offsets, units/frame checks |
//! | [`sides`] | detection of swapped left/right labels by chirality |
//! | [`observers`] | consensus marking, SD, TEM (intra/inter), ICC(2,1), precision ranking, reference pair |
//! | [`measure`] | geodesic and Euclidean pair lengths per side, local ratios LR = L / R |
//! | [`ratios`] | global ratios GR = LR(a) / LR(b), summaries, asymmetry, LR averages |
//! | [`study`] | the study manifest and the whole analysis |
//! | [`edma`] | Euclidean distance matrix analysis (Lele & Richtsmeier), Euclidean or geodesic |
//! | [`predict`] | prediction of every pair length from one reference length |
//! | [`stats`] | the small statistics used above (means, SD, t quantiles, seeded RNG) |
//!
//! All lengths are millimetres.

pub mod edma;
pub mod measure;
pub mod observers;
pub mod predict;
pub mod ratios;
pub mod scheme;
pub mod sides;
pub mod snap;
pub mod stats;
pub mod study;

pub use measure::{
    measure_pairs, DistanceMethod, MeasureError, PairMeasurement, PairStatus, SpecimenMeasurements,
};
pub use scheme::{CheckOptions, CheckedSet, LandmarkDef, Scheme, SchemeError, SetProblem, Side};
pub use snap::{snap_to_surface, SnapError, SnapOptions, SnapReport};
