//! Cleaning operations and re-indexing of maps.
mod common;

use mesh_io::clean::*;
use mesh_io::{apply_reindex, apply_reindex_pairs, validate, TriMesh};

#[test]
fn drop_unreferenced_keeps_order_and_attributes() {
    let mut m = common::grid(1, 1);
    m.positions.insert(1, [7.0, 7.0, 7.0]);
    for f in m.faces.iter_mut() {
        for i in f.iter_mut() {
            if *i >= 1 {
                *i += 1;
            }
        }
    }
    m.colors = Some((0..5).map(|i| [i as u8; 3]).collect());
    let (c, r) = drop_unreferenced_vertices(&m);
    assert_eq!(c.positions, common::grid(1, 1).positions);
    assert_eq!(c.faces, common::grid(1, 1).faces);
    assert_eq!(c.colors, Some(vec![[0; 3], [2; 3], [3; 3], [4; 3]]));
    assert_eq!(r.new_index, vec![Some(0), None, Some(1), Some(2), Some(3)]);
}

#[test]
fn merge_then_drop_degenerate_then_dedupe() {
    // A grid split along a seam: duplicate the middle column.
    let g = common::grid(2, 1); // vertices 0..6, row-major 3 per row
    let mut m = g.clone();
    m.positions.push(g.positions[1]); // 6 = copy of 1
    m.positions.push(g.positions[4]); // 7 = copy of 4
    for f in m.faces.iter_mut().skip(2) {
        for i in f.iter_mut() {
            *i = match *i {
                1 => 6,
                4 => 7,
                x => x,
            };
        }
    }
    m.faces.push([0, 1, 6]); // becomes degenerate after merging
    m.faces.push(g.faces[0]); // duplicate
    let before = validate(&m);
    assert_eq!(before.duplicate_vertices, 2);
    let (a, r1) = merge_duplicate_vertices(&m);
    assert_eq!(a.n_vertices(), 6);
    assert_eq!(r1.get(6), Some(1));
    assert_eq!(r1.get(7), Some(4));
    let (b, r2) = drop_degenerate_faces(&a);
    let (c, r3) = remove_duplicate_faces(&b);
    assert_eq!(c.faces, g.faces);
    let total = r1.then(&r2).then(&r3);
    assert_eq!(total.n_new, 6);
    let v = validate(&c);
    assert!(v.problems().is_empty(), "{:?}", v.problems());
}

#[test]
fn largest_component_and_map_following() {
    let a = common::octahedron();
    let mut m = common::grid(1, 1); // 4 vertices, 2 faces
    let off = m.n_vertices() as u32;
    m.positions
        .extend(a.positions.iter().map(|p| p.map(|x| x + 10.0)));
    m.faces.extend(a.faces.iter().map(|f| f.map(|i| i + off)));
    let (c, r) = keep_largest_component(&m);
    assert_eq!(c.n_faces(), 8);
    assert_eq!(r.new_index[..4], [None; 4]);
    assert_eq!(r.get(4), Some(0));
    // A map Y=m → X=m (identity) followed through the cleaning on both sides.
    let id: Vec<u32> = (0..m.n_vertices() as u32).collect();
    let t = apply_reindex(&id, &r, &r).unwrap();
    assert_eq!(t, (0..6).map(Some).collect::<Vec<_>>());
    let pairs = apply_reindex_pairs(&[(0, 0), (5, 4), (9, 9)], &r, &r);
    assert_eq!(pairs, vec![(1, 0), (5, 5)]);
    assert!(apply_reindex(&id[..3], &r, &r).is_err());
    let empty = keep_largest_component(&TriMesh::default());
    assert_eq!(empty.0.n_vertices(), 0);
}
