//! One module per subcommand.

pub mod convert;
pub mod demo;
pub mod geodesic;
pub mod inspect;
pub mod synth;
