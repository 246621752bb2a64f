//! The on-disk basis cache: hit, miss, corrupt files, key sensitivity.

use spectral_basis::cache::cache_key;
use spectral_basis::{BasisCache, BasisOptions};

#[test]
fn round_trip_and_corruption() {
    let dir = tempfile::tempdir().unwrap();
    let cache = BasisCache::new(dir.path().join("c"));
    let mesh = mesh_gen::icosphere(2);
    let opts = BasisOptions::default();
    let (b1, r1) = cache.get_or_compute(&mesh, 8, &opts).unwrap();
    assert!(!r1.from_cache);
    let (b2, r2) = cache.get_or_compute(&mesh, 8, &opts).unwrap();
    assert!(r2.from_cache);
    assert_eq!(b1.eigenvalues, b2.eigenvalues);
    assert_eq!(b1.mass, b2.mass);
    for j in 0..8 {
        assert_eq!(b1.vectors.col_as_slice(j), b2.vectors.col_as_slice(j));
    }
    // no temp files left behind
    let names: Vec<_> = std::fs::read_dir(cache.dir())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
    // corrupt the file: recompute, no panic, file repaired
    let path = cache.path_for(cache_key(&mesh, 8, &opts));
    let mut bytes = std::fs::read(&path).unwrap();
    bytes.truncate(bytes.len() / 2);
    std::fs::write(&path, &bytes).unwrap();
    let (b3, r3) = cache.get_or_compute(&mesh, 8, &opts).unwrap();
    assert!(!r3.from_cache);
    assert_eq!(b1.eigenvalues, b3.eigenvalues);
    std::fs::write(&path, b"garbage").unwrap();
    let (_, r4) = cache.get_or_compute(&mesh, 8, &opts).unwrap();
    assert!(!r4.from_cache);
    let (_, r5) = cache.get_or_compute(&mesh, 8, &opts).unwrap();
    assert!(r5.from_cache);
}

#[test]
fn key_depends_on_mesh_and_settings() {
    let mesh = mesh_gen::icosphere(1);
    let opts = BasisOptions::default();
    let k0 = cache_key(&mesh, 8, &opts);
    assert_eq!(k0, cache_key(&mesh.clone(), 8, &opts));
    assert_ne!(k0, cache_key(&mesh, 9, &opts));
    let mut o2 = opts.clone();
    o2.tol = 1e-9;
    assert_ne!(k0, cache_key(&mesh, 8, &o2));
    let mut m2 = mesh.clone();
    m2.positions[3][0] = f64::from_bits(m2.positions[3][0].to_bits() + 1);
    assert_ne!(k0, cache_key(&m2, 8, &opts));
    let mut m3 = mesh.clone();
    m3.faces.swap(0, 1);
    assert_ne!(k0, cache_key(&m3, 8, &opts));
}

#[test]
fn fnv1a_reference_values() {
    // Published FNV-1a 64 test vectors.
    let h = |s: &[u8]| {
        let mut f = spectral_basis::cache::Fnv1a64::default();
        f.write(s);
        f.finish()
    };
    assert_eq!(h(b""), 0xcbf29ce484222325);
    assert_eq!(h(b"a"), 0xaf63dc4c8601ec8c);
    assert_eq!(h(b"foobar"), 0x85944171f73967e8);
}
