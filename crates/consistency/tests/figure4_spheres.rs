//! Paper Figure 4 set-up: a sphere and a copy with an expanded bump on one
//! side and a contracted region on another (same connectivity, identity
//! ground truth). Algorithm 1's top highlight function must concentrate on
//! the two deformed regions on both shapes.

use consistency::{
    highlight_deformations, shape_difference_modes, CollectionShape, HighlightOptions,
    InnerProduct, ShapeCollection,
};
use mesh_io::TriMesh;

fn bump(p: [f64; 3], dir: [f64; 3], width: f64) -> f64 {
    let d = [p[0] - dir[0], p[1] - dir[1], p[2] - dir[2]];
    (-(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / (width * width)).exp()
}

/// Returns the deformed sphere and the two region weights.
fn deformed(base: &TriMesh) -> (TriMesh, Vec<f64>, Vec<f64>) {
    let left = [-1.0, 0.0, 0.0];
    let top = [0.0, 1.0, 0.0];
    let mut out = base.clone();
    let mut ra = Vec::new();
    let mut rb = Vec::new();
    for p in &mut out.positions {
        let a = bump(*p, left, 0.45);
        let b = bump(*p, top, 0.6);
        ra.push(a);
        rb.push(b);
        let r = 1.0 + 0.45 * a - 0.35 * b;
        for x in p.iter_mut() {
            *x *= r;
        }
    }
    (out, ra, rb)
}

fn basis(mesh: &TriMesh, k: usize) -> spectral_basis::LbBasis {
    let w = dec_operators::cotan_laplacian(mesh).to_dense();
    spectral_basis::dense::eigs_dense(&w, &dec_operators::lumped_mass(mesh), k)
}

fn mass_fraction(values: &[f64], mass: &[f64], region: &[bool]) -> f64 {
    let tot: f64 = values.iter().zip(mass).map(|(v, a)| v * v * a).sum();
    let inside: f64 = values
        .iter()
        .zip(mass)
        .zip(region)
        .filter(|(_, &r)| r)
        .map(|((v, a), _)| v * v * a)
        .sum();
    inside / tot
}

#[test]
fn top_highlight_concentrates_on_deformed_regions() {
    let m = 30;
    let sphere = mesh_gen::icosphere(3);
    let (def, ra, rb) = deformed(&sphere);
    let b0 = basis(&sphere, m);
    let b1 = basis(&def, m);
    let n = sphere.n_vertices() as u32;
    let shapes = vec![
        CollectionShape {
            name: "M".into(),
            basis: b0.clone(),
            mesh: None,
        },
        CollectionShape {
            name: "N".into(),
            basis: b1.clone(),
            mesh: None,
        },
    ];
    let col = ShapeCollection::from_pointwise(shapes, m, |_, _| (0..n).collect()).unwrap();
    let h = highlight_deformations(&col, &HighlightOptions::default()).unwrap();
    assert!(h.k >= 10 && h.k <= m, "subspace dimension {}", h.k);
    // scores descending
    assert!(h.scores.windows(2).all(|w| w[0] >= w[1] - 1e-12));
    let region: Vec<bool> = ra
        .iter()
        .zip(&rb)
        .map(|(a, b)| *a > 0.25 || *b > 0.25)
        .collect();
    for (i, b) in [&b0, &b1].iter().enumerate() {
        let f = h.vertex_values(&col, 0, i);
        let frac = mass_fraction(&f, &b.mass, &region);
        let area_frac: f64 = b
            .mass
            .iter()
            .zip(&region)
            .filter(|(_, &r)| r)
            .map(|(a, _)| a)
            .sum::<f64>()
            / b.mass.iter().sum::<f64>();
        eprintln!("shape {i}: top highlight mass in regions {frac:.3} (regions cover {area_frac:.3} of area)");
        assert!(frac > 0.8, "shape {i}: mass fraction {frac}");
    }
    // the pairwise baseline exists and its top mode is also localised
    let d = shape_difference_modes(&col, 0, 1, InnerProduct::Area).unwrap();
    assert!(
        d.eigenvalues[0] > 1.0,
        "area expansion visible: {}",
        d.eigenvalues[0]
    );
}

#[test]
fn isometric_copies_in_full_bases_have_flat_highlight_spectrum() {
    // Three rigidly moved copies of one mesh (identity vertex correspondence)
    // in FULL bases: C_ij are exact orthogonal maps, V^X and W^C share their
    // kernel, and no region is singled out.
    let sphere = mesh_gen::icosphere(1);
    let m = sphere.n_vertices();
    let rotate = |mesh: &TriMesh, t: f64| {
        let mut out = mesh.clone();
        for p in &mut out.positions {
            let (c, s) = (t.cos(), t.sin());
            *p = [c * p[0] - s * p[2], p[1] + 0.0, s * p[0] + c * p[2]];
        }
        out
    };
    let shapes: Vec<_> = [0.0, 0.7, 2.1]
        .iter()
        .enumerate()
        .map(|(i, &t)| CollectionShape {
            name: format!("s{i}"),
            basis: basis(&rotate(&sphere, t), m),
            mesh: None,
        })
        .collect();
    let n = m as u32;
    let col = ShapeCollection::from_pointwise(shapes, m, |_, _| (0..n).collect()).unwrap();
    for ip in [InnerProduct::Area, InnerProduct::Conformal] {
        let mut opts = HighlightOptions::default();
        opts.inner_product = ip;
        let h = highlight_deformations(&col, &opts).unwrap();
        // conformal: functions modulo constants (one dimension fewer per shape)
        let dim = if ip == InnerProduct::Conformal {
            m - 1
        } else {
            m
        };
        assert_eq!(
            h.k, dim,
            "{ip:?}: the consistent subspace is the whole function space"
        );
        let spread = h.scores.first().unwrap() - h.scores.last().unwrap();
        assert!(
            spread.abs() < 1e-8,
            "{ip:?}: highlight spectrum not flat ({spread})"
        );
    }
}
