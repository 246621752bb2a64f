//! Line plots (accuracy curves, spectra) as SVG and PNG.

use crate::image::Image;
use std::fmt::Write;

/// One named polyline of a plot.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// Points `(x, y)` in data units, drawn in order.
    pub points: Vec<(f64, f64)>,
    /// Draw a dot at every point (for spectra) instead of only a line.
    pub markers: bool,
}

/// A 2-D line plot with axes, ticks and a legend (legend and labels in the
/// SVG output only; the PNG has axes, grid and curves).
#[derive(Clone, Debug, Default)]
pub struct LinePlot {
    /// Title (SVG only).
    pub title: String,
    /// x-axis label (SVG only).
    pub x_label: String,
    /// y-axis label (SVG only).
    pub y_label: String,
    /// x range; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// y range; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
    /// The curves.
    pub series: Vec<Series>,
}

/// Matplotlib's tab10 palette.
pub const PALETTE: [[u8; 3]; 10] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [127, 127, 127],
    [188, 189, 34],
    [23, 190, 207],
];

impl LinePlot {
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let fit = |sel: fn(&(f64, f64)) -> f64| {
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            for s in &self.series {
                for p in s
                    .points
                    .iter()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                {
                    lo = lo.min(sel(p));
                    hi = hi.max(sel(p));
                }
            }
            if !lo.is_finite() {
                (0.0, 1.0)
            } else if hi <= lo {
                (lo - 0.5, lo + 0.5)
            } else {
                (lo, hi)
            }
        };
        (
            self.x_range.unwrap_or_else(|| fit(|p| p.0)),
            self.y_range.unwrap_or_else(|| fit(|p| p.1)),
        )
    }

    /// Renders the plot as a standalone SVG document (`width × height` px).
    pub fn to_svg(&self, width: u32, height: u32) -> String {
        let ((x0, x1), (y0, y1)) = self.ranges();
        let (ml, mr, mt, mb) = (70.0, 20.0, 36.0, 50.0);
        let pw = width as f64 - ml - mr;
        let ph = height as f64 - mt - mb;
        let sx = |x: f64| ml + (x - x0) / (x1 - x0) * pw;
        let sy = |y: f64| mt + ph - (y - y0) / (y1 - y0) * ph;
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="22" text-anchor="middle" font-size="14">{}</text>"#,
            width as f64 / 2.0,
            xml(&self.title)
        );
        for i in 0..=5 {
            let t = i as f64 / 5.0;
            let (xv, yv) = (x0 + t * (x1 - x0), y0 + t * (y1 - y0));
            let _ = writeln!(
                s,
                r##"<line x1="{0:.1}" y1="{1:.1}" x2="{0:.1}" y2="{2:.1}" stroke="#ddd"/><text x="{0:.1}" y="{3:.1}" text-anchor="middle">{4}</text>"##,
                sx(xv),
                mt,
                mt + ph,
                mt + ph + 16.0,
                tick(xv)
            );
            let _ = writeln!(
                s,
                r##"<line x1="{0:.1}" y1="{1:.1}" x2="{2:.1}" y2="{1:.1}" stroke="#ddd"/><text x="{3:.1}" y="{4:.1}" text-anchor="end">{5}</text>"##,
                ml,
                sy(yv),
                ml + pw,
                ml - 6.0,
                sy(yv) + 4.0,
                tick(yv)
            );
        }
        let _ = writeln!(
            s,
            r#"<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            ml + pw / 2.0,
            height as f64 - 12.0,
            xml(&self.x_label)
        );
        let _ = writeln!(
            s,
            r#"<text x="16" y="{0}" text-anchor="middle" transform="rotate(-90 16 {0})">{1}</text>"#,
            mt + ph / 2.0,
            xml(&self.y_label)
        );
        for (k, ser) in self.series.iter().enumerate() {
            let [r, g, b] = PALETTE[k % PALETTE.len()];
            let pts: Vec<String> = ser
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|&(x, y)| format!("{:.2},{:.2}", sx(x), sy(y)))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline fill="none" stroke="rgb({r},{g},{b})" stroke-width="2" points="{}"/>"#,
                pts.join(" ")
            );
            if ser.markers {
                for &(x, y) in ser
                    .points
                    .iter()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                {
                    let _ = writeln!(
                        s,
                        r#"<circle cx="{:.2}" cy="{:.2}" r="3" fill="rgb({r},{g},{b})"/>"#,
                        sx(x),
                        sy(y)
                    );
                }
            }
            let ly = mt + 14.0 + 16.0 * k as f64;
            let _ = writeln!(
                s,
                r#"<line x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="rgb({r},{g},{b})" stroke-width="3"/><text x="{3}" y="{4}">{5}</text>"#,
                ml + pw - 150.0,
                ly,
                ml + pw - 130.0,
                ml + pw - 124.0,
                ly + 4.0,
                xml(&ser.name)
            );
        }
        s.push_str("</svg>\n");
        s
    }

    /// Renders axes, grid and curves into a `width × height` image.
    pub fn to_image(&self, width: u32, height: u32) -> Image {
        let ((x0, x1), (y0, y1)) = self.ranges();
        let (ml, mr, mt, mb) = (40.0, 12.0, 12.0, 30.0);
        let pw = width as f64 - ml - mr;
        let ph = height as f64 - mt - mb;
        let sx = |x: f64| ml + (x - x0) / (x1 - x0) * pw;
        let sy = |y: f64| mt + ph - (y - y0) / (y1 - y0) * ph;
        let mut img = Image::filled(width, height, [255, 255, 255]);
        for i in 0..=5 {
            let t = i as f64 / 5.0;
            let gx = sx(x0 + t * (x1 - x0));
            let gy = sy(y0 + t * (y1 - y0));
            line(&mut img, (gx, mt), (gx, mt + ph), [221, 221, 221], 1.0);
            line(&mut img, (ml, gy), (ml + pw, gy), [221, 221, 221], 1.0);
        }
        for (a, b) in [
            ((ml, mt), (ml + pw, mt)),
            ((ml + pw, mt), (ml + pw, mt + ph)),
            ((ml + pw, mt + ph), (ml, mt + ph)),
            ((ml, mt + ph), (ml, mt)),
        ] {
            line(&mut img, a, b, [0, 0, 0], 1.0);
        }
        for (k, ser) in self.series.iter().enumerate() {
            let c = PALETTE[k % PALETTE.len()];
            let pts: Vec<(f64, f64)> = ser
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|&(x, y)| (sx(x), sy(y)))
                .collect();
            for w in pts.windows(2) {
                line(&mut img, w[0], w[1], c, 2.0);
            }
            if ser.markers {
                for &(x, y) in &pts {
                    disc(&mut img, x, y, 3.0, c);
                }
            }
        }
        img
    }
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn tick(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.2e}")
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// Draws a line of the given width by stamping discs along it.
fn line(img: &mut Image, a: (f64, f64), b: (f64, f64), c: [u8; 3], width: f64) {
    let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
    let steps = (len * 2.0).ceil().max(1.0) as usize;
    for i in 0..=steps {
        let t = i as f64 / steps as f64;
        disc(
            img,
            a.0 + t * (b.0 - a.0),
            a.1 + t * (b.1 - a.1),
            width / 2.0,
            c,
        );
    }
}

fn disc(img: &mut Image, x: f64, y: f64, r: f64, c: [u8; 3]) {
    let r = r.max(0.5);
    let (x0, x1) = ((x - r).floor() as i64, (x + r).ceil() as i64);
    let (y0, y1) = ((y - r).floor() as i64, (y + r).ceil() as i64);
    for py in y0..=y1 {
        for px in x0..=x1 {
            let dx = px as f64 + 0.5 - x;
            let dy = py as f64 + 0.5 - y;
            if dx * dx + dy * dy <= r * r + 0.25 {
                img.put(px, py, c);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plot() -> LinePlot {
        LinePlot {
            title: "curve <a&b>".into(),
            x_label: "geodesic error".into(),
            y_label: "% correspondences".into(),
            x_range: Some((0.0, 0.25)),
            y_range: Some((0.0, 1.0)),
            series: vec![Series {
                name: "adjoint".into(),
                points: vec![(0.0, 0.0), (0.1, 0.6), (0.25, 1.0)],
                markers: false,
            }],
        }
    }

    #[test]
    fn svg_is_well_formed_and_escaped() {
        let s = plot().to_svg(640, 480);
        assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
        assert!(s.contains("curve &lt;a&amp;b&gt;"));
        assert!(s.contains("<polyline"));
    }

    #[test]
    fn png_draws_curve_colour() {
        let img = plot().to_image(320, 240);
        let blue = PALETTE[0];
        let n = img.rgb.chunks(3).filter(|p| *p == blue).count();
        assert!(n > 100, "curve pixels: {n}");
    }
}
