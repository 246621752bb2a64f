//! Colormaps from scalar values to sRGB.

/// A colormap for per-vertex scalar fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Colormap {
    /// Perceptually uniform sequential map (matplotlib's viridis, sampled at
    /// nine points and interpolated linearly in sRGB). For non-negative
    /// fields such as highlight functions or errors.
    #[default]
    Viridis,
    /// Diverging blue–white–red map for signed fields; 0.5 maps to white.
    Diverging,
    /// Two-level map for binary fields (coverage): grey below 0.5, red above.
    Binary,
}

const VIRIDIS: [[u8; 3]; 9] = [
    [0x44, 0x01, 0x54],
    [0x48, 0x28, 0x78],
    [0x3e, 0x4a, 0x89],
    [0x31, 0x68, 0x8e],
    [0x26, 0x82, 0x8e],
    [0x1f, 0x9e, 0x89],
    [0x35, 0xb7, 0x79],
    [0x6d, 0xcd, 0x59],
    [0xfd, 0xe7, 0x25],
];

const DIVERGING: [[u8; 3]; 5] = [
    [0x3b, 0x4c, 0xc0],
    [0x8d, 0xb0, 0xfe],
    [0xf7, 0xf7, 0xf7],
    [0xf4, 0x9a, 0x7b],
    [0xb4, 0x04, 0x26],
];

fn lerp_table(table: &[[u8; 3]], t: f64) -> [u8; 3] {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (table.len() - 1) as f64;
    let i = (x.floor() as usize).min(table.len() - 2);
    let f = x - i as f64;
    let mut out = [0u8; 3];
    for c in 0..3 {
        let a = table[i][c] as f64;
        let b = table[i + 1][c] as f64;
        out[c] = (a + (b - a) * f).round() as u8;
    }
    out
}

impl Colormap {
    /// Colour of a value `t ∈ [0, 1]` (clamped; NaN maps to the low end).
    pub fn color(self, t: f64) -> [u8; 3] {
        match self {
            Colormap::Viridis => lerp_table(&VIRIDIS, t),
            Colormap::Diverging => lerp_table(&DIVERGING, t),
            Colormap::Binary => {
                if t >= 0.5 {
                    [0xd6, 0x27, 0x28]
                } else {
                    [0xbf, 0xbf, 0xbf]
                }
            }
        }
    }
}

/// Value range used to normalise a field: `(lo, hi)`. Non-finite values are
/// ignored; an empty or constant field gives `(v, v + 1)`.
pub fn field_range(values: &[f64]) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for &v in values.iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi <= lo {
        return (lo, lo + 1.0);
    }
    (lo, hi)
}

/// Maps every value to a colour: `t = (v − lo)/(hi − lo)` with `range` or,
/// when `None`, the field's own [`field_range`]. For the diverging map with
/// no range given, the range is symmetric about 0.
/// Returns one RGB triple per value. Cost O(len).
pub fn colorize(values: &[f64], map: Colormap, range: Option<(f64, f64)>) -> Vec<[u8; 3]> {
    let (lo, hi) = range.unwrap_or_else(|| {
        let (lo, hi) = field_range(values);
        if map == Colormap::Diverging {
            let m = lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE);
            (-m, m)
        } else {
            (lo, hi)
        }
    });
    let span = if hi > lo { hi - lo } else { 1.0 };
    values.iter().map(|&v| map.color((v - lo) / span)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endpoints_and_clamping() {
        assert_eq!(Colormap::Viridis.color(0.0), VIRIDIS[0]);
        assert_eq!(Colormap::Viridis.color(1.0), VIRIDIS[8]);
        assert_eq!(Colormap::Viridis.color(7.0), VIRIDIS[8]);
        assert_eq!(Colormap::Viridis.color(f64::NAN), VIRIDIS[0]);
        assert_eq!(Colormap::Diverging.color(0.5), [0xf7, 0xf7, 0xf7]);
    }

    #[test]
    fn viridis_luminance_increases() {
        let lum = |c: [u8; 3]| 0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64;
        let mut last = -1.0;
        for i in 0..=50 {
            let l = lum(Colormap::Viridis.color(i as f64 / 50.0));
            assert!(l > last, "luminance not monotone at {i}");
            last = l;
        }
    }

    #[test]
    fn colorize_uses_field_range() {
        let c = colorize(&[1.0, 2.0, 3.0], Colormap::Viridis, None);
        assert_eq!(c[0], VIRIDIS[0]);
        assert_eq!(c[2], VIRIDIS[8]);
        let d = colorize(&[-1.0, 0.0, 0.5], Colormap::Diverging, None);
        assert_eq!(d[1], [0xf7, 0xf7, 0xf7]);
    }
}
