//! One module per subcommand.

pub mod apply;
pub mod compare;
pub mod consensus;
pub mod convert;
pub mod demo;
pub mod file_choice;
pub mod geodesic;
pub mod inspect;
pub mod landmark;
pub mod landmarks;
pub mod measure;
pub mod merge;
pub mod predict;
pub mod register;
pub mod report;
pub mod scale;
pub mod shell;
pub mod study;
pub mod synth;
pub mod transfer;
pub mod validate;
pub mod view;
