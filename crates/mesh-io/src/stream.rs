//! Chunked file reading for the streaming fast paths of the PLY and OFF
//! readers.
//!
//! Reading a large file into one `Vec` costs a page fault per 4 KiB of fresh
//! memory (the buffer is usually `mmap`ed anew for every file), which on the
//! benchmark machine is as expensive as the parse itself. The streaming
//! readers instead reuse one small buffer ([`CHUNK`] bytes, cache resident)
//! and decode from it straight into the output vectors.
//!
//! Contract used by both readers: a streaming reader returns `Some(mesh)` only
//! when the in-memory parser would return exactly the same `Ok(mesh)` for the
//! whole file; on anything unusual (I/O error, malformed or truncated data,
//! unsupported layout) it returns `None` and the caller re-reads the file and
//! runs the in-memory parser, which produces the canonical typed error.

use std::fs::File;
use std::io::{ErrorKind, Read};
use std::path::Path;

/// Size of the reusable read buffer (fits in L2).
pub(crate) const CHUNK: usize = 256 * 1024;

/// A file read through one reusable buffer. `buf[start..end]` holds the
/// bytes read but not yet consumed.
pub(crate) struct Chunked {
    file: File,
    buf: Vec<u8>,
    start: usize,
    end: usize,
    eof: bool,
    /// Bytes consumed before `buf[start]` (absolute file offset of `start`).
    consumed: u64,
    /// File length from the metadata at open time.
    len: u64,
}

impl Chunked {
    /// Opens a regular file. `None` for anything else (pipes, `/proc` files
    /// whose metadata length is meaningless) or on I/O errors.
    pub(crate) fn open(path: &Path) -> Option<Chunked> {
        Chunked::open_with(path, CHUNK)
    }

    /// [`Chunked::open`] with a buffer of `cap` bytes (at least 1).
    pub(crate) fn open_with(path: &Path, cap: usize) -> Option<Chunked> {
        let file = File::open(path).ok()?;
        let meta = file.metadata().ok()?;
        if !meta.is_file() {
            return None;
        }
        Some(Chunked {
            file,
            buf: vec![0u8; cap.max(1)],
            start: 0,
            end: 0,
            eof: false,
            consumed: 0,
            len: meta.len(),
        })
    }

    /// File length announced by the metadata.
    pub(crate) fn len(&self) -> u64 {
        self.len
    }

    /// Absolute file offset of the first unconsumed byte.
    #[cfg(test)]
    pub(crate) fn offset(&self) -> u64 {
        self.consumed
    }

    /// Unconsumed bytes currently buffered.
    #[inline]
    pub(crate) fn avail(&self) -> &[u8] {
        &self.buf[self.start..self.end]
    }

    /// Whether the end of the file has been reached (no more bytes to read
    /// beyond [`Chunked::avail`]).
    pub(crate) fn at_eof(&self) -> bool {
        self.eof
    }

    /// Marks `n ≤ avail().len()` bytes as consumed.
    #[inline]
    pub(crate) fn consume(&mut self, n: usize) {
        let n = n.min(self.end - self.start);
        self.start += n;
        self.consumed += n as u64;
    }

    /// Reads until at least `min` bytes are available or the file ends;
    /// grows the buffer if `min` exceeds it. Returns the available length,
    /// or `None` on an I/O error. Cost: O(bytes read) plus a move of the
    /// unconsumed tail to the front of the buffer.
    pub(crate) fn fill(&mut self, min: usize) -> Option<usize> {
        if self.end - self.start >= min || self.eof {
            return Some(self.end - self.start);
        }
        if self.start > 0 {
            self.buf.copy_within(self.start..self.end, 0);
            self.end -= self.start;
            self.start = 0;
        }
        if min > self.buf.len() {
            self.buf.resize(min.max(2 * self.buf.len()), 0);
        }
        while self.end < min {
            match self.file.read(&mut self.buf[self.end..]) {
                Ok(0) => {
                    self.eof = true;
                    break;
                }
                Ok(k) => self.end += k,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(_) => return None,
            }
        }
        Some(self.end)
    }

    /// Reads until the buffer is full or the file ends (a full refill for
    /// bulk decoding). `None` on an I/O error.
    pub(crate) fn fill_more(&mut self) -> Option<usize> {
        let want = self.buf.len().max(self.end - self.start + 1);
        self.fill(want)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunked_reassembles_the_file_across_refills() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.bin");
        let data: Vec<u8> = (0..(3 * CHUNK + 17))
            .map(|i| (i * 31 % 251) as u8)
            .collect();
        std::fs::write(&p, &data).unwrap();
        let mut c = Chunked::open(&p).unwrap();
        assert_eq!(c.len(), data.len() as u64);
        let mut got = Vec::new();
        // Odd consumption sizes force tails to be moved to the front.
        let mut step = 1usize;
        loop {
            let n = c.fill(step).unwrap();
            if n == 0 {
                break;
            }
            let k = step.min(n);
            assert_eq!(c.offset(), got.len() as u64);
            got.extend_from_slice(&c.avail()[..k]);
            c.consume(k);
            step = step * 7 % 100_003 + 1;
        }
        assert!(c.at_eof());
        assert_eq!(got, data);
        // A request larger than the buffer grows it.
        let mut c = Chunked::open(&p).unwrap();
        assert_eq!(c.fill(2 * CHUNK + 5), Some(2 * CHUNK + 5));
        assert_eq!(c.avail(), &data[..c.avail().len()]);
    }

    #[test]
    fn non_regular_files_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        assert!(Chunked::open(dir.path()).is_none());
        assert!(Chunked::open(&dir.path().join("missing")).is_none());
    }
}
