//! Landmark file formats (in progress).
