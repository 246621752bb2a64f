//! Byte-level tokenisation and fast number parsing shared by the text readers.
//!
//! Numbers are parsed from `&[u8]` tokens. The float parser has an exact
//! fast path (Clinger's: at most 19 significant digits, mantissa ≤ 2⁵³ and
//! |decimal exponent| ≤ 22, where one IEEE multiplication or division is
//! correctly rounded) and falls back to `str::parse::<f64>` otherwise, so the
//! result is always bit-identical to the standard library's.

/// Iterator over the non-empty lines of a text buffer.
///
/// Yields `(line_number, content)` with a 1-based line number; `content` has
/// the comment (from `comment` to end of line, if `comment` is `Some`) and
/// surrounding ASCII whitespace (including `\r`) removed. Lines that are empty
/// after this are skipped.
pub(crate) struct Lines<'a> {
    data: &'a [u8],
    pos: usize,
    line: usize,
    comment: Option<u8>,
}

impl<'a> Lines<'a> {
    pub(crate) fn new(data: &'a [u8], comment: Option<u8>) -> Self {
        Lines {
            data,
            pos: 0,
            line: 0,
            comment,
        }
    }

    /// Next raw line (comment stripped, trimmed), possibly empty; `None` at EOF.
    pub(crate) fn next_raw(&mut self) -> Option<&'a [u8]> {
        if self.pos >= self.data.len() {
            return None;
        }
        let rest = &self.data[self.pos..];
        let end = memchr_newline(rest);
        let mut line = &rest[..end];
        self.pos += (end + 1).min(rest.len());
        self.line += 1;
        if let Some(c) = self.comment {
            if let Some(k) = line.iter().position(|&b| b == c) {
                line = &line[..k];
            }
        }
        Some(line.trim_ascii())
    }
}

impl<'a> Iterator for Lines<'a> {
    type Item = (usize, &'a [u8]);

    fn next(&mut self) -> Option<Self::Item> {
        loop {
            let l = self.next_raw()?;
            if !l.is_empty() {
                return Some((self.line, l));
            }
        }
    }
}

#[inline]
fn memchr_newline(s: &[u8]) -> usize {
    s.iter().position(|&b| b == b'\n').unwrap_or(s.len())
}

/// Byte classes for [`TokenLines`]: 0 token byte, 1 blank, 2 newline, 3 comment.
const fn byte_classes(comment: u8) -> [u8; 256] {
    let mut t = [0u8; 256];
    t[b' ' as usize] = 1;
    t[b'\t' as usize] = 1;
    t[b'\r' as usize] = 1;
    t[0x0c] = 1;
    t[b'\n' as usize] = 2;
    t[comment as usize] = 3;
    t
}

static HASH_CLASSES: [u8; 256] = byte_classes(b'#');

/// Single-pass line tokenizer with `#` comments: fills `out` with the tokens
/// of the next line that has any, skipping blank and comment-only lines.
pub(crate) struct TokenLines<'a> {
    data: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> TokenLines<'a> {
    pub(crate) fn new(data: &'a [u8]) -> Self {
        TokenLines {
            data,
            pos: 0,
            line: 0,
        }
    }

    /// Bytes not yet consumed.
    pub(crate) fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }

    /// 1-based number of the line last returned (0 before the first).
    pub(crate) fn line(&self) -> usize {
        self.line
    }

    /// Reads the next non-empty line's tokens into `out` (cleared first);
    /// returns `false` at end of input.
    #[inline]
    pub(crate) fn next_into(&mut self, out: &mut Vec<&'a [u8]>) -> bool {
        out.clear();
        let d = self.data;
        let n = d.len();
        let mut i = self.pos;
        while i < n {
            self.line += 1;
            // One line.
            loop {
                while i < n && HASH_CLASSES[d[i] as usize] == 1 {
                    i += 1;
                }
                if i >= n {
                    break;
                }
                match HASH_CLASSES[d[i] as usize] {
                    0 => {
                        let s = i;
                        while i < n && HASH_CLASSES[d[i] as usize] == 0 {
                            i += 1;
                        }
                        out.push(&d[s..i]);
                    }
                    2 => {
                        i += 1;
                        break;
                    }
                    _ => {
                        while i < n && d[i] != b'\n' {
                            i += 1;
                        }
                    }
                }
            }
            if !out.is_empty() {
                self.pos = i;
                return true;
            }
        }
        self.pos = n;
        false
    }
}

/// Splits on ASCII whitespace, skipping empty tokens.
#[inline]
pub(crate) fn tokens(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|b| b.is_ascii_whitespace())
        .filter(|t| !t.is_empty())
}

/// Renders a token for an error message (lossy, truncated to 40 chars).
pub(crate) fn show(tok: &[u8]) -> String {
    let s = String::from_utf8_lossy(tok);
    if s.chars().count() > 40 {
        format!("{}…", s.chars().take(40).collect::<String>())
    } else {
        s.into_owned()
    }
}

const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Parses a decimal float; same result as `str::parse::<f64>` (which also
/// accepts `inf`, `NaN`, `infinity`, any case). `None` if not a number.
#[inline]
pub(crate) fn parse_f64(s: &[u8]) -> Option<f64> {
    match fast_f64(s) {
        Some(v) => Some(v),
        None => std::str::from_utf8(s).ok()?.parse::<f64>().ok(),
    }
}

/// Exact fast path; `None` means "use the slow path" (not necessarily invalid).
#[inline]
fn fast_f64(s: &[u8]) -> Option<f64> {
    let n = s.len();
    let mut i = 0;
    let neg = match s.first()? {
        b'-' => {
            i = 1;
            true
        }
        b'+' => {
            i = 1;
            false
        }
        _ => false,
    };
    let mut mant: u64 = 0;
    let mut sig = 0u32; // significant digits accumulated
    let mut exp10: i32 = 0;
    let mut any_digit = false;
    while i < n && s[i].is_ascii_digit() {
        any_digit = true;
        let d = (s[i] - b'0') as u64;
        if mant != 0 || d != 0 {
            if sig >= 19 {
                return None;
            }
            sig += 1;
        }
        mant = mant * 10 + d;
        i += 1;
    }
    if i < n && s[i] == b'.' {
        i += 1;
        while i < n && s[i].is_ascii_digit() {
            any_digit = true;
            let d = (s[i] - b'0') as u64;
            if mant != 0 || d != 0 {
                if sig >= 19 {
                    return None;
                }
                sig += 1;
            }
            mant = mant * 10 + d;
            exp10 -= 1;
            i += 1;
        }
    }
    if !any_digit {
        return None;
    }
    if i < n && (s[i] == b'e' || s[i] == b'E') {
        i += 1;
        let eneg = match s.get(i) {
            Some(b'-') => {
                i += 1;
                true
            }
            Some(b'+') => {
                i += 1;
                false
            }
            _ => false,
        };
        let start = i;
        let mut e: i32 = 0;
        while i < n && s[i].is_ascii_digit() {
            if e > 100_000 {
                return None;
            }
            e = e * 10 + (s[i] - b'0') as i32;
            i += 1;
        }
        if i == start {
            return None;
        }
        exp10 += if eneg { -e } else { e };
    }
    if i != n || mant > (1u64 << 53) {
        return None;
    }
    let m = mant as f64;
    let v = if mant == 0 {
        0.0
    } else if (0..=22).contains(&exp10) {
        m * POW10[exp10 as usize]
    } else if (-22..0).contains(&exp10) {
        m / POW10[(-exp10) as usize]
    } else {
        return None;
    };
    Some(if neg { -v } else { v })
}

/// Parses an optionally signed decimal integer (no overflow: `None`).
#[inline]
pub(crate) fn parse_i64(s: &[u8]) -> Option<i64> {
    let (neg, digits) = match s.first()? {
        b'-' => (true, &s[1..]),
        b'+' => (false, &s[1..]),
        _ => (false, s),
    };
    if digits.is_empty() {
        return None;
    }
    let mut v: i64 = 0;
    for &b in digits {
        if !b.is_ascii_digit() {
            return None;
        }
        v = v.checked_mul(10)?.checked_add((b - b'0') as i64)?;
    }
    Some(if neg { -v } else { v })
}

/// Parses an unsigned decimal integer (optional leading `+`).
#[inline]
pub(crate) fn parse_u64(s: &[u8]) -> Option<u64> {
    let digits = match s.first()? {
        b'+' => &s[1..],
        _ => s,
    };
    if digits.is_empty() {
        return None;
    }
    let mut v: u64 = 0;
    for &b in digits {
        if !b.is_ascii_digit() {
            return None;
        }
        v = v.checked_mul(10)?.checked_add((b - b'0') as u64)?;
    }
    Some(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn float_forms() {
        for s in [
            "0",
            "-0",
            "1",
            "1.",
            ".5",
            "-.5",
            "+3.25",
            "1e5",
            "1E-5",
            "2.5e+3",
            "0.2707430124282837",
            "1.3579000000000001e-02",
            "123456789012345678901234",
            "1e400",
            "1e-400",
            "inf",
            "-inf",
            "NaN",
            "infinity",
            "4.9e-324",
            "9007199254740993",
            "0.000000000000000000001",
        ] {
            let ours = parse_f64(s.as_bytes()).unwrap();
            let std: f64 = s.parse().unwrap();
            assert!(
                ours.to_bits() == std.to_bits() || (ours.is_nan() && std.is_nan()),
                "{s}: {ours} vs {std}"
            );
        }
        for bad in [
            "", "-", ".", "e5", "1e", "1.2.3", "abc", "1,5", "0x10", "--1", "1e+",
        ] {
            assert!(parse_f64(bad.as_bytes()).is_none(), "{bad}");
        }
    }

    #[test]
    fn ints() {
        assert_eq!(parse_i64(b"-12"), Some(-12));
        assert_eq!(parse_i64(b"+7"), Some(7));
        assert_eq!(parse_i64(b"99999999999999999999"), None);
        assert_eq!(parse_i64(b"1.0"), None);
        assert_eq!(parse_u64(b"-1"), None);
        assert_eq!(parse_u64(b"18446744073709551615"), Some(u64::MAX));
        assert_eq!(parse_u64(b"18446744073709551616"), None);
    }

    #[test]
    fn token_lines_match_lines_plus_tokens() {
        let data = b"OFF\r\n# c\r\n\r\n  1 2\t3  # x\r\n#only\n\x0c\nlast one";
        let mut tl = TokenLines::new(data);
        let mut got = Vec::new();
        let mut buf = Vec::new();
        while tl.next_into(&mut buf) {
            got.push((tl.line(), buf.clone()));
        }
        let want: Vec<(usize, Vec<&[u8]>)> = Lines::new(data, Some(b'#'))
            .map(|(l, s)| (l, tokens(s).collect()))
            .collect();
        assert_eq!(got, want);
        assert_eq!(tl.remaining(), 0);
    }

    #[test]
    fn lines_strip_comments_crlf_blank() {
        let data = b"OFF\r\n# c\r\n\r\n  1 2 3  # x\r\nlast";
        let v: Vec<_> = Lines::new(data, Some(b'#')).collect();
        assert_eq!(
            v,
            vec![(1, &b"OFF"[..]), (4, &b"1 2 3"[..]), (5, &b"last"[..])]
        );
    }

    proptest! {
        #[test]
        fn float_matches_std_on_displayed_f64(x in any::<f64>()) {
            for s in [format!("{x}"), format!("{x:e}"), format!("{x:.6}"), format!("{x:.17e}")] {
                let ours = parse_f64(s.as_bytes()).unwrap();
                let std: f64 = s.parse().unwrap();
                prop_assert!(ours.to_bits() == std.to_bits() || (ours.is_nan() && std.is_nan()), "{}", s);
            }
        }

        #[test]
        fn float_matches_std_on_random_strings(s in "[-+]?[0-9]{0,20}(\\.[0-9]{0,20})?([eE][-+]?[0-9]{0,3})?") {
            let ours = parse_f64(s.as_bytes());
            let std = s.parse::<f64>().ok();
            prop_assert_eq!(ours.map(f64::to_bits), std.map(f64::to_bits));
        }
    }
}
