//! The numeric body of a delimited record (the rows after the header): read in windows of a
//! few MiB, each window's complete lines split into pieces at line boundaries and parsed on
//! every core, the pieces' columns appended in file order. Memory stays at one window of text
//! beside the f32 columns; the floats are parsed by `fast-float2` (correctly rounded, like
//! the standard library's, about three times as fast).
//!
//! A row: fields separated by one delimiter byte, each trimmed of ASCII spaces and tabs, a
//! trailing `\r` dropped; a line that is empty after trimming is skipped. A quote anywhere in
//! the body stops the fast path ([`BodyError::Quoted`]): quoted CSV goes through the `csv`
//! crate instead.

use rayon::prelude::*;
use std::io::Read;

/// Bytes of text per window.
const WINDOW: usize = 4 << 20;
/// Bytes per piece parsed on one core (a window holds several, so both cores stay busy).
const PIECE: usize = 1 << 20;

/// The parsed rows: the first column as f64 when it is a time column, the others as f32.
#[derive(Debug, Default)]
pub struct Rows {
    pub times: Vec<f64>,
    pub columns: Vec<Vec<f32>>,
    /// For each blank line skipped, the number of rows before it (to name a row's line).
    pub blanks_before: Vec<usize>,
}

impl Rows {
    /// The body line (1-based) of row k (0-based).
    pub fn line_of(&self, k: usize) -> u64 {
        (k + 1 + self.blanks_before.partition_point(|&b| b <= k)) as u64
    }

    pub fn len(&self) -> usize {
        self.columns.first().map_or(self.times.len(), Vec::len)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Empty rows of `n_values` columns (and times when `has_time`), room for `rows` rows.
    pub fn with_capacity(n_values: usize, has_time: bool, rows: usize) -> Self {
        Rows {
            times: Vec::with_capacity(if has_time { rows } else { 0 }),
            columns: (0..n_values).map(|_| Vec::with_capacity(rows)).collect(),
            blanks_before: Vec::new(),
        }
    }

    /// Empty rows for one piece of text, sized from the length of its first line.
    pub fn for_piece(text: &[u8], n_values: usize, has_time: bool) -> Self {
        let first_len = memchr::memchr(b'\n', text)
            .map_or(text.len(), |k| k + 1)
            .max(1);
        Rows::with_capacity(n_values, has_time, text.len() / first_len + 16)
    }
}

/// What stopped the body, with the line counted from the body's first line (1-based).
#[derive(Debug)]
pub enum BodyError {
    Io(std::io::Error),
    /// A row with a different number of fields than the header.
    Fields {
        line: u64,
        found: usize,
    },
    /// A field that is not a finite number; `field` counts from 0 over the row.
    Number {
        line: u64,
        field: usize,
        text: String,
    },
    /// A quote: not for this parser.
    Quoted,
}

/// The shape of the rows.
#[derive(Debug, Clone, Copy)]
pub struct Shape {
    /// Fields per row.
    pub fields: usize,
    /// The first field is a time (parsed as f64 into [`Rows::times`]).
    pub has_time: bool,
    pub delimiter: u8,
}

/// Read and parse every row of `reader`; `body_bytes` (the text left, if known) sizes the
/// columns from the first line's length (one allocation; they grow past it if needed).
pub fn parse<R: Read + Send>(reader: R, shape: Shape, body_bytes: u64) -> Result<Rows, BodyError> {
    let n_values = shape.fields - usize::from(shape.has_time);
    parse_lines(reader, n_values, shape.has_time, body_bytes, |piece| {
        parse_piece(piece, shape)
    })
}

/// The windows and pieces of [`parse`] with another row grammar: `piece` parses one piece of
/// complete lines into rows of `n_values` columns (and times when `has_time`), returning its
/// line count, or the error with its line within the piece (1-based). The pieces' rows are
/// appended in file order and an error's line is counted from the body's first line. (The
/// foreign exports' rows, with their decimal commas and column choice, come through here.)
pub fn parse_lines<R, P>(
    mut reader: R,
    n_values: usize,
    has_time: bool,
    body_bytes: u64,
    piece: P,
) -> Result<Rows, BodyError>
where
    R: Read + Send,
    P: Fn(&[u8]) -> Result<(Rows, u64), (u64, BodyError)> + Sync,
{
    let mut rows = Rows::with_capacity(n_values, has_time, 0);
    let mut sized = false;
    // two buffers, zeroed once: the next window is read while this one is parsed
    let mut cur = vec![0u8; WINDOW];
    let mut next = vec![0u8; WINDOW];
    let (mut len, mut eof) = fill(&mut reader, &mut cur, 0)?;
    let mut lines_before: u64 = 0;
    loop {
        // complete lines only, unless this is the end
        let upto = if eof {
            len
        } else {
            match memchr::memrchr(b'\n', &cur[..len]) {
                Some(k) => k + 1,
                None => {
                    // a line longer than the window: widen it and read on
                    cur.resize(2 * cur.len(), 0);
                    next.resize(cur.len(), 0);
                    (len, eof) = fill(&mut reader, &mut cur, len)?;
                    continue;
                }
            }
        };
        if !sized {
            sized = true;
            let first = memchr::memchr(b'\n', &cur[..upto])
                .map_or(upto, |k| k + 1)
                .max(1);
            let est = (body_bytes / first as u64) as usize;
            let est = est + est / 32 + 16;
            if has_time {
                rows.times.reserve_exact(est);
            }
            for c in &mut rows.columns {
                c.reserve_exact(est);
            }
        }
        // the cut line starts the next window
        let carry = len - upto;
        next[..carry].copy_from_slice(&cur[upto..len]);
        let (parsed, read) = if eof {
            (
                parse_window(&cur[..upto], lines_before, &mut rows, &piece),
                Ok((carry, true)),
            )
        } else {
            rayon::join(
                || parse_window(&cur[..upto], lines_before, &mut rows, &piece),
                || fill(&mut reader, &mut next, carry),
            )
        };
        lines_before += parsed?;
        if eof {
            break;
        }
        (len, eof) = read?;
        std::mem::swap(&mut cur, &mut next);
    }
    Ok(rows)
}

/// Read into `buf` from `len` until it is full or the reader ends: (bytes held, ended).
fn fill<R: Read>(
    reader: &mut R,
    buf: &mut [u8],
    mut len: usize,
) -> Result<(usize, bool), BodyError> {
    while len < buf.len() {
        match reader.read(&mut buf[len..]) {
            Ok(0) => return Ok((len, true)),
            Ok(k) => len += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(BodyError::Io(e)),
        }
    }
    Ok((len, false))
}

/// Parse the complete lines of one window into `rows`, its pieces on every core; returns
/// the lines it held.
fn parse_window<P>(
    text: &[u8],
    lines_before: u64,
    rows: &mut Rows,
    piece: &P,
) -> Result<u64, BodyError>
where
    P: Fn(&[u8]) -> Result<(Rows, u64), (u64, BodyError)> + Sync,
{
    // pieces of about PIECE bytes, cut after a newline
    let mut cuts = vec![0];
    while let Some(&last) = cuts.last() {
        let want = last + PIECE;
        if want >= text.len() {
            break;
        }
        match memchr::memchr(b'\n', &text[want..]) {
            Some(k) if want + k + 1 < text.len() => cuts.push(want + k + 1),
            _ => break,
        }
    }
    cuts.push(text.len());
    let pieces: Vec<&[u8]> = cuts.windows(2).map(|w| &text[w[0]..w[1]]).collect();
    let parsed: Vec<Result<(Rows, u64), (u64, BodyError)>> =
        pieces.par_iter().map(|p| piece(p)).collect();
    // the first error in file order, its line counted over the pieces before it
    let mut lines = 0u64;
    let mut parts = Vec::with_capacity(parsed.len());
    for r in parsed {
        match r {
            Ok((part, n_lines)) => {
                lines += n_lines;
                parts.push(part);
            }
            Err((local, e)) => {
                let line = lines_before + lines + local;
                return Err(match e {
                    BodyError::Fields { found, .. } => BodyError::Fields { line, found },
                    BodyError::Number { field, text, .. } => {
                        BodyError::Number { line, field, text }
                    }
                    other => other,
                });
            }
        }
    }
    // appended in file order, each column on its own core: the copy and the first touch of
    // the columns' fresh pages (the dearest part of it, BENCHMARKS.md) shared out
    let mut before = rows.len();
    for part in &parts {
        rows.blanks_before
            .extend(part.blanks_before.iter().map(|b| b + before));
        before += part.len();
    }
    let Rows { times, columns, .. } = rows;
    rayon::join(
        || {
            for part in &parts {
                times.extend_from_slice(&part.times);
            }
        },
        || {
            columns.par_iter_mut().enumerate().for_each(|(c, dst)| {
                for src in parts.iter().filter_map(|p| p.columns.get(c)) {
                    dst.extend_from_slice(src);
                }
            })
        },
    );
    Ok(lines)
}

/// Parse one piece of complete lines: its rows and its line count, or the error with its
/// line within the piece (1-based).
fn parse_piece(text: &[u8], shape: Shape) -> Result<(Rows, u64), (u64, BodyError)> {
    if memchr::memchr(b'"', text).is_some() {
        return Err((0, BodyError::Quoted));
    }
    let n_values = shape.fields - usize::from(shape.has_time);
    let mut rows = Rows::for_piece(text, n_values, shape.has_time);
    let mut n_rows = 0usize;
    let mut line_no = 0u64;
    for line in lines(text) {
        line_no += 1;
        let line = trim(line.strip_suffix(b"\r").unwrap_or(line));
        if line.is_empty() {
            rows.blanks_before.push(n_rows);
            continue;
        }
        // each field parsed where it stands: spaces, the number, spaces, the delimiter
        let mut at = 0usize;
        let mut k = 0usize;
        let bytes = line;
        let failed = loop {
            at = skip_blank(bytes, at);
            let here = &bytes[at..];
            let parsed = if shape.has_time && k == 0 {
                number_f64(here)
                    .filter(|(t, _)| t.is_finite())
                    .map(|(t, used)| {
                        rows.times.push(t);
                        used
                    })
            } else {
                number_f32(here)
                    .filter(|(v, _)| v.is_finite())
                    .and_then(|(v, used)| {
                        let col = rows.columns.get_mut(k - usize::from(shape.has_time))?;
                        col.push(v);
                        Some(used)
                    })
            };
            let Some(used) = parsed else {
                break true;
            };
            at = skip_blank(bytes, at + used);
            match bytes.get(at) {
                None => break k + 1 != shape.fields,
                Some(&b) if b == shape.delimiter => {
                    at += 1;
                    k += 1;
                }
                Some(_) => break true, // field k: trailing text after its number
            }
        };
        if failed {
            // name it: the wrong number of fields first, else the field that is no number
            let found = memchr::memchr_iter(shape.delimiter, line).count() + 1;
            let e = if found != shape.fields {
                BodyError::Fields { line: 0, found }
            } else {
                let field = line
                    .split(|&b| b == shape.delimiter)
                    .nth(k)
                    .map(trim)
                    .unwrap_or_default();
                BodyError::Number {
                    line: 0,
                    field: k,
                    text: String::from_utf8_lossy(field).into_owned(),
                }
            };
            return Err((line_no, e));
        }
        n_rows += 1;
    }
    Ok((rows, line_no))
}

/// The lines of a piece of text, each without its `\n` (a last line without one included).
pub fn lines(text: &[u8]) -> impl Iterator<Item = &[u8]> {
    let mut rest = text;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        let (line, next) = match memchr::memchr(b'\n', rest) {
            Some(k) => (&rest[..k], &rest[k + 1..]),
            None => (rest, &rest[rest.len()..]),
        };
        rest = next;
        Some(line)
    })
}

/// The index of the first byte at or after `at` that is not a space or a tab.
#[inline]
fn skip_blank(b: &[u8], mut at: usize) -> usize {
    while matches!(b.get(at), Some(b' ' | b'\t')) {
        at += 1;
    }
    at
}

/// The field without surrounding ASCII spaces and tabs.
#[inline]
fn trim(mut f: &[u8]) -> &[u8] {
    while let [b' ' | b'\t', rest @ ..] = f {
        f = rest;
    }
    while let [rest @ .., b' ' | b'\t'] = f {
        f = rest;
    }
    f
}

/// Exact powers of ten in f64 (10^0 to 10^22: every one is exact, Clinger's fast path).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The value of 8 ASCII digits (little-endian in `v`, the first digit in the low byte), by
/// pairing neighbours: 10 a + b per byte pair, then 100 per pair of pairs, then 10^4.
#[inline(always)]
fn eight_digits_value(v: u64) -> u64 {
    let v = v - 0x3030_3030_3030_3030;
    let v = (v * 10 + (v >> 8)) & 0x00ff_00ff_00ff_00ff;
    let v = (v * 100 + (v >> 16)) & 0x0000_ffff_0000_ffff;
    (v * 10_000 + (v >> 32)) & 0xffff_ffff
}

/// How many of the 8 bytes (little-endian in `v`, the first in the low byte) are ASCII digits
/// before the first that is not (8 when all are). A byte below `'0'` sets its high bit in
/// `v - 0x30..`, a byte above `'9'` in `v + 0x46..` or (from 0xBA up, where the sum wraps) in
/// `v - 0x30..`. The borrows and carries of a non-digit run only into the bytes after it, so
/// the lowest high bit set marks the first non-digit.
#[inline(always)]
fn digit_run(v: u64) -> usize {
    let a = v.wrapping_add(0x4646_4646_4646_4646);
    let b = v.wrapping_sub(0x3030_3030_3030_3030);
    ((a | b) & 0x8080_8080_8080_8080).trailing_zeros() as usize / 8
}

/// 10^k for k digits read at once (k < 8).
const POW10_U64: [u64; 8] = [1, 10, 100, 1_000, 10_000, 100_000, 1_000_000, 10_000_000];

/// The digits at the start of `b` folded into `m`: (m, digits read). Eight bytes at a time:
/// a run of eight digits is folded whole, a shorter run (the end of the number) is moved to
/// the high end of the word with `'0'`s before it and folded whole too. `m` wraps as the
/// digit-by-digit `m * 10 + d` would (the caller refuses more than 19 digits).
#[inline(always)]
fn digits(b: &[u8], mut m: u64) -> (u64, usize) {
    let mut n = 0;
    while let Some(chunk) = b.get(n..n + 8) {
        let v = u64::from_le_bytes(chunk.try_into().unwrap_or([0; 8]));
        let run = digit_run(v);
        if run == 8 {
            m = m
                .wrapping_mul(100_000_000)
                .wrapping_add(eight_digits_value(v));
            n += 8;
            continue;
        }
        if run > 0 {
            let shifted = (v << (8 * (8 - run))) | (0x3030_3030_3030_3030 >> (8 * run));
            m = m
                .wrapping_mul(POW10_U64[run])
                .wrapping_add(eight_digits_value(shifted));
            n += run;
        }
        return (m, n);
    }
    for &c in &b[n..] {
        let d = c.wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        m = m.wrapping_mul(10).wrapping_add(u64::from(d));
        n += 1;
    }
    (m, n)
}

/// A plain decimal number at the start of `b`: [+-]digits[.digits][(e|E)[+-]digits], as
/// (negative, mantissa, power of ten, bytes used); None when it is not one or has more than
/// 19 digits (leading zeros counted: the general parser takes those).
#[inline]
fn decimal(b: &[u8]) -> Option<(bool, u64, i32, usize)> {
    let (neg, mut i) = match b.first() {
        Some(b'-') => (true, 1),
        Some(b'+') => (false, 1),
        _ => (false, 0),
    };
    let (mut m, n_int) = digits(&b[i..], 0);
    i += n_int;
    let mut n_frac = 0;
    if b.get(i) == Some(&b'.') {
        i += 1;
        (m, n_frac) = digits(&b[i..], m);
        i += n_frac;
    }
    if n_int + n_frac == 0 || n_int + n_frac > 19 {
        return None;
    }
    let mut exp = -(n_frac as i32);
    if let Some(b'e' | b'E') = b.get(i) {
        let mut j = i + 1;
        let eneg = match b.get(j) {
            Some(b'-') => {
                j += 1;
                true
            }
            Some(b'+') => {
                j += 1;
                false
            }
            _ => false,
        };
        let rest = &b[j..];
        let n_e = rest.iter().take_while(|c| c.is_ascii_digit()).count();
        if n_e == 0 || n_e > 4 {
            return None; // "1e" is no number; a huge exponent goes to the general parser
        }
        let e = rest[..n_e]
            .iter()
            .fold(0i32, |a, &c| a * 10 + i32::from(c - b'0'));
        exp += if eneg { -e } else { e };
        i = j + n_e;
    }
    Some((neg, m, exp, i))
}

/// The decimal as f64 when Clinger's fast path gives it exactly rounded: the mantissa below
/// 2^53 and the power of ten within 10^22 (both exact in f64, one rounding).
#[inline]
fn clinger(m: u64, exp: i32) -> Option<f64> {
    if m >= 1 << 53 || exp.unsigned_abs() > 22 {
        return None;
    }
    let v = m as f64;
    Some(if exp >= 0 {
        v * POW10[exp as usize]
    } else {
        v / POW10[(-exp) as usize]
    })
}

/// A whole field as a finite f64 (the parser of the rows, for one field alone).
pub fn field_f64(f: &[u8]) -> Option<f64> {
    number_f64(f)
        .filter(|&(v, used)| used == f.len() && v.is_finite())
        .map(|(v, _)| v)
}

/// A whole field as a finite f32, correctly rounded.
pub fn field_f32(f: &[u8]) -> Option<f32> {
    number_f32(f)
        .filter(|&(v, used)| used == f.len() && v.is_finite())
        .map(|(v, _)| v)
}

/// A number at the start of `b` as f64, and the bytes it used.
#[inline]
fn number_f64(b: &[u8]) -> Option<(f64, usize)> {
    if let Some((neg, m, exp, used)) = decimal(b) {
        if let Some(v) = clinger(m, exp) {
            return Some((if neg { -v } else { v }, used));
        }
    }
    fast_float2::parse_partial::<f64, _>(b).ok()
}

/// A number at the start of `b` as f32, correctly rounded, and the bytes it used. Through
/// f64: Clinger's exactly rounded f64, then rounded to f32, is the exactly rounded f32 unless
/// the f64 lies exactly halfway between two f32 (a second rounding could then go the wrong
/// way: the f64 nearest the decimal cannot have an f32 midpoint strictly between them, that
/// midpoint being an f64 itself), or the f32 would be subnormal or overflow; those go to the
/// general parser.
#[inline]
fn number_f32(b: &[u8]) -> Option<(f32, usize)> {
    if let Some((neg, m, exp, used)) = decimal(b) {
        if let Some(v) = clinger(m, exp) {
            let bits = v.to_bits();
            let halfway = bits & ((1 << 29) - 1) == 1 << 28;
            if !halfway && (v == 0.0 || (1.2e-38..3.4e38).contains(&v)) {
                let f = v as f32;
                return Some((if neg { -f } else { f }, used));
            }
        }
    }
    fast_float2::parse_partial::<f32, _>(b).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eight_digits_at_once() {
        for s in ["00000000", "12345678", "99999999", "10000001", "07010203"] {
            let v = u64::from_le_bytes(s.as_bytes().try_into().unwrap());
            assert_eq!(digit_run(v), 8, "{s}");
            assert_eq!(eight_digits_value(v), s.parse::<u64>().unwrap(), "{s}");
        }
        for (s, run) in [
            ("1234567.", 7),
            ("-1234567", 0),
            ("1234567e", 7),
            ("/0000000", 0),
            (":0000000", 0),
            ("12,-0.00", 2),
        ] {
            let v = u64::from_le_bytes(s.as_bytes().try_into().unwrap());
            assert_eq!(digit_run(v), run, "{s}");
        }
    }

    /// [`digits`] against the digit-by-digit fold written out here, on random byte strings
    /// (digits, punctuation, bytes from 0x80 up) with runs of 0 to 30 digits, wrapping
    /// beyond 19 digits as the fold does.
    #[test]
    fn digits_fold_as_one_digit_at_a_time_does() {
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let others = b".,-+eE \t\r\n:/\x00\x7f\x80\xb9\xba\xff";
        for _ in 0..100_000 {
            let run = (next() % 31) as usize;
            let tail = (next() % 12) as usize;
            let mut b: Vec<u8> = (0..run).map(|_| b'0' + (next() % 10) as u8).collect();
            b.extend((0..tail).map(|_| {
                let r = next();
                if r % 3 == 0 {
                    b'0' + (r % 10) as u8
                } else {
                    others[(r as usize / 3) % others.len()]
                }
            }));
            let m0 = next() % 1000;
            let (mut m, mut n) = (m0, 0usize);
            while let Some(&c) = b.get(n).filter(|c| c.is_ascii_digit()) {
                m = m.wrapping_mul(10).wrapping_add(u64::from(c - b'0'));
                n += 1;
            }
            assert_eq!(digits(&b, m0), (m, n), "{:?}", String::from_utf8_lossy(&b));
        }
    }

    /// The fast decimal path against the standard library on f32 values printed every way a
    /// writer would (shortest, fixed, %.9g-like, exponent), and on decimals at f32 rounding
    /// boundaries (halfway cases between two f32 written out exactly), bit for bit.
    #[test]
    fn fast_decimals_round_as_the_standard_library_does() {
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut texts: Vec<String> = Vec::new();
        for _ in 0..200_000 {
            let bits = next() as u32;
            let f = f32::from_bits(bits);
            if !f.is_finite() {
                continue;
            }
            texts.push(format!("{f}"));
            texts.push(format!("{f:e}"));
            texts.push(format!("{:.9e}", f));
            texts.push(format!("{:.12}", f));
            // the midpoint between f and its neighbour above, exactly (f64 holds it)
            let up = f32::from_bits(bits.wrapping_add(1));
            if up.is_finite() {
                let mid = (f64::from(f) + f64::from(up)) / 2.0;
                texts.push(format!("{mid:e}"));
                texts.push(format!("{mid:.17e}"));
            }
        }
        for t in [
            "0",
            "-0",
            "+1.5",
            "5.",
            ".5",
            "1e5",
            "1E-5",
            "123456789012345678",
            "0.000000000000000000001",
        ] {
            texts.push(t.to_string());
        }
        for t in &texts {
            let mine = number_f32(t.as_bytes()).map(|(v, used)| (v.to_bits(), used));
            let std = t.parse::<f32>().ok().map(|v| (v.to_bits(), t.len()));
            assert_eq!(mine, std, "{t}");
            let mine = number_f64(t.as_bytes()).map(|(v, used)| (v.to_bits(), used));
            let std = t.parse::<f64>().ok().map(|v| (v.to_bits(), t.len()));
            assert_eq!(mine, std, "{t}");
        }
    }

    const SHAPE: Shape = Shape {
        fields: 3,
        has_time: true,
        delimiter: b',',
    };

    /// Many rows through several windows and pieces: every value as the standard library
    /// parses it, in order, and the lines counted across windows for an error at the end.
    #[test]
    fn rows_across_windows_and_pieces_parse_as_the_standard_library_does() {
        let n = 400_000; // ~12 MB: two windows, many pieces
        let mut text = String::new();
        for i in 0..n {
            let t = i as f64 * 1.6e-6 - 0.01;
            let a = ((i as f32) * 0.37).sin() * 3.3;
            let b = -(i as f32) * 1e-7 + 1e-30;
            text.push_str(&format!("{t:.9e} , {a:.9}\t,{b:e}\r\n"));
            if i % 1000 == 0 {
                text.push_str("  \n"); // blank lines are skipped
            }
        }
        let rows = parse(text.as_bytes(), SHAPE, 10).unwrap();
        assert_eq!(rows.len(), n);
        // row 1001 follows the blank lines after rows 0 and 1000
        assert_eq!(rows.line_of(0), 1);
        assert_eq!(rows.line_of(1), 3);
        assert_eq!(rows.line_of(1001), 1004);
        let mut k = 0;
        for line in text.lines() {
            let line = line.trim();
            if line.is_empty() {
                continue;
            }
            let f: Vec<&str> = line.split(',').map(str::trim).collect();
            assert_eq!(
                rows.times[k].to_bits(),
                f[0].parse::<f64>().unwrap().to_bits()
            );
            assert_eq!(
                rows.columns[0][k].to_bits(),
                f[1].parse::<f32>().unwrap().to_bits()
            );
            assert_eq!(
                rows.columns[1][k].to_bits(),
                f[2].parse::<f32>().unwrap().to_bits()
            );
            k += 1;
        }
        // an error on the last line names it, counted over every window and blank line
        let lines = text.lines().count() as u64;
        text.push_str("1,2,x\n");
        match parse(text.as_bytes(), SHAPE, 10) {
            Err(BodyError::Number { line, field, text }) => {
                assert_eq!((line, field, text.as_str()), (lines + 1, 2, "x"));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn bad_rows_are_named() {
        let err = |s: &str| parse(s.as_bytes(), SHAPE, 1).unwrap_err();
        assert!(matches!(
            err("0,1,2\n0,1\n"),
            BodyError::Fields { line: 2, found: 2 }
        ));
        assert!(matches!(
            err("0,1,2,3\n"),
            BodyError::Fields { line: 1, found: 4 }
        ));
        assert!(matches!(
            err("0,inf,2\n"),
            BodyError::Number {
                line: 1,
                field: 1,
                ..
            }
        ));
        assert!(matches!(
            err("0,nan,2\n"),
            BodyError::Number {
                line: 1,
                field: 1,
                ..
            }
        ));
        assert!(matches!(
            err("0,1e40,2\n"),
            BodyError::Number {
                line: 1,
                field: 1,
                ..
            }
        ));
        assert!(matches!(
            err("0,,2\n"),
            BodyError::Number {
                line: 1,
                field: 1,
                ..
            }
        ));
        assert!(matches!(err("0,\"1\",2\n"), BodyError::Quoted));
        // text after a number is that field's fault, the last field's too
        assert!(matches!(
            err("0,1x,2\n"),
            BodyError::Number {
                line: 1,
                field: 1,
                ..
            }
        ));
        assert!(matches!(
            err("0,1,2x\n"),
            BodyError::Number {
                line: 1,
                field: 2,
                ..
            }
        ));
        // no newline at the end
        let rows = parse("0,1,2\n1,3,4".as_bytes(), SHAPE, 1).unwrap();
        assert_eq!(rows.columns[1], vec![2.0, 4.0]);
    }
}
