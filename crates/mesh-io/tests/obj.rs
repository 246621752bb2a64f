//! OBJ reader quirks (checked against `tobj` as an oracle), writer, bad input.
mod common;

use mesh_io::{parse_obj, MeshIoError, TriMesh};

const QUAD_FORMS: &str = "# test\r\nmtllib x.mtl\r\no thing\r\nv 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\nvt 0 0\r\nvt 1 0\r\nvt 1 1\r\nvn 0 0 1\r\ng grp\r\nusemtl m\r\ns 1\r\nf 1/1/1 2/2/1 3/3/1\r\nf 1//1 3//1 4//1\r\nf -4/1 -2/2 -1/3\r\nl 1 2\r\n";

#[test]
fn corner_forms_negative_indices_and_ignored_statements() {
    let m = parse_obj(QUAD_FORMS.as_bytes(), "q.obj").unwrap();
    assert_eq!(m.n_vertices(), 4);
    assert_eq!(m.faces, vec![[0, 1, 2], [0, 2, 3], [0, 2, 3]]);
    assert!(m.normals.is_none(), "one vn for 4 v: not per-vertex");
}

#[test]
fn polygon_fan_and_forward_reference_and_continuation() {
    let src = "f 1 2 3 4 5\nv 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 \\\n 2 0\nv 0 1 0\n";
    let m = parse_obj(src.as_bytes(), "p.obj").unwrap();
    assert_eq!(m.faces, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
    assert_eq!(m.positions[3], [1.0, 2.0, 0.0]);
}

#[test]
fn vertex_colors_and_per_vertex_normals() {
    let src = "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nvn 0 0 1\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\n";
    let m = parse_obj(src.as_bytes(), "c.obj").unwrap();
    assert_eq!(m.colors, Some(vec![[255, 0, 0], [0, 255, 0], [0, 0, 255]]));
    assert_eq!(m.normals, Some(vec![[0.0, 0.0, 1.0]; 3]));
}

/// `tobj` renumbers vertices by first use; compare triangle *geometry*.
fn tobj_triangles(src: &str) -> Vec<[[f64; 3]; 3]> {
    let opts = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _) = tobj::load_obj_buf(&mut src.as_bytes(), &opts, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .unwrap();
    let mut out = Vec::new();
    for m in models {
        let p = &m.mesh.positions;
        for t in m.mesh.indices.chunks(3) {
            out.push([0, 1, 2].map(|k| {
                let i = t[k] as usize * 3;
                [p[i], p[i + 1], p[i + 2]]
            }));
        }
    }
    out
}

fn our_triangles(m: &TriMesh) -> Vec<[[f64; 3]; 3]> {
    m.faces
        .iter()
        .map(|f| f.map(|i| m.positions[i as usize]))
        .collect()
}

#[test]
fn agrees_with_tobj_on_geometry_but_keeps_file_vertex_order() {
    // Faces use vertices out of order and vertex 1 (0-based) is unreferenced.
    let src =
        "v 0 0 0\nv 9 9 9\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 2 0\nf 5 4 3\nf 1 3 4 5\no b\nf 6 4 -4\n";
    let ours = parse_obj(src.as_bytes(), "o.obj").unwrap();
    assert_eq!(ours.n_vertices(), 6, "file order, unreferenced kept");
    assert_eq!(ours.positions[1], [9.0, 9.0, 9.0]);
    assert_eq!(our_triangles(&ours), tobj_triangles(src));
    let grid = common::grid(3, 2);
    let mut text = Vec::new();
    mesh_io::write_obj_to(&mut text, &grid, "g.obj").unwrap();
    let text = String::from_utf8(text).unwrap();
    assert_eq!(
        our_triangles(&parse_obj(text.as_bytes(), "g.obj").unwrap()),
        tobj_triangles(&text)
    );
}

fn err(src: &str) -> MeshIoError {
    let e = parse_obj(src.as_bytes(), "bad.obj").expect_err("should fail");
    common::assert_names(&e, "bad.obj");
    e
}

#[test]
fn bad_inputs() {
    assert!(matches!(
        err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
        MeshIoError::IndexOutOfRange { index: 3, n: 3, .. }
    ));
    assert!(matches!(
        err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n"),
        MeshIoError::IndexOutOfRange { index: -1, .. }
    ));
    assert!(matches!(
        err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"),
        MeshIoError::Parse { .. }
    ));
    assert!(matches!(
        err("v 0 0 0\nv 1 0 0\nf 1 2\n"),
        MeshIoError::Parse { .. }
    ));
    let e = err("v 0 0 0\nv 1 x 0\n");
    assert!(
        matches!(
            e,
            MeshIoError::Parse {
                at: mesh_io::Location::Line(2),
                ..
            }
        ),
        "{e}"
    );
    assert!(matches!(err("v 0 0\n"), MeshIoError::Parse { .. }));
    assert!(matches!(
        err("v 0 0 0\nf a b c\n"),
        MeshIoError::Parse { .. }
    ));
    assert!(matches!(
        err("v 0 0 0\nf 1 1 99999999999999999999\n"),
        MeshIoError::Parse { .. }
    ));
}

#[test]
fn texture_coordinates_per_vertex_seams_and_bad_indices() {
    // Corner-indexed vt (not like v): consistent per vertex → kept.
    let text = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0.5 0.5\nvt 0 0\nvt 1 0\nvt 0 1\n\
f 1/2 2/3 3/4\nf 2/3 4/1 3/4\n";
    let m = mesh_io::parse_obj(text, "uv.obj").unwrap();
    assert_eq!(
        m.uvs.unwrap(),
        vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.5, 0.5]]
    );
    // A seam (vertex 2 gets two different vt) → no per-vertex UVs.
    let seam = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0.9 0\n\
f 1/1 2/2 3/3\nf 2/4 4/1 3/3\n";
    assert!(mesh_io::parse_obj(seam, "seam.obj").unwrap().uvs.is_none());
    // Corners without vt → none; a vt index past the list → typed error.
    let partial = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2 3\n";
    assert!(mesh_io::parse_obj(partial, "p.obj").unwrap().uvs.is_none());
    let bad = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/3\n";
    let e = mesh_io::parse_obj(bad, "bad.obj").unwrap_err().to_string();
    assert!(e.contains("bad.obj"), "{e}");
    // Material lines for a texture.
    let mut buf = Vec::new();
    let tex = mesh_io::parse_obj(text, "uv.obj").unwrap();
    mesh_io::write_obj_with_material(&mut buf, &tex, "t.obj", Some(("t.mtl", "tex"))).unwrap();
    let s = String::from_utf8(buf.clone()).unwrap();
    assert!(s.contains("mtllib t.mtl\nusemtl tex\n") && s.contains("f 1/1 2/2 3/3"));
    assert_eq!(mesh_io::parse_obj(&buf, "t.obj").unwrap(), tex);
}

#[test]
fn normal_index_out_of_range_is_an_error() {
    // Like an out-of-range `vt`, a corner naming a `vn` that does not exist
    // is a malformed file (docs/CLI.md, "Borderline inputs"); forward
    // references to later `vn` lines stay valid.
    let base = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\n";
    for (corner, needle) in [
        ("1//9", "normal index 9"),
        ("1//-3", "normal index -3"),
        ("1//0", "normal index 0"),
    ] {
        let text = format!("{base}f {corner} 3 2\nf 1 2 4\n");
        let e = parse_obj(text.as_bytes(), "vn.obj")
            .unwrap_err()
            .to_string();
        assert!(e.contains("vn.obj") && e.contains(needle), "{corner}: {e}");
    }
    let forward = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//2 2//2 3//2\nvn 0 0 1\nvn 0 0 1\n";
    assert_eq!(
        parse_obj(forward.as_bytes(), "fw.obj").unwrap().n_faces(),
        1
    );
}
