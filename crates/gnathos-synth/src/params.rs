//! Shape parameters, generation options and the seeded class sampler.
//!
//! Lengths in millimetres, angles in degrees, before the global [`MandibleParams::size`]
//! factor (which scales the finished mesh and landmarks exactly).
//!
//! Adult ranges are the usual textbook orders of magnitude for dry adult mandibles
//! (measurement definitions after Martin & Saller 1957, *Lehrbuch der Anthropologie*;
//! typical adult values as tabulated in osteology references such as Bass, *Human
//! Osteology: A Laboratory and Field Manual*, and in mandibular sex-estimation studies,
//! e.g. Franklin et al. 2008, *Forensic Sci. Int.*, on bigonial/bicondylar breadth and
//! ramus height). The ranges below were written from that literature from memory and are
//! meant as plausible adult ranges, not as a verified population norm.

use serde::{Deserialize, Serialize};

use crate::error::SynthError;
use crate::rng::Pcg32;

/// The shape of one synthetic mandible.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MandibleParams {
    /// Global size factor, applied last as an exact scaling of every position (1 = as given).
    pub size: f64,
    /// Bigonial breadth go–go, mm (adult ~ 90–105; males larger).
    pub bigonial_breadth: f64,
    /// Bicondylar breadth between the lateral condylar poles, mm (adult ~ 110–130).
    pub bicondylar_breadth: f64,
    /// Body length: pogonion to the bigonial line, projected on the antero-posterior axis, mm
    /// (adult ~ 70–85).
    pub body_length: f64,
    /// Symphysis height infradentale–menton, mm (adult ~ 28–35).
    pub symphysis_height: f64,
    /// Body height at the first molar, alveolar crest to lower border, mm (adult ~ 25–32).
    pub body_height: f64,
    /// Body thickness (bucco-lingual) at the first molar, mm (adult ~ 11–15).
    pub body_thickness: f64,
    /// Symphysis thickness (labio-lingual, maximum), mm (adult ~ 13–17).
    pub symphysis_thickness: f64,
    /// Ramus height condylion–gonion, mm (adult ~ 55–70).
    pub ramus_height: f64,
    /// Minimum ramus breadth, mm (adult ~ 27–35).
    pub ramus_breadth: f64,
    /// Ramus thickness (medio-lateral) at mid-ramus, mm (adult ~ 6–9).
    pub ramus_thickness: f64,
    /// Gonial angle between the lower border and the posterior ramus border, degrees
    /// (adult ~ 115–130; males smaller).
    pub gonial_angle_deg: f64,
    /// Chin prominence: forward bulge of the mental protuberance, mm (~ 1–5).
    pub chin_prominence: f64,
    /// Depth of the sigmoid notch below condylion, mm (~ 10–16).
    pub notch_depth: f64,
    /// Coronion height relative to condylion, mm (~ −8 to +5; negative = lower).
    pub coronoid_rise: f64,
    /// Medio-lateral length of the condylar head, mm (~ 15–23).
    pub condyle_length: f64,
    /// Antero-posterior width of the condylar head, mm (~ 7–11).
    pub condyle_width: f64,
    /// Left/right asymmetry as a relative difference: the right side's bigonial half-breadth
    /// and ramus height are multiplied by `1 + asymmetry/2`, the left side's by `1 − asymmetry/2`
    /// (healthy adults ~ ±0.03).
    pub asymmetry: f64,
    /// Amplitude of the smooth random surface perturbation, mm (~ 0.5; 0 turns it off).
    pub perturbation_amplitude: f64,
    /// Seed of the perturbation field's phases and directions.
    pub perturbation_seed: u64,
}

impl Default for MandibleParams {
    /// A mean adult male.
    fn default() -> Self {
        Self {
            size: 1.0,
            bigonial_breadth: 98.0,
            bicondylar_breadth: 120.0,
            body_length: 78.0,
            symphysis_height: 32.0,
            body_height: 28.0,
            body_thickness: 13.0,
            symphysis_thickness: 15.0,
            ramus_height: 60.0,
            ramus_breadth: 31.0,
            ramus_thickness: 7.5,
            gonial_angle_deg: 122.0,
            chin_prominence: 3.0,
            notch_depth: 13.0,
            coronoid_rise: -2.0,
            condyle_length: 19.0,
            condyle_width: 9.0,
            asymmetry: 0.0,
            perturbation_amplitude: 0.5,
            perturbation_seed: 1,
        }
    }
}

impl MandibleParams {
    /// Checks every parameter against the range the generator can build (wider than the
    /// anatomical ranges; the class sampler stays well inside).
    pub fn validate(&self) -> Result<(), SynthError> {
        let checks: [(&'static str, f64, f64, f64); 19] = [
            ("size", self.size, 0.2, 5.0),
            ("bigonial_breadth", self.bigonial_breadth, 70.0, 125.0),
            ("bicondylar_breadth", self.bicondylar_breadth, 90.0, 150.0),
            ("body_length", self.body_length, 55.0, 100.0),
            ("symphysis_height", self.symphysis_height, 20.0, 45.0),
            ("body_height", self.body_height, 18.0, 40.0),
            ("body_thickness", self.body_thickness, 8.0, 20.0),
            ("symphysis_thickness", self.symphysis_thickness, 9.0, 22.0),
            ("ramus_height", self.ramus_height, 40.0, 85.0),
            ("ramus_breadth", self.ramus_breadth, 20.0, 42.0),
            ("ramus_thickness", self.ramus_thickness, 4.5, 12.0),
            ("gonial_angle_deg", self.gonial_angle_deg, 100.0, 145.0),
            ("chin_prominence", self.chin_prominence, 0.0, 8.0),
            ("notch_depth", self.notch_depth, 6.0, 22.0),
            ("coronoid_rise", self.coronoid_rise, -15.0, 10.0),
            ("condyle_length", self.condyle_length, 11.0, 28.0),
            ("condyle_width", self.condyle_width, 5.0, 14.0),
            ("asymmetry", self.asymmetry, -0.15, 0.15),
            (
                "perturbation_amplitude",
                self.perturbation_amplitude,
                0.0,
                1.5,
            ),
        ];
        for (name, value, min, max) in checks {
            if !(value >= min && value <= max) {
                return Err(SynthError::ParameterOutOfRange {
                    name,
                    value,
                    min,
                    max,
                });
            }
        }
        // Bicondylar breadth must exceed the bigonial breadth by enough room for the
        // rami to flare outwards and the condylar heads.
        let min_bicondylar = self.bigonial_breadth + 0.5 * self.condyle_length;
        if self.bicondylar_breadth < min_bicondylar {
            return Err(SynthError::ParameterOutOfRange {
                name: "bicondylar_breadth",
                value: self.bicondylar_breadth,
                min: min_bicondylar,
                max: 150.0,
            });
        }
        Ok(())
    }
}

/// How to mesh a specimen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenerateOptions {
    /// Target vertex count of the final mesh (met within about 5 %).
    pub target_vertices: usize,
    /// Isotropic remeshing passes after marching tetrahedra.
    pub remesh_iterations: usize,
}

impl Default for GenerateOptions {
    /// 23 500 vertices (about 47 000 triangles, the paper's digitizations), 6 passes.
    fn default() -> Self {
        Self {
            target_vertices: 23_500,
            remesh_iterations: 6,
        }
    }
}

impl GenerateOptions {
    /// Checks the options.
    pub fn validate(&self) -> Result<(), SynthError> {
        if !(2_000..=400_000).contains(&self.target_vertices) {
            return Err(SynthError::InvalidOption {
                name: "target_vertices",
                value: self.target_vertices as f64,
                expected: "a vertex count between 2000 and 400000",
            });
        }
        if self.remesh_iterations > 30 {
            return Err(SynthError::InvalidOption {
                name: "remesh_iterations",
                value: self.remesh_iterations as f64,
                expected: "at most 30 passes",
            });
        }
        Ok(())
    }
}

/// Mean and standard deviation of one parameter in a class.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Normal {
    /// Mean.
    pub mean: f64,
    /// Standard deviation (draws are truncated at ±2.5 SD).
    pub sd: f64,
}

const fn n(mean: f64, sd: f64) -> Normal {
    Normal { mean, sd }
}

/// A population class: a normal distribution per parameter (independent draws).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClassSpec {
    /// Class name (free text).
    pub name: String,
    /// Global size factor.
    pub size: Normal,
    /// See [`MandibleParams::bigonial_breadth`].
    pub bigonial_breadth: Normal,
    /// See [`MandibleParams::bicondylar_breadth`].
    pub bicondylar_breadth: Normal,
    /// See [`MandibleParams::body_length`].
    pub body_length: Normal,
    /// See [`MandibleParams::symphysis_height`].
    pub symphysis_height: Normal,
    /// See [`MandibleParams::body_height`].
    pub body_height: Normal,
    /// See [`MandibleParams::body_thickness`].
    pub body_thickness: Normal,
    /// See [`MandibleParams::symphysis_thickness`].
    pub symphysis_thickness: Normal,
    /// See [`MandibleParams::ramus_height`].
    pub ramus_height: Normal,
    /// See [`MandibleParams::ramus_breadth`].
    pub ramus_breadth: Normal,
    /// See [`MandibleParams::ramus_thickness`].
    pub ramus_thickness: Normal,
    /// See [`MandibleParams::gonial_angle_deg`].
    pub gonial_angle_deg: Normal,
    /// See [`MandibleParams::chin_prominence`].
    pub chin_prominence: Normal,
    /// See [`MandibleParams::notch_depth`].
    pub notch_depth: Normal,
    /// See [`MandibleParams::coronoid_rise`].
    pub coronoid_rise: Normal,
    /// See [`MandibleParams::condyle_length`].
    pub condyle_length: Normal,
    /// See [`MandibleParams::condyle_width`].
    pub condyle_width: Normal,
    /// See [`MandibleParams::asymmetry`].
    pub asymmetry: Normal,
    /// Perturbation amplitude (fixed for the class), mm.
    pub perturbation_amplitude: f64,
}

impl ClassSpec {
    /// Adult males aged 16–24, the paper's group. Means and SDs are plausible values for
    /// young adult males consistent with the ranges in [`MandibleParams`] (bigonial ~ 98 ± 5,
    /// bicondylar ~ 120 ± 5, ramus height ~ 60 ± 4, gonial angle ~ 121 ± 5°).
    pub fn adult_male_16_24() -> Self {
        // Linear dimensions of mandibles within one age/sex group are strongly correlated
        // through overall size (allometry): the class draws a global size factor (SD 5 %) and
        // only residual shape variation per dimension (40 % of the population SD of each
        // measurement), so that length *ratios* vary by a few per cent, as the paper found.
        Self {
            name: "adult male 16-24".to_string(),
            size: n(1.0, 0.05),
            bigonial_breadth: n(98.0, 2.0),
            bicondylar_breadth: n(120.0, 2.0),
            body_length: n(78.0, 1.6),
            symphysis_height: n(32.0, 0.8),
            body_height: n(28.0, 0.8),
            body_thickness: n(13.0, 0.4),
            symphysis_thickness: n(15.0, 0.4),
            ramus_height: n(60.0, 1.6),
            ramus_breadth: n(31.0, 1.0),
            ramus_thickness: n(7.5, 0.28),
            gonial_angle_deg: n(121.0, 2.0),
            chin_prominence: n(3.0, 0.32),
            notch_depth: n(13.0, 0.6),
            coronoid_rise: n(-2.0, 1.2),
            condyle_length: n(19.0, 0.6),
            condyle_width: n(9.0, 0.32),
            asymmetry: n(0.0, 0.015),
            perturbation_amplitude: 0.5,
        }
    }

    /// Draws the parameters of `count` specimens, deterministically from `seed`: specimen
    /// `i` depends only on `(seed, i)`, so a larger class extends a smaller one.
    pub fn sample(&self, count: usize, seed: u64) -> Vec<MandibleParams> {
        (0..count)
            .map(|i| self.sample_one(seed, i as u64))
            .collect()
    }

    /// Draws specimen number `index` of the class for `seed`.
    pub fn sample_one(&self, seed: u64, index: u64) -> MandibleParams {
        let mut rng = Pcg32::new(seed, 0x5EED_0000 + index);
        let mut d = |p: Normal| rng.truncated_normal(p.mean, p.sd);
        let mut params = MandibleParams {
            size: d(self.size),
            bigonial_breadth: d(self.bigonial_breadth),
            bicondylar_breadth: d(self.bicondylar_breadth),
            body_length: d(self.body_length),
            symphysis_height: d(self.symphysis_height),
            body_height: d(self.body_height),
            body_thickness: d(self.body_thickness),
            symphysis_thickness: d(self.symphysis_thickness),
            ramus_height: d(self.ramus_height),
            ramus_breadth: d(self.ramus_breadth),
            ramus_thickness: d(self.ramus_thickness),
            gonial_angle_deg: d(self.gonial_angle_deg),
            chin_prominence: d(self.chin_prominence).max(0.0),
            notch_depth: d(self.notch_depth),
            coronoid_rise: d(self.coronoid_rise),
            condyle_length: d(self.condyle_length),
            condyle_width: d(self.condyle_width),
            asymmetry: d(self.asymmetry),
            perturbation_amplitude: self.perturbation_amplitude,
            perturbation_seed: 0,
        };
        params.perturbation_seed = rng.next_u32() as u64 | ((rng.next_u32() as u64) << 32);
        // Keep the sample buildable: the rami need room to flare.
        let min_bicondylar = params.bigonial_breadth + 0.5 * params.condyle_length + 2.0;
        if params.bicondylar_breadth < min_bicondylar {
            params.bicondylar_breadth = min_bicondylar;
        }
        params
    }
}
