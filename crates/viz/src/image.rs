//! A plain RGB8 image buffer with atomic PNG output.

use crate::VizError;
use std::path::Path;

/// An RGB image, row-major, 3 bytes per pixel, origin at the top-left.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width · height · 3` bytes, row-major RGB.
    pub rgb: Vec<u8>,
}

impl Image {
    /// A `width × height` image filled with `color`.
    pub fn filled(width: u32, height: u32, color: [u8; 3]) -> Self {
        let mut rgb = Vec::with_capacity(width as usize * height as usize * 3);
        for _ in 0..width as usize * height as usize {
            rgb.extend_from_slice(&color);
        }
        Self { width, height, rgb }
    }

    /// Pixel at `(x, y)`. # Panics: out of bounds.
    pub fn get(&self, x: u32, y: u32) -> [u8; 3] {
        let i = (y as usize * self.width as usize + x as usize) * 3;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }

    /// Sets pixel `(x, y)`; silently ignores coordinates outside the image.
    pub fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return;
        }
        let i = (y as usize * self.width as usize + x as usize) * 3;
        self.rgb[i..i + 3].copy_from_slice(&c);
    }

    /// Copies `src` into `self` with its top-left corner at `(x0, y0)`,
    /// clipping at the borders.
    pub fn blit(&mut self, src: &Image, x0: i64, y0: i64) {
        for y in 0..src.height {
            for x in 0..src.width {
                self.put(x0 + x as i64, y0 + y as i64, src.get(x, y));
            }
        }
    }

    /// Box-filter downsampling by an integer factor (anti-aliasing after
    /// supersampled rendering). `factor = 1` returns a copy.
    ///
    /// # Panics
    /// If `factor == 0`.
    pub fn downsample(&self, factor: u32) -> Image {
        assert!(factor > 0);
        let w = self.width / factor;
        let h = self.height / factor;
        let mut out = Image::filled(w, h, [0, 0, 0]);
        let n = factor * factor;
        for y in 0..h {
            for x in 0..w {
                let mut acc = [0u32; 3];
                for dy in 0..factor {
                    for dx in 0..factor {
                        let p = self.get(x * factor + dx, y * factor + dy);
                        for c in 0..3 {
                            acc[c] += p[c] as u32;
                        }
                    }
                }
                out.put(
                    x as i64,
                    y as i64,
                    [(acc[0] / n) as u8, (acc[1] / n) as u8, (acc[2] / n) as u8],
                );
            }
        }
        out
    }

    /// Encodes the image as PNG bytes.
    pub fn to_png(&self) -> Result<Vec<u8>, VizError> {
        let mut out = Vec::new();
        let enc = image::codecs::png::PngEncoder::new(&mut out);
        image::ImageEncoder::write_image(
            enc,
            &self.rgb,
            self.width,
            self.height,
            image::ExtendedColorType::Rgb8,
        )
        .map_err(|e| VizError::Encode(e.to_string()))?;
        Ok(out)
    }

    /// Writes the image as PNG, atomically (temporary file in the same
    /// directory, then rename), so a reader never sees a half-written file.
    pub fn save_png(&self, path: &Path) -> Result<(), VizError> {
        mesh_io::write_bytes_atomic(path, &self.to_png()?).map_err(|e| VizError::Io {
            path: path.to_path_buf(),
            source: e,
        })
    }
}
