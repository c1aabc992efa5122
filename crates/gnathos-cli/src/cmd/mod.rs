//! One module per subcommand.

pub mod convert;
pub mod demo;
pub mod geodesic;
pub mod inspect;
pub mod synth;
pub mod apply;
pub mod compare;
pub mod register;
pub mod scale;
pub mod validate;
