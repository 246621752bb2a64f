//! Bounded reading of input files.
//!
//! Every file the workspace reads goes through [`read_input`]: it refuses
//! anything that is not a regular file (character and block devices such as
//! `/dev/zero` or `/dev/urandom`, FIFOs, sockets — whose length is unknown
//! and whose reads may never end) before reading a byte, and refuses regular
//! files larger than [`MAX_INPUT_BYTES`]. Symbolic links are followed, so
//! `ln -s /dev/zero z.off` is refused as a character device. Directories are
//! refused the same way.

use std::io::Read;
use std::path::Path;

use crate::error::{MeshIoError, Result};

/// Largest input file read (4 GiB). A 5k-vertex mesh is ≈ 0.3 MB; a
/// 10M-face binary PLY ≈ 0.2 GB.
pub const MAX_INPUT_BYTES: u64 = 4 << 30;

/// What kind of non-regular file `meta` describes.
fn kind(meta: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if meta.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    }
}

/// Checks that `path` (after following symbolic links) is a regular file of
/// at most [`MAX_INPUT_BYTES`]; returns its length.
///
/// # Errors
/// [`MeshIoError::Io`] if the metadata cannot be read,
/// [`MeshIoError::NotRegularFile`], [`MeshIoError::TooLarge`].
pub fn check_input_file(path: impl AsRef<Path>) -> Result<u64> {
    let path = path.as_ref();
    let meta = std::fs::metadata(path).map_err(|e| MeshIoError::io(path, e))?;
    if !meta.is_file() {
        return Err(MeshIoError::NotRegularFile {
            file: path.to_path_buf(),
            kind: kind(&meta).into(),
        });
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(MeshIoError::TooLarge {
            file: path.to_path_buf(),
            bytes: meta.len(),
            limit: MAX_INPUT_BYTES,
        });
    }
    Ok(meta.len())
}

/// Reads a whole input file after [`check_input_file`]; never reads more than
/// [`MAX_INPUT_BYTES`] (a file that grows past the limit while being read is
/// refused).
///
/// # Errors
/// As [`check_input_file`], plus [`MeshIoError::Io`] on read errors.
pub fn read_input(path: impl AsRef<Path>) -> Result<Vec<u8>> {
    let path = path.as_ref();
    let len = check_input_file(path)?;
    let f = std::fs::File::open(path).map_err(|e| MeshIoError::io(path, e))?;
    read_capped(f, path, len as usize)
}

/// Reads `reader` to its end, at most [`MAX_INPUT_BYTES`]
/// ([`MeshIoError::TooLarge`] beyond); `name` for errors, `capacity` the
/// expected length (0 if unknown). The bound of every reader that takes a
/// stream.
///
/// # Errors
/// [`MeshIoError::TooLarge`], [`MeshIoError::Io`].
pub(crate) fn read_capped(reader: impl Read, name: &Path, capacity: usize) -> Result<Vec<u8>> {
    let mut data = Vec::with_capacity(capacity);
    reader
        .take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut data)
        .map_err(|e| MeshIoError::io(name, e))?;
    if data.len() as u64 > MAX_INPUT_BYTES {
        return Err(MeshIoError::TooLarge {
            file: name.to_path_buf(),
            bytes: data.len() as u64,
            limit: MAX_INPUT_BYTES,
        });
    }
    Ok(data)
}

/// [`read_input`] as UTF-8 text.
///
/// # Errors
/// As [`read_input`], plus [`MeshIoError::Parse`] if the file is not UTF-8
/// (with the byte offset of the first invalid byte).
pub fn read_input_to_string(path: impl AsRef<Path>) -> Result<String> {
    let path = path.as_ref();
    String::from_utf8(read_input(path)?).map_err(|e| {
        MeshIoError::parse(
            path,
            crate::Location::Byte(e.utf8_error().valid_up_to() as u64),
            "not UTF-8 text (a binary file?)",
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn dev_zero_and_a_symlink_to_it_are_refused_before_reading() {
        let dir = tempfile::tempdir().unwrap();
        let link = dir.path().join("z.off");
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        for p in [Path::new("/dev/zero"), link.as_path()] {
            let e = read_input(p).unwrap_err();
            assert!(matches!(e, MeshIoError::NotRegularFile { .. }), "{e}");
            assert!(e.to_string().contains("character device"), "{e}");
        }
    }

    #[test]
    fn directories_are_refused_and_regular_files_read() {
        let dir = tempfile::tempdir().unwrap();
        let e = read_input(dir.path()).unwrap_err();
        assert!(e.to_string().contains("directory"), "{e}");
        let p = dir.path().join("a.txt");
        std::fs::write(&p, b"abc").unwrap();
        assert_eq!(read_input(&p).unwrap(), b"abc");
        assert_eq!(read_input_to_string(&p).unwrap(), "abc");
        std::fs::write(&p, [0xffu8, 0xfe]).unwrap();
        assert!(read_input_to_string(&p)
            .unwrap_err()
            .to_string()
            .contains("not UTF-8"));
    }
}
