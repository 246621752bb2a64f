//! Parallel decoding of one buffer of OFF body lines (used by the streaming
//! reader, [`super::read_off_path`]).
//!
//! A buffer that starts and ends at line boundaries is cut at `\n` into
//! `pieces` parts. The first part is decoded exactly (it continues the
//! output). Every later part is decoded *speculatively* into a scratch
//! [`Body`], in parallel (`rayon::join`, so in the caller's pool), assuming
//! that the whole part lies in the section (vertices or faces) where the
//! buffer starts and that it holds fewer records than the section has left.
//! The parts are then merged in order: a speculative part is accepted only
//! if it was consumed to its end without error and, given the exact counts
//! after the previous parts, it stays strictly inside its section; its
//! records are then exactly the ones the sequential decoder would produce
//! (same line code, a part starts at a line boundary, and the line code
//! depends on the position only through the counts and error messages).
//! Otherwise (the vertex → face transition, the last face, any error) the
//! part is decoded again, exactly, from the merged state. An error in the
//! exact decoding ends the fast path (`None`), and the caller falls back to
//! [`super::parse_off`] for the canonical error.
//!
//! Output is deterministic: parts are concatenated in file order, whatever
//! the number of threads (with one thread `rayon::join` runs both sides in
//! turn).

use std::path::Path;

use super::{Body, Flags, Head};

/// How a buffer is cut into parts.
#[derive(Clone, Copy, Debug)]
pub(super) struct Split {
    /// Maximum number of parts (1 = sequential).
    pub(super) pieces: usize,
    /// Smallest part worth its own task, in bytes.
    pub(super) min_piece: usize,
    /// Most bytes decoded per step of the streaming loop when a line ends
    /// within them (`usize::MAX`: the whole buffer; tests use small values
    /// so that steps start anywhere in the body).
    pub(super) step: usize,
    /// Read buffer size when `pieces > 1` (grown for longer lines).
    pub(super) buffer: usize,
}

/// Reusable speculative outputs, one per part after the first (capacities
/// grow to the largest part's record count, ≤ part bytes / 5).
pub(super) struct Scratch {
    spares: Vec<Spare>,
    cuts: Vec<usize>,
}

struct Spare {
    body: Body,
    /// The part was consumed to its end without error.
    clean: bool,
}

impl Scratch {
    pub(super) fn new() -> Self {
        Scratch {
            spares: Vec::new(),
            cuts: Vec::new(),
        }
    }
}

/// Cut points of `seg` into at most `split.pieces` parts of at least
/// `split.min_piece` bytes, each ending after a `\n` (the last one at the end
/// of `seg`). Writes `0, c₁, …, seg.len()` into `cuts`. Cost: O(parts · line
/// length).
fn cut(seg: &[u8], split: Split, cuts: &mut Vec<usize>) {
    cuts.clear();
    cuts.push(0);
    let k = split.pieces.min(seg.len() / split.min_piece.max(1)).max(1);
    for i in 1..k {
        let target = (seg.len() / k * i).max(*cuts.last().unwrap_or(&0));
        match seg[target..].iter().position(|&b| b == b'\n') {
            Some(j) if target + j + 1 < seg.len() => cuts.push(target + j + 1),
            _ => break,
        }
    }
    cuts.push(seg.len());
}

/// Decodes `seg` (whole lines, continuing `body`) with up to `split.pieces`
/// parallel parts. Same contract as [`Body::lines`] but without line
/// numbers: `Some(done)` exactly when the sequential decoder returns
/// `Ok((done, _))` with the same output; `None` when it returns an error.
/// Cost: O(seg.len()) work, about `1/pieces` of it on the calling thread,
/// plus one copy of the speculative output.
pub(super) fn decode(
    body: &mut Body,
    seg: &[u8],
    h: &Head,
    file: &Path,
    split: Split,
    scratch: &mut Scratch,
) -> Option<bool> {
    cut(seg, split, &mut scratch.cuts);
    let cuts = &scratch.cuts;
    let parts = cuts.len() - 1;
    if parts <= 1 || !body.fast {
        return body.lines(seg, 0, h, file).ok().map(|r| r.0);
    }
    let vertices = body.vi < h.nv;
    // Upper bound on the records left in the section of the buffer start.
    let cap = if vertices {
        h.nv - body.vi
    } else {
        h.nf.saturating_sub(body.fi)
    };
    while scratch.spares.len() < parts - 1 {
        scratch.spares.push(Spare {
            body: Body::empty(h.flags),
            clean: false,
        });
    }
    let spares = &mut scratch.spares[..parts - 1];
    let first = &seg[..cuts[1]];
    let (r0, ()) = rayon::join(
        || body.lines(first, 0, h, file),
        || speculate(spares, &cuts[1..], seg, vertices, cap, h, file),
    );
    if r0.ok()?.0 {
        return Some(true);
    }
    for (i, s) in scratch.spares[..parts - 1].iter().enumerate() {
        let accept = s.clean
            && if vertices {
                body.vi < h.nv && s.body.vi < h.nv - body.vi
            } else {
                s.body.fi < h.nf - body.fi
            };
        if accept {
            body.append(&s.body);
            continue;
        }
        // A part the speculation got wrong (it holds the section change,
        // the last face, or an error): decode it exactly, then the rest of
        // the buffer afresh from the now exact state (parallel again; one
        // restart per section end, i.e. at most two per file, plus one
        // before an error).
        let (a, b) = (scratch.cuts[i + 1], scratch.cuts[i + 2]);
        if body.lines(&seg[a..b], 0, h, file).ok()?.0 {
            return Some(true);
        }
        return decode(body, &seg[b..], h, file, split, scratch);
    }
    Some(false)
}

/// Speculative decoding of parts `cuts[i]..cuts[i + 1]` into `spares[i]`,
/// split recursively with `rayon::join`.
fn speculate(
    spares: &mut [Spare],
    cuts: &[usize],
    seg: &[u8],
    vertices: bool,
    cap: usize,
    h: &Head,
    file: &Path,
) {
    match spares.len() {
        0 => {}
        1 => {
            let s = &mut spares[0];
            s.body.clear();
            s.clean = s
                .body
                .speculate(&seg[cuts[0]..cuts[1]], vertices, cap, h, file);
        }
        n => {
            let (a, b) = spares.split_at_mut(n / 2);
            let (ca, cb) = (&cuts[..=n / 2], &cuts[n / 2..]);
            rayon::join(
                || speculate(a, ca, seg, vertices, cap, h, file),
                || speculate(b, cb, seg, vertices, cap, h, file),
            );
        }
    }
}

impl Body {
    /// An empty output with the attribute vectors `flags` asks for.
    pub(super) fn empty(flags: Flags) -> Body {
        Body::new(&Head {
            flags,
            nv: 0,
            nf: 0,
            cap_v: 0,
            cap_f: 0,
            body: 0,
            line: 0,
        })
    }

    /// Empties the output, keeping capacities.
    fn clear(&mut self) {
        self.positions.clear();
        if let Some(n) = self.normals.as_mut() {
            n.clear();
        }
        if let Some(c) = self.colors.as_mut() {
            c.clear();
        }
        self.faces.clear();
        self.vi = 0;
        self.fi = 0;
    }

    /// Decodes all of `part` as records of one section (at most `cap`).
    /// Returns whether it was consumed to its end without error and with
    /// fewer than `cap` records.
    fn speculate(
        &mut self,
        part: &[u8],
        vertices: bool,
        cap: usize,
        h: &Head,
        file: &Path,
    ) -> bool {
        let mut lines = crate::text::TokenLines::new(part);
        let mut buf: Vec<&[u8]> = Vec::with_capacity(16);
        let r = if vertices {
            self.vertex_lines(&mut lines, &mut buf, cap, h, file)
        } else {
            self.face_lines(&mut lines, &mut buf, cap, h, file)
        };
        matches!(r, Ok(false))
    }

    /// Appends the records of `s` (same attribute layout).
    fn append(&mut self, s: &Body) {
        self.positions.extend_from_slice(&s.positions);
        if let (Some(d), Some(n)) = (self.normals.as_mut(), s.normals.as_ref()) {
            d.extend_from_slice(n);
        }
        if let (Some(d), Some(c)) = (self.colors.as_mut(), s.colors.as_ref()) {
            d.extend_from_slice(c);
        }
        self.faces.extend_from_slice(&s.faces);
        self.vi += s.vi;
        self.fi += s.fi;
    }
}
