//! # gnathos-report
//!
//! Pictures and report building blocks: [`colormap`] (distance ramps and colour bars),
//! [`raster`] (a small software rasterizer: no GPU, no display), [`plot`] (the paper's figures
//! with plotters, SVG and PNG with an embedded font) and [`html`] (a self-contained HTML report).
//!
//! Takes plain data (slices and small structs defined here) so that the CLI can feed it the
//! results of the other crates. Never prints, never reads system fonts: DejaVu Sans is vendored
//! in `assets/fonts/` (licence next to it) and compiled in.

pub mod colormap;
pub mod font;
pub mod image;
pub mod raster;

pub use colormap::{colors_for, ColorBar, ColorMap};
pub use image::Image;
pub use raster::{render, Coloring, Framing, Lighting, Marker, MeshLayer, RenderOptions, View};
pub mod html;
pub mod plot;
