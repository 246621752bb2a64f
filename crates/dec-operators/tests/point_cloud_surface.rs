//! The oriented proxy mesh of a point cloud: on the vertices of an
//! outward-oriented humanoid (limbs close together, thin parts, where
//! unpropagated PCA normals point either way) the proxy faces agree with
//! the mesh's own normals; shuffled points give the same mesh up to the
//! permutation; two far-apart spheres are oriented each on its own, both
//! outward; bad input is a typed error.

use dec_operators::*;
use mesh_io::mesh::{cross, dot, sub};
use mesh_io::TriMesh;

fn face_normal(m: &TriMesh, f: [u32; 3]) -> [f64; 3] {
    let [a, b, c] = f.map(|v| m.positions[v as usize]);
    cross(sub(b, a), sub(c, a))
}

/// A posed FAUST-style humanoid at benchmark resolution (5.7k vertices;
/// at the ~1.2k of `Size::Tiny` the 30-neighbourhoods span whole limbs).
fn humanoid() -> TriMesh {
    let shapes = mesh_gen::datasets::faust_style(2, 1, mesh_gen::Size::Full).unwrap();
    shapes[1].1.clone()
}

#[test]
fn proxy_faces_agree_with_the_oriented_mesh() {
    let mesh = humanoid();
    let normals = vertex_normals(&mesh);
    let opts = PointCloudLaplacianOptions::default();
    let (proxy, report) = point_cloud_surface(&mesh.positions, &opts).unwrap();
    assert_eq!(proxy.n_vertices(), mesh.n_vertices());
    assert_eq!(report.n_faces, proxy.n_faces());
    assert_eq!(report.n_components, 1);
    // every face, judged at its first corner (the centre of the star it
    // was kept from) by the mesh's vertex normal; measured 0.985 (the rest:
    // triangles across thin parts, whatever their winding)
    let n_agree = proxy
        .faces
        .iter()
        .filter(|f| dot(face_normal(&proxy, **f), normals[f[0] as usize]) > 0.0)
        .count();
    let frac = n_agree as f64 / proxy.n_faces() as f64;
    assert!(frac > 0.97, "only {frac:.4} of the proxy faces agree");
    // the proxy's area is near the mesh's (stars overlap a little)
    let area = |m: &TriMesh| face_areas(m).iter().sum::<f64>();
    let ratio = area(&proxy) / area(&mesh);
    assert!((0.9..1.3).contains(&ratio), "area ratio {ratio}");
    assert!(
        report.n_orientation_conflicts * 100 < proxy.n_faces(),
        "{report:?}"
    );
}

#[test]
fn proxy_is_equivariant_under_point_permutation() {
    let mesh = humanoid();
    let n = mesh.n_vertices();
    // a fixed non-trivial permutation: i ↦ (7919 i + 13) mod n (n is not a multiple of 7919)
    let perm: Vec<usize> = (0..n).map(|i| (7919 * i + 13) % n).collect();
    let mut seen = vec![false; n];
    perm.iter().for_each(|&p| seen[p] = true);
    assert!(seen.iter().all(|&s| s), "not a permutation");
    // shuffled[perm[i]] = positions[i]
    let mut shuffled = vec![[0.0; 3]; n];
    for i in 0..n {
        shuffled[perm[i]] = mesh.positions[i];
    }
    let opts = PointCloudLaplacianOptions::default();
    let (a, _) = point_cloud_surface(&mesh.positions, &opts).unwrap();
    let (b, _) = point_cloud_surface(&shuffled, &opts).unwrap();
    // the same oriented triangles (as cyclic triples) under the relabelling;
    // a triangle two stars wind differently keeps the winding of the first
    // star in index order, which the relabelling changes: nearly all
    let canon = |f: [u32; 3]| {
        let m = (0..3).min_by_key(|&i| f[i]).unwrap();
        [f[m], f[(m + 1) % 3], f[(m + 2) % 3]]
    };
    let mut fa: Vec<[u32; 3]> = a
        .faces
        .iter()
        .map(|f| canon(f.map(|v| perm[v as usize] as u32)))
        .collect();
    let mut fb: Vec<[u32; 3]> = b.faces.iter().map(|&f| canon(f)).collect();
    fa.sort_unstable();
    fb.sort_unstable();
    assert_eq!(fa.len(), fb.len());
    let same = fa.iter().filter(|f| fb.binary_search(f).is_ok()).count();
    assert!(same * 100 >= 99 * fa.len(), "{same} of {}", fa.len());
}

#[test]
fn two_spheres_are_each_oriented_outward() {
    let s = mesh_gen::icosphere(3);
    let far = 10.0;
    let mut pts = s.positions.clone();
    // the second sphere mirrored (x ↦ −x) so that its extreme-x point
    // faces the first: the root choice is per component
    pts.extend(s.positions.iter().map(|p| [far - p[0], p[1], p[2]]));
    let (proxy, report) =
        point_cloud_surface(&pts, &PointCloudLaplacianOptions::default()).unwrap();
    assert_eq!(report.n_components, 2);
    let n0 = s.n_vertices();
    for f in &proxy.faces {
        let c = if f[0] as usize >= n0 {
            [far, 0.0, 0.0]
        } else {
            [0.0; 3]
        };
        let p = proxy.positions[f[0] as usize];
        assert!(
            dot(face_normal(&proxy, *f), sub(p, c)) > 0.0,
            "inward face {f:?}"
        );
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let opts = PointCloudLaplacianOptions::default();
    let mut pts = mesh_gen::icosphere(1).positions;
    pts[3][1] = f64::NAN;
    assert!(matches!(
        point_cloud_surface(&pts, &opts),
        Err(DecError::NonFiniteCoordinate { vertex: 3 })
    ));
    assert!(matches!(
        point_cloud_surface(&pts[..3], &opts),
        Err(DecError::InvalidOption { .. })
    ));
}
