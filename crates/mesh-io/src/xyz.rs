//! XYZ point files (`.xyz`): ASCII, one point per line.
//!
//! # Accepted dialect
//! - Each data line holds `x y z` or `x y z nx ny nz` (a unit normal per
//!   point, as written by most scanners and by this crate's writer),
//!   separated by blanks, tabs or commas; every data line has the same
//!   number of fields (the first one decides).
//! - `#` comments, blank lines and CRLF are skipped.
//! - Point `i` is the `i`-th data line (0-based): maps of a point cloud are
//!   indexed in file order.
//!
//! The result is a [`TriMesh`] without faces (see
//! [`crate::read_shape`] / [`crate::PointCloud`] for the typed view).

use std::io::{Read, Write};
use std::path::Path;

use crate::error::{Location, MeshIoError, Result};
use crate::text::{parse_f64, show, Lines};
use crate::TriMesh;

/// Parses XYZ text from memory. `name` is used in error messages.
///
/// # Errors
/// [`MeshIoError::Parse`] (with the 1-based line number) for a line that is
/// not 3 or 6 numbers, a field count that differs from the first data
/// line's, or text that is not a number.
///
/// # Performance
/// One pass, `O(len(data))`; memory `24 n` bytes (`48 n` with normals).
pub fn parse_xyz(data: &[u8], name: impl AsRef<Path>) -> Result<TriMesh> {
    let file = name.as_ref();
    let mut positions = Vec::new();
    let mut normals: Vec<[f64; 3]> = Vec::new();
    let mut width = None;
    let mut vals = [0.0f64; 6];
    for (line_no, line) in Lines::new(data, Some(b'#')) {
        let mut n = 0;
        for tok in line
            .split(|&b| b.is_ascii_whitespace() || b == b',')
            .filter(|t| !t.is_empty())
        {
            if n == 6 {
                return Err(MeshIoError::parse(
                    file,
                    Location::Line(line_no),
                    format!("more than 6 fields in `{}`", show(line)),
                ));
            }
            vals[n] = parse_f64(tok).ok_or_else(|| {
                MeshIoError::parse(
                    file,
                    Location::Line(line_no),
                    format!("`{}` is not a number", show(tok)),
                )
            })?;
            n += 1;
        }
        if n != 3 && n != 6 {
            return Err(MeshIoError::parse(
                file,
                Location::Line(line_no),
                format!("expected `x y z` or `x y z nx ny nz`, found {n} fields"),
            ));
        }
        match width {
            None => width = Some(n),
            Some(w) if w != n => {
                return Err(MeshIoError::parse(
                    file,
                    Location::Line(line_no),
                    format!("{n} fields, but the first point has {w}"),
                ))
            }
            _ => {}
        }
        positions.push([vals[0], vals[1], vals[2]]);
        if n == 6 {
            normals.push([vals[3], vals[4], vals[5]]);
        }
    }
    let mut m = TriMesh::new(positions, Vec::new());
    if width == Some(6) {
        m.normals = Some(normals);
    }
    Ok(m)
}

/// Reads XYZ text from a reader (whole input, capped like every reader:
/// [`crate::MAX_INPUT_BYTES`]); see [`parse_xyz`].
///
/// # Errors
/// As [`parse_xyz`], plus [`MeshIoError::Io`] and [`MeshIoError::TooLarge`].
pub fn read_xyz_from(reader: impl Read, name: impl AsRef<Path>) -> Result<TriMesh> {
    let file = name.as_ref();
    parse_xyz(&crate::input::read_capped(reader, file, 0)?, file)
}

/// Writes the points of `mesh` (and its normals, if any) as XYZ, shortest
/// round-trip decimal floats: [`parse_xyz`] gives the same positions and
/// normals back bit for bit. Colours and texture coordinates are not
/// written.
///
/// # Errors
/// [`MeshIoError::InvalidInput`] if `mesh` has faces (XYZ holds points
/// only: write PLY or OFF) or inconsistent attribute lengths;
/// [`MeshIoError::Io`].
pub fn write_xyz_to(mut w: impl Write, mesh: &TriMesh, name: impl AsRef<Path>) -> Result<()> {
    let file = name.as_ref();
    crate::write::check_mesh(mesh, file)?;
    if mesh.n_faces() > 0 {
        return Err(MeshIoError::invalid(
            file,
            format!(
                "XYZ holds points only, but the mesh has {} faces (write .ply or .off)",
                mesh.n_faces()
            ),
        ));
    }
    let io = |e| MeshIoError::io(file, e);
    for (i, p) in mesh.positions.iter().enumerate() {
        write!(w, "{} {} {}", p[0], p[1], p[2]).map_err(io)?;
        if let Some(n) = &mesh.normals {
            let n = n[i];
            write!(w, " {} {} {}", n[0], n[1], n[2]).map_err(io)?;
        }
        w.write_all(b"\n").map_err(io)?;
    }
    w.flush().map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_normals_comments_and_commas() {
        let m = parse_xyz(b"# scan\n0 0 0\r\n1.5,2,3\n\n-1e-3\t4 5 # tail\n", "a.xyz").unwrap();
        assert_eq!(
            m.positions,
            vec![[0.0; 3], [1.5, 2.0, 3.0], [-1e-3, 4.0, 5.0]]
        );
        assert!(m.faces.is_empty() && m.normals.is_none());
        let n = parse_xyz(b"0 0 0 0 0 1\n1 0 0 0 1 0\n", "n.xyz").unwrap();
        assert_eq!(n.normals.unwrap()[1], [0.0, 1.0, 0.0]);
    }

    #[test]
    fn malformed_lines_name_the_line() {
        for (text, line, needle) in [
            (&b"0 0 0\n1 2\n"[..], 2, "found 2 fields"),
            (b"0 0 0\n1 2 3 0 0 1\n", 2, "first point has 3"),
            (b"0 0 x\n", 1, "`x` is not a number"),
            (b"1 2 3 4 5 6 7\n", 1, "more than 6"),
        ] {
            let e = parse_xyz(text, "bad.xyz").unwrap_err().to_string();
            assert!(
                e.contains("bad.xyz") && e.contains(&format!("line {line}")) && e.contains(needle),
                "{e}"
            );
        }
    }

    #[test]
    fn round_trip_is_bit_exact_and_faces_are_refused() {
        let mut m = TriMesh::new(
            vec![[0.1, -2.5e-300, 1.0 / 3.0], [f64::MAX, 7.0, -0.0]],
            vec![],
        );
        m.normals = Some(vec![[0.0, 0.0, 1.0], [0.6, 0.8, 0.0]]);
        let mut buf = Vec::new();
        write_xyz_to(&mut buf, &m, "rt.xyz").unwrap();
        let back = parse_xyz(&buf, "rt.xyz").unwrap();
        assert_eq!(back, m);
        let tri = TriMesh::new(vec![[0.0; 3]; 3], vec![[0, 1, 2]]);
        let e = write_xyz_to(Vec::new(), &tri, "t.xyz")
            .unwrap_err()
            .to_string();
        assert!(e.contains("1 faces"), "{e}");
    }
}
