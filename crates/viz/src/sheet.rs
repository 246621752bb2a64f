//! Contact sheets: many renders tiled into one image.

use crate::image::Image;

/// Tiles `tiles` row-major into a grid with `cols` columns and a `gap`-pixel
/// margin of `background` around every tile. Tiles may differ in size; each
/// cell is as large as the largest tile. Returns a 1 × 1 image for no tiles.
pub fn contact_sheet(tiles: &[Image], cols: usize, gap: u32, background: [u8; 3]) -> Image {
    if tiles.is_empty() || cols == 0 {
        return Image::filled(1, 1, background);
    }
    let cw = tiles.iter().map(|t| t.width).max().unwrap_or(1);
    let ch = tiles.iter().map(|t| t.height).max().unwrap_or(1);
    let rows = tiles.len().div_ceil(cols);
    let ncols = cols.min(tiles.len());
    let w = ncols as u32 * (cw + gap) + gap;
    let h = rows as u32 * (ch + gap) + gap;
    let mut sheet = Image::filled(w, h, background);
    for (i, t) in tiles.iter().enumerate() {
        let (r, c) = (i / cols, i % cols);
        let x0 = gap + c as u32 * (cw + gap) + (cw - t.width) / 2;
        let y0 = gap + r as u32 * (ch + gap) + (ch - t.height) / 2;
        sheet.blit(t, x0 as i64, y0 as i64);
    }
    sheet
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout() {
        let a = Image::filled(4, 3, [255, 0, 0]);
        let b = Image::filled(2, 2, [0, 255, 0]);
        let s = contact_sheet(&[a.clone(), b, a], 2, 1, [0, 0, 0]);
        assert_eq!((s.width, s.height), (2 * 5 + 1, 2 * 4 + 1));
        assert_eq!(s.get(1, 1), [255, 0, 0]);
        assert_eq!(s.get(0, 0), [0, 0, 0]);
        // second tile is centred in its 4 × 3 cell starting at x = 6
        assert_eq!(s.get(7, 1), [0, 255, 0]);
    }
}
