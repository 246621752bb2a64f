//! A small headless z-buffer renderer for meshes with per-vertex scalar fields.

use crate::colormap::{field_range, Colormap};
use crate::image::Image;
use crate::VizError;
use mesh_io::mesh::{cross, dot, norm, sub};
use mesh_io::TriMesh;

/// Fixed camera presets. The camera is orthographic and looks at the centre
/// of the mesh's bounding box; the mesh fills ~90 % of the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum View {
    /// Looking down the −z axis (sees the +z side), `up` axis pointing up.
    #[default]
    Front,
    /// Looking down +z (sees the −z side).
    Back,
    /// Looking down −x (sees the +x side).
    Side,
    /// Looking down −x after a 180° turn (sees the −x side).
    OtherSide,
}

/// Which world axis points up in the image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum UpAxis {
    /// +y up (FAUST, SCAPE, most scans).
    #[default]
    Y,
    /// +z up.
    Z,
}

/// Shading mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Shading {
    /// Per-pixel interpolated normals and field values.
    #[default]
    Smooth,
    /// One normal and one (averaged) field value per triangle.
    Flat,
}

/// Largest side of the supersampled frame buffer [`render_mesh`] accepts.
pub const MAX_RENDER_SIDE: u32 = 32_768;
/// Largest pixel count of the supersampled frame buffer (2³⁰ ≈ 1.07e9
/// pixels, ≈ 34 GiB of buffers at [`BYTES_PER_SUPERSAMPLED_PIXEL`]; callers
/// check their memory budget first with [`render_memory_estimate`]).
pub const MAX_RENDER_PIXELS: u64 = 1 << 30;
/// Bytes held per supersampled pixel while rendering: depth (8), the
/// visible face and barycentrics (24), the colour buffer (3) rounded up.
pub const BYTES_PER_SUPERSAMPLED_PIXEL: u64 = 36;

/// Peak bytes [`render_mesh`] needs for a `width × height` image at
/// supersampling `ss` (frame buffers plus the downsampled RGB image),
/// excluding the mesh itself. Saturates instead of overflowing.
pub fn render_memory_estimate(width: u32, height: u32, ss: u32) -> u64 {
    let ss = ss.max(1) as u64;
    let px = (width as u64).saturating_mul(height as u64);
    px.saturating_mul(ss * ss)
        .saturating_mul(BYTES_PER_SUPERSAMPLED_PIXEL)
        .saturating_add(px.saturating_mul(4))
}

/// Rendering options; `Default` gives a 512 × 512 smooth-shaded front view
/// with viridis colours and 2× supersampling.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub struct RenderOptions {
    /// Output width in pixels (default 512).
    pub width: u32,
    /// Output height in pixels (default 512).
    pub height: u32,
    /// Camera preset (default [`View::Front`]).
    pub view: View,
    /// Up axis (default [`UpAxis::Y`]).
    pub up: UpAxis,
    /// Shading mode (default smooth).
    pub shading: Shading,
    /// Colormap for the field (default viridis).
    pub colormap: Colormap,
    /// Field range `(lo, hi)`; `None` uses the field's min and max.
    pub range: Option<(f64, f64)>,
    /// Background colour (default white).
    pub background: [u8; 3],
    /// Colour used when no field is given (default light grey).
    pub base_color: [u8; 3],
    /// Supersampling factor per axis for anti-aliasing (default 2).
    pub supersample: u32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            width: 512,
            height: 512,
            view: View::Front,
            up: UpAxis::Y,
            shading: Shading::Smooth,
            colormap: Colormap::Viridis,
            range: None,
            background: [255, 255, 255],
            base_color: [200, 200, 200],
            supersample: 2,
        }
    }
}

/// World → camera rotation rows (x right, y up, z towards the viewer).
fn camera_frame(view: View, up: UpAxis) -> [[f64; 3]; 3] {
    // First bring the up axis to +y.
    let to_y: [[f64; 3]; 3] = match up {
        UpAxis::Y => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        UpAxis::Z => [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]],
    };
    let rot: [[f64; 3]; 3] = match view {
        View::Front => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        View::Back => [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]],
        View::Side => [[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]],
        View::OtherSide => [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]],
    };
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| rot[i][k] * to_y[k][j]).sum();
        }
    }
    m
}

fn apply(m: &[[f64; 3]; 3], p: [f64; 3]) -> [f64; 3] {
    [dot(m[0], p), dot(m[1], p), dot(m[2], p)]
}

/// Renders `mesh` with an optional per-vertex scalar `field`.
///
/// Orthographic projection, z-buffer, two-sided Lambertian headlight
/// (ambient 0.35 + diffuse 0.65). With `field = None` the mesh is drawn in
/// `base_color`. The output is `width × height` after downsampling.
///
/// # Errors
/// [`VizError::FieldSize`] when `field.len() != n_vertices`,
/// [`VizError::EmptyMesh`] for a mesh without faces, [`VizError::NonFinite`]
/// for NaN/inf coordinates.
///
/// # Performance
/// O(n_faces + covered pixels); a 7k-vertex mesh at 512² with 2×
/// supersampling takes a few milliseconds.
pub fn render_mesh(
    mesh: &TriMesh,
    field: Option<&[f64]>,
    opts: &RenderOptions,
) -> Result<Image, VizError> {
    if let Some(f) = field {
        if f.len() != mesh.n_vertices() {
            return Err(VizError::FieldSize {
                expected: mesh.n_vertices(),
                got: f.len(),
            });
        }
    }
    render_impl(mesh, field, None, opts)
}

/// Renders `mesh` with per-vertex RGB `colors` (interpolated inside each
/// face with [`Shading::Smooth`], averaged with [`Shading::Flat`]), lit as
/// [`render_mesh`]; `opts.colormap` and `opts.range` are unused.
///
/// # Errors
/// As [`render_mesh`] ([`VizError::FieldSize`] when
/// `colors.len() != n_vertices`).
///
/// # Performance
/// As [`render_mesh`].
pub fn render_mesh_rgb(
    mesh: &TriMesh,
    colors: &[[u8; 3]],
    opts: &RenderOptions,
) -> Result<Image, VizError> {
    if colors.len() != mesh.n_vertices() {
        return Err(VizError::FieldSize {
            expected: mesh.n_vertices(),
            got: colors.len(),
        });
    }
    render_impl(mesh, None, Some(colors), opts)
}

fn render_impl(
    mesh: &TriMesh,
    field: Option<&[f64]>,
    rgb: Option<&[[u8; 3]]>,
    opts: &RenderOptions,
) -> Result<Image, VizError> {
    if mesh.faces.is_empty() || mesh.positions.is_empty() {
        return Err(VizError::EmptyMesh);
    }
    if mesh.positions.iter().flatten().any(|x| !x.is_finite()) {
        return Err(VizError::NonFinite);
    }
    let n = mesh.n_vertices();
    if mesh.faces.iter().flatten().any(|&i| i as usize >= n) {
        return Err(VizError::BadIndex);
    }
    let ss = opts.supersample.max(1);
    let (w, h) = match (opts.width.checked_mul(ss), opts.height.checked_mul(ss)) {
        (Some(w), Some(h))
            if opts.width > 0
                && opts.height > 0
                && w <= MAX_RENDER_SIDE
                && h <= MAX_RENDER_SIDE
                && w as u64 * h as u64 <= MAX_RENDER_PIXELS =>
        {
            (w, h)
        }
        _ => {
            return Err(VizError::ImageSize {
                width: opts.width,
                height: opts.height,
                supersample: ss,
                max: MAX_RENDER_SIDE,
                max_pixels: MAX_RENDER_PIXELS,
            })
        }
    };
    let frame = camera_frame(opts.view, opts.up);

    // Camera-space positions, centred and scaled to fit.
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let cam: Vec<[f64; 3]> = mesh.positions.iter().map(|&p| apply(&frame, p)).collect();
    for p in &cam {
        for c in 0..3 {
            lo[c] = lo[c].min(p[c]);
            hi[c] = hi[c].max(p[c]);
        }
    }
    let centre = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(f64::MIN_POSITIVE);
    let scale = 0.9 * (w.min(h) as f64) / extent;
    let screen: Vec<[f64; 3]> = cam
        .iter()
        .map(|p| {
            [
                w as f64 * 0.5 + (p[0] - centre[0]) * scale,
                h as f64 * 0.5 - (p[1] - centre[1]) * scale,
                p[2],
            ]
        })
        .collect();

    // Normals in camera space.
    let face_n: Vec<[f64; 3]> = mesh
        .faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|i| cam[i as usize]);
            let nrm = cross(sub(b, a), sub(c, a));
            let l = norm(nrm);
            if l > 0.0 {
                [nrm[0] / l, nrm[1] / l, nrm[2] / l]
            } else {
                [0.0, 0.0, 1.0]
            }
        })
        .collect();
    let mut vert_n = vec![[0.0f64; 3]; n];
    if opts.shading == Shading::Smooth {
        for (f, fnrm) in mesh.faces.iter().zip(&face_n) {
            for &v in f {
                for c in 0..3 {
                    vert_n[v as usize][c] += fnrm[c];
                }
            }
        }
    }

    let (flo, fhi) = opts
        .range
        .unwrap_or_else(|| field.map(field_range).unwrap_or((0.0, 1.0)));
    let span = if fhi > flo { fhi - flo } else { 1.0 };
    let tval = |v: f64| (v - flo) / span;

    // Pass 1 (visibility): nearest face and its barycentric weights per
    // pixel. Pass 2 shades each visible pixel once (deferred shading), so
    // the cost of normals and colours does not grow with overdraw.
    let npix = w as usize * h as usize;
    let mut zbuf = vec![f64::NEG_INFINITY; npix];
    let mut hit: Vec<(u32, f64, f64)> = vec![(u32::MAX, 0.0, 0.0); npix];
    for (fi, f) in mesh.faces.iter().enumerate() {
        let idx = f.map(|i| i as usize);
        let [p0, p1, p2] = idx.map(|i| screen[i]);
        let area = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
        if area.abs() < 1e-12 {
            continue;
        }
        let xmin = p0[0].min(p1[0]).min(p2[0]).floor().max(0.0) as i64;
        let xmax = p0[0].max(p1[0]).max(p2[0]).ceil().min(w as f64 - 1.0) as i64;
        let ymin = p0[1].min(p1[1]).min(p2[1]).floor().max(0.0) as i64;
        let ymax = p0[1].max(p1[1]).max(p2[1]).ceil().min(h as f64 - 1.0) as i64;
        for y in ymin..=ymax {
            let py = y as f64 + 0.5;
            let row = y as usize * w as usize;
            for x in xmin..=xmax {
                let px = x as f64 + 0.5;
                let w0 = ((p1[0] - px) * (p2[1] - py) - (p1[1] - py) * (p2[0] - px)) / area;
                let w1 = ((p2[0] - px) * (p0[1] - py) - (p2[1] - py) * (p0[0] - px)) / area;
                let w2 = 1.0 - w0 - w1;
                if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                    continue;
                }
                let z = w0 * p0[2] + w1 * p1[2] + w2 * p2[2];
                let zi = row + x as usize;
                if z <= zbuf[zi] {
                    continue;
                }
                zbuf[zi] = z;
                hit[zi] = (fi as u32, w0, w1);
            }
        }
    }
    let mut img = Image::filled(w, h, opts.background);
    for (zi, &(fi, w0, w1)) in hit.iter().enumerate() {
        if fi == u32::MAX {
            continue;
        }
        let fi = fi as usize;
        let idx = mesh.faces[fi].map(|i| i as usize);
        let w2 = 1.0 - w0 - w1;
        let nrm = match opts.shading {
            Shading::Flat => face_n[fi],
            Shading::Smooth => {
                let [a, b, c] = idx.map(|i| vert_n[i]);
                let v = [
                    w0 * a[0] + w1 * b[0] + w2 * c[0],
                    w0 * a[1] + w1 * b[1] + w2 * c[1],
                    w0 * a[2] + w1 * b[2] + w2 * c[2],
                ];
                let l = norm(v).max(f64::MIN_POSITIVE);
                [v[0] / l, v[1] / l, v[2] / l]
            }
        };
        let light = 0.35 + 0.65 * nrm[2].abs();
        let mix = |c: [[u8; 3]; 3], w: [f64; 3]| -> [u8; 3] {
            [0, 1, 2].map(|k| {
                (w[0] * c[0][k] as f64 + w[1] * c[1][k] as f64 + w[2] * c[2][k] as f64)
                    .round()
                    .clamp(0.0, 255.0) as u8
            })
        };
        let base = match (field, opts.shading) {
            (None, shading) => match rgb {
                None => opts.base_color,
                Some(cv) => {
                    let c = idx.map(|i| cv[i]);
                    match shading {
                        Shading::Flat => mix(c, [1.0 / 3.0; 3]),
                        Shading::Smooth => mix(c, [w0, w1, w2]),
                    }
                }
            },
            (Some(fv), Shading::Flat) => opts
                .colormap
                .color(tval((fv[idx[0]] + fv[idx[1]] + fv[idx[2]]) / 3.0)),
            (Some(fv), Shading::Smooth) => opts
                .colormap
                .color(tval(w0 * fv[idx[0]] + w1 * fv[idx[1]] + w2 * fv[idx[2]])),
        };
        let shade = base.map(|c| (c as f64 * light).round().min(255.0) as u8);
        img.put((zi % w as usize) as i64, (zi / w as usize) as i64, shade);
    }
    Ok(img.downsample(ss))
}
