//! # gnathos-io
//!
//! Every file format gnathos reads or writes, one module per format. No stage above this
//! crate parses a file.

pub mod landmarks;
