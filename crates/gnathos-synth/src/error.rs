//! Errors of the generator.

/// Why a specimen could not be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SynthError {
    /// A shape parameter is outside the range the generator can build.
    #[error("parameter `{name}` = {value} is outside the buildable range {min}..={max} (mm or degrees); choose a value in that range")]
    ParameterOutOfRange {
        /// Field name in [`crate::MandibleParams`].
        name: &'static str,
        /// The value given.
        value: f64,
        /// Smallest accepted value.
        min: f64,
        /// Largest accepted value.
        max: f64,
    },
    /// A generation option is unusable.
    #[error("option `{name}` = {value} is invalid: {expected}")]
    InvalidOption {
        /// Field name in [`crate::GenerateOptions`].
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is expected instead.
        expected: &'static str,
    },
    /// The implicit surface did not mesh into one closed manifold (a generator bug or an
    /// extreme parameter combination).
    #[error("meshing failed: {0}; try parameters nearer the class means or another vertex count")]
    Meshing(String),
}
