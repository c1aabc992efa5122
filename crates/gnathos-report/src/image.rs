//! RGBA images and PNG encoding, plus the crate's internal floating-point canvas.

use thiserror::Error;

/// An 8-bit RGBA image, rows top to bottom, not premultiplied.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 4` bytes, row-major, top row first.
    pub rgba: Vec<u8>,
}

/// PNG encoding failed (the `png` crate's message, and the image size).
#[derive(Debug, Error)]
#[error("encoding a {width}x{height} PNG failed: {message}")]
pub struct PngError {
    /// Width of the image being encoded.
    pub width: u32,
    /// Height of the image being encoded.
    pub height: u32,
    /// The encoder's message.
    pub message: String,
}

impl Image {
    /// The pixel at column `x`, row `y` (top-left origin), or `None` outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 4;
        let p = self.rgba.get(i..i + 4)?;
        Some([p[0], p[1], p[2], p[3]])
    }

    /// Iterator over all pixels, row-major.
    pub fn pixels(&self) -> impl Iterator<Item = [u8; 4]> + '_ {
        self.rgba.chunks_exact(4).map(|p| [p[0], p[1], p[2], p[3]])
    }

    /// Encodes the image as PNG (8-bit RGBA, or RGB when every pixel is opaque).
    pub fn to_png(&self) -> Result<Vec<u8>, PngError> {
        if self.pixels().all(|p| p[3] == 255) {
            let rgb: Vec<u8> = self
                .rgba
                .chunks_exact(4)
                .flat_map(|p| [p[0], p[1], p[2]])
                .collect();
            encode_png(self.width, self.height, &rgb, png::ColorType::Rgb)
        } else {
            encode_png(self.width, self.height, &self.rgba, png::ColorType::Rgba)
        }
    }
}

/// Encodes 8-bit pixel data (`Rgb` or `Rgba`) as PNG bytes.
pub(crate) fn encode_png(
    width: u32,
    height: u32,
    data: &[u8],
    color: png::ColorType,
) -> Result<Vec<u8>, PngError> {
    let err = |e: png::EncodingError| PngError {
        width,
        height,
        message: e.to_string(),
    };
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(color);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(err)?;
        writer.write_image_data(data).map_err(err)?;
        writer.finish().map_err(err)?;
    }
    Ok(out)
}

/// A floating-point canvas with premultiplied RGBA in 0..=1, used for compositing and
/// anti-aliasing before quantising to an [`Image`].
#[derive(Debug, Clone)]
pub(crate) struct Canvas {
    pub width: usize,
    pub height: usize,
    pub px: Vec<[f32; 4]>,
}

impl Canvas {
    /// A canvas filled with one (straight-alpha, 8-bit) colour.
    pub fn filled(width: usize, height: usize, rgba: [u8; 4]) -> Self {
        let a = rgba[3] as f32 / 255.0;
        let c = [
            rgba[0] as f32 / 255.0 * a,
            rgba[1] as f32 / 255.0 * a,
            rgba[2] as f32 / 255.0 * a,
            a,
        ];
        Canvas {
            width,
            height,
            px: vec![c; width * height],
        }
    }

    /// Composites a straight-alpha colour with coverage `alpha` over pixel (x, y), clipped.
    #[inline]
    pub fn blend(&mut self, x: i64, y: i64, rgb: [f32; 3], alpha: f32) {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return;
        }
        let a = alpha.clamp(0.0, 1.0);
        let p = &mut self.px[y as usize * self.width + x as usize];
        for k in 0..3 {
            p[k] = rgb[k] * a + p[k] * (1.0 - a);
        }
        p[3] = a + p[3] * (1.0 - a);
    }

    /// Box-downsamples by an integer factor (each output pixel averages `factor²` pixels).
    pub fn downsample(&self, factor: usize) -> Canvas {
        if factor <= 1 {
            return self.clone();
        }
        let w = self.width / factor;
        let h = self.height / factor;
        let mut px = vec![[0.0f32; 4]; w * h];
        let inv = 1.0 / (factor * factor) as f32;
        for y in 0..h {
            for x in 0..w {
                let mut acc = [0.0f32; 4];
                for sy in 0..factor {
                    let row = (y * factor + sy) * self.width + x * factor;
                    for s in &self.px[row..row + factor] {
                        for k in 0..4 {
                            acc[k] += s[k];
                        }
                    }
                }
                px[y * w + x] = acc.map(|v| v * inv);
            }
        }
        Canvas {
            width: w,
            height: h,
            px,
        }
    }

    /// Quantises to an 8-bit straight-alpha [`Image`].
    pub fn to_image(&self) -> Image {
        let mut rgba = Vec::with_capacity(self.px.len() * 4);
        for p in &self.px {
            let a = p[3].clamp(0.0, 1.0);
            let un = |c: f32| {
                if a > 0.0 {
                    ((c / a).clamp(0.0, 1.0) * 255.0).round() as u8
                } else {
                    0
                }
            };
            rgba.extend_from_slice(&[un(p[0]), un(p[1]), un(p[2]), (a * 255.0).round() as u8]);
        }
        Image {
            width: self.width as u32,
            height: self.height as u32,
            rgba,
        }
    }
}

/// 8-bit RGB to 0..=1 floats.
#[inline]
pub(crate) fn to_f32(c: [u8; 3]) -> [f32; 3] {
    [
        c[0] as f32 / 255.0,
        c[1] as f32 / 255.0,
        c[2] as f32 / 255.0,
    ]
}
