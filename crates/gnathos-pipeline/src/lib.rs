//! gnathos-pipeline: everything the `gnathos` command (and the Python package) orchestrates,
//! as library functions both call.
//!
//! Each command is one function taking a plain options struct and returning a `Serialize`
//! report (the `--json` output of the command, same keys):
//!
//! | command | function |
//! |---|---|
//! | `inspect` | [`inspect::inspect`] |
//! | `convert` | [`convert::convert`] |
//! | `geodesic` | [`geodesic::geodesic`] |
//! | `synth` | [`synth::write_class`] |
//! | `measure` | [`measure::measure`] |
//! | `consensus` | [`consensus::run`] |
//! | `study` | [`study::run`] (also [`study::compute`], [`study::write_outputs`]) |
//! | `predict` | [`predict::predict`] |
//! | `demo` | [`demo::run`] |
//! | `compare` | [`compare::compare`] |
//! | `scale` | [`scale::scale`] |
//! | `register` | [`register::register`] |
//! | `apply` | [`apply::apply`] |
//! | `validate` | [`validate::validate`] (per pair: [`validate::validate_pair`]) |
//! | `view` | [`view::view`] (the scene alone: [`view::scene`]) |
//! | `transfer-landmarks` | [`transfer::transfer`] |
//! | `landmarks convert` / `landmarks check` | [`landmarks::convert`] / [`landmarks::check`] |
//! | `landmark` | [`landmark::landmark`] |
//! | `study --shard K/N` | [`study::run_shard`] |
//! | `validate --shard K/N` | [`validate::run_shard`] |
//! | `merge` | [`shard::merge`] |
//! | `report` | [`cohort::report`] |
//!
//! Every landmark file is read through [`inputs::load_landmarks`]. Errors are
//! [`PipelineError`]s (stable [`PipelineError::kind`], [`PipelineError::file`],
//! [`PipelineError::place`]); lines meant for the user (warnings) come back in the reports'
//! `notes`; long operations report to a [`Progress`]. Nothing here prints, exits or reads
//! environment variables.

pub mod apply;
pub mod cohort;
pub mod compare;
pub mod consensus;
pub mod convert;
pub mod demo;
pub mod error;
pub mod figures;
pub mod geodesic;
pub mod inputs;
pub mod inspect;
pub mod landmark;
pub mod landmarks;
pub mod measure;
pub mod outputs;
pub mod points;
pub mod predict;
pub mod progress;
pub mod register;
pub mod scale;
pub mod shard;
pub mod stdio;
pub mod study;
pub mod synth;
pub mod transfer;
pub mod validate;
pub mod view;

pub use error::{Context, ErrorKind, PipelineError, Result};
pub use progress::{NoProgress, Progress};
