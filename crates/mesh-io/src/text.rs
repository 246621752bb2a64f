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

    /// Like [`TokenLines::new`], with `line` lines already counted (for a
    /// buffer that continues a file at a line boundary).
    pub(crate) fn with_line(data: &'a [u8], line: usize) -> Self {
        TokenLines { data, pos: 0, line }
    }

    /// Bytes not yet consumed.
    #[cfg(test)]
    pub(crate) fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }

    /// Byte offset of the first unconsumed byte.
    pub(crate) fn pos(&self) -> usize {
        self.pos
    }

    /// The unconsumed bytes (starting at a line boundary after each call of
    /// [`TokenLines::next_into`] or [`TokenLines::skip_line`]).
    #[inline]
    pub(crate) fn rest(&self) -> &'a [u8] {
        &self.data[self.pos..]
    }

    /// Consumes one line of `n` bytes (including its `\n`, if any) that the
    /// caller parsed itself from [`TokenLines::rest`].
    #[inline]
    pub(crate) fn skip_line(&mut self, n: usize) {
        self.pos = (self.pos + n).min(self.data.len());
        self.line += 1;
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
    match parse_f64_prefix(s) {
        Some((v, k)) if k == s.len() => Some(v),
        _ => std::str::from_utf8(s).ok()?.parse::<f64>().ok(),
    }
}

/// Eight bytes at `i` as a little-endian word, if present.
#[inline(always)]
fn word_at(s: &[u8], i: usize) -> Option<u64> {
    let w: [u8; 8] = s.get(i..i + 8)?.try_into().ok()?;
    Some(u64::from_le_bytes(w))
}

/// Whether all eight bytes of `v` are ASCII digits.
#[inline(always)]
fn is_8digits(v: u64) -> bool {
    let a = v.wrapping_add(0x4646_4646_4646_4646);
    let b = v.wrapping_sub(0x3030_3030_3030_3030);
    (a | b) & 0x8080_8080_8080_8080 == 0
}

/// Value of eight ASCII digits (first byte most significant).
#[inline(always)]
fn parse_8digits(v: u64) -> u64 {
    const MASK: u64 = 0x0000_00FF_0000_00FF;
    const MUL1: u64 = 0x000F_4240_0000_0064;
    const MUL2: u64 = 0x0000_2710_0000_0001;
    let v = v.wrapping_sub(0x3030_3030_3030_3030);
    let v = v.wrapping_mul(10).wrapping_add(v >> 8);
    let v1 = (v & MASK).wrapping_mul(MUL1);
    let v2 = ((v >> 16) & MASK).wrapping_mul(MUL2);
    (v1.wrapping_add(v2) >> 32) as u32 as u64
}

/// The run of at most 10 ASCII digits at `s[i..]` as `(value, length)`;
/// length 0 if `s[i]` is not a digit. A run longer than 10 digits returns
/// its first 10 (the caller sees a digit next and rejects). With 8 bytes
/// available, runs of 1–7 digits are decoded branch-free (SWAR: the
/// non-digit byte is located with one subtract/add/mask, the digits are
/// left-padded with `'0'` and converted by [`parse_8digits`]).
#[inline(always)]
pub(crate) fn uint_prefix(s: &[u8], i: usize) -> (u64, usize) {
    if let Some(w) = word_at(s, i) {
        let x = w.wrapping_sub(0x3030_3030_3030_3030);
        // High bit of each byte up to the first non-digit is exact (no
        // borrow/carry leaves a digit byte).
        let nondigit = (x | x.wrapping_add(0x7676_7676_7676_7676)) & 0x8080_8080_8080_8080;
        let n = (nondigit.trailing_zeros() / 8) as usize;
        if n < 8 {
            if n == 0 {
                return (0, 0);
            }
            let digits = w << (8 * (8 - n));
            let pad = 0x3030_3030_3030_3030u64 >> (8 * n);
            return (parse_8digits(digits | pad), n);
        }
    }
    let mut v = 0u64;
    let mut k = 0usize;
    while let Some(&c) = s.get(i + k) {
        let d = c.wrapping_sub(b'0');
        if d > 9 || k >= 10 {
            break;
        }
        v = v * 10 + d as u64;
        k += 1;
    }
    (v, k)
}

/// Accumulates the digits at `s[i..]` into `mant` (wrapping; the caller
/// bounds the digit count). Returns the index after the last digit.
#[inline(always)]
fn digits(s: &[u8], mut i: usize, mant: &mut u64) -> usize {
    const P10: [u64; 8] = [1, 10, 100, 1000, 10_000, 100_000, 1_000_000, 10_000_000];
    while let Some(w) = word_at(s, i) {
        if is_8digits(w) {
            *mant = mant
                .wrapping_mul(100_000_000)
                .wrapping_add(parse_8digits(w));
            i += 8;
            continue;
        }
        // 0–7 digits then a non-digit: see `uint_prefix`.
        let x = w.wrapping_sub(0x3030_3030_3030_3030);
        let nondigit = (x | x.wrapping_add(0x7676_7676_7676_7676)) & 0x8080_8080_8080_8080;
        let n = (nondigit.trailing_zeros() / 8) as usize;
        if n == 1 {
            // Common: the integer part of `0.xxx`; skip the SWAR multiply.
            *mant = mant.wrapping_mul(10).wrapping_add((w as u8 - b'0') as u64);
        } else if n > 1 {
            let v = parse_8digits(w << (8 * (8 - n)) | 0x3030_3030_3030_3030u64 >> (8 * n));
            *mant = mant.wrapping_mul(P10[n & 7]).wrapping_add(v);
        }
        return i + n;
    }
    while let Some(&c) = s.get(i) {
        let d = c.wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        *mant = mant.wrapping_mul(10).wrapping_add(d as u64);
        i += 1;
    }
    i
}

/// Exact fast float parser on the longest number prefix of `s`
/// (`[+-]digits[.digits][(e|E)[+-]digits]`, at least one mantissa digit).
/// Returns the value and the prefix length, or `None` when the fast paths
/// cannot decide (more than 19 significant digits, exponent or value out of
/// the Eisel–Lemire safe range, no digits, `e` without digits, `inf`/`nan`):
/// the caller then uses `str::parse::<f64>` on the whole token, so results
/// are always bit-identical to the standard library's.
///
/// Paths: Clinger (mantissa ≤ 2⁵³, |exponent| ≤ 22: one correctly rounded
/// IEEE operation), else Eisel–Lemire (128-bit product with the table in
/// `pow5.rs`; gives up exactly where `core` falls back to big integers).
#[inline]
pub(crate) fn parse_f64_prefix(s: &[u8]) -> Option<(f64, usize)> {
    let neg = matches!(s.first()?, b'-');
    let mut i = usize::from(matches!(s[0], b'-' | b'+'));
    let start = i;
    let mut mant = 0u64;
    i = digits(s, i, &mut mant);
    let mut ndigits = i - start;
    let mut exp10: i64 = 0;
    if s.get(i) == Some(&b'.') {
        let f = i + 1;
        i = digits(s, f, &mut mant);
        ndigits += i - f;
        exp10 = -((i - f) as i64);
    }
    if ndigits == 0 {
        return None;
    }
    if ndigits > 19 {
        // Leading zeros do not count (nor change `mant`).
        let lz = s[start..i]
            .iter()
            .take_while(|&&c| c == b'0' || c == b'.')
            .filter(|&&c| c == b'0')
            .count();
        if ndigits - lz > 19 {
            return None;
        }
    }
    if let Some(b'e' | b'E') = s.get(i) {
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
        let es = i;
        let mut e: i64 = 0;
        while let Some(&c) = s.get(i) {
            let d = c.wrapping_sub(b'0');
            if d > 9 {
                break;
            }
            if e > 100_000 {
                return None;
            }
            e = e * 10 + d as i64;
            i += 1;
        }
        if i == es {
            return None;
        }
        exp10 += if eneg { -e } else { e };
    }
    let v = if mant == 0 {
        0.0
    } else if mant <= 1u64 << 53 && (-22..=22).contains(&exp10) {
        let m = mant as f64;
        if exp10 >= 0 {
            m * POW10[exp10 as usize]
        } else {
            m / POW10[(-exp10) as usize]
        }
    } else {
        eisel_lemire(exp10, mant)?
    };
    Some((if neg { -v } else { v }, i))
}

/// Eisel–Lemire: the double nearest to `w · 10^q` (`w > 0`), or `None` when
/// the 128-bit approximation cannot decide the rounding (the same cases in
/// which `core::num::dec2flt` switches to its big-integer algorithm). This
/// follows `core::num::dec2flt::lemire::compute_float::<f64>` step by step.
fn eisel_lemire(q: i64, mut w: u64) -> Option<f64> {
    use crate::pow5::{LARGEST_POWER_OF_FIVE, POW5_128, SMALLEST_POWER_OF_FIVE};
    const MANT_BITS: i32 = 52;
    const MIN_EXP: i32 = -1023;
    const INF_POWER: i32 = 0x7FF;
    if q < SMALLEST_POWER_OF_FIVE as i64 {
        return Some(0.0);
    }
    if q > LARGEST_POWER_OF_FIVE as i64 {
        return Some(f64::INFINITY);
    }
    let lz = w.leading_zeros();
    w <<= lz;
    // compute_product_approx(q, w, MANT_BITS + 3)
    let (hi5, lo5) = POW5_128[(q - SMALLEST_POWER_OF_FIVE as i64) as usize];
    let mask = u64::MAX >> (MANT_BITS + 3);
    let full = |a: u64, b: u64| {
        let r = a as u128 * b as u128;
        (r as u64, (r >> 64) as u64)
    };
    let (mut lo, mut hi) = full(w, hi5);
    if hi & mask == mask {
        let (_, second_hi) = full(w, lo5);
        lo = lo.wrapping_add(second_hi);
        if second_hi > lo {
            hi += 1;
        }
    }
    if lo == u64::MAX && !(-27..=55).contains(&q) {
        return None;
    }
    let upperbit = (hi >> 63) as i32;
    let shift = upperbit + 64 - MANT_BITS - 3;
    let mut mantissa = hi >> shift;
    let power = (((q as i32).wrapping_mul(152_170 + 65_536)) >> 16) + 63;
    let mut power2 = power + upperbit - lz as i32 - MIN_EXP;
    if power2 <= 0 {
        if -power2 + 1 >= 64 {
            return Some(0.0);
        }
        mantissa >>= -power2 + 1;
        mantissa += mantissa & 1;
        mantissa >>= 1;
        power2 = (mantissa >= (1u64 << MANT_BITS)) as i32;
        return Some(f64::from_bits(mantissa | (power2 as u64) << MANT_BITS));
    }
    if lo <= 1 && (-4..=23).contains(&q) && mantissa & 3 == 1 && (mantissa << shift) == hi {
        mantissa &= !1u64;
    }
    mantissa += mantissa & 1;
    mantissa >>= 1;
    if mantissa >= (2u64 << MANT_BITS) {
        mantissa = 1u64 << MANT_BITS;
        power2 += 1;
    }
    mantissa &= !(1u64 << MANT_BITS);
    if power2 >= INF_POWER {
        return Some(f64::INFINITY);
    }
    Some(f64::from_bits(mantissa | (power2 as u64) << MANT_BITS))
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
            "0.0014124293785310734",
            "-0.00000000000000000000000000012345678901234567",
            "00000000000000000000000001.5",
            "1234567890123456789",
            "12345678901234567890",
            "9007199254740993e-300",
            "2.2250738585072011e-308",
            "2.2250738585072014e-308",
            "1.7976931348623157e308",
            "1.7976931348623159e308",
            "7.2057594037927933e16",
            "9.999999999999999e22",
            "1e23",
            "8.589973e9",
            "0.1e-5",
            "123.456e-400",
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
    fn typical_mesh_coordinates_take_the_fast_paths() {
        // Shortest round-trip output of computed coordinates (17 digits):
        // Eisel–Lemire must decide them, not the std fallback.
        for x in [
            1.0 / 708.0,
            -0.1 * (7.0f64 / 3.0).sin(),
            0.5,
            123.456,
            -1.0e-7 / 3.0,
            6.02214076e13,
            2.0f64.sqrt() * 1e-300,
        ] {
            for s in [format!("{x}"), format!("{x:e}")] {
                let (v, k) = parse_f64_prefix(s.as_bytes()).expect(&s);
                assert_eq!((v.to_bits(), k), (x.to_bits(), s.len()), "{s}");
            }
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
        fn float_matches_std_on_long_mantissas(m in any::<u64>(), e in -400i32..400, dot in 0usize..21, neg: bool) {
            // 1–20 digit mantissas with the point anywhere and any exponent:
            // Clinger, Eisel–Lemire and the fallback all meet std here.
            let mut d = m.to_string();
            let p = dot.min(d.len());
            d.insert(p, '.');
            let s = format!("{}{d}e{e}", if neg { "-" } else { "" });
            let ours = parse_f64(s.as_bytes());
            let std = s.parse::<f64>().ok();
            prop_assert_eq!(ours.map(f64::to_bits), std.map(f64::to_bits), "{}", s);
        }

        #[test]
        fn float_prefix_stops_at_the_first_non_number_byte(x in any::<f64>(), tail in "[ \t#xa,]", sci: bool) {
            let s = if sci { format!("{x:e}{tail}") } else { format!("{x}{tail}") };
            // `None` (fast paths undecided) is allowed; a value must be exact.
            if let Some((v, k)) = parse_f64_prefix(s.as_bytes()) {
                prop_assert_eq!(k, s.len() - 1);
                prop_assert_eq!(v.to_bits(), x.to_bits());
            }
        }

        #[test]
        fn uint_prefix_matches_a_digit_loop(s in "[0-9]{0,12}[ a/:.\\n0-9]{0,10}", start in 0usize..4) {
            let b = s.as_bytes();
            let start = start.min(b.len());
            let k = b[start..].iter().take_while(|c| c.is_ascii_digit()).count().min(10);
            let v = b[start..start + k].iter().fold(0u64, |a, &c| a * 10 + (c - b'0') as u64);
            prop_assert_eq!(uint_prefix(b, start), (v, k), "{:?}", &s[start..]);
        }

        #[test]
        fn float_matches_std_on_random_strings(s in "[-+]?[0-9]{0,20}(\\.[0-9]{0,20})?([eE][-+]?[0-9]{0,3})?") {
            let ours = parse_f64(s.as_bytes());
            let std = s.parse::<f64>().ok();
            prop_assert_eq!(ours.map(f64::to_bits), std.map(f64::to_bits));
        }
    }
}
